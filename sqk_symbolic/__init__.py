"""SymPy layer: derives the closed forms of the SQK paper and proves its identities.

Derivations are lazy and cached: importing this package builds nothing; the public
functions below are imported from their modules on first use.

Public functions
----------------
gbar(a, b, c, d, K, x)          cos(beta) as a function of x = cos(alpha)      (sp-cos-1)
gbar_prime(a, b, c, d, K, x)    d cos(beta) / d cos(alpha)                      (eq:supp-sp-dg)
gbar_second(a, b, c, d, K, x)   second derivative                              (eq:supp-sp-ddg)
loop_function(slits, K, x)      g = g1 o g2 o g3 o g4                           (eq:sp-comp)
mobius_loop(pairs, K, x)        g^e for slits with a_i = c_i, b_i = d_i         (eq:sp-para-loop)
slit_domain(a, b, c, d, K)      feasible domain [x_lo, 1] of x = cos(alpha)

Input: every argument goes through :func:`sqk_symbolic.inputs.as_exact` (SymPy values and
symbols, Python and NumPy numbers, Fraction, mpmath; text only through the safe grammar of
``numeric.input.parse``, never evaluated); anything else raises ValueError.
"""
import importlib

_EXPORTS = {
    "gbar": "sqk_symbolic.loop",
    "gbar_prime": "sqk_symbolic.loop",
    "gbar_second": "sqk_symbolic.loop",
    "loop_function": "sqk_symbolic.loop",
    "mobius_loop": "sqk_symbolic.mobius",
    "slit_domain": "sqk_symbolic.loop",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'sqk_symbolic' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
