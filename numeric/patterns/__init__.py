"""Layer 2 — tessellations: M x N patterns (:mod:`.pattern`, SM Sec. IV), their kinematics and
compatible states (:mod:`.kinematics`), design for a compatible state (:mod:`.design`,
eq:supp-sp-opt-loop) and the energies along the deployment path (:mod:`.energy`, SM Sec. VI).

May import: :mod:`numeric.slits`, :mod:`numeric.exports`, :mod:`numeric.input`.  Shape design,
mechanisms and other whole-pattern computations go here.
"""
