"""The `mail` CLI: ask the mail service for a delivery, list, cancel, and watch requests.

    rosrun mailbot_service mail request post1 post4 [--urgent] [--requester NAME] [--wait]
    rosrun mailbot_service mail list [--all | --state queued ...]
    rosrun mailbot_service mail cancel ID
    rosrun mailbot_service mail watch [ID ...]

Exit status: 0 done (with --wait: delivered); 1 the request ended failed or cancelled; 2 refused by
the service (the reason is printed; nothing changed) or bad arguments; 3 no dispatcher answered.
"""
import argparse
import getpass
import os
import signal
import sys
import threading
import time
from typing import List, Optional

import rospy

from mailbot_service.msg import RequestStates
from mailbot_service.present import FINISHED, change_line, request_line
from mailbot_service.srv import Cancel, List as ListSrv, Request as RequestSrv

OPEN_STATES = ["queued", "assigned", "collecting", "carrying"]


def parse_args(argv: List[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog="mail", description="The mail service's command line.")
    ap.add_argument("--dispatcher", default="/dispatcher", help="the dispatcher node's name (default /dispatcher)")
    ap.add_argument("--timeout", type=float, default=10.0, help="s to wait for the dispatcher (default 10)")
    sub = ap.add_subparsers(dest="command", required=True)
    rq = sub.add_parser("request", help="ask for mail to be collected at SENDER and delivered to RECEIVER")
    rq.add_argument("sender")
    rq.add_argument("receiver")
    rq.add_argument("--urgent", action="store_true")
    rq.add_argument("--requester", default=None, help="who asks (default: your login name)")
    rq.add_argument("--wait", action="store_true", help="print its progress until it is finished")
    ls = sub.add_parser("list", help="the open requests (or --all, or --state S ...)")
    ls.add_argument("--all", action="store_true")
    ls.add_argument("--state", nargs="+", default=None)
    cn = sub.add_parser("cancel", help="cancel a request")
    cn.add_argument("id", type=int)
    cn.add_argument("--requester", default=None)
    wt = sub.add_parser("watch", help="print every change of the requests (or of those IDs)")
    wt.add_argument("ids", type=int, nargs="*")
    return ap.parse_args(argv)


def _user(name: Optional[str]) -> str:
    if name:
        return name
    try:
        return getpass.getuser()
    except (KeyError, OSError):
        return "anonymous"


def _proxy(args, name: str, kind):
    service = f"{args.dispatcher.rstrip('/')}/{name}"
    try:
        rospy.wait_for_service(service, timeout=args.timeout)
    except rospy.ROSException:
        print(f"mail: no dispatcher answers at {service} (is `rosrun mailbot_service dispatcher` running?)",
              file=sys.stderr)
        raise SystemExit(3)
    return rospy.ServiceProxy(service, kind)


class Watch:
    """Prints the changes published on the dispatcher's request_states; remembers the finished ones."""

    def __init__(self, args, ids) -> None:
        self.ids = set(ids)
        self.final = {}
        self.event = threading.Event()
        self.sub = rospy.Subscriber(f"{args.dispatcher.rstrip('/')}/request_states", RequestStates, self.on_states,
                                    queue_size=100)
        self.seen = set()

    def on_states(self, msg: RequestStates) -> None:
        for r in msg.requests:
            if self.ids and r.id not in self.ids:
                continue
            key = (r.id, r.updated, r.state, r.reason)
            if key in self.seen:   # the latched message again, on a reconnection
                continue
            self.seen.add(key)
            print(change_line(r, r.reason, r.updated), flush=True)
            if r.state in FINISHED:
                self.final[r.id] = r.state
                self.event.set()


def _wait(predicate) -> None:
    while not predicate():
        if rospy.is_shutdown():
            raise SystemExit(130)
        time.sleep(0.05)


def cmd_request(args) -> int:
    call = _proxy(args, "request", RequestSrv)
    watch = Watch(args, []) if args.wait else None
    answer = call(sender=args.sender, receiver=args.receiver, requester=_user(args.requester), urgent=args.urgent)
    if not answer.ok:
        print(f"mail: refused: {answer.error}", file=sys.stderr)
        return 2
    print(f"request {answer.request.id}: {request_line(answer.request)}", flush=True)
    if watch is None:
        return 0
    watch.ids.add(answer.request.id)
    _wait(lambda: answer.request.id in watch.final)
    return 0 if watch.final[answer.request.id] == "delivered" else 1


def cmd_list(args) -> int:
    states = args.state or ([] if args.all else OPEN_STATES)
    answer = _proxy(args, "list", ListSrv)(states=states)
    if not answer.ok:
        print(f"mail: refused: {answer.error}", file=sys.stderr)
        return 2
    for r in answer.requests:
        print(request_line(r))
    if not answer.requests:
        print("no requests" + ("" if args.all or args.state else " open"))
    return 0


def cmd_cancel(args) -> int:
    answer = _proxy(args, "cancel", Cancel)(id=args.id, requester=_user(args.requester))
    if not answer.ok:
        print(f"mail: refused: {answer.error}", file=sys.stderr)
        return 2
    print(f"request {args.id}: {request_line(answer.request)}: {answer.request.reason}")
    return 0


def cmd_watch(args) -> int:
    answer = _proxy(args, "list", ListSrv)(states=[])   # a dispatcher must be there
    watch = Watch(args, args.ids)
    _wait(lambda: watch.sub.get_num_connections() > 0)
    for r in answer.requests:   # where each one stands; the topic has the changes from now on
        if (not watch.ids or r.id in watch.ids) and r.state not in FINISHED:
            print(request_line(r), flush=True)
    print(f"watching {watch.sub.resolved_name} (Ctrl-C ends)", flush=True)
    _wait(lambda: False)
    return 0


COMMANDS = {"request": cmd_request, "list": cmd_list, "cancel": cmd_cancel, "watch": cmd_watch}


def main(argv: Optional[List[str]] = None) -> None:
    args = parse_args(rospy.myargv(sys.argv)[1:] if argv is None else argv)
    signal.signal(signal.SIGINT, lambda *_: os._exit(130))   # nothing to flush: every change is the dispatcher's
    rospy.init_node("mail", anonymous=True, disable_signals=True)
    try:
        status = COMMANDS[args.command](args)
    except rospy.ServiceException as err:
        print(f"mail: the dispatcher did not answer: {err}", file=sys.stderr)
        status = 3
    sys.stdout.flush()
    rospy.signal_shutdown("done")
    raise SystemExit(status)
