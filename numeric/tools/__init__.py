"""Layer 3 — tools: the ``sqk`` command line (:mod:`.cli` and one front end per command), the
cross-check table of ``sqk check`` with its seeded samples, and the benchmarks of
``sqk bench``.

May import every layer below.  Nothing below imports a tool.
"""
