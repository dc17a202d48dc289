"""Where fcp finds its data folders: procedures/, templates/ and schemas/.

In a source checkout (and an editable install) they are the top-level folders of the repository;
an installed wheel ships them inside the package as ``engine/procedures`` etc. (see the
package-dir mapping in pyproject.toml).
"""
from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """Folder ``name`` (``"procedures"``, ``"templates"`` or ``"schemas"``)."""
    installed = _PACKAGE / name
    if installed.is_dir():
        return installed
    return _PACKAGE.parent / name


def schema_path(name: str) -> Path:
    """JSON Schema file ``schemas/<name>.schema.json``."""
    return data_dir("schemas") / f"{name}.schema.json"
