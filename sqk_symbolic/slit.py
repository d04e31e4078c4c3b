"""Derivation chain of a single slit (SM Sec. II and the start of Sec. III).

Every formula is *derived* (from 3D vectors, the triangle excess, implicit differentiation,
or the explicit diagonal construction) and then compared with the printed equation of the
paper, transcribed separately in :data:`PRINTED`.  Each public derivation returns a
:class:`Derivation` (status, method, readable lines, and the expressions obtained); they are
cached, so the proof script :mod:`proofs.slit` and the library :mod:`sqk_symbolic.loop` share
the work.

The chain is split by the paper's objects; every name stays importable from this module:

* :mod:`sqk_symbolic.void` -- notation (:data:`SYMBOLS`), the printed formulas
  :data:`PRINTED`, :class:`Derivation`, the bracket of eq:supp-sp-ddg (:func:`ddg_bracket`);
* :mod:`sqk_symbolic.cosine_rules` -- eq:supp-sp-cos-1, eq:supp-sp-cos-2 and their
  differentials (:func:`cosine_rule_lemma`, :func:`cos1`, :func:`cos2`, :func:`dgamma`,
  :func:`ddelta`);
* :mod:`sqk_symbolic.void_area` -- triangle areas and identities (:func:`area`,
  :func:`A_form`, :func:`B_form`, :func:`anglesum`, :func:`dbeta0`, :func:`dbeta`, :func:`id2`);
* :mod:`sqk_symbolic.slit_forms` -- the closed forms in x = cos(alpha) of gbar, gbar', gbar''
  (:func:`closed_forms`), the plane forms (:func:`planar_forms`) and the K -> 0 limit
  (:func:`eps_limit`, :func:`planar_limit`, :func:`planar_check`);
* :mod:`sqk_symbolic.gbar_chain` -- gbar and its derivatives, g_i (:func:`gbar_form`,
  :func:`compact_state`, :func:`gbar_prime_form`, :func:`gi`, :func:`dgi`, :func:`ddg`,
  :func:`kgbar`, :func:`ddgi`).

Notation (package-wide): scaled lengths A = a sqrt(K), B = b sqrt(K), C, D in (0, pi);
angles alpha at F2, beta at X1, gamma at F1, delta at X2 of the void F2 X1 F1 X2.  In the
algebraic forms ``c_A = cos A``, ``s_A = sin A`` (relation ``c_A**2 + s_A**2 - 1``),
``x = cos(alpha)``, ``r = sin(alpha) = sqrt(1 - x**2)`` and ``W = sqrt(G2)`` where

    ce = cos(e sqrt K) = c_A c_D + s_A s_D x                      (diagonal X1X2)
    G2 = 1 - c_B**2 - c_C**2 - ce**2 + 2 c_B c_C ce = (s_B s_C sin gamma)**2.

Symbols are exported so other modules can substitute into the templates of
:func:`closed_forms`.
"""
from __future__ import annotations

from .cosine_rules import _cos_rule_step, _implicit, cos1, cos2, cosine_rule_lemma, ddelta, dgamma
from .gbar_chain import (compact_state, ddg, ddgi, dgi, gbar_form, gbar_prime_form, gi, kgbar)
from .slit_forms import (LEN_RELS, X_RELS, _EPS, _W_SCALED, _X_GENS, _angle_forms, _dx,
                         _eps_sub, _leading, _x_rels, closed_forms, eps_limit, planar_check,
                         planar_forms, planar_limit)
from .void import (PRINTED, SYMBOLS, _ANG_TRIG, _LEN_GENS, _LEN_RELS, _LEN_TRIG, A, B, C, D,
                   Derivation, W, _alg, _ok, alpha, beta, cA, ca, cb, cB, cC, cD, cd, cg,
                   ddg_bracket, ddg_bracket_cleared, delta, gamma, pa, pb, pc, pd, r, sA, sa,
                   sb, sB, sC, sD, sd, sg, x)
from .void_area import A_form, B_form, _area_derivative, _triangle, anglesum, area, dbeta, dbeta0, id2

__all__ = [
    "Derivation", "PRINTED", "SYMBOLS", "closed_forms", "ddg_bracket",
    "cosine_rule_lemma", "cos1", "cos2", "dgamma", "ddelta", "area", "A_form", "B_form",
    "anglesum", "dbeta0", "dbeta", "id2", "gbar_form", "compact_state", "gbar_prime_form",
    "gi", "dgi", "ddg", "kgbar", "ddgi", "planar_forms", "eps_limit", "planar_limit",
    "planar_check",
]

#: names re-exported from the parts (kept importable from this module)
_REEXPORTED = (_cos_rule_step, _implicit, LEN_RELS, X_RELS, _EPS, _W_SCALED, _X_GENS,
               _angle_forms, _dx, _eps_sub, _leading, _x_rels, _ANG_TRIG, _LEN_GENS, _LEN_RELS,
               _LEN_TRIG, A, B, C, D, W, _alg, _ok, alpha, beta, cA, ca, cb, cB, cC, cD, cd, cg,
               ddg_bracket_cleared, delta, gamma, pa, pb, pc, pd, r, sA, sa, sb, sB, sC, sD, sd,
               sg, x, _area_derivative, _triangle)
