"""algorithms/guidance.py: reference attitude (RO-MMT-TN-2180 §3.3.3.1), guiding-option restrictions
(§3.2), SHM minimum Earth distance (§2), SpM entry attitude (§8)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fcp.algorithms import guidance
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.quaternion import mat2qua, to_matrix

RNG = np.random.default_rng(9)
Z_ECL = np.array([0.0, -0.3977771559, 0.9174820621])  # ecliptic North in J2000 (obliquity 23.44 deg)


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def _random_geometry():
    return _unit(RNG.normal(size=3)) * 1.2e8, _unit(RNG.normal(size=3)) * 2.5e8


@pytest.mark.parametrize("x_option", ["Earth", "Sun"])
@pytest.mark.parametrize("y_option", ["ecliptic", "SSCE"])
@pytest.mark.parametrize("north", [True, False])
def test_pointed_axis_on_target_and_y_perpendicular_to_the_chosen_plane(x_option, y_option, north):
    for _ in range(20):
        earth, sun = _random_geometry()
        q = guidance.reference_attitude([1, 0, 0], x_option, y_option, north, earth, sun, Z_ECL)
        m = to_matrix(q)
        target = -_unit(earth) if x_option == "Earth" else -_unit(sun)
        assert np.allclose(m[:, 0], target, atol=1e-12)
        normal = Z_ECL if y_option == "ecliptic" else np.cross(_unit(earth), _unit(sun))
        y_axis = m[:, 1]
        # Y in the plane (target, normal), perpendicular to the target: the normal's projection
        assert abs(float(np.dot(y_axis, np.cross(target, normal)))) < 1e-12
        assert (float(np.dot(y_axis, normal)) > 0) == north  # North: the positive side of the normal
        if y_option == "SSCE":
            # Y perpendicular to the SSCE plane: both Earth and Sun in the S/C XZ plane
            assert abs(float(np.dot(y_axis, earth))) < 1e-4 and abs(float(np.dot(y_axis, sun))) < 1e-4


def test_y_is_the_ecliptic_normal_when_the_target_is_in_the_ecliptic():
    in_ecliptic = _unit(np.cross(Z_ECL, [1.0, 0.2, 0.1]))
    q = guidance.reference_attitude([1, 0, 0], "Sun", "ecliptic", True, [1, 2, 3], -in_ecliptic, Z_ECL)
    assert np.allclose(to_matrix(q)[:, 1], Z_ECL, atol=1e-9)


def test_result_is_mat2qua_of_the_axes():
    earth, sun = _random_geometry()
    q = guidance.reference_attitude([1, 0, 0], "Earth", "SSCE", True, earth, sun, Z_ECL)
    assert np.array_equal(q, mat2qua(to_matrix(q))) or np.allclose(q, mat2qua(to_matrix(q)), atol=1e-15)


@pytest.mark.parametrize("misalignment_deg", [0.2, 1.0, 3.0])
def test_misaligned_axis_is_pointed_to_first_order(misalignment_deg):
    """Steps 4-5 put a misaligned pointed axis on the target within second order, as on board."""
    a = math.radians(misalignment_deg)
    for _ in range(10):
        earth, sun = _random_geometry()
        direction = RNG.uniform(0, 2 * math.pi)
        p = _unit([1.0, a * math.cos(direction), a * math.sin(direction)])
        q = guidance.reference_attitude(p, "Earth", "ecliptic", True, earth, sun, Z_ECL)
        error = math.acos(min(1.0, float(np.dot(to_matrix(q) @ p, -_unit(earth)))))
        nominal = guidance.reference_attitude([1, 0, 0], "Earth", "ecliptic", True, earth, sun, Z_ECL)
        uncorrected = math.acos(min(1.0, float(np.dot(to_matrix(nominal) @ p, -_unit(earth)))))
        assert error <= a * a  # second order in the misalignment ...
        assert error < 0.05 * uncorrected  # ... while the uncorrected attitude is off by a itself


def test_z_pointed_axis_exact():
    earth, sun = _random_geometry()
    q = guidance.reference_attitude([0, 0, 1], "Sun", "SSCE", False, earth, sun, Z_ECL)
    assert np.allclose(to_matrix(q)[:, 2], -_unit(sun), atol=1e-12)


def test_parallel_earth_and_sun_is_an_error_naming_the_date():
    with pytest.raises(AlgorithmInputError) as error:
        guidance.reference_attitude([1, 0, 0], "Earth", "SSCE", True, [1e8, 0, 0], [2e8, 0, 0], Z_ECL,
                                    date="2005-03-04T22:00:00Z")
    assert str(error.value) == (
        "earth_to_sc, sun_to_sc: the Earth and Sun directions are parallel (Sun-S/C-Earth angle 0 or 180 deg) at "
        "2005-03-04T22:00:00Z (|cross product| = 0 < 1e-06): no plane is defined; choose the other option")


def test_pointed_axis_along_the_ecliptic_normal_is_an_error():
    with pytest.raises(AlgorithmInputError, match=r"^ecliptic_normal: the Sun direction is parallel to the "
                       r"ecliptic normal \(pointed axis along the ecliptic pole\) at 2010-01-01T00:00:00Z"):
        guidance.reference_attitude([1, 0, 0], "Sun", "ecliptic", True, [1, 0, 0], -Z_ECL * 3, Z_ECL,
                                    date="2010-01-01T00:00:00Z")


def test_unknown_option_and_large_misalignment_messages():
    with pytest.raises(AlgorithmInputError, match=r"^x_axis_option: expected one of 'Earth', 'Sun', got 'Moon'$"):
        guidance.reference_attitude([1, 0, 0], "Moon", "SSCE", True, [1, 0, 0], [0, 1, 0], Z_ECL)
    with pytest.raises(AlgorithmInputError, match=r"too large for the first-order correction"):
        guidance.reference_attitude([1, 0.5, 0], "Earth", "SSCE", True, [1, 0, 0], [0, 1, 0], Z_ECL)


# ---------------------------------------------------------------- §3.2

def _sun_out_of_plane(beta, theta, normal=np.array([0.0, 0.0, 1.0])):
    """Earth at latitude beta from the S/C, Sun theta out of the resulting S/C XZ plane."""
    to_earth = np.array([math.cos(beta), 0.0, math.sin(beta)])
    y_axis = np.array([-math.sin(beta), 0.0, math.cos(beta)])
    to_sun = math.cos(theta) * np.array([0.0, 1.0, 0.0]) + math.sin(theta) * y_axis
    return -to_earth, -to_sun, normal


@pytest.mark.parametrize("theta_deg, allowed", [(4.9, True), (5.1, False), (11.0, False)])
def test_earth_ecliptic_forbidden_beyond_5_deg_with_10_deg_hard_margin(theta_deg, allowed):
    e, s, n = _sun_out_of_plane(math.radians(20.0), math.radians(theta_deg))
    r = guidance.guiding_option_restrictions(e * 1e8, s, n, date="2006-01-01T00:00:00Z")
    option = r.option("Earth", "ecliptic")
    assert option.allowed is allowed
    (xz,) = option.restrictions
    assert math.isclose(math.degrees(xz.value), theta_deg, abs_tol=1e-9)
    assert math.isclose(math.degrees(xz.margin), 5.0 - theta_deg, abs_tol=1e-9)
    assert math.isclose(math.degrees(xz.hard_margin), 10.0 - theta_deg, abs_tol=1e-9)
    assert r.option("Sun", "ecliptic").allowed and r.option("Sun", "ecliptic").restrictions == ()
    if not allowed:
        assert option.reason.startswith(f"Sun {theta_deg:.3f} deg out of the S/C XZ plane (above 5 deg")


@pytest.mark.parametrize("angle_deg, allowed", [(1.9, False), (2.1, True), (178.1, False), (90.0, True)])
def test_ssce_forbidden_below_2_deg(angle_deg, allowed):
    a = math.radians(angle_deg)
    earth = np.array([1.0, 0.0, 0.0]) * 1e8
    sun = np.array([math.cos(a), math.sin(a), 0.0])
    r = guidance.guiding_option_restrictions(earth, sun, Z_ECL)
    assert math.isclose(math.degrees(r.ssce_angle), angle_deg, abs_tol=1e-9)
    for x in ("Earth", "Sun"):
        assert r.option(x, "SSCE").allowed is allowed
        assert math.isclose(math.degrees(r.option(x, "SSCE").margin), min(angle_deg, 180 - angle_deg) - 2.0,
                            abs_tol=1e-9)


@pytest.mark.parametrize("distance_km, allowed", [(39_000.0, False), (41_000.0, True)])
def test_ssce_forbidden_below_40000_km(distance_km, allowed):
    r = guidance.guiding_option_restrictions([0.0, distance_km, 0.0], [1.0, 0.0, 0.0], Z_ECL)
    option = r.option("Earth", "SSCE")
    assert option.allowed is allowed
    distance = next(x for x in option.restrictions if x.name == "earth_distance")
    assert distance.limit == 40_000.0 and distance.margin == distance_km - 40_000.0
    row = next(x for x in r.table() if x["x_axis_option"] == "Earth" and x["y_axis_option"] == "SSCE")
    assert row["earth_distance_margin_km"] == distance_km - 40_000.0


# ---------------------------------------------------------------- §2

def test_shm_threshold_is_the_farthest_violating_distance():
    # an arc leaving the Earth: the Earth's latitude seen from the S/C shrinks as the distance grows
    distance_au = np.linspace(0.05, 1.5, 60)
    theta = np.radians(12.0) * 0.3 / (distance_au + 0.3) + np.radians(1.0) * np.sin(np.arange(60))
    earth = np.empty((60, 3))
    sun = np.empty((60, 3))
    for k in range(60):
        e, s, _ = _sun_out_of_plane(math.radians(15.0), theta[k])
        earth[k], sun[k] = e * distance_au[k] * guidance.AU_KM, s
    result = guidance.shm_min_earth_distance(earth, sun, [0.0, 0.0, 1.0])
    assert np.allclose(result.sun_out_of_xz, theta, atol=1e-12)
    expected = distance_au[theta > math.radians(5.0)].max()
    assert math.isclose(result.threshold_au, expected, rel_tol=1e-12)
    assert result.worst_beyond_threshold <= math.radians(5.0)
    assert result.covered_by_default is bool(expected <= 0.9)


def test_shm_default_of_the_seed_arcs_is_0_9_au():
    # §2.2.2: Earth to Mars 0.29 AU, Mars to Earth 0.14 AU, Earth to DSH entry 0.8 AU -> 0.9 AU
    assert guidance.shm_default_threshold([0.29, 0.14, 0.8]) == pytest.approx(guidance.SHM_DEFAULT_MIN_EARTH_DISTANCE_AU)


def test_shm_no_violation_gives_zero():
    e, s, n = _sun_out_of_plane(0.0, math.radians(1.0))
    result = guidance.shm_min_earth_distance(np.tile(e * 1e8, (3, 1)), np.tile(s, (3, 1)), n)
    assert result.threshold_km == 0.0 and result.limiting_index == -1


def test_shm_degenerate_date_is_named():
    earth = np.array([[1e8, 0, 0], [0, 0, -1e8]])
    with pytest.raises(AlgorithmInputError, match=r"at 2009-11-14T00:00:00Z"):
        guidance.shm_min_earth_distance(earth, [[0, 1, 0], [0, 1, 0]], [0, 0, 1],
                                        dates=["2009-11-13T00:00:00Z", "2009-11-14T00:00:00Z"])


# ---------------------------------------------------------------- §8

def test_spm_entry_attitude_spin_axis_and_earth_in_xz():
    for _ in range(20):
        spin, earth = _unit(RNG.normal(size=3)), _unit(RNG.normal(size=3))
        axis = _unit([1.0, RNG.normal() * 0.01, RNG.normal() * 0.01])
        m = to_matrix(guidance.spm_entry_attitude(axis, spin, earth))
        assert math.acos(min(1.0, float(np.dot(m @ axis, spin)))) <= float(axis[1] ** 2 + axis[2] ** 2)
        nominal = to_matrix(guidance.spm_entry_attitude([1, 0, 0], spin, earth))
        assert np.allclose(nominal[:, 0], spin, atol=1e-12)
        assert abs(float((nominal.T @ earth)[1])) < 1e-12  # Earth in the S/C XZ plane: HGA azimuth 0 or 180


def test_spm_earth_along_the_spin_is_an_error():
    with pytest.raises(AlgorithmInputError, match=r"^sc_to_earth, spin_direction: the Earth direction is parallel to the spin direction at 2011-06-08T00:00:00Z"):
        guidance.spm_entry_attitude([1, 0, 0], [0, 0, 1], [0, 0, 2], date="2011-06-08T00:00:00Z")


def test_segment_tables_still_importable_from_guidance():
    from fcp.algorithms import guidance_segments

    assert guidance.guidance_segments is guidance_segments.guidance_segments
    assert guidance.GuidanceSegments is guidance_segments.GuidanceSegments


def test_max_inertia_axis_is_the_largest_eigenvector():
    inertia = np.array([[17425.3, 29.9, 171.8], [29.9, 1705.2, -1.8], [171.8, -1.8, 17451.7]])  # RO-MMT-TN-2180 §13.4.2
    axis = guidance.max_inertia_axis(inertia)
    assert axis[0] > 0 and math.isclose(float(np.linalg.norm(axis)), 1.0)
    assert np.allclose(inertia @ axis, float(axis @ inertia @ axis) * axis, rtol=1e-12)
    assert float(axis @ inertia @ axis) == pytest.approx(np.linalg.eigvalsh(inertia).max())
    with pytest.raises(AlgorithmInputError, match=r"the axis of maximum inertia is not defined"):
        guidance.max_inertia_axis(np.diag([1.0, 2.0, 2.0]))


def test_reference_attitude_against_scipy_align_vectors():
    """Independent authority: scipy's Rotation.align_vectors taking body X, Y to the target and the
    ecliptic normal's projection (or E x S) gives the same matrix as the on-board formula."""
    from scipy.spatial.transform import Rotation

    for _ in range(20):
        earth, sun = _random_geometry()
        for y_option in ("ecliptic", "SSCE"):
            u = -_unit(earth)
            y = Z_ECL - u * float(u @ Z_ECL) if y_option == "ecliptic" else np.cross(_unit(earth), _unit(sun))
            rotation, _ = Rotation.align_vectors([u, _unit(y)], [[1.0, 0, 0], [0, 1.0, 0]], weights=[np.inf, 1.0])
            q = guidance.reference_attitude([1, 0, 0], "Earth", y_option, True, earth, sun, Z_ECL)
            assert np.allclose(to_matrix(q), rotation.as_matrix(), atol=1e-9)
