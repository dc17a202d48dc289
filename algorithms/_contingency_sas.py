"""The Sun acquisition sensor of the blinding contingency (Keil & Herfort §4.1, §5.3), part of
:mod:`fcp.algorithms.contingency` (conventions there; import from there): the Sun angle from two
opposite cell currents, exact or linear, and the Venus Express calibration per solar aspect angle.
"""
from __future__ import annotations

import math

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.inputs import finite
from fcp.algorithms.ports import Port, declare


#: Pyramid angle alpha of the SAS tetrahedron of Mars Express, Venus Express and Rosetta (§4.1).
SAS_PYRAMID_ANGLE = math.radians(22.0)


# ------------------------------------------------------------------------ §4.1 and §5.3: Sun acquisition sensor

def sas_normalised_difference(v1, v2) -> np.ndarray:
    """Eq. 4: ``V_n = (V1 - V2) / (V1 + V2)`` of the currents of two opposite cells."""
    v1 = finite("v1", v1)
    v2 = finite("v2", v2)
    total = v1 + v2
    if np.any(total <= 0.0) or np.any(v1 < 0.0) or np.any(v2 < 0.0):
        raise AlgorithmInputError("v1, v2: expected non-negative cell currents with a positive sum (the Sun on the SAS), "
                                  f"got v1={np.ravel(v1)[:3].tolist()}, v2={np.ravel(v2)[:3].tolist()}")
    return (v1 - v2) / total


@declare(
    summary="SAS Sun angle from two opposite cell currents: exact Lambert inversion atan(V_n tan alpha), or linear",
    reference="seed 003 §4.1, Eq. 3-4",
    inputs={"v1": Port("A", (), "current of the cell facing +x (or +y)"),
            "v2": Port("A", (), "current of the opposite cell"),
            "pyramid_angle": Port("rad", (), "pyramid angle alpha (22 deg)"),
            "method": Port("1", (), "'exact' or 'linear'", kind="string")},
    outputs={"theta": Port("rad", (), "Sun angle in the SAS x/z (y/z) plane from z, |theta| <= alpha")},
)
def sas_sun_angle(v1, v2, pyramid_angle=SAS_PYRAMID_ANGLE, method="exact"):
    """Sun angle theta (rad) in the SAS x/z (or y/z) plane from two opposite cell currents (§4.1).

    Geometry (Fig. 5): the cells' normals make the pyramid angle alpha with the zenith z's
    perpendicular plane, ``n_1,2 = (+-cos alpha, 0, sin alpha)``.  Under Lambert's law
    ``V_i ~ s . n_i``, so ``V_n = tan(theta) / tan(alpha)`` whatever the out-of-plane angle and the
    distance to the Sun, and the exact inversion is ``theta = atan(V_n tan alpha)``; its Taylor
    expansion at ``V_n = 0`` is ``theta = tan(alpha) V_n`` (``method="linear"``), the seed's
    coefficient.  Cell 2 is lit only while ``theta < alpha`` (``s . n_2 = sin(alpha - theta)``), hence
    the validity range Eq. 3, ``|theta| <= alpha``, i.e. ``|V_n| < 1``: at the border one cell gives
    no current and the angle is unknown beyond it.

    Parameters
    ----------
    v1, v2 : float or array_like
        Currents of the cells facing +x and -x (any unit, same for both).
    pyramid_angle : float, rad
        alpha (22 deg for Mars Express, Venus Express and Rosetta).
    method : "exact" or "linear"
    """
    alpha = float(finite("pyramid_angle", pyramid_angle, ()))
    if not 0.0 < alpha < math.pi / 2:
        raise AlgorithmInputError(f"pyramid_angle: expected 0 < alpha < 90 deg, got {math.degrees(alpha):.3f} deg")
    if method not in ("exact", "linear"):
        raise AlgorithmInputError(f"method: expected 'exact' or 'linear', got {method!r}")
    vn = sas_normalised_difference(v1, v2)
    outside = np.abs(vn) >= 1.0 - 1e-9
    if np.any(outside):
        vmin = np.ravel(np.minimum(np.asarray(v1, float), np.asarray(v2, float)))[np.ravel(outside)][0]
        raise AlgorithmInputError(
            f"SAS: Sun outside the validity range |theta| <= alpha = {math.degrees(alpha):.1f} deg (Eq. 3): one cell current "
            f"is {vmin:g} (unlit), V_n = {np.ravel(vn)[np.ravel(outside)][0]:+.4f}; use the other angle of the SAS or "
            "slew the Sun towards its zenith")
    theta = np.arctan(vn * math.tan(alpha)) if method == "exact" else vn * math.tan(alpha)
    return float(theta) if np.ndim(theta) == 0 else theta


