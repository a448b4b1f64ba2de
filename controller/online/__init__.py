"""The online phase (thesis ch. 5, eqs 126-142): dual heuristic programming every control step.

The utility (``cost``), the RK4 prediction with its exact transition matrices
(``prediction``), modified Rprop (``rprop``), the action and critic updates (``dhp``) and,
beyond the thesis, the online identification of the failure multipliers
(``identification``). Built on ``controller.networks``.
"""
