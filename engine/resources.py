"""Where fcp finds its data folders: procedures/, templates/ and schemas/.

Installed from a wheel they sit inside the package (``fcp/procedures`` beside this file); in a
source checkout, editable or not, they are the repository's top-level folders, beside engine/
(the folder that is the package ``fcp``; see the package-dir mapping in pyproject.toml).
This module imports nothing of fcp.
"""
from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """Folder ``name`` (``"procedures"``, ``"templates"`` or ``"schemas"``)."""
    inside = _PACKAGE / name
    return inside if inside.is_dir() else _PACKAGE.parent / name


def schema_path(name: str) -> Path:
    """JSON Schema file ``schemas/<name>.schema.json``."""
    return data_dir("schemas") / f"{name}.schema.json"
