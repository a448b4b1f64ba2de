"""Incremental cost J of a flight (thesis Figs 25, 29, 33, 37, 42; method.md section 9).

``J(t) = sum over steps of L(xa, u~)`` with the utility of eq 120,
``L = 1/2 (xa' Qa xa + 2 xa' Ma u~ + u~' Ra u~)``, and the weights of the design at the
initial condition: the exactly sampled weights of a discrete design (their sum is the
integral cost), or ``dt`` times the continuous ones. ``xa = [x - xc, xi]`` with ``xi`` the
integral of ``y - yc`` and ``xc, uc`` the equilibrium at the command of the aircraft as it
is: the assumed model's trim with the failures in force at the time (the scenario knows
them). Every law is scored on the same yardstick, whatever its own internal states, and a
law that finds the failed aircraft's trim is not charged for leaving the nominal one.

``yc`` is the pilot's command, or, with a command shaper, the command every PI law is given
(``controller.laws.shaping``): the pilot's command rate-limited from the flown outputs at the
first step. Against the pilot's command ``xi`` keeps the area between the two commands after
a command faster than the rate limits, which a law tracking its shaped command never pays
back; against the shaped one a PI law's own integral states are the meter's.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from controller.assumed.vectors import OUTPUT_STATE_INDEX
from controller.compiled import compiled
from controller.design.phase import PointDesign


@compiled
def _meter_step(x, xc, uc, u, xi, yc, outputs, dt, Qa, Ma, Ra):
    """The utility ``L(xa, u~) = 1/2 (xa' Qa xa + 2 xa' Ma u~ + u~' Ra u~)`` (eq 120) at
    ``xa = [x - xc, xi]``, ``u~ = u - uc``, and the next integrals ``xi + dt (y - yc)``: one
    compiled call (numba's products call the same BLAS routines as numpy's ``@``: the same
    sums to the bit) instead of a dozen numpy calls on 2- to 6-element arrays."""
    n = x.shape[0]
    xa = np.empty(n + xi.shape[0])
    xa[:n] = x - xc
    xa[n:] = xi
    u_tilde = u - uc
    L = 0.5 * (np.dot(np.dot(xa, Qa), xa) + np.dot(np.dot(2.0 * xa, Ma), u_tilde) + np.dot(np.dot(u_tilde, Ra), u_tilde))
    return L, xi + dt * (x[outputs] - yc)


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
    shaper : callable, optional
        ``(yc, y) -> shaped yc`` (a ``controller.laws.shaping.CommandShaper``): scores against
        the pilot's command shaped by it (module docstring); None: the pilot's.
    """

    def __init__(self, point: PointDesign, set_points, dt_s: float, shaper: Callable | None = None):
        scale = 1.0 if point.dt_s is not None else dt_s
        self.Qa, self.Ma, self.Ra = point.Qa * scale, point.Ma * scale, point.Ra * scale
        self.Qa, self.Ma, self.Ra = (np.ascontiguousarray(m, dtype=float) for m in (self.Qa, self.Ma, self.Ra))
        self.phases = list(set_points) if isinstance(set_points, (list, tuple)) else [(0.0, set_points)]
        self.dt_s = dt_s
        self.xi = np.zeros(len(OUTPUT_STATE_INDEX))
        self._outputs = np.array(OUTPUT_STATE_INDEX)
        self.total = 0.0
        self.shaper = shaper
        self._phase = (math.inf, math.inf, None)  # (from, until, set point) of the last step's phase; none yet

    def _set_point(self, t_s: float):
        """The set point of the phase in force at ``t_s`` (the last one started by then)."""
        start, end, set_point = self._phase
        if not start <= t_s + 1e-9 < end:
            k = max(i for i, (t0, _) in enumerate(self.phases) if t0 <= t_s + 1e-9)
            end = self.phases[k + 1][0] if k + 1 < len(self.phases) else math.inf
            self._phase = (self.phases[k][0], end, self.phases[k][1])
            set_point = self.phases[k][1]
        return set_point

    def step(self, t_s: float, x, h_ft: float, yc, u) -> CostStep:
        """Add the utility of the step at time ``t_s``; ``x, u`` flown, ``yc`` the pilot's command."""
        f = np.asarray
        if self.shaper is not None:
            yc = self.shaper(yc, f(x, float)[self._outputs])
        xc, uc = self._set_point(t_s)(yc, h_ft)
        L, self.xi = _meter_step(f(x, float), f(xc, float), f(uc, float), f(u, float), self.xi, f(yc, float),
                                 self._outputs, self.dt_s, self.Qa, self.Ma, self.Ra)
        if not math.isfinite(L):  # what numpy's products raised under the loop's errstate
            raise FloatingPointError(f"non-finite utility {L} in the cost")
        self.total += L
        return CostStep(self.total, self.xi)


