"""Layer 1 — the one-degree-of-freedom objects: one slit (:mod:`.slit`, SM Sec. II), the loop of
a 3x3 tessellation (:mod:`.loop`, eq:sp-comp), its Moebius form (:mod:`.mobius`,
eq:sp-para-loop), the single-spring energy (:mod:`.spring`, SM Sec. VI.A) and the independent
3D-vector reference slit (:mod:`.reference`).  The closed forms of one slit and of the loop are
written once in :mod:`.kernel` against the arithmetic backends of :mod:`.backend` (float64
arrays and scalars, mpmath contexts) and :mod:`.backend_arb` (Arb balls); :mod:`.coefficients`
holds the slit coefficients and :mod:`.common` the shared argument checks and root solver.
Certified numerics: :mod:`.enclose` (balls containing the exact slit and loop values) and
:mod:`.certify_states` (certified compatible states of a loop).

May import: :mod:`numeric.input`.  New closed forms of one slit or one loop go here.
"""
