"""Galileo FOC propellant: PVT method, book-keeping, manoeuvre calibration and off-modulation (Lopez Merida et al. §6-7).

Conventions
-----------
Units
    SI except where the seed writes its equations otherwise: tank pressures in bar (Eq. 8 divides
    by 10^5 to get Pa; the names say ``_bar``), temperatures in K, masses in kg, volumes in m^3,
    times in s, velocities in m/s.
Hydrazine properties (documented correlations, not from the seed)
    Density: linear in T through the values of Sutton & Biblarz, *Rocket Propulsion Elements*
    (7th ed., Table 7-1: specific gravity 1.011 at 288.15 K, 0.95 at 366.15 K),
    ``rho = 1011 - 0.782 (T - 288.15)`` kg/m^3; it gives 1007.1 kg/m^3 at 20 degC (published
    1.008 g/cm^3) and 1003.2 at 25 degC (1.0036), tested.
    Vapour pressure: Antoine equation of the NIST Chemistry WebBook (Scott et al., 1949, fitted
    on 288.8-343.5 K), ``log10(P/bar) = 5.01105 - 1724.782 / (T - 41.833)``; 0.0192 bar
    (14.4 mmHg) at 25 degC and 1.02 bar at the normal boiling point 386.7 K, tested.
    Both are used from the melting point (274.7 K) to 366 K.
Tank
    Volume 0.091815 m^3 at 1 bar (Lopez Merida et al. §6), growing linearly with pressure,
    ``V(P) = V_1bar (1 + k (P - 1 bar))``; the coefficient k is a spacecraft value (representative).
"""
from __future__ import annotations

import math
from functools import partial
from typing import NamedTuple

import numpy as np

from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.inputs import finite, finite_positive
from fcp.algorithms.ports import Port, declare

__all__ = [
    "R_HELIUM_J_KG_K", "TANK_VOLUME_1BAR_M3", "G0_M_S2", "hydrazine_density", "hydrazine_vapour_pressure_bar",
    "tank_volume", "pvt_propellant_mass", "pvt_helium_mass_sensitivity", "thruster_mass_flow",
    "book_keeping", "calibration_factor", "off_modulation_percent", "off_modulation_factor",
    "corrected_mass_flow", "manoeuvre_duration",
]

#: Helium gas constant (Lopez Merida et al. §6, Eq. 8).
R_HELIUM_J_KG_K = 2077.0
#: Galileo FOC tank volume at 1 bar (Lopez Merida et al. §6).
TANK_VOLUME_1BAR_M3 = 0.091815
#: Standard gravity (m/s^2), for specific impulses.
G0_M_S2 = 9.80665
_T_MELT_K = 274.7
_T_MAX_K = 366.15


# the wording propulsion gives the shared checks (tests/algorithms/test_propulsion.py)
_NOT_FINITE = "{name}: expected finite values, got NaN or infinity"
_finite = partial(finite, not_finite=_NOT_FINITE)
_positive = partial(finite_positive, not_finite=_NOT_FINITE, not_positive="{name}: expected positive values, got {bad:g}")
_non_negative = partial(finite_positive, allow_zero=True, not_finite=_NOT_FINITE,
                        not_positive="{name}: expected values >= 0, got {bad:g}")


def _out(value):
    return float(value) if np.ndim(value) == 0 else value


def _temperature(name: str, temperature_k) -> np.ndarray:
    t = _finite(name, temperature_k)
    bad = (t < _T_MELT_K) | (t > _T_MAX_K)
    if np.any(bad):
        raise AlgorithmInputError(
            f"{name}: expected liquid hydrazine temperatures in K within [{_T_MELT_K}, {_T_MAX_K}], got "
            f"{float(t[bad].flat[0]):g} K (is the temperature in degC? add 273.15)")
    return t


def hydrazine_density(temperature_k):
    """Liquid hydrazine density (kg/m^3) at ``temperature_k`` (K), Sutton & Biblarz Table 7-1, linear."""
    t = _temperature("temperature_k", temperature_k)
    return _out(1011.0 - 0.782 * (t - 288.15))


def hydrazine_vapour_pressure_bar(temperature_k):
    """Hydrazine vapour pressure (bar) at ``temperature_k`` (K): NIST WebBook Antoine coefficients."""
    t = _temperature("temperature_k", temperature_k)
    return _out(10.0 ** (5.01105 - 1724.782 / (t - 41.833)))


