"""Inverse shape design (SM Sec. VII, eq:sp-opt-shape): the constraint system, patterns held
by their vertices, the independent audit, design_shape and ``sqk shape``.

References: the Jacobian against central finite differences; the system's zero against the
package's kinematic deployment (a different construction: slit angles propagated and panels
placed by rotations); vertex-held patterns against the cut-ratio solve; the audit against
hand-made mutants of a shell."""
from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from numeric.patterns.errors import DesignError, InfeasiblePatternError, PatternError
from numeric.patterns.pattern import Tessellation
from numeric.patterns.placement import deploy
from numeric.patterns.shape import circle_distance, design_shape
from numeric.patterns.shape_audit import audit, penetration, square_rim
from numeric.patterns.shape_system import ShapeSystem

C_STAR = 0.0                       # omega* = pi/2 (SM Fig. S8)


@pytest.fixture(scope="module")
def start():
    """A 4 x 4 pattern (s = 0.3 pi) compatible at cos(omega*) = 0 (eq:supp-sp-opt-loop)."""
    t = Tessellation.square(4, 4, 0.3 * math.pi, 1, kb=0.5)
    return t.design(C_STAR).tess


def _z(system, tess, c):
    Y = np.zeros((system.npts, 3))
    Y[system.slot_point] = deploy(tess, c).corners.reshape(-1, 3) * system.rk
    return np.concatenate([system.pattern_vector(tess.G, tess.t_boundary), Y.reshape(-1)])


def test_kinematic_shell_is_a_zero_of_the_system(start):
    S = ShapeSystem(start, C_STAR)
    z = _z(S, start, C_STAR)
    r = S.residual(z, None)
    assert np.max(np.abs(r)) < 1e-12
    blocks = S.blocks()
    assert set(blocks) == {"great circle", "sphere", "rigid panels", "omega*", "circle"}
    # at another state the omega row is what fails (mutant of the hypothesis)
    S2 = ShapeSystem(start, 0.1)
    assert abs(S2.residual(z, None)[blocks["omega*"]][0]) > 1e-3


def test_jacobian_matches_central_differences(start):
    S = ShapeSystem(start, C_STAR)
    z = _z(S, start, C_STAR)
    rng = np.random.default_rng(7)
    c, J = S.jacobian(z, 0.6)
    for _ in range(4):
        dz = rng.normal(size=S.n) * 1e-6
        fd = (S.residual(z + dz, 0.6) - S.residual(z - dz, 0.6)) / 2
        assert np.max(np.abs(fd - J @ dz)) < 1e-11 * max(1.0, np.max(np.abs(J @ dz))) + 1e-15
    assert J.shape == (len(c), S.n)
    assert np.linalg.matrix_rank(J.toarray()) == len(c)


def test_rim_points_are_the_boundary_corners(start):
    S = ShapeSystem(start, C_STAR)
    # 4 x 4: 16 boundary nodes; free-cut ends count twice (both corners)
    bnodes = len(start.layout.boundary)
    assert bnodes == 16
    hinge_corners = {v for v in S.point_vertex[S.rim]}
    assert len(hinge_corners) == bnodes
    assert len(S.rim) > bnodes
    # the audit finds the same corners from the undeployed geometry alone
    slots = square_rim(start.corners())
    assert {S.slot_point[4 * p + c] for p, c in slots} == set(S.rim.tolist())


