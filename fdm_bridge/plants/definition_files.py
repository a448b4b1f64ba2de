"""The files a JSBSim aircraft definition names, found where JSBSim finds them.

An ``<engine file=...>``, ``<thruster file=...>`` or ``<system file=...>`` names a file by its
stem or by its name (``"Continental A-65-8"``, ``"Conventional Controls.xml"``: JSBSim adds
``.xml`` when the name has no such extension, and a name may hold spaces), searched first in
the aircraft's own folder (``Engines/``, ``Systems/`` beside ``NAME.xml``, as the stock J3Cub
ships its engine, propeller and flight controls) and then in the engine or systems folder
JSBSim is given (the jsbsim package's ``engine/``, ``systems/``), as JSBSim's
``FGPropulsion::FindFullPathName`` and ``FGFCS::FindFullPathName`` do.
"""

from __future__ import annotations

import functools
import math
import xml.etree.ElementTree as ET
from pathlib import Path

from fdm_bridge.errors import AircraftDefinitionError
from fdm_bridge.plants import properties as jp

#: The aircraft's own folders JSBSim searches first, by the kind of file.
OWN_FOLDERS = {"engine": "Engines", "system": "Systems"}


def parse_xml(path: Path) -> ET.Element:
    """The root element of the XML file ``path`` (a definition, engine, propeller or system).

    Raises
    ------
    AircraftDefinitionError
        When it cannot be read or is not well-formed XML (naming the file and where; exit 2).
    """
    return _parsed(path, _read(path))


def read_xml(path: Path) -> ET.Element:
    """:func:`parse_xml` of ``path``, parsed once a process while the file's bytes stay the
    same (a plant reads its definition and propeller files several times). The tree is shared:
    read it only (a caller that edits one parses its own with :func:`parse_xml`).

    Raises
    ------
    AircraftDefinitionError
        As :func:`parse_xml`.
    """
    return _shared_tree(str(path), _read(path))


def _read(path: Path) -> bytes:
    try:
        return Path(path).read_bytes()
    except OSError as exc:
        raise AircraftDefinitionError(f"{path}: cannot be read ({type(exc).__name__}: {exc})") from None


def _parsed(path: Path, data: bytes) -> ET.Element:
    try:
        return ET.fromstring(data)
    except ET.ParseError as exc:
        raise AircraftDefinitionError(f"{path}: not well-formed XML ({exc}); allowed: a JSBSim XML file") from None
    except UnicodeError as exc:
        raise AircraftDefinitionError(f"{path}: cannot be read ({type(exc).__name__}: {exc})") from None


@functools.lru_cache(maxsize=64)
def _shared_tree(path: str, data: bytes) -> ET.Element:
    """The tree of ``data`` read from ``path``, keyed by both (a changed file is parsed again)."""
    return _parsed(Path(path), data)


def xml_number(root: ET.Element, tag: str, path: Path) -> float:
    """``<tag>`` of ``root`` (parsed from ``path``) as a number; NaN when there is none.

    Raises
    ------
    AircraftDefinitionError
        When its text is not a number.
    """
    text = root.findtext(tag)
    if text is None:
        return float("nan")
    try:
        return float(text)
    except ValueError:
        raise AircraftDefinitionError(f"{path}: <{tag}> {text.strip()[:40]!r} is not a number") from None


def file_name(name: str) -> str:
    """``name`` as JSBSim opens it: ``.xml`` appended unless it already ends so."""
    name = name.strip()
    return name if name.endswith(".xml") else f"{name}.xml"


def find_file(definition: Path, name: str, kind: str, fallback: Path) -> Path:
    """The file ``name`` of ``kind`` (``"engine"``: engines and thrusters; ``"system"``) that
    ``definition`` refers to: in its own folder first, then in ``fallback``.

    Raises
    ------
    AircraftDefinitionError
        When neither folder holds it (naming both; a bad definition: exit 2).
    """
    folders = (definition.parent / OWN_FOLDERS[kind], fallback)
    for folder in folders:
        if (folder / file_name(name)).is_file():
            return folder / file_name(name)
    raise AircraftDefinitionError(f"{definition}: {kind} file '{file_name(name)}' found neither in {folders[0]} "
                                  f"nor in {folders[1]}")


