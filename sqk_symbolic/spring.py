"""Single-spring model (SM Sec. VI.A): the elongation c_hat_1 and its small-K expansion.

Derivations (cached, exact):

* :func:`derive_c1hat` -- eq:cosc1hatsk from eq:cosq1sk, the sine rule for beta_1^L,
  eq:cosbeta1L, eq:cosc1hat and ``beta_1^R = beta_1 - beta_1^L``; the two triangle relations
  for beta_1^L are themselves derived from 3D vectors;
* :func:`derive_series` -- for Moebius slits (``c_i = a_i``, ``d_i = b_i``) the Taylor
  coefficients in ``t = sqrt(K)`` of ``c_hat_1`` (eq:hatc1b1), of ``E_S/(k_S b_1^2)``
  (eq:es, main eq:esSeries), of ``g^e(cos beta_1)`` (eq:gcosbeta1) and of the difference
  ``E_S/(k_S b_1^2) - (g^e - x)^2/2`` (supl58).

Moebius chain.  By eq:sp-gei-para in the form ``cot(beta_i/2) = r_i cot(beta_{i+1}/2)``,
``r_i = (1 - lam_i)/(1 + lam_i)``, ``lam_i = tan(A_i/2) tan(B_i/2)``, the angle reached at
slit 1 is ``tan(beta_2/2) = tau / R`` with ``tau = tan(beta_1/2)`` and
``R = r_2 r_3 r_4 = exp(u)``, ``u = -2 sum_{i=2..4} atanh(lam_i)``; ``alpha_hat_1 = pi - beta_2``
(eq:supp-cosalphai).  Every quantity is then rational in ``tau``, ``R`` and the sines and
cosines of ``a_1 t``, ``b_1 t``, so the series are exact power series in ``t``.
"""
from __future__ import annotations

import functools

import sympy as sp

from .algebra import reduce_to_zero
from .inputs import as_exact, as_expr, check_term

__all__ = ["derive_c1hat", "derive_betaL", "derive_series", "c1hat_closed_form",
           "series_symbols", "c1_hat", "spring_energy", "PRINTED", "SERIES_PRINTED"]

# algebraic variables: c_X = cos(X sqrt K), s_X = sin(X sqrt K) for X = a, b, d (slit 1);
# alpha_hat (ah) and beta_1 (be) as angles
ca_, sa_, cb_, sb_, cd_, sd_ = sp.symbols("c_a s_a c_b s_b c_d s_d", real=True)
cah, sah, cbe, sbe = sp.symbols("c_ah s_ah c_be s_be", real=True)
TRIG = (ca_**2 + sa_**2 - 1, cb_**2 + sb_**2 - 1, cd_**2 + sd_**2 - 1,
        cah**2 + sah**2 - 1, cbe**2 + sbe**2 - 1)


_cq = sp.Symbol("cos_q", real=True)
#: printed relations of slit 1: the numerator of eq:cosbeta1L (times s_a sin q, in cos_q) and
#: the sine rule sin(beta_1^L) s_a sin q = s_ah s_d s_a
PRINTED = {"eq:cosbeta1L": cd_ - ca_ * _cq, "sine-rule": sah * sd_ * sa_}
#: printed leading coefficients: eq:hatc1b1 and eq:gcosbeta1 (-1/2 sum a_i b_i K sin^2 beta_1),
#: eq:es (1/8 [sum a_i b_i]^2 K^2 sin^4 beta_1), supl58 (1/2 [g^e - cos beta_1]^2)
SERIES_PRINTED = {"eq:hatc1b1": -sp.Rational(1, 2), "eq:gcosbeta1": -sp.Rational(1, 2),
                  "eq:es": sp.Rational(1, 8), "supl58": sp.Rational(1, 2)}


def c1hat_closed_form(c_a, s_a, c_b, s_b, c_d, s_d, c_ah, s_ah, c_be, s_be):
    """The right-hand side of eq:cosc1hatsk (cos(c_hat_1 sqrt K)) as printed.

    The ten arguments are numbers, SymPy expressions or truncated series (they are only
    added and multiplied); text, None, bools and complex numbers raise ValueError."""
    for name, v in zip(("c_a", "s_a", "c_b", "s_b", "c_d", "s_d", "c_ah", "s_ah", "c_be", "s_be"),
                       (c_a, s_a, c_b, s_b, c_d, s_d, c_ah, s_ah, c_be, s_be)):
        check_term(v, name, "real numbers, SymPy expressions or truncated series", (_Ser,))
    return (s_b * s_d * (s_ah * s_be - c_ah * c_be * c_a)
            + s_a * s_b * c_d * c_be
            + c_b * (c_ah * s_a * s_d + c_a * c_d))


