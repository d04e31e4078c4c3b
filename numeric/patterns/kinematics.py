"""Deployment kinematics of an M x N SQK tessellation (SM Sec. IV, eq:supp-sp-trans,
eq:supp-sp-complementary, eq:supp-sp-deformation, eq:supp-sp-comp).

Kinematic parameter: ``omega = beta`` of the slit ``C[2,2]`` (SM: omega = beta_{2,2}), the
opening angle at ``X1 = x[2,2]`` between the void side ``a`` (panel ``P[2,2]``) and side ``b``
(panel ``P[3,2]``); ``cos(omega) = -1`` is the undeployed (compact) state.  For a strip the
slit is ``C[min(2, M-1), min(2, N-1)]``.  In the 3 x 3 loop of the main text this is
``beta_1`` (``tess.loop()`` acts on the same variable).  Conventions of the pattern:
:mod:`numeric.patterns.pattern`.

Relaxed tessellation
--------------------
1. *Slit states.*  Each slit has one degree of freedom (``numeric.slit.Slit``: all four
   angles from ``x = cos(alpha)``).  The states of all slits are propagated along a spanning
   tree of the slit grid with the complementary relations eq:supp-sp-complementary (at a
   hinge shared by two voids the two angles sum to pi).  The tree starts at the slit whose F
   vertex is ``x[2,2]`` (``C[2,1]``, ``gamma[2,1] = pi - omega``; for strips the neighbour
   of the omega slit at its ``X1``, if any), so the omega slit's own state comes around the
   loop and the only non-zero gap of a 3 x 3 tessellation is at ``x'[2,2]``, as in
   eq:supp-sp-comp.  Tree edges that give the new slit's ``alpha`` or ``gamma`` are
   evaluated directly with ``Slit.angles`` (``gamma``: the same void relabelled from
   ``F1``, sides ``(c, d, a, b)``); edges giving ``beta`` or ``delta`` invert the monotone
   ``Slit.gbar`` (bisection + Newton; reflected void ``(d, c, b, a)`` for ``delta``).
   Edges of the first kind are preferred: for M, N >= 3 no inversion is needed; strips need
   them.  The angle passed between slits is ``x = -cos(theta)``; exactly at the compact
   state ``cos(omega) = -1`` everything is exact, while at the other compact end
   (``cos(omega) -> 1``, ``beta -> 0``) and at the domain ends (``alpha`` or ``gamma -> pi``)
   angles recovered from cosines carry about half the digits (gaps ~1e-8 in float64).
   The realised angle at ``x[2,2]`` between ``P[2,2]`` and ``P[3,2]`` is ``omega`` exactly
   (``eta`` of ``tess.omega_triple()`` on ``config.corners``).
2. *Panels.*  ``P[1,1]`` is fixed; panels are placed along the bottom row (left to right)
   and then up every column (eq:supp-sp-trans), each by the rotation about the shared hinge
   (eq:supp-sp-deformation).  At a void vertex ``V`` with void angle ``theta`` (undeployed
   ``theta_0 = 0`` at F1, F2 and ``pi`` at X1, X2) the panel holding the void edge to the next
   vertex of ``F2 X1 F1 X2`` turns by ``theta_0 - theta`` (counter-clockwise about the
   outward normal) relative to the panel holding the edge to the previous vertex.
3. *Residuals* (eq:supp-sp-comp).  The hinges between horizontal neighbours in rows
   ``j >= 2`` are disconnected: ``config.residuals[k]`` is the distance (a length) between
   the two images of the ``k``-th disconnected hinge vertex, ``config.disconnected[k]`` its
   ``(vertex, panel, panel)``.  All residuals vanish exactly at the compatible states: every
   slit owns a tree hinge whose rotation uses its own angle, so zero gaps force every
   complementary relation.
"""
from __future__ import annotations

import heapq
import math

import numpy as np

from numeric.input.precision import check_dps, result, to_ctx, working

