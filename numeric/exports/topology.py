"""Corner topology shared by the exports and the solvers: the corner slots of the panels
(``4 * panel + corner``) merged into vertices at the hinges (a union-find)."""
from __future__ import annotations

import numpy as np

__all__ = ["merged_labels"]


def merged_labels(n, pairs):
    """Label ``0..m-1`` of each of ``n`` slots after merging every pair ``(a, b)`` of
    ``pairs``, numbered in the order of each class's first slot; returns ``(labels, m)``."""
    parent = list(range(n))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b in pairs:
        ra, rb = root(a), root(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    seen, labels = {}, np.empty(n, dtype=int)
    for i in range(n):
        labels[i] = seen.setdefault(root(i), len(seen))
    return labels, len(seen)
