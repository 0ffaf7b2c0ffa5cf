#!/usr/bin/env python3
"""Seeded lockstep trials: missions x conditions over maps, in parallel, with a summary and a heatmap.

    python3 scripts/trials.py --missions 20                      # both maps, every condition
    python3 scripts/trials.py --map maps/analogue.yaml --missions 5 --flicker 0 0.03 --missed-qr 0 0.3 \
        --faults none --jobs 2 --out runs/my-trials

Writes (default runs/trials-<timestamp>/) summary.md (key: value lines first, then a table per
condition and issue 13's targets beside the figures), results.jsonl and results.csv (one line per
mission) and heatmap.png (success rate over line flicker x missed QR frames). Exits 0 when every
mission ran (whatever the figures), 2 on bad arguments.
"""
import argparse
import multiprocessing
import shlex
import sys
import time
from pathlib import Path

from mailbot_perception.maps import MapError, load_map
from mailbot_sim import trials

REPO = Path(__file__).resolve().parents[1]
DEFAULT_MAPS = [str(REPO / "maps" / "analogue.yaml"), str(REPO / "maps" / "tunnels.yaml")]


def parse(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--map", action="append", help="a map file (repeat for several; default analogue and tunnels)")
    p.add_argument("--missions", type=int, default=20, help="missions per map and condition (default 20)")
    p.add_argument("--grid-missions", type=int, default=None,
                   help="missions per map for the flicker x missed-QR cells other than clean and the issue's "
                        "two target cells (default: --missions)")
    p.add_argument("--fault-missions", type=int, default=None,
                   help="missions per map for each fault condition (default: --missions)")
    p.add_argument("--seed", type=int, default=0, help="draws the missions and all the noise (default 0)")
    p.add_argument("--flicker", type=float, nargs="+", default=list(trials.FLICKER_LEVELS),
                   help="line flicker levels of the grid (default 0 0.01 0.03 0.05)")
    p.add_argument("--missed-qr", type=float, nargs="+", default=list(trials.QR_MISS_LEVELS),
                   help="missed-QR-frame levels of the grid (default 0 0.2 0.3 0.5)")
    p.add_argument("--faults", nargs="+", default=list(trials.FAULTS),
                   help=f"fault conditions ({', '.join(trials.FAULTS)}, or none; default all)")
    p.add_argument("--jobs", type=int, default=multiprocessing.cpu_count(), help="worker processes (default: cores)")
    p.add_argument("--out", type=Path, default=None, help="output directory (default runs/trials-<timestamp>)")
    p.add_argument("--quiet", action="store_true", help="only the summary, no line per mission")
    a = p.parse_args(argv)
    if a.missions < 1 or a.jobs < 1:
        p.error("--missions and --jobs must be at least 1")
    for v in a.flicker + a.missed_qr:
        if not 0.0 <= v <= 1.0:
            p.error(f"noise level {v} is not a probability in [0, 1]")
    a.faults = [] if a.faults == ["none"] else a.faults
    a.map = a.map or DEFAULT_MAPS
    for m in a.map:
        try:
            load_map(m)
        except (MapError, OSError) as exc:
            p.error(f"--map {m}: {exc}")
    return a


def main(argv=None) -> int:
    a = parse(sys.argv[1:] if argv is None else argv)
    try:
        conds = trials.conditions(a.flicker, a.missed_qr, a.faults)
    except ValueError as exc:
        print(f"trials.py: error: {exc}", file=sys.stderr)
        return 2
    fewer = {}
    for c in conds:
        if c.fault and a.fault_missions is not None:
            fewer[c.name] = a.fault_missions
        elif not c.fault and c.name not in ("clean", trials.NOISY, trials.HARSH) and a.grid_missions is not None:
            fewer[c.name] = a.grid_missions
    jobs = trials.matrix(a.map, a.missions, a.seed, conds, fewer)
    out = a.out or REPO / "runs" / f"trials-{time.strftime('%Y%m%d-%H%M%S')}"
    out.mkdir(parents=True, exist_ok=True)
    print(f"trials: {len(jobs)} missions ({len(a.map)} maps x {len(conds)} conditions), {a.jobs} jobs -> {out}",
          flush=True)
    wall0 = time.monotonic()
    rows = []
    ctx = multiprocessing.get_context("fork")
    with ctx.Pool(a.jobs) as pool:
        for k, r in enumerate(pool.imap_unordered(trials.run_row, jobs, chunksize=1), 1):
            rows.append(r)
            if not a.quiet:
                print(f"[{k}/{len(jobs)} {time.monotonic() - wall0:6.0f}s] {r['map']} {r['condition']} "
                      f"#{r['mission']}: {'delivered' if r['delivered'] else 'NOT delivered'} in {r['time_s']:.1f} s "
                      f"(bound {r['bound_s']:.1f}), watchdog {r['watchdog_overflows']}, spirals {r['spiral_searches']}, "
                      f"xtrack {100 * r['max_cross_track_m']:.1f} cm", flush=True)
    wall = time.monotonic() - wall0
    order = {(c.name): i for i, c in enumerate(conds)}
    rows.sort(key=lambda r: (r["map"], order[r["condition"]], r["mission"]))
    trials.write_rows(rows, out)
    args_line = "python3 scripts/trials.py " + " ".join(shlex.quote(x) for x in (sys.argv[1:] if argv is None else argv))
    text = trials.summary_text(rows, wall, args_line)
    (out / "summary.md").write_text(text)
    trials.heatmap(rows, out / "heatmap.png")
    print(text.split("\n## Missions not delivered")[0], flush=True)
    print(f"trials: wrote {out}/summary.md, results.jsonl, results.csv, heatmap.png", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
