"""Mutation check of the proof steps (``python -m proofs --mutants``).

Every step whose status is ``proved`` or ``erratum`` in a normal run has at least one registered
:class:`Mutant`: a perturbation of the formula or hypothesis the step is about (a sign flipped,
a coefficient changed, a factor dropped, a hypothesis weakened), made in the transcription the
step reads at run time -- :data:`sqk_symbolic.void.PRINTED`, a module-level constant or a
formula function of the lemma scripts and of :mod:`sqk_symbolic` -- never in a checker.  For an
erratum step the mutant perturbs the corrected (proved) form.

A mutant is *caught* when the step's own check fails under it (an exception inside the step
counts as failed).  The run (:func:`run_mutants`):

1. one normal run gives the own status of every step (the baseline);
2. for each mutant: clear the caches, apply the patch, clear the caches again, run only the
   mutated step's function, restore, clear the caches; the derivations are
   ``functools.lru_cache``'d and the convexity and planar scripts keep a ``_STATUS`` table of
   the statuses of their steps, so both are cleared (the tables are restored afterwards);
3. with :func:`proofs.core.combine` and the baseline own statuses of every other step, the
   statuses of all steps that rest on the mutated one follow; each of the conclusions
   :data:`CONCLUSIONS` that rests on it must turn failed.

A mutant that survives, or a proved/erratum step without a mutant, makes the run fail
(exit status 1).  Steps whose own status is ``checked`` or ``argued`` need no mutant.
:data:`UNCOVERED` lists the proved/erratum steps for which no mutant can exist, with the reason;
they are reported, never counted as caught.
"""
from __future__ import annotations

import contextlib
import importlib
import json
import sys
import time
from dataclasses import dataclass
from fractions import Fraction
from typing import Callable, ContextManager

from proofs.core import Outcome, combine

__all__ = ["Mutant", "CONCLUSIONS", "UNCOVERED", "registry", "clear_caches", "set_item",
           "set_attr", "null_patch", "dependents", "baseline_run", "run_mutant", "run_mutants",
           "as_json_row", "main"]

#: the conclusions of the proof graph (SM Sec. III, Cor. 1, Cor. 2, SM Sec. VI.A)
CONCLUSIONS = ("convexity.spherical", "mobius.loop", "convexity.planar", "spring.taylor")

#: proved/erratum steps that cannot have a caught mutant, and why
UNCOVERED = {}

_PACKAGES = ("sqk_symbolic", "proofs")


@dataclass(frozen=True)
class Mutant:
    """A perturbation of what step ``step_id`` is about.  ``patch`` is a zero-argument callable
    returning a context manager (a fresh one each call) inside which the perturbation holds."""

    step_id: str
    description: str
    patch: Callable[[], ContextManager]


def _modules():
    return [m for name, m in list(sys.modules.items())
            if m is not None and name.split(".")[0] in _PACKAGES]


def clear_caches():
    """Clear every ``lru_cache`` of the modules of :mod:`sqk_symbolic` and :mod:`proofs`
    (found by scanning module globals for objects with ``cache_clear``)."""
    for mod in _modules():
        for value in list(vars(mod).values()):
            clear = getattr(value, "cache_clear", None)
            if callable(clear) and not isinstance(value, type):
                clear()


def _status_tables():
    """The ``_STATUS`` tables of the lemma scripts (step id -> status of the last run)."""
    return [vars(m)["_STATUS"] for m in _modules() if isinstance(vars(m).get("_STATUS"), dict)]


def set_item(module, mapping, key, change, *, new=False):
    """Patch factory: ``module.mapping[key] = change(old value)`` while the patch holds.
    ``new=True`` allows a key that is absent (a null patch adds an unused key)."""
    @contextlib.contextmanager
    def patch():
        table = getattr(importlib.import_module(module), mapping)
        missing = key not in table
        if missing and not new:
            raise ValueError(f"{module}.{mapping} has no key {key!r}")
        old = table.get(key)
        table[key] = change(old)
        try:
            yield
        finally:
            if missing:
                del table[key]
            else:
                table[key] = old
    return patch


def set_attr(module, name, change):
    """Patch factory: the object ``module.name`` is replaced by ``change(object)`` in every
    module of :mod:`sqk_symbolic` and :mod:`proofs` that holds it (re-exports included)."""
    @contextlib.contextmanager
    def patch():
        old = getattr(importlib.import_module(module), name)
        replacement = change(old)
        places = []
        for mod in _modules():
            for key, value in list(vars(mod).items()):
                if value is old:
                    places.append((mod, key))
                    setattr(mod, key, replacement)
        try:
            yield
        finally:
            for mod, key in places:
                setattr(mod, key, old)
    return patch


