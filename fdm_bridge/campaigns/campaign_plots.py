"""Campaign figures: cost and success against each varied quantity, one colour per law.

For a numeric quantity: the completed runs' total cost (log scale) against the value, and
the success rate in ``N_BINS`` equal bins of the value (or at each value of a grid with at
most ``N_BINS`` values). For a named quantity (turbulence) or an integer seed: the success
rate per value and the cost of each completed run against its value.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd

from fdm_bridge.flight.logs import atomic_write

N_BINS = 8


def _figure_name(key: str) -> str:
    """``fault[0].scale`` -> ``vary-fault-0-scale.png``."""
    return "vary-" + re.sub(r"[^a-z0-9]+", "-", key.lower()).strip("-") + ".png"


def _plotted(keys: list[str]) -> list[str]:
    """The varied keys that get a figure: all but a derived seed per run beside others (nothing
    to read off it)."""
    return [key for key in keys if key != "plant.seed" or len(keys) == 1]


def figure_names(keys: list[str]) -> list[str]:
    """The file names of the figures :func:`write_campaign_figures` writes for the varied ``keys``."""
    return [_figure_name(key) for key in _plotted(keys)]


def _bins(values: pd.Series) -> tuple[pd.Series, list]:
    """Each value's bin label (its centre) and the labels in order."""
    distinct = np.sort(values.dropna().unique())
    if len(distinct) <= N_BINS:
        return values, list(distinct)
    edges = np.linspace(distinct[0], distinct[-1], N_BINS + 1)
    centres = 0.5 * (edges[:-1] + edges[1:])
    index = np.clip(np.searchsorted(edges, values, side="right") - 1, 0, N_BINS - 1)
    return pd.Series(centres[index], index=values.index), list(centres)


def write_campaign_figures(table: pd.DataFrame, keys: list[str], laws: list[str], folder: Path, title: str) -> list[Path]:
    """Write one figure per varied key into ``folder``; return the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    paths = []
    for key in _plotted(keys):
        numeric = pd.api.types.is_float_dtype(table[key])
        fig, (ax_cost, ax_ok) = plt.subplots(2, 1, figsize=(7, 6), sharex=numeric)
        for i, law in enumerate(laws):
            t = table[table["law"] == law]
            colour = colours[i % len(colours)]
            done = t[t["completed"] == True]  # noqa: E712 (NaN for failed runs)
            if numeric:
                ax_cost.scatter(done[key], done["cost_total"], s=12, color=colour, label=law, alpha=0.7)
                labels, order = _bins(t[key])
                rate = t["success"].groupby(labels).mean().reindex(order)
                ax_ok.plot(order, rate.to_numpy(), "o-", color=colour, label=law)
            else:
                order = list(dict.fromkeys(table[key]))
                positions = {v: j for j, v in enumerate(order)}
                offset = (i - (len(laws) - 1) / 2) * 0.8 / max(len(laws), 1)
                ax_cost.scatter(done[key].map(positions) + offset, done["cost_total"], s=12, color=colour,
                                label=law, alpha=0.7)
                rate = t["success"].groupby(t[key]).mean().reindex(order)
                ax_ok.bar(np.arange(len(order)) + offset, rate.to_numpy(), width=0.8 / max(len(laws), 1),
                          color=colour, label=law)
                for ax in (ax_cost, ax_ok):
                    ax.set_xticks(range(len(order)), [str(v) for v in order])
        if (table["cost_total"].astype(float) > 0).any():
            ax_cost.set_yscale("log")
        ax_cost.set_ylabel("total cost J (completed runs)")
        ax_ok.set_ylabel("success rate")
        ax_ok.set_ylim(-0.05, 1.05)
        ax_ok.set_xlabel(key)
        ax_cost.legend(loc="best", fontsize=8)
        ax_cost.set_title(title)
        for ax in (ax_cost, ax_ok):
            ax.grid(True, alpha=0.3)
        fig.tight_layout()
        path = atomic_write(folder / _figure_name(key), lambda tmp, fig=fig: fig.savefig(tmp, dpi=100, format="png"))
        plt.close(fig)
        paths.append(path)
    return paths
