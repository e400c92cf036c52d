"""One rope's mass matrix, forces, stiffness and energies from Gauss nodes, in a few large array operations.

The closed forms of :mod:`game.solver.geometry` and :mod:`game.solver.dynamics`
build a step of one rope from about 150 numpy calls on arrays of N elements,
and each call costs about 1 us whatever its size: for a lone rope of ten
elements the call count is the cost. At a few Gauss-Legendre nodes per element
(:data:`LEVELS`; plus the element's end, with weight 0) the same integrals are
weighted sums over P = N (nodes + 1) points, and the whole evaluation is about
30 calls on (N, P)-sized arrays:

- the element integrals ``I_m(x) = int_0^x xi^m exp(i Y xi) d xi`` (m = 0, 1, 2)
  and ``exp(i Y x)`` at the nodes come from one matmul of the powers of the
  turns ``Y = q l`` with a constant table of their power series
  (exact to round-off within a level's turn limit);
- per element, the own Jacobian column ``o = i l^2 eps I1``, the position
  ``rho - gate = l eps I0``, the centripetal field ``sigma - sigma_e = l eps
  (c0^2 I0 + 2 c0 v l I1 + v^2 l^2 I2)`` (``theta' = c0 + v u`` inside the
  element) and the tangent ``t = eps exp(i Y x)`` come from one batched
  matmul with per-element coefficients, then one rotation by the element's
  start direction ``eps`` and one prefix-sum matmul;
- the Jacobian at every node, ``J_j = i l_j rho - d_j`` beyond element j and
  ``o`` on it, is one batched matmul; an extra row holds ``g + sigma``;
- the Gram product ``rhoS Re(J^H W J)`` gives the mass matrix and, in its extra
  column, the gravity and centripetal forces (``f = rhoS int J^T (g + sigma) ds``);
- the load Hessian ``int a_i a_j Re(conj(f_beyond) t) ds`` (levers ``a``, the
  load ``f_beyond`` carried at s, see :func:`game.solver.rod.load_terms`) is
  one product of the tangents with a constant table;
- where a rope turns fast enough to want it, the centripetal force's rate
  derivative ``2 rhoS Re(J^H W S)``: ``S_j = int_0^s theta' a_j t du`` (half the
  field's derivative in ``q'_j``) has the Jacobian's structure, ``l_j A - ds_j``
  beyond element j with ``A = int theta' t du``, and comes from one more batched
  matmul and one more product;
- an external tip force (a hand holding the tip) adds ``J(L)^T F`` to the force
  and its load Hessian, a product of the tangents with a table of the levers'
  products (:attr:`NodeRule.tip_force_table`), to the stiffness.

The integrands are entire functions of arclength whose frequency is the
element's turn, so the node sums equal the closed forms to round-off (tests
check M, f, H, the rate derivative and the energies against
:func:`~game.solver.dynamics.assemble`).
It covers what a lone rope at a still clamp needs; :func:`node_rules` says for
which models, :func:`evaluate` returns None for a state it does not cover
(turns beyond the limit), and everything else stays with the closed
forms: batches (whose per-element arithmetic, not the call count, is the
cost), N above :data:`LARGEST_N` (the tables grow as N^3), air drag and
moving clamps.
"""

from __future__ import annotations

import math
import weakref
from functools import cached_property
from typing import NamedTuple

import numpy as np

from .dynamics import Assembly
from .kinematics import gauss_unit
from .rope_model import Clamp, RopeModel, RopeState, frozen

LEVELS = ((1.0, 7, 19), (math.pi, 10, 30))
"""``(turn limit, nodes, terms)`` of the node rules, cheapest first: a rule covers the
states whose element turns ``q l`` have at most the limit as Euclidean norm (which
bounds every turn); its Gauss nodes per element and power-series terms give
round-off accuracy there (tests/solver/test_node_assembly.py; the first term
left out, ``1 / 19!`` or ``pi^30 / 30!``, is below 1e-17)."""

TURN_LIMIT = LEVELS[-1][0]
"""Largest Euclidean norm of the element turns (rad) a node evaluation covers."""

LARGEST_N = 16
"""Most elements of a rope evaluated at nodes; a load-Hessian table holds (2 P, N^2) numbers."""

