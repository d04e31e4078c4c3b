"""M x N SQK tessellations: the public class :class:`Tessellation` (SM Sec. IV and VI).

``Tessellation`` is the geometry of :class:`numeric.patterns.square.SquarePattern` (the
undeployed pattern, eq:supp-sp-EqSys-1/2 with the boundary eq:supp-sp-BVC/BV; conventions
and the data contract are documented there) plus everything computed from it:

==========================  ==============================================================
``tess.deploy(c)``          relaxed tessellation at cos(omega) (:mod:`.kinematics`)
``tess.loop()``, ``slits``  the 3 x 3 loop around P[2,2] (:class:`numeric.slits.loop.Loop`)
``compatible_states()``     every compatible cos(omega*) (Theorem 1, eq:supp-sp-comp)
``tess.design(c)``          pattern compatible at cos(omega*) (eq:supp-sp-opt-loop)
``design_shape(w, lam)``    rim at omega* on the circle x = lam (eq:sp-opt-shape)
``energy_path(...)``        energies along the deployment path (:mod:`.energy`)
``mobility(joints)``        first-order freedom with spherical joints (:mod:`.mobility`)
``zero_energy_path(j)``     closed out-of-surface path (:mod:`.out_of_surface`)
``to_json``, ``to_obj``,    exports (:mod:`numeric.exports.export`)
``plot``
==========================  ==============================================================

Imports within the layer form a DAG: geodesic, layout, errors, inputs, progress < solver,
checks < square < propagation < placement < states < kinematics < design < shape_system <
shape_solve < shape_audit < shape < pattern.  Only
this module imports the facade's collaborators; none of them imports it.
"""
from __future__ import annotations

from numeric.patterns import design as _design
from numeric.patterns import kinematics as _kinematics
from numeric.patterns.errors import ConvergenceError, InfeasiblePatternError, PatternError
from numeric.patterns.geodesic import geodesic_distance, slerp
from numeric.patterns.square import SquarePattern

__all__ = ["Tessellation", "PatternError", "InfeasiblePatternError", "ConvergenceError",
           "slerp", "geodesic_distance"]


