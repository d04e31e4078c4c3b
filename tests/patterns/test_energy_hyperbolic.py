"""The multispring energy path on the hyperbolic plane (K < 0; numeric.patterns.energy).

The references here are written from the hyperboloid model alone: vertices are Minkowski
vectors on the upper sheet <y, y> = 1/|K| with <a, b> = a0 b0 - a1 b1 - a2 b2, a spring of
the SM's multispring model (eq:supp-sp-energy: the four edges and two diagonals of every
panel, stiffness 1/l0) has the Minkowski chord length sqrt(-<d, d>) = 2 sinh(dist/2)/sqrt(-K),
and the angle at X between the geodesics to A and B is measured between the tangent vectors
A - (<A, X>/<X, X>) X and B - (<B, X>/<X, X>) X.  The energy, the opening angle and the
retraction onto the sheet are transcribed below as plain mpmath functions of the Minkowski
coordinates (no function of the package is used in them) and differentiated by central
differences at 40 digits.  The relaxed deployment ``tess.deploy`` (numeric.patterns.placement,
a different algorithm: rigid panels placed slit by slit) is the reference minimiser at the
compatible states; two placements are compared through their Minkowski Gram matrices, which
determine a point set up to a Lorentz transformation.
"""
from __future__ import annotations

import json
import math

import mpmath
import numpy as np
import pytest

from numeric.patterns import energy as en
from numeric.patterns.pattern import Tessellation

DPS = 40
#: the six springs of a panel (SM Sec. VI.B): edges of the corner cycle 0-1-2-3, diagonals
PAIRS = ((0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3))


def _ctx():
    ctx = mpmath.MPContext()
    ctx.dps = DPS
    return ctx


def _mink(a, b):
    return a[0] * b[0] - a[1] * b[1] - a[2] * b[2]


def _gram(P):
    """Minkowski Gram matrix <p_i, p_j> of the rows of P (n, 3), float."""
    return np.einsum("ik,jk->ij", P * np.array([1.0, -1.0, -1.0]), P)


def _vertex_ids(tess):
    """Vertex id of every corner (P, 4): the corners of one hinge group of ``tess.hinges()``
    are one vertex (corners across a slit coincide in the undeployed pattern but are not
    joined), and the undeployed position of each vertex."""
    corners = np.asarray(tess.corners(), float)
    P = len(corners)
    parent = list(range(4 * P))

    def root(i):
        while parent[i] != i:
            i = parent[i]
        return i

    for group in tess.hinges():
        ids = [4 * p + c for p, c in group]
        for i in ids[1:]:
            parent[root(i)] = root(ids[0])
    labels = {}
    cv = np.array([labels.setdefault(root(i), len(labels)) for i in range(4 * P)])
    rest = np.zeros((len(labels), 3))
    rest[cv] = corners.reshape(-1, 3)
    return cv.reshape(P, 4), rest


class _Reference:
    """The multispring Lagrangian of a pattern as plain mpmath functions of the vertices."""

    def __init__(self, tess):
        self.ctx = ctx = _ctx()
        self.K = ctx.mpf(tess.K)
        self.r = ctx.sqrt(-self.K)
        self.cv, rest = _vertex_ids(tess)
        rest = [self.to_sheet([ctx.mpf(float(c)) for c in row]) for row in rest]
        self.springs = [(int(p[a]), int(p[b])) for p in self.cv for a, b in PAIRS]
        self.l0 = [self.chord(rest[i], rest[j]) for i, j in self.springs]
        f2, x1, f1 = (int(self.cv[pc]) for pc in tess.omega_triple())
        self.triple = (f2, x1, f1)

    def to_sheet(self, w):
        """The ray through w meets the sheet <y, y> = 1/|K| at w / (r sqrt(<w, w>))."""
        s = self.r * self.ctx.sqrt(_mink(w, w))
        return [c / s for c in w]

    def chord(self, a, b):
        d = [a[t] - b[t] for t in range(3)]
        return self.ctx.sqrt(-_mink(d, d))

    def energy(self, Y):
        return sum((self.chord(Y[i], Y[j]) - l0) ** 2 / (2 * l0)
                   for (i, j), l0 in zip(self.springs, self.l0))

    def cos_angle(self, Y):
        """cos(omega): the angle at y_{2,2} between the geodesics to y_{1,2} and y'_{3,2}."""
        A, X, B = (Y[v] for v in self.triple)
        xx = _mink(X, X)
        ta = [A[t] - _mink(A, X) / xx * X[t] for t in range(3)]
        tb = [B[t] - _mink(B, X) / xx * X[t] for t in range(3)]
        # tangent vectors are spacelike: <t, t> < 0, and -<ta, tb> is their dot product
        return -_mink(ta, tb) / self.ctx.sqrt(_mink(ta, ta) * _mink(tb, tb))

    def lagrangian(self, Y, lam):
        """E + lam theta with the opening theta = pi - omega (in (0, pi) at the states used)."""
        return self.energy(Y) + lam * (self.ctx.pi - self.ctx.acos(self.cos_angle(Y)))


