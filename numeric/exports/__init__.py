"""Layer 0 — exports: JSON, Wavefront OBJ and PNG writers over plain data (corner arrays,
panel ids, curvature).  They read the attributes of the objects they are given and import no
solver.

May import: :mod:`numeric.input`, numpy, matplotlib.
"""
