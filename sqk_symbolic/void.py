"""Notation of the void F2 X1 F1 X2 and the paper's printed slit formulas (SM Sec. II).

Notation (package-wide): scaled lengths A = a sqrt(K), B = b sqrt(K), C, D in (0, pi);
angles alpha at F2, beta at X1, gamma at F1, delta at X2 of the void F2 X1 F1 X2.  In the
algebraic forms ``c_A = cos A``, ``s_A = sin A`` (relation ``c_A**2 + s_A**2 - 1``),
``x = cos(alpha)``, ``r = sin(alpha) = sqrt(1 - x**2)`` and ``W = sqrt(G2)``; plane side
lengths a, b, c, d (K = 0).  :data:`SYMBOLS` maps names to these symbols.

:data:`PRINTED` transcribes the paper's printed formulas (eq:supp-sp-cos-1 ... eq:kgbar and
the bracket of eq:supp-sp-ddg, eq:supp-sp-id, eq:supp-sp-dBeta-dAlpha-0, the value -1 of eq:cb,
eq:supp-cosalphai and the sign of eq:supp-sp-ddgi); the derivations of :mod:`sqk_symbolic.slit` are compared
with it.  :class:`Derivation` is what each derivation returns.  :func:`ddg_bracket` is the
bracket of eq:supp-sp-ddg in the sss / ssc quantities (eq:sss, eq:ssc), shared by the
spherical, ellipse and planar forms.  Re-exported by :mod:`sqk_symbolic.slit`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from .inputs import as_expr, check_term

__all__ = [
    "Derivation", "PRINTED", "SYMBOLS", "ddg_bracket", "ddg_bracket_cleared",
    "A", "B", "C", "D", "alpha", "beta", "gamma", "delta", "cA", "sA", "cB", "sB", "cC", "sC",
    "cD", "sD", "ca", "sa", "cb", "sb", "cg", "sg", "cd", "sd", "x", "r", "W", "pa", "pb", "pc", "pd",
]

# ---------------------------------------------------------------- symbols
A, B, C, D = sp.symbols("A B C D", positive=True)          # scaled side lengths
alpha, beta, gamma, delta = sp.symbols("alpha beta gamma delta", positive=True)
cA, sA, cB, sB, cC, sC, cD, sD = sp.symbols("c_A s_A c_B s_B c_C s_C c_D s_D", real=True)
ca, sa, cb, sb, cg, sg, cd, sd = sp.symbols(
    "c_alpha s_alpha c_beta s_beta c_gamma s_gamma c_delta s_delta", real=True)
x, r, W = sp.symbols("x r W", real=True)

SYMBOLS = dict(A=A, B=B, C=C, D=D, alpha=alpha, beta=beta, gamma=gamma, delta=delta,
               cA=cA, sA=sA, cB=cB, sB=sB, cC=cC, sC=sC, cD=cD, sD=sD, x=x, r=r, W=W)

_LEN_TRIG = {sp.cos(A): cA, sp.sin(A): sA, sp.cos(B): cB, sp.sin(B): sB,
             sp.cos(C): cC, sp.sin(C): sC, sp.cos(D): cD, sp.sin(D): sD}
_ANG_TRIG = {sp.cos(alpha): ca, sp.sin(alpha): sa, sp.cos(beta): cb, sp.sin(beta): sb,
             sp.cos(gamma): cg, sp.sin(gamma): sg, sp.cos(delta): cd, sp.sin(delta): sd}
_LEN_RELS = (cA**2 + sA**2 - 1, cB**2 + sB**2 - 1, cC**2 + sC**2 - 1, cD**2 + sD**2 - 1)
_LEN_GENS = (sA, sB, sC, sD, cA, cB, cC, cD)


def _alg(expr):
    """sin/cos (and tan, cot) of lengths and angles -> algebraic variables."""
    expr = as_expr(expr, "expr")
    for v in (A, B, C, D, alpha, beta, gamma, delta):
        expr = expr.subs({sp.cot(v): sp.cos(v) / sp.sin(v), sp.tan(v): sp.sin(v) / sp.cos(v)})
    return expr.xreplace(_LEN_TRIG).xreplace(_ANG_TRIG)


@dataclass(frozen=True)
class Derivation:
    """Outcome of one derivation: ``status`` in proved/checked/erratum/failed."""

    status: str
    method: str
    lines: tuple
    data: dict = field(default_factory=dict, compare=False, hash=False)


def _ok(flag):
    return "proved" if flag else "failed"


# ---------------------------------------------------------------- printed equations
def _printed():
    cosA, sinA, cosB, sinB = sp.cos(A), sp.sin(A), sp.cos(B), sp.sin(B)
    cosC, sinC, cosD, sinD = sp.cos(C), sp.sin(C), sp.cos(D), sp.sin(D)
    tA, tD = sp.tan(A / 2), sp.tan(D / 2)
    P = {}
    P["eq:supp-sp-cos-1"] = (cosA * cosD + sinA * sinD * sp.cos(alpha),
                             cosB * cosC + sinB * sinC * sp.cos(gamma))
    P["eq:supp-sp-cos-2"] = (cosA * cosB + sinA * sinB * sp.cos(beta),
                             cosC * cosD + sinC * sinD * sp.cos(delta))
    P["eq:supp-sp-dAlpha-dGamma"] = sinA * sinD * sp.sin(alpha) / (sinB * sinC * sp.sin(gamma))
    P["eq:supp-sp-dBeta-dDelta"] = sinA * sinB * sp.sin(beta) / (sinC * sinD * sp.sin(delta))
    P["eq:supp-tanSalpha2"] = tA * tD * sp.sin(alpha) / (1 + tA * tD * sp.cos(alpha))
    P["eq:supp-sp-dS_alpha"] = (cosA + cosD) / (sinA * sinD * sp.cos(alpha) + cosA * cosD + 1)
    P["eq:supp-sp-dS_gamma"] = (cosB + cosC) / (sinB * sinC * sp.cos(gamma) + cosB * cosC + 1)
    E = sp.Symbol("E", positive=True)          # e sqrt K, the diagonal X1X2
    P["sp-cos-1-args"] = (E, (cosC - cosB * sp.cos(E)) / (sinB * sp.sin(E)),
                          (cosD - cosA * sp.cos(E)) / (sinA * sp.sin(E)))
    P["eq:supp-sp-dBeta-dAlpha"] = -sinD * sp.sin(delta) / (sinB * sp.sin(gamma))
    P["eq:supp-sp-dg"] = -sinD * sp.sin(beta) * sp.sin(delta) / (sinB * sp.sin(alpha) * sp.sin(gamma))
    P["eq:sp-dfi"] = sinD * sp.sin(beta) * sp.sin(delta) / (sinB * sp.sin(alpha) * sp.sin(gamma))
    P["eq:kgbar"] = (sp.sin(beta) * sp.sin(delta) * sinD
                     / (sp.sin(alpha)**2 * sp.sin(gamma)**2 * sinB**2 * sinC))
    P["eq:supp-sp-ddg-bracket"] = (-sinA * sinD * sp.sin(alpha) * sp.cot(gamma)
                                   - sinB * sinC * sp.sin(gamma) * sp.cot(alpha)
                                   - sinA * sinB * sp.sin(beta) * sp.cot(delta)
                                   - sinC * sinD * sp.sin(delta) * sp.cot(beta))
    KSa, KSg = sp.symbols("KS_alpha KS_gamma")  # K S_alpha, K S_gamma (triangle areas)
    P["eq:supp-sp-id"] = (alpha + beta + gamma + delta, 2 * sp.pi + KSa + KSg)
    Ab, Bb, db = sp.symbols("A_ B_ beta_prime")  # A(alpha, K), B(gamma, K), d beta/d alpha
    P["eq:supp-sp-dBeta-dAlpha-0"] = (db + P["eq:supp-sp-dBeta-dDelta"] * db + Ab
                                      + Bb * P["eq:supp-sp-dAlpha-dGamma"])
    P["eq:cb"] = sp.Integer(-1)                   # gbar(1) = cos(pi) at the compact state
    P["eq:supp-cosalphai"] = sp.pi - sp.Symbol("beta_next")   # alpha_i = pi - beta_{i+1}
    P["eq:supp-sp-ddgi"] = sp.Integer(1)          # g_i''(y) = (+1) gbar''(-y)
    return P


#: The paper's printed formulas, transcribed (compared against the derivations below).
PRINTED = _printed()


def _terms(*values):
    """The bracket templates only add, multiply and divide: SymPy expressions and real numbers
    (not converted, so mpmath values stay mpmath); anything else raises ValueError."""
    names = ("S_alpha", "S_beta", "S_gamma", "S_delta", "C_alpha", "C_beta", "C_gamma", "C_delta")
    for name, v in zip(names, values):
        check_term(v, name, "real numbers or SymPy expressions")


def ddg_bracket(S_alpha, S_beta, S_gamma, S_delta, C_alpha, C_beta, C_gamma, C_delta):
    """The bracket of eq:supp-sp-ddg written with the sss / ssc quantities (eq:sss, eq:ssc):

    ``S_alpha = sin A sin D sin(alpha)``, ``C_alpha = sin A sin D cos(alpha)``,
    ``S_beta = sin A sin B sin(beta)``, ``S_gamma = sin B sin C sin(gamma)``,
    ``S_delta = sin C sin D sin(delta)`` (and the C's likewise with cos).  Since
    ``cot(gamma) = C_gamma / S_gamma`` etc., the bracket is

        -S_alpha C_gamma/S_gamma - S_gamma C_alpha/S_alpha - S_beta C_delta/S_delta - S_delta C_beta/S_beta.
    """
    _terms(S_alpha, S_beta, S_gamma, S_delta, C_alpha, C_beta, C_gamma, C_delta)
    return (-S_alpha * C_gamma / S_gamma - S_gamma * C_alpha / S_alpha
            - S_beta * C_delta / S_delta - S_delta * C_beta / S_beta)


def ddg_bracket_cleared(S_alpha, S_beta, S_gamma, S_delta, C_alpha, C_beta, C_gamma, C_delta):
    """:func:`ddg_bracket` over the common denominator: ``(Sigma, S_alpha S_beta S_gamma S_delta)``
    with ``bracket = -Sigma / (S_alpha S_beta S_gamma S_delta)``.

    The polynomial form lets exact reductions (eq:supp-sp-ddgp, eq:supp-pl-ddgp) avoid
    rational functions.  The tests check it against :func:`ddg_bracket`.
    """
    _terms(S_alpha, S_beta, S_gamma, S_delta, C_alpha, C_beta, C_gamma, C_delta)
    Sa, Sb, Sg, Sd = S_alpha, S_beta, S_gamma, S_delta
    sigma = (Sa**2 * C_gamma + Sg**2 * C_alpha) * Sb * Sd + (Sb**2 * C_delta + Sd**2 * C_beta) * Sa * Sg
    return sigma, Sa * Sb * Sg * Sd



pa, pb, pc, pd = sp.symbols("a b c d", positive=True)     # planar (K = 0) side lengths
SYMBOLS.update(pa=pa, pb=pb, pc=pc, pd=pd)