# blocks of the node table, in order
_I0, _I1, _I1_AGAIN, _I2, _EXP = range(5)
_BLOCKS = 5
# rows of the per-element node values: the swept integrals int theta' (u - s_e) t du and
# int theta' t du (for the centripetal rate derivative), rho, sigma, the own Jacobian
# column / i, the tangent, then ones. Contiguous where one operation reads them: the prefix
# sums (swept, rho, sigma), the Jacobian (rho .. ones), the tangent and the first 1 behind it
_LEVER, _SWEEP, _RHO, _SIGMA, _OWN, _TANGENT, _ONE = range(7)
_RAW = _ONE  # rows the coefficient matmul makes


class NodeEvaluation(NamedTuple):
    """What a linearly implicit step of a lone rope needs at one state, from the nodes.

    A named tuple, not a frozen dataclass: one is made per step, and a tuple
    is made in a fraction of the time. Arrays are not to be written.

    Attributes
    ----------
    model, state, clamp : what was evaluated (one rope, still clamp)
    mass : (N, N) M
    force : (N,) f: gravity, elastic, internal friction, centripetal and the tip loads
    stiffness : (N, N) ``EI diag(l)`` plus the load Hessian (an external tip force included)
    gyroscopic : (N, N) or None, ``df/dq'`` of the centripetal force, where asked for
    tip : complex ``r(L) - r0``
    offsets : (N,) complex ``d / i = l rho(end of element) - o(end) / i``: ``J_j(L) = i (l_j tip - offsets_j)``
    potential, kinetic : float, as :func:`~game.solver.dynamics.energy_parts`
    momentum : (N,) ``M q'``
    """

    model: RopeModel
    state: RopeState
    clamp: Clamp
    mass: np.ndarray
    force: np.ndarray
    stiffness: np.ndarray
    gyroscopic: np.ndarray | None
    tip: complex
    offsets: np.ndarray
    potential: float
    kinetic: float
    momentum: np.ndarray

    @property
    def tip_jacobian_complex(self) -> np.ndarray:
        """(1, N) complex ``J(L)``."""
        return (1j * (self.model.lengths[0] * self.tip - self.offsets))[None]

    def assembly(self) -> Assembly:
        """The :class:`~game.solver.dynamics.Assembly` of these values."""
        return Assembly(
            model=self.model,
            curvatures=self.state.curvatures,
            angle=self.clamp.angle,
            force=self.force[None],
            damping=self.model.constants.friction,
            gyroscopic=None if self.gyroscopic is None else self.gyroscopic[None],
            stiffness=self.stiffness[None],
            mass=self.mass[None],
            rates=self.state.rates,
            clamp_spin=self.clamp.angular_velocity,
            tip_jacobian_complex=self.tip_jacobian_complex,
        )


