"""Parsing: an expression's source to a checked Python :mod:`ast` tree, within the bounds.

:func:`parse` checks the source against fcp's syntax (:mod:`fcp.language.expressions.syntax`,
which owns every syntax message), lets Python's own parser build the tree from the tokens, and
makes sure both read it alike: where they would not (``-2 ** 2`` and ``2 ** 3 ** 2`` group
differently, ``a + b is none`` tests ``b``), the expression is refused until brackets say which is
meant.  The tree holds only the nodes of :data:`NODES`: literals, names, ``a.b``, indices and
slices, calls, the operators; ``true``/``false``/``none`` are constants.  Two nodes of fcp's own
keep what the syntax has and Python has not: :class:`Filter` (``x|abs``) and :class:`Test`
(``x is defined``) -- both refused by the analysis and the evaluation, each in its words.
"""
from __future__ import annotations

import ast
from functools import lru_cache

from fcp.language.expressions.syntax import (Grammar, Shape, SyntaxProblem, Token, check_nesting, children,
                                             depth_exceeds, tokens)
from fcp.language.expressions.types import ExpressionProblem

# ------------------------------------------------------------------------------------------------
# bounds: every expression is parsed, typed and evaluated in bounded time and memory
# ------------------------------------------------------------------------------------------------
MAX_SOURCE = 4000  # characters of one expression
MAX_NESTING = 30  # brackets, and unary operators in a row, nested (the grammar recurses on each)
MAX_DEPTH = 50  # operators, calls and subscripts nested in the parsed expression
MAX_INT_BITS = 1024  # integers beyond the float range (about 1.8e308) are refused


class Filter(ast.expr):
    """``value | name(args)``: a Jinja filter, which fcp expressions do not have."""

    _fields = ("value", "args", "keywords")

    def __init__(self, value: ast.expr, name: str, args=(), keywords=()):
        super().__init__(value=value, args=list(args), keywords=list(keywords))
        self.name = name


class Test(ast.expr):
    """``value is name``: a Jinja test other than ``is none``, which fcp expressions do not have."""

    _fields = ("value",)

    def __init__(self, value: ast.expr, name: str):
        super().__init__(value=value)
        self.name = name


_OPERATORS = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.FloorDiv, ast.Mod, ast.Pow, ast.MatMult, ast.BitOr,
              ast.USub, ast.UAdd, ast.Not, ast.And, ast.Or, ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE,
              ast.In, ast.NotIn, ast.Is, ast.IsNot, ast.Load)
NODES = (ast.Constant, ast.Name, ast.Attribute, ast.Subscript, ast.Slice, ast.Tuple, ast.List, ast.Dict, ast.Call,
         ast.Starred, ast.keyword, ast.BinOp, ast.UnaryOp, ast.BoolOp, ast.Compare, ast.IfExp, Filter, Test,
         *_OPERATORS)
_LITERAL_NAMES = {"true": True, "false": False, "none": None}


def parse(source: str) -> ast.expr:
    """Parse ``source`` as one expression; raise ExpressionProblem on syntax errors."""
    if not isinstance(source, str) or not source.strip():
        raise ExpressionProblem("empty expression")
    if len(source) > MAX_SOURCE:
        raise ExpressionProblem(f"expression of {len(source)} characters (limit {MAX_SOURCE}): split it into defines")
    return _parse(source)


def shortened(source: str, limit: int = 60) -> str:
    return source if len(source) <= limit else source[:limit] + "..."


@lru_cache(maxsize=2048)
def _parse(source: str) -> ast.expr:
    # cached: the validator reads some expressions twice (the steps a telemetry need waits for);
    # the tree is never modified afterwards
    found = tokens(source)
    if not found or found[-1].type != "error":  # the nesting of what could not be cut is not known
        try:
            check_nesting(found, MAX_NESTING)
        except ExpressionProblem as exc:
            raise ExpressionProblem(f"invalid expression '{shortened(source)}': {exc}") from None
    try:
        grammar = Grammar(found)
        shape = grammar.expression()
    except SyntaxProblem as exc:
        raise ExpressionProblem(f"invalid expression '{source}': {exc}") from None
    except RecursionError:  # a safety net: check_nesting keeps the grammar well within the limit
        raise ExpressionProblem(f"invalid expression '{shortened(source)}': nested too deeply "
                                f"(limit {MAX_NESTING} levels): split it into defines") from None
    if len(found) > MAX_DEPTH and depth_exceeds(shape, MAX_DEPTH):  # a tree is never deeper than it has tokens
        raise ExpressionProblem(f"invalid expression '{shortened(source)}': more than {MAX_DEPTH} operations "
                                "nested: split it into defines")
    return _PythonTree(source, found, shape, grammar).build()


