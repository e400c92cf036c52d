"""Ropes in motion: the value types (``model``), the shape's geometry and element integrals,
the assembly of forces, stiffness and energies (``assembly``, whose public names this package
exports), the time steppers (``integrators``) and the rope engine (``engine``)."""

from . import assembly as _assembly
from .assembly import *  # noqa: F403  (the assembly's own __all__, listed once there)

__all__ = list(_assembly.__all__)
