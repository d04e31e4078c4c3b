"""First-order mobility of a tessellation of rigid panels in 3D (SM Sec. VIII).

Every panel is a rigid body in space with a twist ``(w_p, v_p)`` (angular and linear velocity;
a point ``x`` of the panel moves with ``v_p + w_p x x``).  Each hinge joins two panels at a
point ``h`` (the shared corner of a configuration in which every hinge is closed) and is

* ``"revolute"`` (the SQK hinge of the paper): the panels rotate relative to each other only
  about the radial direction ``n = h / |h|`` of the sphere (``n`` = the plane normal for
  K = 0): ``v_p + w_p x h = v_q + w_q x h`` (3 rows) and ``(w_p - w_q) x n = 0`` (2 rows);
* ``"spherical"`` (a ball joint, SM Fig. S10): only the point is shared (3 rows), so the
  panels may also turn out of the surface.

The first-order (infinitesimal) mobility is ``6 P - rank(J) - 6``: the dimension of the
twists that keep every joint, less the six rigid motions of space.  At a regular point of a
mechanism it is the number of internal degrees of freedom; at a degenerate configuration (the
compact undeployed state, where several voids close at once) it can exceed the finite count.
"""
from __future__ import annotations

import math

import numpy as np

from numeric.patterns.shape_audit import corners_arg

__all__ = ["mobility_of", "joint_kinds", "JOINTS"]

JOINTS = ("revolute", "spherical")


def joint_kinds(joints, n_hinges):
    """The joint type of each of ``n_hinges`` hinges (a list of "revolute" / "spherical") from
    None (all revolute), a mapping {hinge index: type} or a collection of hinge indices made
    spherical; ValueError for anything else."""
    out = ["revolute"] * n_hinges
    if joints is None:
        return out
    if isinstance(joints, str):
        raise ValueError("joints must be None, a mapping {hinge index: 'revolute' | "
                         "'spherical'} or a collection of hinge indices to make spherical, "
                         f"got the text {joints!r}")
    try:
        items = list(joints.items()) if isinstance(joints, dict) else \
            [(j, "spherical") for j in joints]
    except TypeError:
        raise ValueError("joints must be None, a mapping {hinge index: 'revolute' | "
                         "'spherical'} or a collection of hinge indices to make spherical, "
                         f"got {joints!r}") from None
    for key, kind in items:
        if isinstance(key, bool) or not isinstance(key, (int, np.integer)) \
                or not 0 <= int(key) < n_hinges:
            raise ValueError(f"joints: hinge index must be an integer in [0, {n_hinges - 1}], "
                             f"got {key!r}")
        if not isinstance(kind, str) or kind not in JOINTS:
            raise ValueError(f"joints: the joint of hinge {key} must be one of {JOINTS}, "
                             f"got {kind!r}")
        out[int(key)] = kind
    return out


def mobility_of(corners, hinges, joints=None, K=1.0, tol=1e-9, gap_tol=1e-9):
    """First-order mobility (module docstring) of panels with ``corners`` (P, 4, 3) joined at
    ``hinges`` (pairs ``((panel, corner), (panel, corner))``, as ``Tessellation.hinges()``).

    ``joints``: None (every hinge revolute), ``{hinge index: "revolute" | "spherical"}`` or a
    collection of hinge indices to make spherical.  ``K`` > 0: the radial direction is
    ``h / |h|``; ``K = 0``: the normal of the plane of the corners.  ``tol``: singular values
    below ``tol`` times the largest count as zero; ``gap_tol``: every hinge must be closed to
    ``gap_tol`` times the median edge length (a configuration of the mechanism).

    Returns a dict: ``dof`` (internal degrees of freedom to first order), ``rank``,
    ``unknowns`` (6 P), ``constraints`` (rows), ``singular_values`` (the smallest 8, for a
    look at how clear-cut the rank is) and ``joints`` (the type of each hinge).
    Raises ValueError for bad input or an open hinge.
    """
    C = corners_arg(corners)
    P = len(C)
    if P > 400:
        raise ValueError(f"mobility_of uses a dense rank (6 P unknowns); P must be at most 400, "
                         f"got {P}")
    H = list(hinges)
    kinds = joint_kinds(joints, len(H))
    if not (isinstance(K, (int, float, np.floating, np.integer)) and math.isfinite(K) and K >= 0):
        raise ValueError(f"K must be a finite number >= 0, got {K!r} (rigid panels move in "
                         "Euclidean space; K < 0 panels live on the Minkowski hyperboloid)")
    edges = np.linalg.norm(np.roll(C, -1, axis=1) - C, axis=2)
    scale = float(np.median(edges))
    if K == 0:
        e1, e2 = C[0, 1] - C[0, 0], C[0, 3] - C[0, 0]
        normal = np.cross(e1, e2)
        normal /= np.linalg.norm(normal)
    rows = []
    for idx, ((pa, ca), (pb, cb)) in enumerate(H):
        if not (0 <= pa < P and 0 <= pb < P and 0 <= ca < 4 and 0 <= cb < 4 and pa != pb):
            raise ValueError(f"hinges: entry {idx} names panels/corners outside the pattern")
        ha, hb = C[pa, ca], C[pb, cb]
        if np.linalg.norm(ha - hb) > gap_tol * scale:
            raise ValueError(f"hinge {idx} is open by {np.linalg.norm(ha - hb):.3e} (more than "
                             f"gap_tol = {gap_tol:g} times the edge length): mobility needs a "
                             "configuration with every hinge closed")
        h = 0.5 * (ha + hb)
        # point: v_a + w_a x h - v_b - w_b x h = 0, with w x h = -[h]_x w
        hx = np.array([[0, -h[2], h[1]], [h[2], 0, -h[0]], [-h[1], h[0], 0]])
        block = np.zeros((3, 6 * P))
        block[:, 6 * pa:6 * pa + 3] = -hx
        block[:, 6 * pa + 3:6 * pa + 6] = np.eye(3)
        block[:, 6 * pb:6 * pb + 3] = hx
        block[:, 6 * pb + 3:6 * pb + 6] = -np.eye(3)
        rows.append(block)
        if kinds[idx] == "revolute":
            n = h / np.linalg.norm(h) if K > 0 else normal
            aux = np.array([1.0, 0, 0]) if abs(n[0]) < 0.9 else np.array([0, 1.0, 0])
            t1 = np.cross(n, aux)
            t1 /= np.linalg.norm(t1)
            t2 = np.cross(n, t1)
            rot = np.zeros((2, 6 * P))
            for r, t in enumerate((t1, t2)):          # (w_a - w_b) . t = 0: only about n
                rot[r, 6 * pa:6 * pa + 3] = t
                rot[r, 6 * pb:6 * pb + 3] = -t
            rows.append(rot)
    J = np.vstack(rows) if rows else np.zeros((0, 6 * P))
    # scale the angular columns by the length scale so the rank tolerance is unit-free
    Js = J.copy()
    for p in range(P):
        Js[:, 6 * p:6 * p + 3] /= scale
    sv = np.linalg.svd(Js, compute_uv=False) if len(Js) else np.zeros(0)
    rank = int(np.sum(sv > tol * sv[0])) if len(sv) else 0
    return dict(dof=6 * P - rank - 6, rank=rank, unknowns=6 * P, constraints=len(J),
                singular_values=[float(x) for x in np.sort(sv)[:8]], joints=kinds)
