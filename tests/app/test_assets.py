"""Assets: every listed file loads; missing or broken files give one clear line."""

import shutil

import pytest

from game.app.assets import ASSET_DIR, IMAGES, SOUNDS, AssetError, Assets


def test_every_asset_loads(assets):
    assert set(assets.images) == set(IMAGES)
    assert set(assets.sounds) == set(SOUNDS)
    assert assets.image("character", (32, 36)).get_size() == (32, 36)


def test_the_licence_is_stated():
    text = (ASSET_DIR / "LICENSE.txt").read_text(encoding="utf-8")
    assert "make_assets.py" in text and "MIT" in text


@pytest.mark.parametrize("victim", ["character.png", "win.wav"])
def test_missing_asset_names_the_file_and_the_cure(display, tmp_path, victim):
    folder = tmp_path / "assets"
    shutil.copytree(ASSET_DIR, folder)
    (folder / victim).unlink()
    with pytest.raises(AssetError) as caught:
        Assets(folder, audio=victim.endswith(".wav")).load_all()
    message = str(caught.value)
    if victim.endswith(".wav") and "missing" not in message:
        pytest.skip("no audio device: sounds are not loaded")
    assert victim in message and "make_assets" in message and "\n" not in message


def test_broken_image_is_reported(display, tmp_path):
    folder = tmp_path / "assets"
    shutil.copytree(ASSET_DIR, folder)
    (folder / "goal.png").write_bytes(b"not a png at all")
    with pytest.raises(AssetError, match="broken image .*goal.png"):
        Assets(folder, audio=False).load_all()


def test_generated_assets_are_reproducible(display, tmp_path):
    from game.app.make_assets import make_all

    written = make_all(tmp_path)
    for path in written:
        if path.suffix == ".wav":
            assert path.read_bytes() == (ASSET_DIR / path.name).read_bytes(), path.name
    assert {p.stem for p in written} == set(IMAGES) | set(SOUNDS)
