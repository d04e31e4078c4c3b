"""Certified compatible states (numeric.slits.certify_states) against the other solvers.

Fig. 2(b) and 2(c) of the main text are reproduced as certificates; every certified ball is
compared with the mpmath Newton solve of rho(t) = 1 (Loop.compatible_states(dps=40)) and the
float64 path, and the convexity-lemma shortcut is compared with the full interval exclusion
(use_lemma=False), which does not use the lemma.
"""
import math

import mpmath
import pytest
from flint import arb, ctx
from hypothesis import given, settings

import tests.strategies as S
from numeric.patterns.errors import FloppyTessellationError
from numeric.patterns.pattern import Tessellation
from numeric.slits.loop import FloppyLoopError, Loop
from numeric.slits.slit import Slit


def _ball(v, rel):
    with mpmath.workdps(60):
        return arb(mpmath.nstr(v, 50), float(rel * max(1, abs(v))))


@pytest.fixture(scope="module")
def fig2b():
    # main text Fig. 2(b): k^b = k^d = 0.4, compatible at both compact states (Corollary 1)
    return Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4)


def test_fig2b_has_exactly_the_two_compact_states(fig2b):
    old = ctx.prec
    states = fig2b.compatible_states(certify=True, digits=30)
    assert ctx.prec == old
    assert len(states) == 2
    assert all(b.is_exact() for b in states)        # both exact points (radius 0)
    assert states[0] == -1 and states[1] == 1
    cert = states.certificate
    assert cert["lemma"] is not None and cert["boxes"] == []
    # the full exclusion (no lemma) proves the same
    full = fig2b.loop().compatible_states(certify=True, use_lemma=False)
    assert [float(b.mid()) for b in full] == [-1.0, 1.0]
    assert full.certificate["lemma"] is None and full.certificate["boxes"]
    # float64 path (independent solver: the relaxed-tessellation residuals)
    assert [round(float(x), 12) for x in fig2b.compatible_states()] == [-1.0, 1.0]


def test_fig2c_designed_state_is_certified(fig2b):
    # main text Fig. 2(c): designed to be compatible at cos(omega*) = 0 (eq:supp-sp-opt-loop)
    tess = fig2b.design(0.0).tess
    states = tess.compatible_states(certify=True, digits=30)
    assert len(states) == 2
    assert states[0].is_exact() and states[0] == -1
    x = states[1]
    assert x.rad() < 1e-25
    assert abs(float(x.mid())) < 1e-12                     # the designed state 0
    # the mpmath Newton solve at 40 digits lies in the ball (up to its own 1e-38)
    mp_state = tess.loop().compatible_states(dps=40)[1]
    assert x.overlaps(_ball(mp_state, 1e-38))
    # the float64 states (loop solver and tessellation residual solver) are within their
    # documented accuracy, ~4e-16 absolute, of the ball (the ball itself is far narrower)
    for fl in (tess.loop().compatible_states()[1], tess.compatible_states()[1]):
        assert abs(float(fl) - float(x.mid())) < 2e-15
    full = tess.loop().compatible_states(certify=True, use_lemma=False)
    assert len(full) == 2 and full[1].overlaps(x)
    assert full.certificate["boxes"] and full.certificate["lemma"] is None


def test_no_second_state_is_proved_by_exclusion():
    """g'(-1) < 1 but g(c_r) < c_r: only -1; the rest of the domain excluded box by box."""
    loop = Loop([(0.3, 0.5, 0.45, 0.35)] * 4, K=1)
    fl = loop.compatible_states()
    states = loop.compatible_states(certify=True)
    assert len(states) == len(fl)
    for b, f in zip(states, fl):
        assert b.overlaps(_ball(f, 1e-13))
    if len(states) == 1:
        assert states.certificate["boxes"]
        assert all(b["by"] != "convexity lemma (at most two roots)"
                   for b in states.certificate["boxes"])


@settings(max_examples=12, deadline=None)
@given(S.loops())
def test_certified_states_agree_with_the_mpmath_solver(case):
    loop = Loop([Slit(*s.args) for s in case.slits])
    if loop.is_floppy:
        with pytest.raises(FloppyLoopError):
            loop.compatible_states(certify=True)
        return
    try:
        mp_states = loop.compatible_states(dps=40)
    except ValueError:
        return
    try:
        states = loop.compatible_states(certify=True, digits=25)
    except ValueError as err:
        # allowed only for a root the solvers put (nearly) at c_r, where g has its branch
        # point and interval Newton has no finite derivative
        _, cr = loop.domain(dps=40)
        assert abs(mp_states[-1] - cr) < 1e-6, (case, err)
        return
    assert len(states) == len(mp_states), (case, states, mp_states)
    for b, m in zip(states, mp_states):
        assert b.overlaps(_ball(m, 1e-20)), (case, b, m)
        assert b.rad() <= 1e-25 * 2
    full = loop.compatible_states(certify=True, digits=25, use_lemma=False)
    assert len(full) == len(states)
    assert all(f.overlaps(b) for f, b in zip(full, states))


def test_certify_errors():
    floppy = Loop([(0.4, 0.3, 0.4, 0.3)] * 4, K=0)
    with pytest.raises(FloppyLoopError):
        floppy.compatible_states(certify=True)
    with pytest.raises(ValueError, match="3 x 3"):
        Tessellation.square(3, 4, math.pi / 3, 1, kb=0.4).compatible_states(certify=True)
    with pytest.raises(FloppyTessellationError):
        Tessellation.square(2, 3, math.pi / 3, 1, kb=0.4).compatible_states(certify=True)
    loop = Loop([(0.34, 0.62, 0.32, 0.64), (0.47, 0.41, 0.4, 0.48), (0.56, 0.59, 0.55, 0.6),
                 (0.42, 0.3, 0.35, 0.37)], K=1)
    for kw in ({"certify": 1}, {"certify": True, "digits": 0}, {"certify": True,
                                                                 "use_lemma": "yes"}):
        with pytest.raises(ValueError):
            loop.compatible_states(**kw)