def test_from_vertices_round_trip():
    t = Tessellation.square(4, 4, 1.0, 1, kb=0.42, kd=0.57)
    u = Tessellation.from_vertices(4, 4, 1.0, 1, t.G, t.t_boundary)
    kb, kd = u.cut_ratios()
    assert np.max(np.abs(kb - 0.42)) < 1e-13 and np.max(np.abs(kd - 0.57)) < 1e-13
    assert u.great_circle_residual() < 1e-14
    again = Tessellation.square(4, 4, 1.0, 1, kb=kb, kd=kd)       # independent solve
    assert np.max(np.abs(again.G - u.G)) < 1e-13
    bad = t.G.copy()
    bad[t.layout.free[3]] += 1e-5
    with pytest.raises(InfeasiblePatternError, match="great circles"):
        Tessellation.from_vertices(4, 4, 1.0, 1, bad, t.t_boundary)
    moved = dict(t.t_boundary, B=[0, 0.2, 0.5, 0.75, 1])
    with pytest.raises(PatternError, match="boundary"):
        Tessellation.from_vertices(4, 4, 1.0, 1, t.G, moved)
    with pytest.raises(PatternError, match="vertices must be"):
        Tessellation.from_vertices(4, 4, 1.0, 1, t.G[:-1], t.t_boundary)
    with pytest.raises(PatternError, match="vertices must be"):
        Tessellation.from_vertices(4, 4, 1.0, 1, "1,2", t.t_boundary)


def test_audit_passes_and_catches_mutants(start):
    cfg = deploy(start, C_STAR)
    rest, Y, H = start.corners(), cfg.corners, start.hinges()
    rim = np.array([Y[p][c] for p, c in square_rim(rest)])
    lam = float(rim[:, 0].mean())
    rep = audit(rest, Y, H, 1.0, lam, circle_tol=1.0)
    assert rep["congruence_ok"] and rep["hinge_ok"] and rep["sphere_ok"] and rep["overlap_ok"]
    assert rep["passed"]
    assert not audit(rest, Y, H, 1.0, lam)["circle_ok"]       # the rim is no circle yet
    m = Y.copy()
    m[5, 2] = m[5, 2] + 1e-6 * np.array([0.3, -0.2, 0.1])
    assert not audit(rest, m, H, 1.0, lam, circle_tol=1.0)["congruence_ok"]
    m = Y.copy()
    m[3] = m[2]                                                  # two panels on each other
    assert not audit(rest, m, H, 1.0, lam, circle_tol=1.0)["overlap_ok"]
    m = Y * (1 + 1e-8)
    assert not audit(rest, m, H, 1.0, lam, circle_tol=1.0)["sphere_ok"]


def test_penetration_of_two_quads():
    def quad(u0, v0, h):
        g = [(u0, v0), (u0 + h, v0), (u0 + h, v0 + h), (u0, v0 + h)]
        P = np.array([[1.0, u, v] for u, v in g])
        return P / np.linalg.norm(P, axis=1)[:, None]

    assert penetration(quad(0, 0, 0.1), quad(0.2, 0, 0.1)) == 0.0
    assert penetration(quad(0, 0, 0.1), quad(0.1, 0, 0.1)) < 1e-15      # touching
    assert penetration(quad(0, 0, 0.1), quad(0.05, 0, 0.1)) > 0.03


def test_circle_distance_reference():
    lam = 0.3
    rho = math.sqrt(1 - lam ** 2)
    on = np.array([[lam, rho * math.cos(a), rho * math.sin(a)] for a in (0.1, 2.0, 4.0)])
    assert circle_distance(on, lam) < 1e-15
    # a point on the sphere at polar angle a from +x: distance to the circle is a chord
    a0, a = math.acos(lam), math.acos(lam) + 0.01
    p = np.array([[math.cos(a), math.sin(a), 0.0]])
    assert abs(circle_distance(p, lam) - 2 * math.sin(0.005)) < 1e-15


def test_design_shape_keeps_constraints_and_moves_towards_the_circle(start):
    one = design_shape(start, math.pi / 2, circle=0.65, maxiter=1, raise_on_failure=False)
    res = design_shape(start, math.pi / 2, circle=0.65, maxiter=12, raise_on_failure=False)
    assert res.max_circle_distance < one.max_circle_distance
    assert res.constraint_residual < 1e-10 and res.hinge_gap < 1e-10
    a = res.audit
    assert a["congruence"] < 1e-10 and a["hinge_ok"] and a["sphere_ok"] and a["overlap_ok"]
    assert abs(a["circle"] - res.max_circle_distance) < 1e-12
    kb, kd = res.tess.cut_ratios()
    assert kb.min() >= 0.05 - 1e-9 and kd.max() <= 0.95 + 1e-9
    for v in res.tess.t_boundary.values():
        assert np.all(np.diff(np.array(v, dtype=float)) >= 0.3 / 4 - 1e-12)
    with pytest.raises(DesignError, match="did not reach the circle") as info:
        design_shape(start, math.pi / 2, circle=0.65, maxiter=2)
    assert info.value.result.max_circle_distance > 1e-8


