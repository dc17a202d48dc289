"""Property-based fuzzing of the loader, the validator and the TM reader (hypothesis).

Acceptance criterion: random and mutated YAML and TM files fed to the loader, the validator and
the TM reader give no traceback and no partial output.  Concretely:

- a mutated FCP-AC0600.yaml gives a Procedure or InvalidInput, whose every Problem has a file and
  a message and points inside the file; ``fcp validate`` exits 0 or 1 and agrees with the loader;
- a mutated TM CSV gives a TmFile or TelemetryError, and so does every query on what was read;
- ``fcp run`` on a mutated pass TM exits 0, 1 or 3 (never 70), and on exit 1 leaves neither the
  run folder nor a ``.run.partial-*`` folder behind.

Examples are derandomized (the same examples in every CI run) and kept few: the end-to-end test
runs the procedure for each, up to its evaluation (a mode fit of seconds) when the TM is usable.
"""
from __future__ import annotations

import itertools
import json
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from fcp.cli.app import cli
from fcp.errors import InvalidInput, Problem, TelemetryError
from fcp.language.expressions import Compiled
from fcp.language.mission import load_mission
from fcp.language.procedure import Procedure, load_procedure
from fcp.tm.telemetry import Telemetry
from fcp.tm.tm_file import TmFile
from fcp.tm.csv_reader import read_tm_csv
from fcp.language.timebase import OBT, UTC, TimePoint

REPO = Path(__file__).resolve().parents[2]
AC0600 = REPO / "procedures" / "rosetta" / "FCP-AC0600.yaml"
BASE_YAML = AC0600.read_text(encoding="utf-8")
TM_DEFS = load_mission((REPO / "procedures" / "rosetta").resolve()).tm
MNEMONICS = list(TM_DEFS)
# the mnemonics FCP-AC0600 reads: the small TM files carry these (the database has more)
AC0600_MNEMONICS = ["NACW0P00", "NACW0P01", "NACW0P02", "NACW0G06", "NACW0G0I", "NACW0G0U", "AOCMS_PHASE", "RCS_ORB_STATUS"]

EXIT_OK, EXIT_INVALID, EXIT_HOLD = 0, 1, 3


def fuzz_settings(max_examples: int):
    return settings(max_examples=max_examples, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow,
                                           HealthCheck.data_too_large])


_counter = itertools.count()


def fresh_dir(root: Path) -> Path:
    """A new folder per hypothesis example (tmp_path is shared by the examples of one test)."""
    folder = root / f"example-{next(_counter)}"
    folder.mkdir()
    return folder


def assert_clean_cli(result) -> None:
    """The CLI printed a message, not a traceback, and did not report an internal error."""
    assert "Traceback" not in result.output, result.output
    assert "internal error" not in result.output, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)


# -- mutations -----------------------------------------------------------------------------------------
# Scalars a slip of the keyboard, a copy-paste or a hostile file could put where a value was.
YAML_SCALARS = [
    "", "null", "~", "0", "-1", "3.5", "1e309", "-.inf", ".nan", "true", "false", "ON", "OFF", "yes",
    "[]", "{}", "[1, a]", "[[1, 2], [3]]", "{value: x, unit: s}", "{value: [1, a], unit: N.m.s}",
    "{value: 1, unit: parsec}", "{value: 1}", "{unit: s}", "'unterminated", '"unterminated', "&anchor x",
    "*anchor", "!!binary notbase64", "!!python/object/apply:os.system [ls]", "!!timestamp 2004-13-45",
    "2004-03-02T07:17:44Z", "1:20", "0x1F", "0o17", "1_000", "- a", "|", ">-", "? a", "<<: *x",
    "{{ 1 }}", "{% if %}", "steps.nope.x", "steps.dh", "steps.dh.delta_h_rw[7]", "sc.rwa", "sc", "params",
    "params.mode + 1", "params.nope", "tm.rate[0]", "tm.nope", "tm", "1/0", "max()", "abs(steps.dh)",
    "q(1, 'furlong')", "q(1, 's') + q(1, 'm')", "rad(params.mode)", "deg(1)", "steps.dh.__class__",
    "().__class__.__mro__[1].__subclasses__()", "lipsum()", "range(10**12)", "'a' * 10**9",
    "steps.h_ref.h_rw_ref @ sc.rwa.sc_to_rw", "tm.wol_entry - tm.wol_entry", "tm.wol_entry + tm.wol_entry",
    "params.mode == 'out_of_plane'", "x if", "FCP-AC0601", "rosetta2", "../rosetta", "/tmp", "NACW0P99",
    "flexible_modes.nope", "gyro_simulator.pre_pass_tm", "RWA_D.set_cmd_ang_mom", "hold", "warn", "abort",
]
# mostly printable characters: control characters are refused before parsing and teach little more
PRINTABLE = st.characters(blacklist_categories=("Cs", "Cc"))
FLIPPED = st.one_of(PRINTABLE, st.sampled_from(":-#&*!|>'\"{}[],%@` \t\x00\x07\ufeff\u2028"))
yaml_scalar = st.one_of(
    st.sampled_from(YAML_SCALARS),
    st.integers(min_value=-10**30, max_value=10**30).map(str),
    st.floats().map(repr),
    st.text(PRINTABLE, max_size=12),
)

