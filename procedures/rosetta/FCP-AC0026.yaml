# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-AC0026
title: Reference attitude at Spin-up Mode entry (Deep Space Hibernation)
version: "1.0"
mission: rosetta
author: fcp flight dynamics team
purpose: >-
  Compute the attitude the S/C must hold at SpM entry (seed 000 §8): the ground-estimated principal
  axis of maximum inertia on the commanded spin direction, the Earth in the S/C XZ plane so that
  the HGA keeps the Earth with one drive; check the HGA azimuth and the angle between the spin and
  Earth directions; upload the spin parameters. Earth direction from DE421 and the S/C trajectory
  (file or Keplerian elements). The procedure and TC identifiers are representative.
references:
  - seed 000 §8 (reference attitude quaternion at SpM entry); ref. [7] §7.26
applicability:
  modes: [NM, TTM, SpM]
configuration:
  start:
    - NM, S/C inertia estimate up to date
  end:
    - Spin parameters loaded; the slew to the SpM entry attitude is commanded by FCP-AC0040
parameters:
  entry_utc:
    type: utc
    description: Date of the SpM entry (UTC)
  spin_direction:
    type: vector3
    description: Commanded inertial spin direction, J2000 (close to the Sun direction at aphelion, seed 000 §8.2.2)
  source:
    type: enum
    values: [keplerian, file]
    default: keplerian
    description: S/C trajectory from the Keplerian elements below, or from trajectory_file
  trajectory_file:
    type: string
    default: ""
    description: S/C trajectory, a CSV of heliocentric J2000 positions (utc or tdb_s, x_km, y_km, z_km) every 60 s from the entry date, or a CCSDS OEM (KVN or XML, EME2000/ICRF, centred on the Sun, the Earth or the SSB; interpolated as its metadata says)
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
  max_earth_out_of_xz:
    type: number
    unit: deg
    default: 0.2
    minimum: 0
    description: Largest Earth angle out of the S/C XZ plane for a one-drive HGA pointing (representative)
  min_spin_earth_angle:
    type: number
    unit: deg
    default: 5.0
    minimum: 0
    description: Smallest angle between the spin and Earth directions (representative; the XZ plane is undefined at 0)

phases:
  preparation:
    - id: keplerian
      title: Earth->S/C at the SpM entry (Keplerian orbit, DE421)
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
        start_utc: params.entry_utc
        duration_s: q(480, 's')
        step_s: q(60, 's')
    - id: file
      title: Earth->S/C at the SpM entry (trajectory file, DE421)
      when: params.source == 'file'
      compute: ephemerides.trajectory_arc
      with:
        path: params.trajectory_file
        start_utc: params.entry_utc
        duration_s: q(480, 's')
        step_s: q(60, 's')
    - id: geometry
      title: S/C-to-Earth direction at the SpM entry
      define:
        row: "steps.keplerian.values[0] if params.source == 'keplerian' else steps.file.values[0]"
        sc_to_earth: -steps.geometry.row[0:3] / norm(steps.geometry.row[0:3])
    - id: principal_axis
      title: Principal axis of maximum inertia (ground estimate)
      compute: guidance.max_inertia_axis
      with: {inertia: sc.slew.sc_inertia}
    - id: spin_earth
      title: Angle between the spin and Earth directions
      define:
        angle: "acos(dot(params.spin_direction, steps.geometry.sc_to_earth) / norm(params.spin_direction) / norm(steps.geometry.sc_to_earth))"
    - id: spin_away_from_earth
      title: Spin direction not along the Earth direction
      check: {value: deg(steps.spin_earth.angle), ge: params.min_spin_earth_angle}
      severity: hold
      why: With the Earth along the spin axis the Earth - S/C - spin plane, hence the S/C Y axis, is not defined (seed 000 §8.2.3 step 2).
    - id: attitude
      title: Attitude at SpM entry (seed 000 §8.2.3)
      compute: guidance.spm_entry_attitude
      with:
        max_inertia_axis: steps.principal_axis.axis
        spin_direction: params.spin_direction
        sc_to_earth: steps.geometry.sc_to_earth
        date: params.entry_utc
    - id: hga
      title: HGA angles at the Earth at the SpM entry attitude
      compute: pointing.antenna_angles
      with: {q_attitude: steps.attitude.q_att, earth_direction: steps.geometry.sc_to_earth}
    - id: hga_one_drive
      title: Earth in the S/C XZ plane - HGA azimuth 0 or 180 deg (one articulation drive)
      check: {value: "deg(asin(abs(cos(steps.hga.elevation) * sin(steps.hga.azimuth))))", le: params.max_earth_out_of_xz}
      severity: warn
      why: >-
        The HGA must keep the Earth with the elevation drive only (seed 000 §8.2.1). The misalignment
        correction (step 3) tilts Y by the y component of the principal axis, so the Earth is off the XZ
        plane by about that much; beyond the limit the azimuth drive must move too.
    - tc: SPM_MGR.set_spin_parameters
      with:
        spin_direction: params.spin_direction / norm(params.spin_direction)
        q_entry: steps.attitude.q_att
      go_no_go: Flight dynamics confirms the spin direction and the inertia estimate
  execution:
    - manual: Slew in NM to the SpM entry attitude (FCP-AC0040 with q_final = the SpM entry attitude)
      expect: commanded attitude = q_entry within 0.01 deg, HGA on the Earth
    - manual: Switch the AOCMS to TTM then to SpM
      expect: AOCMS mode SpM, spin rate building up about the maximum-inertia axis
outputs:
  q_att: steps.attitude.q_att
