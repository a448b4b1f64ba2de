"""Typed exceptions of the bridge (they subclass the built-ins they refine)."""

from controller.errors import ParameterError, TrimError


class PlantError(RuntimeError):
    """A plant could not do what was asked (a JSBSim call failed, a bad command or rate)."""


class PlantTrimError(PlantError, TrimError):
    """The plant has no steady flight at the requested condition (or its trim failed)."""


class EngineStartError(PlantTrimError):
    """JSBSim's engine start (``propulsion/set-running``) left an engine stopped, so its trim,
    which runs the same steady-state engine search, cannot trim the aircraft."""


class UnknownPropertyError(PlantError, KeyError):
    """A JSBSim property that the aircraft does not define (JSBSim would silently create it)."""

    def __str__(self) -> str:  # KeyError quotes its message; keep it a readable sentence
        return str(self.args[0]) if self.args else ""


class FaultError(ValueError):
    """An unknown fault kind, or a fault value outside its allowed range."""


class TrimOffsetError(ParameterError):
    """A fault's ``trim_offset_deg`` that puts the plant's trim deflection plus it outside the
    plant's elevator travel, known once the plant is trimmed (exit 2)."""


class PlantConfigError(ParameterError):
    """An aircraft's plant adapter (``plant.toml``) is missing, malformed or names what its JSBSim
    definition lacks, or a stock aircraft the jsbsim package does not ship (exit 2)."""


class AircraftNotFoundError(PlantError, FileNotFoundError, PlantConfigError):
    """The aircraft folder or its JSBSim definition does not exist (exit 2)."""


class AircraftDefinitionError(PlantError, PlantConfigError):
    """JSBSim cannot load an aircraft's definition (its XML, or the wrapper ``plant.toml``'s
    tables make of a stock one): exit 2, naming the file and JSBSim's reason."""


class UnknownAircraftError(AircraftNotFoundError, PlantConfigError):
    """No folder ``aircraft/NAME/``, or a stock aircraft the jsbsim package does not ship (exit 2)."""
