"""Input hardening of the symbolic layer: the one input rule (sqk_symbolic.inputs), the domain
checks of the slit closed forms, and the divergent end of the feasible domain.

Expected values: the accepted kinds of number are compared with the same call on the SymPy
value they stand for (the rule says they are the same number); rejections are checked
against the numeric layer's own decision (numeric.slits.slit.Slit, written independently);
the divergence at the domain end against finite differences of the 3D-vector reference
(numeric.slits.reference) at 40+ digits.
"""
import io
import tokenize
from fractions import Fraction
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import sqk_symbolic
from numeric.input.parse import parse_exact
from numeric.slits.reference import reference_gbar
from numeric.slits.slit import Slit
from sqk_symbolic import algebra, area, ellipse, loop, mobius, planar, slit, spring
from sqk_symbolic.inputs import as_exact

R = sp.Rational
PKG = Path(sqk_symbolic.__file__).resolve().parent
GEN = (sp.pi / 7, sp.pi / 9, sp.pi / 8, sp.pi / 7 + sp.pi / 9 - sp.pi / 8)   # a + b = c + d exactly
SLIT = (1, 2, 2, 1, R(1, 4))
ELL = (0.3, 0.9, 1.1, -2.0, 1.0)         # f, l, theta1, theta2, K: a convex void (module doctest)
th = sp.Symbol("theta")

#: every public function that takes arguments, with one valid argument list; the payload
#: and the bad values are put in each position in turn
CALLS = {
    "gbar": (loop.gbar, (*SLIT, R(1, 3))),
    "gbar_prime": (loop.gbar_prime, (*SLIT, R(1, 3))),
    "gbar_second": (loop.gbar_second, (*SLIT, R(1, 3))),
    "slit_domain": (loop.slit_domain, SLIT),
    "GbarValue": (loop.GbarValue, (*SLIT, R(1, 3))),
    "GbarDerivative": (loop.GbarDerivative, (1, *SLIT, R(1, 3))),
    "loop_function": (loop.loop_function, ([(1, 2, 2, 1)] * 2, R(1, 4), R(-1, 2))),
    "mobius_loop": (mobius.mobius_loop, ([(1, 2)] * 2, 1, R(1, 3))),
    "mobius_map": (mobius.mobius_map, (1, 2, 1, R(1, 3))),
    "mobius_PQ": (mobius.mobius_PQ, (1, 2, 1)),
    "mobius_matrix": (mobius.mobius_matrix, (R(1, 2), R(1, 3))),
    "as_sympy": (lambda v: mobius.as_sympy("v", v, "R"), (1,)),
    "as_exact": (lambda v: as_exact(v, "v", "R"), (1,)),
    "square_corners": (area.square_corners, (R(1, 2),)),
    "square_area": (area.square_area, (R(1, 2),)),
    "dome_area": (area.dome_area, (1, 1)),
    "dome_ratio": (area.dome_ratio, (R(1, 2), 1, 1)),
    # Floats: exact input builds a large nested expression (slow), see c1_hat's docstring
    "c1_hat": (spring.c1_hat, ([(1, 1, 1, 1)] * 4, sp.Float(0.25), sp.Float(0.5))),
    "spring_energy": (spring.spring_energy, ([(1, 1, 1, 1)] * 4, sp.Float(0.25), sp.Float(0.5), 1)),
    "c1hat_closed_form": (spring.c1hat_closed_form, (R(1, 2),) * 10),
    "ellipse_vertices": (ellipse.ellipse_vertices, ELL),
    "ellipse_sides": (ellipse.ellipse_sides, ELL),
    "ellipse_angles": (ellipse.ellipse_angles, ELL),
    "tf_values": (ellipse.tf_values, ELL),
    "gbar_second_tf": (ellipse.gbar_second_tf, ELL),
    "ellipse_from_slit": (ellipse.ellipse_from_slit, (0.5, 0.4, 0.45, 0.45, 1.0, 0.2)),
    "planar_vertices": (planar.planar_vertices, ELL[:4]),
    "planar_angles": (planar.planar_angles, ELL[:4]),
    "planar_tf_values": (planar.planar_tf_values, ELL[:4]),
    "planar_gbar_second_tf": (planar.planar_gbar_second_tf, ELL[:4]),
    "reduce_poly": (ellipse.reduce_poly, (ellipse.S.kap1**2,)),
    "reduce_expr": (ellipse.reduce_expr, (ellipse.S.kap1**2,)),
    "is_zero": (ellipse.is_zero, (ellipse.S.kap1**2,)),
    "preduce": (planar.preduce, (planar.P.m**2,)),
    "ddg_bracket": (slit.ddg_bracket, (R(1, 2),) * 8),
    "ddg_bracket_cleared": (slit.ddg_bracket_cleared, (R(1, 2),) * 8),
    "eps_limit": (slit.eps_limit, ("cos_gamma",)),
    "trig_to_algebraic": (algebra.trig_to_algebraic, (sp.sin(th), [th])),
    "half_angle": (algebra.half_angle, (sp.sin(th), [th])),
    "sqrt_as_variable": (algebra.sqrt_as_variable, (sp.sqrt(th) + 1, th)),
    "reduce_to_zero": (algebra.reduce_to_zero, (th**2 - 1, [th - 1], [th])),
}
#: the printers take any object and never evaluate it (they return text), so only their
#: ``limit`` is checked; a payload there must still run nothing
PRINTERS = {"short": (algebra.short, ("x", 80))}

