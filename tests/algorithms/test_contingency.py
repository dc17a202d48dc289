"""Star tracker blinding contingencies (Keil & Herfort): every equation with the seed's numbers where it
prints them, and round trips on simulated data (truth -> ground station signal / SAS currents /
attitude TM -> algorithm -> truth)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fcp.algorithms import blinding_simulator as sim
from fcp.algorithms import contingency as c
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.quaternion import from_axis_angle, mat2qua, to_matrix

DEG = math.pi / 180.0
MDEG = 1e-3 * DEG
AU_KM = 149_597_870.7
HOUR = 3600.0
#: Keil & Herfort §3.1: calibrated boresight of the Mars Express HGA in its frame
SEED_BORESIGHT = np.array([-0.00205937, 0.000215615, 0.999998])
BEAM = 0.5 * DEG  # 3 dB half cone of the X-band HGA (§2)


def _geometry(separation=38.0 * DEG):
    """Nominal Mars Express pointing: +Z (HGA) on the Earth, the Sun in the x/z plane ``separation``
    away; the SAS mounted so that the nominal Sun angles are the seed's theta_x = 34, theta_y = -14.6 deg."""
    e = np.array([0.3, -0.5, 0.8])
    e /= np.linalg.norm(e)
    k = np.cross(e, [0.0, 0.0, 1.0])
    k /= np.linalg.norm(k)
    sun = math.cos(separation) * e + math.sin(separation) * np.cross(k, e)
    y = np.cross(e, sun)
    y /= np.linalg.norm(y)
    q_nominal = mat2qua(np.column_stack([np.cross(y, e), y, e]))
    s_sas = np.array([math.tan(34.0 * DEG), math.tan(-14.6 * DEG), 1.0])
    s_sas /= np.linalg.norm(s_sas)
    s_sc = np.array([math.sin(separation), 0.0, math.cos(separation)])
    sas_to_sc = c._minimal_rotation(s_sas, s_sc)
    return q_nominal, e, sun, sas_to_sc


def _slews(tm, samples_per_slew=181, gap=60):
    q = np.column_stack([tm[f"q{i}"] for i in range(4)])
    n = samples_per_slew
    y0 = n - 1 + gap  # the Y slew starts `gap` samples after the last sample of the X slew
    return (q[:n], tm["agc"][:n]), (q[y0: y0 + n], tm["agc"][y0: y0 + n])


def _truth_det(q_nominal, drift, boresight):
    """x_det, y_det as defined in §3.1: Earth minus true boresight angles along the estimated axes."""
    angle = np.linalg.norm(drift)
    delta = to_matrix(from_axis_angle(-drift / angle, angle)) if angle else np.eye(3)
    e_est = to_matrix(q_nominal).T @ _geometry()[1]
    xe, ye = c.angles_from_direction(e_est)
    xb, yb = c.angles_from_direction(delta @ boresight)
    return xe - xb, ye - yb


# ------------------------------------------------------------------ Eq. 1, §3.2, Eq. 2 with the seed's numbers

def test_eq1_residual_bias_is_drift_over_time():
    bias = c.residual_gyro_bias(0.10 * DEG, [0.0, 2.0, 0.0], 23 * HOUR)
    np.testing.assert_allclose(bias, [0.0, 0.10 * DEG / (23 * HOUR), 0.0], rtol=1e-15)


def test_seed_3_4_depointing_of_0_10_deg_from_the_calibrated_boresight_and_x_y_det():
    # §3.3 results added to the calibrated boresight (§3.1) give the de-pointing of §3.4
    earth = c.earth_direction_in_sc(0.2152 * DEG, 0.0172 * DEG, SEED_BORESIGHT)
    depointing = math.acos(earth[2])
    assert round(math.degrees(depointing), 2) == 0.10
    # within 23 hours: a residual bias of 0.0044 deg/h, small against the frozen 0.06 deg/h
    residual = np.linalg.norm(c.residual_gyro_bias(depointing, np.cross([0, 0, 1.0], earth), 23 * HOUR))
    assert math.degrees(residual) * HOUR == pytest.approx(0.0044, abs=5e-5)
    assert math.degrees(residual) * HOUR < 0.1 * 0.06


