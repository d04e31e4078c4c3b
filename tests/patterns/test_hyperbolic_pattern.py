"""Tessellations on the hyperbolic plane (K < 0) against Minkowski-vector references.

The reference here is written from the hyperboloid model alone: a vertex with Klein
coordinates (U, V) is the Minkowski vector X = (1, r U, r V) / sqrt(1 + K (U^2 + V^2)),
r = sqrt(-K), on the unit sheet <X, X> = 1 with <x, y> = x0 y0 - x1 y1 - x2 y2; geodesics are
the sheet's sections by planes through the origin (det[A, B, C] = 0), distances are
acosh<A, B> / r, and the angle at X between the geodesics to A and B is measured between the
tangent vectors A - <A, X> X and B - <B, X> X.  None of the package's closed forms is used.
"""
from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from numeric.patterns.pattern import Tessellation
from numeric.patterns.errors import PatternError

def _ctx(dps):
    ctx = mpmath.MPContext()
    ctx.dps = dps
    return ctx


def _mink(a, b):
    return a[0] * b[0] - a[1] * b[1] - a[2] * b[2]


def _lift(ctx, K, u, v):
    r = ctx.sqrt(-ctx.mpf(K))
    n = ctx.sqrt(1 + ctx.mpf(K) * (u * u + v * v))
    return [1 / n, r * u / n, r * v / n]


def _dist(ctx, K, A, B):
    return ctx.acosh(_mink(A, B)) / ctx.sqrt(-ctx.mpf(K))


def _angle_cos(ctx, X, A, B):
    ta = [A[i] - _mink(A, X) * X[i] for i in range(3)]
    tb = [B[i] - _mink(B, X) * X[i] for i in range(3)]
    return -_mink(ta, tb) / ctx.sqrt(_mink(ta, ta) * _mink(tb, tb))


def _det(A, B, C):
    return (A[0] * (B[1] * C[2] - B[2] * C[1]) - A[1] * (B[0] * C[2] - B[2] * C[0])
            + A[2] * (B[0] * C[1] - B[1] * C[0]))


KB = [[0.35, 0.5], [0.45, 0.6]]
KD = [[0.4, 0.55], [0.5, 0.45]]


@pytest.fixture(scope="module")
def pattern40():
    return Tessellation.square(3, 3, "6/5", "-1", kb=KB, kd=KD, dps=45)


def test_pattern_equations_on_the_hyperboloid_to_40_digits(pattern40):
    """Every division vertex is on the geodesic F2 F1 and divides it in the cut ratios
    (eq:supp-sp-EqSys-1/2 on the hyperboloid), measured with Minkowski vectors at 45 digits."""
    t = pattern40
    ctx = _ctx(45)
    L = t.layout
    X = [_lift(ctx, -1, ctx.mpf(t.Gmp[i, 0]), ctx.mpf(t.Gmp[i, 1])) for i in range(L.nv)]
    for k, (p, q) in enumerate(L.nodes):
        F2, F1, X1, X2 = X[L.f2[k]], X[L.f1[k]], X[L.x1[k]], X[L.x2[k]]
        assert abs(_det(F2, X1, F1)) < 1e-40 and abs(_det(F2, X2, F1)) < 1e-40
        lt = _dist(ctx, -1, F2, F1)
        kb = ctx.mpf(KB[p - 1][q - 1])          # the floats given, as binary numbers
        kd = ctx.mpf(KD[p - 1][q - 1])
        assert abs(_dist(ctx, -1, X1, F1) / lt - kb) < 1e-40
        assert abs(_dist(ctx, -1, X2, F2) / lt - kd) < 1e-40
        a, b, c, d = t.slit_sides((p, q), dps=40)
        ref = (_dist(ctx, -1, F2, X1), _dist(ctx, -1, X1, F1), _dist(ctx, -1, F1, X2),
               _dist(ctx, -1, X2, F2))
        for got, want in zip((a, b, c, d), ref):
            assert abs(ctx.mpf(got) - want) < 1e-39


def test_boundary_square_has_geodesic_sides(pattern40):
    """The four corners (eq:supp-sp-BVC continued to K < 0) are at distance ``side`` from
    their neighbours and the square is symmetric: opposite corners at equal distance."""
    t = pattern40
    ctx = _ctx(45)
    vid = t.layout.vid
    corner = {key: vid[key] for key in [(0, 0, 0), (3, 0, 0), (3, 3, 0), (0, 3, 0)]}
    X = {k: _lift(ctx, -1, ctx.mpf(t.Gmp[v, 0]), ctx.mpf(t.Gmp[v, 1]))
         for k, v in corner.items()}
    keys = list(X)
    for i in range(4):
        side = _dist(ctx, -1, X[keys[i]], X[keys[(i + 1) % 4]])
        assert abs(side - ctx.mpf(6) / 5) < 1e-40
    d1 = _dist(ctx, -1, X[keys[0]], X[keys[2]])
    d2 = _dist(ctx, -1, X[keys[1]], X[keys[3]])
    assert abs(d1 - d2) < 1e-40


