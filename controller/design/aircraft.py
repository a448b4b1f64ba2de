"""The design of a shipped aircraft: its ``assumed_model.toml`` and ``design.toml`` loaded and
the design phase run on them, once per aircraft and content of those files (in the process,
and on disk across processes: ``controller.design.design_cache``)."""

from __future__ import annotations

import contextlib
import functools
import hashlib

import numpy as np

from controller.assumed.params import DEFAULT_AIRCRAFT, aircraft_dir, load_params
from controller.design.config import load_design_config
from controller.design.design_cache import entry_path, load_design, save_design
from controller.design.phase import Design, run_design
from controller.errors import DesignError, ParameterError, TrimError

#: The files of ``aircraft/<name>/`` that a design is made from.
DESIGN_FILES = ("assumed_model.toml", "design.toml")


def aircraft_design(aircraft: str = DEFAULT_AIRCRAFT) -> Design:
    """The design phase's result for the shipped ``aircraft`` (``controller.design.phase.run_design``).

    Memoised on the aircraft's name and a digest of its :data:`DESIGN_FILES`: an edited file
    is designed again, an unchanged one is not. Across processes the design is read from
    the on-disk cache (``controller.design.design_cache``), built and written there on first
    use of those files' content and of the design code.

    Raises
    ------
    ParameterError
        When the aircraft does not exist, one of its files is invalid (one line naming the
        file and the key), or its numbers, each valid alone, admit no design (no band of
        speeds between the minimum-thrust and the maximum level speed at a grid altitude, a
        design point without a trim, no damping that meets the ideal model, a floating-point
        overflow or invalid operation on them, a root finder or Riccati solver that fails on
        them): one line naming the folder and the reason.
    """
    folder = aircraft_dir(aircraft)
    digest = hashlib.sha256()
    for name in DESIGN_FILES:
        path = folder / name
        digest.update(path.read_bytes() if path.is_file() else b"")  # a missing file: load_* names it
    return _design(aircraft, digest.hexdigest())


@functools.lru_cache(maxsize=8)
def _design(aircraft: str, digest: str) -> Design:
    """The design of ``aircraft`` whose files have the content ``digest`` (the cache key)."""
    folder = aircraft_dir(aircraft)
    params, config = load_params(folder / DESIGN_FILES[0]), load_design_config(folder / DESIGN_FILES[1])
    path, key = entry_path(aircraft, digest)
    design = load_design(path, key, params, config)
    if design is None:
        with numbers_of(aircraft, "design"):
            design = run_design(params, config)
        save_design(path, key, design)
    return design


@contextlib.contextmanager
def numbers_of(aircraft: str, what: str):
    """Run the design phase's computations (``what``: "design", "flight envelope") on the
    numbers of the shipped ``aircraft``'s folder under ``np.errstate`` raising on overflow,
    invalid operations and division by zero; their failures on numbers that pass each file's
    own checks but that no aircraft has (DesignError, TrimError, a floating-point error, scipy's
    root finders and Riccati solvers: ValueError, LinAlgError) become a ParameterError naming
    the folder (exit 2)."""
    try:
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            yield
    except ParameterError:
        raise
    except (DesignError, TrimError, FloatingPointError, ValueError, np.linalg.LinAlgError) as exc:
        raise ParameterError(f"{aircraft_dir(aircraft)}: no {what} can be built from its {' and '.join(DESIGN_FILES)} "
                             f"({type(exc).__name__}: {exc})") from None
