# What a type checker sees of the package's top level. At run time
# `__init__.py` loads these names on first use (PEP 562); importing them here
# instead costs nothing at run time, and the package's code digests, which
# read only `.py` files, stay as they are. tests/unit/test_typing.py checks
# that this stub and `stickslip.__all__` name the same objects.
from .analysis.wall_law import WallLaw as WallLaw
from .forces.distributions import make_distribution as make_distribution
from .simulation.replicas import simulate as simulate

__version__: str
__all__ = ["WallLaw", "__version__", "make_distribution", "simulate"]
