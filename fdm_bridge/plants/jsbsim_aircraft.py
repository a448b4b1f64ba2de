"""The JSBSim aircraft of ``aircraft/<name>/`` loaded, and its properties read and written.

:class:`JSBSimAircraft` finds the aircraft's folder, loads a fresh ``FGFDMExec`` on demand (a
failed JSBSim trim leaves the old one unusable) and reads and writes its properties, refusing
those the aircraft does not define (JSBSim would silently create them) and those the bridge's
catalogue marks read-only. Beside it, the blade-angle range of the aircraft's propeller read
from its files (:func:`propeller_pitch_limits_deg`), :func:`quiet_stdout` for JSBSim's C++
output, JSBSim's frame step and the terrain elevation the plant flies over.
"""

from __future__ import annotations

import os
import sys
import xml.etree.ElementTree as ET
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

import jsbsim

from controller.assumed.params import aircraft_dir
from controller.errors import ParameterError
from fdm_bridge.errors import AircraftNotFoundError, PlantError, UnknownPropertyError
from fdm_bridge.plants import properties as jp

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


def propeller_pitch_limits_deg(folder: Path, name: str) -> tuple[float, float]:
    """Blade-angle range (deg) of the aircraft's propeller, read from its JSBSim files."""
    aircraft = ET.parse(folder / f"{name}.xml").getroot()
    thruster = aircraft.find("propulsion/engine/thruster")
    if thruster is None:
        raise PlantError(f"{folder / (name + '.xml')}: no propulsion/engine/thruster element")
    prop = ET.parse(folder / "Engines" / f"{thruster.get('file')}.xml").getroot()
    return float(prop.findtext("minpitch")), float(prop.findtext("maxpitch"))


class JSBSimAircraft:
    """A JSBSim aircraft definition and its loaded ``FGFDMExec`` (``fdm``, ``None`` until
    :meth:`load`), and the FlightGear output each load adds (``stream``, ``None``: none).

    Parameters
    ----------
    name : str
        Folder name under ``aircraft/`` (found through ``controller.assumed.params.aircraft_dir``,
        independent of the working directory and of how acfc is installed).

    Raises
    ------
    AircraftNotFoundError
        When the aircraft folder or its ``<name>.xml`` does not exist.
    """

    def __init__(self, name: str):
        try:
            self.folder = aircraft_dir(name)
        except ParameterError as exc:
            raise AircraftNotFoundError(str(exc)) from None
        if not (self.folder / f"{name}.xml").is_file():
            raise AircraftNotFoundError(f"{self.folder}: no JSBSim definition {name}.xml")
        self.name = name
        self.fdm = None
        self.stream: FlightGearStream | None = None
        self._nodes: dict[str, object] = {}

    def load(self, settings: dict[str, float]) -> None:
        """Load a fresh FGFDMExec at JSBSim's frame step, add ``stream``'s FlightGear output
        (switched off) and write ``settings`` (property -> value) into it.

        Raises
        ------
        PlantError
            When JSBSim cannot load the aircraft.
        """
        jsbsim.FGJSBBase().debug_lvl = 0  # JSBSim's global level: no startup banner on stdout
        fdm = jsbsim.FGFDMExec(root_dir=str(self.folder.parent))
        fdm.set_debug_level(0)
        fdm.set_aircraft_path(".")
        fdm.set_engine_path(f"{self.name}/Engines")
        try:
            loaded = fdm.load_model(self.name)
        except jsbsim.BaseError as exc:
            raise PlantError(f"JSBSim could not load {self.folder / self.name}.xml: {exc}") from None
        if not loaded:
            raise PlantError(f"JSBSim could not load {self.folder / self.name}.xml")
        fdm.set_dt(FRAME_DT_S)
        if self.stream is not None:
            self.stream.attach(fdm)
        self.fdm, self._nodes = fdm, {}
        for name, value in settings.items():
            self.set_property(name, value)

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
        """:meth:`get_property` of a catalogue entry."""
        return self.node(prop.name).get_double_value()
