"""Scene files round-trip and refuse bad input in one line; the mouse drags and throws bodies."""

import errno
import json
import os

import numpy as np
import pytest

from game.sim.sandbox.sandbox import NO_INPUT, Sandbox, SandboxInput
from game.sim.sandbox.scene_file import (FORMAT_NAME, SceneFileError, load_scene, save_scene, scene_from_dict,
                                         scene_to_dict)

from .conftest import hairy_sandbox


def test_round_trip_keeps_bodies_strands_and_their_state(tmp_path):
    sandbox = hairy_sandbox(4)
    sandbox.step(SandboxInput(play_motion=True))
    for _ in range(20):
        sandbox.step(NO_INPUT)
    path = tmp_path / "scene.json"
    save_scene(sandbox, path)
    loaded = load_scene(path)
    assert set(loaded.strands) == set(sandbox.strands)
    for i, strand in sandbox.strands.items():
        other = loaded.strands[i]
        assert other.curve == strand.curve and other.settings == strand.settings
        assert np.array_equal(other.rod.natural_curvatures, strand.rod.natural_curvatures)
        assert np.array_equal(loaded.bank.curvatures(i), sandbox.bank.curvatures(i))
        assert np.array_equal(loaded.bank.rates(i), sandbox.bank.rates(i))
    assert np.array_equal(loaded.body_poses(), sandbox.body_poses())
    assert scene_to_dict(loaded)["strands"] == scene_to_dict(sandbox)["strands"]
    loaded.step(NO_INPUT)


def test_a_newer_minor_version_loads_and_another_major_is_refused():
    data = scene_to_dict(Sandbox())
    data["version"] = [1, 7]
    data["future"] = {"anything": 1}
    assert len(scene_from_dict(data).bodies) == len(data["bodies"])
    data["version"] = [2, 0]
    with pytest.raises(SceneFileError, match="not supported"):
        scene_from_dict(data)


@pytest.mark.parametrize("change, message", [
    (lambda d: d.update(format="level"), "not a sandbox scene"),
    (lambda d: d["bodies"][0].update(kind="cloud"), "kind must be one of"),
    (lambda d: d["bodies"][1].update(position=[1, "x"]), "finite numbers"),
    (lambda d: d["bodies"][3].update(pivot=None), "needs a pivot"),
    (lambda d: d["bodies"][1].update(mass=-1), "must be > 0"),
    (lambda d: d["strands"][0].update(body=99), "index of a body"),
    (lambda d: d["strands"][0]["settings"].update(margin=50), "margin"),
    (lambda d: d["strands"][0]["curve"].pop("lengths"), "missing"),
    (lambda d: d["bodies"][4]["motion"]["keys"].pop(), "end where it starts"),
])
def test_bad_content_gets_one_line(change, message):
    data = scene_to_dict(hairy_sandbox(1))
    change(data)
    with pytest.raises(SceneFileError, match=message) as caught:
        scene_from_dict(data)
    assert "\n" not in str(caught.value)


def test_bad_files_get_one_line(tmp_path):
    with pytest.raises(SceneFileError, match="cannot read"):
        load_scene(tmp_path / "missing.json")
    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "' + FORMAT_NAME + '", "version": [1, 0], "gravity": [0, NaN]}')
    with pytest.raises(SceneFileError, match="NaN is not a finite number"):
        load_scene(broken)
    broken.write_text('{"format": ')
    with pytest.raises(SceneFileError, match="not valid JSON"):
        load_scene(broken)


def test_save_is_atomic_on_failure(tmp_path, monkeypatch):
    path = tmp_path / "scene.json"
    save_scene(Sandbox(), path)
    before = path.read_text()

    def full_disk(*_):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "replace", full_disk)
    with pytest.raises(OSError, match="the disk is full"):
        save_scene(hairy_sandbox(1), path)
    assert path.read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["scene.json"]
    assert json.loads(before)["strands"] == []


def test_drag_moves_and_throws_a_box_and_empty_space_grabs_nothing():
    sandbox = Sandbox()
    for _ in range(60):
        sandbox.step(NO_INPUT)
    box = sandbox.bodies[1].body
    start = np.array(box.position)
    sandbox.step(SandboxInput(pointer=(640.0, 650.0), grab=True))
    assert not sandbox.drag.active
    sandbox.step(SandboxInput(pointer=(640.0, 650.0), release=True))
    grip = (float(start[0]), float(start[1]))
    sandbox.step(SandboxInput(pointer=grip, grab=True))
    assert sandbox.drag.active and sandbox.drag.body is box
    for k in range(1, 31):
        sandbox.step(SandboxInput(pointer=(grip[0] - 8.0 * k, grip[1] + 10.0 * k)))
    assert np.linalg.norm(np.array(box.position) - (grip[0] - 240.0, grip[1] + 300.0)) < 30.0
    sandbox.step(SandboxInput(pointer=(grip[0] - 248.0, grip[1] + 310.0), release=True))
    assert not sandbox.drag.active
    assert box.velocity.length > 200.0, "a released box keeps the drag's speed: it is thrown"
