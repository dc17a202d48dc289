# Rosetta TM database (the mnemonics fcp's Rosetta procedures read).
# `representative: true`: not given by a seed (name or rate chosen for fcp), to be replaced by the
# mission database value.
mission: rosetta
mnemonics:
  NACW0P00:
    description: S/C angular rate about X measured by the IMP ORB
    unit: rad/s
    type: float
    rate_hz: 8
    source: seed 000 §14.3.1
  NACW0P01:
    description: S/C angular rate about Y measured by the IMP ORB
    unit: rad/s
    type: float
    rate_hz: 8
    source: seed 000 §14.3.1
  NACW0P02:
    description: S/C angular rate about Z measured by the IMP ORB
    unit: rad/s
    type: float
    rate_hz: 8
    source: seed 000 §14.3.1
  NACW0G06:
    description: Estimated angular momentum of RWA A, wheel frame
    unit: N.m.s
    type: float
    rate_hz: 8
    source: seed 000 §14.3.1 (TM NACW0G0*, * = 6, I, U)
  NACW0G0I:
    description: Estimated angular momentum of RWA B, wheel frame
    unit: N.m.s
    type: float
    rate_hz: 8
    source: seed 000 §14.3.1
  NACW0G0U:
    description: Estimated angular momentum of RWA C, wheel frame
    unit: N.m.s
    type: float
    rate_hz: 8
    source: seed 000 §14.3.1
  AOCMS_PHASE:
    description: Current AOCMS mode/phase
    unit: "1"
    type: enum
    values: [SHM_EPP, SHM_WOLP, GSEP, WOLP]
    rate_hz: 8
    representative: true
    source: representative (phase names from seed 000 §14.3.1, mnemonic chosen for fcp)
  RCS_ORB_STATUS:
    description: RCS ORB (on-board reconfiguration of the RCS) switch status
    unit: "1"
    type: enum
    values: ["ON", "OFF"]
    rate_hz: 8
    representative: true
    source: representative (no seed mnemonic)
