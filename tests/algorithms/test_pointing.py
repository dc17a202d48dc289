"""SA and HGA pointing at an attitude (algorithms/pointing.py)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.pointing import antenna_angles, body_direction, solar_array_angle, zone_margin

ARCSEC = math.radians(1 / 3600)
RNG = np.random.default_rng(7)


def _random_cases(n=200):
    quats = Rotation.random(n, random_state=11).as_quat()[:, [3, 0, 1, 2]]  # scipy is scalar last
    dirs = RNG.normal(size=(n, 3))
    return zip(quats, dirs / np.linalg.norm(dirs, axis=1, keepdims=True))


def test_body_direction_is_the_inverse_rotation():
    for q, u in _random_cases(50):
        expected = Rotation.from_quat(q[[1, 2, 3, 0]]).inv().apply(u)
        assert np.allclose(body_direction(q, u), expected, atol=1e-12)


def test_sa_angle_turns_the_normal_towards_the_sun():
    for q, sun in _random_cases():
        s = body_direction(q, sun)
        if math.hypot(s[0], s[2]) < 1e-3:
            continue
        result = solar_array_angle(q, sun)
        normal = np.array([math.cos(result.angle), 0.0, -math.sin(result.angle)])  # rotated +X about +Y
        assert math.acos(np.clip(normal @ s, -1, 1)) == pytest.approx(result.solar_aspect_angle, abs=ARCSEC)
        assert math.asin(abs(s[1])) == pytest.approx(result.solar_aspect_angle, abs=1e-12)


def test_sa_angle_canonical_cases():
    identity = np.array([1.0, 0.0, 0.0, 0.0])
    assert solar_array_angle(identity, [1, 0, 0]).angle == pytest.approx(0.0)
    assert solar_array_angle(identity, [0, 0, -1]).angle == pytest.approx(math.pi / 2)
    assert solar_array_angle(identity, [1, 0, 1]).solar_aspect_angle == pytest.approx(0.0)
    with pytest.raises(AlgorithmInputError) as info:
        solar_array_angle(identity, [0, 1, 0])
    assert str(info.value) == ("sun_direction: the Sun is along the SADM axis (S/C Y) at this attitude: "
                               "no SA angle faces it; choose another attitude")


def test_hga_angles_rebuild_the_earth_direction():
    for q, earth in _random_cases():
        a = antenna_angles(q, earth)
        rebuilt = np.array([math.cos(a.elevation) * math.cos(a.azimuth), math.cos(a.elevation) * math.sin(a.azimuth),
                            math.sin(a.elevation)])
        assert np.allclose(rebuilt, body_direction(q, earth), atol=1e-12)


def test_earth_in_the_xz_plane_gives_zero_azimuth():  # RO-MMT-TN-2180 §8.2.1
    a = antenna_angles([1.0, 0.0, 0.0, 0.0], [1.0, 0.0, -1.0])
    assert a.azimuth == pytest.approx(0.0) and a.elevation == pytest.approx(-math.pi / 4)


def test_zone_margin_wraps_and_signs():
    zone = [[math.radians(170), math.radians(190)]]
    inside = zone_margin(math.radians(-175), zone)
    assert inside.inside and inside.margin == pytest.approx(-math.radians(5))
    outside = zone_margin(math.radians(160), zone)
    assert not outside.inside and outside.margin == pytest.approx(math.radians(10))
    assert zone_margin(0.3, []).margin == math.inf
    with pytest.raises(AlgorithmInputError) as info:
        zone_margin(0.0, [[1.0, 0.5]])
    assert str(info.value) == "zones: each zone is [low, high] with low < high, got [[1.0, 0.5]]"


def test_bad_directions():
    with pytest.raises(AlgorithmInputError) as info:
        antenna_angles([1.0, 0, 0, 0], [0, 0, 0])
    assert str(info.value).startswith("earth_direction: the direction is the zero vector")
    with pytest.raises(AlgorithmInputError) as info:
        antenna_angles([1.0, 0, 0, 0], [1, 0])
    assert str(info.value) == "earth_direction: expected a finite 3-vector (J2000), got shape (2,)"
