"""The run archive: every run that is not a dry run, in an embedded SQLite database.

Default path: ``$FCP_ARCHIVE`` if set, else ``runs.sqlite`` in the platform's user data folder
(platformdirs ``user_data_dir("fcp")``: ``$XDG_DATA_HOME/fcp`` or ``~/.local/share/fcp`` on
Linux, ``~/Library/Application Support/fcp`` on macOS, ``%LOCALAPPDATA%\\fcp`` on Windows);
``--archive PATH`` overrides both.  The database is in WAL mode with a busy timeout, and each write
is one ``BEGIN IMMEDIATE`` transaction, so concurrent runs (several operators, CI jobs) serialise
their writes instead of corrupting the file.

A run's row goes through states that follow its run folder (engine/run/run_commit.py):

``pending``      written before the run folder is renamed into place; not a run yet
``committed``    the folder is in place: the run counts from here (shown by ``fcp history``)
``complete``     the folder is finalised (its TC stack under its final name)
``interrupted``  the process died or gave up before ``committed``; its folders were removed

Only ``committed`` and ``complete`` rows are runs.  Rows are small (at most :data:`ROW_LIMIT`
bytes): arrays of more than :data:`ARRAY_LIMIT` numbers are summarised (shape, range, SHA-256 of
their float64 bytes); report.json in the run folder keeps every value.

The schema carries its version in ``PRAGMA user_version``; :data:`MIGRATIONS` brings an archive
written by an earlier fcp up to date when it is opened (version 0 is fcp 0.1.0's, which had none).

Version 2 adds the approvals of procedures (engine/run/approvals.py): table ``approvals`` (one row per
``fcp approve``: the SHA-256 of every file of the approved content), ``approval_revocations`` (one
row per revoked approval), both append-only (triggers refuse UPDATE and DELETE: a revocation is
recorded, never an erasure), and the approval state of each run in ``runs``.
"""
from __future__ import annotations

import hashlib
import json
import os
import socket
import sqlite3
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, NamedTuple

from fcp.errors import ArchiveError

# numpy and canonical (numpy again) are imported where rows are written: `fcp history` and
# `fcp show` only read, and start faster without them

ARRAY_LIMIT = 64  # numbers; a longer array is summarised in the archive (report.json keeps it)
ROW_LIMIT = 16 * 1024  # bytes of the JSON columns of one row, after summarising
RUN_STATES = ("committed", "complete")  # the rows that are runs
EXECUTING = "executing"  # fcp execute under way (or killed: resumable); shown by history and show

# fcp 0.1.0's schema, exactly: every archive starts from it and is migrated up
SCHEMA_V0 = """
CREATE TABLE IF NOT EXISTS runs (
    run_id            INTEGER PRIMARY KEY AUTOINCREMENT,
    procedure_id      TEXT NOT NULL,
    procedure_version TEXT NOT NULL,
    procedure_sha256  TEXT NOT NULL,
    procedure_file    TEXT NOT NULL,
    mission           TEXT NOT NULL,
    phases            TEXT NOT NULL,
    parameters        TEXT NOT NULL,
    tm_files          TEXT NOT NULL,
    outputs           TEXT NOT NULL,
    checks            TEXT NOT NULL,
    waivers           TEXT NOT NULL,
    status            TEXT NOT NULL,
    exit_code         INTEGER NOT NULL,
    stack_sha256      TEXT,
    operator          TEXT,
    started_utc       TEXT NOT NULL,
    ended_utc         TEXT NOT NULL,
    output_dir        TEXT
);
CREATE INDEX IF NOT EXISTS runs_procedure ON runs (procedure_id, started_utc);
"""

_JSON_COLUMNS = ("phases", "parameters", "tm_files", "outputs", "checks", "waivers")
# what `fcp history` lists: no JSON column is read, let alone decoded
_LIST_COLUMNS = ("run_id", "started_utc", "procedure_id", "procedure_version", "status", "exit_code",
                 "operator", "stack_sha256", "approval_state", "approval_id", "approved_by")


