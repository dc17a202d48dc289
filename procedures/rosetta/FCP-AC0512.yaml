# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-AC0512
title: Earth Strobing Mode recovery - peak timing, gyro bias about the Sun line, stop at the Earth phase
version: "1.0"
mission: rosetta
author: fcp flight dynamics team
purpose: >-
  Rosetta in Earth Strobing Mode (ESM, lost in space, rotating about the Sun line with the MGA on
  the cone through the Earth): change the revolution period from 6 h to 2 h with tight control
  gains, time the MGA signal peaks at the ground station, derive the gyro bias about the Sun line
  from the deviation of the peak period from 2 h, update the bias and stop the rotation at the
  Earth phase angle for a continuous link (seed 003 §6; the seed says "increase the rotation period
  to 2 hours": from 6 h it is a decrease of the period, an increase of the rate). The procedure
  identifier is representative.
references:
  - seed 003 §6 (Rosetta's Earth Strobing Mode), Fig. 8
applicability:
  modes: [SM/ESM]
duration: {value: 10, unit: h, representative: true}
configuration:
  start:
    - Safe mode, Earth Strobing Mode, 6 h revolution about the Sun line, MGA carrier detected by the ground station
  end:
    - ESM rotation stopped with the MGA on the Earth, gyro bias about the Sun line updated
preconditions:
  - The MGA carrier has been detected once (the S/C can be telecommanded, uplink budget less restrictive than downlink)
contingencies:
  - id: CRP-AC0513
    title: No signal peak at the predicted time (representative CRP identifier)
    when: a peak is missed by more than a tenth of the period

parameters:
  t_period_change:
    type: obt
    description: On-board time at which the 2 h period and the tight gains are commanded
  t_window:
    type: obt
    description: Start of the recording of the signal at the 2 h period (after the transition)
  duration:
    type: number
    unit: h
    default: 8
    minimum: 6
    maximum: 48
    description: Length of the recording (at least three peaks)
  t_update:
    type: obt
    description: On-board time of the gyro bias update
  onboard_bias:
    type: number
    unit: deg/h
    default: 0.0
    description: Gyro bias about the Sun line currently used on board (representative default)

telemetry:
  signal:
    mnemonic: GS_MGA_AGC
    window: {start: params.t_window, duration: "convert(params.duration, 'h', 's')"}
    description: MGA signal strength at the ground station at the 2 h period
  phase:
    mnemonic: NACE0PHA
    window: {start: params.t_window, duration: "convert(params.duration, 'h', 's')"}
    description: On-board guidance phase angle about the Sun line

phases:
  preparation:
    - id: period_change
      tc: ESM.set_rotation_period
      with:
        period: convert(sc.earth_strobing_mode.fast_period, 'h', 's')
        gain_set: "'tight'"
      go_no_go: Flight director confirms the carrier detection before changing the period from 6 h to 2 h
  execution:
    - manual: Record the MGA signal strength at the ground station over the window, time-correlated with OBT
      expect: One sharp peak every 2 h (seed 003 §6)
  evaluation:
    - id: esm
      title: Peak times, period and gyro bias about the Sun line (seed 003 §6)
      compute: contingency.esm_gyro_bias
      with:
        t_start: params.t_window
        sample_period: sc.earth_strobing_mode.sample_period
        signal: tm.signal
        phase: tm.phase
        commanded_period: convert(sc.earth_strobing_mode.fast_period, 'h', 's')
        t_update: params.t_update
        depth_db: sc.earth_strobing_mode.peak_depth
    - id: bias_accuracy
      title: Uncertainty of the bias about the Sun line within the limit
      check: {value: "convert(steps.esm.bias_sigma, 'rad/s', 'deg/h')", le: sc.earth_strobing_mode.bias_sigma_max}
      severity: hold
    - id: bias_plausible
      title: Residual bias about the Sun line plausible
      check: {value: "abs(convert(steps.esm.bias, 'rad/s', 'deg/h'))", le: sc.earth_strobing_mode.bias_max}
      severity: warn
      why: A larger value points at a missed or a spurious peak.
    - id: bias_update
      tc: ESM.set_gyro_bias_sun_line
      with:
        bias: "convert(params.onboard_bias, 'deg/h', 'rad/s') + steps.esm.bias"
      go_no_go: Flight director confirms the peak period and the bias before the update at t_update
    - id: stop_at_earth
      tc: ESM.stop_rotation_at_phase
      with:
        phase: steps.esm.earth_phase
    - manual: Switch the MGA to a modulated signal carrying telemetry
      expect: Continuous link, telemetry received

plots:
  - id: signal
    title: MGA signal strength at the ground station
    x: {value: tm.phase, label: On-board phase angle (rad)}
    y: {value: tm.signal, label: Signal strength (dB)}

simulation:
  evaluation:
    simulator: blinding_simulator.esm_tm
    with:
      commanded_period: convert(sc.earth_strobing_mode.fast_period, 'h', 's')
      residual_bias: {value: 4.8e-6, unit: rad/s}
      strobing_angle: {value: 1.0472, unit: rad}
      half_power_angle: rad(sc.earth_strobing_mode.mga_half_power_angle)
      duration: "convert(params.duration, 'h', 's')"
      dt: sc.earth_strobing_mode.sample_period
      t_start: params.t_window
      first_peak: {value: 2500, unit: s}
  tm:
    GS_MGA_AGC: mga_agc
    NACE0PHA: phase
