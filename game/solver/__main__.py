"""``python -m game.solver {fit,rod,simulate} ...``: see :mod:`game.solver.cli`."""

from .cli import main

if __name__ == "__main__":
    raise SystemExit(main())
