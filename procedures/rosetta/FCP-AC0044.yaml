# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-AC0044
title: In-flight calibration of the spacecraft inertia (slew and evaluation)
version: "1.0"
mission: rosetta
author: fcp flight dynamics team
purpose: >-
  Command in NM/GSP a slew that generates rates about the three S/C axes (at least 0.05 deg/s
  about X and Z, 0.2 deg/s about Y), as three single-axis rotations in sequence, for the ground
  estimation of the S/C inertia from the rate and wheel TM (seed 000 §13.2). The segments may be
  relaxed to 0.1 deg since only the rate profile matters. The evaluation estimates the inertia
  matrix from the recorded attitude, rate and wheel momentum TM (seed 000 §13.3), compares it with
  the on-board matrix and up-links it by TC(172,78).
references:
  - seed 000 §13.2 (constraints on the slew), §13.4.1 (reference manoeuvre), §4, §5
  - seed 000 §13.3 (ground processing), §13.1 (accuracy requirement and goal)
applicability:
  modes: [NM/GSP]
configuration:
  start:
    - NM/WDP, inertial attitude Q_i, rates converged (omega(0) ~ 0)
  end:
    - NM/GSP holding the final attitude; SADE and HGA configuration restored by the next procedure
    - On-board inertia matrix updated with the calibrated one (TC(172,78))
preconditions:
  - The S/C is far enough from the comet for the outgassing torques to be negligible
  - No wheel off-loading planned during the slew
parameters:
  q_initial:
    type: quaternion
    description: Attitude at the slew start (body wrt J2000, scalar first); must be the commanded one
  angles:
    type: vector3
    unit: deg
    default: [30.0, 20.0, 30.0]
    description: >-
      Rotation about S/C X, then Y, then Z (representative default: enough to reach the minimum
      rates of seed 000 §13.2.2 with the wheel torque limit)
  t_start:
    type: obt
    description: On-board time of the GSP entry (first segment start), whole seconds
  t_upload:
    type: obt
    description: On-board time at which the segments TC is sent (tc_date)
  sun_direction:
    type: vector3
    description: S/C-to-Sun direction in J2000 during the slew
  # Simulation settings: used only by dry runs (the simulation section below), so that a
  # sensitivity campaign (seed 000 Table 13.4-2) can vary them with --param; a run on recorded TM
  # ignores them.  The slew rates are those of the commanded profile: vary `angles`.
  sim_true_inertia:
    type: matrix
    shape: [3, 3]
    unit: kg.m^2
    default_expr: sc.inertia_calibration.simulation.true_inertia
    description: Dry runs only - true S/C inertia of the simulated slew (representative)
  sim_inertia_change:
    type: matrix
    shape: [3, 3]
    unit: kg.m^2
    default_expr: sc.inertia_calibration.simulation.inertia_change
    description: Dry runs only - change of the true inertia over the slew (solar arrays, seed 000 §13.4.2)
  sim_sade:
    type: enum
    values: ["off", limited, unlimited]
    default: limited
    description: >-
      Dry runs only - SADE during the slew: off (run 3), limited to level 4 (reference), unlimited
      (level 4/5 oscillations, run 4) (seed 000 §13.4.4)
  sim_gyro_factor:
    type: number
    unit: "1"
    default: 1.0
    minimum: 0.01
    maximum: 100.0
    description: Dry runs only - noise amplification factor of the gyro configuration, on sigma (run 5)
  sim_gyro_read_out_noise:
    type: number
    unit: rad
    default: 3.0e-7
    minimum: 0.0
    maximum: 1.0e-3
    description: Dry runs only - gyro read-out noise on the accumulated angle, 1 sigma (ref. [13] value)
  sim_gyro_arw:
    type: number
    unit: deg/h^0.5
    default: 0.0022
    minimum: 0.0
    maximum: 10.0
    description: Dry runs only - gyro angular random walk (ref. [13] value)
  sim_gyro_lsb:
    type: number
    unit: rad
    default: 1.0e-6
    minimum: 1.0e-9
    maximum: 1.0e-3
    description: Dry runs only - gyro angle quantisation step
  sim_tacho_noise:
    type: number
    unit: rad/s
    default: 0.01
    minimum: 0.0
    maximum: 10.0
    description: Dry runs only - wheel tachometer noise, 1 sigma (representative)
  sim_attitude_noise:
    type: number
    unit: rad
    default: 1.0e-5
    minimum: 0.0
    maximum: 0.01
    description: Dry runs only - gyro-stellar attitude estimation noise per axis, 1 sigma (representative)
  sim_seed:
    type: integer
    default: 0
    minimum: 0
    maximum: 4294967295
    description: Dry runs only - random seed of the simulated noises

