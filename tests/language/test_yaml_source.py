"""Marked YAML loading (engine/language/yaml_source.py): positions, YAML 1.2 core schema, duplicates."""
from __future__ import annotations

from pathlib import Path

import pytest

from fcp.language import yaml_source
from fcp.errors import InvalidInput
from fcp.language.yaml_source import KEY, load_yaml, parse_yaml

REPO = Path(__file__).resolve().parents[2]


def test_marks_of_values_and_keys():
    data, smap = parse_yaml("a:\n  b: [1, 2]\n  c: x\n", "f.yaml")
    assert data == {"a": {"b": [1, 2], "c": "x"}}
    assert smap.locate(("a", "b", 1)) == (2, 10)
    assert smap.marks[("a", KEY, "c")] == (3, 3)
    assert smap.locate(("a", "missing", 0)) == smap.locate(("a",))
    assert str(smap.key_problem(("a",), "c", "bad")) == "f.yaml:3:3: bad"


def test_yaml_1_2_core_schema_keeps_on_off_and_sexagesimals_as_text():
    data, _ = parse_yaml("a: ON\nb: off\nc: yes\nd: 1:20\ne: true\nf: 0x10\ng: 0o17\nh: .nan\ni: ~\n", "f.yaml")
    assert data["a"] == "ON" and data["b"] == "off" and data["c"] == "yes" and data["d"] == "1:20"
    assert data["e"] is True and data["f"] == 16 and data["g"] == 15 and data["h"] != data["h"] and data["i"] is None


def test_duplicate_keys_are_all_reported():
    with pytest.raises(InvalidInput) as info:
        parse_yaml("a: 1\nb: 2\na: 3\nb: 4\n", "f.yaml")
    assert [str(p) for p in info.value.problems] == [
        "f.yaml:3:1: duplicate key 'a' (first defined at line 1): remove one of them",
        "f.yaml:4:1: duplicate key 'b' (first defined at line 2): remove one of them",
    ]


def test_syntax_error_position():
    with pytest.raises(InvalidInput) as info:
        parse_yaml("a:\n  - 1\n - 2\n", "f.yaml")
    assert str(info.value).startswith("f.yaml:3:2: invalid YAML:")


def test_merge_keys_refused():
    with pytest.raises(InvalidInput) as info:
        parse_yaml("base: &b {x: 1}\nother:\n  <<: *b\n", "f.yaml")
    assert str(info.value) == "f.yaml:3:3: YAML merge keys (<<) are not supported: write the keys out"


def test_files(tmp_path):
    with pytest.raises(InvalidInput) as info:
        load_yaml(tmp_path / "none.yaml")
    assert str(info.value) == f"{tmp_path / 'none.yaml'}: file not found"
    (tmp_path / "latin1.yaml").write_bytes(b"a: \xe9\n")
    with pytest.raises(InvalidInput) as info:
        load_yaml(tmp_path / "latin1.yaml")
    assert str(info.value) == f"{tmp_path / 'latin1.yaml'}: not UTF-8 text (byte 3): save the file as UTF-8"


# -- bounds: aliases --------------------------------------------------------------------------------------
def alias_bomb(levels: int = 10, width: int = 9) -> str:
    """'Billion laughs': each level an anchored list of ``width`` aliases of the level below, so
    ``levels`` lines expand to width**levels values (3.7 GB and more than 60 s before the bound)."""
    lines = ["a0: &a0 [" + ", ".join(["x"] * width) + "]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * width) + "]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


def test_alias_bomb_is_refused_where_the_expansion_passes_the_bound():
    text = alias_bomb()
    # 9**6 = 531,441 values: level a5 is the first above the bound of 200,000
    col = text.split("\n")[5].index("&") + 1
    with pytest.raises(InvalidInput) as info:
        parse_yaml(text, "f.yaml")
    assert str(info.value) == (f"f.yaml:6:{col}: YAML aliases expand this value to more than 200,000 values (limit): "
                               "write the values out, or use fewer aliases")


def test_aliases_within_the_bound_are_expanded():
    data, _ = parse_yaml(alias_bomb(levels=3, width=3), "f.yaml")
    assert data["a2"] == [[["x"] * 3] * 3] * 3


