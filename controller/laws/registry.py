"""Control laws behind one interface (thesis Figs 10-11).

Every law is a PI law on the augmented state ``xa = [x - xc, xi]`` (eqs 81-83, 108):

    u = uc + f(x - xc, xi, a),      xi(k+1) = xi(k) + dt (y - yc)

with ``(xc, uc)`` from a command state generator (``controller.laws.setpoint``), ``a = [V, h]``
the scheduling variables, and ``f`` the action map: ``-CB x~ - CI xi`` for the LQR laws,
the initialised action network (feedback plus integral networks) for the PINN. Throttle is saturated to
0..1 and the elevator to its travel; the integral states are frozen (conditional
integration) while a saturated control would be driven further into its limit by them,
so they do not wind up.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Protocol

import numpy as np

from controller.assumed.params import ModelParams
from controller.assumed.vectors import IELEVATOR, ITHROTTLE, IV, N_CONTROL, N_OUTPUT, OUTPUT_STATE_INDEX
from controller.design.phase import Design, PointDesign, design_at
from controller.design.schedule import GainSchedule, MatrixSchedule
from controller.errors import TrimError
from controller.laws.setpoint import LinearSetPoint, TrimSetPoint
from controller.laws.shaping import CommandShaper
from controller.laws.tecs import TECSLaw
from controller.laws.trim_map import TrimMapSetPoint
from controller.networks.pinn import PinnNetworks, initialise_networks
from controller.online.dhp import DHP_MATRICES, DHPAdapter, DHPConfig
from controller.online.identification import ID_PARAMETERS, IdentificationConfig, ParameterEstimator, elevator_rate_ok
from controller.online.prediction import AssumedModelPrediction

LAW_NAMES = ("lqr", "scheduled", "pinn", "adaptive", "adaptive-id", "oracle", "tecs")


class ControlLaw(Protocol):
    """What the closed loop needs from a law."""

    name: str

    def reset(self) -> None:
        """Clear the integral states before a flight."""
        ...

    def step(self, x, h_ft: float, yc) -> np.ndarray:
        """Controls ``[throttle, elevator_rad]`` (saturated) for measured ``x`` and command ``yc``."""
        ...

    def diagnostics(self) -> dict[str, float]:
        """Learning diagnostics of the last step (empty for a law that does not learn)."""
        ...


class PILaw:
    """PI law with a pluggable action map (see module docstring).

    Parameters
    ----------
    name : str
        Law name for logs.
    set_point : callable
        ``(yc, h_ft) -> (xc, uc)``.
    action : callable
        ``(x_tilde, xi, a) -> u_tilde``, the control deviation from ``uc``.
    u_min, u_max : array_like
        Control limits ``[throttle, elevator_rad]``.
    dt_s : float
        Control step.
    shaper : CommandShaper
        Rate limits between the pilot's command and the law (``controller.laws.shaping``).
    """

    def __init__(self, name: str, set_point, action: Callable, u_min, u_max, dt_s: float, shaper: CommandShaper):
        self.name = name
        self.set_point = set_point
        self.action = action
        self.u_min, self.u_max = np.asarray(u_min, float), np.asarray(u_max, float)
        self.dt_s = dt_s
        self.shaper = shaper
        self.xi = np.zeros(N_OUTPUT)

    def reset(self) -> None:
        self.xi = np.zeros(N_OUTPUT)
        self.shaper.reset()

    def diagnostics(self) -> dict[str, float]:
        return {}

    def step(self, x, h_ft: float, yc) -> np.ndarray:
        x = np.asarray(x, float)
        yc = self.shaper(yc, x[list(OUTPUT_STATE_INDEX)])
        xc, uc = self.set_point(yc, h_ft)
        return self._control(x, h_ft, yc, xc, uc, np.array([x[IV], h_ft]))

    def _control(self, x, h_ft, yc, xc, uc, a) -> np.ndarray:
        """Saturated ``uc + f(x~, xi, a)`` and the anti-windup integration (module docstring)."""
        x_tilde = x - xc
        return self._apply(x, x_tilde, yc, uc, a, self.action(x_tilde, self.xi, a))

    def _apply(self, x, x_tilde, yc, uc, a, u_tilde) -> np.ndarray:
        """Saturate ``uc + u~`` and integrate, unless that would push a saturated control
        further into its limit (conditional integration)."""
        u_raw = uc + u_tilde
        u = np.clip(u_raw, self.u_min, self.u_max)
        xi_next = self.xi + self.dt_s * (x[list(OUTPUT_STATE_INDEX)] - yc)
        above, below = u_raw > self.u_max, u_raw < self.u_min
        if above.any() or below.any():
            push = self.action(x_tilde, xi_next, a) - u_tilde
            if ((above & (push > 0)) | (below & (push < 0))).any():
                return u
        self.xi = xi_next
        return u


def _limits(design: Design, dt_s: float):
    """Control limits and the command shaper shared by every law: ``(u_min, u_max, dt, shaper)``."""
    p = design.params
    u_min, u_max = np.zeros(N_CONTROL), np.zeros(N_CONTROL)
    u_min[ITHROTTLE], u_max[ITHROTTLE] = 0.0, 1.0
    u_min[IELEVATOR], u_max[IELEVATOR] = p.elevator_min_rad, p.elevator_max_rad
    c = design.config.command
    return u_min, u_max, dt_s, CommandShaper(c.V_rate_fps2, np.radians(c.gamma_rate_dps), dt_s)


def lqr_law(
    design: Design, V_fps: float, h_ft: float, dt_s: float, set_point: str = "trim", params: ModelParams | None = None
) -> tuple[PILaw, PointDesign]:
    """Fixed-gain PI-LQR designed at the initial condition.

    ``set_point="linear"`` is Fig. 10 exactly (``u = u0 + CF dyc - CB dx - CI xi``, the set
    point of the linear model, eq 86); ``"trim"`` (default) takes the set point from the
    assumed model's trim at the command, as the scheduled and network laws do, so that the
    laws differ only in their gains. ``params``: the model designed on (default the design's).
    """
    p = design.params if params is None else params
    point = design_at(design, V_fps, h_ft, p)
    generators = {"linear": lambda: LinearSetPoint(point.linear), "trim": lambda: TrimMapSetPoint(p)}
    if set_point not in generators:
        raise ValueError(f"unknown set point '{set_point}'; allowed: {', '.join(generators)}")
    law = PILaw(
        "lqr",
        generators[set_point](),
        lambda xt, xi, a: -point.CB @ xt - point.CI @ xi,
        *_limits(design, dt_s),
    )
    return law, point


def scheduled_law(design: Design, dt_s: float) -> PILaw:
    """Gain-scheduled PI-LQR: gains interpolated in (V, h) (``controller.design.schedule``)."""
    schedule = GainSchedule(design)

    def action(xt, xi, a):
        cb, ci = schedule(*a)
        return -cb @ xt - ci @ xi

    return PILaw("scheduled", TrimMapSetPoint(design.params), action, *_limits(design, dt_s))


def pinn_law(design: Design, dt_s: float, networks: PinnNetworks | None = None) -> PILaw:
    """PINN (Fig. 11): command state generator, feedback and integral networks, no adaptation."""
    nets = networks if networks is not None else initialise_networks(design)
    return PILaw("pinn", TrimMapSetPoint(design.params), nets.action_parts, *_limits(design, dt_s))


class AdaptiveLaw(PILaw):
    """The adaptive critic: the PINN with its networks adapted online by DHP every step
    (thesis ch. 5; ``controller.online.dhp``). The integral states stay in the law, so it is type 1
    whatever the adaptation does.

    Parameters
    ----------
    design : Design
    dt_s : float
    config : DHPConfig
        Learning rates and bounds.
    """

    def __init__(self, design: Design, dt_s: float, config: DHPConfig = DHPConfig()):
        self.networks = initialise_networks(design)
        super().__init__("adaptive", TrimSetPoint(design.params), self.networks.action_parts, *_limits(design, dt_s))
        self.adapter = DHPAdapter(
            self.networks,
            AssumedModelPrediction(design.params, dt_s),
            MatrixSchedule(design, DHP_MATRICES),
            1.0 if design.config.lqr.time == "discrete" else dt_s,
            config,
            u_limits=(self.u_min, self.u_max),
        )

    def _control(self, x, h_ft, yc, xc, uc, a) -> np.ndarray:
        """Adapt the networks on the flown state (one DHP step), then apply the PI law with
        the adapted action network's output (the adapter's last evaluation of it)."""
        u_tilde = self.adapter.step(x, self.xi, xc, uc, yc, h_ft, a)
        return self._apply(x, x - xc, yc, uc, a, u_tilde)

    def diagnostics(self) -> dict[str, float]:
        """The DHP step's learning diagnostics (``controller.online.dhp.DHPAdapter.diagnostics``)."""
        return dict(self.adapter.diagnostics)


