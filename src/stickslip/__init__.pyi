# What a type checker sees of the package's top level, where `__init__.py`
# loads these names on first use (PEP 562). A stub is never imported, so its
# imports cost nothing at run time and leave the package's code digests (read
# from the `.py` files) as they are. tests/unit/test_typing.py checks that it
# and `stickslip.__all__` name the same objects.
from .analysis.wall_law.law import WallLaw as WallLaw
from .flows.geometries import Flow as Flow
from .flows.geometries import chute as chute
from .flows.geometries import plane_shear as plane_shear
from .flows.geometries import vertical_chute as vertical_chute
from .flows.materials import Grains as Grains
from .flows.materials import Rheology as Rheology
from .flows.walls import Walls as Walls
from .forces.distributions import make_distribution as make_distribution
from .simulation.replicas import simulate as simulate

__version__: str
__all__ = [
    "Flow",
    "Grains",
    "Rheology",
    "WallLaw",
    "Walls",
    "__version__",
    "chute",
    "make_distribution",
    "plane_shear",
    "simulate",
    "vertical_chute",
]
