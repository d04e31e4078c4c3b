"""Undeployed M x N patterns (numeric.patterns.pattern): boundary, cut ratios, great circles,
precision, bad input, data contract and exports.  Geometry is checked with 3D vectors (arc lengths
``atan2(|p x q|, p.q)``, triple products), independently of the solver's gnomonic chart."""
import functools
import json
import math

import mpmath
import numpy as np
import pytest

from numeric.exports.export import validate_json
from numeric.patterns.pattern import (ConvergenceError, InfeasiblePatternError, PatternError,
                             Tessellation)


def arc(p, q, K):
    p, q = np.asarray(p, float), np.asarray(q, float)
    if K == 0:
        return float(np.linalg.norm(p - q))
    return math.atan2(np.linalg.norm(np.cross(p, q)), p @ q) / math.sqrt(K)


def node_point(tess, p, q, which=0):
    return tess.points()[tess.layout.vid[(p, q, which)]]


@pytest.mark.parametrize("K,side", [(1, math.pi / 3), (0.7, math.pi / 3), (4.0, 0.6),
                                    (0, 1.3), (1e-12, 0.9)])
def test_square_corners_have_side(K, side):
    t = Tessellation.square(3, 4, side, K, kb=0.4)
    M, N = t.M, t.N
    LB, RB = node_point(t, 0, 0), node_point(t, M, 0)
    RU, LU = node_point(t, M, N), node_point(t, 0, N)
    for a, b in ((LB, RB), (RB, RU), (RU, LU), (LU, LB)):
        assert arc(a, b, K) == pytest.approx(side, rel=1e-12)
    if K > 0:
        for P in (LB, RB, RU, LU):
            assert np.linalg.norm(P) * math.sqrt(K) == pytest.approx(1, abs=1e-14)
    else:
        assert all(P[2] == 0 for P in (LB, RB, RU, LU))


def test_corners_match_printed_eq_BVC():
    # eq:supp-sp-BVC on the unit sphere: theta0 = s/2, phi0 = arcsin(tan(s/2))
    s = math.pi / 3
    th, ph = s / 2, math.asin(math.tan(s / 2))
    LB = np.array([math.cos(th) * math.cos(ph), -math.cos(th) * math.sin(ph), -math.sin(th)])
    RU = np.array([math.cos(th) * math.cos(ph), math.cos(th) * math.sin(ph), math.sin(th)])
    t = Tessellation.square(3, 3, s, 1, kb=0.4)
    assert np.allclose(node_point(t, 0, 0), LB, atol=1e-15)
    assert np.allclose(node_point(t, 3, 3), RU, atol=1e-15)
    # the same corners from the symbolic layer (sqk_symbolic.area, proofs area.corners)
    import sympy as sp
    from sqk_symbolic.area import square_corners
    sym = square_corners(sp.pi / 3)
    for (p, q), P in zip(((0, 0), (3, 0), (3, 3), (0, 3)), sym):
        assert np.allclose(node_point(t, p, q), [float(sp.N(v, 20)) for v in P], atol=1e-15)


def test_boundary_uniform_and_given():
    t = Tessellation.square(5, 4, 1.0, 1, kb=0.45)
    d = [arc(node_point(t, p, 0), node_point(t, p + 1, 0), 1) for p in range(5)]
    assert np.allclose(d, 0.2, rtol=1e-12)
    tb = [0, 0.1, 0.3, 0.6, 0.8, 1]
    t2 = Tessellation.square(5, 4, 1.0, 1, kb=0.45, boundary={"B": tb})
    d2 = [arc(node_point(t2, 0, 0), node_point(t2, p, 0), 1) for p in range(6)]
    assert np.allclose(d2, tb, atol=1e-13)
    with pytest.raises(PatternError):
        Tessellation.square(5, 4, 1.0, 1, boundary={"B": [0, 0.5, 0.4, 0.6, 0.8, 1]})