telemetry:
  wheel_speeds:
    mnemonics: [NACW0W06, NACW0W0I, NACW0W0U]
    snapshot: {before_event: gsp_entry}
    description: >-
      Wheel speeds (RWA A, B, C) before the slew: the latest sample of a TM extract taken before
      it, the last one before the GSP entry in the recorded slew (so the evaluation recomputes the
      profile that was commanded)
  commanded_attitude:
    mnemonics: [NACG0Q00, NACG0Q01, NACG0Q02, NACG0Q03]
    snapshot: {before_event: gsp_entry}
    description: Attitude commanded on board before the slew (the last sample before the GSP entry)
  # evaluation (seed 000 §13.3.2): the slew window from window_before s before the GSP entry
  # (the inertial reference at rest) to window_after s after the end of the profile
  gsp_entry:
    event: {mnemonic: AOCMS_PHASE, eq: GSP}
    description: NM/GSP entry, the start of the calibration slew
  q_est_0:
    mnemonic: NACE0Q00
    window:
      start: tm.gsp_entry - sc.inertia_calibration.window_before
      duration: steps.slew.t_slew + sc.inertia_calibration.window_before + sc.inertia_calibration.window_after
    description: stl_est_gys_pred_qua, scalar part, over the slew window
  q_est_1:
    mnemonic: NACE0Q01
    window:
      start: tm.gsp_entry - sc.inertia_calibration.window_before
      duration: steps.slew.t_slew + sc.inertia_calibration.window_before + sc.inertia_calibration.window_after
    description: stl_est_gys_pred_qua, X component
  q_est_2:
    mnemonic: NACE0Q02
    window:
      start: tm.gsp_entry - sc.inertia_calibration.window_before
      duration: steps.slew.t_slew + sc.inertia_calibration.window_before + sc.inertia_calibration.window_after
    description: stl_est_gys_pred_qua, Y component
  q_est_3:
    mnemonic: NACE0Q03
    window:
      start: tm.gsp_entry - sc.inertia_calibration.window_before
      duration: steps.slew.t_slew + sc.inertia_calibration.window_before + sc.inertia_calibration.window_after
    description: stl_est_gys_pred_qua, Z component
  rate_x:
    mnemonic: NACW0P00
    window:
      start: tm.gsp_entry - sc.inertia_calibration.window_before
      duration: steps.slew.t_slew + sc.inertia_calibration.window_before + sc.inertia_calibration.window_after
    description: imp_orb_rate_meas about X over the slew window
  rate_y:
    mnemonic: NACW0P01
    window:
      start: tm.gsp_entry - sc.inertia_calibration.window_before
      duration: steps.slew.t_slew + sc.inertia_calibration.window_before + sc.inertia_calibration.window_after
    description: imp_orb_rate_meas about Y
  rate_z:
    mnemonic: NACW0P02
    window:
      start: tm.gsp_entry - sc.inertia_calibration.window_before
      duration: steps.slew.t_slew + sc.inertia_calibration.window_before + sc.inertia_calibration.window_after
    description: imp_orb_rate_meas about Z
  h_x:
    mnemonic: NACW0H0X
    window:
      start: tm.gsp_entry - sc.inertia_calibration.window_before
      duration: steps.slew.t_slew + sc.inertia_calibration.window_before + sc.inertia_calibration.window_after
    description: rwao_sc_meas_ang_mom_vect, X, over the slew window
  h_y:
    mnemonic: NACW0H0Y
    window:
      start: tm.gsp_entry - sc.inertia_calibration.window_before
      duration: steps.slew.t_slew + sc.inertia_calibration.window_before + sc.inertia_calibration.window_after
    description: rwao_sc_meas_ang_mom_vect, Y
  h_z:
    mnemonic: NACW0H0Z
    window:
      start: tm.gsp_entry - sc.inertia_calibration.window_before
      duration: steps.slew.t_slew + sc.inertia_calibration.window_before + sc.inertia_calibration.window_after
    description: rwao_sc_meas_ang_mom_vect, Z

