"""Every engine of a JSBSim aircraft: how many, and a per-engine property's name for each one.

JSBSim keeps one value per engine of its engine controls and outputs (``FGFCS``:
``fcs/throttle-cmd-norm[i]``, ``fcs/throttle-pos-norm[i]``, ``fcs/mixture-pos-norm[i]``,
``fcs/advance-cmd-norm[i]``; ``FGPropulsion``: ``propulsion/engine[i]/...``); the name without
an index is engine 0's. The controller's one throttle, and a ``plant.toml`` key naming one
engine control, act on every engine alike: the bridge writes the same value to each index,
and reads a power or a thrust as the sum over the engines (the assumed model has one power
plant). With one engine the names are the unindexed ones, unchanged.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

_ENGINE = "propulsion/engine/"
#: A property every JSBSim engine defines (its thruster's thrust), counting the engines.
_THRUST = "thrust-lbs"


def engine_count(root: ET.Element) -> int:
    """The number of ``<propulsion> <engine>`` elements of a parsed JSBSim definition."""
    return len(root.findall("propulsion/engine"))


def engine_property(name: str, i: int) -> str:
    """Engine ``i``'s instance of ``name`` (engine 0's name, without an index):
    ``propulsion/engine/X`` -> ``propulsion/engine[i]/X``, any other ``P`` -> ``P[i]``.

    Raises
    ------
    ValueError
        When ``name`` already has an index (it names one engine, not engine 0's control).
    """
    if "[" in name:
        raise ValueError(f"'{name}' names one engine's instance; give the unindexed name (engine 0's)")
    return f"propulsion/engine[{i}]/{name[len(_ENGINE):]}" if name.startswith(_ENGINE) else f"{name}[{i}]"


def each_engine(name: str, count: int) -> list[str]:
    """``name`` for every one of ``count`` engines (``[name]`` itself for a single engine)."""
    return [name] if count == 1 else [engine_property(name, i) for i in range(count)]


def loaded_count(plant) -> int:
    """The engines of a loaded aircraft (anything with ``has_property``), counted by their thrust."""
    count = 0
    while plant.has_property(f"propulsion/engine[{count}]/{_THRUST}"):
        count += 1
    return count


def set_each(plant, name: str, value: float) -> None:
    """Write ``value`` to ``name`` of every engine of the loaded ``plant`` (``set_property``)."""
    for prop in each_engine(name, max(loaded_count(plant), 1)):
        plant.set_property(prop, value)


def total(plant, name: str) -> float:
    """The sum over the engines of ``name`` (``propulsion/engine/power-hp``, ``.../thrust-lbs``)."""
    props = each_engine(name, max(loaded_count(plant), 1))
    value = plant.get_property(props[0])
    for prop in props[1:]:
        value += plant.get_property(prop)
    return value
