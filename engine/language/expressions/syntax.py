"""The syntax of fcp expressions, and every message about it.

fcp expressions are written in Jinja's expression syntax (``true``/``none`` literals, ``x is none``,
``a if b else c``, ``m[1, 2]``, ``w[:, 0]``) plus the matrix product ``a @ b``; Python's parser
(:mod:`fcp.language.expressions.parsing`) builds the tree.  This module owns what that syntax
accepts and what it says when it refuses: :func:`tokens` cuts a source into the tokens of the
syntax (and says ``unexpected char '$' at 4``), :func:`check_nesting` bounds nested brackets and
unary operators before any recursion, and :class:`Grammar` reads the tokens as the syntax's
grammar does -- it reports the first mistake in the words procedure authors have always read
(``unexpected end of the expression, expected ','``, ``unexpected text after the expression:
'2'``) and gives the structure it read (:data:`Shape`), which the parser compares with Python's
tree so that an accepted expression means one thing.
"""
from __future__ import annotations

import keyword
import re
from typing import Any, NamedTuple

from fcp.language.expressions.types import ExpressionProblem

# Shape: the structure the grammar read, as nested tuples ``(kind, *parts)``: ('const', value),
# ('name', id), ('getattr', node, attr), ('getitem', node, arg), ('slice', start, stop, step),
# ('call', node, args, kwargs, dyn_args, dyn_kwargs) with kwargs ((key, value), ...), ('filter'|
# 'test', node, name, args, kwargs, dyn_args, dyn_kwargs), ('not'|'neg'|'pos', node), ('and'|'or'|
# 'add'|'sub'|'mul'|'div'|'floordiv'|'mod'|'pow'|'matmul', left, right), ('compare', expr,
# ((op, expr), ...)), ('concat', items), ('condexpr', test, expr1, expr2 or None), ('list'|'tuple',
# items), ('dict', ((key, value), ...)).
Shape = tuple


class Token(NamedTuple):
    type: str  # name, integer, float, string, an operator's name (add, lparen, ...), end, eof, error
    value: Any  # the name, the number, the string's characters, the operator; the message of an error
    text: str  # as written (a string: with its quotes)


class SyntaxProblem(Exception):
    """A syntax error, in the words of fcp's syntax (the caller adds the source)."""


_OPERATORS = {
    "+": "add", "-": "sub", "/": "div", "//": "floordiv", "*": "mul", "%": "mod", "**": "pow", "~": "tilde",
    "[": "lbracket", "]": "rbracket", "(": "lparen", ")": "rparen", "{": "lbrace", "}": "rbrace", "==": "eq",
    "!=": "ne", ">": "gt", ">=": "gteq", "<": "lt", "<=": "lteq", "=": "assign", ".": "dot", ":": "colon",
    "|": "pipe", ",": "comma", ";": "semicolon", "@": "matmul",
}
_SYMBOLS = {kind: symbol for symbol, kind in _OPERATORS.items() if kind != "matmul"}
_END = re.compile(r"-\}\}\s*|\}\}")  # the end of a Jinja print statement, where no bracket is open
# one token at a position, the first alternative that matches (a float before an integer before a name);
# digits are ASCII digits (Python's int() and float() would read others too)
_TOKEN = re.compile(
    r"(?P<space>\s+)"
    r"|(?P<float>(?<!\.)(?:[0-9]+_)*[0-9]+(?:(?:\.(?:[0-9]+_)*[0-9]+)?e[+\-]?(?:[0-9]+_)*[0-9]+|\.(?:[0-9]+_)*[0-9]+))"
    r"|(?P<integer>0b(?:_?[0-1])+|0o(?:_?[0-7])+|0x(?:_?[0-9a-f])+|[1-9](?:_?[0-9])*|0(?:_?0)*)"
    r"|(?P<name>\w+)"
    r"""|(?P<string>'[^'\\]*(?:\\.[^'\\]*)*'|"[^"\\]*(?:\\.[^"\\]*)*")"""
    r"|(?P<operator>" + "|".join(re.escape(op) for op in sorted(_OPERATORS, key=len, reverse=True)) + ")",
    re.IGNORECASE | re.DOTALL)
