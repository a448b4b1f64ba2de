"""Control laws behind one interface (thesis Figs 10-11).

Every law is a PI law on the augmented state ``xa = [x - xc, xi]`` (eqs 81-83, 108):

    u = uc + f(x - xc, xi, a),      xi(k+1) = xi(k) + dt (y - yc)

with ``(xc, uc)`` from a command state generator (``controller.setpoint``), ``a = [V, h]``
the scheduling variables, and ``f`` the action map: ``-CB x~ - CI xi`` for the LQR laws,
the initialised action network (feedback plus integral networks) for the PINN. Throttle is saturated to
0..1 and the elevator to its travel; the integral states are frozen (conditional
integration) while a saturated control would be driven further into its limit by them,
so they do not wind up.
"""

from __future__ import annotations

from typing import Callable, Protocol

import numpy as np

from .design import Design, PointDesign, design_at
from .dhp import DHPAdapter, DHPConfig
from .pinn import PinnNetworks, initialise_networks
from .prediction import AssumedModelPrediction
from .schedule import GainSchedule, MatrixSchedule
from .setpoint import LinearSetPoint, TrimSetPoint
from .shaping import CommandShaper
from .vectors import IELEVATOR, ITHROTTLE, IV, N_CONTROL, N_OUTPUT, OUTPUT_STATE_INDEX

LAW_NAMES = ("lqr", "scheduled", "pinn", "adaptive")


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
        Rate limits between the pilot's command and the law (``controller.shaping``).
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
        u_tilde = self.action(x_tilde, self.xi, a)
        u_raw = uc + u_tilde
        u = np.clip(u_raw, self.u_min, self.u_max)
        xi_next = self.xi + self.dt_s * (x[list(OUTPUT_STATE_INDEX)] - yc)
        push = self.action(x_tilde, xi_next, a) - u_tilde
        winding = ((u_raw > self.u_max) & (push > 0)) | ((u_raw < self.u_min) & (push < 0))
        if not winding.any():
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
    design: Design, V_fps: float, h_ft: float, dt_s: float, set_point: str = "trim"
) -> tuple[PILaw, PointDesign]:
    """Fixed-gain PI-LQR designed at the initial condition.

    ``set_point="linear"`` is Fig. 10 exactly (``u = u0 + CF dyc - CB dx - CI xi``, the set
    point of the linear model, eq 86); ``"trim"`` (default) takes the set point from the
    assumed model's trim at the command, as the scheduled and network laws do, so that the
    laws differ only in their gains.
    """
    point = design_at(design, V_fps, h_ft)
    generators = {"linear": lambda: LinearSetPoint(point.linear), "trim": lambda: TrimSetPoint(design.params)}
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
    """Gain-scheduled PI-LQR: gains interpolated in (V, h) (``controller.schedule``)."""
    schedule = GainSchedule(design)

    def action(xt, xi, a):
        cb, ci = schedule(*a)
        return -cb @ xt - ci @ xi

    return PILaw("scheduled", TrimSetPoint(design.params), action, *_limits(design, dt_s))


def pinn_law(design: Design, dt_s: float, networks: PinnNetworks | None = None) -> PILaw:
    """PINN (Fig. 11): command state generator, feedback and integral networks, no adaptation."""
    nets = networks if networks is not None else initialise_networks(design)
    return PILaw("pinn", TrimSetPoint(design.params), nets.action_parts, *_limits(design, dt_s))


class AdaptiveLaw(PILaw):
    """The adaptive critic: the PINN with its networks adapted online by DHP every step
    (thesis ch. 5; ``controller.dhp``). The integral states stay in the law, so it is type 1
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
            MatrixSchedule(design, ("Qa", "Ma", "Ra")),
            1.0 if design.config.lqr.time == "discrete" else dt_s,
            MatrixSchedule(design, ("CB", "CI", "Pa")),
            config,
        )

    def _control(self, x, h_ft, yc, xc, uc, a) -> np.ndarray:
        """Adapt the networks on the flown state (one DHP step), then apply the PI law."""
        u_raw = uc + self.action(x - xc, self.xi, a)
        saturated = bool(np.any(u_raw > self.u_max) or np.any(u_raw < self.u_min))
        self.adapter.step(x, self.xi, xc, uc, yc, h_ft, a, saturated)
        return super()._control(x, h_ft, yc, xc, uc, a)

    def diagnostics(self) -> dict[str, float]:
        """The DHP step's learning diagnostics (``controller.dhp.DHPAdapter.diagnostics``)."""
        return dict(self.adapter.diagnostics)


def build_law(
    name: str, design: Design, V_fps: float, h_ft: float, dt_s: float, dhp: DHPConfig | None = None
) -> ControlLaw:
    """The law called ``name`` (one of ``LAW_NAMES``) for a flight starting at (V, h).

    ``dhp`` configures the adaptive law's online phase (default ``DHPConfig()``).
    """
    if name == "lqr":
        return lqr_law(design, V_fps, h_ft, dt_s)[0]
    if name == "scheduled":
        return scheduled_law(design, dt_s)
    if name == "pinn":
        return pinn_law(design, dt_s)
    if name == "adaptive":
        return AdaptiveLaw(design, dt_s, dhp if dhp is not None else DHPConfig())
    raise ValueError(f"unknown law '{name}'; allowed: {', '.join(LAW_NAMES)}")
