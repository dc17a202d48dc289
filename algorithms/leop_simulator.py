"""Simulated Galileo FOC TM for the dry runs of the Lopez Merida et al. procedures (truth -> TM).

Each simulator returns a dict of channels (``obt`` plus named arrays), as the engine's simulation
section maps them onto mnemonics.  The models are those of the algorithms they feed, run forward.
"""
from __future__ import annotations

import numpy as np

from fcp.algorithms.deployment import INERTIA_PORTS
from fcp.algorithms import propulsion as pr
from fcp.algorithms.errors import AlgorithmInputError
from fcp.algorithms.ports import GYRO_CHANNELS, OBT_CHANNEL, Port, channel, simulator


_PROPELLANT = {"propellant_mass_kg": Port("kg", (), "true propellant mass before"),
               "helium_mass_kg": Port("kg", (), "true pressurant mass")}
_PROPULSION_TM = {**OBT_CHANNEL, "tank_pressure": channel("bar", "tank pressure"),
                  "tank_temperature": channel("K", "tank temperature"),
                  **{f"thr_on_{i}": channel("s", f"accumulated on-time of thruster {i}") for i in range(1, 5)},
                  "ocm_status": channel("1", "OCM status: IDLE, FIRING", "string")}


@simulator(
    summary="TM of a four-thruster manoeuvre in blow-down: tank pressure/temperature, on-time counters, OCM status",
    reference="seed 004 §6-7",
    inputs={"duration": Port("s", (), "burn duration"), **_PROPELLANT,
            "off_modulation": Port("1", (4,), "true off-modulation fraction per thruster"),
            "t_start": Port("s", (), "OBT of the burn start", kind="time"),
            "seed": Port("1", (), "random seed of the pressure noise")},
    channels=_PROPULSION_TM,
)
def simulate_manoeuvre_tm(duration, propellant_mass_kg, helium_mass_kg, off_modulation, temperature_k=293.15,
                          mass_flow_ref_kg_s=0.45e-3, pressure_ref_bar=22.0, flow_exponent=0.5, t_start=10_000.0,
                          margin=60.0, pressure_noise_bar=0.002, seed=1) -> dict:
    """TM of a four-thruster orbit control manoeuvre in blow-down (Lopez Merida et al. §6-7).

    The true propellant ``propellant_mass_kg`` and pressurant ``helium_mass_kg`` set the tank
    pressure through Eq. 8 inverted; thruster i fires ``1 - off_modulation[i]`` of the time, its
    accumulated on-time counter growing accordingly; 1 Hz from ``t_start - margin`` to the end of
    the burn plus ``margin``.  Channels: obt, tank_pressure (bar), tank_temperature (K),
    thr_on_1..4 (s), ocm_status (IDLE, FIRING).
    """
    f = np.asarray(off_modulation, dtype=float)
    if f.shape != (4,) or np.any((f < 0) | (f >= 1)):
        raise AlgorithmInputError(f"off_modulation: expected 4 fractions in [0, 1), got {off_modulation!r}")
    if not duration >= 0:
        raise AlgorithmInputError(f"duration: expected a burn duration >= 0, got {duration}")
    rng = np.random.default_rng(int(seed))
    obt = np.arange(t_start - margin, t_start + duration + margin + 0.5, 1.0)
    rho = pr.hydrazine_density(temperature_k)
    vap = pr.hydrazine_vapour_pressure_bar(temperature_k)
    firing = (obt >= t_start) & (obt < t_start + duration)
    counters = np.clip(obt - t_start, 0.0, duration)[:, None] * (1.0 - f)[None, :]
    mass = np.empty(obt.size)
    pressure = np.empty(obt.size)
    m = float(propellant_mass_kg)
    for k in range(obt.size):
        if k:
            on = float(np.sum(counters[k] - counters[k - 1]))
            m -= on * pr.thruster_mass_flow(pressure[k - 1], mass_flow_ref_kg_s, pressure_ref_bar, flow_exponent)
        gas = pr.TANK_VOLUME_1BAR_M3 - m / rho
        if gas <= 0:
            raise AlgorithmInputError("propellant_mass_kg: more propellant than the tank holds")
        mass[k] = m
        pressure[k] = vap + helium_mass_kg * pr.R_HELIUM_J_KG_K * temperature_k / (gas * 1e5)
    channels = {
        "obt": obt,
        "tank_pressure": pressure + rng.normal(0.0, pressure_noise_bar, obt.size),
        "tank_temperature": np.full(obt.size, float(temperature_k)),
        **{f"thr_on_{i + 1}": counters[:, i].copy() for i in range(4)},
        "ocm_status": np.where(firing, "FIRING", "IDLE"),
    }
    return channels