def null_patch():
    """A patch that touches nothing (negative control: its mutant must survive)."""
    return contextlib.nullcontext()


def _wrap_dict(**changes):
    """``fn`` returning a dict: a function returning the dict with ``changes[key](value)``."""
    def change(orig):
        def mutated(*args):
            out = dict(orig(*args))
            for key, ch in changes.items():
                out[key] = ch(out[key])
            return out
        return mutated
    return change


def _wrap_tuple(index, ch):
    """A change replacing element ``index`` of the tuple returned by a function."""
    def change(orig):
        def mutated(*args):
            out = list(orig(*args))
            out[index] = ch(out[index], *args)
            return tuple(out)
        return mutated
    return change


def registry():
    """The registered mutants, in run order of their steps."""
    import sympy as sp

    import proofs.planar as PLS
    from sqk_symbolic import area as AR
    from sqk_symbolic import void as V
    from sqk_symbolic.ellipse_coords import S as ES
    from sqk_symbolic.planar import P as PP

    A, B, C, D = V.A, V.B, V.C, V.D
    al, be, ga, de = V.alpha, V.beta, V.gamma, V.delta
    sin, cos = sp.sin, sp.cos
    sd12 = ES.s1 * ES.c2 - ES.c1 * ES.s2
    pd12 = PP.s1 * PP.c2 - PP.c1 * PP.s2
    VOID, SPR, AREA = "sqk_symbolic.void", "sqk_symbolic.spring", "sqk_symbolic.area"
    TF, MOB, PL = "sqk_symbolic.ellipse_tf", "sqk_symbolic.mobius", "sqk_symbolic.planar"
    HYP, HS = "proofs.hyperbolic", "sqk_symbolic.hyperbolic"

    def pr(key, change):
        return set_item(VOID, "PRINTED", key, change)

    def vec(M, i, f):
        M = sp.Matrix(M)
        M[i] = f(M[i])
        return M

    ds_alpha_num = lambda v: (cos(A) - cos(D)) / sp.denom(v)
    tf3_doubled = _wrap_tuple(2, lambda t, *a: 2 * t)
    m = [
        # ---- slit
        ("slit.cos1", "eq:supp-sp-cos-1: sign of sin B sin C cos(gamma) flipped",
         pr("eq:supp-sp-cos-1", lambda v: (v[0], v[1].subs(cos(ga), -cos(ga))))),
        ("slit.cos2", "eq:supp-sp-cos-2: sign of sin C sin D cos(delta) flipped",
         pr("eq:supp-sp-cos-2", lambda v: (v[0], v[1].subs(cos(de), -cos(de))))),
        ("slit.dgamma", "eq:supp-sp-dAlpha-dGamma: factor sin A dropped",
         pr("eq:supp-sp-dAlpha-dGamma", lambda v: v.subs(sin(A), 1))),
        ("slit.ddelta", "eq:supp-sp-dBeta-dDelta: sign flipped",
         pr("eq:supp-sp-dBeta-dDelta", lambda v: -v)),
        ("slit.area", "eq:supp-tanSalpha2: 1 + tan tan cos(alpha) -> 1 - tan tan cos(alpha)",
         pr("eq:supp-tanSalpha2", lambda v: v.subs(cos(al), -cos(al)))),
        ("slit.A", "eq:supp-sp-dS_alpha: numerator cos A + cos D -> cos A - cos D",
         pr("eq:supp-sp-dS_alpha", ds_alpha_num)),
        ("slit.B", "eq:supp-sp-dS_gamma: term cos B cos C of the denominator dropped",
         pr("eq:supp-sp-dS_gamma", lambda v: (cos(B) + cos(C)) / (sin(B) * sin(C) * cos(ga) + 1))),
        ("slit.anglesum", "eq:supp-sp-id: 2 pi -> pi on the right side",
         pr("eq:supp-sp-id", lambda v: (v[0], v[1] - sp.pi))),
        ("slit.dbeta0", "eq:supp-sp-dBeta-dAlpha-0: sign of the term A flipped",
         pr("eq:supp-sp-dBeta-dAlpha-0", lambda v: v - 2 * sp.Symbol("A_"))),
        ("slit.id2", "A of eq:supp-sp-id-2 (eq:supp-sp-dS_alpha): numerator cos A - cos D",
         pr("eq:supp-sp-dS_alpha", ds_alpha_num)),
        ("slit.dbeta", "eq:supp-sp-dBeta-dAlpha: sin(delta) -> sin(beta)",
         pr("eq:supp-sp-dBeta-dAlpha", lambda v: v.subs(sin(de), sin(be)))),
        ("slit.gbar", "sp-cos-1: cos B and cos C swapped in the first arccos argument",
         pr("sp-cos-1-args", lambda v: (v[0], v[1].subs({cos(B): cos(C), cos(C): cos(B)},
                                                       simultaneous=True), v[2]))),
        ("slit.compact", "eq:cb: compact-state value gbar(1) = -1 -> +1",
         pr("eq:cb", lambda v: -v)),
        ("slit.gbar_prime", "eq:supp-sp-dg: sign flipped", pr("eq:supp-sp-dg", lambda v: -v)),
        ("slit.gi", "eq:supp-cosalphai: alpha_i = pi - beta_{i+1} -> alpha_i = beta_{i+1}",
         pr("eq:supp-cosalphai", lambda v: sp.pi - v)),
        ("slit.dgi", "eq:sp-dfi: sign flipped", pr("eq:sp-dfi", lambda v: -v)),
        ("slit.ddg", "bracket of eq:supp-sp-ddg: sign of sin B sin C sin(gamma) cot(alpha) flipped",
         pr("eq:supp-sp-ddg-bracket", lambda v: v + 2 * sin(B) * sin(C) * sin(ga) * sp.cot(al))),
        ("slit.kgbar", "eq:kgbar: sign flipped", pr("eq:kgbar", lambda v: -v)),
        ("slit.ddgi", "eq:supp-sp-ddgi: g_i'' = gbar''(-y) -> -gbar''(-y)",
         pr("eq:supp-sp-ddgi", lambda v: -v)),
        ("slit.planar", "plane form of gbar' (K = 0 template): sign flipped",
         set_attr("sqk_symbolic.slit_forms", "planar_forms",
                  _wrap_dict(gbar_prime=lambda v: -v))),
        # ---- convexity
        ("convexity.scaling", "eq:fandx: factor 1/sqrt(K) of the z coordinate dropped",
         set_attr("proofs.convexity", "fandx_printed",
                  lambda orig: lambda f, l, K, th: vec(orig(f, l, K, th), 2,
                                                       lambda z: z * sp.sqrt(K)))),
        ("convexity.ellipse", "eq:fandx (unit sphere): X1 = (.., .., kap1 cl/cf) -> kap1 cl",
         set_attr("sqk_symbolic.ellipse_coords", "vertices",
                  _wrap_tuple(2, lambda X, *a: vec(X, 2, lambda z: z * ES.cf)))),
        ("convexity.domain", "closed form P_beta = 2 sf w s1: sign flipped",
         set_attr("sqk_symbolic.ellipse_coords", "closed_triple_products",
                  _wrap_dict(P_beta=lambda v: -v))),
        ("convexity.sss", "eq:sss: sign of the triple product P_alpha flipped",
         set_attr("sqk_symbolic.ellipse_coords", "triple_products",
                  _wrap_dict(P_alpha=lambda v: -v))),
        ("convexity.ssc", "eq:ssc: sign of Q_alpha flipped",
         set_attr("sqk_symbolic.ellipse_coords", "triple_products",
                  _wrap_dict(Q_alpha=lambda v: -v))),
        ("convexity.id2", "A of eq:supp-sp-id-2 (eq:supp-sp-dS_alpha): the 1 of the denominator dropped",
         pr("eq:supp-sp-dS_alpha", lambda v: sp.numer(v) / (sp.denom(v) - 1))),
        ("convexity.ddgp", "eq:supp-sp-tfi: t2 bracket 2 s1^2 -> 3 s1^2",
         set_attr(TF, "tf_printed",
                  _wrap_tuple(1, lambda t, *a: t + ES.cf**2 * ES.s1**2 * sd12**2))),
        ("convexity.prefactor", "prefactor of eq:supp-sp-ddgp (factored form): sign flipped",
         set_attr("proofs.convexity", "PREFACTOR_FACTORED", lambda v: -v)),
        ("convexity.denominator", "eq:supp-sp-tfi: t4 = -cf^2 S12^2 -> +cf^2 S12^2",
         set_attr(TF, "tf_printed", _wrap_tuple(3, lambda t, *a: -t))),
        ("convexity.t2", "eq:supp-sp-tfi (corrected t2 >= 0 form): -S12^2 -> -2 S12^2 in the bracket",
         set_attr(TF, "tf_printed", _wrap_tuple(1, lambda t, *a: t - ES.cf**2 * sd12**4))),
        ("convexity.endpoint", "eq:supp-sp-tfi: t1 second term sf^2 (s1^2 - s2^2)^2 halved",
         set_attr(TF, "tf_printed",
                  _wrap_tuple(0, lambda t, *a: t + ES.sf**2 * (ES.s1**2 - ES.s2**2)**2 / 2))),
        ("convexity.interpolation", "corrected interpolation: weight (u - sf^2)/(1 - sf^2) -> "
         "(u - sf^2)/(1 + sf^2)",
         set_attr(TF, "LAMBDA", lambda v: (sp.numer(v)) / (1 + ES.sf**2))),
        ("convexity.gbar", "a factor of gbar'': prefactor sign flipped (convexity.prefactor link)",
         set_attr("proofs.convexity", "PREFACTOR_FACTORED", lambda v: -v)),
        ("convexity.gi", "g_i' = -gbar'(-y) > 0 (eq:sp-dfi): sign flipped",
         pr("eq:sp-dfi", lambda v: -v)),
        ("convexity.composition", "eq:sp-comp: (prod_{j>i} g_j')^2 -> prod_{j>i} g_j'",
         set_attr("proofs.convexity", "COMPOSITION_POWERS", lambda v: (1, 1))),
        ("convexity.roots", "root x = -1 (eq:cb): gbar(1) = -1 -> +1",
         pr("eq:cb", lambda v: -v)),
        ("convexity.spherical", "a link: interpolation weight (u - sf^2)/(1 + sf^2)",
         set_attr(TF, "LAMBDA", lambda v: (sp.numer(v)) / (1 + ES.sf**2))),
        # ---- mobius
        ("mobius.symmetric", "hypothesis d = b weakened to d = a",
         set_item(MOB, "SIDES", "D", lambda v: importlib.import_module(MOB).SIDES["C"])),
        ("mobius.convex", "half-turn F1 = 2 (F2.m) m - F2: factor 2 dropped",
         set_attr(MOB, "half_turn",
                  lambda orig: lambda P, msum, m2: (P.dot(msum) / m2) * msum - P)),
        ("mobius.cosbeta", "eq:supp-sp-cosBeta_i: sign of sin(K S_alpha) sin(alpha) flipped",
         set_attr(MOB, "cosbeta_printed", lambda orig: lambda sK, cK, s_, c_: sK * s_ - cK * c_)),
        ("mobius.gei", "eq:gei: numerator x (1 + c_A c_B) - s_A s_B -> x (1 + c_A c_B) + s_A s_B",
         set_attr(MOB, "gei_printed", lambda orig: lambda x_, cA_, sA_, cB_, sB_:
                  (x_ * (1 + cA_ * cB_) + sA_ * sB_) / ((1 + cA_ * cB_) - x_ * sA_ * sB_))),
        ("mobius.gei_para", "eq:sp-gei-para: denominator (P+Q) + (P-Q)x -> (P+Q) - (P-Q)x",
         set_attr(MOB, "_apply", lambda orig: lambda P, Q, x_:
                  ((P + Q) * x_ + (P - Q)) / ((P + Q) - (P - Q) * x_))),
        ("mobius.compose", "eq:sp-ge-para matrix: lower-left entry P - Q -> Q - P",
         set_attr(MOB, "mobius_matrix", lambda orig: lambda P, Q:
                  sp.Matrix([[P + Q, P - Q], [Q - P, P + Q]]))),
        ("mobius.roots", "eq:sp-ge-para map: numerator (P+Q)x + (P-Q) -> (P+Q)x - (P-Q)",
         set_attr(MOB, "_apply", lambda orig: lambda P, Q, x_:
                  ((P + Q) * x_ - (P - Q)) / ((P + Q) + (P - Q) * x_))),
        ("mobius.loop", "eq:sp-para-loop map: P - Q -> 2 (P - Q) in the numerator",
         set_attr(MOB, "_apply", lambda orig: lambda P, Q, x_:
                  ((P + Q) * x_ + 2 * (P - Q)) / ((P + Q) + (P - Q) * x_))),
        # ---- planar
        ("planar.ellipse", "planar ellipse X1 = (l c1, m s1) -> (l c1, l s1)",
         set_attr(PL, "planar_vertices_sym",
                  _wrap_tuple(2, lambda X, *a: sp.Matrix([X[0], PP.l * PP.s1])))),
        ("planar.angles", "planar P_alpha = a d sin(alpha): sign flipped",
         set_attr(PL, "planar_triple_products", _wrap_dict(P_alpha=lambda v: -v))),
        ("planar.dg", "eq:supp-sp-dg (whose limit is eq:supp-pl-dg): sign flipped",
         pr("eq:supp-sp-dg", lambda v: -v)),
        ("planar.tfi", "eq:supp-pl-tfi: t~1 = -f^2 (..)^2 -> -2 f^2 (..)^2",
         set_attr(PL, "planar_tf_printed", _wrap_tuple(0, lambda t, *a: 2 * t))),
        ("planar.ddgp", "eq:supp-pl-tfi in eq:supp-pl-ddgp: t~4 = -S12^2 -> +S12^2",
         set_attr(PL, "planar_tf_printed", _wrap_tuple(3, lambda t, *a: -t))),
        ("planar.parallelogram_iff", "a - c = -2 f cos((th1+th2)/2) cos((th1-th2)/2): second cos -> sin",
         set_attr("proofs.planar", "A_MINUS_C", lambda v: -2 * PLS._FOCAL * sp.cos(
             (PLS._TH1 + PLS._TH2) / 2) * sp.sin((PLS._TH1 - PLS._TH2) / 2))),
        ("planar.numerator", "eq:supp-pl-tfi: t~2 bracket 2 s2^2 -> s2^2",
         set_attr(PL, "planar_tf_printed",
                  _wrap_tuple(1, lambda t, *a: t - PP.s2**2 * pd12**2))),
        ("planar.denominator", "eq:supp-pl-tfi: t~3 = f^2 (s1 - s2)^2 doubled",
         set_attr(PL, "planar_tf_printed", tf3_doubled)),
        ("planar.positive", "a factor: t~3 doubled (planar.denominator link)",
         set_attr(PL, "planar_tf_printed", tf3_doubled)),
        ("planar.parallelogram", "eq:supp-pl-tfi: t~3 = f^2 (s1 - s2)^2 -> f^2 (s1 + s2)^2",
         set_attr(PL, "planar_tf_printed",
                  _wrap_tuple(2, lambda t, *a: PP.f**2 * (PP.s1 + PP.s2)**2))),
        ("convexity.planar", "a link: root x = -1 (eq:cb) gbar(1) = -1 -> +1 (convexity.roots)",
         pr("eq:cb", lambda v: -v)),
        # ---- spring
        ("spring.alpha_hat", "eq:cosc1hatsk closed form: sign of s_a s_b c_d cos(beta_1) flipped",
         set_attr(SPR, "c1hat_closed_form", lambda orig: lambda *a: orig(*a) - 2 * a[1] * a[3] * a[4] * a[8])),
        ("spring.delta", "Delta_S = |c_1 - c_hat_1| -> |c_1 - c_hat_1| + c_1/100",
         set_attr("proofs.spring", "spring_elongation_rule",
                  lambda orig: lambda c1, ch: orig(c1, ch) + c1 / 100)),
        ("spring.betaL", "eq:cosbeta1L: numerator c_d - c_a cos q -> c_d + c_a cos q",
         set_item(SPR, "PRINTED", "eq:cosbeta1L",
                  lambda v: 2 * sp.Symbol("c_d", real=True) - v)),
        ("spring.c1hat", "eq:cosc1hatsk closed form: sign of s_b s_d s_ah s_be flipped",
         set_attr(SPR, "c1hat_closed_form", lambda orig: lambda *a: orig(*a) - 2 * a[3] * a[5] * a[7] * a[9])),
        ("spring.hatc1b1", "eq:hatc1b1: coefficient -1/2 -> -1/4",
         set_item(SPR, "SERIES_PRINTED", "eq:hatc1b1", lambda v: v / 2)),
        ("spring.gcosbeta1", "eq:gcosbeta1: coefficient -1/2 -> -1/4",
         set_item(SPR, "SERIES_PRINTED", "eq:gcosbeta1", lambda v: v / 2)),
        ("spring.es", "eq:es: coefficient 1/8 -> 1/4",
         set_item(SPR, "SERIES_PRINTED", "eq:es", lambda v: 2 * v)),
        ("spring.supl58", "supl58: (1/2)[g^e - cos beta_1]^2 -> (1/4)[..]^2",
         set_item(SPR, "SERIES_PRINTED", "supl58", lambda v: v / 2)),
        ("spring.taylor", "a link: eq:es coefficient 1/8 -> 1/16 (spring.es)",
         set_item(SPR, "SERIES_PRINTED", "eq:es", lambda v: v / 2)),
        # ---- area
        ("area.corners", "eq:supp-sp-BVC corners: y coordinate cos t0 sin p0 doubled",
         set_attr(AREA, "_corners_alg", lambda orig: lambda: tuple(
             vec(v, 1, lambda y: 2 * y) for v in orig()))),
        ("area.angle", "cos(theta) = -tan^2(s/2) -> +tan^2(s/2)",
         set_item(AREA, "PRINTED", "cos_theta", lambda v: -v)),
        ("area.girard", "tan(S/4) = sin^2(s/2) sqrt(sec s) -> sin(s/2) sqrt(sec s)",
         set_item(AREA, "PRINTED", "tan^2(S/4)", lambda v: v / AR.s0**2)),
        # ---- hyperbolic
        ("hyperbolic.witness_void", "witness side d = 2/5 -> 1/2 (then a + b != c + d)",
         set_attr(HYP, "WITNESS", lambda w: dict(w, d=Fraction(1, 2)))),
        ("hyperbolic.not_convex", "witness curvature K = -1 -> -1/10 (gbar'' > 0 there)",
         set_attr(HYP, "WITNESS", lambda w: dict(w, K=Fraction(-1, 10)))),
        ("hyperbolic.laws", "hyperbolic side law: sign of sinh a sinh b cos(gamma) flipped",
         set_attr(HS, "laws_printed", _wrap_tuple(0, lambda t, ta, tb, tc, al, be, ga, s:
                                                  t + 2 * sp.sinh(ta * s) * sp.sinh(tb * s) * cos(ga)))),
        ("hyperbolic.chain", "hyperbolic gbar' template (eq:supp-sp-dg, sinh form): sign flipped",
         set_attr(HS, "hyperbolic_forms", _wrap_dict(gbar_prime=lambda v: -v))),
        ("hyperbolic.substitution", "sigma: W -> +W_h (the other branch of sqrt(G2h))",
         set_attr(HS, "sigma", lambda orig: lambda e: orig(e).xreplace(
             {importlib.import_module(HS).Wh: -importlib.import_module(HS).Wh}))),
        ("hyperbolic.mobius", "Moebius form: numerator sinh A sinh B - x (..) -> -sinh A sinh B - x (..)",
         set_attr(HS, "mobius_printed", lambda orig: lambda x_, ca_, sa_, cb_, sb_:
                  (-sa_ * sb_ - x_ * (1 + ca_ * cb_)) / ((1 + ca_ * cb_) - x_ * sa_ * sb_))),
        ("hyperbolic.mobius_loop", "P_i = cosh^2((a+b)/2) and Q_i = cosh^2((a-b)/2) swapped",
         set_attr("sqk_symbolic.hyperbolic_loop", "half_argument_pq",
                  lambda orig: lambda: orig()[::-1])),
        ("hyperbolic.sufficient_box", "shape 1 : 4 : 3 : 2 -> 1 : 3 : 1 : 3 (a = c, gbar'' < 0 there)",
         set_attr(HYP, "BOX_SHAPE", lambda v: (Fraction(1, 4), Fraction(3, 4), Fraction(1, 4),
                                               Fraction(3, 4)))),
        ("hyperbolic.three_states", "pattern P*: side 11/3 -> 3 (two states: -1, -0.956)",
         set_attr("proofs.hyperbolic_states", "STAR", lambda w: dict(w, side=Fraction(3)))),
    ]
    return [Mutant(*row) for row in m]


