# Rosetta TC database (the telecommands fcp's Rosetta procedures send).
# Floats sent to the AOCMS are MIL-STD-1750A 32-bit (seed 000 §5.2.4.9).
# Service type/subtype are given where a seed gives them; `representative: true` marks values
# chosen for fcp.
mission: rosetta
# PUS packets (fcp export-stack --format pus): the APID of every command (a command may
# override it with its own apid:) and, per command, service: [type, subtype] with its source.
apid: 769
apid_source: representative (0x301; seed 000 gives no APID)
commands:
  RWA_A.set_cmd_ang_mom:
    id: ZAC20035
    service: [172, 1]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    description: Set the off-loading reference angular momentum of RWA A
    source: seed 000 §14.3.1
    verifiers:
      acceptance:
        tm: TC_ACCEPTED
        eq: ZAC20035
        window: {start: 0, stop: 10}
        on_fail: ask
        representative: true
        source: representative (PUS (1,1) acceptance report within 10 s of the release)
    parameters:
      - name: ang_mom
        description: Reference angular momentum of RWA A (wheel frame)
        type: float
        unit: N.m.s
        encoding: mil1750a32
        min: -37.8
        max: 37.8
        range_source: seed 000 §4.2.1 (H_Wmax warning limit 37.8 N.m.s)
  RWA_B.set_cmd_ang_mom:
    id: ZAC20038
    service: [172, 2]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    description: Set the off-loading reference angular momentum of RWA B
    source: seed 000 §14.3.1
    verifiers:
      acceptance:
        tm: TC_ACCEPTED
        eq: ZAC20038
        window: {start: 0, stop: 10}
        on_fail: ask
        representative: true
        source: representative (PUS (1,1) acceptance report within 10 s of the release)
    parameters:
      - name: ang_mom
        description: Reference angular momentum of RWA B (wheel frame)
        type: float
        unit: N.m.s
        encoding: mil1750a32
        min: -37.8
        max: 37.8
        range_source: seed 000 §4.2.1 (H_Wmax warning limit 37.8 N.m.s)
  RWA_C.set_cmd_ang_mom:
    id: ZAC20041
    service: [172, 3]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    description: Set the off-loading reference angular momentum of RWA C
    source: seed 000 §14.3.1
    verifiers:
      acceptance:
        tm: TC_ACCEPTED
        eq: ZAC20041
        window: {start: 0, stop: 10}
        on_fail: ask
        representative: true
        source: representative (PUS (1,1) acceptance report within 10 s of the release)
    parameters:
      - name: ang_mom
        description: Reference angular momentum of RWA C (wheel frame)
        type: float
        unit: N.m.s
        encoding: mil1750a32
        min: -37.8
        max: 37.8
        range_source: seed 000 §4.2.1 (H_Wmax warning limit 37.8 N.m.s)
  WOL_MGR.switch_on:
    id: ZAC20188
    service: [172, 4]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    description: Trigger the reaction wheel off-loading phase (WOLP)
    source: seed 000 §14.3.1
    # Critical marking and reason are representative: seed 000 §14.3.1 says the off-loading is done
    # with thruster actuations, not how Rosetta's database classes the TC.
    critical:
      reason: triggers the thruster firings of the wheel off-loading (WOLP), which cannot be taken back once released (representative)
    verifiers:
      acceptance:
        tm: TC_ACCEPTED
        eq: ZAC20188
        window: {start: 0, stop: 10}
        on_fail: ask
        representative: true
        source: representative (PUS (1,1) acceptance report within 10 s of the release)
      execution:
        tm: AOCMS_PHASE
        eq: WOLP
        window: {start: 0, stop: sc.flexible_mode_calibration.wol_entry_timeout}
        on_fail: abort
        source: seed 000 §14.3.1 (the TC triggers the WOL phase); the entry timeout is representative (spacecraft.yaml)
    parameters: []
  SADE.rotate_and_hold:
    id: ZAS00410
    service: [172, 5]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Drive both SADMs off-line to an angle and hold them there (FCP-AC0410)
    source: representative (seed 000 §4.2.2.5 names the procedure, not the TC)
    parameters:
      - name: angle
        description: SA rotation angle about S/C +Y (0 = SA normal along +X)
        type: float
        unit: rad
        encoding: mil1750a32
        min: -3.141592653589793
        max: 3.141592653589793
        range_source: representative (one turn)
  SADE.resume_tracking:
    id: ZAS00411
    service: [172, 6]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Give the SADMs back to autonomous Sun tracking
    source: representative
    parameters: []
  APME.rotate_and_hold:
    id: ZAH00450
    service: [172, 7]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Drive the HGA off-line to an azimuth and elevation and hold it there (FCP-AC0450)
    source: representative (seed 000 §4.2.2.5 names the procedure, not the TC)
    parameters:
      - name: azimuth
        description: HGA azimuth about S/C +Z from +X
        type: float
        unit: rad
        encoding: mil1750a32
        min: -3.141592653589793
        max: 3.141592653589793
        range_source: representative
      - name: elevation
        description: HGA elevation from the S/C XY plane
        type: float
        unit: rad
        encoding: mil1750a32
        min: -1.5707963267948966
        max: 1.5707963267948966
        range_source: representative
  GRD_GUID.set_segments_initialisation:
    id: ZAG17200
    service_source: seed 000 §5.2.3.2 (TC(172,100))
    service: [172, 100]
    representative: true
    description: Upload the ground guidance segments (NM/GSP, NM/FPAP)
    source: seed 000 §5.2.3.2 (name and service; the identifier and encodings are representative, OBT as whole seconds)
    parameters:
      - name: nb_segments
        description: Number of segments
        type: integer
        encoding: uint16
        repeat_counter: true
        min: 1
        max: 1000
        range_source: representative
      - name: tc_date
        description: Sending date of the TC, per segment (OBT, s)
        type: integer
        unit: s
        encoding: uint32
        shape: [null]
      - name: segment_start_time
        description: Segment start time (OBT, s)
        type: integer
        unit: s
        encoding: uint32
        shape: [null]
      - name: segment_end_time
        description: Segment end time (OBT, s)
        type: integer
        unit: s
        encoding: uint32
        shape: [null]
      - name: deg_poly
        description: Degree of the segment polynomials
        type: integer
        encoding: uint8
        shape: [null]
        min: 0
        max: 7
        range_source: seed 000 §5.2.2 (flight software limit 7)
      - name: coeff_scal
        description: Chebyshev coefficients of Q0, T0..T7 (zero beyond the degree)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [null, 8]
        min: -2.0
        max: 2.0
        range_source: representative (quaternion Chebyshev coefficients stay within a few units)
      - name: coeff_vect_x
        description: Chebyshev coefficients of Q1
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [null, 8]
        min: -2.0
        max: 2.0
        range_source: representative (quaternion Chebyshev coefficients stay within a few units)
      - name: coeff_vect_y
        description: Chebyshev coefficients of Q2
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [null, 8]
        min: -2.0
        max: 2.0
        range_source: representative (quaternion Chebyshev coefficients stay within a few units)
      - name: coeff_vect_z
        description: Chebyshev coefficients of Q3
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [null, 8]
        min: -2.0
        max: 2.0
        range_source: representative (quaternion Chebyshev coefficients stay within a few units)
      - name: is_acceleration_computed
        description: Feed-forward guidance torque computed on board during the segment (1/0)
        type: integer
        encoding: uint8
        shape: [null]
        min: 0
        max: 1
  EPH_MGR.set_segments_initialisation:
    id: ZAE17297
    service_source: seed 000 §5.2.3.1 (TC(172,97))
    service: [172, 97]
    representative: true
    description: Upload the on-board ephemerides segments (Earth-to-S/C and Sun-to-S/C positions)
    source: seed 000 §5.2.3.1 (name and service; the identifier and encodings are representative, OBT as whole seconds)
    parameters:
      - name: nb_segments
        description: Number of segments
        type: integer
        encoding: uint16
        repeat_counter: true
        min: 1
        max: 1000
        range_source: representative
      - name: tc_date
        description: Sending date of the TC, per segment (OBT, s)
        type: integer
        unit: s
        encoding: uint32
        shape: [null]
      - name: segment_start_time
        description: Segment start time (OBT, s)
        type: integer
        unit: s
        encoding: uint32
        shape: [null]
      - name: segment_end_time
        description: Segment end time (OBT, s)
        type: integer
        unit: s
        encoding: uint32
        shape: [null]
      - name: deg_earth
        description: Degree of the Earth-to-S/C polynomials
        type: integer
        encoding: uint8
        shape: [null]
        min: 0
        max: 7
      - name: deg_sun
        description: Degree of the Sun-to-S/C polynomials
        type: integer
        encoding: uint8
        shape: [null]
        min: 0
        max: 7
      - name: coeff_earth_to_sc_pos_x
        description: Chebyshev coefficients of the Earth-to-S/C X (km)
        type: float
        unit: km
        encoding: mil1750a32
        shape: [null, 8]
      - name: coeff_earth_to_sc_pos_y
        description: Earth-to-S/C Y
        type: float
        unit: km
        encoding: mil1750a32
        shape: [null, 8]
      - name: coeff_earth_to_sc_pos_z
        description: Earth-to-S/C Z
        type: float
        unit: km
        encoding: mil1750a32
        shape: [null, 8]
      - name: coeff_sun_to_sc_pos_x
        description: Sun-to-S/C X
        type: float
        unit: km
        encoding: mil1750a32
        shape: [null, 8]
      - name: coeff_sun_to_sc_pos_y
        description: Sun-to-S/C Y
        type: float
        unit: km
        encoding: mil1750a32
        shape: [null, 8]
      - name: coeff_sun_to_sc_pos_z
        description: Sun-to-S/C Z
        type: float
        unit: km
        encoding: mil1750a32
        shape: [null, 8]
  # ---- issue 9: guidance transitions, AFM, SHM, SpM (seed 000 §2, §3, §6, §8); identifiers representative ----
  GUID_MGR.set_guiding_options:
    id: ZAG00021
    service: [172, 8]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Select the autonomous guiding options of NM/GSEP, GLEP or NSH (pointed body, Y plane, North/South)
    source: representative (seed 000 §3.1 names the options, not the TC)
    parameters:
      - name: x_axis_option
        description: Body pointed by the S/C X axis
        type: enum
        encoding: enum8
        values: {Earth: 0, Sun: 1}
      - name: y_axis_option
        description: Plane the S/C Y axis is kept perpendicular to
        type: enum
        encoding: enum8
        values: {ecliptic: 0, SSCE: 1}
      - name: y_axis_north
        description: Y towards the North side of the plane (SSCE - positive side of E x S)
        type: boolean
        encoding: bool8
  GUID_MGR.set_commanded_attitude:
    id: ZAG00022
    service: [172, 9]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Set the inertial commanded attitude quaternion (NM/WDP) before a guidance transition
    source: representative (seed 000 §3.1, §6.5.1 require it, no TC given)
    parameters:
      - name: q
        description: Commanded attitude of the S/C wrt J2000, scalar first
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [4]
        min: -1.0
        max: 1.0
        range_source: unit quaternion
  SHM_MGR.set_min_earth_distance:
    id: ZAS00061
    service: [172, 10]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Update the minimum S/C-Earth distance above which SHM points the Earth
    source: representative (seed 000 §2.1 says it is updated by TC, not which)
    parameters:
      - name: distance
        description: Minimum S/C-Earth distance for Earth pointing in SHM
        type: float
        unit: km
        encoding: mil1750a32
        min: 0.0
        max: 1.5e9
        range_source: representative (up to 10 AU)
  AFM_GUID.set_rast_quaternion:
    id: ZAF00031
    service: [172, 11]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Q_SC/Rast, the asteroid-pointing frame wrt the S/C frame (FCP-AC0030)
    source: seed 000 §6.1, §6.2 (parameter); identifier representative
    parameters:
      - name: q
        description: Q_SC/Rast, scalar first
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [4]
        min: -1.0
        max: 1.0
        range_source: unit quaternion
  AFM_GUID.set_flyby_plane_quaternion:
    id: ZAF00032
    service: [172, 12]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Q_Ri/J2000, the fly-by plane frame (FCP-AC0030)
    source: seed 000 §6.1, §6.3 (parameter); identifier representative
    parameters:
      - name: q
        description: Q_Ri/J2000, scalar first
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [4]
        min: -1.0
        max: 1.0
        range_source: unit quaternion
  AFM_GUID.set_flyby_parameters:
    id: ZAF00033
    service: [172, 13]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Relative speed, minimum distance and closest approach time of the fly-by (FCP-AC0030)
    source: seed 000 §6.4.1 (AFM attitude guidance parameters and time of flight data); identifier representative
    parameters:
      - name: v_rel
        description: Norm of the S/C - asteroid relative velocity
        type: float
        unit: m/s
        encoding: mil1750a32
        min: 0.0
        max: 100000.0
        range_source: representative
      - name: d_min
        description: Minimum S/C - asteroid distance
        type: float
        unit: m
        encoding: mil1750a32
        min: 0.0
        max: 1.0e9
        range_source: representative
      - name: t_ca
        description: Closest approach (OBT)
        type: integer
        unit: s
        encoding: uint32
      - name: eps_geom
        description: Fly-by geometry (+1 or -1)
        type: integer
        encoding: int16
        min: -1
        max: 1
  SPM_MGR.set_spin_parameters:
    id: ZAP00026
    service: [172, 14]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Spin direction and SpM entry attitude for the Deep Space Hibernation entry
    source: representative (seed 000 §8.1, ref. [7] §7.26)
    parameters:
      - name: spin_direction
        description: Commanded inertial spin direction, J2000
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [3]
        min: -1.0
        max: 1.0
        range_source: unit vector
      - name: q_entry
        description: Attitude at SpM entry, S/C wrt J2000, scalar first
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [4]
        min: -1.0
        max: 1.0
        range_source: unit quaternion
  # --- thrusters and ΔV manoeuvres (issue 10: seed 000 chapters 9, 10, 11) --------------------
  OCM_MGR.set_thrust_direction:
    id: ZAO00032
    service: [172, 15]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Thrust direction in S/C axes of the next OCM vectored-thrust manoeuvre (FCP-AC0032)
    source: representative (seed 000 §10.1 names FCP-AC0032, not its TCs)
    parameters:
      - name: thrust_dir
        description: Unit thrust direction, S/C axes
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [3]
        min: -1.0
        max: 1.0
        range_source: unit vector
  RCS_ORB.set_frc_thr_ratio:
    id: ZAR00310
    service: [172, 16]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Thrust ratio vectors of the nominal and redundant configurations for a vectored thrust (FCP-AC0310, FCP-AC0640)
    source: representative (seed 000 §10.4.3 names nom/red_frc_thr_ratio, not the TC)
    parameters:
      - name: nom_frc_thr_ratio
        description: Thrust ratio vector of the nominal configuration, pods 1-12
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [12]
        min: 0.0
        max: 1.0
        range_source: seed 000 §10.4.4 (normalised to a maximum of 1)
      - name: red_frc_thr_ratio
        description: Thrust ratio vector of the redundant configuration, pods 1-12
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [12]
        min: 0.0
        max: 1.0
        range_source: seed 000 §10.4.4 (normalised to a maximum of 1)
  RCS_ORB.set_thr_config:
    id: ZAR00901
    service: [172, 17]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Thruster configurations nom/red_used_thr and nom/red_numb_thr
    source: representative (seed 000 §9.2.3 names the RCS_ORB parameters, not the TCs)
    parameters:
      - name: nom_used_thr
        description: nom_used_thr, pods 1-12 (0 empty, 1 branch A, 2 branch B)
        type: integer
        encoding: uint8
        shape: [12]
        min: 0
        max: 2
        range_source: seed 000 §9.2.1 (A, B or 0)
      - name: red_used_thr
        description: red_used_thr, pods 1-12 (0 empty, 1 branch A, 2 branch B)
        type: integer
        encoding: uint8
        shape: [12]
        min: 0
        max: 2
        range_source: seed 000 §9.2.1 (A, B or 0)
      - name: nom_numb_thr
        description: nom_numb_thr, number of tilted thrusters
        type: integer
        encoding: uint8
        min: 0
        max: 8
        range_source: seed 000 §9.2.3
      - name: red_numb_thr
        description: red_numb_thr, number of tilted thrusters
        type: integer
        encoding: uint8
        min: 0
        max: 8
        range_source: seed 000 §9.2.3
  RCS_ORB.set_conf_mat:
    id: ZAR00902
    service: [172, 18]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Force and torque thruster participation matrices
    source: representative (seed 000 §9.2.3 names the RCS_ORB parameters, not the TCs)
    parameters:
      - name: nom_thr_frc_conf_mat
        description: nom_thr_frc_conf_mat (3 x 12)
        type: float
        unit: N
        encoding: mil1750a32
        shape: [3, 12]
        min: -15.0
        max: 15.0
        range_source: representative (10 N thrusters, blow-down factor up to 1.5)
      - name: nom_thr_trq_conf_mat
        description: nom_thr_trq_conf_mat (3 x 12)
        type: float
        unit: N.m
        encoding: mil1750a32
        shape: [3, 12]
        min: -100.0
        max: 100.0
        range_source: representative (lever arms below 5 m)
      - name: red_thr_frc_conf_mat
        description: red_thr_frc_conf_mat (3 x 12)
        type: float
        unit: N
        encoding: mil1750a32
        shape: [3, 12]
        min: -15.0
        max: 15.0
        range_source: representative (10 N thrusters, blow-down factor up to 1.5)
      - name: red_thr_trq_conf_mat
        description: red_thr_trq_conf_mat (3 x 12)
        type: float
        unit: N.m
        encoding: mil1750a32
        shape: [3, 12]
        min: -100.0
        max: 100.0
        range_source: representative (lever arms below 5 m)
  RCS_ORB.set_act_tables:
    id: ZAR00903
    service: [172, 19]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Actuation tables of the tilted thrusters and of the burns
    source: representative (seed 000 §9.2.3 names the RCS_ORB parameters, not the TCs)
    parameters:
      - name: nom_act_table
        description: nom_act_table (8 x 6, -X -Y -Z +X +Y +Z, empty pods last)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [8, 6]
        min: 0.0
        max: 1.0
        range_source: seed 000 §9.2.4.3 (normalised to a maximum of 1)
      - name: nom_burn_act_table_xy
        description: nom_burn_act_table_xy (4 x 4, -X +X -Y +Y)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [4, 4]
        min: 0.0
        max: 1.0
        range_source: seed 000 §9.2.4.2 (normalised to a maximum of 1)
      - name: nom_burn_act_table_z
        description: nom_burn_act_table_z (8 x 2, -Z +Z, empty pods last)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [8, 2]
        min: 0.0
        max: 1.0
        range_source: seed 000 §9.2.4.3 (normalised to a maximum of 1)
      - name: red_act_table
        description: red_act_table (8 x 6, -X -Y -Z +X +Y +Z, empty pods last)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [8, 6]
        min: 0.0
        max: 1.0
        range_source: seed 000 §9.2.4.3 (normalised to a maximum of 1)
      - name: red_burn_act_table_xy
        description: red_burn_act_table_xy (4 x 4, -X +X -Y +Y)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [4, 4]
        min: 0.0
        max: 1.0
        range_source: seed 000 §9.2.4.2 (normalised to a maximum of 1)
      - name: red_burn_act_table_z
        description: red_burn_act_table_z (8 x 2, -Z +Z, empty pods last)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [8, 2]
        min: 0.0
        max: 1.0
        range_source: seed 000 §9.2.4.3 (normalised to a maximum of 1)
  RCS_ORB.set_optim:
    id: ZAR00904
    service: [172, 20]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Steepest descent vectors of the on-times optimisation
    source: representative (seed 000 §9.2.3 names the RCS_ORB parameters, not the TCs)
    parameters:
      - name: nom_optim_1st_vect
        description: nom_optim_1st_vect (8, empty pods last)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [8]
        min: -8.0
        max: 8.0
        range_source: representative (projection of [1..1] on a null space, norm <= sqrt(8))
      - name: nom_optim_2nd_mat
        description: nom_optim_2nd_mat (3 x 4)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [3, 4]
        min: -3.0
        max: 3.0
        range_source: representative (projection of [1 1 1] on a null space, norm <= sqrt(3))
      - name: red_optim_1st_vect
        description: red_optim_1st_vect (8, empty pods last)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [8]
        min: -8.0
        max: 8.0
        range_source: representative (projection of [1..1] on a null space, norm <= sqrt(8))
      - name: red_optim_2nd_mat
        description: red_optim_2nd_mat (3 x 4)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [3, 4]
        min: -3.0
        max: 3.0
        range_source: representative (projection of [1 1 1] on a null space, norm <= sqrt(3))
  RCS_ORB.set_torque_limits:
    id: ZAR00905
    service: [172, 21]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Maximum torques and minimum torque impulses
    source: representative (seed 000 §9.2.3 names the RCS_ORB parameters, not the TCs)
    parameters:
      - name: nom_max_neg_trq
        description: nom_max_neg_trq (2 x 3, rows tilted then burn)
        type: float
        unit: N.m
        encoding: mil1750a32
        shape: [2, 3]
        min: -500.0
        max: 0.0
        range_source: representative (negative by definition)
      - name: nom_max_pos_trq
        description: nom_max_pos_trq (2 x 3, rows tilted then burn)
        type: float
        unit: N.m
        encoding: mil1750a32
        shape: [2, 3]
        min: 0.0
        max: 500.0
        range_source: representative (positive by definition)
      - name: nom_min_neg_imp
        description: nom_min_neg_imp (2 x 3, rows cold then hot)
        type: float
        unit: N.m.s
        encoding: mil1750a32
        shape: [2, 3]
        min: -10.0
        max: 0.0
        range_source: representative (negative by definition)
      - name: nom_min_pos_imp
        description: nom_min_pos_imp (2 x 3, rows cold then hot)
        type: float
        unit: N.m.s
        encoding: mil1750a32
        shape: [2, 3]
        min: 0.0
        max: 10.0
        range_source: representative (positive by definition)
      - name: red_max_neg_trq
        description: red_max_neg_trq (2 x 3, rows tilted then burn)
        type: float
        unit: N.m
        encoding: mil1750a32
        shape: [2, 3]
        min: -500.0
        max: 0.0
        range_source: representative (negative by definition)
      - name: red_max_pos_trq
        description: red_max_pos_trq (2 x 3, rows tilted then burn)
        type: float
        unit: N.m
        encoding: mil1750a32
        shape: [2, 3]
        min: 0.0
        max: 500.0
        range_source: representative (positive by definition)
      - name: red_min_neg_imp
        description: red_min_neg_imp (2 x 3, rows cold then hot)
        type: float
        unit: N.m.s
        encoding: mil1750a32
        shape: [2, 3]
        min: -10.0
        max: 0.0
        range_source: representative (negative by definition)
      - name: red_min_pos_imp
        description: red_min_pos_imp (2 x 3, rows cold then hot)
        type: float
        unit: N.m.s
        encoding: mil1750a32
        shape: [2, 3]
        min: 0.0
        max: 10.0
        range_source: representative (positive by definition)
  OCM_MGR.set_bfp_deadband_factor:
    id: ZAO00903
    service: [172, 22]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Z-axis torque dead-band factor for burns, Ocm_mgr.BFP_deadband_factor(3)
    source: representative (seed 000 §9.2.4.3 names the parameter, not the TC)
    parameters:
      - name: bfp_deadband_factor
        description: Ocm_mgr.BFP_deadband_factor(3)
        type: float
        unit: "1"
        encoding: mil1750a32
        min: 0.0
        max: 2.0
        range_source: representative (a ratio of torques, about 0.5)
  AOCMS.set_burn_disturbing_torque:
    id: ZAO00300
    service: [172, 23]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Feed-forward disturbing torque of the -Z thrusters in a burn (FCP-AC0300)
    source: representative (seed 000 §10.2 names disturb_trq, not the TC)
    parameters:
      - name: disturb_trq
        description: Predicted -Z thrusters disturbing torque, S/C axes (same sign as predicted)
        type: float
        unit: N.m
        encoding: mil1750a32
        shape: [3]
        min: -50.0
        max: 50.0
        range_source: representative
  IMP_SWR.set_size_effect_a:
    id: ZAI00301
    service: [172, 24]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Accelerometer size-effect matrices of IMP A (FCP-AC0300)
    source: representative (seed 000 §11.2.3 names the matrices, not the TC)
    parameters:
      - name: ang_acc_coef_mat
        description: ang_acc_coef_mat of IMP A (3 x 3)
        type: float
        unit: m
        encoding: mil1750a32
        shape: [3, 3]
        min: -5.0
        max: 5.0
        range_source: representative (lever arms below 5 m)
      - name: rate_square_coef_mat
        description: rate_square_coef_mat of IMP A (3 x 3)
        type: float
        unit: m
        encoding: mil1750a32
        shape: [3, 3]
        min: -5.0
        max: 5.0
        range_source: representative (lever arms below 5 m)
      - name: rate_product_coef_mat
        description: rate_product_coef_mat of IMP A (3 x 3)
        type: float
        unit: m
        encoding: mil1750a32
        shape: [3, 3]
        min: -5.0
        max: 5.0
        range_source: representative (lever arms below 5 m)
  IMP_SWR.set_size_effect_b:
    id: ZAI00302
    service: [172, 25]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Accelerometer size-effect matrices of IMP B (FCP-AC0300)
    source: representative (seed 000 §11.2.3 names the matrices, not the TC)
    parameters:
      - name: ang_acc_coef_mat
        description: ang_acc_coef_mat of IMP B (3 x 3)
        type: float
        unit: m
        encoding: mil1750a32
        shape: [3, 3]
        min: -5.0
        max: 5.0
        range_source: representative (lever arms below 5 m)
      - name: rate_square_coef_mat
        description: rate_square_coef_mat of IMP B (3 x 3)
        type: float
        unit: m
        encoding: mil1750a32
        shape: [3, 3]
        min: -5.0
        max: 5.0
        range_source: representative (lever arms below 5 m)
      - name: rate_product_coef_mat
        description: rate_product_coef_mat of IMP B (3 x 3)
        type: float
        unit: m
        encoding: mil1750a32
        shape: [3, 3]
        min: -5.0
        max: 5.0
        range_source: representative (lever arms below 5 m)
  IMP_SWR.set_size_effect_c:
    id: ZAI00303
    service: [172, 26]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Accelerometer size-effect matrices of IMP C (FCP-AC0300)
    source: representative (seed 000 §11.2.3 names the matrices, not the TC)
    parameters:
      - name: ang_acc_coef_mat
        description: ang_acc_coef_mat of IMP C (3 x 3)
        type: float
        unit: m
        encoding: mil1750a32
        shape: [3, 3]
        min: -5.0
        max: 5.0
        range_source: representative (lever arms below 5 m)
      - name: rate_square_coef_mat
        description: rate_square_coef_mat of IMP C (3 x 3)
        type: float
        unit: m
        encoding: mil1750a32
        shape: [3, 3]
        min: -5.0
        max: 5.0
        range_source: representative (lever arms below 5 m)
      - name: rate_product_coef_mat
        description: rate_product_coef_mat of IMP C (3 x 3)
        type: float
        unit: m
        encoding: mil1750a32
        shape: [3, 3]
        min: -5.0
        max: 5.0
        range_source: representative (lever arms below 5 m)
  RCS_ORB.set_burn_parameters:
    id: ZAR00906
    service: [172, 27]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: RCS_ORB parameters of the burns, updated for the predicted CoM (FCP-AC0300)
    source: representative (seed 000 §9.2.4.2 names the parameters, not the TC)
    parameters:
      - name: nom_burn_act_table_xy
        description: nom_burn_act_table_xy (4 x 4, -X +X -Y +Y)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [4, 4]
        min: 0.0
        max: 1.0
        range_source: seed 000 §9.2.4.2 (normalised to a maximum of 1)
      - name: nom_optim_2nd_mat
        description: nom_optim_2nd_mat (3 x 4)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [3, 4]
        min: -3.0
        max: 3.0
        range_source: representative (projection of [1 1 1] on a null space, norm <= sqrt(3))
      - name: nom_max_neg_trq
        description: nom_max_neg_trq (2 x 3, rows tilted then burn)
        type: float
        unit: "N.m"
        encoding: mil1750a32
        shape: [2, 3]
        min: -500.0
        max: 0.0
        range_source: representative (negative by definition)
      - name: nom_max_pos_trq
        description: nom_max_pos_trq (2 x 3, rows tilted then burn)
        type: float
        unit: "N.m"
        encoding: mil1750a32
        shape: [2, 3]
        min: 0.0
        max: 500.0
        range_source: representative (positive by definition)
      - name: red_burn_act_table_xy
        description: red_burn_act_table_xy (4 x 4, -X +X -Y +Y)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [4, 4]
        min: 0.0
        max: 1.0
        range_source: seed 000 §9.2.4.2 (normalised to a maximum of 1)
      - name: red_optim_2nd_mat
        description: red_optim_2nd_mat (3 x 4)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [3, 4]
        min: -3.0
        max: 3.0
        range_source: representative (projection of [1 1 1] on a null space, norm <= sqrt(3))
      - name: red_max_neg_trq
        description: red_max_neg_trq (2 x 3, rows tilted then burn)
        type: float
        unit: "N.m"
        encoding: mil1750a32
        shape: [2, 3]
        min: -500.0
        max: 0.0
        range_source: representative (negative by definition)
      - name: red_max_pos_trq
        description: red_max_pos_trq (2 x 3, rows tilted then burn)
        type: float
        unit: "N.m"
        encoding: mil1750a32
        shape: [2, 3]
        min: 0.0
        max: 500.0
        range_source: representative (positive by definition)
  # --- Earth Strobing Mode recovery (seed 003 §6), issue 12: names, ids and encodings representative ---
  ESM.set_rotation_period:
    id: ZAE00001
    service: [172, 28]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Set the ESM revolution period about the Sun line and the control gain set
    source: seed 003 §6 (period change to 2 hours with appropriate control gains); name, id and encodings representative
    parameters:
      - name: period
        description: Revolution period about the Sun line
        type: float
        unit: s
        encoding: mil1750a32
        min: 600.0
        max: 86400.0
        range_source: representative
      - name: gain_set
        description: Control gain set (tight for the 2 h period)
        type: enum
        encoding: enum8
        values: {nominal: 0, tight: 1}
  ESM.set_gyro_bias_sun_line:
    id: ZAE00002
    service: [172, 29]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Set the gyro bias about the Sun line used by the ESM phase integration (on-board rate = measured - bias)
    source: seed 003 §6 (the gyro bias can be updated); name, id and encodings representative
    parameters:
      - name: bias
        description: Gyro bias about the Sun line
        type: float
        unit: rad/s
        encoding: mil1750a32
        min: -1.0e-4
        max: 1.0e-4
        range_source: representative (about 20 deg/h)
  ESM.stop_rotation_at_phase:
    id: ZAE00003
    service: [172, 30]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Stop the rotation about the Sun line when the guidance phase angle reaches the given value
    source: seed 003 §6 (the rotation can be stopped when it reaches the Earth phase angle); name, id and encodings representative
    parameters:
      - name: phase
        description: Guidance phase angle at which the rotation stops (the Earth's)
        type: float
        unit: rad
        encoding: mil1750a32
        min: 0.0
        max: 6.2832
        range_source: representative ([0, 2 pi))
  # --- spacecraft inertia calibration (seed 000 §13), issue 11 ---
  AOCMS_COMMON.set_sc_inertia_matrix:
    id: ZAC17278
    service: [172, 78]
    service_source: seed 000 §13.1 (TC(172,78))
    representative: true
    description: Up-link the S/C inertia matrix used on board (feed-forward and gyroscopic torques in SHM, NM, NSHM, AFM)
    source: seed 000 §13.1 (name and service TC(172,78)); the identifier, encoding and range are representative
    parameters:
      - name: inertia_matrix
        description: S/C inertia matrix in S/C axes (symmetric, 3 x 3)
        type: float
        unit: kg.m^2
        encoding: mil1750a32
        shape: [3, 3]
        min: -50000.0
        max: 50000.0
        range_source: representative (Rosetta's moments are below 20,000 kg.m^2, seed 000 §13.4.2)
  # --- STR / CAM misalignments in-flight calibration (seed 000 §12, FCP-AC0220), issue 11 ---
  GRD_GUID.set_calibration_attitudes:
    id: ZAG00220
    service: [172, 31]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: MTL of the calibration attitude sequence (NM/FPAP inertial holds) with their start dates
    source: representative (seed 000 §12.2.1 needs the sequence of ref_cmd_qua; its profile is in ref. [7])
    parameters:
      - name: nb_attitudes
        description: Number of inertial attitudes
        type: integer
        encoding: uint16
        min: 1
        max: 200
        range_source: representative (the seed uses 100)
      - name: hold_start
        description: Start of each inertial hold (OBT, s)
        type: integer
        unit: s
        encoding: uint32
        shape: [null]
      - name: ref_cmd_qua
        description: Commanded S/C attitude wrt J2000 of each hold, scalar first
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [null, 4]
        min: -1.0
        max: 1.0
        range_source: unit quaternion
  CAM_A.set_star_windows:
    id: ZAN00221
    service: [172, 32]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: MTL of the CAM A Point Target Tracking windows of every hold (predicted star coordinates and magnitudes)
    source: representative (seed 000 §12.2.4.1, the stars commanded to the CAM, predicted on its CCD)
    parameters:
      - name: nb_attitudes
        description: Number of inertial attitudes
        type: integer
        encoding: uint16
        min: 1
        max: 200
        range_source: representative (the seed uses 100)
      - name: window_date
        description: Date from which each hold's windows apply (OBT, s)
        type: integer
        unit: s
        encoding: uint32
        shape: [null]
      - name: nb_stars
        description: Stars to track per hold
        type: integer
        encoding: uint8
        shape: [null]
        min: 3
        max: 5
        range_source: seed 000 §12.2.4.1.3 (at most 5 tracked stars); fcp requires 3
      - name: star_x
        description: Predicted X coordinate of each window (tangent of the angle on the CAM X axis; 0 when unused)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [null, 5]
        min: -0.0437
        max: 0.0437
        range_source: seed 000 §12.2.2 (tan(2.5 deg), the 5 deg field)
      - name: star_y
        description: Predicted Y coordinate of each window (0 when unused)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [null, 5]
        min: -0.0437
        max: 0.0437
        range_source: seed 000 §12.2.2 (tan(2.5 deg), the 5 deg field)
      - name: magnitude
        description: Visual magnitude of each star (0 when unused)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [null, 5]
        min: -2.0
        max: 11.0
        range_source: seed 000 §12.2.1 (CAM sensitivity magnitude 11)
  CAM_B.set_star_windows:
    id: ZAN00222
    service: [172, 33]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: MTL of the CAM B Point Target Tracking windows of every hold (predicted star coordinates and magnitudes)
    source: representative (seed 000 §12.2.4.1, the stars commanded to the CAM, predicted on its CCD)
    parameters:
      - name: nb_attitudes
        description: Number of inertial attitudes
        type: integer
        encoding: uint16
        min: 1
        max: 200
        range_source: representative (the seed uses 100)
      - name: window_date
        description: Date from which each hold's windows apply (OBT, s)
        type: integer
        unit: s
        encoding: uint32
        shape: [null]
      - name: nb_stars
        description: Stars to track per hold
        type: integer
        encoding: uint8
        shape: [null]
        min: 3
        max: 5
        range_source: seed 000 §12.2.4.1.3 (at most 5 tracked stars); fcp requires 3
      - name: star_x
        description: Predicted X coordinate of each window (tangent of the angle on the CAM X axis; 0 when unused)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [null, 5]
        min: -0.0437
        max: 0.0437
        range_source: seed 000 §12.2.2 (tan(2.5 deg), the 5 deg field)
      - name: star_y
        description: Predicted Y coordinate of each window (0 when unused)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [null, 5]
        min: -0.0437
        max: 0.0437
        range_source: seed 000 §12.2.2 (tan(2.5 deg), the 5 deg field)
      - name: magnitude
        description: Visual magnitude of each star (0 when unused)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [null, 5]
        min: -2.0
        max: 11.0
        range_source: seed 000 §12.2.1 (CAM sensitivity magnitude 11)
  AOCMS_COMMON.set_str_to_sat_qua_a:
    id: ZAN00223
    service: [172, 34]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Update str_to_sat_qua_A, the STR A frame orientation in the S/C frame
    source: seed 000 §12.2.3 (the updated str_to_sat_qua_A; identifier and encoding representative)
    parameters:
      - name: str_to_sat_qua_a
        description: STR A frame wrt the S/C frame, scalar first (fcp convention, the seed's Q_X/SC conjugated)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [4]
        min: -1.0
        max: 1.0
        range_source: unit quaternion
  AOCMS_COMMON.set_str_to_sat_qua_b:
    id: ZAN00224
    service: [172, 35]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Update str_to_sat_qua_B, the STR B frame orientation in the S/C frame
    source: seed 000 §12.2.3 (the updated str_to_sat_qua_B; identifier and encoding representative)
    parameters:
      - name: str_to_sat_qua_b
        description: STR B frame wrt the S/C frame, scalar first (fcp convention, the seed's Q_X/SC conjugated)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [4]
        min: -1.0
        max: 1.0
        range_source: unit quaternion
  AOCMS_COMMON.set_cam_to_sat_qua_b:
    id: ZAN00225
    service: [172, 36]
    service_source: representative (AOCMS service 172 as in TC(172,97), TC(172,100) of seed 000 §5.2.3; subtype chosen for fcp)
    representative: true
    description: Update cam_to_sat_qua_B, the CAM B frame orientation in the S/C frame
    source: seed 000 §12.2.3 (the updated cam_to_sat_qua_B; identifier and encoding representative)
    parameters:
      - name: cam_to_sat_qua_b
        description: CAM B frame wrt the S/C frame, scalar first (fcp convention, the seed's Q_X/SC conjugated)
        type: float
        unit: "1"
        encoding: mil1750a32
        shape: [4]
        min: -1.0
        max: 1.0
        range_source: unit quaternion
