"""The request store: every request and its history in one SQLite file, durable at each change.

WAL journal with synchronous=FULL: `add` and `save` return only once their transaction is on disk,
so the dispatcher, which writes first and acts after, never acts on a change a crash could undo.
`batch()` groups the changes of several events in one commit (one fsync): the disk's fsync rate,
not the number of changes, then bounds the throughput.
The schema is versioned (`PRAGMA user_version`). A file that is not this store (not SQLite, damaged,
another program's tables, a newer schema, unreadable) is refused with `StoreError` naming the file
and why; it is never replaced by an empty queue.
"""
from __future__ import annotations

import os
import sqlite3
import threading
from contextlib import contextmanager
from pathlib import Path
from typing import Dict, Iterable, Iterator, List, Optional, Sequence

from .model import Priority, Request, State, Transition

SCHEMA_VERSION = 1

_SCHEMA = """
CREATE TABLE requests (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    sender TEXT NOT NULL, receiver TEXT NOT NULL, requester TEXT NOT NULL,
    priority TEXT NOT NULL, created REAL NOT NULL, updated REAL NOT NULL, state TEXT NOT NULL,
    robot TEXT, attempts INTEGER NOT NULL DEFAULT 0, eta_pickup REAL, eta_delivery REAL,
    back_to_sender INTEGER NOT NULL DEFAULT 0
);
CREATE TABLE history (
    request_id INTEGER NOT NULL REFERENCES requests(id), seq INTEGER NOT NULL,
    at REAL NOT NULL, state TEXT NOT NULL, reason TEXT NOT NULL, robot TEXT,
    PRIMARY KEY (request_id, seq)
);
CREATE INDEX requests_open ON requests(state);
CREATE TABLE robots (
    name TEXT PRIMARY KEY, reasoner TEXT NOT NULL, seen REAL NOT NULL
);
"""
_COLUMNS = ("id", "sender", "receiver", "requester", "priority", "created", "updated", "state", "robot",
            "attempts", "eta_pickup", "eta_delivery", "back_to_sender")


class StoreError(Exception):
    """A database file the service cannot use; str() is `path: why`."""

    def __init__(self, path: str, why: str) -> None:
        self.path, self.why = path, why
        super().__init__(f"{path}: {why}")


