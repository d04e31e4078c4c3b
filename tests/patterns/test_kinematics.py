"""Deployment kinematics and compatible states (numeric.patterns.kinematics).

Independent checks: panel congruence and hinge gaps are measured on the 3D corners of the
deployed panels; cos(omega) is measured with eta of SM Sec. VI.B on those corners; the 3x3
compatible states are compared with numeric.slits.loop.Loop (the closed-form chain of the
3 x 3 loop, which works in the variables 1 + x and rho(t), not in the propagation used
here)."""
import math

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from numeric.patterns.kinematics import (DeploymentDomainError, FloppyTessellationError,
                                feasible_interval, loop_mismatch, relation_mismatches)
from numeric.slits.loop import FloppyLoopError
from numeric.patterns.pattern import Tessellation


def eta(v1, v2, v3):
    a, b = np.cross(v1, v2), np.cross(v3, v2)
    return a @ b / np.linalg.norm(a) / np.linalg.norm(b)


def eta_planar(v1, v2, v3):
    a, b = v1 - v2, v3 - v2
    return a @ b / np.linalg.norm(a) / np.linalg.norm(b)


def pair_dist(C):
    i, j = np.triu_indices(4, 1)
    return np.linalg.norm(C[:, i] - C[:, j], axis=-1)


def all_hinge_gaps(tess, cfg):
    return max(np.linalg.norm(cfg.corners[pa, ca] - cfg.corners[pb, cb])
               for (pa, ca), (pb, cb) in tess.hinges())


CASES = [(3, 3, math.pi / 3, 1, 0.4, 0.4), (3, 3, math.pi / 3, 1, 0.4, 0.3),
         (4, 5, 1.0, 0.5, 0.45, 0.38), (5, 4, 1.0, 0, 0.4, 0.47), (6, 6, 1.2, 1, 0.42, 0.4)]


@pytest.mark.parametrize("M,N,side,K,kb,kd", CASES)
def test_panels_congruent_and_omega_measured(M, N, side, K, kb, kd):
    t = Tessellation.square(M, N, side, K, kb=kb, kd=kd)
    C0 = t.corners()
    hi = min(feasible_interval(t)[1], 0.9)
    for c in np.linspace(-1, hi, 5):
        cfg = t.deploy(float(c))
        assert np.max(np.abs(pair_dist(cfg.corners) - pair_dist(C0))) < 1e-12
        if K > 0:
            r = np.linalg.norm(cfg.corners, axis=-1) * math.sqrt(K)
            assert np.max(np.abs(r - 1)) < 1e-13
        (pa, ca), (px, cx), (pb, cb) = t.omega_triple()
        f = eta if K > 0 else eta_planar
        assert f(cfg.corners[pa, ca], cfg.corners[px, cx], cfg.corners[pb, cb]) == \
            pytest.approx(c, abs=1e-7 if c > 0.99 else 1e-12)


def test_fig2b_parallelogram_compatible_at_pm1():
    # main text Fig. 2(b): 3x3, side pi/3, K = 1, kb = kd = 0.4: compatible at cos = +-1 only
    t = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4)
    states = t.compatible_states()
    assert states == pytest.approx([-1.0, 1.0], abs=1e-12)
    assert t.loop().compatible_states() == pytest.approx(states, abs=1e-12)
    for c in (-1.0, 1.0):
        assert all_hinge_gaps(t, t.deploy(c)) < 1e-7
    for c in np.linspace(-0.95, 0.95, 9):
        cfg = t.deploy(float(c))
        assert cfg.max_residual > 1e-4
        # the only gap of a relaxed 3x3 is at x'[2,2] (eq:supp-sp-comp)
        v = t.layout.vid[(2, 2, 1)]
        gaps = dict(zip([d[0] for d in cfg.disconnected], cfg.residuals))
        assert gaps[v] == cfg.max_residual
        assert sorted(cfg.residuals)[-2] < 1e-13


