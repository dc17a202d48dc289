"""Expressions in procedures: parsed by Python's :mod:`ast`, statically typed with units and shapes,
evaluated in a sandbox to native Python/numpy values.

What an expression can reach: ``params``, ``sc``, ``tm``, ``steps`` and the helper functions of
:data:`RUNTIME_HELPERS` -- nothing else.  ``a.b`` only looks up key ``b`` of an fcp
:class:`Namespace`; every attribute of every Python object is refused (so ``x.tofile`` or
``x.__class__`` are unreachable), and only the helpers can be called.  No ``eval``.

The syntax is Jinja's expression syntax, as procedures have always been written (``true``,
``none``, ``x is none``, ``a if b else c``, ``m[1, 2]``, ``w[:, 0]``), with the matrix product
``a @ b``.  Arithmetic is elementwise, on lists too (a list is an array, never repeated or
concatenated).  Every expression is handled in bounded time and memory (:data:`MAX_SOURCE`,
:data:`MAX_NESTING`, :data:`MAX_DEPTH`, :data:`MAX_INT_BITS`): Python integers are exact and
unbounded, so ``9 ** (9 ** 9)`` would compute for minutes; powers are estimated before they are
computed, nothing is folded at parse time, and the analysis folds integer literal arithmetic with
the same bounds, so that ``fcp validate`` refuses what the run would.

The modules, in the order an expression meets them:

* :mod:`~fcp.language.expressions.syntax` -- tokens and grammar of the syntax, its messages;
* :mod:`~fcp.language.expressions.parsing` -- :func:`parse`: the checked ``ast`` tree, the bounds;
* :mod:`~fcp.language.expressions.types` -- :class:`SType`, :class:`Scope`, combining types;
* :mod:`~fcp.language.expressions.helpers` -- the helper functions, their static rules, HELP;
* :mod:`~fcp.language.expressions.analysis` -- :func:`analyse`: type and references;
* :mod:`~fcp.language.expressions.evaluation` -- :class:`Compiled`, :class:`Namespace`: the sandbox.
"""
from fcp.language.expressions.analysis import Analysis, analyse
from fcp.language.expressions.evaluation import Compiled, EvaluationError, Namespace
from fcp.language.expressions.helpers import CONSTANTS, HELP, RUNTIME_HELPERS, SINGULAR_CONDITION, Refused
from fcp.language.expressions.parsing import MAX_DEPTH, MAX_INT_BITS, MAX_NESTING, MAX_SOURCE, parse
from fcp.language.expressions.types import (ANY, BOOL, NAMESPACES, STRING, ExpressionProblem, Scope, SType, number,
                                            shape_text)

__all__ = [
    "ANY", "BOOL", "CONSTANTS", "HELP", "MAX_DEPTH", "MAX_INT_BITS", "MAX_NESTING", "MAX_SOURCE", "NAMESPACES",
    "RUNTIME_HELPERS", "SINGULAR_CONDITION", "STRING", "Analysis", "Compiled", "EvaluationError",
    "ExpressionProblem", "Namespace", "Refused", "SType", "Scope", "analyse", "number", "parse", "shape_text",
]
