"""Design of compatible patterns (numeric.patterns.design, eq:supp-sp-opt-loop).

The designed pattern is checked independently of the optimiser: its compatible states are
searched afresh, the 3 x 3 case is compared with numeric.slits.loop.Loop, and every hinge of the
deployed panels (3D corners) closes at cos(omega*)."""
import math

import numpy as np
import pytest

from numeric.patterns.design import DesignError
from numeric.patterns.pattern import Tessellation


def all_hinge_gaps(tess, cfg):
    return max(np.linalg.norm(cfg.corners[pa, ca] - cfg.corners[pb, cb])
               for (pa, ca), (pb, cb) in tess.hinges())


def test_fig2c_design_3x3_at_zero():
    # main text Fig. 2(c): start kb = kd = 0.4 (compatible at +-1), design cos(omega*) = 0;
    # the cut ratios change only slightly ("k^b ~ k^d ~ 0.4")
    t = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4)
    res = t.design(0.0)
    d = res.tess
    assert res.constraint_residual < 1e-10
    assert np.max(np.abs(res.kb - 0.4)) < 0.05 and np.max(np.abs(res.kd - 0.4)) < 0.05
    assert np.max(np.abs(res.kb - res.kd)) > 1e-3      # no longer parallelograms
    kb, kd = d.cut_ratios(measured=True)
    assert np.allclose(kb, res.kb, atol=1e-12) and np.allclose(kd, res.kd, atol=1e-12)
    assert d.great_circle_residual() < 1e-14
    s = d.compatible_states()
    assert s == pytest.approx([-1.0, 0.0], abs=1e-9)
    assert d.loop().compatible_states() == pytest.approx(s, abs=1e-9)
    assert all_hinge_gaps(d, d.deploy(0.0)) < 1e-10
    from numeric.patterns.kinematics import feasible_interval

    hi = feasible_interval(d)[1]
    assert hi > 0.01
    assert d.deploy(hi / 2).max_residual > 1e-5        # incompatible beyond omega*
    assert d.deploy(-0.5).max_residual > 1e-5          # and between the two states
    # boundary kept fixed
    B = [d.layout.vid[n] for n in [(p, q, 0) for p in range(4) for q in (0, 3)]]
    assert np.array_equal(d.G[B], t.G[B])


def test_parallelograms_are_compatible_at_pm1_4x4():
    # Corollary 1: equal opposite sides (kb = kd) give the compact states -1 and 1
    t = Tessellation.square(4, 4, math.pi / 3, 1, kb=0.45)
    assert t.compatible_states() == pytest.approx([-1.0, 1.0], abs=1e-12)


def test_design_bad_target():
    t = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4)
    with pytest.raises(DesignError):
        t.design(1.5)
    with pytest.raises(DesignError):
        t.design(-1.0)
    with pytest.raises(DesignError):
        Tessellation.square(2, 4, 1.0, 1, kb=0.4).design(0.0)


@pytest.mark.parametrize("target", [0.0, 1 / math.sqrt(2)])
def test_figS7_design_5x5(target):
    # SM Fig. S7: 5x5, side pi/3, K = 1, designed compatible at cos(omega*) = 0, 1/sqrt(2)
    t = Tessellation.square(5, 5, math.pi / 3, 1, kb=0.4)
    res = t.design(target)
    d = res.tess
    assert res.constraint_residual < 1e-10
    assert np.max(np.abs(res.kb - 0.4)) < 0.06 and np.max(np.abs(res.kd - 0.4)) < 0.06
    s = d.compatible_states()
    assert s == pytest.approx([-1.0, target], abs=1e-9)
    assert all_hinge_gaps(d, d.deploy(target)) < 1e-10


@pytest.mark.slow
def test_slsqp_same_optimum():
    t = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4)
    a = t.design(0.0)
    b = t.design(0.0, method="SLSQP")
    assert a.objective == pytest.approx(b.objective, rel=1e-5)
    assert np.allclose(a.kb, b.kb, atol=1e-4) and np.allclose(a.kd, b.kd, atol=1e-4)


@pytest.mark.parametrize("kw, msg", [({"kbar": float("nan")}, "kbar must be a finite real"),
                                     ({"kbar": "abc"}, "got the text 'abc'"),
                                     ({"kbar": [0.4, 0.4, 0.4]}, r"shape \(M-1, N-1\)"),
                                     ({"kbar": 1.5}, r"kbar must lie in \(0, 1\)"),
                                     ({"maxiter": None}, "maxiter must be an integer from 1 to")])
def test_design_rejects_bad_options(kw, msg):
    # NaN used to run until "left the feasible domain"; text and None gave raw numpy/TypeErrors
    t = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4)
    with pytest.raises(DesignError, match=msg):
        t.design(0.0, **kw)


def test_design_at_the_compact_end_cos_one():
    # cos(omega*) = 1 is the end of the feasible domain (all void angles 0 or pi).  A pattern
    # with kb = kd closes there (Corollary 1, main text): design returns it unchanged.
    t = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4)
    res = t.design(1.0)
    assert res.tess is t and res.objective == 0 and res.success and res.iterations == 0
    assert "already compatible" in res.message
    assert res.constraint_residual < 1e-12
    assert all_hinge_gaps(t, t.deploy(1.0)) < 1e-12          # measured on the 3D corners
    # a pattern that does not reach cos(omega) = 1: compatible at 1 iff kb = kd (Corollary 1,
    # co:sp-para), and minimising (k - kb)^2 + (k - kd)^2 slit by slit gives the mean
    # k = (0.42 + 0.36)/2 = 0.39
    t2 = Tessellation.square(4, 4, 1.0, 0.7, kb=0.42, kd=0.36)
    from numeric.patterns.kinematics import DeploymentDomainError

    with pytest.raises(DeploymentDomainError):
        t2.deploy(1.0)
    res = t2.design(1.0)
    assert np.allclose(res.kb, 0.39, atol=1e-15) and np.allclose(res.kd, 0.39, atol=1e-15)
    assert res.objective == pytest.approx(18 * 0.03 ** 2, rel=1e-12)   # 2 x 9 slits
    assert res.tess.compatible_states() == pytest.approx([-1.0, 1.0], abs=1e-9)
    assert all_hinge_gaps(res.tess, res.tess.deploy(1.0)) < 1e-12
    # a given reference kbar: kb = kd = kbar, objective 0
    res = t2.design("1", kbar=0.45)
    assert np.all(res.kb == 0.45) and np.all(res.kd == 0.45) and res.objective == 0
    assert all_hinge_gaps(res.tess, res.tess.deploy(1.0)) < 1e-12


def test_design_progress_bar(capsys, monkeypatch):
    import numeric.patterns.progress as progress

    monkeypatch.setattr(progress, "DELAY", 0.0)
    t = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4)
    t.design(0.0)
    assert capsys.readouterr().err == ""                        # default: silent
    res = t.design(0.0, progress=True)
    err = capsys.readouterr().err
    assert "design 3x3" in err and "iteration" in err and "step" in err
    assert res.constraint_residual < 1e-10
