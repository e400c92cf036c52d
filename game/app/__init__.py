"""The game layer: the only package that imports pygame.

Modules, each with one job:

- :mod:`.camera`: world (pixels, y up) to screen (pixels, y down) and back;
- :mod:`.assets`: images, sounds and fonts from ``assets/``, with clear errors;
- :mod:`.loop`: the fixed-timestep clock (ticks at the world's step, the
  fraction for interpolated drawing);
- :mod:`.scenes`: the scene stack and the game's scenes;
- :mod:`.render`: drawing of ropes, strokes, bodies and text (never changes
  simulation state);
- :mod:`.progress`: solved levels and best times in the user's data folder;
- :mod:`.play`: ``python -m game play``.
"""
