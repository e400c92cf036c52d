"""The images and sounds; in a wheel this folder is the package ``game._assets`` (see game/resources.py)."""
