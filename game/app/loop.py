"""The fixed-timestep loop: the world steps at its own fixed ``dt``, frames draw in between.

:class:`FixedClock` is pure bookkeeping (no pygame): it turns the wall time
that passed since the last frame into a whole number of ticks and the
fraction ``alpha`` of the next tick already elapsed, which drawing uses to
interpolate between the last two world states. It never hands out a step
other than the fixed one, and after a long stall (a dragged window, a
breakpoint) it drops time instead of running an ever longer catch-up.

:func:`run` is the window loop of the game: events, ticks, draw, 60 fps.
"""

from __future__ import annotations

from dataclasses import dataclass, field

FRAME_RATE = 60


@dataclass
class FixedClock:
    """Accumulates frame time and releases it in ticks of exactly ``dt`` seconds.

    Attributes
    ----------
    dt : float
        The fixed step (s), the world's.
    max_ticks : int
        Most ticks released by one :meth:`advance`; time beyond is dropped.
    """

    dt: float
    max_ticks: int = 8
    _accumulator: float = field(default=0.0, repr=False)
    dropped: float = field(default=0.0, repr=False)

    def __post_init__(self) -> None:
        if not self.dt > 0.0:
            raise ValueError(f"the fixed step must be > 0 s, got {self.dt}")
        if self.max_ticks < 1:
            raise ValueError("max_ticks must be at least 1")

    def advance(self, elapsed: float) -> int:
        """Add ``elapsed`` seconds of wall time; return how many ticks to run now."""
        self._accumulator += max(0.0, float(elapsed))
        ticks = int(self._accumulator // self.dt)
        if ticks > self.max_ticks:
            self.dropped += (ticks - self.max_ticks) * self.dt
            self._accumulator -= (ticks - self.max_ticks) * self.dt
            ticks = self.max_ticks
        self._accumulator = max(0.0, self._accumulator - ticks * self.dt)
        return ticks

    @property
    def alpha(self) -> float:
        """Fraction in ``[0, 1)`` of the next tick already elapsed (for drawing)."""
        return self._accumulator / self.dt


def run(app, clock=None, frames: int | None = None) -> None:
    """Run ``app`` (see :class:`game.app.application.App`) until it asks to quit.

    Each frame: gather events, let the app run its ticks and draw, flip, then
    wait for the next frame at :data:`FRAME_RATE`. ``frames`` stops after that
    many frames (a smoke test of an install).
    """
    import pygame

    clock = clock or pygame.time.Clock()
    elapsed = 0.0
    done = 0
    while app.running and (frames is None or done < frames):
        done += 1
        app.frame(pygame.event.get(), elapsed)
        pygame.display.flip()
        elapsed = clock.tick(FRAME_RATE) / 1000.0
