"""``python -m game play``: opens, runs frames and quits cleanly; bad arguments are one line."""

import os
import subprocess
import sys

import pytest

RUN_AND_QUIT = (
    "import pygame, game.app.play as p\n"
    "real = p.run\n"
    "def run(app):\n"
    "    for _ in range(3):\n"
    "        app.frame([], 1 / 60)\n"
    "    pygame.event.post(pygame.event.Event(pygame.QUIT))\n"
    "    real(app)\n"
    "    print('scene', type(app.scenes.top).__name__, 'ticks', app.ticks)\n"
    "p.run = run\n"
    "raise SystemExit(p.main(ARGS))\n"
)


def game(args, tmp_path):
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy", SPRINGLINE_DATA_DIR=str(tmp_path))
    code = RUN_AND_QUIT.replace("ARGS", repr(args))
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)


def test_no_arguments_opens_the_first_level(tmp_path):
    done = game([], tmp_path)
    assert done.returncode == 0, done.stderr
    assert "scene PlayScene" in done.stdout


def test_title_flag_opens_the_title(tmp_path):
    done = game(["--title"], tmp_path)
    assert done.returncode == 0, done.stderr
    assert "scene TitleScene" in done.stdout


@pytest.mark.parametrize("args, words", [(["--level", "999"], "no level 999"), (["--size", "12x"], "size")])
def test_bad_arguments_give_one_line(tmp_path, args, words):
    done = game(args, tmp_path)
    assert done.returncode == 2
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert words in done.stderr and "Traceback" not in done.stderr and len(lines) <= 2


FULLSCREEN_AND_BACK = (
    "import pygame, game.app.play as p\n"
    "def run(app):\n"
    "    f11 = pygame.event.Event(pygame.KEYDOWN, key=pygame.K_F11, mod=0, unicode='')\n"
    "    app.frame([f11], 1 / 60)\n"
    "    print('full', app.fullscreen, app.size, app.scenes.top.camera.screen_size)\n"
    "    app.frame([f11], 1 / 60)\n"
    "    print('window', app.fullscreen, app.size, app.scenes.top.camera.screen_size)\n"
    "p.run = run\n"
    "raise SystemExit(p.main([]))\n"
)


def test_f11_toggles_fullscreen_and_the_camera_follows(tmp_path):
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy", SPRINGLINE_DATA_DIR=str(tmp_path))
    done = subprocess.run([sys.executable, "-c", FULLSCREEN_AND_BACK], capture_output=True, text=True, env=env,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    full, window = [line.split(" ", 1)[1] for line in done.stdout.splitlines() if line.startswith(("full", "window"))]
    assert full.startswith("True") and "(1280, 720)" not in full
    assert window == "False (1280, 720) (1280, 720)"
