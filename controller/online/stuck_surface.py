"""A control surface that no longer follows its command (for ``adaptive-id``).

The plant measures the elevator's deflection (``observe_sensors``). A healthy, rate-limited
actuator moves whenever its command differs from its position; one that holds still while
the command stays away from it, inside its travel (not on a stop), is stuck. The test: the
measured deflection has changed by at most ``still_rad`` a step, and over ``confirm_s`` of
those steps the law's wanted deflection differed from it by at least ``gap_rad``, the
deflection at least ``gap_rad`` inside both stops (steps where the law wants the surface where
it is neither count nor reset the count); it ends at the first step the surface moves again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class StuckSurfaceConfig:
    """Settings of :class:`StuckSurface` (module docstring)."""

    confirm_s: float = 0.5
    gap_rad: float = math.radians(0.2)
    still_rad: float = 1e-6


class StuckSurface:
    """Whether a surface is stuck, from its wanted and measured deflections (module docstring).

    Parameters
    ----------
    dt_s : float
        Control step.
    limits_rad : (float, float)
        The surface's travel.
    config : StuckSurfaceConfig
    """

    def __init__(self, dt_s: float, limits_rad: tuple[float, float], config: StuckSurfaceConfig = StuckSurfaceConfig()):
        self.config = config
        self._low, self._high = limits_rad
        self._confirm_steps = max(1, round(config.confirm_s / dt_s))
        self._still_steps = 0
        self.stuck = False

    def update(self, wanted_rad: float, measured_before_rad: float, measured_rad: float) -> bool:
        """Take the deflection wanted at the last step, the one measured then and the one
        measured now; whether the surface is stuck now."""
        c = self.config
        still = abs(measured_rad - measured_before_rad) <= c.still_rad
        away = abs(wanted_rad - measured_rad) >= c.gap_rad
        inside = self._low + c.gap_rad <= measured_rad <= self._high - c.gap_rad
        if not still:
            self._still_steps = 0
            self.stuck = False
        elif away and inside:
            self._still_steps += 1
            self.stuck = self.stuck or self._still_steps >= self._confirm_steps
        return self.stuck