def c1_hat(slits, K, x):
    """Exact ``c_hat_1`` (eq:cosc1hatsk with the corrected angle, see proofs/spring.py).

    ``slits``: four ``(a, b, c, d)`` tuples of C_1..C_4; ``K > 0``; ``x = cos(beta_1)``.
    ``cos(alpha_hat_1) = -g_2 o g_3 o g_4(x)`` with ``g_i(y) = gbar_i(-y)``
    (:func:`sqk_symbolic.loop.gbar`).  Returns a SymPy expression; raises ``ValueError``
    outside the domain (from ``gbar``) or for a wrong number of slits.  Exact rational
    input builds a large nested expression (~15000 operations for four general slits); for
    numbers pass SymPy Floats of the wanted precision, or use :mod:`numeric.slits.spring`.
    """
    from .loop import gbar, slit_domain

    slits = _four_slits(slits)
    K = as_exact(K, "K", "(0, inf)")
    if K.is_number and not bool(K.evalf(30) > 0):
        raise ValueError(f"K must be > 0 (the single-spring model is spherical), got K = {K}")
    x = as_exact(x, "x = cos(beta_1)", "[-1, 1]")
    try:
        slit_domain(*slits[0], K)          # slit C_1 validated like gbar (sides, closure)
    except ValueError as exc:
        raise ValueError(f"slit C_1: {exc}") from None
    y = x
    for k in (3, 2, 1):                                # g_4 acts first
        try:
            y = gbar(*slits[k], K, -y)
        except ValueError as exc:
            raise ValueError(f"slit C_{k + 1}: {exc}") from None
    c_ah = -y                                          # cos(alpha_hat_1) = -cos(beta_2)
    s_ah = sp.sqrt(1 - c_ah**2)                        # alpha_hat_1 in [0, pi]
    a, b, c, d = (as_exact(v, n, "(0, pi/sqrt(K))") for n, v in zip("abcd", slits[0]))
    r = sp.sqrt(K)
    Phi = c1hat_closed_form(sp.cos(a * r), sp.sin(a * r), sp.cos(b * r), sp.sin(b * r),
                            sp.cos(d * r), sp.sin(d * r), c_ah, s_ah, x, sp.sqrt(1 - x**2))
    return sp.acos(Phi) / r


def _four_slits(slits):
    if isinstance(slits, (str, bytes, dict)) or not hasattr(slits, "__iter__"):
        raise ValueError(f"slits must be four (a, b, c, d) tuples, got {slits!r:.60}")
    out = []
    for sl in slits:
        if isinstance(sl, (str, bytes, dict)) or not hasattr(sl, "__iter__"):
            raise ValueError(f"each slit is a tuple (a, b, c, d), got {sl!r:.60}")
        out.append(tuple(sl))
    if len(out) != 4 or any(len(sl) != 4 for sl in out):
        raise ValueError("c1_hat needs four slits (a, b, c, d) of a 3x3 tessellation")
    return out


def spring_energy(slits, K, x, k_s=1):
    """Exact ``E_S = (k_S/2)(c_1 - c_hat_1)^2`` of the single-spring model (SM Sec. VI.A).

    Arguments as :func:`c1_hat`; ``k_s`` > 0 the spring constant (number or expression)."""
    slits = _four_slits(slits)
    k_s = as_exact(k_s, "k_s", "(0, inf)")
    if k_s.is_number and not bool(k_s.evalf(30) > 0):
        raise ValueError(f"k_s must be > 0, got {k_s}")
    c1 = as_exact(slits[0][2], "c", "(0, pi/sqrt(K))")
    return k_s / 2 * (c1 - c1_hat(slits, K, x)) ** 2


