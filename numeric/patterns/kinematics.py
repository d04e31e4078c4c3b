"""Deployment kinematics of an M x N SQK tessellation (SM Sec. IV, eq:supp-sp-trans,
eq:supp-sp-complementary, eq:supp-sp-deformation, eq:supp-sp-comp).

Kinematic parameter: ``omega = beta`` of the slit ``C[2,2]`` (SM: omega = beta_{2,2}), the
opening angle at ``X1 = x[2,2]`` between the void side ``a`` (panel ``P[2,2]``) and side ``b``
(panel ``P[3,2]``); ``cos(omega) = -1`` is the undeployed (compact) state.  For a strip the
slit is ``C[min(2, M-1), min(2, N-1)]``.  In the 3 x 3 loop of the main text this is
``beta_1`` (``tess.loop()`` acts on the same variable).  Conventions of the pattern:
:mod:`numeric.patterns.square`.

Relaxed tessellation
--------------------
1. *Slit states.*  Each slit has one degree of freedom (:class:`numeric.slits.slit.Slit`: all four
   angles from ``x = cos(alpha)``).  The states of all slits are propagated along a spanning
   tree of the slit grid with the complementary relations eq:supp-sp-complementary (at a
   hinge shared by two voids the two angles sum to pi).  The tree starts at the slit whose F
   vertex is ``x[2,2]`` (``C[2,1]``, ``gamma[2,1] = pi - omega``; for strips the neighbour
   of the omega slit at its ``X1``, if any), so the omega slit's own state comes around the
   loop and the only non-zero gap of a 3 x 3 tessellation is at ``x'[2,2]``, as in
   eq:supp-sp-comp.  Tree edges that give the new slit's ``alpha`` or ``gamma`` are
   evaluated directly with ``Slit.angles`` (``gamma``: the same void relabelled from
   ``F1``, sides ``(c, d, a, b)``); edges giving ``beta`` or ``delta`` invert the monotone
   ``Slit.gbar`` (bisection + Newton; reflected void ``(d, c, b, a)`` for ``delta``).
   Edges of the first kind are preferred: for M, N >= 3 no inversion is needed; strips need
   them.  The angle passed between slits is ``x = -cos(theta)``; exactly at the compact
   state ``cos(omega) = -1`` everything is exact, while at the other compact end
   (``cos(omega) -> 1``, ``beta -> 0``) and at the domain ends (``alpha`` or ``gamma -> pi``)
   angles recovered from cosines carry about half the digits (gaps ~1e-8 in float64).
   The realised angle at ``x[2,2]`` between ``P[2,2]`` and ``P[3,2]`` is ``omega`` exactly
   (``eta`` of ``tess.omega_triple()`` on ``config.corners``).
2. *Panels.*  ``P[1,1]`` is fixed; panels are placed along the bottom row (left to right)
   and then up every column (eq:supp-sp-trans), each by the rotation about the shared hinge
   (eq:supp-sp-deformation).  At a void vertex ``V`` with void angle ``theta`` (undeployed
   ``theta_0 = 0`` at F1, F2 and ``pi`` at X1, X2) the panel holding the void edge to the next
   vertex of ``F2 X1 F1 X2`` turns by ``theta_0 - theta`` (counter-clockwise about the
   outward normal) relative to the panel holding the edge to the previous vertex.
3. *Residuals* (eq:supp-sp-comp).  The hinges between horizontal neighbours in rows
   ``j >= 2`` are disconnected: ``config.residuals[k]`` is the distance (a length) between
   the two images of the ``k``-th disconnected hinge vertex, ``config.disconnected[k]`` its
   ``(vertex, panel, panel)``.  All residuals vanish exactly at the compatible states: every
   slit owns a tree hinge whose rotation uses its own angle, so zero gaps force every
   complementary relation.

Modules
-------
This module gathers the public names of :mod:`numeric.patterns.propagation` (step 1, the
loop mismatch), :mod:`numeric.patterns.placement` (steps 2 and 3: :func:`deploy`,
:class:`Configuration`) and :mod:`numeric.patterns.states` (feasible domain, compatible
states).  None of them imports the facade :mod:`numeric.patterns.pattern`.
"""
from __future__ import annotations

from numeric.patterns.errors import (DeploymentDomainError, FloppyTessellationError,
                                     IncompatibleCountError)
from numeric.patterns.placement import Configuration, deploy
from numeric.patterns.propagation import (loop_mismatch, loop_of, loop_slits, propagate,
                                          relation_mismatches)
from numeric.patterns.states import compatible_states, feasible_interval

__all__ = ["Configuration", "deploy", "compatible_states", "loop_of", "loop_slits",
           "FloppyTessellationError", "IncompatibleCountError", "DeploymentDomainError",
           "feasible_interval", "loop_mismatch", "relation_mismatches", "propagate"]
