"""Shared by the mailbot packages: the node shell (`node_main`), its signal handling (`stop_signals`) and
the retry backoff (`backoff`). Only `node_main` imports rospy."""
