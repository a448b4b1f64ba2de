"""Shipped aircraft data (JSBSim definitions and assumed-model parameters); no code.

Installed as package data so that the aircraft are found independently of the working
directory and of how acfc was installed (``importlib.resources.files("aircraft")``).
"""
