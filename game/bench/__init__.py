"""Benchmarks: ``python -m game.bench NAME [options]``.

Each benchmark is a module ``game.bench.NAME`` with ``main(argv) -> int``. It
prints a table on standard output, shows progress on standard error while it
runs, and writes its plot (when it has one) into ``--out`` (default: the
``game-bench`` folder of the system's temporary directory). Speed is measured
here, never in the tests.
"""
