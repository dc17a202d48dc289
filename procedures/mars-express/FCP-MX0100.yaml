# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-MX0100
title: STR blinding contingency - attitude and gyro bias determination from HGA slews and the SAS
version: "1.0"
mission: mars-express
author: fcp flight dynamics team
purpose: >-
  Both star trackers blinded (solar flare): the AOCMS propagates the attitude with the gyro bias
  frozen at the STR loss. Slews of +-1 deg about X and Y (Chebyshev guidance polynomials) make the
  true HGA boresight cross the Earth; the ground station signal strength against the boresight
  excursion from the estimated attitude TM gives x_det and y_det by a mirror-symmetry fit
  (seed 003 §3); the SAS angle theta_y fixes the rotation about the Earth direction (§4); the drift
  over the time since the freeze gives the residual gyro bias (Eq. 1), uplinked per gyro axis after
  a drift back (§3.5). The procedure identifier is representative.
references:
  - seed 003 §2 (Eq. 1), §3 (slews, Earth direction), §4 (SAS, rotational degree of freedom)
applicability:
  modes: [NM]
  phases: [cruise]
duration: {value: 3, unit: h, representative: true}
configuration:
  start:
    - Normal mode, Ephemeris guidance (HGA on the Earth), both STR in stand-by or AA&CAD, gyro bias estimation frozen
    - Unmodulated X-band carrier, ground station recording the signal strength (AGC)
  end:
    - Normal mode, gyro bias updated, HGA back on the Earth
preconditions:
  - Link margin allows an off-pointing of 1 deg plus the residual de-pointing (3 dB half cone 0.5 deg)
  - The Sun illuminates the four SAS cells (|theta_y| <= 22 deg)
contingencies:
  - id: CRP-MX0101
    title: Link lost during a slew (representative CRP identifier)
    when: no carrier at the ground station beyond the predicted signal drop

parameters:
  t_slew_x:
    type: obt
    description: On-board time of the start of the slew about X (the slew about Y follows after the gap)
  t_upload:
    type: obt
    description: On-board time at which the guidance TCs are sent
  t_frozen:
    type: obt
    description: On-board time at which the gyro bias estimation was frozen (exit of AT&FAD)
  q_nominal:
    type: quaternion
    default: [0.468468494941, 0.26953588007, -0.152608622083, 0.827404548615]
    description: Nominal (Ephemeris guidance) attitude during the slews, wrt J2000 (representative default, HGA on the Earth)
  earth_direction:
    type: vector3
    default: [0.303045763366, -0.505076272276, 0.808122035642]
    description: S/C-to-Earth direction, J2000 (representative default)
  sun_direction:
    type: vector3
    default: [-0.017173549454, 0.028622582423, 0.999442753225]
    description: S/C-to-Sun direction, J2000 (representative default, 38 deg from the Earth as in seed 003 §4.3)
  frozen_bias:
    type: vector3
    unit: deg/h
    default: [0.04, -0.045, 0.01]
    description: Gyro bias frozen on board at the STR loss, S/C frame (representative default, 0.06 deg/h transversal as in seed 003 §3.4)

