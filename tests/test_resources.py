"""levels/ and assets/ are found in a checkout and shipped whole in the wheel (CI installs and plays it)."""

import fnmatch
import pathlib
import tomllib

import pytest

from game.resources import data_dir

ROOT = pathlib.Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


@pytest.mark.parametrize("name", ["levels", "assets"])
def test_a_checkout_reads_the_folders_at_the_top_of_the_repository(name):
    assert data_dir(name).resolve() == (ROOT / name).resolve()


def test_an_unknown_folder_is_an_error():
    with pytest.raises(KeyError):
        data_dir("saves")


@pytest.mark.parametrize("name", ["levels", "assets"])
def test_the_wheel_maps_each_folder_and_ships_every_file_in_it(name):
    setuptools = PYPROJECT["tool"]["setuptools"]
    package = f"game._{name}"
    assert setuptools["package-dir"][package] == name
    assert package in setuptools["packages"]
    patterns = setuptools["package-data"][package]
    files = [p.name for p in (ROOT / name).iterdir() if p.is_file() and p.suffix != ".py"]
    assert files and all(any(fnmatch.fnmatch(f, pattern) for pattern in patterns) for f in files), files


def test_the_wheel_lists_every_package_folder_of_the_game():
    folders = {".".join(init.parent.relative_to(ROOT).parts) for init in (ROOT / "game").rglob("__init__.py")}
    listed = set(PYPROJECT["tool"]["setuptools"]["packages"])
    assert listed == folders | {"game._levels", "game._assets"}


def test_the_version_is_written_once():
    import game

    assert "version" not in PYPROJECT["project"] and "version" in PYPROJECT["project"]["dynamic"]
    assert PYPROJECT["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "game.__version__"}
    assert game.__version__.count(".") == 2
