"""The force distributions: analytic families, empirical densities, their samplers and stored tables.

Explained in docs/guide/forces.md.
"""
