"""``python -m game.bench NAME``: run one benchmark (``python -m game.bench`` lists them)."""

import sys
from importlib import import_module

BENCHMARKS = {
    "fit": "stroke to arcs: error (Frechet, px) and time against N, ours against the paper's",
    "statics": "inverse statics plus stability, N = 10 and 30",
    "dynamics": "work-precision of the integrators, cost per rope-step, batched",
    "world": "ticks per second with 0, 1 and 20 ropes; rope costs against a pymunk chain",
    "frame": "frame time (update + draw) of the game, dummy video driver",
    "sandbox": "frame time with 10, 100 and 300 strands on a moving head",
    "editor": "how fast the editor responds (edit, checks, autosave, frame) by level size",
}


def main(argv: list[str]) -> int:
    if argv and argv[0] not in BENCHMARKS and argv[0] not in ("-h", "--help"):
        print(f"error: no benchmark named {argv[0]!r} (one of: {', '.join(BENCHMARKS)})", file=sys.stderr)
        return 2
    if not argv or argv[0] not in BENCHMARKS:
        print("usage: python -m game.bench NAME [options]\n")
        for name, text in BENCHMARKS.items():
            print(f"  {name:<9} {text}")
        return 0
    return int(import_module(f"game.bench.{argv[0]}").main(argv[1:]) or 0)


if __name__ == "__main__":  # a spawned worker process imports this module too
    raise SystemExit(main(sys.argv[1:]))