def test_an_alias_inside_its_own_anchor_is_refused():
    with pytest.raises(InvalidInput) as info:
        parse_yaml("a: &x [1, *x]\n", "f.yaml")
    assert str(info.value) == "f.yaml:1:4: a YAML alias refers to the value that contains it: remove the alias"


# -- libyaml and the pure-Python parser follow the same rules -----------------------------------------------
YAML_FILES = sorted((REPO / "procedures").rglob("*.yaml"))


@pytest.mark.slow
@pytest.mark.skipif(not yaml_source.yaml.__with_libyaml__, reason="PyYAML built without libyaml")
@pytest.mark.parametrize("path", YAML_FILES, ids=lambda p: p.name)
def test_libyaml_gives_the_same_values_and_marks(path):
    text = path.read_text(encoding="utf-8")
    fast = yaml_source._parse(text, path.name, yaml_source._CoreCLoader)
    pure = yaml_source._parse(text, path.name, yaml_source._CoreLoader)
    assert repr(fast[0]) == repr(pure[0])
    assert fast[1].marks == pure[1].marks


@pytest.mark.parametrize("libyaml", [True, False], ids=["libyaml", "pure-python"])
@pytest.mark.parametrize("text,message", [
    ("a:\n  - 1\n - 2\n", "f.yaml:3:2: invalid YAML: while parsing a block mapping, expected <block end>, but found "
                          "'<block sequence start>': check the indentation of this line"),
    ("a: [1,\n", "f.yaml:2:1: invalid YAML: while parsing a flow node, expected the node content, but found "
                 "'<stream end>'"),
    ("a: \x07\n", "f.yaml:1:4: invalid YAML: unacceptable character #x0007: special characters are not allowed: "
                  "remove it"),
    ("a: 1\na: 2\n", "f.yaml:2:1: duplicate key 'a' (first defined at line 1): remove one of them"),
    ("b: &b {x: 1}\nc:\n  <<: *b\n", "f.yaml:3:3: YAML merge keys (<<) are not supported: write the keys out"),
    (alias_bomb(levels=7), None),
])
def test_both_parsers_report_the_same_messages(monkeypatch, libyaml, text, message):
    if not libyaml:
        monkeypatch.setattr(yaml_source, "_CoreCLoader", None)
    with pytest.raises(InvalidInput) as info:
        parse_yaml(text, "f.yaml")
    if message is not None:
        assert str(info.value) == message
    else:
        assert "YAML aliases expand this value to more than 200,000 values (limit)" in str(info.value)


@pytest.mark.parametrize("libyaml", [True, False], ids=["libyaml", "pure-python"])
def test_both_parsers_apply_the_core_schema(monkeypatch, libyaml):
    if not libyaml:
        monkeypatch.setattr(yaml_source, "_CoreCLoader", None)
    data, smap = parse_yaml("a: ON\nb: 1:20\nc: 0x10\nd: yes\n", "f.yaml")
    assert data == {"a": "ON", "b": "1:20", "c": 16, "d": "yes"}
    assert smap.locate(("c",)) == (3, 4)


@pytest.mark.slow
@pytest.mark.parametrize("libyaml", [True, False], ids=["libyaml", "pure-python"])
@pytest.mark.parametrize("depth", [101, 5000])
def test_nesting_is_bounded(monkeypatch, libyaml, depth):
    # was a RecursionError reported as "invalid YAML value: maximum recursion depth exceeded"
    if not libyaml:
        monkeypatch.setattr(yaml_source, "_CoreCLoader", None)
    text = "a: " + "[" * depth + "]" * depth + "\n"
    with pytest.raises(InvalidInput) as info:
        parse_yaml(text, "f.yaml")
    message = "YAML nested more than 100 levels deep (limit): flatten the structure"
    if depth == 101:
        assert str(info.value) == f"f.yaml:1:{3 + 101}: {message}"  # the 101st list, inside the mapping
    else:
        assert str(info.value).endswith(f": {message}") and str(info.value).startswith("f.yaml")