_NEWLINE = re.compile(r"(\r\n|\r|\n)")
_CLOSING = {"(": ")", "[": "]", "{": "}"}


def tokens(source: str) -> list[Token]:
    """The tokens of ``source``.  A mistake the tokens show (an unknown character, an unbalanced
    bracket) ends the list as a token of type ``error``: it is reported when the grammar reaches
    it, so that a mistake before it is reported first."""
    lines = _NEWLINE.split(source)[::2]
    if lines[-1] == "":  # one line break at the end is not part of the expression
        del lines[-1]
    source = "\n".join(lines)
    found: list[Token] = []
    pos, end, open_brackets = 0, len(source), []
    match = _TOKEN.match
    while pos < end:
        if not open_brackets and source[pos] in "-}" and (m := _END.match(source, pos)):
            found.append(Token("end", m.group(), m.group()))
            break  # what follows is not an expression: the grammar stops here
        m = match(source, pos)
        try:
            if m is None:
                raise SyntaxProblem(f"unexpected char {source[pos]!r} at {pos}")
            kind, text = m.lastgroup, m.group()
            if kind == "name":
                if not text.isidentifier():
                    raise SyntaxProblem("Invalid character in identifier")
                found.append(Token("name", text, text))
            elif kind == "operator":
                if text in _CLOSING:
                    open_brackets.append(_CLOSING[text])
                elif text in ")]}":
                    if not open_brackets:
                        raise SyntaxProblem(f"unexpected '{text}'")
                    expected = open_brackets.pop()
                    if expected != text:
                        raise SyntaxProblem(f"unexpected '{text}', expected '{expected}'")
                found.append(Token(_OPERATORS[text], text, text))
            elif kind == "integer":
                found.append(Token("integer", int(text.replace("_", ""), 0), text))
            elif kind == "float":
                found.append(Token("float", float(text.replace("_", "")), text))
            elif kind == "string":
                found.append(Token("string", _unescape(text[1:-1]), text))
        except SyntaxProblem as exc:
            found.append(Token("error", str(exc), ""))
            break
        pos = m.end()
    return found


def _unescape(body: str) -> str:
    """The characters of a string literal: backslash escapes as in Python."""
    try:
        return body.encode("ascii", "backslashreplace").decode("unicode-escape")
    except UnicodeDecodeError as exc:
        raise SyntaxProblem(str(exc).split(":")[-1].strip()) from None


def describe(token: Token) -> str:
    """A token as the messages name it: a name itself, an operator by its symbol."""
    if token.type == "name":
        return token.value
    return _SYMBOLS.get(token.type) or {"end": "end of print statement", "eof": "end of the expression"}.get(token.type, token.type)


# ------------------------------------------------------------------------------------------------
# nesting: bounded before any recursion
# ------------------------------------------------------------------------------------------------
_OPEN, _CLOSE = ("lparen", "lbracket", "lbrace"), ("rparen", "rbracket", "rbrace")
_AFTER_OPERAND = ("name", "integer", "float", "string", "rparen", "rbracket", "rbrace")
_KEYWORDS = ("not", "and", "or", "in", "if", "else", "is")


def check_nesting(found: list[Token], limit: int) -> None:
    """Refuse more than ``limit`` nested brackets and unary operators (``((((1))))``, ``- - - 1``,
    ``not not x``): the grammar, the analysis and the evaluation recurse on each."""
    runs: list[int] = []  # unary operators in a row, per open bracket
    run = 0
    previous = None
    for token in found:
        kind = token.type
        if kind in _OPEN:
            runs.append(run)
            run = 0
        elif kind in _CLOSE:
            if runs:
                runs.pop()
            run = 0
        elif (kind in ("sub", "add") and previous not in _AFTER_OPERAND) or (kind == "name" and token.value == "not"):
            run += 1
        else:
            run = 0
        previous = kind if not (kind == "name" and token.value in _KEYWORDS) else "keyword"
        if len(runs) + sum(runs) + run > limit:
            raise ExpressionProblem(f"nested more than {limit} levels deep (brackets and unary operators): "
                                    "split it into defines")


