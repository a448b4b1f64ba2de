"""Incremental cost J of a flight (thesis Figs 25, 29, 33, 37, 42; method.md section 9).

``J(t) = sum over steps of L(xa, u~)`` with the utility of eq 120,
``L = 1/2 (xa' Qa xa + 2 xa' Ma u~ + u~' Ra u~)``, and the weights of the design at the
initial condition: the exactly sampled weights of a discrete design (their sum is the
integral cost), or ``dt`` times the continuous ones. ``xa = [x - xc, xi]`` with ``xi`` the
integral of ``y - yc`` and ``xc, uc`` the equilibrium at the command of the aircraft as it
is: the assumed model's trim with the failures in force at the time (the scenario knows
them). Every law is scored on the same yardstick, whatever its own internal states, and a
law that finds the failed aircraft's trim is not charged for leaving the nominal one.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from controller.assumed.vectors import OUTPUT_STATE_INDEX
from controller.design.phase import PointDesign


def utility(xa, u_tilde, Qa, Ma, Ra) -> float:
    """``L(xa, u~) = 1/2 (xa' Qa xa + 2 xa' Ma u~ + u~' Ra u~)`` (eq 120)."""
    return 0.5 * float(xa @ Qa @ xa + 2.0 * xa @ Ma @ u_tilde + u_tilde @ Ra @ u_tilde)


class CostStep(NamedTuple):
    """The meter after one step: ``J`` so far and the command-error integrals ``xi``
    (``[V_ft, gamma_rad_s]``, eq 108) it will score the next step with."""

    J: float
    xi: np.ndarray


class CostMeter:
    """Accumulates the incremental cost J along a flight, one control step at a time.

    Parameters
    ----------
    point : PointDesign
        The design whose weights score the flight.
    set_points : TrimSetPoint or sequence of (t_s, TrimSetPoint)
        The equilibrium generator, or one per phase of the flight (from each failure's
        onset time on), in time order.
    dt_s : float
        Control step.
    """

    def __init__(self, point: PointDesign, set_points, dt_s: float):
        scale = 1.0 if point.dt_s is not None else dt_s
        self.Qa, self.Ma, self.Ra = point.Qa * scale, point.Ma * scale, point.Ra * scale
        self.phases = list(set_points) if isinstance(set_points, (list, tuple)) else [(0.0, set_points)]
        self.dt_s = dt_s
        self.xi = np.zeros(len(OUTPUT_STATE_INDEX))
        self._outputs = np.array(OUTPUT_STATE_INDEX)
        self.total = 0.0

    def step(self, t_s: float, x, h_ft: float, yc, u) -> CostStep:
        """Add the utility of the step at time ``t_s``; ``x, u`` flown, ``yc`` commanded."""
        set_point = [sp for t0, sp in self.phases if t0 <= t_s + 1e-9][-1]
        xc, uc = set_point(yc, h_ft)
        xa = np.concatenate([np.asarray(x, float) - xc, self.xi])
        self.total += utility(xa, np.asarray(u, float) - uc, self.Qa, self.Ma, self.Ra)
        self.xi = self.xi + self.dt_s * (np.asarray(x, float)[self._outputs] - np.asarray(yc, float))
        return CostStep(self.total, self.xi)


