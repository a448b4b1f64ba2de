"""Command shaping: the pilot's command reaches the control law through rate limits.

A step of the pilot's command ``yc`` becomes a ramp of the shaped command at no more than
``V_rate_fps2`` and ``gamma_rate_radps``, set from what the aircraft can do (design.toml):
about the deceleration of the Bonanza at idle power in level flight and the flight-path
rate of a 0.2 g pull-up. The linear laws then act on errors they were designed for
instead of saturating both controls on a large step (thesis case 4 asks for -40 ft/s at
once). The shaped command starts from the flown outputs at the first step; the run's
cost is still scored against the pilot's command (``controller.online.cost``).
"""

from __future__ import annotations

import numpy as np


class CommandShaper:
    """Rate-limited copy of a command ``[V_fps, gamma_rad]``."""

    def __init__(self, V_rate_fps2: float, gamma_rate_radps: float, dt_s: float):
        self.max_step = np.array([V_rate_fps2, gamma_rate_radps]) * dt_s
        self._steps = tuple(zip((-self.max_step).tolist(), self.max_step.tolist()))  # (lowest, highest) per channel
        self.value = None

    def reset(self) -> None:
        self.value = None

    def __call__(self, yc, y) -> np.ndarray:
        """Next shaped command toward ``yc`` (a new array: the shaper never changes one it
        returned); starts from the flown outputs ``y``."""
        if self.value is None:
            self.value = np.asarray(y, float).copy()
        self.value = np.array(rate_limited_floats(self.value.tolist(), np.asarray(yc, float).tolist(), self._steps))
        return self.value


def rate_limited_floats(value, target, steps) -> list[float]:
    """``value`` moved toward ``target`` by at most the steps, ``steps`` the ``(min_step,
    max_step)`` pairs per channel: ``value + np.minimum(np.maximum(target - value, min_step),
    max_step)`` (np.clip's values) in float arithmetic, channel by channel (``min`` and ``max``
    keep their first argument on a tie, as ``np.minimum`` and ``np.maximum`` do; for two
    channels cheaper than a compiled call)."""
    return [v + min(max(t - v, lo), hi) for v, t, (lo, hi) in zip(value, target, steps)]

