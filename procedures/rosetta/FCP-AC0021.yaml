# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-AC0021
title: Transition from NM/WDP or GSP to NM/GSEP with autonomous guiding options
version: "1.0"
mission: rosetta
author: fcp flight dynamics team
purpose: >-
  Check the requested autonomous guiding options (X axis Earth or Sun pointed, Y axis
  perpendicular to the ecliptic or to the Sun-S/C-Earth plane, North or South) against the
  restrictions of seed 000 §3.2 at the transition date, compute the reference attitude quaternion
  the on-board guidance will hold at GSEP entry (§3.3.3.1, with the misalignment correction) and
  command it as the NM/WDP attitude before the transition, so that the guidance starts without a
  jump. Geometry from DE421 and the S/C trajectory (file or Keplerian elements). The procedure
  identifier and the TC identifiers are representative.
references:
  - seed 000 §3.1, §3.2 (restrictions), §3.3 (reference attitude quaternion)
applicability:
  modes: [NM/WDP, NM/GSP, NM/GSEP]
configuration:
  start:
    - NM/WDP (or GSP), on-board ephemerides valid over the transition date
  end:
    - NM/GSEP with the selected guiding options
preconditions:
  - The on-board ephemerides (FCP-AC0172) cover the transition date
parameters:
  x_axis_option:
    type: enum
    values: [Earth, Sun]
    description: Body pointed by the S/C X axis
  y_axis_option:
    type: enum
    values: [ecliptic, SSCE]
    description: Plane the Y axis is kept perpendicular to
  y_axis_north:
    type: boolean
    default: true
    description: Y towards the North side of the plane (SSCE - the E x S side)
  transition_utc:
    type: utc
    description: Date of the GSEP entry (UTC)
  source:
    type: enum
    values: [keplerian, file]
    default: keplerian
    description: S/C trajectory from the Keplerian elements below, or from trajectory_file
  trajectory_file:
    type: string
    default: ""
    description: S/C trajectory, a CSV of heliocentric J2000 positions (utc or tdb_s, x_km, y_km, z_km) every 60 s from the transition date, or a CCSDS OEM (KVN or XML, EME2000/ICRF, centred on the Sun, the Earth or the SSB; interpolated as its metadata says)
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
      title: Earth->S/C and Sun->S/C at the transition date (Keplerian orbit, DE421)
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
        start_utc: params.transition_utc
        duration_s: q(480, 's')
        step_s: q(60, 's')
    - id: file
      title: Earth->S/C and Sun->S/C at the transition date (trajectory file, DE421)
      when: params.source == 'file'
      compute: ephemerides.trajectory_arc
      with:
        path: params.trajectory_file
        start_utc: params.transition_utc
        duration_s: q(480, 's')
        step_s: q(60, 's')
    - id: geometry
      title: Geometry at the GSEP entry
      define:
        row: "steps.keplerian.values[0] if params.source == 'keplerian' else steps.file.values[0]"
        earth_to_sc: steps.geometry.row[0:3]
        sun_to_sc: steps.geometry.row[3:6]
    - id: restrictions
      title: Guiding-option restrictions at the transition date (seed 000 §3.2)
      compute: guidance.guiding_option_restrictions
      with:
        earth_to_sc_km: steps.geometry.earth_to_sc
        sun_to_sc: steps.geometry.sun_to_sc
        ecliptic_normal: sc.attitude_guidance.ecliptic_normal
        pointed_axis: sc.attitude_guidance.pointed_axis
        y_axis_north: params.y_axis_north
        min_ssce_angle: rad(sc.attitude_guidance.ssce_min_angle)
        min_ssce_earth_distance_km: sc.attitude_guidance.ssce_min_earth_distance
        max_sun_out_of_xz: rad(sc.attitude_guidance.sun_out_of_xz_limit)
        sun_surveillance_limit: rad(sc.attitude_guidance.sun_aspect_surveillance)
        date: params.transition_utc
      remarks: The computed 'reasons' list every combination, allowed or forbidden, with its reason.
    - id: ssce_angle_defined
      title: SSCE option - Sun-S/C-Earth angle at least 2 deg from 0 and 180 deg
      when: params.y_axis_option == 'SSCE'
      check: {value: deg(steps.restrictions.ssce_angle_margin), ge: {value: 0, unit: deg}}
      severity: hold
      why: Below 2 deg the Sun-S/C-Earth plane is not properly defined (seed 000 §3.2.1); select the ecliptic option.
    - id: ssce_earth_distance
      title: SSCE option - Earth distance above 40,000 km
      when: params.y_axis_option == 'SSCE'
      check: {value: steps.restrictions.earth_distance_km, ge: sc.attitude_guidance.ssce_min_earth_distance}
      severity: hold
      why: Closer, the SSCE plane turns too fast for the pointing to be held (seed 000 §3.2.2); use Sun pointing with the ecliptic option.
    - id: sun_out_of_xz
      title: Earth + ecliptic - Sun within 5 deg of the S/C XZ plane (IFPA-800)
      when: params.x_axis_option == 'Earth' and params.y_axis_option == 'ecliptic'
      check: {value: deg(steps.restrictions.sun_out_of_xz), le: sc.attitude_guidance.sun_out_of_xz_limit}
      severity: hold
      why: Beyond 5 deg the SA cannot be rotated to get enough illumination (seed 000 §3.2.1).
    - id: sun_aspect_surveillance
      title: Earth + ecliptic - Sun within the 10 deg Sun aspect angle surveillance (hard margin)
      when: params.x_axis_option == 'Earth' and params.y_axis_option == 'ecliptic'
      check: {value: deg(steps.restrictions.sun_out_of_xz), le: sc.attitude_guidance.sun_aspect_surveillance}
      severity: hold
      why: At 10 deg the Sun aspect angle surveillance triggers (seed 000 §2.2.1).
    - id: reference
      title: Reference attitude quaternion of the selected options (seed 000 §3.3.3.1)
      compute: guidance.reference_attitude
      with:
        pointed_axis: sc.attitude_guidance.pointed_axis
        x_axis_option: params.x_axis_option
        y_axis_option: params.y_axis_option
        y_axis_north: params.y_axis_north
        earth_to_sc: steps.geometry.earth_to_sc
        sun_to_sc: steps.geometry.sun_to_sc
        ecliptic_normal: sc.attitude_guidance.ecliptic_normal
        date: params.transition_utc
    - tc: GUID_MGR.set_commanded_attitude
      with: {q: steps.reference.q_att}
      go_no_go: Flight dynamics confirms the transition date, the trajectory and the options
    - tc: GUID_MGR.set_guiding_options
      with:
        x_axis_option: params.x_axis_option
        y_axis_option: params.y_axis_option
        y_axis_north: params.y_axis_north
  execution:
    - manual: Slew to the commanded attitude in NM/WDP or GSP (FCP-AC0040) before the transition date
      expect: commanded attitude = the reference quaternion within 0.01 deg
    - manual: Command the transition to NM/GSEP at the transition date
      expect: AOCMS phase GSEP, no attitude transient beyond the control dead-band
outputs:
  q_att: steps.reference.q_att