# ------------------------------------------------------------------------------ the run

def dependents(index, sid):
    """Every step that rests on ``sid`` (transitively, via cites), in run order; ``index`` is
    :func:`proofs.graph.validate`'s."""
    users = {}
    for s, (_pos, _lemma, cites) in index.items():
        for c in cites:
            users.setdefault(c, []).append(s)
    seen, stack = set(), list(users.get(sid, ()))
    while stack:
        s = stack.pop()
        if s not in seen:
            seen.add(s)
            stack.extend(users.get(s, ()))
    return sorted(seen, key=lambda s: index[s][0])


def _own_status(func):
    try:
        out = func()
    except Exception as exc:  # an exception inside the step counts as failed
        return "failed", f"{type(exc).__name__}: {exc}"[:200]
    if not isinstance(out, Outcome):
        return "failed", "step returned no Outcome"
    return out.status, out.method


def run_mutant(mutant, func):
    """Run the step function ``func`` under ``mutant``; return ``(own status, method)``.
    Caches are cleared before and after the patch and again after restoring; the ``_STATUS``
    tables of the lemma scripts are emptied for the run and restored afterwards."""
    tables = _status_tables()
    saved = [dict(t) for t in tables]
    clear_caches()
    try:
        for t in tables:
            t.clear()
        with mutant.patch():
            clear_caches()
            result = _own_status(func)
    finally:
        for t, old in zip(tables, saved):
            t.clear()
            t.update(old)
        clear_caches()
    return result