# ------------------------------------------------------------------------------------------------
# the grammar
# ------------------------------------------------------------------------------------------------
_COMPARE = ("eq", "ne", "lt", "lteq", "gt", "gteq")
_MATH1 = ("add", "sub")
_MATH2 = ("mul", "div", "floordiv", "mod", "matmul")  # '@' at the precedence of '*', as in Python
_LITERALS = {"true": True, "True": True, "false": False, "False": False, "none": None, "None": None}


class TokenStream:
    """The tokens as the grammar reads them: the current one, one more looked at ahead, and the
    messages of a token that is not the one expected."""

    def __init__(self, found: list[Token]):
        self.tokens = found
        self.i = -1
        self.current = Token("initial", "", "")
        self.advance()

    def advance(self) -> Token:
        passed = self.current
        self.i += 1
        self.current = self.tokens[self.i] if self.i < len(self.tokens) else Token("eof", "", "")
        if self.current.type == "error":
            raise SyntaxProblem(self.current.value)
        return passed

    def look(self) -> Token:
        after = self.tokens[self.i + 1] if self.i + 1 < len(self.tokens) else Token("eof", "", "")
        if after.type == "error":
            raise SyntaxProblem(after.value)
        return after

    def at(self, kind: str, value: str | None = None) -> bool:
        return self.current.type == kind and (value is None or self.current.value == value)

    def skip_if(self, kind: str, value: str | None = None) -> bool:
        if self.at(kind, value):
            self.advance()
            return True
        return False

    def expect(self, kind: str) -> Token:
        if not self.at(kind):
            expected = _SYMBOLS.get(kind, kind)
            if self.current.type == "eof":
                raise SyntaxProblem(f"unexpected end of the expression, expected {expected!r}")
            raise SyntaxProblem(f"expected token {expected!r}, got {describe(self.current)!r}")
        return self.advance()

    def fail_here(self) -> None:
        raise SyntaxProblem(f"unexpected {describe(self.current)!r}")


