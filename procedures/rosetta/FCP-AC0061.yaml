# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-AC0061
title: Update of the SHM minimum S/C-Earth distance for Earth pointing
version: "1.0"
mission: rosetta
author: fcp flight dynamics team
purpose: >-
  Over a Sun-centred orbital arc, compute the smallest S/C-Earth distance above which the Safe
  Hold Mode may point the X axis at the Earth with the ecliptic option while the Sun stays within
  5 deg of the S/C XZ plane (seed 000 §2, IFPA-800), compare it with the on-board default
  (0.9 AU) and upload the new threshold. Geometry from DE421 and the S/C trajectory (file or
  Keplerian elements). The procedure and TC identifiers are representative; the default orbit
  is a representative Earth departure (Rosetta's third Earth swing-by date, 2009-11-13).
references:
  - seed 000 §2.1, §2.2 (minimum S/C-Earth distance in SHM), §3.3.3.1 (reference attitude)
applicability:
  modes: [SHM]
preconditions:
  - The S/C trajectory covers the whole arc until the next update
parameters:
  source:
    type: enum
    values: [keplerian, file]
    default: keplerian
    description: S/C trajectory from the Keplerian elements below, or from trajectory_file
  trajectory_file:
    type: string
    default: ""
    description: S/C trajectory, a CSV of heliocentric J2000 positions (utc or tdb_s, x_km, y_km, z_km) on the arc's grid, or a CCSDS OEM (KVN or XML, EME2000/ICRF, centred on the Sun, the Earth or the SSB; interpolated as its metadata says)
  start_utc:
    type: utc
    description: Arc start (UTC)
  duration:
    type: number
    unit: day
    default: 540
    minimum: 1
    description: Arc duration (representative default, 18 months)
  step:
    type: number
    unit: s
    default: 86400
    minimum: 60
    description: Sampling step of the arc (representative default, one day)
  margin:
    type: number
    unit: au
    default: 0.05
    minimum: 0
    description: Added to the computed threshold before the upload (representative)
  y_axis_north:
    type: boolean
    default: true
    description: Y towards the ecliptic North (the only option the ground selects in SHM, seed 000 §3.1)
  a:
    type: number
    unit: km
    default: 3.74e8
    description: Semi-major axis (representative, 2.5 AU)
  e:
    type: number
    default: 0.6042
    minimum: 0
    maximum: 0.99
    description: Eccentricity (representative, perihelion at the Earth's distance)
  i:
    type: number
    unit: deg
    default: 5.0
    description: Inclination on the J2000 ecliptic (representative)
  raan:
    type: number
    unit: deg
    default: 50.93
    description: Longitude of the ascending node (representative, the Earth's longitude on 2009-11-13)
  argp:
    type: number
    unit: deg
    default: 0.0
    description: Argument of perihelion (representative)
  mean_anomaly:
    type: number
    unit: deg
    default: 0.2
    description: Mean anomaly at the epoch (representative)
  epoch_utc:
    type: utc
    default: "2009-11-13T07:45:00Z"
    description: Epoch of the elements (representative, Rosetta's third Earth swing-by)

phases:
  preparation:
    - id: keplerian
      title: Earth->S/C and Sun->S/C over the arc (Keplerian orbit, DE421)
      when: params.source == 'keplerian'
      compute: ephemerides.keplerian_arc
      with:
        a_km: params.a
        e: params.e
        i_rad: rad(params.i)
        raan_rad: rad(params.raan)
        argp_rad: rad(params.argp)
        mean_anomaly_rad: rad(params.mean_anomaly)
        epoch_utc: params.epoch_utc
        start_utc: params.start_utc
        duration_s: convert(params.duration, 'day', 's')
        step_s: params.step
    - id: file
      title: Earth->S/C and Sun->S/C over the arc (trajectory file, DE421)
      when: params.source == 'file'
      compute: ephemerides.trajectory_arc
      with:
        path: params.trajectory_file
        start_utc: params.start_utc
        duration_s: convert(params.duration, 'day', 's')
        step_s: params.step
    - id: arc
      title: The arc
      define:
        offsets: "steps.keplerian.offsets if params.source == 'keplerian' else steps.file.offsets"
        values: "steps.keplerian.values if params.source == 'keplerian' else steps.file.values"
        earth_to_sc: transpose(transpose(steps.arc.values)[0:3])
        sun_to_sc: transpose(transpose(steps.arc.values)[3:6])
    - id: shm
      title: Minimum S/C-Earth distance for Earth pointing with the ecliptic option (seed 000 §2.2)
      compute: guidance.shm_min_earth_distance
      with:
        earth_to_sc_km: steps.arc.earth_to_sc
        sun_to_sc: steps.arc.sun_to_sc
        ecliptic_normal: sc.attitude_guidance.ecliptic_normal
        pointed_axis: sc.attitude_guidance.pointed_axis
        y_axis_north: params.y_axis_north
        max_sun_out_of_xz: rad(sc.attitude_guidance.sun_out_of_xz_limit)
        default_au: sc.attitude_guidance.shm_min_earth_distance_default
        times: steps.arc.offsets
    - id: threshold
      title: Threshold to upload (computed + margin)
      define:
        distance_au: steps.shm.threshold_au + params.margin
        distance_km: convert(steps.threshold.distance_au, 'au', 'km')
    - id: sun_within_5deg_beyond
      title: Beyond the threshold the Sun stays within 5 deg of the S/C XZ plane
      check: {value: deg(steps.shm.worst_beyond_threshold), le: sc.attitude_guidance.sun_out_of_xz_limit}
      severity: hold
      why: IFPA-800 (seed 000 §2.2.1); by construction of the threshold, a failure means inconsistent geometry.
    - id: default_covers_arc
      title: The on-board default (0.9 AU) covers this arc
      check: {value: steps.threshold.distance_au, le: sc.attitude_guidance.shm_min_earth_distance_default}
      severity: warn
      why: Above the default, Earth pointing under the default would see the Sun beyond 5 deg out of the XZ plane on this arc (seed 000 §2.2.2); the update is then mandatory.
    - tc: SHM_MGR.set_min_earth_distance
      with: {distance: steps.threshold.distance_km}
      go_no_go: Flight dynamics confirms the arc and the trajectory
  execution:
    - manual: Check in TM the new SHM minimum Earth distance
      expect: SHM threshold = the uploaded distance

plots:
  - id: earth_distance
    title: S/C-Earth distance over the arc, the threshold date marked
    x:
      value: convert(steps.arc.offsets, 's', 'day')
      label: Days from the arc start
    y:
      value: "transpose([convert(steps.shm.distance_km, 'km', 'au'), convert(steps.shm.distance_km, 'km', 'au') * 0 + steps.threshold.distance_au])"
      label: S/C-Earth distance (AU)
      labels: [S/C-Earth distance, threshold uploaded (computed + margin)]
    markers: convert(steps.shm.limiting_times, 's', 'day')
  - id: sun_out_of_xz
    title: Sun angle out of the S/C XZ plane (Earth pointed, ecliptic option), 5 deg limit
    x:
      value: convert(steps.arc.offsets, 's', 'day')
      label: Days from the arc start
    y:
      value: "transpose([deg(steps.shm.sun_out_of_xz), deg(steps.shm.sun_out_of_xz) * 0 + sc.attitude_guidance.sun_out_of_xz_limit])"
      label: Out-of-XZ Sun angle (deg)
      labels: [Sun out of the XZ plane, 5 deg limit (IFPA-800)]
    markers: convert(steps.shm.limiting_times, 's', 'day')
