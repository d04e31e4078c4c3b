"""Hysteresis of the energy path: a quasi-static sweep up in cos(omega), then back down.

The path of :func:`numeric.patterns.energy.energy_path` follows a branch of constrained
energy minima; where that branch ends at a fold (its softest constrained Hessian eigenvalue
reaches 0) it jumps to a neighbouring minimum (:meth:`PathFollower._escape`).  Swept back
from the end, the path stays on the branch it jumped to for as long as that branch exists,
and jumps back only where *that* branch folds: between the two folds both branches are
stable and the state depends on the history.  :func:`hysteresis` computes both sweeps on the
same grid: ``up`` (from the undeployed state, as ``energy_path``) and ``down`` (continuation
from the top state with decreasing opening, by the same predictor-corrector and the same
escape, toward the undeployed state), and where each jumped.
"""
from __future__ import annotations

import math

from numeric.exports.energy_plot import hysteresis_loop
from numeric.patterns.energy_follow import ConvergenceError
from numeric.patterns.energy_inputs import cos_values
from numeric.patterns.overlap import deepest_overlap

__all__ = ["hysteresis", "HysteresisSweep"]


class HysteresisSweep(dict):
    """Result of :func:`hysteresis` (a dict): ``cos_omega`` (the grid, ascending), ``up`` and
    ``down`` (energies on the grid for each sweep), ``overlap_up``, ``overlap_down``
    (largest panel penetration depth of each state), ``jumps_up`` and ``jumps_down``
    (cos(omega) of the last stable state before each jump), ``jump_log`` (the escapes'
    records, see ``SpringModel.jump_log``)."""

    def loop(self):
        """``(c_down, c_up)``: the interval where the sweeps disagree (both branches stable),
        from the jump of the down sweep to the jump of the up sweep, or None
        (:func:`numeric.exports.energy_plot.hysteresis_loop`)."""
        return hysteresis_loop(self)


def _sweep_down(m, Y, lam, state, cur, targets, max_halvings=30):
    """Continuation from ``(Y, lam)`` at opening ``cur`` through the descending ``targets``
    (radians); yields ``(target, Y, lam)``; jumps are appended to ``m.follower.jumps``."""
    f = m.follower
    h, prev = f.escape_step, None
    for tgt in targets:
        while cur > tgt + 1e-15:
            h = min(h, cur - tgt)
            accepted, h, halvings, prev = f.step(Y, lam, state, cur, tgt, h, prev,
                                                 direction=-1.0, max_halvings=max_halvings)
            if accepted is None:
                accepted = f._escape(Y, lam, state, cur, tgt, direction=-1.0)
                if accepted is None:
                    raise ConvergenceError(f"the down sweep stalled at cos(omega) = "
                                           f"{-math.cos(cur):.6g}")
                f.jumps.append(-math.cos(cur))
                h = max(h, f.escape_step / 2)
            Y, lam, info, cur = accepted
            state = info["state"]
            if halvings == 0:
                h *= f.growth(info)
        yield tgt, Y, lam


def hysteresis(tess, cos_omegas):
    """Energy of the multispring model (eq:supp-sp-energy) swept up and back down.

    ``tess``: a Tessellation or SpringModel; ``cos_omegas``: the grid, as for
    :func:`numeric.patterns.energy.energy_path` (ascending values from -1, or an int n for
    n + 1 equally spaced values on [-1, 1]).  The up sweep is the path of ``energy_path`` (the
    same follower, from the undeployed state); the down sweep starts from its last state and
    runs back to the first grid value.  Returns a
    :class:`HysteresisSweep`.  Errors as ``energy_path`` (ValueError, ConvergenceError).
    """
    from numeric.patterns.energy import _as_model

    cos_list, _ = cos_values(cos_omegas)
    if len(cos_list) < 2:
        raise ValueError("cos_omegas must hold at least two values for a sweep up and down")
    m = _as_model(tess)
    targets = [math.pi - math.acos(c) for c in cos_list]
    up, ov_up = [], []
    Y = lam = info = None
    for tgt, Y, lam, info in m.follow(targets):
        up.append(float(m.energy(Y)))
        ov_up.append(deepest_overlap(Y[m.corner_vertex], m.K)[0])
    jumps_up = list(m.follower.jumps)
    log_up = list(m.follower.jump_log)
    m.follower.jumps, m.follower.jump_log = [], []
    state = m.kkt(Y, lam, targets[-1])
    down, ov_down = [up[-1]], [ov_up[-1]]
    for tgt, Yd, _ld in _sweep_down(m, Y, lam, state, targets[-1], targets[-2::-1]):
        down.append(float(m.energy(Yd)))
        ov_down.append(deepest_overlap(Yd[m.corner_vertex], m.K)[0])
    return HysteresisSweep(cos_omega=[float(c) for c in cos_list], up=up, down=down[::-1],
                           overlap_up=ov_up, overlap_down=ov_down[::-1], jumps_up=jumps_up,
                           jumps_down=list(m.follower.jumps),
                           jump_log=dict(up=log_up, down=list(m.follower.jump_log)))
