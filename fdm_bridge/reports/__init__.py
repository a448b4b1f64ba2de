"""Reports of the design phase and of the plant against the assumed model (thesis ch. 2, 4, 6).

``design_report`` writes ``acfc design``'s tables and envelope figure; ``plant_vs_model``
compares the JSBSim aircraft with the assumed model point by point. Built on
``fdm_bridge.plants``.
"""
