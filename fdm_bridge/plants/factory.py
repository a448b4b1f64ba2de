"""The plants by name: a fresh plant of the aircraft a design was made for."""

from __future__ import annotations

from controller.assumed.params import ModelParams
from fdm_bridge.plants.plant import Plant

#: The plants a scenario can fly (interfaces.md, ``[plant] kind``).
PLANT_KINDS = ("jsbsim", "model")


def make_plant(kind: str, params: ModelParams) -> Plant:
    """A fresh plant of ``PLANT_KINDS`` (JSBSim imported only when asked for).

    Parameters
    ----------
    kind : str
        ``"jsbsim"`` (the JSBSim Bonanza) or ``"model"`` (the assumed model integrated).
    params : ModelParams
        The design's assumed model: the parameters the ``model`` plant integrates.
    """
    if kind == "jsbsim":
        from fdm_bridge.plants.jsbsim_plant import JSBSimPlant

        return JSBSimPlant()
    if kind == "model":
        from fdm_bridge.plants.model_plant import ModelPlant

        return ModelPlant(params)
    raise ValueError(f"unknown plant '{kind}'; allowed: {', '.join(PLANT_KINDS)}")