POSITIONS = [(name, i) for name, (_fn, args) in CALLS.items() for i in range(len(args))]
#: the position of the ``dps`` arguments of the numeric functions (payload is rejected by
#: check_dps; positions 0..len-1 cover every other argument)
DPS_CALLS = ["ellipse_vertices", "ellipse_sides", "ellipse_angles", "tf_values", "gbar_second_tf",
             "planar_vertices", "planar_angles", "planar_tf_values", "planar_gbar_second_tf"]


def _with(args, i, value):
    return tuple(value if k == i else v for k, v in enumerate(args))


def test_valid_calls_succeed():
    """Every catalogued call works with its valid arguments (so the rejections below are
    caused by the substituted value)."""
    for name, (fn, args) in CALLS.items():
        fn(*args)


@pytest.mark.parametrize("name, i", POSITIONS + [("short", 0), ("short", 1)])
def test_shell_payload_runs_nothing(name, i, tmp_path):
    marker = tmp_path / "pwned"
    payload = f"__import__('os').system('touch {marker}')"
    fn, args = (CALLS.get(name) or PRINTERS[name])
    if name == "short" and i == 0:
        assert fn(payload, 200) == payload              # a printer: the text, not run
    else:
        with pytest.raises(ValueError):
            fn(*_with(args, i, payload))
    assert not marker.exists()


@pytest.mark.parametrize("name", DPS_CALLS)
def test_shell_payload_as_dps_runs_nothing(name, tmp_path):
    marker = tmp_path / "pwned"
    fn, args = CALLS[name]
    with pytest.raises(ValueError):
        fn(*args, dps=f"__import__('os').system('touch {marker}')")
    assert not marker.exists()


@pytest.mark.parametrize("where", ["side", "slit", "slits"])
def test_shell_payload_inside_sequences(where, tmp_path):
    marker = tmp_path / "pwned"
    payload = f"__import__('os').system('touch {marker}')"
    slits = {"side": [(1, 2, 2, payload)] * 2, "slit": [payload, (1, 2, 2, 1)], "slits": payload}[where]
    for call in (lambda: loop.loop_function(slits, R(1, 4), 0),
                 lambda: mobius.mobius_loop([(1, payload)] if where == "side" else slits, 1, 0),
                 lambda: spring.c1_hat(slits, sp.Float(0.25), 0.5)):
        with pytest.raises(ValueError):
            call()
    assert not marker.exists()


def test_text_is_not_a_symbol():
    """'abc' used to become Symbol('abc'); now it is rejected by the grammar."""
    for call in (lambda: loop.gbar("abc", 2, 2, "abc", 1, 0), lambda: loop.gbar(*SLIT, "abc"),
                 lambda: mobius.mobius_loop([(1, 1)], 1, "abc"), lambda: area.square_area("abc"),
                 lambda: ellipse.tf_values(0.3, 0.9, 1.1, -2.0, "abc")):
        with pytest.raises(ValueError, match="abc"):
            call()