class NodeRule:
    """The constant tables of one model's node evaluation at one level (built once by :func:`node_rules`).

    Parameters
    ----------
    model : RopeModel of one rope, N <= LARGEST_N, without air drag
    nodes : Gauss nodes per element
    terms : power-series terms of the node integrals
    """

    def __init__(self, model: RopeModel, nodes: int, terms: int):
        lengths = np.array(model.lengths[0])
        n = lengths.size
        k1 = nodes + 1
        self.n, self.k1, self.nodes = n, k1, nodes
        x, w = gauss_unit(nodes)
        x = np.append(x, 1.0)
        weights = np.append(w, 0.0)
        rho_s = float(model.rho_s[0])
        g = complex(*model.gravity[0])
        tip_load = complex(*model.tip_load[0])
        self.lengths = lengths
        self.ei_l = float(model.ei[0]) * lengths
        self.natural = np.array(model.natural_curvatures[0])
        self.friction = float(model.damping[0])
        self.damped = bool(model.damping[0])
        self.tip_load_conj = tip_load.conjugate()
        self.loaded = tip_load != 0.0

        p = np.arange(terms)[:, None]
        factorial = np.array([math.factorial(k) for k in range(terms)], dtype=float)[:, None]
        i_power = 1j ** p

        def integral(m):
            return i_power * x ** (p + m + 1) / (factorial * (p + m + 1))

        table = np.empty((terms, _BLOCKS, k1), dtype=complex)
        table[:, _I0] = integral(0)
        table[:, _I1] = integral(1)
        table[:, _I1_AGAIN] = integral(1)
        table[:, _I2] = integral(2)
        table[:, _EXP] = i_power * x**p / factorial
        # a real matmul of the real powers with the interleaved (real, imaginary) layout
        self.table = np.ascontiguousarray(table.reshape(terms, _BLOCKS * k1)).view(float)
        self.powers_seed = np.ones((n, terms))

        # per element: the raw rows over the blocks; the rate-dependent entries are written
        # per evaluation from z_e = sqrt(l_e) (c0_e, l_e v_e), c0_e = sum_{j<e} l_j v_j:
        # sigma's l (c0^2 I0 + 2 c0 v l I1 + v^2 l^2 I2) is z z^T over (I0, I1, I1, I2), the
        # swept rows l^2 (c0 I1 + v l I2) and l (c0 I0 + v l I1) are l^1.5 z and sqrt(l) z
        self.coefficients = np.zeros((n, _RAW, _BLOCKS))
        self.coefficients[:, _OWN, _I1] = lengths * lengths  # the i of o is in the Jacobian's left factor
        self.coefficients[:, _RHO, _I0] = lengths
        self.coefficients[:, _TANGENT, _EXP] = 1.0
        self.sigma_coefficients = self.coefficients[:, _SIGMA, :4].reshape(n, 2, 2)
        step = self.coefficients.strides
        self.swept_coefficients = np.lib.stride_tricks.as_strided(
            self.coefficients[:, _LEVER, _I1_AGAIN:], shape=(n, 2, 2), strides=(step[0], step[1] - 2 * step[2], step[2])
        )
        self.swept_scales = np.stack((lengths * np.sqrt(lengths), np.sqrt(lengths)), axis=1)[:, :, None]
        root = np.sqrt(lengths)
        rates_to_z = np.zeros((n, n, 2))
        for e in range(n):
            rates_to_z[:e, e, 0] = root[e] * lengths[:e]
            rates_to_z[e, e, 1] = root[e] * lengths[e]
        self.rates_to_z = rates_to_z.reshape(n, 2 * n)

        self.raw = np.zeros((_RAW, n, k1), dtype=complex)
        self.raw_out = self.raw.view(float).transpose(1, 0, 2)  # (N, rows, 2 K1), the matmul's output view
        self.values = np.ones((_ONE + 1, n, k1), dtype=complex)  # the last row stays 1
        self.values_by_element = self.values.transpose(1, 0, 2)
        self.ends = self.values[_SWEEP : _SIGMA + 1, :, nodes]  # swept, rho and sigma at the element ends
        # what one evaluation reads and writes, without the swept rows (calm) and with them (spinning):
        # coefficients, their matmul's output, the raw rows to rotate, where they go, the end
        # values to prefix-sum and the rows that take those sums
        self.views = {
            spinning: (
                self.coefficients[:, first:], self.raw_out[:, first:], self.raw[first:], self.values[first:_RAW],
                self.ends[summed - _SWEEP :], self.values[summed : _SIGMA + 1],
            )
            for spinning, first, summed in ((False, _RHO, _RHO), (True, _LEVER, _SWEEP))
        }
        self.rho_ends = self.ends[_RHO - _SWEEP]
        self.jacobian_values = self.values_by_element[:, _RHO:]
        upper = np.triu(np.ones((n, n)), 1)
        self.before = upper + 0j  # x @ before: sum_{j<e} x_j
        self.directions = np.empty(n, dtype=complex)
        below = (np.arange(n)[None, :] < np.arange(n)[:, None]).astype(float)  # [e, j]: j < e

        # the Jacobian: per element e, rows j over [rho, sigma, own / i, tangent, 1];
        # row N is g + sigma, the field the Gram product integrates against J
        left = np.zeros((n, n + 1, _ONE + 1 - _RHO), dtype=complex)
        for e in range(n):
            left[e, e, _OWN - _RHO] = 1j
            left[e, :e, 0] = 1j * lengths[:e]
            left[e, n, _SIGMA - _RHO] = 1.0
            left[e, n, _ONE - _RHO] = g
        self.left = left
        self.left_d = left[:, :n, _ONE - _RHO]  # written -d_j for j < e, per evaluation
        self.minus_i_below = -1j * below
        self.jacobian = np.zeros((n + 1, n, k1), dtype=complex)
        self.jacobian_out = self.jacobian.transpose(1, 0, 2)
        self.jacobian_real = self.jacobian.reshape(n + 1, n * k1).view(float)
        # half the centripetal field's rate derivative at the nodes, S_j = int theta' a_j t du
        # (levers a_j), per element e over all rows: l_j sweep - ds_j for j < e, lever on e
        left_sweep = np.zeros((n, n, _ONE + 1), dtype=complex)
        for e in range(n):
            left_sweep[e, e, _LEVER] = 1.0
            left_sweep[e, :e, _SWEEP] = lengths[:e]
        self.left_sweep = left_sweep
        self.left_sweep_d = left_sweep[:, :, _ONE]  # written -ds_j for j < e
        self.minus_below = -below
        self.sweep = np.zeros((n, n, k1), dtype=complex)
        self.sweep_out = self.sweep.transpose(1, 0, 2)
        self.sweep_real = self.sweep.reshape(n, n * k1).view(float)
        node_weights = (lengths[:, None] * weights[None, :]).reshape(-1)
        self.gram_weights = rho_s * np.repeat(node_weights, 2)

        # gravity potential rhoS Re(conj(g) int rho ds) as a dot product with rho's real view
        self.gravity_weights = np.empty((n * k1, 2))
        self.gravity_weights[:, 0] = rho_s * node_weights * g.real
        self.gravity_weights[:, 1] = rho_s * node_weights * g.imag
        self.gravity_weights = self.gravity_weights.reshape(-1)
        self.rho_real = self.values[_RHO].reshape(-1).view(float)
        # the tangents' real view and the first 1 + 0i of the ones row behind them,
        # which pick the elastic diagonal out of the Hessian table's last two rows
        self.tangent_real = self.values.reshape(-1).view(float)[2 * _TANGENT * n * k1 : 2 * _ONE * n * k1 + 2]
        self.total_weight = rho_s * g.conjugate() * lengths.sum()

        # load Hessian table: Re(load t) W a a^T per node, load = rhoS conj(g) (L - s) + conj(F),
        # levers a_i = l_i before the node's element, u on it, 0 beyond
        element = np.arange(n)
        levers = np.where(element[None, :] < element[:, None], lengths[None, :], 0.0)[:, None, :].repeat(k1, axis=1)
        levers[element, :, element] = lengths[:, None] * x[None, :]
        arclength = (np.cumsum(lengths) - lengths)[:, None] + lengths[:, None] * x[None, :]
        load = rho_s * g.conjugate() * (lengths.sum() - arclength) + tip_load.conjugate()
        weighted = (levers[:, :, :, None] * levers[:, :, None, :]) * (lengths[:, None] * weights[None, :])[:, :, None, None]
        self.lever_products = weighted.reshape(n * k1, n * n)  # W a a^T per node, for an external tip force
        hessian_table = np.stack((load.real[:, :, None, None] * weighted, -load.imag[:, :, None, None] * weighted), axis=2)
        elastic = np.zeros((2, n * n))
        elastic[0] = np.diag(self.ei_l).reshape(-1)
        self.hessian_table = np.concatenate((hessian_table.reshape(n * k1 * 2, n * n), elastic))

    @cached_property
    def tip_force_table(self) -> np.ndarray:
        """(2 P + 2, 2 N^2): the tangents' real view times it gives ``int Re(t) a a^T ds`` and ``int Im(t) a a^T ds``.

        An external tip force F adds ``Re(conj(F) t) = F_x Re(t) + F_y Im(t)``
        to the load, so its Hessian is their combination. Built when a rope is
        first pulled (held ropes only).
        """
        nodes, area = self.lever_products.shape
        table = np.zeros((nodes, 2, 2, area))
        table[:, 0, 0] = self.lever_products
        table[:, 1, 1] = self.lever_products
        return np.concatenate((table.reshape(2 * nodes, 2 * area), np.zeros((2, 2 * area))))

    def evaluate(
        self, model: RopeModel, state: RopeState, clamp: Clamp, turn: np.ndarray, gyroscopic: bool, tip_force: np.ndarray | None
    ) -> NodeEvaluation:
        """See :func:`evaluate`; ``turn`` (N,) is ``q l``, within this rule's level."""
        q, v = state.curvatures[0], state.rates[0]
        n, end = self.n, self.nodes
        seed = self.powers_seed
        seed[:, 1:] = turn[:, None]
        powers = np.cumprod(seed, axis=1)
        integrals = (powers @ self.table).reshape(n, _BLOCKS, 2 * self.k1)
        z = (v @ self.rates_to_z).reshape(n, 1, 2)
        np.multiply(z.reshape(n, 2, 1), z, out=self.sigma_coefficients)
        # the swept rows only where the rate derivative is wanted
        coefficients, raw_out, raw, rotated, ends, summed = self.views[gyroscopic]
        if gyroscopic:
            np.multiply(self.swept_scales, z, out=self.swept_coefficients)
        np.matmul(coefficients, integrals, out=raw_out)

        # eps_e = exp(i theta0) prod_{j<e} exp(i Y_j), the factors from the series at each element's end
        directions = self.directions
        directions[0] = clamp.direction[0]
        directions[1:] = self.raw[_TANGENT, :-1, end]
        eps = np.cumprod(directions)
        values = self.values
        np.multiply(raw, eps[:, None], out=rotated)
        summed += (ends @ self.before)[:, :, None]
        # d = i (l rho_end - o_end / i); the mask carries the i
        d = self.lengths * self.rho_ends
        d -= values[_OWN, :, end]
        np.multiply(self.minus_i_below, d, out=self.left_d)
        np.matmul(self.left, self.jacobian_values, out=self.jacobian_out)

        jacobian = self.jacobian_real
        weighted = jacobian * self.gram_weights
        gram = weighted @ jacobian.T
        mass = gram[:n, :n]
        rate_derivative = None
        if gyroscopic:
            # ds_j = l_j sweep_end_j - lever_end_j; d f / d q' = 2 rhoS Re(J^H W S)
            swept = self.lengths * self.ends[0]
            swept -= values[_LEVER, :, end]
            np.multiply(self.minus_below, swept, out=self.left_sweep_d)
            np.matmul(self.left_sweep, self.values_by_element, out=self.sweep_out)
            rate_derivative = weighted[:n] @ self.sweep_real.T
            rate_derivative *= 2.0
        bend = q - self.natural
        elastic_force = self.ei_l * bend
        force = gram[:n, n] - elastic_force
        if self.damped:
            force -= (self.friction * self.ei_l) * v
        tip = complex(self.rho_ends[-1])
        position = complex(clamp.complex_position[0])
        potential = float(bend @ elastic_force) * 0.5 - float(self.rho_real @ self.gravity_weights)
        potential -= (self.total_weight * position).real
        if self.loaded:
            potential -= (self.tip_load_conj * (position + tip)).real
        # the tip's loads: the constant one (in the energy) and an external force (not)
        loads_conj = self.tip_load_conj
        if tip_force is not None:
            loads_conj += complex(tip_force[0, 0], -tip_force[0, 1])
        if loads_conj != 0.0:
            force += ((1j * loads_conj) * (self.lengths * tip - d)).real
        stiffness = (self.tangent_real @ self.hessian_table).reshape(n, n)
        if tip_force is not None:
            stiffness += (tip_force[0] @ (self.tangent_real @ self.tip_force_table).reshape(2, n * n)).reshape(n, n)
        momentum = mass @ v
        kinetic = 0.5 * float(v @ momentum)
        return NodeEvaluation(
            model, state, clamp, frozen(mass), force, stiffness, rate_derivative, tip, d, potential, kinetic, momentum
        )


