"""Seeded trials by the hundred: missions x conditions in lockstep, one row each, and what they add up to.

`matrix()` draws the missions (random start, sender, receiver, dock and battery between a map's
posts, from the seed alone, the same missions under every condition so that conditions compare
pair by pair) and crosses them with the conditions; `run_row()` runs one in lockstep and returns
its row; `summarise()` gives the per-condition figures, the targets of issue 13 beside them, and
the files: `summary.md` (key: value lines first), `results.jsonl`, `results.csv`, `heatmap.png`.
"""
from __future__ import annotations

import csv
import dataclasses
import json
import math
import random
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from mailbot_perception.maps import Map, load_map

from .faults import Faults
from .lockstep import TrialResult, TrialSpec, run_trial
from .route_bound import Place, locate, mission_bound
from .world import World

FLICKER_LEVELS = (0.0, 0.01, 0.03, 0.05)
QR_MISS_LEVELS = (0.0, 0.2, 0.3, 0.5)
FAULTS = ("slip", "blackout", "stuck", "garbage_battery", "start_off", "latency")
NOISY = "flicker0.03_qr0.3"       # the noisy target cell
HARSH = "flicker0.05_qr0.5"       # and its harsh one


@dataclass(frozen=True)
class Condition:
    name: str
    flicker: float = 0.0
    qr_miss: float = 0.0
    fault: str = ""                   # one of FAULTS, or none

    def apply(self, spec: TrialSpec, rng: random.Random) -> TrialSpec:
        """The mission's spec under this condition; rng draws the fault's when and where."""
        spec = dataclasses.replace(spec, line_flicker=self.flicker, qr_miss=self.qr_miss)
        t0 = spec.request_at
        if self.fault == "slip":
            return dataclasses.replace(spec, wheel_slip=0.05)
        if self.fault == "blackout":
            return dataclasses.replace(spec, faults=Faults(camera_blackout_at=t0 + rng.uniform(5.0, 30.0),
                                                           camera_blackout_s=3.0))
        if self.fault == "stuck":
            return dataclasses.replace(spec, faults=Faults(stuck_channel=rng.randrange(3), stuck_value=1,
                                                           stuck_at=t0 + rng.uniform(5.0, 30.0), stuck_s=2.0))
        if self.fault == "garbage_battery":   # a battery that runs low on the way, then reports garbage
            return dataclasses.replace(spec, battery=rng.uniform(0.27, 0.32),
                                       faults=Faults(garbage_battery=0.05, garbage_below=0.35))
        if self.fault == "start_off":
            return dataclasses.replace(spec, start_offset_m=rng.choice((-1, 1)) * rng.uniform(0.01, 0.03),
                                       start_offset_deg=rng.choice((-1, 1)) * rng.uniform(2.0, 6.0))
        if self.fault == "latency":   # a loaded computer: every perception reaches the translator and agent late
            return dataclasses.replace(spec, latency=round(rng.uniform(0.1, 0.2), 2))
        return spec


def grid_name(flicker: float, qr_miss: float) -> str:
    return "clean" if not flicker and not qr_miss else f"flicker{flicker:g}_qr{qr_miss:g}"


def conditions(flicker: Sequence[float] = FLICKER_LEVELS, qr_miss: Sequence[float] = QR_MISS_LEVELS,
               faults: Sequence[str] = FAULTS) -> List[Condition]:
    out = [Condition(grid_name(f, q), f, q) for f in flicker for q in qr_miss]
    if not any(c.name == "clean" for c in out):
        out.insert(0, Condition("clean"))
    unknown = [f for f in faults if f not in FAULTS]
    if unknown:
        raise ValueError(f"unknown fault condition(s) {', '.join(unknown)}; known: {', '.join(FAULTS)}")
    return out + [Condition(f, fault=f) for f in faults]


@dataclass(frozen=True)
class Job:
    index: int                # the mission's number on its map
    map_path: str
    condition: Condition
    spec: TrialSpec


def draw_mission(map_: Map, map_path: str, seed: int, index: int) -> TrialSpec:
    """Mission `index` of a map for a seed: random start, sender != receiver, dock and battery."""
    rng = random.Random(f"{seed}:{map_.name}:{index}")
    posts = sorted(map_.posts)
    sender, receiver = rng.sample(posts, 2)
    return TrialSpec(missions=((sender, receiver),), dock=rng.choice(sorted(map_.docks)), map=Path(map_path),
                     start=rng.choice(posts), battery=round(rng.uniform(0.3, 0.95), 3), drain_factor=60.0,
                     charge_factor=200.0, seed=seed * 100_003 + index, sim_timeout=_timeout(map_))


