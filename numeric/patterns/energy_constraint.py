"""The kinematic constraint of the energy path: the signed opening angle at the apex (SM Sec. VI.B).

The SM fixes the deployment state by ``eta(y_{1,2}, y_{2,2}, y'_{3,2}) = cos(omega)`` (SM,
definition of eta; eq:supp-pl-opt-energy).  Here it is imposed as ``theta(Y) = pi - omega``
with the *signed* opening angle

    theta = atan2(S, C),   S = sigma det[n, v1, v3],   C = eps <n, v1><n, v3> - <v1, v3>,

at the apex ``X1 = y_{2,2}``, where ``v1 = F2 - X1`` (``F2 = y_{1,2}``), ``v3 = F1 - X1``
(``F1 = y'_{3,2}``), ``<a, b> = eps a_0 b_0 + a_1 b_1 + a_2 b_2`` is the ambient form of
:mod:`numeric.patterns.energy_network` (``eps = +1`` for ``K >= 0``: the dot product;
``eps = -1`` for ``K < 0``: minus the Minkowski form ``G = diag(1, -1, -1)``) and
``n = sqrt(|K|) X1 + n0`` is the unit normal at ``X1``, ``<n, n> = eps`` (``X1/R`` on the
sphere of radius ``R = 1/sqrt(K)`` centred at the origin, the timelike unit normal
``sqrt(-K) X1`` of the hyperboloid ``G(y, y) = 1/|K|``, the fixed plane normal ``n0`` for
``K = 0``).  ``C`` is minus the product ``<t1, t3>`` of the tangential parts
``t = v - eps <n, v> n`` of ``v1`` and ``v3`` (the tangent planes of the hyperboloid are
spacelike, so ``<., .>`` is positive definite there and angles are measured with ``G``), and
``det[n, v1, v3] = det[n, t1, t3]`` is their signed area (invariant under rotations and proper
Lorentz transformations), so ``S^2 + C^2 = <t1, t1><t3, t3>`` and on the manifold
``cos(pi - theta) = -C/sqrt(S^2 + C^2)`` is the SM's ``eta``.  For ``K > 0`` this is
``S = sigma n . (v1 x v3)``, ``C = (n.v1)(n.v3) - v1.v3``.  Unlike ``eta``, ``theta`` has a
non-vanishing gradient at the compact states ``cos(omega) = -1, 1``.
``sigma = +-1`` is the side towards which the apex moves when the slit opens: the side of the
two panels hinged at the apex.  The sign is kept on purpose: under the unsigned ``eta`` alone,
states whose apex slit opens the other way (the panels folded through each other) satisfy the
constraint too, and they are not physical.

``S`` and ``C`` are written in ``q = (n, v1, v3)`` (small differences and a unit vector, not
the raw coordinates of size ``1/sqrt(|K|)``), so nothing cancels as ``K -> 0``.
"""
from __future__ import annotations

import functools
import math

import numpy as np

__all__ = ["eta", "metric_sign", "theta_parts", "q_of", "dq_dx", "grad_x", "theta_derivs",
           "wrap_angle", "OpeningConstraint"]


def metric_sign(K):
    """``eps`` of the ambient form: +1 for ``K >= 0``, -1 for ``K < 0`` (module docstring)."""
    return 1 if K >= 0 else -1


@functools.lru_cache(maxsize=2)
def theta_parts(eps=1):
    """Lambdified ``S``, ``C``, their gradients and Hessians in ``q = (n, v1, v3)`` (9 numbers).

    ``eps``: the sign of the ambient form (+1 for K >= 0, -1 for K < 0; module docstring).
    Returns ``{"S": (f, grad, hess), "C": (f, grad, hess)}``; every function takes the nine
    ``q`` values and ``sigma`` and works with floats and mpmath numbers alike.
    """
    import sympy as sy

    if eps not in (1, -1):
        raise ValueError(f"eps must be +1 or -1, got {eps!r}")
    e = sy.Integer(eps)
    qs = sy.symbols("q0:9", real=True)
    sig = sy.Symbol("sig", real=True)
    n = sy.Matrix(qs[0:3])
    v1 = sy.Matrix(qs[3:6])
    v3 = sy.Matrix(qs[6:9])

    def form(a, b):                     # <a, b> = eps a_0 b_0 + a_1 b_1 + a_2 b_2
        return e * a[0] * b[0] + a[1] * b[1] + a[2] * b[2]

    S = sig * n.dot(v1.cross(v3))       # det[n, v1, v3]
    C = e * form(n, v1) * form(n, v3) - form(v1, v3)
    args = list(qs) + [sig]
    out = {}
    for name, f in (("S", S), ("C", C)):
        grad = [sy.diff(f, x) for x in qs]
        hess = [[sy.diff(g, x) for x in qs] for g in grad]
        out[name] = (
            sy.lambdify(args, f, modules=[{}]),
            sy.lambdify(args, grad, modules=[{}]),
            sy.lambdify(args, hess, modules=[{}]),
        )
    return out


