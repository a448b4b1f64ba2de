"""Modified resilient backpropagation for online adaptation (method.md section 8).

Rprop (Riedmiller and Braun, 1993; the iRprop- variant of Igel and Huesken, 2000): each
weight moves by its own step in the direction opposite to its gradient's sign; the step
grows x1.2 while the sign holds and shrinks x0.5 when it flips (and that update is skipped).

What is modified, so that the algebraic initialisation is preserved online
(Ferrari and Stengel's requirement; the thesis gives no formula):

1. Steps are relative: a block's steps are fractions of the RMS of its initial weights, so
   one configuration serves blocks whose weights differ by orders of magnitude.
2. Small steps: the maximum step ``step_max`` is a small fraction of that RMS.
3. Each weight stays within ``bound`` (a fraction of the block RMS) of its initial value,
   so no sequence of updates can wash the initialisation out or grow a weight without bound.
4. Structure is kept: weights that are zero in the initialised, combined network (the
   blocks that separate feedback, integral and critic sub-networks) are never adapted, so
   combining and adapting commute.
"""

from __future__ import annotations

import numpy as np

GROW, SHRINK = 1.2, 0.5


class ModifiedRprop:
    """Rprop state of one weight array.

    Parameters
    ----------
    w0 : ndarray
        Initial weights (kept for the bound).
    step_init, step_min, step_max, bound : float
        Initial, minimum and maximum step and the bound on ``|w - w0|``, each as a fraction of
        the RMS of the block's non-zero initial weights.
    """

    def __init__(self, w0: np.ndarray, step_init: float, step_min: float, step_max: float, bound: float):
        self.w0 = np.array(w0, dtype=float)
        self.mask = self.w0 != 0.0
        rms = float(np.sqrt(np.mean(self.w0[self.mask] ** 2))) if self.mask.any() else 0.0
        self.step = np.where(self.mask, step_init * rms, 0.0)
        self.step_min, self.step_max, self.limit = step_min * rms, step_max * rms, bound * rms
        self.prev_sign = np.zeros_like(self.w0)

    def update(self, w: np.ndarray, grad: np.ndarray) -> np.ndarray:
        """Return the weights after one step against ``grad`` (masked, bounded)."""
        sign = np.sign(grad) * self.mask
        agree = sign * self.prev_sign
        self.step = np.where(agree > 0, np.minimum(self.step * GROW, self.step_max), self.step)
        self.step = np.where(agree < 0, np.maximum(self.step * SHRINK, self.step_min), self.step)
        sign = np.where(agree < 0, 0.0, sign)
        self.prev_sign = sign
        w_new = w - sign * self.step
        return np.clip(w_new, self.w0 - self.limit, self.w0 + self.limit)

    def distance(self, w: np.ndarray) -> float:
        """``max |w - w0|`` as a fraction of the bound (0: untouched, 1: at the bound)."""
        return float(np.max(np.abs(w - self.w0)) / self.limit) if self.limit > 0 else 0.0
