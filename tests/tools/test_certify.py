"""The ball-arithmetic convexity certificate: generator (numeric.tools.certify) and the separate
checker (proofs.certificate).

The checker must accept what the generator produces and reject every kind of damage: a box
removed or shrunk (a gap), a verdict that does not hold (an excluded or boundary box called
positive, a box with points L < F called positive, an exclusion by a margin the certificate does
not state) and malformed files.  The transcription of eq:supp-sp-tfi in both modules is
compared with two independent evaluations: the package's symbolic t^f (sqk_symbolic, SymPy
evalf at 30 digits) and the slit measured on 3D vectors (numeric.slits.reference), through
the identities printed after eq:supp-sp-tfi and eq:supp-sp-ddgp.
"""
import ast
import copy
import json
import math
import random
from fractions import Fraction
from pathlib import Path

import flint
import mpmath
import pytest
from flint import arb

from numeric.tools import certify as C
from proofs import certificate as P

ROOT = Path(__file__).resolve().parents[2]
#: a small box (a few hundred boxes): convex voids, a part of the boundary G = 0 and
#: non-convex points (th1 - th2 small at large L)
SMALL = {"F": (0.3, 0.4), "L": (0.8, 1.0), "th1": (1.4, 1.8), "th2": (-2.0, -1.4)}


@pytest.fixture(scope="module")
def cert():
    doc = C.certify_convexity(SMALL)
    return json.loads(json.dumps(doc))       # exactly what a file holds


def _first(doc, verdict, reason=""):
    return next(i for i, b in enumerate(doc["boxes"])
                if b["verdict"] == verdict and b["reason"].startswith(reason))


# ---------------------------------------------------------------- acceptance

def test_generated_certificate_is_accepted(cert):
    st = cert["stats"]
    assert st["counts"]["unresolved"] == 0
    # the small box shows every verdict of a convex / non-convex domain
    assert st["counts"]["positive"] > 0 and st["counts"]["excluded"] > 0
    assert st["counts"]["boundary"] > 0
    ok, msg = P.check(cert)
    assert ok, msg
    assert f"{st['boxes']} boxes" in msg


def test_float_endpoints_round_trip(cert, tmp_path):
    path = tmp_path / "c.json"
    path.write_text(json.dumps(cert))
    again = json.loads(path.read_text())
    assert again["boxes"] == cert["boxes"]
    assert P.main(["check", str(path)]) == 0


def test_precision_is_restored(cert):
    before = flint.ctx.prec
    C.certify_convexity(SMALL, max_depth=2)
    P.check(cert)
    assert flint.ctx.prec == before


# ---------------------------------------------------------------- rejection

