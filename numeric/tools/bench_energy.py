"""Benchmark rows for ``sqk bench``: energy along the deployment path (numeric.patterns.energy).

The shells are the n x n patterns of Fig. 3 (side pi/3, K = 1, k^b = k^d = 0.4) and the path
is cos(omega) on the equally spaced grid ``linspace(-1, 1, steps + 1)``.  ``rows(quick)``
returns one dict per measurement, each timed ``repeats`` times with BLAS pinned to one thread
(:mod:`numeric.tools.bench_timing`) and reported as ``median`` and ``spread = [min, max]``
seconds for the whole row, plus ``per_step`` (median / steps); reported, never asserted:

* ``task="energy path"``: :func:`numeric.patterns.energy.energy_path` (Riemannian Newton /
  SQP with analytic gradient and sparse Hessian, continuation from the compact state) on the
  5 x 5 shell over the whole 100-step path, and on a 12 x 12 shell over 50 steps (quick: its
  first 10 steps).
* ``task="Newton, first steps"`` and ``task="SLSQP baseline"``: the *same* first ``k`` steps
  of the 5 x 5 path (k = 5, quick: 1), cos(omega) = the grid values after -1.  Newton is
  :func:`energy_path` on exactly these values (it starts at the compact state); the baseline
  (:func:`slsqp_path`) is the SM's formulation (eq:supp-pl-opt-energy): spherical coordinates
  of every vertex, three of them fixed, the equality constraint ``eta = cos(omega)``,
  ``scipy.optimize.minimize(method="SLSQP")`` with finite-difference gradients, the first
  step from the kinematic start and each next one warm-started from the previous.
  ``speedup`` = median SLSQP / median Newton over these same steps (``speedup_range`` from
  the spreads, ``speedup_cpu`` from the median process CPU times); ``max_rel_dE`` = the
  largest relative difference of SLSQP's energies from Newton's at the same cos(omega).
* ``task="path at size"``: the same 40-step path (``linspace(-1, 1, 41)``) on the n x n
  shells of ``SCALE_SIZES`` (5, 10, 20, 50; quick: 5, 10), model built untimed, one run each
  for 20 and 50 (a 50 x 50 path is minutes); ``per_step`` = median / 40, ``jumps`` = the
  branch jumps on the way.  ``task="fit"``: the exponent ``p`` of per-step time ~
  unknowns^p (least squares on log-log over those sizes; 1 is linear).
"""
from __future__ import annotations

import math
import time

import numpy as np

from numeric.tools.bench_timing import fit_exponent, timed

__all__ = ["rows", "slsqp_path", "SCALE_SIZES", "QUICK_SCALE_SIZES"]

SCALE_SIZES = (5, 10, 20, 50)
QUICK_SCALE_SIZES = (5, 10)
SCALE_STEPS = 40


def _shell(n, K=1.0):
    from numeric.patterns.pattern import Tessellation

    return Tessellation.square(n, n, math.pi / 3, K, kb=0.4)


def slsqp_path(model, cos_list, start=None, ftol=1e-12, maxiter=300):
    """The baseline: SLSQP with finite-difference gradients in spherical coordinates.

    Returns ``(energies, seconds)``: the energies at ``cos_list`` (increasing cos(omega) in
    (-1, 1]) and the wall time of the steps.
    ``start``: vertex positions for the first step (default: the model's undeployed ones).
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
        energies.append(float(model.energy(Y)))
    return energies, time.perf_counter() - t0


def _path_row(model, cos, size, steps, repeats, budget, **extra):
    from numeric.patterns.energy import energy_path

    st, rec = timed(lambda: energy_path(model, cos, configurations=False, progress=False),
                    repeats, budget)
    return dict(task="energy path", size=size, steps=steps, unknowns=2 * model.V - 3, **st,
                per_step=st["median"] / steps,
                barrier=max(float(r.energy) for r in rec),
                max_stationarity=max(float(r.stationarity) for r in rec), **extra), rec


def rows(quick: bool = False) -> list[dict]:
    """The energy benchmark rows (see the module docstring)."""
    from numeric.patterns.energy import SpringModel, energy_path

    out = []
    m5 = SpringModel.from_tessellation(_shell(5))
    cos5 = list(np.linspace(-1, 1, 101))
    energy_path(m5, cos5[:3], configurations=False, progress=False)  # warm-up, untimed
    row, _ = _path_row(m5, cos5, "5x5", 100, 3 if quick else 5, 5.0 if quick else 10.0)
    out.append(row)

    m12 = SpringModel.from_tessellation(_shell(12))
    cos12 = list(np.linspace(-1, 1, 51))
    n12 = 10 if quick else 50
    row, _ = _path_row(m12, cos12[:n12 + 1], "12x12", n12, 3,
                       None if quick else 20.0)
    row["jumps"] = len(m12.jumps)
    out.append(row)

    k = 1 if quick else 5
    cos_k = cos5[1:k + 1]
    span = f"{cos_k[0]:.2f} .. {cos_k[-1]:.2f}"
    nt, rec = timed(lambda: energy_path(m5, cos_k, configurations=False, progress=False),
                    3 if quick else 5, 2.0 if quick else 5.0)
    out.append(dict(task="Newton, first steps", size="5x5", steps=k, cos_omega=span,
                    unknowns=2 * m5.V - 3, **nt, per_step=nt["median"] / k))
    newton_E = [float(r.energy) for r in rec]
    start = m5.kinematic_start(math.pi - math.acos(cos_k[0]))
    st, (Eb, _) = timed(lambda: slsqp_path(m5, cos_k, start=start), 1 if quick else 3,
                   None if quick else 30.0)
    rel = max(abs(e - n) / abs(n) for e, n in zip(Eb, newton_E))
    out.append(dict(task="SLSQP baseline", size="5x5", steps=k, cos_omega=span,
                    unknowns=2 * m5.V - 3, **st, per_step=st["median"] / k, max_rel_dE=rel,
                    speedup=st["median"] / nt["median"],
                    speedup_cpu=st["cpu_median"] / nt["cpu_median"],
                    speedup_range=[st["spread"][0] / nt["spread"][1],
                                   st["spread"][1] / nt["spread"][0]]))
    out += _scale_rows(quick)
    return out


def _scale_rows(quick):
    from numeric.patterns.energy import SpringModel

    cos = list(np.linspace(-1, 1, SCALE_STEPS + 1))
    sizes = QUICK_SCALE_SIZES if quick else SCALE_SIZES
    rows_, unknowns, per = [], [], []
    for n in sizes:
        m = SpringModel.from_tessellation(_shell(n))
        reps = 1 if n >= 20 else (2 if quick else 3)
        row, _ = _path_row(m, cos, f"{n}x{n}", SCALE_STEPS, reps, None)
        row["task"] = "path at size"
        row["jumps"] = len(m.jumps)
        rows_.append(row)
        unknowns.append(row["unknowns"])
        per.append(row["per_step"])
    rows_.append(dict(task="fit", of="path at size", exponent=fit_exponent(unknowns, per),
                      sizes=", ".join(f"{n}x{n}" for n in sizes)))
    return rows_


if __name__ == "__main__":  # pragma: no cover
    for r in rows(quick=True):
        print(r)