@pytest.mark.parametrize("kw, match", [
    ({"omega_star": 0.0}, "omega_star"), ({"omega_star": 4.0}, "omega_star"),
    ({"omega_star": "pi"}, "omega_star"), ({"circle": 1.0}, "circle"),
    ({"circle": float("nan")}, "circle"), ({"min_spacing": 0}, "min_spacing"),
    ({"maxiter": 0}, "maxiter"), ({"tol": -1}, "tol"), ({"range_margin": 1.0}, "range_margin"),
    ({"void_min": "x"}, "void_min")])
def test_design_shape_bad_arguments(start, kw, match):
    args = {"omega_star": math.pi / 2, "circle": 0.5}
    args.update(kw)
    with pytest.raises(DesignError, match=match):
        design_shape(start, args.pop("omega_star"), **args)


def test_design_shape_needs_a_sphere_and_a_loop():
    with pytest.raises(DesignError, match="K > 0"):
        design_shape(Tessellation.square(3, 3, 1.0, 0), 1.0, circle=0.1)
    with pytest.raises(DesignError, match="M, N >= 3"):
        design_shape(Tessellation.square(2, 3, 1.0, 1), 1.0, circle=0.1)
    with pytest.raises(DesignError, match="tess"):
        design_shape("a pattern", 1.0, circle=0.1)


