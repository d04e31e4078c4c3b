"""Benchmark rows for ``sqk bench``: energy along the deployment path (numeric.patterns.energy).

``rows(quick)`` returns one dict per measurement (wall-clock seconds, reported, never
asserted):

* ``task="energy path"``: :func:`numeric.energy.energy_path` (Riemannian Newton / SQP with
  analytic gradient and sparse Hessian, continuation) on the 5 x 5 shell of Fig. 3
  (side pi/3, K = 1, k^b = k^d = 0.4) with 100 steps, and on a 12 x 12 shell (same side and
  ratios) with 50 steps (quick: only the first 25 of them, cos(omega) <= 0).
* ``task="SLSQP baseline"``: the same 5 x 5 path solved as in the SM (eq:supp-pl-opt-energy):
  spherical coordinates of every vertex, three of them fixed, the equality constraint
  ``eta = cos(omega)``, ``scipy.optimize.minimize(method="SLSQP")`` with finite-difference
  gradients, each step warm-started from the previous one (the first from the same
  kinematic start as the Newton path).  Fewer steps are timed (quick: 1, full: 5) and the
  time is scaled per step.  ``max_rel_dE`` is the largest relative difference of its
  energies from the Newton path at the same cos(omega); ``speedup`` = baseline seconds per
  step / Newton seconds per step.
"""
from __future__ import annotations

import math
import time

import numpy as np

__all__ = ["rows", "slsqp_path"]


def _shell(n, K=1.0):
    from numeric.patterns.pattern import Tessellation

    return Tessellation.square(n, n, math.pi / 3, K, kb=0.4)


def slsqp_path(model, cos_list, start=None, ftol=1e-12, maxiter=300):
    """The baseline: SLSQP with finite-difference gradients in spherical coordinates.

    Returns (energies, seconds).  ``start``: vertex positions for the first step.
    """
    from scipy.optimize import minimize

    R = 1.0 / model.sK
    Y = (model.Y0 if start is None else start).copy()

    def to_angles(Y):
        u = Y / R
        return np.arctan2(u[:, 1], u[:, 0]), np.arcsin(np.clip(u[:, 2], -1, 1))

    def to_points(phi, lat):
        return R * np.column_stack([np.cos(lat) * np.cos(phi), np.cos(lat) * np.sin(phi),
                                    np.sin(lat)])

    # fixed: phi, theta of the apex and phi of y_{1,2}  (three coordinates, as in the SM)
    phi0, lat0 = to_angles(Y)
    fixed_phi = np.zeros(model.V, bool)
    fixed_lat = np.zeros(model.V, bool)
    fixed_phi[[model.x1, model.f2]] = True
    fixed_lat[model.x1] = True

    def unpack(z, phi_ref, lat_ref):
        phi = phi_ref.copy()
        lat = lat_ref.copy()
        nf = int(np.sum(~fixed_phi))
        phi[~fixed_phi] = z[:nf]
        lat[~fixed_lat] = z[nf:]
        return to_points(phi, lat)

    energies = []
    t0 = time.perf_counter()
    for c in cos_list:
        phi, lat = to_angles(Y)
        z0 = np.concatenate([phi[~fixed_phi], lat[~fixed_lat]])
        fun = lambda z: model.energy(unpack(z, phi, lat))  # noqa: E731
        cons = {"type": "eq", "fun": lambda z: model.eta(unpack(z, phi, lat)) - c}
        res = minimize(fun, z0, method="SLSQP", constraints=[cons],
                       options=dict(ftol=ftol, maxiter=maxiter))
        Y = unpack(res.x, phi, lat)
        energies.append(model.energy(Y))
    return energies, time.perf_counter() - t0


def rows(quick: bool = False) -> list[dict]:
    from numeric.patterns.energy import SpringModel, energy_path

    out = []
    steps5 = 100
    steps12 = 50
    tess5 = _shell(5)
    m5 = SpringModel.from_tessellation(tess5)
    cos5 = list(np.linspace(-1, 1, steps5 + 1))
    t0 = time.perf_counter()
    rec5 = energy_path(m5, cos5, configurations=False, progress=False)
    t5 = time.perf_counter() - t0
    out.append(dict(task="energy path", size="5x5", steps=steps5, unknowns=2 * m5.V - 3,
                    seconds=t5, per_step=t5 / steps5,
                    barrier=max(float(r.energy) for r in rec5),
                    max_stationarity=max(float(r.stationarity) for r in rec5)))

    tess12 = _shell(12)
    m12 = SpringModel.from_tessellation(tess12)
    t0 = time.perf_counter()
    cos12 = list(np.linspace(-1, 1, steps12 + 1))
    if quick:
        cos12 = cos12[:steps12 // 2 + 1]       # same step size, first half of the path
    rec12 = energy_path(m12, cos12, configurations=False, progress=False)
    t12 = time.perf_counter() - t0
    n12 = len(cos12) - 1
    out.append(dict(task="energy path", size="12x12", steps=n12, unknowns=2 * m12.V - 3,
                    seconds=t12, per_step=t12 / n12, jumps=len(m12.jumps),
                    barrier=max(float(r.energy) for r in rec12),
                    max_stationarity=max(float(r.stationarity) for r in rec12)))

    nb = 1 if quick else 5
    cos_b = cos5[1:nb + 1]
    start = m5.kinematic_start(math.pi - math.acos(cos_b[0]))
    Eb, tb = slsqp_path(m5, cos_b, start=start)
    ref = {round(float(r.cos_omega), 12): float(r.energy) for r in rec5}
    rel = max(abs(e - ref[round(float(c), 12)]) / ref[round(float(c), 12)]
              for c, e in zip(cos_b, Eb))
    per_b = tb / nb
    out.append(dict(task="SLSQP baseline", size="5x5", steps=nb, unknowns=2 * m5.V - 3,
                    seconds=tb, per_step=per_b, max_rel_dE=rel,
                    speedup=per_b / (t5 / steps5)))
    return out


if __name__ == "__main__":  # pragma: no cover
    for r in rows(quick=True):
        print(r)