KEY_VALUE = re.compile(r"^(\s*(?:- )?[^\s:#'\"][^:#]*?:\s+)(\S.*)$")
LIST_ITEM = re.compile(r"^(\s*- )(\S.*)$")
KEY = re.compile(r"^(\s*(?:- )?)([A-Za-z_][\w-]*)(:.*)$")


def _positions(lines: list[str], pattern: re.Pattern) -> list[int]:
    return [i for i, line in enumerate(lines) if pattern.match(line)]


@st.composite
def mutated_text(draw, base: str, scalars) -> str:
    """``base`` after 1 to 4 random edits: line deletions, duplications, swaps, indentation
    changes, values or keys replaced by random scalars, flipped characters, truncation."""
    text = base
    for _ in range(draw(st.integers(1, 4))):
        lines = text.split("\n")
        n = len(lines)
        # value replacements keep the YAML well formed most often, so they reach the validator
        op = draw(st.sampled_from(["delete", "duplicate", "swap", "indent", "value", "value", "value", "value",
                                   "key", "flip", "truncate"]))
        i = draw(st.integers(0, max(n - 1, 0)))
        if op == "delete" and n > 1:
            count = draw(st.integers(1, 3))
            del lines[i:i + count]
        elif op == "duplicate":
            lines.insert(draw(st.integers(0, n)), lines[i])
        elif op == "swap":
            j = draw(st.integers(0, max(n - 1, 0)))
            lines[i], lines[j] = lines[j], lines[i]
        elif op == "indent":
            delta = draw(st.sampled_from([-4, -2, -1, 1, 2, 4]))
            lines[i] = (" " * delta + lines[i]) if delta > 0 else lines[i][min(-delta, len(lines[i]) - len(lines[i].lstrip(" "))):]
        elif op in ("value", "key"):
            targets = _positions(lines, KEY_VALUE) + _positions(lines, LIST_ITEM) if op == "value" else _positions(lines, KEY)
            if targets:
                k = draw(st.sampled_from(targets))
                if op == "value":
                    match = KEY_VALUE.match(lines[k]) or LIST_ITEM.match(lines[k])
                    lines[k] = match.group(1) + draw(scalars)
                else:
                    match = KEY.match(lines[k])
                    new_key = draw(st.one_of(st.from_regex(r"[a-z_]{1,10}", fullmatch=True), st.sampled_from(
                        ["id", "compute", "check", "tc", "manual", "verify", "define", "with", "value", "unit", "le",
                         "between", "severity", "when", "window", "event", "snapshot", "mnemonic", "after", "within"])))
                    lines[k] = match.group(1) + new_key + match.group(3)
        text = "\n".join(lines)
        if op == "flip" and text:
            k = draw(st.integers(0, len(text) - 1))
            text = text[:k] + draw(FLIPPED) + text[k + 1:]
        elif op == "truncate":
            text = text[:draw(st.integers(0, len(text)))]
    return text


# -- procedures: loader and validator ----------------------------------------------------------------------
def compile_every_expression(procedure: Procedure) -> None:
    """validate types expressions but compiles none (a run compiles each when first evaluated):
    every expression the analysis accepts must compile."""
    values = [p.default_expr for p in procedure.parameters.values()]
    for need in procedure.telemetry.values():
        values += [need.switch, *need.expressions.values()]
    for step in procedure.steps:
        values += list(step.compiled.values())
    for exprs in [*procedure.plot_exprs.values(), *procedure.simulation_bindings.values(), procedure.outputs]:
        values += list(exprs.values())
    for value in values:
        if isinstance(value, Compiled):
            value.compile()