_RULES: "weakref.WeakKeyDictionary[RopeModel, tuple[tuple[float, NodeRule], ...]]" = weakref.WeakKeyDictionary()


def node_rules(model: RopeModel) -> tuple[tuple[float, NodeRule], ...]:
    """``(turn limit, NodeRule)`` of ``model`` per level of :data:`LEVELS` (built once); empty where the nodes do not cover it.

    Covered: one rope of at most :data:`LARGEST_N` elements without air drag.
    """
    try:
        return _RULES[model]
    except KeyError:
        pass
    covered = model.n_ropes == 1 and model.n_arcs <= LARGEST_N and not model.drag.any()
    rules = tuple((limit, NodeRule(model, nodes, terms)) for limit, nodes, terms in LEVELS) if covered else ()
    _RULES[model] = rules
    return rules


def evaluate(
    model: RopeModel, state: RopeState, clamp: Clamp, gyroscopic: bool = False, tip_force: np.ndarray | None = None
) -> NodeEvaluation | None:
    """The assembly (with its stiffness) and the energies of a lone rope.

    Parameters
    ----------
    model : RopeModel of one rope
    state : RopeState (1, N)
    clamp : Clamp (1,), still
    gyroscopic : bool, also the centripetal force's rate derivative
    tip_force : (1, 2), optional external force at the tip (in the force and the
        stiffness, as :func:`~game.solver.dynamics.assemble`; not in the energy)

    Returns
    -------
    NodeEvaluation, as :func:`~game.solver.dynamics.assemble` and
    :func:`~game.solver.dynamics.energy_parts`; None for a model
    :func:`node_rules` does not cover or where the Euclidean norm of the
    element turns exceeds :data:`TURN_LIMIT`.
    """
    rules = node_rules(model)
    if not rules:
        return None
    turn = state.curvatures[0] * rules[0][1].lengths
    size = turn @ turn
    for limit, rule in rules:
        if size <= limit * limit:
            return rule.evaluate(model, state, clamp, turn, gyroscopic, tip_force)
    return None
