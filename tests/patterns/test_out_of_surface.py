"""Zero-energy paths with spherical joints (SM Sec. VIII, out-of-surface motion).

Reference: every configuration of a path is checked from its corners alone, with none of the
solver's quantities: the panels are rigid (the six corner distances of each panel equal the
undeployed ones), the two corners of every hinge coincide, and at a revolute hinge the two
panels turn the hinge's undeployed radial direction alike (each panel's rotation is rebuilt
from a frame of three of its corners).  The pattern is the 3 x 3 designed compatible at
cos(omega*) = 0 of tests/patterns/test_mobility.py.  Hinges (``tess.hinges()``) around the
right column (panels (3, 1), (3, 2), (3, 3)): 0 = P21-P31, 4 = P31-P32, 8 = P22-P32,
9 = P23-P33, 10 = P32-P33.
"""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from numeric.patterns.pattern import Tessellation
from tests.patterns.test_mobility import _reference_dof

RIGHT = (0, 4, 8, 9, 10)


@pytest.fixture(scope="module")
def tess():
    return Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4).design(0.0).tess


def _frame(c):
    e1 = c[1] - c[0]
    e1 = e1 / np.linalg.norm(e1)
    e2 = c[3] - c[0] - np.dot(c[3] - c[0], e1) * e1
    e2 = e2 / np.linalg.norm(e2)
    return np.column_stack([e1, e2, np.cross(e1, e2)])


def _check_closed(tess, corners, spherical, tol=1e-10):
    """Assert that ``corners`` (P, 4, 3) is a closed configuration of rigid panels."""
    rest = tess.corners()
    for p in range(len(rest)):
        for i, j in itertools.combinations(range(4), 2):
            assert abs(np.linalg.norm(corners[p, i] - corners[p, j])
                       - np.linalg.norm(rest[p, i] - rest[p, j])) < tol
    rot = [_frame(corners[p]) @ _frame(rest[p]).T for p in range(len(rest))]
    for idx, ((a, ca), (b, cb)) in enumerate(tess.hinges()):
        assert np.linalg.norm(corners[a, ca] - corners[b, cb]) < tol, idx
        if idx not in spherical:
            n = rest[a, ca] / np.linalg.norm(rest[a, ca])
            assert np.linalg.norm(rot[a] @ n - rot[b] @ n) < 1e-9, idx


def _on_revolute_chain(tess, spherical):
    """Panels joined to P[1,1] by revolute hinges only (breadth-first)."""
    seen, todo = {0}, [0]
    while todo:
        p = todo.pop()
        for idx, ((a, _), (b, _)) in enumerate(tess.hinges()):
            if idx in spherical or p not in (a, b):
                continue
            q = b if a == p else a
            if q not in seen:
                seen.add(q)
                todo.append(q)
    return seen


def test_sm_right_column_set_gives_a_closed_path(tess):
    S = (0, 4, 8, 10)                        # four of the five hinges around the right column
    path = tess.zero_energy_path(S, steps=24)
    assert path.exists, path.reason
    assert path.spherical == S and path.cos_omegas[0] == -1.0
    assert abs(path.cos_omegas[-1]) < 1e-12          # the designed state, cos(omega*) = 0
    for corners in path.corners:
        _check_closed(tess, corners, S)
    # the ends are the relaxed deployments, whose gaps vanish there (eq:supp-sp-comp)
    assert np.abs(path.corners[0] - tess.deploy(-1.0).corners).max() < 1e-9
    assert np.abs(path.corners[-1] - tess.deploy(0.0).corners).max() < 1e-9
    # out-of-surface distance recomputed from the corners: | |y| - 1/sqrt(K) |, K = 1
    dist = np.abs(np.linalg.norm(path.corners, axis=3) - 1.0).max(axis=2)
    assert np.allclose(dist, path.out_of_surface, atol=1e-12)
    # panels behind revolute hinges only stay on the sphere (their axes pass through the
    # centre); the others must leave it somewhere, since on the sphere the two compatible
    # states are isolated (Theorem 1)
    chain = _on_revolute_chain(tess, S)
    assert chain == {0, 1, 3, 4, 6, 7, 8}
    assert dist[:, sorted(chain)].max() < 1e-9
    assert dist[:, [2, 5]].max() > 1e-3
    # negative controls of the reference: the relaxed deployment has a gap, a bent panel
    with pytest.raises(AssertionError):
        _check_closed(tess, tess.deploy(-0.5).corners, S)
    bent = path.corners[5].copy()
    bent[2, 1] += 1e-6
    with pytest.raises(AssertionError):
        _check_closed(tess, bent, S)


