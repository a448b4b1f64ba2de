"""A stock JSBSim aircraft wrapped with acfc's failure system, generated in the cache.

The stock definition (``jsbsim.get_default_root_dir()/aircraft/NAME/NAME.xml``, never copied
into the repository nor edited) is read, the failure system of ``fault_system`` is added to
that tree, and the result written as ``NAME/NAME.xml`` under a folder of the acfc cache
(``controller.design.design_cache.cache_dir``: ``$ACFC_CACHE_DIR``, else
``$XDG_CACHE_HOME/acfc``, else ``~/.cache/acfc``) named by a hash of the stock files (the
aircraft, its engines and thrusters), the aircraft's ``plant.toml`` (its file and the settings read
from it, which a tool may have changed: ``tools/stock_throttle_table.py``), the generator's code and
the JSBSim version; with ``[lateral]``, the lateral SAS of ``lateral_sas`` is added too, and
JSBSim's pitch trim is wired in where the stock flight controls ignore it (``pitch_trim``). The
stock ``<output>`` elements are left out (the c172x's wrote ``JSBout172B.csv`` beside the wrapper
and opened sockets on localhost). Files of
the stock aircraft's own folder that its definition loads by name (the c310's ``<autopilot
file="c310ap">``: JSBSim looks for them beside the definition) are copied beside the wrapper. The
folder is written in a temporary sibling and renamed into place, so concurrent flights never
see half a wrapper. JSBSim loads the wrapper with the stock
``engine/`` and ``systems/`` folders as its engine and systems paths; an aircraft shipping its
own engines (``aircraft/NAME/Engines/``, the J3Cub) has that folder copied beside the wrapper,
where JSBSim looks first, and every ``<system file=...>`` is written into the wrapper inline
(the file's ``<system>`` element in the reference's place: the same channels in the same order,
and the lateral SAS can route the pilot's commands of a system's channels, which the J3Cub's
``Systems/Conventional Controls.xml`` holds, its ``<flight_control>`` being empty).
"""

from __future__ import annotations

import atexit
import hashlib
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import jsbsim

from controller.design.design_cache import cache_dir
from fdm_bridge.errors import UnknownAircraftError
from fdm_bridge.plants import (
    definition_files,
    engines,
    fault_system,
    lateral_sas,
    pitch_trim,
    xml_elements,
)
from fdm_bridge.plants.plant_config import PlantConfig

_GENERATOR = tuple(Path(m.__file__) for m in (definition_files, engines, fault_system, lateral_sas, pitch_trim,
                                                xml_elements)) + (
    Path(__file__),)
#: The stock aircraft's own engine folder (JSBSim searches it before the engine path).
OWN_ENGINES = definition_files.OWN_FOLDERS["engine"]


@dataclass(frozen=True)
class DefinitionPaths:
    """Where JSBSim finds an aircraft: its root folder (holding ``model/model.xml``), the
    engine and systems folders, and the model name."""

    root_dir: Path
    engine_dir: Path
    systems_dir: Path
    model: str

    @property
    def xml(self) -> Path:
        """The aircraft definition JSBSim loads."""
        return self.root_dir / self.model / f"{self.model}.xml"


def stock_root() -> Path:
    """The jsbsim package's own data folder (``aircraft/``, ``engine/``, ``systems/``)."""
    return Path(jsbsim.get_default_root_dir())


def stock_definition(cfg: PlantConfig) -> Path:
    """The stock ``NAME.xml`` of ``cfg``'s model.

    Raises
    ------
    UnknownAircraftError
        When the jsbsim package ships no such aircraft (naming those it ships).
    """
    folder = stock_root() / "aircraft"
    xml = folder / cfg.model / f"{cfg.model}.xml"
    if not xml.is_file():
        known = sorted(p.name for p in folder.iterdir() if (p / f"{p.name}.xml").is_file())
        raise UnknownAircraftError(f"{cfg.path}: [jsbsim] model: the jsbsim package ({folder}) has no aircraft "
                               f"'{cfg.model}'; allowed: {', '.join(known)}")
    return xml


def system_files(root: ET.Element, stock_xml: Path) -> list[tuple[ET.Element, Path]]:
    """Each ``<system file=...>`` reference of ``root`` (the parsed ``stock_xml``) and the file
    it names (its own ``Systems/`` first, then the jsbsim package's ``systems/``)."""
    return [(el, definition_files.find_file(stock_xml, el.get("file"), "system", stock_root() / "systems"))
            for el in root.findall("system") if el.get("file")]


def inline_systems(root: ET.Element, stock_xml: Path) -> None:
    """Replace each ``<system file=...>`` of ``root`` (the parsed ``stock_xml``) by the
    ``<system>`` element of its file, in place (module docstring)."""
    for ref, path in system_files(root, stock_xml):
        index = list(root).index(ref)
        root.remove(ref)
        root.insert(index, definition_files.parse_xml(path))


def _own_engine_files(stock_xml: Path) -> list[Path]:
    folder = stock_xml.parent / OWN_ENGINES
    return sorted(folder.glob("*.xml")) if folder.is_dir() else []


