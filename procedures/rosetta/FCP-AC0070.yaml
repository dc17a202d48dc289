# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-AC0070
title: NSH solar array re-orientation plan (X axis Earth pointed)
version: "1.0"
mission: rosetta
author: fcp flight dynamics team
purpose: >-
  Over an NSH arc with the X axis Earth pointed, compute the Sun-S/C-Earth angle (DE421 and the
  S/C trajectory, file or Keplerian elements), check the Earth-pointing dead-band (seed 000 §7.2.1),
  and plan the dates at which the ground must re-orient the solar arrays and the SA angle each time
  (§7.2.2) so that the solar aspect angle seen by the SA-mounted SAS stays below the G4 limit
  (15 deg); set the SA angle at NSH entry. The procedure identifier is representative, and so is the
  default orbit (an Earth departure).
references:
  - seed 000 §7 (frequency of SA re-orientations in NSH)
applicability:
  modes: [NSH]
configuration:
  start:
    - NSH entry planned, X axis Earth pointed
  end:
    - SA at the NSH entry angle; re-orientation dates in the flight plan
parameters:
  start_utc:
    type: utc
    description: NSH entry (arc start, UTC)
  duration:
    type: number
    unit: day
    default: 360
    minimum: 1
    description: Arc duration (representative)
  step:
    type: number
    unit: s
    default: 86400
    minimum: 60
    description: Sampling step of the arc (representative, one day)
  dead_band:
    type: number
    unit: deg
    default: 5.0
    minimum: 0
    description: Earth-pointing dead-band, half width (+-dead_band on each axis)
  strategy:
    type: enum
    values: [seed, lookahead]
    default: seed
    description: "seed: the rule of seed 000 §7.2.2 (opposite edge); lookahead: the middle of the longest stretch ahead (fewest re-orientations)"
  y_axis_north:
    type: boolean
    default: true
    description: Y on the North (E x S) side of the SSCE plane (sign of the SADM angle)
  source:
    type: enum
    values: [keplerian, file]
    default: keplerian
    description: S/C trajectory from the Keplerian elements below, or from trajectory_file
  trajectory_file:
    type: string
    default: ""
    description: S/C trajectory, a CSV of heliocentric J2000 positions (utc or tdb_s, x_km, y_km, z_km) on the arc's grid, or a CCSDS OEM (KVN or XML, EME2000/ICRF, centred on the Sun, the Earth or the SSB; interpolated as its metadata says)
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
    description: Eccentricity (representative)
  i:
    type: number
    unit: deg
    default: 5.0
    description: Inclination on the J2000 ecliptic (representative)
  raan:
    type: number
    unit: deg
    default: 50.93
    description: Longitude of the ascending node (representative)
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
    description: Epoch of the elements (representative)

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
    - id: ssce
      title: Sun - S/C - Earth angle over the arc
      compute: nsh.ssce_angles
      with:
        earth_to_sc: transpose(transpose(steps.arc.values)[0:3])
        sun_to_sc: transpose(transpose(steps.arc.values)[3:6])
    - id: dead_band
      title: Dead-band admissibility (seed 000 §7.2.1)
      compute: nsh.dead_band_admissibility
      with:
        dead_band_width: 2 * rad(params.dead_band)
        g4_max: rad(sc.nsh.g4_max)
        recommended_width: rad(sc.nsh.recommended_dead_band_width)
    - id: dead_band_admissible
      title: Pointing excursion sqrt(2) x width / 2 below the G4 limit
      check: {value: deg(steps.dead_band.max_excursion), lt: sc.nsh.g4_max}
      severity: hold
      why: Otherwise the dead-band alone reaches the linear range Sun pointing surveillance (seed 000 §7.2.1).
    - id: dead_band_recommended
      title: Dead-band within the recommended +-5 deg
      check: {value: 2 * params.dead_band, le: sc.nsh.recommended_dead_band_width}
      severity: warn
      why: A wider dead-band needs the SA re-oriented almost continuously (seed 000 §7.2.1).
    - id: plan
      title: SA re-orientation dates and angles (seed 000 §7.2.2)
      compute: nsh.sa_reorientation_plan
      with:
        times: steps.arc.offsets
        ssce: steps.ssce.ssce
        dead_band_width: 2 * rad(params.dead_band)
        g4_max: rad(sc.nsh.g4_max)
        y_axis_north: params.y_axis_north
        start_utc: params.start_utc
        strategy: params.strategy
      remarks: The table gives, for NSH entry and each re-orientation, the date, the SSCE angle and the SA angle (from +X towards the Sun).
    - tc: SADE.rotate_and_hold
      with: {angle: steps.plan.initial_sadm_angle}
      remarks: SA angle at NSH entry; the re-orientations of the table are planned in the flight plan (FCP-AC0410 at each date).
      go_no_go: Flight dynamics confirms the arc, the dead-band and the re-orientation plan
  execution:
    - manual: Enter NSH with the X axis Earth pointed
      expect: AOCMS mode NSH, SAS solar aspect angle below 15 deg

plots:
  - id: ssce
    title: Sun - S/C - Earth angle and SA angle, re-orientations marked
    x:
      value: convert(steps.arc.offsets, 's', 'day')
      label: Days from NSH entry
    y:
      value: "transpose([deg(steps.ssce.ssce), deg(steps.plan.sa_angle_series), deg(steps.plan.sa_angle_series + steps.plan.half_window), deg(steps.plan.sa_angle_series - steps.plan.half_window)])"
      label: Angle (deg)
      labels: [Sun-S/C-Earth angle, SA angle held, "SA angle + (G4 - excursion)", "SA angle - (G4 - excursion)"]
    markers: convert(steps.plan.times, 's', 'day')
