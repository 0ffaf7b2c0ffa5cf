"""Issue 15's fault test on the simulator: three robots (launch/fleet_sim.launch, traffic manager on)
serve requests through the dispatcher while the dispatcher and a busy robot's reasoner are killed
(kill -9) at seeded points and respawned by roslaunch; every request is delivered exactly once.

This is the slice `make test` runs (6 requests); the full run, 30 requests, is
`make demo FLEET=3 REQUESTS=30 CHAOS=1` (the same code, scripts/demo.py --chaos)."""
import re
import subprocess
import sys
from pathlib import Path

import pytest

from mailbot_perception.maps import load_map
from mailbot_service.model import State
from mailbot_service.store import RequestStore

REPO = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.timeout(1500)


def test_three_robots_deliver_every_request_once_through_a_dispatcher_kill_and_a_reasoner_kill(tmp_path):
    out = tmp_path / "run"
    # not the docks, where the robots start: an idle robot holds the post it stands on, and a request to
    # it would wait for that robot (seed 14 draws 12 distinct posts, so none waits on a parked robot)
    world = load_map(REPO / "maps" / "tunnels.yaml")
    posts = sorted(set(world.posts) - set(world.docks))
    res = subprocess.run([sys.executable, str(REPO / "scripts" / "demo.py"), "--robots", "3", "--requests", "6",
                          "--chaos", "1", "--seed", "14", "--rate-factor", "2", "--timeout", "1300", "--out", str(out),
                          "--posts", *posts],
                         capture_output=True, text=True, timeout=1450)
    lines = res.stdout.splitlines()
    assert res.returncode == 0, res.stdout[-4000:] + res.stderr[-2000:]
    assert lines[-1] == "requests delivered: 6/6"
    # both kills were made on live nodes, and roslaunch brought each back as a new process
    kills = [line for line in lines if line.startswith("kill -9 ")]
    assert len(kills) == 2 and all(re.search(r"respawned as pid \d+$", k) for k in kills), kills
    assert any(k.startswith("kill -9 /dispatcher ") for k in kills)
    assert any(re.match(r"kill -9 /mailbot[123]/reasoner ", k) for k in kills)
    # the store the dispatcher wrote (reloaded after its kill) agrees: each delivered once, no duplicate
    store = RequestStore(out / "requests.db")
    done = store.all()
    assert len(done) == 6 and all(r.state == State.DELIVERED for r in done), [(r.id, r.state) for r in done]
    assert len({r.requester for r in done}) == 6    # a request the dispatcher died answering was not sent twice
    for r in done:
        assert [t.state for t in r.history].count(State.DELIVERED) == 1, r.history
    store.close()
