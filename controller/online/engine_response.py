"""The engine's response to the throttle, as the identification of ``adaptive-id`` models it.

The thrust follows a throttle change with a lag that the assumed model does not have, and that
differs between engines and directions. Measured on JSBSim (``tools/engine_response.py``): 63 %
of a 0.1 throttle step after 0.9-1.45 s on the Bonanza, c182, c172p and pa28, like two
first-order lags of 0.5 s in series (:data:`ENGINE_STAGES`, ``IdentificationConfig.engine_lag_s``);
but 0.25 s for a 0.23 step up on the Bonanza, whose governor takes the blade angle along; and
at once on the assumed-model plant. So the identification
(``controller.online.identification``) regresses on the throttle moved a fraction of the way to
its lagged value (:class:`EngineLag`), with one fraction for a throttle moving up and one for
down (:data:`ENGINE_DIRECTIONS`), estimated with the model (prior :data:`ENGINE_FRACTION_PRIOR`,
at once). Either end fixed is biased on the other's engine: the throttle alone reads a throttle
moving faster than the engine as a thrust loss traded against the speed offset (which, with the
law raising the throttle further for a thrust it believes lost, ran the thrust scale to its
bound within 2 s on the stock c182); the lag alone reads an engine that follows at once as
thrust and drag changes.
"""

from __future__ import annotations

import numpy as np

#: The engine's slower response: this many first-order lags of ``engine_lag_s`` each in series.
ENGINE_STAGES = 2
#: The engine fractions' prior value and normalising unit (so that ``prior_std`` 0.3 spans +-0.5).
ENGINE_FRACTION_PRIOR, ENGINE_FRACTION_UNIT = 0.0, 0.5 / 0.3
#: The engine fractions estimated: for a throttle moving up, and down.
ENGINE_DIRECTIONS = ("up", "down")


class EngineLag:
    """The throttle as the slower engine has followed it: :data:`ENGINE_STAGES` first-order lags
    of ``lag_s`` each in series, exactly discretised for steps of ``dt_s`` with the throttle held."""

    def __init__(self, dt_s: float, lag_s: float):
        self._gain = 1.0 - np.exp(-dt_s / lag_s)
        self._stages = None  # the throttle each stage has followed; the first call starts them settled

    def step(self, throttle: float) -> tuple[float, float]:
        """Advance one step with ``throttle`` held; the lagged throttle's mean over the step
        (the trapezoid of its two ends) and its value at the step's end."""
        if self._stages is None:
            self._stages = np.full(ENGINE_STAGES, throttle)
        start = self._stages[-1]
        inflow = throttle
        for i in range(ENGINE_STAGES):
            self._stages[i] += self._gain * (inflow - self._stages[i])
            inflow = self._stages[i]
        return 0.5 * (start + self._stages[-1]), float(self._stages[-1])
