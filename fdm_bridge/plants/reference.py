"""The cost's yardstick on a plant: the plant's own equilibrium at the command.

``controller.online.cost`` scores a flight against the equilibrium ``(xc, uc)`` of the aircraft as it
is. On the assumed-model plant that is the assumed model's trim with the failures in
force; on JSBSim it is JSBSim's own trim, with the same failures set, at the commanded
speed and flight-path angle and the flown altitude (a second JSBSim instance, trimmed when
the command or the altitude band changes). So a law is charged for its distance from what
the real aircraft needs, not from what the assumed model believes; where JSBSim has no trim
at the command (beyond the power available, a jammed elevator), the assumed model's
equilibrium stands in.
"""

from __future__ import annotations

import numpy as np

from controller.assumed.vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV, IY_GAMMA, IY_V, N_CONTROL, N_STATE
from fdm_bridge.errors import PlantError

H_QUANTUM_FT = 20.0  # altitude band of the cached trims (density changes 0.06 % per 20 ft)


class PlantEquilibrium:
    """Set point ``(yc, h_ft) -> (xc, uc)`` from a plant's own trim.

    Parameters
    ----------
    plant : Plant
        A plant used only for trimming (not the one flown), with its failures applied.
    fallback : callable
        Set point used where the plant has no trim at the command.
    """

    def __init__(self, plant, fallback):
        self.plant = plant
        self.fallback = fallback
        self._cache = {}

    def __call__(self, yc, h_ft: float):
        Vc, gc = float(yc[IY_V]), float(yc[IY_GAMMA])
        key = (Vc, gc, round(h_ft / H_QUANTUM_FT))
        if key not in self._cache:
            try:
                info = self.plant.trim(Vc, key[2] * H_QUANTUM_FT, gc)
                x, u = np.zeros(N_STATE), np.zeros(N_CONTROL)
                x[IV], x[IGAMMA], x[IQ], x[ITHETA] = info.V_fps, info.gamma_rad, 0.0, info.theta_rad
                u[ITHROTTLE], u[IELEVATOR] = info.throttle_norm, info.elevator_rad
                self._cache[key] = (x, u)
            except PlantError:
                self._cache[key] = self.fallback(yc, h_ft)
        return self._cache[key]
