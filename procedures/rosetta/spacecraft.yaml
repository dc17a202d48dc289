# Rosetta spacecraft database: every value fcp's Rosetta procedures use, with its source.
# Leaves are {value, unit, source, description}; `representative: true` marks a value that no seed
# gives (chosen to be plausible, to be replaced by the flight value).
mission: rosetta
spacecraft: Rosetta
description: Rosetta AOCMS data for the on-ground processing of seed 000 (RO-MMT-TN-2180 issue 3)
data:
  solar_arrays:
    participation_sa:
      value:
        # eps*sqrt(M) X, Y, Z (sqrt(kg)) then eps*sqrt(I) X, Y, Z (sqrt(kg).m), SA frame, wrt attachment point
        - [0.0, -0.002, 7.311, 80.055, -0.045, 0.004]     # 1st out-of-plane
        - [-0.174, 0.006, -3.934, -11.068, -0.044, 1.777] # 2nd out-of-plane
        - [7.942, -0.001, -0.086, -0.239, 0.022, -81.144] # 1st in-plane
        - [0.09, 0.0, 0.022, 0.042, 5.218, -0.882]        # 1st torsion
      unit: "1"
      source: seed 000 §14.2.1 Table 14.2-1
      description: >-
        Modal participation factors L_A/SA of the Y+ solar array (rows: 1st out-of-plane,
        2nd out-of-plane, 1st in-plane, 1st torsion), in the SA frame wrt the attachment point A.
        Mixed units (sqrt(kg) then sqrt(kg).m) kept as the seed tabulates them.
    sa_to_sc:
      value: [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]
      unit: "1"
      source: seed 000 §14.2.1 (M_SA->SC, Y+ wing in canonical position)
      description: Transformation matrix from the Y+ SA frame to the spacecraft frame
    attachment_point:
      value: [0.0, 1.0645, 1.32113]
      unit: m
      source: seed 000 §14.2.1 (Y+ SA attachment point A, mechanical frame)
      description: Mean coordinates of the Y+ SA attachment point wrt the launcher interface plane
    cantilever_frequency:
      nominal:
        value: [0.064, 0.42, 0.296, 0.55]
        unit: Hz
        source: seed 000 §14.2.1 Table 14.2-1
        description: Nominal cantilever frequencies (1st OOP, 2nd OOP, 1st IP, 1st torsion)
      min:
        value: [0.059, 0.39, 0.25, 0.51]
        unit: Hz
        source: seed 000 §14.2.2 Table 14.2-4
        description: Minimum cantilever frequencies (dispersion -7.5 %, -15 % in-plane)
      max:
        value: [0.069, 0.45, 0.34, 0.59]
        unit: Hz
        source: seed 000 §14.2.2 Table 14.2-4
        description: Maximum cantilever frequencies (dispersion +7.5 %, +15 % in-plane)
    cantilever_damping_ratio:
      value: 2.5e-3
      unit: "1"
      source: seed 000 §14.2.4
      description: Cantilever damping ratio of every SA flexible mode
    wing_frequency_difference:
      value: [0.075, 0.05, 0.05, 0.05]
      unit: "1"
      source: seed 000 §14.2.3 Table 14.2-7
      description: >-
        Maximum cantilever frequency difference alpha between the two wings, as Table 14.2-7
        prints it (7.5 % on the 1st out-of-plane row; the text gives 7.5 % to the in-plane mode).
  mass_properties:
    com_bol:
      value: [0.028, 0.009, 1.2545]
      unit: m
      source: seed 000 §14.2.1 (G at BOL)
      description: Spacecraft centre of mass in the mechanical frame, at BOL
    inertia_without_sa:
      mean:
        value: [2863.5, 2917.7, 1906.6]
        unit: kg.m^2
        source: seed 000 §14.2.1 ((max + min) / 2, stowed spacecraft at BOL)
        description: Principal inertias of the spacecraft without the solar arrays, mean values
      min:
        value: [2317.04, 2365.1, 1701.3]
        unit: kg.m^2
        source: seed 000 §14.2.2
        description: Minimum inertias of the spacecraft without the solar arrays
      max:
        value: [3409.97, 3470.38, 2111.98]
        unit: kg.m^2
        source: seed 000 §14.2.2
        description: Maximum inertias of the spacecraft without the solar arrays
  rwa:
    sc_to_rw:
      value: [[0, 1, 0.82], [0.82, -1, 0], [0.82, 0, -0.82]]
      unit: "1"
      source: seed 000 §14.3.1
      description: Matrix from the spacecraft frame to the reaction wheel frame (RWA A, B, C axes)
    max_delta_h_per_offloading:
      value: 2.0
      unit: N.m.s
      source: seed 000 §14.3.1
      description: Largest wheel momentum variation per wheel that keeps one off-loading cycle (one thruster actuation)
    h_w_max_warning:
      value: 37.8
      unit: N.m.s
      source: seed 000 §4.2.1 (H_Wmax, warning limit)
      description: Maximum allowable reaction wheel angular momentum
  imp:
    tm_rate:
      value: 8.0
      unit: Hz
      source: seed 000 §14.3.1
      description: TM storage frequency of the IMP ORB rates during the calibration
  flexible_mode_calibration:
    t_calib:
      value: 100.0
      unit: s
      source: seed 000 §14.3.1
      description: Duration of the rate acquisition (frequency resolution 0.01 Hz)
    rcs_not_on_extra_margin:
      value: 10.0
      unit: s
      source: seed 000 §14.3.1
      description: Added to the margin when the RCS ORB was not switched on before the WOL
    wol_entry_timeout:
      value: 60.0
      unit: s
      representative: true
      source: representative (no seed value)
      description: Time allowed between WOL_MGR.switch_on and the entry into WOLP
    wol_exit_timeout:
      value: 120.0
      unit: s
      representative: true
      source: representative (no seed value)
      description: Time allowed between the entry into WOLP and the automatic return to NM/GSEP
    out_of_plane:
      delta_h_sc:
        value: [0.0, 0.0, 1.0]
        unit: N.m.s
        source: seed 000 §14.3.1
        description: Momentum variation about S/C Z, exciting the two out-of-plane modes
      margin:
        value: 10.0
        unit: s
        source: seed 000 §14.3.1
        description: Delta t between the WOL entry and the start of the acquisition
      mode_rows:
        value: [0, 1]
        unit: "1"
        source: seed 000 §14.2 (rows of Tables 14.2-1..14.2-8)
        description: Table rows of the calibrated modes (1st and 2nd out-of-plane)
      axis:
        value: 2
        unit: "1"
        source: seed 000 §14.3.1 (rate about S/C Z)
        description: Spacecraft axis index (0 X, 1 Y, 2 Z) of the rate TM and of the inertia
    in_plane:
      delta_h_sc:
        value: [1.0, 0.0, 0.0]
        unit: N.m.s
        source: seed 000 §14.3.1
        description: Momentum variation about S/C X, exciting the 1st in-plane mode
      margin:
        value: 10.0
        unit: s
        source: seed 000 §14.3.1
        description: Delta t between the WOL entry and the start of the acquisition
      mode_rows:
        value: [2]
        unit: "1"
        source: seed 000 §14.2
        description: Table row of the calibrated mode (1st in-plane)
      axis:
        value: 0
        unit: "1"
        source: seed 000 §14.3.1 (rate about S/C X)
        description: Spacecraft axis index (0 X, 1 Y, 2 Z) of the rate TM and of the inertia
    torsion:
      delta_h_sc:
        value: [0.0, 2.0, 0.0]
        unit: N.m.s
        source: seed 000 §14.3.1
        description: Largest momentum variation about S/C Y, exciting the 1st torsion mode
      margin:
        value: 40.0
        unit: s
        source: seed 000 §14.3.1
        description: Delta t between the WOL entry and the start of the acquisition (lowest inertia axis)
      mode_rows:
        value: [3]
        unit: "1"
        source: seed 000 §14.2
        description: Table row of the calibrated mode (1st torsion)
      axis:
        value: 1
        unit: "1"
        source: seed 000 §14.3.1 (rate about S/C Y)
        description: Spacecraft axis index (0 X, 1 Y, 2 Z) of the rate TM and of the inertia
  sadm:
    prohibited_zones:
      value: [[165.0, 195.0]]
      unit: deg
      representative: true
      source: representative (no seed value; cable wrap around 180 deg)
      description: SADM angles the SA must not be driven to, [low, high]
    solar_aspect_limit:
      value: 10.0
      unit: deg
      source: seed 000 §4.2.2.5
      description: Largest solar aspect angle seen by the SA-mounted Sun sensor (linear range Sun pointing surveillance)
  hga:
    prohibited_azimuth_zones:
      value: [[100.0, 140.0]]
      unit: deg
      representative: true
      source: representative (no seed value; body blockage)
      description: HGA azimuths the APME must not be driven to, [low, high]
    prohibited_elevation_zones:
      value: [[30.0, 90.0]]
      unit: deg
      representative: true
      source: representative (no seed value)
      description: HGA elevations the APME must not be driven to, [low, high]
  slew:
    sc_inertia:
      value: [[17425.3, 29.9, 171.8], [29.9, 1705.2, -1.8], [171.8, -1.8, 17451.7]]
      unit: kg.m^2
      source: seed 000 §13.4.2 (in-flight estimate of the deployed S/C inertia)
      description: S/C inertia used for the slew profiles
    wheel_inertia:
      value: 0.108
      unit: kg.m^2
      representative: true
      source: representative (seed 000 §4.2.2.2 refers to ref. [4] without the value)
      description: Inertia of each reaction wheel (I_W1 = I_W2 = I_W3)
    h_w_max:
      value: 30.0
      unit: N.m.s
      source: seed 000 §4.2.2.5 (typical, 8 N.m.s margin below the 37.8 N.m.s warning limit)
      description: Largest wheel angular momentum a slew may use
    t_w_max:
      value: 0.1
      unit: N.m
      source: seed 000 §4.2.2.5 (typical, 0.05 N.m margin below 0.15 N.m)
      description: Largest wheel torque a slew may use
    dt_s:
      value: 1.0
      unit: s
      source: seed 000 §4.2.2.4
      description: Slew time search step
    dt:
      value: 1.0
      unit: s
      source: seed 000 §4.2.2.4 ("a resolution of 1 s is classical")
      description: Profile time step
    gsp:
      t_ramp:
        value: 0.0
        unit: s
        source: seed 000 §4.2.2.2 (0 s in GSP)
        description: Torque ramp time in NM/GSP (bang-coast-bang)
    fpap:
      t_ramp:
        value: 15.0
        unit: s
        source: seed 000 §4.2.2.2 (typically 15 s in FPAP)
        description: Torque ramp time in NM/FPAP (smoothed profile)
    sade_y_rate_limit:
      value: 0.5
      unit: deg/s
      source: seed 000 §4.2.2.5 (SADE level 6)
      description: Largest rate about S/C Y with the SADMs in autonomous tracking
    apme_rate_limit:
      value: 0.5
      unit: deg/s
      source: seed 000 §4.2.2.5
      description: Largest rate about every S/C axis with the HGA tracking the Earth
    apme_acceleration_limit:
      value: 0.1
      unit: deg/s/min
      source: seed 000 §4.2.2.5
      description: Largest angular acceleration with the HGA tracking the Earth
  guidance:
    thd_angle:
      value: 0.01
      unit: deg
      source: seed 000 §5.2.2.2
      description: Largest pointing error of the guidance segments
    thd_rate:
      value: 1.0e-4
      unit: deg/s
      source: seed 000 §5.2.2.2
      description: Largest rate error of the guidance segments
    acc_limit:
      value: 3.0e-5
      unit: rad/s^2
      source: seed 000 §5.2.2.2
      description: Acceleration above which the on-board feed-forward torque is computed
    max_order:
      value: 7
      unit: "1"
      source: seed 000 §5.2.2 (flight software limit)
      description: Highest degree of the Chebyshev segments
    nb_max:
      value: 1000
      unit: "1"
      representative: true
      source: representative (the seed gives no value)
      description: Most dichotomy iterations
    continuity:
      value: 0.01
      unit: deg
      source: seed 000 §13.2.1
      description: Continuity with the previous and next commanded attitude
  inertia_calibration:
    thd_angle:
      value: 0.1
      unit: deg
      source: seed 000 §13.2.1 (relaxed accuracy for the inertia calibration slew)
      description: Largest pointing error of the calibration slew segments
    thd_rate:
      value: 1.0e-3
      unit: deg/s
      representative: true
      source: representative (relaxed tenfold with the angle, seed 000 §13.2.1 relaxes the angle only)
      description: Largest rate error of the calibration slew segments
    min_rate_x:
      value: 0.05
      unit: deg/s
      source: seed 000 §13.2.2
      description: Rate to reach about S/C X
    min_rate_y:
      value: 0.2
      unit: deg/s
      source: seed 000 §13.2.2
      description: Rate to reach about S/C Y
    min_rate_z:
      value: 0.05
      unit: deg/s
      source: seed 000 §13.2.2
      description: Rate to reach about S/C Z
    sade_level_4_rate:
      value: 0.05
      unit: deg/s
      source: seed 000 §13.2.2
      description: SADE speed at level 4, the limit during the calibration slew
    # evaluation of the slew (seed 000 §13.3), issue 11
    accuracy_requirement:
      value: 3.0
      unit: "%"
      source: seed 000 §13.1 (+/-3 % on the diagonal moments in NM during comet observation)
      description: Required accuracy of the on-board diagonal moments of inertia
    cross_goal:
      value: 50.0
      unit: kg.m^2
      source: seed 000 §13.1 (typical figure retained as a goal for the cross products)
      description: Goal on the accuracy of the cross products of inertia
    prediction_accuracy:
      value: 15.0
      unit: "%"
      source: seed 000 §13.1 (+/-15 % from the mass balancing prediction tools)
      description: Accuracy of the predicted (on-board before calibration) diagonal moments
    window_before:
      value: 10.0
      unit: s
      representative: true
      source: representative (seed 000 §13.3.1 asks for a first sample at rest, before the slew)
      description: TM kept before the GSP entry, the inertial reference at rest
    window_after:
      value: 10.0
      unit: s
      representative: true
      source: representative
      description: TM kept after the end of the slew profile
    max_reference_rate:
      value: 0.01
      unit: deg/s
      representative: true
      source: representative (seed 000 §13.3.1 assumes omega(0) ~ 0, "well converged")
      description: Largest body rate norm at the reference sample
    simulation:
      true_inertia:
        value: [[17404.4, 24.7, 168.8], [24.7, 1693.3, 0.8], [168.8, 0.8, 17391.9]]
        unit: kg.m^2
        representative: true
        source: representative (seed 000 §13.4.2 estimate minus its error matrix |dJ|, signs chosen by fcp)
        description: True S/C inertia of the dry-run simulation of the slew
      inertia_change:
        value: [[10.4, 1.2, 4.5], [1.2, 0.03, 0.7], [4.5, 0.7, 10.4]]
        unit: kg.m^2
        source: seed 000 §13.4.2 (SA motion during the reference run, +0.06 %, +0.002 %, +0.06 %, +1.2, +4.5, +0.7 kg.m^2)
        description: Change of the true inertia over the simulated slew (solar arrays)
  ephemerides:
    thd_earth:
      value: 0.01
      unit: deg
      source: seed 000 §5.2.2.1 (0.01 deg = 0.00017 rad)
      description: Largest Earth-to-S/C direction error of the on-board ephemerides
    thd_sun:
      value: 0.01
      unit: deg
      source: seed 000 §5.2.2.1
      description: Largest Sun-to-S/C direction error of the on-board ephemerides
  # ---- issue 9: attitude guidance laws, AFM, NSH, SpM (seed 000 §2, §3, §6, §7, §8) ----
  attitude_guidance:
    ecliptic_normal:
      value: [0.0, -0.3977771559319137, 0.9174820620691818]
      unit: "1"
      source: IAU 1976 obliquity of J2000, 84381.448 arcsec (as fcp.algorithms.ephemerides)
      description: Normal to the mean ecliptic of J2000 (ecliptic North), J2000 equatorial, Z_ecl of seed 000 §3.3.2
    pointed_axis:
      value: [1.0, 0.0, 0.0]
      unit: "1"
      source: seed 000 §3.3.2 (nominally [1 0 0])
      description: S/C axis pointed at the Earth or the Sun by the autonomous guidance
    ssce_min_angle:
      value: 2.0
      unit: deg
      source: seed 000 §3.2.1
      description: Smallest Sun-S/C-Earth angle for the SSCE option
    ssce_min_earth_distance:
      value: 40000.0
      unit: km
      source: seed 000 §3.2.2
      description: Smallest Earth distance for the SSCE option (the SSCE plane turns too fast below)
    sun_out_of_xz_limit:
      value: 5.0
      unit: deg
      source: seed 000 §2.2.1, §3.2.1 (IFPA-800)
      description: Largest Sun angle out of the S/C XZ plane with the Earth pointed and the ecliptic option
    sun_aspect_surveillance:
      value: 10.0
      unit: deg
      source: seed 000 §2.2.1
      description: Sun angle out of the XZ plane that triggers the Sun aspect angle surveillance
    shm_min_earth_distance_default:
      value: 0.9
      unit: au
      source: seed 000 §2.2.2
      description: Default SHM minimum S/C-Earth distance for Earth pointing, stored on board at launch
    continuity:
      value: 0.01
      unit: deg
      source: seed 000 §13.2.1 (continuity of the commanded attitude, as sc.guidance.continuity)
      description: Largest jump of the commanded attitude at a guidance transition
  nsh:
    g4_max:
      value: 15.0
      unit: deg
      source: seed 000 §7.2.1 (ref. [6])
      description: Linear range Sun pointing surveillance (G4) limit seen by the SA-mounted SAS
    recommended_dead_band_width:
      value: 10.0
      unit: deg
      source: seed 000 §7.2.1 ("below typically +-5 deg", full width)
      description: Recommended full width of the Earth-pointing dead-band in NSH
  afm:
    max_inclination:
      value: 4.0
      unit: deg
      source: seed 000 §6.5.2 (|i| = errY <= 4 deg)
      description: Largest on-board estimated fly-by plane inclination error
    z_ast:
      value: [0.0, 0.0, 1.0]
      unit: "1"
      representative: true
      source: representative (seed 000 §6.2.2 gives it after the NAVCAM/payload calibration; nominal +Z)
      description: Payload bore-sight to be pointed at the asteroid, S/C frame
  # --- thrusters and accelerometers (issue 10: seed 000 chapters 9, 10, 11) -------------------
  thrusters:
    # The seeds do not give the Rosetta thruster geometry (it is in their ref. [4]): this 2x12
    # layout is representative, built to have every property seed 000 §9.1/§9.2.1 states: pods 1-8
    # at the corners of a box around the CoM, tilted 30 deg from the Z axis in the tangential
    # direction, so that the eight give pure torques (no net force); each quadruplet 1/2/3/4 (+X),
    # 3/4/5/6 (-Z), 5/6/7/8 (-X), 1/2/7/8 (+Z), 1/3/6/8 (+Y), 2/4/5/7 (-Y) sits on one body side and
    # gives 3-axis torque; 3/4/5/6 thrust towards +Z (Z torques in burn with a residual thrust along
    # the burn), 1/2/7/8 towards -Z; pods 9-12 on the -Z face thrust along +Z (burns in
    # off-modulation). B sits 5 cm from A in its pod, parallel to it. tests/algorithms/test_thrusters.py checks
    # these properties.
    thrust:
      value: [10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0]
      unit: N
      source: seed 000 §9.2.2 (Thrust, 10 N each at blow-down factor 1; A branch first, then B)
      description: Default nominal thrust of the 24 thrusters with pressurised tanks
    thrust_pos:
      value:
        - [1.00, 1.05, 2.25]  # 1A
        - [1.00, -1.05, 2.25]  # 2A
        - [1.00, 1.05, 0.25]  # 3A
        - [1.00, -1.05, 0.25]  # 4A
        - [-1.00, -1.05, 0.25]  # 5A
        - [-1.00, 1.05, 0.25]  # 6A
        - [-1.00, -1.05, 2.25]  # 7A
        - [-1.00, 1.05, 2.25]  # 8A
        - [0.75, 0.80, 0.00]  # 9A
        - [0.75, -0.80, 0.00]  # 10A
        - [-0.75, -0.80, 0.00]  # 11A
        - [-0.75, 0.80, 0.00]  # 12A
        - [1.00, 1.05, 2.20]  # 1B
        - [1.00, -1.05, 2.20]  # 2B
        - [1.00, 1.05, 0.30]  # 3B
        - [1.00, -1.05, 0.30]  # 4B
        - [-1.00, -1.05, 0.30]  # 5B
        - [-1.00, 1.05, 0.30]  # 6B
        - [-1.00, -1.05, 2.20]  # 7B
        - [-1.00, 1.05, 2.20]  # 8B
        - [0.70, 0.80, 0.00]  # 9B
        - [0.70, -0.80, 0.00]  # 10B
        - [-0.70, -0.80, 0.00]  # 11B
        - [-0.70, 0.80, 0.00]  # 12B
      unit: m
      representative: true
      source: representative (seed 000 §9.1 gives the layout's properties, ref. [4] the values)
      description: >-
        Positions of the 24 thrusters in the spacecraft geometrical (mechanical) frame, one row a
        thruster (the seed's 3x24 Thrust_pos transposed), A branch first, then B
    thrust_dir:
      value:
        - [-0.35355339, 0.35355339, -0.8660254]  # 1A
        - [-0.35355339, -0.35355339, -0.8660254]  # 2A
        - [-0.35355339, 0.35355339, 0.8660254]  # 3A
        - [-0.35355339, -0.35355339, 0.8660254]  # 4A
        - [0.35355339, -0.35355339, 0.8660254]  # 5A
        - [0.35355339, 0.35355339, 0.8660254]  # 6A
        - [0.35355339, -0.35355339, -0.8660254]  # 7A
        - [0.35355339, 0.35355339, -0.8660254]  # 8A
        - [0.0, 0.0, 1.0]  # 9A
        - [0.0, 0.0, 1.0]  # 10A
        - [0.0, 0.0, 1.0]  # 11A
        - [0.0, 0.0, 1.0]  # 12A
        - [-0.35355339, 0.35355339, -0.8660254]  # 1B
        - [-0.35355339, -0.35355339, -0.8660254]  # 2B
        - [-0.35355339, 0.35355339, 0.8660254]  # 3B
        - [-0.35355339, -0.35355339, 0.8660254]  # 4B
        - [0.35355339, -0.35355339, 0.8660254]  # 5B
        - [0.35355339, 0.35355339, 0.8660254]  # 6B
        - [0.35355339, -0.35355339, -0.8660254]  # 7B
        - [0.35355339, 0.35355339, -0.8660254]  # 8B
        - [0.0, 0.0, 1.0]  # 9B
        - [0.0, 0.0, 1.0]  # 10B
        - [0.0, 0.0, 1.0]  # 11B
        - [0.0, 0.0, 1.0]  # 12B
      unit: "1"
      representative: true
      source: representative (seed 000 §9.1 gives the layout's properties, ref. [4] the values)
      description: >-
        Thrust direction cosines (direction of the force on the spacecraft) of the 24 thrusters,
        one row a thruster (the seed's 3x24 Thrust_dir transposed), A branch first, then B
    tdc:
      value: [1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3]
      unit: "1"
      source: seed 000 §9.1 (TDC table; TDCnA drives the A thrusters, TDCnB the B ones)
      description: Thruster Driver Control module of each pod 1-12 (same number in both ACMs)
    quadruplets:
      value: [[1, 2, 3, 4], [3, 4, 5, 6], [5, 6, 7, 8], [1, 2, 7, 8], [1, 3, 6, 8], [2, 4, 5, 7]]
      unit: "1"
      source: seed 000 §9.2.1
      description: Tilted-thruster quadruplets on one body side, the smallest sets giving 3-axis torque
    min_on_time:
      value: 0.005
      unit: s
      source: seed 000 §9.2.2 (5 ms, from its ref. [4])
      description: Thruster minimum on-time of the on-board modulator (Minimum Impulse Bit)
    efficiency_cold:
      value: [0.002, 0.010]
      unit: s
      representative: true
      source: representative (alpha_cold, beta_cold are in seed 000 ref. [11])
      description: Cold pulse efficiency model coefficients alpha, beta (t_eff = t (t + alpha) / (t + beta))
    efficiency_hot:
      value: [0.003, 0.008]
      unit: s
      representative: true
      source: representative (alpha_hot, beta_hot are in seed 000 ref. [11])
      description: Hot pulse efficiency model coefficients alpha, beta (t_eff = t (t + alpha) / (t + beta))
    ctrl_period_ocm:
      value: 1.5
      unit: s
      source: seed 000 §10.3.2 (RCS_ORB.ctrl_period in OCM Vectored Thrust)
      description: Thruster actuation period in OCM vectored thrust
    min_frc_ratio_ocm:
      value: 0.05
      unit: "1"
      source: seed 000 §10.3.2 (initial thrust ratio of the OCM thrust modulation ramp)
      description: Force ratio of a vectored thrust in OCM
    min_frc_ratio_nm:
      value: 1.0
      unit: "1"
      source: seed 000 §10.3.2 (thrust manoeuvre in NM-WDP or SKM-EAH)
      description: Force ratio of a thrust manoeuvre in NM-WDP or SKM-EAH
  accelerometers:
    positions:
      # seed 000 §11.2.2 table (mm), one row an accelerometer X, Y, Z of the IMP, S/C axes, in m
      imp_a:
        value: [[-0.54242, -0.78780, 0.46663], [-0.55946, -0.82633, 0.38191], [-0.52386, -0.84896, 0.39831]]
        unit: m
        source: seed 000 §11.2.2 (accelerometer positions table, IMP A)
        description: Positions of the X, Y, Z accelerometers of IMP A (rows) in the S/C frame
      imp_b:
        value: [[-0.80770, -0.78780, 0.38022], [-0.87255, -0.82633, 0.43734], [-0.87615, -0.84896, 0.39831]]
        unit: m
        source: seed 000 §11.2.2 (accelerometer positions table, IMP B)
        description: Positions of the X, Y, Z accelerometers of IMP B (rows) in the S/C frame
      imp_c:
        value: [[-0.74989, -0.78780, 0.65316], [-0.66800, -0.82633, 0.68077], [-0.70000, -0.84896, 0.70340]]
        unit: m
        source: seed 000 §11.2.2 (accelerometer positions table, IMP C)
        description: Positions of the X, Y, Z accelerometers of IMP C (rows) in the S/C frame
    sc_to_imp:
      imp_a:
        # the seed prints element (3,2) as +sqrt(3)/2, which makes rows 1 and 3 non-orthogonal
        # (dot product sqrt(3)/2): -sqrt(3)/2 is the only one-sign fix giving a rotation (det +1)
        value: [[0.61237244, 0.5, 0.61237244], [-0.70710678, 0.0, 0.70710678], [0.35355339, -0.8660254, 0.35355339]]
        unit: "1"
        source: seed 000 §11.2.2 (T_SC/IMPA, element (3,2) sign corrected)
        description: T_SC/IMP of IMP A (position in IMP axes = T^t . position in S/C axes)
      imp_b:
        value: [[0.61237244, 0.5, 0.61237244], [-0.70710678, 0.0, 0.70710678], [0.35355339, -0.8660254, 0.35355339]]
        unit: "1"
        source: seed 000 §11.2.2 (T_SC/IMPB, printed equal to T_SC/IMPA, element (3,2) sign corrected)
        description: T_SC/IMP of IMP B (position in IMP axes = T^t . position in S/C axes)
      imp_c:
        value: [[0.0, -1.0, 0.0], [-0.70710678, 0.0, 0.70710678], [-0.70710678, 0.0, -0.70710678]]
        unit: "1"
        source: seed 000 §11.2.2 (T_SC/IMPC)
        description: T_SC/IMP of IMP C (position in IMP axes = T^t . position in S/C axes)
    sampling_period:
      value: 0.125
      unit: s
      source: seed 000 §11.2.1 (on-board software sampling period)
      description: IMP_SWR sampling period Delta T of the size-effect correction
  # --- Earth Strobing Mode recovery (seed 003 §6), issue 12 ---
  earth_strobing_mode:
    initial_period:
      value: 6
      unit: h
      source: seed 003 §6 (the S/C starts to rotate around the Sun line with a revolution period of 6 hours)
      description: Revolution period about the Sun line at the ESM entry
    fast_period:
      value: 2
      unit: h
      source: seed 003 §6 (the ground can change the rotation period to 2 hours)
      description: Revolution period commanded for the peak timing
    sample_period:
      value: 10
      unit: s
      representative: true
      source: representative (the 10 s of the Mars Express ground station record, seed 003 §3.1)
      description: Sampling period of the MGA signal strength and of the phase TM
    mga_half_power_angle:
      value: 5
      unit: deg
      representative: true
      source: representative (MGA 3 dB half cone)
      description: 3 dB half cone of the MGA
    peak_depth:
      value: 15
      unit: "1"
      representative: true
      source: representative (dB below each peak used to time it; below, the ground station sees noise)
      description: Depth of the signal used for the peak timing (dB)
    bias_sigma_max:
      value: 0.05
      unit: deg/h
      representative: true
      source: representative
      description: Largest accepted 1-sigma uncertainty of the bias about the Sun line
    bias_max:
      value: 5
      unit: deg/h
      representative: true
      source: representative
      description: Largest plausible residual bias about the Sun line
  # --- STR / CAM misalignments in-flight calibration (seed 000 §12, FCP-AC0220), issue 11 ---
  star_calibration:
    str_to_sat_qua_a:
      value: [0.853553390593, 0.353553390593, -0.146446609407, -0.353553390593]
      unit: "1"
      representative: true
      source: representative (STR A bore-sight (-0.5, -0.5, 0.707) in S/C axes, away from the Sun on +X; the seeds give no STR orientation)
      description: STR A frame wrt the S/C frame (str_to_sat_qua_A, fcp convention; the seed's Q_STR/SC is its conjugate)
    str_to_sat_qua_b:
      value: [0.353553390593, 0.146446609407, -0.353553390593, -0.853553390593]
      unit: "1"
      representative: true
      source: representative (STR B bore-sight (-0.5, 0.5, 0.707) in S/C axes)
      description: STR B frame wrt the S/C frame (str_to_sat_qua_B)
    cam_to_sat_qua_a:
      value: [1.0, 0.0, 0.0, 0.0]
      unit: "1"
      representative: true
      source: representative (NAVCAM bore-sight +Z as sc.flyby's payload axis; CAM axes = S/C axes)
      description: CAM A frame wrt the S/C frame (cam_to_sat_qua_A), the reference of the calibration
    cam_to_sat_qua_b:
      value: [1.0, 0.0, 0.0, 0.0]
      unit: "1"
      representative: true
      source: representative (same nominal orientation as CAM A, the case of seed 000 §12.2.4.2.2)
      description: CAM B frame wrt the S/C frame (cam_to_sat_qua_B)
    n_attitudes:
      value: 100
      unit: "1"
      source: seed 000 §12.2.1 (up to 100 star patterns filter the STR random bias)
      description: Number of inertial attitudes
    hold_duration:
      value: 100
      unit: s
      source: seed 000 §12.2.1 (100 STR measurements at 1 Hz, 10 CAM measurements at 0.1 Hz)
      description: Inertial hold per attitude
    transition_duration:
      value: 200
      unit: s
      representative: true
      source: representative (NM-FPAP slew between two neighbouring attitudes of the sequence and settling)
      description: From the end of one hold to the start of the next
    str_tm_rate:
      value: 1.0
      unit: Hz
      source: seed 000 §12.2.1 (STR packet acquired once every 1 s)
      description: STR Autonomous Acquisition / Tracking packet rate
    cam_tm_rate:
      value: 0.1
      unit: Hz
      source: seed 000 §12.2.1 (CAM measurement once every 10 s)
      description: CAM Point Target Tracking packet rate
    str_samples:
      value: 100
      unit: "1"
      source: seed 000 §12.2.4.2.1
      description: STR samples averaged per hold
    cam_samples:
      value: 10
      unit: "1"
      source: seed 000 §12.2.4.2.1
      description: CAM samples averaged per hold
    cam_fov:
      value: 4.9
      unit: deg
      source: seed 000 §12.2.2 (5 x 5 deg reduced to 4.9 deg for margins)
      description: CAM field used for the star selection
    catalogue_mag_max:
      value: 11.0
      unit: "1"
      source: seed 000 §12.2.1 (the CAM magnitude sensitivity)
      description: Faintest star of the ground catalogue
    max_plausible_misalignment:
      value: 0.5
      unit: deg
      representative: true
      source: representative (a few times the seed's typical 0.2 deg, §12.3.1; beyond, a sensor mounting or a quaternion is in question)
      description: Largest component of an estimated misalignment accepted without a warning
