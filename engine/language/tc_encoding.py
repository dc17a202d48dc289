"""Encoding of TC parameter values into the words the spacecraft receives."""
from __future__ import annotations

import struct

from fcp.algorithms.mil1750a import encode1750


class EncodingError(ValueError):
    """A value that the parameter's encoding cannot carry."""


def encode(value, encoding: str | None, values: dict[str, int] | None = None) -> dict:
    """``{"encoding", "raw", "hex", "value"}``: the encoded word and the value it really carries.

    ``value`` is what the spacecraft gets back after decoding; for MIL-STD-1750A it is the value
    truncated to the format (RO-MMT-TN-2180 §5.2.4.9), which may differ from the engineering value in the
    last bits.
    """
    if encoding is None:
        return {"encoding": None, "raw": None, "hex": None, "value": value}
    if encoding == "mil1750a32":
        f = encode1750(float(value))
        return {"encoding": encoding, "raw": f.word, "hex": f.hex, "value": f.value,
                "mantissa": f.mantissa, "exponent": f.exponent}
    if encoding == "ieee754_32":
        raw = struct.unpack(">I", struct.pack(">f", float(value)))[0]
        return {"encoding": encoding, "raw": raw, "hex": f"0x{raw:08X}", "value": struct.unpack(">f", struct.pack(">f", float(value)))[0]}
    if encoding == "ieee754_64":  # a date to the microsecond: what a single cannot hold
        word = struct.unpack(">Q", struct.pack(">d", float(value)))[0]
        # raw stays null: a 64-bit word is beyond the integers a JSON number (an IEEE double,
        # RFC 8785) carries exactly, so the stack gives the word in hex only
        return {"encoding": encoding, "raw": None, "hex": f"0x{word:016X}", "value": float(value)}
    if encoding == "enum8":
        if values is None or value not in values:
            raise EncodingError(f"'{value}' has no code (codes: {', '.join(values or {})})")
        return {"encoding": encoding, "raw": values[value], "hex": f"0x{values[value]:02X}", "value": value}
    if encoding == "bool8":
        raw = 1 if value else 0
        return {"encoding": encoding, "raw": raw, "hex": f"0x{raw:02X}", "value": bool(value)}
    bits = {"uint8": 8, "uint16": 16, "uint32": 32, "int16": 16, "int32": 32}[encoding]
    signed = encoding.startswith("int")
    if float(value) != int(value):
        raise EncodingError(f"{value} is not an integer")
    number = int(value)
    low, high = (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if signed else (0, (1 << bits) - 1)
    if not low <= number <= high:
        raise EncodingError(f"{number} does not fit {encoding} [{low}, {high}]")
    raw = number & ((1 << bits) - 1)
    return {"encoding": encoding, "raw": raw, "hex": f"0x{raw:0{bits // 4}X}", "value": number}
