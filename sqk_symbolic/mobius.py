"""The Moebius loop: slits with equal opposite sides, a = c and b = d (SM Sec. III end).

With ``c = a`` and ``d = b`` the void ``F2 X1 F1 X2`` is a *spherical parallelogram*: it is
mapped onto itself by the half-turn about the midpoint ``M`` of the diagonal ``X1 X2``
(``F2 <-> F1``, ``X1 <-> X2``).  Everything below is exact:

* the cosine rules (eq:supp-sp-cos-1, eq:supp-sp-cos-2) reduce to ``cos(alpha) = cos(gamma)``
  and ``cos(beta) = cos(delta)`` identically;
* ``cos(beta) = -sin(K S_alpha) sin(alpha) - cos(K S_alpha) cos(alpha)``
  (eq:supp-sp-cosBeta_i);
* one slit maps ``x = cos(beta_{i+1})`` to ``cos(beta_i) = g^e_i(x)`` by a Moebius map
  (eq:gei, eq:sp-gei-para) whose matrix is ``[[P+Q, P-Q], [P-Q, P+Q]]`` with
  ``P = cos^2((A+B)/2)``, ``Q = cos^2((A-B)/2)`` (scaled lengths ``A = a sqrt(K)``);
* in the variable ``y = (1+x)/(1-x) = cot^2(beta/2)`` the map is ``y -> (P/Q) y``, so
  compositions multiply the ``P``'s and the ``Q``'s (eq:sp-ge-para, eq:sp-para-loop).

Public functions: :func:`mobius_PQ`, :func:`mobius_map` (one slit) and :func:`mobius_loop`
(four slits).  They also take K < 0, where ``P = cosh^2((A_h+B_h)/2)``,
``Q = cosh^2((A_h-B_h)/2)`` with ``A_h = a sqrt(-K)`` (proved in
:mod:`sqk_symbolic.hyperbolic_loop`).  The derivations used by ``proofs/mobius.py`` are the
cached functions ``derive_*``.

>>> import sympy as sp
>>> x = sp.Symbol("x")
>>> sp.simplify(mobius_loop([(1, 1)] * 4, 0, x))
x
"""
from __future__ import annotations

import functools

import sympy as sp

from .algebra import reduce_to_zero
from .inputs import as_exact

__all__ = [
    "mobius_PQ",
    "mobius_map",
    "mobius_loop",
    "mobius_matrix",
    "SIDES",
    "gei_printed",
    "cosbeta_printed",
    "half_turn",
]

x = sp.Symbol("x", real=True)
a, b, K = sp.symbols("a b K", positive=True)


# ----------------------------------------------------------------------------------------
# Public constructors
# ----------------------------------------------------------------------------------------

def as_sympy(name, v, allowed):
    """A user value as a SymPy object (:func:`sqk_symbolic.inputs.as_exact`): numbers, SymPy
    expressions and symbols as they are, text only through the safe grammar of
    :func:`numeric.input.parse.parse_exact` (never evaluated).  None, bools, NaN, infinities,
    complex numbers, other objects and non-numeric text raise ValueError naming ``name`` and
    the ``allowed`` range."""
    return as_exact(v, name, allowed)


def _sign30(v):
    """Sign of a real number expression, decided at 30 digits (0 if |v| < 1e-25)."""
    val = v.evalf(30)
    if abs(val) < sp.Float(10, 30) ** -25:
        return 0
    return 1 if val > 0 else -1


def _sign(v):
    """Sign of a real number expression: SymPy's assumptions, else decided at 30 digits."""
    return 1 if v.is_positive else (0 if v.is_zero else (-1 if v.is_negative else _sign30(v)))


def _check_side(name, v):
    """A side length: a positive number, or an expression with symbols (accepted as it is)."""
    v = as_sympy(name, v, "(0, pi/sqrt(K)) on the sphere, (0, inf) for K <= 0")
    if not v.free_symbols and _sign(v) != 1:
        raise ValueError(f"{name} must be > 0, got {v}")
    return v


def _check_pair(i, pair, Kv):
    try:
        av, bv = pair
    except (TypeError, ValueError):
        raise ValueError(f"slit {i}: expected a pair (a, b) of side lengths, got {pair!r}") from None
    av = _check_side(f"a_{i}", av)
    bv = _check_side(f"b_{i}", bv)
    if not (av.free_symbols or bv.free_symbols or Kv.free_symbols) and _sign(Kv) > 0:
        # on the sphere the whole slit F2 F1 is a minor arc: (a + b) sqrt(K) < pi (then P > 0)
        if not bool(((av + bv) * sp.sqrt(Kv) - sp.pi).evalf(30) < 0):
            raise ValueError(f"slit {i}: a + b must be < pi/sqrt(K) = {sp.N(sp.pi / sp.sqrt(Kv), 8)}, "
                             f"got a + b = {av + bv}, K = {Kv} (then P = cos^2((a+b) sqrt(K)/2) > 0)")
    return av, bv


