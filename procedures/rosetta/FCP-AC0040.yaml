# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-AC0040
title: Attitude slew in NM/GSP or pointing profile in NM/FPAP with ground guidance segments
version: "1.0"
mission: rosetta
author: fcp flight dynamics team
purpose: >-
  Compute the single-axis slew from the current attitude to the target one within the wheel
  momentum and torque limits (seed 000 §4), turn it into ground guidance segments (seed 000 §5)
  and upload them with TC(172,100); in NM/FPAP the torque is ramped (t_R = 15 s) to meet the
  pointing stability. When the SADMs or the HGA cannot track during the slew they are driven
  off-line to their end-of-slew targets (FCP-AC0410, FCP-AC0450). The procedure identifier is
  representative.
references:
  - seed 000 §4 (large angle slew profiles), §5 (segment polynomials), §5.2.4.9 (1750A)
applicability:
  modes: [NM/GSP, NM/FPAP]
configuration:
  start:
    - NM/WDP or NM/GSP, attitude stable at Q_i
  end:
    - NM/GSP or NM/FPAP holding Q_f
preconditions:
  - The initial attitude Q_i is the attitude currently commanded on board (checked against TM)
  - No wheel off-loading planned during the slew
contingencies:
  - id: CRP-AC0041
    title: Wheel speed or rate limit exceeded during the slew (representative CRP identifier)
    when: wheel speeds beyond the prediction or AOCMS surveillance triggered

parameters:
  guidance_phase:
    type: enum
    values: [gsp, fpap]
    description: NM/GSP (large angle slew, bang-coast-bang) or NM/FPAP (torque ramps of t_R = 15 s)
  q_initial:
    type: quaternion
    description: Attitude at the slew start (body wrt J2000, scalar first); must be the commanded one
  q_final:
    type: quaternion
    description: Target attitude (body wrt J2000, scalar first)
  t_start:
    type: obt
    description: On-board time of the slew start (GSP/FPAP guidance start), whole seconds
  t_upload:
    type: obt
    description: On-board time at which the segments TC is sent (tc_date)
  sun_direction:
    type: vector3
    description: S/C-to-Sun direction in J2000 during the slew
  earth_direction:
    type: vector3
    description: S/C-to-Earth direction in J2000 during the slew
  hga_tracking:
    type: boolean
    default: true
    description: Keep the HGA in autonomous Earth tracking during the slew (if its limits allow it)

