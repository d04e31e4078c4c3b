"""Tests of the multispring / single-spring energy along the deployment path (numeric.patterns.energy).

Independent comparisons used here: central finite differences (gradients, Hessians), a
separate loop over the exported JSON panel corners (energy), the SM's eta formula with cross
products (constraint), the rigid-panel kinematics of numeric.patterns.kinematics (the orientation of
the opening), the small-K series eq:es of the single-spring model, and hand-built
rotating-squares patterns (planar: a floppy mechanism, E = 0 on the whole path).
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from numeric.patterns import energy as en


# ----------------------------------------------------------------------------------------
# fixtures
# ----------------------------------------------------------------------------------------

def rotating_squares(n=4, side=1.0, K=0.0):
    """n x n square panels with the SQK hinge topology and k^b = k^d = 1/2.

    Planar (K = 0): the classical rotating-squares mechanism, floppy.  K > 0: its gnomonic
    image on the sphere |y| = 1/sqrt(K) (lines -> great circles, so the slits stay
    geodesic); not a parallelogram pattern, so the energy is positive when deployed.
    """
    h = side / n
    P, idx = [], {}
    for j in range(1, n + 1):
        for i in range(1, n + 1):
            idx[(i, j)] = len(P)
            P.append([(i - 1, j - 1), (i, j - 1), (i, j), (i - 1, j)])

    def corner(i, j, node):
        p = idx[(i, j)]
        return (p, P[p].index(node))

    horizontal = lambda i, j: (i + j) % 2 == 0  # noqa: E731
    hinges = []
    for i in range(n + 1):
        for j in range(n + 1):
            node = (i, j)
            if 0 < i < n and 0 < j < n:
                if horizontal(i, j):
                    hinges.append((corner(i, j + 1, node), corner(i + 1, j + 1, node)))
                    hinges.append((corner(i, j, node), corner(i + 1, j, node)))
                else:
                    hinges.append((corner(i, j, node), corner(i, j + 1, node)))
                    hinges.append((corner(i + 1, j, node), corner(i + 1, j + 1, node)))
            elif j in (0, n) and 0 < i < n:
                if not horizontal(i, 1 if j == 0 else n - 1):
                    jp = 1 if j == 0 else n
                    hinges.append((corner(i, jp, node), corner(i + 1, jp, node)))
            elif i in (0, n) and 0 < j < n:
                if horizontal(1 if i == 0 else n - 1, j):
                    ip = 1 if i == 0 else n
                    hinges.append((corner(ip, j, node), corner(ip, j + 1, node)))
    pts = np.array([[(x * h - side / 2, y * h - side / 2) for (x, y) in c] for c in P])
    if K == 0:
        corners = np.concatenate([pts, np.zeros(pts.shape[:2] + (1,))], axis=2)
    else:
        R = 1 / math.sqrt(K)
        v = np.concatenate([pts, np.full(pts.shape[:2] + (1,), R)], axis=2)
        corners = R * v / np.linalg.norm(v, axis=2)[..., None]
    triple = (corner(2, 2, (1, 2)), corner(2, 3, (2, 2)), corner(3, 2, (3, 2)))
    return corners, hinges, triple


@pytest.fixture(scope="module")
def rs_sphere():
    c, h, t = rotating_squares(4, 1.0, 1.0)
    return en.SpringModel(c, h, t, 1.0)


@pytest.fixture(scope="module")
def rs_plane():
    c, h, t = rotating_squares(4, 1.0, 0.0)
    return en.SpringModel(c, h, t, 0.0)


@pytest.fixture(scope="module")
def tess5():
    pattern = pytest.importorskip("numeric.patterns.pattern")
    return pattern.Tessellation.square(5, 5, math.pi / 3, 1.0, kb=0.4)


@pytest.fixture(scope="module")
def path5(tess5):
    return en.energy_path(tess5, 20)


def _d1(f, h):
    """First derivative at 0 by Richardson-extrapolated central differences (error O(h^4))."""
    c = lambda k: (f(k) - f(-k)) / (2 * k)  # noqa: E731
    return (4 * c(h / 2) - c(h)) / 3


def _d2(f, h):
    """Second derivative at 0, Richardson-extrapolated (error O(h^4))."""
    f0 = f(0.0)
    c = lambda k: (f(k) - 2 * f0 + f(-k)) / k ** 2  # noqa: E731
    return (4 * c(h / 2) - c(h)) / 3


def _random_state(model, seed, amp=0.03):
    rng = np.random.default_rng(seed)
    D = model.chart(model.Y0)
    return model.retract(model.Y0, D, amp * rng.standard_normal(2 * model.V))


# ----------------------------------------------------------------------------------------
# derivatives
# ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("which", ["rs_sphere", "rs_plane"])
def test_euclidean_gradient_and_hessian_vs_finite_differences(which, request):
    m = request.getfixturevalue(which)
    Y = _random_state(m, 1) + 0.01 * np.random.default_rng(2).standard_normal((m.V, 3))
    g = m.energy_grad(Y)
    H = m.energy_hess(Y).toarray()
    rng = np.random.default_rng(3)
    h = 1e-3
    for _ in range(4):
        v = rng.standard_normal(Y.shape)
        v /= np.linalg.norm(v)
        fd = _d1(lambda e: m.energy(Y + e * v), h)
        assert abs(fd - np.sum(g * v)) < 1e-9 * max(1.0, abs(fd))
        fdg = _d1(lambda e: m.energy_grad(Y + e * v), h)
        assert np.max(np.abs(fdg.ravel() - H @ v.ravel())) < 1e-8
    assert np.allclose(H, H.T)


@pytest.mark.parametrize("which", ["rs_sphere", "rs_plane"])
def test_chart_gradient_hessian_of_lagrangian_vs_finite_differences(which, request):
    """The Riemannian (chart) gradient/Hessian, incl. the constraint term and the curvature
    of the retraction, against differences of t -> L(retract(Y, t))."""
    m = request.getfixturevalue(which)
    Y = _random_state(m, 5)
    lam, tgt = 0.37, 0.2
    s = m.kkt(Y, lam, tgt)
    D = s["D"]
    free = s["free"]

    def L(t):
        Z = m.retract(Y, D, t)
        return m.energy(Z) + lam * m.theta(Z)

    rng = np.random.default_rng(7)
    H = s["H"].toarray()
    for _ in range(4):
        v = rng.standard_normal(2 * m.V) * free
        v /= np.linalg.norm(v)
        fd1 = _d1(lambda e: L(e * v), 1e-3)
        assert abs(fd1 - s["g"] @ v) < 1e-9 * max(1.0, abs(fd1))
        fd2 = _d2(lambda e: L(e * v), 1e-2)
        assert abs(fd2 - v @ H @ v) < 1e-6 * max(1.0, abs(fd2))
        a_fd = _d1(lambda e: m.theta(m.retract(Y, D, e * v)), 1e-3)
        assert abs(a_fd - s["a"] @ v) < 1e-9 * max(1.0, abs(a_fd))


def test_theta_is_pi_minus_omega_with_the_sm_eta(rs_sphere, rs_plane):
    for m in (rs_sphere, rs_plane):
        for seed in range(3):
            Y = _random_state(m, seed, amp=0.05)
            assert math.isclose(math.cos(math.pi - m.theta(Y)), m.eta(Y), abs_tol=1e-12)


# ----------------------------------------------------------------------------------------
# the path
# ----------------------------------------------------------------------------------------

def test_energy_recomputed_from_exported_corners(path5):
    for rec in path5[::5]:
        text = rec.configuration.to_json()
        # the deploy schema (numeric.exports.export, shared with Configuration.to_json) plus extensions
        from numeric.exports.export import validate_json

        doc = validate_json(text, extensions=True)
        assert doc["spring_length"] == "chord"
        assert {"K", "M", "N", "side", "cos_omega", "panels", "residual", "energy"} <= set(doc)
        # independent loop: six chord springs per panel, k = 1/l0
        E = 0.0
        for panel in doc["panels"]:
            y = np.array(panel["corners"])
            x = np.array(panel["rest_corners"])
            for a, b in ((0, 1), (1, 2), (2, 3), (3, 0), (0, 2), (1, 3)):
                l0 = np.linalg.norm(x[a] - x[b])
                E += (np.linalg.norm(y[a] - y[b]) - l0) ** 2 / (2 * l0)
        assert math.isclose(E, rec.energy, rel_tol=1e-9, abs_tol=1e-25)
        assert math.isclose(en.energy_from_json(doc), rec.energy, rel_tol=1e-9, abs_tol=1e-25)


def test_zeros_at_the_two_compact_states_and_positive_between(tess5, path5):
    """k^b = k^d (Moebius slits): compatible at cos(omega) = -1 and 1 (Corollary 1)."""
    m = path5[0].configuration.model
    scale = m.energy_scale
    assert path5[0].energy / scale < 1e-20
    assert path5[-1].energy / scale < 1e-20
    for rec in path5[1:-1]:
        assert rec.energy / scale > 1e-9
        assert rec.constraint_residual < 1e-12
        assert rec.stationarity < 1e-10
    # the barrier is in the interior (by the symmetry of Moebius slits at cos(omega) = 0)
    E = [r.energy for r in path5]
    assert 0 < int(np.argmax(E)) < len(E) - 1


def test_orientation_agrees_with_the_rigid_panel_kinematics(tess5):
    m = en.SpringModel.from_tessellation(tess5)
    conf = tess5.deploy(-0.5)
    Y = m.vertices_from_corners(conf.corners)
    assert math.isclose(m.theta(Y), math.pi - math.acos(-0.5), abs_tol=1e-9)


def test_planar_parallelogram_shell_is_floppy():
    pattern = pytest.importorskip("numeric.patterns.pattern")
    tess = pattern.Tessellation.square(5, 5, math.pi / 3, 0.0, kb=0.4)
    recs = en.energy_path(tess, 10)
    scale = recs[0].configuration.model.energy_scale
    for r in recs:
        assert r.energy / scale < 1e-20
    spec = en.hessian_spectrum(tess, 0.0, k=3)
    assert abs(spec[0]) < 1e-9 and spec[1] > 1e-3          # exactly one zero mode: the path
    assert en.hessian_spectrum(tess, 0.0, k=1, constrained=True)[0] > 1e-3


def test_rotating_squares_plane_floppy_sphere_not(rs_plane, rs_sphere):
    rp = en.energy_path(rs_plane, 8)
    assert max(r.energy for r in rp) / rs_plane.energy_scale < 1e-20
    rsph = en.energy_path(rs_sphere, 8)
    assert all(r.energy > 1e-10 for r in rsph[1:])


def test_isolated_designed_state_has_no_zero_mode():
    pattern = pytest.importorskip("numeric.patterns.pattern")
    tess = pattern.Tessellation.square(3, 3, 1.0, 1.0, kb=0.4).design(0.0).tess
    recs = en.energy_path(tess, [-0.5, 0.0])
    assert recs[-1].energy / recs[-1].configuration.model.energy_scale < 1e-20
    spec = en.hessian_spectrum(tess, 0.0, k=2)
    assert spec[0] > 1e-5                                   # isolated: only the gauge (removed)


def test_mpmath_polish(rs_sphere):
    recs = en.energy_path(rs_sphere, [-0.5, 0.25], dps=30, polish=[1])
    r = recs[1]
    import mpmath

    assert isinstance(r.energy, mpmath.mpf)
    assert r.stationarity < mpmath.mpf(10) ** -28
    assert r.constraint_residual < mpmath.mpf(10) ** -28
    f = en.energy_path(rs_sphere, [-0.5, 0.25])[1]
    assert abs(float(r.energy) - f.energy) < 1e-12 * f.energy
    doc = json.loads(r.configuration.to_json())
    assert isinstance(doc["panels"][0]["corners_mp"][0][0], str)
    with mpmath.workdps(40):
        assert abs(mpmath.mpf(doc["energy_mp"]) / r.energy - 1) < mpmath.mpf(10) ** -29
        # the SM's eta (cross products on the sphere) at the polished corners
        m = rs_sphere
        v1, v2, v3 = (mpmath.matrix(r.configuration.Ymp[v]) for v in (m.f2, m.x1, m.f1))

        def cross(u, v):
            return mpmath.matrix([u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                                  u[0] * v[1] - u[1] * v[0]])
        a, b = cross(v1, v2), cross(v3, v2)
        eta = sum(a[i] * b[i] for i in range(3)) / (mpmath.norm(a) * mpmath.norm(b))
        assert abs(eta - mpmath.mpf(1) / 4) < mpmath.mpf(10) ** -27


def test_single_spring_model_vs_small_k_series():
    """eq:es: E_S/(k_S b_1^2) = (1/8)(sum a_i b_i)^2 K^2 sin^4(beta_1) + O(L^6 K^3): the
    relative error of the leading term must fall like K."""
    pattern = pytest.importorskip("numeric.patterns.pattern")
    errs = []
    for K in (0.02, 0.002):
        tess = pattern.Tessellation.square(3, 3, 1.0, K, kb=0.4)
        sl = tess.slits()
        S = sum(float(s.a) * float(s.b) for s in sl)
        b1 = float(sl[0].b)
        recs = en.energy_path(tess, [-0.5, 0.0, 0.5], model="single-spring")
        rel = []
        for r in recs:
            lead = b1 ** 2 * S ** 2 * K ** 2 * (1 - r.cos_omega ** 2) ** 2 / 8
            rel.append(abs(r.energy / lead - 1))
        errs.append(max(rel))
    assert errs[0] < 0.01
    assert 5 < errs[0] / errs[1] < 20                     # ~ 10 = ratio of the two K


def test_bad_input(rs_sphere):
    with pytest.raises(ValueError):
        en.energy_path(rs_sphere, [0.5, 0.0])
    with pytest.raises(ValueError):
        en.energy_path(rs_sphere, [1.5])
    with pytest.raises(ValueError):
        en.energy_path(rs_sphere, [0.0], model="nonsense")
    c, h, t = rotating_squares(3, 1.0, 1.0)
    with pytest.raises(ValueError):
        en.SpringModel(c, h, t, -1.0)
    with pytest.raises(ValueError):
        en.SpringModel(c[:, :3], h, t, 1.0)
    with pytest.raises(ValueError):
        en.SpringModel(c, h, t, 0.5)            # corners not on the sphere of radius 1/sqrt(K)


def test_cli_writes_files(tmp_path, capsys):
    pytest.importorskip("numeric.patterns.pattern")
    from numeric.tools.energy_cli import main

    out = tmp_path / "e"
    code = main(["--M", "3", "--N", "3", "--side", "pi/3", "--K", "1,0", "--kb", "0.4",
                 "--steps", "4", "--csv", f"{out}.csv", "--json", f"{out}.json",
                 "--png", f"{out}.png", "--no-progress"])
    assert code == 0
    text = capsys.readouterr().out
    assert "barrier" in text
    rows = (tmp_path / "e.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 5
    doc = json.loads((tmp_path / "e.json").read_text())
    assert len(doc["curves"]) == 2
    assert (tmp_path / "e.png").stat().st_size > 1000
    assert _exit_code(main, ["--K", "__import__('os')", "--no-progress"]) == 2


def test_barrier_scales_like_k_squared_for_small_k():
    """Fig. 3 / eq:es: at fixed panel size the barrier E(cos(omega) = 0) ~ K^2 as K -> 0
    (the symmetric Moebius pattern has its barrier at cos(omega) = 0).  The local exponent
    between K = 0.05 and 0.1 must be 2 up to the O(K) correction."""
    pattern = pytest.importorskip("numeric.patterns.pattern")
    E = {}
    for K in (0.05, 0.1):
        tess = pattern.Tessellation.square(5, 5, math.pi / 3, K, kb=0.4)
        E[K] = en.energy_path(tess, [-0.5, 0.0], configurations=False)[-1].energy
    p = math.log(E[0.1] / E[0.05]) / math.log(2)
    assert 1.95 < p < 2.15, p


@pytest.mark.slow
def test_fig_s7_designed_patterns_two_zeros_and_barrier_order():
    """Fig. S7: 5 x 5, K = 1, side pi/3, designed compatible at cos(omega*) = 0, 1/sqrt(2)
    (and 1 for k^b = k^d): two zeros each; the barrier is lower when the states are closer."""
    pattern = pytest.importorskip("numeric.patterns.pattern")
    base = pattern.Tessellation.square(5, 5, math.pi / 3, 1.0, kb=0.4)
    barriers = []
    for cs in (0.0, 1 / math.sqrt(2), 1.0):
        tess = base if cs == 1.0 else base.design(cs).tess
        grid = sorted(set(np.linspace(-1, 1, 21).tolist() + [cs]))
        recs = en.energy_path(tess, grid, configurations=False)
        scale = en.SpringModel.from_tessellation(tess).energy_scale
        zero = [r for r in recs if abs(r.cos_omega - cs) < 1e-12][0]
        assert recs[0].energy / scale < 1e-20 and zero.energy / scale < 1e-20
        barriers.append(max(r.energy for r in recs if r.cos_omega <= cs))
    assert barriers[0] < barriers[1] < barriers[2]


@pytest.mark.slow
def test_12x12_path_reaches_the_second_compact_state():
    """Large shell: the followed branch loses stability on the way (model.jumps) and the
    solver continues on the neighbouring minimum; the path still ends at E = 0."""
    pattern = pytest.importorskip("numeric.patterns.pattern")
    tess = pattern.Tessellation.square(12, 12, math.pi / 3, 1.0, kb=0.4)
    m = en.SpringModel.from_tessellation(tess)
    recs = en.energy_path(m, 50, configurations=False)
    assert recs[-1].energy / m.energy_scale < 1e-20
    assert all(r.stationarity < 1e-10 and r.constraint_residual < 1e-12 for r in recs)


def test_small_curvature_is_stable_and_continuous():
    """K -> 0 (sphere radius up to 1/sqrt(1e-4) = 100 panel-sizes): E(cos(omega) = 0)/K^2
    tends to a finite limit (barrier ~ K^2, Fig. 3) without round-off blow-up, and K = 0
    gives E = 0; the O(K) correction makes the two ratios agree to ~K."""
    pattern = pytest.importorskip("numeric.patterns.pattern")
    ratio = {}
    for K in (1e-4, 2e-4):
        tess = pattern.Tessellation.square(5, 5, math.pi / 3, K, kb=0.4)
        rec = en.energy_path(tess, [-0.5, 0.0], configurations=False)[-1]
        assert rec.stationarity < 1e-10
        ratio[K] = rec.energy / K ** 2
    assert abs(ratio[2e-4] / ratio[1e-4] - 1) < 1e-3


from hypothesis import given, settings, strategies as st  # noqa: E402


@settings(max_examples=12, deadline=None)
@given(K=st.one_of(st.just(0.0), st.just(1e-8), st.floats(1e-6, 4.0)),
       seed=st.integers(0, 10 ** 6))
def test_theta_gradient_and_eta_at_any_curvature(K, seed):
    """theta (signed, atan2 of the q = (n, v1, v3) form) against the SM's eta and its chart
    gradient against differences, down to K = 1e-8 (sphere radius 1e4) and K = 0."""
    c, h, t = rotating_squares(4, 1.0, K)
    m = en.SpringModel(c, h, t, K)
    Y = _random_state(m, seed, amp=0.05)
    assert math.isclose(math.cos(math.pi - m.theta(Y)), m.eta(Y), abs_tol=1e-9)
    s = m.kkt(Y, 0.0, 0.1)
    v = np.random.default_rng(seed).standard_normal(2 * m.V) * s["free"]
    v /= np.linalg.norm(v)
    fd = _d1(lambda e: m.theta(m.retract(Y, s["D"], e * v)), 1e-3)
    assert abs(fd - s["a"] @ v) < 1e-8 * max(1.0, abs(fd))


def test_progress_bar_counts_states_with_eta(rs_plane, monkeypatch):
    """progress=True (default) makes one tqdm bar on stderr with delay=1 s (tqdm prints
    nothing for shorter paths), total = the number of requested states, a format with the
    estimated time remaining, advanced to the total and closed; a fake tqdm module records
    the calls (tqdm itself may not be installed where the tests run).  A callable receives
    cos(omega) after every continuation step, ending at the last state; False is quiet."""
    import sys
    import types

    made = []

    class FakeBar:
        def __init__(self, **kw):
            self.kw, self.n, self.closed, self.steps = kw, 0.0, False, []
            made.append(self)

        def update(self, x):
            assert x >= 0                                     # never moves backwards
            self.n += x
            self.steps.append(self.n)

        def set_postfix_str(self, *a, **k):
            pass

        def close(self):
            self.closed = True

    monkeypatch.setitem(sys.modules, "tqdm", types.SimpleNamespace(tqdm=FakeBar))
    en.energy_path(rs_plane, 4, configurations=False)
    assert len(made) == 1 and made[0].kw["delay"] == 1.0 and made[0].closed
    bar = made[0]
    assert bar.kw["total"] == 5 and bar.kw["file"] is sys.stderr  # 4 steps = 5 states
    assert "{remaining}" in bar.kw["bar_format"]                  # the ETA
    assert math.isclose(bar.n, 5.0, abs_tol=1e-12)
    # advanced inside the gaps too (continuation steps), not only once per state
    assert len(bar.steps) > 5
    calls = []
    en.energy_path(rs_plane, 4, configurations=False, progress=calls.append)
    assert len(made) == 1 and calls and math.isclose(calls[-1], 1.0, abs_tol=1e-12)
    assert calls == sorted(calls)
    en.energy_path(rs_plane, 2, configurations=False, progress=False)
    assert len(made) == 1


def _exit_code(main, argv):
    """The CLI's exit status, whether main returns it or raises SystemExit (argparse)."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


def test_bad_input_messages(rs_sphere, capsys):
    for bad in (float("nan"), 1.5):
        with pytest.raises(ValueError, match=r"\[-1, 1\]"):
            en.hessian_spectrum(rs_sphere, bad)
    with pytest.raises(ValueError, match="progress"):
        en.energy_path(rs_sphere, 2, progress="yes")
    from numeric.tools.energy_cli import main

    assert _exit_code(main, ["--M", "3", "--N", "3", "--design", "1.5", "--no-progress"]) == 2
    assert "(-1, 1]" in capsys.readouterr().err