@simulator(
    summary="TM of the propulsion system at rest (before a manoeuvre): tank pressure/temperature, counters",
    reference="seed 004 §6-7",
    inputs={**_PROPELLANT, "t_start": Port("s", (), "OBT of the burn start", kind="time"),
            "seed": Port("1", (), "random seed of the pressure noise")},
    channels=_PROPULSION_TM,
)
def simulate_tank_tm(propellant_mass_kg, helium_mass_kg, t_start=10_000.0, seed=1, **kwargs) -> dict:
    """The propulsion TM at rest up to ``t_start`` (no burn): what the preparation of a manoeuvre reads."""
    tm = simulate_manoeuvre_tm(0.0, propellant_mass_kg, helium_mass_kg, [0.0] * 4, t_start=t_start, seed=seed, **kwargs)
    keep = tm["obt"] < t_start
    return {k: v[keep] for k, v in tm.items()}


@simulator(
    summary="Gyro TM through a solar array deployment (torque-free, inertia ramps), one wing possibly stowed",
    reference="seed 004 §2",
    inputs={"rate_initial": Port("rad/s", (3,), "body rate at the start"), **INERTIA_PORTS,
            "t_first": Port("s", (), "start of the first wing's deployment, from the TM start"),
            "t_second": Port("s", (), "start of the second wing's (negative: it stays stowed)"),
            "t_start": Port("s", (), "OBT of the first sample", kind="time"),
            "seed": Port("1", (), "random seed of the gyro noise")},
    channels={**OBT_CHANNEL, **GYRO_CHANNELS},
)
def simulate_deployment_tm(rate_initial, inertia_stowed, inertia_one_wing, inertia_deployed, t_first=200.0,
                           t_second=-1.0, deploy_duration=60.0, duration=900.0, rate_hz=2.0, noise=2e-4,
                           t_start=1000.0, seed=1) -> dict:
    """Gyro TM through a solar array deployment, torque-free (Lopez Merida et al. §2).

    The body-frame angular momentum obeys ``dL/dt = -w x L`` with ``w = I(t)^-1 L``; I(t) goes
    linearly from the stowed to the one-wing inertia over ``deploy_duration`` from ``t_first``
    (s after the start), then to the deployed one from ``t_second`` (``t_second < 0``: the second
    wing stays stowed, as on S/C 261 and 262 in LEOP).  Gyro noise ``noise`` rad/s (1 sigma).
    Channels: obt, rate_x, rate_y, rate_z (rad/s).
    """
    from scipy.integrate import solve_ivp

    mats = [np.asarray(m, dtype=float) for m in (inertia_stowed, inertia_one_wing, inertia_deployed)]
    w0 = np.asarray(rate_initial, dtype=float)
    if w0.shape != (3,) or any(m.shape != (3, 3) for m in mats):
        raise AlgorithmInputError("rate_initial, inertias: expected shapes (3,) and (3, 3)")

    def ramp(t, t0):
        return 0.0 if t0 < 0 else min(max((t - t0) / deploy_duration, 0.0), 1.0)

    def inertia(t):
        return mats[0] + ramp(t, t_first) * (mats[1] - mats[0]) + ramp(t, t_second) * (mats[2] - mats[1])

    def rhs(t, h):
        return -np.cross(np.linalg.solve(inertia(t), h), h)

    times = np.arange(0.0, duration + 0.5 / rate_hz, 1.0 / rate_hz)
    sol = solve_ivp(rhs, (0.0, times[-1]), mats[0] @ w0, t_eval=times, rtol=1e-10, atol=1e-12, max_step=0.5)
    rates = np.array([np.linalg.solve(inertia(t), h) for t, h in zip(times, sol.y.T)])
    rates += np.random.default_rng(int(seed)).normal(0.0, noise, rates.shape)
    return {"obt": t_start + times, "rate_x": rates[:, 0], "rate_y": rates[:, 1], "rate_z": rates[:, 2]}