telemetry:
  wheel_speeds:
    mnemonics: [NACW0W06, NACW0W0I, NACW0W0U]
    snapshot: latest
    description: Wheel speeds (RWA A, B, C) before the slew, Omega_W0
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
      why: A jump of the commanded attitude at the GSP entry would make the controller slew uncontrolled (seed 000 §13.2.1).
    - id: slew
      title: Slew profile within the wheel limits (seed 000 §4)
      compute: slew.slew_profile
      with:
        q_initial: params.q_initial
        q_final: params.q_final
        sc_inertia: sc.slew.sc_inertia
        wheel_inertia: sc.slew.wheel_inertia
        sc_to_wheel: sc.rwa.sc_to_rw
        h_w_max: sc.slew.h_w_max
        omega_w0: tm.wheel_speeds
        t_w_max: sc.slew.t_w_max
        t_ramp: sc.slew[params.guidance_phase].t_ramp
        dt_s: sc.slew.dt_s
        dt: sc.slew.dt
        sun_direction: params.sun_direction
    - id: wheel_speed_margin
      title: Predicted wheel speeds within Omega_Wmax = H_Wmax / I_W
      check: {value: steps.slew.max_wheel_rate, le: steps.slew.wheel_rate_limit}
      severity: hold
      why: The slew time is the shortest on the dt_S grid that keeps every wheel within H_Wmax (with its 8 N.m.s margin).
    - id: sade_rate
      title: Rate about Y within SADE level 6 (SADMs in autonomous tracking)
      check: {value: deg(steps.slew.max_rate_y), le: sc.slew.sade_y_rate_limit}
      severity: warn
      why: Beyond 0.5 deg/s about Y the SADMs are driven off-line by FCP-AC0410 (seed 000 §4.2.2.5).
    - id: apme_rate
      title: Rates within the APME speed (HGA tracking kept)
      when: params.hga_tracking
      check: {value: deg(steps.slew.max_rate), le: sc.slew.apme_rate_limit}
      severity: warn
      why: Beyond 0.5 deg/s the HGA cannot keep the Earth; it is driven off-line by FCP-AC0450 (seed 000 §4.2.2.5).
    - id: apme_acceleration
      title: Angular acceleration within the APME limit (HGA tracking kept)
      when: params.hga_tracking
      check:
        value: deg(steps.slew.max_acceleration)
        le: convert(sc.slew.apme_acceleration_limit, 'deg/s/min', 'deg/s^2')
      severity: warn
    - id: solar_aspect
      title: SA solar aspect angle within 10 deg along the slew
      check: {value: deg(steps.slew.solar_aspect_angle), le: sc.sadm.solar_aspect_limit}
      severity: warn
      why: Otherwise disable the linear range Sun pointing surveillance (G4) and use G5 (seed 000 §4.2.2.5).
    - manual: Disable the linear range Sun pointing surveillance (G4) and enable the large range one (G5)
      when: deg(steps.slew.solar_aspect_angle) > sc.sadm.solar_aspect_limit
      expect: G4 disabled, G5 enabled in TM
    - id: sadm_offline
      title: SADMs off-line to their end-of-slew angle (FCP-AC0410)
      when: deg(steps.slew.max_rate_y) > sc.slew.sade_y_rate_limit
      procedure: FCP-AC0410
      with: {q_target: params.q_final, sun_direction: params.sun_direction}
    - id: hga_offline
      title: HGA off-line to its end-of-slew azimuth and elevation (FCP-AC0450)
      when: >-
        not params.hga_tracking
        or deg(steps.slew.max_rate) > sc.slew.apme_rate_limit
        or deg(steps.slew.max_acceleration) > convert(sc.slew.apme_acceleration_limit, 'deg/s/min', 'deg/s^2')
      procedure: FCP-AC0450
      with: {q_target: params.q_final, earth_direction: params.earth_direction}
    - id: segments
      title: Guidance segments of the profile (seed 000 §5)
      compute: guidance.guidance_segments
      with:
        times: steps.slew.times
        quaternions: steps.slew.quaternions
        rates: steps.slew.rates
        t_start: params.t_start
        tc_date: params.t_upload
        thd_angle: rad(sc.guidance.thd_angle)
        thd_rate: rad(sc.guidance.thd_rate)
        acc_limit: sc.guidance.acc_limit
        max_order: sc.guidance.max_order
        nb_max: sc.guidance.nb_max
    - id: segments_accuracy
      title: Segments within the pointing threshold (every sample, 1750A coefficients)
      check: {value: deg(steps.segments.max_pointing_error), le: sc.guidance.thd_angle}
      severity: hold
    - id: segments_rate_accuracy
      title: Segments within the rate threshold
      check: {value: deg(steps.segments.max_rate_error), le: sc.guidance.thd_rate}
      severity: hold
    - id: continuity_start
      title: Commanded attitude at the slew start continuous with Q_i (0.01 deg)
      check: {value: deg(steps.segments.start_error), le: sc.guidance.continuity}
      severity: hold
    - id: continuity_end
      title: Commanded attitude at the slew end continuous with the next one, Q_f (0.01 deg)
      check: {value: deg(steps.segments.end_error), le: sc.guidance.continuity}
      severity: hold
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
      go_no_go: Flight director confirms the slew predictions (wheel margin, constraints) before the upload
  execution:
    - manual: Command the guidance phase entry (NM/GSP or NM/FPAP) synchronised with the first segment start
      expect: AOCMS phase GSP (or FPAP) at t_start
    - manual: Monitor the wheel speeds against the prediction (plot "wheels") during the slew
      expect: wheel speeds within the predicted profile; no AOCMS surveillance triggered

plots:
  - id: angle
    title: Euler angle of the slew
    x: {value: steps.slew.times, label: Time from the slew start (s)}
    y: {value: deg(steps.slew.angles), label: Euler angle (deg)}
  - id: rates
    title: S/C body rates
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
