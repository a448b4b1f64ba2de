"""Pilot command profiles and the reference generator of a scenario.

Each command adds a profile to the trim value of its channel (``V_fps`` or ``gamma_deg``);
any number of commands may act on a channel, so a sequence is several commands. The
thesis's code knew only steps at t = 0 (ch. 6.1); the shapes here are those of
JSBSim scripts and PyFME's input generator:

* ``step``:    ``delta`` from ``t_s`` on;
* ``ramp``:    rises linearly from 0 at ``t_s`` to ``delta`` at ``t_s + duration_s``, then holds;
* ``doublet``: ``+delta`` for ``duration_s``, then ``-delta`` for ``duration_s``, then 0;
* ``sine``:    ``delta sin(2 pi (t - t_s) / period_s)`` from ``t_s`` on.

A profile is zero before its start. Times within ``TIME_TOLERANCE_S`` of an edge count as
at the edge, so a step at 5 s is in force at the control step that starts at 5 s although
``100 * 0.05`` is not exactly 5 in floating point.
"""

from __future__ import annotations

import math
from typing import Protocol, Sequence

import numpy as np

TIME_TOLERANCE_S = 1e-9
SHAPES = ("step", "ramp", "doublet", "sine")
#: The duration or period each shape takes beside ``t_s`` and ``delta`` (a step: none).
SHAPE_PARAMETER = {"ramp": "duration_s", "doublet": "duration_s", "sine": "period_s"}
CHANNELS = ("V_fps", "gamma_deg")


class CommandSpec(Protocol):
    """What a profile needs of a command (``fdm_bridge.flight.scenario.Command`` has it)."""

    channel: str
    shape: str
    t_s: float
    delta: float
    duration_s: float | None
    period_s: float | None


def profile_at(cmd: CommandSpec, t_s: float) -> float:
    """:func:`profile` at one time, in scalar arithmetic (the same operations, so the same
    value to the bit, without numpy's per-call cost: the loop asks for it every step)."""
    t = float(t_s) - cmd.t_s
    if not t >= -TIME_TOLERANCE_S:
        return 0.0
    if cmd.shape == "step":
        value = 1.0
    elif cmd.shape == "ramp":
        value = min(max(t / cmd.duration_s, 0.0), 1.0)
    elif cmd.shape == "doublet":
        value = 1.0 if t < cmd.duration_s - TIME_TOLERANCE_S else (
            -1.0 if t < 2.0 * cmd.duration_s - TIME_TOLERANCE_S else 0.0)
    elif cmd.shape == "sine":
        value = float(np.sin(2.0 * math.pi * t / cmd.period_s))  # numpy's sine, as profile()'s
    else:
        raise ValueError(f"unknown command shape '{cmd.shape}'; allowed: {', '.join(SHAPES)}")
    return cmd.delta * value


def profile(cmd: CommandSpec, t_s) -> np.ndarray:
    """Offset added by one command at times ``t_s`` (s), in the channel's unit.

    Parameters
    ----------
    cmd : CommandSpec
        A validated command (its shape's required timing given).
    t_s : array_like
        Times since the start of the run (s).
    """
    t = np.asarray(t_s, dtype=float) - cmd.t_s
    started = t >= -TIME_TOLERANCE_S
    if cmd.shape == "step":
        value = np.ones_like(t)
    elif cmd.shape == "ramp":
        value = np.clip(t / cmd.duration_s, 0.0, 1.0)
    elif cmd.shape == "doublet":
        first = t < cmd.duration_s - TIME_TOLERANCE_S
        second = ~first & (t < 2.0 * cmd.duration_s - TIME_TOLERANCE_S)
        value = np.where(first, 1.0, np.where(second, -1.0, 0.0))
    elif cmd.shape == "sine":
        value = np.sin(2.0 * math.pi * t / cmd.period_s)
    else:
        raise ValueError(f"unknown command shape '{cmd.shape}'; allowed: {', '.join(SHAPES)}")
    return np.where(started, cmd.delta * value, 0.0)


class ReferenceGenerator:
    """Commanded outputs ``yc = [V_fps, gamma_rad]`` of a scenario over time.

    Parameters
    ----------
    V0_fps, gamma0_deg : float
        Trim values the commands add to.
    commands : sequence of CommandSpec
        The scenario's commands, any number per channel.

    Notes
    -----
    Degrees are converted to radians here, once: ``gamma_deg`` commands are summed in deg
    (the file's unit) and the sum is returned in rad.
    """

    def __init__(self, V0_fps: float, gamma0_deg: float, commands: Sequence[CommandSpec]):
        self.V0_fps, self.gamma0_deg = float(V0_fps), float(gamma0_deg)
        self.commands = tuple(commands)
        self._by_channel = {name: tuple(c for c in self.commands if c.channel == name) for name in CHANNELS}

    def channel(self, name: str, t_s) -> np.ndarray:
        """Commanded value of one channel in its file unit (ft/s or deg) at times ``t_s``."""
        if name not in CHANNELS:
            raise ValueError(f"unknown channel '{name}'; allowed: {', '.join(CHANNELS)}")
        base = self.V0_fps if name == "V_fps" else self.gamma0_deg
        total = np.full(np.shape(t_s), base, dtype=float)
        for cmd in self.commands:
            if cmd.channel == name:
                total = total + profile(cmd, t_s)
        return total

    def __call__(self, t_s: float) -> np.ndarray:
        """``yc = [V_fps, gamma_rad]`` at one time (the controller's output vector)."""
        V_fps, gamma_deg = self.V0_fps, self.gamma0_deg
        for cmd in self._by_channel["V_fps"]:
            V_fps = V_fps + profile_at(cmd, t_s)
        for cmd in self._by_channel["gamma_deg"]:
            gamma_deg = gamma_deg + profile_at(cmd, t_s)
        return np.array([V_fps, math.radians(gamma_deg)])

    def last_onset_s(self, name: str) -> float:
        """Start of the channel's last command (0 when it has none): where settling is timed from."""
        return max((c.t_s for c in self.commands if c.channel == name), default=0.0)
