"""Where the game's data folders are: ``levels/`` and ``assets/``, installed or in a checkout.

Both folders sit at the top of the repository. A wheel ships them inside the
package as ``game._levels`` and ``game._assets`` (``package-dir`` in
pyproject.toml), so an installed game finds them through
:mod:`importlib.resources`, from any working folder. Run straight from a
checkout (``PYTHONPATH`` set, nothing installed) those packages do not exist,
and the folders are read where they are, beside ``game/``. Standard library
only: every layer may import this.
"""

from __future__ import annotations

import importlib.resources
import pathlib

_PACKAGES = {"levels": "game._levels", "assets": "game._assets"}


def data_dir(name: str) -> pathlib.Path:
    """The folder ``name`` (``"levels"`` or ``"assets"``) as a path on disk.

    Raises
    ------
    KeyError
        For a name other than those two.
    """
    package = _PACKAGES[name]
    try:
        folder = importlib.resources.files(package)
    except ModuleNotFoundError:
        return pathlib.Path(__file__).resolve().parent.parent / name
    # the game globs and opens real files: it is installed onto a file system,
    # never run from a zip, so the package's folder is a path on disk
    return pathlib.Path(str(folder))
