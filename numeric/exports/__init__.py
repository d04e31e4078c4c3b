"""Layer 0 — exports: JSON, Wavefront OBJ and PNG writers (:mod:`.export`) and FOLD, the origami
community's JSON format (:mod:`.fold`), STL of the panels with a thickness (:mod:`.stl`) and the
notebook displays of the package's objects (:mod:`.reprs`), over plain data (corner arrays, panel ids, hinges,
curvature).  They read the attributes of the objects they are given and import no
solver.

May import: :mod:`numeric.input`, numpy, matplotlib.
"""
