"""When a flight stops early: the envelope limits and the stall rule of the closed loop.

A run that crosses one of these stops cleanly, keeps its log, and records the reason in its
summary (interfaces.md: a stall or divergence is a result, not an error). Checked after each
logged step:

* **non-finite** state or control, or a numpy floating-point error (trapped with
  ``np.errstate(all="raise")``), or a failure of the plant's own integration;
* **ground**: altitude below ``GROUND_FT`` (an initial altitude at or below it is bad input);
* **stalled past recovery**: the angle of attack above the stall angle in force (the
  assumed model's clean 14 deg, or an ``alpha_stall`` fault's angle once it acts) for more
  than ``STALL_PERSIST_S`` without interruption, or the airspeed below the 1-g stall speed
  in force (eq 72, at the current altitude) for as long. A brief excursion past the stall
  angle from which the law recovers within that time sets the summary's ``stalled`` flag but
  does not stop the run;
* **left the envelope**: ``|gamma| > GAMMA_LIMIT_DEG``, ``|theta| > THETA_LIMIT_DEG``, or the
  airspeed above ``OVERSPEED_FACTOR`` times the maximum level speed at the initial altitude.
"""

from __future__ import annotations

GROUND_FT = 0.0  # the ground, at sea level (the JSBSim plant's terrain is lower: its gear is clear at 0 ft)
GAMMA_LIMIT_DEG = 30.0  # far beyond any climb or descent of a light aircraft's normal flight
THETA_LIMIT_DEG = 45.0  # well past an upset (the FAA's upset definition starts at 25 deg nose up)
STALL_PERSIST_S = 1.0  # a stall held this long is past recovery for these laws (no stall-recovery logic)
# The Bonanza's never-exceed speed, 205 KIAS (~346 ft/s), is ~1.2 times its maximum level
# speed at low altitude (287 ft/s at 3,000 ft for the assumed model).
OVERSPEED_FACTOR = 1.2
