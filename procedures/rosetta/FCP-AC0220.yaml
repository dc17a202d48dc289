# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-AC0220
title: In-flight calibration of the STR / CAM misalignments
version: "1.0"
mission: rosetta
author: fcp flight dynamics team
purpose: >-
  Hold the spacecraft at a sequence of inertial attitudes in NM-FPAP, command the CAMs to track
  five catalogue stars at each (predicted CCD windows from the ground catalogue), and estimate from
  the STR and CAM star measurements the misalignments of STR A, STR B and CAM B with respect to
  CAM A, the reference; update str_to_sat_qua_A, str_to_sat_qua_B and cam_to_sat_qua_B (seed 000 §12).
references:
  - seed 000 §12 (RO-MMT-TN-2180, AOCMS on-ground processing definition)
  - FCP-AC0220, flight operations plan (seed 000 ref. [7])
applicability:
  modes: [NM/FPAP]
  phases: [before each asteroid fly-by, before the comet observation]
duration: {value: 8.5, unit: h, representative: true}
configuration:
  start:
    - NM/FPAP, fine pointing, STR A and STR B in Autonomous Tracking, CAM A and CAM B on
  end:
    - NM/FPAP at the last attitude of the sequence; updated sensor quaternions in use
preconditions:
  - CAM A is the reference of the payload alignment (seed 000 §12.1)
  - STR packets stored at 1 Hz and CAM Point Target Tracking packets at 0.1 Hz during the holds
  - Sensor quaternions of the spacecraft database cross-checked with a memory dump (seed 000 §12.2.1)
contingencies:
  - id: CRP-AC0221
    title: CAM loses its stars or STR loses tracking during a hold (representative CRP identifier)
    when: a CAM window reports no star, or an STR packet tracks fewer than three stars, during a hold

parameters:
  t_start:
    type: obt
    description: On-board time of the start of the first inertial hold (whole seconds)
  n_attitudes:
    type: integer
    minimum: 3
    maximum: 200
    default_expr: sc.star_calibration.n_attitudes
    description: Number of inertial attitudes (100 in seed 000 §12.2.1)
  epoch_jyear:
    type: number
    default: 2014.0
    description: Epoch of the star positions (Julian year), the date of the calibration (representative default, before the comet phase)
  estimator:
    type: enum
    values: [attitude, pairs]
    default: attitude
    description: >-
      attitude: the attitude deviation is eliminated once per attitude from all its stars (fcp,
      about twice as precise on the roll about the CAM bore-sight); pairs: once per star pair with
      the §12.4 coefficients, the seed's processing (§12.2.4.2.2)
  catalogue_mag_max:
    type: number
    default_expr: sc.star_calibration.catalogue_mag_max
    description: Faintest star magnitude taken from the catalogue (the CAM sensitivity, 11)