@functools.lru_cache(maxsize=None)
def derive_betaL():
    """sin and cos of beta_1^L from 3D vectors (F2 = north pole, X1, X2 at arcs a, d)."""
    F2 = sp.Matrix([0, 0, 1])
    X1 = sp.Matrix([sa_, 0, ca_])
    X2 = sp.Matrix([sd_ * cah, sd_ * sah, cd_])
    cq = sp.expand(X1.dot(X2))                         # eq:cosq1sk
    # angle at X1 between the arcs X1F2 and X1X2: cos = (F2.X2 - (X1.F2)(X1.X2)) / (|X1xF2||X1xX2|)
    num_cos = sp.expand(F2.dot(X2) - X1.dot(F2) * X1.dot(X2))
    det = sp.expand(X1.dot(F2.cross(X2)))              # |X1xF2||X1xX2| sin(beta^L) = |det|
    # |X1 x F2| = s_a, |X1 x X2| = sin q; the printed forms multiplied by s_a sin q:
    printed_cos_num = PRINTED["eq:cosbeta1L"].subs(_cq, cq)   # eq:cosbeta1L numerator
    printed_sin_num = PRINTED["sine-rule"]             # sin(beta^L) s_a sin q = s_ah s_d s_a
    rel = TRIG[:1] + TRIG[2:4]
    gens = (sa_, sd_, sah, ca_, cd_, cah)
    r_cos = reduce_to_zero(num_cos - printed_cos_num, rel, gens)
    # det = -s_a s_d s_ah, so |det| = s_a s_d s_ah (all three positive on the domain)
    r_sin = reduce_to_zero(-det - printed_sin_num, rel, gens)
    return {"cos_q": cq, "cos_num": num_cos, "det": sp.factor(det), "r_cos": r_cos, "r_sin": r_sin}


@functools.lru_cache(maxsize=None)
def derive_c1hat():
    """eq:cosc1hatsk from eq:cosq1sk .. eq:cosc1hat (exact).

    With w = sin q: sin(beta^L) w = s_ah s_d (sine rule), cos(beta^L) w = (c_d - c_a cos q)/s_a
    (eq:cosbeta1L); cos(c_hat) = cos q c_b + w s_b (c_be cos(beta^L) + s_be sin(beta^L))
    (eq:cosc1hat with cos(beta^R) = cos(beta_1 - beta^L)).  The product w * (...) is free of w.
    """
    cq = ca_ * cd_ + sa_ * sd_ * cah                   # eq:cosq1sk
    w_sinL = sah * sd_                                 # sin q * sin(beta^L)
    w_cosL = (cd_ - ca_ * cq) / sa_                    # sin q * cos(beta^L)
    cos_c1hat = cq * cb_ + sb_ * (cbe * w_cosL + sbe * w_sinL)
    printed = c1hat_closed_form(ca_, sa_, cb_, sb_, cd_, sd_, cah, sah, cbe, sbe)
    red = reduce_to_zero(cos_c1hat - printed, TRIG, (sa_, sb_, sd_, sah, sbe, ca_, cb_, cd_, cah, cbe))
    # the intermediate simplification used: (c_d - c_a cos q)/s_a = s_a c_d - c_a s_d c_ah
    inter = reduce_to_zero(w_cosL - (sa_ * cd_ - ca_ * sd_ * cah), TRIG, (sa_, sd_, sah, ca_, cd_, cah))
    return {"derived": cos_c1hat, "printed": printed, "reduction": red, "intermediate": inter}


# ----------------------------------------------------------------------------------------
# Small-K series for Moebius slits
# ----------------------------------------------------------------------------------------

t = sp.Symbol("t", positive=True)                     # t = sqrt(K)
tau = sp.Symbol("tau", positive=True)                 # tan(beta_1/2)
a1, b1 = sp.symbols("a_1 b_1", positive=True)
A = sp.symbols("a_1:5", positive=True)
B = sp.symbols("b_1:5", positive=True)
ORDER = 4                                             # keep t^0 .. t^4 (enough for c2)


def series_symbols():
    """(t, tau, a_i, b_i) used by :func:`derive_series`."""
    return t, tau, A, B