def _unparsable(text):
    try:
        parse_exact(text)
    except ValueError:
        return True
    return False


#: values no numeric argument takes
BAD_CONSTANTS = [None, True, False, np.bool_(True), float("nan"), float("inf"), -float("inf"),
                 np.float64("nan"), np.float32("inf"), 1j, complex(1, 0), np.complex128(1),
                 mpmath.mpc(1, 1), mpmath.inf, mpmath.nan, sp.nan, sp.oo, -sp.oo, sp.zoo, sp.I,
                 1 + sp.I, sp.true, sp.Eq(sp.Symbol("y"), 1), [1], (1,), {}, {1: 2}, object(),
                 np.array([1.0, 2.0]), b"1", Ellipsis, "nan", "inf", "1j", "x", "1 +", "",
                 "pi/0", "sqrt(-1)", "__import__"]
#: the formula templates and algebraic tools take any SymPy expression, complex ones included
#: (the substitution sqrt(K) -> i sqrt(-K) of sqk_symbolic.hyperbolic feeds them i): there
#: a complex SymPy expression is valid input, NaN and infinities are not
EXPRESSION_ARGS = ("c1hat_closed_form", "ddg_bracket", "ddg_bracket_cleared", "reduce_poly",
                   "reduce_expr", "is_zero", "preduce", "trig_to_algebraic", "half_angle",
                   "sqrt_as_variable", "reduce_to_zero")


def _complex_sympy(v):
    return isinstance(v, sp.Expr) and not v.has(sp.nan, sp.zoo, sp.oo, -sp.oo) and v.has(sp.I)


BAD = st.one_of(
    st.sampled_from(BAD_CONSTANTS),
    st.text(max_size=12).filter(_unparsable),
    st.lists(st.integers(), max_size=3),
    st.complex_numbers(allow_nan=True, allow_infinity=True).filter(lambda z: z.imag != 0),
)

#: positions that take a plain number (the sequence arguments are drawn separately)
NUMBER_POSITIONS = [(n, i) for n, i in POSITIONS
                    if not (n in ("loop_function", "mobius_loop", "c1_hat", "spring_energy") and i == 0)
                    and not (n in ("trig_to_algebraic", "half_angle", "reduce_to_zero") and i > 0)
                    and not (n == "eps_limit") and not (n == "GbarDerivative" and i == 0)]


@settings(max_examples=150, deadline=None)
@given(pos=st.sampled_from(NUMBER_POSITIONS), bad=BAD)
def test_bad_values_raise_value_error(pos, bad):
    name, i = pos
    fn, args = CALLS[name]
    if name in EXPRESSION_ARGS and _complex_sympy(bad):
        return
    with pytest.raises(ValueError):
        fn(*_with(args, i, bad))


@pytest.mark.parametrize("pos", NUMBER_POSITIONS, ids=lambda p: f"{p[0]}-{p[1]}")
def test_every_bad_constant_in_every_position(pos):
    """All of BAD_CONSTANTS in each position, not a sample of them (NaN and infinities of
    SymPy, -oo among them, once passed a few of these functions)."""
    name, i = pos
    fn, args = CALLS[name]
    for bad in BAD_CONSTANTS:
        if name in EXPRESSION_ARGS and _complex_sympy(bad):
            continue
        with pytest.raises(ValueError):
            fn(*_with(args, i, bad))


@settings(max_examples=40, deadline=None)
@given(fn=st.sampled_from([loop.loop_function, spring.c1_hat, mobius.mobius_loop]), bad=BAD)
def test_bad_sequences_raise_value_error(fn, bad):
    with pytest.raises(ValueError):
        fn(bad, sp.Float(0.25), 0.5)


def test_constructor_arity_order_and_eps_limit_name():
    with pytest.raises(ValueError):
        slit.eps_limit("no such form")
    with pytest.raises(ValueError):
        loop.GbarValue(1, 2, 3)                        # wrong number of arguments
    with pytest.raises(ValueError, match="order"):
        loop.GbarDerivative(3, *SLIT, R(1, 3))