telemetry:
  str_a_packet:
    mnemonics: [STRA_S1_UX, STRA_S1_UY, STRA_S1_UZ, STRA_S1_X, STRA_S1_Y, STRA_S2_UX, STRA_S2_UY, STRA_S2_UZ, STRA_S2_X, STRA_S2_Y, STRA_S3_UX, STRA_S3_UY, STRA_S3_UZ, STRA_S3_X, STRA_S3_Y, STRA_S4_UX, STRA_S4_UY, STRA_S4_UZ, STRA_S4_X, STRA_S4_Y, STRA_S5_UX, STRA_S5_UY, STRA_S5_UZ, STRA_S5_X, STRA_S5_Y, STRA_S6_UX, STRA_S6_UY, STRA_S6_UZ, STRA_S6_X, STRA_S6_Y, STRA_S7_UX, STRA_S7_UY, STRA_S7_UZ, STRA_S7_X, STRA_S7_Y, STRA_S8_UX, STRA_S8_UY, STRA_S8_UZ, STRA_S8_X, STRA_S8_Y, STRA_S9_UX, STRA_S9_UY, STRA_S9_UZ, STRA_S9_X, STRA_S9_Y]
    window: {start: params.t_start, duration: steps.plan.window_duration}
    rate: sc.star_calibration.str_tm_rate
    description: STR A Autonomous Tracking packet over the whole sequence (9 slots x J2000 direction cosines and measured X, Y), 1 Hz
  str_b_packet:
    mnemonics: [STRB_S1_UX, STRB_S1_UY, STRB_S1_UZ, STRB_S1_X, STRB_S1_Y, STRB_S2_UX, STRB_S2_UY, STRB_S2_UZ, STRB_S2_X, STRB_S2_Y, STRB_S3_UX, STRB_S3_UY, STRB_S3_UZ, STRB_S3_X, STRB_S3_Y, STRB_S4_UX, STRB_S4_UY, STRB_S4_UZ, STRB_S4_X, STRB_S4_Y, STRB_S5_UX, STRB_S5_UY, STRB_S5_UZ, STRB_S5_X, STRB_S5_Y, STRB_S6_UX, STRB_S6_UY, STRB_S6_UZ, STRB_S6_X, STRB_S6_Y, STRB_S7_UX, STRB_S7_UY, STRB_S7_UZ, STRB_S7_X, STRB_S7_Y, STRB_S8_UX, STRB_S8_UY, STRB_S8_UZ, STRB_S8_X, STRB_S8_Y, STRB_S9_UX, STRB_S9_UY, STRB_S9_UZ, STRB_S9_X, STRB_S9_Y]
    window: {start: params.t_start, duration: steps.plan.window_duration}
    rate: sc.star_calibration.str_tm_rate
    description: STR B Autonomous Tracking packet over the whole sequence (9 slots x J2000 direction cosines and measured X, Y), 1 Hz
  cam_a_packet:
    mnemonics: [CAMA_W1_X, CAMA_W1_Y, CAMA_W2_X, CAMA_W2_Y, CAMA_W3_X, CAMA_W3_Y, CAMA_W4_X, CAMA_W4_Y, CAMA_W5_X, CAMA_W5_Y]
    window: {start: params.t_start, duration: steps.plan.window_duration}
    rate: sc.star_calibration.cam_tm_rate
    description: CAM A Point Target Tracking packet over the whole sequence (5 windows x measured X, Y), 0.1 Hz
  cam_b_packet:
    mnemonics: [CAMB_W1_X, CAMB_W1_Y, CAMB_W2_X, CAMB_W2_Y, CAMB_W3_X, CAMB_W3_Y, CAMB_W4_X, CAMB_W4_Y, CAMB_W5_X, CAMB_W5_Y]
    window: {start: params.t_start, duration: steps.plan.window_duration}
    rate: sc.star_calibration.cam_tm_rate
    description: CAM B Point Target Tracking packet over the whole sequence (5 windows x measured X, Y), 0.1 Hz

