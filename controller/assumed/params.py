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

from controller.assumed.atmosphere import G0_FPS2
from controller.assumed.failures import MULTIPLIERS, FailureMultipliers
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

#: Gravity within 1 % of standard gravity. Earth's, at any latitude from sea level to the
#: tropopause (the atmosphere model's top), is 31.97-32.26 ft/s^2 (WGS 84's normal gravity,
#: 9.780 m/s^2 at the equator and 9.832 at the poles, less the free-air 3.1e-6 /s^2 per m up
#: to 11 km), within 0.7 % of it. The ISA atmosphere (``controller.assumed.atmosphere``, its
#: own g0) and the JSBSim plant are Earth's: another g is a model of no aircraft flown here
#: (it divides the weight into the mass; g = 1e-3 was designed and, on JSBSim, stalled in 3.7 s).
G_RANGE_FPS2 = (0.99 * G0_FPS2, 1.01 * G0_FPS2)


@dataclass(frozen=True)
class ModelParams:
    """Parameters of the 3-DOF assumed model in internal units (ft, s, slug, lbf, rad).

    Aerodynamic derivatives are per radian, rates non-dimensional with ``c / (2 V)``
    (eqs 147-149). ``failures`` holds the failure multipliers of the fault catalogue
    (``controller.assumed.failures``), 1 for the unfailed aircraft; ``alpha_stall_rad`` is the
    stall angle in force (a fault may move it). ``rate_offsets`` are additive offsets of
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


def _is_aircraft(folder: Path) -> bool:
    return folder.is_dir() and not folder.name.startswith("_") and (folder / "assumed_model.toml").is_file()


def shipped_aircraft() -> list[str]:
    """Names of the aircraft known: the folders of :func:`aircraft_roots` that hold an assumed model."""
    return sorted({p.name for root in aircraft_roots() if root.is_dir() for p in root.iterdir() if _is_aircraft(p)})


def missing_model_note(name: str) -> str:
    """Why ``name`` is no aircraft yet where its folder exists without an assumed model, else ``""``."""
    folders = [root / name for root in aircraft_roots()] if _AIRCRAFT_NAME.fullmatch(name) else []
    folder = next((f for f in folders if f.is_dir() and not _is_aircraft(f)), None)
    return "" if folder is None else (f" (its folder {folder} has no assumed_model.toml yet: acfc derive-model "
                                      f"--aircraft {name} writes it)")


def aircraft_dir(name: str = DEFAULT_AIRCRAFT) -> Path:
    """Folder of one aircraft, the first of :func:`aircraft_roots` that has it; raises
    ParameterError when none does (a name is a folder name: letters, digits, ``_`` and ``-``,
    never a path)."""
    if _AIRCRAFT_NAME.fullmatch(name):
        for root in aircraft_roots():
            if (root / name).is_dir():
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
    path = Path(path) if path is not None else aircraft_dir(aircraft) / "assumed_model.toml"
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
    # a hinged surface turned past 90 deg faces the flow backwards (plant.toml's angles are bounded alike)
    if not -math.pi / 2.0 <= values["elevator_min_rad"] < 0:
        raise ParameterError(f"{path}: 'controls.elevator_min_deg' must be >= -90 and < 0 (trailing edge up), got "
                             f"{data['controls']['elevator_min_deg']['value']!r}")
    if not values["elevator_max_rad"] <= math.pi / 2.0:
        raise ParameterError(f"{path}: 'controls.elevator_max_deg' must be > 0 and <= 90 (trailing edge down), got "
                             f"{data['controls']['elevator_max_deg']['value']!r}")
    if not 0.0 <= values["lapse_offset"] < 1.0:
        raise ParameterError(f"{path}: 'propulsion.lapse_offset' must be >= 0 and < 1 (the Gagg-Ferrar lapse's "
                             f"c: the power left where the density ratio is c is none), got {values['lapse_offset']}")
    if not values["prop_efficiency"] <= 1.0:
        raise ParameterError(f"{path}: 'propulsion.prop_efficiency' must be > 0 and <= 1 (the share of the shaft "
                             f"power the propeller turns into thrust power), got {values['prop_efficiency']}")
    if not values["alpha_stall_rad"] < math.pi / 2.0:
        raise ParameterError(f"{path}: 'lift.alpha_stall_deg' must be < 90, got {data['lift']['alpha_stall_deg']['value']!r}")
    _check_pitch_and_gravity(path, values)
    if values["post_stall_slope_ratio"] < 0.0:
        raise ParameterError(f"{path}: 'lift.post_stall_slope_ratio' must be >= 0 (the lift falls past the stall, "
                             f"at this fraction of the lift slope), got {values['post_stall_slope_ratio']}")
    return ModelParams(**values)


def _check_pitch_and_gravity(path: Path, values: dict) -> None:
    """Refuse a gravity that is not Earth's and pitch derivatives of the wrong sign.

    * ``g_fps2`` within :data:`G_RANGE_FPS2`.
    * ``Cm_q < 0``: the pitch damping of a tail, a canard or a wing alone is negative
      (Nelson, *Flight Stability and Automatic Control*, 2nd ed., ch. 3, bonanza.md's M3: a
      surface's ``-2 eta V_H CL_alpha,h (l / c)`` holds its arm squared, so it has one sign on
      either side of the CG).
    * ``Cm_q + Cm_alphadot < 0``: ``Cm_alphadot`` alone may be of either sign (a tail's
      downwash lag gives ``deps/dalpha`` times the tail's ``Cm_q``, a fraction of it; a
      canard's downwash on the wing acts the other way; the shipped pa28's fit is +0.029), but
      the two add in the short period's damping (eq 149's q and alpha-dot terms), never positive.
    * ``Cm_de < 0``: positive elevator is the nose-down command in every part of acfc (the
      JSBSim FCS's trailing edge down on a tail, ``controls.elevator_min_deg < 0`` trailing
      edge up, TECS's pitch loop ``controller.laws.tecs``); a canard aircraft's surface is to
      be signed the same way (its trailing edge up positive). A model of the other sign
      designs, and its laws, flown on the JSBSim aircraft, push the nose the wrong way (left
      the envelope in 1.4 s); 0 is no pitch control.
    """
    low, high = G_RANGE_FPS2
    if not low <= values["g_fps2"] <= high:
        raise ParameterError(f"{path}: 'environment.g_fps2' must be {low:.2f}..{high:.2f} ft/s^2 (Earth's gravity, "
                             f"31.97-32.26 at any latitude up to the tropopause, within 1 %), got {values['g_fps2']!r}")
    if not values["Cm_q"] < 0.0:
        raise ParameterError(f"{path}: 'pitch.Cm_q_per_rad' must be < 0 (pitch damping opposes the pitch rate on "
                             f"any aircraft), got {values['Cm_q']!r}")
    if not values["Cm_q"] + values["Cm_alphadot"] < 0.0:
        raise ParameterError(f"{path}: 'pitch.Cm_alphadot_per_rad' must be < -Cm_q_per_rad = {-values['Cm_q']!r} "
                             f"(Cm_q + Cm_alphadot, the short period's pitch damping, is negative), got "
                             f"{values['Cm_alphadot']!r}")
    if not values["Cm_de"] < 0.0:
        raise ParameterError(f"{path}: 'pitch.Cm_de_per_rad' must be < 0 (positive elevator pitches the nose down; "
                             f"a canard's surface is signed trailing edge up positive), got {values['Cm_de']!r}")
