"""PI-LQR by implicit model following at every design point (thesis eqs 79-107, Table 1).

Pipeline per design point: trim -> linearise (F, G) -> weights from the ideal model
(eqs 97-101) -> integral augmentation (eqs 103-107) -> Riccati solution (continuous, eq 31,
or for the 20 Hz zero-order-hold model) -> gains CB, CI (eq 83), CF (eqs 84-86) ->
handling-qualities check (Table 1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm, solve_continuous_are, solve_discrete_are

from controller.assumed.envelope import Regions, design_grid
from controller.assumed.linearize import LinearModel, linearize
from controller.assumed.modes import Mode, longitudinal_modes, meets_table1
from controller.assumed.params import ModelParams
from controller.assumed.trim import trim
from controller.assumed.vectors import AUGMENTED_SCALE, IQ, IV, N_AUGMENTED, N_CONTROL, N_OUTPUT, N_STATE, output_matrix
from controller.design.config import DesignConfig
from controller.errors import DesignError

#: theta = gamma + alpha (eq 92): maps [V, gamma, q, alpha] to [V, gamma, q, theta] (eq 93).
T_ALPHA_TO_THETA = np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 1, 0, 1]])
_SHORT_ROWS = (IQ,)
_PHUGOID_ROWS = (IV,)


def ideal_model(models: list[LinearModel], g_fps2: float, zeta_p: float, zeta_sp: float) -> np.ndarray:
    """Ideal model ``Fm`` in the controller's state (eqs 87-95).

    Every entry of Stengel's form (eq 87) is the median over the design points' models in
    ``[V, gamma, q, alpha]``, except ``TDv`` and ``Mq``, solved from eqs 89 and 91 for the
    wanted damping ratios. Returned as ``T Fm_alpha T^-1`` (eqs 94-95).
    """
    t_inv = np.linalg.inv(T_ALPHA_TO_THETA)
    med = np.median([t_inv @ m.F @ T_ALPHA_TO_THETA for m in models], axis=0)
    gamma0 = 0.0  # the design points are in level flight
    V0 = float(np.median([m.op.V_fps for m in models]))
    lv, lq, la = med[1, 0], med[1, 2], med[1, 3]  # Lv/V0, Lq/V0, La/V0
    tdq, tda, mv, ma = med[0, 2], med[0, 3], med[2, 0], med[2, 3]
    if g_fps2 * lv <= 0:
        raise DesignError(f"phugoid of the median model has g Lv/V0 = {g_fps2 * lv:.3g} <= 0")
    wn_p = np.sqrt(g_fps2 * lv)  # eq 88
    tdv = -2.0 * zeta_p * wn_p  # eq 89
    # eq 91 with eq 90: (La/V0 - Mq)^2 = 4 zeta^2 (-Ma (1 - Lq/V0) - Mq La/V0), quadratic in Mq
    b = 1.0 - lq
    roots = np.roots([1.0, (4 * zeta_sp**2 - 2) * la, la**2 + 4 * zeta_sp**2 * ma * b])
    valid = [r.real for r in roots if abs(r.imag) < 1e-12 and la - r.real > 0 and -ma * b - r.real * la > 0]
    if not valid:
        raise DesignError(f"no pitch damping Mq gives zeta_sp = {zeta_sp} for the median model")
    mq = min(valid, key=lambda r: abs(r - med[2, 2]))
    fm_alpha = np.array(
        [
            [tdv, -g_fps2 * np.cos(gamma0), tdq, tda],
            [lv, g_fps2 / V0 * np.sin(gamma0), lq, la],
            [mv, 0.0, mq, ma],
            [-lv, -g_fps2 / V0 * np.sin(gamma0), 1.0 - lq, -la],
        ]
    )
    return T_ALPHA_TO_THETA @ fm_alpha @ t_inv


def model_following_weights(F, G, Fm, Qm, R0):
    """Weights ``Q, M, R`` that make ``dx/dt`` follow ``Fm x`` (eqs 99-101), symmetrised."""
    D = F - Fm
    Q = D.T @ Qm @ D
    R = G.T @ Qm @ G + R0
    return 0.5 * (Q + Q.T), D.T @ Qm @ G, 0.5 * (R + R.T)


def augment(F, G, Q, M, Qxi):
    """Integral augmentation (eqs 103-107): ``Aa, Ba, Qa, Ma`` for ``xa = [x~, xi]``."""
    hx = output_matrix()
    Aa = np.zeros((N_AUGMENTED, N_AUGMENTED))
    Aa[:N_STATE, :N_STATE] = F
    Aa[N_STATE:, :N_STATE] = hx
    Ba = np.vstack([G, np.zeros((N_OUTPUT, N_CONTROL))])  # Hu = 0
    Qa = np.zeros((N_AUGMENTED, N_AUGMENTED))
    Qa[:N_STATE, :N_STATE] = Q
    Qa[N_STATE:, N_STATE:] = Qxi
    Ma = np.vstack([M, np.zeros((N_OUTPUT, N_CONTROL))])
    return Aa, Ba, Qa, Ma


def discretize(Aa, Ba, Qa, Ma, Ra, dt_s):
    """Zero-order-hold model and exactly sampled cost (Van Loan, 1978).

    Returns ``(Phi, Gam, Qd, Md, Rd)`` such that for a control held over a step,
    ``integral_0^dt (xa' Qa xa + 2 xa' Ma u + u' Ra u) dt = [xa; u]' [[Qd, Md], [Md', Rd]] [xa; u]``.
    """
    n, m = Ba.shape
    A_ext = np.zeros((n + m, n + m))
    A_ext[:n, :n], A_ext[:n, n:] = Aa, Ba
    W = np.block([[Qa, Ma], [Ma.T, Ra]])
    big = np.zeros((2 * (n + m), 2 * (n + m)))
    big[: n + m, : n + m] = -A_ext.T
    big[: n + m, n + m :] = W
    big[n + m :, n + m :] = A_ext
    e = expm(big * dt_s)
    phi_ext = e[n + m :, n + m :]
    wd = phi_ext.T @ e[: n + m, n + m :]
    wd = 0.5 * (wd + wd.T)
    return phi_ext[:n, :n], phi_ext[:n, n:], wd[:n, :n], wd[:n, n:], wd[n:, n:]


def set_point_matrices(F, G):
    """``B12, B22`` of eq 86: ``dxc = B12 dyc``, ``duc = B22 dyc``."""
    hx = output_matrix()
    big = np.block([[F, G], [hx, np.zeros((N_OUTPUT, N_CONTROL))]])
    inv = np.linalg.inv(big)
    return inv[:N_STATE, N_STATE:], inv[N_STATE:, N_STATE:]


@dataclass(frozen=True)
class PointDesign:
    """The PI-LQR of one design point.

    ``Aa, Ba, Qa, Ma, Ra`` are the system and weights the Riccati equation was solved for:
    continuous (eq 31) when ``dt_s`` is None, else the zero-order-hold model at ``dt_s`` and
    its exactly sampled cost. ``Pa`` is the Riccati matrix (value ``1/2 xa' Pa xa``).
    """

    linear: LinearModel
    region: str
    dt_s: float | None
    Aa: np.ndarray
    Ba: np.ndarray
    Qa: np.ndarray
    Ma: np.ndarray
    Ra: np.ndarray
    Pa: np.ndarray
    CB: np.ndarray
    CI: np.ndarray
    CF: np.ndarray
    short_open: Mode
    phugoid_open: Mode
    short_closed: Mode
    phugoid_closed: Mode

    @property
    def gains(self) -> np.ndarray:
        """``Ca = [CB, CI]`` (eq 82)."""
        return np.hstack([self.CB, self.CI])

    @property
    def meets_handling_qualities(self) -> bool:
        """Closed loop inside MIL-F-8785C Class I terminal bounds (Table 1)."""
        return meets_table1(self.short_closed, self.phugoid_closed)



def solve_pi_lqr(Aa, Ba, Qa, Ma, Ra, dt_s):
    """Riccati matrix and gain: continuous (eq 31) or discrete, with the cross weight ``Ma``."""
    if dt_s is None:
        P = solve_continuous_are(Aa, Ba, Qa, Ra, s=Ma)
        K = np.linalg.solve(Ra, Ba.T @ P + Ma.T)
    else:
        P = solve_discrete_are(Aa, Ba, Qa, Ra, s=Ma)
        K = np.linalg.solve(Ra + Ba.T @ P @ Ba, Ma.T + Ba.T @ P @ Aa)
    return 0.5 * (P + P.T), K


def design_point(lm: LinearModel, Fm, cfg: DesignConfig, region: str) -> PointDesign:
    """PI-LQR with implicit model following at one trimmed linear model."""
    w = cfg.weights
    Q, M, R = model_following_weights(lm.F, lm.G, Fm, np.diag(w.Qm_diag), np.diag(w.R0_diag))
    Aa_c, Ba_c, Qa_c, Ma_c = augment(lm.F, lm.G, Q, M, np.diag(w.Qxi_diag))
    if cfg.lqr.time == "continuous":
        dt = None
        Aa, Ba, Qa, Ma, Ra = Aa_c, Ba_c, Qa_c, Ma_c, R
    else:
        dt = cfg.lqr.dt_s
        Aa, Ba, Qa, Ma, Ra = discretize(Aa_c, Ba_c, Qa_c, Ma_c, R, dt)
    Pa, K = solve_pi_lqr(Aa, Ba, Qa, Ma, Ra, dt)
    CB, CI = K[:, :N_STATE], K[:, N_STATE:]
    B12, B22 = set_point_matrices(lm.F, lm.G)
    CF = B22 + CB @ B12  # eq 84
    short_o, phug_o = longitudinal_modes(lm.F, AUGMENTED_SCALE[:N_STATE], _SHORT_ROWS, _PHUGOID_ROWS)
    short_c, phug_c = closed_loop_modes(Aa, Ba, K, dt)
    return PointDesign(lm, region, dt, Aa, Ba, Qa, Ma, Ra, Pa, CB, CI, CF, short_o, phug_o, short_c, phug_c)


def closed_loop_modes(Aa, Ba, gains, dt_s) -> tuple[Mode, Mode]:
    """Short-period and phugoid modes of the augmented loop closed by ``u~ = -gains xa``.

    ``Aa, Ba`` continuous when ``dt_s`` is None, else the sampled system at ``dt_s`` (its
    poles mapped to continuous time). Used for the design and for an adapted law, whose
    gains are the action network's Jacobian.
    """
    if dt_s is None:
        acl = Aa - Ba @ gains
    else:
        acl = np.real(_continuous_equivalent(Aa - Ba @ gains, dt_s))
    return longitudinal_modes(acl, AUGMENTED_SCALE, _SHORT_ROWS, _PHUGOID_ROWS)


def _continuous_equivalent(phi_cl, dt_s):
    """Matrix logarithm of a discrete closed loop, divided by dt (same eigenvectors)."""
    lam, vec = np.linalg.eig(phi_cl)
    return vec @ np.diag(np.log(lam.astype(complex)) / dt_s) @ np.linalg.inv(vec)


@dataclass(frozen=True)
class Design:
    """The design phase's result over the whole schedule."""

    points: list[PointDesign]
    Fm: np.ndarray
    regions: Regions
    config: DesignConfig
    params: ModelParams

    @property
    def schedule_fps_ft(self) -> np.ndarray:
        """Scheduling variables ``[V_fps, h_ft]`` of the design points, shape (K, 2)."""
        return np.array([[pt.linear.op.V_fps, pt.linear.op.h_ft] for pt in self.points])


def run_design(p: ModelParams, cfg: DesignConfig) -> Design:
    """Trim, linearise and design the PI-LQR at every design point of the grid."""
    grid = design_grid(
        p, cfg.grid.altitudes_ft, cfg.grid.speeds_per_altitude, cfg.grid.upper_margin_fps, cfg.grid.extra_points,
        cfg.grid.stall_margin,
    )
    regions = Regions(grid)
    models = [linearize(trim(float(V), float(h), p), p) for V, h in grid]
    Fm = ideal_model(models, p.g_fps2, cfg.ideal_model.zeta_phugoid, cfg.ideal_model.zeta_short_period)
    points = [design_point(lm, Fm, cfg, "OP") for lm in models]
    return Design(points=points, Fm=Fm, regions=regions, config=cfg, params=p)


def design_at(design: Design, V_fps: float, h_ft: float, params: ModelParams | None = None) -> PointDesign:
    """PI-LQR designed at an arbitrary condition with the schedule's ideal model and weights.

    ``params`` (default the design's) is the model designed on, e.g. one with failures
    applied (the oracle). Raises TrimError when that model has no level trim there.
    """
    p = design.params if params is None else params
    lm = linearize(trim(V_fps, h_ft, p), p)
    return design_point(lm, design.Fm, design.config, design.regions.classify(V_fps, h_ft))