def _sqk(*args, cwd):
    return subprocess.run([sys.executable, "-m", "numeric.tools.cli", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=600)


def test_cli_shape_best_and_failure(tmp_path):
    base = ["shape", "--M", "4", "--N", "4", "--side", "0.3*pi", "--omega-star", "0.5*pi",
            "--circle", "0.65", "--maxiter", "3", "--quiet"]
    r = _sqk(*base, cwd=tmp_path)
    assert r.returncode == 1 and "did not reach the circle" in r.stderr
    assert "Traceback" not in r.stderr
    r = _sqk(*base, "--best", "--out", "d.json", "--obj", "d.obj", "--png", "d.png",
             "--energy", "e.png", "--mirror", "m.obj", "--fold", "d.fold", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    assert info["command"] == "shape" and info["constraint_residual"] < 1e-10
    doc = json.loads((tmp_path / "d.json").read_text())
    for key in ("panels", "deployed", "max_circle_distance", "constraint_residual", "lam",
                "iterations", "seconds", "audit", "boundary", "kb", "kd"):
        assert key in doc
    assert len(doc["deployed"]["corners"]) == 16
    assert (tmp_path / "d.obj").read_text().count("\nf ") >= 15
    assert (tmp_path / "d.png").stat().st_size > 10000
    assert (tmp_path / "e.png").stat().st_size > 10000
    assert (tmp_path / "m.obj").read_text().count("\nf ") == 32
    assert info["bistable"] is True and "mirror_miss" in info
    assert doc["bistability"]["bistable"] is True
    from numeric.exports.fold import from_fold, validate_fold

    fold = json.loads((tmp_path / "d.fold").read_text())
    validate_fold(fold)
    back = from_fold(fold)["corners"]
    assert np.max(np.abs(back - np.array(doc["deployed"]["corners"]))) < 1e-12
    r = _sqk("shape", "--side", "0.3*pi", "--omega-star", "4", "--circle", "0.1",
             cwd=tmp_path)
    assert r.returncode == 2 and "omega-star" in r.stderr


def test_bistability_of_a_compatible_design(start):
    from numeric.patterns.shape_checks import bistability

    b = bistability(start, C_STAR, before=8, after=4)
    assert b["bistable"]
    assert max(b["zero_states"]) < 1e-20 < b["barrier"]
    assert b["cos_omegas"][0] == -1.0 and b["cos_omegas"][8] == C_STAR
    # mutant: the k = 1/2 pattern is compatible only at -1 and 1 (Corollary 1), so its energy
    # at cos(omega) = 0 is positive and it is not bistable there
    plain = Tessellation.square(4, 4, 0.3 * math.pi, 1, kb=0.5)
    m = bistability(plain, C_STAR, before=8, after=4)
    assert not m["bistable"] and m["zero_states"][1] > 1e-8


def test_mirror_shell_against_the_reflection(start):
    from numeric.patterns.shape_checks import mirror_shell

    Y = deploy(start, C_STAR).corners
    rim = square_rim(start.corners())
    m, miss = mirror_shell(Y, rim)
    # independent: a point and its reflection in x = 0 are 2|x| apart
    assert abs(miss - max(2 * abs(Y[p][c][0]) for p, c in rim)) < 1e-15
    # each mirrored panel is still counter-clockwise seen from outside
    P = m[0]
    n = np.cross(P[1] - P[0], P[2] - P[1])
    assert n @ P.mean(axis=0) > 0
    flat = Y.copy()
    flat[..., 0] = 0.0
    assert mirror_shell(flat, rim)[1] == 0.0


def test_trust_constr_method_and_option_errors(start):
    res = design_shape(start, math.pi / 2, circle=0.65, maxiter=5, method="trust-constr",
                       raise_on_failure=False)
    assert res.constraint_residual < 1e-6 or not res.audit["hinge_ok"]
    with pytest.raises(DesignError, match="method"):
        design_shape(start, math.pi / 2, circle=0.65, method="newton")
    with pytest.raises(DesignError, match="kbounds"):
        design_shape(start, math.pi / 2, circle=0.65, kbounds=(0.6, 0.4))


def test_reduced_dome_keeps_every_constraint():
    """The Fig. 4 dome on a 4 x 4 pattern (s = 0.465 pi, omega* = 0.6 pi, x = -0.2): the
    start is made compatible by design(); a few solver steps keep it compatible and move the
    rim towards the circle."""
    t = Tessellation.square(4, 4, 0.465 * math.pi, 1, kb=0.5)
    res = design_shape(t, 0.6 * math.pi, circle=-0.2, maxiter=4, raise_on_failure=False)
    one = design_shape(res.start, 0.6 * math.pi, circle=-0.2, maxiter=1,
                       raise_on_failure=False)
    assert res.max_circle_distance <= one.max_circle_distance
    assert res.hinge_gap < 1e-10 and res.audit["congruence_ok"] and res.audit["overlap_ok"]


def test_small_circle_design_fig_s8():
    """Fig. S8 (6 x 6, s = 0.3 pi, omega* = pi/2, x = 0.65), about 20 s: the best design found
    keeps every constraint, stays deployable past omega*, is bistable, and brings the rim to
    within 0.15 of the circle (the circle itself is not reached: README)."""
    from numeric.patterns.shape_checks import bistability

    t = Tessellation.square(6, 6, 0.3 * math.pi, 1, kb=0.5)
    res = design_shape(t, math.pi / 2, circle=0.65, raise_on_failure=False)
    assert res.max_circle_distance < 0.15
    assert res.tess.feasible_range()[1] >= 0.02 - 1e-9            # range_margin
    a = res.audit
    assert a["congruence_ok"] and a["sphere_ok"] and a["overlap_ok"] and a["hinge_ok"]
    assert res.hinge_gap < 1e-10
    b = bistability(res.tess, 0.0)
    assert b["bistable"] and b["barrier"] > 1e-7


@pytest.mark.slow
def test_dome_design_fig_4():
    """Fig. 4 dome (6 x 6, s = 0.465 pi, omega* = 0.6 pi, x = -0.2), about 2 min: the start
    needs the continuation in the side; the design is compatible, audited and bistable, the
    area ratio is about 2 (main text), and the rim stays off the circle (README)."""
    from numeric.patterns.shape_checks import bistability

    t = Tessellation.square(6, 6, 0.465 * math.pi, 1, kb=0.5)
    res = design_shape(t, 0.6 * math.pi, circle=-0.2, raise_on_failure=False)
    a = res.audit
    assert a["congruence_ok"] and a["sphere_ok"] and a["overlap_ok"] and a["hinge_ok"]
    assert abs(res.area_ratio - 2.0) < 0.05
    assert 0 < res.max_circle_distance < 0.3
    assert bistability(res.tess, math.cos(0.6 * math.pi))["bistable"]


@pytest.mark.slow
def test_hemisphere_design_fig_s9():
    """Fig. S9 (6 x 6, s = 0.45 pi, omega* = 0.7 pi, x = 0), about 3 min: compatible, audited
    and bistable; the mirror image misses the rim by twice its largest |x| (README)."""
    from numeric.patterns.shape_checks import bistability, mirror_shell

    t = Tessellation.square(6, 6, 0.45 * math.pi, 1, kb=0.5)
    res = design_shape(t, 0.7 * math.pi, circle=0.0, raise_on_failure=False)
    a = res.audit
    assert a["congruence_ok"] and a["sphere_ok"] and a["overlap_ok"] and a["hinge_ok"]
    _, miss = mirror_shell(res.configuration.corners, square_rim(res.tess.corners()))
    assert miss <= 2 * res.max_circle_distance + 1e-12
    assert bistability(res.tess, math.cos(0.7 * math.pi))["bistable"]


#: 5 x 5, s = 0.465 pi, omega* = 0.6 pi: the reduced dome, where design() alone does not start
DOME_5 = dict(M=5, N=5, side=0.465 * math.pi, K=1, kb=0.5)


@pytest.mark.slow
def test_design_alone_does_not_start_the_reduced_dome():
    """design() alone leaves the feasible domain of the relaxed tessellation (about 2 min to
    fail: the reason the continuation below exists)."""
    t = Tessellation.square(**DOME_5)
    with pytest.raises(DesignError):
        t.design(math.cos(0.6 * math.pi))


def test_start_by_continuation_in_the_side():
    """The reduced dome (DOME_5): the continuation in the side finds a start that the
    package's kinematics confirms (every hinge closed at omega*), with every void convex."""
    from numeric.patterns.shape_start import compatible_start

    t = Tessellation.square(**DOME_5)
    c = math.cos(0.6 * math.pi)
    s = compatible_start(t, c)
    cfg = deploy(s, c)
    assert cfg.max_residual < 1e-10
    assert cfg.overlap == 0.0
    assert s.great_circle_residual() < 1e-14
    assert s.side == t.side and s.t_boundary == t.t_boundary
    kb, kd = s.cut_ratios()
    assert 0.05 <= min(kb.min(), kd.min()) and max(kb.max(), kd.max()) <= 0.95
    # every void angle of the kinematic deployment is in (0, pi)
    assert all(0 < a < math.pi for st in cfg.angles.values() for a in st)


def test_panel_area_against_the_closed_form():
    """The panels of a pattern tile the spherical square: their area is the closed form of
    sqk_symbolic.area.square_area (Girard), and the Fig. 4 dome ratio is about 2."""
    import sympy as sp

    from numeric.patterns.shape import panel_area
    from sqk_symbolic.area import square_area

    s = 0.465 * math.pi
    t = Tessellation.square(4, 4, s, 1, kb=0.45, kd=0.55)
    exact = float(square_area(sp.Rational(93, 200) * sp.pi))
    assert abs(panel_area(t.corners()) - exact) < 1e-12
    assert abs(2 * math.pi * 1.2 / exact - 2.0) < 0.05
    # curvature scaling: the same angular square on a sphere of radius 2 has 4 times the area
    t2 = Tessellation.square(4, 4, 2 * s, 0.25, kb=0.45, kd=0.55)
    assert abs(panel_area(t2.corners(), 0.25) - 4 * exact) < 1e-11


def test_ratio_and_void_jacobians_against_central_differences(start):
    S = ShapeSystem(start, C_STAR)
    z = _z(S, start, C_STAR)
    k, Jk = S.ratio_jacobian(z)
    kb, kd = start.cut_ratios()
    nodes = np.array(start.layout.nodes) - 1
    assert np.max(np.abs(k - np.concatenate([kb[tuple(nodes.T)], kd[tuple(nodes.T)]]))) < 1e-13
    d, Jd = S.void_jacobian(z)
    rng = np.random.default_rng(3)
    dn, Jn = S.void_jacobian(z, normalized=True)

    def norm(zz):
        return S.void_jacobian(zz, normalized=True)

    for fn, J in ((S.ratio_jacobian, Jk), (S.void_jacobian, Jd), (norm, Jn)):
        dz = rng.normal(size=S.n) * 1e-6
        fd = (fn(z + dz)[0] - fn(z - dz)[0]) / 2
        assert np.max(np.abs(fd - J @ dz)) < 1e-11 * max(1.0, np.max(np.abs(J @ dz)))


def test_void_values_are_the_sines_of_the_kinematic_angles(start):
    """The void values of the solver's shell are the sines of the void angles that the
    package's kinematics computes (slit formulas, a different construction); all positive
    (convex voids), and all zero for the closed voids of the undeployed pattern."""
    S = ShapeSystem(start, C_STAR)
    z = _z(S, start, C_STAR)
    v, _ = S.void_jacobian(z, normalized=True)
    cfg = deploy(start, C_STAR)
    ang = np.array([cfg.angles[n] for n in start.layout.nodes])       # alpha beta gamma delta
    assert np.max(np.abs(v - np.sin(ang.T.ravel()))) < 1e-12
    assert np.all(v > 0)
    raw = S.void_jacobian(z)[0]
    assert np.all(raw > 0) and np.all(raw <= v + 1e-15)
    closed = ShapeSystem(start, -1.0)
    Y = np.zeros((closed.npts, 3))
    Y[closed.slot_point] = start.corners().reshape(-1, 3)
    z = np.concatenate([closed.pattern_vector(start.G, start.t_boundary), Y.reshape(-1)])
    assert np.max(np.abs(closed.void_jacobian(z)[0])) < 1e-12
    with pytest.raises(DesignError, match="void_min"):
        design_shape(start, math.pi / 2, circle=0.65, void_min=-1)


def test_boundary_points_agree_with_the_pattern_solver(start):
    """The system's 3D form of eq:supp-sp-BV (a point at arc fraction t of a side) against the
    pattern solver's gnomonic one (numeric.patterns.solver.boundary_point)."""
    S = ShapeSystem(start, C_STAR)
    X = S.undeployed(_z(S, start, C_STAR))[0]
    ref = start.points() * S.rk
    B = [v for v, _, _ in start.layout.boundary]
    assert np.max(np.abs(X[B] - ref[B])) < 1e-15
    assert np.max(np.abs(X - ref)) < 1e-15


@pytest.mark.parametrize("call, match", [
    (lambda: circle_distance("x", 0.1), "points"),
    (lambda: circle_distance(np.zeros((2, 3)), 0.1, K=-1), "K"),
    (lambda: audit(np.zeros((2, 4, 3)), np.zeros((3, 4, 3)), [], 1.0, 0.0), "deployed"),
    (lambda: audit([[1]], [[1]], [], 1.0, 0.0), "rest"),
    (lambda: penetration(np.zeros((3, 3)), np.zeros((4, 3))), "p must"),
    (lambda: square_rim(np.full((1, 4, 3), np.nan)), "rest"),
])
def test_helpers_reject_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_checks_reject_bad_input(start):
    from numeric.patterns.shape_checks import bistability, mirror_shell

    for kw, match in (({"cos_omega_star": 1.0}, "cos_omega_star"), ({"before": 0}, "before"),
                      ({"after": -1}, "after"), ({"zero_tol": "x"}, "zero_tol")):
        args = {"cos_omega_star": 0.0, **kw}
        with pytest.raises(ValueError, match=match):
            bistability(start, args.pop("cos_omega_star"), **args)
    with pytest.raises(ValueError, match="tess"):
        bistability("a pattern", 0.0)
    with pytest.raises(ValueError, match="corners"):
        mirror_shell("abc", [])
