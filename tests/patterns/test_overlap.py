"""Panel interpenetration (numeric.patterns.overlap) on constructed and deployed configurations.

Independent checks: closed-form depths of squares in the plane (axis-aligned overlaps, a
diamond poking through an edge) and of two geodesic squares on the sphere shifted along a
great circle (their facing edges are meridians about one axis, so the overlap along the
equator is R (2 atan(a) - theta)); the pairs found overlapping on deployed configurations
are compared with a separate computation of the intersection area (Sutherland-Hodgman
clipping written here, in the gnomonic chart of each pair)."""
import math
import time

import numpy as np
import pytest

from numeric.patterns.overlap import InadmissibleError, deepest_overlap, overlap
from numeric.patterns.pattern import Tessellation


def square(x0, y0, s=1.0):
    return np.array([[x0, y0, 0], [x0 + s, y0, 0], [x0 + s, y0 + s, 0], [x0, y0 + s, 0]], float)


def rot_z(phi):
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def rot_axis(k, phi):
    k = np.asarray(k, float) / np.linalg.norm(k)
    Kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(phi) * Kx + (1 - math.cos(phi)) * Kx @ Kx


# ---------------------------------------------------------------------------------- plane
@pytest.mark.parametrize("dx, dy, expected", [
    (0.7, 0.2, 0.3),      # overlap 0.3 in x, 0.8 in y: the smaller push separates
    (0.1, 0.95, 0.05),
    (0.5, 0.5, 0.5),
    (1.0, 0.3, 0.0),      # sharing an edge: touching
    (1.0, 1.0, 0.0),      # sharing a corner: touching
    (1.2, 0.0, 0.0),      # apart
])
def test_planar_squares(dx, dy, expected):
    C = np.array([square(0, 0), square(dx, dy)])
    assert overlap(C, 0) == pytest.approx(expected, abs=1e-12)


def test_planar_diamond_through_an_edge():
    # a square turned by 45 degrees (half-diagonal r) whose top vertex is delta inside the
    # bottom edge of the unit square: pushing it down by delta separates them, every other
    # axis needs more (at least (delta + 0.5) / sqrt(2) along the diamond's edge normals)
    r, delta = 0.3, 0.01
    c = np.array([0.5, delta - r, 0.0])
    diamond = np.array([c + [r, 0, 0], c + [0, r, 0], c + [-r, 0, 0], c + [0, -r, 0]])
    assert overlap(np.array([square(0, 0), diamond]), 0) == pytest.approx(delta, rel=1e-12)


def test_planar_any_plane_and_any_order():
    # the same 0.3-overlap pair, in a tilted plane far from the origin, corners clockwise
    C = np.array([square(0, 0), square(0.7, 0.2)])[:, ::-1]
    Rm = rot_axis([1, 2, 3], 0.7)
    C = C @ Rm.T + np.array([5.0, -2.0, 1.0])
    assert overlap(C, 0) == pytest.approx(0.3, abs=1e-12)
    assert overlap(C[:1], 0) == 0.0


def test_tolerance_of_a_touch():
    # corners shared up to rounding: no overlap; a real overlap above the tolerance is seen
    C = np.array([square(0, 0), square(1 - 1e-13, 0.5)])
    assert overlap(C, 0) == 0.0
    C = np.array([square(0, 0), square(1 - 1e-6, 0.5)])
    assert overlap(C, 0) == pytest.approx(1e-6, rel=1e-6)


# --------------------------------------------------------------------------------- sphere
@pytest.mark.parametrize("R, a, frac", [(1.0, 0.1, 0.05), (2.5, 0.2, 0.3), (0.5, 0.05, 0.01)])
def test_geodesic_squares_on_the_sphere(R, a, frac):
    # A: corners at gnomonic (+-a, +-a) about the pole; its edges x = +-a z are great
    # circles through (0, +-1, 0).  B = A turned about the y axis by theta < 2 atan(a): the
    # facing edges are meridians about y at atan(a) and theta - atan(a), so the overlap on
    # the equator y = 0 is the arc R (2 atan(a) - theta), the shortest way out by symmetry
    g = np.array([[-a, -a], [a, -a], [a, a], [-a, a]])
    A = np.column_stack([g, np.ones(4)])
    A = R * A / np.linalg.norm(A, axis=1, keepdims=True)
    width = 2 * math.atan(a)
    theta = width * (1 - frac)
    B = A @ rot_axis([0, 1, 0], theta).T
    C = np.array([A, B])
    assert overlap(C, 1 / R ** 2) == pytest.approx(R * (width - theta), rel=1e-9)
    far = A @ rot_axis([0, 1, 0], width * 1.01).T
    assert overlap(np.array([A, far]), 1 / R ** 2) == 0.0
    # a uniform rigid motion of both changes nothing
    Q = rot_axis([0.3, -1, 2], 1.1)
    assert overlap(C @ Q.T, 1 / R ** 2) == pytest.approx(R * (width - theta), rel=1e-9)