def tank_volume(pressure_bar, volume_1bar_m3=TANK_VOLUME_1BAR_M3, expansion_per_bar=0.0):
    """Tank volume (m^3) at ``pressure_bar``: ``V_1bar (1 + k (P - 1))`` (Lopez Merida et al. §6: 0.091815 m^3 at 1 bar)."""
    p = _positive("pressure_bar", pressure_bar)
    return _out(float(volume_1bar_m3) * (1.0 + float(expansion_per_bar) * (p - 1.0)))


def _pvt_inputs(pressure_bar, temperature_k, helium_mass_kg, helium_temperature_k):
    p = _finite("pressure_bar", pressure_bar)
    if np.any(p <= 0.0):
        raise AlgorithmInputError(
            f"pressure_bar: expected a positive absolute tank pressure in bar, got {float(p[p <= 0.0].flat[0]):g} "
            "(a gauge reading? a failed transducer?)")
    t = _temperature("temperature_k", temperature_k)
    th = t if helium_temperature_k is None else _positive("helium_temperature_k", helium_temperature_k)
    m_he = _positive("helium_mass_kg", helium_mass_kg)
    vap = hydrazine_vapour_pressure_bar(t)
    if np.any(p <= vap):
        raise AlgorithmInputError(
            f"pressure_bar: expected a tank pressure above the hydrazine vapour pressure "
            f"({float(np.max(vap)):.4f} bar at this temperature), got {float(np.min(p)):g} bar")
    return p, t, th, m_he, vap


@declare(
    summary="Hydrazine mass in the tank by the PVT method",
    reference="seed 004 §6, Eq. 8",
    inputs={"pressure_bar": Port("bar", (), "tank pressure (absolute)"), "temperature_k": Port("K", (), "tank temperature"),
            "helium_mass_kg": Port("kg", (), "pressurant mass"),
            "gas_volume_m3": Port("m^3", (), "gas generated by the diaphragm (0 early in the mission)"),
            "tank_expansion_per_bar": Port("1/bar", (), "relative tank volume growth per bar")},
    outputs={"mass": Port("kg", (), "propellant mass")},
)
def pvt_propellant_mass(pressure_bar, temperature_k, helium_mass_kg, helium_temperature_k=None, gas_volume_m3=0.0,
                        tank_volume_1bar_m3=TANK_VOLUME_1BAR_M3, tank_expansion_per_bar=0.0):
    """Hydrazine mass in the tank by the PVT method (Lopez Merida et al. §6, Eq. 8).

    ``m = rho_hyd(T) [V_tank(P) - m_He R_He T_hel / ((P - P_vap(T)) 10^5) - V_gas]``

    Parameters
    ----------
    pressure_bar : float or ndarray
        Tank pressure, bar (absolute).
    temperature_k : float or ndarray
        Tank (propellant) temperature, K.
    helium_mass_kg : float
        Pressurant mass (Lopez Merida et al. §6: 0.0898 kg initially used, 0.084366 kg recomputed).
    helium_temperature_k : float or ndarray, optional
        Helium temperature T_hel, K (default: the tank temperature).
    gas_volume_m3 : float
        Gas generated by the diaphragm, V_gas (negligible at the beginning of the mission).
    tank_volume_1bar_m3, tank_expansion_per_bar : float
        Tank volume at 1 bar and its relative growth per bar.

    Returns
    -------
    float or ndarray, kg
    """
    p, t, th, m_he, vap = _pvt_inputs(pressure_bar, temperature_k, helium_mass_kg, helium_temperature_k)
    v_gas = _non_negative("gas_volume_m3", gas_volume_m3)
    volume = tank_volume(p, tank_volume_1bar_m3, tank_expansion_per_bar)
    helium = m_he * R_HELIUM_J_KG_K * th / ((p - vap) * 1e5)
    liquid = volume - helium - v_gas
    if np.any(liquid <= 0.0):
        raise AlgorithmInputError(
            f"pressure_bar, helium_mass_kg: the helium alone would fill the tank ({float(np.max(helium)):.5f} m^3 "
            f"for a tank of {float(np.min(volume)):.5f} m^3): pressure too low for this helium mass, or the helium "
            "mass is wrong")
    return _out(hydrazine_density(t) * liquid)