telemetry:
  qx0: {mnemonic: AAST_Q0, window: {start: params.t_slew_x, duration: sc.slews.duration}, description: Estimated attitude q0 during the slew about X}
  qx1: {mnemonic: AAST_Q1, window: {start: params.t_slew_x, duration: sc.slews.duration}, description: Estimated attitude q1 during the slew about X}
  qx2: {mnemonic: AAST_Q2, window: {start: params.t_slew_x, duration: sc.slews.duration}, description: Estimated attitude q2 during the slew about X}
  qx3: {mnemonic: AAST_Q3, window: {start: params.t_slew_x, duration: sc.slews.duration}, description: Estimated attitude q3 during the slew about X}
  agc_x: {mnemonic: GS_AGC_X, window: {start: params.t_slew_x, duration: sc.slews.duration}, description: Signal strength during the slew about X}
  qy0: {mnemonic: AAST_Q0, window: {start: params.t_slew_x + sc.slews.duration + sc.slews.gap, duration: sc.slews.duration}, description: Estimated attitude q0 during the slew about Y}
  qy1: {mnemonic: AAST_Q1, window: {start: params.t_slew_x + sc.slews.duration + sc.slews.gap, duration: sc.slews.duration}, description: Estimated attitude q1 during the slew about Y}
  qy2: {mnemonic: AAST_Q2, window: {start: params.t_slew_x + sc.slews.duration + sc.slews.gap, duration: sc.slews.duration}, description: Estimated attitude q2 during the slew about Y}
  qy3: {mnemonic: AAST_Q3, window: {start: params.t_slew_x + sc.slews.duration + sc.slews.gap, duration: sc.slews.duration}, description: Estimated attitude q3 during the slew about Y}
  agc_y: {mnemonic: GS_AGC_X, window: {start: params.t_slew_x + sc.slews.duration + sc.slews.gap, duration: sc.slews.duration}, description: Signal strength during the slew about Y}
  q_after:
    mnemonics: [AAST_Q0, AAST_Q1, AAST_Q2, AAST_Q3]
    snapshot: latest
    description: Estimated attitude back at the nominal attitude, with the SAS reading
  sas_yp: {mnemonic: ASAS_IYP, snapshot: latest, description: SAS cell current +y}
  sas_ym: {mnemonic: ASAS_IYM, snapshot: latest, description: SAS cell current -y}

