"""The cost's yardstick on a plant: the plant's own equilibrium at the command.

``controller.online.cost`` scores a flight against the equilibrium ``(xc, uc)`` of the aircraft as it
is. On the assumed-model plant that is the assumed model's trim with the failures in
force; on JSBSim it is JSBSim's own trim, with the same failures set, at the commanded
speed and flight-path angle and the flown altitude (a second JSBSim instance, trimmed when
a command or a held command's altitude band changes; a command moving every step is read
from a trim map of that instance, ``PlantTrimMap``). So a law is charged for its distance from what
the real aircraft needs, not from what the assumed model believes; where JSBSim has no trim
at the command (beyond the power available, a jammed elevator), the assumed model's
equilibrium stands in. JSBSim's trims are kept on disk for other processes and runs
(``fdm_bridge.plants.trim_store``).
"""

from __future__ import annotations

import numpy as np

from controller.assumed.vectors import IELEVATOR, IGAMMA, IQ, ITHETA, ITHROTTLE, IV, IY_GAMMA, IY_V, N_CONTROL, N_STATE
from controller.laws.trim_map import TrimGrid, shared_grid, split_equilibrium
from fdm_bridge.errors import PlantError, PlantTrimError
from fdm_bridge.plants.trim_store import TrimStore, default_store

H_QUANTUM_FT = 20.0  # altitude band of the cached trims (density changes 0.06 % per 20 ft)

#: The process's exact trims of each plant identity (``PlantTrimMap``), like its shared grids.
_EXACT_TRIMS: dict[tuple, dict] = {}


class PlantEquilibrium:
    """Set point ``(yc, h_ft) -> (xc, uc)`` from a plant's own trim.

    Parameters
    ----------
    plant : Plant
        A plant used only for trimming (not the one flown), with its failures applied.
    fallback : callable
        Set point used where the plant has no trim at the command.
    trims : dict, optional
        The plant's trims so far, ``(V_fps, gamma_rad, altitude band) -> (x0, u0)`` or None
        where it has none; shared by the instances of one plant identity (each trim loads a
        fresh FDM, so it depends only on the plant's identity and the command). Default: this
        instance's own.
    """

    def __init__(self, plant, fallback, trims: dict | None = None):
        self.plant = plant
        self.fallback = fallback
        self._trims = {} if trims is None else trims
        self._cache = {}

    def __call__(self, yc, h_ft: float):
        Vc, gc = float(yc[IY_V]), float(yc[IY_GAMMA])
        key = (Vc, gc, round(h_ft / H_QUANTUM_FT))
        if key not in self._cache:
            if key not in self._trims:
                self._trims[key] = plant_equilibrium(self.plant, Vc, gc, key[2] * H_QUANTUM_FT)
            value = self._trims[key]
            self._cache[key] = value if value is not None else self.fallback(yc, h_ft)
        return self._cache[key]


class PlantTrimMap(PlantEquilibrium):
    """:class:`PlantEquilibrium` with the trims of a moving command read from a map.

    Same call, altitude band and fallback. A command that has changed at each of the last two
    calls (a ramp, a sine) is read from the map (``controller.laws.trim_map``); any other (held,
    or a step's edge) is trimmed exactly, as by ``PlantEquilibrium`` (one trim per command and
    altitude band). The map's error is dominated by the scatter of JSBSim's own trims (README,
    "Trim maps"), which an aircraft settled on a held command would accumulate in the cost at
    every step; and a step's edge alone would trim the 64 nodes of a new cell for one query. Where no node of the map's cell trims, the fallback stands
    in; a cell on the boundary of the trimmable region is trimmed exactly at the command.

    Parameters
    ----------
    plant, fallback
        As for ``PlantEquilibrium``.
    identity : hashable
        Names the plant, its aircraft and the failures set on it (e.g. ``("jsbsim", "c182", (("thrust", 0.6),))``):
        plants of one identity share the process's grid and exact trims.
    grid : TrimGrid, optional
        Default: the process's shared grid of ``identity``.
    """

    def __init__(self, plant, fallback, identity, grid: TrimGrid | None = None):
        super().__init__(plant, fallback, _EXACT_TRIMS.setdefault(("plant", identity), {}))
        self.grid = grid if grid is not None else shared_grid(
            ("plant", identity), lambda V, g, h: plant_equilibrium(plant, V, g, h))
        self._previous = (None, None)  # the commands of the last two calls, latest first

    def __call__(self, yc, h_ft: float):
        command = (float(yc[IY_V]), float(yc[IY_GAMMA]))
        last, before = self._previous
        moving = last is not None and before is not None and command != last != before
        self._previous = (command, last)
        if moving:
            kind, value = self.grid.lookup(*command, round(h_ft / H_QUANTUM_FT) * H_QUANTUM_FT)
            if kind == "inside":
                return split_equilibrium(kind, value)
            if kind == "none":
                return self.fallback(yc, h_ft)
        return super().__call__(yc, h_ft)  # held, or on the boundary: the exact trim


def plant_equilibrium(plant, V_fps: float, gamma_rad: float, h_ft: float, store: TrimStore | None = None):
    """``(x0, u0)`` of ``plant``'s trim at (V, gamma, h), or None where it has none (``PlantError``).

    A plant with a ``trim_fingerprint`` (JSBSim) reads the trim from ``store`` (default: the
    process's, ``fdm_bridge.plants.trim_store``) where another process or run has computed it,
    and keeps what it computes there; the stored trim is the computed one to the bit. A trim
    that fails for another reason than the flight condition (JSBSim could not load the
    aircraft) is not kept.
    """
    fingerprint = plant.trim_fingerprint() if hasattr(plant, "trim_fingerprint") else None
    if fingerprint is not None:
        store = default_store() if store is None else store
        found, value = store.get(fingerprint, V_fps, gamma_rad, h_ft)
        if found:
            return value
    try:
        info = plant.trim(V_fps, h_ft, gamma_rad)
    except PlantTrimError:
        value = None
    except PlantError:
        return None
    else:
        x, u = np.zeros(N_STATE), np.zeros(N_CONTROL)
        x[IV], x[IGAMMA], x[IQ], x[ITHETA] = info.V_fps, info.gamma_rad, 0.0, info.theta_rad
        u[ITHROTTLE], u[IELEVATOR] = info.throttle_norm, info.elevator_rad
        value = (x, u)
    if fingerprint is not None:
        store.put(fingerprint, V_fps, gamma_rad, h_ft, value)
    return value
