"""What a shape design is claimed to be (SM Sec. VII, main text Fig. 4): bistable, and for a
hemisphere the half of a sphere that its mirror image completes.

* :func:`bistability`: the multispring energy (eq:supp-sp-energy, :mod:`numeric.patterns.
  energy`) along the deployment path from cos(omega) = -1 through cos(omega*) to the end of
  the feasible range.  A design compatible at omega* has zero energy at both states and a
  positive barrier between: it is bistable.
* :func:`mirror_shell`: the shell reflected in the plane ``x = 0`` (panels re-listed so that
  they stay counter-clockwise seen from outside) and how far its rim corners are from the
  original's, pairwise.
"""
from __future__ import annotations

import numpy as np

__all__ = ["bistability", "mirror_shell"]


def bistability(tess, cos_omega_star, before=16, after=10, zero_tol=1e-12, progress=False):
    """Energy path of ``tess`` on ``before`` steps from -1 to ``cos_omega_star`` and ``after``
    steps from there to the end of the feasible range.

    Returns a dict: ``cos_omegas``, ``energies`` (floats), ``zero_states`` (the energies at
    -1 and at cos(omega*)), ``barrier`` (the largest energy between them), ``min_between``
    (the smallest energy strictly between them), ``bistable`` (both zero to ``zero_tol``
    times the barrier and every state in between positive)."""
    from numeric.patterns.inputs import int_option, pattern_arg, real_arg, real_option

    pattern_arg(tess)
    c = real_arg(cos_omega_star, "cos_omega_star", "(-1, 1)")
    if not -1 < c < 1:
        raise ValueError(f"cos_omega_star must lie in (-1, 1), got {c!r}")
    before = int_option(before, "before", 1, 1000)
    after = int_option(after, "after", 0, 1000)
    zero_tol = real_option(zero_tol, "zero_tol", 0.0, 1.0, open_lo=False)
    _, top = tess.feasible_range()
    xs = list(np.linspace(-1.0, c, before + 1))
    if top > c and after > 0:
        xs += list(np.linspace(c, top, after + 1))[1:]
    recs = tess.energy_path(xs, progress=progress)
    E = np.array([float(r.energy) for r in recs])
    i_star = before
    between = E[1:i_star]
    barrier = float(between.max()) if len(between) else 0.0
    zeros = (float(E[0]), float(E[i_star]))
    ok = barrier > 0 and max(zeros) <= zero_tol * max(barrier, 1e-300) and \
        bool(np.all(between > 0))
    return {"cos_omegas": [float(x) for x in xs], "energies": E.tolist(),
            "zero_states": zeros, "barrier": barrier,
            "min_between": float(between.min()) if len(between) else 0.0, "bistable": ok}


def mirror_shell(corners, rim):
    """The shell ``corners`` (P, 4, 3) reflected in ``x = 0``; ``rim``: indices ``(panel,
    corner)`` of its rim corners.  Returns ``(mirrored, miss)``: the mirrored corners (each
    panel listed in reverse so it stays counter-clockwise seen from outside) and the largest
    distance between a rim corner and its image (zero when the rim lies in ``x = 0``)."""
    from numeric.patterns.shape_audit import corners_arg

    C = corners_arg(corners)
    m = C.copy()
    m[..., 0] *= -1
    m = m[:, ::-1, :]
    miss = max((float(np.linalg.norm(C[p][k] - m[p][3 - k])) for p, k in rim), default=0.0)
    return m, miss
