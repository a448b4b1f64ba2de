"""A JSBSim definition loaded first in a child process, so that one JSBSim cannot load does
not end acfc's own process.

JSBSim 1.3's C++ does not always fail with an exception: a propeller file without its
``C_POWER`` table, or with a word where it reads a number, is a segmentation fault inside
``FGFDMExec.load_model``; an engine file it refuses leaves an ``FGFDMExec`` whose destructor
crashes; a definition that reads a property nothing defines (``FGPropertyValue``'s late
binding) makes the destructor throw, and ``std::terminate`` aborts. None of these reaches
Python, so the first load of a definition (per process, and per version of the file) is made
in a child that loads it, runs JSBSim's initial step once (which evaluates every model and so
every property read), reports what it found and leaves without destroying anything
(``os._exit``). A child that dies by a signal, reports that JSBSim refused the files, or
names properties nothing defines, is bad input: :class:`AircraftDefinitionError`.

A definition that loaded fine is remembered on disk, in ``jsbsim-probed/`` of the acfc cache
folder, by a digest of the JSBSim version and the bytes of every XML file JSBSim may read for it
(its own folder and the engine and systems folders, those of the jsbsim package excepted, which
the version covers): the same files load the same way, so later processes skip the child
(~0.15 s). A cache folder that cannot be written only means the child runs each time.
"""

from __future__ import annotations

import hashlib
import json
import signal
import subprocess
import sys
from pathlib import Path

import jsbsim

from controller.design.design_cache import cache_dir
from fdm_bridge.errors import AircraftDefinitionError

#: Seconds the child may take (a load and one initial step take well under one).
PROBE_TIMEOUT_S = 120.0
_MARK = "acfc-definition-probe "
_CHILD = f"""
import json, os, re, sys
import jsbsim
root, engines, systems, model = sys.argv[1:5]
found = {{"loaded": False, "error": None, "unbound": []}}
try:
    jsbsim.FGJSBBase().debug_lvl = 0
    fdm = jsbsim.FGFDMExec(root_dir=root)
    fdm.set_debug_level(0)
    fdm.set_aircraft_path(".")
    fdm.set_engine_path(engines)
    fdm.set_systems_path(systems)
    found["loaded"] = bool(fdm.load_model(model))
    while found["loaded"] and len(found["unbound"]) < 100:
        try:
            fdm.run_ic()
            break
        except jsbsim.BaseError as exc:
            name = re.search(r"The property (\\S+) does not exist", str(exc))
            if name is None or name[1] in found["unbound"]:
                break
            found["unbound"].append(name[1])
            fdm.get_property_manager().get_node(name[1], True)
except Exception as exc:
    found["error"] = " ".join(str(exc).split())
sys.stdout.write("\\n{_MARK}" + json.dumps(found) + "\\n")
sys.stdout.flush()
os._exit(0)
"""
_CHECKED: set[str] = set()  # digests of definitions loaded fine (files_digest), in this process
PROBED_FOLDER = "jsbsim-probed"


def files_digest(xml: Path, engine_dir: Path, systems_dir: Path) -> str:
    """SHA-256 of the JSBSim version and of every XML file (name and bytes) under the
    definition's folder and the engine and systems folders, but the jsbsim package's own."""
    package = Path(jsbsim.get_default_root_dir()).resolve()
    digest = hashlib.sha256(f"jsbsim {jsbsim.__version__} {xml.name}".encode())
    for folder in dict.fromkeys(f.resolve() for f in (xml.parent, engine_dir, systems_dir)):
        if folder.is_relative_to(package) or not folder.is_dir():
            continue
        for path in sorted(folder.rglob("*.xml")):
            digest.update(str(path.relative_to(folder)).encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


def _remember(key: str) -> None:
    _CHECKED.add(key)
    try:
        folder = cache_dir() / PROBED_FOLDER
        folder.mkdir(parents=True, exist_ok=True)
        (folder / key).touch()
    except OSError:
        pass  # a cache that cannot be written: the next process probes again


def _last_line(text: str) -> str:
    lines = [line.strip() for line in text.splitlines() if line.strip() and not line.startswith(_MARK)]
    return lines[-1][:200] if lines else ""


def probe_definition(root_dir: Path, engine_dir: Path, systems_dir: Path, model: str, xml: Path, where: str) -> None:
    """Load the definition ``model`` (the file ``xml``) in a child process (module docstring);
    ``where`` names the aircraft and its ``plant.toml`` in the errors.

    Raises
    ------
    AircraftDefinitionError
        When JSBSim crashes loading it, refuses it, or finds properties it reads that nothing defines.
    """
    key = files_digest(xml, engine_dir, systems_dir)
    if key in _CHECKED or (cache_dir() / PROBED_FOLDER / key).is_file():
        return
    argv = [sys.executable, "-c", _CHILD, str(root_dir), str(engine_dir), str(systems_dir), model]
    try:
        child = subprocess.run(argv, check=False, capture_output=True, text=True, errors="replace",
                               timeout=PROBE_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise AircraftDefinitionError(f"JSBSim did not load {xml} within {PROBE_TIMEOUT_S:g} s ({where})") from None
    said = _last_line(child.stdout + "\n" + child.stderr)
    if child.returncode < 0:
        name = signal.Signals(-child.returncode).name if -child.returncode in signal.valid_signals() else "a signal"
        raise AircraftDefinitionError(
            f"JSBSim crashed ({name}) loading {xml} ({where})" + (f": {said}" if said else "") + "; one of its "
            "files (the definition, its engine, propeller or system files) lacks or garbles an element JSBSim "
            "reads (a propeller's C_POWER table, say); allowed: files JSBSim loads")
    reports = [line for line in child.stdout.splitlines() if line.startswith(_MARK)]
    if child.returncode != 0 or not reports:
        raise AircraftDefinitionError(f"JSBSim could not load {xml} ({where}): the loading process ended with "
                                      f"exit {child.returncode}" + (f": {said}" if said else ""))
    found = json.loads(reports[-1][len(_MARK):])
    if found["error"] is not None or not found["loaded"]:
        reason = f": {found['error'] or said}" if found["error"] or said else ""
        raise AircraftDefinitionError(f"JSBSim could not load {xml}{reason} ({where})")
    if found["unbound"]:
        raise AircraftDefinitionError(f"{xml}: reads JSBSim properties that nothing defines: "
                                      f"{', '.join(found['unbound'])} ({where}); allowed: a definition that "
                                      f"defines each property it reads, or (a stock aircraft's FlightGear "
                                      f"properties) the property in [jsbsim] flightgear_properties (the wrapper "
                                      f"declares it at 0)")
    _remember(key)
