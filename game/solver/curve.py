"""The G1 curve of N circular arcs: the value every solver stage passes on.

A curve is ``(origin, theta0, curvatures, lengths)``: element ``i`` turns at the
constant curvature ``curvatures[i]`` (1/unit, positive counter-clockwise) over
the length ``lengths[i] > 0`` (unit). The tangent angle is continuous by
construction, so every such curve is G1. Units are the caller's: the game uses
pixels in a y-up world frame.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from .errors import SolverInputError
from .special import phi1, sinc

CURVE_KEYS = ("origin", "theta0", "curvatures", "lengths")


def _frozen(values: Any, shape_name: str) -> np.ndarray:
    array = np.array(values, dtype=float)
    array.setflags(write=False)
    if not np.all(np.isfinite(array)):
        raise SolverInputError(f"{shape_name} must be finite numbers")
    return array


@dataclass(frozen=True, eq=False)
class ArcCurve:
    """A clamped curve of N circular arcs, tangent-continuous (G1).

    Attributes
    ----------
    origin : ndarray, shape (2,)
        Start point (unit).
    theta0 : float
        Tangent angle at the start (rad).
    curvatures : ndarray, shape (N,)
        Curvature of each element (1/unit).
    lengths : ndarray, shape (N,)
        Length of each element (unit), all > 0.
    """

    origin: np.ndarray
    theta0: float
    curvatures: np.ndarray
    lengths: np.ndarray

    def __post_init__(self) -> None:
        origin = _frozen(self.origin, "origin")
        curvatures = _frozen(self.curvatures, "curvatures").reshape(-1)
        lengths = _frozen(self.lengths, "lengths").reshape(-1)
        theta0 = float(self.theta0)
        if origin.shape != (2,):
            raise SolverInputError("origin must be two numbers [x, y]")
        if not math.isfinite(theta0):
            raise SolverInputError("theta0 must be a finite number")
        if curvatures.size == 0:
            raise SolverInputError("a curve needs at least one element")
        if curvatures.shape != lengths.shape:
            raise SolverInputError(
                f"curvatures ({curvatures.size}) and lengths ({lengths.size}) differ in count"
            )
        if np.any(lengths <= 0.0):
            raise SolverInputError("every element length must be > 0")
        object.__setattr__(self, "origin", origin)
        object.__setattr__(self, "theta0", theta0)
        object.__setattr__(self, "curvatures", curvatures)
        object.__setattr__(self, "lengths", lengths)

    # ----------------------------------------------------------------- shape
    @property
    def n_arcs(self) -> int:
        """Number of elements N."""
        return int(self.curvatures.size)

    @property
    def total_length(self) -> float:
        """Total arclength L (unit)."""
        return float(self.lengths.sum())

    @property
    def gate_arclengths(self) -> np.ndarray:
        """Arclength of each gate, shape (N+1,): 0, l0, l0+l1, ..., L."""
        return np.concatenate(([0.0], np.cumsum(self.lengths)))

    @property
    def gate_angles(self) -> np.ndarray:
        """Tangent angle at each gate (rad), shape (N+1,), unwrapped."""
        return self.theta0 + np.concatenate(([0.0], np.cumsum(self.curvatures * self.lengths)))

    @property
    def gate_points(self) -> np.ndarray:
        """Position of each gate, shape (N+1, 2); the last is the tip."""
        chords = self.lengths * phi1(1j * self.curvatures * self.lengths) * np.exp(
            1j * self.gate_angles[:-1]
        )
        z = complex(self.origin[0], self.origin[1]) + np.concatenate(([0.0], np.cumsum(chords)))
        return np.stack((z.real, z.imag), axis=-1)

    @property
    def tip(self) -> np.ndarray:
        """Position of the free end, shape (2,)."""
        return self.gate_points[-1]

    # -------------------------------------------------------------- sampling
    def _locate(self, arclengths: Any) -> tuple[np.ndarray, np.ndarray]:
        s = np.clip(np.asarray(arclengths, dtype=float), 0.0, self.total_length)
        gates = self.gate_arclengths
        element = np.clip(np.searchsorted(gates, s, side="right") - 1, 0, self.n_arcs - 1)
        return element, s - gates[element]

    def points_at(self, arclengths: Any) -> np.ndarray:
        """Positions at the given arclengths, clipped to ``[0, L]``.

        Parameters
        ----------
        arclengths : array-like, shape (k,)

        Returns
        -------
        ndarray, shape (k, 2)
        """
        s = np.clip(np.asarray(arclengths, dtype=float), 0.0, self.total_length)
        return _points_on_arcs(self.origin[None], np.array([self.theta0]), self.curvatures[None], self.lengths[None], s[None])[0]

    def angles_at(self, arclengths: Any) -> np.ndarray:
        """Tangent angles (rad, unwrapped) at the given arclengths, shape (k,)."""
        element, u = self._locate(arclengths)
        return self.gate_angles[element] + self.curvatures[element] * u

    def sample(self, k: int) -> np.ndarray:
        """``k >= 2`` points evenly spaced in arclength, both ends included, shape (k, 2)."""
        if k < 2:
            raise SolverInputError("sample needs at least two points")
        return self.points_at(np.linspace(0.0, self.total_length, int(k)))

    # ------------------------------------------------------------ transforms
    def transformed(self, *, offset=(0.0, 0.0), angle: float = 0.0, scale: float = 1.0) -> "ArcCurve":
        """The curve rotated by ``angle`` about the world origin, scaled, then offset.

        A similarity maps arcs to arcs: lengths scale by ``scale``, curvatures
        by ``1/scale``; ``scale`` must be > 0.
        """
        if not scale > 0.0:
            raise SolverInputError("scale must be > 0")
        c, s = math.cos(angle), math.sin(angle)
        x, y = self.origin
        origin = scale * np.array([c * x - s * y, s * x + c * y]) + np.asarray(offset, dtype=float)
        return ArcCurve(origin, self.theta0 + angle, self.curvatures / scale, self.lengths * scale)

    # ------------------------------------------------------------------ JSON
    def to_dict(self) -> dict:
        """Plain JSON-ready dict with the keys of :data:`CURVE_KEYS`."""
        return {
            "origin": [float(v) for v in self.origin],
            "theta0": float(self.theta0),
            "curvatures": [float(v) for v in self.curvatures],
            "lengths": [float(v) for v in self.lengths],
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "ArcCurve":
        """Inverse of :meth:`to_dict`; other keys are ignored.

        Raises
        ------
        SolverInputError
            When a key is missing or a value is not a finite number.
        """
        if not isinstance(data, Mapping):
            raise SolverInputError("a curve must be a JSON object")
        missing = [key for key in CURVE_KEYS if key not in data]
        if missing:
            raise SolverInputError(f"curve is missing key(s): {', '.join(missing)}")
        try:
            return cls(data["origin"], data["theta0"], data["curvatures"], data["lengths"])
        except (TypeError, ValueError) as error:
            if isinstance(error, SolverInputError):
                raise
            raise SolverInputError(f"curve values must be numbers: {error}") from None

    def to_json(self) -> str:
        """Compact JSON text of :meth:`to_dict`."""
        return json.dumps(self.to_dict())

    @classmethod
    def from_json(cls, text: str) -> "ArcCurve":
        """Parse :meth:`to_json` output."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as error:
            raise SolverInputError(f"not JSON: {error.msg} at line {error.lineno}") from None
        return cls.from_dict(data)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ArcCurve):
            return NotImplemented
        return (
            self.theta0 == other.theta0
            and np.array_equal(self.origin, other.origin)
            and np.array_equal(self.curvatures, other.curvatures)
            and np.array_equal(self.lengths, other.lengths)
        )

    __hash__ = None  # type: ignore[assignment]