def test_second_state_matches_loop_and_closes():
    t = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4, kd=0.3)
    s = t.compatible_states()
    ref = t.loop().compatible_states()
    assert len(s) == 2 and s == pytest.approx(ref, abs=1e-13)
    cfg = t.deploy(s[1])
    assert all_hinge_gaps(t, cfg) < 1e-12
    assert cfg.max_residual < 1e-12
    for c in np.linspace(-1, s[1], 7)[1:-1]:
        assert t.deploy(float(c)).max_residual > 1e-6
    # sign of the loop mismatch: convex, negative between the two roots
    assert loop_mismatch(t, 0.5 * (s[0] + s[1])) < 0


def test_compatible_states_dps():
    # exact input (SymPy numbers) and the default global precision: nothing may round to 15
    # digits on the way
    import sympy

    t = Tessellation.square(3, 3, sympy.pi / 3, 1, kb=sympy.Rational(2, 5),
                            kd=sympy.Rational(3, 10), dps=30)
    assert mpmath.mp.dps == 15
    s = t.compatible_states(dps=30)
    ref = t.loop(dps=30).compatible_states(dps=30)
    assert len(s) == 2
    assert abs(s[1] - ref[1]) < mpmath.mpf("1e-27")
    assert abs(s[1] - t.compatible_states()[1]) < 1e-14
    cfg = t.deploy(s[1], dps=30)
    assert max(cfg.residuals) < mpmath.mpf("1e-25")
    t4 = Tessellation.square(4, 3, 1, 1, kb=sympy.Rational(2, 5), kd=sympy.Rational(33, 100),
                             dps=30)
    states = t4.compatible_states(dps=30)
    # The 3x3 part around P[2,2] has a second root, but the 4x3 pattern's other hinges do not
    # close there (its states are a subset of each 3x3 part's, main text after Theorem 1):
    # check that directly on the deployed panels instead of trusting the search.
    part = t4.loop(dps=30).compatible_states(dps=30)
    assert len(part) == 2 and [float(x) for x in states] == [-1.0]
    assert max(t4.deploy(part[1], dps=30).residuals) > mpmath.mpf("1e-6")
    assert max(t4.deploy(-1, dps=30).residuals) < mpmath.mpf("1e-25")


@pytest.mark.parametrize("M,N", [(2, 2), (2, 5), (6, 2), (2, 3)])
def test_strips_always_close(M, N):
    t = Tessellation.square(M, N, 1.0, 1, kb=0.35, kd=0.45)
    hi = feasible_interval(t)[1]
    assert hi > -1
    for c in np.linspace(-1, hi, 6):
        cfg = t.deploy(float(c))
        # at the domain end (alpha or gamma = pi) x = cos(alpha) fixes the angle to sqrt(eps)
        assert all_hinge_gaps(t, cfg) < (1e-12 if c < hi else 1e-7)
    with pytest.raises(FloppyTessellationError):
        t.compatible_states()


def test_planar_parallelograms_floppy():
    t = Tessellation.square(5, 5, 1.0, 0, kb=0.4)
    for c in np.linspace(-1, 0.99, 8):
        assert t.deploy(float(c)).max_residual < 1e-12
    with pytest.raises(FloppyTessellationError):
        t.compatible_states()
    with pytest.raises(FloppyLoopError):
        t.loop().compatible_states()


def test_planar_non_parallelogram_one_or_two():
    for kd in (0.3, 0.45, 0.5):
        t = Tessellation.square(3, 3, 1.0, 0, kb=0.4, kd=kd)
        s = t.compatible_states()
        assert 1 <= len(s) <= 2 and s[0] == -1
        assert s == pytest.approx(t.loop().compatible_states(), abs=1e-12)


def test_relation_mismatch_is_loop_for_3x3():
    t = Tessellation.square(3, 3, 0.8, 1, kb=0.42, kd=0.36)
    for c in (-0.9, -0.3, 0.2):
        m = relation_mismatches(t, c)
        assert len(m) == 1
        # both are cos(beta[2,2]) around the loop minus cos(omega): sign and value agree
        assert m[0] == pytest.approx(loop_mismatch(t, c), abs=1e-14)
        # and the Loop of C1: g(x) - x
        assert float(t.loop()(c)) - c == pytest.approx(m[0], abs=1e-13)


