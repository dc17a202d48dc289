# Mars Express TC database (the telecommands fcp's Mars Express procedures send).
# Seed 003 describes the content of the commands (guidance polynomials with start and end times,
# gyro bias per gyro axis), not their identifiers, encodings or ranges: every TC name, id,
# encoding and range here is representative (`representative: true`).  Floats as IEEE 754 single.
mission: mars-express
# PUS packets (fcp export-stack --format pus): the APID of every command (a command may
# override it with its own apid:) and, per command, service: [type, subtype] with its source.
apid: 1100
apid_source: representative (0x44C; seed 003 gives no APID)
commands:
  GUID.set_polynomial_guidance:
    id: MAG10001
    service: [200, 1]
    service_source: representative (a private AOCS service; seed 003 gives none)
    representative: true
    description: Normal mode guidance by Chebyshev polynomials of the four attitude quaternion components
    source: seed 003 §3.1 (coefficients, start and end time; seventh order); name, id, encodings and ranges representative
    parameters:
      - name: nb_segments
        description: Number of polynomial segments
        type: integer
        encoding: uint16
        min: 1
        max: 100
        range_source: representative
      - name: segment_start_time
        description: Segment start time (OBT, s)
        type: integer
        unit: s
        encoding: uint32
        shape: [null]
      - name: segment_end_time
        description: Segment end time (OBT, s)
        type: integer
        unit: s
        encoding: uint32
        shape: [null]
      - name: deg_poly
        description: Degree of the segment polynomials
        type: integer
        encoding: uint8
        shape: [null]
        min: 0
        max: 7
        range_source: seed 003 §3.1 (seventh order)
      - name: coeff_q0
        description: Chebyshev coefficients of Q0, T0..T7
        type: float
        unit: "1"
        encoding: ieee754_32
        shape: [null, 8]
        min: -2.0
        max: 2.0
        range_source: representative
      - name: coeff_q1
        description: Chebyshev coefficients of Q1
        type: float
        unit: "1"
        encoding: ieee754_32
        shape: [null, 8]
        min: -2.0
        max: 2.0
        range_source: representative
      - name: coeff_q2
        description: Chebyshev coefficients of Q2
        type: float
        unit: "1"
        encoding: ieee754_32
        shape: [null, 8]
        min: -2.0
        max: 2.0
        range_source: representative
      - name: coeff_q3
        description: Chebyshev coefficients of Q3
        type: float
        unit: "1"
        encoding: ieee754_32
        shape: [null, 8]
        min: -2.0
        max: 2.0
        range_source: representative
  IMP.set_gyro_bias:
    id: MAI20001
    service: [200, 2]
    service_source: representative (a private AOCS service; seed 003 gives none)
    representative: true
    description: Set the gyro bias applied to the gyro measurements, per gyro axis (on-board rate = measured - bias)
    source: seed 003 §3.5 (the bias update requires values per gyro axis); name, id, encodings and ranges representative
    parameters:
      - name: bias_1
        description: Bias of gyro axis 1
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -1.0e-4
        max: 1.0e-4
        range_source: representative (about 20 deg/h)
      - name: bias_2
        description: Bias of gyro axis 2
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -1.0e-4
        max: 1.0e-4
        range_source: representative (about 20 deg/h)
      - name: bias_3
        description: Bias of gyro axis 3
        type: float
        unit: rad/s
        encoding: ieee754_32
        min: -1.0e-4
        max: 1.0e-4
        range_source: representative (about 20 deg/h)