def check_procedure_file(path: Path, text: str) -> None:
    path.write_text(text, encoding="utf-8")
    try:
        procedure = load_procedure(path)
    except InvalidInput as exc:
        message = str(exc)
        assert exc.problems, "InvalidInput without any problem"
        lines = text.count("\n") + 1
        for problem in exc.problems:
            assert isinstance(problem, Problem)
            assert isinstance(problem.file, str) and problem.file.strip(), problem
            assert isinstance(problem.message, str) and problem.message.strip(), problem
            if problem.line is not None:
                assert problem.line >= 1, problem
                if problem.file == str(path):
                    assert problem.line <= lines + 1, f"{problem} points after the end of the file ({lines} lines)"
            if problem.col is not None:
                assert problem.line is not None and problem.col >= 1, problem
        assert "Traceback" not in message
        valid = False
    else:
        assert isinstance(procedure, Procedure)
        compile_every_expression(procedure)
        valid = True
    result = CliRunner().invoke(cli, ["validate", str(path)], catch_exceptions=False)
    assert_clean_cli(result)
    assert result.exit_code in (EXIT_OK, EXIT_INVALID), result.output
    # the CLI and the library agree, and the CLI prints the library's message
    assert result.exit_code == (EXIT_OK if valid else EXIT_INVALID), result.output
    if not valid:
        assert message in result.output


def test_the_unmutated_procedure_is_valid(tmp_path):
    check_procedure_file(tmp_path / "FCP-AC0600.yaml", BASE_YAML)
    assert isinstance(load_procedure(tmp_path / "FCP-AC0600.yaml"), Procedure)


@fuzz_settings(max_examples=30)
@given(text=st.one_of(st.text(max_size=400), st.sampled_from(["", "\n", "---", "- a\n- b", "a: [", "{", "!!binary x",
                                                              "a: &x [*x]", "a: 1\na: 2", "? [a]\n: b", "%YAML 9.9\n---\n",
                                                              "id: FCP-AC0600\n" * 2, "\ufeffid: x", "\t- a"])))
@example(text="\x1f")
def test_random_text_is_refused_cleanly(tmp_path, text):
    check_procedure_file(fresh_dir(tmp_path) / "FCP-AC0600.yaml", text)


@pytest.mark.slow
@fuzz_settings(max_examples=80)
@given(text=mutated_text(BASE_YAML, yaml_scalar))
def test_mutated_procedure_gives_a_procedure_or_clean_problems(tmp_path, text):
    check_procedure_file(fresh_dir(tmp_path) / "FCP-AC0600.yaml", text)


# Random expressions in place of the procedure's own: the YAML and the schema stay valid, so every
# one of them reaches the static analysis of expressions (references, units, shapes, helpers).
REFS = ["params.mode", "params.delta_h_sc", "params.rcs_orb_switched_on", "params.nope", "sc.rwa.sc_to_rw",
        "sc.rwa.max_delta_h_per_offloading", "sc.imp.tm_rate", "sc.flexible_mode_calibration",
        "sc.flexible_mode_calibration[params.mode].margin", "sc.flexible_mode_calibration.t_calib", "sc.nope.x",
        "sc", "steps.dh.delta_h_rw", "steps.participation.l_g_sc", "steps.h_ref.h_rw_ref", "steps.prediction.f_min",
        "steps.freq.frequencies", "steps.nope.x", "steps.dh", "steps", "tm.h_rw_init", "tm.wol_entry", "tm.rate",
        "tm.nope", "tm", "params", "pi", "x", "range", "lipsum", "self", "loop", "config"]
LITERALS = ["0", "1", "-1", "2.5", "1e300", "1e-300", "true", "false", "none", "'out_of_plane'", "'s'", "''",
            "q(10, 's')", "q(1, 'N.m.s')", "q([1, 2, 3], 'N.m.s')", "q(1, 'furlong')", "q(1, 's/0')", "q(1)",
            "q('a', 's')", "[1, 2, 3]", "[[1, 0], [0, 1]]", "[]", "()", "{}", "{'a': 1}"]
FUNCTIONS = ["abs", "max", "min", "sum", "mean", "norm", "dot", "cross", "transpose", "array", "deg", "rad",
             "sqrt", "sin", "cos", "asin", "atan2", "exp", "log", "round", "len", "all", "any", "q",
             "range", "lipsum", "dict", "cycler", "joiner", "namespace", "nope"]
BINARY = ["+", "-", "*", "/", "//", "%", "**", "==", "!=", "<", "<=", ">", ">=", "and", "or", "in", "not in", "~"]
expression = st.recursive(
    st.sampled_from(REFS + LITERALS),
    lambda inner: st.one_of(
        st.tuples(inner, st.sampled_from(BINARY), inner).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        st.tuples(st.sampled_from(["-", "not ", "+"]), inner).map("".join),
        st.tuples(st.sampled_from(FUNCTIONS), st.lists(inner, max_size=3)).map(lambda t: f"{t[0]}({', '.join(t[1])})"),
        st.tuples(inner, inner).map(lambda t: f"{t[0]}[{t[1]}]"),
        st.tuples(inner, st.sampled_from(["nope", "shape", "T", "__class__", "mro", "value", "margin", "0"])).map(".".join),
        st.tuples(inner, inner, inner).map(lambda t: f"({t[0]} if {t[1]} else {t[2]})"),
        st.tuples(inner, st.sampled_from(["abs", "length", "attr('x')", "int", "float", "list", "sum", "join"])).map(
            lambda t: f"({t[0]} | {t[1]})"),
        st.lists(inner, max_size=3).map(lambda xs: "[" + ", ".join(xs) + "]"),
        st.tuples(inner, st.integers(-2, 2), st.integers(-2, 2)).map(lambda t: f"{t[0]}[{t[1]}:{t[2]}]"),
    ),
    max_leaves=6,
)
EXPRESSION_LINE = re.compile(r"^(\s*(?:- )?(?:[\w-]+:\s+)?)(\S*(?:params|sc|steps|tm)\.\S.*)$")
EXPRESSION_LINES = [i for i, line in enumerate(BASE_YAML.split("\n"))
                    if EXPRESSION_LINE.match(line) and not line.lstrip().startswith("#")]