def pvt_helium_mass_sensitivity(pressure_bar, temperature_k, helium_mass_kg=None, helium_temperature_k=None):
    """d m_hyd / d m_He (kg of propellant per kg of helium) of Eq. 8: ``-rho R_He T_hel / ((P - P_vap) 10^5)``.

    Grows as the pressure drops, i.e. as the propellant is consumed (Lopez Merida et al. §6): a fixed error on
    the initial pressurant mass weighs more and more on the PVT estimate.
    """
    p, t, th, _, vap = _pvt_inputs(pressure_bar, temperature_k, 1.0 if helium_mass_kg is None else helium_mass_kg,
                                   helium_temperature_k)
    return _out(-hydrazine_density(t) * R_HELIUM_J_KG_K * th / ((p - vap) * 1e5))


def thruster_mass_flow(pressure_bar, mass_flow_ref_kg_s, pressure_ref_bar, exponent=0.5):
    """Thruster model mass flow (kg/s) in blow-down: ``m_dot_ref (P / P_ref)^exponent``.

    The exponent 0.5 is the injector-orifice law (flow ~ sqrt(pressure drop)); the flight model is
    the manufacturer's performance table (Lopez Merida et al. §7.3), which this power law stands in for.
    """
    p = _positive("pressure_bar", pressure_bar)
    ref = _positive("mass_flow_ref_kg_s", mass_flow_ref_kg_s)
    p_ref = float(_positive("pressure_ref_bar", pressure_ref_bar))
    return _out(ref * (p / p_ref) ** float(exponent))


class BookKeeping(NamedTuple):
    """Propellant book-keeping from thruster on-times (Lopez Merida et al. §3, §6).

    Attributes
    ----------
    consumed : ndarray, shape (N,), kg
        Propellant used by each actuation.
    masses : ndarray, shape (N,), kg
        Propellant mass after each actuation.
    total_consumed : float, kg
    """

    consumed: np.ndarray
    masses: np.ndarray
    total_consumed: float


def book_keeping(initial_mass_kg, on_times_s, pressures_bar, mass_flow_ref_kg_s, pressure_ref_bar, exponent=0.5) -> BookKeeping:
    """Propellant consumption from the thruster on-times and the tank pressure of each actuation.

    Parameters
    ----------
    initial_mass_kg : float
        Propellant mass before the first actuation.
    on_times_s : ndarray, shape (N, n) or (N,)
        Total on-time of each of the n thrusters in each of the N actuations (or the sum).
    pressures_bar : ndarray, shape (N,)
        Tank pressure during each actuation (the thruster model's input).
    mass_flow_ref_kg_s, pressure_ref_bar, exponent
        The thruster model of :func:`thruster_mass_flow` (one thruster).
    """
    m0 = float(_positive("initial_mass_kg", initial_mass_kg))
    on = _non_negative("on_times_s", on_times_s)
    if on.ndim == 1:
        on = on[:, None]
    if on.ndim != 2 or on.shape[0] == 0:
        raise AlgorithmInputError(f"on_times_s: expected shape (N, n_thrusters), got {np.shape(on_times_s)}")
    p = np.atleast_1d(_positive("pressures_bar", pressures_bar))
    if p.shape != (on.shape[0],):
        raise AlgorithmInputError(f"pressures_bar: expected one pressure per actuation ({on.shape[0]}), got shape {p.shape}")
    consumed = np.sum(on, axis=1) * np.asarray(thruster_mass_flow(p, mass_flow_ref_kg_s, pressure_ref_bar, exponent))
    masses = m0 - np.cumsum(consumed)
    if masses[-1] < 0.0:
        raise AlgorithmInputError(
            f"on_times_s: the actuations use {float(np.sum(consumed)):.3f} kg, more than the {m0:.3f} kg on board")
    return BookKeeping(consumed, masses, float(np.sum(consumed)))


