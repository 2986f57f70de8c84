"""The wall law at work: steady granular flows under mu(I) with every wall condition.

Downstream of the wall law (:class:`stickslip.analysis.wall_law.law.WallLaw`):
an inclined chute, plane shear and a vertical chute (:mod:`.geometries`),
each solved with no slip, Coulomb friction, the run's simulated law and the
paper's Navier reading of it (:mod:`.walls`), in SI units with the grains
and the rheology of :mod:`.materials`; :mod:`.product` makes ``flows.nc``.
"""
