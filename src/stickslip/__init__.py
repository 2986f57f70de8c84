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
