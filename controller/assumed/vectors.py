"""Ordered field lists of the controller's vectors and the index constants derived from them.

State ``x = [V, gamma, q, theta]``, control ``u = [throttle, elevator]``, output
``y = [V, gamma]``, scheduling ``a = [V, h]`` (method.md section 1). Every index in the
package comes from these tuples, never from literal slices.
"""

from __future__ import annotations

import functools
import operator
from dataclasses import dataclass, fields

import numpy as np

STATE_FIELDS = ("V_fps", "gamma_rad", "q_radps", "theta_rad")
CONTROL_FIELDS = ("throttle_norm", "elevator_rad")
OUTPUT_FIELDS = ("V_fps", "gamma_rad")

IV, IGAMMA, IQ, ITHETA = (STATE_FIELDS.index(n) for n in STATE_FIELDS)
ITHROTTLE, IELEVATOR = (CONTROL_FIELDS.index(n) for n in CONTROL_FIELDS)
N_STATE, N_CONTROL, N_OUTPUT = len(STATE_FIELDS), len(CONTROL_FIELDS), len(OUTPUT_FIELDS)
N_AUGMENTED = N_STATE + N_OUTPUT
#: Positions in the output ``y`` (and in a command ``yc``, which has its layout).
IY_V, IY_GAMMA = (OUTPUT_FIELDS.index(n) for n in OUTPUT_FIELDS)

#: Typical flown amplitudes of the deviations (method.md section 8), used to normalise the
#: networks' inputs and to compare eigenvectors in like units: [V ft/s, gamma rad, q rad/s,
#: theta rad] and the output-error integrals [V ft s, gamma rad s].
STATE_SCALE = np.array([10.0, 0.05, 0.05, 0.05])
INTEGRAL_SCALE = np.array([20.0, 0.2])
AUGMENTED_SCALE = np.concatenate([STATE_SCALE, INTEGRAL_SCALE])

#: Rows of the state that are the outputs (H_x of eq 107 is the selection of these rows).
OUTPUT_STATE_INDEX = tuple(STATE_FIELDS.index(n) for n in OUTPUT_FIELDS)


def output_matrix() -> np.ndarray:
    """Return ``H_x`` (eq 78/107): the (2, 4) selection of the outputs from the state."""
    hx = np.zeros((N_OUTPUT, N_STATE))
    for row, col in enumerate(OUTPUT_STATE_INDEX):
        hx[row, col] = 1.0
    return hx


@functools.cache
def _field_values(cls) -> operator.attrgetter:
    """The getter of a dataclass's field values in order, as a tuple (``dataclasses.fields``
    costs more than the array; every packed class has several fields)."""
    return operator.attrgetter(*(f.name for f in fields(cls)))


class _Packed:
    """Mixin: round-trip a frozen dataclass to and from a numpy array in field order."""

    def to_array(self) -> np.ndarray:
        return np.array(_field_values(type(self))(self), dtype=float)

    @classmethod
    def from_array(cls, values):
        values = np.asarray(values, dtype=float).ravel()
        names = [f.name for f in fields(cls)]
        if values.shape != (len(names),):
            raise ValueError(f"{cls.__name__} needs {len(names)} values ({names}), got {values.shape}")
        return cls(*map(float, values))


@dataclass(frozen=True)
class State(_Packed):
    """Longitudinal state in the controller's units (ft/s, rad, rad/s, rad)."""

    V_fps: float
    gamma_rad: float
    q_radps: float
    theta_rad: float

    @property
    def alpha_rad(self) -> float:
        """Angle of attack, ``alpha = theta - gamma`` (eq 92)."""
        return self.theta_rad - self.gamma_rad


assert tuple(f.name for f in fields(State)) == STATE_FIELDS
