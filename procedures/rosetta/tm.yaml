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
  # --- Earth Strobing Mode recovery (seed 003 §6), issue 12 ---
  GS_MGA_AGC:
    description: Ground station signal strength of the MGA carrier (AGC, dBm as a number), time-correlated with OBT
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 003 §6, signal strength recorded at the ground station)
  NACE0PHA:
    description: ESM guidance phase angle about the Sun line, integrated on board from the gyro rates, [0, 2 pi)
    unit: rad
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 003 §6, the phase angle the AOCMS integrates)
  # --- spacecraft inertia calibration (seed 000 §13.3.2), issue 11 ---
  NACE0Q00:
    description: Gyro-stellar estimated attitude (stl_est_gys_pred_qua), scalar part, S/C wrt J2000
    unit: "1"
    type: float
    rate_hz: 8
    representative: true
    source: representative (mnemonic chosen for fcp; seed 000 §13.3.2 names stl_est_gys_pred_qua)
  NACE0Q01:
    description: Gyro-stellar estimated attitude (stl_est_gys_pred_qua), X component
    unit: "1"
    type: float
    rate_hz: 8
    representative: true
    source: representative
  NACE0Q02:
    description: Gyro-stellar estimated attitude (stl_est_gys_pred_qua), Y component
    unit: "1"
    type: float
    rate_hz: 8
    representative: true
    source: representative
  NACE0Q03:
    description: Gyro-stellar estimated attitude (stl_est_gys_pred_qua), Z component
    unit: "1"
    type: float
    rate_hz: 8
    representative: true
    source: representative
  NACW0H0X:
    description: On-board estimated wheel angular momentum in S/C axes (rwao_sc_meas_ang_mom_vect), X
    unit: N.m.s
    type: float
    rate_hz: 8
    representative: true
    source: representative (mnemonic chosen for fcp; seed 000 §13.3.2 names rwao_sc_meas_ang_mom_vect)
  NACW0H0Y:
    description: On-board estimated wheel angular momentum in S/C axes (rwao_sc_meas_ang_mom_vect), Y
    unit: N.m.s
    type: float
    rate_hz: 8
    representative: true
    source: representative
  NACW0H0Z:
    description: On-board estimated wheel angular momentum in S/C axes (rwao_sc_meas_ang_mom_vect), Z
    unit: N.m.s
    type: float
    rate_hz: 8
    representative: true
    source: representative
  # --- STR / CAM misalignments in-flight calibration (seed 000 §12, FCP-AC0220), issue 11 ---
  # STR A/B Autonomous Acquisition / Tracking packet (1 Hz, up to 9 stars) and CAM A/B Point Target
  # Tracking packet (0.1 Hz, 5 windows), seed 000 §12.2.1; mnemonics chosen for fcp.
  STRA_S1_UX:
    description: STR A tracked star 1, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S1_UY:
    description: STR A tracked star 1, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S1_UZ:
    description: STR A tracked star 1, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S1_X:
    description: STR A tracked star 1, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S1_Y:
    description: STR A tracked star 1, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S2_UX:
    description: STR A tracked star 2, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S2_UY:
    description: STR A tracked star 2, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S2_UZ:
    description: STR A tracked star 2, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S2_X:
    description: STR A tracked star 2, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S2_Y:
    description: STR A tracked star 2, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S3_UX:
    description: STR A tracked star 3, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S3_UY:
    description: STR A tracked star 3, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S3_UZ:
    description: STR A tracked star 3, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S3_X:
    description: STR A tracked star 3, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S3_Y:
    description: STR A tracked star 3, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S4_UX:
    description: STR A tracked star 4, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S4_UY:
    description: STR A tracked star 4, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S4_UZ:
    description: STR A tracked star 4, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S4_X:
    description: STR A tracked star 4, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S4_Y:
    description: STR A tracked star 4, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S5_UX:
    description: STR A tracked star 5, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S5_UY:
    description: STR A tracked star 5, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S5_UZ:
    description: STR A tracked star 5, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S5_X:
    description: STR A tracked star 5, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S5_Y:
    description: STR A tracked star 5, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S6_UX:
    description: STR A tracked star 6, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S6_UY:
    description: STR A tracked star 6, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S6_UZ:
    description: STR A tracked star 6, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S6_X:
    description: STR A tracked star 6, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S6_Y:
    description: STR A tracked star 6, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S7_UX:
    description: STR A tracked star 7, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S7_UY:
    description: STR A tracked star 7, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S7_UZ:
    description: STR A tracked star 7, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S7_X:
    description: STR A tracked star 7, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S7_Y:
    description: STR A tracked star 7, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S8_UX:
    description: STR A tracked star 8, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S8_UY:
    description: STR A tracked star 8, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S8_UZ:
    description: STR A tracked star 8, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S8_X:
    description: STR A tracked star 8, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S8_Y:
    description: STR A tracked star 8, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S9_UX:
    description: STR A tracked star 9, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S9_UY:
    description: STR A tracked star 9, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S9_UZ:
    description: STR A tracked star 9, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S9_X:
    description: STR A tracked star 9, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRA_S9_Y:
    description: STR A tracked star 9, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S1_UX:
    description: STR B tracked star 1, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S1_UY:
    description: STR B tracked star 1, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S1_UZ:
    description: STR B tracked star 1, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S1_X:
    description: STR B tracked star 1, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S1_Y:
    description: STR B tracked star 1, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S2_UX:
    description: STR B tracked star 2, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S2_UY:
    description: STR B tracked star 2, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S2_UZ:
    description: STR B tracked star 2, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S2_X:
    description: STR B tracked star 2, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S2_Y:
    description: STR B tracked star 2, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S3_UX:
    description: STR B tracked star 3, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S3_UY:
    description: STR B tracked star 3, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S3_UZ:
    description: STR B tracked star 3, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S3_X:
    description: STR B tracked star 3, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S3_Y:
    description: STR B tracked star 3, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S4_UX:
    description: STR B tracked star 4, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S4_UY:
    description: STR B tracked star 4, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S4_UZ:
    description: STR B tracked star 4, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S4_X:
    description: STR B tracked star 4, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S4_Y:
    description: STR B tracked star 4, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S5_UX:
    description: STR B tracked star 5, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S5_UY:
    description: STR B tracked star 5, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S5_UZ:
    description: STR B tracked star 5, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S5_X:
    description: STR B tracked star 5, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S5_Y:
    description: STR B tracked star 5, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S6_UX:
    description: STR B tracked star 6, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S6_UY:
    description: STR B tracked star 6, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S6_UZ:
    description: STR B tracked star 6, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S6_X:
    description: STR B tracked star 6, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S6_Y:
    description: STR B tracked star 6, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S7_UX:
    description: STR B tracked star 7, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S7_UY:
    description: STR B tracked star 7, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S7_UZ:
    description: STR B tracked star 7, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S7_X:
    description: STR B tracked star 7, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S7_Y:
    description: STR B tracked star 7, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S8_UX:
    description: STR B tracked star 8, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S8_UY:
    description: STR B tracked star 8, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S8_UZ:
    description: STR B tracked star 8, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S8_X:
    description: STR B tracked star 8, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S8_Y:
    description: STR B tracked star 8, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S9_UX:
    description: STR B tracked star 9, J2000 direction cosine X (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S9_UY:
    description: STR B tracked star 9, J2000 direction cosine Y (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S9_UZ:
    description: STR B tracked star 9, J2000 direction cosine Z (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S9_X:
    description: STR B tracked star 9, measured coordinate on the X transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  STRB_S9_Y:
    description: STR B tracked star 9, measured coordinate on the Y transverse axis (tangent) (0 when the slot is empty)
    unit: "1"
    type: float
    rate_hz: 1.0
    representative: true
    source: representative (seed 000 §12.2.2 star_direction_cosine / star_coordinate; mnemonic chosen for fcp)
  CAMA_W1_X:
    description: CAM A star window 1, measured coordinate on the X transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMA_W1_Y:
    description: CAM A star window 1, measured coordinate on the Y transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMA_W2_X:
    description: CAM A star window 2, measured coordinate on the X transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMA_W2_Y:
    description: CAM A star window 2, measured coordinate on the Y transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMA_W3_X:
    description: CAM A star window 3, measured coordinate on the X transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMA_W3_Y:
    description: CAM A star window 3, measured coordinate on the Y transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMA_W4_X:
    description: CAM A star window 4, measured coordinate on the X transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMA_W4_Y:
    description: CAM A star window 4, measured coordinate on the Y transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMA_W5_X:
    description: CAM A star window 5, measured coordinate on the X transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMA_W5_Y:
    description: CAM A star window 5, measured coordinate on the Y transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMB_W1_X:
    description: CAM B star window 1, measured coordinate on the X transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMB_W1_Y:
    description: CAM B star window 1, measured coordinate on the Y transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMB_W2_X:
    description: CAM B star window 2, measured coordinate on the X transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMB_W2_Y:
    description: CAM B star window 2, measured coordinate on the Y transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMB_W3_X:
    description: CAM B star window 3, measured coordinate on the X transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMB_W3_Y:
    description: CAM B star window 3, measured coordinate on the Y transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMB_W4_X:
    description: CAM B star window 4, measured coordinate on the X transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMB_W4_Y:
    description: CAM B star window 4, measured coordinate on the Y transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMB_W5_X:
    description: CAM B star window 5, measured coordinate on the X transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
  CAMB_W5_Y:
    description: CAM B star window 5, measured coordinate on the Y transverse axis (tangent)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 000 §12.2.2 star_coordinate; mnemonic chosen for fcp)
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
