"""One broken level file among good ones: start-up lists it with its one-line problem and goes on."""

import json

from game.app.application import load_entries
from game.sim.level import default_levels_dir

from ..sim.helpers import level_dict

BROKEN = {
    "huge.json": json.dumps(level_dict()).replace("-900.0", "9" * 400),
    "deep.json": '{"format": "springline-level", "name": ' + "[" * 100_000 + "]" * 100_000 + "}",
    "version.json": json.dumps(level_dict(version="\u00b9.0")),
    "gravity.json": json.dumps(level_dict(gravity=[0.0, 1e308])),
    "binary.json": "\udcff",
}


def test_start_up_skips_each_broken_level_with_one_line(tmp_path):
    good = (default_levels_dir() / "01_first_swing.json").read_text()
    (tmp_path / "01_good.json").write_text(good)
    for name, text in BROKEN.items():
        (tmp_path / name).write_bytes(text.encode("utf-8", "surrogateescape"))
    entries = {entry.path.name: entry for entry in load_entries(tmp_path)}
    assert entries["01_good.json"].level is not None
    for name in BROKEN:
        entry = entries[name]
        assert entry.level is None and entry.problem.startswith(f"{name}: ") and "\n" not in entry.problem
        assert (tmp_path / name).read_bytes() == BROKEN[name].encode("utf-8", "surrogateescape")


def test_the_editor_refuses_an_absurd_gravity_and_keeps_the_level(make_app):
    from game.app.editor.driver import Driver
    from game.app.editor.scene import EditorScene

    app = make_app(False, levels=[])
    d = Driver(app, app.reset(EditorScene(app, None, None)))
    level = d.scene.level
    row = next(rect for rect, field, _ in d.scene.field_rows() if field is not None and field.key == "gravity.y")
    d.click_screen((row.right - 20, row.centery))
    d.type("-1e308")
    status = d.scene.status[0]
    assert d.scene.level is level and "gravity" in status and "1e+308" in status and "\n" not in status, status