def test_seed_boresight_is_a_unit_vector_0_12_deg_off_nominal():
    x, y = c.angles_from_direction(SEED_BORESIGHT)
    again = c.direction_from_angles(x, y)
    assert round(again[2], 6) == SEED_BORESIGHT[2]  # the printed 0.999998 from the two others
    np.testing.assert_allclose(again[:2], SEED_BORESIGHT[:2], rtol=2e-6)
    assert math.degrees(math.acos(again[2])) == pytest.approx(0.1186, abs=1e-4)


def test_direction_from_angles_is_the_seed_formula_and_inverts():
    for x, y in [(0.2152 * DEG, 0.0172 * DEG), (-30 * DEG, 40 * DEG), (0.0, 0.0)]:
        d = c.direction_from_angles(x, y)
        tx, ty = math.tan(x), math.tan(y)
        n = math.sqrt(1 + tx**2 + ty**2)
        np.testing.assert_allclose(d, [tx / n, ty / n, math.sqrt(1 - (tx**2 + ty**2) / (1 + tx**2 + ty**2))],
                                   atol=1e-15)
        assert np.linalg.norm(d) == pytest.approx(1.0, abs=1e-15)
        np.testing.assert_allclose(c.angles_from_direction(d), (x, y), atol=1e-15)


def test_footnote_90_deg_rotation_about_the_boresight():
    x, y = 0.2152 * DEG, 0.0172 * DEG
    e = c.earth_direction_in_sc(x, y, [0.0, 0.0, 1.0], z_rotation=90 * DEG)
    # "The formula is not exact" (footnote): it uses the angles for their sines/tangents, off at third order
    np.testing.assert_allclose(e, [-y, x, math.sqrt(1 - x**2 - y**2)], rtol=0, atol=abs(x) ** 3)
    np.testing.assert_allclose(e, [-math.tan(y), math.tan(x), 1.0] / np.linalg.norm([math.tan(x), math.tan(y), 1.0]),
                               atol=1e-15)


def test_eq2_orbit_uncertainty_negligible_at_mars_express_distances():
    # 8 km orbit determination, Earth 0.53 AU and Sun 1.4 AU away (§2, §2.2)
    for distance_au in (0.53, 1.4):
        sigma = c.direction_uncertainty(8.0, distance_au * AU_KM)
        assert sigma == pytest.approx(8.0 / (distance_au * AU_KM), rel=1e-15)
        assert sigma < 0.01 * 3 * MDEG  # "absolutely negligible" against the 3 mdeg estimation noise


# ------------------------------------------------------------------ §3: Earth direction from the slews

DRIFT = np.array([0.06, -0.08, 0.5]) * DEG  # estimated wrt true: transversal and about the boresight


def test_slew_profile_moves_the_boresight_as_in_fig_2():
    q_nominal, *_ = _geometry()
    p = c.hga_slew_profile(q_nominal, [1.0, 0.0, 0.0], 1.0 * DEG, 1800.0, 10.0)
    ex = c.slew_excursion(p.quaternions, q_nominal)
    quarter = len(p.times) // 4
    assert ex[quarter, 1] == pytest.approx(-1.0 * DEG, abs=1e-12)  # first towards -y
    assert ex[3 * quarter, 1] == pytest.approx(1.0 * DEG, abs=1e-12)
    np.testing.assert_allclose(ex[:, 0], 0.0, atol=1e-15)
    py = c.hga_slew_profile(q_nominal, [0.0, 1.0, 0.0], 1.0 * DEG, 1800.0, 10.0)
    assert c.slew_excursion(py.quaternions, q_nominal)[quarter, 0] == pytest.approx(1.0 * DEG, abs=1e-12)  # +x first