def default_archive_path() -> Path:
    if os.environ.get("FCP_ARCHIVE"):
        return Path(os.environ["FCP_ARCHIVE"])
    import platformdirs

    return platformdirs.user_data_path("fcp", appauthor=False) / "runs.sqlite"


# -- summaries of large values ----------------------------------------------------------------------
def _count(value: Any) -> int:
    """Number of leaves of a nested list (its elements if it were an array)."""
    return sum(_count(v) for v in value) if isinstance(value, list) else 1


def summarise(value: Any) -> Any:
    """``value`` (plain JSON data) with every array of more than ARRAY_LIMIT elements replaced by
    ``{"summary", "shape", "min", "max", "sha256_float64"}`` (the form report.json uses for its own
    largest arrays), or by the SHA-256 of its canonical JSON when it is not numeric."""
    if isinstance(value, dict):
        return {k: summarise(v) for k, v in value.items()}
    if not isinstance(value, list):
        return value
    if _count(value) <= ARRAY_LIMIT:
        return value
    import numpy as np

    note = "summarised in the archive: report.json in the run folder has every value"
    try:
        array = np.asarray(value, dtype=np.float64)
    except (ValueError, TypeError):  # ragged, or not numbers (names, records)
        return {"summary": note, "elements": len(value),
                "sha256_json": hashlib.sha256(json.dumps(value, sort_keys=True).encode()).hexdigest()}
    finite = array[np.isfinite(array)]
    return {"summary": note, "shape": list(array.shape),
            "min": float(finite.min()) if finite.size else None, "max": float(finite.max()) if finite.size else None,
            "sha256_float64": hashlib.sha256(np.ascontiguousarray(array).tobytes()).hexdigest()}


def _bounded_columns(row: dict) -> dict:
    """The JSON columns of ``row`` as text, summarised, within ROW_LIMIT bytes: if the summaries are
    not enough (hundreds of outputs), the largest columns are replaced by a pointer to report.json."""
    from fcp.run import canonical

    texts = {key: json.dumps(summarise(canonical.plain(row[key], nonfinite="text")), sort_keys=True)
             for key in _JSON_COLUMNS}
    for key in ("outputs", "checks", "tm_files", "parameters", "waivers", "phases"):
        if sum(map(len, texts.values())) <= ROW_LIMIT:
            break
        text = texts[key]
        texts[key] = json.dumps({"summary": "too large for the archive: see report.json in the run folder",
                                 "bytes": len(text), "sha256_json": hashlib.sha256(text.encode()).hexdigest()})
    return texts


# -- migrations -------------------------------------------------------------------------------------
def _migrate_0_to_1(connection: sqlite3.Connection) -> None:
    """fcp 0.1.0 -> run states (pending rows while a run folder is committed), the owning process
    of a pending row, summarised arrays (rows <= 16 KB), an index for `history --procedure`."""
    for column in ("state TEXT NOT NULL DEFAULT 'complete'", "pid INTEGER", "host TEXT", "partial_dir TEXT"):
        connection.execute(f"ALTER TABLE runs ADD COLUMN {column}")
    connection.execute("CREATE INDEX IF NOT EXISTS runs_procedure_run ON runs (procedure_id, run_id)")
    connection.execute("CREATE INDEX IF NOT EXISTS runs_unfinished ON runs (state) WHERE state IN ('pending', 'committed')")
    rows = connection.execute(f"SELECT run_id, {', '.join(_JSON_COLUMNS)} FROM runs").fetchall()
    for run_id, *texts in rows:
        decoded = {key: json.loads(text) for key, text in zip(_JSON_COLUMNS, texts)}
        bounded = _bounded_columns(decoded)
        connection.execute(f"UPDATE runs SET {', '.join(f'{k} = ?' for k in _JSON_COLUMNS)} WHERE run_id = ?",
                           [bounded[k] for k in _JSON_COLUMNS] + [run_id])


