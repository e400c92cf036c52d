"""Reading the JSON files a player or a designer may have broken: one-line errors, never a traceback.

Levels, replays, sandbox scenes and the solver's inputs are JSON files, and
this is their one reader (standard library only, so every layer may import
it). :func:`load_json` refuses a file that is missing, unreadable, not text,
or not JSON, and one that holds what Python's json would read but the game
cannot use: NaN or Infinity (JSON has no such numbers), a number too large
for a float (``1e400``, a 400-digit integer), or values nested deeper than
:data:`MAX_DEPTH`. It raises the caller's exception type with one line,
``"<file name>: <problem>"``. The same prefix goes on the caller's own errors
about the content.
"""

from __future__ import annotations

import json
import math
import os
import sys
from typing import Any, Callable, TypeVar

T = TypeVar("T")

#: deepest nesting of lists and objects accepted; the game's files need fewer
#: than ten levels, and code walking the values recursively stays far from
#: Python's recursion limit
MAX_DEPTH = 64
#: largest file read (bytes): the game's files are kilobytes, and a path such as
#: /dev/zero must end in one line, not in an endless read
MAX_BYTES = 32 * 1024 * 1024


def _depth_within(value: Any, limit: int) -> bool:
    # iterative: the point is to never recurse on hostile input
    pending = [(value, 1)]
    while pending:
        item, depth = pending.pop()
        if isinstance(item, (dict, list)):
            if depth > limit:
                return False
            children = item.values() if isinstance(item, dict) else item
            pending.extend((child, depth + 1) for child in children)
    return True


def parse_json(text: str, error: type[Exception]) -> Any:
    """The JSON value of ``text``; ``error`` with one line for anything the game cannot use (see the module)."""

    def reject(constant: str) -> Any:
        raise error(f"{constant} is not a finite number")

    def real(digits: str) -> float:
        value = float(digits)
        if not math.isfinite(value):
            raise error(f"{digits[:20]} is too large for a number (not finite)")
        return value

    def whole(digits: str) -> int:
        # int() itself refuses more than sys.get_int_max_str_digits() digits
        value = int(digits)
        if abs(value) > sys.float_info.max:
            raise error(f"{digits[:20]}... is too large for a number (not finite)")
        return value

    try:
        value = json.loads(text, parse_constant=reject, parse_float=real, parse_int=whole)
    except json.JSONDecodeError as problem:
        raise error(
            f"not valid JSON ({problem.msg} at line {problem.lineno} column {problem.colno}); truncated?"
        ) from None
    except error:
        raise
    except RecursionError:
        raise error(f"values nested deeper than {MAX_DEPTH} levels") from None
    except ValueError:
        raise error("a number has too many digits") from None
    if not _depth_within(value, MAX_DEPTH):
        raise error(f"values nested deeper than {MAX_DEPTH} levels")
    return value


def read_text(path: str | os.PathLike, error: type[Exception], kind: str) -> str:
    """The UTF-8 text of the file at ``path`` (``"-"``: standard input); ``error`` with one line when it cannot be read."""
    name = os.path.basename(os.fspath(path))
    too_large = error(f"{name}: larger than {MAX_BYTES // (1024 * 1024)} MB, not a file of the game")
    try:
        if os.fspath(path) == "-":
            text = sys.stdin.read(MAX_BYTES + 1)
            if len(text) > MAX_BYTES:
                raise too_large
            return text
        with open(path, "rb") as handle:
            data = handle.read(MAX_BYTES + 1)
        if len(data) > MAX_BYTES:
            raise too_large
        return data.decode("utf-8")
    except FileNotFoundError:
        raise error(f"{name}: cannot read (no such {kind} file)") from None
    except UnicodeDecodeError:
        raise error(f"{name}: not a text file") from None
    except OSError as problem:
        raise error(f"{name}: cannot read ({problem.strerror or problem})") from None


def load_json(path: str | os.PathLike, error: type[Exception], kind: str, convert: Callable[[Any], T]) -> T:
    """``convert`` of the JSON value in the file at ``path``.

    Parameters
    ----------
    path : the file (``"-"`` reads standard input)
    error : the exception type raised for any problem, with one line ``"<file name>: <problem>"``
    kind : what the file holds, for the message of a missing file (``"level"``: "cannot read (no such level file)")
    convert : makes the value (a dict, a list ...) into the caller's object; may raise ``error``
    """
    name = os.path.basename(os.fspath(path))
    text = read_text(path, error, kind)
    try:
        return convert(parse_json(text, error))
    except error as problem:
        raise error(f"{name}: {problem}") from None