phases:
  preparation:
    - id: previous
      title: Q_i against the attitude commanded on board
      compute: quaternion.angle_between
      with: {p: params.q_initial, q: tm.commanded_attitude}
    - id: continuity_previous
      title: Continuity with the previous commanded attitude (0.01 deg)
      check: {value: deg(steps.previous.angle), le: sc.guidance.continuity}
      severity: hold
    - id: slew
      title: Slews about X, Y then Z within the wheel limits
      compute: slew.slew_sequence
      with:
        q_initial: params.q_initial
        axes: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
        angles: rad(params.angles)
        sc_inertia: sc.slew.sc_inertia
        wheel_inertia: sc.slew.wheel_inertia
        sc_to_wheel: sc.rwa.sc_to_rw
        h_w_max: sc.slew.h_w_max
        omega_w0: tm.wheel_speeds
        t_w_max: sc.slew.t_w_max
        t_ramp: sc.slew.gsp.t_ramp
        dt_s: sc.slew.dt_s
        dt: sc.slew.dt
        sun_direction: params.sun_direction
    - id: rate_x_reached
      title: Rate about X reaches 0.05 deg/s
      check: {value: deg(steps.slew.max_rate_x), ge: sc.inertia_calibration.min_rate_x}
      severity: hold
      why: Below it the inertia estimation has too few informative measurements (seed 000 §13.2.2); increase the X angle.
    - id: rate_y_reached
      title: Rate about Y reaches 0.2 deg/s
      check: {value: deg(steps.slew.max_rate_y), ge: sc.inertia_calibration.min_rate_y}
      severity: hold
      why: Increase the Y angle.
    - id: rate_z_reached
      title: Rate about Z reaches 0.05 deg/s
      check: {value: deg(steps.slew.max_rate_z), ge: sc.inertia_calibration.min_rate_z}
      severity: hold
      why: Increase the Z angle.
    - id: wheel_speed_margin
      title: Predicted wheel speeds within Omega_Wmax = H_Wmax / I_W
      check: {value: steps.slew.max_wheel_rate, le: steps.slew.wheel_rate_limit}
      severity: hold
    - id: sade_level_6
      title: Rate about Y within SADE level 6
      check: {value: deg(steps.slew.max_rate_y), le: sc.slew.sade_y_rate_limit}
      severity: hold
      why: The SA interface torque limitation (seed 000 §13.2.1).
    - id: segments
      title: Guidance segments at the relaxed accuracy (0.1 deg, seed 000 §13.2.1)
      compute: guidance.guidance_segments
      with:
        times: steps.slew.times
        quaternions: steps.slew.quaternions
        rates: steps.slew.rates
        t_start: params.t_start
        tc_date: params.t_upload
        thd_angle: rad(sc.inertia_calibration.thd_angle)
        thd_rate: rad(sc.inertia_calibration.thd_rate)
        acc_limit: sc.guidance.acc_limit
        max_order: sc.guidance.max_order
        nb_max: sc.guidance.nb_max
    - id: segments_accuracy
      title: Segments within 0.1 deg (every sample, 1750A coefficients)
      check: {value: deg(steps.segments.max_pointing_error), le: sc.inertia_calibration.thd_angle}
      severity: hold
    - id: continuity_start
      title: Commanded attitude at the slew start continuous with Q_i (0.01 deg)
      check: {value: deg(steps.segments.start_error), le: sc.guidance.continuity}
      severity: hold
    - id: continuity_end
      title: Commanded attitude at the slew end continuous with the final attitude (0.01 deg)
      check: {value: deg(steps.segments.end_error), le: sc.guidance.continuity}
      severity: hold
    - manual: Limit the SADE maximum speed level to level 4 (0.05 deg/s)
      expect: SADE maximum speed level = 4 in TM
      remarks: Avoids the level 4/5 oscillations that perturb the S/C about Y (seed 000 §13.2.2).
    - manual: Inhibit the linear range Sun pointing angle monitoring
      expect: linear range Sun pointing monitoring inhibited in TM
      remarks: With SADE at level 4 the SA pointing error grows during the slew (seed 000 §13.2.2).
    - manual: Set the HGA to a fixed position (average inertia, low solar pressure torque), APME tracking off
      expect: HGA fixed, APME off
    - tc: GRD_GUID.set_segments_initialisation
      with:
        nb_segments: steps.segments.count
        tc_date: steps.segments.tc_date
        segment_start_time: steps.segments.start
        segment_end_time: steps.segments.end
        deg_poly: steps.segments.degree
        coeff_scal: steps.segments.coeff_q0
        coeff_vect_x: steps.segments.coeff_q1
        coeff_vect_y: steps.segments.coeff_q2
        coeff_vect_z: steps.segments.coeff_q3
        is_acceleration_computed: steps.segments.accel_flag
      go_no_go: Flight director confirms the SADE, Sun monitoring and HGA configuration before the upload
  execution:
    - manual: Command NM/GSP entry synchronised with the first segment start; record rates and wheel momenta at 8 Hz
      expect: AOCMS phase GSP at t_start; rates about X, Y and Z as predicted (plot "rates")
    - manual: Dump the stored estimated attitude, IMP rates and wheel momentum TM of the slew (8 Hz, from 10 s before the GSP entry to 10 s after the slew end)
      expect: NACE0Q0x, NACW0P0x and NACW0H0x at 8 Hz without gaps over the window
  evaluation:
    - id: inertia
      title: Inertia matrix from the slew TM (least squares E1-E3, seed 000 §13.3)
      compute: inertia.estimate_inertia
      with:
        q_est: transpose(array([tm.q_est_0, tm.q_est_1, tm.q_est_2, tm.q_est_3]))
        rate: transpose(array([tm.rate_x, tm.rate_y, tm.rate_z]))
        h_rw: transpose(array([tm.h_x, tm.h_y, tm.h_z]))
        f_tm: sc.imp.tm_rate
      remarks: >-
        The first sample of the window is the inertial reference (omega(0) ~ 0): the total
        momentum is the wheels' then. Plots "tm_inputs_*" and "residuals" show the inputs and
        what the rigid body model does not explain.
    - id: reference_at_rest
      title: The reference sample is at rest (omega(0) ~ 0)
      check: {value: deg(norm(steps.inertia.reference_rate)), le: sc.inertia_calibration.max_reference_rate}
      severity: warn
      why: E1 takes the momentum at the first sample as the wheels' alone (seed 000 §13.3.1); start the window earlier in the inertial pointing.
    - id: comparison
      title: Estimate against the on-board matrix (percent on the diagonal, kg.m^2 on the cross terms)
      compute: inertia.inertia_errors
      with:
        inertia: steps.inertia.inertia
        reference: sc.slew.sc_inertia
    - id: estimate_plausible
      title: Diagonal moments within the prediction accuracy (15 %) of the on-board matrix
      check: {value: steps.comparison.max_diagonal_percent, le: sc.inertia_calibration.prediction_accuracy}
      severity: hold
      why: >-
        The predicted moments are good to +/-15 % (seed 000 §13.1); an estimate further off points at
        the TM (window, mnemonics, quaternion order) or an external torque, not at the inertia.
    - id: accuracy_requirement
      title: Calibrated diagonal moments accurate to 3 % (3 sigma of the fit)
      check: {value: max(3 * steps.inertia.diagonal_sigma_percent), le: sc.inertia_calibration.accuracy_requirement}
      severity: hold
      why: >-
        The +/-3 % requirement of NM during comet observation (seed 000 §13.1). The sigma is the
        formal one of the least squares; repeat the slew with higher rates (Table 13.4-2) if it fails.
    - id: cross_goal
      title: Calibrated cross products accurate to 50 kg.m^2 (3 sigma of the fit)
      check: {value: max(3 * steps.inertia.cross_sigma), le: sc.inertia_calibration.cross_goal}
      severity: warn
      why: A goal, not a requirement (seed 000 §13.1).
    - id: onboard_diagonal_within_requirement
      title: On-board diagonal moments within 3 % of the calibrated ones
      check: {value: steps.comparison.max_diagonal_percent, le: sc.inertia_calibration.accuracy_requirement}
      severity: warn
      why: If not, the on-board matrix does not meet the comet-phase requirement until the TC below is executed.
    - id: onboard_cross_within_goal
      title: On-board cross products within 50 kg.m^2 of the calibrated ones
      check: {value: steps.comparison.max_cross, le: sc.inertia_calibration.cross_goal}
      severity: warn
    - tc: AOCMS_COMMON.set_sc_inertia_matrix
      with:
        inertia_matrix: steps.inertia.inertia
      go_no_go: Flight director accepts the calibrated matrix (checks above, plots of the residuals) before the up-link
    - manual: Update the spacecraft database inertia (sc.slew.sc_inertia) with the up-linked matrix
      expect: On-board inertia matrix in TM equal to the up-linked one

