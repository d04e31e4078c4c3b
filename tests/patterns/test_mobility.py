"""First-order mobility of rigid panels with revolute or spherical joints (SM Sec. VIII).

Reference: the joint constraints written as *finite* functions of a rotation vector and a
translation per panel (points: ``T_a(h) = T_b(h)``; revolute: the hinge axis turned by both
panels agrees, ``R_a n = R_b n``), differentiated by central differences; its rank gives the
count independently of the twist algebra of :mod:`numeric.patterns.mobility`.
"""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from numeric.patterns.mobility import mobility_of
from numeric.patterns.pattern import Tessellation


def _rot(r):
    th = np.linalg.norm(r)
    if th == 0:
        return np.eye(3)
    k = r / th
    Kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(th) * Kx + (1 - math.cos(th)) * Kx @ Kx


def _reference_dof(corners, hinges, spherical=()):
    C = np.asarray(corners, float)
    P = len(C)
    cent = C.mean(axis=1)

    def F(z):
        out = []
        for i, ((pa, ca), (pb, cb)) in enumerate(hinges):
            h = C[pa, ca]
            Ra, Rb = _rot(z[6 * pa:6 * pa + 3]), _rot(z[6 * pb:6 * pb + 3])
            ta, tb = z[6 * pa + 3:6 * pa + 6], z[6 * pb + 3:6 * pb + 6]
            out.append(Ra @ (h - cent[pa]) + cent[pa] + ta - Rb @ (h - cent[pb]) - cent[pb] - tb)
            if i not in spherical:
                n = h / np.linalg.norm(h)
                out.append(Ra @ n - Rb @ n)
        return np.concatenate(out)

    eps = 1e-6
    z0 = np.zeros(6 * P)
    J = np.column_stack([(F(z0 + eps * e) - F(z0 - eps * e)) / (2 * eps) for e in np.eye(6 * P)])
    sv = np.linalg.svd(J, compute_uv=False)
    rank = int(np.sum(sv > 1e-6 * sv[0]))
    return 6 * P - rank - 6


@pytest.fixture(scope="module")
def designed():
    tess = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4).design(0.0).tess
    return tess, tess.deploy(0.0).corners


def test_two_panels_one_hinge():
    t = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4)
    C = t.corners()[[0, 1]]
    hinge = [((0, 2), (1, 3))]
    assert t.hinges()[2] == ((0, 2), (1, 3))
    assert mobility_of(C, hinge)["dof"] == 1                     # a rotation about the radius
    assert mobility_of(C, hinge, joints=[0])["dof"] == 3         # a ball joint
    assert mobility_of(C, [])["dof"] == 6                        # two free bodies


def test_matches_the_finite_constraint_reference(designed):
    tess, deployed = designed
    H = tess.hinges()
    rng = np.random.default_rng(3)
    cases = [()] + [tuple(sorted(rng.choice(len(H), size=k, replace=False))) for k in
                    (1, 2, 3, 4, 4, 5, 6)]
    for S in cases:
        for corners in (tess.corners(), deployed):
            got = mobility_of(corners, H, joints=S, gap_tol=1e-7)["dof"]
            assert got == _reference_dof(corners, H, set(S)), S


def test_sm_sec_viii_four_spherical_joints_make_the_right_column_floppy(designed):
    tess, deployed = designed
    H = tess.hinges()
    right = {2, 5, 8}                                            # panels (3, 1), (3, 2), (3, 3)
    assert [tess.panel_ids[p] for p in sorted(right)] == [(3, 1), (3, 2), (3, 3)]
    around = [i for i, (a, b) in enumerate(H) if a[0] in right or b[0] in right]
    assert len(around) == 5
    # with revolute hinges the compatible state is rigid (isolated: the bistable shell)
    assert tess.mobility(cos_omega=0.0)["dof"] == 0
    # any four of the five hinges around the right column made spherical: two free motions
    for S in itertools.combinations(around, 4):
        assert tess.mobility(S, cos_omega=0.0)["dof"] == 2 == _reference_dof(deployed, H, set(S))
    assert _reference_dof(deployed, H) == 0


def test_bad_input(designed):
    tess, deployed = designed
    H = tess.hinges()
    for bad, match in (("spherical", "joints must be"), ([99], "hinge index"),
                       ({0: "ball"}, "must be one of"), ([True], "hinge index")):
        with pytest.raises(ValueError, match=match):
            mobility_of(deployed, H, joints=bad, gap_tol=1e-7)
    with pytest.raises(ValueError, match="open by"):
        Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4).mobility(cos_omega=0.0)
    with pytest.raises(ValueError, match="shape"):
        mobility_of(np.zeros((3, 3)), H)
    with pytest.raises(ValueError, match="K must be"):
        mobility_of(deployed, H, K=float("nan"), gap_tol=1e-7)
