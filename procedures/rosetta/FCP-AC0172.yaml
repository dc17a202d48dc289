# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-AC0172
title: Upload of the on-board ephemerides segments
version: "1.0"
mission: rosetta
author: fcp flight dynamics team
purpose: >-
  Compute the Earth-to-S/C and Sun-to-S/C positions over an arc (S/C trajectory from a file or
  from heliocentric Keplerian elements; Sun and Earth from JPL DE421), cut them into Chebyshev
  segments meeting the direction accuracies (seed 000 §5) and upload them with TC(172,97)
  EPH_MGR.set_segments_initialisation. The procedure identifier is representative.
references:
  - seed 000 §5.2.2.1, §5.2.3.1, §5.2.4 (segment polynomials), §5.2.4.9 (1750A)
applicability:
  modes: [all AOCMS modes using the on-board ephemerides]
preconditions:
  - The OBT/UTC correlation used for obt_at_start is the current one
parameters:
  source:
    type: enum
    values: [keplerian, file]
    description: S/C trajectory from the Keplerian elements below, or from trajectory_file
  trajectory_file:
    type: string
    default: ""
    description: S/C trajectory, a CSV of heliocentric J2000 positions (utc or tdb_s, x_km, y_km, z_km) on the arc's grid, or a CCSDS OEM (KVN or XML, EME2000/ICRF, centred on the Sun, the Earth or the SSB; interpolated as its metadata says)
  start_utc:
    type: utc
    description: Arc start (UTC)
  obt_at_start:
    type: obt
    description: On-board time of the arc start (OBT/UTC correlation), whole seconds
  duration:
    type: number
    unit: day
    default: 14
    minimum: 0.01
    description: Arc duration (representative default two weeks)
  step:
    type: number
    unit: s
    default: 3600
    minimum: 1
    description: Sampling step of the arc (representative default 1 h)
  t_upload:
    type: obt
    description: On-board time at which the TC is sent (tc_date)
  a:
    type: number
    unit: km
    default: 2.0e8
    description: Semi-major axis (representative default, a Rosetta-like cruise orbit)
  e:
    type: number
    default: 0.25
    minimum: 0
    maximum: 0.99
    description: Eccentricity (representative default)
  i:
    type: number
    unit: deg
    default: 0.5
    description: Inclination on the J2000 ecliptic (representative default)
  raan:
    type: number
    unit: deg
    default: 40.0
    description: Longitude of the ascending node (representative default)
  argp:
    type: number
    unit: deg
    default: 60.0
    description: Argument of perihelion (representative default)
  mean_anomaly:
    type: number
    unit: deg
    default: 10.0
    description: Mean anomaly at the epoch (representative default)
  epoch_utc:
    type: utc
    default: "2004-03-02T07:17:44Z"
    description: Epoch of the elements (representative default, Rosetta launch date)

phases:
  preparation:
    - id: keplerian
      title: Positions on the Keplerian orbit (Sun and Earth from DE421)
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
      title: Positions from the trajectory file (Sun and Earth from DE421)
      when: params.source == 'file'
      compute: ephemerides.trajectory_arc
      with:
        path: params.trajectory_file
        start_utc: params.start_utc
        duration_s: convert(params.duration, 'day', 's')
        step_s: params.step
    - id: arc
      title: The arc to segment
      define:
        offsets: "steps.keplerian.offsets if params.source == 'keplerian' else steps.file.offsets"
        values: "steps.keplerian.values if params.source == 'keplerian' else steps.file.values"
    - id: segments
      title: Ephemerides segments (seed 000 §5)
      compute: guidance.ephemeris_segments
      with:
        times: steps.arc.offsets
        values: steps.arc.values
        t_start: params.obt_at_start
        tc_date: params.t_upload
        thd_earth: rad(sc.ephemerides.thd_earth)
        thd_sun: rad(sc.ephemerides.thd_sun)
        max_order: sc.guidance.max_order
        nb_max: sc.guidance.nb_max
    - id: earth_direction_accuracy
      title: Earth-to-S/C direction error within thd_earth (every sample, 1750A coefficients)
      check: {value: deg(steps.segments.max_earth_error), le: sc.ephemerides.thd_earth}
      severity: hold
    - id: sun_direction_accuracy
      title: Sun-to-S/C direction error within thd_sun
      check: {value: deg(steps.segments.max_sun_error), le: sc.ephemerides.thd_sun}
      severity: hold
    - tc: EPH_MGR.set_segments_initialisation
      with:
        nb_segments: steps.segments.count
        tc_date: steps.segments.tc_date
        segment_start_time: steps.segments.start
        segment_end_time: steps.segments.end
        deg_earth: steps.segments.degree
        deg_sun: steps.segments.degree
        coeff_earth_to_sc_pos_x: steps.segments.coeff_earth_x
        coeff_earth_to_sc_pos_y: steps.segments.coeff_earth_y
        coeff_earth_to_sc_pos_z: steps.segments.coeff_earth_z
        coeff_sun_to_sc_pos_x: steps.segments.coeff_sun_x
        coeff_sun_to_sc_pos_y: steps.segments.coeff_sun_y
        coeff_sun_to_sc_pos_z: steps.segments.coeff_sun_z
      go_no_go: Flight dynamics confirms the arc, the trajectory source and the OBT/UTC correlation
  execution:
    - manual: Check in TM that the on-board ephemerides accepted the segments
      expect: EPH_MGR segment count = nb_segments, no rejection event

plots:
  - id: distances
    title: Earth-to-S/C and Sun-to-S/C positions over the arc
    x: {value: steps.arc.offsets, label: Time from the arc start (s)}
    y: {value: steps.arc.values, label: Position (km), labels: [Earth X, Earth Y, Earth Z, Sun X, Sun Y, Sun Z]}