def q_of(x9, sK, n0):
    """``q = (n, v1, v3)`` from ``x9 = (X1, F2, F1)``: ``n = sK X1 + n0``, ``v1 = F2 - X1``,
    ``v3 = F1 - X1`` (generic arithmetic: floats or mpmath numbers)."""
    X1, F2, F1 = x9[0:3], x9[3:6], x9[6:9]
    return ([sK * X1[i] + n0[i] for i in range(3)] + [F2[i] - X1[i] for i in range(3)]
            + [F1[i] - X1[i] for i in range(3)])


def dq_dx(sK):
    """The constant Jacobian ``dq/dx9`` (9 x 9)."""
    eye = np.eye(3)
    z = np.zeros((3, 3))
    return np.block([[sK * eye, z, z], [-eye, eye, z], [-eye, z, eye]])


def grad_x(gq, sK):
    """``(dq/dx9)^T gq`` with generic arithmetic (floats or mpmath numbers)."""
    n, v1, v3 = gq[0:3], gq[3:6], gq[6:9]
    return ([sK * n[i] - v1[i] - v3[i] for i in range(3)] + list(v1) + list(v3))


def theta_derivs(x9, sK, sig, n0, order=2, eps=1):
    """``theta``, its gradient (9) and Hessian (9 x 9) in ``x9 = (X1, F2, F1)``, float64.

    ``sK = sqrt(|K|)``, ``eps`` the sign of the ambient form (:func:`metric_sign`).
    ``order`` 0, 1 or 2 says how many derivatives are computed (the others are None).
    """
    parts = theta_parts(eps)
    x9 = np.asarray(x9, float)
    q = q_of(x9, float(sK), np.asarray(n0, float))
    args = [float(v) for v in q] + [float(sig)]
    S = parts["S"][0](*args)
    C = parts["C"][0](*args)
    th = math.atan2(S, C)
    if order == 0:
        return th, None, None
    A = dq_dx(float(sK))
    gS = A.T @ np.array(parts["S"][1](*args), float)
    gC = A.T @ np.array(parts["C"][1](*args), float)
    D = S * S + C * C
    g = (C * gS - S * gC) / D
    if order == 1:
        return th, g, None
    HS = A.T @ np.array(parts["S"][2](*args), float) @ A
    HC = A.T @ np.array(parts["C"][2](*args), float) @ A
    num = C * gS - S * gC
    dnum = np.outer(gS, gC) + C * HS - np.outer(gC, gS) - S * HC  # d(num_i)/dx_j = [i, j]
    dD = 2 * S * gS + 2 * C * gC
    H = dnum / D - np.outer(num, dD) / D ** 2
    H = 0.5 * (H + H.T)
    return th, g, H


def wrap_angle(x):
    """Angle difference wrapped to ``(-pi, pi]``."""
    return (x + math.pi) % (2 * math.pi) - math.pi


def eta(v1, v2, v3, K, n0=None):
    """The SM's eta(v1, v2, v3): cosine of the angle at v2 between the arcs to v1 and v3.

    ``K != 0``: the SM formula ``<a, b> / sqrt(<a, a><b, b>)`` with ``a = v1 x v2``,
    ``b = v3 x v2`` and the ambient form of the module docstring (the dot product on the
    sphere centred at the origin, K > 0; minus the Minkowski form on the hyperboloid, K < 0,
    where ``metric a`` is the Minkowski normal of the plane of the geodesic v2 v1 and the
    angle between the two planes is the angle between the geodesics at v2).  ``K = 0``: the
    planar analogue (angle between v1 - v2 and v3 - v2).  ``n0`` is not used.
    """
    v1, v2, v3 = (np.asarray(v, float) for v in (v1, v2, v3))
    if K != 0:
        h = np.array([metric_sign(K), 1.0, 1.0])
        a = np.cross(v1, v2)
        b = np.cross(v3, v2)
        return float((a * h) @ b / math.sqrt(((a * h) @ a) * ((b * h) @ b)))
    a = v1 - v2
    b = v3 - v2
    return float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))