@st.composite
def procedure_with_random_expressions(draw) -> str:
    lines = BASE_YAML.split("\n")
    for i in draw(st.lists(st.sampled_from(EXPRESSION_LINES), min_size=1, max_size=2, unique=True)):
        source = draw(st.one_of(expression, expression, st.text(PRINTABLE, max_size=20)))
        lines[i] = EXPRESSION_LINE.match(lines[i]).group(1) + json.dumps(source, ensure_ascii=False)  # YAML double-quoted
    return "\n".join(lines)


def test_the_expression_lines_are_found():
    assert len(EXPRESSION_LINES) >= 30


@pytest.mark.slow
@fuzz_settings(max_examples=50)
@given(text=procedure_with_random_expressions())
def test_random_expressions_are_typed_or_refused_cleanly(tmp_path, text):
    check_procedure_file(fresh_dir(tmp_path) / "FCP-AC0600.yaml", text)


def test_control_character_in_a_procedure_is_located(tmp_path):
    # PyYAML refuses control characters before parsing, with an exception fcp did not catch (exit 70)
    path = tmp_path / "FCP-AC0600.yaml"
    path.write_text(BASE_YAML.replace("title: In-flight", "title: In\x07flight", 1), encoding="utf-8")
    line = BASE_YAML[:BASE_YAML.index("title: In-flight")].count("\n") + 1
    expected = f"{path}:{line}:10: invalid YAML: unacceptable character #x0007: special characters are not allowed: remove it"
    with pytest.raises(InvalidInput) as info:
        load_procedure(path)
    assert str(info.value) == expected
    result = CliRunner().invoke(cli, ["validate", str(path)], catch_exceptions=False)
    assert result.exit_code == EXIT_INVALID and expected in result.output


def test_slice_of_a_number_is_refused_not_printed_as_a_python_warning(tmp_path):
    # Jinja compiles '2.5[0:1]' to Python code the compiler warns about (SyntaxWarning): found by
    # test_random_expressions_are_typed_or_refused_cleanly, it was exit 70 with warnings as errors.
    # validate no longer compiles (expressions are compiled when first evaluated): the static
    # analysis refuses it
    path = tmp_path / "FCP-AC0600.yaml"
    source = "        h_rw_ref: tm.h_rw_init + steps.dh.delta_h_rw"
    assert source in BASE_YAML
    text = BASE_YAML.replace(source, '        h_rw_ref: "2.5[0:1]"')
    path.write_text(text, encoding="utf-8")
    line = text.split("\n").index('        h_rw_ref: "2.5[0:1]"') + 1
    expected = f"{path}:{line}:19: step 'h_ref' define 'h_rw_ref': slices apply to arrays only, not to a scalar"
    with pytest.raises(InvalidInput) as info:
        load_procedure(path)
    assert expected in str(info.value).split("\n")


def test_non_utf8_procedure_is_refused_cleanly(tmp_path):
    path = tmp_path / "FCP-AC0600.yaml"
    path.write_bytes(BASE_YAML.encode("utf-8").replace(b"title: In-flight", b"title: \xe9In-flight", 1))
    offset = len(BASE_YAML[:BASE_YAML.index("In-flight")].encode("utf-8"))
    with pytest.raises(InvalidInput) as info:
        load_procedure(path)
    assert str(info.value) == f"{path}: not UTF-8 text (byte {offset}): save the file as UTF-8"