@pytest.mark.slow
@pytest.mark.parametrize("pattern", ["gaussian", "airy"])
def test_round_trip_earth_direction_small_fraction_of_the_beam(pattern):
    q_nominal, earth, sun, sas = _geometry()
    b = SEED_BORESIGHT / np.linalg.norm(SEED_BORESIGHT)
    tm = sim.simulate_blinding_tm(q_nominal, earth, sun, b, DRIFT, sas, seed=4)
    if pattern == "airy":  # same TM with a beam of side lobes: no shape is assumed
        q_true = np.column_stack([tm[f"q{i}"] for i in range(4)])
        angle = np.linalg.norm(DRIFT)
        q_true = np.array([to_matrix(q) @ to_matrix(from_axis_angle(-DRIFT / angle, angle)) for q in q_true])
        tm["agc"] = sim.ground_station_signal([mat2qua(m) for m in q_true], b, earth, BEAM, pattern="airy",
                                              noise_db=0.05, rng=np.random.default_rng(4))
    (qx, sx), (qy, sy) = _slews(tm)
    fit = c.earth_direction_from_slews(qx, sx, qy, sy, b, q_nominal)
    x_true, y_true = _truth_det(q_nominal, DRIFT, b)
    assert abs(fit.x_det - x_true) < 0.01 * BEAM and abs(fit.y_det - y_true) < 0.01 * BEAM
    assert abs(fit.x_det - x_true) < 4 * fit.sigma_x and abs(fit.y_det - y_true) < 4 * fit.sigma_y
    assert fit.sigma_x < 3 * MDEG and fit.sigma_y < 3 * MDEG  # the seed's 0.0009 / 0.0011 deg class
    assert fit.used_x < fit.fit_x.total and fit.used_y < fit.fit_y.total  # samples without counterpart left out


@pytest.mark.slow
def test_uncertainty_matches_the_scatter_of_repeated_round_trips():
    q_nominal, earth, sun, sas = _geometry()
    b = SEED_BORESIGHT / np.linalg.norm(SEED_BORESIGHT)
    x_true, y_true = _truth_det(q_nominal, DRIFT, b)
    z = []
    for seed in range(8):
        (qx, sx), (qy, sy) = _slews(sim.simulate_blinding_tm(q_nominal, earth, sun, b, DRIFT, sas, seed=seed))
        fit = c.earth_direction_from_slews(qx, sx, qy, sy, b, q_nominal)
        z += [(fit.x_det - x_true) / fit.sigma_x, (fit.y_det - y_true) / fit.sigma_y]
    rms = math.sqrt(np.mean(np.square(z)))
    assert 0.4 < rms < 1.8  # neither over- nor under-stated (the plain standard error was 1.6x low)


def test_offset_earth_leaves_fewer_usable_samples_on_the_long_branch():
    # like the seed's x slew (x_det = 0.2152 deg: 54 usable samples against 96 for y_det = 0.0172 deg)
    q_nominal, earth, sun, sas = _geometry()
    b = SEED_BORESIGHT / np.linalg.norm(SEED_BORESIGHT)
    drift = np.array([0.0, -0.3, 0.0]) * DEG
    (qx, sx), (qy, sy) = _slews(sim.simulate_blinding_tm(q_nominal, earth, sun, b, drift, sas, seed=2))
    fit = c.earth_direction_from_slews(qx, sx, qy, sy, b, q_nominal)
    assert abs(fit.x_det) > 0.15 * DEG and fit.used_x < fit.used_y


def test_slew_that_misses_the_earth_is_refused():
    q_nominal, earth, sun, sas = _geometry()
    drift = np.array([0.0, -1.6, 0.0]) * DEG  # Earth 1.7 deg off: outside the +-1 deg slew
    (qx, sx), (qy, sy) = _slews(sim.simulate_blinding_tm(q_nominal, earth, sun, [0, 0, 1.0], drift, sas, seed=2))
    with pytest.raises(AlgorithmInputError, match=r"slew about Y \(x excursion\): the signal strength peaks at the edge "
                                                   r"of the excursion .*the slew does not cross the Earth direction; "
                                                   r"enlarge the amplitude or re-centre the slew"):
        c.earth_direction_from_slews(qx, sx, qy, sy, [0, 0, 1.0], q_nominal)


