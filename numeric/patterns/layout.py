"""Index tables of an M x N pattern: vertices, slits, panels, voids and hinges (SM Sec. IV).

Independent of the geometry.  Conventions (the same as the SM's wherever its indices are
consistent): panels ``P[i,j]``, ``i = 1..M`` (columns, left to right), ``j = 1..N`` (rows,
bottom to top).  *Nodes* ``(p, q)``, ``p = 0..M``, ``q = 0..N`` are the grid points; node
``(p, q)`` is the top-right corner of ``P[p,q]``.  Every interior node carries the slit
``C[p,q]`` with the two division vertices ``x[p,q]`` (``X1``, key ``(p, q, 0)``) and ``x'[p,q]``
(``X2``, key ``(p, q, 1)``); a boundary node has one vertex (``x = x'``, eq:supp-sp-EqSysBC).

* ``p + q`` even, horizontal slit: ``F2 = x[p-1,q]``, ``F1 = x'[p+1,q]``; the void sides
  ``a, b, c, d`` belong to ``P[p,q], P[p+1,q], P[p+1,q+1], P[p,q+1]``.
* ``p + q`` odd, vertical slit (turned by +90 degrees): ``F2 = x'[p,q-1]``, ``F1 = x[p,q+1]``,
  sides on ``P[p+1,q], P[p+1,q+1], P[p,q+1], P[p,q]``.

Panel corners are listed ``BL, BR, TR, TL`` (counter-clockwise seen from outside); panels
are ordered row by row (``j`` outer, ``i`` inner).  Two neighbouring panels share exactly one
hinge vertex (``hinge_of``).
"""
from __future__ import annotations

import numpy as np

__all__ = ["Layout"]


class Layout:
    """Index tables of an M x N pattern (independent of the geometry)."""

    def __init__(self, M, N):
        self.M, self.N = M, N
        self.vid = {}          # (p, q, 0|1) -> vertex id; 0 = x (X1), 1 = x' (X2)
        nv = 0
        self.boundary = []     # vertex ids of boundary nodes, with (p, q)
        for q in range(N + 1):
            for p in range(M + 1):
                if 0 < p < M and 0 < q < N:
                    self.vid[(p, q, 0)] = nv
                    self.vid[(p, q, 1)] = nv + 1
                    nv += 2
                else:
                    self.vid[(p, q, 0)] = self.vid[(p, q, 1)] = nv
                    self.boundary.append((nv, p, q))
                    nv += 1
        self.nv = nv
        self.nodes = [(p, q) for q in range(1, N) for p in range(1, M)]
        self.node_index = {n: k for k, n in enumerate(self.nodes)}
        # slit ends
        self.f2, self.f1, self.x1, self.x2 = [], [], [], []
        for p, q in self.nodes:
            if (p + q) % 2 == 0:
                self.f2.append(self.vid[(p - 1, q, 0)])
                self.f1.append(self.vid[(p + 1, q, 1)])
            else:
                self.f2.append(self.vid[(p, q - 1, 1)])
                self.f1.append(self.vid[(p, q + 1, 0)])
            self.x1.append(self.vid[(p, q, 0)])
            self.x2.append(self.vid[(p, q, 1)])
        self.f2, self.f1, self.x1, self.x2 = map(np.array, (self.f2, self.f1, self.x1, self.x2))
        # unknowns: interior vertices
        self.free = np.array(sorted(set(self.x1.tolist()) | set(self.x2.tolist())), dtype=int)
        self.unk = -np.ones(nv, dtype=int)
        self.unk[self.free] = np.arange(len(self.free))
        # panels and their corner vertex ids (BL, BR, TR, TL)
        self.panel_ids = [(i, j) for j in range(1, N + 1) for i in range(1, M + 1)]
        self.panel_index = {pid: k for k, pid in enumerate(self.panel_ids)}
        self.panel_vertices = np.array([[self._corner_vid(i - 1, j - 1, "BL"),
                                         self._corner_vid(i, j - 1, "BR"),
                                         self._corner_vid(i, j, "TR"),
                                         self._corner_vid(i - 1, j, "TL")]
                                        for (i, j) in self.panel_ids], dtype=int)
        self._build_voids()

    def _corner_vid(self, p, q, role):
        """Vertex of node (p, q) seen from the panel for which the node is corner ``role``."""
        if not (0 < p < self.M and 0 < q < self.N):
            return self.vid[(p, q, 0)]
        even = (p + q) % 2 == 0
        if even:
            which = 0 if role in ("TR", "TL") else 1
        else:
            which = 0 if role in ("TL", "BL") else 1
        return self.vid[(p, q, which)]

    def _build_voids(self):
        """Per void: the panels on sides a, b, c, d and the four vertices F2, X1, F1, X2."""
        P = self.panel_index
        self.void_panels = []
        f2, x1, f1, x2 = (a.tolist() for a in (self.f2, self.x1, self.f1, self.x2))
        self.void_vertices = list(zip(f2, x1, f1, x2))
        for p, q in self.nodes:
            if (p + q) % 2 == 0:
                pan = (P[(p, q)], P[(p + 1, q)], P[(p + 1, q + 1)], P[(p, q + 1)])
            else:
                pan = (P[(p + 1, q)], P[(p + 1, q + 1)], P[(p, q + 1)], P[(p, q)])
            self.void_panels.append(pan)
        # hinges: vertex shared by two panels; for each void vertex the (next, prev) panels
        # (next holds the void edge towards the following vertex of F2 X1 F1 X2)
        self.hinge_of = {}     # frozenset(panels) -> vertex id
        self.hinge_voids = {}  # vertex id -> list of (void k, role r, next panel, prev panel)
        for k, pan in enumerate(self.void_panels):
            A, B, C, D = pan
            nxt_prev = ((A, D), (B, A), (C, B), (D, C))  # roles F2, X1, F1, X2
            for r in range(4):
                v = self.void_vertices[k][r]
                nx, pv = nxt_prev[r]
                self.hinge_voids.setdefault(v, []).append((k, r, nx, pv))
                key = frozenset((nx, pv))
                if self.hinge_of.get(key, v) != v:
                    raise AssertionError("two hinges between one pair of panels")
                self.hinge_of[key] = v
        corners = self.panel_vertices.tolist()
        for key, v in self.hinge_of.items():
            a, b = sorted(key)
            if v not in corners[a] or v not in corners[b]:
                raise AssertionError("hinge vertex is not a corner of both panels")
        self.hinges = sorted(self.hinge_of.values())