# -- TM files: reader and queries ---------------------------------------------------------------------------
def small_tm(base: str = OBT) -> str:
    """A valid 3-second TM file with every Rosetta mnemonic at 8 Hz and a WOL phase."""
    rows = [",".join([base, *AC0600_MNEMONICS])]
    for k in range(25):
        t = 1190.0 + k / 8.0
        date = repr(t) if base == OBT else f"2004-03-02T07:17:{44.5 + k / 8.0:06.3f}Z"
        phase = "WOLP" if 8 <= k < 16 else "GSEP"
        cells = {"NACW0P00": f"{1e-5 * np.sin(k):.6e}", "NACW0P01": "0.0", "NACW0P02": f"{-2e-5 * k:.6e}",
                 "NACW0G06": "8.74", "NACW0G0I": "11.02", "NACW0G0U": "11.41",
                 "AOCMS_PHASE": phase, "RCS_ORB_STATUS": "ON" if k else "OFF"}
        rows.append(",".join([date, *(cells[m] for m in AC0600_MNEMONICS)]))
    return "\n".join(rows) + "\n"


TM_CELLS = ["", " ", "nan", "NaN", "-nan", "inf", "-inf", "1e400", "1e308", "-1e308", "1e-320", "0", "-0", "+1",
            "1_0", "0x10", "abc", "true", "FALSE", "WOLP", "GSEP", "wolp", "ON", "on", "None", '"', '"a,b"', "a\"b",
            ",", ";", "\t", "\r", "\n", "\x00", "é", "2004-03-02T07:17:44.5Z", "2004-03-02T07:17:44.5",
            "2004-02-30T00:00:00Z", "9999-12-31T23:59:59.999999Z", "0001-01-01T00:00:00Z", "1190.0", "1190.125"]
tm_cell = st.one_of(st.sampled_from(TM_CELLS), st.text(max_size=8), st.floats().map(repr),
                    st.integers(-10**20, 10**20).map(str))


@st.composite
def mutated_tm(draw, base_text: str, cell=tm_cell, max_ops: int = 4) -> str:
    """``base_text`` (CSV) after 1 to ``max_ops`` edits: rows dropped, duplicated, shuffled or
    swapped, cells corrupted or set to NaN or emptied, columns renamed, dropped or added, the text
    truncated or a character flipped, CRLF line ends or a BOM."""
    header, *rows = base_text.rstrip("\n").split("\n")
    table = [header.split(",")] + [row.split(",") for row in rows]
    crlf = bom = False
    text = None
    for _ in range(draw(st.integers(1, max_ops))):
        n = len(table)
        op = draw(st.sampled_from(["drop", "duplicate", "shuffle", "swap", "corrupt", "nan", "empty", "rename",
                                   "drop_column", "extra_field", "truncate", "flip", "crlf", "bom"]))
        i = draw(st.integers(1, n - 1)) if n > 1 else 0
        width = len(table[0])
        j = draw(st.integers(0, width - 1)) if width else 0
        if op == "drop" and n > 1:
            del table[i:i + draw(st.integers(1, 20))]
        elif op == "duplicate":
            table.insert(draw(st.integers(1, n)), list(table[i]))
        elif op == "shuffle" and n > 2:
            k = draw(st.integers(1, n - 1))
            block = table[k:k + draw(st.integers(2, 10))]
            table[k:k + len(block)] = draw(st.permutations(block))
        elif op == "swap" and n > 2:
            k = draw(st.integers(1, n - 1))
            table[i], table[k] = table[k], table[i]
        elif op in ("corrupt", "nan", "empty") and j < len(table[i]):
            table[i][j] = {"corrupt": lambda: draw(cell), "nan": lambda: "nan", "empty": lambda: ""}[op]()
        elif op == "rename" and width:
            table[0][j] = draw(st.one_of(st.sampled_from(["obt", "utc", "time", "", "NACW0P0", "nacw0p00", *MNEMONICS]),
                                         st.text(max_size=10)))
        elif op == "drop_column" and width:
            rows_too = draw(st.booleans())
            for row in table[: n if rows_too else 1]:
                if j < len(row):
                    del row[j]
        elif op == "extra_field":
            table[i].append(draw(cell))
        elif op == "crlf":
            crlf = True
        elif op == "bom":
            bom = True
        elif op in ("truncate", "flip"):
            text = "\n".join(",".join(row) for row in table) + "\n"
            k = draw(st.integers(0, max(len(text) - 1, 0)))
            if op == "truncate":
                text = text[:k]
            elif text:
                text = text[:k] + draw(FLIPPED) + text[k + 1:]
            table = [line.split(",") for line in text.rstrip("\n").split("\n")]
    text = "\n".join(",".join(row) for row in table) + "\n"
    if crlf:
        text = text.replace("\n", "\r\n")
    return ("\ufeff" if bom else "") + text


