# Every procedure of procedures/ is dry-run by tests/test_dry_runs.py with each parameter set
# listed here; its TC stack is compared to tests/golden/<id>__<case>.tc_stack.json (reviewed).
# Regenerate after a reviewed change with: FCP_UPDATE_GOLDEN=1 python -m pytest tests/test_dry_runs.py
FCP-AC0600:
  out_of_plane: {mode: out_of_plane}
  in_plane: {mode: in_plane}
  torsion: {mode: torsion}
  rcs_orb_off: {mode: out_of_plane, rcs_orb_switched_on: "false"}
FCP-AC0410:
  sun_ahead: {q_target: "1,0,0,0", sun_direction: "0.9,0.1,-0.3"}
FCP-AC0450:
  earth_below: {q_target: "0.9238795325112867,0,0.3826834323650898,0", earth_direction: "0.2,0.1,-0.97"}
FCP-AC0040:
  gsp_60deg:
    guidance_phase: gsp
    q_initial: "1,0,0,0"
    q_final: "0.8660254037844387,0.15152288168283162,0.25253813613805267,0.40406101782088427"
    t_start: "100000"
    t_upload: "99000"
    sun_direction: "0.8,0.6,0"
    earth_direction: "0.9,0,-0.43589"
  fpap_hga_off:
    guidance_phase: fpap
    q_initial: "1,0,0,0"
    q_final: "0.9961946980917455,0,0.08715574274765817,0"
    t_start: "100000"
    t_upload: "99000"
    sun_direction: "1,0,0"
    earth_direction: "0.9,0,-0.43589"
    hga_tracking: "false"
FCP-AC0044:
  reference:
    q_initial: "1,0,0,0"
    t_start: "200000"
    t_upload: "199000"
    sun_direction: "1,0,0"
  # issue 11: the slew flown with the SADE in autonomous tracking (seed 000 Table 13.4-2, run 4):
  # J22 comes out ~2.5 % off and J12, J23 ~80 kg.m^2: the on-board cross-products comparison warns
  sade_unlimited:
    q_initial: "1,0,0,0"
    t_start: "200000"
    t_upload: "199000"
    sun_direction: "1,0,0"
    sim_sade: unlimited
FCP-AC0172:
  keplerian_two_weeks:
    source: keplerian
    start_utc: "2004-06-01T00:00:00Z"
    obt_at_start: "8000000"
    t_upload: "7990000"
# --- Galileo FOC (seed 004), issue 13 ---
FCP-GA0501:
  # Galileo's nominal orbit (representative angles): the command passes every check
  nominal_orbit:
    epoch_utc: "2014-08-23T19:10:00Z"
    uplink_utc: "2014-08-23T19:41:40Z"
    a: "29599.8"
    e: "0.0002"
    i: "56"
    raan: "30"
    argp: "0"
    mean_anomaly: "100"
  # the same, with the jump from the command made one day earlier on the same orbit
  nominal_orbit_jump:
    epoch_utc: "2014-08-23T19:10:00Z"
    uplink_utc: "2014-08-23T19:41:40Z"
    a: "29599.8"
    e: "0.0002"
    i: "56"
    raan: "30"
    argp: "0"
    mean_anomaly: "100"
    check_jump: "true"
    previous_epoch_utc: "2014-08-22T19:10:00Z"
    previous_command: "[[29599.80078125,0.00019999999494757503,0.9773843884468079,0.5235987901687622,6.2831854820251465,3.600220203399658],[9.822955462368554e-07,-3.9801537066175285e-11,1.1196934004975567e-11,-5.252587698123534e-09,1.8638583298979938e-07,0.0001237972464878112]]"
FCP-GA0701:
  # a manoeuvre early in the recovery, 10 % less dV than prepared: the factor goes 0.95 -> 0.855
  recovery_manoeuvre:
    dv_target: "0.8"
    dv_measured: "0.72"
  # late in the recovery (16 kg left, ~7 bar) with the pressurant mass initially used: the PVT
  # mass is ~5 kg below the book-keeping (seed 004 §6), flagged by the warn check
  late_recovery_old_helium:
    dv_target: "0.5"
    propellant_before: "16"
    helium_mass: "0.0898"
    calibration: "0.85"
