"""Ctrl-C stops the user interface at any point: at a question (rospy's own SIGINT handler would swallow
the interrupt there and input() would wait on) and while it waits for a reasoner that never comes."""
import os
import signal
import subprocess

import pytest


@pytest.mark.parametrize("args,shown", [
    ((), "sender post ("),                                            # asking, reading stdin
    (("--sender", "post1", "--receiver", "post2", "--dock", "post5"), None),   # waiting for a reasoner
])
def test_ctrl_c_ends_the_user_interface_with_130(nodes, wait, args, shown):
    proc = nodes.run("rosrun", "mailbot_agent", "user_interface", *args, "__ns:=/uistop", name="user_interface",
                     stdin=subprocess.PIPE)
    # up: asking its first question, or registered with the master and waiting for the inbox's reader
    up = (lambda: shown in proc.log_path.read_text()) if shown else \
        (lambda: any(n.startswith("/uistop/user_interface") for n in _node_names(nodes.master.uri)))
    assert wait(lambda: up() or proc.poll() is not None, 30), proc.log_path.read_text()
    assert proc.poll() is None, proc.log_path.read_text()
    os.killpg(proc.pid, signal.SIGINT)      # what a terminal's Ctrl-C does
    proc.wait(timeout=30)                   # a failure bound only
    log = proc.log_path.read_text()
    assert proc.returncode == 130, log
    assert log.rstrip().endswith("user_interface: interrupted") and "Traceback" not in log


def _node_names(uri):
    import xmlrpc.client
    _, _, (pubs, subs, _) = xmlrpc.client.ServerProxy(uri).getSystemState("/t")
    return {n for _, names in pubs + subs for n in names}


def test_an_interrupt_swallowed_on_the_way_still_ends_the_wait():
    # rospy catches everything in places (bare excepts); the first Ctrl-C is remembered and honoured
    from mailbot_agent.nodes import user_interface as ui
    ui.INTERRUPTED.set()
    try:
        with pytest.raises(KeyboardInterrupt):
            ui.wall_wait(lambda: False, None)
    finally:
        ui.INTERRUPTED.clear()
    assert ui.wall_wait(lambda: True, None) is True