# ------------------------------------------------------------------ accepted kinds of number
def _val(expr, n=30):
    return sp.N(expr, n)


@pytest.mark.parametrize("fn", [loop.gbar, loop.gbar_prime, loop.gbar_second])
def test_strings_fractions_numpy_mpmath_match_sympy(fn):
    ref = fn(*GEN, 1, R(1, 5))
    texts = ("pi/7", "pi/9", "pi/8", "pi/7 + pi/9 - pi/8")
    assert fn(*texts, "1", "0.2") == ref                  # '0.2' is 1/5 exactly
    assert fn(*GEN, np.int64(1), Fraction(1, 5)) == ref
    assert fn(*GEN, 1, "1/5") == ref
    # binary inputs: the same number as the SymPy Float of that binary value
    ref_f = fn(*SLIT[:4], R(1, 4), sp.Float(0.25))
    for x in (0.25, np.float64(0.25), np.float32(0.25), mpmath.mpf("0.25")):
        got = fn(*SLIT[:4], R(1, 4), x)
        assert abs(_val(got) - _val(ref_f)) < sp.Float(10) ** -13, (x, got, ref_f)
    assert fn(1, 2, 2, 1, np.int32(1), R(1, 3)) == fn(1, 2, 2, 1, 1, R(1, 3))
    for K in (Fraction(1, 4), mpmath.mpf("0.25"), np.float64(0.25), "1/4"):
        got = fn(1, 2, 2, 1, K, R(1, 3))
        assert abs(_val(got) - _val(fn(1, 2, 2, 1, R(1, 4), R(1, 3)))) < sp.Float(10) ** -13


def test_other_functions_accept_the_same_kinds():
    assert mobius.mobius_loop([("1", Fraction(1, 2))], np.int64(1), "1/3") == \
        mobius.mobius_loop([(1, R(1, 2))], 1, R(1, 3))
    assert area.square_area("pi/3") == area.square_area(sp.pi / 3)
    assert float(ellipse.tf_values("0.3", Fraction(9, 10), np.float64(1.1), mpmath.mpf(-2), 1)[0]) == \
        pytest.approx(ellipse.tf_values(R(3, 10), R(9, 10), 1.1, -2, 1)[0], rel=1e-15)


def test_mpf_of_a_private_context_keeps_its_digits():
    with mpmath.workdps(50):
        third = mpmath.mpf(1) / 3
    v = as_exact(third, "x", "R")
    assert abs(v - R(1, 3)) < sp.Float(10) ** -48


def test_symbols_are_accepted_where_symbolic():
    x = sp.Symbol("x")
    e = mobius.mobius_loop([(1, 2)], 1, x)
    assert e.free_symbols == {x}
    with pytest.raises(ValueError, match="symbols are not accepted"):
        as_exact(x, "x", "R", symbolic=False)


# ------------------------------------------------------------------ domain, like the numeric layer
def test_perimeter_rejected_like_numeric_slit():
    """gbar(2, 2, 2, 2, 1, 1/3) was -0.8406 although a + b = 4 > pi; numeric.Slit rejects it."""
    with pytest.raises(ValueError, match="a \\+ b"):
        Slit(2, 2, 2, 2, 1)
    for fn in (loop.gbar, loop.gbar_prime, loop.gbar_second):
        with pytest.raises(ValueError, match="a \\+ b must be < pi/sqrt\\(K\\)"):
            fn(2, 2, 2, 2, 1, R(1, 3))
    with pytest.raises(ValueError, match="slit C_1"):
        spring.c1_hat([(2, 2, 2, 2)] + [(1, 1, 1, 1)] * 3, 1, 0)


def _accepts(fn):
    try:
        return fn(), True
    except ValueError:
        return None, False


@settings(max_examples=60, deadline=None)
@given(a=st.fractions(Fraction(1, 50), 3), b=st.fractions(Fraction(1, 50), 3),
       c=st.fractions(Fraction(1, 50), 3),
       K=st.sampled_from([0, R(1, 4), 1, 2]))