def _points_on_arcs(origin, theta0, curvatures, lengths, arclengths) -> np.ndarray:
    """(R, k, 2) points of R curves at arclengths (R, k) within ``[0, L_r]``.

    ``origin`` (R, 2), ``theta0`` (R,), ``curvatures`` and ``lengths`` (R, N);
    a curve of fewer elements is padded at its end with elements of zero
    length (they add nothing: their chord is zero). Each point is its
    element's start plus the chord ``u phi1(i kappa u) = u sinc(kappa u / 2)
    exp(i kappa u / 2)``: ``sin(x) / x`` has no cancellation to avoid, so no series.
    """
    rows = np.arange(len(theta0))[:, None]
    zero = np.zeros((len(theta0), 1))
    turns = curvatures * lengths
    angles = theta0[:, None] + np.concatenate((zero, np.cumsum(turns, axis=1)), axis=1)
    chords = lengths * phi1(1j * turns) * np.exp(1j * angles[:, :-1])
    gates = (origin[:, 0] + 1j * origin[:, 1])[:, None] + np.concatenate((zero, np.cumsum(chords, axis=1)), axis=1)
    gate_arclengths = np.concatenate((zero, np.cumsum(lengths, axis=1)), axis=1)
    # the element each point lies on: the last real one whose start is not beyond it (a padded curve's
    # points are then its own curve's, bit for bit); counted over the middle axis, which numpy sums a
    # row at a time
    real = lengths[:, 1:, None] > 0.0
    element = ((gate_arclengths[:, 1:-1, None] <= arclengths[:, None, :]) & real).sum(axis=1)
    u = arclengths - gate_arclengths[rows, element]
    half_turn = 0.5 * curvatures[rows, element] * u
    z = gates[rows, element] + u * sinc(half_turn) * np.exp(1j * (angles[rows, element] + half_turn))
    return np.stack((z.real, z.imag), axis=-1)


