# Galileo FOC TC database (the telecommands fcp's Galileo FOC procedures send).
# Seed 004 describes the content of the FD commands, not their identifiers, encodings or ranges:
# every TC name, id, encoding and range here is representative (`representative: true`).
# Floats are IEEE 754 single precision (the Galileo platform is not a MIL-STD-1750A machine).
mission: galileo-foc
# PUS packets (fcp export-stack --format pus): the APID of every command (a command may
# override it with its own apid:) and, per command, service: [type, subtype] with its source.
apid: 640
apid_source: representative (0x280; seed 004 gives no APID)
commands:
  OBOC.set_sc_orbit:
    id: GAOC0001
    service: [200, 1]
    service_source: representative (a mission-specific PUS service and subtype chosen for fcp; seed 004 gives none)
    representative: true
    description: On-board orbit calculator parameters of the S/C orbit (seed 004 §4)
    source: seed 004 §4 (content); name, id, encoding and ranges representative
    parameters:
      - name: t0
        description: Reference time t0 of the elements, TDB seconds since J2000 (representative time scale)
        type: float
        unit: s
        encoding: ieee754_64  # representative: a date to the microsecond needs a double, not a single
        range_source: representative (1999 .. 2050)
        min: 0
        max: 1.6e9
      - name: a
        description: Osculating semi-major axis at t0, ECI J2000
        type: float
        unit: km
        encoding: ieee754_32
        min: 6378.137
        max: 1000000000.0
        range_source: representative (a closed orbit, angles wrapped)
      - name: e
        description: Osculating eccentricity at t0, ECI J2000
        type: float
        unit: "1"
        encoding: ieee754_32
        min: 0.0
        max: 0.999
        range_source: representative (a closed orbit, angles wrapped)
      - name: i
        description: Osculating inclination at t0, ECI J2000
        type: float
        unit: rad
        encoding: ieee754_32
        min: 0.0
        max: 3.141592653589793
        range_source: representative (a closed orbit, angles wrapped)
      - name: raan
        description: Osculating right ascension of the ascending node at t0, ECI J2000, [0, 2 pi)
        type: float
        unit: rad
        encoding: ieee754_32
        min: 0.0
        max: 6.2832
        range_source: representative (a closed orbit, angles wrapped)
      - name: argp
        description: Osculating argument of perigee at t0, ECI J2000, [0, 2 pi)
        type: float
        unit: rad
        encoding: ieee754_32
        min: 0.0
        max: 6.2832
        range_source: representative (a closed orbit, angles wrapped)
      - name: mean_anomaly
        description: Osculating mean anomaly at t0, ECI J2000, [0, 2 pi)
        type: float
        unit: rad
        encoding: ieee754_32
        min: 0.0
        max: 6.2832
        range_source: representative (a closed orbit, angles wrapped)
      - name: a_rate
        description: Decay rate of the semi-major axis from t0 to t1 = t0 + 7 days
        type: float
        unit: km/s
        encoding: ieee754_32
        min: -1.0
        max: 1.0
        range_source: representative
      - name: e_rate
        description: Decay rate of the eccentricity from t0 to t1 = t0 + 7 days
        type: float
        unit: 1/s
        encoding: ieee754_32
        min: -0.001
        max: 0.001
        range_source: representative
      - name: i_rate
        description: Decay rate of the inclination from t0 to t1 = t0 + 7 days
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -0.001
        max: 0.001
        range_source: representative
      - name: raan_rate
        description: Decay rate of the right ascension of the ascending node from t0 to t1 = t0 + 7 days
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -0.001
        max: 0.001
        range_source: representative
      - name: argp_rate
        description: Decay rate of the argument of perigee from t0 to t1 = t0 + 7 days
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -0.001
        max: 0.001
        range_source: representative
      - name: mean_anomaly_rate
        description: Decay rate of the mean anomaly from t0 to t1 = t0 + 7 days
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -0.01
        max: 0.01
        range_source: representative
  OBOC.set_sun_orbit:
    id: GAOC0002
    service: [200, 2]
    service_source: representative (a mission-specific PUS service and subtype chosen for fcp; seed 004 gives none)
    representative: true
    description: On-board orbit calculator parameters of the Sun (geocentric) orbit (seed 004 §4)
    source: seed 004 §4 (content); name, id, encoding and ranges representative
    parameters:
      - name: t0
        description: Reference time t0 of the elements, TDB seconds since J2000 (representative time scale)
        type: float
        unit: s
        encoding: ieee754_64  # representative: a date to the microsecond needs a double, not a single
        range_source: representative (1999 .. 2050)
        min: 0
        max: 1.6e9
      - name: a
        description: Osculating semi-major axis at t0, ECI J2000
        type: float
        unit: km
        encoding: ieee754_32
        min: 6378.137
        max: 200000000.0
        range_source: representative (a closed orbit, angles wrapped)
      - name: e
        description: Osculating eccentricity at t0, ECI J2000
        type: float
        unit: "1"
        encoding: ieee754_32
        min: 0.0
        max: 0.999
        range_source: representative (a closed orbit, angles wrapped)
      - name: i
        description: Osculating inclination at t0, ECI J2000
        type: float
        unit: rad
        encoding: ieee754_32
        min: 0.0
        max: 3.141592653589793
        range_source: representative (a closed orbit, angles wrapped)
      - name: raan
        description: Osculating right ascension of the ascending node at t0, ECI J2000, [0, 2 pi)
        type: float
        unit: rad
        encoding: ieee754_32
        min: 0.0
        max: 6.2832
        range_source: representative (a closed orbit, angles wrapped)
      - name: argp
        description: Osculating argument of perigee at t0, ECI J2000, [0, 2 pi)
        type: float
        unit: rad
        encoding: ieee754_32
        min: 0.0
        max: 6.2832
        range_source: representative (a closed orbit, angles wrapped)
      - name: mean_anomaly
        description: Osculating mean anomaly at t0, ECI J2000, [0, 2 pi)
        type: float
        unit: rad
        encoding: ieee754_32
        min: 0.0
        max: 6.2832
        range_source: representative (a closed orbit, angles wrapped)
      - name: a_rate
        description: Decay rate of the semi-major axis from t0 to t1 = t0 + 7 days
        type: float
        unit: km/s
        encoding: ieee754_32
        min: -1.0
        max: 1.0
        range_source: representative
      - name: e_rate
        description: Decay rate of the eccentricity from t0 to t1 = t0 + 7 days
        type: float
        unit: 1/s
        encoding: ieee754_32
        min: -0.001
        max: 0.001
        range_source: representative
      - name: i_rate
        description: Decay rate of the inclination from t0 to t1 = t0 + 7 days
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -0.001
        max: 0.001
        range_source: representative
      - name: raan_rate
        description: Decay rate of the right ascension of the ascending node from t0 to t1 = t0 + 7 days
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -0.001
        max: 0.001
        range_source: representative
      - name: argp_rate
        description: Decay rate of the argument of perigee from t0 to t1 = t0 + 7 days
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -0.001
        max: 0.001
        range_source: representative
      - name: mean_anomaly_rate
        description: Decay rate of the mean anomaly from t0 to t1 = t0 + 7 days
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -0.01
        max: 0.01
        range_source: representative
  OBOC.set_moon_orbit:
    id: GAOC0003
    service: [200, 3]
    service_source: representative (a mission-specific PUS service and subtype chosen for fcp; seed 004 gives none)
    representative: true
    description: On-board orbit calculator parameters of the Moon (geocentric) orbit (seed 004 §4)
    source: seed 004 §4 (content); name, id, encoding and ranges representative
    parameters:
      - name: t0
        description: Reference time t0 of the elements, TDB seconds since J2000 (representative time scale)
        type: float
        unit: s
        encoding: ieee754_64  # representative: a date to the microsecond needs a double, not a single
        range_source: representative (1999 .. 2050)
        min: 0
        max: 1.6e9
      - name: a
        description: Osculating semi-major axis at t0, ECI J2000
        type: float
        unit: km
        encoding: ieee754_32
        min: 6378.137
        max: 200000000.0
        range_source: representative (a closed orbit, angles wrapped)
      - name: e
        description: Osculating eccentricity at t0, ECI J2000
        type: float
        unit: "1"
        encoding: ieee754_32
        min: 0.0
        max: 0.999
        range_source: representative (a closed orbit, angles wrapped)
      - name: i
        description: Osculating inclination at t0, ECI J2000
        type: float
        unit: rad
        encoding: ieee754_32
        min: 0.0
        max: 3.141592653589793
        range_source: representative (a closed orbit, angles wrapped)
      - name: raan
        description: Osculating right ascension of the ascending node at t0, ECI J2000, [0, 2 pi)
        type: float
        unit: rad
        encoding: ieee754_32
        min: 0.0
        max: 6.2832
        range_source: representative (a closed orbit, angles wrapped)
      - name: argp
        description: Osculating argument of perigee at t0, ECI J2000, [0, 2 pi)
        type: float
        unit: rad
        encoding: ieee754_32
        min: 0.0
        max: 6.2832
        range_source: representative (a closed orbit, angles wrapped)
      - name: mean_anomaly
        description: Osculating mean anomaly at t0, ECI J2000, [0, 2 pi)
        type: float
        unit: rad
        encoding: ieee754_32
        min: 0.0
        max: 6.2832
        range_source: representative (a closed orbit, angles wrapped)
      - name: a_rate
        description: Decay rate of the semi-major axis from t0 to t1 = t0 + 7 days
        type: float
        unit: km/s
        encoding: ieee754_32
        min: -1.0
        max: 1.0
        range_source: representative
      - name: e_rate
        description: Decay rate of the eccentricity from t0 to t1 = t0 + 7 days
        type: float
        unit: 1/s
        encoding: ieee754_32
        min: -0.001
        max: 0.001
        range_source: representative
      - name: i_rate
        description: Decay rate of the inclination from t0 to t1 = t0 + 7 days
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -0.001
        max: 0.001
        range_source: representative
      - name: raan_rate
        description: Decay rate of the right ascension of the ascending node from t0 to t1 = t0 + 7 days
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -0.001
        max: 0.001
        range_source: representative
      - name: argp_rate
        description: Decay rate of the argument of perigee from t0 to t1 = t0 + 7 days
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -0.001
        max: 0.001
        range_source: representative
      - name: mean_anomaly_rate
        description: Decay rate of the mean anomaly from t0 to t1 = t0 + 7 days
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -0.01
        max: 0.01
        range_source: representative
  OCM.execute:
    id: GAOC0101
    service: [200, 4]
    service_source: representative (a mission-specific PUS service and subtype chosen for fcp; seed 004 gives none)
    representative: true
    description: Execute an orbit control manoeuvre of the commanded duration (seed 004 §7)
    source: seed 004 §7 (duration from the calibrated thruster model); name, id, encoding and ranges representative
    parameters:
      - name: duration
        description: Commanded manoeuvre duration
        type: float
        unit: s
        encoding: ieee754_32
        min: 0.0
        max: 3600.0
        range_source: representative
      - name: thrusters
        description: Number of thrusters (1, or 4 beyond 0.9 s with one)
        type: integer
        encoding: uint8
        min: 1
        max: 4
        range_source: seed 004 §7.2
  AOCS.three_axis_wheels:
    id: GAAC0201
    service: [200, 5]
    service_source: representative (a mission-specific PUS service and subtype chosen for fcp; seed 004 gives none)
    representative: true
    description: Leave SAM for 3-axis stabilisation on the reaction wheels (recovery, seed 004 §2.3)
    source: seed 004 §2.3 (content); name and id representative
    parameters: []
  AOCS.slew_x:
    id: GAAC0202
    service: [200, 6]
    service_source: representative (a mission-specific PUS service and subtype chosen for fcp; seed 004 gives none)
    representative: true
    description: Slews about S/C +X on the reaction wheels, in sequence (seed 004 §2.3)
    source: seed 004 §2.3 (content); name, id, encoding and ranges representative
    parameters:
      - name: angles
        description: Rotation of each slew about +X
        type: float
        unit: rad
        encoding: ieee754_32
        min: -0.35
        max: 0.35
        range_source: representative (at most 20 deg per slew)
        shape: [null]
  HRDM.arm_and_fire:
    id: GAAC0203
    service: [200, 7]
    service_source: representative (a mission-specific PUS service and subtype chosen for fcp; seed 004 gives none)
    representative: true
    description: Arm and fire the nominal and redundant HRDMs (thermal knives) of one solar array wing
    source: seed 004 §2.1, §2.3 (content); name, id and codes representative
    parameters:
      - name: wing
        description: Solar array wing
        type: enum
        encoding: enum8
        values: {plus_y: 1, minus_y: 2}
  AOCS.sam:
    id: GAAC0204
    service: [200, 8]
    service_source: representative (a mission-specific PUS service and subtype chosen for fcp; seed 004 gives none)
    representative: true
    description: Back to Sun Acquisition Mode (attitude control on thrusters)
    source: seed 004 §2.3; name and id representative
    parameters: []