def test_slit_acceptance_and_domain_match_numeric_slit(a, b, c, K):
    """Exact rational slits (d = a + b - c, possibly <= 0, a + b possibly >= pi/sqrt(K)):
    the symbolic layer accepts exactly when numeric.Slit does, with the same domain."""
    d = a + b - c
    num, num_ok = _accepts(lambda: Slit(a, b, c, d, K).domain(dps=30))
    sym, sym_ok = _accepts(lambda: loop.slit_domain(a, b, c, d, K))
    assert sym_ok == num_ok, (a, b, c, d, K)
    if sym_ok:
        assert sym[1] == 1
        assert abs(_val(sym[0], 40) - sp.Float(mpmath.nstr(num[0], 32), 32)) < sp.Float(10) ** -25


@settings(max_examples=40, deadline=None)
@given(t=st.fractions(0, 1).filter(lambda t: 0 < t < 1), K=st.sampled_from([0, R(1, 4)]),
       above=st.booleans())
def test_x_outside_the_domain_rejected(t, K, above):
    """Slit (2, 1, 1, 2): the domain is [x_lo, 1] with x_lo > -1 (gamma = pi first)."""
    lo = loop.slit_domain(2, 1, 1, 2, K)[0]
    x = 1 + t if above else lo - t * (1 + lo)            # in (1, 2) or in (-1, x_lo)
    for fn in (loop.gbar, loop.gbar_prime, loop.gbar_second):
        with pytest.raises(ValueError, match="outside the feasible domain"):
            fn(2, 1, 1, 2, K, x)
    with pytest.raises(ValueError):
        Slit(2, 1, 1, 2, K).gbar(float(_val(x, 20)), dps=30)   # the numeric layer agrees


def test_loop_domain_rejected_by_the_chain():
    with pytest.raises(ValueError, match="loop domain"):
        loop.loop_function([(1, 2, 2, 1)], R(1, 4), R(3, 2))
    # two slits at K = 0: C_2 = (1, 2, 2, 1) maps x = 9/10 to y = gbar_2(-9/10) = 0.2797...
    # (reference_gbar), and C_1 = (2, 1, 1, 2) has the domain [1/2, 1] (x_lo = 1 - 2bc/(ad)),
    # which -y = -0.28 is not in
    y = reference_gbar(1, 2, 2, 1, 0, -0.9, dps=30)
    assert -y < 0.5
    with pytest.raises(ValueError, match="slit C_1: .*outside the feasible domain \\[1/2, 1\\]"):
        loop.loop_function([(2, 1, 1, 2), (1, 2, 2, 1)], 0, R(9, 10))
    assert loop.loop_function([(2, 1, 1, 2), (1, 2, 2, 1)], 0, -1) == -1     # -1 is always in


# ------------------------------------------------------------------ the divergent domain end
ENDS = [
    ((2, 1, 1, 2, 0), "gamma = pi, plane"),
    ((2, 1, 1, 2, R(1, 4)), "gamma = pi, sphere"),
    ((1, 2, 2, 1, R(1, 4)), "alpha = pi (x_lo = -1)"),
    ((R(1, 2), R(3, 2), R(6, 5), R(4, 5), 1), "generic"),
]


