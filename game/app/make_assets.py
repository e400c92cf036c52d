"""Generate the game's art and sounds into ``assets/``: ``python -m game.app.make_assets``.

Everything is drawn or synthesised here from code (no third-party files), so
the assets carry the project's licence (``assets/LICENSE.txt``). Images are
drawn at 4x and scaled down with smoothing, which anti-aliases the shapes;
sounds are short mono 16-bit WAVs built from sine partials and filtered
noise. The output is deterministic (one seeded generator), so running the
script again reproduces the committed files.
"""

from __future__ import annotations

import argparse
import math
import os
import wave
from pathlib import Path

import numpy as np

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
import pygame  # noqa: E402

from .assets import ASSET_DIR, IMAGES, SOUNDS  # noqa: E402

SUPER = 4
SAMPLE_RATE = 22050

INK = (38, 30, 44)
ORANGE = (255, 150, 64)
ORANGE_DARK = (214, 98, 38)
CREAM = (255, 238, 214)
STONE = (116, 112, 138)
STONE_DARK = (84, 80, 104)
STONE_LIGHT = (150, 146, 172)
GRASS = (110, 196, 92)
GRASS_DARK = (70, 150, 70)
STEEL = (176, 186, 204)
STEEL_DARK = (96, 104, 126)
GOLD = (255, 212, 72)
RED = (232, 72, 84)


def _canvas(width: int, height: int) -> pygame.Surface:
    surface = pygame.Surface((width * SUPER, height * SUPER), pygame.SRCALPHA)
    surface.fill((0, 0, 0, 0))
    return surface


