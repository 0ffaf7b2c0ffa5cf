"""Group commit: the events queued together are committed once, and nothing goes out before that."""
import threading

import pytest

from mailbot_perception.maps import load_map, maps_dir
from mailbot_service.batching import Batcher
from mailbot_service.dispatch import Config, Dispatcher
from mailbot_service.model import Priority, ServiceError, State
from mailbot_service.store import RequestStore


@pytest.fixture
def setup(tmp_path):
    db = tmp_path / "r.db"
    store = RequestStore(db)
    d = Dispatcher(store, load_map(maps_dir() / "analogue.yaml"), ["mailbot1"], Config(), 0.0)
    delivered = []
    seen_on_disk = []

    def deliver(sends):
        # a second connection sees only committed data: what is sent must already be there
        other = RequestStore(db)
        seen_on_disk.append([r.state for r in other.all()])
        other.close()
        delivered.append(list(sends))

    return d, Batcher(store, deliver), delivered, seen_on_disk


def test_queued_events_are_one_commit_and_their_messages_follow_it(setup):
    d, batcher, delivered, seen_on_disk = setup
    jobs = [batcher.submit(lambda now: (None, d.robot_seen("mailbot1", now, post="post1", battery=1.0)))]
    jobs += [batcher.submit(lambda now, i=i: d.request("post1", "post4", f"u{i}", Priority.NORMAL, now))
             for i in range(5)]
    assert batcher.run_once(0.1) == 6
    assert batcher.batches == 1
    assert all(j.done.is_set() for j in jobs)
    first = jobs[1].wait()
    assert first.state is State.ASSIGNED
    assert [s.content for s in delivered[0] if s.performative == "achieve"] == ["collectAndDeliverMail(post1,post4)"]
    assert seen_on_disk[0].count(State.ASSIGNED) == 1 and seen_on_disk[0].count(State.QUEUED) == 4


def test_a_refused_event_fails_alone(setup):
    d, batcher, _, _ = setup
    bad = batcher.submit(lambda now: d.request("post1", "nowhere", "u", Priority.NORMAL, now))
    good = batcher.submit(lambda now: d.request("post1", "post2", "u", Priority.NORMAL, now))
    batcher.run_once(0.1)
    with pytest.raises(ServiceError, match="'nowhere' is not a post"):
        bad.wait()
    assert good.wait().state is State.QUEUED
    assert [r.receiver for r in d.store.all()] == ["post2"]


def test_callers_in_other_threads_are_answered_after_the_commit(setup):
    d, batcher, _, _ = setup
    answers = []
    threads = [threading.Thread(target=lambda i=i: answers.append(
        batcher.call(lambda now: d.request("post2", "post3", f"u{i}", Priority.NORMAL, now), 10.0)))
        for i in range(8)]
    for t in threads:
        t.start()
    while len(answers) < 8:
        batcher.run_once(0.05)
    for t in threads:
        t.join()
    assert sorted(r.id for r in answers) == list(range(1, 9))
    assert batcher.events == 8 and batcher.batches <= 8