@pytest.mark.parametrize("args, what", ENDS)
def test_domain_end_is_signed_infinity_like_finite_differences(args, what):
    lo = loop.slit_domain(*args)[0]
    assert loop.gbar_prime(*args, lo) == -sp.oo
    assert loop.gbar_second(*args, lo) == sp.oo
    assert loop.gbar(*args, lo).is_finite
    # numeric layer: -inf, +inf at the same point
    s = Slit(*args)
    assert s.gbar_prime(s.domain(dps=40)[0], dps=40) == -mpmath.inf
    # reference: forward differences at x_lo + h, h -> 0, at 60 digits: slopes negative and
    # growing like h^(-1/2); second differences positive and growing like h^(-3/2)
    with mpmath.workdps(60):
        x0 = mpmath.mpf(str(_val(lo, 70)))
        g = lambda y: reference_gbar(*args, y, dps=60)
        slopes, curv = [], []
        for k in (6, 10, 14):
            h = mpmath.mpf(10) ** -k
            g1, g2, g3 = g(x0 + h), g(x0 + 2 * h), g(x0 + 3 * h)
            slopes.append((g2 - g1) / h)
            curv.append((g3 - 2 * g2 + g1) / h**2)
        assert all(v < 0 for v in slopes), slopes
        assert abs(slopes[2]) > 30 * abs(slopes[1]) > 900 * abs(slopes[0]), slopes
        assert all(v > 0 for v in curv), curv
        assert curv[2] > 1e5 * curv[1] > 1e10 * curv[0], curv
        # and the finite value just inside agrees in sign and size with the closed form
        near = loop.gbar_prime(*args, lo + R(1, 10**14))
        assert _val(near) < 0 and abs(_val(near) - slopes[2]) < sp.Float(0.3) * abs(slopes[2])


def test_moebius_end_is_finite():
    """a = c, b = d: no square root, x = -1 is the second compact state (finite limits)."""
    lo = loop.slit_domain(R(7, 10), R(1, 5), R(7, 10), R(1, 5), 1)[0]
    assert lo == -1
    v = loop.gbar_prime(R(7, 10), R(1, 5), R(7, 10), R(1, 5), 1, -1)
    assert v.is_finite and _val(v) < 0


def test_near_end_decided_exactly_or_refused():
    """Within 1e-40 of x_lo the point must be decided: exactly x_lo (another form of the same
    number) is the end, a decidable distance gives the finite value, and a point equal to
    x_lo to 380 digits but not provably equal is refused rather than guessed."""
    lo = loop.slit_domain(2, 1, 1, 2, 1)[0]
    assert loop.gbar_prime(2, 1, 1, 2, 1, sp.expand_trig(lo)) == -sp.oo
    v = loop.gbar_prime(2, 1, 1, 2, 1, lo + R(1, 10**45))
    assert v.is_finite and _val(v) < -1e20
    with pytest.raises(ValueError, match="cannot decide"):
        loop.gbar_prime(2, 1, 1, 2, 1, lo + R(1, 10**390))


# ------------------------------------------------------------------ no evaluation in the source
BANNED = {"sympify", "parse_expr", "exec", "eval", "__import__", "compile", "lambdify"}
#: documented exceptions (file, name): none
ALLOWED = set()


def _calls(text):
    """(name, line) of every use of a banned name and of every ``S(...)`` call in the code
    (comments and strings excluded; ``def eval(...)``, the SymPy Function hook, is a
    definition; ``re.compile``-style attributes named compile are not the builtin)."""
    toks = [t for t in tokenize.generate_tokens(io.StringIO(text).readline)
            if t.type not in (tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT,
                              tokenize.DEDENT)]
    out = []
    for k, t in enumerate(toks):
        if t.type != tokenize.NAME:
            continue
        prev = toks[k - 1].string if k else ""
        nxt = toks[k + 1].string if k + 1 < len(toks) else ""
        if t.string in BANNED and prev != "def" and not (t.string == "compile" and prev == "."):
            out.append((t.string, t.start[0]))
        elif t.string == "S" and nxt == "(":
            out.append(("S(", t.start[0]))
    return out


def test_no_evaluation_of_text_in_the_source():
    found = {(p.name, n, line) for p in sorted(PKG.glob("*.py")) for n, line in _calls(p.read_text())}
    found = {f for f in found if (f[0], f[1]) not in ALLOWED}
    assert not found, sorted(found)


def test_the_source_scan_finds_what_it_should():
    """The scanner itself flags these, and nothing in docstrings, comments or ``def eval``."""
    sample = ('"""sympify( in a docstring"""\nclass F:\n    def eval(cls):\n        pass\n'
              'y = sp.sympify(v)\nz = sp.S(1)\nexec("1")\nw = eval("2")\n# S( comment\n'
              'r = re.compile("x")\n')
    assert sorted(n for n, _ in _calls(sample)) == ["S(", "eval", "exec", "sympify"]
