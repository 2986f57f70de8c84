"""The types a user's code sees of the public API, checked by mypy ([tool.mypy] in pyproject.toml).

Never run: ``assert_type`` fails the type check, not a test, when a public
name's type is not the one written here (``Any`` included, which an
unannotated function gives).
"""

from typing import assert_type

import numpy as np
import xarray as xr

import stickslip
from stickslip.forces.distributions import ForceDistribution


def _simulate() -> None:
    dataset = stickslip.simulate([0.2, 0.5], distribution={"family": "mueth", "b": 0.75}, replicas=4, seed=1)
    assert_type(dataset, xr.Dataset)
    assert_type(stickslip.simulate(0.5, distribution="exponential"), xr.Dataset)


def _make_distribution() -> None:
    distribution = stickslip.make_distribution({"family": "gamma"})
    assert_type(distribution, ForceDistribution)
    assert_type(stickslip.make_distribution(distribution), ForceDistribution)
    assert_type(distribution.mean, float)
    assert_type(distribution.support, tuple[float, float])
    assert_type(distribution.pdf([0.5, 1.0]), np.ndarray)
    assert_type(distribution.sample(np.random.default_rng(0), 10), np.ndarray)


def _wall_law() -> None:
    law = stickslip.WallLaw.from_file("results/paper/wall_law.nc")
    assert_type(law, stickslip.WallLaw)
    assert_type(law.mu, float)
    assert_type(law.region([0.1, 0.5]), np.ndarray | str)
    assert_type(stickslip.__version__, str)


def _flows() -> None:
    law = stickslip.WallLaw.from_file("results/paper/wall_law.nc")
    grains = stickslip.Grains(diameter=1e-3, density=2500.0)
    rheology = stickslip.Rheology(mu_s=0.38, mu_2=0.64, I_0=0.279)
    walls = stickslip.Walls(law, grains, rheology, friction=0.6)
    assert_type(walls.friction, float)
    assert_type(walls.slip_length, float)
    assert_type(walls.law, stickslip.WallLaw)
    assert_type(walls.law_slip(0.5, 1000.0), np.ndarray)
    flow = stickslip.chute(26.0, 0.02, "wall_law", walls)
    assert_type(flow, stickslip.Flow)
    assert_type(flow.velocity, np.ndarray)
    assert_type(flow.slip, tuple[float, ...])
    assert_type(flow.flow_rate, float)
    assert_type(flow.regime, str)
    assert_type(stickslip.plane_shear(0.5, 0.02, 1000.0, "no_slip", walls, points=21), stickslip.Flow)
    assert_type(stickslip.vertical_chute(300.0, 0.02, "navier", walls), stickslip.Flow)
    assert_type(grains.velocity_unit(1000.0), np.ndarray)
    assert_type(grains.navier_slip_length(0.63, rheology.I_0), float)
    assert_type(rheology.friction([0.1, 0.2]), np.ndarray)
