"""``acfc derive-model``'s options checked, the model derived and written, its table printed."""

from __future__ import annotations

import math
import os
import re
from pathlib import Path

from controller.assumed.params import DEFAULT_AIRCRAFT
from controller.errors import ParameterError

_QUALITY = "least squares, "
#: derive-model's options whose value is a list of numbers, which may start with a minus sign.
NUMBER_LIST_OPTIONS = ("--altitudes", "--speeds", "--gammas")
_NEGATIVE_FIRST = re.compile(r"-\.?\d")


def add_derive_parser(sub, func) -> None:
    """``acfc derive-model`` and its options on the ``acfc`` parser's subcommands (no JSBSim
    import until the command runs)."""
    p = sub.add_parser("derive-model", help="identify the assumed model of a JSBSim aircraft from the aircraft")
    p.add_argument("--aircraft", default=DEFAULT_AIRCRAFT,
                   help="an aircraft folder with its plant.toml (and its NAME.xml, or a stock model named there), "
                        "or a stock aircraft of the jsbsim package")
    p.add_argument("--out", help="file to write (default ./NAME_assumed_model.toml)")
    p.add_argument("--altitudes",
                   help="trim altitudes, ft (default: the aircraft's design.toml grid, else 0,4000,8000)")
    p.add_argument("--speeds", help="trim speeds, ft/s (default 100,120,...,280, or for an aircraft that trims at "
                                    "fewer than 4 of them the range it trims at)")
    p.add_argument("--gammas", help="trim flight-path angles, deg (default -3,0,3)")
    p.set_defaults(func=func)


def joined_number_lists(argv: list[str]) -> list[str]:
    """``argv`` with each value of :data:`NUMBER_LIST_OPTIONS` that starts with a minus sign
    joined to its option (``--gammas -3,0,3`` -> ``--gammas=-3,0,3``): argparse takes a separate
    ``-3,0,3`` for an option, not a negative number, and says the option has no value."""
    out: list[str] = []
    for arg in argv:
        if out and out[-1] in NUMBER_LIST_OPTIONS and _NEGATIVE_FIRST.match(arg):
            out[-1] = f"{out[-1]}={arg}"
        else:
            out.append(arg)
    return out


def number_list(option: str, text: str | None, default: tuple[float, ...] | None) -> tuple[float, ...] | None:
    """A comma-separated list of finite numbers (``None``: ``default``); ParameterError otherwise."""
    if text is None:
        return default
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise ParameterError(f"{option} {text!r}: must be comma-separated numbers, e.g. 0,4000,8000") from None
    if not all(map(math.isfinite, values)):
        raise ParameterError(f"{option} {text!r}: must be finite numbers")
    if len(set(values)) != len(values):  # a trim twice weighs its point twice in the fits
        raise ParameterError(f"{option} {text!r}: each value once")
    return values


def derive_command(aircraft: str, out: str | None, altitudes: str | None, speeds: str | None,
                   gammas: str | None) -> None:
    """Derive ``aircraft``'s model on the grid given (or the defaults), write it, print its table.

    Raises
    ------
    ParameterError
        For a bad option, an aircraft without a JSBSim definition, or a grid where it does
        not trim (one line, exit 2).
    """
    from fdm_bridge.derive.derive import (
        DEFAULT_GAMMAS_DEG,
        Grid,
        default_altitudes,
        derive_model,
    )
    from fdm_bridge.errors import AircraftNotFoundError, PlantTrimError
    from fdm_bridge.flight.output_folder import check_output_file

    grid = Grid(
        altitudes_ft=number_list("--altitudes", altitudes, default_altitudes(aircraft)),
        speeds_fps=number_list("--speeds", speeds, None),  # None: derive.default_speeds
        gammas_deg=number_list("--gammas", gammas, DEFAULT_GAMMAS_DEG),
    )
    for option, text, ok, allowed in (("--speeds", speeds, min(grid.speeds_fps or (1.0,)) > 0, "speeds > 0 ft/s"),
                                      ("--altitudes", altitudes, min(grid.altitudes_ft) >= 0, "altitudes >= 0 ft"),
                                      ("--gammas", gammas, max(map(abs, grid.gammas_deg)) < 30, "within +-30 deg")):
        if not ok:
            raise ParameterError(f"{option} {text!r}: allowed: {allowed}")
    path = Path(out or f"{aircraft}_assumed_model.toml")
    if out is not None and out.endswith(("/", os.sep)):
        raise ParameterError(f"--out {out}: names a folder; allowed: a file name, e.g. {out}assumed_model.toml")
    check_output_file(path)  # before the derivation (seconds to a minute): not an error at its end
    try:
        derived = derive_model(aircraft, grid, path)
    except (AircraftNotFoundError, PlantTrimError) as exc:
        raise ParameterError(str(exc)) from None
    for (section, key), (value, source) in derived.entries.items():
        quality = source.split(_QUALITY)[-1] if _QUALITY in source else ""
        print(f"{section + '.' + key:34s} {value:12.6g}  {quality}")
    print(f"\n{derived.trims} trims ({derived.failed} grid conditions without a steady flight) in "
          f"{derived.elapsed_s:.1f} s\nwrote {path}")
