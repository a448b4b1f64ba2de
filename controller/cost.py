"""Incremental cost J of a flight (thesis Figs 25, 29, 33, 37, 42; method.md section 9).

``J(t) = sum over steps of L(xa, u~)`` with the utility of eq 120,
``L = 1/2 (xa' Qa xa + 2 xa' Ma u~ + u~' Ra u~)``, and the weights of the design at the
initial condition: the exactly sampled weights of a discrete design (their sum is the
integral cost), or ``dt`` times the continuous ones. ``xa = [x - xc, xi]`` with ``xc, uc``
from the assumed model's trim at the command and ``xi`` the integral of ``y - yc``, so that
every law is scored on the same yardstick, whatever its own internal states.
"""

from __future__ import annotations

import numpy as np

from .design import PointDesign
from .setpoint import TrimSetPoint
from .vectors import OUTPUT_STATE_INDEX


def utility(xa, u_tilde, Qa, Ma, Ra) -> float:
    """``L(xa, u~) = 1/2 (xa' Qa xa + 2 xa' Ma u~ + u~' Ra u~)`` (eq 120)."""
    return 0.5 * float(xa @ Qa @ xa + 2.0 * xa @ Ma @ u_tilde + u_tilde @ Ra @ u_tilde)


class CostMeter:
    """Accumulates the incremental cost J along a flight, one control step at a time."""

    def __init__(self, point: PointDesign, set_point: TrimSetPoint, dt_s: float):
        scale = 1.0 if point.dt_s is not None else dt_s
        self.Qa, self.Ma, self.Ra = point.Qa * scale, point.Ma * scale, point.Ra * scale
        self.set_point = set_point
        self.dt_s = dt_s
        self.xi = np.zeros(len(OUTPUT_STATE_INDEX))
        self.total = 0.0

    def step(self, x, h_ft: float, yc, u) -> float:
        """Add the step's utility; returns J so far. ``x, u`` flown, ``yc`` commanded."""
        xc, uc = self.set_point(yc, h_ft)
        xa = np.concatenate([np.asarray(x, float) - xc, self.xi])
        self.total += utility(xa, np.asarray(u, float) - uc, self.Qa, self.Ma, self.Ra)
        self.xi = self.xi + self.dt_s * (np.asarray(x, float)[list(OUTPUT_STATE_INDEX)] - np.asarray(yc, float))
        return self.total