@pytest.fixture(scope="module")
def designed():
    """A 3 x 3 K = -1 pattern (side 1, k^b = 0.4) designed compatible at cos(omega*) = 0."""
    t = Tessellation.square(3, 3, 1.0, -1, kb=0.4).design(0.0).tess
    states = t.compatible_states()
    assert len(states) == 2 and states[0] == -1.0 and abs(states[1]) < 1e-12
    return t


@pytest.fixture(scope="module")
def path(designed):
    return en.energy_path(designed, [-1.0, -0.5, 0.0], progress=False)


def _corners_on_sheet(C, K):
    C = np.asarray(C, float).reshape(-1, 3)
    dev = np.abs(np.einsum("ik,ik->i", C * np.array([1.0, -1.0, -1.0]), C) * abs(K) - 1)
    return float(dev.max()), bool(np.all(C[:, 0] > 0))


def test_zero_energy_at_the_compatible_states_and_the_minimiser_is_the_deployment(designed,
                                                                                 path):
    """At cos(omega) = -1 and at the designed cos(omega*) = 0 the minimum energy is 0 (to
    round-off, relative to the spring scale sum l0/2) and the minimiser is the rigid-panel
    deployment: all Minkowski products of its corners agree with those of deploy(c)."""
    ref = _Reference(designed)
    scale = float(sum(ref.l0)) / 2              # sum k l0^2 / 2 with k = 1/l0
    E = [r.energy for r in path]
    assert E[0] <= 1e-20 * scale and E[2] <= 1e-20 * scale
    assert E[1] > 1e-8 * scale                  # in between the pattern is strained
    for rec in path:
        assert rec.constraint_residual < 1e-12 and rec.overlap == 0.0
        dev, upper = _corners_on_sheet(rec.configuration.corners, -1)
        assert dev < 1e-12 and upper
    for rec, c in ((path[0], -1.0), (path[2], 0.0)):
        dep = designed.deploy(c)
        assert dep.max_residual < 1e-12        # compatible: the hinges close
        Ge = _gram(rec.configuration.corners.reshape(-1, 3))
        Gd = _gram(np.asarray(dep.corners, float).reshape(-1, 3))
        assert np.max(np.abs(Ge - Gd)) < 1e-9 * np.max(np.abs(Gd))
    # the recorded energy is the reference energy of the recorded vertices
    ctx = ref.ctx
    for rec in path:
        Y = {}
        for p, row in enumerate(ref.cv):
            for k, v in enumerate(row):
                Y[int(v)] = [ctx.mpf(float(c)) for c in rec.configuration.corners[p, k]]
        Yl = [Y[v] for v in range(len(Y))]
        assert abs(float(ref.energy(Yl)) - rec.energy) <= 1e-13 * scale
        assert abs(float(ref.cos_angle(Yl)) - rec.cos_omega) < 1e-12