def test_branches_without_symmetric_counterparts_are_refused():
    e = np.linspace(-1.0, 1.0, 40) * DEG
    s = np.where(e < 0, -120.0 - 3 * (e / BEAM) ** 2, -100.0)  # right branch flat: nothing of equal strength
    with pytest.raises(AlgorithmInputError, match=r"x slew: only \d+ of 40 samples have a counterpart of equal signal "
                                                   r"strength on the other branch \(at least 10 needed\)"):
        c.symmetry_axis(e, s, what="x slew")


def test_too_few_samples_are_refused():
    with pytest.raises(AlgorithmInputError, match=r"^x slew: expected at least 20 samples of signal strength, got 7 "
                                                   r"\(record the whole slew, forth and back\)$"):
        c.symmetry_axis(np.linspace(-1, 1, 7), -np.linspace(-1, 1, 7) ** 2, what="x slew")


# ------------------------------------------------------------------ §3.1 / §5.2 boresight calibration

def _scan_directions(points):
    """Earth direction in the HGA frame when the nominal boresight is moved to (x, y)."""
    p = np.asarray(points, dtype=float)
    d = np.column_stack([-np.tan(p[:, 0]), -np.tan(p[:, 1]), np.ones(len(p))])
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def test_raster_scan_of_the_seed_recovers_the_mars_express_boresight():
    # §3.1: two lines of 15 equidistant hold points over 5 deg, an 8 x 8 grid over 2 x 2 deg with
    # non-zero coordinates (0.25 deg granularity)
    line = np.linspace(-2.5, 2.5, 15) * DEG
    grid = (np.arange(8) - 3.5) * 0.25 * DEG
    points = [(x, 0.0) for x in line] + [(0.0, y) for y in line] + [(x, y) for x in grid for y in grid]
    assert len(points) == 94 and all(x and y for x, y in points[30:])
    d = _scan_directions(points)
    truth = SEED_BORESIGHT / np.linalg.norm(SEED_BORESIGHT)
    q = np.array([mat2qua(c._minimal_rotation(np.array([0, 0, 1.0]), v).T) for v in d])  # an attitude that sees d
    signal = sim.ground_station_signal(q, truth, [0, 0, 1.0], BEAM, noise_db=0.05, rng=np.random.default_rng(1),
                                       pattern="airy")
    np.testing.assert_allclose(sim.signal_from_directions(d, truth, BEAM, pattern="airy"),
                               sim.ground_station_signal(q, truth, [0, 0, 1.0], BEAM, pattern="airy"), atol=1e-9)
    cal = c.boresight_calibration(d, signal, pattern="airy")
    assert math.acos(float(np.clip(cal.boresight @ truth, -1, 1))) < 2 * MDEG  # 1/250 of the beam
    assert cal.half_power_angle == pytest.approx(BEAM, rel=0.02)
    np.testing.assert_allclose(cal.boresight, SEED_BORESIGHT, atol=3e-5)


def test_spiral_scan_of_venus_express_recovers_a_0_44_deg_offset():
    # §5.2: a spiral about the nominal boresight, about 13,000 samples in 3.5 h; 0.44 deg separation
    t = np.linspace(0.0, 1.0, 13_000)
    r, phi = 1.2 * DEG * t, 2 * np.pi * 12 * t
    d = _scan_directions(np.column_stack([r * np.cos(phi), r * np.sin(phi)]))
    truth = c.direction_from_angles(0.35 * DEG, -0.2667 * DEG)
    signal = sim.signal_from_directions(d, truth, 0.6 * DEG, noise_db=0.1, rng=np.random.default_rng(2))
    cal = c.boresight_calibration(d, signal)
    assert math.degrees(cal.separation) == pytest.approx(0.44, abs=0.002)
    assert math.acos(float(np.clip(cal.boresight @ truth, -1, 1))) < 1 * MDEG
    assert cal.sigma_x < 0.2 * MDEG


# ------------------------------------------------------------------ §4.1 SAS

