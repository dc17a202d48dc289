"""STR / CAM misalignments (RO-MMT-TN-2180 chapter 12): catalogue coverage, the CAM pre-processing, the
seed's formulas in fcp's quaternion convention, §12.4, round trips on the star simulator, the
seed slips (observation matrix, CAM A/CAM B coefficients) and bad inputs."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fcp.algorithms import _star_misalignment
from fcp.algorithms import star_calibration as sc
from fcp.algorithms import star_simulator as sim
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.quaternion import canonical, mat2qua, qconj, qmul, rotate, to_matrix
from fcp.algorithms.star_catalogue import declination_band, from_arrays, hipparcos

ARCSEC = sim.ARCSEC
DEG = np.pi / 180.0
SEED_MISALIGNMENT = np.array([0.0, -0.1, 0.2]) * DEG  # RO-MMT-TN-2180 §12.3.1
NOISE = 17 * ARCSEC   # RO-MMT-TN-2180 §12.3.1, as the issue reads it (1 sigma per sample)
BIAS = 17 * ARCSEC    # per-star random bias within +-17 arcsec
TARGET = 0.005 * DEG  # issue 11: per axis


def frame(w, ref=(0.0, 0.0, 1.0)):
    """Sensor quaternion (wrt S/C) with bore-sight ``w`` (S/C axes)."""
    w = np.asarray(w, float) / np.linalg.norm(w)
    u = np.cross(ref, w)
    u /= np.linalg.norm(u)
    return canonical(mat2qua(np.stack([u, np.cross(w, u), w], axis=1)))


Q_CAM = np.array([1.0, 0.0, 0.0, 0.0])                  # CAM A and B: bore-sight +Z (representative)
Q_STR_A = frame([-0.5, -0.5, np.sqrt(0.5)])             # representative STR orientations
Q_STR_B = frame([-0.5, 0.5, np.sqrt(0.5)])


@pytest.fixture(scope="module")
def catalogue():
    return hipparcos()


def campaign(catalogue, q_sensor, delta, n_attitudes=100, noise=NOISE, bias=BIAS, seed=0, q_ref=Q_CAM,
             delta_ref=np.zeros(3), ref_samples=10, sensor_samples=100, str_sensor=True):
    """Simulate truth -> measurements for one pair (sensor, reference CAM) and return both observations."""
    q_cmd = sc.attitude_sequence(n_attitudes, Q_CAM, roll_step_deg=137.5 + seed)
    windows = sc.cam_preprocessing(q_cmd, q_ref, catalogue)
    pointing = np.random.default_rng(seed).normal(0.0, 20 * ARCSEC, (n_attitudes, 3))
    s1, s2 = np.random.SeedSequence(seed).spawn(2)
    if str_sensor:
        u = sim.str_tracked_stars(q_cmd, q_sensor, catalogue)
        valid = None
    else:
        u, valid = windows.u, windows.valid
    m_a = sim.measure(q_cmd, sim.misaligned(q_sensor, delta), u, sensor_samples, noise, bias, pointing, s1)
    m_b = sim.measure(q_cmd, sim.misaligned(q_ref, delta_ref), windows.u, ref_samples, noise, bias, pointing, s2)
    obs_a = sc.sensor_observations(q_cmd, q_sensor, u, m_a.xm, m_a.ym, valid=valid, sensor="sensor")
    obs_b = sc.sensor_observations(q_cmd, q_ref, windows.u, m_b.xm, m_b.ym, valid=windows.valid, sensor="CAM A")
    return q_cmd, obs_a, obs_b


# ------------------------------------------------------------------ catalogue

def test_hipparcos_gives_five_stars_everywhere(catalogue):
    """§12.2.2: five stars of magnitude <= 11 in the 4.9 deg field whatever the bore-sight."""
    from scipy.spatial import cKDTree
    z = np.random.default_rng(1).normal(size=(20000, 3))
    z /= np.linalg.norm(z, axis=1, keepdims=True)
    chord = 2 * np.sin(2.45 * DEG / 2)  # the cone Z.u > cos(2.45 deg) as a chord length
    counts = cKDTree(catalogue.u).query_ball_point(z, chord, return_length=True)
    assert counts.min() >= 5
    assert catalogue.mag.max() <= 11.0 and len(catalogue) > 100_000


def test_catalogue_sorted_by_declination_and_u_z(catalogue):
    assert np.all(np.diff(catalogue.dec) >= 0) and np.all(np.diff(catalogue.u[:, 2]) >= 0)
    np.testing.assert_allclose(np.linalg.norm(catalogue.u, axis=1), 1.0, atol=1e-12)


def test_proper_motion_moves_barnards_star(catalogue):
    """HIP 87937 (Barnard's star, ~10.4 arcsec/yr): J2000 position vs the Hipparcos epoch."""
    at_1991 = hipparcos(epoch_jyear=1991.25)
    i, j = np.flatnonzero(catalogue.ids == 87937)[0], np.flatnonzero(at_1991.ids == 87937)[0]
    moved = np.degrees(np.arccos(np.clip(catalogue.u[i] @ at_1991.u[j], -1, 1))) * 3600
    assert moved == pytest.approx(10.39 * 8.75, rel=0.01)


@pytest.mark.parametrize("dec_deg", [-90.0, -88.5, -30.0, 0.0, 45.0, 88.0, 90.0])
def test_declination_band_both_catalogue_forms_select_the_same_stars(catalogue, dec_deg):
    a = declination_band(catalogue, dec_deg * DEG, 2.45 * DEG, "ra_dec")
    b = declination_band(catalogue, dec_deg * DEG, 2.45 * DEG, "direction_cosines")
    brute = np.flatnonzero(np.abs(catalogue.dec - dec_deg * DEG) <= 2.45 * DEG)
    assert np.array_equal(np.arange(a.start, a.stop), brute)
    assert (b.start, b.stop) == (a.start, a.stop)


# ------------------------------------------------------------------ CAM pre-processing

def test_boresight_is_the_seeds_formula_with_the_conjugate_sensor_quaternion():
    """§12.2.4.1.1: [0 Z] = Q_cmd (x) conj(Q_CAM/SC) (x) [0 0 0 1] (x) Q_CAM/SC (x) conj(Q_cmd),
    with the seed's Q_CAM/SC = qconj(q_cam) in fcp's convention."""
    rng = np.random.default_rng(3)
    q_cmd = canonical(rng.normal(size=(5, 4)) / 1.0)
    q_cmd /= np.linalg.norm(q_cmd, axis=1, keepdims=True)
    seed_q = qconj(Q_STR_A)
    seed = qmul(qmul(qmul(qmul(q_cmd, qconj(seed_q)), [0, 0, 0, 1.0]), seed_q), qconj(q_cmd))
    z = sc.cam_boresight_j2000(q_cmd, Q_STR_A)
    np.testing.assert_allclose(seed[:, 1:], z, atol=1e-12)
    np.testing.assert_allclose(seed[:, 0], 0, atol=1e-12)
    np.testing.assert_allclose(z, rotate(q_cmd, rotate(Q_STR_A, [0, 0, 1.0])), atol=1e-12)


def test_predicted_coordinates_are_the_seeds_ratio():
    """§12.2.4.1.4: Q_star = Q_X/SC (x) conj(Q_cmd) (x) [0 u] (x) Q_cmd (x) conj(Q_X/SC); Xp = Q(2)/Q(4)."""
    q_cmd = sc.attitude_sequence(4, Q_STR_B)
    z = sc.cam_boresight_j2000(q_cmd, Q_STR_B)
    u = z[:, None, :] + 0.03 * np.random.default_rng(0).normal(size=(4, 3, 3))
    u /= np.linalg.norm(u, axis=-1, keepdims=True)
    xp, yp = sc.predicted_coordinates(q_cmd, Q_STR_B, u)
    seed_q = qconj(Q_STR_B)
    pure = np.concatenate([np.zeros((4, 3, 1)), u], axis=-1)
    star = qmul(qmul(qmul(qmul(seed_q, qconj(q_cmd)[:, None]), pure), q_cmd[:, None]), qconj(seed_q))
    np.testing.assert_allclose(xp, star[..., 1] / star[..., 3], atol=1e-12)
    np.testing.assert_allclose(yp, star[..., 2] / star[..., 3], atol=1e-12)


def test_cam_selection_keeps_the_five_farthest_stars_in_the_field(catalogue):
    q_cmd = sc.attitude_sequence(30, Q_CAM)
    for form in ("ra_dec", "direction_cosines"):
        windows = sc.cam_preprocessing(q_cmd, Q_CAM, catalogue, form=form)
        for i in range(30):
            cosines = catalogue.u @ windows.boresight[i]
            in_fov = np.flatnonzero(cosines > np.cos(2.45 * DEG))
            farthest = in_fov[np.argsort(cosines[in_fov], kind="stable")][:5]
            assert list(windows.star_ids[i]) == list(catalogue.ids[farthest])
    # the windows are on the CCD: within the 4.9 deg cone, hence within the 5 x 5 deg field
    assert np.all(np.hypot(windows.x, windows.y) < np.tan(2.45 * DEG))
    assert np.all(windows.n_stars == 5)


def test_fewer_than_three_stars_names_the_attitude():
    sparse = from_arrays([0.0, 0.01, 0.02, 1.0], [0.0, 0.01, -0.01, 0.5], [5.0, 6.0, 7.0, 8.0])
    towards_x = mat2qua(np.array([[0, 0, 1.0], [0, 1, 0], [-1, 0, 0]]))  # CAM bore-sight on (1, 0, 0)
    towards_south = mat2qua(np.diag([1.0, -1.0, -1.0]))
    q_cmd = np.vstack([towards_x, towards_south])
    assert sc.cam_preprocessing(q_cmd[:1], Q_CAM, sparse).n_stars.tolist() == [3]
    with pytest.raises(AlgorithmInputError) as info:
        sc.cam_preprocessing(q_cmd, Q_CAM, sparse, sensor="CAM A")
    assert str(info.value) == (
        "attitude 2 of 2: 0 star(s) of magnitude <= 11 in the 4.9 deg CAM A field (bore-sight RA 0.00 deg, "
        "Dec -90.00 deg), at least 3 needed: move this attitude to a denser star field (or raise the catalogue "
        "magnitude limit)")


# ------------------------------------------------------------------ innovations and H

def test_innovation_is_the_direction_difference_over_the_measured_d_z():
    """The seed's R factor: Xm - R Xp = (d_m - d_p)_x / d_m_z exactly."""
    rng = np.random.default_rng(4)
    d_p = np.array([0.03, -0.02, 1.0]) / np.linalg.norm([0.03, -0.02, 1.0])
    d_m = d_p + 1e-4 * rng.normal(size=3)
    d_m /= np.linalg.norm(d_m)
    z = sc.innovations(d_m[0] / d_m[2], d_m[1] / d_m[2], d_p[0] / d_p[2], d_p[1] / d_p[2])
    np.testing.assert_allclose(z, (d_m - d_p)[:2] / d_m[2], rtol=1e-12)


@pytest.mark.parametrize("q_sensor", [Q_CAM, Q_STR_A])
def test_observation_matrix_linearises_the_exact_geometry(q_sensor):
    """dZ = H (dtheta + delta) with H = [v - Yp w; -u + Xp w]; the seed's printed H does not."""
    q_cmd = sc.attitude_sequence(1, q_sensor)
    _, _, w = sc.sensor_axes(q_sensor)
    star = to_matrix(q_cmd[0]) @ to_matrix(q_sensor) @ np.array([0.035, -0.028, 1.0])
    star /= np.linalg.norm(star)
    xp, yp = sc.predicted_coordinates(q_cmd, q_sensor, star[None, None])
    rng = np.random.default_rng(5)
    for _ in range(5):
        eps = 20 * ARCSEC * rng.normal(size=3)
        m = sim.measure(q_cmd, sim.misaligned(q_sensor, eps), star[None, None], 1, 0.0, 0.0)
        dz = sc.innovations(m.xm[0, 0, 0], m.ym[0, 0, 0], xp[0, 0], yp[0, 0])
        h = sc.observation_matrix(q_sensor, xp[0, 0], yp[0, 0])
        np.testing.assert_allclose(dz, h @ eps, atol=1e-3 * np.linalg.norm(eps))
    # a roll about the bore-sight moves the star by [-Yp, Xp] phi; the seed's H says [+Yp, -Xp] phi
    roll = 60 * ARCSEC * w
    m = sim.measure(q_cmd, sim.misaligned(q_sensor, roll), star[None, None], 1, 0.0, 0.0)
    dz = sc.innovations(m.xm[0, 0, 0], m.ym[0, 0, 0], xp[0, 0], yp[0, 0])
    seed_h = _star_misalignment._seed_observation_matrix(q_sensor, xp[0, 0], yp[0, 0])
    np.testing.assert_allclose(dz, -(seed_h @ roll), rtol=2e-3)
    np.testing.assert_allclose(dz, np.array([-yp[0, 0], xp[0, 0]]) * 60 * ARCSEC, rtol=2e-3)
    assert (xp[0, 0], yp[0, 0]) == pytest.approx((0.035, -0.028))


def test_mean_innovations_average_the_samples():
    xm = np.array([[0.01], [0.03]])
    assert sc.mean_innovations(xm, np.zeros((2, 1)), np.array([0.02]), np.array([0.0]))[0, 0] == pytest.approx(
        np.mean(sc.innovations(xm[:, 0], 0.0, 0.02, 0.0)[:, 0]))


def test_str_selection_keeps_the_five_largest_radii():
    xp = np.array([[0.1, 0.0, 0.05, -0.2, 0.01, 0.12, -0.03, 0.0, 0.07]])
    yp = np.array([[0.0, 0.02, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]])
    valid = np.array([[True] * 8 + [False]])
    assert sc.select_str_stars(xp, yp, valid).tolist() == [[3, 5, 0, 2, 6]]


# ------------------------------------------------------------------ §12.4

def test_linear_dependence_cancels_random_observation_matrices():
    rng = np.random.default_rng(6)
    for _ in range(50):
        h_a, h_b = rng.normal(size=(2, 3)), rng.normal(size=(2, 3))
        a_a, a_b = sc.linear_dependence(h_a, h_b)
        assert a_a.shape == a_b.shape == (2,)
        np.testing.assert_allclose(a_a @ h_a + a_b @ h_b, 0.0, atol=1e-12)
        assert np.linalg.norm(np.concatenate([a_a, a_b])) > 1e-3
        rows = np.vstack([h_a, h_b])
        # the seed's four determinants, literally
        assert a_a[0] == pytest.approx(np.linalg.det(rows[[1, 2, 3]].T))
        assert a_b[1] == pytest.approx(-np.linalg.det(rows[[0, 1, 2]].T))


def test_identical_cam_orientations_give_the_seeds_1_1_and_minus_1_minus_1():
    """§12.2.4.2.2: CAM B vs CAM A with identical nominal orientations."""
    windows_h = sc.observation_matrix(Q_CAM, 0.03, -0.02)
    a_a, a_b = sc.linear_dependence(windows_h, windows_h)
    np.testing.assert_allclose(a_a, [1.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(a_b, [-1.0, -1.0], atol=1e-12)


def test_singular_observation_matrix_message():
    with pytest.raises(AlgorithmInputError) as info:
        sc.linear_dependence([[1.0, 0, 0], [2.0, 0, 0]], np.eye(3)[:2])
    assert str(info.value).startswith("h_a: singular observation matrix (rank 1, singular values [2.236067977")
    assert str(info.value).endswith("rows must be independent, as [v - Yp w; -u + Xp w] always are; check the "
                                    "sensor quaternion and the star")
    with pytest.raises(AlgorithmInputError, match=r"h_b: expected a 2 x 3 observation matrix, got shape \(3, 3\)"):
        sc.linear_dependence(np.eye(3)[:2], np.eye(3))


# ------------------------------------------------------------------ round trips

def test_round_trip_without_noise_is_exact_to_second_order(catalogue):
    _, obs_a, obs_b = campaign(catalogue, Q_STR_A, SEED_MISALIGNMENT, n_attitudes=20, noise=0.0, bias=0.0)
    estimate = sc.estimate_misalignment(obs_a, obs_b, "STR A/CAM A")
    # the model is first order in the rotation: |delta|^2 ~ 1e-5 rad leaves ~0.0005 deg
    np.testing.assert_allclose(estimate.delta, SEED_MISALIGNMENT, atol=0.0005 * DEG)


def test_round_trip_seed_case_str_a(catalogue):
    """RO-MMT-TN-2180 §12.3: (0, -0.1, +0.2) deg, 100 attitudes x 5 stars, 17 arcsec noise, +-17 arcsec bias.

    The seed's per-pair elimination: X and Y within 0.005 deg.  Z is the roll about the CAM
    bore-sight (+Z): the CAM sees it only through stars 2.4 deg off-axis, so with +-17 arcsec
    per-star biases its formal 1-sigma is ~0.006 deg for this method (the test below shows that
    sigma is the true scatter): it is held to 3 sigma; the issue's 0.005 deg on that axis needs the
    per-attitude elimination (next test).
    """
    _, obs_a, obs_b = campaign(catalogue, Q_STR_A, SEED_MISALIGNMENT)
    estimate = sc.estimate_misalignment(obs_a, obs_b, "STR A/CAM A")
    error = estimate.delta - SEED_MISALIGNMENT
    assert np.all(np.abs(error[:2]) < TARGET)
    assert abs(error[2]) < 3 * estimate.sigma[2]
    assert np.all(estimate.sigma[:2] < TARGET / 3) and estimate.sigma[2] < 0.01 * DEG
    assert estimate.n_rows == 500
    np.testing.assert_allclose(estimate.convergence[-1], estimate.delta, atol=1e-12)
    assert estimate.convergence_attitudes[-1] == 100


def test_round_trip_seed_case_per_attitude_elimination_within_0_005_deg_rms(catalogue):
    """The seed's case with the attitude deviation eliminated per attitude (method="attitude"):
    over ten independent campaigns the RMS error is below 0.005 deg on every axis, and the roll
    about the CAM bore-sight has about half the formal sigma of the seed's per-pair elimination."""
    errors, ratios = [], []
    for seed in range(10):
        _, obs_a, obs_b = campaign(catalogue, Q_STR_A, SEED_MISALIGNMENT, seed=seed)
        estimate = sc.estimate_misalignment(obs_a, obs_b, "STR A/CAM A", method="attitude")
        errors.append(estimate.delta - SEED_MISALIGNMENT)
        ratios.append(estimate.sigma / sc.estimate_misalignment(obs_a, obs_b).sigma)
        assert np.all(np.abs(errors[-1]) < 3 * estimate.sigma)
        assert estimate.n_rows == 100 * 17
    assert np.all(np.sqrt(np.mean(np.square(errors), axis=0)) < TARGET)
    assert np.mean(ratios, axis=0)[2] < 0.65


@pytest.mark.parametrize("method", ["pairs", "attitude"])
def test_both_eliminations_are_exact_without_noise(catalogue, method):
    _, obs_a, obs_b = campaign(catalogue, Q_STR_B, SEED_MISALIGNMENT, n_attitudes=15, noise=0.0, bias=0.0)
    estimate = sc.estimate_misalignment(obs_a, obs_b, method=method)
    np.testing.assert_allclose(estimate.delta, SEED_MISALIGNMENT, atol=0.0005 * DEG)


def test_formal_sigma_is_the_scatter_of_the_estimates(catalogue):
    errors, sigmas = [], []
    for seed in range(12):
        _, obs_a, obs_b = campaign(catalogue, Q_STR_A, SEED_MISALIGNMENT, n_attitudes=50, seed=seed)
        estimate = sc.estimate_misalignment(obs_a, obs_b)
        errors.append(estimate.delta - SEED_MISALIGNMENT)
        sigmas.append(estimate.sigma)
    ratio = np.sqrt(np.mean(np.square(errors), axis=0)) / np.mean(sigmas, axis=0)
    assert np.all((ratio > 0.5) & (ratio < 1.6)), ratio


def test_round_trip_str_b(catalogue):
    delta = np.array([0.05, 0.08, -0.03]) * DEG
    _, obs_a, obs_b = campaign(catalogue, Q_STR_B, delta, seed=7)
    estimate = sc.estimate_misalignment(obs_a, obs_b, "STR B/CAM A")
    assert np.all(np.abs(estimate.delta - delta) < 3 * estimate.sigma)
    assert np.all(np.abs(estimate.delta - delta)[:2] < TARGET)


def test_seed_observation_matrix_fails_the_round_trip(catalogue):
    q_cmd, obs_a, obs_b = campaign(catalogue, Q_STR_A, SEED_MISALIGNMENT, n_attitudes=30, noise=0.0, bias=0.0)
    seed_a = dataclasses.replace(obs_a, h=_star_misalignment._seed_observation_matrix(Q_STR_A, obs_a.xp, obs_a.yp))
    seed_b = dataclasses.replace(obs_b, h=_star_misalignment._seed_observation_matrix(Q_CAM, obs_b.xp, obs_b.yp))
    wrong = sc.estimate_misalignment(seed_a, seed_b).delta
    assert np.max(np.abs(wrong - SEED_MISALIGNMENT)) > 0.1 * DEG


def test_cam_b_against_cam_a_with_identical_orientations(catalogue):
    """Same stars, H_CAMB = H_CAMA: the innovations are subtracted (two rows per star)."""
    delta_b, delta_a = np.array([0.02, -0.03, 0.05]) * DEG, np.array([0.01, 0.0, -0.01]) * DEG
    _, obs_b, obs_a = campaign(catalogue, Q_CAM, delta_b, delta_ref=delta_a, str_sensor=False,
                               sensor_samples=10, noise=0.0, bias=0.0, n_attitudes=30)
    np.testing.assert_allclose(obs_a.h, obs_b.h)
    estimate = sc.estimate_misalignment(obs_b, obs_a, "CAM B/CAM A")
    assert estimate.n_rows == 2 * 5 * 30
    per_attitude = sc.estimate_misalignment(obs_b, obs_a, "CAM B/CAM A", method="attitude")
    np.testing.assert_allclose(per_attitude.delta, delta_b - delta_a, atol=0.0001 * DEG)
    # first-order model: |delta|^2 ~ 1e-6 rad of second-order error
    np.testing.assert_allclose(estimate.delta, delta_b - delta_a, atol=0.0001 * DEG)


def test_cam_pair_with_the_seeds_single_combination_is_singular(catalogue):
    """Taken as one scalar per star ([1 1] dZ_B - [1 1] dZ_A), the rotation about u + v is lost."""
    _, obs_b, obs_a = campaign(catalogue, Q_CAM, np.zeros(3), str_sensor=False, sensor_samples=10, n_attitudes=10)
    ones = np.array([1.0, 1.0])
    h = np.einsum("i,nkij->nkj", ones, obs_b.h).reshape(-1, 3)
    s = np.linalg.svd(h, compute_uv=False)
    assert s[-1] / s[0] < 1e-12
    collapsed = dataclasses.replace(obs_b, h=np.repeat(h.reshape(10, 5, 1, 3), 2, axis=2) / 2)
    with pytest.raises(AlgorithmInputError) as info:
        sc.estimate_misalignment(collapsed, collapsed, "CAM B/CAM A")
    assert "CAM B/CAM A: the stacked observation matrix (100 rows) is singular" in str(info.value)
    assert str(info.value).endswith("the rotation about S/C direction [0.707, 0.707, 0.0] is not observed: "
                                    "use more attitudes spread over the sky")


# ------------------------------------------------------------------ correction

def test_correct_alignment_is_the_seeds_formula_in_its_convention():
    """§12.2.4.3 Q_new = Q_old . [sqrt(1 - |dd|^2/4), dd/2] with the seed's Q = qconj(q)."""
    dd = np.array([0.0, -0.1, 0.2]) * DEG
    p = np.concatenate([[np.sqrt(1 - dd @ dd / 4)], dd / 2])
    q_new = sc.correct_alignment(Q_STR_A, dd)
    np.testing.assert_allclose(qconj(q_new), qmul(qconj(Q_STR_A), p), atol=1e-15)
    assert np.linalg.norm(q_new) == pytest.approx(1.0, abs=1e-15)


def test_corrected_quaternion_leaves_no_misalignment(catalogue):
    """Re-estimating with the corrected str_to_sat_qua gives ~0 (a wrong sign would give 2 delta)."""
    q_cmd, obs_a, obs_b = campaign(catalogue, Q_STR_A, SEED_MISALIGNMENT, n_attitudes=20, noise=0.0, bias=0.0)
    q_new = sc.correct_alignment(Q_STR_A, sc.estimate_misalignment(obs_a, obs_b).delta)
    true = sim.misaligned(Q_STR_A, SEED_MISALIGNMENT)
    angle = 2 * np.arcsin(min(1.0, np.linalg.norm(qmul(qconj(true), q_new)[1:])))
    assert angle < 0.001 * DEG


def test_correct_alignment_bad_inputs():
    with pytest.raises(AlgorithmInputError, match=r"q_old: expected a unit quaternion \(\|q\| = 1 within 1e-06\), got \|q\| = 2"):
        sc.correct_alignment([2.0, 0, 0, 0], np.zeros(3))
    with pytest.raises(AlgorithmInputError) as info:
        sc.correct_alignment([1.0, 0, 0, 0], [3.0, 0, 0])
    assert str(info.value) == ("delta: |delta| = 3 rad, the seed's small-angle correction needs |delta| < 2 rad "
                               "(a calibration is a fraction of a degree: check the units)")


def test_bad_commanded_quaternion_is_named(catalogue):
    with pytest.raises(AlgorithmInputError, match=r"q_cmd: expected a unit quaternion .* at index \(1,\)"):
        sc.cam_preprocessing([[1.0, 0, 0, 0], [0.5, 0.5, 0.5, 0.6]], Q_CAM, catalogue)


def test_sensor_with_too_few_tracked_stars_names_the_attitude(catalogue):
    q_cmd, obs_a, _ = campaign(catalogue, Q_STR_A, np.zeros(3), n_attitudes=3, noise=0.0, bias=0.0)
    u = sim.str_tracked_stars(q_cmd, Q_STR_A, catalogue)
    u[1, 2:] = 0.0
    m = sim.measure(q_cmd, Q_STR_A, u, 5, 0.0, 0.0)
    with pytest.raises(AlgorithmInputError) as info:
        sc.sensor_observations(q_cmd, Q_STR_A, u, m.xm, m.ym, sensor="STR A")
    assert str(info.value) == ("attitude 2 of 3: STR A tracked 2 star(s), at least 3 needed: repeat this "
                               "attitude or drop it from the evaluation")
