"""The wall law for continuum solvers: the law read back from its product (:class:`WallLaw`, also ``stickslip.WallLaw``) and the product itself (wall_law.nc, wall_law.csv).

The law is in :mod:`.law`, what it is built from in :mod:`.pchip`,
:mod:`.arguments` and :mod:`.files`, its product in :mod:`.product`; how it
interpolates and extrapolates is in the guide (``docs/guide/wall-law.md``).
"""

from .files import curves_in
from .law import REGION_CODES, REGIONS, WallLaw

__all__ = ["REGIONS", "REGION_CODES", "WallLaw", "curves_in"]
