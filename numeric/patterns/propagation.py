"""Propagation of the slit angles through an M x N tessellation (SM Sec. IV,
eq:supp-sp-complementary) and the loop mismatch of the 3 x 3 part around P[2,2].

Each slit has one degree of freedom (:class:`numeric.slits.slit.Slit`: all four angles from
``x = cos(alpha)``).  The states of all slits are propagated along a spanning tree of the slit
grid with the complementary relations eq:supp-sp-complementary (at a hinge shared by two
voids the two angles sum to pi); see :mod:`numeric.patterns.kinematics` for the choice of the
tree and the precision near the compact states.  The functions act on a pattern (duck-typed:
``M, N, K, omega_node, layout, slit_sides``), never on the facade class.
"""
from __future__ import annotations

import heapq
import math
from fractions import Fraction

import mpmath
import numpy as np
from mpmath import libmp

from numeric.input.numbers import real_input_mp
from numeric.input.precision import result, to_ctx, working
from numeric.patterns.errors import DeploymentDomainError
from numeric.patterns.inputs import dps_arg, pattern_arg, real_arg
from numeric.slits.loop import Loop
from numeric.slits.slit import Slit

__all__ = ["loop_slits", "loop_of", "propagate", "relation_mismatches", "loop_mismatch",
           "cos_input"]


def cos_input(value, name, dps):
    """A cos(omega) argument: a float in [-1, 1] (``dps=None``) or an mpf of the global
    context carrying ``dps`` digits (exact input such as ``"-1/3"`` or SymPy numbers keeps
    them), else :class:`DeploymentDomainError` naming ``name``."""
    cf = real_arg(value, name, "[-1, 1]", DeploymentDomainError)
    if not -1 <= cf <= 1:
        raise DeploymentDomainError(f"{name} must lie in [-1, 1], got {cf!r}")
    if dps is None:
        return cf
    with working(dps + 10) as ctx:
        try:
            v = real_input_mp(ctx, value, name, "[-1, 1]")
        except ValueError as exc:
            raise DeploymentDomainError(str(exc)) from None
        if not -1 <= v <= 1:
            raise DeploymentDomainError(f"{name} must lie in [-1, 1], got {cf!r}")
        return result(v, dps + 10)


# ----------------------------------------------------------------------------------------
# slit objects of a tessellation
# ----------------------------------------------------------------------------------------
def _sides(tess, node, dps):
    return tess.slit_sides(node, dps)


def _slits_for(tess, node, dps=None):
    """Slit objects of one node: original, relabelled from F1 (c,d,a,b), reflected (d,c,b,a)."""
    cache = tess.__dict__.setdefault("_slit_objects", {})
    key = (node, dps)
    if key not in cache:
        a, b, c, d = _sides(tess, node, dps)
        if dps is not None:
            # exact binary values, closure a + b = c + d made exact
            a, b, c = (_frac(t) for t in (a, b, c))
            d = a + b - c
        cache[key] = _LazySlits(a, b, c, d, tess.K)
    return cache[key]


class _LazySlits:
    """The relabellings of one void, built on first use."""

    _SIDES = {"orig": (0, 1, 2, 3), "rot2": (2, 3, 0, 1), "refl": (3, 2, 1, 0)}

    def __init__(self, a, b, c, d, K):
        self.sides = (a, b, c, d)
        self.K = K
        self._made = {}

    def __getitem__(self, name):
        if name not in self._made:
            s = self.sides
            self._made[name] = Slit(*(s[i] for i in self._SIDES[name]), self.K)
        return self._made[name]


def loop_slits(tess, dps=None):
    """The four slits around ``P[2,2]`` as the main-text loop C_1..C_4 with
    ``cos(alpha_i) = -cos(beta_{i+1})`` and ``beta_1 = omega``:
    ``C_1 = C[2,2]``, ``C_2 = C[1,2]``, ``C_3 = C[1,1]`` and ``C_4 = C[2,1]`` relabelled from
    ``F1`` (sides ``(c, d, a, b)``: alpha_3 = gamma[1,1], beta_3 = delta[1,1]; alpha_4 =
    gamma[2,1], beta_4 = delta[2,1])."""
    pattern_arg(tess)
    dps = dps_arg(dps)
    if tess.M < 3 or tess.N < 3:
        raise ValueError("a strip (M or N = 2) has no 3 x 3 loop")
    return [_slits_for(tess, (2, 2), dps)["orig"], _slits_for(tess, (1, 2), dps)["orig"],
            _slits_for(tess, (1, 1), dps)["rot2"], _slits_for(tess, (2, 1), dps)["rot2"]]