phases:
  preparation:
    - id: slew_x
      title: Slew about X, +-1 deg (the boresight goes to -y first, seed 003 Fig. 2)
      compute: contingency.hga_slew_profile
      with:
        q_nominal: params.q_nominal
        axis: [1.0, 0.0, 0.0]
        amplitude: rad(sc.slews.amplitude)
        duration: sc.slews.duration
        dt: sc.slews.sample_period
    - id: slew_y
      title: Slew about Y, +-1 deg (the boresight goes to +x first)
      compute: contingency.hga_slew_profile
      with:
        q_nominal: params.q_nominal
        axis: [0.0, 1.0, 0.0]
        amplitude: rad(sc.slews.amplitude)
        duration: sc.slews.duration
        dt: sc.slews.sample_period
    - id: slow_slew
      title: Slew rate within the slow-slew limit (control error of 6 mdeg)
      check: {value: deg(steps.slew_x.max_rate), le: sc.slews.rate_max}
      severity: hold
      why: The control error is the one of slow slews only below this rate (seed 003 §3.2).
    - id: guidance_x
      title: Guidance polynomials of the slew about X (seventh order Chebyshev)
      compute: guidance.guidance_segments
      with:
        times: steps.slew_x.times
        quaternions: steps.slew_x.quaternions
        t_start: params.t_slew_x
        tc_date: params.t_upload
        thd_angle: rad(sc.guidance.thd_angle)
        thd_rate: rad(sc.guidance.thd_rate)
        acc_limit: sc.guidance.acc_limit
        max_order: sc.guidance.max_order
        nb_max: sc.guidance.nb_max
    - id: guidance_y
      title: Guidance polynomials of the slew about Y
      compute: guidance.guidance_segments
      with:
        times: steps.slew_y.times
        quaternions: steps.slew_y.quaternions
        t_start: params.t_slew_x + sc.slews.duration + sc.slews.gap
        tc_date: params.t_upload
        thd_angle: rad(sc.guidance.thd_angle)
        thd_rate: rad(sc.guidance.thd_rate)
        acc_limit: sc.guidance.acc_limit
        max_order: sc.guidance.max_order
        nb_max: sc.guidance.nb_max
    - id: guidance_x_accuracy
      title: Polynomials of the X slew within the pointing threshold
      check: {value: deg(steps.guidance_x.max_pointing_error), le: sc.guidance.thd_angle}
      severity: hold
    - id: guidance_y_accuracy
      title: Polynomials of the Y slew within the pointing threshold
      check: {value: deg(steps.guidance_y.max_pointing_error), le: sc.guidance.thd_angle}
      severity: hold
    - id: upload_guidance_x
      tc: GUID.set_polynomial_guidance
      with:
        nb_segments: steps.guidance_x.count
        segment_start_time: steps.guidance_x.start
        segment_end_time: steps.guidance_x.end
        deg_poly: steps.guidance_x.degree
        coeff_q0: steps.guidance_x.coeff_q0
        coeff_q1: steps.guidance_x.coeff_q1
        coeff_q2: steps.guidance_x.coeff_q2
        coeff_q3: steps.guidance_x.coeff_q3
    - id: upload_guidance_y
      tc: GUID.set_polynomial_guidance
      with:
        nb_segments: steps.guidance_y.count
        segment_start_time: steps.guidance_y.start
        segment_end_time: steps.guidance_y.end
        deg_poly: steps.guidance_y.degree
        coeff_q0: steps.guidance_y.coeff_q0
        coeff_q1: steps.guidance_y.coeff_q1
        coeff_q2: steps.guidance_y.coeff_q2
        coeff_q3: steps.guidance_y.coeff_q3
      go_no_go: Flight director confirms the link margin for 1 deg of off-pointing and the ground station recording
  execution:
    - manual: Ground station records the unmodulated X-band signal strength (AGC) at 10 s, time-tagged for correlation with OBT
      expect: Carrier locked, AGC at its nominal level before the first slew
    - manual: Monitor the two drops of signal per slew (Fig. 2) and the estimated attitude TM
      expect: Four signal drops, the estimated attitude following the guidance within 6 mdeg
  evaluation:
    - id: earth
      title: x_det and y_det from the mirror symmetry of the signal strength (seed 003 §3.3)
      compute: contingency.earth_direction_from_slews
      with:
        q_x_slew: "transpose(array([tm.qx0, tm.qx1, tm.qx2, tm.qx3]))"
        signal_x: tm.agc_x
        q_y_slew: "transpose(array([tm.qy0, tm.qy1, tm.qy2, tm.qy3]))"
        signal_y: tm.agc_y
        boresight: sc.hga.boresight
        q_reference: params.q_nominal
        min_counterparts: sc.evaluation.min_counterparts
    - id: x_det_accuracy
      title: Uncertainty of x_det within the limit
      check: {value: deg(steps.earth.sigma_x), le: sc.evaluation.sigma_max}
      severity: hold
      why: The seed obtained 0.0011 deg from 54 samples; a larger one points at the time correlation or the noise.
    - id: y_det_accuracy
      title: Uncertainty of y_det within the limit
      check: {value: deg(steps.earth.sigma_y), le: sc.evaluation.sigma_max}
      severity: hold
    - id: link_margin
      title: De-pointing of the nominal boresight within the 3 dB half cone
      check: {value: deg(steps.earth.depointing), le: sc.hga.half_power_angle}
      severity: warn
      why: Beyond it the link is at risk before the bias is corrected (seed 003 §2).
    - id: theta_y
      title: SAS Sun angle theta_y (exact Lambert inversion, |theta| <= 22 deg)
      compute: contingency.sas_sun_angle
      with:
        v1: tm.sas_yp
        v2: tm.sas_ym
        pyramid_angle: rad(sc.sas.pyramid_angle)
    - id: attitude
      title: Rotation about the Earth direction solved with the Earth direction (seed 003 §4.3), residual bias (Eq. 1)
      compute: contingency.self_consistent_attitude
      with:
        x_det: steps.earth.x_det
        y_det: steps.earth.y_det
        boresight: sc.hga.boresight
        q_estimated: tm.q_after
        earth_direction: params.earth_direction
        sun_direction: params.sun_direction
        theta_y: steps.theta_y.theta
        sas_to_sc: sc.sas.sas_to_sc
        elapsed: params.t_slew_x - params.t_frozen
        min_separation: rad(sc.geometry.min_separation)
        q_reference: params.q_nominal
    - id: sas_error_on_rotation
      title: SAS dispersion (0.84 deg 3 sigma) amplified by 1/sin(Sun-Earth separation) on the rotation about the Earth
      check: {value: sc.sas.dispersion_3sigma * steps.attitude.amplification, le: sc.sas.rotation_error_max}
      severity: warn
      why: With 38 deg of separation the 0.84 deg become 1.36 deg (seed 003 §4.2, §4.3); slew towards a smaller theta_y to improve it.
    - id: update
      title: Gyro bias per gyro axis, drift back then final (seed 003 §3.5)
      compute: contingency.bias_update
      with:
        frozen_bias: convert(params.frozen_bias, 'deg/h', 'rad/s')
        residual_bias: steps.attitude.residual_bias
        elapsed: params.t_slew_x - params.t_frozen
        drift_back_duration: convert(sc.gyro.drift_back_duration, 'h', 's')
        gyro_axes: sc.gyro.axes
    - id: bias_drift_back
      tc: IMP.set_gyro_bias
      with:
        bias_1: steps.update.drift_back_bias[0]
        bias_2: steps.update.drift_back_bias[1]
        bias_3: steps.update.drift_back_bias[2]
      go_no_go: Flight director confirms the determined drift and the drift back before the bias update
    - manual: Wait for the drift back (sc.gyro.drift_back_duration), the HGA returns onto the Earth
      expect: Signal strength at its nominal level at the end of the drift back
    - id: bias_final
      tc: IMP.set_gyro_bias
      with:
        bias_1: steps.update.final_bias[0]
        bias_2: steps.update.final_bias[1]
        bias_3: steps.update.final_bias[2]

