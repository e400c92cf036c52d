"""The package list; everything else is in pyproject.toml.

pyproject.toml's ``packages`` is either a list or a search, not both:
``game._levels`` and ``game._assets`` are mapped from the top-level folders
``levels/`` and ``assets/`` (``package-dir``), which a search of ``game/``
cannot find, so they are added to what the search finds here.
"""

from setuptools import find_packages, setup

setup(packages=[*find_packages(include=["game", "game.*"]), "game._levels", "game._assets"])