def _timeout(map_: Map) -> float:
    """Sim seconds before a mission counts as lost: ten times a crossing of the whole map, and 300 s."""
    xs = [p.x for p in map_.posts.values()]
    ys = [p.y for p in map_.posts.values()]
    return max(300.0, 10.0 * ((max(xs) - min(xs)) + (max(ys) - min(ys))) / 0.2)


def matrix(map_paths: Sequence[str], missions: int, seed: int, conds: Sequence[Condition],
           missions_for: Optional[Dict[str, int]] = None) -> List[Job]:
    """Every (map, condition, mission) job; `missions_for` gives some conditions fewer (or more) missions."""
    jobs = []
    for path in map_paths:
        map_ = load_map(str(path))
        for cond in conds:
            n = (missions_for or {}).get(cond.name, missions)
            for i in range(n):
                base = draw_mission(map_, str(path), seed, i)
                rng = random.Random(f"{seed}:{map_.name}:{i}:{cond.name}")
                jobs.append(Job(i, str(path), cond, cond.apply(base, rng)))
    return jobs


# ------------------------------------------------------------------------------------- one row

_DECODER = None


def run_row(job: Job) -> dict:
    """Run one job in lockstep; its row (JSON-able). One decoder per process, made on first use."""
    global _DECODER
    if _DECODER is None:
        from mailbot_perception.qr_camera import make_decoder
        _DECODER = make_decoder(job.spec.decoder)
    return row(job, run_trial(job.spec, decoder=_DECODER))


def row(job: Job, r: TrialResult) -> dict:
    spec = r.spec
    map_ = load_map(str(spec.map))
    places: List[Place] = [spec.start]
    for e in r.events:
        if e.what in ("gotMail", "docked", "delivered") and e.args:
            places.append(e.args[0])
        elif e.what == "batteryLow" and e.pose is not None:   # the way from there to the dock is the mission's
            places.append(locate(map_, *e.pose))
    heading = World(map_).start_pose(spec.start).yaw
    bound = mission_bound(map_, places, r.charging_s, sum(1 for e in r.events if e.what == "docked"),
                          spec.speeds, heading)
    sender, receiver = spec.missions[0]
    return {
        "map": map_.name, "condition": job.condition.name, "mission": job.index, "seed": spec.seed,
        "start": spec.start, "sender": sender, "receiver": receiver, "dock": spec.dock, "battery": spec.battery,
        "delivered": r.delivered, "wrong_delivery": r.wrong_deliveries > 0, "failed_reported": r.failed_reported,
        "time_s": round(r.sim_time, 3), "bound_s": round(bound, 3),
        "time_ratio": round(r.sim_time / bound, 4) if r.delivered and bound > 0 else None,
        "distance_m": round(r.distance_m, 4), "watchdog_overflows": r.watchdog_overflows,
        "spiral_searches": r.spiral_searches, "max_cross_track_m": round(r.max_cross_track_m, 4),
        "rms_cross_track_m": round(r.rms_cross_track_m, 4), "wall_collisions": r.wall_collisions,
        "battery_lows": sum(1 for e in r.events if e.what == "batteryLow"),
        "story": " ".join(e.what for e in r.events), "reason": r.reason, "wall_s": round(r.wall_time, 3),
        "digest": r.trace_digest[:16],
    }


# ------------------------------------------------------------------------------------- summary

@dataclass
class ConditionStats:
    name: str
    missions: int = 0
    delivered: int = 0
    wrong_deliveries: int = 0
    failed_reported: int = 0
    watchdog_overflows: int = 0
    spiral_searches: int = 0
    max_cross_track_m: float = 0.0
    wall_collisions: int = 0
    ratios: List[float] = field(default_factory=list)
    times: List[float] = field(default_factory=list)

    def add(self, r: dict) -> None:
        self.missions += 1
        self.delivered += bool(r["delivered"])
        self.wrong_deliveries += bool(r["wrong_delivery"])
        self.failed_reported += int(r["failed_reported"] > 0)
        self.watchdog_overflows += r["watchdog_overflows"]
        self.spiral_searches += r["spiral_searches"]
        self.max_cross_track_m = max(self.max_cross_track_m, r["max_cross_track_m"])
        self.wall_collisions += r["wall_collisions"]
        if r["delivered"]:
            self.times.append(r["time_s"])
            if r["time_ratio"] is not None:
                self.ratios.append(r["time_ratio"])

    @property
    def rate(self) -> float:
        return self.delivered / self.missions if self.missions else 0.0

    @property
    def mean_ratio(self) -> Optional[float]:
        return sum(self.ratios) / len(self.ratios) if self.ratios else None

    @property
    def mean_time(self) -> Optional[float]:
        return sum(self.times) / len(self.times) if self.times else None