def _check_x(xv):
    xv = as_sympy("x = cos(beta)", xv, "[-1, 1]")
    if not xv.free_symbols:
        if not bool(sp.Abs(xv).evalf(30) <= 1):
            raise ValueError(f"x = cos(beta) must lie in [-1, 1], got {xv}")
    return xv


def _check_curvature(Kv):
    """K as a SymPy value: any real number (sphere K > 0, plane K = 0, hyperbolic sheet K < 0)
    or an expression with symbols."""
    return as_sympy("K", Kv, "(-inf, inf) (sphere K > 0, plane K = 0, hyperbolic sheet K < 0)")


def _pq(av, bv, Kv):
    """(P_i, Q_i) of one checked slit: cos^2((a +- b) sqrt(K)/2) for K >= 0 or symbolic K,
    cosh^2((a +- b) sqrt(-K)/2) for K < 0 (hyperbolic.mobius_loop)."""
    if not Kv.free_symbols and _sign(Kv) < 0:
        r = sp.sqrt(-Kv)
        return sp.cosh((av + bv) * r / 2) ** 2, sp.cosh((av - bv) * r / 2) ** 2
    r = sp.sqrt(Kv)
    return sp.cos((av + bv) * r / 2) ** 2, sp.cos((av - bv) * r / 2) ** 2


def mobius_PQ(av, bv, Kv):
    """``(P, Q)`` of one slit (eq:sp-gei-para): ``(cos^2((a+b) sqrt(K)/2), cos^2((a-b) sqrt(K)/2))``
    on the sphere and the plane, ``(cosh^2((a+b) sqrt(-K)/2), cosh^2((a-b) sqrt(-K)/2))`` for
    K < 0 (proof step hyperbolic.mobius_loop)."""
    Kv = _check_curvature(Kv)
    av, bv = _check_pair(1, (av, bv), Kv)
    return _pq(av, bv, Kv)


def mobius_matrix(P, Q):
    """The 2x2 matrix of ``x -> ((P+Q)x + (P-Q)) / ((P+Q) + (P-Q)x)`` (eq:sp-ge-para).

    ``P``, ``Q``: real numbers or SymPy expressions (symbols allowed), converted by
    :func:`sqk_symbolic.inputs.as_exact`."""
    P = as_exact(P, "P", "real numbers or expressions (P = cos^2((a+b) sqrt(K)/2) > 0)")
    Q = as_exact(Q, "Q", "real numbers or expressions (Q = cos^2((a-b) sqrt(K)/2) > 0)")
    return sp.Matrix([[P + Q, P - Q], [P - Q, P + Q]])


def _apply(P, Q, xv):
    return ((P + Q) * xv + (P - Q)) / ((P + Q) + (P - Q) * xv)


def mobius_map(av, bv, Kv, xv):
    """``g^e_i(x)``: ``cos(beta_i)`` from ``x = cos(beta_{i+1})`` for a slit with ``c = a``,
    ``d = b`` (eq:gei / eq:sp-gei-para).  Exact SymPy expression.

    Domain: ``a, b > 0``, any real ``K`` with ``(a + b) sqrt(K) < pi`` for ``K > 0``, ``x`` in
    ``[-1, 1]`` (numbers are checked, symbols are accepted as they are).
    """
    P, Q = mobius_PQ(av, bv, Kv)
    return _apply(P, Q, _check_x(xv))


