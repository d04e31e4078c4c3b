"""Lemma ``slit``: geometry of a single slit (SM Sec. II and the start of Sec. III).

Every step calls a cached derivation of :mod:`sqk_symbolic.slit` and prints it.  Run with
``python -m proofs slit --no-times``.
"""
from __future__ import annotations

from proofs.core import Lemma, Outcome
from sqk_symbolic import slit as S

LEMMA = Lemma(
    "slit", "Geometry of a single slit (SM Sec. II)",
    intro=("The void F2 X1 F1 X2 (sides a, b, c, d, angles alpha, beta, gamma, delta; scaled "
           "lengths A = a sqrt(K), ...).  Each formula is derived (3D unit vectors, triangle "
           "excess, implicit differentiation, the explicit diagonal construction) and compared "
           "with the printed equation.  Algebraic variables: c_X = cos X, s_X = sin X with "
           "c_X^2 + s_X^2 = 1; x = cos(alpha), r = sin(alpha) = sqrt(1 - x^2), "
           "W = sin B sin C sin(gamma) = sqrt(G2).  Assumed: Girard's theorem (area of a "
           "geodesic triangle = angle excess / K) and convexity of the void."),
)


def _out(d):
    return Outcome(d.status, d.method, list(d.lines))


def _step(step_id, equation, claim, fn):
    LEMMA.step(step_id, equation=equation, claim=claim)(lambda: _out(fn()))


_step("slit.cos1", "eq:supp-sp-cos-1",
      "cos A cos D + sin A sin D cos(alpha) = cos B cos C + sin B sin C cos(gamma) (both = cos e sqrt K)",
      S.cos1)
_step("slit.cos2", "eq:supp-sp-cos-2",
      "cos A cos B + sin A sin B cos(beta) = cos C cos D + sin C sin D cos(delta) (both = cos 2f sqrt K)",
      S.cos2)
_step("slit.dgamma", "eq:supp-sp-dAlpha-dGamma",
      "d gamma/d alpha = sin A sin D sin(alpha) / (sin B sin C sin(gamma))", S.dgamma)
_step("slit.ddelta", "eq:supp-sp-dBeta-dDelta",
      "d delta/d beta = sin A sin B sin(beta) / (sin C sin D sin(delta))", S.ddelta)
_step("slit.area", "eq:supp-tanSalpha2",
      "tan(K S_alpha/2) = tan(A/2) tan(D/2) sin(alpha) / (1 + tan(A/2) tan(D/2) cos(alpha)); "
      "also eq:supp-sp-sinSAlpha, -cosSAlpha, -tanSAlpha", S.area)
_step("slit.A", "eq:supp-sp-dS_alpha",
      "A(alpha, K) = 1 - d(K S_alpha)/d alpha = (cos A + cos D)/(sin A sin D cos(alpha) + cos A cos D + 1); "
      "also eq:supp-sp-dSAlpha", S.A_form)
_step("slit.B", "eq:supp-sp-dS_gamma",
      "B(gamma, K) = 1 - d(K S_gamma)/d gamma = (cos B + cos C)/(sin B sin C cos(gamma) + cos B cos C + 1)",
      S.B_form)
_step("slit.anglesum", "eq:supp-sp-id",
      "alpha + beta + gamma + delta = 2 pi + K S_alpha + K S_gamma (and eq:supp-sp-d-id)", S.anglesum)
_step("slit.dbeta0", "eq:supp-sp-dBeta-dAlpha-0",
      "beta' + (d delta/d beta) beta' + A + B (d gamma/d alpha) = 0", S.dbeta0)
_step("slit.id2", "eq:supp-sp-id-2",
      "(S_delta + S_beta) / (B S_alpha + A S_gamma) = 1 with S = sin sin sin (eq:sss), "
      "for every convex void", S.id2)
_step("slit.dbeta", "eq:supp-sp-dBeta-dAlpha",
      "d beta/d alpha = -sin D sin(delta) / (sin B sin(gamma))", S.dbeta)
_step("slit.gbar", "sp-cos-1",
      "cos(beta) = gbar(cos alpha) = cos(arccos[..] + arccos[..]), explicit algebraic form in x", S.gbar_form)
_step("slit.compact", "eq:cb",
      "gbar(1) = -1 when a + b = c + d (undeployed state alpha = 0, beta = pi)", S.compact_state)
_step("slit.gbar_prime", "eq:supp-sp-dg",
      "gbar' = d cos(beta)/d cos(alpha) = -sin D sin(beta) sin(delta) / (sin B sin(alpha) sin(gamma))",
      S.gbar_prime_form)
_step("slit.gi", "eq:supp-sp-gi", "g_i(cos beta_{i+1}) = gbar(-cos beta_{i+1}; a_i, b_i, c_i, d_i, K)", S.gi)
_step("slit.dgi", "eq:supp-sp-dgi",
      "g_i'(y) = -gbar'(-y) = sin D_i sin(beta_i) sin(delta_i)/(sin B_i sin(alpha_i) sin(gamma_i)) > 0 "
      "(main text eq:sp-dfi)", S.dgi)
_step("slit.ddg", "eq:supp-sp-ddg",
      "gbar'' = kbar_g [-S_alpha cot(gamma) - S_gamma cot(alpha) - S_beta cot(delta) - S_delta cot(beta)]",
      S.ddg)
_step("slit.kgbar", "eq:kgbar",
      "kbar_g = sin(beta) sin(delta) sin D / (sin^2(alpha) sin^2(gamma) sin^2 B sin C) > 0", S.kgbar)
_step("slit.ddgi", "eq:supp-sp-ddgi", "g_i''(y) = gbar''(-y)", S.ddgi)
_step("slit.planar", None,
      "K = 0: the plane forms of gbar, gbar', gbar'' used by sqk_symbolic.loop (plane cosine rules) "
      "are the K -> 0 limit of the above, consistent, and gbar' = d gbar/dx, gbar'' = d gbar'/dx",
      S.planar_check)


# The proof graph: the steps whose results each step uses (see proofs.graph).  A step's status
# is the weakest of its own check and of every step it cites.
for _sid, _cites in {
    "slit.dgamma": ["slit.cos1"],
    "slit.ddelta": ["slit.cos2"],
    "slit.A": ["slit.area"],
    "slit.B": ["slit.area"],
    "slit.anglesum": ["slit.area"],
    "slit.dbeta0": ["slit.anglesum", "slit.dgamma", "slit.ddelta", "slit.A", "slit.B"],
    "slit.id2": ["slit.A", "slit.B"],
    "slit.dbeta": ["slit.dbeta0", "slit.id2"],
    "slit.gbar": ["slit.cos1", "slit.cos2"],
    "slit.compact": ["slit.gbar"],
    "slit.gbar_prime": ["slit.gbar", "slit.dbeta"],
    "slit.gi": ["slit.gbar"],
    "slit.dgi": ["slit.gi", "slit.gbar_prime"],
    "slit.ddg": ["slit.gbar_prime", "slit.dbeta", "slit.dgamma", "slit.ddelta"],
    "slit.kgbar": ["slit.ddg"],
    "slit.ddgi": ["slit.gi", "slit.ddg"],
    "slit.planar": ["slit.gbar", "slit.gbar_prime", "slit.ddg"],
}.items():
    LEMMA.cite(_sid, _cites)
