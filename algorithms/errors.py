"""The one exception type algorithms raise for inputs they cannot process.

Algorithms never import the engine; the engine catches :class:`AlgorithmInputError` and reports it
with the step id and the bound inputs, as a clear message instead of a traceback.
"""
from __future__ import annotations


class AlgorithmInputError(ValueError):
    """Input that the algorithm cannot process: wrong shape, NaN, degenerate geometry, too short a
    time series...  The message says what was expected, what was found and, where possible, how to
    fix it, e.g. ``"rate: expected at least 16 samples, got 3 (record a longer window)"``."""