@declare(
    summary="Calibration factor for the next manoeuvre: eta_i = (dV measured / dV expected) eta_(i-1)",
    reference="seed 004 §7.1, Eq. 9-10",
    inputs={"dv_measured": Port("m/s", (), "dV from the orbit determination"),
            "dv_expected": Port("m/s", (), "dV the manoeuvre was prepared for"),
            "previous": Port("1", (), "calibration factor used to prepare it")},
    outputs={"eta": Port("1", (), "calibration factor for the next manoeuvre")},
)
def calibration_factor(dv_measured, dv_expected, previous):
    """Manoeuvre calibration factor for the next manoeuvre (Lopez Merida et al. §7.1, Eq. 9-10).

    ``eta_last = dv_measured / dv_expected`` (Eq. 9) and ``eta_i = eta_last * eta_(i-1)`` (Eq. 10):
    the expected dV is the one the duration was computed for with ``previous`` applied to the
    thruster model, so the efficiency of the model is the product.

    Parameters
    ----------
    dv_measured : float, m/s
        dV from the orbit determination.
    dv_expected : float, m/s
        dV the manoeuvre was prepared for.
    previous : float
        Calibration factor used to prepare it (0.95 for the first FOC manoeuvres).

    Returns
    -------
    float
        The calibration factor for the next manoeuvre.
    """
    m = float(_finite("dv_measured", dv_measured))
    e = float(_finite("dv_expected", dv_expected))
    prev = float(_finite("previous", previous))
    if not e > 0.0:
        raise AlgorithmInputError(f"dv_expected: expected a positive dV in m/s, got {e:g}")
    if m < 0.0:
        raise AlgorithmInputError(f"dv_measured: expected a dV magnitude >= 0 in m/s, got {m:g}")
    if not 0.0 < prev <= 2.0:
        raise AlgorithmInputError(f"previous: expected a calibration factor in (0, 2], got {prev:g}")
    return m / e * prev


def _on_times(times_on, duration):
    d = float(_finite("duration", duration))
    if not d > 0.0:
        raise AlgorithmInputError(f"duration: expected a positive commanded manoeuvre duration in s, got {d:g}")
    on = _non_negative("time_on", times_on)
    if np.any(on > d * (1.0 + 1e-9)):
        raise AlgorithmInputError(
            f"time_on: expected on-times within the manoeuvre duration {d:g} s, got {float(np.max(on)):g} s "
            "(on-time counters of another manoeuvre, or the wrong duration?)")
    return on, d


def off_modulation_percent(time_on, duration):
    """Off-modulation of a thruster, % of the manoeuvre duration (Lopez Merida et al. §7.2, Eq. 11).

    ``(1 - time_on / duration) * 100``; ``time_on`` a float or one value per thruster (s).
    """
    on, d = _on_times(time_on, duration)
    return _out((1.0 - on / d) * 100.0)


def off_modulation_factor(times_on, duration):
    """Off-modulation factor C_off = sum(time_on_i) / (duration * n) (Lopez Merida et al. §7.3, Eq. 12).

    The seed writes n = 4, the four thrusters of a manoeuvre longer than 0.9 s; ``times_on`` has one
    on-time per thruster (s) and n is its length.
    """
    on, d = _on_times(times_on, duration)
    on = np.atleast_1d(on)
    if on.ndim != 1 or on.size == 0:
        raise AlgorithmInputError(f"times_on: expected one on-time per thruster, shape (n,), got {np.shape(times_on)}")
    return float(np.sum(on) / (d * on.size))


def corrected_mass_flow(mass_flow, c_off):
    """Mass flow corrected for the off-modulation, m_dot' = C_off * m_dot (Lopez Merida et al. §7.3, Eq. 13)."""
    flow = _non_negative("mass_flow", mass_flow)
    c = float(_finite("c_off", c_off))
    if not 0.0 < c <= 1.0:
        raise AlgorithmInputError(f"c_off: expected an off-modulation factor in (0, 1], got {c:g}")
    return _out(c * flow)


class ManoeuvrePlan(NamedTuple):
    """Commanded duration of a manoeuvre (Lopez Merida et al. §7).

    Attributes
    ----------
    duration : float, s
    thrusters : int
        1, or 4 when one thruster would need more than the single-thruster limit (0.9 s).
    propellant : float, kg
        Predicted consumption with the corrected mass flow.
    thrust : float, N
        Calibrated thrust of the thrusters together.
    mass_flow : float, kg/s
        Corrected mass flow of the thrusters together.
    """

    duration: float
    thrusters: int
    propellant: float
    thrust: float
    mass_flow: float


def _burn(dv, mass, thrust, flow):
    ratio = dv * flow / thrust
    return mass / flow * -math.expm1(-ratio)


