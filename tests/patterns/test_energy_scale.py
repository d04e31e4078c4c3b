"""The energy-path solver at scale (issue: energy and deployment at scale).

References: the energies of the solver before factorisation reuse (fresh LU at every Newton
iteration, dense ``eigh`` for the softest mode of a jump), stored in
``data/energy_paths_11ad7a3.json`` with their source; the dense constrained spectrum of
:func:`numeric.patterns.energy._spectrum` (QR basis of the constraint's tangent space and
``eigvalsh``) for the sparse shift-invert :meth:`KKTSolver.soft_modes`.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from numeric.patterns.energy import SpringModel, _spectrum, energy_path
from numeric.patterns.pattern import Tessellation

_DATA = json.loads((Path(__file__).parent / "data" / "energy_paths_11ad7a3.json").read_text())


def _shell(n):
    return Tessellation.square(n, n, math.pi / 3, 1, kb=0.4)


@pytest.mark.parametrize("key", ["5x5", "10x10"])
def test_faster_solver_gives_the_reference_energies(key):
    ref = _DATA["paths"][key]
    n = int(key.split("x")[0])
    assert ref["side"] == "pi/3" and ref["K"] == 1 and ref["kb"] == ref["kd"] == 0.4
    recs = energy_path(_shell(n), ref["cos_omega"], progress=False, configurations=False)
    E = np.array([r.energy for r in recs])
    R = np.array(ref["energy"])
    # relative 1e-12; the zero-energy compact states (E below 1e-12 of the barrier in both:
    # zero to the solver's tolerance) to 1e-12 of the barrier
    zero = R < 1e-12 * R.max()
    assert np.all(np.abs(E - R)[~zero] <= 1e-12 * R[~zero])
    assert np.all(np.abs(E - R)[zero] <= 1e-12 * R.max())
    assert zero.sum() == 2
    # the jumps happen where the reference solver's did (to the resolution of the step
    # halving near a fold), and each is recorded with the record after it
    got = [j["cos_omega"] for r in recs for j in r.extra.get("jumps", [])]
    assert len(got) == len(ref["jumps"])
    assert np.allclose(got, ref["jumps"], atol=1e-4, rtol=0)
    if n == 10:
        jumped = [r for r in recs if "jumps" in r.extra]
        first = jumped[0].extra["jumps"][0]["cos_omega"]
        # up to the fold the path is admissible; every minimum found past it interpenetrates
        assert all(r.overlap == 0.0 for r in recs if r.cos_omega < first)
        assert all(c["overlap"] > 0 for c in jumped[0].extra["jumps"][0]["candidates"])
        for r in jumped:
            for j in r.extra["jumps"]:
                assert j["cos_omega"] < r.cos_omega
                lo, nxt = j["soft_eigenvalues"]
                assert lo < 0.2 * nxt          # at a fold: one mode much softer than the rest
                keys = [(c["overlap"] > 0, c["energy"]) for c in j["candidates"]]
                assert keys[j["chosen"]] == min(keys)


def test_soft_modes_match_the_dense_constrained_spectrum():
    m = SpringModel.from_tessellation(_shell(5))
    tgt = math.pi - math.acos(-0.3)
    *_, (_, Y, lam, info) = list(m.follow([tgt]))
    state = m.kkt(Y, lam, tgt)
    mu, V = m.solver.soft_modes(state, k=3)
    dense = _spectrum(m, tgt, 3, Y, lam, True)
    assert np.allclose(mu, dense, rtol=1e-9, atol=0)
    # eigenvectors: in the constraint's tangent space, and H v = mu v there
    free = state["free"]
    a = state["a"][free]
    H = state["H"].toarray()[np.ix_(free, free)]
    H = 0.5 * (H + H.T)
    Pa = np.eye(len(a)) - np.outer(a, a) / (a @ a)
    for i in range(3):
        v = V[free, i]
        assert abs(a @ v) <= 1e-10 * np.linalg.norm(a) * np.linalg.norm(v)
        assert np.linalg.norm(Pa @ H @ v - mu[i] * v) <= 1e-8 * abs(mu[i]) * np.linalg.norm(v)


def test_chord_newton_reaches_the_same_minimum_as_fresh_factorisations():
    m = SpringModel.from_tessellation(_shell(6))
    m.solver.reuse = True                                # (on by default from 200 unknowns)
    t0, t1 = math.pi - math.acos(-0.5), math.pi - math.acos(-0.45)
    *_, (_, Y, lam, info) = list(m.follow([t0]))
    state = info["state"]
    dts, dls = m.solver.tangent(state)                   # keeps state["lu"]
    Yp = m.solver.retract(Y, state["D"], dts * (t1 - t0))
    a = m.solver.newton(Yp, lam + dls * (t1 - t0), t1, maxit=30, lu=state["lu"])
    m.solver.reuse = False                               # a fresh factorisation every step
    b = m.solver.newton(Yp, lam + dls * (t1 - t0), t1, maxit=30)
    assert a[2]["converged"] and b[2]["converged"]
    assert a[2]["factorizations"] < b[2]["factorizations"]
    assert np.max(np.abs(a[0] - b[0])) < 1e-10
    Ea, Eb = m.energy(a[0]), m.energy(b[0])
    assert abs(Ea - Eb) <= 1e-13 * Eb


def test_hysteresis_of_the_12x12_path():
    from numeric.patterns.energy_hysteresis import hysteresis

    grid = list(np.linspace(-1, -0.2, 41))
    sw = hysteresis(_shell(12), grid)
    c = np.array(sw["cos_omega"])
    up, down = np.array(sw["up"]), np.array(sw["down"])
    # the slow deployment leaves its branch once, near cos = -0.41 (the fold named in the
    # issue that asked for this sweep)
    assert len(sw["jumps_up"]) == 1 and -0.42 < sw["jumps_up"][0] < -0.40
    # the up sweep is the path of energy_path: the same fold as there (independent call)
    ref = [j["cos_omega"] for r in energy_path(_shell(12), grid, progress=False,
                                               configurations=False)
           for j in r.extra.get("jumps", [])]
    assert ref == sw["jumps_up"]
    lo, hi = sw.loop()
    # the down sweep leaves the upper branch well below the fold (measured: -0.719)
    assert lo < -0.6 and hi == sw["jumps_up"][0]
    # below the loop and above it the two sweeps, continued from opposite ends, meet the
    # same states; inside it they are on different branches
    out = (c < lo) | (c > hi)
    assert np.all(np.abs(up - down)[out][1:] <= 1e-10 * up[out][1:])
    inside = (c > lo + 0.01) & (c < hi - 0.01)
    assert np.all(np.abs(up - down)[inside] > 1e-9 * up[inside])
    # the branch jumped to interpenetrates; the lower one does not
    ov_up, ov_down = np.array(sw["overlap_up"]), np.array(sw["overlap_down"])
    assert np.all(ov_up[c < hi] == 0) and np.all(ov_up[c > hi] > 0)
    assert np.all(ov_down[inside] > 0)


def test_hysteresis_rejects_bad_input():
    from numeric.patterns.energy_hysteresis import hysteresis

    with pytest.raises(ValueError, match="cos_omegas"):
        hysteresis(_shell(3), [-1.0])
    with pytest.raises(ValueError):
        hysteresis("a pattern", 4)