__all__ = ["Configuration", "deploy", "compatible_states", "loop_of", "loop_slits",
           "FloppyTessellationError", "IncompatibleCountError", "DeploymentDomainError",
           "feasible_interval", "loop_mismatch", "relation_mismatches", "propagate"]


class FloppyTessellationError(ValueError):
    """Every cos(omega) of the feasible domain is compatible (K = 0 parallelograms, strips)."""


class IncompatibleCountError(RuntimeError):
    """A compatible-state search found other than 1 or 2 states (contradicts Theorem 1)."""


class DeploymentDomainError(ValueError):
    """cos(omega) outside the feasible domain (some void angle would pass pi)."""


# ----------------------------------------------------------------------------------------
# slit objects of a tessellation
# ----------------------------------------------------------------------------------------
def _slit_cls():
    from numeric.slits.slit import Slit

    return Slit


def _sides(tess, node, dps):
    return tess.slit_sides(node, dps)


def _slits_for(tess, node, dps=None):
    """Slit objects of one node: original, relabelled from F1 (c,d,a,b), reflected (d,c,b,a)."""
    cache = tess.__dict__.setdefault("_slit_objects", {})
    key = (node, dps)
    if key not in cache:
        Slit = _slit_cls()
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
            self._made[name] = _slit_cls()(*(s[i] for i in self._SIDES[name]), self.K)
        return self._made[name]


def loop_slits(tess, dps=None):
    """The four slits around ``P[2,2]`` as the main-text loop C_1..C_4 with
    ``cos(alpha_i) = -cos(beta_{i+1})`` and ``beta_1 = omega``:
    ``C_1 = C[2,2]``, ``C_2 = C[1,2]``, ``C_3 = C[1,1]`` and ``C_4 = C[2,1]`` relabelled from
    ``F1`` (sides ``(c, d, a, b)``: alpha_3 = gamma[1,1], beta_3 = delta[1,1]; alpha_4 =
    gamma[2,1], beta_4 = delta[2,1])."""
    if tess.M < 3 or tess.N < 3:
        raise ValueError("a strip (M or N = 2) has no 3 x 3 loop")
    return [_slits_for(tess, (2, 2), dps)["orig"], _slits_for(tess, (1, 2), dps)["orig"],
            _slits_for(tess, (1, 1), dps)["rot2"], _slits_for(tess, (2, 1), dps)["rot2"]]


def loop_of(tess, dps=None):
    """numeric.loop.Loop of the 3 x 3 part around P[2,2]; ``dps``: slits from the sides at
    ``dps`` digits (pattern built with ``dps``)."""
    from numeric.slits.loop import Loop

    return Loop(loop_slits(tess, dps))


# ----------------------------------------------------------------------------------------
# arithmetic helpers (float / mp)
# ----------------------------------------------------------------------------------------
class _Num:
    def __init__(self, ctx=None):
        self.ctx = ctx
        if ctx is None:
            self.cos, self.sin, self.sqrt, self.pi = math.cos, math.sin, math.sqrt, math.pi
            self.conv = float
        else:
            self.cos, self.sin, self.sqrt, self.pi = ctx.cos, ctx.sin, ctx.sqrt, ctx.pi
            self.conv = lambda x: to_ctx(ctx, x)


def _real_or_domain_error(value, name, allowed):
    """``value`` as a float; not a finite real number -> DeploymentDomainError naming it."""
    from numeric.input.numbers import real_input_float

    try:
        return float(real_input_float(value, name, allowed))
    except ValueError as exc:
        raise DeploymentDomainError(str(exc)) from None