def test_sas_linear_coefficient_is_tan_alpha():
    alpha = c.SAS_PYRAMID_ANGLE
    eps = 1e-7
    slope = (c.sas_sun_angle(1 + eps, 1 - eps, alpha) - c.sas_sun_angle(1 - eps, 1 + eps, alpha)) / (2 * eps)
    assert slope == pytest.approx(math.tan(alpha), rel=1e-9)
    assert c.sas_sun_angle(1.1, 0.9, alpha, method="linear") == pytest.approx(0.1 * math.tan(alpha), rel=1e-15)


@pytest.mark.parametrize("out_of_plane", [0.0, 25.0, 60.0])
def test_sas_exact_inversion_round_trip_independent_of_out_of_plane_angle(out_of_plane):
    for theta in np.linspace(-21.9, 21.9, 9) * DEG:
        s = np.array([math.sin(theta), 0.0, math.cos(theta)]) * math.cos(out_of_plane * DEG)
        s[1] = math.sin(out_of_plane * DEG)
        v = sim.sas_currents(s)[0]
        assert c.sas_sun_angle(v[0], v[1]) == pytest.approx(theta, abs=1e-12)
    # the linear form degrades at the range borders (§4.1)
    v = sim.sas_currents([math.sin(20 * DEG), 0, math.cos(20 * DEG)])[0]
    assert abs(c.sas_sun_angle(v[0], v[1], method="linear") - 20 * DEG) > 0.5 * DEG


def test_seed_4_2_only_theta_y_is_measurable_in_the_nominal_attitude():
    _, _, _, sas = _geometry()
    v = sim.sas_currents(np.array([math.sin(38 * DEG), 0, math.cos(38 * DEG)]), sas)[0]
    assert math.degrees(c.sas_sun_angle(v[2], v[3])) == pytest.approx(-14.6, abs=1e-9)
    with pytest.raises(AlgorithmInputError, match=r"^SAS: Sun outside the validity range \|theta\| <= alpha = 22.0 deg "
                                                   r"\(Eq. 3\): one cell current is 0 \(unlit\), V_n = \+1.0000; use "
                                                   r"the other angle of the SAS or slew the Sun towards its zenith$"):
        c.sas_sun_angle(v[0], v[1])  # theta_x = 34 deg > alpha


def test_cell_dispersion_of_the_manufacturer_in_degrees():
    # §4.2: 0.84 deg (3 sigma) of theta from the cell dispersion: with the Sun at the zenith a
    # relative gain error g of one cell gives V_n = g / (2 + g), tan(theta) = tan(alpha) g / (2 + g):
    # 0.84 deg is g = 2 tan(theta) / (tan(alpha) - tan(theta)) = 7.5 % (3 sigma)
    t, ta = math.tan(0.84 * DEG), math.tan(c.SAS_PYRAMID_ANGLE)
    g = 2 * t / (ta - t)
    v = sim.sas_currents([0.0, 0.0, 1.0], gains=(1 + g, 1, 1, 1))[0]
    assert math.degrees(c.sas_sun_angle(v[0], v[1])) == pytest.approx(0.84, abs=1e-12)
    assert g == pytest.approx(0.0753, abs=5e-4)