# one statement per item: executescript() would COMMIT the migration's transaction
APPROVAL_TABLES = (
    """CREATE TABLE approvals (
        approval_id       INTEGER PRIMARY KEY AUTOINCREMENT,
        mission           TEXT NOT NULL,
        procedure_id      TEXT NOT NULL,
        procedure_version TEXT NOT NULL,
        procedure_file    TEXT NOT NULL,
        content_sha256    TEXT NOT NULL,
        files             TEXT NOT NULL,
        approved_by       TEXT NOT NULL,
        approved_utc      TEXT NOT NULL,
        comment           TEXT,
        fcp_version       TEXT)""",
    "CREATE INDEX approvals_procedure ON approvals (mission, procedure_id, approval_id)",
    """CREATE TABLE approval_revocations (
        approval_id  INTEGER PRIMARY KEY REFERENCES approvals (approval_id),
        revoked_by   TEXT NOT NULL,
        revoked_utc  TEXT NOT NULL,
        reason       TEXT NOT NULL)""",
    "CREATE TRIGGER approvals_never_updated BEFORE UPDATE ON approvals "
    "BEGIN SELECT RAISE(ABORT, 'approvals are never changed: revoke one and approve again'); END",
    "CREATE TRIGGER approvals_never_deleted BEFORE DELETE ON approvals "
    "BEGIN SELECT RAISE(ABORT, 'approvals are never deleted: revoke one instead'); END",
    "CREATE TRIGGER revocations_never_updated BEFORE UPDATE ON approval_revocations "
    "BEGIN SELECT RAISE(ABORT, 'revocations are never changed'); END",
    "CREATE TRIGGER revocations_never_deleted BEFORE DELETE ON approval_revocations "
    "BEGIN SELECT RAISE(ABORT, 'revocations are never deleted'); END",
)


def _migrate_1_to_2(connection: sqlite3.Connection) -> None:
    """Approvals of procedures (engine/run/approvals.py) and the approval state of every run: runs
    archived before have none (NULL: "not recorded"), as no approval was asked for then."""
    for statement in APPROVAL_TABLES:
        connection.execute(statement)
    # approval_state: approved | unapproved (run with --allow-unapproved); approval: the JSON record
    # of report.json; approval_id and approved_by stand alone so that `fcp history` decodes nothing
    for column in ("approval_state TEXT", "approval_id INTEGER", "approved_by TEXT", "approval TEXT"):
        connection.execute(f"ALTER TABLE runs ADD COLUMN {column}")


def _migrate_2_to_3(connection: sqlite3.Connection) -> None:
    """The as-run log of ``fcp execute``: one row per event (step shown, answer, release, verifier
    outcome, waiver, deviation, comment, contingency), each committed as it happens. The run's row
    stays in state ``executing`` until the execution ends (and can be resumed)."""
    connection.execute("""CREATE TABLE asrun (
        run_id   INTEGER NOT NULL REFERENCES runs (run_id),
        seq      INTEGER NOT NULL,
        utc      TEXT NOT NULL,
        kind     TEXT NOT NULL,
        step     TEXT,
        operator TEXT,
        obt      REAL,
        data     TEXT NOT NULL,
        PRIMARY KEY (run_id, seq)
    )""")


MIGRATIONS: list[Callable[[sqlite3.Connection], None]] = [_migrate_0_to_1, _migrate_1_to_2, _migrate_2_to_3]  # index i: version i -> i + 1
SCHEMA_VERSION = len(MIGRATIONS)


@dataclass(frozen=True)
class RunRow:
    run_id: int
    procedure_id: str
    procedure_version: str
    procedure_sha256: str
    procedure_file: str
    mission: str
    phases: list
    parameters: dict
    tm_files: list
    outputs: dict
    checks: list
    waivers: list
    status: str
    exit_code: int
    stack_sha256: str | None
    operator: str | None
    started_utc: str
    ended_utc: str
    output_dir: str | None
    state: str = "complete"
    pid: int | None = None
    host: str | None = None
    partial_dir: str | None = None
    approval_state: str | None = None
    """approved, unapproved (run with --allow-unapproved), or None: archived before approvals."""
    approval_id: int | None = None
    approved_by: str | None = None
    approval: dict | None = None
    """The approval record of report.json (engine/run/approvals.py), None before approvals."""