def check_tm_text(path: Path, data: str | bytes) -> None:
    if isinstance(data, bytes):
        path.write_bytes(data)
    else:
        path.write_text(data, encoding="utf-8", newline="")
    try:
        tm = read_tm_csv(path, TM_DEFS)
    except TelemetryError as exc:
        assert exc.problems and all(p.file == str(path) and p.message for p in exc.problems), exc.problems
        assert all(p.line is None or p.line >= 1 for p in exc.problems)
        return
    assert isinstance(tm, TmFile)
    assert tm.base in (OBT, UTC)
    assert tm.times.size >= 1 and np.all(np.isfinite(tm.times)) and np.all(np.diff(tm.times) > 0)
    assert np.all(np.diff(tm.lines) > 0) and tm.lines[0] >= 2
    for column in tm.columns.values():
        assert column.values.shape == column.present.shape == tm.times.shape
    # what was read can be queried: a value or a TelemetryError, nothing else
    telemetry = Telemetry([tm])
    start = TimePoint(float(tm.times[0]) + 0.5, tm.base)
    queries = []
    for mnemonic in tm.columns:
        queries += [lambda m=mnemonic: telemetry.snapshot(m, "latest"), lambda m=mnemonic: telemetry.snapshot(m, "first"),
                    lambda m=mnemonic: telemetry.snapshot(m, "at", start)]
    queries += [lambda: telemetry.window("NACW0P02", start, 1.0, 8.0),
                lambda: telemetry.window("NACW0P00", TimePoint(float(tm.times[0]), tm.base), 2.0, 8.0),
                lambda: telemetry.event("AOCMS_PHASE", lambda v: v == "WOLP", "WOL entry"),
                lambda: telemetry.event("NACW0P02", lambda v: v < -1e-4, "rate below -1e-4 rad/s", start)]
    for query in queries:
        try:
            query()
        except TelemetryError as exc:
            assert exc.problems and all(p.message for p in exc.problems)


SMALL_OBT_TM = small_tm(OBT)
SMALL_UTC_TM = small_tm(UTC)


def test_the_unmutated_small_tm_files_are_valid(tmp_path):
    for base, text in ((OBT, SMALL_OBT_TM), (UTC, SMALL_UTC_TM)):
        path = tmp_path / f"{base}.csv"
        path.write_text(text, encoding="utf-8")
        tm = read_tm_csv(path, TM_DEFS)
        assert tm.base == base and tm.times.size == 25
        window = Telemetry([tm]).window("NACW0P02", TimePoint(float(tm.times[0]), base), 3.0, 8.0)
        assert window.times.size == 25


@fuzz_settings(max_examples=150)
@given(data=st.one_of(mutated_tm(SMALL_OBT_TM), mutated_tm(SMALL_UTC_TM)))
@example(data=SMALL_OBT_TM.replace("1190.0,", "-1e308,", 1).replace("1190.125,", "1e308,", 1))
@example(data=SMALL_OBT_TM.replace("1190.25,", "1190.2500001,", 1))
def test_mutated_tm_gives_a_tm_file_or_a_telemetry_error(tmp_path, data):
    check_tm_text(fresh_dir(tmp_path) / "tm.csv", data)


@fuzz_settings(max_examples=40)
@given(data=st.one_of(st.text(max_size=300), st.binary(max_size=300),
                      st.lists(st.lists(tm_cell, max_size=10), max_size=10).map(
                          lambda rows: "\n".join(",".join(r) for r in [["obt", *MNEMONICS[:3]]] + rows))))
def test_random_tm_text_gives_a_tm_file_or_a_telemetry_error(tmp_path, data):
    check_tm_text(fresh_dir(tmp_path) / "tm.csv", data)


# -- end to end: fcp run on a mutated pass TM ---------------------------------------------------------------
RUN_ARGS = ["run", str(AC0600), "--param", "mode=out_of_plane"]
# The execution phase's verify steps count their `within` from the release of the TC they follow (the
# TC history of the TM), so the pre-pass kept before the pass no longer matters; its last 40 s keep
# the file small.
PRE_PASS_KEPT_S = 40.0


@pytest.fixture(scope="module")
def pass_tm(tmp_path_factory) -> str:
    """The dry run's simulated preparation and execution TM merged into one file (text), which
    ``fcp run`` completes on (exit 0)."""
    root = tmp_path_factory.mktemp("dry-run")
    # preparation and execution only: the simulated TM is the same as the full dry run's, without
    # the evaluation's cost
    dry = CliRunner().invoke(cli, ["dry-run", str(AC0600), "--param", "mode=out_of_plane", "--phase", "preparation",
                                   "--phase", "execution", "--out", str(root / "dry")], catch_exceptions=False)
    assert dry.exit_code == EXIT_OK, dry.output
    header_p, *prep = (root / "dry" / "tm_simulated_preparation.csv").read_text().rstrip("\n").split("\n")
    header_e, *execution = (root / "dry" / "tm_simulated_execution.csv").read_text().rstrip("\n").split("\n")
    # the pass TM has the TC history columns besides (the releases of the preparation's TCs)
    assert header_e.startswith(header_p + ",")
    pad = "," * (header_e.count(",") - header_p.count(","))
    t_exec = float(execution[0].split(",")[0])
    # the two simulators share the sample at the pass start (OBT 1190 s): keep the execution one
    kept = [row + pad for row in prep if t_exec - PRE_PASS_KEPT_S <= float(row.split(",")[0]) < t_exec]
    assert kept and float(prep[0].split(",")[0]) < t_exec - PRE_PASS_KEPT_S
    text = "\n".join([header_e, *kept, *execution]) + "\n"
    folder = root / "base"
    folder.mkdir()
    (folder / "tm.csv").write_text(text, encoding="utf-8")
    result = run_on(folder)
    assert result.exit_code == EXIT_OK, result.output
    report = json.loads((folder / "run" / "report.json").read_text())
    assert report["status"] == "completed"
    return text


