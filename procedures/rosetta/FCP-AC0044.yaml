# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-AC0044
title: Slew for the in-flight calibration of the spacecraft inertia
version: "1.0"
mission: rosetta
author: fcp flight dynamics team
purpose: >-
  Command in NM/GSP a slew that generates rates about the three S/C axes (at least 0.05 deg/s
  about X and Z, 0.2 deg/s about Y), as three single-axis rotations in sequence, for the ground
  estimation of the S/C inertia from the rate and wheel TM (seed 000 §13.2). The segments may be
  relaxed to 0.1 deg since only the rate profile matters.
references:
  - seed 000 §13.2 (constraints on the slew), §13.4.1 (reference manoeuvre), §4, §5
applicability:
  modes: [NM/GSP]
configuration:
  start:
    - NM/WDP, inertial attitude Q_i, rates converged (omega(0) ~ 0)
  end:
    - NM/GSP holding the final attitude; SADE and HGA configuration restored by the next procedure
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

telemetry:
  wheel_speeds:
    mnemonics: [NACW0W06, NACW0W0I, NACW0W0U]
    snapshot: latest
    description: Wheel speeds (RWA A, B, C) before the slew
  commanded_attitude:
    mnemonics: [NACG0Q00, NACG0Q01, NACG0Q02, NACG0Q03]
    snapshot: latest
    description: Attitude commanded on board before the slew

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

plots:
  - id: rates
    title: S/C body rates of the calibration slew
    x: {value: steps.slew.times, label: Time from the slew start (s)}
    y: {value: deg(steps.slew.rates), label: Rate (deg/s), labels: [X, Y, Z]}
  - id: wheels
    title: Predicted wheel speeds
    x: {value: steps.slew.times, label: Time from the slew start (s)}
    y: {value: steps.slew.wheel_rates, label: Wheel speed (rad/s), labels: [RWA A, RWA B, RWA C]}

simulation:
  preparation:
    simulator: gyro_simulator.pointing_tm
    with:
      q_attitude: params.q_initial
      wheel_speeds: {value: [80.9, 102.0, 105.6], unit: rad/s}
      t_end: params.t_start
  tm:
    NACW0W06: w_a
    NACW0W0I: w_b
    NACW0W0U: w_c
    NACG0Q00: q0
    NACG0Q01: q1
    NACG0Q02: q2
    NACG0Q03: q3
    AOCMS_PHASE: aocms_phase
