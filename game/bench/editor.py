"""``python -m game.bench editor [--quick] [--out DIR]``: how fast the editor responds, by level size.

For levels of N blocks (a grid of boxes and triangles, one anchor per 10
blocks), median wall times of:

- ``edit``: one :meth:`History.apply` of a move of every block (the
  command, then the format's validation round trip that every edit pays);
- ``checks``: :func:`validation.problems` on the edited level;
- ``autosave``: writing the side file atomically (fsync included);
- ``frame``: one editor frame drawn (dummy video driver, 1280x720) with the
  level's picture cached;
- ``frame after edit``: the first frame after an edit, which rebuilds the
  cached level picture.

The editor must stay interactive: every column well under one 60 Hz frame
(16.7 ms) for game-sized levels (N <= 50). A plot of the columns against N
goes to ``DIR/editor_bench.png``.
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
import pygame  # noqa: E402

from game.app.application import App  # noqa: E402
from game.app.assets import Assets  # noqa: E402
from game.app.editor import autosave, validation  # noqa: E402
from game.app.editor.model import BLOCK, Move, Ref  # noqa: E402
from game.app.editor.scene import EditorScene, new_level  # noqa: E402
from game.bench import report  # noqa: E402
from game.sim.level import Anchor, Block  # noqa: E402

SIZES = (10, 50, 200)
QUICK_SIZES = (10,)


def level_of(n: int):
    """A level with ``n`` blocks on a grid (every third a triangle) and n // 10 + 1 anchors."""
    blocks = []
    for i in range(n):
        x, y = 60.0 + (i % 20) * 60.0, 40.0 + (i // 20) * 40.0
        if i % 3 == 2:
            blocks.append(Block("polygon", points=((x - 20, y - 10), (x + 20, y - 10), (x, y + 10))))
        else:
            blocks.append(Block("box", center=(x, y), size=(40.0, 16.0)))
    anchors = tuple(Anchor((100.0 + 100.0 * k, 680.0)) for k in range(n // 10 + 1))
    return new_level().with_changes(blocks=tuple(blocks), anchors=anchors, bounds=(0.0, 0.0, 1280.0, 720.0))


def measure(n: int, app, folder: Path, repeat: int) -> list[float]:
    """Median times (ms) of the columns for a level of ``n`` blocks."""
    level = level_of(n)
    scene = app.reset(EditorScene(app, folder / f"bench_{n}.json", level))
    refs = tuple(Ref(BLOCK, i) for i in range(n))
    flip = [1.0]

    def edit():
        flip[0] = -flip[0]
        scene.history.apply(Move(refs, (flip[0], 0.0)))

    edit_time = report.median_time(edit, repeat=repeat)
    checks = report.median_time(lambda: validation.problems(scene.level), repeat=repeat)
    save = report.median_time(lambda: autosave.write(scene.level, scene.path), repeat=repeat)
    frame = report.median_time(lambda: app.draw(app.screen, 0.0), repeat=repeat)

    def edit_then_frame():
        edit()
        app.draw(app.screen, 0.0)

    after = report.median_time(edit_then_frame, repeat=repeat) - edit_time
    return [1e3 * t for t in (edit_time, checks, save, frame, after)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.bench editor", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=report.DEFAULT_OUT)
    parser.add_argument("--quick", action="store_true", help="one small level, few repeats (smoke test)")
    args = parser.parse_args(argv)
    sizes = QUICK_SIZES if args.quick else SIZES
    repeat = 3 if args.quick else 20
    pygame.display.init()
    pygame.font.init()
    screen = pygame.display.set_mode((1280, 720))
    rows = []
    with tempfile.TemporaryDirectory() as data:
        os.environ["SPRINGLINE_DATA_DIR"] = data
        app = App(Assets(audio=False).load_all(), [], (1280, 720), screen=screen,
                  progress_path=Path(data) / "progress.json")
        for n in report.progress(sizes, "editor bench"):
            rows.append([n] + measure(n, app, Path(data), repeat))
    headers = ["blocks", "edit ms", "checks ms", "autosave ms", "frame ms", "frame after edit ms"]
    report.print_table(headers, rows)
    plt = report.pyplot()
    if plt is not None and len(rows) > 1:
        figure, axes = plt.subplots(figsize=(6, 4))
        for column, name in enumerate(headers[1:], 1):
            axes.plot([r[0] for r in rows], [r[column] for r in rows], marker="o", label=name)
        axes.axhline(1000 / 60, color="grey", linestyle="--", label="one frame (16.7 ms)")
        axes.set_xscale("log")
        axes.set_yscale("log")
        axes.set_xlabel("blocks in the level")
        axes.set_ylabel("median time (ms)")
        axes.legend(fontsize=8)
        report.save_figure(figure, args.out, "editor_bench.png")
    return 0
