"""JSBSim's pitch trim wired into a stock aircraft whose flight controls ignore it.

JSBSim's trim (``simulation/do_simple_trim``, longitudinal and full alike) zeroes the pitch
acceleration with the pitch trim ``fcs/pitch-trim-cmd-norm``, which a definition's pitch
channel is expected to add to the elevator command (the Cessnas' "Pitch Trim Sum"); the plant
then hands the trimmed sum to the elevator command (``JSBSimPlant.trim``). A definition whose
pitch channel leaves it out (the stock dr1's summer has it commented out) gives JSBSim's trim
nothing to move: "qdot doesn't appear to be trimmable" at every speed. The wrapper then inserts,
before the first stock channel, ``fcs/acfc-elevator-sum-norm = clip(elevator + pitch trim, -1, 1)``
and every stock input of the elevator command reads that sum instead (as the lateral SAS routes
the aileron and rudder commands). With the pitch trim at 0 the sum is the command itself, so the
aircraft flies as the stock one.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from fdm_bridge.plants import properties as jp
from fdm_bridge.plants.lateral_sas import FCS_ELEMENTS
from fdm_bridge.plants.xml_elements import element as _el

ELEVATOR_SUM = "fcs/acfc-elevator-sum-norm"


def _inputs(holders: list[ET.Element], name: str) -> list[ET.Element]:
    """Every ``<input>`` of the channels in ``holders`` reading ``name`` (also negated)."""
    return [i for h in holders for i in h.iter("input") if (i.text or "").strip().lstrip("-") == name]


def add_pitch_trim(root: ET.Element, elevator_command: str) -> bool:
    """Route ``elevator_command`` through the pitch-trim sum (module docstring) where no stock
    component of ``root`` (systems written inline) reads the pitch trim; returns whether it did."""
    holders = [el for tag in FCS_ELEMENTS for el in root.findall(tag)]
    if _inputs(holders, jp.PITCH_TRIM_CMD.name) or not (inputs := _inputs(holders, elevator_command)):
        return False
    for element in inputs:
        element.text = ("-" if element.text.strip().startswith("-") else "") + ELEVATOR_SUM
    total = _el("fcs_function", name=ELEVATOR_SUM, children=[
        _el("function", children=[_el("sum", children=[_el("property", elevator_command),
                                                        _el("property", jp.PITCH_TRIM_CMD.name)])]),
        _el("clipto", children=[_el("min", "-1.0"), _el("max", "1.0")])])
    first = next(h for h in holders if h.find("channel") is not None)
    channels = next(i for i, c in enumerate(first) if c.tag == "channel")
    first.insert(channels, _el("channel", name="Pitch trim (acfc)", children=[total]))
    return True
