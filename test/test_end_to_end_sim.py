"""End to end on the simulator: the whole graph of sim.launch, a user's missions, delivered.

Each test runs real nodes only (mailbot_sim with its virtual Create 2 on a pty, create_driver,
sensor_node decoding the rendered QR frames, navigator, action_translator, the reasoner running
asl/mailbot.asl) under a master the test session owns, sped up by the simulator's rate factor.
"""
import subprocess
import sys
import xmlrpc.client
from pathlib import Path

import pytest

from mailbot_report.report import parse_key_values
from mailbot_sim.mission import MissionSpec, run

REPO = Path(__file__).resolve().parents[1]


def milestones(result):
    return [(m.what, m.args) for m in result.summary.milestones]


# A whole mission is minutes of wall time on a loaded 2-core machine; each test has its own wall
# timeout (MissionSpec.wall_timeout) below pytest's, so a stuck mission fails with its progress.
pytestmark = pytest.mark.timeout(900)


def run_on_session_master(ros_master, rospy_node, **spec):
    spec.setdefault("wall_timeout", 400.0)
    master = xmlrpc.client.ServerProxy(ros_master.uri)
    assert not master.hasParam("/t", "/use_sim_time")[2]
    before = set(master.getParamNames("/t")[2])
    result = run(MissionSpec(**spec), emit=lambda line: None, master_uri=ros_master.uri)
    # sim.launch set /use_sim_time; left behind, every node a later test starts would wait for /clock.
    assert not master.hasParam("/t", "/use_sim_time")[2]
    # and the nodes' params (a navigator started later would resume this run's ~resume destination)
    assert set(master.getParamNames("/t")[2]) == before
    assert result.delivered, (f"not delivered: {result.reason}; last progress: {result.lines[-8:]}; "
                              f"launch log: {result.launch_log}")
    return result


def test_make_demo_runs_figure_6_and_its_summary_says_delivered(tmp_path):
    # The paper's Figure 6: collect at post1, battery low on the way, dock at post5, charge, resume,
    # deliver at post4. Run exactly as `make demo` runs it (its own master, its own bag and report).
    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, str(REPO / "scripts" / "demo.py"), "--out", str(out)],
                          capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    text = proc.stdout
    assert "result:        DELIVERED" in text
    story = ["got the mail at post1", "battery low: going to dock at post5", "docked at post5: charging",
             "charging:", "undocked: battery charged", "resuming the mission", "delivered to post4"]
    positions = [text.find(s) for s in story]
    assert all(p >= 0 for p in positions) and positions == sorted(positions), text[-4000:]
    assert (out / "mission.bag").stat().st_size > 100_000
    summary = parse_key_values((out / "report" / "summary.md").read_text())
    # the keys must be there: a summary that lost them would pass any "not in" check
    assert summary["delivered"] == "true", summary
    assert int(summary["battery_lows"]) >= 1, summary     # Figure 6's story has its battery low
    assert int(summary["deliveries"]) == 1 and int(summary["missions_complete"]) == 1, summary
    assert (out / "report" / "fig9_plan_usage.png").stat().st_size > 1000
    # the bag's reasoningPerformance says, for every cycle, what it took and how long that had waited
    kv = summary
    assert kv["cycles_without_perception_fields"] == "0" and int(kv["cycles"]) > 100
    # a cycle waits for a new message, but for the keep-up cycles (events still queued: no perception)
    assert int(kv["perception_messages_per_cycle_p50"]) >= 1
    assert 0.0 < float(kv["perception_messages_per_cycle_mean"]) <= int(kv["perception_messages_per_cycle_max"])
    assert 0.0 <= float(kv["oldest_perception_age_ms_p50"]) <= float(kv["oldest_perception_age_ms_max"])


def test_two_missions_in_sequence_deliver_with_no_battery_event(ros_master, rospy_node):
    # from post2: the first mission goes to collect at post1; the second collects where it stands
    r = run_on_session_master(ros_master, rospy_node, battery=0.9, start="post2",
                              missions=(("post1", "post4"), ("post4", "post1")))
    assert r.completed == 2
    assert r.summary.distance_m > 4.5 + 3.0   # post2 -> post1 -> post2 -> post3 -> post4 (6 m), then back (4.5 m)
    assert r.summary.battery_lows == 0
    assert milestones(r) == [("gotMail", ("post1",)), ("delivered", ("post4",)), ("missionComplete", ("post1", "post4")),
                             ("gotMail", ("post4",)), ("delivered", ("post1",)), ("missionComplete", ("post4", "post1"))]


def test_a_mission_between_far_posts_of_the_tunnel_network(ros_master, rospy_node):
    r = run_on_session_master(ros_master, rospy_node, map=REPO / "maps" / "tunnels.yaml", dock="t24",
                              start="t02", missions=(("t02", "t44"),), battery=0.95, sim_timeout=900,
                              rate_factor=4.0)
    turns = {k: n for k, n in r.summary.actions_by_kind.items() if k.startswith("turn")}
    assert sum(turns.values()) >= 1   # t02 -> t44 cannot be done without turning


def test_with_line_flicker_and_missed_qr_frames_the_mission_still_delivers_once(ros_master, rospy_node):
    # Spiral searches are no longer asserted: since the line sensor's majority filter this noise
    # rarely loses the line (the trials count searches; the goal is none).
    r = run_on_session_master(ros_master, rospy_node, battery=0.9, start="post1", line_flicker=0.005,
                              qr_miss=0.2, seed=3, sim_timeout=600)
    assert r.summary.deliveries == 1 and r.summary.missions_complete == 1, r.lines[-10:]