class _PythonTree:
    """Python's tree of an expression the grammar accepted, checked to mean what the grammar read."""

    def __init__(self, source: str, found: list[Token], shape: Shape, grammar: Grammar):
        self.source = source
        self.shape = shape
        self.maybe_jinja_only = grammar.jinja_only
        # Python reads the tokens, one space apart: line breaks are spaces, strings are spelled as
        # Python spells them, x.0 is x[0], and a name Python reserves (x.lambda) is a stand-in
        # restored in the tree; offsets (in UTF-8 bytes, as ast counts) find the '|' and 'is' tokens
        spelled: dict[int, str] = {}
        self.restored: dict[str, str] = {}
        if grammar.keywords:
            prefix = "_fcp_"
            while any(token.type == "name" and token.value.startswith(prefix) for token in found):
                prefix = "_" + prefix
            for i in grammar.keywords:
                spelled[i] = f"{prefix}{i}"
                self.restored[spelled[i]] = found[i].value
        for i in grammar.dot_indices:
            spelled[i - 1], spelled[i] = "", f"[{found[i].text}]"
        self.tokens: list[tuple[int, Token]] = []
        parts, offset = [], 0
        for i, token in enumerate(found):
            if i in spelled:
                text = spelled[i]
            else:
                text = repr(token.value) if token.type == "string" else token.text
            self.tokens.append((offset, token))
            parts.append(text)
            offset += len(text.encode("utf-8")) + 1
        self.text = " ".join(parts)

    def build(self) -> ast.expr:
        jinja_only = _jinja_only(self.shape) if self.maybe_jinja_only else None
        try:
            tree = ast.parse(self.text, mode="eval").body
        except (SyntaxError, ValueError, MemoryError, RecursionError):
            tree = None
        if tree is None or jinja_only is not None and jinja_only[0] in ("concat", "condexpr", "test-arguments"):
            return self._not_python(jinja_only)
        if jinja_only or self.restored or any(t.type == "name" and t.value in _LITERAL_NAMES for _, t in self.tokens):
            tree = self._normalised(tree)
        if jinja_only is None and not _same(self.shape, tree):
            raise ExpressionProblem(f"invalid expression '{shortened(self.source)}': {_ambiguity(self.shape)}")
        if jinja_only is not None:  # not compared with the grammar's reading: every node is checked
            for node in ast.walk(tree):
                if not isinstance(node, NODES):
                    raise ExpressionProblem(f"'{type(node).__name__}' expressions are not supported in fcp expressions")
        return tree

    def _not_python(self, jinja_only: tuple | None) -> ast.expr:
        """What the syntax has and Python has not: refused with the message the analysis gave."""
        kind = jinja_only[0] if jinja_only else None
        if kind == "concat":
            raise ExpressionProblem("'Concat' expressions are not supported in fcp expressions")
        if kind == "condexpr":
            raise ExpressionProblem("a conditional expression needs an else branch")
        if kind == "test-arguments":
            raise ExpressionProblem("the test 'is none' takes no arguments")
        if kind == "filter":
            return Filter(ast.Constant(None), jinja_only[1])
        if kind == "test":
            return Test(ast.Constant(None), jinja_only[1])
        # e.g. 'a[]', which the grammar reads as an index by nothing
        raise ExpressionProblem(f"invalid expression '{shortened(self.source)}': invalid syntax")

    def _normalised(self, tree: ast.expr) -> ast.expr:
        """``true``/``false``/``none`` as constants, the names Python reserves restored, ``|`` as
        :class:`Filter` and ``is`` other than ``is none`` as :class:`Test`."""
        tokens_, restored = self.tokens, self.restored

        def token_after(offset: int, kind: str, value=None) -> int:
            return next(i for i, (at, token) in enumerate(tokens_)
                        if at >= offset and token.type == kind and (value is None or token.value == value))

        def name_after(i: int) -> str:
            i += 1
            if tokens_[i][1].type == "name" and tokens_[i][1].value == "not":
                i += 1
            name = tokens_[i][1].value
            while i + 2 < len(tokens_) and tokens_[i + 1][1].type == "dot":
                i += 2
                name += "." + tokens_[i][1].value
            return name

        class Normaliser(ast.NodeTransformer):
            def visit_Name(self, node):
                if node.id in _LITERAL_NAMES:
                    return ast.copy_location(ast.Constant(_LITERAL_NAMES[node.id]), node)
                node.id = restored.get(node.id, node.id)
                return node

            def visit_Attribute(self, node):
                self.generic_visit(node)
                node.attr = restored.get(node.attr, node.attr)
                return node

            def visit_BinOp(self, node):
                self.generic_visit(node)
                if not isinstance(node.op, ast.BitOr):
                    return node
                name = name_after(token_after(node.left.end_col_offset, "pipe"))
                arguments = (node.right.args, node.right.keywords) if isinstance(node.right, ast.Call) else ()
                return ast.copy_location(Filter(node.left, name, *arguments), node)

            def visit_Compare(self, node):
                self.generic_visit(node)
                start = node.left.end_col_offset
                for op, operand in zip(node.ops, node.comparators):
                    if isinstance(op, (ast.Is, ast.IsNot)):
                        name = name_after(token_after(start, "name", "is"))
                        if name != "none":  # 'is None' too: the one test is written in lower case
                            return ast.copy_location(Test(node.left, name), node)
                    start = operand.end_col_offset
                return node

        return Normaliser().visit(tree)


