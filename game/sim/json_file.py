"""Reading the JSON files a player or a designer may have broken: one-line errors, never a traceback.

Levels, replays and sandbox scenes are JSON files. :func:`load_json` refuses a
file that is missing, unreadable, not text, or not JSON, and one that holds
NaN or Infinity (Python's json reads them; JSON has no such numbers). It
raises the caller's exception type with one line, ``"<file name>: <problem>"``.
The same prefix goes on the caller's own errors about the content.
"""

from __future__ import annotations

import json
import os
import pathlib
from typing import Any, Callable, TypeVar

T = TypeVar("T")


def parse_json(text: str, error: type[Exception]) -> Any:
    """The JSON value of ``text``; ``error`` with one line for malformed text or a NaN/Infinity."""

    def reject(constant: str) -> Any:
        raise error(f"{constant} is not a number")

    try:
        return json.loads(text, parse_constant=reject)
    except json.JSONDecodeError as problem:
        raise error(
            f"not valid JSON ({problem.msg} at line {problem.lineno} column {problem.colno}); truncated?"
        ) from None


def load_json(path: str | os.PathLike, error: type[Exception], kind: str, convert: Callable[[Any], T]) -> T:
    """``convert`` of the JSON value in the file at ``path``.

    Parameters
    ----------
    path : the file
    error : the exception type raised for any problem, with one line ``"<file name>: <problem>"``
    kind : what the file holds, for the message of a missing file (``"level"``: "cannot read (no such level file)")
    convert : makes the value (a dict, a list ...) into the caller's object; may raise ``error``
    """
    name = os.path.basename(os.fspath(path))
    try:
        text = pathlib.Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{name}: cannot read (no such {kind} file)") from None
    except UnicodeDecodeError:
        raise error(f"{name}: not a text file") from None
    except OSError as problem:
        raise error(f"{name}: cannot read ({problem.strerror or problem})") from None
    try:
        return convert(parse_json(text, error))
    except error as problem:
        raise error(f"{name}: {problem}") from None
