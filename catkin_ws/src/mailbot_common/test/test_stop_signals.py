"""StopSignals in real processes: the stop runs on its own thread, so it may wait for a lock that the
interrupted main thread holds (rospy's shutdown inside its handler deadlocks there), and a second
signal ends the process at once."""
import os
import signal
import subprocess
import sys
import textwrap

import pytest

HOLDER = textwrap.dedent("""
    import os, sys, threading, time
    from mailbot_common.stop_signals import StopSignals
    lock = threading.Lock()       # not reentrant, like a rospy connection queue's
    where = []
    def stop(signum):
        with lock:                # the shutdown needs what the main thread holds
            where.append((signum, threading.current_thread().name))
    stops = StopSignals(stop)
    with lock:
        print("holding", flush=True)
        while stops.received is None:   # the signal lands while the lock is held
            time.sleep(0.01)
    if not stops.done.wait(30):
        sys.exit(3)
    print(where, flush=True)
""")

STUCK = textwrap.dedent("""
    import threading
    from mailbot_common.stop_signals import StopSignals
    def stop(signum):                 # a stop that never ends
        print("stopping", flush=True)
        threading.Event().wait()
    stops = StopSignals(stop)
    print("up", flush=True)
    threading.Event().wait()          # blocked in C: no Python-level handler could run here
""")


def run(code: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, env=os.environ)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_the_stop_runs_off_the_handler_and_can_take_a_lock_the_main_thread_held(sig):
    proc = run(HOLDER)
    assert proc.stdout.readline() == "holding\n"
    proc.send_signal(sig)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 0
    assert out.strip() == str([(int(sig), "stop_signals")])


def test_a_second_signal_during_a_stuck_stop_ends_the_process():
    proc = run(STUCK)
    assert proc.stdout.readline() == "up\n"
    proc.send_signal(signal.SIGINT)
    assert proc.stdout.readline() == "stopping\n"
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=60)
    assert proc.returncode == 128 + signal.SIGTERM
