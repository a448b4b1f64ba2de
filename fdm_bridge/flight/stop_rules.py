"""The stop rules of ``fdm_bridge.flight.limits`` applied to one measured step."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from controller.assumed.atmosphere import FLOAT_RANGE_FT, stall_speed_float
from controller.assumed.envelope import max_level_speed_fps, stall_speed_fps
from controller.assumed.model import cl_max
from controller.assumed.params import ModelParams
from controller.assumed.vectors import IGAMMA, ITHETA, IV
from fdm_bridge.flight import limits
from fdm_bridge.flight.commands import TIME_TOLERANCE_S
from fdm_bridge.flight.failure_schedule import FaultSchedule
from fdm_bridge.plants.plant import Plant


class Measured(NamedTuple):
    """What the loop measures on the plant at the start of a step (made every step: a tuple).

    Attributes
    ----------
    x : ndarray
        State ``[V, gamma, q, theta]``.
    h_ft : float
        Altitude.
    alpha_rad : float
        Angle of attack.
    """

    x: np.ndarray
    h_ft: float
    alpha_rad: float

    @classmethod
    def read(cls, plant: Plant) -> Measured:
        """The plant's state, altitude and angle of attack now: in one call where the plant
        has a ``measure()`` (the JSBSim plant's, ``fdm_bridge.plants.jsbsim_state``)."""
        measure = getattr(plant, "measure", None)
        if measure is None:
            return cls(plant.state().to_array(), plant.h_ft, plant.alpha_rad)
        V, gamma, q, theta, h_ft, alpha = measure()
        return cls(np.array((V, gamma, q, theta)), h_ft, alpha)

    @property
    def finite(self) -> bool:
        """Whether every measured value is a finite number."""
        return all(map(math.isfinite, self.x.tolist())) and math.isfinite(self.h_ft) and math.isfinite(self.alpha_rad)


@dataclass
class StallWatch:
    """Consecutive time spent past a limit (``limits.STALL_PERSIST_S``)."""

    since_s: float | None = None
    ever: bool = False

    def update(self, past: bool, t_s: float) -> float:
        """Record this step; return how long the limit has been exceeded without a break."""
        if not past:
            self.since_s = None
            return 0.0
        self.ever = True
        if self.since_s is None:
            self.since_s = t_s
        return t_s - self.since_s


class StopRules:
    """The ground, stall and envelope rules (``fdm_bridge.flight.limits``) along one flight.

    Parameters
    ----------
    V_over_fps : float
        Airspeed above which the flight has left the envelope.
    """

    def __init__(self, V_over_fps: float):
        self.V_over_fps = V_over_fps
        self.alpha_watch, self.speed_watch = StallWatch(), StallWatch()
        self._stall_model: tuple[ModelParams | None, float] = (None, math.nan)  # (model, its CL_max)

    @classmethod
    def for_flight(cls, h0_ft: float, params: ModelParams) -> StopRules:
        """The rules of a flight starting at ``h0_ft``: the overspeed limit is
        ``OVERSPEED_FACTOR`` times the assumed model's maximum level speed there."""
        return cls(limits.OVERSPEED_FACTOR * max_level_speed_fps(h0_ft, params))

    @property
    def stalled(self) -> bool:
        """Whether the angle of attack went past the stall angle in force at any step."""
        return self.alpha_watch.ever

    def _cl_max(self, params: ModelParams) -> float:
        """``cl_max(params)``, evaluated again only when the model in force changes."""
        if self._stall_model[0] is not params:
            self._stall_model = (params, cl_max(params))
        return self._stall_model[1]

    def _stall_speed(self, h_ft: float, params: ModelParams) -> float:
        """``stall_speed_fps`` at ``h_ft`` (>= 0), in float arithmetic where that is the same value."""
        if h_ft <= FLOAT_RANGE_FT[1]:
            return stall_speed_float(h_ft, params.W_lbf, params.S_ft2, self._cl_max(params))
        return float(stall_speed_fps(h_ft, params, self._cl_max(params)))

    def check(self, t_s: float, measured: Measured, faults: FaultSchedule) -> str | None:
        """The first rule that the step at ``t_s`` breaks, or None; the stall angle and
        stall speed are those in force (``faults``)."""
        x, h_ft = measured.x, measured.h_ft
        alpha_s = faults.alpha_stall_rad
        past_alpha = self.alpha_watch.update(measured.alpha_rad > alpha_s, t_s)
        V_stall = self._stall_speed(max(h_ft, 0.0), faults.params)
        past_speed = self.speed_watch.update(x[IV] < V_stall, t_s)
        if h_ft < limits.GROUND_FT:
            return f"hit the ground at t = {t_s:.2f} s"
        if past_alpha > limits.STALL_PERSIST_S - TIME_TOLERANCE_S:
            return (f"stalled past recovery: alpha above the stall angle {math.degrees(alpha_s):.1f} deg for "
                    f"{limits.STALL_PERSIST_S:g} s (t = {t_s:.2f} s)")
        if past_speed > limits.STALL_PERSIST_S - TIME_TOLERANCE_S:
            return (f"stalled past recovery: airspeed below the stall speed {V_stall:.1f} ft/s for "
                    f"{limits.STALL_PERSIST_S:g} s (t = {t_s:.2f} s)")
        if abs(math.degrees(x[IGAMMA])) > limits.GAMMA_LIMIT_DEG:
            return f"left the envelope: |gamma| > {limits.GAMMA_LIMIT_DEG:g} deg at t = {t_s:.2f} s"
        if abs(math.degrees(x[ITHETA])) > limits.THETA_LIMIT_DEG:
            return f"left the envelope: |theta| > {limits.THETA_LIMIT_DEG:g} deg at t = {t_s:.2f} s"
        if x[IV] > self.V_over_fps:
            return f"left the envelope: airspeed above {self.V_over_fps:.1f} ft/s at t = {t_s:.2f} s"
        return None
