"""Rods at rest: the rod model and its energy (``rod``), the stability thresholds (``stability``),
the inverse statics that make a drawn curve a stable rest (``rest``), and the Gauss quadrature
the rod's integrals use (``gauss``)."""

from .rest import rest_rod, rest_rods, rho_s_limits

__all__ = ["rest_rod", "rest_rods", "rho_s_limits"]