#: Largest change of an estimated multiplier before the set point and prediction are rebuilt.
MODEL_UPDATE_THRESHOLD = 0.005


class AdaptiveIdLaw(AdaptiveLaw):
    """The adaptive critic with a model learned online (beyond the thesis).

    Every step, the failure multipliers of the assumed model are re-estimated from the
    flown data (``controller.online.identification``); the estimated model gives both the set point
    (its trim at the command: the learned trim shift reaches the command state generator)
    and DHP's predictions and transition matrices. The networks adapt as in ``adaptive``.
    """

    def __init__(self, design: Design, dt_s: float, config: DHPConfig = DHPConfig(),
                 identification: IdentificationConfig = IdentificationConfig()):
        super().__init__(design, dt_s, config)
        self.name = "adaptive-id"
        self.estimator = ParameterEstimator(design.params, dt_s, identification)
        self._identification = identification
        self._nominal = design.params
        self._previous = None  # (x, u, h, u before)
        self._model_theta = self.estimator.theta.copy()

    def reset(self) -> None:
        super().reset()
        self.estimator = ParameterEstimator(self._nominal, self.dt_s, self._identification)
        self._previous = None
        self._use(self.estimator.params())

    def _use(self, params: ModelParams) -> None:
        self.set_point = TrimSetPoint(params, fallback=self.set_point)
        self.adapter.prediction = AssumedModelPrediction(params, self.dt_s)
        self._model_theta = self.estimator.theta.copy()

    def step(self, x, h_ft: float, yc) -> np.ndarray:
        x = np.asarray(x, float)
        if self._previous is not None:
            x_prev, u_prev, h_prev, u_before = self._previous
            inside = bool(np.all(u_prev > self.u_min) and np.all(u_prev < self.u_max))
            usable = inside and elevator_rate_ok(u_prev, u_before, self._nominal, self.dt_s)
            self.estimator.update(x_prev, u_prev, h_prev, x, usable)
            if np.max(np.abs(self.estimator.theta - self._model_theta)) > MODEL_UPDATE_THRESHOLD:
                self._use(self.estimator.params())
        u = super().step(x, h_ft, yc)
        u_before = self._previous[1] if self._previous is not None else u
        self._previous = (x, u, h_ft, u_before)
        return u

    def diagnostics(self) -> dict[str, float]:
        out = super().diagnostics()
        out.update({f"id_{name}": float(v) for name, v in zip(ID_PARAMETERS, self.estimator.theta)})
        out["id_residual_sigma"] = self.estimator.residual_sigma
        out["id_update_used"] = float(self.estimator.used)
        return out