def test_venus_express_calibration_per_solar_aspect_absorbs_misalignment_and_dispersion():
    # §5.3: +-5 deg elongation along y at nine aspect angles 54..94 deg (step 5); SAS XZ zenith in x/z
    zenith_aspect = 74.0 * DEG  # SAS zenith in the S/C x/z plane, 74 deg from +X (representative)
    m = np.column_stack([[math.sin(zenith_aspect), 0, -math.cos(zenith_aspect)], [0, 1.0, 0],
                         [math.cos(zenith_aspect), 0, math.sin(zenith_aspect)]])
    err = to_matrix(from_axis_angle(np.array([0.3, 1.0, -0.4]) / math.sqrt(1.25), 0.5 * DEG))  # misalignment
    gains = (1.0, 1.0, 1.025, 0.985)  # cell dispersion

    def sun_at(aspect, elong):
        return np.array([math.cos(aspect) * math.cos(elong), math.sin(elong), math.sin(aspect) * math.cos(elong)])

    aspects, vns, thetas = [], [], []
    for aspect in np.arange(54.0, 95.0, 5.0) * DEG:
        for elong in np.linspace(-5, 5, 11) * DEG:
            s = sun_at(aspect, elong)
            v = sim.sas_currents(s, err @ m, gains=gains)[0]
            s_nominal = m.T @ s
            aspects.append(aspect)
            vns.append(c.sas_normalised_difference(v[2], v[3]))
            thetas.append(math.atan2(s_nominal[1], s_nominal[2]))
    table = c.sas_calibration(aspects, vns, thetas)
    assert table.shape == (9, 3)
    s = sun_at(71.0 * DEG, 3.0 * DEG)
    v = sim.sas_currents(s, err @ m, gains=gains)[0]
    truth = math.atan2((m.T @ s)[1], (m.T @ s)[2])
    assert abs(c.sas_calibrated_angle(v[2], v[3], 71.0 * DEG, table) - truth) < 0.02 * DEG
    assert abs(c.sas_sun_angle(v[2], v[3]) - truth) > 0.2 * DEG  # uncalibrated
    with pytest.raises(AlgorithmInputError, match=r"aspect_angle: 100.00 deg outside the calibrated range 54.0 to 94.0"):
        c.sas_calibrated_angle(v[2], v[3], 100 * DEG, table)


# ------------------------------------------------------------------ §4.3 rotational degree of freedom

@pytest.mark.slow
def test_self_consistent_attitude_recovers_the_drift_and_the_bias():
    q_nominal, earth, sun, sas = _geometry()
    b = SEED_BORESIGHT / np.linalg.norm(SEED_BORESIGHT)
    tm = sim.simulate_blinding_tm(q_nominal, earth, sun, b, DRIFT, sas, seed=3)
    (qx, sx), (qy, sy) = _slews(tm)
    fit = c.earth_direction_from_slews(qx, sx, qy, sy, b, q_nominal)
    theta_y = c.sas_sun_angle(tm["sas_yp"][-1], tm["sas_ym"][-1])
    q_est = np.array([tm[f"q{i}"][-1] for i in range(4)])
    sol = c.self_consistent_attitude(fit.x_det, fit.y_det, b, q_est, earth, sun, theta_y, sas, 23 * HOUR,
                                     q_reference=q_nominal)
    # x_det, y_det within ~1 mdeg, theta_y exact here (no SAS noise): the drift within 2 mdeg
    np.testing.assert_allclose(sol.drift_axis * sol.drift_angle, DRIFT, atol=2 * MDEG)
    np.testing.assert_allclose(sol.residual_bias, DRIFT / (23 * HOUR), atol=3 * MDEG / (23 * HOUR))
    # self-consistency (§4.3): the rotation about the Earth direction is the generating rotation about Z
    assert sol.rotation_about_earth == pytest.approx(sol.z_rotation, abs=0.01 * DEG)
    assert sol.z_rotation == pytest.approx(DRIFT[2], abs=2 * MDEG)
    assert math.degrees(sol.separation) == pytest.approx(38.0, abs=1e-9)
    assert sol.amplification == pytest.approx(1 / math.sin(38 * DEG), rel=1e-12)  # 1.62


@pytest.mark.slow
def test_theta_y_error_amplified_by_one_over_sin_separation():
    # the Sun moves by sin(separation) per unit rotation about the Earth; with theta_y's plane
    # containing that motion and the Sun near the SAS zenith the amplification is exactly 1/sin
    for separation in (38.0, 60.0, 90.0):
        q_nominal, earth, sun, _ = _geometry(separation * DEG)
        sas = c._minimal_rotation(np.array([0.0, 0, 1]), np.array([math.sin(separation * DEG), 0, math.cos(separation * DEG)]))
        sas = sas @ to_matrix(from_axis_angle([0, 0, 1.0], 0.0))
        z = [0.0, 0.0, 1.0]
        s_nom = to_matrix(q_nominal).T @ sun
        theta0 = c._sas_angles(sas.T @ s_nom)[1]
        solve = [c.self_consistent_attitude(0, 0, z, q_nominal, earth, sun, theta0 + d, sas, HOUR).rotation_about_earth
                 for d in (-1e-6, 1e-6)]
        sensitivity = abs(solve[1] - solve[0]) / 2e-6
        assert sensitivity == pytest.approx(1 / math.sin(separation * DEG), rel=1e-4)


