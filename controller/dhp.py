"""Dual heuristic programming: the online step of the adaptive critic (thesis eqs 120,
138-142; method.md section 7).

At every control step, on the flown state:

1. **Action target** (eq 138): the control deviation ``u~D`` that zeroes
   ``g(u~) = dL/du~ + Gam' lambda(fD(xa, u~))``, by Newton's method warm-started from the
   action network's output. ``fD`` is the discretised assumed model
   (``controller.prediction``) and ``Gam`` its exact Jacobian; the Newton matrix
   ``Ra + Gam' (dlambda/dxa) Gam`` drops the second derivative of ``fD`` (method.md allows
   it). Every iterate is checked on the full ``g`` (a new RK4 prediction); an iterate that
   does not reduce ``|g|`` ends the iteration, and if none did the network's own output is
   the target, so the target is never worse than the network by this measure.
2. **Action update**: one modified-Rprop step (``controller.rprop``) on
   ``1/2 |u~ - u~D|^2``; skipped while the control is saturated (the target is not reachable
   and would only wind the weights up).
3. **Critic target** (eq 141), with ``K_a = du~/dxa`` of the updated action network:
   ``lambdaD = dL/dxa + K_a' dL/du~ + (Phi + Gam K_a)' lambda(xa(k+1))``.
4. **Critic update**: one modified-Rprop step on ``1/2 |lambda - lambdaD|^2``.

Utility (eq 120) ``L = 1/2 (xa' Qa xa + 2 xa' Ma u~ + u~' Ra u~)`` with the design's
weights at the flown condition (scheduled like the gains): the exactly sampled weights of
the 20 Hz design, or ``dt`` times the continuous ones, so that ``V(k) = L(k) + V(k+1)`` is
the recurrence whose solution initialised the critic. With the discrete design and the
linear model this is an exact fixed point: the targets equal the initialised networks'
outputs and no weight moves (tested). The scheduling input ``a`` is held over the step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .networks import MirroredNetwork, sigmoid, sigmoid_slope
from .pinn import PinnNetworks
from .rprop import ModifiedRprop
from .schedule import MatrixSchedule


NEWTON_TOLERANCE = 1e-7  # |g| relative to the size of its terms at which Newton stops


@dataclass(frozen=True)
class DHPConfig:
    """Learning rates and bounds of the online phase (all steps and bounds are fractions of
    each weight's initial magnitude; see ``controller.rprop``).

    Attributes
    ----------
    action_step_init, action_step_min, action_step_max : float
        Rprop steps of the action network's weights.
    critic_step_init, critic_step_min, critic_step_max : float
        Rprop steps of the critic's weights.
    bound : float
        Largest distance of any weight from its initial value.
    newton_iterations : int
        Most Newton iterations for the action target.
    target_tolerance : float
        Dead band: a network is not updated when its output is within this fraction of its
        target (relative to the output, or to 1e-3 of its response to a typical deviation
        when the output is ~0). Rprop's steps depend on the gradient's sign only, so without
        a dead band rounding noise would move the weights at the fixed point.
    """

    action_step_init: float = 1e-4
    action_step_min: float = 1e-6
    action_step_max: float = 1e-3
    critic_step_init: float = 1e-4
    critic_step_min: float = 1e-6
    critic_step_max: float = 1e-4
    bound: float = 0.02
    newton_iterations: int = 4
    target_tolerance: float = 1e-6

    def __post_init__(self):
        for name in ("action", "critic"):
            lo, init, hi = (getattr(self, f"{name}_step_{k}") for k in ("min", "init", "max"))
            if not (0 < lo <= init <= hi):
                raise ValueError(f"DHPConfig: need 0 < {name}_step_min <= {name}_step_init <= {name}_step_max")
        if not self.bound > 0 or self.newton_iterations < 0 or not self.target_tolerance >= 0:
            raise ValueError("DHPConfig: bound must be > 0, newton_iterations >= 0, target_tolerance >= 0")


def _weight_gradients(net: MirroredNetwork, p, a, err):
    """``(dE/dV, dE/dWp)`` of ``E = 1/2 |z(p, a) - target|^2`` with ``err = z - target``."""
    n, n0 = net.node_inputs(p, a)
    grad_V = np.outer(err, sigmoid(n) - sigmoid(n0))
    grad_Wp = np.outer((net.V.T @ err) * sigmoid_slope(n), np.asarray(p, float) / net.p_scale)
    return grad_V, grad_Wp


def _typical_output(net: MirroredNetwork) -> float:
    """Size of a network's response to a typical deviation, at the schedule's centre."""
    centre = net.schedule.offset
    return float(np.linalg.norm(net.jacobian(np.zeros(net.Wp.shape[1]), centre) * net.p_scale))


class _NetworkTrainer:
    """Modified Rprop on a network's adaptable layers: output weights and deviation inputs."""

    def __init__(self, net: MirroredNetwork, step_init, step_min, step_max, bound, typical_output: float):
        self.net = net
        self.typical_output = typical_output
        self.opt_V = ModifiedRprop(net.V, step_init, step_min, step_max, bound)
        self.opt_Wp = ModifiedRprop(net.Wp, step_init, step_min, step_max, bound)

    def train(self, p, a, err, output, tolerance: float) -> bool:
        """One step toward ``output - err``; returns False (no step) inside the dead band."""
        if np.linalg.norm(err) <= tolerance * max(np.linalg.norm(output), 1e-3 * self.typical_output):
            return False
        grad_V, grad_Wp = _weight_gradients(self.net, p, a, err)
        self.net.V = self.opt_V.update(self.net.V, grad_V)
        self.net.Wp = self.opt_Wp.update(self.net.Wp, grad_Wp)
        return True

    def distance(self) -> float:
        """Largest weight change since initialisation, as a fraction of the bound."""
        return max(self.opt_V.distance(self.net.V), self.opt_Wp.distance(self.net.Wp))


class DHPAdapter:
    """Adapts a controller's action and critic networks online (see module docstring).

    Parameters
    ----------
    networks : PinnNetworks
        The initialised networks; adapted in place.
    prediction : object
        ``step(x, xi, u, yc, h)`` and ``step_with_jacobians(...)`` (``controller.prediction``).
    weights : MatrixSchedule
        ``(Qa, Ma, Ra)`` of the design at a flight condition.
    weight_scale : float
        1 for a discrete design's weights, ``dt`` for a continuous one's.
    references : MatrixSchedule
        ``(CB, CI, Pa)`` at a flight condition, for the learning diagnostics.
    config : DHPConfig
    """

    def __init__(self, networks: PinnNetworks, prediction, weights: MatrixSchedule, weight_scale: float,
                 references: MatrixSchedule, config: DHPConfig = DHPConfig()):
        self.nets = networks
        self.prediction = prediction
        self.weights, self.weight_scale = weights, weight_scale
        self.references = references
        self.config = config
        c = config
        self.action = _NetworkTrainer(networks.action, c.action_step_init, c.action_step_min, c.action_step_max, c.bound,
                                      _typical_output(networks.action))
        self.critic = _NetworkTrainer(networks.critic, c.critic_step_init, c.critic_step_min, c.critic_step_max, c.bound,
                                      _typical_output(networks.critic))
        self.diagnostics = {}

    def action_target(self, xa, u0, x, xi, xc, uc, yc, h_ft, a, Ma, Ra):
        """Newton solution ``u~D`` of eq 138, with ``(xa(k+1), Phi, Gam, |g0|, |g|)``.

        ``xa(k+1), Phi, Gam`` are those at the network's output ``u0``.
        """
        xn, xin, Phi, Gam0 = self.prediction.step_with_jacobians(x, xi, uc + u0, yc, h_ft)
        xa_next = np.concatenate([xn - xc, xin])
        dL_du_fixed = Ma.T @ xa

        def g_of(u, xa_n, gam):
            return dL_du_fixed + Ra @ u + gam.T @ self.nets.critic(xa_n, a)

        u = u0
        g = g_of(u, xa_next, Gam0)
        g0 = float(np.linalg.norm(g))
        H = Ra + Gam0.T @ self.nets.critic.jacobian(xa_next, a) @ Gam0
        converged = NEWTON_TOLERANCE * (np.linalg.norm(Ra @ u0) + np.linalg.norm(dL_du_fixed) + g0)
        for _ in range(self.config.newton_iterations):
            if np.linalg.norm(g) <= converged:
                break
            step = -np.linalg.solve(H, g)
            u_try = u + step
            xn, xin = self.prediction.step(x, xi, uc + u_try, yc, h_ft)
            g_try = g_of(u_try, np.concatenate([xn - xc, xin]), Gam0)
            if not np.linalg.norm(g_try) < np.linalg.norm(g):
                break
            # Broyden's update restores the dropped d(Gam)/du~ term: superlinear convergence
            H = H + np.outer(g_try - g - H @ step, step) / (step @ step)
            u, g = u_try, g_try
        return u, xa_next, Phi, Gam0, g0, float(np.linalg.norm(g))

    def step(self, x, xi, xc, uc, yc, h_ft: float, a, saturated: bool) -> None:
        """One DHP adaptation at the flown state (updates the networks in place)."""
        Qa, Ma, Ra = (m * self.weight_scale for m in self.weights(*a))
        xa = np.concatenate([np.asarray(x, float) - xc, xi])
        u0 = self.nets.action(xa, a)
        uD, xa_next, Phi, Gam, g0, g = self.action_target(xa, u0, x, xi, xc, uc, yc, h_ft, a, Ma, Ra)
        tol = self.config.target_tolerance
        action_moved = False if saturated else self.action.train(xa, a, u0 - uD, u0, tol)
        u_new = self.nets.action(xa, a)
        K_a = self.nets.action.jacobian(xa, a)
        lam_next = self.nets.critic(xa_next + Gam @ (u_new - u0), a)
        lamD = Qa @ xa + Ma @ u_new + K_a.T @ (Ma.T @ xa + Ra @ u_new) + (Phi + Gam @ K_a).T @ lam_next
        lam = self.nets.critic(xa, a)
        critic_moved = self.critic.train(xa, a, lam - lamD, lam, tol)
        CB, CI, Pa = self.references(*a)
        K_ref = -np.hstack([CB, CI])
        lam_ref = Pa @ xa
        self.diagnostics = {
            "action_target_residual_rel": g / g0 if g0 > 0 else 0.0,
            "action_target_gap_norm": float(np.linalg.norm(u0 - uD)),
            "critic_target_gap_norm": float(np.linalg.norm(lam - lamD)),
            "action_updated": float(action_moved),
            "critic_updated": float(critic_moved),
            "action_weight_change_frac": self.action.distance(),
            "critic_weight_change_frac": self.critic.distance(),
            "action_jacobian_error_rel": float(np.linalg.norm(K_a - K_ref) / np.linalg.norm(K_ref)),
            "critic_lambda_error_rel": float(np.linalg.norm(lam - lam_ref) / max(np.linalg.norm(lam_ref), 1e-300)),
        }