def test_removed_box_is_a_gap(cert):
    bad = copy.deepcopy(cert)
    del bad["boxes"][len(bad["boxes"]) // 2]
    ok, msg = P.check(bad)
    assert not ok and "gap" in msg


def test_shrunk_box_opens_a_gap(cert):
    bad = copy.deepcopy(cert)
    b = bad["boxes"][3]
    b["th1"][1] = b["th1"][0] + (b["th1"][1] - b["th1"][0]) / 2
    ok, msg = P.check(bad)
    assert not ok and "gap" in msg and "box 3" in msg


def test_overlapping_box_is_rejected(cert):
    bad = copy.deepcopy(cert)
    b = bad["boxes"][5]
    b["F"][1] = b["F"][1] + (b["F"][1] - b["F"][0]) / 4   # grows into its neighbour
    b["F"][1] = min(b["F"][1], cert["domain"]["F"][1])
    if b["F"] == cert["boxes"][5]["F"]:                   # at the domain's face: grow down
        b["F"][0] = b["F"][0] - (b["F"][1] - b["F"][0]) / 4
    ok, msg = P.check(bad)
    assert not ok and ("overlap" in msg or "not inside" in msg)


@pytest.mark.parametrize("verdict", ["excluded", "boundary"])
def test_relabelled_box_is_rejected(cert, verdict):
    bad = copy.deepcopy(cert)
    i = _first(bad, verdict)
    bad["boxes"][i]["verdict"] = "positive"
    ok, msg = P.check(bad)
    # an excluded box has non-convex points (D < 0 there), a boundary box too
    assert not ok and f"box {i} " in msg and "not > 0" in msg


def test_positive_box_relabelled_excluded_is_rejected(cert):
    bad = copy.deepcopy(cert)
    i = _first(bad, "positive")
    bad["boxes"][i]["verdict"] = "excluded"
    ok, msg = P.check(bad)
    assert not ok and f"box {i} " in msg and "G <= 0" in msg


def test_unknown_verdict_is_rejected(cert):
    bad = copy.deepcopy(cert)
    bad["boxes"][0]["verdict"] = "unresolved"
    ok, msg = P.check(bad)
    assert not ok and "unknown verdict" in msg


def _with_low_L_box(cert, verdict, margin):
    """The certificate's domain extended down to L = 0.2 (points with L < F), the new slab
    F x [0.2, 0.8] x th1 x th2 given as one box with ``verdict``."""
    doc = copy.deepcopy(cert)
    lo = 0.2
    doc["domain"]["L"][0] = lo
    slab = {n: list(cert["domain"][n]) for n in C.NAMES}
    slab["L"] = [lo, cert["domain"]["L"][0]]
    slab.update(verdict=verdict, reason="test")
    doc["boxes"].append(slab)
    doc["margin"] = margin
    return doc, len(doc["boxes"]) - 1


#: a box reaching below the slit line: with margin 0 its domain points have L > F, but the
#: checker's L-range [F_lo + margin, L_hi] = [0.3, 0.5] meets F = 0.5 > L = 0.3, where N < 0
BELOW = {"F": [0.3, 0.5], "L": [0.1, 0.5], "th1": [1.5, 1.6], "th2": [-0.4, -0.3]}


def test_points_with_L_below_F_are_not_positive():
    # at F = 0.5 > L = 0.3, th1 = 1.5, th2 = -0.3: t1 < 0 (its second term sin^2F (s1^2 -
    # s2^2)^2 dominates) and N = t1 cos^2 L + t2 sin^2 L < 0 (a point ball, certified), although
    # 4 s1^2 s2^2 Q > 0: the lower bound N >= 4 s1^2 s2^2 Q holds only where L >= F
    pt = {"F": (0.5, 0.5), "L": (0.3, 0.3), "th1": (1.5, 1.5), "th2": (-0.3, -0.3)}
    e = C.evaluate_box(pt)
    assert e["N_lo"] < 0 and e["Nb_lo"] > 0
    # with margin 0 the box's domain points have L >= F; at F = 0.3, L = 0.5 (a domain point)
    # D = sin^2F m^2 cos^2L - cos^2F S12^2 sin^2L < 0 (float estimate: 0.087 * 1.9 * 0.77 -
    # 0.91 * 0.94 * 0.23 < 0), so the positive verdict is rejected
    doc = {"domain": BELOW, "margin": 0.0,
           "boxes": [dict(BELOW, verdict="positive", reason="test")]}
    ok, msg = P.check(doc)
    assert not ok and "box 0 " in msg and "not > 0" in msg
    # with margin 0.2 >= L_hi - F_lo the box has no point of the domain: excluded
    doc["margin"], doc["boxes"][0]["verdict"] = 0.2, "excluded"
    assert P.check(doc)[0]


def test_thin_slit_exclusion_needs_the_stated_margin(cert):
    # on the slab L_hi - F_lo = 0.8 - 0.3 (binary floats: 0.5000000000000001): excluded as a
    # thin slit with margin 0.51, not with margin 0.5 (the exact rational comparison)
    assert Fraction(0.8) - Fraction(0.3) > Fraction(0.5)
    doc, i = _with_low_L_box(cert, "excluded", 0.51)
    ok, msg = P.check(doc)
    assert ok, msg
    doc["margin"] = 0.5
    ok, msg = P.check(doc)
    assert not ok and f"box {i} " in msg


def test_domain_outside_the_lemma_is_rejected(cert):
    bad = copy.deepcopy(cert)
    bad["domain"]["L"][1] = 1.6          # > pi/2
    ok, msg = P.check(bad)
    assert not ok and "domain L" in msg


@pytest.mark.parametrize("damage", [
    lambda d: d.pop("boxes"),
    lambda d: d.pop("margin"),
    lambda d: d["boxes"][0].__setitem__("F", "0.3:0.4"),
    lambda d: d["boxes"][0].__setitem__("L", [0.8, 0.7]),
    lambda d: d["boxes"][0]["th1"].__setitem__(0, True),
    lambda d: d["domain"].pop("th2"),
    lambda d: d.__setitem__("boxes", []),
    lambda d: d["boxes"][1]["F"].__setitem__(1, 10 ** 400),
    lambda d: d["boxes"][1]["F"].__setitem__(1, math.inf),
    lambda d: d.__setitem__("margin", -0.5),
    lambda d: d["boxes"].__setitem__(2, "box"),
])
def test_malformed_certificate(cert, damage):
    bad = copy.deepcopy(cert)
    damage(bad)
    ok, msg = P.check(bad)
    assert not ok and msg.startswith("malformed")


def test_malformed_files(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    assert P.main(["check", str(bad)]) == 2
    nan = tmp_path / "nan.json"
    nan.write_text('{"domain": {"F": [NaN, 1]}, "boxes": [], "margin": 0}')
    assert P.main(["check", str(nan)]) == 2
    assert P.main(["check", str(tmp_path / "missing.json")]) == 2
    assert P.main(["verify"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 4


def test_failed_box_is_one_line_on_stderr(cert, tmp_path, capsys):
    bad = copy.deepcopy(cert)
    i = _first(bad, "excluded")
    bad["boxes"][i]["verdict"] = "positive"
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    assert P.main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"box {i} " in err


# ---------------------------------------------------------------- independence

def test_checker_imports_only_stdlib_and_flint():
    tree = ast.parse((ROOT / "proofs" / "certificate.py").read_text())
    mods = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            mods |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, "relative import in the checker"
            mods.add(node.module.split(".")[0])
    assert mods <= {"__future__", "json", "math", "sys", "fractions", "flint"}, mods


def test_running_the_checker_loads_no_package_code():
    # a fresh interpreter: importing proofs.certificate (and its package) loads neither the
    # numeric layers, nor sqk_symbolic, nor SymPy
    import subprocess
    import sys

    code = ("import sys, proofs.certificate; print(sorted(m for m in sys.modules if "
            "m.split('.')[0] in ('numeric', 'sqk_symbolic', 'sympy')))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0 and out.stdout.strip() == "[]", out.stderr


def _random_convex_points(n, seed):
    """Points (F, L, th1, th2) of convex voids (G > 0, float arithmetic for the choice only)."""
    rng = random.Random(seed)
    out = []
    while len(out) < n:
        F = rng.uniform(0.05, 1.2)
        L = rng.uniform(F + 0.02, math.pi / 2 - 0.02)
        a, b = rng.uniform(0.05, math.pi - 0.05), rng.uniform(-math.pi + 0.05, -0.05)
        k = [math.sqrt(math.cos(t) ** 2 + math.sin(t) ** 2 / math.cos(F) ** 2) for t in (a, b)]
        m = k[1] * math.sin(a) - k[0] * math.sin(b)
        if math.tan(F) * math.cos(L) * m - math.sin(L) * abs(math.sin(a - b)) > 1e-3:
            out.append((F, L, a, b))
    return out


def _ours(F, L, a, b):
    """N, D of the generator and of the checker at a point (balls)."""
    pt = {"F": (F, F), "L": (L, L), "th1": (a, a), "th2": (b, b)}
    e = C.evaluate_box(pt)
    with P._Prec(64):
        box = P._Box(pt)
        return (e["N_lo"], e["D_lo"]), (box.N(L), box.D(L))


def test_transcriptions_agree_with_the_symbolic_tf():
    # source of the expected values: sqk_symbolic.ellipse_tf.tf_trig (the package's own
    # SymPy transcription of eq:supp-sp-tfi), evaluated with evalf at 30 digits
    import sympy as sp

    from sqk_symbolic.ellipse_tf import tf_trig
    from sqk_symbolic.ellipse_coords import T

    tf = tf_trig()
    for F, L, a, b in _random_convex_points(8, 1):
        subs = {T.F: sp.Float(F, 30), T.th1: sp.Float(a, 30), T.th2: sp.Float(b, 30)}
        t = [sp.N(x.subs(subs), 30) for x in tf]
        cl2, sl2 = sp.cos(sp.Float(L, 30)) ** 2, sp.sin(sp.Float(L, 30)) ** 2
        N = float(sp.N(t[0] * cl2 + t[1] * sl2, 30))
        D = float(sp.N(t[2] * cl2 + t[3] * sl2, 30))
        for n, d in _ours(F, L, a, b):
            assert n.overlaps(arb(N, 1e-14 * abs(N))) and d.overlaps(arb(D, 1e-14 * abs(D)))
            assert float(n.rad()) < 1e-12 and float(d.rad()) < 1e-12


def _geometry(F, L, a, b):
    """sin a sin b sin c sin d sin(alpha) sin(gamma) and the bracket of eq:supp-sp-ddg, measured
    on the 3D-vector slit of numeric.slits.reference (50 digits)."""
    from numeric.slits.reference import reference_angles

    with mpmath.workdps(50):
        F, L, a1, a2 = (mpmath.mpf(x) for x in (F, L, a, b))
        sf, cf, sl, cl = mpmath.sin(F), mpmath.cos(F), mpmath.sin(L), mpmath.cos(L)
        sig = [mpmath.asin(sf * mpmath.cos(t)) for t in (a1, a2)]
        A, B, Cc, Dd = L - sig[0], L + sig[0], L + sig[1], L - sig[1]
        # alpha: the angle at F2 between the arcs to X1, X2 (eq:fandx vertices, unit sphere)
        w = mpmath.sqrt(sl ** 2 - sf ** 2)
        X = [(sl * mpmath.cos(t), w * mpmath.sin(t) / cf,
              mpmath.sqrt(1 - (sf * mpmath.cos(t)) ** 2) * cl / cf) for t in (a1, a2)]
        F2 = (sf, 0, cf)
        dot = lambda p, q: sum(x * y for x, y in zip(p, q))
        cross = lambda p, q: (p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2],
                              p[0] * q[1] - p[1] * q[0])
        al = mpmath.atan2(abs(dot(F2, cross(X[0], X[1]))),
                          dot(X[0], X[1]) - dot(F2, X[0]) * dot(F2, X[1]))
        al, be, ga, de = reference_angles(A, B, Cc, Dd, 1, al, dps=50)
        S = mpmath.sin
        prod = S(A) * S(B) * S(Cc) * S(Dd) * S(al) * S(ga)
        br = -(S(A) * S(Dd) * S(al) * mpmath.cot(ga) + S(B) * S(Cc) * S(ga) * mpmath.cot(al)
               + S(A) * S(B) * S(be) * mpmath.cot(de) + S(Cc) * S(Dd) * S(de) * mpmath.cot(be))
        return prod, br, (sf ** 2 - sl ** 2) / (S(a1) * S(a2)), cf, sl, sf


def test_transcriptions_agree_with_3d_vectors():
    # sources: the display after eq:supp-sp-tfi, D = sinA sinB sinC sinD cos^2F sin(alpha)
    # sin(gamma) / (sin^2 L - sin^2 F), and eq:supp-sp-ddgp, bracket = prefactor * N / D; the
    # sides and angles are measured on the slit built from 3D vectors
    for F, L, a, b in _random_convex_points(6, 2):
        prod, br, pre, cf, sl, sf = _geometry(F, L, a, b)
        D_ref = float(prod * cf ** 2 / (sl ** 2 - sf ** 2))
        N_ref = float(br * (prod * cf ** 2 / (sl ** 2 - sf ** 2)) / pre)
        for n, d in _ours(F, L, a, b):
            assert abs(float(d.mid()) - D_ref) <= 1e-11 * abs(D_ref)
            assert abs(float(n.mid()) - N_ref) <= 1e-9 * max(abs(N_ref), 1e-3)


def test_enclosures_contain_sampled_values():
    # a box's enclosures contain the point values at random points of the box (float64
    # evaluation of the printed formulas, a third transcription, tolerance 1e-12)
    rng = random.Random(3)
    box = {"F": (0.3, 0.32), "L": (0.8, 0.85), "th1": (1.3, 1.35), "th2": (-1.9, -1.85)}
    e = C.evaluate_box(box)
    with P._Prec(64):
        ck = P._Box(box)
        encs = {"N": (ck.N(0.8), ck.N(0.85), e["N_lo"], e["N_hi"]),
                "D": (ck.D(0.8), ck.D(0.85), e["D_lo"], e["D_hi"])}
        lo = {q: min(float(x.lower()) for x in v) for q, v in encs.items()}
        hi = {q: max(float(x.upper()) for x in v) for q, v in encs.items()}
    for _ in range(200):
        F, L, a, b = (rng.uniform(*box[n]) for n in C.NAMES)
        sF, cF, s1, s2, S = math.sin(F), math.cos(F), math.sin(a), math.sin(b), math.sin(a - b)
        k1 = math.sqrt(math.cos(a) ** 2 + s1 ** 2 / cF ** 2)
        k2 = math.sqrt(math.cos(b) ** 2 + s2 ** 2 / cF ** 2)
        m = k2 * s1 - k1 * s2
        t1 = 4 * sF ** 2 * math.tan(F) ** 2 * m ** 2 * s1 ** 2 * s2 ** 2 - sF ** 2 * (s1 ** 2 - s2 ** 2) ** 2
        t2 = cF ** 2 * (2 * s1 ** 2 - S ** 2 + 2 * s2 ** 2) * S ** 2
        N = t1 * math.cos(L) ** 2 + t2 * math.sin(L) ** 2
        D = sF ** 2 * m ** 2 * math.cos(L) ** 2 - cF ** 2 * S ** 2 * math.sin(L) ** 2
        assert lo["N"] - 1e-12 <= N <= hi["N"] + 1e-12
        assert lo["D"] - 1e-12 <= D <= hi["D"] + 1e-12


# ---------------------------------------------------------------- inputs and command line

@pytest.mark.parametrize("text", [
    "", "F=0.1:0.2", "F=0.1:0.2,L=0.3:0.4,th1=1:2,th2=-2:-1,F=0.1:0.2",
    "F=0.1-0.2,L=0.3:0.4,th1=1:2,th2=-2:-1", "F=0.1:0.2,L=0.3:0.4,th1=1:2,th2=-2:__import__",
    "F=0.2:0.1,L=0.3:0.4,th1=1:2,th2=-2:-1", "F=0.1:0.2,L=0.3:1.6,th1=1:2,th2=-2:-1",
    "F=0.1:0.2,L=0.3:0.4,th1=1:2,th2=-2:0.5", "x=1:2,L=0.3:0.4,th1=1:2,th2=-2:-1",
])
def test_bad_box_text(text):
    with pytest.raises(ValueError):
        C.parse_box(text)


def test_box_text_uses_the_safe_grammar():
    box = C.parse_box("F=0.05:0.5,L=0.06:pi/2-0.05,th1=0.05:pi-0.05,th2=-pi+0.05:-0.05")
    assert box == C.FULL_DOMAIN


@pytest.mark.parametrize("kw", [{"max_depth": -1}, {"max_depth": 2.5}, {"margin": -0.1},
                                {"max_boxes": 0}, {"progress": 3},
                                {"box": {"F": (0.1, 0.2)}}])
def test_bad_arguments(kw):
    with pytest.raises(ValueError):
        C.certify_convexity(**{"box": SMALL, **kw})


def test_command_line(tmp_path, capsys):
    out = tmp_path / "tiny.json"
    assert C.main(["convexity", "--box", "F=0.3:0.35,L=0.7:0.8,th1=1.3:1.5,th2=-1.9:-1.7",
                   "--out", str(out), "--quiet", "--check"]) == 0
    assert "checked: verified" in capsys.readouterr().out
    assert P.main(["check", str(out)]) == 0
    # too few bisections: the certificate is written but not complete, exit status 1
    assert C.main(["convexity", "--tiny", "--max-depth", "2", "--out", str(out), "--quiet"]) == 1
    assert "unresolved" in capsys.readouterr().err
    ok, msg = P.check(json.loads(out.read_text()))
    assert not ok and "'unresolved'" in msg and "unknown verdict" in msg
    # the output folder is checked before any work; bad --box text is a usage error
    with pytest.raises(SystemExit) as exc:
        C.main(["convexity", "--out", str(tmp_path / "no" / "x.json")])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        C.main(["convexity", "--box", "F=1:2", "--out", str(out)])
    assert exc.value.code == 2


# ---------------------------------------------------------------- the decomposition of N

def test_decomposition_of_N_is_verified_exactly():
    assert P._sos_ok()
    # the reduction modulo the Pythagorean relations is a normal form: a relation reduces to
    # 0, a non-identity does not (cos^4 - (1 - sin^2)^2 = 0 on the circle; cos^3 != cos)
    ctx = flint.fmpz_mpoly_ctx.get(("c", "s"), "lex")
    c, s = ctx.gens()
    assert P._reduce(c ** 4 - (1 - s ** 2) ** 2, ((0, 1),)) == 0
    assert P._reduce(c ** 3 - c, ((0, 1),)) != 0


def test_decomposition_of_N_at_random_points():
    # float64 evaluation of both sides (a transcription of eq:supp-sp-tfi as printed and of the
    # decomposition, written here), at random points including th1 - th2 near pi and the
    # corner th1 -> 0, th2 -> -pi; and the generator's lower bound 4 s1^2 s2^2 Q <= N
    rng = random.Random(5)
    for i in range(300):
        F, L = rng.uniform(0.01, 1.5), rng.uniform(0.01, 1.5)
        a, b = rng.uniform(0.01, 3.1), rng.uniform(-3.1, -0.01)
        if i % 3 == 0:
            a, b = rng.uniform(0.01, 0.1), rng.uniform(-3.13, -3.05)
        sF, cF, tF, sL, cL = math.sin(F), math.cos(F), math.tan(F), math.sin(L), math.cos(L)
        s1, s2, S = math.sin(a), math.sin(b), math.sin(a - b)
        k1 = math.sqrt(math.cos(a) ** 2 + s1 ** 2 / cF ** 2)
        k2 = math.sqrt(math.cos(b) ** 2 + s2 ** 2 / cF ** 2)
        m = k2 * s1 - k1 * s2
        t1 = 4 * sF ** 2 * tF ** 2 * m ** 2 * s1 ** 2 * s2 ** 2 - sF ** 2 * (s1 ** 2 - s2 ** 2) ** 2
        t2 = cF ** 2 * (2 * s1 ** 2 - S ** 2 + 2 * s2 ** 2) * S ** 2
        N = t1 * cL ** 2 + t2 * sL ** 2
        Q = sF ** 2 * tF ** 2 * cL ** 2 * m ** 2 + cF ** 2 * sL ** 2 * S ** 2
        R = 4 * s1 ** 2 * s2 ** 2 * Q + (s1 ** 2 - s2 ** 2) ** 2 * (sL ** 2 - sF ** 2)
        assert abs(N - R) <= 1e-12 * (abs(N) + 4 * s1 ** 2 * s2 ** 2 * Q + 1e-300)
        if L > F:
            e = C.evaluate_box({"F": (F, F), "L": (L, L), "th1": (a, a), "th2": (b, b)})
            assert float(e["Nb_lo"].lower()) <= N * (1 + 1e-12)
            assert float(e["Nb_lo"].lower()) > 0


#: the corner th1 -> 0.05, th2 -> -pi + 0.05 at small F, L, where N ~ sin^2 th1 sin^2 th2
CORNER = {"F": (0.05, 0.1), "L": (0.06, 0.2), "th1": (0.05, 0.3),
          "th2": (-math.pi + 0.05, -math.pi + 0.3)}


def test_degenerate_corner_is_certified():
    doc = json.loads(json.dumps(C.certify_convexity(CORNER)))
    assert doc["stats"]["counts"]["unresolved"] == 0
    ok, msg = P.check(doc)
    assert ok, msg
    assert "th1 -> 0, pi; th2 -> 0, -pi" in doc["edges"]


# ---------------------------------------------------------------- dask workers

def test_workers_give_the_serial_certificate(cert):
    from numeric.tools.certify_workers import certify_on_cluster

    par = json.loads(json.dumps(certify_on_cluster(SMALL, workers=2, split=3)))
    ok, msg = P.check(par)
    assert ok, msg
    assert par["stats"]["counts"] == cert["stats"]["counts"]
    assert par["stats"]["evaluated"] == cert["stats"]["evaluated"]
    key = lambda r: json.dumps(r, sort_keys=True)      # noqa: E731
    assert sorted(map(key, par["boxes"])) == sorted(map(key, cert["boxes"]))
    assert par["stats"]["parts"] >= 8


def test_split_domain_keeps_the_serial_bisections():
    from numeric.tools.certify_workers import split_domain

    dom = C.check_domain(SMALL)
    recs, parts, n = split_domain(dom, 16, C.DEFAULT_MARGIN, C.BOUNDARY_TOL, 60, 10 ** 6)
    assert len(parts) >= 16 and n >= 1
    # the decided boxes and the parts tile the domain (the checker's exact cover)
    tiles = [{k: tuple(r[k]) for k in C.NAMES} for r in recs] + [b for b, _ in parts]
    assert P._cover(dom, tiles) is None
    with pytest.raises(ValueError):
        split_domain(dom, 0, C.DEFAULT_MARGIN, C.BOUNDARY_TOL, 60, 10 ** 6)


@pytest.mark.parametrize("kw", [{"workers": 0}, {"workers": 2.5}, {"split": 13},
                                {"split": -1}, {"scheduler": 8786}])
def test_bad_cluster_arguments(kw):
    from numeric.tools.certify_workers import certify_on_cluster

    with pytest.raises(ValueError):
        certify_on_cluster(SMALL, **kw)


def test_command_line_workers(tmp_path, capsys):
    out = tmp_path / "w.json"
    box = "F=0.3:0.35,L=0.7:0.8,th1=1.3:1.5,th2=-1.9:-1.7"
    assert C.main(["convexity", "--box", box, "--workers", "2", "--out", str(out), "--quiet",
                   "--check"]) == 0
    assert "checked: verified" in capsys.readouterr().out
    assert C.main(["convexity", "--tiny", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1",
                   "--out", str(out)]) == 2
    assert C.main(["convexity", "--tiny", "--split", "3", "--out", str(out)]) == 2
    # a scheduler nobody listens on: a one-line failure, exit status 1
    assert C.main(["convexity", "--tiny", "--scheduler", "tcp://127.0.0.1:9", "--out",
                   str(out), "--quiet"]) == 1
    assert "cluster" in capsys.readouterr().err
