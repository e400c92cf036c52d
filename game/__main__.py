"""``python -m game [play | edit [LEVEL] | sandbox | replay FILE --headless]``.

With no arguments the game opens on its first level. Each command lives in
the module named in :data:`COMMANDS` and exposes ``main(argv) -> int``; the
headless ``replay`` command never imports pygame.
"""

from __future__ import annotations

import sys
from importlib import import_module

COMMANDS = {
    "play": ("game.app.play", "play the rope-jump game (default)"),
    "edit": ("game.app.editor.main", "open the level editor: edit [LEVEL]"),
    "sandbox": ("game.app.sandbox.main", "draw strands on bodies and shake them"),
    "replay": ("game.sim.replay_cli", "verify a replay: replay FILE --headless"),
}

HELP = """Springline: draw a rope, let it spring, land on the flag.

usage: python -m game [COMMAND] [OPTIONS]   (no command: play; COMMAND --help for its options)

commands:"""


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``python -m game`` and of the ``springline`` script."""
    args = list(sys.argv[1:] if argv is None else argv)
    if args and args[0] in ("-h", "--help", "help"):
        print(HELP)
        for name, (_, text) in COMMANDS.items():
            print(f"  {name:<8} {text}")
        # with no command the game plays: its options are the ones a player needs first
        print("\n" + import_module(COMMANDS["play"][0]).parser().format_help().rstrip())
        return 0
    command = args.pop(0) if args and args[0] in COMMANDS else "play"
    module_name, _ = COMMANDS[command]
    return int(import_module(module_name).main(args) or 0)


if __name__ == "__main__":
    raise SystemExit(main())
