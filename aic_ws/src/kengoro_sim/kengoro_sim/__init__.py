"""Simulated Kengoro muscle modules: module physics (``muscle_module``, plain numpy), the MuJoCo-backed robot
(``simulation``) and the node that stands in for the muscle-module drivers."""
