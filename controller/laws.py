"""Control laws behind one interface (thesis Figs 10-11).

Every law is a PI law on the augmented state ``xa = [x - xc, xi]`` (eqs 81-83, 108):

    u = uc + f_B(x - xc, a) + f_I(xi, a),      xi(k+1) = xi(k) + dt (y - yc)

with ``(xc, uc)`` from a command state generator (``controller.setpoint``), ``a = [V, h]``
the scheduling variables, and ``f_B, f_I`` the feedback and integral maps: ``-CB x~`` and
``-CI xi`` for the LQR laws, the initialised networks for the PINN. Throttle is saturated to
0..1 and the elevator to its travel; the integral states are frozen (conditional
integration) while a saturated control would be driven further into its limit by them,
so they do not wind up.
"""

from __future__ import annotations

from typing import Callable, Protocol

import numpy as np

from .design import Design, PointDesign, design_at
from .schedule import GainSchedule
from .setpoint import LinearSetPoint, TrimSetPoint
from .vectors import IELEVATOR, ITHROTTLE, IV, N_CONTROL, N_OUTPUT, OUTPUT_STATE_INDEX

LAW_NAMES = ("lqr", "scheduled", "pinn")


class ControlLaw(Protocol):
    """What the closed loop needs from a law."""

    name: str

    def reset(self) -> None:
        """Clear the integral states before a flight."""
        ...

    def step(self, x, h_ft: float, yc) -> np.ndarray:
        """Controls ``[throttle, elevator_rad]`` (saturated) for measured ``x`` and command ``yc``."""
        ...


class PILaw:
    """PI law with pluggable feedback and integral maps (see module docstring).

    Parameters
    ----------
    name : str
        Law name for logs.
    set_point : callable
        ``(yc, h_ft) -> (xc, uc)``.
    feedback, integral : callable
        ``(x_tilde, a) -> u_fb`` and ``(xi, a) -> u_int``.
    u_min, u_max : array_like
        Control limits ``[throttle, elevator_rad]``.
    dt_s : float
        Control step.
    """

    def __init__(self, name: str, set_point, feedback: Callable, integral: Callable, u_min, u_max, dt_s: float):
        self.name = name
        self.set_point = set_point
        self.feedback, self.integral = feedback, integral
        self.u_min, self.u_max = np.asarray(u_min, float), np.asarray(u_max, float)
        self.dt_s = dt_s
        self.xi = np.zeros(N_OUTPUT)
        self.last = {}

    def reset(self) -> None:
        self.xi = np.zeros(N_OUTPUT)
        self.last = {}

    def step(self, x, h_ft: float, yc) -> np.ndarray:
        x = np.asarray(x, float)
        yc = np.asarray(yc, float)
        xc, uc = self.set_point(yc, h_ft)
        a = np.array([x[IV], h_ft])
        x_tilde = x - xc
        u_int = self.integral(self.xi, a)
        u_raw = uc + self.feedback(x_tilde, a) + u_int
        u = np.clip(u_raw, self.u_min, self.u_max)
        xi_next = self.xi + self.dt_s * (x[list(OUTPUT_STATE_INDEX)] - yc)
        push = self.integral(xi_next, a) - u_int
        winding = ((u_raw > self.u_max) & (push > 0)) | ((u_raw < self.u_min) & (push < 0))
        self.last = {"xc": xc, "uc": uc, "xi": self.xi.copy(), "u_raw": u_raw, "a": a}
        if not winding.any():
            self.xi = xi_next
        return u


def _limits(design: Design):
    p = design.params
    u_min, u_max = np.zeros(N_CONTROL), np.zeros(N_CONTROL)
    u_min[ITHROTTLE], u_max[ITHROTTLE] = 0.0, 1.0
    u_min[IELEVATOR], u_max[IELEVATOR] = p.elevator_min_rad, p.elevator_max_rad
    return u_min, u_max


def lqr_law(design: Design, V_fps: float, h_ft: float, dt_s: float) -> tuple[PILaw, PointDesign]:
    """Fixed-gain PI-LQR designed at the initial condition (Fig. 10)."""
    point = design_at(design, V_fps, h_ft)
    law = PILaw(
        "lqr",
        LinearSetPoint(point.linear),
        lambda xt, a: -point.CB @ xt,
        lambda xi, a: -point.CI @ xi,
        *_limits(design),
        dt_s,
    )
    return law, point


def scheduled_law(design: Design, dt_s: float) -> PILaw:
    """Gain-scheduled PI-LQR: gains interpolated in (V, h) (``controller.schedule``)."""
    schedule = GainSchedule(design)

    def feedback(xt, a):
        return -schedule(*a)[0] @ xt

    def integral(xi, a):
        return -schedule(*a)[1] @ xi

    return PILaw("scheduled", TrimSetPoint(design.params), feedback, integral, *_limits(design), dt_s)


def build_law(name: str, design: Design, V_fps: float, h_ft: float, dt_s: float) -> ControlLaw:
    """The law called ``name`` (one of ``LAW_NAMES``) for a flight starting at (V, h)."""
    if name == "lqr":
        return lqr_law(design, V_fps, h_ft, dt_s)[0]
    if name == "scheduled":
        return scheduled_law(design, dt_s)
    raise ValueError(f"unknown law '{name}'; allowed: {', '.join(LAW_NAMES)}")
