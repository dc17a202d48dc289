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
    samples_per_packet: 8  # stored at 8 Hz in packet YAC00001 (seed 000 §15.1: the measured rate belongs to it)
    source: seed 000 §14.3.1
  NACW0P01:
    description: S/C angular rate about Y measured by the IMP ORB
    unit: rad/s
    type: float
    rate_hz: 8
    samples_per_packet: 8  # stored at 8 Hz in packet YAC00001 (seed 000 §15.1: the measured rate belongs to it)
    source: seed 000 §14.3.1
  NACW0P02:
    description: S/C angular rate about Z measured by the IMP ORB
    unit: rad/s
    type: float
    rate_hz: 8
    samples_per_packet: 8  # stored at 8 Hz in packet YAC00001 (seed 000 §15.1: the measured rate belongs to it)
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
    values: [SHM_EPP, SHM_WOLP, GSEP, WOLP, WDP, GSP, FPAP]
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
  NACW0W06:
    description: Measured speed of RWA A (wheel frame)
    unit: rad/s
    type: float
    rate_hz: 8
    representative: true
    source: representative (mnemonic chosen for fcp; seed 000 §4.2.2.2 asks for the wheel speeds in TM)
  NACW0W0I:
    description: Measured speed of RWA B (wheel frame)
    unit: rad/s
    type: float
    rate_hz: 8
    representative: true
    source: representative
  NACW0W0U:
    description: Measured speed of RWA C (wheel frame)
    unit: rad/s
    type: float
    rate_hz: 8
    representative: true
    source: representative
  NACG0Q00:
    description: Commanded attitude quaternion, scalar part (J2000)
    unit: "1"
    type: float
    rate_hz: 8
    representative: true
    source: representative (mnemonic chosen for fcp)
  NACG0Q01:
    description: Commanded attitude quaternion, X component
    unit: "1"
    type: float
    rate_hz: 8
    representative: true
    source: representative
  NACG0Q02:
    description: Commanded attitude quaternion, Y component
    unit: "1"
    type: float
    rate_hz: 8
    representative: true
    source: representative
  NACG0Q03:
    description: Commanded attitude quaternion, Z component
    unit: "1"
    type: float
    rate_hz: 8
    representative: true
    source: representative
  # --- thrusters (issue 10) ---
  NACR0P00:
    description: RCS_ORB.ctrl_period, thruster actuation period of the current mode
    unit: s
    type: float
    rate_hz: 1
    representative: true
    source: representative (mnemonic chosen for fcp; seed 000 §10.3.2 names RCS_ORB.ctrl_period as TM)
  # -- TC history and verification (fcp execute, verify ... within) -------------------------------
  TCH_RELEASED:
    description: >-
      TC history of the ground segment: identifier of the TC released on the uplink system, one
      sample at each release (verify ... within and the TC verifiers count from it in recorded TM)
    unit: "1"
    type: string
    tc_history: released
    representative: true
    source: representative (a TC history export of the mission control system; name chosen for fcp)
  TC_ACCEPTED:
    description: >-
      Identifier of the TC whose on-board acceptance was reported (PUS TC verification service 1,
      acceptance success report (1,1)), one sample per report
    unit: "1"
    type: string
    tc_history: accepted
    representative: true
    source: representative (PUS service 1 acceptance report; mnemonic chosen for fcp)
  # -- TM fine datation (seed 000 §15, issue 11) ------------------------------------------------
  NAWD0500:
    description: >-
      TIME_DP.CURRENT_FINE_OBT.COARSE_OBT, integer part of the CDMU date read at the first 64 Hz
      cycle of the 1 Hz cycle of the packet's values (4 bytes, LSB 1 s), in packet YAC00001
    unit: s
    type: integer
    rate_hz: 1
    datation: time_dp_coarse
    source: seed 000 §15.1
  NAWD0501:
    description: >-
      TIME_DP.CURRENT_FINE_OBT.PRECISION, decimal part of that date in counts of 2^-16 s
      (2 bytes, 0..65535), in packet YAC00001
    unit: "1"
    type: integer
    rate_hz: 1
    datation: time_dp_precision
    source: seed 000 §15.1