phases:
  preparation:
    - id: plan
      title: Inertial attitudes of the sequence and their hold dates
      compute: star_calibration.attitude_plan
      with:
        n_attitudes: params.n_attitudes
        q_cam: sc.star_calibration.cam_to_sat_qua_a
        t_start: params.t_start
        hold_duration: sc.star_calibration.hold_duration
        transition_duration: sc.star_calibration.transition_duration
    - id: windows_a
      title: CAM A star windows (bore-sight, declination band, 4.9 deg field, five farthest stars, predicted CCD coordinates)
      compute: star_calibration.cam_star_windows
      with:
        q_cmd: steps.plan.q_cmd
        q_cam: sc.star_calibration.cam_to_sat_qua_a
        fov: rad(sc.star_calibration.cam_fov)
        mag_max: params.catalogue_mag_max
        epoch_jyear: params.epoch_jyear
        sensor: "'CAM A'"
    - id: windows_b
      title: CAM B star windows
      compute: star_calibration.cam_star_windows
      with:
        q_cmd: steps.plan.q_cmd
        q_cam: sc.star_calibration.cam_to_sat_qua_b
        fov: rad(sc.star_calibration.cam_fov)
        mag_max: params.catalogue_mag_max
        epoch_jyear: params.epoch_jyear
        sensor: "'CAM B'"
      remarks: >-
        With CAM B nominally aligned on CAM A the windows are the same (seed 000 §12.2.4.1: the
        pre-processing is repeated only for different nominal orientations); computed anyway.
    - id: five_stars_a
      title: Five stars in the CAM A field at every attitude
      check: {value: min(steps.windows_a.n_stars), ge: 5}
      severity: warn
      why: >-
        Fewer stars (but at least three, below which the pre-processing stops naming the attitude)
        weaken the observability at that attitude (seed 000 §12.2.2).
    - tc: GRD_GUID.set_calibration_attitudes
      with:
        nb_attitudes: params.n_attitudes
        hold_start: steps.plan.hold_start
        ref_cmd_qua: steps.plan.q_cmd
    - tc: CAM_A.set_star_windows
      with:
        nb_attitudes: params.n_attitudes
        window_date: steps.plan.hold_start
        nb_stars: steps.windows_a.n_stars
        star_x: steps.windows_a.x
        star_y: steps.windows_a.y
        magnitude: steps.windows_a.mag
    - tc: CAM_B.set_star_windows
      with:
        nb_attitudes: params.n_attitudes
        window_date: steps.plan.hold_start
        nb_stars: steps.windows_b.n_stars
        star_x: steps.windows_b.x
        star_y: steps.windows_b.y
        magnitude: steps.windows_b.mag
      go_no_go: Flight director confirms the MTL (attitudes and CAM windows) accepted before the first hold
  execution:
    - manual: >-
        Let the MTL run the sequence: at each attitude hold 100 s in NM-FPAP with STR A/B in
        Autonomous Tracking (packets stored at 1 Hz) and CAM A/B in Point Target Tracking
        (packets at 0.1 Hz), then slew to the next attitude
      expect: Each CAM tracks its commanded stars at every hold; STR packets continuous
      contingency: CRP-AC0221
  evaluation:
    - id: str_a
      title: STR A / CAM A misalignment (innovations, observation matrices, §12.4 coefficients, least squares)
      compute: star_calibration.calibrate_pair
      with:
        q_cmd: steps.plan.q_cmd
        hold_start: steps.plan.hold_start
        window_start: params.t_start
        q_a: sc.star_calibration.str_to_sat_qua_a
        packet_a: tm.str_a_packet
        rate_a: sc.star_calibration.str_tm_rate
        samples_a: sc.star_calibration.str_samples
        q_b: sc.star_calibration.cam_to_sat_qua_a
        packet_b: tm.cam_a_packet
        rate_b: sc.star_calibration.cam_tm_rate
        samples_b: sc.star_calibration.cam_samples
        u_b: steps.windows_a.u
        valid_b: steps.windows_a.valid
        pair: "'STR A/CAM A'"
        method: params.estimator
    - id: str_b
      title: STR B / CAM A misalignment
      compute: star_calibration.calibrate_pair
      with:
        q_cmd: steps.plan.q_cmd
        hold_start: steps.plan.hold_start
        window_start: params.t_start
        q_a: sc.star_calibration.str_to_sat_qua_b
        packet_a: tm.str_b_packet
        rate_a: sc.star_calibration.str_tm_rate
        samples_a: sc.star_calibration.str_samples
        q_b: sc.star_calibration.cam_to_sat_qua_a
        packet_b: tm.cam_a_packet
        rate_b: sc.star_calibration.cam_tm_rate
        samples_b: sc.star_calibration.cam_samples
        u_b: steps.windows_a.u
        valid_b: steps.windows_a.valid
        pair: "'STR B/CAM A'"
        method: params.estimator
    - id: cam_b
      title: CAM B / CAM A misalignment
      compute: star_calibration.calibrate_pair
      with:
        q_cmd: steps.plan.q_cmd
        hold_start: steps.plan.hold_start
        window_start: params.t_start
        q_a: sc.star_calibration.cam_to_sat_qua_b
        packet_a: tm.cam_b_packet
        rate_a: sc.star_calibration.cam_tm_rate
        samples_a: sc.star_calibration.cam_samples
        kind_a: "'cam'"
        u_a: steps.windows_b.u
        valid_a: steps.windows_b.valid
        q_b: sc.star_calibration.cam_to_sat_qua_a
        packet_b: tm.cam_a_packet
        rate_b: sc.star_calibration.cam_tm_rate
        samples_b: sc.star_calibration.cam_samples
        u_b: steps.windows_a.u
        valid_b: steps.windows_a.valid
        pair: "'CAM B/CAM A'"
        method: params.estimator
      remarks: >-
        Identical nominal orientations: the CAM innovations are subtracted (seed 000 §12.2.4.2.2),
        two rows per star pair.
    - id: str_a_plausible
      title: STR A misalignment within the plausibility bound
      check: {value: deg(steps.str_a.max_abs_delta), le: sc.star_calibration.max_plausible_misalignment}
      severity: warn
      why: A larger misalignment points at a wrong sensor quaternion or a mounting problem rather than launch shocks or thermo-elastic drift (seed 000 §12.1).
    - id: str_b_plausible
      title: STR B misalignment within the plausibility bound
      check: {value: deg(steps.str_b.max_abs_delta), le: sc.star_calibration.max_plausible_misalignment}
      severity: warn
    - id: cam_b_plausible
      title: CAM B misalignment within the plausibility bound
      check: {value: deg(steps.cam_b.max_abs_delta), le: sc.star_calibration.max_plausible_misalignment}
      severity: warn
    - tc: AOCMS_COMMON.set_str_to_sat_qua_a
      with: {str_to_sat_qua_a: steps.str_a.q_new}
    - tc: AOCMS_COMMON.set_str_to_sat_qua_b
      with: {str_to_sat_qua_b: steps.str_b.q_new}
    - tc: AOCMS_COMMON.set_cam_to_sat_qua_b
      with: {cam_to_sat_qua_b: steps.cam_b.q_new}
      go_no_go: Flight director accepts the three estimates (values, formal sigmas and convergence plots) before the update

