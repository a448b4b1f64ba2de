"""Longitudinal modes (phugoid, short period) from eigenvalues, and MIL-F-8785C checks.

Used for the handling-qualities check of the design phase (thesis Table 1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: MIL-F-8785C, Class I, terminal flight phase (thesis Table 1).
ZETA_PHUGOID_MIN = 0.04
ZETA_SHORT_PERIOD_MIN = 0.35
ZETA_SHORT_PERIOD_MAX = 1.30


@dataclass(frozen=True)
class Mode:
    """Natural frequency (rad/s) and damping ratio of a second-order mode.

    An overdamped mode (two real poles ``p1, p2``) is reported by its equivalent second-order
    values ``wn = sqrt(p1 p2)``, ``zeta = -(p1 + p2) / (2 wn)`` (method.md section 3).
    """

    wn_radps: float
    zeta: float


def mode_of(pair) -> Mode:
    """Frequency and damping of the characteristic polynomial with these two roots."""
    p1, p2 = pair
    prod = float(np.real(p1 * p2))
    total = float(np.real(p1 + p2))
    wn = np.sqrt(prod) if prod > 0 else float("nan")
    return Mode(wn_radps=float(wn), zeta=float(-total / (2.0 * wn)) if prod > 0 else float("nan"))


def _participation(eigvecs: np.ndarray, rows) -> np.ndarray:
    mag = np.abs(eigvecs)
    return mag[list(rows)].sum(axis=0) / mag.sum(axis=0)


def longitudinal_modes(A: np.ndarray, scale: np.ndarray, short_rows, phugoid_rows) -> tuple[Mode, Mode]:
    """Short-period and phugoid modes of a (possibly augmented) longitudinal system matrix.

    Parameters
    ----------
    A : ndarray
        Continuous-time system matrix (4x4 open loop, 6x6 with integrators).
    scale : ndarray
        Typical amplitude of each state, so that eigenvectors are compared in like units.
    short_rows, phugoid_rows : sequence of int
        States that carry the short period (q, and alpha through theta) and the phugoid (V).

    Returns
    -------
    (short_period, phugoid) : tuple of Mode
        The short period is the pair of poles with the largest share of pitch-rate motion;
        the phugoid the pair of the remaining poles with the largest share of speed motion.
    """
    lam, vec = np.linalg.eig(A)
    vec = vec / scale[:, None]
    remaining = list(range(len(lam)))

    def take_pair(rows):
        share = _participation(vec[:, remaining], rows)
        first = remaining[int(np.argmax(share))]
        if abs(lam[first].imag) > 1e-12:
            partner = min((i for i in remaining if i != first), key=lambda i: abs(lam[i] - np.conj(lam[first])))
        else:
            reals = [i for i in remaining if i != first and abs(lam[i].imag) <= 1e-12]
            share_r = _participation(vec[:, reals], rows) if reals else []
            partner = reals[int(np.argmax(share_r))] if reals else None
        pair = (lam[first], lam[partner]) if partner is not None else (lam[first], lam[first])
        for i in (first, partner):
            if i in remaining:
                remaining.remove(i)
        return mode_of(pair)

    short = take_pair(short_rows)
    phugoid = take_pair(phugoid_rows)
    return short, phugoid


def meets_table1(short: Mode, phugoid: Mode) -> bool:
    """MIL-F-8785C Class I terminal phase: zeta_p > 0.04 and 0.35 <= zeta_sp <= 1.30."""
    return bool(
        phugoid.zeta > ZETA_PHUGOID_MIN and ZETA_SHORT_PERIOD_MIN <= short.zeta <= ZETA_SHORT_PERIOD_MAX
    )
