"""``python -m game sandbox``: the pygame face of :mod:`game.sim.sandbox`.

- :mod:`.draw`: bodies (the head with its face), strands as tapered strips
  (many thin ones for hair), rest-shape ghosts, off-screen strands skipped;
- :mod:`.scene`: the sandbox scene (events to per-tick input, settings panel);
- :mod:`.main`: ``main(argv)``.
"""
