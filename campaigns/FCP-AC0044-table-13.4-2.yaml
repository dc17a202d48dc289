# yaml-language-server: $schema=../schemas/campaign.schema.json
campaign: FCP-AC0044-table-13.4-2
title: FCP-AC0044 inertia estimation errors by slew configuration (seed 000 Table 13.4-2)
description: >-
  The inertia calibration of FCP-AC0044 (estimate_inertia, seed 000 §13.3) over the simulated
  slew configurations of Table 13.4-2 that the slew simulator models (algorithms/inertia_simulator.py):
  run 1, the reference (SADE limited to level 4, gyro configuration 1, Y rate as designed);
  run 3, SADE off; run 4, SADE in autonomous tracking with no speed limitation; run 5, the
  worst-case gyro configuration (noise amplification 16 on the variance, 4 on sigma); run 6, a
  lower slew rate about Y (the Y angle scaled by 1.5/3.5, the seed's rate ratio). Errors: percent
  of the true diagonal terms, kg.m^2 on the cross terms (the table's columns). Run 2 (separated
  slews at lower X/Z rates) is not a setting here: FCP-AC0044 always slews X, then Y, then Z.
procedure: FCP-AC0044
params:
  q_initial: "1,0,0,0"
  t_start: "200000"
  t_upload: "199000"
  sun_direction: "1,0,0"
# run 6's lower Y rate is below the rate FCP-AC0044's preparation requires on purpose
waive: {rate_y_reached: "campaign: run 6 of seed 000 Table 13.4-2 flies a lower Y rate on purpose"}
seed: 13042
repeats: 20
grid:
  run: [1, 3, 4, 5, 6]
set:
  params.sim_sade: "'off' if vary.run == 3 else ('unlimited' if vary.run == 4 else 'limited')"
  params.sim_gyro_factor: "4.0 if vary.run == 5 else 1.0"
  params.angles: "[30.0, 20.0 * 1.5 / 3.5 if vary.run == 6 else 20.0, 30.0]"
compare:
  j11:
    estimate: steps.inertia.inertia[0][0]
    truth: params.sim_true_inertia[0][0]
    error: percent
  j22:
    estimate: steps.inertia.inertia[1][1]
    truth: params.sim_true_inertia[1][1]
    error: percent
  j33:
    estimate: steps.inertia.inertia[2][2]
    truth: params.sim_true_inertia[2][2]
    error: percent
  j12:
    estimate: steps.inertia.inertia[0][1]
    truth: params.sim_true_inertia[0][1]
    unit: kg.m^2
  j13:
    estimate: steps.inertia.inertia[0][2]
    truth: params.sim_true_inertia[0][2]
    unit: kg.m^2
  j23:
    estimate: steps.inertia.inertia[1][2]
    truth: params.sim_true_inertia[1][2]
    unit: kg.m^2