def test_parallel_sun_and_earth_is_degenerate():
    q_nominal, earth, _, sas = _geometry()
    with pytest.raises(AlgorithmInputError, match=r"^Sun-Earth separation 2.00 deg: a rotation about the Earth direction "
                                                   r"barely moves the Sun"):
        c.self_consistent_attitude(0, 0, [0, 0, 1.0], q_nominal, earth, _geometry(2 * DEG)[2], 0.0, sas, HOUR)


# ------------------------------------------------------------------ §3.5 bias update TCs

def test_bias_update_makes_the_estimate_drift_back_then_cancels_the_residual():
    frozen = np.array([0.06, -0.02, 0.01]) * DEG / HOUR
    residual = DRIFT / (23 * HOUR)
    upd = c.bias_update(frozen, residual, 23 * HOUR, 2 * HOUR)
    # estimated-wrt-true drift rate is b_true - b_onboard: over T it must undo residual * elapsed
    b_true = frozen + residual
    np.testing.assert_allclose(residual * 23 * HOUR + (b_true - upd.drift_back_bias) * 2 * HOUR, 0.0, atol=1e-18)
    np.testing.assert_allclose(upd.final_bias, b_true, rtol=1e-15)
    skew = to_matrix(from_axis_angle(np.ones(3) / math.sqrt(3.0), 0.3))
    np.testing.assert_allclose(c.bias_update(frozen, residual, 23 * HOUR, 2 * HOUR, skew.T).final_bias, skew.T @ b_true)


# ------------------------------------------------------------------ §6 Rosetta Earth Strobing Mode

def test_esm_round_trip_bias_about_the_sun_line_and_earth_phase():
    period = 2 * HOUR
    bias = 0.05 * DEG / HOUR * 20  # 1 deg/h: the peaks come 14 s late per revolution
    tm = sim.simulate_esm_tm(period, bias, duration=5 * period, first_peak=2500.0, seed=5)
    res = c.esm_gyro_bias(tm["obt"], tm["mga_agc"], tm["phase"], period, t_update=5 * period)
    assert res.peak_times.size >= 4
    assert res.period == pytest.approx(2 * math.pi / (2 * math.pi / period - bias), abs=5 * res.period_sigma)
    assert res.bias == pytest.approx(bias, abs=max(4 * res.bias_sigma, 0.02 * bias))
    expected_phase = (0.3 + bias * (5 * period - 2500.0)) % (2 * math.pi)
    assert res.earth_phase == pytest.approx(expected_phase, abs=0.05 * DEG)


def test_esm_too_short_a_record_is_refused():
    tm = sim.simulate_esm_tm(7200.0, 0.0, duration=1.2 * 7200.0, first_peak=3000.0)
    with pytest.raises(AlgorithmInputError, match=r"^ESM: expected at least 3 signal peaks to time the period, found 1 "
                                                   r"in 8640 s of signal \(record at least 21600 s at the commanded period\)$"):
        c.esm_gyro_bias(tm["obt"], tm["mga_agc"], tm["phase"], 7200.0, t_update=9000.0)


@pytest.mark.slow
def test_estimated_not_commanded_attitude_rules_out_the_control_error():
    # §3.2: the forth and back paths differ by the control error (6 mdeg); the excursion taken from
    # the estimated attitude TM removes it, the commanded one leaves it in the fit
    q_nominal, earth, sun, sas = _geometry()
    b = SEED_BORESIGHT / np.linalg.norm(SEED_BORESIGHT)
    tm = sim.simulate_blinding_tm(q_nominal, earth, sun, b, DRIFT, sas, noise_db=0.01, control_noise=0.006 * DEG, seed=6)
    (qx, sx), (qy, sy) = _slews(tm)
    estimated = c.earth_direction_from_slews(qx, sx, qy, sy, b, q_nominal)
    cmd_x = c.hga_slew_profile(q_nominal, [1.0, 0, 0], 1.0 * DEG, 1800.0, 10.0).quaternions
    cmd_y = c.hga_slew_profile(q_nominal, [0, 1.0, 0], 1.0 * DEG, 1800.0, 10.0).quaternions
    commanded = c.earth_direction_from_slews(cmd_x, sx, cmd_y, sy, b, q_nominal)
    assert commanded.sigma_x > 3 * estimated.sigma_x and commanded.sigma_y > 3 * estimated.sigma_y
    x_true, y_true = _truth_det(q_nominal, DRIFT, b)
    assert abs(estimated.x_det - x_true) < 4 * estimated.sigma_x


