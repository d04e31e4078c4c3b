"""The spherical ellipse behind a slit with a + b = c + d (SM Sec. III, eq:fandx -- eq:supp-sp-tfi).

A slit F2 X1 F1 X2 with a + b = c + d = 2l is two points X1, X2 on the spherical ellipse with
foci F1, F2 (focal distance 2f, major axis 2l).  Everything is done on the **unit sphere with
scaled lengths** F = f sqrt(K), L = l sqrt(K) (the sphere of radius 1/sqrt(K) is the unit
sphere scaled by 1/sqrt(K)).  Unit-sphere vertices (eq:fandx times sqrt(K))::

    F1 = (-sf, 0, cf),  F2 = (sf, 0, cf),
    X_j = (sl c_j, w s_j / cf, kap_j cl / cf),

and with sin(sigma_j) = sf c_j, cos(sigma_j) = kap_j:  |F2 X_j| = L - sigma_j,
|F1 X_j| = L + sigma_j, so a = L - sigma1, b = L + sigma1, d = L - sigma2, c = L + sigma2.

The module gathers three parts (every name importable from here):

* :mod:`sqk_symbolic.ellipse_coords` -- the coordinates: symbols :data:`S`, square rules
  :data:`RULES` and their normal form :func:`reduce_poly` / :func:`reduce_expr`,
  :func:`vertices`, :func:`triple_products` (eq:sss, eq:ssc) and the identity checks on them;
* :mod:`sqk_symbolic.ellipse_tf` -- the t^f reduction of gbar'' (eq:supp-sp-tfi,
  eq:supp-sp-ddgp): :func:`tf_printed`, :func:`tf_trig`, :func:`bracket`, :func:`tf_form`
  and the checks of the displays after eq:supp-sp-tfi;
* :mod:`sqk_symbolic.ellipse_numeric` -- numeric functions (every one takes ``dps``; None =
  float64 result): :func:`ellipse_vertices`, :func:`ellipse_sides`, :func:`ellipse_angles`,
  :func:`tf_values`, :func:`gbar_second_tf`, :func:`ellipse_from_slit`.

The symbolic objects are cached and built lazily, on first call.
"""
from __future__ import annotations

from .ellipse_coords import (GENS, RULES, S, T, _det, check_id2, check_sss_ssc,
                             check_unit_and_foci, check_vector_identities, is_zero, pq_of,
                             reduce_expr, reduce_poly, reduced_products, rules_text,
                             simplified_triple_products, triple_products, vertices)
from .ellipse_numeric import (_PQ, _angles_unit, _check_inputs, _cross, _dot, _ellipse_inputs,
                              _guard, _reals, _ret, _tf_numeric, _unit_geometry,
                              ellipse_angles, ellipse_from_slit, ellipse_sides, ellipse_vertices,
                              gbar_second_tf, tf_values)
from .ellipse_tf import (_sin_diff, bracket, check_ddgp, check_denominator, check_endpoint,
                         check_interpolation, check_t2_rewrite, tf_form, tf_parts, tf_printed,
                         tf_trig)
from .void import ddg_bracket, ddg_bracket_cleared

__all__ = [
    "S", "RULES", "GENS", "reduce_poly", "reduce_expr",
    "vertices", "triple_products", "tf_printed", "tf_trig", "bracket", "tf_form",
    "ellipse_vertices", "ellipse_sides", "ellipse_angles", "tf_values", "gbar_second_tf",
    "ellipse_from_slit",
]

#: names re-exported from the three parts (kept importable from this module)
_REEXPORTED = (T, _det, check_id2, check_sss_ssc, check_unit_and_foci, check_vector_identities,
               is_zero, pq_of, reduced_products, rules_text, simplified_triple_products, _PQ,
               _angles_unit, _check_inputs, _cross, _dot, _ellipse_inputs, _guard, _reals, _ret,
               _tf_numeric, _unit_geometry, _sin_diff, check_ddgp, check_denominator,
               check_endpoint, check_interpolation, check_t2_rewrite, tf_parts, ddg_bracket,
               ddg_bracket_cleared)