def padded_rows(rows: "list[np.ndarray] | tuple[np.ndarray, ...]") -> np.ndarray:
    """(R, N) of R one-dimensional arrays, each padded at its end with zeros to the longest N.

    Curvatures and lengths padded so are curves of fewer elements extended by
    elements of zero length (see :func:`sample_curve_arrays`).
    """
    n = max((len(row) for row in rows), default=0)
    if all(len(row) == n for row in rows):
        return np.array(rows, dtype=float).reshape(len(rows), n)
    out = np.zeros((len(rows), n))
    for index, row in enumerate(rows):
        out[index, : len(row)] = row
    return out


def sample_curve_arrays(origin: np.ndarray, theta0: np.ndarray, curvatures: np.ndarray, lengths: np.ndarray,
                        k: int) -> np.ndarray:
    """``k >= 2`` points evenly spaced in arclength on each of R curves given as arrays, both ends included.

    The curves' :meth:`ArcCurve.sample` without making the curves (the game samples
    every rope every tick), to a few ulps (the total length is summed here, not
    taken from the curve). Nothing is validated: a curve with a non-finite value
    gets non-finite points, without an error or a warning.

    Parameters
    ----------
    origin : ndarray, shape (R, 2)
        Start points (unit).
    theta0 : ndarray, shape (R,)
        Tangent angles at the start (rad).
    curvatures, lengths : ndarray, shape (R, N)
        Each element's curvature (1/unit) and length (unit, > 0); a curve of
        fewer elements is padded at its end with zero lengths (:func:`padded_rows`).
    k : int

    Returns
    -------
    ndarray, shape (R, k, 2)
    """
    if k < 2:
        raise SolverInputError("sample needs at least two points")
    origin, theta0 = np.asarray(origin, dtype=float), np.asarray(theta0, dtype=float)
    curvatures, lengths = np.asarray(curvatures, dtype=float), np.asarray(lengths, dtype=float)
    if len(theta0) == 0:
        return np.zeros((0, int(k), 2))
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        return _points_on_arcs(origin, theta0, curvatures, lengths, np.linspace(0.0, lengths.sum(axis=1), int(k), axis=1))


def sample_curves(curves: "list[ArcCurve] | tuple[ArcCurve, ...]", k: int) -> np.ndarray:
    """(R, k, 2): ``curve.sample(k)`` of R curves of any numbers of elements, in one pass.

    The game's views sample every rope every frame; one batched evaluation
    costs about what one curve's does.
    """
    if k < 2:
        raise SolverInputError("sample needs at least two points")
    if not curves:
        return np.zeros((0, int(k), 2))
    curvatures = padded_rows([curve.curvatures for curve in curves])
    lengths = padded_rows([curve.lengths for curve in curves])
    origin = np.array([curve.origin for curve in curves])
    theta0 = np.array([curve.theta0 for curve in curves])
    totals = np.array([curve.total_length for curve in curves])
    arclengths = np.linspace(0.0, totals, int(k), axis=1)
    return _points_on_arcs(origin, theta0, curvatures, lengths, arclengths)


def as_curve(curve: Any) -> ArcCurve:
    """An :class:`ArcCurve` from an ArcCurve or any object with its four attributes."""
    if isinstance(curve, ArcCurve):
        return curve
    try:
        return ArcCurve(curve.origin, curve.theta0, curve.curvatures, curve.lengths)
    except AttributeError as error:
        raise SolverInputError(f"not a curve: {error}") from None