def _jinja_only(shape: Shape) -> tuple | None:
    """The first construct of the grammar's reading that Python reads otherwise or not at all
    (``x|abs``, ``x is defined``, ``a ~ b``, ``a if b``), in the order the analysis meets them."""
    for node in _walk(shape):
        kind = node[0]
        if kind == "filter":
            return ("filter", node[2])
        if kind == "test":
            if node[2] != "none":
                return ("test", node[2])
            if any(node[3:5]) or any(x is not None for x in node[5:7]):
                return ("test-arguments",)
        if kind == "concat":
            return ("concat",)
        if kind == "condexpr" and node[3] is None:
            return ("condexpr",)
    return None


# ------------------------------------------------------------------------------------------------
# the grammar's reading against Python's
# ------------------------------------------------------------------------------------------------
_BINARY = {"add": ast.Add, "sub": ast.Sub, "mul": ast.Mult, "div": ast.Div, "floordiv": ast.FloorDiv,
           "mod": ast.Mod, "pow": ast.Pow, "matmul": ast.MatMult}
_UNARY = {"neg": ast.USub, "pos": ast.UAdd, "not": ast.Not}
_COMPARE = {"eq": ast.Eq, "ne": ast.NotEq, "lt": ast.Lt, "lteq": ast.LtE, "gt": ast.Gt, "gteq": ast.GtE,
            "in": ast.In, "notin": ast.NotIn}


def _flat(shape: Shape, kind: str) -> list:
    """The operands of a chain of ``and`` (or ``or``): Python keeps them in one list."""
    if isinstance(shape, tuple) and shape[0] == kind:
        return _flat(shape[1], kind) + _flat(shape[2], kind)
    return [shape]


def _flat_python(node: ast.expr, op: type) -> list:
    if isinstance(node, ast.BoolOp) and isinstance(node.op, op):
        return [part for value in node.values for part in _flat_python(value, op)]
    return [node]


def _is_none_test(shape: Shape) -> bool:
    return isinstance(shape, tuple) and shape[0] == "test" and shape[2] == "none"


