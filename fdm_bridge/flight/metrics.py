"""Step-response metrics and the run summary (interfaces.md, "Run summary").

For each output channel (speed in ft/s, flight-path angle in deg), with ``y`` the flown
value, ``yc`` the command in force, and the **commanded change** ``D = yc(end) - trim value``:

* **overshoot** (%): the largest excursion of ``y`` beyond the final command in the
  direction of the change, after the channel's last command onset, as a percentage of
  ``|D|``; 0 when ``y`` never passes it. ``None`` (JSON null) when the channel has no net
  commanded change (no command, or a doublet or sine that ends where it started): there is
  nothing to be relative to.
* **settling time** (s): from the channel's last command onset (0 when it has no command)
  to the time after which ``|y - yc|`` stays within the band ``max(5 % |D|, floor)``,
  ``floor`` = 0.5 ft/s or 0.1 deg, to the end of the run. With no net change the band is the
  floor alone, so it times how long the other channel's command disturbs this one. ``None``
  when the run stopped early or the error is outside the band at the end.
* **steady-state error**: the mean of ``y - yc`` over the last 10 % of the flown time
  (signed: negative means below the command).

Also: total incremental cost J (thesis Fig. 25 etc.), minimum airspeed, maximum angle of
attack, and ``stalled`` (alpha went past the stall angle in force at some time).

After those (interfaces.md's keys first, unchanged), tracking and smoothness over the flown log:

* **tracking nMAE** (``V_nmae``, ``gamma_nmae``, dimensionless): the mean of ``|y - yc|`` over
  every logged step, divided by the channel's command range: ``max - min`` of the command
  with the trim value included, or the settling floor above (0.5 ft/s, 0.1 deg) when the
  range is smaller (a channel with no command is divided by its floor). This is the
  normalised mean absolute error with which the TU Delft group around van Kampen compares
  incremental dual-heuristic-programming controllers (IDHP, after Zhou, van Kampen and Chu)
  flying the Cessna Citation: a measure of the whole flight, which gusts do not make
  meaningless as they do an end-of-run error.
* **control smoothness** (``throttle_smoothness`` in throttle-fraction**2,
  ``elevator_smoothness_deg2`` in deg**2): the mean squared increment of the commanded
  control from one step to the next; 0 for a constant control, NaN (null) with fewer than
  two steps.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from fdm_bridge.flight.commands import ReferenceGenerator
from fdm_bridge.flight.loop import Flight

SETTLING_FRACTION = 0.05
SETTLING_FLOOR = {"V": 0.5, "gamma": 0.1}  # ft/s, deg
STEADY_STATE_FRACTION = 0.10
#: Summary keys after interfaces.md's: tracking nMAE and control smoothness (module docstring).
TRACKING_KEYS = ("V_nmae", "gamma_nmae", "throttle_smoothness", "elevator_smoothness_deg2")
_CHANNELS = {"V": ("V_fps", "V_cmd_fps", "V_fps"), "gamma": ("gamma_deg", "gamma_cmd_deg", "gamma_deg")}

#: Keys of the run summary required by interfaces.md, in its order.
SUMMARY_KEYS = (
    "scenario", "law", "plant", "completed", "reason", "end_time_s", "cost_total",
    "V_overshoot_pct", "gamma_overshoot_pct", "V_settling_s", "gamma_settling_s",
    "V_sse_fps", "gamma_sse_deg", "min_V_fps", "max_alpha_deg", "stalled",
)


def overshoot_pct(t_s, y, y_final_cmd: float, change: float, onset_s: float) -> float | None:
    """Overshoot beyond ``y_final_cmd`` in the direction of ``change``, in % of ``|change|``."""
    if abs(change) < 1e-12:
        return None
    after = np.asarray(t_s) >= onset_s
    beyond = (np.asarray(y)[after] - y_final_cmd) * math.copysign(1.0, change)
    return float(max(beyond.max(initial=0.0), 0.0) / abs(change) * 100.0)


def settling_time_s(t_s, error, band: float, onset_s: float) -> float | None:
    """Time from ``onset_s`` after which ``|error| <= band`` to the end; None if not settled."""
    t, e = np.asarray(t_s), np.abs(np.asarray(error))
    if e.size == 0 or e[-1] > band:
        return None
    outside = np.nonzero((e > band) & (t >= onset_s))[0]
    if outside.size == 0:
        return 0.0
    return float(t[outside[-1] + 1] - onset_s)  # the last sample is inside, so this index exists


def steady_state_error(t_s, error, fraction: float = STEADY_STATE_FRACTION) -> float:
    """Mean error over the last ``fraction`` of the flown time."""
    t, e = np.asarray(t_s), np.asarray(error)
    return float(e[t >= t[-1] - fraction * t[-1]].mean())


def tracking_nmae(y, yc, trim_value: float, floor: float) -> float:
    """Mean ``|y - yc|`` over the range of the command, trim included, or ``floor`` if larger."""
    y, yc = np.asarray(y, dtype=float), np.asarray(yc, dtype=float)
    command_range = max(yc.max(), trim_value) - min(yc.min(), trim_value)
    return float(np.abs(y - yc).mean() / max(command_range, floor))


def mean_squared_increment(u) -> float:
    """Mean of the squared step-to-step increments of ``u``; NaN with fewer than two samples."""
    u = np.asarray(u, dtype=float)
    return float(np.mean(np.diff(u) ** 2)) if u.size >= 2 else math.nan


def channel_metrics(log: pd.DataFrame, reference: ReferenceGenerator, channel: str, completed: bool) -> dict:
    """Overshoot, settling time, steady-state error and nMAE of one channel (``"V"`` or ``"gamma"``)."""
    flown, commanded, ref_channel = _CHANNELS[channel]
    t, y, yc = log["time_s"].to_numpy(), log[flown].to_numpy(), log[commanded].to_numpy()
    trim_value = reference.V0_fps if channel == "V" else reference.gamma0_deg
    change = float(yc[-1] - trim_value)
    onset = reference.last_onset_s(ref_channel)
    band = max(SETTLING_FRACTION * abs(change), SETTLING_FLOOR[channel])
    settling = settling_time_s(t, y - yc, band, onset) if completed else None
    return {"overshoot_pct": overshoot_pct(t, y, float(yc[-1]), change, onset), "settling_s": settling,
            "sse": steady_state_error(t, y - yc), "change": change,
            "nmae": tracking_nmae(y, yc, trim_value, SETTLING_FLOOR[channel])}


def _finite_or_none(v):
    return None if isinstance(v, float) and not math.isfinite(v) else v


def summarize(flight: Flight, reference: ReferenceGenerator, scenario: str, law: str, plant: str,
              wall_time_s: float | None = None) -> dict:
    """The run summary: the keys of ``SUMMARY_KEYS`` and a few more (NaN written as null).

    Extra keys: ``V_cmd_change_fps``, ``gamma_cmd_change_deg`` (the commanded changes the
    percentages refer to), ``TRACKING_KEYS`` and ``wall_time_s`` when given.
    """
    log = flight.log
    if log.empty:  # stopped before the first row could be logged
        summary = dict.fromkeys(SUMMARY_KEYS)
        summary.update(scenario=scenario, law=law, plant=plant, completed=False, reason=flight.reason,
                       end_time_s=flight.end_time_s, stalled=flight.stalled)
    else:
        summary = _flown_summary(flight, reference, scenario, law, plant)
    if wall_time_s is not None:
        summary["wall_time_s"] = wall_time_s
    return {k: _finite_or_none(v) for k, v in summary.items()}


def _flown_summary(flight: Flight, reference: ReferenceGenerator, scenario: str, law: str, plant: str) -> dict:
    """:func:`summarize`'s keys of a flight with at least one logged row."""
    log = flight.log
    V = channel_metrics(log, reference, "V", flight.completed)
    g = channel_metrics(log, reference, "gamma", flight.completed)
    return {
        "scenario": scenario, "law": law, "plant": plant, "completed": flight.completed,
        "reason": flight.reason, "end_time_s": flight.end_time_s, "cost_total": float(log["cost"].iloc[-1]),
        "V_overshoot_pct": V["overshoot_pct"], "gamma_overshoot_pct": g["overshoot_pct"],
        "V_settling_s": V["settling_s"], "gamma_settling_s": g["settling_s"],
        "V_sse_fps": V["sse"], "gamma_sse_deg": g["sse"],
        "min_V_fps": float(log["V_fps"].min()), "max_alpha_deg": float(log["alpha_deg"].max()),
        "stalled": flight.stalled,
        "V_cmd_change_fps": V["change"], "gamma_cmd_change_deg": g["change"],
        "V_nmae": V["nmae"], "gamma_nmae": g["nmae"],
        "throttle_smoothness": mean_squared_increment(log["throttle_norm"]),
        "elevator_smoothness_deg2": mean_squared_increment(log["elevator_deg"]),
    }
