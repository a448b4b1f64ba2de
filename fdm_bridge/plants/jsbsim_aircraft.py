"""The JSBSim aircraft of ``aircraft/<name>/`` loaded, and its properties read and written.

:class:`JSBSimAircraft` reads the aircraft's plant adapter (``plant.toml``,
``fdm_bridge.plants.plant_config``), finds its definition (``acfc``: ``aircraft/NAME/NAME.xml``
with ``Engines/``; ``jsbsim``: the stock aircraft wrapped with the failure system,
``fdm_bridge.plants.stock_wrapper``), loads a fresh ``FGFDMExec`` on demand (a failed JSBSim
trim leaves the old one unusable) and reads and writes its properties, refusing those the
aircraft does not define (JSBSim would silently create them) and those the bridge's catalogue
marks read-only. Beside it, the aircraft's propeller file (:func:`propeller_limits`: blade-angle
and governed-rpm range), :func:`quiet_stdout` for JSBSim's C++ output, JSBSim's frame step and
the terrain elevation the plant flies over. An aircraft of several engines has every engine
driven alike (``fdm_bridge.plants.engines``: ``engines`` counts them); one with retractable
gear (``definition_files.has_retractable_gear``) flies with it up: the trim retracts it, as
for the cruise and climb every scenario flies.
"""

from __future__ import annotations

import os
import sys
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING

import jsbsim

from fdm_bridge.errors import (
    AircraftDefinitionError,
    AircraftNotFoundError,
    PlantConfigError,
    UnknownPropertyError,
)
from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.definition_files import (
    check_engine_numbers,
    check_masses,
    has_retractable_gear,
    read_xml,
    thruster_file,
    xml_number,
)
from fdm_bridge.plants.definition_probe import probe_definition
from fdm_bridge.plants.engines import each_engine, engine_count
from fdm_bridge.plants.plant_config import PlantConfig, load_plant_config
from fdm_bridge.plants.stock_wrapper import DefinitionPaths, wrapped_definition

if TYPE_CHECKING:
    from fdm_bridge.plants.flightgear import FlightGearStream

FRAME_DT_S = 1.0 / 120.0  # JSBSim's default integration step
TERRAIN_FT = -1000.0  # terrain elevation (ft above sea level): the gear is clear at h = 0


