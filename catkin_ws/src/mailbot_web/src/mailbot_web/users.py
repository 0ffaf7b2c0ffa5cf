"""Who may use the web app: users with a role, their argon2 password hashes, sessions and API tokens.

One SQLite file (by default beside the dispatcher's store). Session ids and API tokens are random
secrets handed to the client once; the file keeps only their SHA-256, so a copy of it logs nobody in.
"""
from __future__ import annotations

import enum
import hashlib
import re
import secrets
import sqlite3
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, List, Optional

from argon2 import PasswordHasher
from argon2.exceptions import InvalidHashError, VerificationError

SCHEMA_VERSION = 1
SESSION_S = 12 * 3600.0
NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}")


class Role(str, enum.Enum):
    STAFF = "staff"
    OPERATOR = "operator"


class UserError(ValueError):
    """A user that cannot be added (bad name, unknown role, taken name, short password)."""


@dataclass(frozen=True)
class User:
    name: str
    role: Role

    @property
    def operator(self) -> bool:
        return self.role is Role.OPERATOR


@dataclass(frozen=True)
class Session:
    user: User
    csrf: str          # the token every state-changing form and call of this session must carry
    expires: float


def _digest(secret: str) -> str:
    return hashlib.sha256(secret.encode()).hexdigest()


def parse_role(text: str) -> Role:
    try:
        return Role(text)
    except ValueError:
        raise UserError(f"role must be one of {', '.join(r.value for r in Role)}, not {text!r}") from None


class UserStore:
    """The users file. Thread-safe: the web server answers from a pool of threads."""

    def __init__(self, path, clock: Callable[[], float] = time.time) -> None:
        self.path = str(path)
        self.clock = clock
        self._hasher = PasswordHasher()
        self._lock = threading.Lock()
        Path(self.path).parent.mkdir(parents=True, exist_ok=True)
        try:
            self._db = sqlite3.connect(self.path, check_same_thread=False, isolation_level=None)
            self._db.execute("PRAGMA journal_mode=WAL")
            self._create()
        except sqlite3.DatabaseError as err:
            raise UserError(f"{self.path}: not a usable users database ({err})") from None

    def _create(self) -> None:
        db = self._db
        version = db.execute("PRAGMA user_version").fetchone()[0]
        if version > SCHEMA_VERSION:
            raise UserError(f"{self.path}: schema {version} is newer than this program's ({SCHEMA_VERSION})")
        db.executescript("""
            CREATE TABLE IF NOT EXISTS users (name TEXT PRIMARY KEY, role TEXT NOT NULL, hash TEXT NOT NULL,
                                              created REAL NOT NULL);
            CREATE TABLE IF NOT EXISTS sessions (id_hash TEXT PRIMARY KEY, name TEXT NOT NULL REFERENCES users(name),
                                                 csrf TEXT NOT NULL, expires REAL NOT NULL);
            CREATE TABLE IF NOT EXISTS tokens (token_hash TEXT PRIMARY KEY, name TEXT NOT NULL REFERENCES users(name),
                                               label TEXT NOT NULL, created REAL NOT NULL);
            CREATE TABLE IF NOT EXISTS notes (request INTEGER PRIMARY KEY, name TEXT NOT NULL, note TEXT NOT NULL);
        """)
        db.execute(f"PRAGMA user_version={SCHEMA_VERSION}")

    def close(self) -> None:
        with self._lock:
            self._db.close()

    # -- users ---------------------------------------------------------------------------------------
    def add_user(self, name: str, role: Role, password: str) -> User:
        if not NAME.fullmatch(name):
            raise UserError(f"user name {name!r}: letters, digits, '_', '.', '-' (at most 64), starting with a letter or digit")
        if len(password) < 8:
            raise UserError("the password must have at least 8 characters")
        hashed = self._hasher.hash(password)
        with self._lock:
            try:
                self._db.execute("INSERT INTO users VALUES (?, ?, ?, ?)", (name, role.value, hashed, self.clock()))
            except sqlite3.IntegrityError:
                raise UserError(f"user {name!r} exists already") from None
        return User(name, role)

    def set_password(self, name: str, password: str) -> None:
        if len(password) < 8:
            raise UserError("the password must have at least 8 characters")
        with self._lock:
            done = self._db.execute("UPDATE users SET hash=? WHERE name=?", (self._hasher.hash(password), name))
        if done.rowcount == 0:
            raise UserError(f"no user {name!r}")

    def user(self, name: str) -> Optional[User]:
        with self._lock:
            row = self._db.execute("SELECT name, role FROM users WHERE name=?", (name,)).fetchone()
        return User(row[0], Role(row[1])) if row else None

    def users(self) -> List[User]:
        with self._lock:
            rows = self._db.execute("SELECT name, role FROM users ORDER BY name").fetchall()
        return [User(n, Role(r)) for n, r in rows]

    def check_password(self, name: str, password: str) -> Optional[User]:
        with self._lock:
            row = self._db.execute("SELECT role, hash FROM users WHERE name=?", (name,)).fetchone()
        if row is None:
            # as slow as a wrong password, so a login's time does not tell which names exist
            self._hasher.hash(password)
            return None
        try:
            self._hasher.verify(row[1], password)
        except (VerificationError, InvalidHashError):
            return None
        return User(name, Role(row[0]))

    # -- sessions --------------------------------------------------------------------------------------
    def open_session(self, user: User) -> str:
        """A new session for `user`: its id, for the cookie (the file keeps only its hash)."""
        sid = secrets.token_urlsafe(32)
        with self._lock:
            now = self.clock()
            self._db.execute("DELETE FROM sessions WHERE expires < ?", (now,))
            self._db.execute("INSERT INTO sessions VALUES (?, ?, ?, ?)",
                             (_digest(sid), user.name, secrets.token_urlsafe(32), now + SESSION_S))
        return sid

    def session(self, sid: str) -> Optional[Session]:
        with self._lock:
            row = self._db.execute(
                "SELECT u.name, u.role, s.csrf, s.expires FROM sessions s JOIN users u ON u.name = s.name "
                "WHERE s.id_hash=?", (_digest(sid),)).fetchone()
        if row is None or row[3] < self.clock():
            return None
        return Session(User(row[0], Role(row[1])), row[2], row[3])

    def close_session(self, sid: str) -> None:
        with self._lock:
            self._db.execute("DELETE FROM sessions WHERE id_hash=?", (_digest(sid),))

    # -- API tokens ------------------------------------------------------------------------------------
    def new_token(self, name: str, label: str = "") -> str:
        if self.user(name) is None:
            raise UserError(f"no user {name!r}")
        token = "mbt_" + secrets.token_urlsafe(32)
        with self._lock:
            self._db.execute("INSERT INTO tokens VALUES (?, ?, ?, ?)", (_digest(token), name, label, self.clock()))
        return token

    def token_user(self, token: str) -> Optional[User]:
        with self._lock:
            row = self._db.execute("SELECT u.name, u.role FROM tokens t JOIN users u ON u.name = t.name "
                                   "WHERE t.token_hash=?", (_digest(token),)).fetchone()
        return User(row[0], Role(row[1])) if row else None

    # -- the staff's notes on their requests (the dispatcher keeps none) -----------------------------
    def set_note(self, request: int, name: str, note: str) -> None:
        with self._lock:
            self._db.execute("INSERT OR REPLACE INTO notes VALUES (?, ?, ?)", (request, name, note))

    def notes(self) -> dict:
        with self._lock:
            return {r: n for r, n in self._db.execute("SELECT request, note FROM notes")}