FCP-GA0201:
  both_deployed: {t_start: "1000", simulated_scenario: both_deployed}
  # the FOC L3 signature: L_est,1-deploy keeps L, flagged by the warn check (recovery FCP-GA0211)
  one_wing_stowed: {t_start: "1000", simulated_scenario: one_wing_stowed}
FCP-GA0211:
  # S/C 262: -Y wing stowed, three 10 deg slews (seed 004 §2.3)
  sc262_minus_y: {stowed_wing: minus_y}
  # S/C 261: +Y wing stowed, 10, 10 and 5 deg (seed 004 §2.3)
  sc261_plus_y: {stowed_wing: plus_y, elevation: "25"}
FCP-GA0301:
  sun_maintenance_36h: {t_start: "100000"}
# ---- issue 9: guidance transitions, AFM, SHM, SpM, NSH ----
FCP-AC0021:
  earth_ssce_2004:
    x_axis_option: Earth
    y_axis_option: SSCE
    transition_utc: "2004-06-01T00:00:00Z"
  sun_ecliptic_south:
    x_axis_option: Sun
    y_axis_option: ecliptic
    y_axis_north: "false"
    transition_utc: "2004-09-15T12:00:00Z"
FCP-AC0030:
  steins_like:
    v_rel: "5154.590518444025,-6013.688938184696,3350.4838369886165"
    los: "0.6187834793491831,-0.6822221209276847,0.3894611449187845"
    los_utc: "2008-09-05T17:38:00Z"
    d_min: "800"
    t_entry: "99998800"
    t_ca: "100000000"
    t_exit: "100001200"
    q_fpap_exit: "0.3090163867588773,-0.22176122925150588,0.5065659370943391,-0.7737711427102223"
FCP-AC0061:
  earth_departure_2009:
    start_utc: "2009-11-14T00:00:00Z"
FCP-AC0026:
  dsh_entry_2011:
    entry_utc: "2011-06-08T00:00:00Z"
    spin_direction: "0.3,0.9,0.3"
FCP-AC0070:
  pm5_seed_rule:
    start_utc: "2009-11-14T00:00:00Z"
  pm1_lookahead:
    start_utc: "2009-11-14T00:00:00Z"
    dead_band: "1"
    strategy: lookahead
    y_axis_north: "false"
# --- thrusters and ΔV manoeuvres (issue 10) ---
FCP-AC0032:
  nominal_ocm: {map_step: "2"}
  redundant_3b_failed: {config: redundant, red_used_thr: "BBABBBBBBBBB", nom_used_thr: "AAAAAAAAAAAA", map_step: "2"}
FCP-AC0310:
  optimum_z: {thrust_direction: "0.0321,0.0025,-0.9995"}
  forced_x: {thrust_direction: "1,0,0", blow_down_factor: "0.8"}
FCP-AC0320:
  default_branches: {}
  thruster_3a_failed: {nom_used_thr: "AABAAAAAAAAA", red_used_thr: "BBABBBBBBBBB"}
FCP-AC0300:
  nominal_bol: {}
  redundant_half_tank: {config: redundant, com: "0.03,0.01,1.1", blow_down_factor: "0.7"}
FCP-AC0640:
  plus_z_all_thrusters: {thrust_direction: "0,0,1", map_step: "5"}
  tilted_only_y: {thrust_direction: "0,1,0", use_z_thrusters: "false", map_step: "5"}
# ---- issue 12: star tracker blinding contingencies (seed 003) ----
FCP-MX0100:
  drift_23h: {t_slew_x: "200000", t_upload: "190000", t_frozen: "117200"}
FCP-AC0512:
  esm_2h_peaks: {t_period_change: "100000", t_window: "110000", t_update: "140000"}
# --- STR / CAM misalignments (seed 000 §12), issue 11 ---
FCP-AC0220:
  six_attitudes: {t_start: "300000", n_attitudes: "6"}
  seed_pairs: {t_start: "300000", n_attitudes: "6", estimator: pairs}
