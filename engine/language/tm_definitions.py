"""One mnemonic of a mission's TM database (procedures/<mission>/tm.yaml), as the validator, the
TM readers and the packet layouts see it."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TmDefinition:
    """One mnemonic of the mission TM database (procedures/<mission>/tm.yaml)."""

    mnemonic: str
    description: str
    unit: str
    type: str  # float | integer | boolean | enum | string
    rate_hz: float | None = None
    values: tuple[str, ...] | None = None
    representative: bool = False
    samples_per_packet: int = 1
    """8: stored at 8 Hz in a 1 Hz packet, each sample dated from TIME_DP (engine/tm/datation.py)"""
    datation: str | None = None
    """time_dp_coarse (NAWD0500) | time_dp_precision (NAWD0501): the parts of TIME_DP.CURRENT_FINE_OBT"""