class _Ser:
    """Truncated power series in t: exact coefficients c_0 .. c_ORDER (SymPy expressions).

    Products and quotients drop powers above t^ORDER; every coefficient is exact, so the
    Taylor coefficients obtained are the exact ones (the discarded part is O(t^(ORDER+1))).
    """

    def __init__(self, coeffs):
        c = [as_expr(v, "coefficient") for v in coeffs][: ORDER + 1]
        self.c = c + [sp.Integer(0)] * (ORDER + 1 - len(c))

    @classmethod
    def const(cls, v):
        return cls([v])

    def __add__(self, o):
        o = o if isinstance(o, _Ser) else _Ser.const(o)
        return _Ser([sp.expand(p + q) for p, q in zip(self.c, o.c)])

    __radd__ = __add__

    def __neg__(self):
        return _Ser([-v for v in self.c])

    def __sub__(self, o):
        return self + (-(o if isinstance(o, _Ser) else _Ser.const(o)))

    def __rsub__(self, o):
        return (-self) + o

    def __mul__(self, o):
        if not isinstance(o, _Ser):
            return _Ser([sp.expand(v * o) for v in self.c])
        out = [sp.Integer(0)] * (ORDER + 1)
        for i, p in enumerate(self.c):
            if p == 0:
                continue
            for j in range(ORDER + 1 - i):
                if o.c[j] != 0:
                    out[i + j] += p * o.c[j]
        return _Ser([sp.cancel(sp.expand(v)) for v in out])

    __rmul__ = __mul__

    def inv(self):
        c0 = self.c[0]
        if c0 == 0:
            raise ZeroDivisionError("series with zero constant term")
        out = [1 / c0]
        for n in range(1, ORDER + 1):
            acc = sum(self.c[k] * out[n - k] for k in range(1, n + 1))
            out.append(sp.cancel(-acc / c0))
        return _Ser(out)

    def __truediv__(self, o):
        return self * (o.inv() if isinstance(o, _Ser) else _Ser.const(1 / as_expr(o, "divisor")))

    def compose_entire(self, coeffs):
        """f(self) for f = sum coeffs[k] z^k, valid when self has zero constant term."""
        if self.c[0] != 0:
            raise ValueError("composition needs a series without constant term")
        out = _Ser.const(coeffs[0])
        power = _Ser.const(1)
        for k in range(1, len(coeffs)):
            power = power * self
            out = out + power * coeffs[k]
        return out

    def coeff(self, k):
        return self.c[k]


