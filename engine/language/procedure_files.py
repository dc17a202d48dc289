"""Where procedure files are: the YAML files under a folder, and a procedure named by its id.

A procedure is named on the command line by its file or by its identifier (``FCP-AC0600``),
looked up in ./procedures/ and then in the procedures fcp ships. Imports only fcp.errors and
fcp.resources.
"""
from __future__ import annotations

from pathlib import Path

from fcp.errors import InvalidInput, Problem
from fcp.resources import data_dir

DATABASE_FILES = {"spacecraft.yaml", "tc.yaml", "tm.yaml", "packets.yaml"}  # packets.yaml: TM packet layouts


def find_procedures(paths) -> list[Path]:
    """Procedure files under ``paths`` (default: the procedures folder), mission databases excluded."""
    roots = [Path(p) for p in paths] or [data_dir("procedures")]
    found: list[Path] = []
    for root in roots:
        if root.is_dir():
            found.extend(sorted(p for p in root.rglob("*.y*ml") if p.name not in DATABASE_FILES and p.suffix in (".yaml", ".yml")))
        else:
            found.append(root)
    return found


def resolve_procedure(name: str) -> Path:
    path = Path(name)
    if path.suffix in (".yaml", ".yml") or path.exists():
        return path
    for root in (Path("procedures"), data_dir("procedures")):
        matches = sorted(root.glob(f"*/{name}.yaml")) if root.is_dir() else []
        if matches:
            return matches[0]
    raise InvalidInput(Problem(name, None, None, "no such procedure: give the YAML file or an id such as FCP-AC0600 (see procedures/)"))