@contextmanager
def quiet_stdout():
    """Send the process's file descriptor 1 to /dev/null for the duration (C++ output)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as sink:
            os.dup2(sink.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def run_ic(fdm, where: str) -> bool:
    """``fdm.run_ic()``, JSBSim's errors as one line: :class:`AircraftDefinitionError` naming
    ``where`` (a stock system reading a property JSBSim alone never defines, FlightGear's: the
    stock dr1's ``Systems/pushback.xml``, ``/sim/model/pushback/ki``)."""
    try:
        with quiet_stdout():  # JSBSim prints the error there too; it is in the message
            return fdm.run_ic()
    except jsbsim.BaseError as exc:
        reason = " ".join(str(exc).split())
        hint = ("; allowed: the property in [jsbsim] flightgear_properties (the wrapper declares it at 0)"
                if "does not exist" in reason else "")
        raise AircraftDefinitionError(f"JSBSim cannot run {where}: {reason}{hint}") from None


@dataclass(frozen=True)
class PropellerLimits:
    """Blade-angle range (deg) and governed-speed range (rpm, NaN for a fixed pitch) of a propeller file."""

    min_pitch_deg: float
    max_pitch_deg: float
    min_rpm: float
    max_rpm: float


def propeller_limits(paths: DefinitionPaths) -> PropellerLimits:
    """The first engine's propeller limits, read from the aircraft's JSBSim files."""
    path = thruster_file(paths.xml, paths.engine_dir)
    prop = read_xml(path)
    for tag in ("diameter", "ixx"):  # JSBSim takes a missing one for 0: a propeller without thrust or inertia
        if not xml_number(prop, tag, path) > 0.0:
            raise AircraftDefinitionError(f"{path}: <{tag}> {prop.findtext(tag, 'missing').strip()}; allowed: a "
                                          f"number > 0 (JSBSim reads no <{tag}> as 0)")
    values = {k: xml_number(prop, k, path) for k in ("minpitch", "maxpitch", "minrpm", "maxrpm")}
    for low, high, unit in (("minpitch", "maxpitch", "deg"), ("minrpm", "maxrpm", "rpm")):
        if values[low] > values[high]:  # JSBSim flies it: its governor clamps the blade the wrong way round
            raise AircraftDefinitionError(f"{path}: <{low}> {values[low]:g} above <{high}> {values[high]:g} {unit}; "
                                          f"allowed: <{low}> <= <{high}> (equal: a fixed blade angle)")
    return PropellerLimits(*values.values())


def definition_paths(cfg: PlantConfig) -> DefinitionPaths:
    """Where JSBSim finds the aircraft of ``cfg`` (a stock one: its wrapper, generated on first use).

    Raises
    ------
    AircraftNotFoundError
        When an ``acfc`` aircraft's ``<name>.xml`` does not exist.
    """
    if cfg.jsbsim.source == "jsbsim":
        return wrapped_definition(cfg)
    folder = cfg.path.parent
    paths = DefinitionPaths(folder.parent, folder / "Engines", folder / "Systems", cfg.model)
    if not paths.xml.is_file():
        raise AircraftNotFoundError(f"{folder}: no JSBSim definition {cfg.model}.xml ({cfg.path}: [jsbsim] source 'acfc')")
    return paths


class JSBSimAircraft:
    """A JSBSim aircraft definition and its loaded ``FGFDMExec`` (``fdm``, ``None`` until
    :meth:`load`), and the FlightGear output each load adds (``stream``, ``None``: none).

    Parameters
    ----------
    name : str
        Folder name under ``aircraft/`` (found through ``controller.assumed.params.aircraft_dir``,
        independent of the working directory and of how acfc is installed), holding ``plant.toml``.

    Raises
    ------
    PlantConfigError
        For an unknown aircraft, a missing or bad ``plant.toml``, or a stock aircraft the jsbsim
        package does not ship.
    AircraftNotFoundError
        When an ``acfc`` aircraft's ``<name>.xml`` does not exist.
    """

    def __init__(self, name: str):
        self.config = load_plant_config(name)
        self.paths = definition_paths(self.config)
        self.name = name
        check_engine_numbers(self.paths.xml, self.paths.engine_dir)
        self.propeller = propeller_limits(self.paths)
        definition = read_xml(self.paths.xml)
        check_masses(definition, self.paths.xml)
        self.engines = engine_count(definition)
        self.retractable_gear = has_retractable_gear(definition)
        self.fdm = None
        self.stream: FlightGearStream | None = None
        self._nodes: dict[str, object] = {}
        probe_definition(self.paths.root_dir, self.paths.engine_dir, self.paths.systems_dir, self.paths.model,
                         self.paths.xml, f"aircraft '{name}', {self.config.path}")

    def load(self, settings: dict[str, float]) -> None:
        """Load a fresh FGFDMExec at JSBSim's frame step, add ``stream``'s FlightGear output
        (switched off) and write ``settings`` (property -> value) into it.

        Raises
        ------
        AircraftDefinitionError
            When JSBSim cannot load the aircraft (a PlantError and bad input: exit 2).
        """
        jsbsim.FGJSBBase().debug_lvl = 0  # JSBSim's global level: no startup banner on stdout
        fdm = jsbsim.FGFDMExec(root_dir=str(self.paths.root_dir))
        fdm.set_debug_level(0)
        fdm.set_aircraft_path(".")
        fdm.set_engine_path(str(self.paths.engine_dir))
        fdm.set_systems_path(str(self.paths.systems_dir))
        try:
            with quiet_stdout():  # JSBSim's load-time notes (the p51d's "already defined"), whatever the level
                loaded = fdm.load_model(self.paths.model)
        except jsbsim.BaseError as exc:
            raise AircraftDefinitionError(f"JSBSim could not load {self.paths.xml}: {' '.join(str(exc).split())} "
                                          f"(aircraft '{self.name}', {self.config.path})") from None
        if not loaded:
            raise AircraftDefinitionError(f"JSBSim could not load {self.paths.xml} (aircraft '{self.name}', "
                                          f"{self.config.path})")
        fdm.set_dt(FRAME_DT_S)
        if self.stream is not None:
            self.stream.attach(fdm)
        self.fdm, self._nodes = fdm, {}
        for name, value in settings.items():
            self.set_property(name, value)

    def run_ic(self) -> bool:
        """:func:`run_ic` of the loaded FDM."""
        return run_ic(self.fdm, f"{self.paths.xml} (aircraft '{self.name}', {self.config.path})")

    def check_definition(self) -> None:
        """Check that the loaded definition has every property ``plant.toml`` and the failure
        catalogue name.

        Raises
        ------
        PlantConfigError
            Naming the aircraft, the key of ``plant.toml`` (or the fault property) and the definition.
        """
        cfg = self.config
        per_engine = [("[mixture] property", cfg.mixture.property)]
        per_engine.append(("[propeller] property", cfg.propeller.property if cfg.propeller.mode == "advance" else None))
        needed = [("[throttle] property", cfg.throttle.property),
                  ("[elevator] command_property", cfg.elevator.command_property),
                  ("[propeller] property", cfg.propeller.property)]
        needed += [(key, p) for key, prop in per_engine if prop is not None for p in self._each_engine(key, prop)]
        needed += [(f"[failures] mechanism '{cfg.failures.mechanism}': fault property", p.name)
                   for p in (*jp.FAULT_MULTIPLIERS.values(), jp.FAULT_ALPHA_STALL, jp.FAULT_ELEVATOR_STUCK,
                             jp.FAULT_ELEVATOR_STUCK_RAD)]
        for key, prop in needed:
            if prop is not None and not self.has_property(prop):
                raise PlantConfigError(f"aircraft '{self.name}' ({cfg.path}): {key} '{prop}' is not defined by "
                                       f"{self.paths.xml}")

    def _each_engine(self, key: str, prop: str) -> list[str]:
        """``prop`` of every engine (``engines.each_engine``); PlantConfigError naming ``key``
        for an indexed name."""
        try:
            return each_engine(prop, self.engines)
        except ValueError as exc:
            raise PlantConfigError(f"aircraft '{self.name}' ({self.config.path}): {key}: {exc} (the bridge "
                                   f"writes it to each of the {self.engines} engines)") from None

    def node(self, name: str):
        """The loaded FDM's property node ``name``; raises UnknownPropertyError if it does not exist."""
        node = self._nodes.get(name)
        if node is None:
            node = self.fdm.get_property_manager().get_node(name, False)
            if node is None:
                raise UnknownPropertyError(f"JSBSim property '{name}' is not defined by aircraft '{self.name}'")
            self._nodes[name] = node
        return node

    def has_property(self, name: str) -> bool:
        """Whether the loaded aircraft defines the property ``name``."""
        return self.fdm.get_property_manager().hasNode(name)

    def get_property(self, name: str) -> float:
        """Read a JSBSim property; raises UnknownPropertyError if it does not exist."""
        return self.node(name).get_double_value()

    def set_property(self, name: str, value: float) -> None:
        """Write an existing JSBSim property.

        Raises
        ------
        UnknownPropertyError
            When the property does not exist (JSBSim would silently create it), or when it is
            in the bridge's catalogue but not marked writable.
        """
        known = jp.CATALOGUE.get(name)
        if known is not None and not known.writable:
            raise UnknownPropertyError(f"JSBSim property '{name}' is read-only for the bridge")
        self.node(name)  # existence check
        self.fdm[name] = float(value)  # through FGFDMExec: C++ exceptions become Python ones

    def set(self, prop: jp.JSBSimProperty, value: float) -> None:
        """:meth:`set_property` of a catalogue entry."""
        self.set_property(prop.name, value)

    def get(self, prop: jp.JSBSimProperty) -> float:
        """:meth:`get_property` of a catalogue entry (the plant reads a dozen a step: a node
        already looked up is read at once)."""
        node = self._nodes.get(prop.name)
        return (self.node(prop.name) if node is None else node).get_double_value()
