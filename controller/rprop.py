"""Modified resilient backpropagation for online adaptation (method.md section 8).

Rprop (Riedmiller and Braun, 1993; the iRprop- variant of Igel and Huesken, 2000): each
weight moves by its own step in the direction opposite to its gradient's sign; the step
grows x1.2 while the sign holds and shrinks x0.5 when it flips (and that update is skipped).

What is modified, so that the algebraic initialisation is preserved online
(Ferrari and Stengel's requirement; the thesis gives no formula):

1. Steps are relative: each weight's steps are fractions of its own initial magnitude,
   so one configuration serves weights that differ by orders of magnitude (the throttle
   and elevator networks' gains differ by ~100; a step of one size would wipe out the
   small ones, as method.md section 8 reports).
2. Small steps: the maximum step ``step_max`` is a small fraction of that magnitude.
3. Each weight stays within ``bound`` times its initial magnitude of its initial value, so
   no sequence of updates can wash the initialisation out or grow a weight without bound:
   a network's gradients can move by about twice ``bound`` at most (output weight times
   input weight), wherever the aircraft flew.
4. Structure is kept: weights that are zero in the initialised, combined network (the
   blocks that separate feedback, integral and critic sub-networks) have zero steps and
   zero bounds, so combining and adapting commute.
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
        the weight's own initial magnitude ``|w0|``.
    """

    def __init__(self, w0: np.ndarray, step_init: float, step_min: float, step_max: float, bound: float):
        self.w0 = np.array(w0, dtype=float)
        self.mask = self.w0 != 0.0
        size = np.abs(self.w0)
        self.step = step_init * size
        self.step_min, self.step_max, self.limit = step_min * size, step_max * size, bound * size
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
        """``max |w - w0| / bound`` over the weights (0: untouched, 1: one is at its bound)."""
        if not self.mask.any():
            return 0.0
        return float(np.max(np.abs(w - self.w0)[self.mask] / self.limit[self.mask]))