class Tessellation(SquarePattern):
    """An undeployed M x N SQK pattern with its kinematics, design, energy and exports.

    Build with :meth:`square` (conventions: :mod:`numeric.patterns.square`).  Attributes:
    ``K, M, N, side, kb, kd`` (``(M-1, N-1)`` arrays indexed ``[p-1, q-1]``), ``residual``
    (max abs residual of the pattern equations reached, a length; mpmath with ``dps``),
    ``dps``, ``G`` (float gnomonic coordinates of all vertices), ``Gmp`` (the same at ``dps``
    digits, when polished).

    >>> import math
    >>> t = Tessellation.square(3, 3, math.pi / 3, 1, kb=0.4)   # main text Fig. 2(b)
    >>> t.residual < 1e-15
    True
    >>> [round(float(x), 12) for x in t.compatible_states()]
    [-1.0, 1.0]
    >>> Tessellation.square(3, 3, "pi/3", 1, kb=0.4).G.tolist() == t.G.tolist()
    True
    """

    def deploy(self, cos_omega, dps=None, admissible=False):
        """The relaxed tessellation at ``cos(omega)`` (see :mod:`numeric.patterns.kinematics`);
        ``admissible=True`` raises :class:`numeric.patterns.overlap.InadmissibleError` when
        panels interpenetrate (:func:`numeric.patterns.placement.deploy`)."""
        return _kinematics.deploy(self, cos_omega, dps=dps, admissible=admissible)

    def feasible_range(self, tol=1e-15):
        """``(-1.0, c_r)``: the feasible range of cos(omega) of the whole tessellation (the
        tightest slit decides; :func:`numeric.patterns.states.feasible_range`)."""
        from numeric.patterns.states import feasible_range

        return feasible_range(self, tol=tol)

    def loop(self, dps=None):
        """The :class:`numeric.slits.loop.Loop` of the four slits around ``P[2,2]`` in
        ``cos(omega)`` (``dps``: slit sides at that precision; needs a pattern built with
        ``dps``)."""
        return _kinematics.loop_of(self, dps)

    def slits(self, dps=None):
        """The four loop slits (``Slit`` objects), in the order of :meth:`loop`."""
        return _kinematics.loop_slits(self, dps)

    def compatible_states(self, dps=None, n_grid=64, tol=None, certify=False, digits=30):
        """All compatible cos(omega*) (1 or 2 values, -1 always included); ``certify=True``
        (3 x 3): certified ``arb`` balls with a ``.certificate``; see
        :func:`numeric.patterns.kinematics.compatible_states`."""
        return _kinematics.compatible_states(self, dps=dps, n_grid=n_grid, tol=tol,
                                             certify=certify, digits=digits)

    def design(self, cos_omega_star, **kw):
        """Pattern near the given cut ratios compatible at cos(omega*) (eq:supp-sp-opt-loop);
        options of :func:`numeric.patterns.design.design` (e.g. ``progress=True``)."""
        return _design.design(self, cos_omega_star, **kw)

    def design_shape(self, omega_star, circle=-0.2, **kw):
        """Pattern whose deployed rim at ``omega_star`` (radians) lies on the circle
        ``x = circle`` (eq:sp-opt-shape); options of
        :func:`numeric.patterns.shape.design_shape`."""
        from numeric.patterns.shape import design_shape

        return design_shape(self, omega_star, circle=circle, **kw)

    def mobility(self, joints=None, cos_omega=None, **kw):
        """First-order internal degrees of freedom of the rigid panels in 3D with revolute
        (radial) or spherical joints (SM Sec. VIII), at the undeployed pattern
        (``cos_omega=None``) or at the deployed state ``cos_omega`` (which must close every
        hinge: a compatible state); ``joints``: None (all revolute), ``{hinge index:
        "revolute" | "spherical"}`` or the hinge indices (of :meth:`hinges`) made spherical.
        See :func:`numeric.patterns.mobility.mobility_of` (a dict with ``dof``)."""
        from numeric.patterns.mobility import mobility_of

        if cos_omega is None:
            corners = self.corners()
        else:
            corners = self.deploy(cos_omega).corners
        kw.setdefault("gap_tol", 1e-7)
        return mobility_of(corners, self.hinges(), joints=joints, K=float(self.K), **kw)

    def zero_energy_path(self, joints=None, cos_omega_star=None, **kw):
        """Closed rigid-panel configurations from cos(omega) = -1 to the compatible
        ``cos_omega_star`` with the given revolute/spherical joints, and the out-of-surface
        distance of every panel along them (SM Sec. VIII): see
        :func:`numeric.patterns.out_of_surface.zero_energy_path` (a ``ZeroEnergyPath``)."""
        from numeric.patterns.out_of_surface import zero_energy_path

        return zero_energy_path(self, joints=joints, cos_omega_star=cos_omega_star, **kw)

    def spherical_joints_for_transition(self, cos_omega_star=None, **kw):
        """Smallest sets of hinges whose spherical joints permit the zero-energy transition
        (SM Sec. VIII): see
        :func:`numeric.patterns.out_of_surface.spherical_joints_for_transition`."""
        from numeric.patterns.out_of_surface import spherical_joints_for_transition

        return spherical_joints_for_transition(self, cos_omega_star=cos_omega_star, **kw)

    def energy_path(self, cos_omegas, model="multispring", dps=None, **kw):
        """Energy along the deployment path (SM Sec. VI): see
        :func:`numeric.patterns.energy.energy_path`."""
        from numeric.patterns.energy import energy_path

        return energy_path(self, cos_omegas, model=model, dps=dps, **kw)

    def to_json(self):
        """The undeployed pattern as JSON (schema of :mod:`numeric.exports.export`)."""
        from numeric.exports.export import pattern_json

        return pattern_json(self)

    def to_obj(self):
        """The undeployed panels as Wavefront OBJ text."""
        from numeric.exports.export import obj_text

        return obj_text(self.corners(), self.panel_ids)

    def to_fold(self, frames=None, **kw):
        """The pattern as a FOLD document (:func:`numeric.exports.fold.to_fold`); ``frames``:
        cos(omega) values of deployed states exported as ``file_frames``."""
        from numeric.exports.fold import to_fold

        return to_fold(self, frames=frames, **kw)

    def to_html(self, path, cos_omegas=None, **kw):
        """Write the interactive deployment viewer (:func:`numeric.patterns.viewer.write_html`):
        one self-contained HTML file, a slider over ``cos_omegas`` (default: the feasible range)."""
        from numeric.patterns.viewer import write_html

        return write_html(self, path, cos_omegas=cos_omegas, **kw)

    def plot(self, path, view="pattern", title=None):
        """PNG of the undeployed panels (``view`` = "pattern" or "3d")."""
        from numeric.exports.export import hinge_points, plot

        return plot(self.corners(), self.K, path, view=view, title=title,
                    hinges=hinge_points(self) if view == "pattern" else None)

    def to_stl(self, thickness=0.0, path=None):
        """The undeployed panels as ASCII STL text (:func:`numeric.exports.stl.to_stl`;
        ``thickness > 0``: closed slabs), also written to ``path`` when given."""
        from numeric.exports.stl import to_stl

        return to_stl(self, thickness=thickness, path=path)

    def _repr_png_(self):
        """Notebook display: the pattern in its gnomonic chart (PNG bytes)."""
        from numeric.exports.reprs import tessellation_png

        return tessellation_png(self)

    def _repr_html_(self):
        """Notebook display: M, N, K, side, residual and the pattern plot."""
        from numeric.exports.reprs import tessellation_html

        return tessellation_html(self)

    def __repr__(self):
        return (f"Tessellation.square(M={self.M}, N={self.N}, side={self.side!r}, K={self.K!r}; "
                f"residual={float(self.residual):.2e})")
