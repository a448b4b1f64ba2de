"""Central-difference linearisation of the assumed model at a trim (eqs 15, 76-77).

``F = df/dx`` and ``G = df/du`` for ``x = [V, gamma, q, theta]``, ``u = [throttle,
elevator]``, with a step per variable sized to its units, and the names and units kept
beside the matrices.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controller.assumed.model import derivatives
from controller.assumed.params import ModelParams
from controller.assumed.trim import OperatingPoint
from controller.assumed.vectors import CONTROL_FIELDS, N_CONTROL, N_STATE, STATE_FIELDS

#: Central-difference step per state: 1e-2 ft/s, 1e-5 rad, 1e-5 rad/s, 1e-5 rad.
STATE_STEPS = np.array([1e-2, 1e-5, 1e-5, 1e-5])
#: Central-difference step per control: 1e-5 of full throttle, 1e-5 rad of elevator.
CONTROL_STEPS = np.array([1e-5, 1e-5])
STATE_UNITS = ("ft/s", "rad", "rad/s", "rad")
CONTROL_UNITS = ("1", "rad")


@dataclass(frozen=True)
class LinearModel:
    """``dx/dt = F dx + G du`` about an operating point, with names and units.

    ``F[i, j]`` has the unit of ``d(state_i)/dt`` per unit of ``state_j``.
    """

    F: np.ndarray
    G: np.ndarray
    op: OperatingPoint
    state_names: tuple = STATE_FIELDS
    state_units: tuple = STATE_UNITS
    control_names: tuple = CONTROL_FIELDS
    control_units: tuple = CONTROL_UNITS


def jacobians(x0, u0, p: ModelParams, h_ft: float):
    """Central-difference Jacobians ``(F, G)`` of :func:`controller.assumed.model.derivatives`."""
    x0, u0 = np.asarray(x0, float), np.asarray(u0, float)
    F = np.empty((N_STATE, N_STATE))
    G = np.empty((N_STATE, N_CONTROL))
    for j, step in enumerate(STATE_STEPS):
        dx = np.zeros(N_STATE)
        dx[j] = step
        F[:, j] = (derivatives(x0 + dx, u0, p, h_ft) - derivatives(x0 - dx, u0, p, h_ft)) / (2 * step)
    for j, step in enumerate(CONTROL_STEPS):
        du = np.zeros(N_CONTROL)
        du[j] = step
        G[:, j] = (derivatives(x0, u0 + du, p, h_ft) - derivatives(x0, u0 - du, p, h_ft)) / (2 * step)
    return F, G


def linearize(op: OperatingPoint, p: ModelParams) -> LinearModel:
    """Linear model of the assumed aircraft at a trimmed operating point."""
    F, G = jacobians(op.x0, op.u0, p, op.h_ft)
    return LinearModel(F=F, G=G, op=op)
