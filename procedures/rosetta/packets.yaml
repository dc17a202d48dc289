# Rosetta AOCMS TM packet layouts (CCSDS space packets, CCSDS 133.0-B), read by `--tm FILE.bin`
# (engine/tm/packets.py). Seed 000 names packet YAC00001 and says it carries TIME_DP.CURRENT_FINE_OBT
# (NAWD0500 on 4 bytes, LSB 1 s; NAWD0501 on 2 bytes, LSB 2^-16 s) and the measured rate (§15.1);
# it gives no APID, no field order and no encoding: those are `representative: true`, to be
# replaced by the mission database's packet definitions.
mission: rosetta
packets:
  YAC00001:
    description: AOCMS essential TM, built at 1 Hz, 8 Hz storage of the rates (seed 000 §15.1)
    apid: 961
    representative: true
    source: >-
      packet name, TIME_DP parts and their sizes from seed 000 §15.1; APID, field order, types and
      scaling representative
    # PUS TM data field header: spare/PUS version (1 byte), service type, subtype, destination id,
    # then the packet time as CUC: 4 bytes of seconds and 2 of 2^-16 s (the header date of §15.1)
    secondary_header:
      - {name: pus_version, type: uint, bits: 8}
      - {name: service_type, type: uint, bits: 8}
      - {name: service_subtype, type: uint, bits: 8}
      - {name: destination_id, type: uint, bits: 8}
      - {name: obt_coarse, type: uint, bits: 32, role: obt_coarse}
      - {name: obt_fine, type: uint, bits: 16, role: obt_fine}
    fields:
      - {mnemonic: NAWD0500, type: uint, bits: 32}
      - {mnemonic: NAWD0501, type: uint, bits: 16}
      - {mnemonic: NACW0P00, type: float, bits: 64, samples: 8}
      - {mnemonic: NACW0P01, type: float, bits: 64, samples: 8}
      - {mnemonic: NACW0P02, type: float, bits: 64, samples: 8}
      - {mnemonic: AOCMS_PHASE, type: uint, bits: 8,
         values: {0: SHM_EPP, 1: SHM_WOLP, 2: GSEP, 3: WOLP, 4: WDP, 5: GSP, 6: FPAP}}
      - {mnemonic: RCS_ORB_STATUS, type: uint, bits: 8, values: {0: "OFF", 1: "ON"}}
      # wheel angular momenta: 16-bit counts of 1 mN.m.s (representative scaling)
      - {mnemonic: NACW0G06, type: int, bits: 16, scale: 0.001}
      - {mnemonic: NACW0G0I, type: int, bits: 16, scale: 0.001}
      - {mnemonic: NACW0G0U, type: int, bits: 16, scale: 0.001}
  TC_ACCEPTANCE:
    description: >-
      TC verification report, acceptance success (PUS service 1, subtype 1), one packet per
      accepted TC
    apid: 962
    generation: per_sample
    representative: true
    source: >-
      representative: a PUS (1,1) report identifies the TC by its packet ID and sequence control;
      here it carries the TC identifier (8 ASCII characters) that tm.yaml's TC_ACCEPTED samples
    secondary_header:
      - {name: pus_version, type: uint, bits: 8}
      - {name: service_type, type: uint, bits: 8}
      - {name: service_subtype, type: uint, bits: 8}
      - {name: destination_id, type: uint, bits: 8}
      - {name: obt_coarse, type: uint, bits: 32, role: obt_coarse}
      - {name: obt_fine, type: uint, bits: 16, role: obt_fine}
    fields:
      - {mnemonic: TC_ACCEPTED, type: str, bits: 64}
  TC_HISTORY:
    description: >-
      The ground segment's TC history as a ground-generated packet, one per TC released on the
      uplink system (not from the spacecraft: control systems archive their own ground packets
      beside the TM), so that a packet file replays a whole pass
    apid: 2000
    generation: per_sample
    representative: true
    source: representative (ground-generated packet of the mission control system; APID chosen for fcp)
    secondary_header:
      - {name: obt_coarse, type: uint, bits: 32, role: obt_coarse}
      - {name: obt_fine, type: uint, bits: 16, role: obt_fine}
    fields:
      - {mnemonic: TCH_RELEASED, type: str, bits: 64}
