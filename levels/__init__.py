"""The level files; in a wheel this folder is the package ``game._levels`` (see game/resources.py)."""
