# Mars Express TM database (the mnemonics fcp's Mars Express procedures read).
# Seed 003 names no mnemonic: every name and rate here is representative (`representative: true`);
# the quantities are the seed's.  The ground station signal strength is station data, time-correlated
# with the S/C TM (light time removed) and delivered with it.
mission: mars-express
mnemonics:
  AAST_Q0:
    description: Estimated attitude quaternion, scalar part (J2000, scalar first)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 003 §3.2, estimated attitude reported in TM)
  AAST_Q1:
    description: Estimated attitude quaternion, X component (J2000, scalar first)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 003 §3.2, estimated attitude reported in TM)
  AAST_Q2:
    description: Estimated attitude quaternion, Y component (J2000, scalar first)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 003 §3.2, estimated attitude reported in TM)
  AAST_Q3:
    description: Estimated attitude quaternion, Z component (J2000, scalar first)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 003 §3.2, estimated attitude reported in TM)
  GS_AGC_X:
    description: Ground station X-band signal strength (AGC, dBm as a number)
    unit: "1"
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 003 §2.1, strength of the antenna gain control signal at the ground station)
  ASAS_IXP:
    description: SAS cell current, cell facing +x of the SAS frame
    unit: A
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 003 §4.2, the four cell currents in TM)
  ASAS_IXM:
    description: SAS cell current, cell facing -x of the SAS frame
    unit: A
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 003 §4.2, the four cell currents in TM)
  ASAS_IYP:
    description: SAS cell current, cell facing +y of the SAS frame
    unit: A
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 003 §4.2, the four cell currents in TM)
  ASAS_IYM:
    description: SAS cell current, cell facing -y of the SAS frame
    unit: A
    type: float
    rate_hz: 0.1
    representative: true
    source: representative (seed 003 §4.2, the four cell currents in TM)
