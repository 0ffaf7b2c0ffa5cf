"""The shell every mailbot node's main() is: init, build, spin, and a stop that always happens.

A node is built by a function that reads its parameters; a bad one raises (ValueError, MapError, ...)
and is refused with one fatal line and exit 1, without a traceback. SIGINT and SIGTERM stop the node
through `StopSignals` (the shutdown runs off the signal handler; see there why) and a second one ends
it at once. A node whose main thread loops runs its loop body through `until_stopped`.
"""
from __future__ import annotations

import math
import os
import signal
import sys
import threading
import time
from typing import Callable, Optional, Tuple, Type, TypeVar

import rospy

from mailbot_common.polling import wait_for
from mailbot_common.stop_signals import StopSignals

N = TypeVar("N")
LINGER_S = 3.0   # after the node is done, how long rospy's own (non-daemon) threads may take to end


def run_node(name: str, build: Callable[[], N], spin: Optional[Callable[[N], object]] = None, *,
             refused: Tuple[Type[BaseException], ...] = (ValueError,),
             describe: Callable[[BaseException], str] = str, anonymous: bool = False) -> None:
    """init_node(name), node = build(), spin(node) (default: until stopped); returns when the node stopped.

    `refused` are the exceptions of a bad configuration: `describe(exc)` is logged as fatal, exit 1.
    """
    stops = StopSignals(lambda signum: rospy.signal_shutdown(signal.Signals(signum).name))
    threading.excepthook = _quiet_during_the_stop(name, threading.excepthook)
    try:
        rospy.init_node(name, anonymous=anonymous, disable_signals=True)
    except rospy.ROSInitException:
        if stops.received is not None:   # stopped while registering: nothing to clean up
            return
        raise
    try:
        node = build()
    except refused as exc:
        rospy.logfatal(f"{name}: {describe(exc)}")
        raise SystemExit(1)
    try:
        if rospy.core.is_shutdown_requested():
            # stopped while it was being built: a shutdown hook registered meanwhile (rospy.on_shutdown
            # during signal_shutdown) is dropped by rospy, so a spin waiting on one would never end
            pass
        elif spin is None:
            # not rospy.spin(): it returns only once the shutdown hooks are done, and one that hangs
            # would keep the node up; the stop's start is enough for the main thread
            wait_for(rospy.core.is_shutdown_requested, math.inf, period=0.1)
        else:
            spin(node)
    finally:
        if stops.received is None:
            rospy.signal_shutdown("node done")   # from the main thread, outside any publish: safe
        else:
            stops.done.wait(LINGER_S)
        why = "done" if stops.received is None else f"stopped by {signal.Signals(stops.received).name}"
        rospy.loginfo(f"{name}: {why}")
        _exit_if_threads_linger(LINGER_S)


def until_stopped(step: Callable[[], object], rate: Optional[rospy.Rate] = None) -> None:
    """Call step() (then rate.sleep(), given a rate) until the node is asked to stop.

    The stop closes the node's topics while this thread may be publishing (rospy raises "publish() to
    a closed topic" then, before is_shutdown() turns true): such a refusal ends the loop quietly.
    """
    while not rospy.core.is_shutdown_requested():
        try:
            step()
            if rate is not None:
                rate.sleep()   # raises ROSInterruptException once the stop is under way
        except rospy.ROSTimeMovedBackwardsException:
            continue   # a replayed bag started over: the rate catches up with the new time by itself
        except rospy.ROSException:
            if rospy.core.is_shutdown_requested():
                return
            raise


def _quiet_during_the_stop(name: str, previous):
    """A thread hook: once the stop is under way, rospy closes sockets under its own connection threads
    (an inbound connection accepted as the node stops, e.g. rosout's), and one that dies of it is noise,
    logged at debug level; before that, a thread's exception is a fault, printed with its traceback."""
    def hook(args: threading.ExceptHookArgs) -> None:
        if not rospy.core.is_shutdown_requested():
            previous(args)
            return
        thread = args.thread.name if args.thread is not None else "a thread"
        rospy.logdebug(f"{name}: {thread} ended during the stop: {args.exc_type.__name__}: {args.exc_value}")
    return hook


def _exit_if_threads_linger(timeout: float) -> None:
    """rospy's connection threads are not daemons: one that misses the shutdown would keep the
    process alive after main() returns, so past `timeout` the process ends without them."""
    deadline = time.monotonic() + timeout
    for t in threading.enumerate():
        if t is not threading.current_thread() and not t.daemon:
            t.join(max(0.0, deadline - time.monotonic()))
    lingering = [t.name for t in threading.enumerate() if t.is_alive() and not t.daemon
                 and t is not threading.current_thread()]
    if lingering:
        sys.stderr.write(f"exiting with threads that did not stop: {', '.join(lingering)}\n")
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(0)
