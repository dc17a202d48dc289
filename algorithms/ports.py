"""What procedures see of an algorithm: its ports (inputs, outputs, TM channels), declared on it.

Metadata only, nothing numerical: ``@declare(...)`` above an algorithm function (``@simulator(...)``
above a TM simulator) records the unit, shape and meaning of each input and output, the summary
and the seed reference, and how outputs are read from the result (``result_fields``, ``extract``).
The function itself is returned unchanged (same object, same signature), so calling it from Python
is not affected.  The inputs with a default in the signature are the optional ones.

fcp's registry (``fcp.language.registry``) names the declared functions procedures may call and
reads their ports from an index generated from these declarations, so that validating a
procedure never imports the numerical modules.
"""
from __future__ import annotations

import inspect
from dataclasses import dataclass, field
from typing import Any, Callable


@dataclass(frozen=True)
class Port:
    """One input, output or TM channel of an algorithm."""

    unit: str
    shape: tuple  # None for a free dimension
    description: str
    kind: str = "number"  # number | bool | string | time (OBT date, passed in s) | utc (passed ISO) | any
    also_shapes: tuple = ()  # other shapes the function accepts (e.g. a scalar or the seed's 3x3 matrix)


@dataclass(frozen=True)
class Declaration:
    """The ports of one function and how its result maps onto its outputs."""

    summary: str
    reference: str
    inputs: dict[str, Port]
    outputs: dict[str, Port]
    optional: tuple[str, ...] = ()  # inputs the function gives a default
    result_fields: dict[str, str] = field(default_factory=dict)  # output name -> result attribute or key
    extract: dict[str, Callable[[Any], Any]] = field(default_factory=dict)  # output name -> selector
    channels: dict[str, Port] = field(default_factory=dict)  # simulators: the TM channels they make


_ATTRIBUTE = "__fcp_declaration__"


def declare(*, summary: str, reference: str, inputs: dict[str, Port], outputs: dict[str, Port],
            result_fields: dict[str, str] | None = None, extract: dict[str, Callable[[Any], Any]] | None = None,
            channels: dict[str, Port] | None = None) -> Callable[[Callable], Callable]:
    """Record the ports of the function it decorates; the function is returned as it is.

    A single output with neither ``result_fields`` nor ``extract`` is the function's return value;
    otherwise each output is ``extract[name](result)``, else the attribute (or key) named
    ``result_fields.get(name, name)`` of the result."""

    def record(function: Callable) -> Callable:
        parameters = inspect.signature(function).parameters
        unknown = [name for name in inputs if name not in parameters]
        if unknown:
            raise TypeError(f"{function.__qualname__}: declared inputs {unknown} are not parameters of the function")
        unread = [name for name in (*(result_fields or {}), *(extract or {})) if name not in outputs]
        if unread:
            raise TypeError(f"{function.__qualname__}: {unread} are read from the result but not declared outputs")
        optional = tuple(name for name in inputs if parameters[name].default is not inspect.Parameter.empty)
        setattr(function, _ATTRIBUTE, Declaration(summary, reference, dict(inputs), dict(outputs), optional,
                                                  dict(result_fields or {}), dict(extract or {}), dict(channels or {})))
        return function

    return record


def declaration_of(function: Callable) -> Declaration | None:
    """The declaration ``@declare`` or ``@simulator`` recorded on ``function``, if any."""
    return getattr(function, _ATTRIBUTE, None)


# --- TM simulators -----------------------------------------------------------------------------

#: The one output of every simulator: its channels, name -> samples (the dry run's TM).
TM_OUTPUT = {"tm": Port("1", (), "channels", kind="any")}


def channel(unit: str, description: str, kind: str = "number") -> Port:
    """A TM channel: one value per sample."""
    return Port(unit, (None,), description, kind)


#: Channels several simulators make: the on-board time of each sample, the gyro rates.
OBT_CHANNEL = {"obt": channel("s", "on-board time of each sample")}
GYRO_CHANNELS = {f"rate_{axis}": channel("rad/s", f"gyro rate about S/C {axis.upper()}") for axis in "xyz"}


def simulator(*, summary: str, reference: str, inputs: dict[str, Port],
              channels: dict[str, Port]) -> Callable[[Callable], Callable]:
    """``@declare`` for a TM simulator: its output is :data:`TM_OUTPUT`, with these channels."""
    return declare(summary=summary, reference=reference, inputs=inputs, outputs=TM_OUTPUT, channels=channels)
