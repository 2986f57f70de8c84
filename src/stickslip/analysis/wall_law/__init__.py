"""The wall law for continuum solvers: the law read back from its product (:class:`stickslip.analysis.wall_law.law.WallLaw`, also ``stickslip.WallLaw``) and the product itself (wall_law.nc, wall_law.csv).

The law is in :mod:`.law`, what it is built from in :mod:`.pchip`,
:mod:`.arguments` and :mod:`.files`, its product in :mod:`.product`; how it
interpolates and extrapolates is in the guide (``docs/guide/wall-law.md``).
"""
