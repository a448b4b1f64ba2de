"""Command state generators: the commanded state and control ``(xc, uc)`` for a command.

Two forms (thesis Figs 10-11, eqs 85-86):

* :class:`LinearSetPoint` — the set-point equations of one linear model about its trim,
  ``xc = x0 + B12 (yc - y0)``, ``uc = u0 + B22 (yc - y0)``. With it the PI law is exactly
  Fig. 10, ``u = u0 + CF dyc - CB dx - CI xi``.
* :class:`TrimSetPoint` — the assumed model's own equilibrium at the commanded speed and
  flight-path angle at the current altitude (the nonlinear form of eq 85, which the
  linear one approximates to first order). Used by the scheduled and network laws, which
  fly across the envelope. Trims are cached; where the command has no trim (e.g. a climb
  beyond the power available) the last valid set point is kept.
"""

from __future__ import annotations

import numpy as np

from .design import set_point_matrices
from .errors import TrimError
from .linearize import LinearModel
from .params import ModelParams
from .trim import trim
from .vectors import OUTPUT_STATE_INDEX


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
    """

    def __init__(self, params: ModelParams, h_quantum_ft: float = 10.0):
        self.params = params
        self.h_quantum_ft = h_quantum_ft
        self._key = None
        self._value = None

    def __call__(self, yc, h_ft: float):
        Vc, gc = float(yc[0]), float(yc[1])
        key = (Vc, gc, round(h_ft / self.h_quantum_ft))
        if key != self._key:
            try:
                op = trim(Vc, key[2] * self.h_quantum_ft, self.params, gamma_rad=gc)
                self._value = (op.x0, op.u0)
            except TrimError:
                if self._value is None:
                    raise
                # no equilibrium at the command: keep the last one, with the commanded outputs
                x_last, u_last = self._value
                x_new = x_last.copy()
                x_new[list(OUTPUT_STATE_INDEX)] = (Vc, gc)
                self._value = (x_new, u_last)
            self._key = key
        return self._value
