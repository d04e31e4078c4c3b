"""The errors of the pattern layer.  All are ``ValueError`` subclasses except
:class:`IncompatibleCountError`, which reports a contradiction of Theorem 1 (a compatible
state count other than 1 or 2), i.e. a failure of the search, not a bad input.

=============================  ==========================================================
``PatternError``               bad pattern arguments (sizes, side, K, boundary, dps)
``InfeasiblePatternError``     cut ratios outside (0, 1), or folded / non-convex panels
``ConvergenceError``           the Newton solve of eq:supp-sp-EqSys-1/2 did not converge
``DeploymentDomainError``      cos(omega) outside [-1, 1] or the feasible domain
``FloppyTessellationError``    every cos(omega) of the feasible domain is compatible
``DesignError``                the design problem eq:supp-sp-opt-loop failed
``InadmissibleError``          panels interpenetrate (``admissible=True``; defined in
                               :mod:`numeric.patterns.overlap`)
=============================  ==========================================================
"""
from __future__ import annotations

__all__ = ["PatternError", "InfeasiblePatternError", "ConvergenceError",
           "DeploymentDomainError", "FloppyTessellationError", "IncompatibleCountError",
           "DesignError"]


class PatternError(ValueError):
    """Base class of the pattern errors (a ValueError)."""


class InfeasiblePatternError(PatternError):
    """Cut ratios outside (0, 1) or a solved pattern with folded / overlapping panels."""


class ConvergenceError(PatternError):
    """The Newton iteration for the pattern did not converge."""


class DeploymentDomainError(ValueError):
    """cos(omega) outside the feasible domain (some void angle would pass pi)."""


class FloppyTessellationError(ValueError):
    """Every cos(omega) of the feasible domain is compatible (K = 0 parallelograms, strips)."""


class IncompatibleCountError(RuntimeError):
    """A compatible-state search found other than 1 or 2 states (contradicts Theorem 1)."""


class DesignError(ValueError):
    """The design problem failed (infeasible target state or no convergence)."""
