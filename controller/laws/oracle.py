"""The oracle: the ``lqr`` law redesigned on the true, failed model (a benchmark told the failures)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controller.design.phase import Design
from controller.errors import TrimError
from controller.laws.pi import lqr_law


@dataclass(frozen=True)
class KnownFailure:
    """A failure told to the oracle: from ``t_s`` on, the model parameters ``changes``
    (keywords of ``ModelParams.with_faults``) hold."""

    t_s: float
    changes: dict


class OracleLaw:
    """The ``lqr`` law redesigned on the true, failed model from each failure's onset.

    A benchmark, not a controller anyone could fly: it is told the failures. Before the
    first failure it is the nominal ``lqr``; at each onset it switches to an ``lqr``
    designed at the initial condition on the assumed model with every failure so far
    applied (same ideal model and weights, the failed model's trim for the set point),
    carrying the integral states and the shaped command over. Where the failed model has
    no trim at the initial condition, the previous design is kept (``diagnostics`` says so).
    """

    name = "oracle"

    def __init__(self, design: Design, V_fps: float, h_ft: float, dt_s: float, failures=()):
        self.dt_s = dt_s
        self.phases = [(0.0, lqr_law(design, V_fps, h_ft, dt_s)[0], True)]
        params = design.params
        for t_s in sorted({f.t_s for f in failures}):
            for f in failures:
                if f.t_s == t_s:
                    params = params.with_faults(**f.changes)
            try:
                law, designed = lqr_law(design, V_fps, h_ft, dt_s, params=params)[0], True
            except TrimError:
                law, designed = self.phases[-1][1], False
            if t_s <= 0.0:
                self.phases = [(0.0, law, designed)]
            else:
                self.phases.append((t_s, law, designed))
        self.active = 0

    def reset(self) -> None:
        for _, law, _ in self.phases:
            law.reset()
        self.active = 0

    def step(self, t_s: float, x, h_ft: float, yc) -> np.ndarray:
        while self.active + 1 < len(self.phases) and t_s >= self.phases[self.active + 1][0] - 1e-9:
            self.phases[self.active + 1][1].take_over(self.phases[self.active][1])
            self.active += 1
        return self.phases[self.active][1].step(t_s, x, h_ft, yc)

    def diagnostics(self) -> dict[str, float]:
        return {"oracle_redesigned": float(self.phases[self.active][2])}
