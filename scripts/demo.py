#!/usr/bin/env python3
"""`make demo`: the paper's Figure 6 mission on the simulator, headless, with progress, a bag and a summary.

Collect the mail at post1 (top left), deliver it to post4 (bottom right), dock at post5; the battery
starts low enough to run out on the way, so the robot docks, charges, undocks and resumes.

With --robots N (N > 1; `make demo FLEET=3`): N robots on the simulator (launch/fleet_sim.launch,
the tunnels map by default) serve --requests random requests through the mail service's
dispatcher, with a summary per request and `requests delivered: N/M`; exit 0 only when every request
was delivered exactly once.

Its arguments are checked before anything starts: a broken --map is refused with file:line, a
mission that is not SENDER:RECEIVER or a post that is not on the map with the map's valid posts
(exit 2, as `user_interface` does).
"""
import argparse
import os
import sys
import time
from pathlib import Path
from typing import Optional

from mailbot_perception.maps import Map, MapError, default_map_path, load_map
from mailbot_sim.mission import MissionSpec, run, spec_missions, summary_lines

REPO = Path(__file__).resolve().parents[1]


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--mission", action="append", metavar="SENDER:RECEIVER",
                   help="a mission (repeatable; default post1:post4, the paper's Figure 6)")
    p.add_argument("--dock", default=None, help="post of the docking station (default: the map's dock)")
    p.add_argument("--map", type=Path, default=None, help="map file (default: maps/analogue.yaml)")
    p.add_argument("--start", default=None, help="post the robot starts on (default: the first sender)")
    p.add_argument("--battery", type=float, default=0.28, help="initial charge ratio (default 0.28: runs low on the way)")
    p.add_argument("--drain-factor", type=float, default=60.0, help="battery draw speed-up (default 60)")
    p.add_argument("--charge-factor", type=float, default=200.0, help="charging speed-up (default 200)")
    p.add_argument("--rate-factor", type=float, default=None,
                   help="sim seconds per wall second (default 3; the fleet demo 2)")
    p.add_argument("--line-flicker", type=float, default=0.0)
    p.add_argument("--qr-miss", type=float, default=0.0)
    p.add_argument("--timeout", type=float, default=None,
                   help="wall seconds before giving up (default 600; the fleet demo 1800)")
    p.add_argument("--out", type=Path, default=None, help="run directory (default runs/<timestamp>)")
    p.add_argument("--no-record", action="store_true", help="do not record a bag")
    p.add_argument("--rviz", action="store_true", help="open rviz as well (needs a display)")
    p.add_argument("-v", "--verbose", action="store_true", help="print every plan's progress line")
    p.add_argument("--robots", type=int, default=1,
                   help="robots of the fleet demo (2 or 3; default 1: the single-robot demo above)")
    p.add_argument("--requests", type=int, default=10, help="random requests of the fleet demo (default 10)")
    p.add_argument("--seed", type=int, default=0, help="draws the fleet demo's requests (default 0)")
    p.add_argument("--no-traffic", dest="traffic", action="store_false",
                   help="fleet demo: no traffic manager (robots may meet head-on on a tape)")
    p.add_argument("--chaos", type=int, default=None, metavar="SEED",
                   help="fleet demo: kill -9 the dispatcher and a busy robot's reasoner at points drawn from SEED "
                        "(roslaunch respawns both); passes only if every request is still delivered exactly once")
    p.add_argument("--posts", nargs="+", default=None, metavar="POST",
                   help="fleet demo: draw the requests among these posts only (default: every post of the map)")
    a = p.parse_args(argv)
    if not 1 <= a.robots <= 3:
        p.error(f"--robots must be 1, 2 or 3 (fleet_sim.launch), not {a.robots}")
    if a.requests < 1:
        p.error(f"--requests must be at least 1, not {a.requests}")
    return a


