"""Command state generators: the commanded state and control ``(xc, uc)`` for a command.

Two forms (thesis Figs 10-11, eqs 85-86):

* :class:`LinearSetPoint` — the set-point equations of one linear model about its trim,
  ``xc = x0 + B12 (yc - y0)``, ``uc = u0 + B22 (yc - y0)``. With it the PI law is exactly
  Fig. 10, ``u = u0 + CF dyc - CB dx - CI xi``.
* :class:`TrimSetPoint` — the assumed model's own equilibrium at the commanded speed and
  flight-path angle at the current altitude (the nonlinear form of eq 85, which the
  linear one approximates to first order). Used by the scheduled and network laws, which
  fly across the envelope. Trims are cached. The equilibrium is taken even where it needs
  a control beyond its limit (a climb beyond the power available asks for throttle > 1:
  the law saturates, its integrators do not wind up); where the trim equations have no
  solution at all, the last set point is kept with the commanded outputs.
"""

from __future__ import annotations

import numpy as np

from controller.assumed.linearize import LinearModel
from controller.assumed.params import ModelParams
from controller.assumed.trim import RESIDUAL_TOL, equilibrium, solve_level_trim
from controller.assumed.trim_newton import newton_equilibrium
from controller.assumed.vectors import IY_GAMMA, IY_V, OUTPUT_STATE_INDEX
from controller.design.phase import set_point_matrices
from controller.errors import TrimError

#: Altitude band (ft) of the set point's trims: re-trimmed when the flown altitude leaves it
#: (the ISA density changes 0.3 % per 100 ft at low altitude).
H_QUANTUM_FT = 10.0


class LinearSetPoint:
    """Set point from one linear model (eq 86)."""

    def __init__(self, lm: LinearModel):
        self.x0, self.u0 = lm.op.x0, lm.op.u0
        self.y0 = lm.op.x0[list(OUTPUT_STATE_INDEX)]
        self.B12, self.B22 = set_point_matrices(lm.F, lm.G)

    def __call__(self, yc, h_ft: float):
        dyc = np.asarray(yc, float) - self.y0
        return self.x0 + self.B12 @ dyc, self.u0 + self.B22 @ dyc


class TrimSetPoint:
    """Set point from the assumed model's trim at (Vc, h, gammac).

    Parameters
    ----------
    params : ModelParams
        The assumed model the controller knows.
    h_quantum_ft : float
        Altitude resolution of the cache: the set point is re-trimmed when the altitude
        moves by more than this (density changes 0.3 % per 100 ft).
    fallback : callable, optional
        Set point used where this model has no equilibrium at all before any was found
        (e.g. the nominal aircraft's, for a failed one that cannot fly level); its ``last``
        set point, where it has one, starts this one's first trim.
    """

    def __init__(self, params: ModelParams, h_quantum_ft: float = H_QUANTUM_FT, fallback=None):
        self.params = params
        self.h_quantum_ft = h_quantum_ft
        self.fallback = fallback
        self._key = None
        self._value = None

    def __call__(self, yc, h_ft: float):
        Vc, gc = float(yc[IY_V]), float(yc[IY_GAMMA])
        key = (Vc, gc, round(h_ft / self.h_quantum_ft))
        if key != self._key:
            h = key[2] * self.h_quantum_ft
            value, message = self._equilibrium(Vc, gc, h)
            if value is not None:
                self._value = value
            else:
                if self._value is None and self.fallback is not None:
                    self._value = self.fallback(yc, h_ft)
                if self._value is None:
                    raise TrimError(f"no equilibrium at V = {Vc:.2f} ft/s, h = {h:.0f} ft, gamma = {gc:.4f} rad: {message}")
                # no equilibrium at the command: keep the last one, with the commanded outputs
                x_last, u_last = self._value
                x_new = x_last.copy()
                x_new[list(OUTPUT_STATE_INDEX)] = (Vc, gc)
                self._value = (x_new, u_last)
            self._key = key
        return self._value

    @property
    def last(self):
        """The last set point ``(xc, uc)``, None before the first."""
        return self._value

    def _equilibrium(self, V_fps: float, gamma_rad: float, h_ft: float):
        """``((xc, uc), message)`` of the exact trim, or ``(None, message)`` where it has no
        solution; started from the last set point (or the fallback's) where there is one."""
        start = self._value if self._value is not None else getattr(self.fallback, "last", None)
        return model_equilibrium(self.params, V_fps, gamma_rad, h_ft, start)


def model_equilibrium(params: ModelParams, V_fps: float, gamma_rad: float, h_ft: float, start=None):
    """The assumed model's equilibrium at (V, gamma, h), controls unlimited (eq 14): by
    Newton's method from ``start``, a trim ``(x, u)`` nearby, where given and converging
    (``controller.assumed.trim_newton``), else solved from scratch.

    Returns
    -------
    value : tuple of ndarray or None
        ``(x0, u0)``, or None where the trim equations have no solution (residual above
        ``RESIDUAL_TOL``).
    message : str
        The solver's message.
    """
    if start is not None:
        found = newton_equilibrium(params, V_fps, gamma_rad, h_ft, start)
        if found is not None:
            return found, "Newton's method from a nearby trim converged"
    z, res, _, message = solve_level_trim(V_fps, h_ft, params, gamma_rad=gamma_rad)
    if np.all(np.isfinite(res)) and np.max(np.abs(res)) <= RESIDUAL_TOL:
        return equilibrium(z, V_fps, gamma_rad), message
    return None, message