@dataclass(frozen=True)
class KnownFailure:
    """A failure told to the oracle: from ``t_s`` on, the model parameters ``changes``
    (keywords of ``ModelParams.with_faults``) hold."""

    t_s: float
    changes: dict


class OracleLaw:
    """The ``lqr`` law redesigned on the true, failed model from each failure's onset.

    A benchmark, not a controller anyone could fly: it is told the failures. Before the
    first failure it is the nominal ``lqr``; at each onset it switches to an ``lqr``
    designed at the initial condition on the assumed model with every failure so far
    applied (same ideal model and weights, the failed model's trim for the set point),
    carrying the integral states and the shaped command over. Where the failed model has
    no trim at the initial condition, the previous design is kept (``diagnostics`` says so).
    """

    name = "oracle"

    def __init__(self, design: Design, V_fps: float, h_ft: float, dt_s: float, failures=()):
        self.dt_s = dt_s
        self.phases = [(0.0, lqr_law(design, V_fps, h_ft, dt_s)[0], True)]
        params = design.params
        for t_s in sorted({f.t_s for f in failures}):
            for f in failures:
                if f.t_s == t_s:
                    params = params.with_faults(**f.changes)
            try:
                law, designed = lqr_law(design, V_fps, h_ft, dt_s, params=params)[0], True
            except TrimError:
                law, designed = self.phases[-1][1], False
            if t_s <= 0.0:
                self.phases = [(0.0, law, designed)]
            else:
                self.phases.append((t_s, law, designed))
        self.k = 0
        self.active = 0

    def reset(self) -> None:
        for _, law, _ in self.phases:
            law.reset()
        self.k, self.active = 0, 0

    def step(self, x, h_ft: float, yc) -> np.ndarray:
        t = self.k * self.dt_s
        self.k += 1
        while self.active + 1 < len(self.phases) and t >= self.phases[self.active + 1][0] - 1e-9:
            old, new = self.phases[self.active][1], self.phases[self.active + 1][1]
            new.xi, new.shaper.value = old.xi.copy(), None if old.shaper.value is None else old.shaper.value.copy()
            self.active += 1
        return self.phases[self.active][1].step(x, h_ft, yc)

    def diagnostics(self) -> dict[str, float]:
        return {"oracle_redesigned": float(self.phases[self.active][2])}


def build_law(
    name: str, design: Design, V_fps: float, h_ft: float, dt_s: float, dhp: DHPConfig | None = None,
    failures=(),
) -> ControlLaw:
    """The law called ``name`` (one of ``LAW_NAMES``) for a flight starting at (V, h).

    ``dhp`` configures the adaptive laws' online phase (default ``DHPConfig()``);
    ``failures`` (``KnownFailure``) are told to the oracle, and to no other law.
    """
    if name == "lqr":
        return lqr_law(design, V_fps, h_ft, dt_s)[0]
    if name == "scheduled":
        return scheduled_law(design, dt_s)
    if name == "pinn":
        return pinn_law(design, dt_s)
    if name == "adaptive":
        return AdaptiveLaw(design, dt_s, dhp if dhp is not None else DHPConfig())
    if name == "adaptive-id":
        return AdaptiveIdLaw(design, dt_s, dhp if dhp is not None else DHPConfig())
    if name == "oracle":
        return OracleLaw(design, V_fps, h_ft, dt_s, failures)
    if name == "tecs":
        return TECSLaw(design.params, *_limits(design, dt_s))
    raise ValueError(f"unknown law '{name}'; allowed: {', '.join(LAW_NAMES)}")