def test_sas_zenith_tilted_14_5_deg_out_of_the_sun_plane_gives_the_nominal_theta_y():
    # §4.1: the SAS zenith is tilted by 14.5 deg out of the plane the Sun is nominally in; with the
    # SAS x axis in that plane every Sun position of the plane has theta_y = -14.5 deg, the seed's
    # nominal -14.6 deg (§4.2) within 0.1 deg
    tilt = 14.5 * DEG
    sas = to_matrix(from_axis_angle([-1.0, 0.0, 0.0], tilt))  # SAS axes in a frame whose x/z plane holds the Sun
    for theta_x in (0.0, 20.0, 34.0):
        sun = np.array([math.sin(theta_x * DEG), 0.0, math.cos(theta_x * DEG)])
        v = sim.sas_currents(sun, sas)[0]
        assert math.degrees(c.sas_sun_angle(v[2], v[3])) == pytest.approx(-14.5, abs=1e-9)
    assert abs(-14.5 - -14.6) <= 0.1 + 1e-12


def test_seed_2_off_pointing_beyond_the_half_cone_after_a_day_means_hundredths_of_deg_per_hour():
    # §2: "an absolute gyro bias of several tens of a degree per hour" would leave the 0.5 deg half
    # cone within minutes; "after about 1 day" is 0.02 deg/h, several *hundredths* (seed slip)
    rate = np.linalg.norm(c.residual_gyro_bias(0.5 * DEG, [1.0, 0, 0], 24 * HOUR))
    assert math.degrees(rate) * HOUR == pytest.approx(0.0208, abs=1e-4)
    assert 0.5 / 20.0 * 60 < 2.0  # at 20 deg/h the half cone is left in 1.5 min


def test_esm_noise_only_stretches_give_no_peak():
    tm = sim.simulate_esm_tm(7200.0, 0.0, duration=4 * 7200.0, first_peak=3000.0, seed=2)
    signal = tm["mga_agc"].copy()
    lost = (tm["obt"] > 9000) & (tm["obt"] < 12000)  # the second passage not received (station outage)
    signal[lost] = -160.0 + np.random.default_rng(3).normal(0.0, 0.1, lost.sum())
    peaks, _ = c.esm_peak_times(tm["obt"], signal, 7200.0)
    np.testing.assert_allclose(peaks, [3000.0, 17400.0, 24600.0], atol=2.0)


@pytest.mark.slow
def test_slews_reference_per_sample_when_the_guidance_moves():
    q_nominal, earth, sun, sas = _geometry()
    (qx, sx), (qy, sy) = _slews(sim.simulate_blinding_tm(q_nominal, earth, sun, [0, 0, 1.0], DRIFT, sas, seed=1))
    one = c.earth_direction_from_slews(qx, sx, qy, sy, [0, 0, 1.0], q_nominal)
    each = c.earth_direction_from_slews(qx, sx, qy, sy, [0, 0, 1.0], np.tile(q_nominal, (len(qx) + len(qy), 1)))
    np.testing.assert_allclose([one.x_det, one.y_det], [each.x_det, each.y_det], rtol=0, atol=1e-15)
    with pytest.raises(AlgorithmInputError, match=r"^q_reference: expected shape \(4,\) or \(362, 4\) \(one per sample "
                                                   r"of the X slew then of the Y slew\), got \(3, 4\)$"):
        c.earth_direction_from_slews(qx, sx, qy, sy, [0, 0, 1.0], np.tile(q_nominal, (3, 1)))
