"""Shared by the mailbot packages, owned by none: the node shell (`node_main`) and its signal handling
(`stop_signals`), polling (`polling`) and the retry backoff (`backoff`). Only `node_main` imports rospy,
so a plain-Python core may use the others."""
