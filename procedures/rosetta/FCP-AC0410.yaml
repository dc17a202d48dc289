# yaml-language-server: $schema=../../schemas/procedure.schema.json
id: FCP-AC0410
title: SADE Rotation and Hold
version: "1.0"
mission: rosetta
author: fcp flight dynamics team
purpose: >-
  Drive the solar arrays off-line to the angle that faces the Sun at a target attitude (the end of
  a slew) and hold them there, when autonomous tracking during the slew would exceed SADE level 6
  or enter a prohibited zone (seed 000 §4.2.2.5).
references:
  - seed 000 §4.2.2.5
applicability:
  modes: [NM/GSP, NM/FPAP]
preconditions:
  - The slew profile and its end attitude are final
parameters:
  q_target:
    type: quaternion
    description: Attitude (body wrt J2000, scalar first) at which the SA must face the Sun
  sun_direction:
    type: vector3
    description: S/C-to-Sun direction in J2000 at the end of the slew
phases:
  preparation:
    - id: sa
      title: SA angle facing the Sun at the target attitude
      compute: pointing.solar_array_angle
      with: {q_attitude: params.q_target, sun_direction: params.sun_direction}
    - id: sa_zone
      title: Margin to the SADM prohibited zones
      compute: pointing.zone_margin
      with: {angle: steps.sa.angle, zones: rad(sc.sadm.prohibited_zones)}
    - id: sa_not_prohibited
      title: SA target angle outside the prohibited zones
      check: {value: deg(steps.sa_zone.margin), gt: {value: 0, unit: deg}}
      severity: hold
      why: The SADM must not be driven into a prohibited zone (seed 000 §4.2.2.5); choose another end attitude.
    - id: solar_aspect
      title: Solar aspect angle at the target attitude within the SAS linear range
      check: {value: deg(steps.sa.solar_aspect_angle), le: sc.sadm.solar_aspect_limit}
      severity: warn
      why: Beyond 10 deg the linear range Sun pointing surveillance (G4) must be disabled and G5 used instead (seed 000 §4.2.2.5).
    - tc: SADE.rotate_and_hold
      with: {angle: steps.sa.angle}
      go_no_go: Flight director confirms the SADMs may leave autonomous tracking
  execution:
    - manual: Check in TM that both SADMs reached the commanded angle and hold
      expect: SADM 1 and 2 angles = commanded angle, SADE in hold
outputs:
  sa_angle: steps.sa.angle
