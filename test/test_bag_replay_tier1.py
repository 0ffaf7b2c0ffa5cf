"""Tier 1 replay, no master: every golden bag's sensor messages through the pure cores, against what the nodes did.

What must match, and why exactly that much, is in test/bags/README.md; each failure message is the
readable difference (first differing message, its time, the messages around it).
"""
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bag_replay as br  # noqa: E402

BAGS = br.golden_bags()
SAMPLE = 0.05          # the sim's line-sensor period (20 Hz); sensor_node ticks at 10 Hz
FRAME_TIMEOUT = 0.5    # sensor_node's ~frame_timeout: a code stays "in view" this long after its frame
LAG = 0.05             # most a translator's output may lag its input in the bag (both stamped by the recorder)


def test_tier1_replay_imports_no_rospy():
    # Every core the replay drives is imported (an empty bag runs each derivation's imports), in a
    # fresh interpreter where rospy is importable: none of them may pull it in.
    code = textwrap.dedent(f"""
        import importlib.util, sys
        sys.path.insert(0, {str(Path(__file__).resolve().parent)!r})
        assert importlib.util.find_spec("rospy") is not None, "rospy must be importable for this check to mean anything"
        import bag_replay as br
        import test_bag_replay_tier1
        from pathlib import Path
        empty = br.Bag(Path("empty.bag"), 0.0, ())
        br.sensor_lines_derived(empty); br.decoded_codes(empty); br.post_points_derived([])
        br.battery_derived(empty); br.directions_derived(empty); br.commands_derived(empty)
        br.cycles_replayed([]); br.literals_of("line(center)", "line"); br.velocity_of("cmd_vel(+0.20,-0.50)")
        loaded = sorted(m for m in sys.modules if m == "rospy" or m.startswith("rospy."))
        print("rospy modules:", loaded)
        sys.exit(1 if loaded else 0)
    """)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "rospy modules: []" in r.stdout


def test_there_are_golden_bags():
    assert len(BAGS) >= 2, f"expected the golden bags in {br.BAG_DIR} (make bags)"


@pytest.fixture(scope="module", params=BAGS, ids=[b.stem for b in BAGS])
def bag(request):
    return br.read_bag(request.param)


@pytest.fixture(scope="module")
def codes(bag):
    return br.decoded_codes(bag)


def _fail_if(failures):
    assert not failures, "\n\n".join(failures)


def test_bag_is_small_and_holds_a_completed_mission(bag):
    assert bag.path.stat().st_size <= 5 * 1024 * 1024
    for topic in br.SENSOR_TOPICS + ("/perceptions", "/postPoint", "/actions", "/outbox", "/cmd_vel",
                                     "/reasoner/cycles"):
        assert bag.on(topic), f"{bag.path.name} has no {topic}"
    assert any("mailUpdate(missionComplete," in (br.mail_update(m.value) or "") for m in bag.on("/outbox")), \
        "the recorded mission did not complete"


def test_line_perceptions_are_the_raw_readings_interpreted(bag):
    recorded, derived = br.sensor_lines_recorded(bag), br.sensor_lines_derived(bag)
    assert recorded and derived
    # Each line(X) the sensor node published is the reading of the newest sample at its tick.
    # Until the recorder is connected to the raw topic too, the node's first outputs have no recorded input.
    first_input = derived[0].t
    bad = [b for b in br.unexplained(recorded, derived, window=2 * SAMPLE + 0.01)
           if float(b.split()[0][2:]) > first_input + 2 * SAMPLE + 0.01] \
        if derived else []
    assert not bad, f"{len(bad)} line perceptions no raw reading of the {2 * SAMPLE:.2f} s before explains: {bad[:5]}"
    # The distinct states in order: the same, except a state held for one sample, which a 10 Hz tick may miss.
    end = bag.messages[-1].t
    derived_runs = br.runs(derived, end)
    rec = [it.text for it in br.collapse(recorded)]
    # The node samples the 20 Hz raw readings at its own 10 Hz tick, with scheduling jitter: a state
    # that lasted less than two of its ticks may be missed; a longer one, or one never read, may not.
    assert br.missed_only_short_states(tuple(rec), tuple(derived_runs), shortest=2 * 2 * SAMPLE), \
        br.format_difference("line states (consecutive repeats collapsed)", br.collapse(recorded),
                             br.collapse(derived), bag.start, expected_name="sensor_node", actual_name="line_sensor core")


