"""run_node with a real master: a node stopped while it is still being built ends, it does not spin.

rospy drops a shutdown hook registered while signal_shutdown is under way (the reasoner's
`rospy.on_shutdown(queue.close)`), so a spin that waits for such a hook would wait forever. The node
below makes that window certain: a pre-shutdown hook holds rospy's shutdown (and its lock, which
on_shutdown takes) for 2 s, so build()'s on_shutdown lands only once the hooks have run; then
build() returns into run_node.
"""
import os
import subprocess
import sys
import textwrap

NODE = textwrap.dedent("""
    import os, signal, sys, threading, time
    import rospy
    from mailbot_common.node_main import run_node
    from mailbot_common.polling import wait_for

    closed = threading.Event()

    def build():
        rospy.core.add_preshutdown_hook(lambda reason: time.sleep(2))
        os.kill(os.getpid(), signal.SIGINT)              # Ctrl-C while the node is being built
        assert wait_for(rospy.core.is_shutdown_requested, 20), "the stop never started"
        rospy.on_shutdown(closed.set)                     # waits for the lock, lands after the hooks: never called
        return object()

    def spin(node):
        print("spinning", flush=True)
        if not closed.wait(15):
            print("spin never ended", flush=True)
            sys.exit(3)

    run_node("built_while_stopped", build, spin)
    print("returned", flush=True)
""")


def test_a_node_stopped_while_being_built_does_not_spin(ros_master, tmp_path):
    script = tmp_path / "node.py"
    script.write_text(NODE)
    out = subprocess.run([sys.executable, str(script)], env=dict(ros_master.env, ROS_LOG_DIR=str(tmp_path)),
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "returned" in out.stdout and "spinning" not in out.stdout, out.stdout