def test_revolute_hinges_give_no_path(tess):
    # Theorem 1: on the sphere only the two compatible states close; the nearest closed
    # configuration stays behind at the undeployed state
    path = tess.zero_energy_path(None, steps=8)
    assert not path.exists
    assert "do not reach the compatible state" in path.reason
    assert path.max_out_of_surface < 1e-9


def test_right_column_set_rigid_up_to_spins_gives_no_path(tess):
    # hinges 0, 4, 9, 10 spherical: the two free motions at cos(omega*) are the spins of
    # P31 and P33 about the line through their two ball joints (finite-constraint reference:
    # 2 freedoms, both spins), so the compatible state is rigid up to spins and isolated
    S = (0, 4, 9, 10)
    assert _reference_dof(tess.deploy(0.0).corners, tess.hinges(), set(S)) == 2
    path = tess.zero_energy_path(S, steps=8)
    assert not path.exists
    for corners in path.corners:
        _check_closed(tess, corners, S)


def test_no_set_below_four_is_mobile(tess):
    # the search's pruning, cross-checked on a sample with the finite-constraint reference
    # (freedoms less one per panel held by exactly two spherical joints)
    res = tess.spherical_joints_for_transition(max_size=3)
    assert res.sets == [] and res.lower_bound == 4 and res.upper_bound is None
    assert [r["mobile"] for r in res.sizes] == [0, 0, 0, 0]
    H = tess.hinges()
    incident = [[i for i, (a, b) in enumerate(H) if p in (a[0], b[0])] for p in range(9)]
    rng = np.random.default_rng(7)
    corners = tess.deploy(0.0).corners
    for k in (2, 3):
        for S in {tuple(sorted(rng.choice(12, size=k, replace=False))) for _ in range(6)}:
            spins = sum(len(inc) == 2 and set(inc) <= set(S) for inc in incident)
            assert _reference_dof(corners, H, set(S)) - spins == 0, S


@pytest.mark.slow
def test_exact_search_3x3(tess):
    res = tess.spherical_joints_for_transition()
    assert res.exact and res.size == 4 and res.lower_bound == res.upper_bound == 4
    assert res.count == len(res.sets) == 12 and res.sizes[4]["mobile"] == 16
    right = {S for S in itertools.combinations(RIGHT, 4)}
    assert right & set(res.sets) == {(0, 4, 8, 10), (0, 8, 9, 10), (4, 8, 9, 10)}
    assert "fold" in res.failed[(0, 4, 8, 9)]
    assert (0, 4, 9, 10) not in res.failed              # pruned: rigid up to spins
    for S in res.sets:
        for corners in res.paths[S].corners[::6]:
            _check_closed(tess, corners, S)


@pytest.mark.slow
def test_greedy_search_bounds(tess):
    res = tess.spherical_joints_for_transition(exact=False, max_size=3)
    assert not res.exact and res.lower_bound == 4
    assert res.upper_bound is not None and res.upper_bound >= 4
    (S,) = res.sets
    for corners in res.paths[S].corners:
        _check_closed(tess, corners, S)


def test_bad_input(tess):
    for kw, match in ((dict(joints="spherical"), "joints must be"),
                      (dict(joints=[99]), "hinge index"),
                      (dict(steps=4), "steps must be"),
                      (dict(steps=2.5), "steps must be"),
                      (dict(tol=float("nan")), "tol must be"),
                      (dict(tol=0.5), "tol must be"),
                      (dict(cos_omega_star=-0.5), "cos_omega_star must be a compatible"),
                      (dict(cos_omega_star=-1.0), "cos_omega_star must be"),
                      (dict(cos_omega_star="x"), "cos_omega_star"),
                      (dict(progress="yes"), "progress must be")):
        with pytest.raises(ValueError, match=match):
            tess.zero_energy_path(**kw)
    for kw, match in ((dict(max_size=-1), "max_size must be"),
                      (dict(exact="yes"), "exact must be"),
                      (dict(max_paths=0), "max_paths must be")):
        with pytest.raises(ValueError, match=match):
            tess.spherical_joints_for_transition(**kw)
    with pytest.raises(ValueError, match="tess must be"):
        from numeric.patterns.out_of_surface import zero_energy_path
        zero_energy_path(object())