_THRUSTER_MODEL = {
    "mass_flow_ref_kg_s": Port("kg/s", (), "thruster model mass flow at the reference pressure (one thruster)"),
    "pressure_ref_bar": Port("bar", (), "reference pressure of the thruster model"),
}


@declare(
    summary="Commanded duration for a dV with the calibration factor and the off-modulation-corrected mass flow",
    reference="seed 004 §7 (Eq. 10, 13)",
    inputs={"dv_target": Port("m/s", (), "dV to achieve"), "sc_mass_kg": Port("kg", (), "S/C mass before the burn"),
            "pressure_bar": Port("bar", (), "tank pressure before the burn"),
            "thrust_ref_n": Port("N", (), "thruster model thrust at the reference pressure (one thruster)"),
            **_THRUSTER_MODEL,
            "calibration": Port("1", (), "calibration factor eta applied to the thruster model"),
            "c_off": Port("1", (), "off-modulation factor C_off for the mass flow")},
    outputs={"duration": Port("s", (), "commanded duration"), "thrusters": Port("1", (), "thrusters used (1 or 4)"),
             "propellant": Port("kg", (), "predicted consumption"), "thrust": Port("N", (), "calibrated thrust, all thrusters"),
             "mass_flow": Port("kg/s", (), "corrected mass flow, all thrusters")},
)
def manoeuvre_duration(dv_target, sc_mass_kg, pressure_bar, thrust_ref_n, mass_flow_ref_kg_s, pressure_ref_bar,
                       calibration, c_off, thrust_exponent=1.0, flow_exponent=0.5, single_thruster_limit_s=0.9) -> ManoeuvrePlan:
    """Duration for a dV with the calibration factor and the off-modulation-corrected mass flow.

    Thrust ``eta * n * F_ref (P/P_ref)^a`` (the calibration applied to the thruster model, Lopez Merida et al.
    §7.1), mass flow ``C_off * n * m_dot_ref (P/P_ref)^b`` (Eq. 13); the rocket equation gives
    ``t = m0 / m_dot (1 - exp(-dV m_dot / F))``.  One thruster, unless it would fire longer than
    ``single_thruster_limit_s``, then four (Lopez Merida et al. §7.2).
    """
    dv = float(_finite("dv_target", dv_target))
    if not dv > 0.0:
        raise AlgorithmInputError(f"dv_target: expected a positive dV in m/s, got {dv:g}")
    mass = float(_positive("sc_mass_kg", sc_mass_kg))
    p = float(_positive("pressure_bar", pressure_bar))
    eta = float(_finite("calibration", calibration))
    if not 0.0 < eta <= 2.0:
        raise AlgorithmInputError(f"calibration: expected a calibration factor in (0, 2], got {eta:g}")
    scale = p / float(_positive("pressure_ref_bar", pressure_ref_bar))
    thrust1 = eta * float(_positive("thrust_ref_n", thrust_ref_n)) * scale ** float(thrust_exponent)
    flow1 = float(corrected_mass_flow(thruster_mass_flow(p, mass_flow_ref_kg_s, pressure_ref_bar, flow_exponent), c_off))
    for n in (1, 4):
        duration = _burn(dv, mass, n * thrust1, n * flow1)
        if n == 4 or duration <= single_thruster_limit_s:
            break
    return ManoeuvrePlan(duration, n, n * flow1 * duration, n * thrust1, n * flow1)


class OffModulation(NamedTuple):
    """Off-modulation of one manoeuvre (Lopez Merida et al. §7.2-7.3).

    Attributes
    ----------
    percent : ndarray, shape (n,), %
        Eq. 11 per thruster.
    mean_percent : float, %
    factor : float
        C_off (Eq. 12).
    """

    percent: np.ndarray
    mean_percent: float
    factor: float


@declare(
    summary="Off-modulation per thruster (Eq. 11) and factor C_off (Eq. 12)",
    reference="seed 004 §7.2-7.3",
    inputs={"times_on": Port("s", (None,), "on-time of each thruster in the manoeuvre"),
            "duration": Port("s", (), "commanded manoeuvre duration")},
    outputs={"percent": Port("1", (None,), "off-modulation per thruster, %"),
             "mean_percent": Port("1", (), "mean off-modulation, %"),
             "factor": Port("1", (), "C_off")},
)
def off_modulation(times_on, duration) -> OffModulation:
    """Eq. 11 per thruster and Eq. 12 together, from the thrusters' on-times (s) and the commanded duration (s)."""
    percent = np.atleast_1d(off_modulation_percent(times_on, duration))
    return OffModulation(percent, float(np.mean(percent)), off_modulation_factor(times_on, duration))