def mobius_loop(pairs, Kv, xv):
    """The Moebius loop function ``g^e = g^e_1 o g^e_2 o g^e_3 o g^e_4`` (eq:sp-para-loop).

    ``pairs`` are the ``(a_i, b_i)`` of C_1..C_4 (with ``c_i = a_i``, ``d_i = b_i``; like
    :func:`sqk_symbolic.loop.loop_function`, any nonempty sequence is accepted and composed
    with the first pair outermost), any real ``K`` (P_i, Q_i as in :func:`mobius_PQ`: cosh^2
    for K < 0), ``x = cos(beta_1)`` in ``[-1, 1]``.  Returns the exact expression
    ``((P+Q)x + (P-Q)) / ((P+Q) + (P-Q)x)``, ``P = prod P_i``, ``Q = prod Q_i``.  Raises
    ``ValueError`` for an empty sequence or values outside the domain.

    >>> import sympy as sp
    >>> mobius_loop([(1, 1)] * 4, 1, -1)
    -1
    """
    try:
        pairs = list(pairs)
    except TypeError:
        raise ValueError("pairs must be a sequence of (a, b) pairs") from None
    if not pairs:
        raise ValueError("mobius_loop needs at least one (a, b) pair (four for a 3x3 tessellation)")
    Kv = _check_curvature(Kv)
    xv = _check_x(xv)
    P, Q = sp.Integer(1), sp.Integer(1)
    for i, pair in enumerate(pairs, start=1):
        p_i, q_i = _pq(*_check_pair(i, pair, Kv), Kv)
        P, Q = P * p_i, Q * q_i
    return _apply(P, Q, xv)


# ----------------------------------------------------------------------------------------
# Derivations (cached; each returns what a proof step prints)
# ----------------------------------------------------------------------------------------

# algebraic variables: c_A = cos(a sqrt K), s_A = sin(a sqrt K), likewise B; alpha angle
cA, sA, cB, sB = sp.symbols("c_A s_A c_B s_B", real=True)
ca, sa = sp.symbols("c_alpha s_alpha", real=True)
cg, cbt, cdl = sp.symbols("c_gamma c_beta c_delta", real=True)
tA, tB = sp.symbols("t_A t_B", positive=True)      # tan(A/2), tan(B/2)
sig = sp.Symbol("sigma", positive=True)            # sin(alpha) = sqrt(1 - x^2)
TRIG = (cA**2 + sA**2 - 1, cB**2 + sB**2 - 1)


#: the hypothesis c = a, d = b: (cos, sin) of the scaled sides C and D
SIDES = {"C": (cA, sA), "D": (cB, sB)}


def gei_printed(xv, c_A, s_A, c_B, s_B):
    """eq:gei as printed: [x (1 + c_A c_B) - s_A s_B] / [(1 + c_A c_B) - x s_A s_B]."""
    return (xv * (1 + c_A * c_B) - s_A * s_B) / ((1 + c_A * c_B) - xv * s_A * s_B)


def cosbeta_printed(sin_KS, cos_KS, s_alpha, c_alpha):
    """eq:supp-sp-cosBeta_i as printed: -sin(K S_alpha) sin(alpha) - cos(K S_alpha) cos(alpha)."""
    return -sin_KS * s_alpha - cos_KS * c_alpha


def half_turn(P, msum, m2):
    """The half-turn image 2 (P.m) m - P of P about m = msum/|msum| (m2 = |msum|^2)."""
    return (2 * P.dot(msum) / m2) * msum - P


def _half(t):
    """(cos, sin) of an angle in terms of the tangent of its half."""
    return (1 - t**2) / (1 + t**2), 2 * t / (1 + t**2)


@functools.lru_cache(maxsize=None)
def derive_symmetric_angles():
    """Cosine rules with c = a, d = b: differences of the two sides."""
    (cC, sC), (cD, sD) = SIDES["C"], SIDES["D"]
    # eq:supp-sp-cos-1 (diagonal X1X2) with C = A, D = B
    lhs1 = cA * cD + sA * sD * ca
    rhs1 = cB * cC + sB * sC * cg
    # eq:supp-sp-cos-2 (diagonal F1F2)
    lhs2 = cA * cB + sA * sB * cbt
    rhs2 = cC * cD + sC * sD * cdl
    d1 = sp.factor(lhs1 - rhs1)
    d2 = sp.factor(lhs2 - rhs2)
    return d1, d2