def test_post_points_are_the_decoded_frames_tracked(bag, codes):
    recorded = br.post_points_recorded(bag)
    derived = br.post_points_derived(codes)
    assert recorded and derived
    assert sum(1 for c in codes if c.text) > 0
    failures = []
    br.check("postPoint (consecutive repeats collapsed)", br.collapse(recorded), br.collapse(derived), bag.start,
             failures, expected_name="sensor_node", actual_name="qr_camera + post_tracker")
    first_frame = bag.on("/camera/image_raw")[0].t
    bad = [b for b in br.unexplained(recorded, derived, window=FRAME_TIMEOUT + 0.1)
           if float(b.split()[0][2:]) > first_frame + FRAME_TIMEOUT + 0.1]
    if bad:
        failures.append(f"{len(bad)} postPoint messages with no such frame in the {FRAME_TIMEOUT:g} s before: {bad[:5]}")
    _fail_if(failures)


def test_battery_perceptions_are_the_charge_readings_translated(bag):
    recorded, derived = br.battery_recorded(bag), br.battery_derived(bag)
    assert len(recorded) > 10
    e, a, _ = br.align_ends(recorded, derived, max_lag=LAG)
    _fail_if([d for d in [br.format_difference("battery perceptions (one per charge reading)", e, a, bag.start,
                                               expected_name="battery_translator", actual_name="battery core")] if d])


def test_navigator_answers_each_post_point_as_recorded(bag):
    recorded, derived = br.directions_recorded(bag), br.directions_derived(bag)
    assert any("arrived" in it.text for it in recorded)
    e, a, _ = br.align_ends(recorded, derived, max_lag=LAG)
    _fail_if([d for d in [br.format_difference("direction perceptions (one per postPoint)", e, a, bag.start,
                                               expected_name="navigator", actual_name="navigation core")] if d])


def test_reasoner_on_the_recorded_cycles_acts_and_speaks_as_recorded(bag):
    recorded = br.cycles_recorded(bag)
    assert any(c.mail for c in recorded), "no cycle took the mission from the inbox"
    replayed = br.cycles_replayed(recorded)
    failures = []
    br.check("reasoning cycles (actions and outbox of each)", [br.Item(c.t, c.outcome()) for c in recorded],
             [br.Item(c.t, c.outcome()) for c in replayed], bag.start, failures,
             expected_name="reasoner node", actual_name="savi + agentspeak", width=90)
    if failures:
        i = br.first_difference([br.Item(c.t, c.outcome()) for c in recorded],
                                [br.Item(c.t, c.outcome()) for c in replayed])
        if i is not None and i < len(recorded):
            failures.append(f"cycle {recorded[i].number} perceived {' '.join(recorded[i].percepts)}"
                            f"; mail {list(recorded[i].mail)}")
    # The cycles topic is the whole story: its actions and messages are exactly the topics'.
    br.check("actions topic vs the cycles' actions", br.actions_of(bag.on("/actions")),
             [br.Item(c.t, a) for c in recorded for a in c.actions], bag.start, failures,
             expected_name="actions", actual_name="cycles")
    br.check("outbox topic vs the cycles' messages", br.actions_of(bag.on("/outbox")),
             [br.Item(c.t, m) for c in recorded for m in c.sent], bag.start, failures,
             expected_name="outbox", actual_name="cycles", width=90)
    _fail_if(failures)


def test_action_translator_on_the_recorded_actions_commands_as_recorded(bag):
    recorded, derived = br.commands_recorded(bag), br.commands_derived(bag)
    assert any(it.text.startswith("setDestination") for it in recorded)
    failures = []
    recorded, derived = br.collapse(recorded), br.collapse(derived)
    br.check("cmd_vel/setDestination/dock/undock (consecutive repeats collapsed)", recorded,
             br.close_velocities(recorded, derived), bag.start, failures, expected_name="action_translator",
             actual_name="translation core")
    _fail_if(failures)