class PropellantHistory(NamedTuple):
    """Book-keeping and PVT propellant masses over a manoeuvre's TM (Lopez Merida et al. §6, Fig. 16-17).

    Attributes
    ----------
    times : ndarray, shape (N,), s
    book_keeping : ndarray, shape (N,), kg
        Mass before the manoeuvre minus the on-time counters times the thruster model mass flow.
    pvt : ndarray, shape (N,), kg
        Eq. 8 at each sample.
    bk_consumed, pvt_consumed : float, kg
        Consumption by each method (PVT: mean of the first and of the last ``settle`` samples, so
        that the pressure noise averages out).
    discrepancy : float
        (pvt_consumed - bk_consumed) / bk_consumed.
    """

    times: np.ndarray
    book_keeping: np.ndarray
    pvt: np.ndarray
    bk_consumed: float
    pvt_consumed: float
    discrepancy: float


@declare(
    summary="Book-keeping (on-time counters x model mass flow) against PVT over the manoeuvre TM",
    reference="seed 004 §6 (Fig. 16-17)",
    inputs={"pressures_bar": Port("bar", (None,), "tank pressure, regularly sampled"),
            "temperatures_k": Port("K", (None,), "tank temperature"),
            "on_time_counters_s": Port("s", (None, None), "accumulated on-time per thruster"),
            "mass_before_kg": Port("kg", (), "book-keeping propellant mass before the manoeuvre"),
            "helium_mass_kg": Port("kg", (), "pressurant mass of the PVT"), **_THRUSTER_MODEL,
            "tank_expansion_per_bar": Port("1/bar", (), "relative tank volume growth per bar"),
            "sample_period_s": Port("s", (), "TM sampling period")},
    outputs={"times": Port("s", (None,), "time from the first sample"),
             "book_keeping": Port("kg", (None,), "book-keeping mass"), "pvt": Port("kg", (None,), "PVT mass"),
             "bk_consumed": Port("kg", (), "consumption by book-keeping"),
             "pvt_consumed": Port("kg", (), "consumption by PVT"),
             "discrepancy": Port("1", (), "(PVT - BK) / BK consumption")},
)
def propellant_history(pressures_bar, temperatures_k, on_time_counters_s, mass_before_kg, helium_mass_kg,
                       mass_flow_ref_kg_s, pressure_ref_bar, flow_exponent=0.5, tank_expansion_per_bar=0.0,
                       settle=10, sample_period_s=1.0) -> PropellantHistory:
    """Book-keeping (thruster on-times x model mass flow at the tank pressure) against PVT over a TM window.

    ``pressures_bar``, ``temperatures_k`` shape (N,), ``on_time_counters_s`` shape (N, n): the
    accumulated on-time of each thruster at each sample, regularly sampled every
    ``sample_period_s`` (the output times count from the first sample).
    """
    p = _finite("pressures_bar", pressures_bar).reshape(-1)
    n = p.size
    if n < 2 * int(settle) + 1:
        raise AlgorithmInputError(
            f"pressures_bar: expected at least {2 * int(settle) + 1} TM samples over the manoeuvre, got {n} "
            "(record the tank TM from before the burn to after it)")
    t = np.arange(n) * float(sample_period_s)
    temp = _finite("temperatures_k", temperatures_k).reshape(-1)
    counters = np.asarray(_finite("on_time_counters_s", on_time_counters_s), dtype=float)
    if counters.ndim == 1:
        counters = counters[:, None]
    if p.size != n or temp.size != n or counters.shape[0] != n:
        raise AlgorithmInputError(
            f"pressures_bar, temperatures_k, on_time_counters_s: expected {n} samples each, got {p.size}, {temp.size}, {counters.shape[0]}")
    if np.any(np.diff(counters, axis=0) < -1e-9):
        raise AlgorithmInputError("on_time_counters_s: expected non-decreasing on-time counters (a counter reset within the window?)")
    flow = np.asarray(thruster_mass_flow(p, mass_flow_ref_kg_s, pressure_ref_bar, flow_exponent))
    # trapezoid on the on-time increments at the sample pressures
    increments = np.diff(counters, axis=0).sum(axis=1) * 0.5 * (flow[1:] + flow[:-1])
    bk = float(mass_before_kg) - np.concatenate([[0.0], np.cumsum(increments)])
    pvt = np.asarray(pvt_propellant_mass(p, temp, helium_mass_kg, tank_expansion_per_bar=tank_expansion_per_bar))
    k = int(settle)
    bk_used = float(bk[0] - bk[-1])
    pvt_used = float(np.mean(pvt[:k]) - np.mean(pvt[-k:]))
    if not bk_used > 0.0:
        raise AlgorithmInputError("on_time_counters_s: no thruster on-time in the window, nothing to compare")
    return PropellantHistory(t, bk, pvt, bk_used, pvt_used, (pvt_used - bk_used) / bk_used)