plots:
  - id: convergence_str_a
    title: STR A / CAM A misalignment estimate vs number of attitudes
    x: {value: steps.str_a.convergence_attitudes, label: Attitudes processed}
    y: {value: deg(steps.str_a.convergence), label: Estimated misalignment (deg), labels: [X, Y, Z]}
  - id: convergence_str_b
    title: STR B / CAM A misalignment estimate vs number of attitudes
    x: {value: steps.str_b.convergence_attitudes, label: Attitudes processed}
    y: {value: deg(steps.str_b.convergence), label: Estimated misalignment (deg), labels: [X, Y, Z]}
  - id: convergence_cam_b
    title: CAM B / CAM A misalignment estimate vs number of attitudes
    x: {value: steps.cam_b.convergence_attitudes, label: Attitudes processed}
    y: {value: deg(steps.cam_b.convergence), label: Estimated misalignment (deg), labels: [X, Y, Z]}

simulation:
  # Dry runs: the packet TM of the holds, made by executing the MTL with true misalignments
  # (STR A: the seed's (0, -0.1, +0.2) deg of §12.3.1; STR B and CAM B: representative).
  execution:
    simulator: star_simulator.calibration_tm
    with:
      q_cmd: steps.plan.q_cmd
      hold_start: steps.plan.hold_start
      t_start: params.t_start
      window_duration: steps.plan.window_duration
      q_str_a: sc.star_calibration.str_to_sat_qua_a
      q_str_b: sc.star_calibration.str_to_sat_qua_b
      q_cam_a: sc.star_calibration.cam_to_sat_qua_a
      q_cam_b: sc.star_calibration.cam_to_sat_qua_b
      cam_u_a: steps.windows_a.u
      cam_valid_a: steps.windows_a.valid
      cam_u_b: steps.windows_b.u
      cam_valid_b: steps.windows_b.valid
      epoch_jyear: params.epoch_jyear
      delta_str_a: rad(q([0.0, -0.1, 0.2], 'deg'))
      delta_str_b: rad(q([0.05, 0.08, -0.03], 'deg'))
      delta_cam_b: rad(q([0.02, -0.03, 0.05], 'deg'))
  tm:
    STRA_S1_UX: str_a_s1_ux
    STRA_S1_UY: str_a_s1_uy
    STRA_S1_UZ: str_a_s1_uz
    STRA_S1_X: str_a_s1_x
    STRA_S1_Y: str_a_s1_y
    STRA_S2_UX: str_a_s2_ux
    STRA_S2_UY: str_a_s2_uy
    STRA_S2_UZ: str_a_s2_uz
    STRA_S2_X: str_a_s2_x
    STRA_S2_Y: str_a_s2_y
    STRA_S3_UX: str_a_s3_ux
    STRA_S3_UY: str_a_s3_uy
    STRA_S3_UZ: str_a_s3_uz
    STRA_S3_X: str_a_s3_x
    STRA_S3_Y: str_a_s3_y
    STRA_S4_UX: str_a_s4_ux
    STRA_S4_UY: str_a_s4_uy
    STRA_S4_UZ: str_a_s4_uz
    STRA_S4_X: str_a_s4_x
    STRA_S4_Y: str_a_s4_y
    STRA_S5_UX: str_a_s5_ux
    STRA_S5_UY: str_a_s5_uy
    STRA_S5_UZ: str_a_s5_uz
    STRA_S5_X: str_a_s5_x
    STRA_S5_Y: str_a_s5_y
    STRA_S6_UX: str_a_s6_ux
    STRA_S6_UY: str_a_s6_uy
    STRA_S6_UZ: str_a_s6_uz
    STRA_S6_X: str_a_s6_x
    STRA_S6_Y: str_a_s6_y
    STRA_S7_UX: str_a_s7_ux
    STRA_S7_UY: str_a_s7_uy
    STRA_S7_UZ: str_a_s7_uz
    STRA_S7_X: str_a_s7_x
    STRA_S7_Y: str_a_s7_y
    STRA_S8_UX: str_a_s8_ux
    STRA_S8_UY: str_a_s8_uy
    STRA_S8_UZ: str_a_s8_uz
    STRA_S8_X: str_a_s8_x
    STRA_S8_Y: str_a_s8_y
    STRA_S9_UX: str_a_s9_ux
    STRA_S9_UY: str_a_s9_uy
    STRA_S9_UZ: str_a_s9_uz
    STRA_S9_X: str_a_s9_x
    STRA_S9_Y: str_a_s9_y
    STRB_S1_UX: str_b_s1_ux
    STRB_S1_UY: str_b_s1_uy
    STRB_S1_UZ: str_b_s1_uz
    STRB_S1_X: str_b_s1_x
    STRB_S1_Y: str_b_s1_y
    STRB_S2_UX: str_b_s2_ux
    STRB_S2_UY: str_b_s2_uy
    STRB_S2_UZ: str_b_s2_uz
    STRB_S2_X: str_b_s2_x
    STRB_S2_Y: str_b_s2_y
    STRB_S3_UX: str_b_s3_ux
    STRB_S3_UY: str_b_s3_uy
    STRB_S3_UZ: str_b_s3_uz
    STRB_S3_X: str_b_s3_x
    STRB_S3_Y: str_b_s3_y
    STRB_S4_UX: str_b_s4_ux
    STRB_S4_UY: str_b_s4_uy
    STRB_S4_UZ: str_b_s4_uz
    STRB_S4_X: str_b_s4_x
    STRB_S4_Y: str_b_s4_y
    STRB_S5_UX: str_b_s5_ux
    STRB_S5_UY: str_b_s5_uy
    STRB_S5_UZ: str_b_s5_uz
    STRB_S5_X: str_b_s5_x
    STRB_S5_Y: str_b_s5_y
    STRB_S6_UX: str_b_s6_ux
    STRB_S6_UY: str_b_s6_uy
    STRB_S6_UZ: str_b_s6_uz
    STRB_S6_X: str_b_s6_x
    STRB_S6_Y: str_b_s6_y
    STRB_S7_UX: str_b_s7_ux
    STRB_S7_UY: str_b_s7_uy
    STRB_S7_UZ: str_b_s7_uz
    STRB_S7_X: str_b_s7_x
    STRB_S7_Y: str_b_s7_y
    STRB_S8_UX: str_b_s8_ux
    STRB_S8_UY: str_b_s8_uy
    STRB_S8_UZ: str_b_s8_uz
    STRB_S8_X: str_b_s8_x
    STRB_S8_Y: str_b_s8_y
    STRB_S9_UX: str_b_s9_ux
    STRB_S9_UY: str_b_s9_uy
    STRB_S9_UZ: str_b_s9_uz
    STRB_S9_X: str_b_s9_x
    STRB_S9_Y: str_b_s9_y
    CAMA_W1_X: cam_a_w1_x
    CAMA_W1_Y: cam_a_w1_y
    CAMA_W2_X: cam_a_w2_x
    CAMA_W2_Y: cam_a_w2_y
    CAMA_W3_X: cam_a_w3_x
    CAMA_W3_Y: cam_a_w3_y
    CAMA_W4_X: cam_a_w4_x
    CAMA_W4_Y: cam_a_w4_y
    CAMA_W5_X: cam_a_w5_x
    CAMA_W5_Y: cam_a_w5_y
    CAMB_W1_X: cam_b_w1_x
    CAMB_W1_Y: cam_b_w1_y
    CAMB_W2_X: cam_b_w2_x
    CAMB_W2_Y: cam_b_w2_y
    CAMB_W3_X: cam_b_w3_x
    CAMB_W3_Y: cam_b_w3_y
    CAMB_W4_X: cam_b_w4_x
    CAMB_W4_Y: cam_b_w4_y
    CAMB_W5_X: cam_b_w5_x
    CAMB_W5_Y: cam_b_w5_y
