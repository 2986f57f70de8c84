"""What a solver's fresh interpreter loads to read a wall law, and the top-level API from a cold start.

A solver that only reads ``wall_law.nc`` needs numpy and netCDF4: it must
not pay for numba, scipy, xarray or pandas (what the modules that build the
product load). ``import stickslip`` alone loads not even numpy; its
top-level names load their modules on first use, without an import cycle.
No timing is asserted: which modules load is what decides the time.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
from runs import REPO

from stickslip import WallLaw

SRC = REPO / "src"

#: Third-party packages the reading path must not load (the product's builders do).
HEAVY = ("numba", "llvmlite", "scipy", "xarray", "pandas", "matplotlib", "snakemake", "yaml")


def _fresh(code: str) -> dict:
    """Run ``code`` in a new interpreter (this checkout's sources first); it prints one JSON object."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(SRC), os.environ.get("PYTHONPATH")])))
    result = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, env=env, timeout=300
    )
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.splitlines()[-1])


def _loaded(names):
    return f"sorted({{m.split('.')[0] for m in sys.modules}} & set({list(names)!r}))"


def test_reading_a_wall_law_loads_numpy_and_netcdf4_only(tiny_run):
    product = tiny_run / "results/test/wall_law.nc"
    T = [0.0, 0.1, 0.5, 0.9, 0.999]
    out = _fresh(
        f"""
        import json, sys
        from stickslip import WallLaw
        law = WallLaw.from_file({str(product)!r})
        V = law.slip_velocity({T!r})
        print(json.dumps({{
            "heavy": {_loaded(HEAVY)},
            "light": {_loaded(("numpy", "netCDF4"))},
            "V": V.tolist(),
            "T": law.tangential_force(V).tolist(),
            "theta": law.temperature(V).tolist(),
            "constants": law.constants,
        }}))
        """
    )
    assert out["heavy"] == [], f"reading a wall law loaded {out['heavy']}"
    assert out["light"] == ["netCDF4", "numpy"]
    # The same law as the product's reader in this process, which has every module loaded.
    law = WallLaw.from_file(product)
    V = law.slip_velocity(T)
    np.testing.assert_array_equal(out["V"], V)
    np.testing.assert_array_equal(out["T"], law.tangential_force(V))
    np.testing.assert_array_equal(out["theta"], law.temperature(V))
    assert out["constants"] == law.constants


def test_import_stickslip_is_light_and_its_top_level_names_load_on_use():
    out = _fresh(
        f"""
        import json, sys
        import stickslip
        before = {_loaded(("numpy", *HEAVY))}
        from stickslip import make_distribution, simulate, WallLaw
        import stickslip.simulation.replicas, stickslip.forces.distributions, stickslip.analysis.wall_law.law
        print(json.dumps({{
            "before": before,
            "same": [simulate is stickslip.simulation.replicas.simulate, make_distribution is stickslip.forces.distributions.make_distribution,
                     WallLaw is stickslip.analysis.wall_law.law.WallLaw],
        }}))
        """
    )
    assert out["before"] == [], f"import stickslip loaded {out['before']}"
    assert out["same"] == [True, True, True]
