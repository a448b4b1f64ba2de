"""Trim maps: a plant's equilibrium over (V, gamma, h) from a lazily-filled grid of trims.

A command that changes every step (a ramp, a sine, the command shaper's ramps) would need a
trim per step. The trim ``(x0, u0)`` is a smooth (analytic) function of the commanded speed,
flight-path angle and altitude wherever it exists (the implicit function theorem on the
trim equations, eq 14, whose Jacobian is regular away from the stall), so it is interpolated
instead: tensor-product cubic Lagrange interpolation on a uniform grid, each query using the
4 x 4 x 4 nodes around its cell (error O(d^4) in the spacing d). Nodes are trimmed the first
time a query needs them, so a region never flown costs nothing and a command outside the
region visited so far extends the map by trimming new nodes; there is no range, hence no
extrapolation.

Where the trim has no solution (beyond what the failed aircraft can do), the nodes record
it. A query whose 64 nodes all trim is interpolated; one whose nodes all fail has no
equilibrium (the set point's own rule then applies); one whose nodes are mixed (a cell on the
boundary of the trimmable region) is trimmed exactly at the query, as without the map.

The grids depend only on the plant's parameters, so :func:`shared_grid` keeps one per plant
for the whole process: every law and every flight of a campaign reuse the nodes.

Measured error (``tests/test_trim_map.py``, ``DEFAULT_SPACING``): see the README, "Trim maps".
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from controller.assumed.params import ModelParams
from controller.assumed.vectors import IGAMMA, IQ, IV, N_STATE
from controller.compiled import compiled
from controller.laws.setpoint import TrimSetPoint, model_equilibrium

#: Equilibrium solver ``(V_fps, gamma_rad, h_ft) -> (x0, u0)`` or None where there is none.
Solver = Callable[[float, float, float], "tuple[np.ndarray, np.ndarray] | None"]


@dataclass(frozen=True)
class GridSpacing:
    """Node spacing of a trim grid (nodes at integer multiples of each)."""

    V_fps: float = 5.0
    gamma_rad: float = math.radians(1.0)
    h_ft: float = 1000.0


DEFAULT_SPACING = GridSpacing()


@compiled
def cubic_weights(t: float) -> np.ndarray:
    """Lagrange weights of the nodes at -1, 0, 1, 2 for a point ``t`` in [0, 1) of cell [0, 1]."""
    w = np.empty(4)
    w[0] = -t * (t - 1.0) * (t - 2.0) / 6.0
    w[1] = (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0
    w[2] = -(t + 1.0) * t * (t - 2.0) / 2.0
    w[3] = (t + 1.0) * t * (t - 1.0) / 6.0
    return w


@compiled
def interpolate(stencil, tV: float, tg: float, th: float) -> np.ndarray:
    """Tensor-product cubic interpolation of a ``(64, n)`` stencil (nodes in V-major order) at
    the point ``(tV, tg, th)`` of its central cell, each in [0, 1)."""
    wV, wg, wh = cubic_weights(tV), cubic_weights(tg), cubic_weights(th)
    weights = np.empty(64)
    for i in range(4):
        for j in range(4):
            for k in range(4):
                weights[16 * i + 4 * j + k] = wV[i] * wg[j] * wh[k]
    return np.dot(weights, stencil)


class TrimGrid:
    """Lazily-filled grid of equilibria ``[x0, u0]`` over (V, gamma, h).

    Parameters
    ----------
    solve : Solver
        The exact equilibrium at a node.
    spacing : GridSpacing
        Node spacing.

    Attributes
    ----------
    trims : int
        Nodes trimmed so far.
    """

    def __init__(self, solve: Solver, spacing: GridSpacing = DEFAULT_SPACING):
        self.solve = solve
        self.spacing = spacing
        self._nodes: dict[tuple[int, int, int], np.ndarray | None] = {}
        self._stencils: dict[tuple[int, int, int], tuple[str, np.ndarray | None]] = {}
        self.trims = 0

    def _node(self, index: tuple[int, int, int]) -> np.ndarray | None:
        if index not in self._nodes:
            V, g, h = (i * d for i, d in zip(index, (self.spacing.V_fps, self.spacing.gamma_rad, self.spacing.h_ft)))
            value = self.solve(V, g, h) if V > 0.0 else None
            self._nodes[index] = None if value is None else np.concatenate(value)
            self.trims += 1
        return self._nodes[index]

    def _stencil(self, cell: tuple[int, int, int]) -> tuple[str, np.ndarray | None]:
        """Kind and ``(64, n)`` node values of the 4 x 4 x 4 nodes around ``cell``."""
        if cell not in self._stencils:
            offsets = range(-1, 3)
            values = [self._node((cell[0] + i, cell[1] + j, cell[2] + k))
                      for i, j, k in itertools.product(offsets, offsets, offsets)]
            missing = sum(v is None for v in values)
            if missing == len(values):
                self._stencils[cell] = ("none", None)
            elif missing:
                self._stencils[cell] = ("boundary", None)
            else:
                self._stencils[cell] = ("inside", np.array(values))
        return self._stencils[cell]

    def lookup(self, V_fps: float, gamma_rad: float, h_ft: float) -> tuple[str, np.ndarray | None]:
        """Interpolate at a point.

        Returns
        -------
        kind : str
            ``"inside"`` (every node of the stencil trims; ``value`` is ``[x0, u0]``),
            ``"none"`` (no node trims; ``value`` is None) or ``"boundary"`` (some do; None).
        value : ndarray or None
        """
        scaled = (V_fps / self.spacing.V_fps, gamma_rad / self.spacing.gamma_rad, h_ft / self.spacing.h_ft)
        cell = tuple(math.floor(s) for s in scaled)
        kind, stencil = self._stencil(cell)
        if stencil is None:
            return kind, None
        return kind, interpolate(stencil, scaled[0] - cell[0], scaled[1] - cell[1], scaled[2] - cell[2])


_GRIDS: dict[tuple, TrimGrid] = {}


def shared_grid(key: tuple, solve: Solver, spacing: GridSpacing = DEFAULT_SPACING) -> TrimGrid:
    """The process's grid for the plant named by ``key`` (hashable), made on first use."""
    full_key = (key, spacing)
    if full_key not in _GRIDS:
        _GRIDS[full_key] = TrimGrid(solve, spacing)
    return _GRIDS[full_key]


