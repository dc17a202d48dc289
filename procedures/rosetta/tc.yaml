# Rosetta TC database (the telecommands fcp's Rosetta procedures send).
# Floats sent to the AOCMS are MIL-STD-1750A 32-bit (seed 000 §5.2.4.9).
# Service type/subtype are given where a seed gives them; `representative: true` marks values
# chosen for fcp.
mission: rosetta
commands:
  RWA_A.set_cmd_ang_mom:
    id: ZAC20035
    description: Set the off-loading reference angular momentum of RWA A
    source: seed 000 §14.3.1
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
    description: Set the off-loading reference angular momentum of RWA B
    source: seed 000 §14.3.1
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
    description: Set the off-loading reference angular momentum of RWA C
    source: seed 000 §14.3.1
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
    description: Trigger the reaction wheel off-loading phase (WOLP)
    source: seed 000 §14.3.1
    parameters: []
  SADE.rotate_and_hold:
    id: ZAS00410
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
    representative: true
    description: Give the SADMs back to autonomous Sun tracking
    source: representative
    parameters: []
  APME.rotate_and_hold:
    id: ZAH00450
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