class ActuationBookKeeping(NamedTuple):
    """Book-keeping per autonomous actuation over a TM window (Lopez Merida et al. §3, Fig. 6-7).

    Attributes
    ----------
    times : ndarray, shape (K,), s
        Date of each actuation (the sample where the on-time counters stop increasing: the end
        of the Sun acquisition, as the seed dates its points), from the first sample.
    consumed : ndarray, shape (K,), kg
    masses : ndarray, shape (K,), kg
        Propellant after each actuation.
    total_consumed : float, kg
    """

    times: np.ndarray
    consumed: np.ndarray
    masses: np.ndarray
    total_consumed: float


@declare(
    summary="Book-keeping per autonomous actuation from the on-time counters",
    reference="seed 004 §3 (Fig. 6-7)",
    inputs={"on_time_counters_s": Port("s", (None, None), "accumulated on-time per thruster"),
            "pressures_bar": Port("bar", (None,), "tank pressure"),
            "mass_before_kg": Port("kg", (), "propellant mass at the window start"), **_THRUSTER_MODEL,
            "sample_period_s": Port("s", (), "TM sampling period")},
    outputs={"times": Port("s", (None,), "end of each actuation, from the window start"),
             "consumed": Port("kg", (None,), "propellant per actuation"),
             "masses": Port("kg", (None,), "propellant after each actuation"),
             "total_consumed": Port("kg", (), "propellant over the window")},
)
def actuation_book_keeping(on_time_counters_s, pressures_bar, mass_before_kg, mass_flow_ref_kg_s, pressure_ref_bar,
                           flow_exponent=0.5, sample_period_s=1.0) -> ActuationBookKeeping:
    """Split the on-time counter increments into actuations and book-keep each one.

    ``on_time_counters_s`` (N, n) accumulated on-times, ``pressures_bar`` (N,), regularly sampled
    every ``sample_period_s``; consecutive samples with increasing counters form one actuation.
    """
    counters = np.asarray(_finite("on_time_counters_s", on_time_counters_s), dtype=float)
    if counters.ndim == 1:
        counters = counters[:, None]
    p = _positive("pressures_bar", pressures_bar).reshape(-1)
    if counters.ndim != 2 or counters.shape[0] != p.size or p.size < 2:
        raise AlgorithmInputError(
            f"on_time_counters_s, pressures_bar: expected (N, n) and (N,) with N >= 2, got {counters.shape} and {p.shape}")
    steps = np.diff(counters, axis=0)
    if np.any(steps < -1e-9):
        raise AlgorithmInputError("on_time_counters_s: expected non-decreasing on-time counters (a counter reset within the window?)")
    on = steps.sum(axis=1)
    flow = np.asarray(thruster_mass_flow(p[1:], mass_flow_ref_kg_s, pressure_ref_bar, flow_exponent))
    used = on * flow
    active = on > 0.0
    ends = np.flatnonzero(active & ~np.append(active[1:], False))
    starts = np.flatnonzero(active & ~np.insert(active[:-1], 0, False))
    if ends.size == 0:
        raise AlgorithmInputError("on_time_counters_s: no thruster actuation in the window")
    consumed = np.array([used[a:b + 1].sum() for a, b in zip(starts, ends)])
    masses = float(mass_before_kg) - np.cumsum(consumed)
    return ActuationBookKeeping((ends + 1) * float(sample_period_s), consumed, masses, float(consumed.sum()))