def test_polished_states_on_the_hyperboloid(designed):
    """mpmath polish (dps=30) of a strained and of the compatible state: stationary to many
    more digits than float64, the same energy as the float path."""
    recs = en.energy_path(designed, [-0.5, 0.0], dps=30, progress=False)
    flt = en.energy_path(designed, [-0.5, 0.0], progress=False)
    assert abs(recs[0].energy - flt[0].energy) <= 1e-10 * flt[0].energy
    assert recs[0].stationarity < 1e-25 and recs[0].constraint_residual < 1e-28
    assert recs[1].energy < 1e-28
    for r in recs:
        dev, upper = _corners_on_sheet(r.configuration.corners, -1)
        assert dev < 1e-12 and upper


def _state(designed, c):
    m = en.SpringModel.from_tessellation(designed)
    tgt = math.pi - math.acos(c)
    *_, (_, Y, lam, _info) = list(m.follow([tgt]))
    return m, Y, lam, tgt


def test_ambient_gradient_and_hessian_against_mpmath_differences(designed):
    """dE/dY and d2E/dY2 of the network (Minkowski-chord springs) against central
    differences of the reference energy at 40 digits, at a strained state."""
    m, Y, lam, _ = _state(designed, -0.5)
    ref = _Reference(designed)
    # the model's vertex labels, mapped to the reference's through the corners
    perm = np.zeros(m.V, int)
    perm[ref.cv.ravel()] = m.corner_vertex.ravel()
    Yr = Y[perm]                                  # reference vertex v = model vertex perm[v]
    ctx = ref.ctx
    base = [[ctx.mpf(float(c)) for c in row] for row in Yr]
    h = ctx.mpf(10) ** -12

    def E_at(shift):
        Z = [row[:] for row in base]
        for (v, t), s in shift.items():
            Z[v][t] += s
        return ref.energy(Z)

    g = m.energy_grad(Y)[perm]
    gfd = np.array([[float((E_at({(v, t): h}) - E_at({(v, t): -h})) / (2 * h))
                     for t in range(3)] for v in range(m.V)])
    assert np.max(np.abs(g - gfd)) < 1e-10 * np.max(np.abs(gfd))
    H = m.energy_hess(Y).toarray().reshape(m.V, 3, m.V, 3)[perm][:, :, perm]
    rng = np.random.default_rng(7)
    for _ in range(4):
        a, b = rng.normal(size=(2, m.V, 3))
        exact = float(np.einsum("vs,vswt,wt->", a, H, b))

        def E_ab(s, t):
            Z = [[base[v][k] + s * float(a[v, k]) + t * float(b[v, k]) for k in range(3)]
                 for v in range(m.V)]
            return ref.energy(Z)

        fd = (E_ab(h, h) - E_ab(h, -h) - E_ab(-h, h) + E_ab(-h, -h)) / (4 * h * h)
        assert abs(exact - float(fd)) < 1e-9 * np.max(np.abs(H)) * np.abs(a).sum() \
            * np.abs(b).sum() / m.V


