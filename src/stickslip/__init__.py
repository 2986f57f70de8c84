"""Stick-slip of a particle on a plane under a fluctuating force.

Reproduces and extends Artoni, Canu & Santomaso, *Effective boundary
conditions for dense granular flows*: a particle pulled by a constant
tangential force T' and pressed by a normal force P'(t) that is piecewise
linear in time, with nodes drawn from a force distribution, sliding with
Amontons friction.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("stickslip")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

#: The public API at the top level, ``stickslip.simulate(...)``: name -> module.
#: Loaded on first use (PEP 562), not here: the simulation loads numba and the
#: force families scipy, a start-up cost that ``import stickslip`` (and a
#: solver that only reads a wall law) should not pay.
_EXPORTS = {
    "simulate": "simulation.replicas",
    "WallLaw": "analysis.wall_law.law",
    "make_distribution": "forces.distributions",
    # A steady flow with a wall law: its grains, bulk rheology and walls, and each geometry's solve.
    "Grains": "flows.materials",
    "Rheology": "flows.materials",
    "Walls": "flows.walls",
    "Flow": "flows.geometries",
    "chute": "flows.geometries",
    "plane_shear": "flows.geometries",
    "vertical_chute": "flows.geometries",
}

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


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'stickslip' has no attribute {name!r}")
    from importlib import import_module

    value = getattr(import_module(f".{module}", __name__), name)
    globals()[name] = value  # once: later look-ups do not come here
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
