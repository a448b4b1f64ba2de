"""Building JSBSim XML for the wrappers of stock aircraft (``fault_system``, ``lateral_sas``)."""

from __future__ import annotations

import xml.etree.ElementTree as ET


def element(tag: str, text: str | None = None, children=(), **attrs) -> ET.Element:
    """``<tag attrs>text children</tag>``; the text padded with a space on each side, as the
    stock definitions write it."""
    built = ET.Element(tag, {k: str(v) for k, v in attrs.items()})
    if text is not None:
        built.text = f" {text} "
    built.extend(children)
    return built