def test_chart_gradient_and_hessian_of_the_lagrangian(designed):
    """The KKT system's chart gradient and Hessian of E + lam (theta - target) (tangent
    directions on the sheet, retraction along rays from the origin, curvature term included)
    against central differences of the reference Lagrangian along the retraction curves, at
    a point of the sheets near a path state (not stationary: every term contributes)."""
    m, Y, lam, tgt = _state(designed, -0.5)
    ref = _Reference(designed)
    ctx = ref.ctx
    rng = np.random.default_rng(3)
    Y = Y + 0.02 * rng.normal(size=Y.shape)
    Y = np.array([[float(c) for c in ref.to_sheet([ctx.mpf(float(c)) for c in row])]
                  for row in Y])
    lam = 0.5
    s = m.kkt(Y, lam, tgt)
    D, free = s["D"], s["free"]
    perm = np.zeros(m.V, int)
    perm[ref.cv.ravel()] = m.corner_vertex.ravel()
    inv = np.argsort(perm)                        # model vertex -> reference vertex
    base = [ref.to_sheet([ctx.mpf(float(c)) for c in row]) for row in Y[perm]]
    # the chart directions are Minkowski-orthonormal tangent vectors
    G = np.array([1.0, -1.0, -1.0])
    for v in range(m.V):
        for a_ in range(2):
            if free[2 * v + a_]:
                assert abs(np.sum(G * D[v, a_] * Y[v])) < 1e-12 * np.max(np.abs(Y))
                assert abs(-np.sum(G * D[v, a_] * D[v, a_]) - 1) < 1e-12
    idx = np.flatnonzero(free)
    h = ctx.mpf(10) ** -12
    lamq = ctx.mpf(float(lam))

    def L_at(dt):
        """L at the retraction of the chart vector dt (length 2V): every vertex v moves to
        the sheet's point on the ray through y_v + sum_a dt[2v + a] D[v, a]."""
        Z = [row[:] for row in base]
        for v in range(m.V):
            if dt[2 * v] != 0 or dt[2 * v + 1] != 0:
                w = int(inv[v])
                Z[w] = ref.to_sheet([Z[w][k] + dt[2 * v] * float(D[v, 0, k])
                                     + dt[2 * v + 1] * float(D[v, 1, k]) for k in range(3)])
        return ref.lagrangian(Z, lamq)

    def unit(i):
        e = [0] * (2 * m.V)
        e[i] = 1
        return e

    def comb(x, a, y=None, b=0):
        return [a * x[i] + (b * y[i] if y is not None else 0) for i in range(len(x))]

    gfd = np.array([float((L_at(comb(unit(i), h)) - L_at(comb(unit(i), -h))) / (2 * h))
                    for i in idx])
    assert np.max(np.abs(s["g"][idx] - gfd)) < 1e-10 * np.max(np.abs(gfd))
    Hs = 0.5 * (s["H"].toarray() + s["H"].toarray().T)
    L0 = L_at([0] * (2 * m.V))
    top = np.max(np.abs(Hs[np.ix_(idx, idx)]))
    rng = np.random.default_rng(11)
    for k in range(8):                    # quadratic forms v^T H v and bilinear v^T H w
        v = np.zeros(2 * m.V)
        w = np.zeros(2 * m.V)
        v[idx] = rng.normal(size=len(idx))
        w[idx] = v[idx] if k < 3 else rng.normal(size=len(idx))
        vl, wl = [float(x) for x in v], [float(x) for x in w]
        if k < 3:
            fd = (L_at(comb(vl, h)) - 2 * L0 + L_at(comb(vl, -h))) / (h * h)
        else:
            fd = (L_at(comb(vl, h, wl, h)) - L_at(comb(vl, h, wl, -h))
                  - L_at(comb(vl, -h, wl, h)) + L_at(comb(vl, -h, wl, -h))) / (4 * h * h)
        assert abs(float(v @ Hs @ w) - float(fd)) < 1e-9 * top * np.abs(v).sum() \
            * np.abs(w).sum() / len(idx)


def test_energy_path_is_continuous_through_k_zero():
    """Paths of one pattern (3 x 3, side 1, k^b = 0.4, k^d = 0.3: strained at K = 0) at
    K = -1e-6, 0, +1e-6 agree to O(1e-6), and the one-sided slopes dE/dK agree (the second
    difference in K is round-off), so the energy is smooth in K through 0."""
    cs = [-1.0, -0.5, 0.0, 0.5]
    E = {}
    for K in (-1e-6, 0, 1e-6):
        tess = Tessellation.square(3, 3, 1.0, K, kb=0.4, kd=0.3)
        E[K] = np.array([r.energy for r in en.energy_path(tess, cs, progress=False,
                                                           configurations=False)])
    top = np.max(E[0])
    assert top > 1e-3 and E[0][0] == 0.0
    for K in (-1e-6, 1e-6):
        assert np.max(np.abs(E[K] - E[0])) < 1e-6 * top
    assert np.max(np.abs(E[1e-6] + E[-1e-6] - 2 * E[0])) < 1e-10 * top


