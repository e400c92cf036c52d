"""The game layer: the only package that imports pygame.

Modules, each with one job:

- :mod:`.play`: ``python -m game play``, the window and the first scene;
- :mod:`.application`: the running game (assets, levels, progress, scene stack,
  window events) and :meth:`App.frame`, one frame of it;
- :mod:`.loop`: the fixed-timestep clock (ticks at the world's step, the
  fraction for interpolated drawing) and the 60 fps window loop;
- :mod:`.scenes`: the scene contract, the stack and the game's scenes (title,
  level select, play, pause, help, won/lost);
- :mod:`.controls`: keyboard and confirmed strokes to per-tick world input;
- :mod:`.stroke`: the stroke being drawn and its fit preview;
- :mod:`.camera`: world (pixels, y up) to screen (pixels, y down) and back;
- :mod:`.render`: drawing of ropes, strokes, level pieces and text (reads
  state, never changes it);
- :mod:`.assets`: images, sounds and fonts from ``assets/``, with clear errors;
- :mod:`.progress`: solved levels and best times in the user's data folder;
- :mod:`.make_assets`, :mod:`.screenshots`: scripts that write ``assets/``.
"""

import os

# set before any module of the package imports pygame: no banner on the player's terminal
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