def _same(shape: Shape | None, node: ast.AST | None) -> bool:
    """Whether the grammar's reading and Python's tree are the same expression."""
    if shape is None or node is None:
        return shape is None and node is None
    kind = shape[0]
    if kind == "const":
        return isinstance(node, ast.Constant) and type(node.value) is type(shape[1]) and node.value == shape[1]
    if kind == "name":
        return isinstance(node, ast.Name) and node.id == shape[1]
    if kind == "getattr":
        return isinstance(node, ast.Attribute) and node.attr == shape[2] and _same(shape[1], node.value)
    if kind == "getitem":
        return isinstance(node, ast.Subscript) and _same(shape[1], node.value) and _same(shape[2], node.slice)
    if kind == "slice":
        return (isinstance(node, ast.Slice) and _same(shape[1], node.lower) and _same(shape[2], node.upper)
                and _same(shape[3], node.step))
    if kind in ("list", "tuple"):
        wanted = ast.List if kind == "list" else ast.Tuple
        return (isinstance(node, wanted) and len(node.elts) == len(shape[1])
                and all(_same(s, n) for s, n in zip(shape[1], node.elts)))
    if kind == "dict":
        return (isinstance(node, ast.Dict) and len(node.keys) == len(shape[1])
                and all(_same(k, nk) and _same(v, nv) for (k, v), nk, nv in zip(shape[1], node.keys, node.values)))
    if kind == "call":
        _, func, args, kwargs, dyn_args, dyn_kwargs = shape
        wanted = [(False, arg) for arg in args] + ([(True, dyn_args)] if dyn_args is not None else [])
        keywords = [*kwargs, *([(None, dyn_kwargs)] if dyn_kwargs is not None else [])]
        return (isinstance(node, ast.Call) and _same(func, node.func) and len(node.args) == len(wanted)
                and all(isinstance(n, ast.Starred) == starred and _same(s, n.value if starred else n)
                        for (starred, s), n in zip(wanted, node.args))
                and len(node.keywords) == len(keywords)
                and all(k == n.arg and _same(v, n.value) for (k, v), n in zip(keywords, node.keywords)))
    if kind in ("and", "or"):
        op = ast.And if kind == "and" else ast.Or
        wanted, found = _flat(shape, kind), _flat_python(node, op)
        return len(wanted) == len(found) > 1 and all(_same(s, n) for s, n in zip(wanted, found))
    if kind == "not" and _is_none_test(shape[1]) and isinstance(node, ast.Compare):  # 'x is not none'
        return (len(node.ops) == 1 and isinstance(node.ops[0], ast.IsNot)
                and _same(("const", None), node.comparators[0]) and _same(shape[1][1], node.left))
    if kind == "test":  # 'is none' (any other test is not compared)
        return (isinstance(node, ast.Compare) and len(node.ops) == 1 and isinstance(node.ops[0], ast.Is)
                and _same(("const", None), node.comparators[0]) and _same(shape[1], node.left))
    if kind in _UNARY:
        return isinstance(node, ast.UnaryOp) and isinstance(node.op, _UNARY[kind]) and _same(shape[1], node.operand)
    if kind in _BINARY:
        return (isinstance(node, ast.BinOp) and isinstance(node.op, _BINARY[kind]) and _same(shape[1], node.left)
                and _same(shape[2], node.right))
    if kind == "compare":
        return (isinstance(node, ast.Compare) and len(node.ops) == len(shape[2]) and _same(shape[1], node.left)
                and all(isinstance(op, _COMPARE[o]) and _same(s, n)
                        for (o, s), op, n in zip(shape[2], node.ops, node.comparators)))
    if kind == "condexpr":
        return (isinstance(node, ast.IfExp) and _same(shape[1], node.test) and _same(shape[2], node.body)
                and _same(shape[3], node.orelse))
    return False


def _ambiguity(shape: Shape) -> str:
    """What to write instead of an expression the grammar and Python group differently."""
    kinds = {node[0] for node in _walk(shape)}
    if "pow" in kinds:
        return ("ambiguous without brackets: write (-a) ** b or -(a ** b), and (a ** b) ** c or a ** (b ** c)")
    if "test" in kinds:
        return "ambiguous without brackets: put brackets around what 'is none' tests, e.g. (a - b) is none"
    return "ambiguous without brackets: write brackets around each operation"  # pragma: no cover


def _walk(shape: Shape):
    """The nodes of the grammar's reading, parents before children, left to right."""
    stack = [shape]
    while stack:
        node = stack.pop()
        yield node
        stack.extend(reversed(children(node)))
