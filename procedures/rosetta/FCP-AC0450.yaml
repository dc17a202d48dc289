# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-AC0450
title: APME Rotation and Hold
version: "1.0"
mission: rosetta
author: fcp flight dynamics team
purpose: >-
  Drive the high gain antenna off-line to the azimuth and elevation that point at the Earth at a
  target attitude (the end of a slew) and hold it there, when autonomous tracking during the slew
  would exceed the APME speed or enter a prohibited zone (seed 000 §4.2.2.5).
references:
  - seed 000 §4.2.2.5, §8.2.1
applicability:
  modes: [NM/GSP, NM/FPAP]
preconditions:
  - The slew profile and its end attitude are final
  - The loss of the HGA link during the slew is accepted (or the LGA link configured)
parameters:
  q_target:
    type: quaternion
    description: Attitude (body wrt J2000, scalar first) at which the HGA must point at the Earth
  earth_direction:
    type: vector3
    description: S/C-to-Earth direction in J2000 at the end of the slew
phases:
  preparation:
    - id: hga
      title: HGA azimuth and elevation pointing at the Earth at the target attitude
      compute: pointing.antenna_angles
      with: {q_attitude: params.q_target, earth_direction: params.earth_direction}
    - id: az_zone
      title: Margin to the azimuth prohibited zones
      compute: pointing.zone_margin
      with: {angle: steps.hga.azimuth, zones: rad(sc.hga.prohibited_azimuth_zones)}
    - id: el_zone
      title: Margin to the elevation prohibited zones
      compute: pointing.zone_margin
      with: {angle: steps.hga.elevation, zones: rad(sc.hga.prohibited_elevation_zones)}
    - id: azimuth_not_prohibited
      title: HGA target azimuth outside the prohibited zones
      check: {value: deg(steps.az_zone.margin), gt: {value: 0, unit: deg}}
      severity: hold
      why: The APME must not be driven into a prohibited zone (seed 000 §4.2.2.5); choose another end attitude.
    - id: elevation_not_prohibited
      title: HGA target elevation outside the prohibited zones
      check: {value: deg(steps.el_zone.margin), gt: {value: 0, unit: deg}}
      severity: hold
    - tc: APME.rotate_and_hold
      with: {azimuth: steps.hga.azimuth, elevation: steps.hga.elevation}
      go_no_go: Flight director confirms the HGA may leave autonomous Earth tracking
  execution:
    - manual: Check in TM that the APME reached the commanded azimuth and elevation and holds
      expect: APME azimuth/elevation = commanded values
outputs:
  azimuth: steps.hga.azimuth
  elevation: steps.hga.elevation