@declare(
    summary="Venus Express SAS calibration: theta = c0 + c1 V_n fitted per solar aspect angle",
    reference="seed 003 §5.3",
    inputs={"aspect_angles": Port("rad", (None,), "solar aspect angle of the S/C x axis per sample"),
            "v_n": Port("1", (None,), "normalised current difference per sample"),
            "theta": Port("rad", (None,), "true angle per sample (STR attitude)")},
    outputs={"table": Port("rad", (None, 3), "aspect angle, c0, c1 per calibrated aspect angle")},
)
def sas_calibration(aspect_angles, v_n, theta):
    """Venus Express style SAS calibration (§5.3): ``theta = c0 + c1 V_n`` fitted per solar aspect.

    The antisymmetry of theta(V_n) is dropped: a constant and a linear coefficient per aspect angle
    absorb the SAS misalignment and the cell dispersion.  ``aspect_angles`` (n,) rad (the solar
    aspect angle of the S/C x axis at each sample; samples of one aspect share the same value),
    ``v_n`` (n,) normalised differences, ``theta`` (n,) rad true angles (from the STR attitude).
    Returns (m, 3): aspect angle, c0 (rad), c1 (rad) per distinct aspect angle, ascending.
    """
    asp = finite("aspect_angles", aspect_angles, (None,))
    vn = finite("v_n", v_n, (asp.size,))
    th = finite("theta", theta, (asp.size,))
    keys = np.unique(np.round(asp, 9))
    rows = []
    for k in keys:
        m = np.abs(asp - k) < 1e-8
        if m.sum() < 3 or np.ptp(vn[m]) < 1e-6:
            raise AlgorithmInputError(f"aspect angle {math.degrees(k):.2f} deg: expected at least 3 samples spanning V_n, "
                                      f"got {int(m.sum())} (elongate the Sun along the calibrated axis)")
        c1, c0 = np.polyfit(vn[m], th[m], 1)
        rows.append((k, c0, c1))
    return np.array(rows)


@declare(
    summary="SAS angle from the per-aspect calibration, coefficients interpolated in the aspect angle",
    reference="seed 003 §5.3",
    inputs={"v1": Port("A", (), "current of the cell facing +y"), "v2": Port("A", (), "current of the opposite cell"),
            "aspect_angle": Port("rad", (), "current solar aspect angle"),
            "table": Port("rad", (None, 3), "contingency.sas_calibration table")},
    outputs={"theta": Port("rad", (), "calibrated Sun angle")},
)
def sas_calibrated_angle(v1, v2, aspect_angle, table) -> float:
    """theta (rad) from the calibration ``table`` of :func:`sas_calibration`, its coefficients
    interpolated linearly in the solar aspect angle (rad) within the calibrated range."""
    t = finite("table", table, (None, 3))
    a = float(finite("aspect_angle", aspect_angle, ()))
    if not t[0, 0] - 1e-9 <= a <= t[-1, 0] + 1e-9:
        raise AlgorithmInputError(f"aspect_angle: {math.degrees(a):.2f} deg outside the calibrated range "
                                  f"{math.degrees(t[0, 0]):.1f} to {math.degrees(t[-1, 0]):.1f} deg")
    vn = float(sas_normalised_difference(v1, v2))
    return float(np.interp(a, t[:, 0], t[:, 1]) + np.interp(a, t[:, 0], t[:, 2]) * vn)
