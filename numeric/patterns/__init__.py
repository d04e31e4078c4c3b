"""Layer 2 — tessellations: M x N patterns, their kinematics and compatible states, design for
a compatible state (eq:supp-sp-opt-loop) and the energies along the deployment path (SM
Sec. IV and VI).

Modules, in import order (each imports only modules above it in this list):

=====================  ======================================================================
``geodesic``           gnomonic coordinates, geodesic distance and slerp for float / dual / mp
``layout``             index tables: vertices, slits, panels, voids, hinges
``errors``             the layer's exceptions (ValueError subclasses)
``inputs``             argument checks on top of :mod:`numeric.input.numbers`; size limits
``progress``           tqdm progress bars on stderr
``solver``             boundary eq:supp-sp-BVC/BV and the Newton solve of eq:supp-sp-EqSys-1/2
``checks``             independent measurements of a solved pattern
``square``             :class:`SquarePattern`, the geometry and its data contract
``propagation``        slit angles through the tessellation, loop mismatch
``placement``          rigid panels: :func:`deploy`, :class:`Configuration`
``states``             feasible domain and compatible states
``kinematics``         the public kinematics names (re-exports of the three above)
``design``             :func:`design` (eq:supp-sp-opt-loop)
``energy``             energies along the deployment path (SM Sec. VI)
``pattern``            :class:`Tessellation`, the public facade over all of them
=====================  ======================================================================

May import: :mod:`numeric.slits`, :mod:`numeric.exports`, :mod:`numeric.input`.  Shape design,
mechanisms and other whole-pattern computations go here.  Public names are imported from their
modules on first use, so ``import numeric.patterns`` is cheap.
"""
import importlib

_EXPORTS = {
    "Tessellation": "numeric.patterns.pattern",
    "Configuration": "numeric.patterns.kinematics",
    "deploy": "numeric.patterns.kinematics",
    "compatible_states": "numeric.patterns.kinematics",
    "design": "numeric.patterns.design",
    "DesignResult": "numeric.patterns.design",
    "PatternError": "numeric.patterns.errors",
    "InfeasiblePatternError": "numeric.patterns.errors",
    "ConvergenceError": "numeric.patterns.errors",
    "DeploymentDomainError": "numeric.patterns.errors",
    "FloppyTessellationError": "numeric.patterns.errors",
    "IncompatibleCountError": "numeric.patterns.errors",
    "DesignError": "numeric.patterns.errors",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'numeric.patterns' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
