"""Layer 4 — figures: ``python -m numeric.figures.make_figures`` regenerates the README figures.

May import every layer below.
"""