@functools.lru_cache(maxsize=None)
def derive_half_turn():
    """cos(beta) of the parallelogram from the half-turn about the midpoint of X1X2.

    F2 = north pole, X1 at arc A on meridian 0, X2 at arc B on meridian alpha (sides
    a = |F2X1|, d = b = |F2X2|).  F1 = 2 (F2.m) m - F2 with m = (X1+X2)/|X1+X2|.
    Returns (F2.F1 as an expression, cos(beta) from eq:supp-sp-cos-2 at X1, the Moebius form,
    the reduction certificate, the side certificate n.F1 = -n.F2).
    """
    F2 = sp.Matrix([0, 0, 1])
    X1 = sp.Matrix([sA, 0, cA])
    X2 = sp.Matrix([sB * ca, sB * sa, cB])
    msum = X1 + X2
    m2 = sp.expand(msum.dot(msum))                      # = 2 + 2 X1.X2
    F2m2 = sp.expand(F2.dot(msum) ** 2)                 # (F2.msum)^2
    F1 = half_turn(F2, msum, m2)                        # half-turn image of F2
    F2F1 = sp.together(F2.dot(F1))
    X1F1 = sp.together(X1.dot(F1))
    X2F1 = sp.together(X2.dot(F1))
    rel = TRIG + (ca**2 + sa**2 - 1,)
    gens = (sA, sB, sa, cA, cB, ca)
    # side lengths of the image: |X1 F1| = b (cos = c_B), |X2 F1| = a (cos = c_A)
    side_b = reduce_to_zero(X1F1 - cB, rel, gens)
    side_a = reduce_to_zero(X2F1 - cA, rel, gens)
    # cos(beta) at X1 from the triangle F2 X1 F1 (eq:supp-sp-cos-2 solved for cos beta)
    cos_beta = (F2F1 - cA * cB) / (sA * sB)
    xx = -ca  # x = cos(beta_{i+1}) = -cos(alpha_i)
    gei = gei_printed(xx, cA, sA, cB, sB)
    red = reduce_to_zero(cos_beta - gei, rel, gens)
    # F1 on the far side of the plane O X1 X2 (convex void): n.F1 = -n.F2
    n = X1.cross(X2)
    side = reduce_to_zero(n.dot(F1) + n.dot(F2), rel, gens)
    # X1 and X2 on opposite sides of the plane O F2 F1: (F2 x F1).X1 = -(F2 x F1).X2
    n2 = F2.cross(F1)
    side2 = reduce_to_zero(n2.dot(X1) + n2.dot(X2), rel, gens)
    return {"m2": m2, "F2m2": F2m2, "side_a": side_a, "side_b": side_b, "gei": gei,
            "reduction": red, "far_side": side, "diag_side": side2,
            "n_dot_F2": sp.factor(n.dot(F2))}


@functools.lru_cache(maxsize=None)
def derive_cosbeta_from_area():
    """eq:supp-sp-cosBeta_i with the area formula eq:supp-tanSalpha2 gives eq:gei.

    Half-angle variables t_A = tan(A/2), t_B = tan(B/2); cos(alpha) = -x,
    sin(alpha) = sigma with sigma^2 = 1 - x^2.  Returns the reduction certificates of
    (i) the printed eq:supp-sp-cosBeta_i composed with the area formula minus eq:gei and
    (ii) eq:gei minus eq:sp-gei-para.
    """
    lam = tA * tB
    tau = lam * sig / (1 + lam * (-x))                 # tan(K S_alpha / 2), alpha: cos = -x
    cosKS = (1 - tau**2) / (1 + tau**2)                # eq:supp-sp-cosSAlpha
    sinKS = 2 * tau / (1 + tau**2)                     # eq:supp-sp-sinSAlpha
    cos_beta = cosbeta_printed(sinKS, cosKS, sig, -x)  # eq:supp-sp-cosBeta_i as printed
    cAh, sAh = _half(tA)
    cBh, sBh = _half(tB)
    gei = gei_printed(x, cAh, sAh, cBh, sBh)
    rel = (sig**2 - (1 - x**2),)
    red1 = reduce_to_zero(cos_beta - gei, rel, (sig, x, tA, tB))
    # eq:sp-gei-para: P = cos^2((A+B)/2), Q = cos^2((A-B)/2) in half-angle tangents:
    # cos((A +- B)/2) = cos(A/2) cos(B/2) (1 -+ t_A t_B), cos^2(A/2) = 1/(1 + t_A^2)
    C2 = 1 / ((1 + tA**2) * (1 + tB**2))
    P = C2 * (1 - lam) ** 2
    Q = C2 * (1 + lam) ** 2
    para = _apply(P, Q, x)
    red2 = reduce_to_zero(gei - para, (), (x, tA, tB))
    # check the half-angle forms of P and Q themselves
    Ah, Bh = sp.symbols("A_h B_h", positive=True)
    Pcheck = sp.simplify(sp.expand_trig(sp.cos(Ah + Bh) ** 2 - sp.cos(Ah) ** 2 * sp.cos(Bh) ** 2
                                        * (1 - sp.tan(Ah) * sp.tan(Bh)) ** 2))
    Qcheck = sp.simplify(sp.expand_trig(sp.cos(Ah - Bh) ** 2 - sp.cos(Ah) ** 2 * sp.cos(Bh) ** 2
                                        * (1 + sp.tan(Ah) * sp.tan(Bh)) ** 2))
    # the y = cot^2(beta/2) form: y_i = (P/Q) y_{i+1}
    y = (1 + x) / (1 - x)
    gy = (1 + para) / (1 - para)
    red3 = reduce_to_zero(gy - (P / Q) * y, (), (x, tA, tB))
    return {"area": red1, "para": red2, "P_half": Pcheck, "Q_half": Qcheck, "cot2": red3,
            "ratio": sp.factor(P / Q)}


