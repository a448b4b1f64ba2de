"""The JSBSim aircraft ``derive-model`` measures: its plant, its files and what its controls mean.

An aircraft folder the project's plant drives (its own ``NAME.xml``, as the Bonanza's, or a
``plant.toml`` adapter of a stock definition) is measured through
:class:`fdm_bridge.plants.jsbsim_plant.JSBSimPlant`, so the throttle means what that plant's
throttle means; any other aircraft of the jsbsim package (``c172p``, ``c182``, ``pa28``, ...),
found at run time, through the minimal :class:`fdm_bridge.derive.stock.StockJSBSim`. Beside
the plant: the definition and propeller files (named in the derived file's header and
sources), the elevator's travel and rate as the plant moves it (:func:`elevator_limits`) and
the mass and geometry JSBSim read from the definition's ``<metrics>`` and ``<mass_balance>``
(point masses and fuel as loaded included).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import jsbsim

from controller.assumed.params import aircraft_dir, aircraft_root
from controller.errors import ParameterError
from fdm_bridge.derive.stock import StockJSBSim, stock_definition, stock_root
from fdm_bridge.errors import PlantError
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.definition_files import (
    find_file,
    parse_xml,
    thruster_file,
    xml_number,
)
from fdm_bridge.plants.plant import TrimInfo
from fdm_bridge.plants.plant_config import PLANT_FILE, load_plant_config

ELEVATOR_HOLD_S = 1.5  # long enough for a 60 deg/s actuator to cross the whole travel
_FAR_RAD = 10.0  # an elevator command beyond any travel: the plant clips it to its limit


@dataclass(frozen=True)
class AircraftSource:
    """The plant and the files of one JSBSim aircraft."""

    name: str
    plant: object
    definition: Path
    propeller: Path
    engine: Path
    throttle_meaning: str

    def describe(self) -> str:
        """``<definition> (engine <file>, propeller <file>), jsbsim <version>``."""
        return (f"{_short(self.definition)} (engine {self.engine.name}, propeller {self.propeller.name}), "
                f"jsbsim {jsbsim.__version__}")


def _short(path: Path) -> str:
    """A path relative to the jsbsim package's or this project's data folder, when inside one."""
    for root, label in ((stock_root(), "jsbsim package:"), (aircraft_root().parent, "")):
        try:
            return f"{label}{path.relative_to(root)}"
        except ValueError:
            continue
    return str(path)


def _engine_files(definition: Path) -> tuple[Path, Path]:
    """``(engine, propeller)`` files of the first engine: the aircraft's own ``Engines/`` first
    (this project's layout, and the stock J3Cub's), then the jsbsim package's ``engine/``."""
    engine = parse_xml(definition).find("propulsion/engine")
    if engine is None or not engine.get("file"):
        raise PlantError(f"{definition}: no propulsion/engine element")
    return (find_file(definition, engine.get("file"), "engine", stock_root() / "engine"),
            thruster_file(definition, stock_root() / "engine"))


def _adapted(name: str) -> tuple[Path, str] | None:
    """``(definition, throttle meaning)`` of an aircraft folder that the project's plant drives:
    one with its own ``NAME.xml``, or with a ``plant.toml`` adapter naming a definition (its
    ``[jsbsim] source = "jsbsim"``: the jsbsim package's ``model``); ``None`` otherwise."""
    try:
        folder = aircraft_dir(name)
    except ParameterError:
        return None
    if not (folder / PLANT_FILE).exists():
        own = folder / f"{name}.xml"
        return (own, "fcs/throttle-cmd-norm, the fraction of full-throttle shaft power (the aircraft FCS map)"
                ) if own.is_file() else None
    config = load_plant_config(name)  # the plant's own reader: a malformed file is one line naming it
    meaning = "the fraction of full-throttle shaft power" if config.throttle.meaning == "power_fraction" else "lever"
    meaning = f"fcs/throttle-cmd-norm, {meaning} (plant.toml)"
    if config.jsbsim.source == "jsbsim":
        return stock_definition(config.model), meaning
    own = folder / f"{config.model}.xml"
    return (own, meaning) if own.is_file() else None


def open_aircraft(name: str) -> AircraftSource:
    """The plant and files of aircraft ``name`` (module docstring).

    Raises
    ------
    AircraftNotFoundError
        When neither this project nor the jsbsim package has a definition ``NAME.xml``.
    """
    adapted = _adapted(name)
    if adapted is not None:
        from fdm_bridge.plants.jsbsim_plant import JSBSimPlant

        plant = JSBSimPlant(aircraft=name)
        definition, meaning = adapted
    else:
        plant = StockJSBSim(name)
        definition = plant.definition
        meaning = "fcs/throttle-cmd-norm, JSBSim's throttle lever (the stock FCS; not a fraction of power)"
    engine, propeller = _engine_files(definition)
    return AircraftSource(name, plant, definition, propeller, engine, meaning)


def propeller_diameter_ft(propeller: Path) -> float:
    """``<diameter>`` of the propeller file, in ft (the file states inches)."""
    root = parse_xml(propeller)
    node = root.find("diameter")
    if node is None:
        raise PlantError(f"{propeller}: no <diameter>")
    unit = (node.get("unit") or "IN").upper()
    value = xml_number(root, "diameter", propeller)
    return value / 12.0 if unit == "IN" else value * 3.28084 if unit == "M" else value


def elevator_limits(plant, trim: TrimInfo) -> tuple[float, float, float, bool]:
    """``(min_rad, max_rad, rate_radps, rate_limited)`` of the elevator as the plant moves it.

    The trimmed plant is held in place and commanded far beyond both stops for
    ``ELEVATOR_HOLD_S`` each; the deflections reached are the travel, the fastest change per
    control step over the crossing the rate. ``rate_limited`` is false when the whole travel
    was crossed within one control step (no actuator in the FCS): the rate is then the travel
    per step, the fastest the controller can see. Trim the plant again before flying it.
    """
    plant.set_property(jp.HOLD_DOWN.name, 1.0)
    steps = int(round(ELEVATOR_HOLD_S / plant.dt_s))
    for _ in range(steps):
        plant.step(trim.throttle_norm, -_FAR_RAD)
    positions = [plant.get_property(jp.ELEVATOR_POS.name)]
    for _ in range(steps):
        plant.step(trim.throttle_norm, _FAR_RAD)
        positions.append(plant.get_property(jp.ELEVATOR_POS.name))
    plant.set_property(jp.HOLD_DOWN.name, 0.0)
    lo, hi = positions[0], positions[-1]
    fastest = max(abs(b - a) for a, b in zip(positions, positions[1:]))
    return lo, hi, fastest / plant.dt_s, fastest < 0.999 * (hi - lo)


def mass_and_geometry(plant) -> dict[str, float]:
    """Weight, pitch inertia about the loaded CG, wing area, span and chord as JSBSim read them."""
    g = plant.get_property
    return {
        "weight_lbf": g("inertia/weight-lbs"), "Iyy_slugft2": g("inertia/iyy-slugs_ft2"),
        "wing_area_ft2": g("metrics/Sw-sqft"), "span_ft": g("metrics/bw-ft"), "mac_ft": g("metrics/cbarw-ft"),
    }

