"""The request store on a real SQLite file: durable, versioned, and refusing files it cannot use."""
import os
import signal
import sqlite3
import shutil
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

import pytest

from mailbot_service.model import Priority, State
from mailbot_service.store import SCHEMA_VERSION, RequestStore, StoreError


@pytest.fixture
def db(tmp_path):
    return tmp_path / "requests.db"


def test_added_request_is_read_back_after_reopening(db):
    store = RequestStore(db)
    r = store.add("post1", "post4", "alice", Priority.URGENT, 100.0)
    store.close()
    again = RequestStore(db).get(r.id)
    assert again == r
    assert again.history == r.history
    assert (again.state, again.priority, again.requester) == (State.QUEUED, Priority.URGENT, "alice")
    assert [t.reason for t in again.history] == ["requested by alice"]


def test_state_changes_keep_their_history_in_order(db):
    store = RequestStore(db)
    r = store.add("post1", "post4", "bob", Priority.NORMAL, 1.0)
    r = r.moved(State.ASSIGNED, "assigned to mailbot1", 2.0, robot="mailbot1", attempts=1)
    store.save(r)
    r = r.moved(State.COLLECTING, "took it", 3.0)
    r = r.moved(State.CARRYING, "collected", 4.0)   # two changes, one save: both entries are written
    store.save(r)
    got = RequestStore(db).get(r.id)
    assert [t.state for t in got.history] == [State.QUEUED, State.ASSIGNED, State.COLLECTING, State.CARRYING]
    assert [t.robot for t in got.history] == [None, "mailbot1", "mailbot1", "mailbot1"]
    assert (got.state, got.robot, got.attempts, got.updated) == (State.CARRYING, "mailbot1", 1, 4.0)


def test_all_filters_by_state_oldest_first(db):
    store = RequestStore(db)
    a = store.add("post1", "post2", "u", Priority.NORMAL, 1.0)
    b = store.add("post2", "post3", "u", Priority.NORMAL, 2.0)
    store.save(a.moved(State.CANCELLED, "by u", 3.0))
    assert [r.id for r in store.all([State.QUEUED])] == [b.id]
    assert [r.id for r in store.all()] == [a.id, b.id]
    assert store.all([State.CANCELLED])[0].history[-1].reason == "by u"


def test_file_is_wal_with_synchronous_full_and_versioned(db):
    store = RequestStore(db)
    assert store._db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert store._db.execute("PRAGMA synchronous").fetchone()[0] == 2   # FULL
    assert store._db.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION


def test_invalid_state_change_is_refused_and_nothing_written(db):
    store = RequestStore(db)
    r = store.add("post1", "post4", "u", Priority.NORMAL, 1.0)
    done = r.moved(State.CANCELLED, "by u", 2.0)
    store.save(done)
    with pytest.raises(ValueError, match="cancelled -> assigned is not a valid change"):
        done.moved(State.ASSIGNED, "too late", 3.0)
    assert store.get(r.id).state is State.CANCELLED


def test_garbage_file_is_refused_naming_the_file_and_kept(db):
    db.write_bytes(b"this is not a database, just some text " * 100)
    with pytest.raises(StoreError) as err:
        RequestStore(db)
    assert str(db) in str(err.value) and "not a usable SQLite database" in str(err.value)
    assert db.read_bytes().startswith(b"this is not a database")   # never replaced


def test_damaged_pages_are_refused(db):
    store = RequestStore(db)
    for i in range(300):
        store.add("post1", "post4", f"user{i}" * 20, Priority.NORMAL, float(i))
    store._db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    store.close()
    data = bytearray(db.read_bytes())
    page = 4096
    for at in range(2 * page + 16, len(data), page):   # scribble over every page after the schema's
        data[at:at + 200] = b"\xff" * 200
    db.write_bytes(bytes(data))
    with pytest.raises(StoreError) as err:
        RequestStore(db)
    assert str(db) in str(err.value)
    assert "damaged" in str(err.value) or "malformed" in str(err.value)


def test_other_programs_database_is_refused(db):
    con = sqlite3.connect(db)
    con.execute("CREATE TABLE photos (id INTEGER)")
    con.commit()
    con.close()
    with pytest.raises(StoreError, match="not a mail request store .*photos"):
        RequestStore(db)


def test_newer_schema_is_refused(db):
    RequestStore(db).close()
    con = sqlite3.connect(db)
    con.execute(f"PRAGMA user_version={SCHEMA_VERSION + 1}")
    con.commit()
    con.close()
    with pytest.raises(StoreError, match=f"schema version {SCHEMA_VERSION + 1} is newer"):
        RequestStore(db)


_OPEN = textwrap.dedent("""
    import sys
    from mailbot_service.store import RequestStore, StoreError
    try:
        RequestStore(sys.argv[1])
    except StoreError as err:
        sys.exit(f"refused: {err}")
""")


def test_unreadable_file_is_refused():
    # root reads any file: as root the dispatcher's open is tried by an unprivileged user instead
    where = Path(tempfile.mkdtemp())
    where.chmod(0o755)
    db = where / "requests.db"
    RequestStore(db).close()
    db.chmod(0)
    try:
        if os.geteuid() == 0:
            res = subprocess.run([sys.executable, "-c", _OPEN, str(db)], user="nobody", capture_output=True,
                                 text=True, timeout=60)
            assert res.returncode == 1 and "refused:" in res.stderr and "permission denied" in res.stderr, res.stderr
        else:
            with pytest.raises(StoreError, match="permission denied"):
                RequestStore(db)
    finally:
        shutil.rmtree(where)


def test_directory_is_refused(tmp_path):
    with pytest.raises(StoreError, match="is a directory"):
        RequestStore(tmp_path)


_WRITER = textwrap.dedent("""
    import sys
    from mailbot_service.model import Priority, State
    from mailbot_service.store import RequestStore
    store = RequestStore(sys.argv[1])
    i = 0
    while True:
        r = store.add("post1", "post4", "w", Priority.NORMAL, float(i))
        print("add", r.id, flush=True)
        r = r.moved(State.ASSIGNED, "to m1", float(i), robot="m1", attempts=1)
        store.save(r)
        print("save", r.id, flush=True)
        i += 1
""")


def test_kill_9_mid_writes_loses_nothing_committed(db):
    proc = subprocess.Popen([sys.executable, "-c", _WRITER, str(db)], stdout=subprocess.PIPE, text=True)
    acked = {}
    try:
        for line in proc.stdout:
            what, rid = line.split()
            acked[int(rid)] = what
            if len(acked) >= 200:
                break
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    store = RequestStore(db)   # the WAL is recovered on open
    stored = {r.id: r for r in store.all()}
    for rid, what in acked.items():
        assert rid in stored, f"request {rid} was committed, then lost"
        if what == "save":
            assert stored[rid].state is State.ASSIGNED
            assert [t.state for t in stored[rid].history] == [State.QUEUED, State.ASSIGNED]
    # whatever the kill interrupted is either all there or not there at all
    for r in stored.values():
        assert len(r.history) == (2 if r.state is State.ASSIGNED else 1)


def test_a_path_that_cannot_be_opened_is_refused_with_why(tmp_path):
    blocker = tmp_path / "not_a_dir"
    blocker.write_text("a file where the store's folder should be")
    with pytest.raises(StoreError) as err:
        RequestStore(blocker / "requests.db")
    assert str(blocker / "requests.db") in str(err.value) and "cannot open" in str(err.value)
    assert blocker.read_text() == "a file where the store's folder should be"