@dataclass(frozen=True)
class ApprovalRow:
    """One ``fcp approve``: who approved which exact content of a procedure, when; and its
    revocation, if any (never deleted)."""

    approval_id: int
    mission: str
    procedure_id: str
    procedure_version: str
    procedure_file: str
    content_sha256: str
    """SHA-256 of the list of files below (engine/run/approvals.py: content_manifest)."""
    files: list
    """Every file of the approved content: role, file name, SHA-256 (procedure, databases, sub-procedures)."""
    approved_by: str
    approved_utc: str
    comment: str | None
    fcp_version: str | None
    revoked_by: str | None = None
    revoked_utc: str | None = None
    revoke_reason: str | None = None

    @property
    def revoked(self) -> bool:
        return self.revoked_by is not None


class RunListing(NamedTuple):
    """One line of ``fcp history``: the list columns only."""

    run_id: int
    started_utc: str
    procedure_id: str
    procedure_version: str
    status: str
    exit_code: int
    operator: str | None
    stack_sha256: str | None
    approval_state: str | None
    approval_id: int | None
    approved_by: str | None


class RunArchive:
    busy_timeout_s = 30.0  # how long a write waits for another process's transaction

    def __init__(self, path: Path | str | None = None, explicit: bool = False):
        """``explicit``: the path was given by the user (--archive), so a missing file is an error
        when reading, rather than "no runs yet"."""
        self.path = Path(path) if path is not None else default_archive_path()
        self.explicit = explicit

    def _connect(self) -> sqlite3.Connection:
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            connection = sqlite3.connect(self.path, timeout=self.busy_timeout_s, isolation_level=None)
            connection.execute(f"PRAGMA busy_timeout={int(self.busy_timeout_s * 1000)}")
            connection.execute("PRAGMA journal_mode=WAL")
            self._migrate(connection)
        except (sqlite3.Error, OSError) as exc:
            raise ArchiveError(f"{self.path}: cannot open the run archive ({exc}); "
                               "give another path with --archive or FCP_ARCHIVE") from None
        return connection

    def _migrate(self, connection: sqlite3.Connection) -> None:
        version = connection.execute("PRAGMA user_version").fetchone()[0]
        if version == SCHEMA_VERSION:
            return
        if version > SCHEMA_VERSION:
            raise ArchiveError(f"{self.path}: the run archive has schema version {version}, written by a newer fcp "
                               f"(this one reads up to {SCHEMA_VERSION}): upgrade fcp, or give another --archive")
        connection.execute("BEGIN IMMEDIATE")
        try:
            version = connection.execute("PRAGMA user_version").fetchone()[0]  # another process may have migrated
            if version == 0:  # executescript() would COMMIT: one statement at a time
                for statement in SCHEMA_V0.split(";"):
                    if statement.strip():
                        connection.execute(statement)
            for step in MIGRATIONS[version:]:
                step(connection)
            connection.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
            connection.execute("COMMIT")
        except BaseException:
            if connection.in_transaction:
                connection.execute("ROLLBACK")
            raise

    def check_writable(self) -> None:
        """Open (create, migrate) the archive now, so that a run is refused before it starts rather
        than left unarchived after it ran."""
        self._connect().close()

    # -- writing ------------------------------------------------------------------------------------
    def _write(self, sql: str, args: list, what: str) -> sqlite3.Cursor:
        connection = self._connect()
        try:
            connection.execute("BEGIN IMMEDIATE")
            cursor = connection.execute(sql, args)
            connection.execute("COMMIT")
            return cursor
        except sqlite3.Error as exc:
            if connection.in_transaction:
                connection.execute("ROLLBACK")
            raise ArchiveError(f"{self.path}: cannot {what} ({exc})") from None
        finally:
            connection.close()

    def begin(self, report: dict, output_dir: str | None, started_utc: str, ended_utc: str,
              partial_dir: str | None = None) -> int:
        """Store one run as ``pending`` (not a run yet); returns its run number."""
        outputs = {s["id"]: {k: v.get("value") for k, v in s["outputs"].items()}
                   for s in report["steps"] if "outputs" in s}
        row = {
            "procedure_id": report["procedure"]["id"], "procedure_version": report["procedure"]["version"],
            "procedure_sha256": report["procedure"]["sha256"], "procedure_file": report["procedure"]["file"],
            "mission": report["procedure"]["mission"], "phases": report["phases"],
            "parameters": {k: v["value"] for k, v in report["parameters"].items()},
            "tm_files": report["telemetry"]["files"], "outputs": outputs, "checks": report["checks"],
            "waivers": report["waivers"], "status": report["status"], "exit_code": report["exit_code"],
            "stack_sha256": report["tc_stack_sha256"], "operator": report["operator"],
            "started_utc": started_utc, "ended_utc": ended_utc, "output_dir": output_dir,
            "state": "pending", "pid": os.getpid(), "host": socket.gethostname(), "partial_dir": partial_dir,
        }
        row.update(_bounded_columns(row))
        approval = report.get("approval")
        if approval and approval.get("state") in ("approved", "unapproved"):
            row.update(approval_state=approval["state"], approval_id=approval.get("approval_id"),
                       approved_by=approval.get("approved_by"), approval=json.dumps(approval, sort_keys=True))
        cursor = self._write(f"INSERT INTO runs ({', '.join(row)}) VALUES ({', '.join('?' for _ in row)})",
                             list(row.values()), "record the run")
        return int(cursor.lastrowid)

    def set_state(self, run_id: int, state: str, ended_utc: str | None = None) -> None:
        if ended_utc is None:
            self._write("UPDATE runs SET state = ? WHERE run_id = ?", [state, run_id], f"mark run {run_id} {state}")
        else:
            self._write("UPDATE runs SET state = ?, ended_utc = ? WHERE run_id = ?", [state, ended_utc, run_id],
                        f"mark run {run_id} {state}")

    def record(self, report: dict, output_dir: str | None, started_utc: str, ended_utc: str) -> int:
        """Store one run at once (no run folder to follow); returns the run number."""
        run_id = self.begin(report, output_dir, started_utc, ended_utc)
        self.set_state(run_id, "complete")
        return run_id

    # -- executions (fcp execute) ---------------------------------------------------------------------
    def begin_execution(self, report: dict, output_dir: str, started_utc: str) -> int:
        """The row of an execution, state ``executing``, written before its first event."""
        run_id = self.begin({**report, "status": "executing", "exit_code": -1, "tc_stack_sha256": None}, output_dir,
                            started_utc, started_utc)
        self.set_state(run_id, EXECUTING)
        return run_id

    def finish_execution(self, run_id: int, report: dict, started_utc: str, ended_utc: str) -> None:
        """The execution's final report columns, state ``complete``."""
        outputs = {s["id"]: {k: v.get("value") for k, v in s["outputs"].items()}
                   for s in report["steps"] if "outputs" in s}
        row = {"parameters": {k: v["value"] for k, v in report["parameters"].items()}, "phases": report["phases"],
               "tm_files": report["telemetry"]["files"], "outputs": outputs, "checks": report["checks"],
               "waivers": report["waivers"]}
        row.update(_bounded_columns(row))
        row.update(status=report["status"], exit_code=report["exit_code"], stack_sha256=report["tc_stack_sha256"],
                   ended_utc=ended_utc, state="complete")
        self._write(f"UPDATE runs SET {', '.join(f'{k} = ?' for k in row)} WHERE run_id = ?",
                    list(row.values()) + [run_id], f"finish run {run_id}")

    def set_owner(self, run_id: int) -> None:
        """This process now executes run ``run_id`` (fcp execute --resume)."""
        self._write("UPDATE runs SET pid = ?, host = ? WHERE run_id = ?", [os.getpid(), socket.gethostname(), run_id],
                    f"resume run {run_id}")

    def asrun_log(self, run_id: int) -> "AsRunLog":
        return AsRunLog(self, run_id)

    def asrun(self, run_id: int) -> list[dict]:
        """The as-run events of run ``run_id``, in order."""
        rows = self._query("SELECT seq, utc, kind, step, operator, obt, data FROM asrun WHERE run_id = ? ORDER BY seq",
                           [run_id])
        return [{"seq": r[0], "utc": r[1], "kind": r[2], "step": r[3], "operator": r[4], "obt": r[5],
                 "data": json.loads(r[6])} for r in rows]

    # -- reading ------------------------------------------------------------------------------------
    def _missing(self) -> bool:
        if self.path.exists():
            return False
        if self.explicit:
            raise ArchiveError(f"{self.path}: no run archive there (no such file); "
                               "check the --archive path (fcp run creates the archive)")
        return True

    def listing(self, procedure: str | None = None, limit: int = 20) -> list[RunListing]:
        """The runs, newest first, list columns only (what ``fcp history`` prints)."""
        query, args = self._runs_query(", ".join(_LIST_COLUMNS), ("committed", "complete", "executing"), procedure, limit)
        return [RunListing(*r) for r in self._query(query, args)]

    def runs(self, procedure: str | None = None, limit: int = 20) -> list[RunRow]:
        """The runs, newest first, every column decoded (for scripts and tests; history lists with
        :meth:`listing`)."""
        query, args = self._runs_query("*", ("committed", "complete"), procedure, limit)
        return [self._row(r) for r in self._query(query, args, rows=True)]

    @staticmethod
    def _runs_query(columns: str, states: tuple[str, ...], procedure: str | None, limit: int) -> tuple[str, list]:
        """SELECT of the runs in ``states``, of one procedure if given, newest first."""
        # the states are fcp's own constants, written as literals as before (the planner sees them)
        query = f"SELECT {columns} FROM runs WHERE state IN ({', '.join(repr(state) for state in states)})"
        args: list[Any] = []
        if procedure:
            query += " AND procedure_id = ?"
            args.append(procedure)
        query += " ORDER BY run_id DESC LIMIT ?"
        args.append(limit)
        return query, args

    def get(self, run_id: int) -> RunRow:
        rows = self._query("SELECT * FROM runs WHERE run_id = ?", [run_id], rows=True)
        if not rows or rows[0]["state"] not in RUN_STATES + (EXECUTING,):
            if rows and rows[0]["state"] == "interrupted":
                raise ArchiveError(f"run {run_id} in {self.path} was interrupted before it completed: "
                                   "it left no run folder (see fcp history)")
            raise ArchiveError(f"no run {run_id} in {self.path} (see fcp history)")
        return self._row(rows[0])

    def state(self, run_id: int) -> str | None:
        """The state of row ``run_id`` (None when there is no such row)."""
        rows = self._query("SELECT state FROM runs WHERE run_id = ?", [run_id])
        return rows[0][0] if rows else None

    def unfinished(self) -> list[RunRow]:
        """Rows whose process has not finished them (pending or committed), oldest first."""
        return [self._row(r) for r in self._query(
            "SELECT * FROM runs WHERE state IN ('pending', 'committed') ORDER BY run_id", [], rows=True)]

    def _query(self, query: str, args: list, rows: bool = False) -> list:
        if self._missing():
            return []
        connection = self._connect()
        if rows:
            connection.row_factory = sqlite3.Row
        try:
            return connection.execute(query, args).fetchall()
        except sqlite3.Error as exc:
            raise ArchiveError(f"{self.path}: cannot read the run archive ({exc})") from None
        finally:
            connection.close()

    @staticmethod
    def _row(row: sqlite3.Row) -> RunRow:
        data = dict(row)
        for key in _JSON_COLUMNS:
            data[key] = json.loads(data[key])
        if data.get("approval") is not None:
            data["approval"] = json.loads(data["approval"])
        return RunRow(**data)

    # -- approvals (engine/run/approvals.py says what they mean) ----------------------------------------
    def add_approval(self, mission: str, procedure_id: str, procedure_version: str, procedure_file: str,
                     content_sha256: str, files: list, approved_by: str, approved_utc: str,
                     comment: str | None, fcp_version: str | None) -> int:
        """Record one approval; returns its number."""
        cursor = self._write(
            "INSERT INTO approvals (mission, procedure_id, procedure_version, procedure_file, content_sha256, files, "
            "approved_by, approved_utc, comment, fcp_version) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
            [mission, procedure_id, procedure_version, procedure_file, content_sha256, json.dumps(files, sort_keys=True),
             approved_by, approved_utc, comment, fcp_version], "record the approval")
        return int(cursor.lastrowid)

    def revoke_approval(self, approval_id: int, revoked_by: str, revoked_utc: str, reason: str) -> None:
        """Record the revocation of approval ``approval_id`` (the approval itself stays)."""
        self._write("INSERT INTO approval_revocations (approval_id, revoked_by, revoked_utc, reason) VALUES (?, ?, ?, ?)",
                    [approval_id, revoked_by, revoked_utc, reason], f"record the revocation of approval {approval_id}")

    def approvals(self, procedure_id: str | None = None, mission: str | None = None) -> list[ApprovalRow]:
        """Approvals with their revocations, oldest first; those of one procedure if given."""
        where, args = ["1"], []
        if procedure_id is not None:
            where.append("a.procedure_id = ?")
            args.append(procedure_id)
        if mission is not None:
            where.append("a.mission = ?")
            args.append(mission)
        return self._approvals_where(" AND ".join(where), args)

    def approval(self, approval_id: int) -> ApprovalRow | None:
        found = self._approvals_where("a.approval_id = ?", [approval_id])
        return found[0] if found else None

    def _approvals_where(self, condition: str, args: list) -> list[ApprovalRow]:
        rows = self._query("SELECT a.*, r.revoked_by, r.revoked_utc, r.reason AS revoke_reason FROM approvals a "
                           f"LEFT JOIN approval_revocations r ON r.approval_id = a.approval_id WHERE {condition} "
                           "ORDER BY a.approval_id", args, rows=True)
        return [ApprovalRow(**{**dict(r), "files": json.loads(r["files"])}) for r in rows]


