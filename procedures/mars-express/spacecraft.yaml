# Mars Express spacecraft database: the values fcp's Mars Express procedures use, with their source.
# Leaves are {value, unit, source, description}; `representative: true` marks a value that no seed
# gives (chosen to be plausible, to be replaced by the flight value).
mission: mars-express
spacecraft: Mars Express
description: Mars Express AOCMS data for the star tracker blinding contingency of seed 003 (Keil & Herfort)
data:
  hga:
    boresight:
      value: [-0.00205937, 0.000215615, 0.999998]
      unit: "1"
      source: seed 003 §3.1 (HGA electrical boresight calibrated on 13 June 2003, HGA frame)
      description: Calibrated HGA boresight; the HGA frame is taken as the S/C frame, nominal boresight +Z (Fig. 1)
    half_power_angle:
      value: 0.5
      unit: deg
      source: seed 003 §2 (X-band 3 dB half cone angle of about 0.5 deg)
      description: 3 dB half cone angle of the HGA in X band
  slews:
    amplitude:
      value: 1.0
      unit: deg
      source: seed 003 §3.1 (a slew amplitude of magnitude 1 deg in both directions)
      description: Amplitude of the slews about X and Y
    duration:
      value: 1800
      unit: s
      representative: true
      source: representative (seed 003 Fig. 2 shows the profile, not its duration; 180 samples at 10 s)
      description: Duration of one slew (0 -> +A -> 0 -> -A -> 0)
    gap:
      value: 600
      unit: s
      representative: true
      source: representative
      description: Hold at the nominal attitude between the slew about X and the slew about Y
    sample_period:
      value: 10
      unit: s
      source: seed 003 §3.1 (the data sampling interval is 10 sec)
      description: Sampling period of the signal strength and of the attitude TM during the slews
    rate_max:
      value: 0.01
      unit: deg/s
      representative: true
      source: representative (seed 003 §3.2 speaks of slow slews, control error 6 mdeg)
      description: Largest rate of a slow slew, for which the control performance of 6 mdeg holds
    control_error:
      value: 0.006
      unit: deg
      source: seed 003 §3.2 (standard deviation of the control performance during slow slews, about 6 mdeg)
      description: Control error (commanded vs estimated attitude), ruled out by using the estimated attitude TM
  guidance:
    max_order:
      value: 7
      unit: "1"
      source: seed 003 §3.1 (seventh order expansion of Chebyshev polynomials)
      description: Highest degree of the guidance polynomials
    thd_angle:
      value: 0.001
      unit: deg
      representative: true
      source: representative (seed 003 §3.1 says the guidance error is essentially zero)
      description: Largest pointing error of the guidance polynomials
    thd_rate:
      value: 1.0e-5
      unit: deg/s
      representative: true
      source: representative
      description: Largest rate error of the guidance polynomials
    acc_limit:
      value: 3.0e-5
      unit: rad/s^2
      representative: true
      source: representative (the Rosetta value of seed 000 §5.2.2.2)
      description: Acceleration beyond which the feed-forward torque is computed
    nb_max:
      value: 30
      unit: "1"
      representative: true
      source: representative
      description: Most dichotomy iterations of the segmentation
  evaluation:
    min_counterparts:
      value: 20
      unit: "1"
      representative: true
      source: representative (seed 003 §3.3 used 96 and 54 samples)
      description: Fewest samples with a mirror counterpart accepted per slew
    sigma_max:
      value: 0.005
      unit: deg
      representative: true
      source: representative (seed 003 §3.3 obtained 0.0009 and 0.0011 deg)
      description: Largest accepted 1-sigma uncertainty of x_det and y_det
    estimation_noise:
      value: 0.003
      unit: deg
      source: seed 003 §2.1 (standard deviation of the on-board estimation, 3 mdeg per cycle)
      description: On-board estimation noise with the STR (for comparison)
  sas:
    pyramid_angle:
      value: 22
      unit: deg
      source: seed 003 §4.1 (for all three S/C the pyramid angle has 22 deg magnitude)
      description: Pyramid angle alpha of the SAS tetrahedron; validity range |theta| <= alpha
    zenith_tilt:
      value: 14.5
      unit: deg
      source: seed 003 §4.1 (SAS zenith tilted by 14.5 deg out of the plane in which the Sun is nominally located)
      description: Tilt of the SAS zenith out of the nominal Sun plane
    sas_to_sc:
      value:
        - [0.989095396174, -0.135697608516, 0.057240338145]
        - [0.124213028219, 0.977441101882, 0.17082159106]
        - [-0.079129140579, -0.161848853547, 0.983637904778]
      unit: "1"
      representative: true
      source: representative (built so that the nominal Sun angles are theta_x = 34.0 and theta_y = -14.6 deg, seed 003 §4.2, with the Sun 38 deg from the HGA boresight, §4.3)
      description: SAS axes (columns) in the S/C frame
    dispersion_3sigma:
      value: 0.84
      unit: deg
      source: seed 003 §4.2 (manufacturer cell dispersion, 0.84 deg at 3 sigma of theta)
      description: Error of theta from the cell dispersion (3 sigma)
    rotation_error_max:
      value: 2.0
      unit: deg
      representative: true
      source: representative
      description: Largest accepted 3-sigma error of the rotation about the Earth from the SAS dispersion
  gyro:
    axes:
      value: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
      unit: "1"
      representative: true
      source: representative (gyro input axes along the S/C axes; the bias TC is per gyro axis, seed 003 §3.5)
      description: Gyro input axes (rows) in the S/C frame
    drift_back_duration:
      value: 2
      unit: h
      representative: true
      source: representative (seed 003 §3.5 names the drift back, not its duration)
      description: Time given to the S/C to drift back to the true attitude before the final bias update
  geometry:
    min_separation:
      value: 10
      unit: deg
      representative: true
      source: "representative (seed 003 §4.3: the error is amplified by 1/sin of the Sun-Earth separation)"
      description: Smallest Sun-Earth separation at which the rotation about the Earth is determined