plots:
  - id: rates
    title: S/C body rates of the calibration slew
    x: {value: steps.slew.times, label: Time from the slew start (s)}
    y: {value: deg(steps.slew.rates), label: Rate (deg/s), labels: [X, Y, Z]}
  - id: wheels
    title: Predicted wheel speeds
    x: {value: steps.slew.times, label: Time from the slew start (s)}
    y: {value: steps.slew.wheel_rates, label: Wheel speed (rad/s), labels: [RWA A, RWA B, RWA C]}
  - id: tm_inputs_attitude
    title: Estimated attitude quaternion (stl_est_gys_pred_qua)
    x: {value: steps.inertia.times, label: Time from the reference sample (s)}
    y: {value: "transpose(array([tm.q_est_0, tm.q_est_1, tm.q_est_2, tm.q_est_3]))", label: Quaternion, labels: [q0, q1, q2, q3]}
  - id: tm_inputs_rates
    title: Measured body rates (imp_orb_rate_meas)
    x: {value: steps.inertia.times, label: Time from the reference sample (s)}
    y: {value: "deg(transpose(array([tm.rate_x, tm.rate_y, tm.rate_z])))", label: Rate (deg/s), labels: [X, Y, Z]}
  - id: tm_inputs_wheel_momentum
    title: Wheel angular momentum in S/C axes (rwao_sc_meas_ang_mom_vect)
    x: {value: steps.inertia.times, label: Time from the reference sample (s)}
    y: {value: "transpose(array([tm.h_x, tm.h_y, tm.h_z]))", label: Momentum (N.m.s), labels: [X, Y, Z]}
  - id: residuals
    title: Residuals of the inertia fit (Omega j - h)
    x: {value: steps.inertia.times, label: Time from the reference sample (s)}
    y: {value: steps.inertia.residuals, label: Residual (N.m.s), labels: [X, Y, Z]}