def loop_of(tess, dps=None):
    """:class:`numeric.slits.loop.Loop` of the 3 x 3 part around P[2,2]; ``dps``: slits from
    the sides at ``dps`` digits (pattern built with ``dps``)."""
    return Loop(loop_slits(tess, dps))


# ----------------------------------------------------------------------------------------
def _invert_gbar(slit, y, dps):
    """x in the domain of ``slit`` with slit.gbar(x) = y (gbar is strictly decreasing).

    Uses :meth:`numeric.slits.slit.Slit.gbar_inverse` (closed-form start + bracketed Newton); a
    propagated y that overshoots the range [-1, gbar(x_min)] by rounding (up to 1e-13
    relative, the tolerance of the deployment chain) is clamped onto it first."""
    if y == -1:
        # compact state: exact (x = 1 - eps would give alpha = sqrt(2 eps))
        return 1.0 if dps is None else result(_mpf(1), dps + 8)
    lo, _hi = slit.domain(None)
    yf = float(y)
    glo = float(slit.gbar(lo))
    if yf < -1 - 1e-15 or yf > glo + 1e-13 * (1 + abs(glo)):
        raise DeploymentDomainError(f"cos(beta) = {yf} not reachable by {slit!r}")
    if dps is None:
        return float(slit.gbar_inverse(min(max(yf, -1.0), glo)))
    with working(dps + 8) as ctx:
        yv = to_ctx(ctx, y)
        top = to_ctx(ctx, slit.gbar(slit.domain(dps + 8)[0], dps + 8))
        yv = min(max(yv, -ctx.one), top)
        return slit.gbar_inverse(result(yv, dps + 8), dps + 8)


def _state_from(tess, node, role, cos_theta, dps):
    """All four angles of the slit at ``node`` given cos of its angle at vertex ``role``
    (0 = alpha at F2, 1 = beta at X1, 2 = gamma at F1, 3 = delta at X2)."""
    sl = _slits_for(tess, node, dps)
    if role == 0:
        return tuple(sl["orig"].angles(cos_theta, dps))
    if role == 2:
        g, d, a, b = sl["rot2"].angles(cos_theta, dps)
        return (a, b, g, d)
    if role == 1:
        x = _invert_gbar(sl["orig"], cos_theta, dps)
        return tuple(sl["orig"].angles(x, dps))
    # delta: the reflected void (d, c, b, a) has angles (alpha, delta, gamma, beta)
    x = _invert_gbar(sl["refl"], cos_theta, dps)
    a, d, g, b = sl["refl"].angles(x, dps)
    return (a, b, g, d)


def _neighbours(tess, node):
    """(neighbour, own role, neighbour role) for every slit adjacent to ``node``."""
    p, q = node
    M, N = tess.M, tess.N
    if (p + q) % 2 == 0:
        cand = (((p - 1, q), 0, 1), ((p + 1, q), 2, 3), ((p, q - 1), 1, 2), ((p, q + 1), 3, 0))
    else:
        cand = (((p + 1, q), 1, 0), ((p - 1, q), 3, 2), ((p, q + 1), 2, 1), ((p, q - 1), 0, 3))
    return [c for c in cand if 1 <= c[0][0] <= M - 1 and 1 <= c[0][1] <= N - 1]