class RequestStore:
    """The requests of one SQLite file. Thread-safe (one lock around the connection)."""

    def __init__(self, path) -> None:
        self.path = str(path)
        self._lock = threading.RLock()
        self._in_batch = False
        self._db = self._open()

    # -- opening ---------------------------------------------------------------------------------
    def _open(self) -> sqlite3.Connection:
        p = Path(self.path)
        if p.is_dir():
            raise StoreError(self.path, "is a directory, not a database file")
        if p.exists() and not os.access(p, os.R_OK | os.W_OK):
            raise StoreError(self.path, "cannot read and write it (permission denied); refusing to start without it")
        try:
            p.parent.mkdir(parents=True, exist_ok=True)
            db = sqlite3.connect(self.path, isolation_level=None, check_same_thread=False)
        except (OSError, sqlite3.Error) as exc:
            raise StoreError(self.path, f"cannot open: {exc}") from None
        try:
            self._check(db)
        except sqlite3.Error as exc:
            db.close()
            raise StoreError(self.path, f"not a usable SQLite database ({exc}); refusing to start "
                                        "(move the file away to start with an empty queue)") from None
        except StoreError:
            db.close()
            raise
        return db

    def _check(self, db: sqlite3.Connection) -> None:
        version = db.execute("PRAGMA user_version").fetchone()[0]   # reads the header: "not a database" here
        check = [r[0] for r in db.execute("PRAGMA quick_check")]
        if check != ["ok"]:
            raise StoreError(self.path, f"damaged database ({'; '.join(check[:3])}); refusing to start "
                                        "(restore it from a backup, or move it away to start with an empty queue)")
        tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type='table'")} - {"sqlite_sequence"}
        if version > SCHEMA_VERSION:
            raise StoreError(self.path, f"schema version {version} is newer than this dispatcher's ({SCHEMA_VERSION})")
        if version == 0:
            if tables:
                raise StoreError(self.path, f"not a mail request store (it has tables {', '.join(sorted(tables))} "
                                            "and no schema version)")
            mode = db.execute("PRAGMA journal_mode=WAL").fetchone()[0]
            # one transaction: a crash while creating leaves no half schema (executescript commits first)
            db.executescript(f"BEGIN IMMEDIATE;{_SCHEMA}PRAGMA user_version={SCHEMA_VERSION};COMMIT;")
        else:
            mode = db.execute("PRAGMA journal_mode=WAL").fetchone()[0]
            missing = {"requests", "history", "robots"} - tables
            if missing:
                raise StoreError(self.path, f"schema version {version} but table(s) {', '.join(sorted(missing))} missing")
            columns = [r[1] for r in db.execute("PRAGMA table_info(requests)")]
            if tuple(columns) != _COLUMNS:
                raise StoreError(self.path, f"table requests has columns {columns}, expected {list(_COLUMNS)}")
        if mode.lower() != "wal":
            raise StoreError(self.path, f"cannot use the WAL journal (journal_mode is {mode})")
        # FULL: in WAL mode NORMAL may lose the last commits on a power cut; a request must not be.
        db.execute("PRAGMA synchronous=FULL")
        db.execute("PRAGMA foreign_keys=ON")

    def close(self) -> None:
        with self._lock:
            self._db.close()

    # -- writing -----------------------------------------------------------------------------------
    def add(self, sender: str, receiver: str, requester: str, priority: Priority, now: float,
            reason: Optional[str] = None) -> Request:
        """A new queued request, committed; its id is the store's."""
        first = Transition(now, State.QUEUED, reason or f"requested by {requester}")
        with self._write():
            cur = self._db.execute(
                "INSERT INTO requests (sender, receiver, requester, priority, created, updated, state) "
                "VALUES (?, ?, ?, ?, ?, ?, ?)", (sender, receiver, requester, priority.value, now, now, State.QUEUED.value))
            rid = cur.lastrowid
            self._insert_history(rid, 0, [first])
        return Request(rid, sender, receiver, requester, priority, now, now, State.QUEUED, history=(first,))

    def save(self, request: Request) -> None:
        """Write the request's fields and the history entries the store does not have yet, committed."""
        with self._write():
            cur = self._db.execute(
                "UPDATE requests SET updated=?, state=?, robot=?, attempts=?, eta_pickup=?, eta_delivery=?, "
                "back_to_sender=? WHERE id=?",
                (request.updated, request.state.value, request.robot, request.attempts, request.eta_pickup,
                 request.eta_delivery, int(request.returning), request.id))
            if cur.rowcount != 1:
                raise KeyError(f"request {request.id} is not in {self.path}")
            stored = self._db.execute("SELECT COUNT(*) FROM history WHERE request_id=?", (request.id,)).fetchone()[0]
            self._insert_history(request.id, stored, request.history[stored:])

    def _insert_history(self, rid: int, first_seq: int, entries: Sequence[Transition]) -> None:
        self._db.executemany(
            "INSERT INTO history (request_id, seq, at, state, reason, robot) VALUES (?, ?, ?, ?, ?, ?)",
            [(rid, first_seq + i, t.at, t.state.value, t.reason, t.robot) for i, t in enumerate(entries)])

    @contextmanager
    def batch(self) -> Iterator[None]:
        """Group commit: every add/save inside is committed together, once, at the end (none on an error).

        What a caller does with a change must wait for the end of the batch: that is when it is on disk."""
        with self._lock:
            if self._in_batch:
                raise RuntimeError("store batches do not nest")
            self._db.execute("BEGIN IMMEDIATE")
            self._in_batch = True
            try:
                yield
            except BaseException:
                self._db.execute("ROLLBACK")
                raise
            else:
                self._commit()
            finally:
                self._in_batch = False

    @contextmanager
    def _write(self) -> Iterator[None]:
        with self._lock:
            if self._in_batch:
                yield
                return
            self._db.execute("BEGIN IMMEDIATE")
            try:
                yield
            except BaseException:
                self._db.execute("ROLLBACK")
                raise
            self._commit()

    def _commit(self) -> None:
        try:
            self._db.execute("COMMIT")
        except sqlite3.Error:
            if self._db.in_transaction:
                self._db.execute("ROLLBACK")
            raise

    def set_reasoner(self, robot: str, uri: str, now: float) -> None:
        """Where the robot's reasoner process answers (its XML-RPC URI), committed."""
        with self._write():
            self._db.execute("INSERT INTO robots (name, reasoner, seen) VALUES (?, ?, ?) "
                             "ON CONFLICT(name) DO UPDATE SET reasoner=excluded.reasoner, seen=excluded.seen",
                             (robot, uri, now))

    def reasoners(self) -> Dict[str, str]:
        with self._lock:
            return dict(self._db.execute("SELECT name, reasoner FROM robots").fetchall())

    # -- reading -----------------------------------------------------------------------------------
    def get(self, rid: int) -> Optional[Request]:
        found = self._load("WHERE id=?", (rid,))
        return found[0] if found else None

    def all(self, states: Iterable[State] = ()) -> List[Request]:
        """Requests in these states (all when none is given), oldest first."""
        states = [s.value for s in states]
        if not states:
            return self._load("", ())
        return self._load(f"WHERE state IN ({', '.join('?' * len(states))})", tuple(states))

    def _load(self, where: str, args: tuple) -> List[Request]:
        with self._lock:
            rows = self._db.execute(f"SELECT {', '.join(_COLUMNS)} FROM requests {where} ORDER BY id", args).fetchall()
            ids = [r[0] for r in rows]
            history: Dict[int, List[Transition]] = {i: [] for i in ids}
            hist_where = "" if not where else f"WHERE request_id IN (SELECT id FROM requests {where})"
            for rid, at, state, reason, robot in self._db.execute(
                    f"SELECT request_id, at, state, reason, robot FROM history {hist_where} ORDER BY request_id, seq", args):
                if rid in history:
                    history[rid].append(Transition(at, State(state), reason, robot))
        return [_request(r, history[r[0]]) for r in rows]


def _request(row, history: List[Transition]) -> Request:
    (rid, sender, receiver, requester, priority, created, updated, state, robot, attempts, eta_pickup,
     eta_delivery, returning) = row
    return Request(rid, sender, receiver, requester, Priority(priority), created, updated, State(state), robot,
                   attempts, eta_pickup, eta_delivery, bool(returning), tuple(history))
