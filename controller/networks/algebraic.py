"""Exact gradient-based algebraic training (thesis ch. 3, eqs 50-71; Ferrari & Stengel 2005).

Trains one scalar mirrored network (``controller.networks.sigmoid``) so that, at each design point
``k`` (zero deviation, schedule ``a_k``), its gradient with respect to the deviation inputs
equals a given row ``c_k`` (e.g. a row of ``-CB``, ``-CI`` or ``Pa``); its output there is
zero by the mirror image. With ``n = W_a a_k + d`` the node inputs at point k, the gradient
is ``Wp' (v * s'(n))`` (normalised inputs), so the gradient conditions are the linear system

    B Wp = C,      B[k, i] = v_i s'(n_ki),   C[k, :] = c_k * p_scale      (eqs 59, 62-64)

Two constructions (method.md section 5):

* ``"thesis"``: as many nodes as design points; input-to-node values ``N`` with zero
  diagonal and random entries elsewhere (eq 68), ``[Wa, d]`` fitted to them by least squares
  (eq 69), recomputed (eq 70) and scaled by ``f`` (eq 71); output weights from ``S v = -b 1``
  (eqs 57-61, b = 1); square solve for ``Wp``. With two scheduling inputs ``N`` is affine in
  ``a``, so ``S`` is badly conditioned and the solution's large weights saturate the nodes
  within a few ft/s: kept as the thesis's reference and measured, not used by the laws.
* ``"min-norm"`` (default): ``nodes_per_point`` times more nodes than design points,
  random ``Wa, d`` (scaled by ``f``), ``v`` of one magnitude chosen from the targets, and the
  minimum-norm solution ``Wp = pinv(B) C`` of the now underdetermined gradient equations:
  exact gradients with small weights, so the network stays close to linear.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controller.networks.sigmoid import MirroredNetwork, ScheduleNormaliser, sigmoid, sigmoid_slope


@dataclass(frozen=True)
class TrainingReport:
    """Conditioning and fit of one algebraic training."""

    method: str
    n_nodes: int
    cond_B: float
    cond_S: float | None
    gradient_residual: float


def train_network(
    schedule_points_fps_ft: np.ndarray,
    gradients: np.ndarray,
    p_scale: np.ndarray,
    schedule: ScheduleNormaliser,
    rng: np.random.Generator,
    method: str = "min-norm",
    nodes_per_point: int = 4,
    f: float = 1.0,
) -> tuple[MirroredNetwork, TrainingReport]:
    """Algebraically train one scalar network to the given gradients at the design points.

    Parameters
    ----------
    schedule_points_fps_ft : ndarray, shape (K, 2)
        Design points ``[V_fps, h_ft]``.
    gradients : ndarray, shape (K, e)
        Target gradient ``dz/dp`` (physical units) at each design point.
    p_scale : ndarray, shape (e,)
        Typical amplitudes of the deviation inputs.
    schedule : ScheduleNormaliser
        Normalisation of the scheduling inputs (shared by all networks of a controller).
    rng : numpy.random.Generator
        Source of the random input-to-node values (seeded by the caller: reproducible).
    method : {"min-norm", "thesis"}
    nodes_per_point : int
        Hidden nodes per design point (``"min-norm"`` only).
    f : float
        Scale of the input-to-node values (eq 71).
    """
    A = np.column_stack([schedule(schedule_points_fps_ft), np.ones(len(schedule_points_fps_ft))])
    K = len(A)
    C = np.asarray(gradients, float) * p_scale
    cond_S = None
    if method == "thesis":
        N = rng.standard_normal((K, K))
        np.fill_diagonal(N, 0.0)  # eq 68
        wad = np.linalg.lstsq(A, N, rcond=None)[0].T  # eq 69: rows [Wa_i, d_i]
        wad = f * wad  # eq 71
        N = A @ wad.T  # eq 70
        S = sigmoid(N)
        cond_S = float(np.linalg.cond(S))
        v = np.linalg.solve(S, -np.ones(K))  # eqs 57-61 with b = 1
        B = v * sigmoid_slope(N)
        Wp = np.linalg.solve(B, C)
    elif method == "min-norm":
        H = nodes_per_point * K
        wad = f * rng.standard_normal((H, A.shape[1]))
        N = A @ wad.T
        magnitude = max(float(np.max(np.abs(C))), 1e-300) * 4.0  # |s'| <= 1/2; keeps |Wp| << 1
        v = magnitude * rng.choice([-1.0, 1.0], size=H)
        B = v * sigmoid_slope(N)
        Wp = np.linalg.pinv(B) @ C
    else:
        raise ValueError(f"unknown training method '{method}'; allowed: min-norm, thesis")
    net = MirroredNetwork(
        Wp=Wp, Wa=wad[:, :-1].copy(), d=wad[:, -1].copy(), V=v[None, :], p_scale=np.asarray(p_scale, float),
        schedule=schedule,
    )
    residual = float(np.max(np.abs(B @ Wp - C)) / max(np.max(np.abs(C)), 1e-300))
    return net, TrainingReport(method, Wp.shape[0], float(np.linalg.cond(B)), cond_S, residual)