def _statuses_after(index, cites, own, sid, mutated_own):
    """Statuses of every step with ``sid``'s own status replaced (run order, combine)."""
    status = {}
    for s in sorted(index, key=lambda s: index[s][0]):
        o = mutated_own if s == sid else own[s]
        status[s] = combine(o, [status[c] for c in cites[s]])
    return status


def baseline_run(lemmas):
    """A normal run of ``lemmas`` (every lemma, in run order, as :func:`proofs.runner.run`
    runs them): the list of :class:`~proofs.core.StepRecord`."""
    from proofs.graph import validate

    validate(lemmas)
    resolved, records = {}, []
    for lemma in lemmas:
        records.extend(lemma.run(resolved))
    return records


def _check_lemmas(lemmas):
    from proofs.core import Lemma

    try:
        lemmas = list(lemmas)
    except TypeError:
        lemmas = None
    if not lemmas or not all(isinstance(lem, Lemma) for lem in lemmas):
        raise ValueError("lemmas must be the proofs.core.Lemma objects of every lemma in run order "
                         "(proofs.runner: [load(n) for n in available()])")
    return lemmas


def run_mutants(lemmas, names=None, mutants=None, progress=None, baseline=None):
    """Baseline run, then every mutant of a step of the lemmas ``names`` (default: all).

    ``lemmas``: the Lemma objects of every lemma, in run order.  Returns ``(rows, baseline
    records)``: one row per step of the named lemmas, ``{"id", "status", "own_status",
    "mutants": [...], "caught"}`` where each mutant entry holds its description, the step's own
    status under it, whether it was caught, the conclusions (:data:`CONCLUSIONS`) resting on the
    step and which of them turned failed, and seconds.  ``caught`` is True/False for a step with
    mutants, None for a checked/argued step (no mutant needed) and False for a proved/erratum
    step without one (``"note"`` says why).  ``baseline``: the records of
    :func:`baseline_run`, if already computed."""
    from proofs.graph import validate

    lemmas = _check_lemmas(lemmas)
    every = [lem.name for lem in lemmas]
    names = list(names) if names else every
    bad = [n for n in names if n not in every]
    if bad:
        raise ValueError(f"names must be lemma names from {', '.join(every)}; got {', '.join(map(str, bad))}")
    index = validate(lemmas)
    if baseline is None:
        baseline = baseline_run(lemmas)
    funcs = {s.id: s.func for lem in lemmas for s in lem.steps}
    cites = {s: index[s][2] for s in index}
    own = {r.id: r.own_status for r in baseline}
    by_step = {}
    for mu in (registry() if mutants is None else mutants):
        by_step.setdefault(mu.step_id, []).append(mu)
    unknown = sorted(set(by_step) - set(index))
    if unknown:
        raise ValueError(f"mutants registered for unknown steps: {', '.join(unknown)}")
    rows = []
    for rec in baseline:
        if rec.lemma not in names:
            continue
        row = {"id": rec.id, "status": rec.status, "own_status": rec.own_status, "mutants": []}
        needs = rec.own_status in ("proved", "erratum")
        for mu in by_step.get(rec.id, ()):
            t0 = time.perf_counter()
            st, method = run_mutant(mu, funcs[rec.id])
            after = _statuses_after(index, cites, own, rec.id, st)
            deps = set(dependents(index, rec.id)) | {rec.id}
            concl = [c for c in CONCLUSIONS if c in deps]
            entry = {"description": mu.description, "own_status": st, "method": method,
                     "caught": st == "failed", "conclusions": concl,
                     "conclusions_failed": [c for c in concl if after[c] == "failed"],
                     "seconds": round(time.perf_counter() - t0, 2)}
            row["mutants"].append(entry)
            if progress:
                progress(rec.id, entry)
        if row["mutants"]:
            row["caught"] = all(e["caught"] and e["conclusions_failed"] == e["conclusions"]
                                for e in row["mutants"])
        elif needs:
            row["caught"] = False
            row["note"] = "no mutant: " + UNCOVERED.get(rec.id, "none registered")
        else:
            row["caught"] = None
            row["note"] = f"own check {rec.own_status}: no mutant needed"
        rows.append(row)
    return rows, baseline