def propagate(tess, cos_omega, dps=None):
    """Angles (alpha, beta, gamma, delta) of every slit at ``cos(omega)`` (tree propagation).

    Returns ``(states, tree_edges)``; raises :class:`DeploymentDomainError` when some slit
    leaves its feasible domain.
    """
    pattern_arg(tess)
    dps = dps_arg(dps)
    cos_omega = cos_input(cos_omega, "cos(omega)", dps)
    node0 = tess.omega_node
    # start where omega enters as an F-type angle (direct evaluation, exact at compact
    # states): the neighbour whose F vertex is X1 of the omega slit, gamma or alpha = pi-omega
    root, role, arg = node0, 1, cos_omega
    for nb, r_own, r_nb in _neighbours(tess, node0):
        if r_own == 1 and r_nb in (0, 2):
            root, role = nb, r_nb
            arg = -cos_omega if dps is None else _neg(cos_omega)
            break
    try:
        states = {root: _state_from(tess, root, role, arg, dps)}
    except DeploymentDomainError:
        raise
    except ValueError as exc:  # Slit.angles outside its domain
        raise DeploymentDomainError(f"cos(omega) = {float(cos_omega)} infeasible: {exc}") \
            from None
    heap = []
    tree = []
    counter = 0

    def push(node):
        nonlocal counter
        for nb, r_own, r_nb in _neighbours(tess, node):
            if nb not in states:
                cost = 0 if r_nb in (0, 2) else 1
                heapq.heappush(heap, (cost, counter, node, nb, r_own, r_nb))
                counter += 1

    push(root)
    while heap:
        cost, _, src, nb, r_own, r_nb = heapq.heappop(heap)
        if nb in states:
            continue
        th = states[src][r_own]
        if dps is None:
            c = -math.cos(th)
        else:
            with working(dps + 5) as ctx:
                c = result(-ctx.cos(to_ctx(ctx, th)), dps + 5)
        try:
            states[nb] = _state_from(tess, nb, r_nb, c, dps)
        except DeploymentDomainError:
            raise
        except ValueError as exc:
            raise DeploymentDomainError(
                f"cos(omega) = {float(cos_omega)} infeasible: slit {nb}: {exc}") from None
        tree.append((src, nb))
        push(nb)
    return states, tree


def relation_mismatches(tess, cos_omega, dps=None):
    """Signed compatibility residuals: ``cos(theta_S) + cos(theta_T)`` at every hinge shared
    by two slits S, T whose complementary relation (eq:supp-sp-complementary) is not a tree
    edge of :func:`propagate` ((M-2)(N-2) values, one per independent loop; with the
    omega slit, the loop around P[2,2] gives ``cos(beta[2,2]) - cos(omega)`` up to the
    relabelling).  All vanish exactly at the compatible states; smooth in the pattern."""
    states, tree = propagate(tess, cos_omega, dps)
    used = {frozenset(e) for e in tree}
    out = []
    cos = math.cos
    for node in tess.layout.nodes:
        for nb, r_own, r_nb in _neighbours(tess, node):
            if node < nb and frozenset((node, nb)) not in used:
                if dps is None:
                    out.append(cos(states[node][r_own]) + cos(states[nb][r_nb]))
                else:
                    with working(dps) as ctx:
                        out.append(result(ctx.cos(to_ctx(ctx, states[node][r_own]))
                                          + ctx.cos(to_ctx(ctx, states[nb][r_nb])), dps))
    return np.array(out) if dps is None else out


def loop_mismatch(tess, x, dps=None):
    """h(x) = cos(beta_1) after one turn around ``P[2,2]`` minus x, x = cos(omega).

    Chain (all ``alpha``-type evaluations, eq:supp-sp-complementary):
    ``gamma[2,1] = pi - omega`` -> ``delta[2,1]``; ``gamma[1,1] = pi - delta[2,1]`` ->
    ``delta[1,1]``; ``alpha[1,2] = pi - delta[1,1]`` -> ``beta[1,2]``;
    ``alpha[2,2] = pi - beta[1,2]`` -> ``beta[2,2]``.  Float: ``x`` may be an array.
    """
    S1, S2, S3, S4 = loop_slits(tess, dps)
    neg = (lambda v: -v) if dps is None else _neg
    y = S4.gbar(neg(x), dps)
    y = S3.gbar(neg(y), dps)
    y = S2.gbar(neg(y), dps)
    y = S1.gbar(neg(y), dps)
    if dps is None:
        return y - x
    with working(dps) as ctx:
        return result(to_ctx(ctx, y) - to_ctx(ctx, x), dps)


def _frac(x):
    """Exact Fraction of a binary mpf / float."""
    if isinstance(x, float):
        return Fraction(x)
    sign, m, e, _ = mpmath.mpf(x)._mpf_ if not hasattr(x, "_mpf_") else x._mpf_
    val = Fraction(int(m)) * (Fraction(2) ** int(e))
    return -val if sign else val


def _neg(x):
    """-x exactly (mpf negation would round to the caller's global precision)."""
    if isinstance(x, float) or isinstance(x, int):
        return mpmath.mp.make_mpf(libmp.from_float(-float(x)) if isinstance(x, float)
                                  else libmp.from_int(-x))
    if hasattr(x, "_mpf_"):
        return mpmath.mp.make_mpf(libmp.mpf_neg(x._mpf_))
    return -x


def _mpf(x):
    return x if hasattr(x, "_mpf_") else mpmath.mpf(x)