def stats_by(rows: Sequence[dict], key) -> Dict[str, ConditionStats]:
    out: Dict[str, ConditionStats] = {}
    for r in rows:
        k = key(r)
        out.setdefault(k, ConditionStats(k)).add(r)
    return out


def paired_time_ratio(rows: Sequence[dict], condition: str, baseline: str = "clean") -> Optional[float]:
    """Mean time under `condition` over mean time clean, on the missions delivered under both."""
    base = {(r["map"], r["mission"]): r for r in rows if r["condition"] == baseline and r["delivered"]}
    pairs = [(r["time_s"], base[(r["map"], r["mission"])]["time_s"]) for r in rows
             if r["condition"] == condition and r["delivered"] and (r["map"], r["mission"]) in base]
    if not pairs:
        return None
    return sum(a for a, _ in pairs) / sum(b for _, b in pairs)


@dataclass(frozen=True)
class Target:
    name: str
    shown: str
    target: str
    ok: Optional[bool]     # None: the condition was not run

    def line(self) -> str:
        verdict = "not run" if self.ok is None else ("ok" if self.ok else "MISS")
        return f"{self.name}: {self.shown} (target {self.target}) {verdict}"


def targets(rows: Sequence[dict]) -> List[Target]:
    """Issue 13's targets, each with the figure measured (per map for the clean ones)."""
    out: List[Target] = []
    by = stats_by(rows, lambda r: f"{r['map']}/{r['condition']}")
    for key in sorted(k for k in by if k.endswith("/clean")):
        s = by[key]
        out += [Target(f"{key} delivered", f"{s.delivered}/{s.missions}", "100 %", s.delivered == s.missions),
                Target(f"{key} watchdog_overflows", str(s.watchdog_overflows), "0", s.watchdog_overflows == 0),
                Target(f"{key} spiral_searches", str(s.spiral_searches), "0", s.spiral_searches == 0),
                Target(f"{key} max_cross_track_m", f"{s.max_cross_track_m:.3f}", "<= 0.050", s.max_cross_track_m <= 0.05),
                Target(f"{key} mean_time_ratio_to_bound", _fmt(s.mean_ratio), "<= 1.15",
                       s.mean_ratio is not None and s.mean_ratio <= 1.15)]
    cond = stats_by(rows, lambda r: r["condition"])
    for name, rate in ((NOISY, 0.995), (HARSH, 0.95)):
        s = cond.get(name)
        out.append(Target(f"{name} delivered", f"{100 * s.rate:.1f} %" if s else "-", f">= {100 * rate:g} %",
                          None if s is None else s.rate >= rate))
    s = cond.get(NOISY)
    ratio = paired_time_ratio(rows, NOISY)
    out += [Target(f"{NOISY} wrong_deliveries", str(s.wrong_deliveries) if s else "-", "0",
                   None if s is None else s.wrong_deliveries == 0),
            Target(f"{NOISY} mean time over clean", _fmt(ratio), "<= 1.30",
                   None if s is None or ratio is None else ratio <= 1.3)]
    h = cond.get(HARSH)
    if h is not None:
        lost = h.missions - h.delivered
        out.append(Target(f"{HARSH} undelivered missions reported failed", f"{h.failed_reported}/{lost}",
                          "all", h.failed_reported >= lost))
    g = cond.get("garbage_battery")
    out.append(Target("garbage_battery delivered", f"{g.delivered}/{g.missions}" if g else "-", "100 %",
                      None if g is None else g.delivered == g.missions))
    return out


def _fmt(x: Optional[float], f: str = "{:.3f}") -> str:
    return "-" if x is None else f.format(x)


