"""The run archive: every run that is not a dry run, in an embedded SQLite database.

Default path: ``$FCP_ARCHIVE`` if set, else ``$XDG_DATA_HOME/fcp/runs.sqlite`` (default
``~/.local/share/fcp/runs.sqlite``); ``--archive PATH`` overrides both.  The database is in WAL
mode with a busy timeout, and each run is one ``BEGIN IMMEDIATE`` transaction, so concurrent runs
(several operators, CI jobs) serialise their writes instead of corrupting the file.
"""
from __future__ import annotations

import json
import os
import sqlite3
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import canonical
from .errors import ArchiveError

SCHEMA = """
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


def default_archive_path() -> Path:
    if os.environ.get("FCP_ARCHIVE"):
        return Path(os.environ["FCP_ARCHIVE"])
    base = Path(os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share")
    return base / "fcp" / "runs.sqlite"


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


_JSON_COLUMNS = ("phases", "parameters", "tm_files", "outputs", "checks", "waivers")


class RunArchive:
    def __init__(self, path: Path | str | None = None):
        self.path = Path(path) if path is not None else default_archive_path()

    def _connect(self) -> sqlite3.Connection:
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            connection = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
            connection.execute("PRAGMA journal_mode=WAL")
            connection.execute("PRAGMA busy_timeout=30000")
            connection.executescript(SCHEMA)
        except (sqlite3.Error, OSError) as exc:
            raise ArchiveError(f"{self.path}: cannot open the run archive ({exc}); "
                               "give another path with --archive or FCP_ARCHIVE") from None
        return connection

    def check_writable(self) -> None:
        """Open (and create) the archive now, so that a run is refused before it starts rather
        than left unarchived after it ran."""
        self._connect().close()

    def record(self, report: dict, output_dir: str | None, started_utc: str, ended_utc: str) -> int:
        """Store one run from its report; returns the run number."""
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
        }
        for key in _JSON_COLUMNS:
            row[key] = json.dumps(canonical.plain(row[key]), sort_keys=True)
        connection = self._connect()
        try:
            connection.execute("BEGIN IMMEDIATE")
            cursor = connection.execute(
                f"INSERT INTO runs ({', '.join(row)}) VALUES ({', '.join('?' for _ in row)})", list(row.values()))
            connection.execute("COMMIT")
            return int(cursor.lastrowid)
        except sqlite3.Error as exc:
            if connection.in_transaction:
                connection.execute("ROLLBACK")
            raise ArchiveError(f"{self.path}: cannot record the run ({exc})") from None
        finally:
            connection.close()

    def runs(self, procedure: str | None = None, limit: int = 20) -> list[RunRow]:
        query = "SELECT * FROM runs"
        args: list[Any] = []
        if procedure:
            query += " WHERE procedure_id = ?"
            args.append(procedure)
        query += " ORDER BY run_id DESC LIMIT ?"
        args.append(limit)
        return [self._row(r) for r in self._query(query, args)]

    def get(self, run_id: int) -> RunRow:
        rows = self._query("SELECT * FROM runs WHERE run_id = ?", [run_id])
        if not rows:
            raise ArchiveError(f"no run {run_id} in {self.path} (see fcp history)")
        return self._row(rows[0])

    def _query(self, query: str, args: list) -> list[sqlite3.Row]:
        if not self.path.exists():
            return []
        connection = self._connect()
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
        return RunRow(**data)