def _invert_gbar(slit, y, dps):
    """x in the domain of ``slit`` with slit.gbar(x) = y (gbar is strictly decreasing).

    Uses :meth:`numeric.slit.Slit.gbar_inverse` (closed-form start + bracketed Newton); a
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


# ----------------------------------------------------------------------------------------
# rigid placement
# ----------------------------------------------------------------------------------------
def _unit_points(tess, dps):
    """Vertices as unit vectors (K > 0) or plane points (K = 0): float or mp object array."""
    K = tess.K
    if dps is None:
        G = tess.G
        if float(K) == 0:
            return np.stack([G[:, 0], G[:, 1], np.ones(len(G))], axis=1)
        rk = math.sqrt(float(K))
        n = np.sqrt(1 + float(K) * (G[:, 0] ** 2 + G[:, 1] ** 2))
        return np.stack([np.ones(len(G)), rk * G[:, 0], rk * G[:, 1]], axis=1) / n[:, None]
    with working(dps) as ctx:
        Kv = to_ctx(ctx, tess.Kmp if hasattr(tess, "Kmp") else K)
        rk = ctx.sqrt(Kv)
        out = np.empty((tess.layout.nv, 3), dtype=object)
        for i in range(tess.layout.nv):
            u, v = to_ctx(ctx, tess.Gmp[i, 0]), to_ctx(ctx, tess.Gmp[i, 1])
            if Kv == 0:
                out[i] = [u, v, ctx.one]
            else:
                n = ctx.sqrt(1 + Kv * (u * u + v * v))
                out[i] = [1 / n, rk * u / n, rk * v / n]
        return out


def _rotation(planar, k, c, s, num):
    """Rotation by angle with cos c, sin s about unit axis k (sphere) or point k (plane)."""
    one = 1 if num.ctx is None else num.ctx.one
    zero = 0 * one
    if planar:
        x, y = k[0], k[1]
        return np.array([[c, -s, x - c * x + s * y], [s, c, y - s * x - c * y],
                         [zero, zero, one]], dtype=object if num.ctx else float)
    kx, ky, kz = k
    C = 1 - c
    return np.array([[c + kx * kx * C, kx * ky * C - kz * s, kx * kz * C + ky * s],
                     [ky * kx * C + kz * s, c + ky * ky * C, ky * kz * C - kx * s],
                     [kz * kx * C - ky * s, kz * ky * C + kx * s, c + kz * kz * C]],
                    dtype=object if num.ctx else float)


def _placement_plan(tess):
    """Tree hinges (parent, child, vertex, void, role, child_is_next) and disconnected ones."""
    plan = tess.__dict__.get("_placement_plan")
    if plan is not None:
        return plan
    L = tess.layout
    P = L.panel_index
    M, N = tess.M, tess.N
    order = [((i, 1), (i + 1, 1)) for i in range(1, M)]
    order += [((i, j), (i, j + 1)) for i in range(1, M + 1) for j in range(1, N)]
    tree = []
    for pa, ch in order:
        a, b = P[pa], P[ch]
        v = L.hinge_of[frozenset((a, b))]
        cands = L.hinge_voids[v]
        pref = sorted(cands, key=lambda c: {0: 0, 3: 1, 1: 2, 2: 3}[c[1]])
        k, r, nxt, prv = pref[0]
        tree.append((a, b, v, k, r, b == nxt))
    tree_pairs = {frozenset((t[0], t[1])) for t in tree}
    disc = [(v, *sorted(key)) for key, v in L.hinge_of.items() if key not in tree_pairs]
    disc.sort()
    plan = (tree, disc)
    tess.__dict__["_placement_plan"] = plan
    return plan


class Configuration:
    """A deployed (relaxed) tessellation at ``cos_omega``.

    Attributes: ``tess``, ``cos_omega``, ``dps``, ``angles`` (dict node -> (alpha, beta,
    gamma, delta)), ``transforms`` (per panel: 3x3 rotation (K > 0, unit sphere) or
    homogeneous planar motion (K = 0)), ``corners`` (numpy ``(P, 4, 3)`` deployed corners,
    float, same order as ``tess.corners()``), ``residuals`` (gaps at the disconnected hinges,
    lengths, eq:supp-sp-comp; mp values when ``dps`` is given), ``disconnected``.
    """

    def __init__(self, tess, cos_omega, dps, angles, transforms, corners, residuals,
                 disconnected, corners_mp=None):
        self.tess = tess
        self.cos_omega = cos_omega
        self.dps = dps
        self.angles = angles
        self.transforms = transforms
        self.corners = corners
        self.corners_mp = corners_mp
        self.residuals = residuals
        self.disconnected = disconnected

    @property
    def max_residual(self):
        return max((abs(r) for r in self.residuals), default=0.0)

    @property
    def panel_ids(self):
        return self.tess.panel_ids

    def to_json(self):
        from numeric.exports.export import configuration_json

        return configuration_json(self)

    def to_obj(self):
        from numeric.exports.export import obj_text

        return obj_text(self.corners, self.panel_ids)

    def plot(self, path, view="3d", title=None):
        """PNG of the deployed panels (``view`` = "3d" or "pattern")."""
        from numeric.exports.export import plot

        return plot(self.corners, self.tess.K, path, view=view, title=title)


def deploy(tess, cos_omega, dps=None):
    """The relaxed tessellation ``tess`` at ``cos(omega)`` (module docstring).

    ``cos_omega`` in the feasible domain ``[-1, c_r]``; ``dps`` (requires a pattern built
    with at least that ``dps``) evaluates angles, rotations and residuals in mpmath.
    """
    check_dps(dps)
    cf = _real_or_domain_error(cos_omega, "cos(omega)", "[-1, 1]")
    if not (math.isfinite(cf) and -1 <= cf <= 1):
        raise DeploymentDomainError(f"cos(omega) must lie in [-1, 1], got {cos_omega!r}")
    if dps is not None and (tess.dps is None or tess.dps < dps):
        raise ValueError(f"deploy at dps={dps} needs a pattern built with dps >= {dps}")
    states, _ = propagate(tess, cos_omega, dps)
    L = tess.layout
    planar = float(tess.K) == 0
    X = _unit_points(tess, dps)
    tree, disc = _placement_plan(tess)
    ctx_mgr = working(dps) if dps is not None else None
    ctx = ctx_mgr.__enter__() if ctx_mgr is not None else None
    try:
        num = _Num(ctx)
        eye = np.eye(3) if ctx is None else np.array(
            [[ctx.one if i == j else ctx.zero for j in range(3)] for i in range(3)], dtype=object)
        R = [None] * len(L.panel_ids)
        R[0] = eye
        for a, b, v, k, r, child_next in tree:
            th = states[L.nodes[k]][r]
            th = th if ctx is None else to_ctx(ctx, th)
            # rotation of "next" relative to "prev" is theta_0 - theta
            if r in (0, 2):
                c, s = num.cos(th), -num.sin(th)
            else:
                c, s = -num.cos(th), num.sin(th)
            if not child_next:
                s = -s
            R[b] = R[a].dot(_rotation(planar, X[v], c, s, num))
        pv = L.panel_vertices
        cor = []
        for pidx in range(len(R)):
            cor.append(np.array([R[pidx].dot(X[v]) for v in pv[pidx]]))
        cor = np.array(cor)
        res = []
        for v, a, b in disc:
            diff = R[a].dot(X[v]) - R[b].dot(X[v])
            if planar:
                g = num.sqrt(diff[0] * diff[0] + diff[1] * diff[1])
            else:
                g = num.sqrt(diff[0] * diff[0] + diff[1] * diff[1] + diff[2] * diff[2]) / \
                    num.sqrt(num.conv(tess.Kmp if (ctx is not None and hasattr(tess, "Kmp"))
                                      else tess.K))
            res.append(g if ctx is None else result(g, dps))
        # 3D output points
        if planar:
            out = cor.astype(float).copy()
            out[:, :, 2] = 0.0
            out_mp = None
            if ctx is not None:
                out_mp = cor.copy()
                for idx in np.ndindex(out_mp.shape[:2]):
                    out_mp[idx][2] = ctx.zero
        else:
            scale = 1 / num.sqrt(num.conv(tess.Kmp if (ctx is not None and hasattr(tess, "Kmp"))
                                          else tess.K))
            out_mp = (cor * scale) if ctx is not None else None
            out = np.array((cor * scale).tolist(), dtype=float)
        if ctx is not None:
            out_mp = np.vectorize(lambda z: result(z, dps), otypes=[object])(out_mp)
            R = [np.vectorize(lambda z: result(z, dps), otypes=[object])(m) for m in R]
            states = {n: tuple(st) for n, st in states.items()}
    finally:
        if ctx_mgr is not None:
            ctx_mgr.__exit__(None, None, None)
    resid = np.array(res, dtype=float) if dps is None else res
    return Configuration(tess, cos_omega, dps, states, R, out, resid, disc, corners_mp=out_mp)


# ----------------------------------------------------------------------------------------
# compatible states
# ----------------------------------------------------------------------------------------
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
    from fractions import Fraction

    import mpmath

    if isinstance(x, float):
        return Fraction(x)
    sign, m, e, _ = mpmath.mpf(x)._mpf_ if not hasattr(x, "_mpf_") else x._mpf_
    val = Fraction(int(m)) * (Fraction(2) ** int(e))
    return -val if sign else val


def _neg(x):
    """-x exactly (mpf negation would round to the caller's global precision)."""
    import mpmath
    from mpmath import libmp

    if isinstance(x, float) or isinstance(x, int):
        return mpmath.mp.make_mpf(libmp.from_float(-float(x)) if isinstance(x, float)
                                  else libmp.from_int(-x))
    if hasattr(x, "_mpf_"):
        return mpmath.mp.make_mpf(libmp.mpf_neg(x._mpf_))
    return -x


def _mpf(x):
    import mpmath

    return x if hasattr(x, "_mpf_") else mpmath.mpf(x)


def _chain_feasible(tess, x):
    try:
        loop_mismatch(tess, x)
        return True
    except ValueError:
        return False


def feasible_interval(tess, tol=1e-15, full=True):
    """Upper end c_r of the feasible domain [-1, c_r] of the 3 x 3 loop around P[2,2]
    and of the whole relaxed tessellation: ``(c_loop, c_all)`` (bisection on feasibility);
    ``full=False`` returns ``c_loop`` only."""
    cache = tess.__dict__.get("_feasible")
    if cache is not None:
        return cache if full else cache[0]

    def top(ok):
        if ok(1.0):
            return 1.0
        lo, hi = -1.0, 1.0
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if ok(mid) else (lo, mid)
        return lo

    c_loop = top(lambda x: _chain_feasible(tess, x)) if tess.M >= 3 and tess.N >= 3 else 1.0
    if not full:
        return c_loop

    def all_ok(x):
        try:
            propagate(tess, x)
            return True
        except ValueError:
            return False

    c_all = top(all_ok)
    tess.__dict__["_feasible"] = (c_loop, c_all)
    return c_loop, c_all


def _refine_root(tess, x0, lo, hi, dps):
    """mpmath Newton refinement (fixed-step difference quotient) of a simple root of
    :func:`loop_mismatch` from the float root ``x0``; stays within 1e-6 of ``x0``."""
    with working(dps) as ctx:
        f = lambda t: to_ctx(ctx, loop_mismatch(tess, result(t, dps), dps))
        x = ctx.mpf(x0)
        h = ctx.mpf(10) ** (-(dps // 2 + 2))
        for _ in range(dps // 3 + 30):
            fx = f(x)
            d = (f(x + h) - fx) / h if x + h <= hi else (fx - f(x - h)) / h
            if d == 0:
                break
            step = fx / d
            x = x - step
            if abs(x - x0) > 1e-6:
                raise IncompatibleCountError(f"mpmath refinement of the root {x0} diverged")
            if abs(step) < ctx.mpf(10) ** (-dps - 3):
                break
        return result(x, dps)


def compatible_states(tess, dps=None, n_grid=64, tol=None):
    """Every cos(omega*) in the feasible domain where all residuals vanish, ascending.

    Search: by Theorem 1 the compatible states of the tessellation are among the roots of
    the convex loop mismatch h (:func:`loop_mismatch`) of the 3 x 3 part around ``P[2,2]``:
    -1 and at most one more (sign change of h on a grid of ``n_grid`` points; if ``h'(-1)
    < 0`` the interval next to -1 is bracketed too; brentq, then mpmath at ``dps``).  A root
    is kept when the whole relaxed tessellation closes there (max residual below ``tol``,
    default ``1e-7 * side`` for float, ``10**(3 - dps//2) * side`` with ``dps``: angles from
    cosines near the compact states carry half the digits).  Raises
    :class:`FloppyTessellationError` when h vanishes identically (strips, K = 0
    parallelograms) and :class:`IncompatibleCountError` for a count other than 1 or 2.
    """
    from scipy.optimize import brentq

    check_dps(dps)
    side = float(tess.side)
    if tol is None:
        tol = 1e-7 * side if dps is None else 10.0 ** (3 - dps // 2) * side
    if tess.M < 3 or tess.N < 3:
        raise FloppyTessellationError(
            "a strip (M or N = 2) is rigidly deployable: every cos(omega) is compatible")
    c_loop = feasible_interval(tess, full=False)
    xs = np.linspace(-1.0, c_loop, n_grid + 1)
    hs = np.array([float(loop_mismatch(tess, float(x))) for x in xs])
    scale = max(1.0, float(np.max(np.abs(hs))))
    if np.max(np.abs(hs)) < 1e-13:
        cfg = [deploy(tess, float(x)).max_residual for x in xs[1::max(1, n_grid // 8)]]
        if max(cfg) < tol:
            raise FloppyTessellationError(
                "floppy tessellation: compatible for every cos(omega) in "
                f"[-1, {feasible_interval(tess)[1]}] (all residuals vanish)")
    S = loop_slits(tess)
    slope = 1.0
    for s in S:
        slope *= -float(s.gbar_prime(1.0))
    dh = slope - 1.0
    cands = [-1.0]
    brackets = []
    for k in range(1, n_grid + 1):
        a, b = hs[k - 1], hs[k]
        if k == 1:
            if dh < -1e-12 and b > 0:
                brackets.append((xs[0], xs[1]))
            continue
        if a < 0 < b or a > 0 > b:
            brackets.append((xs[k - 1], xs[k]))
        elif b == 0 and k < n_grid:
            cands.append(float(xs[k]))
    if abs(hs[-1]) <= 1e-12 * scale and hs[-2] < 0 < 1:
        cands.append(float(c_loop))
    f = lambda t: float(loop_mismatch(tess, t))
    for a, b in brackets:
        if a <= -1:
            # root in (-1, xs[1]): h < 0 just right of -1 because h'(-1) < 0
            w = b + 1
            for _ in range(60):
                w *= 0.25
                if f(-1 + w) < 0:
                    break
            else:
                continue
            a = -1 + w
        cands.append(brentq(f, a, b, xtol=1e-17, rtol=1e-15, maxiter=200))
    cands = sorted(set(cands))
    # dps refinement
    out = []
    for x in cands:
        if x == -1.0:
            xv = -1.0 if dps is None else result(_mpf(-1), dps)
        elif dps is None or x == c_loop:
            xv = x if dps is None else _refine_endpoint(tess, x, dps)
        else:
            xv = _refine_root(tess, x, -1, c_loop, dps)
        try:
            cfg = deploy(tess, xv, dps=dps) if dps is not None else deploy(tess, xv)
        except DeploymentDomainError:
            continue
        if float(cfg.max_residual) <= tol:
            out.append(xv)
    if not 1 <= len(out) <= 2:
        raise IncompatibleCountError(
            f"found {len(out)} compatible states {[float(x) for x in out]} (candidates "
            f"{cands}); Theorem 1 allows 1 or 2")
    return out


def _refine_endpoint(tess, x, dps):
    with working(dps) as ctx:
        return result(ctx.mpf(x), dps)