@simulator(
    summary="TM of SAM Sun maintenance with autonomous Sun acquisitions (dead-band 5/25 deg, thruster pair pulses)",
    reference="seed 004 §3",
    inputs={"days": Port("day", (), "window length"), "t_start": Port("s", (), "OBT of the first sample", kind="time"),
            "seed": Port("1", (), "random seed")},
    channels={**OBT_CHANNEL, **GYRO_CHANNELS, **{f"sun_{a}": channel("1", f"Sun direction {a.upper()}, body frame") for a in "xyz"},
              **{f"thr_on_{i}": channel("s", f"accumulated on-time of thruster {i}") for i in range(1, 5)},
              "tank_pressure": channel("bar", "tank pressure"), "tank_temperature": channel("K", "tank temperature")},
)
def simulate_sam_tm(days=2.0, sample_period=10.0, spin_rate=-0.4 * np.pi / 180.0, drift_deg_per_h=3.0,
                    on_time_per_actuation=2.5, propellant_mass_kg=30.0, helium_mass_kg=0.084366,
                    temperature_k=293.15, t_start=100_000.0, seed=1) -> dict:
    """TM of SAM Sun maintenance with autonomous Sun acquisitions (Lopez Merida et al. §3, Fig. 5).

    The Sun drifts away from -Z at ``drift_deg_per_h``; when its 1000 s average passes 25 deg a
    thruster pair pulses (``on_time_per_actuation`` s each, counters 1 and 2) and the pointing goes
    back to 5 deg; the Z rate stays within 10 % of ``spin_rate``.  Channels: obt, rate_x/y/z,
    sun_x/y/z (body), thr_on_1..4, tank_pressure, tank_temperature.
    """
    rng = np.random.default_rng(int(seed))
    n = int(round(days * 86400.0 / sample_period)) + 1
    obt = t_start + np.arange(n) * sample_period
    deviation = np.empty(n)
    counters = np.zeros((n, 4))
    dev, history = 5.0, []
    k_avg = max(1, int(round(1000.0 / sample_period)))
    for k in range(n):
        if k:
            counters[k] = counters[k - 1]
        history.append(dev)
        if np.mean(history[-k_avg:]) > 24.0:
            counters[k, :2] += on_time_per_actuation
            dev, history = 5.0, [5.0]
        deviation[k] = dev
        dev += drift_deg_per_h * sample_period / 3600.0
    phase = 2 * np.pi * rng.uniform() + spin_rate * (obt - t_start)
    d = np.radians(deviation)
    sun = np.column_stack([np.sin(d) * np.cos(phase), np.sin(d) * np.sin(phase), -np.cos(d)])
    wz = spin_rate * (1.0 + 0.1 * np.sin(2 * np.pi * (obt - t_start) / 5400.0))
    rates = np.column_stack([rng.normal(0, 1e-5, n), rng.normal(0, 1e-5, n), wz])
    # the pressure barely moves over a few g (Lopez Merida et al. §6): the flow of the start pressure is used
    rho = pr.hydrazine_density(temperature_k)

    def tank_pressure(mass):
        return pr.hydrazine_vapour_pressure_bar(temperature_k) + helium_mass_kg * pr.R_HELIUM_J_KG_K * temperature_k / (
            (pr.TANK_VOLUME_1BAR_M3 - mass / rho) * 1e5)

    flow = pr.thruster_mass_flow(tank_pressure(propellant_mass_kg), 0.45e-3, 22.0)
    m = propellant_mass_kg - np.concatenate([[0.0], np.cumsum(np.diff(counters, axis=0).sum(axis=1))]) * flow
    pressure = tank_pressure(m)
    return {"obt": obt, "rate_x": rates[:, 0], "rate_y": rates[:, 1], "rate_z": rates[:, 2],
            "sun_x": sun[:, 0], "sun_y": sun[:, 1], "sun_z": sun[:, 2],
            **{f"thr_on_{i + 1}": counters[:, i] for i in range(4)},
            "tank_pressure": pressure, "tank_temperature": np.full(n, float(temperature_k))}
