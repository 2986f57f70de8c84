"""The wall law for continuum solvers: the law read back from its product (:class:`stickslip.analysis.wall_law.law.WallLaw`) and the product itself (wall_law.nc, wall_law.csv).

How it interpolates and extrapolates is in the guide (``docs/guide/wall-law.md``).
"""