def test_pairs_beyond_a_hemisphere_are_split():
    # the same construction with squares of 112 degrees (a = 1.5) turned by 0.9 of that:
    # no tangent point keeps both inside one open hemisphere, the pair is split into
    # sub-quadrilaterals; the depth is of the size of the equator overlap
    # R (2 atan(a) - theta) (the first-order scaling back from the gnomonic plane is not
    # exact for sub-panels of ~50 degrees, so within a factor 1.5 either way)
    a, R = 1.5, 1.0
    g = np.array([[-a, -a], [a, -a], [a, a], [-a, a]])
    A = np.column_stack([g, np.ones(4)])
    A = A / np.linalg.norm(A, axis=1, keepdims=True)
    width = 2 * math.atan(a)
    for frac in (0.02, 0.1):
        theta = width * (1 - frac)
        B = A @ rot_axis([0, 1, 0], theta).T
        assert np.min(B @ A.mean(0) / np.linalg.norm(A.mean(0))) < 0   # beyond A's hemisphere
        d = overlap(np.array([A, B]), 1)
        assert R * (width - theta) / 1.5 < d < 1.5 * R * (width - theta)
    far = A @ rot_axis([0, 1, 0], width * 1.02).T
    assert overlap(np.array([A, far]), 1) == 0.0


# ------------------------------------------------- an independent area test (clipping)
def _clip(subject, clipper):
    """Sutherland-Hodgman: the part of the convex polygon ``subject`` inside the convex
    polygon ``clipper`` (both counter-clockwise 2D vertex lists)."""
    out = list(subject)
    for i in range(len(clipper)):
        p, q = clipper[i], clipper[(i + 1) % len(clipper)]
        inside = lambda z: (q[0] - p[0]) * (z[1] - p[1]) - (q[1] - p[1]) * (z[0] - p[0]) >= 0
        src, out = out, []
        for j in range(len(src)):
            s, e = src[j - 1], src[j]
            if inside(e):
                if not inside(s):
                    out.append(_cut(s, e, p, q))
                out.append(e)
            elif inside(s):
                out.append(_cut(s, e, p, q))
        if not out:
            return []
    return out


def _cut(s, e, p, q):
    d1, d2 = np.subtract(e, s), np.subtract(q, p)
    t = ((p[0] - s[0]) * d2[1] - (p[1] - s[1]) * d2[0]) / (d1[0] * d2[1] - d1[1] * d2[0])
    return (s[0] + t * d1[0], s[1] + t * d1[1])


def _area(poly):
    return 0.5 * abs(sum(poly[i - 1][0] * poly[i][1] - poly[i][0] * poly[i - 1][1]
                         for i in range(len(poly))))


def _ccw(P):
    a = sum(P[i - 1][0] * P[i][1] - P[i][0] * P[i - 1][1] for i in range(4))
    return P if a > 0 else P[::-1]


def overlapping_by_area(corners, rel=1e-9):
    """Pairs whose intersection area exceeds rel * (panel area), all pairs, each in the
    gnomonic chart at the mean of the pair (unit sphere)."""
    U = corners / np.linalg.norm(corners, axis=2, keepdims=True)
    hits = set()
    for i in range(len(U)):
        for j in range(i + 1, len(U)):
            n = U[i].sum(0) + U[j].sum(0)
            n /= np.linalg.norm(n)
            e1 = np.cross(n, [0.0, 0.0, 1.0] if abs(n[2]) < 0.9 else [1.0, 0.0, 0.0])
            e1 /= np.linalg.norm(e1)
            e2 = np.cross(n, e1)
            chart = [[(u @ e1 / (u @ n), u @ e2 / (u @ n)) for u in U[k]] for k in (i, j)]
            A, B = _ccw(chart[0]), _ccw(chart[1])
            inter = _clip(A, B)
            if inter and _area(inter) > rel * _area(A):
                hits.add((i, j))
    return hits


@pytest.fixture(scope="module")
def tess3():
    return Tessellation.square(3, 3, 1, 1, kb=0.4, kd=0.42)


@pytest.mark.parametrize("c", [-0.9, -0.5, 0.0, 0.5])
def test_overlapping_pairs_agree_with_clipping(tess3, c):
    cfg = tess3.deploy(c)
    C = cfg.corners
    hits = overlapping_by_area(C)
    mine = {(i, j) for i in range(len(C)) for j in range(i + 1, len(C))
            if overlap(C[[i, j]], 1) > 0}
    assert mine == hits
    # at these incompatible states the only overlaps are across disconnected hinges,
    # whose misfit is the hinge gap (eq:supp-sp-comp): depth at most the gap
    gaps = {tuple(sorted((a, b))) for _, a, b in cfg.disconnected}
    assert hits and hits <= gaps
    assert 0 < cfg.overlap <= cfg.max_residual
    assert cfg.overlap_off_gaps == 0.0


