"""The documentation site agrees with the tree: the architecture page's table of subpackages with
engine/ and with the import-linter layers of pyproject.toml, the algorithms reference with
algorithms/, the README with the pages and with .ci/run; and the site builds with
``mkdocs build --strict`` (broken links and anchors, docstrings the reference cannot parse)."""
from __future__ import annotations

import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DOCS = REPO / "docs"
ARCHITECTURE = DOCS / "architecture.md"
# `fcp.cli` in the first cell of a table row, its layer (1 = bottom, or "independent") in the second
ROW = re.compile(r"^\|\s*`(fcp(?:\.\w+)+)`\s*\|\s*([^|]+?)\s*\|", re.M)


def table() -> dict[str, str]:
    """Subpackage -> layer, from the table of the architecture page."""
    return dict(ROW.findall(ARCHITECTURE.read_text(encoding="utf-8")))


def engine_subpackages(nested: bool) -> set[str]:
    """The subpackages (folders with an __init__.py) and top-level modules of engine/, as fcp.*;
    with ``nested``, the subpackages below the first level instead."""
    engine = REPO / "engine"
    found = set()
    for init in engine.rglob("__init__.py"):
        parts = init.parent.relative_to(engine).parts
        if parts and (len(parts) > 1) == nested:
            found.add(".".join(("fcp", *parts)))
    if not nested:
        found |= {f"fcp.{m.stem}" for m in engine.glob("*.py") if not m.stem.startswith("__")}
    return found


def test_every_subpackage_the_architecture_page_names_exists():
    engine = REPO / "engine"
    for name in table():
        parts = name.split(".")[1:]
        if parts == ["algorithms"]:
            assert (REPO / "algorithms" / "__init__.py").is_file()
            continue
        where = engine.joinpath(*parts)
        assert (where / "__init__.py").is_file() or where.with_suffix(".py").is_file(), \
            f"docs/architecture.md names {name}, which is not under engine/"


def test_every_subpackage_of_the_engine_is_on_the_architecture_page():
    missing = engine_subpackages(nested=False) - set(table())
    assert not missing, f"add a row to the table of docs/architecture.md for {', '.join(sorted(missing))}"
    assert "fcp.algorithms" in table()
    page = ARCHITECTURE.read_text(encoding="utf-8")
    unnamed = {name for name in engine_subpackages(nested=True) if f"`{name}`" not in page}
    assert not unnamed, f"docs/architecture.md does not name {', '.join(sorted(unnamed))}"


def test_the_layers_of_the_page_are_the_import_contracts():
    config = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["importlinter"]
    layers = next(c for c in config["contracts"] if c["type"] == "layers")["layers"]
    expected = {f"fcp.{name.strip()}": str(level)
                for level, line in enumerate(reversed(layers), start=1) for name in line.split("|")}
    documented = table()
    assert {name: documented.get(name) for name in expected} == expected
    forbidden = next(c for c in config["contracts"] if c["type"] == "forbidden")
    assert forbidden["source_modules"] == ["fcp.algorithms"] and documented["fcp.algorithms"] == "independent"


def test_the_diagram_shows_every_subpackage():
    page = ARCHITECTURE.read_text(encoding="utf-8")
    diagram = re.search(r"```mermaid\n(.*?)```", page, re.S).group(1)
    assert {name for name in table() if f'"{name}"' not in diagram} == set()


def reference_directives() -> set[str]:
    return {m for page in (DOCS / "algorithms").glob("*.md")
            for m in re.findall(r"^::: fcp\.algorithms\.(\w+)\s*$", page.read_text(encoding="utf-8"), re.M)}


def test_every_public_module_of_the_algorithms_is_on_a_reference_page():
    modules = {m.stem for m in (REPO / "algorithms").glob("*.py") if not m.stem.startswith("_")}
    documented = reference_directives()
    assert modules - documented == set(), "add ::: fcp.algorithms.<module> to a page of docs/algorithms/"
    assert documented - modules == set()


def test_pages_name_the_source_documents_by_title():
    """Only the resolution note of docs/sources.md uses the project's file numbers ("RO-MMT-TN-2180");
    no page cites a file outside the repository."""
    for page in [REPO / "README.md", *DOCS.rglob("*.md")]:
        text = page.read_text(encoding="utf-8")
        if page != DOCS / "sources.md":
            assert not re.search(r"seed 00\d", text, re.I), page
        assert "ARCHITECTURE" not in text and "../shared" not in text, page


def test_readme_links_to_pages_that_exist():
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    links = re.findall(r"\]\((docs/[^)#]+)(?:#[^)]*)?\)", readme)
    assert len(links) >= 8
    assert [link for link in links if not (REPO / link).is_file()] == []


def test_ci_runs_the_readme_test_command():
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```sh\n(.*?)\n```", readme[readme.index("## Quick start"):], re.S)
    test_command = blocks[1]
    assert test_command.startswith("python3 -m venv .venv && ")
    assert test_command in (REPO / ".ci" / "run").read_text(encoding="utf-8").splitlines()


@pytest.mark.slow
def test_site_builds_strictly(tmp_path):
    pytest.importorskip("mkdocs")
    pytest.importorskip("material")
    pytest.importorskip("mkdocstrings_handlers.python")
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    result = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--config-file",
                             str(REPO / "mkdocs.yml"), "--site-dir", str(tmp_path / "site")],
                            capture_output=True, text=True, cwd=REPO, env=env)
    assert result.returncode == 0, result.stdout + result.stderr
    architecture = (tmp_path / "site" / "architecture" / "index.html").read_text(encoding="utf-8")
    assert '<pre class="mermaid">' in architecture
    quaternion = (tmp_path / "site" / "algorithms" / "attitude" / "index.html").read_text(encoding="utf-8")
    assert 'id="fcp.algorithms.quaternion.mat2qua"' in quaternion
