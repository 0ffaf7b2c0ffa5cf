"""`scripts/trials.py` (what `make trials` runs), on a small seeded slice: its files, and the same rows
whether the missions run in one process or spread over several."""
import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

from mailbot_perception.maps import load_map
from mailbot_report.report import parse_key_values
from mailbot_sim import trials
from mailbot_sim.route_bound import DOCK_MANOEUVRE_S, Midway, locate, mission_bound, route_posts, route_seconds

REPO = Path(__file__).resolve().parents[1]
ANALOGUE = REPO / "maps" / "analogue.yaml"
KEYS = ["missions", "delivered", "wrong_deliveries", "failed_reported", "watchdog_overflows", "spiral_searches",
        "max_cross_track_m", "mean_time_ratio_to_bound", "sim_s", "wall_s"]

pytestmark = pytest.mark.timeout(600)


def run_trials(out, jobs):
    proc = subprocess.run([sys.executable, str(REPO / "scripts" / "trials.py"), "--map", str(ANALOGUE),
                           "--missions", "2", "--seed", "7", "--flicker", "0", "0.01", "--missed-qr", "0",
                           "--faults", "start_off", "--jobs", str(jobs), "--out", str(out)],
                          capture_output=True, text=True, timeout=500)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return proc.stdout


def rows_of(out):
    return [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]


def test_a_seeded_slice_writes_its_summary_rows_and_heatmap_the_same_over_one_or_two_jobs(tmp_path):
    stdout = run_trials(tmp_path / "one", jobs=1)
    out = tmp_path / "one"
    assert stdout.count("] analogue ") == 6           # progress: one line per mission (3 conditions x 2)
    text = (out / "summary.md").read_text()
    assert [line.split(":")[0] for line in text.splitlines()[:len(KEYS)]] == KEYS
    kv = parse_key_values(text)
    rows = rows_of(out)
    assert int(kv["missions"]) == len(rows) == 6
    assert int(kv["delivered"]) == sum(r["delivered"] for r in rows)
    assert int(kv["spiral_searches"]) == sum(r["spiral_searches"] for r in rows)
    assert {r["condition"] for r in rows} == {"clean", "flicker0.01_qr0", "start_off"}
    for cond in ("clean", "flicker0.01_qr0", "start_off"):
        assert f"| analogue | {cond} | 2 |" in text
    assert "analogue/clean delivered:" in text and "(target 100 %)" in text
    with open(out / "results.csv") as f:
        assert len(list(csv.DictReader(f))) == 6
    assert (out / "heatmap.png").read_bytes()[:4] == b"\x89PNG"
    # the same missions under each condition: the pairs compare
    by = {}
    for r in rows:
        by.setdefault(r["mission"], set()).add((r["start"], r["sender"], r["receiver"], r["dock"], r["seed"]))
    assert all(len(v) == 1 for v in by.values())

    run_trials(tmp_path / "two", jobs=2)
    strip = lambda rs: [{k: v for k, v in r.items() if k != "wall_s"} for r in rs]  # noqa: E731
    assert strip(rows_of(tmp_path / "two")) == strip(rows)


def test_trials_refuses_a_noise_level_that_is_no_probability_and_an_unknown_fault(tmp_path):
    for args, message in ((["--flicker", "1.5"], "not a probability"), (["--faults", "gremlins"], "unknown fault")):
        proc = subprocess.run([sys.executable, str(REPO / "scripts" / "trials.py"), "--map", str(ANALOGUE),
                               "--out", str(tmp_path), *args], capture_output=True, text=True, timeout=60)
        assert proc.returncode == 2 and message in proc.stderr, proc.stderr


def test_the_route_bound_is_the_tape_at_forward_speed_plus_the_turns_and_the_dock():
    m = load_map(str(ANALOGUE))
    posts = route_posts(m, ["post1", "post2", "post3"])
    assert posts == ["post1", "post2", "post3"]
    straight = (m.edge("post1", "post2").length + m.edge("post2", "post3").length) / 0.2
    bend = route_seconds(m, posts) - straight
    assert bend >= 0.0
    # there and back again: the about-turn at the far end costs pi at the turn rate
    back = route_seconds(m, route_posts(m, ["post1", "post2", "post1"]))
    assert back == pytest.approx(2 * m.edge("post1", "post2").length / 0.2 + 3.14159265 / 0.6)
    assert mission_bound(m, ["post1", "post2"], charging_s=10.0, dockings=1) == pytest.approx(
        m.edge("post1", "post2").length / 0.2 + 10.0 + DOCK_MANOEUVRE_S)


def test_a_battery_low_between_posts_puts_the_way_from_there_to_the_dock_in_the_bound():
    import math
    m = load_map(str(ANALOGUE))
    quarter = (math.pi / 2) / 0.6
    # half way down post1 -> post2, dock post5: on to post2, left there, post3, left, post5
    on = mission_bound(m, ["post1", Midway("post1", "post2", 0.75), "post5"], charging_s=0.0, dockings=0)
    assert on == pytest.approx((0.75 + 0.75 + 1.5 + 1.5) / 0.2 + 2 * quarter)
    # 30 cm out of post2 toward post1, the dead end: an about-turn there and back is shorter
    back = mission_bound(m, ["post2", Midway("post2", "post1", 0.3), "post5"], charging_s=0.0, dockings=0)
    assert back == pytest.approx((0.3 + 0.3 + 1.5 + 1.5) / 0.2 + math.pi / 0.6 + 2 * quarter)
    # without it the bound went from post2 straight to the dock, as if the battery had run low there
    assert back > mission_bound(m, ["post2", "post5"], charging_s=0.0, dockings=0) + 0.6 / 0.2
    # a Midway that no post follows (the battery low again, the mission lost) adds nothing
    assert mission_bound(m, ["post2", "post5", Midway("post5", "post3", 0.3)], 0.0, 0) == pytest.approx(
        mission_bound(m, ["post2", "post5"], 0.0, 0))


def test_locate_finds_the_edge_and_the_way_the_robot_drives_it():
    import math
    m = load_map(str(ANALOGUE))
    down = locate(m, 0.01, 2.0, -math.pi / 2)
    assert (down.a, down.b) == ("post1", "post2") and down.s == pytest.approx(1.0)
    up = locate(m, -0.01, 2.0, math.pi / 2)
    assert (up.a, up.b) == ("post2", "post1") and up.s == pytest.approx(0.5)


def test_targets_say_miss_when_a_clean_mission_searched_for_its_line():
    row = dict(map="analogue", condition="clean", mission=0, delivered=True, wrong_delivery=False,
               failed_reported=0, watchdog_overflows=0, spiral_searches=0, max_cross_track_m=0.01,
               wall_collisions=0, time_s=50.0, time_ratio=1.05)
    ok = {t.name: t.ok for t in trials.targets([row])}
    assert ok["analogue/clean spiral_searches"] is True and ok[f"{trials.NOISY} delivered"] is None
    bad = {t.name: t.ok for t in trials.targets([dict(row, spiral_searches=2)])}
    assert bad["analogue/clean spiral_searches"] is False