def _taylor(kind, z):
    """Taylor coefficients of sin, cos, tan, atanh, exp at 0 through z^ORDER."""
    n = ORDER
    if kind == "sin":
        return [sp.Integer(0) if k % 2 == 0 else sp.Integer(-1) ** ((k - 1) // 2) / sp.factorial(k)
                for k in range(n + 1)]
    if kind == "cos":
        return [sp.Integer(-1) ** (k // 2) / sp.factorial(k) if k % 2 == 0 else sp.Integer(0)
                for k in range(n + 1)]
    if kind == "tan":
        return [sp.series(sp.tan(z), z, 0, n + 1).removeO().coeff(z, k) for k in range(n + 1)]
    if kind == "atanh":
        return [sp.Integer(0) if k % 2 == 0 else sp.Rational(1, k) for k in range(n + 1)]
    if kind == "exp":
        return [1 / sp.factorial(k) for k in range(n + 1)]
    raise ValueError(kind)


_z = sp.Symbol("z")


def _lin(coef):
    """The series coef * t."""
    return _Ser([0, coef])


def _sin(coef):
    return _lin(coef).compose_entire(_taylor("sin", _z))


def _cos(coef):
    return _lin(coef).compose_entire(_taylor("cos", _z))


def _log_r(ai, bi):
    """Series of log r_i = -2 atanh(tan(a t/2) tan(b t/2))."""
    tan_c = _taylor("tan", _z)
    lam = _lin(ai / 2).compose_entire(tan_c) * _lin(bi / 2).compose_entire(tan_c)
    return lam.compose_entire(_taylor("atanh", _z)) * (-2)


@functools.lru_cache(maxsize=None)
def derive_series():
    """Taylor coefficients (in t = sqrt K) of the Moebius single-spring quantities.

    Returns a dict with the coefficients c0, c2 of c_hat_1 = c0 + c2 t^2 + O(t^4) (every
    quantity is even in t, so the remainder is O(t^4) = O(K^2)),
    the g^e series, and the printed leading terms for comparison.
    """
    x = (1 - tau**2) / (1 + tau**2)                    # cos(beta_1)
    s = 2 * tau / (1 + tau**2)                         # sin(beta_1)
    u234 = _log_r(A[1], B[1]) + _log_r(A[2], B[2]) + _log_r(A[3], B[3])
    u_all = u234 + _log_r(A[0], B[0])
    exp_c = _taylor("exp", _z)
    R2 = (u234 * 2).compose_entire(exp_c)              # R^2 = exp(2u)
    # beta_2: tan(beta_2/2) = tau/R; alpha_hat = pi - beta_2
    den = (R2 + tau**2).inv()
    cos_b2 = (R2 - tau**2) * den
    sin_b2 = (u234).compose_entire(exp_c) * den * (2 * tau)
    c_ah, s_ah = -cos_b2, sin_b2
    # slit 1 Moebius: c_1 = a_1, d_1 = b_1
    a, b = A[0], B[0]
    Ca, Sa, Cb, Sb = _cos(a), _sin(a), _cos(b), _sin(b)
    Phi = c1hat_closed_form(Ca, Sa, Cb, Sb, Cb, Sb, c_ah, s_ah, _Ser.const(x), _Ser.const(s))
    coeff = [sp.factor(sp.cancel(Phi.coeff(k))) for k in range(ORDER + 1)]
    # solve cos(chat t) = Phi with chat = c0 + c2 t^2 (+ O(t^4))
    c0, c2 = sp.symbols("c0 c2")
    chat_t = _Ser([0, c0, 0, c2])
    lhs = chat_t.compose_entire(_taylor("cos", _z))
    eqs = [sp.expand(lhs.coeff(k) - coeff[k]) for k in range(ORDER + 1)]
    c0v = a if sp.simplify(eqs[2].subs(c0, a)) == 0 else None
    c2v = sp.factor(sp.solve(eqs[4].subs(c0, c0v), c2)[0]) if c0v is not None else None
    odd_zero = all(sp.simplify(coeff[k]) == 0 for k in range(1, ORDER + 1, 2))
    # printed coefficient of eq:hatc1b1: chat/b1 = c1/b1 - (1/2) sum a_i b_i K sin^2(beta_1)
    Sab = sum(A[i] * B[i] for i in range(4))
    printed_c2 = SERIES_PRINTED["eq:hatc1b1"] * Sab * b * s**2
    c2_diff = sp.simplify(sp.together(c2v - printed_c2)) if c2v is not None else None
    # g^e(x): tan(beta'/2) = tau / R_all
    Rall2 = (u_all * 2).compose_entire(exp_c)
    ge = (Rall2 - tau**2) * (Rall2 + tau**2).inv()
    ge_coeff = [sp.factor(sp.cancel(ge.coeff(k))) for k in range(ORDER + 1)]
    ge_c0_diff = sp.simplify(ge_coeff[0] - x)
    ge_c2_diff = sp.simplify(ge_coeff[2] - SERIES_PRINTED["eq:gcosbeta1"] * Sab * s**2)
    # E_S/(k_S b^2) = (1/2)(chat - c1)^2/b^2 = (1/2) c2^2 t^4 / b^2 + O(t^6)
    E4 = sp.factor(sp.simplify(c2v**2 / (2 * b**2)))
    printed_E4 = SERIES_PRINTED["eq:es"] * Sab**2 * s**4
    E4_diff = sp.simplify(E4 - printed_E4)
    # supl58: (1/2)(g^e - x)^2 = (1/2)(ge2 t^2 + ge4 t^4)^2
    G4 = sp.factor(sp.simplify(SERIES_PRINTED["supl58"] * ge_coeff[2] ** 2))
    supl_diff4 = sp.simplify(E4 - G4)
    return {"x": x, "s": s, "Phi_coeff": coeff, "odd_zero": odd_zero,
            "c0": c0v, "c2": c2v, "printed_c2": printed_c2, "c2_diff": c2_diff,
            "ge_coeff": ge_coeff, "ge_c0_diff": ge_c0_diff, "ge_c2_diff": ge_c2_diff,
            "E4": E4, "E4_diff": E4_diff, "G4": G4, "supl_diff4": supl_diff4, "u234": u234.c}