def test_deploy_domain():
    t = Tessellation.square(3, 3, 1.0, 1, kb=0.4, kd=0.3)
    hi = feasible_interval(t)[1]
    with pytest.raises(DeploymentDomainError):
        t.deploy(min(1.0, hi + 1e-3))
    with pytest.raises(ValueError):
        t.deploy(1.5)


def test_configuration_json():
    from numeric.exports.export import validate_json

    t = Tessellation.square(4, 3, 1.0, 1, kb=0.4)
    cfg = t.deploy(-0.3)
    doc = validate_json(cfg.to_json())
    assert doc["cos_omega"] == -0.3
    assert doc["residual"] == pytest.approx(cfg.max_residual)
    assert [p["id"] for p in doc["panels"]] == [list(x) for x in t.panel_ids]
    assert np.allclose([p["corners"] for p in doc["panels"]], cfg.corners)
    assert cfg.to_obj().count("\nf ") == 12


def test_configuration_png(tmp_path):
    pytest.importorskip("matplotlib")
    t = Tessellation.square(4, 3, 1.0, 0, kb=0.4, kd=0.45)
    for view in ("3d", "pattern"):
        p = t.deploy(-0.2).plot(str(tmp_path / f"{view}.png"), view=view)
        assert open(p, "rb").read(4) == b"\x89PNG"
    assert open(t.plot(str(tmp_path / "u.png")), "rb").read(4) == b"\x89PNG"


ratio = st.floats(0.3, 0.6)


@settings(max_examples=12, deadline=None)
@given(st.sampled_from([(3, 3), (4, 4), (3, 5)]), st.sampled_from([0.0, 1e-8, 0.5, 1.0, 3.0]),
       st.lists(ratio, min_size=16, max_size=16), st.lists(ratio, min_size=16, max_size=16))
def test_property_one_or_two_states(size, K, kbs, kds):
    M, N = size
    n = (M - 1) * (N - 1)
    kb = np.array(kbs[:n]).reshape(M - 1, N - 1)
    kd = np.array(kds[:n]).reshape(M - 1, N - 1)
    t = Tessellation.square(M, N, 0.8, K, kb=kb, kd=kd)
    if K == 0 and np.array_equal(kb, kd):
        # planar parallelograms (Corollary 2): floppy
        with pytest.raises(FloppyTessellationError):
            t.compatible_states()
        return
    s = t.compatible_states()
    assert 1 <= len(s) <= 2 and s[0] == -1.0
    loop_states = t.loop().compatible_states()
    # the tessellation's states are among those of its 3x3 part around P[2,2] (Theorem 1)
    for x in s:
        assert min(abs(x - y) for y in loop_states) < 1e-9
    if (M, N) == (3, 3):
        assert s == pytest.approx(loop_states, abs=1e-9)
    for x in s:
        assert t.deploy(x).max_residual < 1e-7


@pytest.mark.parametrize("bad, shown", [(None, "got None"), ("abc", "got the text 'abc'")])
def test_non_numbers_give_the_documented_errors(bad, shown):
    """Not a number -> the module's ValueError subclass naming the argument and its range
    (used to be TypeError for None and 'could not convert string to float' for text)."""
    from numeric.patterns.design import DesignError, design
    from numeric.patterns.kinematics import DeploymentDomainError, deploy
    from numeric.patterns.pattern import PatternError, Tessellation
    with pytest.raises(PatternError, match=r"side must be a finite real number in \[1e-50, ") as e1:
        Tessellation.square(3, 3, bad, 1)
    with pytest.raises(PatternError, match=r"K must be a finite real number in \(-inf, inf\)"):
        Tessellation.square(3, 3, 0.3, bad)
    t = Tessellation.square(3, 3, 0.3, 1)
    with pytest.raises(DeploymentDomainError, match=r"cos\(omega\) must be a finite real number "
                                                    r"in \[-1, 1\]") as e2:
        deploy(t, bad)
    with pytest.raises(DesignError, match=r"cos\(omega\*\) must be a finite real number") as e3:
        design(t, bad)
    assert all(shown in str(e.value) for e in (e1, e2, e3))
