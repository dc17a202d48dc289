"""Safe YAML loading that remembers where every value came from.

fcp reports every mistake as ``file:line:col``; the standard loaders forget the marks once the
document is built.  This module composes the node tree with PyYAML's safe composer and builds the
Python data itself, keeping a :class:`SourceMap` from JSON-pointer-like paths to positions.

It also applies the YAML 1.2 core schema instead of PyYAML's YAML 1.1 defaults, because YAML 1.1
silently turns the TM values ``ON``/``OFF``/``YES``/``NO`` into booleans and ``1:20`` into 80; and
it rejects duplicate keys, which PyYAML would silently overwrite.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .errors import InvalidInput, Problem

KEY = "<key>"  # path element: the mark of a mapping key rather than of its value


class _CoreLoader(yaml.SafeLoader):
    """SafeLoader with the YAML 1.2 core schema's implicit types only."""


_CoreLoader.yaml_implicit_resolvers = {}
for _tag, _regexp, _first in [
    ("tag:yaml.org,2002:bool", r"^(?:true|True|TRUE|false|False|FALSE)$", "tTfF"),
    ("tag:yaml.org,2002:int", r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", "-+0123456789"),
    (
        "tag:yaml.org,2002:float",
        r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
        r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$",
        "-+0123456789.",
    ),
    ("tag:yaml.org,2002:null", r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""]),
]:
    _CoreLoader.add_implicit_resolver(_tag, re.compile(_regexp), list(_first))


def _construct_core_int(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> int:
    text = loader.construct_scalar(node).replace("_", "")
    if text.startswith("0o"):
        return int(text[2:], 8)
    return int(text, 0) if text.startswith("0x") else int(text)


_CoreLoader.add_constructor("tag:yaml.org,2002:int", _construct_core_int)


@dataclass
class SourceMap:
    """Positions (1-based line, column) of the nodes of one YAML file, by path."""

    file: str
    marks: dict[tuple, tuple[int, int]] = field(default_factory=dict)

    def locate(self, path: tuple | list) -> tuple[int | None, int | None]:
        """Position of the value at ``path``, or of its nearest ancestor that has one."""
        path = tuple(path)
        while path:
            if path in self.marks:
                return self.marks[path]
            path = path[:-1]
        return self.marks.get((), (None, None))

    def problem(self, path: tuple | list, message: str) -> Problem:
        line, col = self.locate(path)
        return Problem(self.file, line, col, message)

    def key_problem(self, path: tuple | list, key: str, message: str) -> Problem:
        """A problem pointing at the key ``key`` of the mapping at ``path``."""
        line, col = self.marks.get(tuple(path) + (KEY, key), self.locate(tuple(path) + (key,)))
        return Problem(self.file, line, col, message)


def _mark(node: yaml.Node) -> tuple[int, int]:
    return node.start_mark.line + 1, node.start_mark.column + 1


def _build(node: yaml.Node, path: tuple, loader: _CoreLoader, smap: SourceMap, problems: list) -> Any:
    smap.marks[path] = _mark(node)
    if isinstance(node, yaml.MappingNode):
        result: dict = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                problems.append(Problem(smap.file, *_mark(key_node), "a mapping key must be a plain scalar"))
                continue
            key = loader.construct_object(key_node)
            if key == "<<":
                problems.append(Problem(smap.file, *_mark(key_node),
                                        "YAML merge keys (<<) are not supported: write the keys out"))
                continue
            if not isinstance(key, str):
                key = str(key)
            if key in result:
                first = smap.marks[path + (KEY, key)]
                problems.append(Problem(
                    smap.file, *_mark(key_node),
                    f"duplicate key '{key}' (first defined at line {first[0]}): remove one of them"))
                continue
            smap.marks[path + (KEY, key)] = _mark(key_node)
            result[key] = _build(value_node, path + (key,), loader, smap, problems)
        return result
    if isinstance(node, yaml.SequenceNode):
        return [_build(item, path + (i,), loader, smap, problems) for i, item in enumerate(node.value)]
    return loader.construct_object(node)


def load_yaml(path: str | Path, display_name: str | None = None) -> tuple[Any, SourceMap]:
    """Load one YAML document safely, returning ``(data, source_map)``.

    Raises :class:`InvalidInput` naming the file, line and column of the first syntax error, or
    every duplicate key; the file name shown is ``display_name`` (default: ``path`` as given).
    """
    name = display_name or str(path)
    try:
        text = Path(path).read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise InvalidInput(Problem(name, None, None, "file not found")) from None
    except IsADirectoryError:
        raise InvalidInput(Problem(name, None, None, "expected a YAML file, found a directory")) from None
    except UnicodeDecodeError as exc:
        raise InvalidInput(Problem(name, None, None, f"not UTF-8 text (byte {exc.start}): save the file as UTF-8")) from None
    except OSError as exc:
        raise InvalidInput(Problem(name, None, None, f"cannot read the file: {exc.strerror}")) from None
    return parse_yaml(text, name)


def parse_yaml(text: str, name: str) -> tuple[Any, SourceMap]:
    """Like :func:`load_yaml` for text already read; ``name`` is used in messages."""
    smap = SourceMap(name)
    try:
        loader = _CoreLoader(text)
    except yaml.reader.ReaderError as exc:
        # PyYAML checks the whole text for control characters before parsing anything
        line = text.count("\n", 0, exc.position) + 1
        col = exc.position - text.rfind("\n", 0, exc.position)
        raise InvalidInput(Problem(name, line, col, f"invalid YAML: unacceptable character #x{exc.character:04x}: "
                                                    f"{exc.reason}: remove it")) from None
    problems: list[Problem] = []
    try:
        node = loader.get_single_node()
        data = None if node is None else _build(node, (), loader, smap, problems)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        detail = exc.problem or "invalid YAML"
        if exc.context:
            started = exc.context_mark
            # an unclosed [ { or quote is found lines later (often at the end of the file): say where it was opened
            if ("flow" in exc.context or "quoted" in exc.context) and started is not None and mark is not None \
                    and started.line != mark.line:
                detail = f"{exc.context} (started at line {started.line + 1}, column {started.column + 1}), {detail}"
            else:
                detail = f"{exc.context}, {detail}"
        if "expected <block end>" in detail:
            detail += ": check the indentation of this line"
        line, col = (mark.line + 1, mark.column + 1) if mark else (None, None)
        raise InvalidInput(Problem(name, line, col, f"invalid YAML: {detail}")) from None
    except yaml.YAMLError as exc:
        raise InvalidInput(Problem(name, None, None, f"invalid YAML: {exc}")) from None
    except (ValueError, TypeError, OverflowError, RecursionError) as exc:
        # a scalar PyYAML cannot construct (e.g. an invalid !!binary or timestamp), or absurd nesting
        raise InvalidInput(Problem(name, None, None, f"invalid YAML value: {exc}")) from None
    finally:
        loader.dispose()
    if problems:
        raise InvalidInput(problems)
    return data, smap