def run_on(folder: Path):
    # approved in the folder's archive, as before any operational run (tests/run/test_approvals.py)
    approval = CliRunner().invoke(cli, ["approve", str(AC0600), "--by", "T. Approver", "--archive", str(folder / "a.sqlite")],
                                  catch_exceptions=False)
    assert approval.exit_code == EXIT_OK, approval.output
    result = CliRunner().invoke(cli, RUN_ARGS + ["--tm", str(folder / "tm.csv"), "--out", str(folder / "run"),
                                             "--archive", str(folder / "a.sqlite")], catch_exceptions=False)
    assert_clean_cli(result)
    assert result.exit_code in (EXIT_OK, EXIT_INVALID, EXIT_HOLD), result.output
    out = folder / "run"
    assert not list(folder.glob(".run.partial-*")), "a partial run folder was left behind"
    if result.exit_code == EXIT_INVALID:
        assert not out.exists(), f"exit 1 but the run folder exists: {result.output}"
    elif result.exit_code == EXIT_OK:
        assert (out / "tc_stack.json").is_file() and (out / "report.json").is_file()
    else:  # a hold check stopped the run: a report, no TC stack
        assert (out / "report.json").is_file() and not (out / "tc_stack.json").exists(), result.output
        assert "STOPPED by hold check" in result.output
    return result


@st.composite
def mutated_pass_tm(draw, text: str) -> str:
    """The pass TM with a targeted mutation (a sample of the acquisition window dropped or NaN,
    the WOL phase removed, the latest wheel momentum out of range) or 1 to 2 random CSV mutations.

    Targeted mutations stop the run before the evaluation (seconds of CPU for the mode fit), so
    they are drawn more often than the random ones."""
    header, *rows = text.rstrip("\n").split("\n")
    columns = header.split(",")
    times = [float(r.split(",", 1)[0]) for r in rows]
    in_window = [i for i, t in enumerate(times) if 1210.0 <= t <= 1310.0]  # t_WOL + 10 s, T_calib 100 s
    kind = draw(st.sampled_from(["window_gap", "window_nan", "no_wol", "momentum", "random"]))
    if kind == "random":
        return draw(mutated_tm(text, max_ops=2))
    if kind == "window_gap":
        i = draw(st.sampled_from(in_window))
        del rows[i]
    elif kind == "window_nan":
        i = draw(st.sampled_from(in_window))
        cells = rows[i].split(",")
        cells[columns.index("NACW0P02")] = "nan"
        rows[i] = ",".join(cells)
    elif kind == "no_wol":
        rows = [r.replace(",WOLP,", ",GSEP,") for r in rows]
    else:  # the sample tm.h_rw_init reads (the latest)
        cells = rows[-1].split(",")
        cells[columns.index("NACW0G06")] = draw(st.sampled_from(["80.0", "-80.0", "1e30", "inf", "nan", "8.9"]))
        rows[-1] = ",".join(cells)
    return "\n".join([header, *rows]) + "\n"


@pytest.mark.slow
@fuzz_settings(max_examples=15)
@given(data=st.data())
def test_fcp_run_on_mutated_tm_exits_cleanly_without_partial_output(tmp_path, pass_tm, data):
    text = data.draw(mutated_pass_tm(pass_tm), label="tm")
    folder = fresh_dir(tmp_path)
    (folder / "tm.csv").write_text(text, encoding="utf-8", newline="")
    run_on(folder)


@pytest.mark.parametrize("kind, expected_exit", [("window_gap", EXIT_INVALID), ("window_nan", EXIT_INVALID),
                                                 ("no_wol", EXIT_HOLD)])