class AsRunLog:
    """Appends the events of one execution to the archive, one committed transaction per event
    (``synchronous=FULL``: an event that was confirmed on the terminal survives a kill -9 or a
    power cut)."""

    def __init__(self, archive: RunArchive, run_id: int):
        self.archive = archive
        self.run_id = run_id
        self.connection = archive._connect()
        self.connection.execute("PRAGMA synchronous=FULL")
        row = self.connection.execute("SELECT max(seq) FROM asrun WHERE run_id = ?", [run_id]).fetchone()
        self.seq = int(row[0]) if row[0] is not None else 0

    def append(self, utc: str, kind: str, step: str | None, operator: str | None, obt: float | None, data: dict) -> int:
        from fcp.run import canonical

        text = json.dumps(canonical.plain(data, nonfinite="text"), sort_keys=True)
        try:
            self.connection.execute("BEGIN IMMEDIATE")
            self.connection.execute("INSERT INTO asrun (run_id, seq, utc, kind, step, operator, obt, data) "
                                    "VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                                    [self.run_id, self.seq + 1, utc, kind, step, operator, obt, text])
            self.connection.execute("COMMIT")
        except sqlite3.Error as exc:
            if self.connection.in_transaction:
                self.connection.execute("ROLLBACK")
            raise ArchiveError(f"{self.archive.path}: cannot record the as-run event ({exc}); the event was NOT "
                               "recorded: fix the archive and resume with fcp execute --resume") from None
        self.seq += 1
        return self.seq

    def close(self) -> None:
        self.connection.close()