@pytest.mark.parametrize("M,N,K", [(3, 3, 1), (4, 5, 0.5), (6, 3, 0), (2, 5, 1), (7, 7, 2.0)])
def test_cut_ratios_and_great_circles_in_3d(M, N, K):
    rng = np.random.default_rng(M * 10 + N)
    kb = rng.uniform(0.3, 0.55, (M - 1, N - 1))
    kd = rng.uniform(0.3, 0.55, (M - 1, N - 1))
    t = Tessellation.square(M, N, 0.9, K, kb=kb, kd=kd)
    assert t.residual < 1e-14
    P = t.points()
    L = t.layout
    for k, (p, q) in enumerate(L.nodes):
        F2, F1, X1, X2 = P[L.f2[k]], P[L.f1[k]], P[L.x1[k]], P[L.x2[k]]
        lt = arc(F2, F1, K)
        assert arc(X1, F1, K) / lt == pytest.approx(kb[p - 1, q - 1], abs=1e-13)
        assert arc(X2, F2, K) / lt == pytest.approx(kd[p - 1, q - 1], abs=1e-13)
        # on the arc: a + b = |F2 F1| (eq:supp-sp-EqSys-2 and between the ends)
        assert arc(F2, X1, K) + arc(X1, F1, K) == pytest.approx(lt, rel=1e-13)
        assert arc(F2, X2, K) + arc(X2, F1, K) == pytest.approx(lt, rel=1e-13)
    assert t.great_circle_residual() < 1e-14
    # the SM's printed system with its own indices (eq:supp-sp-EqSys-1/2, EqSysBC)
    f_tilde, f_hat = t.sm_residuals()
    assert f_tilde < 1e-12 and f_hat < 1e-14


def _unit_vector(t, i):
    """Vertex i of a pattern solved with dps, as a 3D unit vector (from its gnomonic chart)."""
    u, v = t.Gmp[i]
    n = mpmath.sqrt(1 + u * u + v * v)
    return mpmath.matrix([1 / n, u / n, v / n])


def _arc(p, q):
    """Arc length between unit vectors: atan2(|p x q|, p.q), at the working precision."""
    c = mpmath.matrix([p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2],
                       p[0] * q[1] - p[1] * q[0]])
    return mpmath.atan2(mpmath.norm(c), (p.T * q)[0])


def test_dps50_residual_and_ratios():
    with mpmath.workdps(60):
        kb, kd = mpmath.mpf(2) / 5, mpmath.mpf(7) / 20
        t = Tessellation.square(4, 4, mpmath.pi / 3, 1, kb=kb, kd=kd, dps=50)
        assert t.residual < mpmath.mpf("1e-45")
        # measure one slit on 3D unit vectors at 60 digits
        L = t.layout
        k = L.node_index[(2, 2)]

        vec = functools.partial(_unit_vector, t)
        ang = _arc

        F2, F1, X1, X2 = (vec(i) for i in (L.f2[k], L.f1[k], L.x1[k], L.x2[k]))
        assert abs(ang(X1, F1) / ang(F2, F1) - kb) < mpmath.mpf("1e-45")
        assert abs(ang(X2, F2) / ang(F2, F1) - kd) < mpmath.mpf("1e-45")
        a, b, c, d = t.slit_sides((2, 2), dps=50)
        assert abs(a + b - c - d) < mpmath.mpf("1e-48")
        assert abs(b - ang(X1, F1)) < mpmath.mpf("1e-45")


def test_dps400_below_the_float_range():
    # the residual passes 1e-308 on the way to 400 digits; measure kb on 3D unit vectors at
    # 420 digits (arc lengths atan2(|p x q|, p.q)), independently of the gnomonic solver
    t = Tessellation.square(3, 3, 1, 1, kb="2/5", kd="7/20", dps=400)
    with mpmath.workdps(420):
        L = t.layout
        k = L.node_index[(1, 1)]

        vec = functools.partial(_unit_vector, t)
        ang = _arc

        F2, F1, X1, X2 = (vec(i) for i in (L.f2[k], L.f1[k], L.x1[k], L.x2[k]))
        assert abs(ang(X1, F1) / ang(F2, F1) - mpmath.mpf(2) / 5) < mpmath.mpf("1e-395")
        assert abs(ang(X2, F2) / ang(F2, F1) - mpmath.mpf(7) / 20) < mpmath.mpf("1e-395")


def test_pattern_progress_bar(capsys, monkeypatch):
    import numeric.patterns.progress as progress

    monkeypatch.setattr(progress, "DELAY", 0.0)
    Tessellation.square(6, 6, 1.0, 1, kb=0.4, kd=0.42)
    assert capsys.readouterr().err == ""                        # default: silent
    t = Tessellation.square(6, 6, 1.0, 1, kb=0.4, kd=0.42, progress=True)
    err = capsys.readouterr().err
    assert "pattern 6x6" in err and "Newton" in err and "residual" in err and "%" in err
    assert t.residual < 1e-14
    with pytest.raises(PatternError, match="progress must be True, False or None"):
        Tessellation.square(3, 3, 1.0, 1, progress="yes")


