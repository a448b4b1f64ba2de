"""The PI laws (thesis Figs 10-11): fixed-gain and gain-scheduled PI-LQR and the PINN.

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

from collections.abc import Callable
from functools import partial

import numpy as np

from controller.assumed.params import ModelParams
from controller.assumed.vectors import IELEVATOR, ITHROTTLE, IV, N_CONTROL, N_OUTPUT, OUTPUT_STATE_INDEX
from controller.design.phase import Design, PointDesign, design_at
from controller.design.schedule import GainSchedule
from controller.laws.pi_kernels import feedback, fixed_gain_control, network_control, saturated
from controller.laws.setpoint import LinearSetPoint
from controller.laws.shaping import CommandShaper
from controller.laws.trim_map import TrimMapSetPoint
from controller.networks.pinn import PinnNetworks, initialise_networks

#: The state's output rows, as an index array (fancy indexing with a list rebuilds it per call).
_OUTPUTS = np.array(OUTPUT_STATE_INDEX)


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

    def take_over(self, previous: PILaw) -> None:
        """Continue from ``previous``'s integral states and shaped command, so that switching
        from one PI law to another (the oracle's redesign) makes no jump."""
        self.xi = previous.xi.copy()
        self.shaper.value = None if previous.shaper.value is None else previous.shaper.value.copy()

    def step(self, t_s: float, x, h_ft: float, yc) -> np.ndarray:
        x = np.asarray(x, float)
        yc = self.shaper(yc, x[_OUTPUTS])
        xc, uc = self.set_point(yc, h_ft)
        return self._control(x, h_ft, yc, xc, uc, np.array([x[IV], h_ft]))

    def _control(self, x, h_ft, yc, xc, uc, a) -> np.ndarray:
        """Saturated ``uc + f(x~, xi, a)`` and the anti-windup integration (module docstring)."""
        x_tilde = x - xc
        return self._apply(x, x_tilde, yc, uc, a, self.action(x_tilde, self.xi, a))

    def _apply(self, x, x_tilde, yc, uc, a, u_tilde) -> np.ndarray:
        """Saturate ``uc + u~`` and integrate, unless that would push a saturated control
        further into its limit (conditional integration)."""
        u, xi_next, beyond = saturated(uc, u_tilde, self.u_min, self.u_max, self.xi, self.dt_s, x, _OUTPUTS, yc)
        if beyond:
            u_raw = uc + u_tilde
            above, below = u_raw > self.u_max, u_raw < self.u_min
            push = self.action(x_tilde, xi_next, a) - u_tilde
            if ((above & (push > 0)) | (below & (push < 0))).any():
                return u
        self.xi = xi_next
        return u


class KernelPILaw(PILaw):
    """:class:`PILaw` whose control from the set point on is one compiled call
    (``controller.laws.pi_kernels``; the same values as :meth:`PILaw._control`).

    Parameters
    ----------
    name, set_point, action, u_min, u_max, dt_s, shaper
        As for :class:`PILaw` (``action`` is kept for what calls it directly).
    kernel : callable
        ``(x, h_ft, xc, uc, xi, yc) -> (u, xi_next, integrate)``: a kernel of ``pi_kernels``
        with its leading arguments (gains or network, limits, step, outputs) bound.
    """

    def __init__(self, name: str, set_point, action: Callable, u_min, u_max, dt_s: float, shaper: CommandShaper,
                 kernel: Callable):
        super().__init__(name, set_point, action, u_min, u_max, dt_s, shaper)
        self._kernel = kernel

    def step(self, t_s: float, x, h_ft: float, yc) -> np.ndarray:
        x = np.asarray(x, float)
        yc = self.shaper(yc, x[_OUTPUTS])
        xc, uc = self.set_point(yc, h_ft)
        u, xi_next, integrate = self._kernel(x, h_ft, xc, uc, self.xi, yc)
        if integrate:
            self.xi = xi_next
        return u


def control_limits(design: Design, dt_s: float):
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
    minus_CB = np.ascontiguousarray(-point.CB)  # negated once: the same products as -CB @ x~ per step
    CI = np.ascontiguousarray(point.CI, dtype=float)
    if set_point not in generators:
        raise ValueError(f"unknown set point '{set_point}'; allowed: {', '.join(generators)}")
    u_min, u_max, dt, shaper = control_limits(design, dt_s)
    law = KernelPILaw("lqr", generators[set_point](), lambda xt, xi, a: feedback(minus_CB, CI, xt, xi),
                      u_min, u_max, dt, shaper, partial(fixed_gain_control, minus_CB, CI, u_min, u_max, dt, _OUTPUTS))
    return law, point


def scheduled_law(design: Design, dt_s: float) -> PILaw:
    """Gain-scheduled PI-LQR: gains interpolated in (V, h) (``controller.design.schedule``)."""
    schedule = GainSchedule(design)

    def action(xt, xi, a):
        cb, ci = schedule(*a)
        return -cb @ xt - ci @ xi

    return PILaw("scheduled", TrimMapSetPoint(design.params), action, *control_limits(design, dt_s))


def pinn_law(design: Design, dt_s: float, networks: PinnNetworks | None = None) -> PILaw:
    """PINN (Fig. 11): command state generator, feedback and integral networks, no adaptation."""
    nets = networks if networks is not None else initialise_networks(design)
    u_min, u_max, dt, shaper = control_limits(design, dt_s)
    kernel = partial(network_control, *nets.action.arrays(), u_min, u_max, dt, _OUTPUTS)  # arrays adapted in place
    return KernelPILaw("pinn", TrimMapSetPoint(design.params), nets.action_parts, u_min, u_max, dt, shaper, kernel)
