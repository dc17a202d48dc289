"""Rosetta RCS thrusters: configuration matrices, RCS_ORB parameters and vectored-thrust ΔV
(RO-MMT-TN-2180 chapters 9 and 10).

Conventions: spacecraft geometrical (mechanical) frame, SI units (N, m, N.m, s). A configuration
matrix ``A`` is 6 x n: rows 0-2 the force of each thruster at full thrust, rows 3-5 its torque
about the centre of mass (RO-MMT-TN-2180 §9.2.4.1). A thruster *ratio* vector x (on-time ratios, x >= 0)
produces the force ``A[:3] @ x`` and the torque ``A[3:] @ x``.

The seed's "Simplex (f, A, b, LB)" is the linear program  min 1.x  s.t.  A x = b, x >= 0.  Every
table uplinked comes from :func:`solve_lp`: the LP is declared with cvxpy and solved with HiGHS
(simplex, exact to the solver's tolerances), and the solution returned is then the *basic*
solution of the lexicographically first optimal basis, computed from that basis's equations:
degenerate optima (several optimal vertices) give the same table on every run and every machine,
and ``A x = b`` holds to rounding. The efficiency map (64,800 LPs) uses the same bases with LP
duality (:class:`_BasisSet`), exact and a few microseconds per direction.

This module is the subject's entry point (configuration matrices §9.2.4.1, burn and
configuration-change parameters §9.2.4.2-3, RCS_ORB, the procedure steps); its parts, importable
from here: :mod:`fcp.algorithms._thrusters_lp` (the exact LP core and the configuration check) and
:mod:`fcp.algorithms._thrusters_efficiency` (§10.3 minimum on-time ratio and efficiency map, §10.4
thrust ratio vector).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# The parts of the subject, their public names importable from here as before
from ._thrusters_efficiency import (OptimumDirection, ThrustRatio, efficiency_map, grid_angles,  # noqa: F401
                                    inverted_efficiency, min_on_ratio, optimum_directions, thrust_ratio_vector)
from ._thrusters_lp import LpSolution, _BasisSet, _array, _config, solve_lp  # noqa: F401
from .errors import AlgorithmInputError
from .ports import OBT_CHANNEL, Port, channel, declare, simulator

N_PODS = 12
N_TILTED = 8
_BRANCHES = ("A", "B", "0")


# --- §9.2.4.1 thruster selection and configuration matrices -------------------------------------

def _used_thr(used_thr, name: str = "used_thr") -> tuple[str, ...]:
    values = tuple(str(v).strip().upper() for v in (used_thr if not isinstance(used_thr, str)
                                                    else list(used_thr)))
    if len(values) != N_PODS or any(v not in _BRANCHES for v in values):
        raise AlgorithmInputError(
            f"{name}: expected {N_PODS} elements each 'A', 'B' or '0' (one a pod, seed 000 "
            f"§9.2.2), got {list(used_thr)!r}")
    return values


def select_thrusters(used_thr, thrust, thrust_pos, thrust_dir):
    """Thrust, positions and directions of the 12 pods of one configuration (RO-MMT-TN-2180 §9.2.4.1).

    ``used_thr``: 12 values 'A', 'B' or '0' (or a 12-character string such as "AAABBB0AAAAA");
    ``thrust`` (24,) N, ``thrust_pos`` (24, 3) m, ``thrust_dir`` (24, 3): A branch first, then B.
    Returns (thrust (12,), positions (12, 3), directions (12, 3)), zero for an empty pod.
    """
    used = _used_thr(used_thr)
    thrust = _array("thrust", thrust, (2 * N_PODS,))
    pos = _array("thrust_pos", thrust_pos, (2 * N_PODS, 3))
    dirs = _array("thrust_dir", thrust_dir, (2 * N_PODS, 3))
    out_t, out_p, out_d = np.zeros(N_PODS), np.zeros((N_PODS, 3)), np.zeros((N_PODS, 3))
    for i, branch in enumerate(used):
        if branch == "0":
            continue
        j = i if branch == "A" else N_PODS + i
        out_t[i], out_p[i], out_d[i] = thrust[j], pos[j], dirs[j]
    return out_t, out_p, out_d


def numb_thr(used_thr) -> int:
    """Number of tilted thrusters (pods 1-8) in a configuration, nom/red_numb_thr (§9.2.4.3)."""
    return sum(1 for v in _used_thr(used_thr)[:N_TILTED] if v != "0")


def configuration_matrix(thrust, positions, directions, com) -> np.ndarray:
    """6 x n configuration matrix A_config of RO-MMT-TN-2180 §9.2.4.1.

    ``thrust`` (n,) N; ``positions`` (n, 3) m and ``directions`` (n, 3) direction cosines of the
    force on the spacecraft, in the spacecraft geometrical frame; ``com`` (3,) m the centre of mass
    in the same frame. Column i is [d_i T_i ; (p_i - com) x (d_i T_i)]. A thruster with zero thrust
    (an empty pod) gives a zero column.
    """
    thrust = np.asarray(thrust, dtype=float)
    if thrust.ndim != 1:
        raise AlgorithmInputError(f"thrust: expected shape (n,), got {thrust.shape}")
    n = thrust.shape[0]
    positions = _array("positions", positions, (n, 3))
    directions = _array("directions", directions, (n, 3))
    com = _array("com", com, (3,))
    if np.any(thrust < 0):
        raise AlgorithmInputError(f"thrust: expected values >= 0 N, got {thrust.tolist()}")
    norms = np.linalg.norm(directions, axis=1)
    used = thrust > 0
    if np.any(np.abs(norms[used] - 1.0) > 1e-6):
        bad = [int(i) + 1 for i in np.flatnonzero(used & (np.abs(norms - 1.0) > 1e-6))]
        raise AlgorithmInputError(
            f"directions: expected unit vectors (direction cosines), thrusters {bad} have norms "
            f"{[round(float(norms[i - 1]), 6) for i in bad]} (normalise them)")
    force = directions * thrust[:, None]
    torque = np.cross(positions - com, force)
    return np.vstack([force.T, torque.T])


# --- §9.2.4.2 burn parameters, §9.2.4.3 configuration-change parameters, §10.2 --------------------

_AXES = ("X", "Y", "Z")


def _null_projection(a: np.ndarray, ones: np.ndarray) -> np.ndarray:
    """NU NU^T 1 with NU an orthonormal basis of null(a) (Matlab's null): the steepest descent of
    sum(x) that keeps a x unchanged (orthogonal to the rows of a)."""
    _, s, vt = np.linalg.svd(a, full_matrices=True)
    tol = max(a.shape) * np.finfo(float).eps * (s[0] if s.size else 0.0)
    rank = int(np.sum(s > tol))
    nu = vt[rank:].T
    out = nu @ (nu.T @ ones)
    out[np.abs(out) < 1e-15] = 0.0
    return out


def _table_lp(a, b, what):
    sol = solve_lp(a, b)
    if not sol.feasible or sol.cost <= 0:
        return None
    x = sol.x / np.max(sol.x)
    # a basic variable of a degenerate vertex is 0, computed through B^-1 b as rounding noise
    # (up to ~6e-16 here, other values with other BLAS kernels): ratios 2^-40 of the largest are 0
    return np.where(x <= 2.0**-40, 0.0, x)


def _compress(rows: np.ndarray, used: tuple[str, ...]) -> np.ndarray:
    """Move the empty pods' rows to the end (zeros), as the on-board optimisation expects
    (RO-MMT-TN-2180 §9.2.4.3). The seed's loop writes ``act_table(j, :) = temp_table(j, :)``: copying row
    j instead of row i would drop the rows after an empty pod; row i is meant (slip corrected)."""
    out = np.zeros_like(rows)
    j = 0
    for i in range(rows.shape[0]):
        if used[i] != "0":
            out[j] = rows[i]
            j += 1
    return out


def burn_parameters(config) -> dict:
    """RCS_ORB parameters for burns (RO-MMT-TN-2180 §9.2.4.2) of one configuration (6 x 12 A_config).

    Returns aburn (2 x 4, N.m: X/Y torque of the three other -Z thrusters, the seed's
    A(4:5, 9:12) M with M = ones - I), burn_act_table_xy (4 x 4, columns -X, +X, -Y, +Y: the order
    of the seed's M and of its max-torque extraction; §9.2.3 lists -X, -Y, +X, +Y), the burn row of
    the max torques for X, Y (N.m), and optim_2nd_mat (3 x 4, null-space steepest descent of the
    reduced configurations without -Z thruster i).
    """
    a = _config(config)
    if a.shape[1] != N_PODS:
        raise AlgorithmInputError(f"config: expected the 6 x 12 matrix of a configuration, got {a.shape}")
    empty = [9 + k for k in range(4) if not np.any(a[:, 8 + k])]
    if empty:
        raise AlgorithmInputError(
            f"config: the burn parameters need the four -Z thrusters 9-12 (seed 000 §9.2.4.2), pods "
            f"{empty} are empty (assign them A or B)")
    m_off = np.ones((4, 4)) - np.eye(4)
    aburn = a[3:5, 8:12] @ m_off
    targets = np.array([[-1.0, 1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 1.0]])
    table = np.zeros((4, 4))
    for i, name in enumerate(("-X", "+X", "-Y", "+Y")):
        x = _table_lp(aburn, targets[:, i], name)
        if x is None:
            raise AlgorithmInputError(
                f"config: the -Z thrusters cannot give a {name} torque in off-modulation (burn LP "
                f"infeasible, seed 000 §9.2.4.2): check the thruster geometry and the CoM")
        table[:, i] = x
    torques = aburn @ table
    optim = np.zeros((3, 4))
    for i in range(4):
        keep = [k for k in range(4) if k != i]
        optim[:, i] = _null_projection(aburn[:, keep], np.ones(3))
    return {"aburn": aburn, "burn_act_table_xy": table,
            "max_neg_trq_burn_xy": np.array([torques[0, 0], torques[1, 2]]),
            "max_pos_trq_burn_xy": np.array([torques[0, 1], torques[1, 3]]),
            "optim_2nd_mat": optim}


def configuration_parameters(config, used_thr, t_on_cold: float, t_on_hot: float,
                             burn_z_thrusters=(3, 4, 5, 6)) -> dict:
    """RCS_ORB parameters at a thruster configuration change (RO-MMT-TN-2180 §9.2.4.3), one configuration.

    ``config`` the 6 x 12 A_config, ``used_thr`` its nom/red_used_thr, ``t_on_cold/hot`` the
    inverted efficiency models (:func:`inverted_efficiency`), s. Returns numb_thr, thr_frc_conf_mat
    and thr_trq_conf_mat (3 x 12), optim_1st_vect (8), act_table (8 x 6, columns -X, -Y, -Z, +X,
    +Y, +Z; the full LP, or the torque-only LP when thrusters are missing: ``act_table_torque_only``
    says which), max_neg/pos_trq (2 x 3, N.m; row 2 X/Y from :func:`burn_parameters`, Z from
    burn_act_table_z), burn_act_table_z (8 x 2, -Z then +Z; zero with ``burn_z_thrusters=()``), min_neg/pos_imp (2 x 3, N.m.s; cold
    then hot), and the burn parameters. Empty pods are moved to the end of the ratio tables.
    A configuration that cannot give a torque about an axis is an error naming the axis and sign.
    """
    a = _config(config)
    used = _used_thr(used_thr)
    if a.shape[1] != N_PODS:
        raise AlgorithmInputError(f"config: expected the 6 x 12 matrix of a configuration, got {a.shape}")
    tilted = a[:, :N_TILTED]
    descent = _null_projection(tilted, np.ones(N_TILTED))
    targets = np.zeros((6, 6))
    targets[3:, :3] = -np.eye(3)
    targets[3:, 3:] = np.eye(3)
    temp = np.zeros((N_TILTED, 6))
    torque_only = []
    for i in range(6):
        name = ("-" if i < 3 else "+") + _AXES[i % 3]
        x = _table_lp(tilted, targets[:, i], name)
        if x is None:
            x = _table_lp(tilted[3:], targets[3:, i], name)
            torque_only.append(name)
        if x is None:
            raise AlgorithmInputError(
                f"used_thr: the configuration {''.join(used)} cannot give a {name} torque with its "
                f"tilted thrusters (no solution even with torque constraints only, seed 000 "
                f"§9.2.4.3): keep at least one quadruplet 1/2/3/4, 3/4/5/6, 5/6/7/8, 1/2/7/8, "
                f"1/3/6/8 or 2/4/5/7")
        temp[:, i] = x
    m = tilted[3:] @ temp
    max_neg = np.zeros((2, 3))
    max_pos = np.zeros((2, 3))
    max_neg[0] = np.diag(m[:, :3])
    max_pos[0] = np.diag(m[:, 3:])
    burn = burn_parameters(a)
    max_neg[1, :2] = burn["max_neg_trq_burn_xy"]
    max_pos[1, :2] = burn["max_pos_trq_burn_xy"]
    zs = [int(k) - 1 for k in burn_z_thrusters]
    missing = [k + 1 for k in zs if used[k] == "0"]
    if missing:
        raise AlgorithmInputError(
            f"burn_z_thrusters: the burn Z-torque table uses tilted thrusters {list(burn_z_thrusters)}, "
            f"pods {missing} are empty: the seed (§9.2.4.3) leaves this case to a system-level choice "
            f"(a subset of 3/4/5/6, or 1/2/7/8): pass burn_z_thrusters accordingly")
    temp_z = np.zeros((N_TILTED, 2))
    rows = a[[0, 1, 5]][:, zs] if zs else np.zeros((3, 0))   # X/Y forces and Z torque (the seed's comment says "X/Y torques":
    # its code A([1:2 6], 3:6) and its text, "transverse forces remain null", say forces)
    for i, sign in enumerate((-1.0, 1.0) if zs else ()):   # () : no Z table (system decision)
        x = _table_lp(rows, np.array([0.0, 0.0, sign]), "Z")
        if x is None:
            raise AlgorithmInputError(
                f"burn_z_thrusters: thrusters {list(burn_z_thrusters)} cannot give a "
                f"{'-+'[i]}Z torque with zero transverse force (seed 000 §9.2.4.3)")
        temp_z[zs, i] = x
    mz = tilted[5] @ temp_z
    max_neg[1, 2], max_pos[1, 2] = mz[0], mz[1]
    min_neg = np.vstack([max_neg[0] * t_on_cold, max_neg[0] * t_on_hot])
    min_pos = np.vstack([max_pos[0] * t_on_cold, max_pos[0] * t_on_hot])
    return {
        "numb_thr": numb_thr(used),
        "thr_frc_conf_mat": a[:3].copy(), "thr_trq_conf_mat": a[3:].copy(),
        "descent_vect": descent,
        "optim_1st_vect": _compress(descent[:, None], used[:N_TILTED])[:, 0],
        "act_table_full": temp, "act_table": _compress(temp, used[:N_TILTED]),
        "act_table_torque_only": tuple(torque_only),
        "max_neg_trq": max_neg, "max_pos_trq": max_pos,
        "burn_act_table_z_full": temp_z, "burn_act_table_z": _compress(temp_z, used[:N_TILTED]),
        "min_neg_imp": min_neg, "min_pos_imp": min_pos,
        **burn,
    }


def bfp_deadband_factor(nom_max_neg_trq, nom_max_pos_trq) -> float:
    """Ocm_mgr.BFP_deadband_factor(3) (RO-MMT-TN-2180 §9.2.4.3): Z torque in burn (row 2) over Z torque
    with the eight tilted thrusters (row 1), the smaller of the negative and positive ratios."""
    neg = np.asarray(nom_max_neg_trq, dtype=float)
    pos = np.asarray(nom_max_pos_trq, dtype=float)
    if neg[0, 2] == 0 or pos[0, 2] == 0:
        raise AlgorithmInputError("nom_max_neg/pos_trq: the tilted-thruster Z torque is zero")
    return float(min(neg[1, 2] / neg[0, 2], pos[1, 2] / pos[0, 2]))


_USED_THR = Port("1", (), "nom/red_used_thr: 12 characters A, B or 0 (one a pod, seed 000 §9.2.2)", kind="string")
_CONFIG = Port("1", (6, 12), "A_config: force (N) then torque about the CoM (N.m) of each pod (§9.2.4.1)")
_THRUSTER_DB = {
    "thrust": Port("N", (24,), "nominal thrust, A branch then B"),
    "thrust_pos": Port("m", (24, 3), "thruster positions, S/C geometrical frame"),
    "thrust_dir": Port("1", (24, 3), "thrust direction cosines, S/C geometrical frame"),
}


def _rcs(config: str, key: str, row=None):
    def pick(result):
        value = getattr(result, config)[key]
        return value if row is None else value[row]
    return pick


_RCS_OUTPUTS = {}
_RCS_EXTRACT = {}
for _c in ("nom", "red"):
    for _key, _port in {
        "numb_thr": Port("1", (), "number of tilted thrusters"),
        "thr_frc_conf_mat": Port("N", (3, 12), "force participation matrix"),
        "thr_trq_conf_mat": Port("N.m", (3, 12), "torque participation matrix"),
        "optim_1st_vect": Port("1", (8,), "steepest descent vector, tilted thrusters (empty pods last)"),
        "act_table": Port("1", (8, 6), "actuation table -X -Y -Z +X +Y +Z (empty pods last)"),
        "burn_act_table_xy": Port("1", (4, 4), "burn off-modulation table -X +X -Y +Y"),
        "burn_act_table_z": Port("1", (8, 2), "burn Z table -Z +Z (empty pods last)"),
        "optim_2nd_mat": Port("1", (3, 4), "steepest descent matrix, -Z thrusters"),
        "max_neg_trq": Port("N.m", (2, 3), "max negative torques (tilted; burn)"),
        "max_pos_trq": Port("N.m", (2, 3), "max positive torques (tilted; burn)"),
        "min_neg_imp": Port("N.m.s", (2, 3), "min negative torque impulses (cold; hot)"),
        "min_pos_imp": Port("N.m.s", (2, 3), "min positive torque impulses (cold; hot)"),
    }.items():
        _RCS_OUTPUTS[f"{_c}_{_key}"] = _port
        _RCS_EXTRACT[f"{_c}_{_key}"] = _rcs(_c, _key)
    _RCS_OUTPUTS[f"{_c}_torque_only_count"] = Port("1", (), "actuation table columns from the torque-only LP")
    _RCS_EXTRACT[f"{_c}_torque_only_count"] = (lambda c: lambda r: len(getattr(r, c)["act_table_torque_only"]))(_c)
_RCS_OUTPUTS.update({
    "bfp_deadband_factor": Port("1", (), "Ocm_mgr.BFP_deadband_factor(3)"),
    "warning_count": Port("1", (), "number of configuration warnings (shared thruster or TDC)"),
    "warnings": Port("1", (), "configuration warnings", kind="any"),
})
_RCS_EXTRACT.update({"bfp_deadband_factor": lambda r: r.bfp_deadband_factor,
                     "warning_count": lambda r: len(r.warnings),
                     "warnings": lambda r: "; ".join(r.warnings) if r.warnings else "none"})


@declare(
    summary="Disturbing torque of the four -Z thrusters in a burn, times the blow-down factor",
    reference="seed 000 §10.2",
    inputs={"config": _CONFIG, "blow_down_factor": Port("1", (), "blow-down factor (1 = 10 N)")},
    outputs={"torque": Port("N.m", (3,), "disturb_trq, S/C axes (uplinked with the same sign)")},
)
def burn_disturbing_torque(config, blow_down_factor: float = 1.0) -> np.ndarray:
    """Disturbing torque of the four -Z thrusters fired together (RO-MMT-TN-2180 §10.2.4), N.m, S/C axes:
    A_config(4:6, :) [0 x 8, 1 x 4] times the blow-down factor, uplinked with the same sign."""
    a = _config(config)
    if a.shape[1] != N_PODS:
        raise AlgorithmInputError(f"config: expected the 6 x 12 matrix of a configuration, got {a.shape}")
    if not np.isfinite(blow_down_factor) or blow_down_factor <= 0:
        raise AlgorithmInputError(f"blow_down_factor: expected a value > 0, got {blow_down_factor}")
    return a[3:, 8:12].sum(axis=1) * float(blow_down_factor)


@dataclass(frozen=True)
class RcsOrbParameters:
    """§9.2.3 outputs for the nominal and the redundant configurations (dicts of
    :func:`configuration_parameters`), the BFP dead-band factor and the configuration warnings."""
    nom: dict
    red: dict
    bfp_deadband_factor: float
    t_on_cold: float
    t_on_hot: float
    warnings: tuple[str, ...]


def configuration_warnings(nom_used_thr, red_used_thr, tdc=None) -> tuple[str, ...]:
    """RO-MMT-TN-2180 §9.2.1 recommendations: distinct thrusters and distinct TDC modules for the nominal
    and the redundant configurations (``tdc`` the TDC number of each pod, the seed's table)."""
    nom, red = _used_thr(nom_used_thr, "nom_used_thr"), _used_thr(red_used_thr, "red_used_thr")
    tdc = [1] * 4 + [2] * 4 + [3] * 4 if tdc is None else [int(t) for t in tdc]
    out = []
    shared = [f"{i + 1}{b}" for i, (b, c) in enumerate(zip(nom, red)) if b != "0" and b == c]
    if shared:
        out.append(f"nominal and redundant configurations share thrusters {shared}: a thruster "
                   f"failure cannot be passivated by a reconfiguration")
    modules = sorted({f"TDC{tdc[i]}{nom[i]}" for i in range(N_PODS) if nom[i] != "0"}
                     & {f"TDC{tdc[i]}{red[i]}" for i in range(N_PODS) if red[i] != "0"})
    if modules:
        out.append(f"nominal and redundant configurations share TDC modules {modules}: a TDC failure "
                   f"cannot be passivated by a reconfiguration")
    return tuple(out)


@declare(
    summary="RCS_ORB parameters of the nominal and redundant configurations (§9.2.3 outputs)",
    reference="seed 000 §9.2.4",
    inputs={"nom_used_thr": _USED_THR, "red_used_thr": _USED_THR, **_THRUSTER_DB,
            "com": Port("m", (3,), "centre of mass, S/C frame"),
            "min_on_time": Port("s", (), "thruster minimum on-time"),
            "efficiency_cold": Port("s", (2,), "alpha, beta of the cold efficiency model"),
            "efficiency_hot": Port("s", (2,), "alpha, beta of the hot efficiency model"),
            "tdc": Port("1", (12,), "TDC module of each pod")},
    outputs=_RCS_OUTPUTS,
    extract=_RCS_EXTRACT,
)
def rcs_orb_parameters(nom_used_thr, red_used_thr, thrust, thrust_pos, thrust_dir, com,
                       min_on_time: float, efficiency_cold, efficiency_hot, tdc=None,
                       burn_z_thrusters=(3, 4, 5, 6)) -> RcsOrbParameters:
    """All RCS_ORB parameters of RO-MMT-TN-2180 §9.2.3 for the nominal and redundant configurations.

    ``efficiency_cold``/``efficiency_hot``: (alpha, beta) of the on-board pulse efficiency models, s.
    """
    alpha_c, beta_c = _array("efficiency_cold", efficiency_cold, (2,))
    alpha_h, beta_h = _array("efficiency_hot", efficiency_hot, (2,))
    t_cold = inverted_efficiency(min_on_time, alpha_c, beta_c)
    t_hot = inverted_efficiency(min_on_time, alpha_h, beta_h)
    out = {}
    for name, used in (("nom", nom_used_thr), ("red", red_used_thr)):
        u = _used_thr(used, f"{name}_used_thr")
        a = configuration_matrix(*select_thrusters(u, thrust, thrust_pos, thrust_dir), com)
        try:
            out[name] = configuration_parameters(a, u, t_cold, t_hot, burn_z_thrusters)
        except AlgorithmInputError as error:
            raise AlgorithmInputError(f"{name} configuration: {error}") from None
    factor = bfp_deadband_factor(out["nom"]["max_neg_trq"], out["nom"]["max_pos_trq"])
    return RcsOrbParameters(out["nom"], out["red"], factor, t_cold, t_hot,
                            configuration_warnings(nom_used_thr, red_used_thr, tdc))


# --- procedure-level wrappers (the registry's steps; angles in rad) -------------------------------

@declare(
    summary="Thruster configuration matrix A_config of nom/red_used_thr about the CoM",
    reference="seed 000 §9.2.4.1",
    inputs={"used_thr": _USED_THR, **_THRUSTER_DB, "com": Port("m", (3,), "centre of mass, S/C frame"),
            "blow_down_factor": Port("1", (), "blow-down factor (1 = 10 N)")},
    outputs={"matrix": _CONFIG},
)
def configuration_for(used_thr, thrust, thrust_pos, thrust_dir, com,
                      blow_down_factor: float = 1.0) -> np.ndarray:
    """A_config (6 x 12) of one configuration (§9.2.4.1) from nom/red_used_thr and the database,
    thrust scaled by the blow-down factor (1 = pressurised tanks, 10 N)."""
    if not np.isfinite(blow_down_factor) or blow_down_factor <= 0:
        raise AlgorithmInputError(f"blow_down_factor: expected a value > 0, got {blow_down_factor}")
    t, p, d = select_thrusters(used_thr, thrust, thrust_pos, thrust_dir)
    return configuration_matrix(t * float(blow_down_factor), p, d, com)


@dataclass(frozen=True)
class EfficiencyAnalysis:
    efficiency: np.ndarray          # (n_az, n_el), N
    azimuth: np.ndarray             # (n_az,), rad
    elevation: np.ndarray           # (n_el,), rad
    optimum_azimuth: np.ndarray     # (k,), rad
    optimum_elevation: np.ndarray   # (k,), rad
    optimum_efficiency: np.ndarray  # (k,), N
    optimum_direction: np.ndarray   # (k, 3), S/C axes
    count: int
    min_on_ratio: float


@declare(
    summary="Thrust efficiency map over azimuth/elevation and its refined local optimum directions",
    reference="seed 000 §10.3.4",
    inputs={"config": _CONFIG, "use_z_thrusters": Port("1", (), "are_Z_thrusters_used", kind="bool"),
            "min_on_ratio": Port("1", (), "minimum commandable on-time ratio"),
            "step": Port("rad", (), "grid step (1 deg in the seed; a divisor of 180 deg)"),
            "max_optima": Port("1", (), "most optimum directions reported")},
    outputs={"efficiency": Port("N", (None, None), "efficiency 1/sum(x), [azimuth, elevation]"),
             "azimuth": Port("rad", (None,), "azimuths of the map"),
             "elevation": Port("rad", (None,), "elevations of the map"),
             "optimum_azimuth": Port("rad", (None,), "azimuth of each optimum direction"),
             "optimum_elevation": Port("rad", (None,), "elevation of each optimum direction"),
             "optimum_efficiency": Port("N", (None,), "efficiency of each optimum direction"),
             "optimum_direction": Port("1", (None, 3), "optimum directions, S/C axes"),
             "count": Port("1", (), "number of optimum directions")},
)
def efficiency_analysis(config, use_z_thrusters: bool = False, min_on_ratio: float = 0.0,
                        step: float = np.radians(1.0), max_optima: int = 8,
                        progress=None) -> EfficiencyAnalysis:
    """§10.3: efficiency map of a configuration (the 8 tilted thrusters, or all 12 when
    ``use_z_thrusters``) and its best ``max_optima`` local optimum directions, refined."""
    a = _config(config)
    if not use_z_thrusters:
        a = a[:, :N_TILTED]
    step_deg = float(np.degrees(step))
    if abs(step_deg - round(step_deg, 6)) < 1e-9:
        step_deg = round(step_deg, 6)
    eff = efficiency_map(a, min_on_ratio, step_deg, progress=progress)
    optima = optimum_directions(a, min_on_ratio, step_deg, eff=eff)[:int(max_optima)]
    az, el = grid_angles(step_deg)
    return EfficiencyAnalysis(
        eff, np.radians(az), np.radians(el),
        np.radians([o.azimuth for o in optima]), np.radians([o.elevation for o in optima]),
        np.array([o.efficiency for o in optima]),
        np.array([o.direction for o in optima]).reshape(-1, 3), len(optima), float(min_on_ratio))


@declare(
    summary="Thrust ratio vector frc_thr_ratio for a thrust direction (zero torque, max ratio 1)",
    reference="seed 000 §10.4.4",
    inputs={"config": _CONFIG, "direction": Port("1", (3,), "thrust direction, S/C axes"),
            "use_z_thrusters": Port("1", (), "are_Z_thrusters_used", kind="bool"),
            "min_on_ratio": Port("1", (), "minimum commandable on-time ratio")},
    outputs={"ratios": Port("1", (12,), "frc_thr_ratio (max 1)"),
             "achievable": Port("1", (), "no ratio in (0, min_on_ratio)", kind="bool"),
             "forced_count": Port("1", (), "ratios forced by the seed's rule"),
             "residual_torque": Port("N.m", (3,), "torque of the ratio vector"),
             "force": Port("N", (3,), "force of the ratio vector"),
             "efficiency": Port("N", (), "force per unit summed ratio")},
    extract={"forced_count": lambda r: len(r.forced)},
)
def vectored_thrust_ratios(config, direction, use_z_thrusters: bool = False,
                           min_on_ratio: float = 0.0) -> ThrustRatio:
    """§10.4 for one configuration: the 1 x 12 frc_thr_ratio (zeros for the -Z thrusters unless
    ``use_z_thrusters``), with the achievability flag and the residual torque."""
    a = _config(config)
    n = a.shape[1] if use_z_thrusters else N_TILTED
    r = thrust_ratio_vector(a[:, :n], direction, min_on_ratio)
    full = np.zeros(a.shape[1])
    full[:n] = r.ratios
    return ThrustRatio(full, r.achievable, r.forced, r.force, r.residual_torque, r.efficiency, r.warning)


@dataclass(frozen=True)
class TorqueCapability:
    missing: str            # "none" or the torques the configuration cannot give, e.g. "-Z, +Z"
    missing_count: int
    used_thr_code: np.ndarray   # (12,) 0 empty, 1 A, 2 B (the on-board coding of nom/red_used_thr)
    numb_thr: int


@declare(
    summary="Torques (axis and sign) the tilted thrusters of a configuration cannot give",
    reference="seed 000 §9.2.1, §9.2.4.3",
    inputs={"used_thr": _USED_THR, **_THRUSTER_DB, "com": Port("m", (3,), "centre of mass, S/C frame")},
    outputs={"missing": Port("1", (), "missing torques, e.g. '-Z, +Z', or 'none'", kind="any"),
             "missing_count": Port("1", (), "number of missing torques (of 6)"),
             "used_thr_code": Port("1", (12,), "used_thr coded 0 empty, 1 A, 2 B"),
             "numb_thr": Port("1", (), "number of tilted thrusters")},
)
def torque_capability(used_thr, thrust, thrust_pos, thrust_dir, com) -> TorqueCapability:
    """Whether the tilted thrusters of a configuration give a torque of each sign about each axis
    (torque-only LP, RO-MMT-TN-2180 §9.2.1/§9.2.4.3), naming the missing axes and signs."""
    used = _used_thr(used_thr)
    a = configuration_for(used, thrust, thrust_pos, thrust_dir, com)[3:, :N_TILTED]
    basis = _BasisSet(a)
    targets = np.hstack([-np.eye(3), np.eye(3)])
    _, _, feasible, _ = basis.solve(targets)
    names = [("-" if i < 3 else "+") + _AXES[i % 3] for i in range(6)]
    missing = [n for n, ok in zip(names, feasible) if not ok]
    code = np.array([{"0": 0, "A": 1, "B": 2}[v] for v in used], dtype=float)
    return TorqueCapability(", ".join(missing) if missing else "none", len(missing), code, numb_thr(used))


@simulator(
    summary="TM of RCS_ORB.ctrl_period (constant) for dry runs",
    reference="seed 000 §10.3.2",
    inputs={"ctrl_period": Port("s", (), "thruster actuation period")},
    channels={**OBT_CHANNEL, "ctrl_period": channel("s", "RCS_ORB.ctrl_period")},
)
def simulate_rcs_orb_tm(ctrl_period: float, t_end: float = 1000.0, duration: float = 10.0,
                        f_tm: float = 1.0) -> dict[str, np.ndarray]:
    """Simulated TM of RCS_ORB.ctrl_period (s) for dry runs: constant over [t_end - duration, t_end]."""
    if not np.isfinite(ctrl_period) or ctrl_period <= 0:
        raise AlgorithmInputError(f"ctrl_period: expected a value > 0 s, got {ctrl_period}")
    n = int(round(duration * f_tm)) + 1
    obt = t_end - duration + np.arange(n) / f_tm
    return {"obt": obt, "ctrl_period": np.full(n, float(ctrl_period))}