class Grammar(TokenStream):
    """Reads tokens by the grammar of fcp expressions, by recursive descent: one method per level
    of precedence, from ``a if b else c`` (lowest) down to literals, names, calls, indices and the
    postfix ``| filter`` and ``is test``.  It builds no tree -- only the :data:`Shape` of what it
    read -- and raises :class:`SyntaxProblem` at the first mistake."""

    def __init__(self, found: list[Token]):
        self.jinja_only = False  # read a filter, a test, '~' or 'a if b' (which Python reads otherwise)
        self.keywords: list[int] = []  # tokens read as names that Python reserves (x.lambda, x.in)
        self.dot_indices: list[int] = []  # tokens 'N' of x.N, which Python writes x[N]
        super().__init__(found)

    # -- one expression -----------------------------------------------------------------------------
    def expression(self) -> Shape:
        """The whole source as one expression; text after it is a mistake."""
        shape = self.condexpr()
        if self.current.type != "eof":
            raise ExpressionProblem(f"unexpected text after the expression: '{self.current.value}'")
        return shape

    def condexpr(self) -> Shape:
        expr1 = self.or_()
        while self.skip_if("name", "if"):
            expr2 = self.or_()
            expr3 = self.condexpr() if self.skip_if("name", "else") else None
            self.jinja_only |= expr3 is None
            expr1 = ("condexpr", expr2, expr1, expr3)
        return expr1

    def or_(self) -> Shape:
        left = self.and_()
        while self.skip_if("name", "or"):
            left = ("or", left, self.and_())
        return left

    def and_(self) -> Shape:
        left = self.not_()
        while self.skip_if("name", "and"):
            left = ("and", left, self.not_())
        return left

    def not_(self) -> Shape:
        if self.skip_if("name", "not"):
            return ("not", self.not_())
        return self.compare()

    def compare(self) -> Shape:
        expr = self.math1()
        ops = []
        while True:
            if self.current.type in _COMPARE:
                ops.append((self.advance().type, self.math1()))
            elif self.skip_if("name", "in"):
                ops.append(("in", self.math1()))
            elif self.at("name", "not") and self.look().type == "name" and self.look().value == "in":
                self.advance()
                self.advance()
                ops.append(("notin", self.math1()))
            else:
                break
        return ("compare", expr, tuple(ops)) if ops else expr

    def math1(self) -> Shape:
        left = self.concat()
        while self.current.type in _MATH1:
            left = (self.advance().type, left, self.concat())
        return left

    def concat(self) -> Shape:
        items = [self.math2()]
        while self.skip_if("tilde"):
            items.append(self.math2())
        if len(items) == 1:
            return items[0]
        self.jinja_only = True
        return ("concat", tuple(items))

    def math2(self) -> Shape:
        left = self.pow()
        while self.current.type in _MATH2:
            left = (self.advance().type, left, self.pow())
        return left

    def pow(self) -> Shape:
        left = self.unary()
        while self.skip_if("pow"):
            left = ("pow", left, self.unary())
        return left

    def unary(self, with_filter: bool = True) -> Shape:
        if self.skip_if("sub"):
            node = ("neg", self.unary(False))
        elif self.skip_if("add"):
            node = ("pos", self.unary(False))
        else:
            node = self.primary()
        node = self.postfix(node)
        return self.filters_and_tests(node) if with_filter else node

    def primary(self) -> Shape:
        token = self.current
        if token.type == "name":
            self.advance()
            if token.value in _LITERALS:
                return ("const", _LITERALS[token.value])
            if keyword.iskeyword(token.value):
                self.keywords.append(self.i - 1)
            return ("name", token.value)
        if token.type == "string":
            parts = [self.advance().value]
            while self.at("string"):  # 'a' 'b' is 'ab'
                parts.append(self.advance().value)
            return ("const", "".join(parts))
        if token.type in ("integer", "float"):
            return ("const", self.advance().value)
        if token.type == "lparen":
            self.advance()
            node = self.tuple_in_parentheses()
            self.expect("rparen")
            return node
        if token.type == "lbracket":
            return self.list_()
        if token.type == "lbrace":
            return self.dict_()
        self.fail_here()

    def tuple_in_parentheses(self) -> Shape:
        items: list = []
        is_tuple = False
        while True:
            if items:
                self.expect("comma")
            if self.current.type in ("rparen", "end"):
                break
            items.append(self.condexpr())
            if not self.at("comma"):
                break
            is_tuple = True
        return items[0] if items and not is_tuple else ("tuple", tuple(items))

    def list_(self) -> Shape:
        self.expect("lbracket")
        items: list = []
        while not self.at("rbracket"):
            if items:
                self.expect("comma")
            if self.at("rbracket"):
                break
            items.append(self.condexpr())
        self.expect("rbracket")
        return ("list", tuple(items))

    def dict_(self) -> Shape:
        self.expect("lbrace")
        items: list = []
        while not self.at("rbrace"):
            if items:
                self.expect("comma")
            if self.at("rbrace"):
                break
            key = self.condexpr()
            self.expect("colon")
            items.append((key, self.condexpr()))
        self.expect("rbrace")
        return ("dict", tuple(items))

    # -- postfix: .name, [index], (arguments), | filter, is test ---------------------------------
    def postfix(self, node: Shape) -> Shape:
        while True:
            if self.current.type in ("dot", "lbracket"):
                node = self.subscript(node)
            elif self.at("lparen"):
                node = ("call", node, *self.call_arguments())
            else:
                return node

    def filters_and_tests(self, node: Shape) -> Shape:
        while True:
            if self.at("pipe"):
                node = self.filter(node)
            elif self.at("name", "is"):
                node = self.test(node)
            elif self.at("lparen"):
                node = ("call", node, *self.call_arguments())
            else:
                return node

    def subscript(self, node: Shape) -> Shape:
        token = self.advance()
        if token.type == "dot":
            attribute = self.advance()
            if attribute.type == "name":
                if keyword.iskeyword(attribute.value):
                    self.keywords.append(self.i - 1)
                return ("getattr", node, attribute.value)
            if attribute.type != "integer":
                raise SyntaxProblem("expected name or number")
            self.dot_indices.append(self.i - 1)
            return ("getitem", node, ("const", attribute.value))
        args = []
        while not self.at("rbracket"):
            if args:
                self.expect("comma")
            args.append(self.subscribed())
        self.expect("rbracket")
        return ("getitem", node, args[0] if len(args) == 1 else ("tuple", tuple(args)))

    def subscribed(self) -> Shape:
        if self.skip_if("colon"):
            parts: list = [None]
        else:
            node = self.condexpr()
            if not self.skip_if("colon"):
                return node
            parts = [node]
        if self.at("colon") or self.current.type in ("rbracket", "comma"):
            parts.append(None)
        else:
            parts.append(self.condexpr())
        if self.skip_if("colon"):
            parts.append(None if self.current.type in ("rbracket", "comma") else self.condexpr())
        else:
            parts.append(None)
        return ("slice", *parts)

    def call_arguments(self) -> tuple:
        self.expect("lparen")
        args, kwargs, dyn_args, dyn_kwargs = [], [], None, None

        def ensure(allowed: bool) -> None:
            if not allowed:
                raise SyntaxProblem("invalid syntax for function call expression")

        require_comma = False
        while not self.at("rparen"):
            if require_comma:
                self.expect("comma")
                if self.at("rparen"):  # a trailing comma
                    break
            if self.skip_if("mul"):
                ensure(dyn_args is None and dyn_kwargs is None)
                dyn_args = self.condexpr()
            elif self.skip_if("pow"):
                ensure(dyn_kwargs is None)
                dyn_kwargs = self.condexpr()
            elif self.at("name") and self.look().type == "assign":
                ensure(dyn_kwargs is None)
                key = self.advance().value
                self.advance()
                kwargs.append((key, self.condexpr()))
            else:
                ensure(dyn_args is None and dyn_kwargs is None and not kwargs)
                args.append(self.condexpr())
            require_comma = True
        self.expect("rparen")
        return tuple(args), tuple(kwargs), dyn_args, dyn_kwargs

    def filter(self, node: Shape) -> Shape:
        self.jinja_only = True
        while self.skip_if("pipe"):
            name = self.dotted_name()
            arguments = self.call_arguments() if self.at("lparen") else ((), (), None, None)
            node = ("filter", node, name, *arguments)
        return node

    def test(self, node: Shape) -> Shape:
        self.jinja_only = True  # 'is none' too: told apart from the others by the parser
        self.advance()
        negated = self.skip_if("name", "not")
        name = self.dotted_name()
        if self.at("lparen"):
            arguments = self.call_arguments()
        elif (self.current.type in ("name", "string", "integer", "float", "lparen", "lbracket", "lbrace")
              and not (self.at("name") and self.current.value in ("else", "or", "and"))):
            if self.at("name", "is"):
                raise SyntaxProblem("You cannot chain multiple tests with is")
            arguments = ((self.postfix(self.primary()),), (), None, None)
        else:
            arguments = ((), (), None, None)
        node = ("test", node, name, *arguments)
        return ("not", node) if negated else node

    def dotted_name(self) -> str:
        name = self.expect("name").value
        while self.skip_if("dot"):
            name += "." + self.expect("name").value
        return name


def children(shape: Shape) -> list:
    """The parts of a shape that are nodes of the grammar's tree (a keyword argument, a compared
    operand and a dict entry are nodes of their own, one level down)."""
    kind = shape[0]
    if kind in ("const", "name"):
        return []
    if kind == "getattr":
        return [shape[1]]
    if kind in ("call", "filter", "test"):
        node, args, kwargs, dyn_args, dyn_kwargs = shape[1], *shape[-4:]
        return [node, *args, *(("keyword", value) for _, value in kwargs), *(x for x in (dyn_args, dyn_kwargs) if x)]
    if kind == "compare":
        return [shape[1], *(("operand", expr) for _, expr in shape[2])]
    if kind == "dict":
        return [("pair", key, value) for key, value in shape[1]]
    if kind in ("list", "tuple", "concat"):
        return list(shape[1])
    return [part for part in shape[1:] if isinstance(part, tuple)]


def depth_exceeds(shape: Shape, limit: int) -> bool:
    """Whether the tree the grammar read is more than ``limit`` nodes deep."""
    stack = [(shape, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > limit:
            return True
        stack.extend((child, depth + 1) for child in children(node))
    return False