def engine_files(definition: Path, engine_dir: Path) -> list[Path]:
    """Every engine and thruster file of ``definition`` (engines first, in their order)."""
    root = read_xml(definition)
    names = [e.get("file") for e in root.findall("propulsion/engine")]
    names += [t.get("file") for t in root.findall("propulsion/engine/thruster")]
    return [find_file(definition, n, "engine", engine_dir) for n in names if n]


#: Leaf elements of an engine or propeller file that hold names or prose, not numbers (those of
#: the jsbsim package's engine files: property paths, a function's ``<p>``, descriptions).
TEXT_LEAVES = frozenset({"property", "p", "independentVar", "description", "documentation", "controlmap"})


#: A piston engine's sizes (children of ``<piston_engine>``) that JSBSim's reader takes as given:
#: at 0 or below the engine gives no power, and its start leaves it stopped, which the trim then
#: reports as the propeller's (found by fuzzing the Bonanza's ``IO520B.xml``).
PISTON_SIZES = ("displacement", "maxhp")
#: A piston engine's strokes per cycle (``<cycles>``): JSBSim divides its air flow by them.
PISTON_CYCLES = (2.0, 4.0)


def check_engine_numbers(definition: Path, engine_dir: Path) -> None:
    """Every number of the engine and propeller files of ``definition`` is a finite number (a
    table's rows included): JSBSim's engine and propeller readers end the process with a
    segmentation fault on a word where they read a number, and take nan and inf as given; and a
    piston engine's sizes (:data:`PISTON_SIZES`) are positive, its ``<cycles>`` 2 or 4.

    Raises
    ------
    AircraftDefinitionError
        Naming the file, the element, its text and what is allowed.
    """
    for path in engine_files(definition, engine_dir):
        root = read_xml(path)
        for element in root.iter():
            text = (element.text or "").strip()
            if len(element) or not text or element.tag in TEXT_LEAVES:
                continue
            try:
                values = [float(word) for word in text.replace(",", " ").split()]
            except ValueError:
                raise AircraftDefinitionError(f"{path}: <{element.tag}> {text[:40]!r} is not a number; allowed: "
                                              f"numbers (JSBSim's engine and propeller readers need them)") from None
            if not all(map(math.isfinite, values)):
                raise AircraftDefinitionError(f"{path}: <{element.tag}> {text[:40]!r} is not finite; allowed: finite "
                                              f"numbers (JSBSim's readers take nan and inf as given)")
        if root.tag == "piston_engine":
            _check_piston_sizes(root, path)


def _check_piston_sizes(engine: ET.Element, path: Path) -> None:
    """:func:`check_engine_numbers`' rule for the piston engine ``engine`` read from ``path``."""
    given = {tag for tag in (*PISTON_SIZES, "cycles") if engine.find(tag) is not None}  # else JSBSim's default
    for tag in (t for t in PISTON_SIZES if t in given):
        if not xml_number(engine, tag, path) > 0.0:
            raise AircraftDefinitionError(f"{path}: <{tag}> {engine.findtext(tag).strip()}; allowed: a number > 0 "
                                          f"(a piston engine's size: JSBSim's engine gives no power without it)")
    if "cycles" in given and xml_number(engine, "cycles", path) not in PISTON_CYCLES:
        raise AircraftDefinitionError(f"{path}: <cycles> {engine.findtext('cycles').strip()}; allowed: 2 or 4 (a two- "
                                      f"or four-stroke engine: JSBSim divides the air flow by it)")


def thruster_file(definition: Path, engine_dir: Path) -> Path:
    """The propeller file of the engines of ``definition`` (every engine is driven alike:
    ``fdm_bridge.plants.engines``, so they must share it).

    Raises
    ------
    AircraftDefinitionError
        When it has no engine (a glider), no ``propulsion/engine/thruster`` element with a
        file, the engines' propellers differ, the file is not found or is not a propeller
        (a jet's or a rocket's thruster).
    """
    root = read_xml(definition)
    if not root.findall("propulsion/engine"):
        raise AircraftDefinitionError(f"{definition}: no propulsion/engine (a glider or an unpowered body); "
                                      f"allowed: an aircraft with a propeller engine (the throttle is one of acfc's "
                                      f"two controls)")
    files = [t.get("file", "").strip() for t in root.findall("propulsion/engine/thruster")]
    if not files or not all(files):
        raise AircraftDefinitionError(f"{definition}: no propulsion/engine/thruster element with a file")
    names = set(map(file_name, files))
    if len(names) > 1:
        raise AircraftDefinitionError(f"{definition}: the engines' propellers differ ({', '.join(sorted(names))}); "
                                      f"allowed: one propeller on every engine (acfc drives them alike)")
    path = find_file(definition, names.pop(), "engine", engine_dir)
    kind = read_xml(path).tag
    if kind != "propeller":
        raise AircraftDefinitionError(f"{path}: a <{kind}> thruster, not a <propeller> (a jet's or a rocket's); "
                                      f"allowed: engines that drive propellers (the assumed model's thrust is a "
                                      f"propeller's: shaft power times efficiency)")
    return path