def test_small_K_is_continuous():
    t0 = Tessellation.square(4, 4, 1.0, 0, kb=0.35, kd=0.45)
    t1 = Tessellation.square(4, 4, 1.0, 1e-10, kb=0.35, kd=0.45)
    t2 = Tessellation.square(4, 4, 1.0, 1e-30, kb=0.35, kd=0.45)
    assert np.max(np.abs(t1.G - t0.G)) < 1e-9
    assert np.max(np.abs(t2.G - t0.G)) < 1e-15


def test_doctests():
    import doctest

    import numeric.patterns.pattern

    assert doctest.testmod(numeric.patterns.pattern).failed == 0


@pytest.mark.parametrize("kw", [dict(kb=0.0), dict(kb=1.0), dict(kb=0.4, kd=1.2),
                                dict(kb=np.full((3, 3), 0.4))])
def test_bad_ratios(kw):
    with pytest.raises(InfeasiblePatternError):
        Tessellation.square(3, 3, 1.0, 1, **kw)


def test_folded_panels_rejected():
    # random ratios in (0.02, 0.98) never folded a panel in a search over 3x3..8x8 patterns,
    # so the check is exercised on a pattern with two vertices swapped by hand
    t = Tessellation.square(3, 3, 1.0, 1, kb=0.3, kd=0.6)
    L = t.layout
    i = L.vid[(1, 1, 0)]              # X1 of C[1,1], corner of P[1,1] and P[2,1]
    t.G[i] = t.G[L.vid[(3, 0, 0)]] + [0.1, 0.05]
    with pytest.raises(InfeasiblePatternError, match="folded"):
        t._check_panels()


@pytest.mark.parametrize("args", [(1, 3, 1.0, 1), (3, 3, -1.0, 1), (3, 3, 4.5, -1),
                                  (3, 3, 2.0, 1), (2.5, 3, 1.0, 1), (1001, 3, 1.0, 1),
                                  (3, 3, 1e-60, 0), (3, 3, 1e60, 0)])
def test_bad_sizes(args):
    with pytest.raises(ValueError):
        Tessellation.square(*args)


