# Galileo FOC TM packet layouts (CCSDS space packets, CCSDS 133.0-B), read by `--tm FILE.bin`
# (engine/tm/packets.py). Seed 004 gives no packet: every APID, field order, encoding and the time
# format here are representative (as every TM mnemonic of this mission is), to be replaced by the
# mission database. One housekeeping packet per group of parameters sampled together, at their
# rate, dated by its header (no fine datation: seed 000 §15 is Rosetta's AOCMS).
mission: galileo-foc
packets:
  OBOC_STATE:
    description: On-board orbit calculator output, at its own rate
    apid: 1100
    generation: per_sample
    representative: true
    source: representative (seed 004 names no packet)
    secondary_header: &pus_time
      - {name: pus_version, type: uint, bits: 8}
      - {name: service_type, type: uint, bits: 8}
      - {name: service_subtype, type: uint, bits: 8}
      - {name: destination_id, type: uint, bits: 8}
      - {name: obt_coarse, type: uint, bits: 32, role: obt_coarse}
      - {name: obt_fine, type: uint, bits: 16, role: obt_fine}
    fields:
      - {mnemonic: OBOC_POS_X, type: float, bits: 64}
  PROPULSION:
    description: Tank pressure and temperature, thruster on-times and OCM status, 1 Hz
    apid: 1101
    generation: per_sample
    representative: true
    source: representative
    secondary_header: *pus_time
    fields:
      - {mnemonic: PRP_TANK_P, type: float, bits: 64}
      - {mnemonic: PRP_TANK_T, type: float, bits: 64}
      - {mnemonic: THR_ONTIME_1, type: float, bits: 64}
      - {mnemonic: THR_ONTIME_2, type: float, bits: 64}
      - {mnemonic: THR_ONTIME_3, type: float, bits: 64}
      - {mnemonic: THR_ONTIME_4, type: float, bits: 64}
      - {mnemonic: OCM_STATUS, type: uint, bits: 8, values: {0: IDLE, 1: FIRING}}
  GYRO:
    description: Gyro rates, 2 Hz
    apid: 1102
    generation: per_sample
    representative: true
    source: representative
    secondary_header: *pus_time
    fields:
      - {mnemonic: GYR_RATE_X, type: float, bits: 64}
      - {mnemonic: GYR_RATE_Y, type: float, bits: 64}
      - {mnemonic: GYR_RATE_Z, type: float, bits: 64}
  CSS:
    description: Coarse Sun sensor direction, 0.1 Hz
    apid: 1103
    generation: per_sample
    representative: true
    source: representative
    secondary_header: *pus_time
    fields:
      - {mnemonic: CSS_SUN_X, type: float, bits: 64}
      - {mnemonic: CSS_SUN_Y, type: float, bits: 64}
      - {mnemonic: CSS_SUN_Z, type: float, bits: 64}
  TC_HISTORY:
    description: The ground segment's TC history as a ground-generated packet, one per TC released
    apid: 2000
    generation: per_sample
    representative: true
    source: representative (ground-generated packet of the mission control system; APID chosen for fcp)
    secondary_header:
      - {name: obt_coarse, type: uint, bits: 32, role: obt_coarse}
      - {name: obt_fine, type: uint, bits: 16, role: obt_fine}
    fields:
      - {mnemonic: TCH_RELEASED, type: str, bits: 64}
