"""Safe YAML loading that remembers where every value came from.

fcp reports every mistake as ``file:line:col``; the standard loaders forget the marks once the
document is built.  This module composes the node tree with PyYAML's safe composer and builds the
Python data itself, keeping a :class:`SourceMap` from JSON-pointer-like paths to positions.

It also applies the YAML 1.2 core schema instead of PyYAML's YAML 1.1 defaults, because YAML 1.1
silently turns the TM values ``ON``/``OFF``/``YES``/``NO`` into booleans and ``1:20`` into 80; it
rejects duplicate keys, which PyYAML would silently overwrite, and merge keys; and it bounds what
aliases may expand to (:data:`MAX_EXPANDED_NODES`), so that a "billion laughs" file of a few lines
is refused at once instead of filling the memory.

Parsing uses libyaml (PyYAML's C parser, about 10 times faster) when PyYAML was built with it, the
pure-Python parser otherwise; the same rules apply to both.  A file libyaml cannot parse is parsed
again by the pure-Python parser, whose messages are the ones fcp reports.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from fcp.errors import InvalidInput, Problem

KEY = "<key>"  # path element: the mark of a mapping key rather than of its value


# An alias repeats the node it names: 10 levels of 9 aliases make 9**10 values out of 10 lines.
# The values a document expands to are counted before anything is built; procedure and database
# files have a few thousand.
MAX_EXPANDED_NODES = 200_000
# Mappings and lists nested deeper than this are refused (the parsers and the builder recurse on
# the nesting; procedures nest about 8 levels).
MAX_DEPTH = 100
_TOO_DEEP = f"YAML nested more than {MAX_DEPTH} levels deep (limit): flatten the structure"


class _CoreResolver(yaml.resolver.Resolver):
    """The YAML 1.2 core schema's implicit types only."""


class _CoreConstructor(yaml.constructor.SafeConstructor):
    """SafeConstructor with the YAML 1.2 core schema's integers."""


class _CoreLoader(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser, yaml.composer.Composer,
                  _CoreConstructor, _CoreResolver):
    """The pure-Python safe loader with the core schema (PyYAML's SafeLoader, other resolver)."""

    def __init__(self, stream):
        yaml.reader.Reader.__init__(self, stream)
        yaml.scanner.Scanner.__init__(self)
        yaml.parser.Parser.__init__(self)
        yaml.composer.Composer.__init__(self)
        _CoreConstructor.__init__(self)
        _CoreResolver.__init__(self)


if yaml.__with_libyaml__:
    from yaml import cyaml

    class _CoreCLoader(cyaml.CParser, _CoreConstructor, _CoreResolver):
        """libyaml's parser and composer with the core schema (PyYAML's CSafeLoader, other resolver)."""

        def __init__(self, stream):
            cyaml.CParser.__init__(self, stream)
            _CoreConstructor.__init__(self)
            _CoreResolver.__init__(self)
else:  # pragma: no cover - PyYAML built without libyaml
    _CoreCLoader = None


_CoreResolver.yaml_implicit_resolvers = {}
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
    _CoreResolver.add_implicit_resolver(_tag, re.compile(_regexp), list(_first))


def _construct_core_int(loader: _CoreConstructor, node: yaml.ScalarNode) -> int:
    text = loader.construct_scalar(node).replace("_", "")
    if text.startswith("0o"):
        return int(text[2:], 8)
    return int(text, 0) if text.startswith("0x") else int(text)


_CoreConstructor.add_constructor("tag:yaml.org,2002:int", _construct_core_int)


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


def _check_expansion(root: yaml.Node, file: str) -> None:
    """Refuse a document whose aliases expand it beyond MAX_EXPANDED_NODES values, or that contains
    itself (``a: &x [*x]``), before it is built: sizes are counted once per distinct node."""
    sizes: dict[int, int] = {}
    on_path: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, children_done = stack.pop()
        key = id(node)
        if children_done:
            on_path.discard(key)
            children = _children(node)
            size = 1 + sum(sizes[id(child)] for child in children)
            if size > MAX_EXPANDED_NODES:
                raise InvalidInput(Problem(file, *_mark(node), f"YAML aliases expand this value to more than "
                                           f"{MAX_EXPANDED_NODES:,} values (limit): write the values out, or use "
                                           "fewer aliases"))
            sizes[key] = size
            continue
        if key in sizes:
            continue
        if key in on_path:
            raise InvalidInput(Problem(file, *_mark(node), "a YAML alias refers to the value that contains it: "
                                       "remove the alias"))
        on_path.add(key)
        stack.append((node, True))
        stack.extend((child, False) for child in _children(node) if id(child) not in sizes)


def _children(node: yaml.Node) -> list:
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    if isinstance(node, yaml.SequenceNode):
        return node.value
    return []


def _build(node: yaml.Node, path: tuple, loader: _CoreConstructor, smap: SourceMap, problems: list) -> Any:
    smap.marks[path] = _mark(node)
    if len(path) > MAX_DEPTH:
        raise InvalidInput(Problem(smap.file, *_mark(node), _TOO_DEEP))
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


class _NotParsedByLibyaml(Exception):
    """libyaml refused the text: the pure-Python parser reads it again, to report its own message."""


def parse_yaml(text: str, name: str) -> tuple[Any, SourceMap]:
    """Like :func:`load_yaml` for text already read; ``name`` is used in messages."""
    if _CoreCLoader is not None:
        try:
            return _parse(text, name, _CoreCLoader)
        except _NotParsedByLibyaml:
            pass
    return _parse(text, name, _CoreLoader)


def _parse(text: str, name: str, loader_class) -> tuple[Any, SourceMap]:
    smap = SourceMap(name)
    fast = loader_class is _CoreCLoader
    try:
        loader = loader_class(text)
    except yaml.reader.ReaderError as exc:
        if fast:
            raise _NotParsedByLibyaml() from None
        # PyYAML checks the whole text for control characters before parsing anything
        line = text.count("\n", 0, exc.position) + 1
        col = exc.position - text.rfind("\n", 0, exc.position)
        raise InvalidInput(Problem(name, line, col, f"invalid YAML: unacceptable character #x{exc.character:04x}: "
                                                    f"{exc.reason}: remove it")) from None
    problems: list[Problem] = []
    try:
        try:
            node = loader.get_single_node()
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            if fast and mark is not None and "maximum nesting depth" in (getattr(exc, "problem", "") or ""):
                # the pure-Python parser would recurse there until Python's own limit
                raise InvalidInput(Problem(name, mark.line + 1, mark.column + 1, _TOO_DEEP)) from None
            if fast:
                raise _NotParsedByLibyaml() from None
            raise
        if node is not None and "&" in text:  # no anchor, no alias: the document is as large as its text
            _check_expansion(node, name)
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
    except RecursionError:  # the pure-Python parser, on nesting libyaml refused too (above 1,000 levels)
        raise InvalidInput(Problem(name, None, None, _TOO_DEEP)) from None
    except (ValueError, TypeError, OverflowError) as exc:
        # a scalar PyYAML cannot construct (e.g. an invalid !!binary or timestamp), or absurd nesting
        raise InvalidInput(Problem(name, None, None, f"invalid YAML value: {exc}")) from None
    finally:
        loader.dispose()
    if problems:
        raise InvalidInput(problems)
    return data, smap
