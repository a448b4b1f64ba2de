"""Parameters of the assumed model, loaded from ``aircraft/<name>/assumed_model.toml``.

Each entry of the file is a table ``{value, source}``; a missing source is an error, so every
number the controller uses is traceable. Angles are stored in degrees in the file (the key
says so) and converted to radians here, once.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

from controller.assumed.failures import MULTIPLIERS, FailureMultipliers
from controller.assumed.param_checks import check_values
from controller.errors import ParameterError
from controller.toml_input import read_toml

# (section, key in file, field name, converter to internal units)
_DEG = math.radians
_HP_TO_FTLBFPS = 550.0  # 1 hp = 550 ft lbf / s (definition of the mechanical horsepower)
_SCHEMA = (
    ("geometry", "wing_area_ft2", "S_ft2", float),
    ("geometry", "span_ft", "b_ft", float),
    ("geometry", "mac_ft", "c_ft", float),
    ("mass", "weight_lbf", "W_lbf", float),
    ("mass", "Iyy_slugft2", "Iyy_slugft2", float),
    ("lift", "CL0", "CL0", float),
    ("lift", "CL_alpha_per_rad", "CL_alpha", float),
    ("lift", "CL_alphadot_per_rad", "CL_alphadot", float),
    ("lift", "CL_q_per_rad", "CL_q", float),
    ("lift", "CL_de_per_rad", "CL_de", float),
    ("lift", "alpha_stall_deg", "alpha_stall_rad", _DEG),
    ("lift", "stall_rounding_deg", "stall_rounding_rad", _DEG),
    ("lift", "post_stall_slope_ratio", "post_stall_slope_ratio", float),
    ("drag", "CD0", "CD0", float),
    ("drag", "CDk", "CDk", float),
    ("pitch", "Cm0", "Cm0", float),
    ("pitch", "Cm_alpha_per_rad", "Cm_alpha", float),
    ("pitch", "Cm_alphadot_per_rad", "Cm_alphadot", float),
    ("pitch", "Cm_q_per_rad", "Cm_q", float),
    ("pitch", "Cm_de_per_rad", "Cm_de", float),
    ("pitch", "lift_arm_mac", "lift_arm_mac", float),
    ("propulsion", "power_sl_hp", "power_sl_ftlbfps", lambda hp: hp * _HP_TO_FTLBFPS),
    ("propulsion", "rated_rpm", "rated_rpm", float),
    ("propulsion", "lapse_offset", "lapse_offset", float),
    ("propulsion", "prop_efficiency", "prop_efficiency", float),
    ("propulsion", "static_thrust_lbf", "static_thrust_lbf", float),
    ("propulsion", "prop_diameter_ft", "prop_diameter_ft", float),
    ("controls", "elevator_min_deg", "elevator_min_rad", _DEG),
    ("controls", "elevator_max_deg", "elevator_max_rad", _DEG),
    ("controls", "elevator_rate_dps", "elevator_rate_radps", _DEG),
    ("environment", "g_fps2", "g_fps2", float),
)

#: Bound of every number's magnitude in its file unit (the largest of the shipped aircraft's is
#: the Bonanza's weight, 3,400 lbf).
MAX_MAGNITUDE = 1e6

_POSITIVE = (
    "S_ft2", "b_ft", "c_ft", "W_lbf", "Iyy_slugft2", "CL_alpha", "CD0", "CDk", "power_sl_ftlbfps",
    "rated_rpm", "prop_efficiency", "static_thrust_lbf", "prop_diameter_ft", "elevator_max_rad",
    "elevator_rate_radps", "g_fps2", "alpha_stall_rad", "stall_rounding_rad",
)


@dataclass(frozen=True)
class ModelParams:
    """Parameters of the 3-DOF assumed model in internal units (ft, s, slug, lbf, rad).

    Aerodynamic derivatives are per radian, rates non-dimensional with ``c / (2 V)``
    (eqs 147-149). ``failures`` holds the failure multipliers of the fault catalogue
    (``controller.assumed.failures``), 1 for the unfailed aircraft; ``alpha_stall_rad`` is the
    stall angle in force (a fault may move it). ``lift_arm_mac`` is the pitching moment of
    the static lift about the CG per unit of lift coefficient (``dCm / dCL``, the arm of the
    point the lift acts at ahead of the CG in mean chords; 0 where it acts at the CG): the
    share ``lift_arm_mac CL_alpha`` of ``Cm_alpha`` that a lift-slope failure moves
    (``controller.assumed.model.failed_terms``). ``rate_offsets`` are additive offsets of
    ``[dV/dt (ft/s^2), dgamma/dt (rad/s), dq/dt (rad/s^2)]``: what a real aircraft differs
    by beyond the multipliers, learnt online (``controller.online.identification``); 0 as designed.
    """

    S_ft2: float
    b_ft: float
    c_ft: float
    W_lbf: float
    Iyy_slugft2: float
    CL0: float
    CL_alpha: float
    CL_alphadot: float
    CL_q: float
    CL_de: float
    alpha_stall_rad: float
    stall_rounding_rad: float
    post_stall_slope_ratio: float
    CD0: float
    CDk: float
    Cm0: float
    Cm_alpha: float
    Cm_alphadot: float
    Cm_q: float
    Cm_de: float
    lift_arm_mac: float
    power_sl_ftlbfps: float
    rated_rpm: float
    lapse_offset: float
    prop_efficiency: float
    static_thrust_lbf: float
    prop_diameter_ft: float
    elevator_min_rad: float
    elevator_max_rad: float
    elevator_rate_radps: float
    g_fps2: float
    failures: FailureMultipliers = field(default_factory=FailureMultipliers)
    rate_offsets: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def mass_slug(self) -> float:
        """Mass, W / g."""
        return self.W_lbf / self.g_fps2

    def with_faults(self, **changes: float) -> "ModelParams":
        """Return a copy with failure multipliers or a stall angle set.

        Accepted keywords: the fields of ``FailureMultipliers`` (each >= 0) and
        ``alpha_stall_rad`` (> 0).
        """
        allowed = {*MULTIPLIERS, "alpha_stall_rad"}
        unknown = set(changes) - allowed
        if unknown:
            raise ParameterError(f"unknown fault parameter(s) {sorted(unknown)}; allowed: {sorted(allowed)}")
        for name, value in changes.items():
            if not math.isfinite(value) or value < 0 or (name == "alpha_stall_rad" and value == 0):
                raise ParameterError(f"fault parameter {name} = {value} must be finite and >= 0")
        multipliers = {k: v for k, v in changes.items() if k in MULTIPLIERS}
        stall = {k: v for k, v in changes.items() if k not in MULTIPLIERS}
        return replace(self, failures=replace(self.failures, **multipliers), **stall)


#: The shipped aircraft every loader, plant and command defaults to.
DEFAULT_AIRCRAFT = "bonanza"
#: An aircraft's name: a folder name, never a path, of at most MAX_AIRCRAFT_NAME characters (255 raised OSError).
MAX_AIRCRAFT_NAME = 100
_AIRCRAFT_NAME = re.compile(rf"[A-Za-z0-9][A-Za-z0-9_-]{{0,{MAX_AIRCRAFT_NAME - 1}}}")


#: Extra folders of aircraft folders, searched before the shipped ones (``os.pathsep``-separated).
AIRCRAFT_PATH_VARIABLE = "ACFC_AIRCRAFT_PATH"


def aircraft_root() -> Path:
    """Folder holding the shipped aircraft (``aircraft/`` of the distribution)."""
    from importlib.resources import files

    return Path(str(files("aircraft")))


def aircraft_roots() -> list[Path]:
    """The folders searched for aircraft, in order: those of ``$ACFC_AIRCRAFT_PATH`` (a
    user's own aircraft, without editing the installed package), then the shipped ones."""
    extra = [Path(p) for p in os.environ.get(AIRCRAFT_PATH_VARIABLE, "").split(os.pathsep) if p]
    return [*extra, aircraft_root()]


def _is_folder(path: Path) -> bool:
    """``path.is_dir()``, False also where the system refuses the path (a name too long)."""
    try:
        return path.is_dir()
    except OSError:
        return False


def _is_aircraft(folder: Path) -> bool:
    return (_AIRCRAFT_NAME.fullmatch(folder.name) is not None and _is_folder(folder)
            and (folder / "assumed_model.toml").is_file())


def shipped_aircraft() -> list[str]:
    """Names of the aircraft known: the folders of :func:`aircraft_roots` that hold an assumed
    model, named as an aircraft may be (a folder ``my c182`` is none)."""
    return sorted({p.name for root in aircraft_roots() for p in _folder_entries(root) if _is_aircraft(p)})


def _folder_entries(root: Path) -> list[Path]:
    """What ``root`` holds; nothing where it is no folder or cannot be read."""
    try:
        return list(root.iterdir()) if _is_folder(root) else []
    except OSError:
        return []


def missing_model_note(name: str) -> str:
    """Why ``name`` is no aircraft yet where its folder exists without an assumed model, else ``""``."""
    folders = [root / name for root in aircraft_roots()] if _AIRCRAFT_NAME.fullmatch(name) else []
    folder = next((f for f in folders if _is_folder(f) and not _is_aircraft(f)), None)
    return "" if folder is None else (f" (its folder {folder} has no assumed_model.toml yet: acfc derive-model "
                                      f"--aircraft {name} writes it)")


def aircraft_dir(name: str = DEFAULT_AIRCRAFT) -> Path:
    """Folder of one aircraft, the first of :func:`aircraft_roots` that has it; raises
    ParameterError when none does (a name is a folder name: letters, digits, ``_`` and ``-``,
    never a path)."""
    if _AIRCRAFT_NAME.fullmatch(name):
        for root in aircraft_roots():
            if _is_folder(root / name):
                return root / name
    where = ", ".join(str(r) for r in aircraft_roots())
    raise ParameterError(f"aircraft '{name}' not found in {where}; known: {shipped_aircraft()}")


def load_params(path: str | Path | None = None, aircraft: str = DEFAULT_AIRCRAFT) -> ModelParams:
    """Load and validate an ``assumed_model.toml``.

    Parameters
    ----------
    path : path-like, optional
        The file; default ``aircraft/<aircraft>/assumed_model.toml``.
    aircraft : str
        Name of the shipped aircraft used when ``path`` is not given.

    Raises
    ------
    ParameterError
        One line naming the file, the key and what is allowed.
    """
    if path is None:
        path = aircraft_dir(aircraft) / "assumed_model.toml"
        if not path.is_file():  # a folder not finished
            raise ParameterError(f"aircraft '{aircraft}': no assumed model{missing_model_note(aircraft)}")
    path = Path(path)
    data = read_toml(path, ParameterError, "aircraft model")

    known = {(sec, key) for sec, key, _, _ in _SCHEMA}
    for section, table in data.items():
        if not isinstance(table, dict):
            raise ParameterError(f"{path}: '{section}' must be a table")
        for key in table:
            if (section, key) not in known:
                allowed = sorted(k for s, k, _, _ in _SCHEMA if s == section) or sorted({s for s, *_ in _SCHEMA})
                raise ParameterError(f"{path}: unknown key '{section}.{key}'; allowed: {allowed}")

    values = {}
    for section, key, name, convert in _SCHEMA:
        entry = data.get(section, {}).get(key)
        where = f"{path}: '{section}.{key}'"
        if entry is None:
            raise ParameterError(f"{where} is missing")
        if not isinstance(entry, dict) or set(entry) != {"value", "source"}:
            raise ParameterError(f"{where} must be a table {{value = <number>, source = \"<text>\"}}")
        value, source = entry["value"], entry["source"]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or (
                isinstance(value, float) and not math.isfinite(value)):  # an integer is finite, however long
            raise ParameterError(f"{where}.value must be a finite number, got {value!r}")
        if abs(value) > MAX_MAGNITUDE:  # before any float(): no float holds a TOML integer of 400 digits
            shown = repr(value) if len(repr(value)) <= 40 else f"{repr(value)[:37]}..."
            raise ParameterError(f"{where}.value must be within +-{MAX_MAGNITUDE:g} (no number of an aircraft of "
                                 f"this class is larger in the file's units), got {shown}")
        if not isinstance(source, str) or not source.strip():
            raise ParameterError(f"{where}.source must name where the number comes from")
        values[name] = convert(float(value))
        if name in _POSITIVE and values[name] <= 0:
            raise ParameterError(f"{where}.value must be > 0, got {value!r}")
    check_values(path, values, data)
    return ModelParams(**values)

