"""Kengoro-like robot descriptions: the one place that says what the robot is."""

from .description import RobotDescription, available_models, load_description
from .geometric_model import GeometricModel
from .mjcf import build_mjcf
from .muscle_polynomial import MusclePolynomialModel

__all__ = ['RobotDescription', 'available_models', 'load_description', 'GeometricModel', 'build_mjcf',
           'MusclePolynomialModel']