plots:
  # seed 003 Fig. 3: the signal against the excursion of the *estimated* attitude from the nominal
  # one (2 asin of the X / Y part of conj(q_nominal) * q_estimated), not the commanded angle: the
  # control error of the slew is in the estimated attitude, as in the fit of step earth_direction
  - id: signal_x
    title: Signal strength during the slew about X, against the estimated excursion
    x:
      value: >-
        deg(2 * asin(params.q_nominal[0] * tm.qx1 - tm.qx0 * params.q_nominal[1]
        - (params.q_nominal[2] * tm.qx3 - params.q_nominal[3] * tm.qx2)))
      label: Estimated rotation about X from the nominal attitude (deg)
    y: {value: tm.agc_x, label: Signal strength (dB)}
  - id: signal_y
    title: Signal strength during the slew about Y, against the estimated excursion
    x:
      value: >-
        deg(2 * asin(params.q_nominal[0] * tm.qy2 - tm.qy0 * params.q_nominal[2]
        - (params.q_nominal[3] * tm.qy1 - params.q_nominal[1] * tm.qy3)))
      label: Estimated rotation about Y from the nominal attitude (deg)
    y: {value: tm.agc_y, label: Signal strength (dB)}

simulation:
  evaluation:
    simulator: blinding_simulator.slews_tm
    with:
      q_nominal: params.q_nominal
      earth_direction: params.earth_direction
      sun_direction: params.sun_direction
      boresight: sc.hga.boresight
      drift: {value: [0.001047197551, -0.001396263402, 0.00872664626], unit: rad}
      sas_to_sc: sc.sas.sas_to_sc
      half_power_angle: rad(sc.hga.half_power_angle)
      amplitude: rad(sc.slews.amplitude)
      slew_duration: sc.slews.duration
      dt: sc.slews.sample_period
      gap: sc.slews.gap
      t_start: params.t_slew_x
  tm:
    AAST_Q0: q0
    AAST_Q1: q1
    AAST_Q2: q2
    AAST_Q3: q3
    GS_AGC_X: agc
    ASAS_IXP: sas_xp
    ASAS_IXM: sas_xm
    ASAS_IYP: sas_yp
    ASAS_IYM: sas_ym
