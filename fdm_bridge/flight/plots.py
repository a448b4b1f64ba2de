"""Thesis-style figures of one or more flights of a scenario (thesis Figs 14-15, 22-42).

Each figure overlays every law's response with the command: velocity and throttle,
flight-path angle and elevator, angle of attack and pitch attitude, altitude, and the
incremental cost J. matplotlib is imported inside :func:`write_figures`, so the closed
loop's import path stays light; its ``Figure`` is used directly (rendered by Agg, no pyplot
and no GUI backend to import), with fixed margins instead of ``tight_layout`` (which draws
every figure twice to measure it) and fast PNG compression. The figures of one panel count
are drawn on one ``Figure``, its curves, legend and labels replaced between them: the axes
and their ticks (most of a draw's cost) are built once, and each file is the image a fresh
figure gives (same pixels).
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from fdm_bridge.flight.logs import atomic_write

#: figure name -> panels, each (column, axis label, command column or None)
FIGURES = {
    "velocity-throttle": (("V_fps", "V [ft/s]", "V_cmd_fps"), ("throttle_norm", "throttle [0..1]", None)),
    "gamma-elevator": (("gamma_deg", "gamma [deg]", "gamma_cmd_deg"), ("elevator_deg", "elevator [deg]", None)),
    "alpha-theta": (("alpha_deg", "alpha [deg]", None), ("theta_deg", "theta [deg]", None)),
    "altitude": (("h_ft", "h [ft]", None),),
    "cost": (("cost", "incremental cost J", None),),
}
_WIDTH_IN = 7.0


def _new_figure(n_panels: int, title: str):
    """A figure of ``n_panels`` stacked axes sharing time, with its title, grid and margins."""
    from matplotlib.figure import Figure

    height_in = 2.6 * n_panels + 0.6
    fig = Figure(figsize=(_WIDTH_IN, height_in))
    axes = fig.subplots(n_panels, 1, sharex=True, squeeze=False)[:, 0]
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title, fontsize=10)
    # margins in inches: tick labels and axis label on the left, the title on top
    fig.subplots_adjust(left=0.9 / _WIDTH_IN, right=1.0 - 0.2 / _WIDTH_IN, bottom=0.55 / height_in,
                        top=1.0 - 0.4 / height_in, hspace=0.12)
    return fig, axes


def _clear(axes) -> None:
    """Remove the curves and the legend of ``axes`` and reset their data limits and colour
    cycle, as on new axes (their ticks, grid, labels and the figure's title stay)."""
    for ax in axes:
        for line in list(ax.lines):
            line.remove()
        if ax.get_legend() is not None:
            ax.get_legend().remove()
        ax.relim()
        ax.set_prop_cycle(None)


def write_figures(flights: dict[str, pd.DataFrame], out_dir: Path, prefix: str, title: str) -> list[Path]:
    """Write the figures of ``FIGURES`` as ``<prefix>-<figure>.png`` in ``out_dir``.

    Parameters
    ----------
    flights : dict
        Legend label (the law) -> flight log (``fdm_bridge.flight.flight_log.LOG_COLUMNS`` and extras).
    out_dir : Path
        Destination folder (exists).
    prefix : str
        File-name prefix, e.g. ``jsbsim`` for a comparison or ``lqr-jsbsim`` for one run.
    title : str
        Figure title (scenario and plant).

    Returns
    -------
    list of Path
        The files written.
    """
    longest = max(flights.values(), key=len)
    figures: dict[int, tuple] = {}  # panel count -> (figure, axes), drawn again for the next figure
    paths = []
    for name, panels in FIGURES.items():
        if len(panels) in figures:
            fig, axes = figures[len(panels)]
            _clear(axes)
        else:
            fig, axes = figures[len(panels)] = _new_figure(len(panels), title)
        for ax, (column, label, command) in zip(axes, panels):
            for law, log in flights.items():
                ax.plot(log["time_s"], log[column], label=law, linewidth=1.4)
            if command is not None:
                ax.plot(longest["time_s"], longest[command], "k--", linewidth=1.0, label="command")
            if column == "alpha_deg" and "fault_alpha_stall_deg" in longest:
                ax.plot(longest["time_s"], longest["alpha_stall_deg"], "r:", linewidth=1.0, label="stall angle")
            ax.set_ylabel(label)
        axes[0].legend(loc="best", fontsize=8)
        path = atomic_write(Path(out_dir) / f"{prefix}-{name}.png", lambda tmp, fig=fig: fig.savefig(
            tmp, dpi=110, format="png", pil_kwargs={"compress_level": 1}))
        paths.append(path)
    return paths
