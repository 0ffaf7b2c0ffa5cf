"""stop_process on real process trees: what a launch started in sessions of their own is stopped too."""
import signal
import subprocess
import sys
import textwrap

from mailbot_sim.processes import descendants, process_entry, still_running, stop_process, wait_for

# A stand-in for roslaunch with a node that does not stop: the parent starts a child in a session
# of its own (as roslaunch starts every node and its master), both ignore SIGINT and SIGTERM, and
# the parent waits for the child for ever.
STUBBORN_LAUNCH = textwrap.dedent("""
    import signal, subprocess, sys
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, signal.SIG_IGN)
    child = subprocess.Popen([sys.executable, "-c",
        "import signal, time\\n"
        "for s in (signal.SIGINT, signal.SIGTERM): signal.signal(s, signal.SIG_IGN)\\n"
        "print('child up', flush=True)\\n"
        "while True: time.sleep(1)"], start_new_session=True)
    child.wait()
""")


def start(code: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, start_new_session=True, text=True)


def test_a_child_in_a_session_of_its_own_is_stopped_with_its_parent():
    parent = start(STUBBORN_LAUNCH)
    assert parent.stdout.readline() == "child up\n"
    tree = descendants(parent.pid)
    assert len(tree) == 1 and tree[0].sid == tree[0].pid != process_entry(parent.pid).sid
    stop_process(parent, grace=0.5)
    assert parent.returncode == -signal.SIGKILL    # it ignored the gentler ones
    assert still_running(tree) == []


def test_a_process_that_stops_on_sigint_gets_nothing_harder():
    proc = start("import time\nprint('up', flush=True)\ntime.sleep(60)")
    assert proc.stdout.readline() == "up\n"
    stop_process(proc)
    assert proc.returncode == -signal.SIGINT          # Python ends on an unhandled Ctrl-C so; not SIGKILL


def test_a_run_started_with_sigint_ignored_stops_on_it_and_so_does_what_it_starts():
    # a background job of a non-interactive shell (`make test &` in a script) has SIGINT ignored,
    # and so, inherited, had every process it started: a test's SIGINT to its demo did nothing
    code = textwrap.dedent("""
        import subprocess, sys, time
        from mailbot_sim.processes import terminate_as_interrupt
        terminate_as_interrupt()
        child = subprocess.run([sys.executable, "-c", "import signal; print(signal.getsignal(signal.SIGINT))"],
                               capture_output=True, text=True)
        print(child.stdout.strip(), flush=True)
        print('up', flush=True)
        time.sleep(60)
    """)
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, start_new_session=True, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    assert proc.stdout.readline().strip() == str(signal.default_int_handler)   # its child: Ctrl-C as by default
    assert proc.stdout.readline() == "up\n"
    stop_process(proc, grace=5.0)
    assert proc.returncode == -signal.SIGINT          # it stopped on SIGINT, not on the SIGKILL after


def test_still_running_tells_a_new_process_on_a_reused_pid_from_the_old_one():
    # it runs until killed (not on input(): under CI stdin may be /dev/null, and it would end at once)
    proc = start("import time\nprint('up', flush=True)\ntime.sleep(60)")
    assert proc.stdout.readline() == "up\n"
    entry = process_entry(proc.pid)
    assert still_running([entry]) == [entry]
    other_start = entry.__class__(**{**entry.__dict__, "start": entry.start + 1})
    assert still_running([other_start]) == []
    proc.kill()
    proc.wait()
    assert wait_for(lambda: still_running([entry]) == [], 5)
