"""Records and exports of the energy path (SM Sec. VI): one record per requested state.

:class:`EnergyRecord` holds the numbers of a state (energy of eq:supp-sp-energy, constraint
residual, stationarity, multiplier); :class:`EnergyConfiguration` the deployed vertices with a
JSON export that carries the data to recompute the energy (:func:`energy_from_json`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from numeric.patterns.energy_network import SPRING_PAIRS, chord_lengths

__all__ = ["EnergyRecord", "EnergyConfiguration", "energy_from_json", "mpstr",
           "SPRING_LENGTHS"]

#: the ``spring_length`` values of an export and the form ``(eps, 1, 1)`` of their chord
#: ``sqrt(eps d_0^2 + d_1^2 + d_2^2)``: Euclidean (K >= 0) and Minkowski
#: ``sqrt(-G(d, d))``, ``G = diag(1, -1, -1)`` (K < 0; numeric.patterns.energy_network)
SPRING_LENGTHS = {"chord": (1.0, 1.0, 1.0), "minkowski chord": (-1.0, 1.0, 1.0)}


def mpstr(x, dps):
    """All ``dps`` digits of an mpmath number as text (independent of mp.dps)."""
    from mpmath import libmp

    return libmp.to_str(x._mpf_, int(dps) + 1)


def _num(x):
    return float(x)


@dataclass
class EnergyConfiguration:
    """A state on the energy path: the panel corners (shared hinge vertices) and its energy.

    ``to_json()`` (JSON text, like ``Configuration.to_json``) has the deploy schema (K, M, N,
    side, cos_omega, panels[id, corners], residual = |eta - cos(omega)|) plus ``energy``,
    ``spring_length`` ("chord" for K >= 0, "minkowski chord" for K < 0: corners are then
    Minkowski vectors on the hyperboloid), ``springs`` (the corner pairs) and per panel
    ``rest_corners`` (undeployed corners) so that the energy can be recomputed from the file
    alone (:func:`energy_from_json`); after an mpmath polish also ``energy_mp`` and per panel
    ``corners_mp`` (decimal strings).
    """

    model: object          # the SpringModel of the path
    Y: np.ndarray
    cos_omega: float
    energy: float
    residual: float
    Ymp: list | None = None
    dps: int | None = None

    @property
    def corners(self):
        """Deployed panel corners (P, 4, 3)."""
        return self.Y[self.model.corner_vertex]

    def to_json(self):
        """JSON text: the deploy schema plus energy and the data to recompute it."""
        import json

        m = self.model
        ids = m.meta.get("panel_ids") or [[p, 0] for p in range(m.P)]
        panels = []
        cv = m.corner_vertex
        for p in range(m.P):
            entry = dict(id=[int(v) for v in ids[p]], corners=self.Y[cv[p]].tolist(),
                         rest_corners=m.rest_corners[p].tolist())
            if self.Ymp is not None:
                entry["corners_mp"] = [[mpstr(c, self.dps) for c in self.Ymp[cv[p, k]]]
                                       for k in range(4)]
            panels.append(entry)
        doc = {
            "K": float(m.meta.get("K", m.K)),
            "M": None if m.meta.get("M") is None else int(m.meta["M"]),
            "N": None if m.meta.get("N") is None else int(m.meta["N"]),
            "side": None if m.meta.get("side") is None else float(m.meta["side"]),
            "cos_omega": float(self.cos_omega),
            "panels": panels,
            "residual": float(self.residual),
            "energy": float(self.energy),
            "spring_length": "chord" if m.K >= 0 else "minkowski chord",
            "springs": [list(p) for p in SPRING_PAIRS],
        }
        if hasattr(self.energy, "_mpf_"):
            doc["energy_mp"] = mpstr(self.energy, self.dps)
        return json.dumps(doc)


@dataclass
class EnergyRecord:
    """One step of the energy path.

    cos_omega, energy (E of eq:supp-sp-energy, or E_S for the single-spring model),
    constraint_residual |eta - cos(omega)|, stationarity (max norm of the chart gradient of
    the Lagrangian: the optimiser's first-order measure), configuration (with to_json()),
    multiplier (Lagrange multiplier of the angle constraint theta = pi - omega, so that
    dE/domega = lambda along the path), iterations (Newton iterations of the last corrector).
    overlap: the largest penetration depth between two panels of the state (a length, 0.0
    when none: :func:`numeric.patterns.overlap.overlap` on the panel corners).
    For ``model="single-spring"`` (a closed form, no optimisation) constraint_residual and
    stationarity are 0 by construction, configuration is None and overlap is that of the
    rigid-panel relaxed deployment ``tess.deploy(cos_omega)`` (``inf`` beyond the feasible
    range, where none exists).
    extra: ``"jumps"`` (when the path jumped branches since the previous record: one dict
    per jump, as in ``SpringModel.jump_log``: where the followed branch lost stability, its
    two softest constrained eigenvalues, each candidate minimum's energy and overlap, and
    the one chosen, the admissible one of lowest energy); ``"spectrum"`` and
    ``"spectrum_constrained"`` when asked.
    """

    cos_omega: float
    energy: float
    constraint_residual: float
    stationarity: float
    configuration: object = None
    multiplier: float = 0.0
    iterations: int = 0
    extra: dict = field(default_factory=dict)
    overlap: float = 0.0

    def as_dict(self):
        """The numbers of the record as floats (no configuration, no extra)."""
        return dict(cos_omega=_num(self.cos_omega), energy=_num(self.energy),
                    constraint_residual=_num(self.constraint_residual),
                    stationarity=_num(self.stationarity), multiplier=_num(self.multiplier),
                    iterations=self.iterations, overlap=float(self.overlap))


def energy_from_json(doc):
    """Recompute the multispring energy (eq:supp-sp-energy: chord springs, k = 1/l0) from an
    :meth:`EnergyConfiguration.to_json` export (text or the parsed dict).

    Needs ``spring_length`` in :data:`SPRING_LENGTHS` ("chord": Euclidean; "minkowski
    chord": ``sqrt(-G(d, d))``) and per panel ``corners`` and ``rest_corners`` (4 x 3 finite
    numbers); ``springs`` (corner pairs in 0..3) defaults to :data:`SPRING_PAIRS`.
    """
    if isinstance(doc, (str, bytes)):
        import json

        try:
            doc = json.loads(doc)
        except ValueError as exc:
            raise ValueError(f"doc is not JSON text: {exc}") from None
    if not isinstance(doc, dict):
        raise ValueError(f"doc must be JSON text or a dict (an energy configuration export), "
                         f"got {type(doc).__name__}")
    kind = doc.get("spring_length")
    if not (isinstance(kind, str) and kind in SPRING_LENGTHS):
        raise ValueError(f"doc['spring_length'] must be one of "
                         f"{', '.join(map(repr, SPRING_LENGTHS))}, got {kind!r}")
    h = np.array(SPRING_LENGTHS[kind])
    pairs = doc.get("springs", SPRING_PAIRS)
    try:
        pairs = [(int(a), int(b)) for a, b in pairs]
    except (TypeError, ValueError, OverflowError):
        raise ValueError("doc['springs'] must list corner pairs (a, b) in 0..3") from None
    if not all(0 <= a < 4 and 0 <= b < 4 and a != b for a, b in pairs):
        raise ValueError("doc['springs'] must list corner pairs (a, b) in 0..3 with a != b")
    panels = doc.get("panels")
    if not isinstance(panels, list):
        raise ValueError("doc['panels'] must be a list of panels")
    E = 0.0
    for panel in panels:
        try:
            y = np.array(panel["corners"], dtype=float)
            x = np.array(panel["rest_corners"], dtype=float)
        except (TypeError, ValueError, KeyError, IndexError, OverflowError):
            raise ValueError("every panel needs 'corners' and 'rest_corners' (4 x 3 numbers)") \
                from None
        if y.shape != (4, 3) or x.shape != (4, 3) or not (np.all(np.isfinite(y))
                                                          and np.all(np.isfinite(x))):
            raise ValueError("every panel needs 'corners' and 'rest_corners' (4 x 3 finite "
                             "numbers)")
        for a, b in pairs:
            l0 = float(chord_lengths(x[a] - x[b], h))
            l = float(chord_lengths(y[a] - y[b], h))
            if not l0 > 0:
                raise ValueError("a panel's rest corners coincide (rest length 0) or are not "
                                 "spacelike apart (minkowski chord)")
            if not l >= 0:
                raise ValueError("a panel's corners are not spacelike apart (minkowski chord)")
            E += 0.5 * (l - l0) ** 2 / l0
    return E
