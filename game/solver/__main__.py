"""``python -m game.solver {fit,rod,simulate} ...``: see :mod:`game.solver.cli`."""

from .cli import main

raise SystemExit(main())
