"""The ranges the editor's fields accept, so that a typed value never makes a level the game cannot play.

A value outside its range is refused with one line naming the range (the
gravity field refuses -1e308, which used to crash test-play). The level
loader (:mod:`game.sim.level`) is where the file format's own ranges belong;
until it publishes them, these are the editor's, chosen around the shipped
levels with room to experiment. No pygame here.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Range:
    """Closed interval ``[low, high]`` of one kind of value, with its unit for messages."""

    low: float
    high: float
    unit: str = ""

    def check(self, value: float, what: str) -> float:
        """``value`` when inside the range; else ValueError with a one-line message."""
        if not self.low <= value <= self.high:
            unit = f" {self.unit}" if self.unit else ""
            raise ValueError(f"{what}: {value:g} is outside {self.low:g} to {self.high:g}{unit}")
        return value


#: shipped levels: gravity 900 px/s^2, positions within 0..1280, rho_s 2e-4, margin 60, damping 0.2, drag 1, mass 0.1
LIMITS = {
    "gravity": Range(-5000.0, 5000.0, "px/s^2"),
    "position": Range(-20000.0, 20000.0, "px"),
    "size": Range(1.0, 20000.0, "px"),
    "level size": Range(200.0, 20000.0, "px"),
    "angle": Range(-3600.0, 3600.0, "deg"),
    "par_time": Range(0.1, 3600.0, "s"),
    "max_length": Range(10.0, 100000.0, "px"),
    "margin": Range(1.05, 100.0),
    "rho_s": Range(1e-6, 1.0, "mass/px"),
    "damping": Range(0.0, 10.0),
    "drag": Range(0.0, 100.0, "x critical"),
    "mass": Range(0.001, 1000.0),
    "amplitude": Range(-2000.0, 2000.0, "px"),
    "period": Range(0.2, 600.0, "s"),
    "arcs": Range(1.0, 64.0),
}
