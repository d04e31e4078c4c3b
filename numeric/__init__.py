"""mpmath / numpy layer: evaluates the closed forms at any precision, cross-checks them,
and the numeric solvers built on them (patterns, compatibility, energies).

Every public function takes ``dps``: ``None`` for float64, an integer for mpmath digits
(see :mod:`numeric.input.precision`).  Public names are imported from their modules on first use,
so ``import numeric`` is cheap.

Slit(a, b, c, d, K=1)          one slit (SM Sec. II)                 numeric.slits.slit
Loop(slits)                    loop function of a 3x3 tessellation    numeric.slits.loop
single_spring_energy(...)      E_S of the single-spring model        numeric.slits.spring
Tessellation                   M x N patterns, deployment, design     numeric.patterns.pattern
"""
import importlib

_EXPORTS = {
    "Slit": "numeric.slits.slit",
    "Loop": "numeric.slits.loop",
    "mobius_loop": "numeric.slits.mobius",
    "single_spring_energy": "numeric.slits.spring",
    "Tessellation": "numeric.patterns.pattern",
    "Configuration": "numeric.patterns.kinematics",
    "parse_number": "numeric.input.parse",
    "slit_points": "numeric.slits.reference",
    "reference_angles": "numeric.slits.reference",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'numeric' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
