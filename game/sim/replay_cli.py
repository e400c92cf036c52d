"""``python -m game replay FILE --headless [--exact] [--levels DIR]``.

Plays a replay without a window and prints one JSON line
``{"outcome": "won" | "lost" | "unfinished", "ticks": N, "state_hash": "...", "exact": bool}``;
when a checkpoint hash differed it adds ``first_mismatch`` (that tick), and
when the replay fails ``failed_at`` (the first tick beyond tolerance, or the
last tick when only the outcome differs) and ``reason``. Exits 0 when every
checkpoint hash matches, or (without ``--exact``) every differing checkpoint is
within the stated tolerance, and the outcome is the recorded one; 1 when not;
2 when the replay or its level cannot be used (one line on standard error).
"""

from __future__ import annotations

import argparse
import json
import sys

from ..cli_support import OneLineParser
from .level import LevelError
from .replay import ReplayError, find_level, load_replay, play


def _parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="python -m game replay", description="verify a replay headless")
    parser.add_argument("file", help="replay file (JSON)")
    parser.add_argument("--headless", action="store_true", help="no window (the only mode of this command)")
    parser.add_argument("--exact", action="store_true", help="demand bit-exact state hashes at every checkpoint")
    parser.add_argument("--levels", default=None, help="folder holding the level files (default: levels/)")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        replay = load_replay(args.file)
        level = find_level(replay, args.levels)
        result = play(replay, level, exact=args.exact)
    except (ReplayError, LevelError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    line = {"outcome": result.outcome, "ticks": result.ticks, "state_hash": result.state_hash, "exact": result.exact}
    if result.first_hash_mismatch is not None:
        line["first_mismatch"] = result.first_hash_mismatch
    if not result.ok:
        line["failed_at"] = result.first_failure
        line["reason"] = result.reason
    print(json.dumps(line))
    return 0 if result.ok else 1