def has_retractable_gear(root: ET.Element) -> bool:
    """Whether a ``<contact>`` of the parsed definition ``root`` is retractable (its
    ``<retractable>`` a non-zero number, as JSBSim's ``FGLGear`` reads it; anything else: fixed)."""
    def retractable(contact: ET.Element) -> bool:
        try:
            return float(contact.findtext("retractable", "0")) != 0.0
        except ValueError:
            return False
    return any(map(retractable, root.iter("contact")))


def _outputs_to(root: ET.Element, prefix: str) -> list[str]:
    """The ``<output>`` properties of the parsed definition ``root`` that start with ``prefix``."""
    return [o.text.strip() for o in root.iter("output") if (o.text or "").strip().startswith(prefix)]


def mixture_schedules(root: ET.Element) -> list[str]:
    """The outputs of the parsed definition ``root`` (its systems written inline) that write an
    engine's mixture position: where there are any, the definition schedules the mixture itself
    (the c310's "Automatic Mixture Control")."""
    return _outputs_to(root, jp.MIXTURE_POS.name)


def lever_writers(root: ET.Element) -> list[str]:
    """The outputs of the parsed definition ``root`` (its systems written inline) that write an
    engine's throttle lever: where there are any, the definition manages the lever itself and
    the command ``fcs/throttle-cmd-norm`` does not reach the engine (the p51d's manifold-pressure
    controller, ``Systems/propulsion.xml``, whose loop reads FlightGear's
    ``/engines/engine/mp-inhg``, never set by JSBSim alone: its butterfly stays open)."""
    return _outputs_to(root, jp.THROTTLE_LEVER.name)


def command_writers(root: ET.Element, command: str) -> list[str]:
    """The outputs of the parsed definition ``root`` (its systems written inline) that write the
    throttle command ``command`` (any engine's): where there are any, the definition overwrites
    the controller's throttle every frame (the fokker50's engine control, which copies FlightGear's
    ``/controls/engines/engine/throttle`` into ``fcs/throttle-cmd-norm[i]``)."""
    return _outputs_to(root, command)


#: ``(element path, tag, what it is, whether 0 is allowed)`` of the masses and inertias of a
#: definition: none can be negative, and an aircraft's empty weight and moments of inertia are > 0.
_MASSES = (("mass_balance", "ixx", "moment of inertia", False), ("mass_balance", "iyy", "moment of inertia", False),
           ("mass_balance", "izz", "moment of inertia", False), ("mass_balance", "emptywt", "empty weight", False),
           ("mass_balance/pointmass", "weight", "point mass's weight", True),
           ("propulsion/tank", "capacity", "tank's capacity", True),
           ("propulsion/tank", "contents", "tank's fuel", True))


def check_masses(root: ET.Element, path: Path) -> None:
    """The masses and inertias the parsed definition ``root`` (read from ``path``) states are
    possible: JSBSim flies a negative ``<iyy>`` or ``<emptywt>`` as it is given. Elements
    left out are not checked (JSBSim's defaults apply).

    Raises
    ------
    AircraftDefinitionError
        Naming the file, the element and what is allowed.
    """
    for parent, tag, what, zero in _MASSES:
        for element in root.findall(parent):
            value = xml_number(element, tag, path)
            if value < 0.0 or (value == 0.0 and not zero):  # NaN: the element is not there
                allowed = (f"a number >= 0 (a {what} is never negative)" if zero
                           else f"a number > 0 (an aircraft's {what})")
                raise AircraftDefinitionError(f"{path}: <{parent}><{tag}> {element.findtext(tag).strip()}; allowed: "
                                              f"{allowed}")