def shared_trims() -> int:
    """Nodes trimmed so far by all the process's shared grids."""
    return sum(grid.trims for grid in _GRIDS.values())


def split_equilibrium(kind: str, value: np.ndarray | None):
    """``(x0, u0)`` of an ``"inside"`` lookup, None otherwise."""
    return (value[:N_STATE].copy(), value[N_STATE:].copy()) if kind == "inside" else None


class TrimMapSetPoint(TrimSetPoint):
    """:class:`~controller.laws.setpoint.TrimSetPoint` with the trims read from a map.

    Same call ``(yc, h_ft) -> (xc, uc)``, altitude band and rules where there is no
    equilibrium (the nodes of a cell all without trim count as no equilibrium; a cell on the
    boundary is trimmed exactly at the command).

    Parameters
    ----------
    params : ModelParams
        The assumed model the controller knows.
    h_quantum_ft, fallback
        As for ``TrimSetPoint``.
    grid : TrimGrid, optional
        Default: the process's shared grid of ``params``.
    """

    def __init__(self, params: ModelParams, h_quantum_ft: float = 10.0, fallback=None, grid: TrimGrid | None = None):
        super().__init__(params, h_quantum_ft, fallback)
        self.grid = grid if grid is not None else model_grid(params)

    def _equilibrium(self, V_fps: float, gamma_rad: float, h_ft: float):
        kind, value = self.grid.lookup(V_fps, gamma_rad, h_ft)
        if kind == "boundary":
            return super()._equilibrium(V_fps, gamma_rad, h_ft)
        found = split_equilibrium(kind, value)
        if found is not None:  # the commanded outputs exactly, as the exact trim has them
            found[0][[IV, IGAMMA, IQ]] = V_fps, gamma_rad, 0.0
        return found, "no trim at any node of the map's cell"


def model_grid(params: ModelParams, spacing: GridSpacing = DEFAULT_SPACING) -> TrimGrid:
    """The process's shared trim grid of the assumed model ``params``."""
    return shared_grid(("model", params), lambda V, g, h: model_equilibrium(params, V, g, h)[0], spacing)
