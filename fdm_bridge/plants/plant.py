"""The stepping interface shared by the plants (JSBSim Bonanza, assumed model).

A plant is trimmed once at a flight condition, then stepped at the controller rate with
``[throttle, elevator]`` held over each step; its longitudinal state is read after each step.
Internal units: ft, s, rad; throttle 0..1; elevator positive trailing edge down.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

from controller.assumed.vectors import State

if TYPE_CHECKING:
    from fdm_bridge.plants.faults import ElevatorTravel

CONTROL_DT_S = 0.05  # controller step (20 Hz), the thesis's sampling interval


@dataclass(frozen=True)
class TrimInfo:
    """Result of a plant's trim: the trimmed state and controls.

    Attributes
    ----------
    V_fps, h_ft, gamma_rad : float
        Trimmed true airspeed, altitude, flight-path angle.
    alpha_rad, theta_rad : float
        Angle of attack and pitch attitude at trim.
    throttle_norm : float
        Trim throttle, 0..1.
    elevator_rad : float
        Trim elevator, positive trailing edge down.
    """

    V_fps: float
    h_ft: float
    gamma_rad: float
    alpha_rad: float
    theta_rad: float
    throttle_norm: float
    elevator_rad: float

    @property
    def state(self) -> State:
        """Trim state ``[V, gamma, q = 0, theta]``."""
        return State(self.V_fps, self.gamma_rad, 0.0, self.theta_rad)


@runtime_checkable
class Plant(Protocol):
    """What the closed loop needs from a plant."""

    dt_s: float
    limits: ElevatorTravel  # the elevator travel a stuck elevator's value is checked against

    def trim(self, V_fps: float, h_ft: float, gamma_rad: float = 0.0) -> TrimInfo:
        """Put the plant in steady straight flight; raises a TrimError subclass when impossible."""
        ...

    def step(self, throttle_norm: float, elevator_rad: float) -> None:
        """Hold the controls for ``dt_s`` seconds and advance the plant."""
        ...

    def apply_fault(self, kind: str, value: float | None = None) -> None:
        """Apply a failure of the fault catalogue from now on (``fdm_bridge.plants.faults``)."""
        ...

    def failures_in_force(self) -> dict[str, float]:
        """``{kind: value}`` of the failures applied so far, in the catalogue's units (a stuck
        elevator: its deflection in deg)."""
        ...

    def set_turbulence(self, level: str, seed: int) -> None:
        """Fly in Dryden turbulence of ``level`` drawn with ``seed`` from the next trim
        (``fdm_bridge.plants.turbulence``; ``"none"`` for still air)."""
        ...

    @property
    def V_fps(self) -> float: ...

    @property
    def gamma_rad(self) -> float: ...

    @property
    def q_radps(self) -> float: ...

    @property
    def theta_rad(self) -> float: ...

    @property
    def alpha_rad(self) -> float: ...

    @property
    def air_path_angle_rad(self) -> float:
        """Flight path relative to the air (``gamma_rad`` less the vertical gust's turn)."""
        ...

    @property
    def inertial_speed_fps(self) -> float:
        """Speed over the ground (the airspeed ``V_fps`` less the gusts)."""
        ...

    @property
    def h_ft(self) -> float: ...

    @property
    def time_s(self) -> float: ...

    @property
    def elevator_rad(self) -> float:
        """The actual (actuator) elevator deflection."""
        ...

    def state(self) -> State:
        """The controller's state ``[V, gamma, q, theta]``."""
        ...


def frames_per_step(step_dt_s: float, frame_dt_s: float) -> int:
    """Integer number of simulator frames in one controller step.

    Raises ValueError unless ``step_dt_s`` is a positive whole multiple of ``frame_dt_s``
    (to 1e-9 relative), so a command is never held for a fractional frame.
    """
    if not (step_dt_s > 0 and frame_dt_s > 0):
        raise ValueError(f"time steps must be > 0, got {step_dt_s} s and {frame_dt_s} s")
    ratio = step_dt_s / frame_dt_s
    n = round(ratio)
    if n < 1 or abs(ratio - n) > 1e-9 * ratio:
        raise ValueError(f"step {step_dt_s} s is not a whole number of {frame_dt_s} s frames (ratio {ratio:.6f})")
    return int(n)