def _table(rows, out, seconds):
    w = max([len(r["id"]) for r in rows] + [4])
    wd = max([len(e["description"]) for r in rows for e in r["mutants"]] + [20])
    wd = min(wd, 72)
    out.write(f"{'step':<{w}}  {'status':<8}  {'mutant':<{wd}}  caught  conclusions turned failed\n")
    for r in rows:
        if not r["mutants"]:
            out.write(f"{r['id']:<{w}}  {r['status']:<8}  {r['note']}\n")
            continue
        for k, e in enumerate(r["mutants"]):
            desc = e["description"] if len(e["description"]) <= wd else e["description"][:wd - 3] + "..."
            caught = "yes" if e["caught"] else f"NO ({e['own_status']})"
            concl = ", ".join(e["conclusions_failed"]) or "-"
            missed = [c for c in e["conclusions"] if c not in e["conclusions_failed"]]
            if missed:
                concl += "; NOT failed: " + ", ".join(missed)
            sid = r["id"] if k == 0 else ""
            st = r["status"] if k == 0 else ""
            out.write(f"{sid:<{w}}  {st:<8}  {desc:<{wd}}  {caught:<6}  {concl}\n")
    with_m = [r for r in rows if r["mutants"]]
    n_mut = sum(len(r["mutants"]) for r in rows)
    n_caught = sum(e["caught"] for r in rows for e in r["mutants"])
    bare = [r["id"] for r in rows if r["caught"] is False and not r["mutants"]]
    out.write(f"{len(with_m)} steps with mutants, {n_mut} mutants, {n_caught} caught, "
              f"{n_mut - n_caught} survived; proved/erratum steps without a mutant: "
              f"{', '.join(bare) or 'none'}; {seconds:.1f} s\n")


