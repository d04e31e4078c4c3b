"""Layer 0 — input and precision: the safe grammar for text (:mod:`.parse`), the one rule for
what counts as a number (:mod:`.numbers`) and the private mpmath working contexts
(:mod:`.precision`).

May import: the standard library, numpy, mpmath (SymPy lazily, for exact parsing).  Nothing
else of the package.
"""
