# yaml-language-server: $schema=../schemas/campaign.schema.json
campaign: FCP-AC0600-crlb
title: FCP-AC0600 torsion-mode estimators against the Cramér-Rao lower bound
description: >-
  Frequency and damping ratio of the torsion mode estimated by the FCP-AC0600 evaluation (the
  damped-sinusoid fit, and the seed's DFT peak / amplitude-ratio methods for comparison) over
  white gyro noise levels, mode amplitudes and frequencies on and off the 0.01 Hz DFT grid, each
  cell compared with the Cramér-Rao lower bound of one damped sinusoid in white Gaussian noise at
  the same noise (algorithms/cramer_rao.py). Goal: the fit's spread within 1.5 times the bound.
procedure: FCP-AC0600
params: {mode: torsion}
seed: 20261215
repeats: 30
grid:
  noise: [2.0e-6, 5.0e-6, 1.0e-5]       # rad/s, 1 sigma per 8 Hz sample, white
  amplitude: [2.5e-5, 5.0e-5]           # rad/s at the thruster firing
  offset_bins: [0.0, 0.25, 0.5]         # true frequency (55 + offset) / 100 Hz: on the DFT grid, 1/4 and 1/2 bin off
random:
  phase: {uniform: [0.0, 6.283185307179586]}
set:
  simulation.execution.modes: "[[(55 + vary.offset_bins) / 100, 0.0025, vary.amplitude, vary.phase]]"
  # white Gaussian rate noise, the CRLB's model: no read-out noise, no quantisation, and an angular
  # random walk of noise / sqrt(f_tm) rad/sqrt(s) (the rate is the angle increment over 1/f_tm),
  # given in the simulator input's deg/sqrt(h): deg(), and 1/sqrt(s) = 60/sqrt(h)
  simulation.execution.gyro_read_out_noise: 0.0
  simulation.execution.gyro_lsb: 0.0
  simulation.execution.gyro_arw: "deg(vary.noise / sqrt(sc.imp.tm_rate)) * 60"
bounds:
  crlb:
    compute: cramer_rao.damped_sinusoid_crlb
    with:
      frequency: sim.execution.modes[0][0]
      damping: sim.execution.modes[0][1]
      # amplitude at the window start: the thrusters fire 1 s after the WOL entry (the simulator's
      # firing delay), the window starts steps.acquisition.margin after it
      amplitude: >-
        sim.execution.modes[0][2]
        * exp(-sim.execution.modes[0][1] * 2 * pi * sim.execution.modes[0][0] * (steps.acquisition.margin - 1))
      noise_std: vary.noise
      n_samples: sc.flexible_mode_calibration.t_calib * sc.imp.tm_rate
      f_s: sc.imp.tm_rate
compare:
  frequency:
    estimate: steps.freq.frequencies[0]
    truth: sim.execution.modes[0][0]
    unit: Hz
    bound: bounds.crlb.sigma_frequency
    goal: {spread_over_bound_le: 1.5}
  damping:
    estimate: steps.damping.xi
    truth: sim.execution.modes[0][1]
    bound: bounds.crlb.sigma_damping
    goal: {spread_over_bound_le: 1.5}
  frequency_seed_dft:
    estimate: steps.freq_seed.frequencies[0]
    truth: sim.execution.modes[0][0]
    unit: Hz
    bound: bounds.crlb.sigma_frequency
  damping_seed_ratio:
    estimate: steps.damping_seed.xi
    truth: sim.execution.modes[0][1]
    bound: bounds.crlb.sigma_damping