def _finish(surface: pygame.Surface) -> pygame.Surface:
    width, height = surface.get_size()
    return pygame.transform.smoothscale(surface, (width // SUPER, height // SUPER))


def _s(*values: float):
    return [int(round(v * SUPER)) for v in values]


def character() -> pygame.Surface:
    """A round orange climber with big eyes and two hands, 64x72 (feet at the bottom; no shadow:
    the game draws one only while the climber stands)."""
    surface = _canvas(64, 72)
    pygame.draw.ellipse(surface, INK, _s(18, 54, 12, 14))
    pygame.draw.ellipse(surface, INK, _s(34, 54, 12, 14))
    pygame.draw.ellipse(surface, INK, _s(6, 8, 52, 54))
    pygame.draw.ellipse(surface, ORANGE_DARK, _s(9, 11, 46, 48))
    pygame.draw.ellipse(surface, ORANGE, _s(9, 10, 44, 44))
    pygame.draw.ellipse(surface, (255, 190, 120), _s(16, 14, 18, 12))
    pygame.draw.ellipse(surface, CREAM, _s(18, 36, 28, 18))
    for x in (22, 36):
        pygame.draw.ellipse(surface, INK, _s(x - 1, 20, 12, 16))
        pygame.draw.ellipse(surface, (255, 255, 255), _s(x, 21, 10, 14))
        pygame.draw.ellipse(surface, INK, _s(x + 3, 25, 6, 8))
        pygame.draw.ellipse(surface, (255, 255, 255), _s(x + 5, 26, 2, 3))
    pygame.draw.arc(surface, INK, _s(26, 34, 12, 8), math.pi * 1.1, math.pi * 1.9, SUPER * 2)
    pygame.draw.circle(surface, INK, _s(6, 36), SUPER * 6)
    pygame.draw.circle(surface, ORANGE, _s(6, 36), SUPER * 4)
    pygame.draw.circle(surface, INK, _s(58, 36), SUPER * 6)
    pygame.draw.circle(surface, ORANGE, _s(58, 36), SUPER * 4)
    return _finish(surface)


def block(rng: np.random.Generator) -> pygame.Surface:
    """A 64x64 stone tile with mortar lines and speckle, seamless left-right and top-bottom."""
    surface = _canvas(64, 64)
    surface.fill(STONE)
    rows = [(0, 0), (16, 16), (32, 0), (48, 16)]
    for y, shift in rows:
        for x in range(-32 + shift, 64, 32):
            rect = pygame.Rect(_s(x + 1, y + 1, 30, 14))
            shade = int(rng.integers(-10, 11))
            colour = tuple(int(np.clip(c + shade, 0, 255)) for c in STONE_LIGHT)
            pygame.draw.rect(surface, STONE_DARK, rect, border_radius=3 * SUPER)
            pygame.draw.rect(surface, colour, rect.inflate(-2 * SUPER, -2 * SUPER).move(0, -SUPER),
                             border_radius=3 * SUPER)
    for _ in range(60):
        x, y = rng.uniform(0, 64, 2)
        pygame.draw.circle(surface, STONE_DARK, _s(x, y), int(SUPER * rng.uniform(0.4, 1.0)))
    return _finish(surface)


def grass() -> pygame.Surface:
    """A 64x16 strip of grass for the top edges of blocks (tiles left-right)."""
    surface = _canvas(64, 16)
    pygame.draw.rect(surface, GRASS_DARK, _s(0, 2, 64, 10))
    pygame.draw.rect(surface, GRASS, _s(0, 0, 64, 8))
    for x in range(0, 64, 8):
        pygame.draw.polygon(surface, GRASS_DARK, [_s(x, 10), _s(x + 4, 15), _s(x + 8, 10)])
        pygame.draw.circle(surface, (150, 220, 120), _s(x + 3, 3), SUPER)
    return _finish(surface)


def anchor() -> pygame.Surface:
    """A steel ring bolted to a plate, 40x40, the rope's clamp at the centre."""
    surface = _canvas(40, 40)
    pygame.draw.circle(surface, INK, _s(20, 20), SUPER * 17)
    pygame.draw.circle(surface, STEEL_DARK, _s(20, 20), SUPER * 15)
    pygame.draw.circle(surface, STEEL, _s(19, 19), SUPER * 13)
    pygame.draw.circle(surface, INK, _s(20, 20), SUPER * 8)
    pygame.draw.circle(surface, GOLD, _s(20, 20), SUPER * 6)
    pygame.draw.circle(surface, (255, 240, 170), _s(18, 18), SUPER * 2)
    for angle in range(45, 360, 90):
        x = 20 + 11 * math.cos(math.radians(angle))
        y = 20 + 11 * math.sin(math.radians(angle))
        pygame.draw.circle(surface, STEEL_DARK, _s(x, y), SUPER * 2)
    return _finish(surface)


def goal() -> pygame.Surface:
    """A flag on a pole, 56x96, the pole's foot at the bottom centre."""
    surface = _canvas(56, 96)
    pygame.draw.ellipse(surface, (0, 0, 0, 60), _s(14, 88, 28, 8))
    pygame.draw.rect(surface, INK, _s(25, 6, 6, 88), border_radius=SUPER * 3)
    pygame.draw.rect(surface, (240, 240, 250), _s(26, 8, 4, 84), border_radius=SUPER * 2)
    pygame.draw.circle(surface, INK, _s(28, 8), SUPER * 6)
    pygame.draw.circle(surface, GOLD, _s(28, 8), SUPER * 4)
    wave_points = [(30 + t * 24, 14 + 3 * math.sin(t * math.pi * 2)) for t in np.linspace(0, 1, 12)]
    bottom = [(x, y + 22) for x, y in reversed(wave_points)]
    pygame.draw.polygon(surface, INK, [_s(x, y) for x, y in wave_points + bottom], SUPER * 4)
    pygame.draw.polygon(surface, RED, [_s(x, y) for x, y in wave_points + bottom])
    pygame.draw.circle(surface, (255, 255, 255), _s(42, 25), SUPER * 4)
    pygame.draw.circle(surface, GOLD, _s(42, 25), SUPER * 2)
    pygame.draw.rect(surface, INK, _s(18, 88, 20, 6), border_radius=SUPER * 2)
    return _finish(surface)


def icon() -> pygame.Surface:
    """The window icon, 64x64: the climber's face on a rope loop."""
    surface = _canvas(64, 64)
    pygame.draw.circle(surface, (90, 160, 230), _s(32, 32), SUPER * 31)
    points = [(32 + 20 * math.cos(t) + 6 * t, 30 + 16 * math.sin(t)) for t in np.linspace(-1, 2 * math.pi, 40)]
    pygame.draw.lines(surface, INK, False, [_s(x - 8, y) for x, y in points], SUPER * 4)
    pygame.draw.circle(surface, INK, _s(44, 42), SUPER * 14)
    pygame.draw.circle(surface, ORANGE, _s(44, 42), SUPER * 12)
    for x in (39, 49):
        pygame.draw.circle(surface, (255, 255, 255), _s(x, 39), SUPER * 4)
        pygame.draw.circle(surface, INK, _s(x + 1, 40), SUPER * 2)
    return _finish(surface)


def hills(rng: np.random.Generator) -> pygame.Surface:
    """A 640x200 band of soft hills and trees that tiles left-right (background)."""
    width, height = 640, 200
    surface = _canvas(width, height)
    for layer, (colour, base, amp) in enumerate(
        [((170, 206, 228), 90, 40), ((140, 190, 170), 130, 30), ((110, 170, 140), 160, 22)]
    ):
        phase = rng.uniform(0, 2 * math.pi, 3)
        xs = np.linspace(0, width, 129)
        ys = base - amp * (
            0.6 * np.sin(2 * math.pi * xs / width * (layer + 1) + phase[0])
            + 0.3 * np.sin(2 * math.pi * xs / width * (2 * layer + 3) + phase[1])
            + 0.1 * np.sin(2 * math.pi * xs / width * 7 + phase[2])
        )
        polygon = [_s(x, y) for x, y in zip(xs, ys)] + [_s(width, height), _s(0, height)]
        pygame.draw.polygon(surface, colour, polygon)
        if layer == 2:
            for x in rng.uniform(20, width - 20, 7):
                y = float(np.interp(x, xs, ys))
                pygame.draw.rect(surface, (96, 120, 96), _s(x - 2, y - 18, 4, 20))
                pygame.draw.circle(surface, (90, 150, 110), _s(x, y - 24), SUPER * 11)
                pygame.draw.circle(surface, (110, 170, 120), _s(x - 3, y - 27), SUPER * 6)
    return _finish(surface)


def _envelope(n: int, attack: float, decay: float) -> np.ndarray:
    t = np.arange(n) / SAMPLE_RATE
    return np.minimum(1.0, t / max(attack, 1e-4)) * np.exp(-t / decay)


def _tone(frequencies, duration: float, attack=0.005, decay=0.1, glide=1.0) -> np.ndarray:
    n = int(duration * SAMPLE_RATE)
    t = np.arange(n) / SAMPLE_RATE
    out = np.zeros(n)
    for k, frequency in enumerate(frequencies):
        f = frequency * glide ** (t / duration)
        out += np.sin(2 * math.pi * np.cumsum(f) / SAMPLE_RATE) / (k + 1)
    return out * _envelope(n, attack, decay)


def _noise(rng: np.random.Generator, duration: float, decay: float, smooth: int) -> np.ndarray:
    n = int(duration * SAMPLE_RATE)
    white = rng.standard_normal(n + smooth)
    coloured = np.convolve(white, np.ones(smooth) / smooth, mode="valid")[:n]
    return coloured * _envelope(n, 0.01, decay)


def _sequence(notes, step: float, decay: float) -> np.ndarray:
    parts = [np.zeros(int(step * SAMPLE_RATE * len(notes) + decay * 5 * SAMPLE_RATE))]
    for index, frequency in enumerate(notes):
        tone = _tone([frequency, 2 * frequency], decay * 5, decay=decay)
        start = int(index * step * SAMPLE_RATE)
        parts[0][start : start + tone.size] += tone
    return parts[0]


def sounds(rng: np.random.Generator) -> dict[str, np.ndarray]:
    """The sound effects by name, as float arrays in [-1, 1] at :data:`SAMPLE_RATE`."""
    return {
        "click": _tone([880, 1760], 0.06, decay=0.015),
        "rope": _tone([196, 392, 588], 0.5, decay=0.12, glide=1.15) + 0.3 * _noise(rng, 0.5, 0.03, 4),
        "release": _noise(rng, 0.45, 0.12, 12) * np.linspace(0.4, 1.0, int(0.45 * SAMPLE_RATE)),
        "letgo": _tone([660, 990], 0.18, decay=0.04, glide=1.6),
        "win": _sequence([523, 659, 784, 1047], 0.11, 0.08),
        "lose": _sequence([392, 330, 262, 196], 0.14, 0.09),
        "fail": _tone([220, 233], 0.25, decay=0.06),
    }


def write_wav(path: Path, samples: np.ndarray) -> None:
    """Write ``samples`` (float, any range) normalised to 16-bit mono PCM."""
    peak = float(np.max(np.abs(samples))) or 1.0
    pcm = np.round(samples / peak * 0.7 * 32767).astype("<i2")
    with wave.open(str(path), "wb") as stream:
        stream.setnchannels(1)
        stream.setsampwidth(2)
        stream.setframerate(SAMPLE_RATE)
        stream.writeframes(pcm.tobytes())


def make_all(out_dir: Path = ASSET_DIR) -> list[Path]:
    """Draw and synthesise every asset into ``out_dir``; return the written paths."""
    pygame.display.init()
    out_dir.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(20100726)
    images = {
        "character": character(),
        "block": block(rng),
        "grass": grass(),
        "anchor": anchor(),
        "goal": goal(),
        "icon": icon(),
        "hills": hills(rng),
    }
    assert set(images) == set(IMAGES), "make_assets and assets.IMAGES disagree"
    written = []
    for name, surface in images.items():
        path = out_dir / f"{name}.png"
        pygame.image.save(surface, str(path))
        written.append(path)
    audio = sounds(rng)
    assert set(audio) == set(SOUNDS), "make_assets and assets.SOUNDS disagree"
    for name, samples in audio.items():
        path = out_dir / f"{name}.wav"
        write_wav(path, samples)
        written.append(path)
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.app.make_assets", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ASSET_DIR, help="output folder (default: assets/)")
    args = parser.parse_args(argv)
    for path in make_all(args.out):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