@pytest.mark.parametrize("M,N", [(3, 3), (4, 5), (2, 4)])
def test_contract_hinges(M, N):
    t = Tessellation.square(M, N, 1.0, 1, kb=0.4, kd=0.45)
    C = t.corners()
    assert C.shape == (M * N, 4, 3)
    assert t.panel_ids[0] == (1, 1) and t.panel_ids[1] == ((2, 1))
    H = t.hinges()
    assert len(H) == (M - 1) * N + M * (N - 1)          # one hinge per pair of neighbours
    pid = t.panel_ids
    pairs = set()
    for (pa, ca), (pb, cb) in H:
        assert np.allclose(C[pa, ca], C[pb, cb], atol=1e-15)
        (i1, j1), (i2, j2) = pid[pa], pid[pb]
        assert abs(i1 - i2) + abs(j1 - j2) == 1
        pairs.add(frozenset((pa, pb)))
    assert len(pairs) == len(H)
    # corners that coincide without being a hinge: the free cuts reaching the boundary
    flat = C.reshape(-1, 3)
    hinge_corners = {4 * p + c for h in H for p, c in h}
    coincide = {(a, b) for a in range(len(flat)) for b in range(a + 1, len(flat))
                if np.allclose(flat[a], flat[b], atol=1e-14) and a // 4 != b // 4}
    loose = {(a, b) for a, b in coincide if not (a in hinge_corners and b in hinge_corners
                                                   and frozenset((a // 4, b // 4)) in pairs)}
    # every boundary node that is not a hinge and not a square corner joins two panels
    n_boundary_nodes = 2 * (M - 1) + 2 * (N - 1)
    n_boundary_hinges = sum(1 for (pa, ca), _ in H if _is_boundary(t, pa, ca))
    assert len(loose) == n_boundary_nodes - n_boundary_hinges
    # panels are counter-clockwise seen from outside (normal +x)
    for q in C:
        n = np.cross(q[1] - q[0], q[3] - q[0])
        ref = np.array([0, 0, 1.0]) if t.K == 0 else q.mean(axis=0)
        assert n @ ref > 0
    (fa, ca), (xa, cx), (fb, cb) = t.omega_triple()
    assert fa == xa and fb != fa
    # X1 of the omega slit is the hinge of its two panels (a side, b side)
    assert frozenset((fa, fb)) in pairs


def _is_boundary(t, panel, corner):
    i, j = t.panel_ids[panel]
    p, q = [(i - 1, j - 1), (i, j - 1), (i, j), (i - 1, j)][corner]
    return p in (0, t.M) or q in (0, t.N)


def test_json_obj_and_png(tmp_path):
    t = Tessellation.square(3, 4, math.pi / 3, 1, kb=0.4)
    doc = validate_json(t.to_json())
    assert doc["cos_omega"] is None and doc["M"] == 3 and doc["N"] == 4
    assert [p["id"] for p in doc["panels"]] == [list(x) for x in t.panel_ids]
    assert np.allclose([p["corners"] for p in doc["panels"]], t.corners())
    t0 = Tessellation.square(3, 3, 1.0, 0, kb=0.4)
    assert all(c[2] == 0.0 for p in validate_json(t0.to_json())["panels"] for c in p["corners"])
    obj = t.to_obj()
    assert obj.count("\nv ") == 4 * 12 and obj.count("\nf ") == 12
    pytest.importorskip("matplotlib")
    from numeric.exports.export import plot

    for view in ("pattern", "3d"):
        path = tmp_path / f"p_{view}.png"
        plot(t.corners(), t.K, str(path), view=view)
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli(tmp_path, capsys):
    from numeric.tools.pattern_cli import main

    out = tmp_path / "p.json"
    assert main(["pattern", "--M", "3", "--N", "3", "--side", "pi/3", "--K", "1", "--kb",
                 "0.4", "--out", str(out), "--obj", str(tmp_path / "p.obj")]) == 0
    doc = validate_json(out.read_text())
    assert doc["side"] == pytest.approx(math.pi / 3)
    assert main(["deploy", "--M", "3", "--N", "3", "--side", "pi/3", "--kb", "0.4",
                 "--cos-omega=-1/2", "--out", str(tmp_path / "d.json")]) == 0
    d = validate_json((tmp_path / "d.json").read_text())
    assert d["cos_omega"] == -0.5
    capsys.readouterr()
    # bad input: a non-zero exit status (returned, or argparse's usage exit) and the range
    assert _exit_status(main, ["pattern", "--M", "3", "--N", "3", "--side",
                               "__import__('os')"]) != 0
    assert _exit_status(main, ["pattern", "--M", "3", "--N", "3", "--side", "1", "--kb",
                               "1.5"]) != 0
    err = capsys.readouterr().err
    assert "(0, 1)" in err
    assert main(["design", "--M", "3", "--N", "3", "--side", "pi/3", "--kb", "0.4",
                 "--cos-omega-star", "0", "--out", str(tmp_path / "s.json"), "--states"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["constraint_residual"] < 1e-10
    assert info["compatible_states"] == pytest.approx([-1, 0], abs=1e-9)
    # the design export carries the design record beside the pattern schema's keys
    validate_json((tmp_path / "s.json").read_text(), extensions=True)


def _exit_status(main, argv):
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


@pytest.mark.slow
def test_50x50_pattern_and_deploy():
    t = Tessellation.square(50, 50, 1.2, 1, kb=0.4, kd=0.42)
    assert t.residual < 1e-13
    kb, kd = t.cut_ratios(measured=True)
    assert np.max(np.abs(kb - 0.4)) < 1e-12 and np.max(np.abs(kd - 0.42)) < 1e-12
    cfg = t.deploy(-0.999)
    C0, C = t.corners(), cfg.corners
    i, j = np.triu_indices(4, 1)
    assert np.max(np.abs(np.linalg.norm(C[:, i] - C[:, j], axis=-1)
                        - np.linalg.norm(C0[:, i] - C0[:, j], axis=-1))) < 1e-12
    assert t.compatible_states() == [-1.0]


def test_bench_rows_quick():
    from numeric.tools.bench_pattern import rows

    out = rows(quick=True)
    tasks = {r["task"] for r in out}
    assert {"pattern solve", "dense baseline", "compatible states", "fit"} <= tasks
    for r in out:
        if r["task"] == "dense baseline":
            assert r["residual"] < 1e-12 and r["speedup"] > 0
