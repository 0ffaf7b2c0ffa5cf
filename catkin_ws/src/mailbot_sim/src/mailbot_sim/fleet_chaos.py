"""Issue 15's faults on the simulated fleet: `kill -9` of the dispatcher and of one robot's reasoner
at seeded points of the run, both respawned by roslaunch.

The points are counts of request state changes seen (events, not wall-clock times: the machine is
shared and noisy). A reasoner is killed only while its robot holds a request (collecting or
carrying), or the kill would test nothing; it waits for such a robot when none is busy. No ROS here:
`run_fleet_demo` asks `due()` what to kill and reports back with `killed()` / `respawned()`.
"""
from __future__ import annotations

import random
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

DISPATCHER = "dispatcher"
REASONER = "reasoner"
BUSY = ("collecting", "carrying")


@dataclass
class Kill:
    target: str                     # DISPATCHER or REASONER
    after_changes: int              # due once this many request state changes were seen
    node: str = ""                  # the ROS node killed (/dispatcher, /mailbotK/reasoner)
    pid: int = 0                    # the process killed
    new_pid: int = 0                # its respawned successor, 0 until seen

    def line(self) -> str:
        back = f"respawned as pid {self.new_pid}" if self.new_pid else "NOT respawned"
        return f"kill -9 {self.node} (pid {self.pid}) after {self.after_changes} state changes: {back}"


@dataclass
class ChaosPlan:
    kills: List[Kill]
    rng: random.Random = field(repr=False, default_factory=random.Random)

    def due(self, changes: int, holding: Dict[str, str]) -> Optional[Kill]:
        """The next kill to make now, its `node` chosen, or None. `holding`: robot -> the state of
        the request it holds (robots holding none left out)."""
        kill = next((k for k in self.kills if not k.pid), None)
        if kill is None or changes < kill.after_changes:
            return None
        if kill.target == DISPATCHER:
            kill.node = "/dispatcher"
            return kill
        busy = sorted(robot for robot, state in holding.items() if state in BUSY)
        if not busy:
            return None
        kill.node = f"/{self.rng.choice(busy)}/reasoner"
        return kill

    @property
    def done(self) -> bool:
        """Every kill made and every killed node back."""
        return all(k.pid and k.new_pid for k in self.kills)

    def lines(self) -> List[str]:
        return [k.line() if k.pid else f"kill of the {k.target} after {k.after_changes} state changes: not made"
                for k in self.kills]


def chaos_plan(seed: int, requests: int, targets: Sequence[str] = (DISPATCHER, REASONER)) -> ChaosPlan:
    """One kill per target, at distinct seeded points spread over the run's first 80 % of state
    changes (each request goes queued, assigned, collecting, carrying, delivered: 5 changes), so
    each lands while requests are open."""
    rng = random.Random(seed)
    last = max(len(targets) + 2, int(5 * requests * 0.8))
    points = sorted(rng.sample(range(2, last), len(targets)))
    order = list(targets)
    rng.shuffle(order)
    return ChaosPlan([Kill(t, p) for t, p in zip(order, points)], rng)


__all__ = ["ChaosPlan", "DISPATCHER", "Kill", "REASONER", "chaos_plan"]