def test_fcp_run_on_targeted_tm_defects(tmp_path, pass_tm, kind, expected_exit):
    header, *rows = pass_tm.rstrip("\n").split("\n")
    index = next(i for i, r in enumerate(rows) if float(r.split(",", 1)[0]) == 1250.0)
    if kind == "window_gap":
        del rows[index]
    elif kind == "window_nan":
        cells = rows[index].split(",")
        cells[header.split(",").index("NACW0P02")] = "nan"
        rows[index] = ",".join(cells)
    else:
        rows = [r.replace(",WOLP,", ",GSEP,") for r in rows]
    (tmp_path / "tm.csv").write_text("\n".join([header, *rows]) + "\n", encoding="utf-8")
    result = run_on(tmp_path)
    assert result.exit_code == expected_exit, result.output


# -- resource bounds: hostile sizes give a message, never minutes, gigabytes or a RecursionError -----------------
# Integers, exponents, nesting and aliases of attacker-chosen size.  Each example either types and
# evaluates to a value no larger than its source, or is refused with a message: the bounds of
# engine/language/expressions/, engine/language/units.py and engine/language/yaml_source.py make every one finish.
from fcp.language.expressions import EvaluationError, ExpressionProblem, Scope, analyse  # noqa: E402
from fcp.language.yaml_source import parse_yaml  # noqa: E402

big_int = st.one_of(st.integers(0, 12), st.integers(0, 10**6), st.sampled_from([9**9, 10**18, 2**1023, 2**1024]))
atom = st.one_of(big_int.map(str), st.sampled_from(["1e308", "1e400", "2.5", "[0]", "[1, 2]", "[[1, 0], [0, 1]]"]))


@st.composite
def hostile_expression(draw) -> str:
    kind = draw(st.sampled_from(["tower", "nested", "unary", "chain", "repeat", "unit", "matrix"]))
    if kind == "tower":
        return " ** ".join(f"({draw(atom)})" for _ in range(draw(st.integers(2, 4))))
    if kind == "nested":
        depth = draw(st.integers(1, 3000))
        opening, closing = draw(st.sampled_from([("(", ")"), ("[", "]"), ("abs(", ")"), ("-(", ")")]))
        return opening * depth + draw(atom) + closing * depth
    if kind == "unary":
        return draw(st.sampled_from(["-", "+", "not ", "- "])) * draw(st.integers(1, 6000)) + draw(atom)
    if kind == "chain":
        operator = draw(st.sampled_from([" + ", " * ", " - ", " ** ", " @ "]))
        return operator.join(draw(atom) for _ in range(draw(st.integers(2, 200))))
    if kind == "repeat":
        return f"{draw(st.sampled_from(['', 'array', 'sum', 'len']))}({draw(atom)} * {draw(atom)} ** {draw(big_int)})"
    if kind == "unit":
        exponent = draw(st.sampled_from(["2", "-1", "0.5", "13", "(9^(9^9))", "9^9", "1e9", "(2)", "12^12"]))
        return f"q(1, '{draw(st.sampled_from(['m', 'km', 'N.m', '(km^12)']))}^{exponent}')"
    size = draw(st.integers(1, 4))
    matrix = "[" + ", ".join("[" + ", ".join(draw(atom) for _ in range(size)) + "]" for _ in range(size)) + "]"
    return f"{draw(st.sampled_from(['inv', 'det', 'transpose']))}({matrix})"


@fuzz_settings(max_examples=150)
@given(source=hostile_expression())
def test_hostile_expressions_are_bounded(source):
    try:
        analysis = analyse(source, Scope())
        with np.errstate(over="ignore", invalid="ignore"):  # numpy's inf and NaN: the checks' subject, not this one
            value = Compiled(source, analysis.tree).evaluate({})
    except (ExpressionProblem, EvaluationError) as exc:
        assert str(exc).strip()
        return
    assert np.size(value) <= len(source), f"{source!r} built {np.size(value)} values"
    if isinstance(value, int):
        assert value.bit_length() <= 1024


@fuzz_settings(max_examples=40)
@given(levels=st.integers(1, 30), width=st.integers(1, 30), nested=st.booleans())
def test_yaml_aliases_are_bounded(levels, width, nested):
    lines = ["a0: &a0 x"]
    for i in range(1, levels):
        items = ", ".join([f"*a{i - 1}"] * width)
        lines.append(f"a{i}: &a{i} " + (f"[{items}]" if nested else "{" + ", ".join(f"k{j}: *a{i - 1}" for j in range(width)) + "}"))
    text = "\n".join(lines) + "\n"
    # values the document expands to: a list holds its items, a mapping its keys and values
    sizes = [1]
    for _ in range(1, levels):
        sizes.append(1 + width * (sizes[-1] if nested else 1 + sizes[-1]))
    expanded = 1 + sum(1 + size for size in sizes)
    try:
        data, _ = parse_yaml(text, "f.yaml")
    except InvalidInput as exc:
        assert "YAML aliases expand this value to more than 200,000 values (limit)" in str(exc)
        assert expanded > 200_000  # refused only where the document is that large
    else:
        assert expanded <= 200_000 and len(data) == levels
