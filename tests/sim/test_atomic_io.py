"""Atomic saves keep the file's permissions: a level saved by the editor stays readable by others."""

import os
import stat

from game.sim.atomic_io import write_text_atomic


def test_a_new_file_gets_the_mode_open_would_give_it(tmp_path):
    umask = os.umask(0o022)
    try:
        target = tmp_path / "level.json"
        write_text_atomic(target, "{}")
        assert stat.S_IMODE(target.stat().st_mode) == 0o644
    finally:
        os.umask(umask)


def test_an_existing_file_keeps_its_mode_and_gets_the_new_text(tmp_path):
    target = tmp_path / "level.json"
    target.write_text("old")
    target.chmod(0o640)
    write_text_atomic(target, "new")
    assert target.read_text() == "new"
    assert stat.S_IMODE(target.stat().st_mode) == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["level.json"]
