"""Images, sounds and fonts from ``assets/``, loaded once, with clear errors.

Every file the game needs is listed in :data:`IMAGES` and :data:`SOUNDS`;
:meth:`Assets.load_all` reads them all at start-up so that a missing or
broken file stops the game with one line naming the file and the cure
(``python -m game.app.make_assets``), never a traceback mid-level.
Sound is optional: when no audio device can be opened the game plays silent.
"""

from __future__ import annotations

from pathlib import Path

import pygame

from ..resources import data_dir
from .render.font import Font

ASSET_DIR = data_dir("assets")

IMAGES = ("character", "block", "grass", "anchor", "goal", "icon", "hills")
SOUNDS = ("click", "rope", "release", "letgo", "win", "lose", "fail")

REMEDY = "run `python -m game.app.make_assets` to regenerate the assets"


class AssetError(RuntimeError):
    """A missing or unreadable asset; the message is one line for a person."""


class _Silent:
    """Stands in for a sound when audio is unavailable."""

    def play(self, *args, **kwargs) -> None:
        return None

    def set_volume(self, volume: float) -> None:
        return None


class Assets:
    """The loaded assets of one game session.

    Parameters
    ----------
    root : Path
        Folder holding ``<name>.png`` and ``<name>.wav`` files.
    audio : bool
        Try to open the mixer; when it fails (or False) sounds are silent.
    """

    def __init__(self, root: Path = ASSET_DIR, audio: bool = True) -> None:
        self.root = Path(root)
        self.images: dict[str, pygame.Surface] = {}
        self.sounds: dict[str, object] = {}
        self._scaled: dict[tuple, pygame.Surface] = {}
        self._fonts: dict[tuple[int, bool], Font] = {}
        self.audio = audio and _open_mixer()
        self.muted = False
        #: 0 to 1, applied to each sound as it plays (kept with the progress)
        self.volume = 1.0

    def load_all(self) -> "Assets":
        """Load every listed image and sound; raise :class:`AssetError` on the first problem."""
        for name in IMAGES:
            self.images[name] = self._load_image(name)
        for name in SOUNDS:
            self.sounds[name] = self._load_sound(name) if self.audio else _Silent()
        return self

    def _path(self, name: str, suffix: str) -> Path:
        path = self.root / f"{name}{suffix}"
        if not path.is_file():
            raise AssetError(f"missing asset {path}; {REMEDY}")
        return path

    def _load_image(self, name: str) -> pygame.Surface:
        path = self._path(name, ".png")
        try:
            image = pygame.image.load(str(path))
        except (pygame.error, OSError, ValueError) as error:
            raise AssetError(f"broken image {path} ({error}); {REMEDY}") from None
        return image.convert_alpha() if pygame.display.get_surface() is not None else image

    def _load_sound(self, name: str):
        path = self._path(name, ".wav")
        try:
            return pygame.mixer.Sound(str(path))
        except (pygame.error, OSError, ValueError) as error:
            raise AssetError(f"broken sound {path} ({error}); {REMEDY}") from None

    def image(self, name: str, size: tuple[int, int] | None = None) -> pygame.Surface:
        """The image ``name``, smoothly scaled to ``size`` (cached per size)."""
        if name not in self.images:
            self.images[name] = self._load_image(name)
        image = self.images[name]
        if size is None or tuple(size) == image.get_size():
            return image
        size = (max(1, int(size[0])), max(1, int(size[1])))
        key = (name, size)
        if key not in self._scaled:
            if len(self._scaled) > 256:
                self._scaled.clear()
            self._scaled[key] = pygame.transform.smoothscale(image, size)
        return self._scaled[key]

    def play(self, name: str) -> None:
        """Play a sound effect (nothing when muted or without audio)."""
        if self.muted:
            return
        sound = self.sounds.get(name)
        if sound is None:
            sound = self.sounds[name] = self._load_sound(name) if self.audio else _Silent()
        sound.set_volume(self.volume)
        sound.play()

    def font(self, size: int, bold: bool = False) -> Font:
        """pygame's bundled face at ``size`` px, kerned (:mod:`game.app.render.font`; cached)."""
        key = (int(size), bold)
        if key not in self._fonts:
            self._fonts[key] = Font(int(size), bold)
        return self._fonts[key]


def _open_mixer() -> bool:
    try:
        if not pygame.mixer.get_init():
            pygame.mixer.init(22050, -16, 1, 512)
        return True
    except pygame.error:
        return False
