"""Hypothesis strategies of the test suite, and the seeded sample generators re-exported.

The slits, loops and evaluation points are built by :mod:`numeric.tools.samples` (the same
construction ``sqk check`` uses with a seeded source); the strategies here pass a source that
draws from hypothesis, so shrinking and ``@example`` work on them.  Every name of
:mod:`numeric.tools.samples` is available here too (``x_range``, ``SlitParams``,
``SHAPE_KINDS``, ``random_slit_points``, ...).
"""
from hypothesis import strategies as st

from numeric.tools.samples import *  # noqa: F401,F403
from numeric.tools.samples import __all__ as _samples_all
from numeric.tools.samples import (K_KINDS, SHAPE_KINDS, build_loop, build_loop_point,
                                   build_point, build_slit)

__all__ = list(_samples_all) + ["slits", "slit_points", "mobius_slits", "loops", "mobius_loops",
                                "loop_points", "HypothesisSource"]


class HypothesisSource:
    """The randomness of :mod:`numeric.tools.samples` drawn from a hypothesis ``draw``."""

    def __init__(self, draw):
        self.draw = draw

    def choice(self, options):
        """One of ``options`` (hypothesis shrinks towards the first)."""
        return self.draw(st.sampled_from(list(options)))

    def unit(self):
        """A float in [0, 1]."""
        return self.draw(st.floats(0, 1, allow_nan=False))


def slits(shapes=SHAPE_KINDS, kinds=K_KINDS):
    """Strategy: ``SlitParams`` over the given shape and curvature kinds."""

    @st.composite
    def _s(draw):
        src = HypothesisSource(draw)
        shape = src.choice(shapes)
        kind = src.choice(kinds)
        return build_slit(src, shape=shape, kind=kind)
    return _s()


def mobius_slits(kinds=K_KINDS):
    """Strategy: Moebius slits ``a = c, b = d``."""
    return slits(shapes=("mobius",), kinds=kinds)


def slit_points(shapes=SHAPE_KINDS, kinds=K_KINDS, x_kinds=("interior", "compact",
                                                              "near_compact", "near_lower")):
    """Strategy: ``SlitPoint`` (slit, feasible x = cos(alpha)).

    The exact lower end (``alpha`` or ``gamma`` = pi, where gbar' is infinite) is excluded by
    default; pass ``x_kinds=X_KINDS`` to include it.
    """

    @st.composite
    def _p(draw):
        src = HypothesisSource(draw)
        slit = build_slit(src, shape=src.choice(shapes), kind=src.choice(kinds))
        return build_point(src, slit=slit, x_kinds=x_kinds)
    return _p()


def loops(mobius=False, kinds=K_KINDS):
    """Strategy: ``LoopCase`` of four slits sharing one curvature."""

    @st.composite
    def _l(draw):
        src = HypothesisSource(draw)
        return build_loop(src, mobius=mobius, kind=src.choice(kinds))
    return _l()


def mobius_loops(kinds=K_KINDS):
    """Strategy: loops of four Moebius slits (eq:sp-para-loop)."""
    return loops(mobius=True, kinds=kinds)


def loop_points(mobius=False, kinds=K_KINDS,
                x_kinds=("interior", "compact", "near_compact", "near_lower")):
    """Strategy: ``LoopPoint`` with ``x = cos(beta_1)`` in ``[-1, c_r]``.

    Here ``compact`` is ``x = -1`` and ``near_lower`` means near ``c_r`` (the deployment
    limit); ``lower`` (exactly ``c_r``) is excluded by default.
    """

    @st.composite
    def _lp(draw):
        src = HypothesisSource(draw)
        loop = build_loop(src, mobius=mobius, kind=src.choice(kinds))
        return build_loop_point(src, loop=loop, x_kinds=x_kinds)
    return _lp()