def summary_text(rows: Sequence[dict], wall_s: float, args_line: str = "") -> str:
    total = ConditionStats("all")
    for r in rows:
        total.add(r)
    sim_s = sum(r["time_s"] for r in rows)
    head = [("missions", total.missions), ("delivered", total.delivered),
            ("wrong_deliveries", total.wrong_deliveries), ("failed_reported", total.failed_reported),
            ("watchdog_overflows", total.watchdog_overflows), ("spiral_searches", total.spiral_searches),
            ("max_cross_track_m", f"{total.max_cross_track_m:.3f}"),
            ("mean_time_ratio_to_bound", _fmt(total.mean_ratio)), ("sim_s", f"{sim_s:.1f}"),
            ("wall_s", f"{wall_s:.1f}")]
    lines = [f"{k}: {v}" for k, v in head]
    lines += ["", "# Trials", ""]
    if args_line:
        lines += [f"Run: `{args_line}`", ""]
    lines += ["## Per condition", "",
              "| map | condition | missions | delivered | rate | wrong | failed reported | watchdog | spirals "
              "| max xtrack m | wall hits | mean time s | time / bound |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    by = stats_by(rows, lambda r: f"{r['map']}\t{r['condition']}")
    order = _condition_order(rows)
    for key in sorted(by, key=lambda k: (k.split("\t")[0], order.get(k.split("\t")[1], 99))):
        s = by[key]
        m, c = key.split("\t")
        lines.append(f"| {m} | {c} | {s.missions} | {s.delivered} | {100 * s.rate:.1f} % | {s.wrong_deliveries} "
                     f"| {s.failed_reported} | {s.watchdog_overflows} | {s.spiral_searches} "
                     f"| {s.max_cross_track_m:.3f} | {s.wall_collisions} | {_fmt(s.mean_time, '{:.1f}')} "
                     f"| {_fmt(s.mean_ratio)} |")
    lines += ["", "## Targets (issue 13)", ""]
    lines += [f"- {t.line()}" for t in targets(rows)]
    failed = [r for r in rows if not r["delivered"]]
    if failed:
        lines += ["", "## Missions not delivered", ""]
        lines += [f"- {r['map']} {r['condition']} mission {r['mission']} (seed {r['seed']}): {r['start']} -> "
                  f"{r['sender']} -> {r['receiver']}, dock {r['dock']}: {r['story'] or 'no milestone'}; {r['reason']}"
                  for r in failed[:50]]
        if len(failed) > 50:
            lines.append(f"- ... and {len(failed) - 50} more (results.jsonl)")
    return "\n".join(lines) + "\n"


def _condition_order(rows: Sequence[dict]) -> Dict[str, int]:
    order: Dict[str, int] = {}
    for r in rows:
        order.setdefault(r["condition"], len(order))
    return order


def write_rows(rows: Sequence[dict], out: Path) -> None:
    with open(out / "results.jsonl", "w") as f:
        for r in rows:
            f.write(json.dumps(r, sort_keys=True) + "\n")
    with open(out / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["map"])
        w.writeheader()
        w.writerows(rows)


def grid(rows: Sequence[dict]) -> Tuple[List[float], List[float], List[List[Optional[float]]]]:
    """(flicker levels, missed-QR levels, success rate [flicker][qr]) over the grid conditions."""
    cells: Dict[Tuple[float, float], ConditionStats] = {}
    levels = {}
    for r in rows:
        c = r["condition"]
        if c == "clean":
            f, q = 0.0, 0.0
        elif c.startswith("flicker"):
            f_text, q_text = c[len("flicker"):].split("_qr")
            f, q = float(f_text), float(q_text)
        else:
            continue
        levels[(f, q)] = True
        cells.setdefault((f, q), ConditionStats(c)).add(r)
    fs = sorted({f for f, _ in levels})
    qs = sorted({q for _, q in levels})
    rates = [[cells[(f, q)].rate if (f, q) in cells else None for q in qs] for f in fs]
    return fs, qs, rates


def heatmap(rows: Sequence[dict], path: Path) -> bool:
    """Success rate over line flicker x missed QR frames as a PNG; False when no grid cell was run."""
    fs, qs, rates = grid(rows)
    if not fs:
        return False
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    data = np.array([[math.nan if v is None else 100.0 * v for v in row_] for row_ in rates])
    fig, ax = plt.subplots(figsize=(1.6 + 1.1 * len(qs), 1.4 + 0.9 * len(fs)))
    im = ax.imshow(data, cmap="RdYlGn", vmin=max(0.0, np.nanmin(data) - 5), vmax=100.0, origin="lower")
    ax.set_xticks(range(len(qs)), [f"{q:g}" for q in qs])
    ax.set_yticks(range(len(fs)), [f"{f:g}" for f in fs])
    ax.set_xlabel("missed QR frames (probability)")
    ax.set_ylabel("line flicker (probability)")
    for i in range(len(fs)):
        for j in range(len(qs)):
            if not math.isnan(data[i, j]):
                ax.text(j, i, f"{data[i, j]:.1f}", ha="center", va="center", fontsize=9)
    ax.set_title("missions delivered (%)")
    fig.colorbar(im, ax=ax, fraction=0.046)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True