simulation:
  preparation:
    simulator: inertia_simulator.pre_slew_tm
    with:
      q_attitude: params.q_initial
      wheel_speeds: {value: [80.9, 102.0, 105.6], unit: rad/s}
      sc_to_rw: sc.rwa.sc_to_rw
      wheel_inertia: sc.slew.wheel_inertia
      t_end: params.t_start
  # the slew as flown: the commanded profile followed by the closed-loop rigid body with wheels
  # and arrays, measured with the sim_* noise levels (seed 000 §13.4)
  execution:
    simulator: inertia_simulator.calibration_slew_tm
    with:
      times: steps.slew.times
      quaternions: steps.slew.quaternions
      rates: steps.slew.rates
      t_start: params.t_start
      wheel_speeds: {value: [80.9, 102.0, 105.6], unit: rad/s}
      sc_to_rw: sc.rwa.sc_to_rw
      wheel_inertia: sc.slew.wheel_inertia
      true_inertia: params.sim_true_inertia
      onboard_inertia: sc.slew.sc_inertia
      inertia_change: params.sim_inertia_change
      sade: params.sim_sade
      gyro_factor: params.sim_gyro_factor
      gyro_read_out_noise: params.sim_gyro_read_out_noise
      gyro_arw: params.sim_gyro_arw
      gyro_lsb: params.sim_gyro_lsb
      tacho_noise: params.sim_tacho_noise
      attitude_noise: params.sim_attitude_noise
      seed: params.sim_seed
  tm:
    NACW0W06: w_a
    NACW0W0I: w_b
    NACW0W0U: w_c
    NACG0Q00: q0
    NACG0Q01: q1
    NACG0Q02: q2
    NACG0Q03: q3
    AOCMS_PHASE: aocms_phase
    NACW0P00: rate_x
    NACW0P01: rate_y
    NACW0P02: rate_z
    NACE0Q00: q_est0
    NACE0Q01: q_est1
    NACE0Q02: q_est2
    NACE0Q03: q_est3
    NACW0H0X: h_sc_x
    NACW0H0Y: h_sc_y
    NACW0H0Z: h_sc_z
