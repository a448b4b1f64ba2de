"""Dual heuristic programming: the online step of the adaptive critic (thesis eqs 120,
138-142; method.md section 7).

At every control step, on the flown state:

1. **Action target** (eq 138): the control deviation ``u~D`` that zeroes
   ``g(u~) = dL/du~ + Gam' lambda(fD(xa, u~))``, by Newton's method warm-started from the
   action network's output. ``fD`` is the discretised assumed model
   (``controller.online.prediction``) and ``Gam`` its exact Jacobian; the Newton matrix
   ``Ra + Gam' (dlambda/dxa) Gam`` drops the second derivative of ``fD`` (method.md allows
   it). Every iterate is checked on the full ``g`` (a new RK4 prediction); an iterate that
   does not reduce ``|g|`` ends the iteration, and if none did the network's own output is
   the target, so the target is never worse than the network by this measure.
2. **Action update**: one modified-Rprop step (``controller.online.rprop``) on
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

The step runs as one compiled call (``controller.online.dhp_kernel``); this module holds
its settings and state.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from controller.design.schedule import MatrixSchedule
from controller.networks.pinn import PinnNetworks
from controller.networks.sigmoid import MirroredNetwork
from controller.online import dhp_algebra, dhp_kernel
from controller.online.rprop import ModifiedRprop

NEWTON_TOLERANCE = 1e-7  # |g| relative to the size of its terms at which Newton stops


@dataclass(frozen=True)
class DHPConfig:
    """Learning rates and bounds of the online phase (all steps and bounds are fractions of
    each weight's initial magnitude; see ``controller.online.rprop``).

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


@dataclass(frozen=True)
class FlownStep:
    """What one DHP step is computed at.

    Attributes
    ----------
    x : ndarray
        Flown state ``[V, gamma, q, theta]``.
    xi : ndarray
        Integral states of the law (eq 108).
    xc, uc : ndarray
        Set point: commanded state and control.
    yc : ndarray
        The law's (shaped) command.
    h_ft : float
        Flown altitude.
    a : array_like
        Scheduling input ``[V, h]``, held over the step.
    """

    x: np.ndarray
    xi: np.ndarray
    xc: np.ndarray
    uc: np.ndarray
    yc: np.ndarray
    h_ft: float
    a: tuple

    @cached_property
    def xa(self) -> np.ndarray:
        """Augmented state ``[x - xc, xi]``."""
        return dhp_algebra.augmented(np.asarray(self.x, float), self.xc, self.xi)


def _typical_output(net: MirroredNetwork) -> float:
    """Size of a network's response to a typical deviation, at the schedule's centre."""
    centre = net.schedule.offset
    return float(np.linalg.norm(net.jacobian(np.zeros(net.Wp.shape[1]), centre) * net.p_scale))


class _NetworkTrainer:
    """Modified-Rprop state of a network's adaptable layers: output weights and deviation
    inputs (their non-zero entries, ``controller.online.rprop`` point 4), which the compiled
    step (``controller.online.dhp_kernel``) updates in place with the network's weights."""

    def __init__(self, net: MirroredNetwork, step_init, step_min, step_max, bound, typical_output: float):
        opt_V = ModifiedRprop(net.V, step_init, step_min, step_max, bound)
        opt_Wp = ModifiedRprop(net.Wp, step_init, step_min, step_max, bound)
        self.rprop = (opt_V.w0, opt_V.step, opt_V.prev_sign, opt_Wp.w0, opt_Wp.step, opt_Wp.prev_sign)
        self.steps = np.array([step_min, step_max, bound], float)
        self.floor = 1e-3 * typical_output  # the dead band's floor (DHPConfig.target_tolerance)
        self.distance = 0.0  # largest weight change since initialisation, as a fraction of the bound


#: The design matrices a DHP step reads at the flown condition: the utility's weights and,
#: for the learning diagnostics, the LQR gains ``[CB, CI]`` and the Riccati matrix.
DHP_MATRICES = ("Qa", "Ma", "Ra", "gains", "Pa")


class DHPAdapter:
    """Adapts a controller's action and critic networks online (see module docstring).

    Parameters
    ----------
    networks : PinnNetworks
        The initialised networks; adapted in place.
    prediction : object
        ``kernel_model(h_ft)``: the one-step prediction as the compiled step reads it
        (``controller.online.prediction.kernel_model``).
    matrices : MatrixSchedule
        The design's :data:`DHP_MATRICES` at a flight condition.
    weight_scale : float
        1 for a discrete design's weights, ``dt`` for a continuous one's.
    config : DHPConfig
    u_limits : (ndarray, ndarray), optional
        Control limits ``(u_min, u_max)``: while the network's control is outside them the
        action network is not updated. None: never saturated.
    learns : (bool, bool)
        Whether the action and the critic network are updated at all.
    """

    def __init__(self, networks: PinnNetworks, prediction, matrices: MatrixSchedule, weight_scale: float,
                 config: DHPConfig = DHPConfig(), u_limits=None, learns=(True, True)):
        self.nets = networks
        self.prediction = prediction
        self.matrices, self.weight_scale = matrices, weight_scale
        self.config = config
        no_limits = (np.zeros(0), np.zeros(0))
        self.u_limits = no_limits if u_limits is None else tuple(np.asarray(u, float) for u in u_limits)
        self.learns = tuple(bool(b) for b in learns)
        c = config
        self.action = _NetworkTrainer(networks.action, c.action_step_init, c.action_step_min, c.action_step_max, c.bound,
                                      _typical_output(networks.action))
        self.critic = _NetworkTrainer(networks.critic, c.critic_step_init, c.critic_step_min, c.critic_step_max, c.bound,
                                      _typical_output(networks.critic))
        self._arrays = (networks.action.arrays(), networks.critic.arrays())
        self._diagnostics = np.zeros(len(dhp_kernel.DIAGNOSTICS))
        self.diagnostics = {}

    def action_target(self, flown: FlownStep, u0, Ma, Ra):
        """Newton solution ``u~D`` of eq 138 at ``flown``, with ``(xa(k+1), Phi, Gam, |g0|, |g|)``.

        ``u0`` is the action network's output; ``xa(k+1), Phi, Gam`` are those at it.
        ``Ma, Ra`` are the utility's weights (eq 120).
        """
        status, *target = dhp_kernel.action_target(
            self.prediction.kernel_model(flown.h_ft), self._arrays[1],
            *_floats(flown.x, flown.xi, flown.xc, flown.uc, flown.yc, flown.a), np.asarray(u0, float),
            np.ascontiguousarray(Ma, float), np.ascontiguousarray(Ra, float), flown.xa, self.config.newton_iterations,
            NEWTON_TOLERANCE)
        _check(status)
        return tuple(target)

    def step(self, x, xi, xc, uc, yc, h_ft: float, a) -> np.ndarray:
        """One DHP adaptation at the flown state (updates the networks in place).

        Returns the adapted action network's output ``u~`` at the flown state.
        """
        Qa, Ma, Ra, gains, Pa = self.matrices(*a)
        if self.weight_scale != 1.0:
            Qa, Ma, Ra = (m * self.weight_scale for m in (Qa, Ma, Ra))
        c, action, critic, out = self.config, self.action, self.critic, self._diagnostics
        status, u_new = dhp_kernel.dhp_step(
            self.prediction.kernel_model(h_ft), *self._arrays, action.rprop, critic.rprop, action.steps,
            critic.steps, self.learns, (action.floor, critic.floor),
            *_floats(x, xi, xc, uc, yc, a), Qa, Ma, Ra, gains, Pa, *self.u_limits,
            c.newton_iterations, NEWTON_TOLERANCE, c.target_tolerance, out)
        _check(status)
        if out[3]:
            action.distance = out[5]
        if out[4]:
            critic.distance = out[6]
        out[5], out[6] = action.distance, critic.distance
        self.diagnostics = dict(zip(dhp_kernel.DIAGNOSTICS, out.tolist()))
        return u_new


def _floats(*vectors) -> tuple:
    """The vectors as float arrays (the compiled step's arguments)."""
    return tuple([np.asarray(v, float) for v in vectors])


def _check(status: int) -> None:
    if status == dhp_kernel.SINGULAR:
        raise np.linalg.LinAlgError("singular Newton matrix")