@functools.lru_cache(maxsize=None)
def derive_composition():
    """eq:sp-ge-para: matrix product and the composed rational function, exactly."""
    Pi, Qi, Pj, Qj = sp.symbols("P_i Q_i P_j Q_j", positive=True)
    Mi, Mj = mobius_matrix(Pi, Qi), mobius_matrix(Pj, Qj)
    prod = (Mi * Mj).applyfunc(sp.expand)
    target = 2 * mobius_matrix(Pi * Pj, Qi * Qj).applyfunc(sp.expand)
    mat_diff = (prod - target).applyfunc(sp.expand)
    comp = _apply(Pi, Qi, _apply(Pj, Qj, x))
    printed = _apply(Pi * Pj, Qi * Qj, x)
    red = reduce_to_zero(comp - printed, (), (x, Pi, Qi, Pj, Qj))
    # eigen-decomposition: M = S diag(2P, 2Q) S^-1 with S = [[1, 1], [1, -1]]
    S = sp.Matrix([[1, 1], [1, -1]])
    diag = (S.inv() * Mi * S).applyfunc(sp.simplify)
    return {"product": prod, "mat_diff": mat_diff, "reduction": red, "diag": diag}


@functools.lru_cache(maxsize=None)
def derive_loop():
    """Loop of four slits: the fourfold composition equals eq:sp-para-loop; fixed points."""
    Ps = sp.symbols("P_1:5", positive=True)
    Qs = sp.symbols("Q_1:5", positive=True)
    y = x
    for Pi, Qi in reversed(list(zip(Ps, Qs))):          # g4 acts first
        y = _apply(Pi, Qi, y)
    P = sp.Mul(*Ps)
    Q = sp.Mul(*Qs)
    loop = _apply(P, Q, x)
    red = reduce_to_zero(y - loop, (), (x,) + Ps + Qs)
    Ps_, Qs_ = sp.symbols("P Q", positive=True)
    fixed = sp.factor(sp.numer(sp.together(_apply(Ps_, Qs_, x) - x)))
    den = sp.factor(sp.denom(sp.together(_apply(Ps_, Qs_, x) - x)))
    identity = sp.simplify(_apply(Ps_, Ps_, x))
    deriv = sp.factor(sp.diff(_apply(Ps_, Qs_, x), x))
    return {"reduction": red, "fixed_numerator": fixed, "fixed_denominator": den,
            "identity_when_equal": identity, "derivative": deriv}


@functools.lru_cache(maxsize=None)
def derive_converse():
    """Linear algebra of the converse of Corollary 1 and the collinear case analysis.

    At the second compact state every void has beta = 0 and alpha = pi: the four vertices
    lie on one great circle.  Parametrize it by the angle from F2: X1 at -A, X2 at +D (alpha
    = pi), F1 on the ray from X1 through F2 (beta = 0) at -A + B.  The arc |F1 X2| = C is the
    distance of the angle D + A - B, which lies in (-pi, 2 pi); the three branches of the
    distance on the circle give three linear equations; with A + B = C + D only the first
    is consistent with 0 < A, B, C, D < pi.
    """
    A, B, C, D = sp.symbols("A B C D", positive=True)
    closed = sp.Eq(A + B, C + D)                        # compact state cos(beta) = -1
    branches = {
        "C = D + A - B": sp.Eq(C, D + A - B),
        "C = -(D + A - B)": sp.Eq(C, -(D + A - B)),
        "C = 2 pi - (D + A - B)": sp.Eq(C, 2 * sp.pi - (D + A - B)),
    }
    out = {}
    for name, eq in branches.items():
        sol = sp.solve([closed, eq], [C, D], dict=True)
        out[name] = sol
    sol_main = sp.solve([sp.Eq(A + B, C + D), sp.Eq(A + D, B + C)], [C, D], dict=True)
    return {"branches": out, "main": sol_main}