def fleet_main(a: argparse.Namespace, world: Map) -> int:
    from mailbot_sim.fleet_demo import FleetDemoSpec, run_fleet_demo
    out = a.out or REPO / "runs" / f"fleet-{time.strftime('%Y%m%d-%H%M%S')}"
    spec = FleetDemoSpec(robots=a.robots, requests=a.requests, map=Path(world.path), seed=a.seed,
                         rate_factor=a.rate_factor or 2.0, wall_timeout=a.timeout or 1800.0, out=out,
                         traffic=a.traffic, chaos_seed=a.chaos)
    bad = next((world.not_a_post(p) for p in a.posts or () if world.not_a_post(p)), None)
    if bad or (a.posts is not None and len(set(a.posts)) < 2):
        print(f"demo: --posts: {bad or 'give at least two different posts'}", file=sys.stderr)
        return 2
    try:
        passed, tally = run_fleet_demo(spec, sorted(set(a.posts or world.posts)))
    except KeyboardInterrupt as stop:
        print(f"demo: interrupted ({str(stop) or 'SIGINT'}); every process of the run is stopped", file=sys.stderr)
        return 130
    except RuntimeError as err:
        print(f"demo: {err}", file=sys.stderr)
        return 1
    for line in tally.lines(spec.requests):
        print(line)
    return 0 if passed else 1


def refusal(a: argparse.Namespace, world: Map, missions) -> Optional[str]:
    """Why these arguments cannot run on `world` (the valid posts listed), or None."""
    if a.dock is None and world.dock is None:
        return f"map '{world.name}' has no dock: give --dock; valid posts: {', '.join(sorted(world.posts))}"
    asked = [(f"--mission {s}:{r}", p) for s, r in missions for p in (s, r)] \
        + [("--dock", a.dock or world.dock), ("--start", a.start or missions[0][0])]
    return next((f"{flag}: {world.not_a_post(post)}" for flag, post in asked if world.not_a_post(post)), None)


def main(argv=None) -> int:
    a = parse_args(sys.argv[1:] if argv is None else argv)
    if a.rviz and not os.environ.get("DISPLAY"):
        print("demo: --rviz (RVIZ=1) needs a display: set DISPLAY (e.g. run an X server or Xvfb)", file=sys.stderr)
        return 2
    try:
        fleet_map = REPO / "maps" / "tunnels.yaml"   # room for three robots
        world = load_map((a.map or (fleet_map if a.robots > 1 else default_map_path())).resolve())
    except MapError as err:
        print(err, file=sys.stderr)   # file:line: what, one line per problem
        return 2
    if a.robots > 1:
        return fleet_main(a, world)
    try:
        missions = spec_missions(a.mission or ["post1:post4"])
    except ValueError as err:
        problem = f"{err} (e.g. --mission post1:post4); valid posts: {', '.join(sorted(world.posts))}"
    else:
        problem = refusal(a, world, missions)
    if problem:
        print(f"demo: {problem}", file=sys.stderr)
        return 2
    out = a.out or REPO / "runs" / time.strftime("%Y%m%d-%H%M%S")
    spec = MissionSpec(missions=missions, dock=a.dock or world.dock, map=Path(world.path),
                       start=a.start or missions[0][0], battery=a.battery, rate_factor=a.rate_factor or 3.0,
                       drain_factor=a.drain_factor, charge_factor=a.charge_factor, line_flicker=a.line_flicker,
                       qr_miss=a.qr_miss, sim_timeout=1e9, wall_timeout=a.timeout or 600.0, record_dir=None if a.no_record else out,
                       rviz=a.rviz, verbosity="detail" if a.verbose else "step")
    print(f"demo: running {', '.join(f'{s} -> {r}' for s, r in spec.missions)} on {spec.map.name}; output in {out}")
    try:
        result = run(spec)
    except KeyboardInterrupt as stop:   # Ctrl-C, SIGTERM, SIGHUP: run() has stopped everything it started
        print(f"demo: interrupted ({str(stop) or 'SIGINT'}); every process of the run is stopped", file=sys.stderr)
        return 130
    for line in summary_lines(result):
        print(line)
    if result.bag is not None:
        from mailbot_report.report import write_report
        _, figures, summary = write_report(result.bag, out / "report", map_path=spec.map)
        print(f"report: {summary} ({len(figures)} figures)")
    return 0 if result.delivered else 1


if __name__ == "__main__":
    sys.exit(main())