def as_json_row(row):
    """The ``--mutants --json`` object of a step: ``id``, ``mutants`` (how many it has),
    ``caught`` (how many turned it failed, with every conclusion resting on it), ``status``,
    ``own_status``, ``ok`` (True: all caught; False: a survivor, or a proved step without a
    mutant; None: a checked/argued step, which needs none), ``details`` (one entry per mutant)
    and ``note`` where there is one."""
    details = row["mutants"]
    out = {"id": row["id"], "mutants": len(details),
           "caught": sum(bool(e["caught"] and e["conclusions_failed"] == e["conclusions"])
                         for e in details),
           "status": row["status"], "own_status": row["own_status"], "ok": row["caught"],
           "details": details}
    if "note" in row:
        out["note"] = row["note"]
    return out


def main(names=None, as_json=False, out=None, *, lemmas=None, mutants=None, baseline=None):
    """``--mutants``: run the mutants of the lemmas ``names`` (default: all) and print a table
    (or, with ``as_json``, the JSON list of :func:`run_mutants` rows).  ``lemmas``: the Lemma
    objects of every lemma in run order (required; the runner passes them, so this module does
    not import :mod:`proofs.runner`).  Returns the exit status: 1 if a mutant survived, a
    conclusion resting on a mutated step did not turn failed, or a proved/erratum step has no
    mutant; else 0.  ``mutants`` replaces the registry and ``baseline`` passes the records of a
    normal run already made (:func:`baseline_run`)."""
    out = sys.stdout if out is None else out
    t0 = time.perf_counter()
    rows, _ = run_mutants(lemmas, names, mutants, baseline=baseline)
    if as_json:
        json.dump([as_json_row(r) for r in rows], out, indent=1)
        out.write("\n")
    else:
        _table(rows, out, time.perf_counter() - t0)
    return 0 if all(r["caught"] is not False for r in rows) else 1