def test_rotated_panel_is_caught(tess3):
    # the compact state (all slits closed): rotate the corner panel P[1,1] about its hinge
    # vertex with P[2,1] by phi, on the sphere, into a neighbour.  A point at distance r
    # from the hinge moves by about phi r, so the depth is of the order phi * (panel edge):
    # between 0.1 and 1.5 of phi times the panel's longest edge
    cfg = tess3.deploy(-1)
    C = cfg.corners.copy()
    assert cfg.overlap == 0.0
    # the hinge: the corner of P[1,1] (panel 0) that P[2,1] (panel 1) shares
    dist = np.linalg.norm(C[0][:, None, :] - C[1][None, :, :], axis=2)
    hinge = int(np.argmin(dist.min(axis=1)))
    assert dist.min() < 1e-12
    edge = np.linalg.norm(np.roll(C[0], -1, axis=0) - C[0], axis=1).max()
    for phi in (1e-3, -1e-3, 2e-2, -2e-2):
        D = C.copy()
        D[0] = C[0] @ rot_axis(C[0, hinge], phi).T
        depth, pair = deepest_overlap(D, 1)
        assert 0.1 * abs(phi) * edge < depth < 1.5 * abs(phi) * edge
        assert 0 in pair
        assert pair in overlapping_by_area(D)


def test_own_configurations_are_admissible(tess3):
    # compatible states close every hinge: no overlap at all (main text Fig. 2(b) pattern,
    # compatible at -1 and 1); relaxed deployments inside the feasible range: no overlap
    # away from the disconnected hinges
    fig2b = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4)
    for c in (-1.0, 1.0):
        assert fig2b.deploy(c, admissible=True).overlap == 0.0
    t5 = Tessellation.square(5, 5, 1, 1, kb=0.4, kd=0.42)
    for t in (tess3, fig2b, t5):
        top = t.feasible_range()[1]
        for c in np.linspace(-1, top, 6):
            cfg = t.deploy(c)
            assert cfg.overlap_off_gaps == 0.0
        assert t.deploy(-1.0).overlap == 0.0
    # K = 0 (the plane)
    flat = Tessellation.square(3, 3, 1, 0, kb=0.4)
    for c in np.linspace(-1, flat.feasible_range()[1], 5):
        assert flat.deploy(c, admissible=True).overlap == 0.0


def test_deploy_admissible_raises(tess3):
    with pytest.raises(InadmissibleError) as info:
        tess3.deploy(-0.5, admissible=True)
    msg = str(info.value)
    assert "cos_omega = -0.5" in msg and "depth" in msg
    assert isinstance(info.value, ValueError)
    with pytest.raises(ValueError, match="admissible"):
        tess3.deploy(-0.5, admissible="yes")


def test_energy_path_records_carry_overlap():
    t5 = Tessellation.square(5, 5, 1, 1, kb=0.4, kd=0.42)
    top = t5.feasible_range()[1]
    cs = [-1.0, -0.6, -0.2, 0.2, 0.6]
    assert max(cs) < top
    recs = t5.energy_path(cs, progress=False, admissible=True)
    assert [r.overlap for r in recs] == [0.0] * len(cs)
    assert all(r.as_dict()["overlap"] == 0.0 for r in recs)
    # K = 0
    flat = Tessellation.square(3, 3, 1, 0, kb=0.4)
    recs = flat.energy_path([-1.0, 0.0, 0.5], progress=False, admissible=True)
    assert all(r.overlap == 0.0 for r in recs)


@pytest.mark.parametrize("args, name", [
    ((np.zeros((2, 3, 3)), 1), "corners"), ((np.zeros((2, 4, 3)), float("nan")), "K"),
    ((np.array([square(0, 0), square(2, 0)]) + 5, -1), "hyperboloid"),
    (("abc", 1), "corners"), ((np.full((2, 4, 3), np.nan), 1), "corners"),
    ((np.array([square(0, 0), square(2, 0)]) + 5, 1), "sphere"),
    ((np.array([square(0, 0), square(0, 0) + [0, 0, 1]]), 0), "plane"),
])
def test_bad_input(args, name):
    with pytest.raises(ValueError, match=name):
        overlap(*args)
    with pytest.raises(ValueError, match="tol"):
        overlap(np.array([square(0, 0)]), 0, tol=-1)


def test_timing_50x50():
    t0 = time.perf_counter()
    t = Tessellation.square(50, 50, 1, 1, kb=0.4, kd=0.42)
    t1 = time.perf_counter()
    assert overlap(t.corners(), 1) == 0.0          # the undeployed pattern tiles the square
    t2 = time.perf_counter()
    cfg = t.deploy(-0.97)
    t3 = time.perf_counter()
    d = cfg.overlap
    t4 = time.perf_counter()
    assert cfg.overlap_off_gaps == 0.0
    print(f"\n50 x 50: pattern {t1 - t0:.3f} s, overlap(undeployed) {t2 - t1:.3f} s, deploy "
          f"{t3 - t2:.3f} s, overlap(deployed at -0.97) {t4 - t3:.3f} s = {d:.3g}")