class OpeningConstraint:
    """The constraint ``theta(Y) = pi - omega`` on the vertices of a :class:`SpringNetwork`.

    Parameters
    ----------
    network : numeric.patterns.energy_network.SpringNetwork
    omega_triple : three ``(panel_index, corner_index)``
        The corners giving ``y_{1,2}, y_{2,2}, y'_{3,2}`` with
        ``cos(omega) = eta(y_{1,2}, y_{2,2}, y'_{3,2})``; they must be three distinct vertices
        on a straight slit (geodesic) in the undeployed pattern.
    orientation : +1, -1 or None
        ``sigma``; ``None`` derives it from the pattern (the apex moves towards the panels
        hinged at it).

    Attributes ``f2, x1, f1`` are the vertex indices of ``y_{1,2}, y_{2,2}, y'_{3,2}``,
    ``triple = (x1, f2, f1)`` the order of the 9 coordinates ``x9``, ``sigma`` the sign.
    """

    def __init__(self, network, omega_triple, orientation=None):
        self.network = net = network
        try:
            triple = [tuple(int(v) for v in pc) for pc in omega_triple]
        except (TypeError, ValueError, OverflowError):
            raise ValueError(f"omega_triple must be three (panel, corner) pairs of integers, "
                             f"got {omega_triple!r}") from None
        if len(triple) != 3 or any(len(pc) != 2 for pc in triple):
            raise ValueError("omega_triple must be three (panel, corner) pairs")
        for p, c in triple:
            if not (0 <= p < net.P and 0 <= c < 4):
                raise ValueError(f"omega_triple corner {(p, c)} out of range (panel in "
                                 f"[0, {net.P - 1}], corner in [0, 3])")
        f2, x1, f1 = (int(net.corner_vertex[pc]) for pc in triple)
        if len({f2, x1, f1}) != 3:
            raise ValueError("the omega triple must be three distinct vertices")
        self.f2, self.x1, self.f1 = f2, x1, f1
        self.triple = (x1, f2, f1)
        if orientation is None:
            orientation = self._orientation()
        if isinstance(orientation, (bool, np.bool_)) \
                or not isinstance(orientation, (int, float, np.integer, np.floating)) \
                or orientation not in (1, -1):
            raise ValueError(f"orientation must be +1, -1 or None, got {orientation!r}")
        self.sigma = int(orientation)
        th0 = self.theta(net.Y0)
        if abs(th0) > 1e-6:
            raise ValueError(f"the omega triple is not a straight slit in the undeployed "
                             f"pattern (opening angle {math.pi - abs(th0):.6g} rad)")

    def _orientation(self):
        net = self.network
        Y0 = net.Y0
        x1 = self.x1
        panels = [p for p in range(net.P) if x1 in net.corner_vertex[p]]
        centroid = Y0[np.unique(net.corner_vertex[panels].ravel())].mean(0)
        n = net.normal(Y0[[x1]])[0]
        u = centroid - Y0[x1]
        u -= net.eps * n * net.inner(n, u)          # tangential part
        t = Y0[self.f1] - Y0[self.f2]
        s = float(n @ np.cross(t, u))               # det[n, t, u], the sign of S
        if abs(s) < 1e-12 * net.length_scale ** 2:
            raise ValueError("cannot determine the opening direction from the pattern; "
                             "pass orientation=+1 or -1")
        return 1 if s > 0 else -1

    def x9(self, Y):
        """The nine coordinates ``(X1, F2, F1)`` of the constraint at vertex positions Y."""
        return np.concatenate([Y[self.x1], Y[self.f2], Y[self.f1]])

    def derivs(self, Y, order=2):
        """``theta``, gradient (9) and Hessian (9 x 9) in ``x9`` (see :func:`theta_derivs`)."""
        net = self.network
        return theta_derivs(self.x9(Y), net.sK, self.sigma, net.n0, order=order,
                            eps=metric_sign(net.K))

    def theta(self, Y):
        """Signed opening angle pi - omega at the apex (0 in the undeployed pattern)."""
        return self.derivs(Y, order=0)[0]

    def eta(self, Y):
        """cos(omega) = eta(y_{1,2}, y_{2,2}, y'_{3,2}) as printed in the SM."""
        return eta(Y[self.f2], Y[self.x1], Y[self.f1], self.network.K)