def test_five_by_five_hyperbolic_path_runs():
    """A 5 x 5 K = -1 pattern (side 1, k^b = 0.4): E >= 0 along the first steps, 0 at the
    undeployed state, and the records carry admissible hyperboloid configurations whose
    JSON export recomputes the energy with Minkowski chords."""
    tess = Tessellation.square(5, 5, 1.0, -1, kb=0.4)
    recs = en.energy_path(tess, [-1.0, -0.9, -0.8], progress=False)
    E = [r.energy for r in recs]
    assert E[0] == 0.0 and all(e >= 0 for e in E) and 0 < E[1] < E[2]
    for r in recs:
        assert r.overlap == 0.0 and r.constraint_residual < 1e-12
        dev, upper = _corners_on_sheet(r.configuration.corners, -1)
        assert dev < 1e-12 and upper
    doc = json.loads(recs[2].configuration.to_json())
    assert doc["spring_length"] == "minkowski chord" and doc["K"] == -1.0
    # independent recomputation from the exported Minkowski corners
    ctx = _ctx()
    Eref = ctx.mpf(0)
    for p in doc["panels"]:
        y = [[ctx.mpf(c) for c in row] for row in p["corners"]]
        x = [[ctx.mpf(c) for c in row] for row in p["rest_corners"]]
        for a, b in PAIRS:
            da = [y[a][t] - y[b][t] for t in range(3)]
            d0 = [x[a][t] - x[b][t] for t in range(3)]
            l, l0 = ctx.sqrt(-_mink(da, da)), ctx.sqrt(-_mink(d0, d0))
            Eref += (l - l0) ** 2 / (2 * l0)
    assert abs(float(Eref) - E[2]) <= 1e-12 * E[2]
    assert abs(en.energy_from_json(doc) - E[2]) <= 1e-12 * E[2]


def test_hessian_spectrum_on_the_hyperboloid(designed):
    """The gauge-fixed spectrum works for K < 0: at the compatible state cos(omega*) = 0 the
    constrained Hessian is positive semidefinite (a minimum of E = 0)."""
    ev = en.hessian_spectrum(designed, 0.0, k=3, constrained=True)
    assert ev[0] > -1e-9 and np.all(np.diff(ev) >= 0)


def test_bad_input_for_negative_curvature(designed):
    """Clear ValueErrors naming the argument and the allowed range."""
    corners = designed.corners()
    hinges, triple = designed.hinges(), designed.omega_triple()
    for K in (math.nan, math.inf, -math.inf, "x", [-1.0, -1.0]):
        with pytest.raises(ValueError, match="K"):
            en.SpringModel(corners, hinges, triple, K)
    with pytest.raises(ValueError, match="hyperboloid"):             # not on this sheet
        en.SpringModel(corners, hinges, triple, -4.0)
    with pytest.raises(ValueError, match="upper sheet"):             # the lower sheet
        en.SpringModel(-corners, hinges, triple, -1.0)
    sphere = Tessellation.square(3, 3, 1.0, 1, kb=0.4).corners()
    with pytest.raises(ValueError, match="hyperboloid"):
        en.SpringModel(sphere, hinges, triple, -1.0)
    with pytest.raises(ValueError, match=r"single-spring.*K >= 0"):
        designed.energy_path([-1.0, 0.0], model="single-spring")
    m = en.SpringModel.from_tessellation(designed)
    with pytest.raises(ValueError, match="hyperboloid"):
        en.hessian_spectrum(m, -1.0, state=(2 * m.Y0, 0.0))
    Y = m.Y0.copy()
    Y[m.I[0]] = Y[m.J[0]] + np.array([0.5, 0.0, 0.0])      # a timelike spring vector
    with pytest.raises(ValueError, match="timelike"):
        m.energy(Y)
    doc = json.loads(en.energy_path(designed, [-1.0], progress=False)[0]
                     .configuration.to_json())
    with pytest.raises(ValueError, match="spring_length"):
        en.energy_from_json(dict(doc, spring_length="geodesic"))
    with pytest.raises(ValueError, match="spacelike"):               # timelike rest chords
        en.energy_from_json(dict(doc, panels=[dict(p, rest_corners=[[float(i), 0, 0]
                                                                    for i in range(4)])
                                              for p in doc["panels"]]))