def test_deployed_panels_are_rigid_and_realise_omega(pattern40):
    """At cos(omega) = -1/3 (30 digits): each panel's corners keep their pairwise Minkowski
    products (a rigid motion of the hyperbolic plane), the tree hinges coincide, and the angle
    at x[2,2] between P[2,2] and P[3,2] is omega (measured with tangent vectors)."""
    t = pattern40
    ctx = _ctx(30)
    cfg = t.deploy("-1/3", dps=30)
    C = [[[ctx.mpf(x) for x in corner] for corner in panel] for panel in cfg.corners_mp]
    U = [[_lift(ctx, -1, ctx.mpf(t.Gmp[v, 0]), ctx.mpf(t.Gmp[v, 1])) for v in pv]
         for pv in t.layout.panel_vertices]
    for p in range(len(C)):
        for i in range(4):
            assert abs(_mink(C[p][i], C[p][i]) - 1) < 1e-28          # on the sheet (K = -1)
            for j in range(i + 1, 4):
                assert abs(_mink(C[p][i], C[p][j]) - _mink(U[p][i], U[p][j])) < 1e-27
    disc = {frozenset((a, b)) for _, a, b in cfg.disconnected}
    for (pa, ca), (pb, cb) in t.hinges():
        if frozenset((pa, pb)) in disc:
            continue
        gap = [C[pa][ca][i] - C[pb][cb][i] for i in range(3)]
        assert max(abs(g) for g in gap) < 1e-27
    (pa, ca), (px, cx), (pb, cb) = t.omega_triple()
    cos_w = _angle_cos(ctx, C[px][cx], C[pa][ca], C[pb][cb])
    assert abs(cos_w + ctx.mpf(1) / 3) < 1e-27


@pytest.fixture(scope="module")
def designed():
    return Tessellation.square(3, 3, 1.0, -1, kb=0.4).design(0.0).tess


def test_designed_states_close_every_hinge(designed):
    """A 3 x 3 designed compatible at cos(omega*) = 0 on the hyperboloid: both states are
    found (the second certified by interval Newton), and at each every hinge closes when the
    gap is measured from the deployed corners as Minkowski vectors."""
    states = designed.compatible_states()
    assert len(states) == 2 and states[0] == -1.0 and abs(states[1]) < 1e-12
    cert = designed.compatible_states(certify=True)
    assert len(cert) == 2
    for s in states:
        C = designed.deploy(s).corners
        for (pa, ca), (pb, cb) in designed.hinges():
            d = C[pa, ca] - C[pb, cb]
            assert math.sqrt(max(0.0, -_mink(d, d))) < 1e-9
    assert designed.deploy(-0.5).max_residual > 1e-3      # incompatible in between


def test_designed_deployment_is_admissible_then_overlaps(designed):
    """Overlap audit on the hyperboloid: no interpenetration at the compact state or at
    cos(omega) = -0.5, and a positive depth far beyond the design state."""
    assert designed.deploy(-1.0).overlap == 0.0
    assert designed.deploy(-0.5).overlap == 0.0
    assert designed.deploy(0.9).overlap > 0.01


@settings(max_examples=25, deadline=None)
@given(e=st.floats(-30, -6), kb=st.floats(0.3, 0.7))
def test_float64_continuous_at_k_zero_from_below(e, kb):
    """K -> 0^-: the vertices and hinge gaps of a 4 x 3 pattern at K = -10^e agree with the
    plane (K = 0) to O(|K|) in float64 (no loss of digits), as they do from above."""
    K = -10.0 ** e
    t0 = Tessellation.square(4, 3, 1.0, 0, kb=kb)
    for Kx in (K, -K):
        t = Tessellation.square(4, 3, 1.0, Kx, kb=kb)
        assert np.abs(t.G - t0.G).max() <= 10 * abs(K) + 1e-14
        g, g0 = t.deploy(-0.4).residuals, t0.deploy(-0.4).residuals
        assert np.abs(g - g0).max() <= 10 * abs(K) + 1e-13


def test_hyperbolic_side_bound_is_a_clear_error():
    with pytest.raises(PatternError, match=r"side\*sqrt\(-K\)"):
        Tessellation.square(3, 3, 5.0, -1)
    with pytest.raises(PatternError, match="K must be"):
        Tessellation.square(3, 3, 1.0, float("nan"))


def test_out_of_surface_motion_refuses_k_below_zero_and_says_why():
    # rigid panels move in Euclidean space; the K < 0 panels are on the Minkowski hyperboloid
    t = Tessellation.square(3, 3, 1.0, -1, kb=0.4, kd=0.3)
    for call in (lambda: t.mobility([]), lambda: t.zero_energy_path([0]),
                 lambda: t.spherical_joints_for_transition()):
        with pytest.raises(ValueError, match="K must be .*>= 0.*Minkowski"):
            call()
