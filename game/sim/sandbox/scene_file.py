"""The sandbox scene file: versioned JSON, saved atomically, every problem named in one line.

Format (``"format": "springline-sandbox"``, ``"version": [1, 0]``)::

    {"format": "springline-sandbox", "version": [1, 0],
     "gravity": [0, -900], "tick": 1234,
     "bodies": [{"kind": "head" | "box" | "pendulum" | "track",
                 "position": [x, y], "angle": a, "size": [w, h], "radius": r,
                 "mass": m, "pivot": [x, y] | null,
                 "motion": {"keys": [[t, dx, dy, da], ...], "loop": true} | null,
                 "state": [x, y, angle, vx, vy, omega]}, ...],
     "strands": [{"id": 1, "body": 0, "pose": [x, y, angle],
                  "settings": {"n_arcs": 10, "margin": 1.5, "damping": 0.2},
                  "stroke": [[x, y], ...], "curve": {ArcCurve.to_dict()},
                  "curvatures": [...], "rates": [...]}, ...]}

``position``/``angle`` are a body's home, ``state`` where it is now. A strand
keeps its drawn stroke, its fitted curve and the pose its body had when it was
drawn (world px, y up), so loading refits nothing and rebuilds the same rod;
``curvatures`` and ``rates`` are its state. A file of a newer minor version
loads (unknown keys are ignored); another major version is refused.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from game.sim.atomic_io import write_text_atomic
from game.json_file import load_json
from game.solver import SolverInputError
from game.solver.curve import ArcCurve

from .bodies import KINDS, BodySpec
from .keyframes import Motion, MotionError
from .strand import StrandRefused, StrandSettings, make_strand

FORMAT_NAME = "springline-sandbox"
FORMAT_VERSION = (1, 0)


class SceneFileError(ValueError):
    """A scene file that cannot be loaded (one-line message)."""


def _numbers(value: Any, count: int | None, where: str) -> list[float]:
    if not isinstance(value, list) or (count is not None and len(value) != count):
        size = f"{count} numbers" if count is not None else "a list of numbers"
        raise SceneFileError(f"{where} must be {size}")
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise SceneFileError(f"{where} must hold finite numbers")
        out.append(float(v))
    return out


def _number(data: dict, key: str, where: str, default: float | None = None) -> float:
    if key not in data:
        if default is None:
            raise SceneFileError(f"{where} needs {key!r}")
        return default
    return _numbers([data[key]], 1, f"{where}.{key}")[0]


def _body(data: Any, where: str) -> tuple[BodySpec, list[float] | None]:
    if not isinstance(data, dict):
        raise SceneFileError(f"{where} must be an object")
    kind = data.get("kind")
    if kind not in KINDS:
        raise SceneFileError(f"{where}.kind must be one of {', '.join(KINDS)}, not {kind!r}")
    motion = data.get("motion")
    if motion is not None:
        if not isinstance(motion, dict) or not isinstance(motion.get("keys"), list):
            raise SceneFileError(f"{where}.motion must be {{'keys': [[t, dx, dy, da], ...], 'loop': bool}}")
        try:
            motion = Motion.from_list([_numbers(k, 4, f"{where}.motion.keys") for k in motion["keys"]],
                                      bool(motion.get("loop", True)))
        except MotionError as error:
            raise SceneFileError(f"{where}.motion: {error}") from None
    pivot = data.get("pivot")
    spec = BodySpec(
        kind,
        tuple(_numbers(data.get("position"), 2, f"{where}.position")),
        _number(data, "angle", where, 0.0),
        tuple(_numbers(data.get("size", [60.0, 60.0]), 2, f"{where}.size")),
        _number(data, "radius", where, 30.0),
        _number(data, "mass", where, 1.0),
        None if pivot is None else tuple(_numbers(pivot, 2, f"{where}.pivot")),
        motion,
    )
    if min(spec.size) <= 0 or spec.radius <= 0 or spec.mass <= 0:
        raise SceneFileError(f"{where}: size, radius and mass must be > 0")
    if kind == "pendulum" and spec.pivot is None:
        raise SceneFileError(f"{where}: a pendulum needs a pivot")
    state = data.get("state")
    return spec, None if state is None else _numbers(state, 6, f"{where}.state")


def scene_to_dict(sandbox) -> dict:
    """The file content of a running :class:`~.sandbox.Sandbox`."""
    bodies = []
    for built in sandbox.bodies:
        s, b = built.spec, built.body
        bodies.append({
            "kind": s.kind, "position": list(s.position), "angle": s.angle, "size": list(s.size),
            "radius": s.radius, "mass": s.mass, "pivot": None if s.pivot is None else list(s.pivot),
            "motion": None if s.motion is None else {"keys": s.motion.to_list(), "loop": s.motion.loop},
            "state": [b.position.x, b.position.y, b.angle, b.velocity.x, b.velocity.y, b.angular_velocity],
        })
    strands = []
    for strand in sandbox.strands.values():
        st = strand.settings
        strands.append({
            "id": strand.id, "body": strand.body, "pose": list(strand.pose),
            "settings": {"n_arcs": st.n_arcs, "margin": st.margin, "damping": st.damping},
            "stroke": strand.stroke.tolist(), "curve": strand.curve.to_dict(),
            "curvatures": sandbox.bank.curvatures(strand.id).tolist(),
            "rates": sandbox.bank.rates(strand.id).tolist(),
        })
    return {"format": FORMAT_NAME, "version": list(FORMAT_VERSION), "gravity": list(sandbox.gravity),
            "tick": sandbox.tick, "bodies": bodies, "strands": strands}


def scene_from_dict(data: Any):
    """A :class:`~.sandbox.Sandbox` from file content.

    Raises
    ------
    SceneFileError
    """
    from .sandbox import Sandbox

    if not isinstance(data, dict) or data.get("format") != FORMAT_NAME:
        raise SceneFileError(f'not a sandbox scene (expected "format": "{FORMAT_NAME}")')
    version = data.get("version")
    if not (isinstance(version, list) and len(version) == 2 and all(isinstance(v, int) for v in version)):
        raise SceneFileError("version must be [major, minor]")
    if version[0] != FORMAT_VERSION[0]:
        raise SceneFileError(f"scene format {version[0]}.{version[1]} is not supported (this game reads "
                             f"{FORMAT_VERSION[0]}.x)")
    gravity = _numbers(data.get("gravity"), 2, "gravity")
    raw_bodies = data.get("bodies")
    if not isinstance(raw_bodies, list):
        raise SceneFileError("bodies must be a list")
    parsed = [_body(b, f"bodies[{i}]") for i, b in enumerate(raw_bodies)]
    sandbox = Sandbox([spec for spec, _ in parsed], gravity)
    for built, (_, state) in zip(sandbox.bodies, parsed):
        if state is not None:
            b = built.body
            b.position, b.angle = (state[0], state[1]), state[2]
            b.velocity, b.angular_velocity = (state[3], state[4]), state[5]
    raw_strands = data.get("strands", [])
    if not isinstance(raw_strands, list):
        raise SceneFileError("strands must be a list")
    for i, s in enumerate(raw_strands):
        _strand(sandbox, s, f"strands[{i}]")
    tick = data.get("tick", 0)
    sandbox.tick = tick if isinstance(tick, int) and not isinstance(tick, bool) and tick >= 0 else 0
    return sandbox


def _strand(sandbox, data: Any, where: str) -> None:
    if not isinstance(data, dict):
        raise SceneFileError(f"{where} must be an object")
    sid, body = data.get("id"), data.get("body")
    if isinstance(sid, bool) or not isinstance(sid, int) or sid < 1 or sid in sandbox.strands:
        raise SceneFileError(f"{where}.id must be a new whole number >= 1")
    if isinstance(body, bool) or not isinstance(body, int) or not 0 <= body < len(sandbox.bodies):
        raise SceneFileError(f"{where}.body must be the index of a body (0 to {len(sandbox.bodies) - 1})")
    settings = data.get("settings", {})
    if not isinstance(settings, dict):
        raise SceneFileError(f"{where}.settings must be an object")
    try:
        st = StrandSettings(settings.get("n_arcs", 10), settings.get("margin", 1.5), settings.get("damping", 0.2))
        curve = ArcCurve.from_dict(data.get("curve"))
        if curve.n_arcs != st.n_arcs:
            raise SceneFileError(f"{where}: the curve has {curve.n_arcs} arcs, the settings say {st.n_arcs}")
        stroke = np.array([_numbers(p, 2, f"{where}.stroke") for p in data.get("stroke", [])]).reshape(-1, 2)
        pose = _numbers(data.get("pose"), 3, f"{where}.pose")
        strand = make_strand(sid, body, pose, stroke, st, sandbox.gravity, curve)
    except (StrandRefused, SolverInputError, TypeError, AttributeError) as error:
        raise SceneFileError(f"{where}: {error}") from None
    n = curve.n_arcs
    curvatures = _numbers(data.get("curvatures", list(curve.curvatures)), n, f"{where}.curvatures")
    rates = _numbers(data.get("rates", [0.0] * n), n, f"{where}.rates")
    sandbox._insert(strand, np.array(curvatures))
    group, row = sandbox.bank.groups[n], sandbox.bank.where[sid][1]
    group.rates[row] = rates


def save_scene(sandbox, path) -> None:
    """Write the scene to ``path`` atomically (raises ``AtomicWriteError`` with a one-line message)."""
    write_text_atomic(path, json.dumps(scene_to_dict(sandbox), indent=1) + "\n")


def load_scene(path):
    """The sandbox saved at ``path``.

    Raises
    ------
    SceneFileError
        For a missing, unreadable, malformed or invalid file.
    """
    return load_json(path, SceneFileError, "sandbox scene", scene_from_dict)