def _own_files(root: ET.Element, stock_xml: Path) -> list[Path]:
    """The files of the stock aircraft's folder that a top-level element of its definition loads
    (``file="NAME"``: ``NAME.xml`` beside the definition)."""
    names = sorted({definition_files.file_name(e.get("file")) for e in root if e.get("file")})
    return [stock_xml.parent / n for n in names if (stock_xml.parent / n).is_file()]


def wrapper_key(cfg: PlantConfig, stock_xml: Path) -> str:
    """SHA-256 of everything the wrapper is made of (module docstring).

    Raises
    ------
    AircraftDefinitionError
        When an engine, thruster or system file the stock definition names is not found.
    """
    digest = hashlib.sha256(f"jsbsim {jsbsim.__version__}".encode())
    digest.update(cfg.model_dump_json().encode())
    root = definition_files.parse_xml(stock_xml)
    systems = [path for _, path in system_files(root, stock_xml)]
    files = [stock_xml, *definition_files.engine_files(stock_xml, stock_root() / "engine"),
             *_own_engine_files(stock_xml), *systems, *_own_files(root, stock_xml), cfg.path, *_GENERATOR]
    for path in files:
        digest.update(path.name.encode())
        digest.update(path.read_bytes() if path.is_file() else b"(missing)")
    return digest.hexdigest()


def wrapped_definition(cfg: PlantConfig) -> DefinitionPaths:
    """The wrapper of the stock aircraft of ``cfg``, generated on first use (module docstring).

    Raises
    ------
    PlantConfigError
        When the stock aircraft does not exist, or ``plant.toml`` names a term it lacks.
    AircraftDefinitionError
        When the stock aircraft has no engine or no propeller (named in the stock definition,
        before any wrapper is written), or an engine, thruster or system file it names is not found.
    """
    stock_xml = stock_definition(cfg)
    definition_files.thruster_file(stock_xml, stock_root() / "engine")
    name = f"{cfg.model}-{wrapper_key(cfg, stock_xml)[:24]}"
    cached = _paths(cache_dir() / WRAPPERS / name, cfg)
    if _complete(cached):
        return cached
    tree = ET.ElementTree(definition_files.parse_xml(stock_xml))
    inline_systems(tree.getroot(), stock_xml)
    for output in tree.getroot().findall("output"):  # its data logging and sockets are no part of the plant
        tree.getroot().remove(output)
    pitch_trim.add_pitch_trim(tree.getroot(), cfg.elevator.command_property)
    fault_system.add_failure_system(tree.getroot(), cfg)
    if cfg.lateral is not None:
        lateral_sas.add_lateral_sas(tree.getroot(), cfg.lateral, str(cfg.path))
    ET.indent(tree, space="  ")  # readable (whitespace between elements only)
    try:
        return _written(cached, tree, stock_xml)
    except OSError:  # a cache folder that cannot hold it (a file, read-only): this process's own folder
        return _written(_paths(_private_root() / name, cfg), tree, stock_xml)


WRAPPERS = "jsbsim-wrappers"
_PRIVATE: list[Path] = []  # this process's folder of wrappers, made on first use


def _paths(folder: Path, cfg: PlantConfig) -> DefinitionPaths:
    return DefinitionPaths(folder, stock_root() / "engine", stock_root() / "systems", cfg.model)


def _complete(paths: DefinitionPaths) -> bool:
    """Whether the wrapper at ``paths`` is whole: its definition a well-formed XML file (a cache
    cleaner may have removed files but not folders, a full disk cut a file short)."""
    try:
        ET.parse(paths.xml)
    except (OSError, ET.ParseError):
        return False
    return True


def _private_root() -> Path:
    """A temporary folder of this process, removed at its exit."""
    if not _PRIVATE:
        _PRIVATE.append(Path(tempfile.mkdtemp(prefix="acfc-wrappers-")))
        atexit.register(shutil.rmtree, _PRIVATE[0], True)
    return _PRIVATE[0]


def _written(paths: DefinitionPaths, tree: ET.ElementTree, stock_xml: Path) -> DefinitionPaths:
    """Write the wrapper ``tree`` and the stock folder's own files at ``paths``, in a temporary
    sibling renamed into place (a damaged one there is removed first); ``paths`` once another
    process's complete wrapper lands first."""
    folder = paths.root_dir
    folder.parent.mkdir(parents=True, exist_ok=True)
    if folder.exists() and not _complete(paths):
        shutil.rmtree(folder, ignore_errors=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}-", dir=folder.parent))
    try:
        (tmp / paths.model).mkdir()
        if _own_engine_files(stock_xml):
            shutil.copytree(stock_xml.parent / OWN_ENGINES, tmp / paths.model / OWN_ENGINES)
        for own in _own_files(tree.getroot(), stock_xml):
            shutil.copyfile(own, tmp / paths.model / own.name)
        tree.write(tmp / paths.model / f"{paths.model}.xml", encoding="utf-8", xml_declaration=True)
        os.replace(tmp, folder)
    except OSError:
        if not _complete(paths):  # not another process's wrapper landing first
            raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return paths
