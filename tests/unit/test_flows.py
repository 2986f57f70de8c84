"""The flows (stickslip.flows): closed forms, the law's root, the limits of the wall conditions, WallLaw.at, bad input.

The law is simulated once per module (the paper's forces, a short run); the
closed forms are checked against formulas written here or against scipy's
quadrature, to rounding or to the quadrature's own error estimate.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from runs import REPO
from scipy.integrate import quad

from stickslip.analysis.fitting.navier import fit_navier
from stickslip.analysis.wall_law.law import WallLaw
from stickslip.analysis.wall_law.product import exact_limits
from stickslip.flows.geometries import band_integrals, chute, plane_shear, vertical_chute
from stickslip.flows.materials import Grains, Rheology
from stickslip.flows.product import flow_setup, flows_dataset
from stickslip.flows.walls import Walls
from stickslip.model import laws
from stickslip.products.integrity import write_checksum
from stickslip.simulation.pooling import pooled_statistics
from stickslip.simulation.replicas import simulate
from stickslip.workflow.configuration import ConfigError, check_runs

MUETH = {"family": "mueth", "a": 3.0, "b": 0.75, "beta": 1.5}
T_GRID = np.array([0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.95])
RUN = dict(distribution=MUETH, intervals=20_000, burn_in=100, replicas=4, seed=3)
EPS = np.finfo(float).eps


def _law(mu=0.6438, tau=1.0):
    ds = simulate(T_GRID, mu=mu, tau=tau, **RUN)
    pooled = pooled_statistics(ds["velocity_mean"].values, ds["velocity_square_mean"].values)
    navier = fit_navier(T_GRID, pooled["V"], pooled["V_se"])
    fixed = fit_navier(T_GRID, pooled["V"], pooled["V_se"], laws.JOP_MU_S / mu)
    values = {
        "slip_length": navier["slip_length"],
        "T_yield": navier["T_yield"],
        "lambda_over_d": laws.slip_length_over_d(navier["slip_length"]),
        "slip_length_fixed_yield": fixed["slip_length"],
    }
    constants = {
        name: {"estimate": value, "ci_low": value, "ci_high": value, "convention": "navier"}
        for name, value in values.items()
    }
    limits_ = exact_limits(MUETH, mu=mu, tau=tau, fluctuating="P")
    return WallLaw.from_curve(
        T_GRID, pooled["V"], pooled["theta"], limits_, metadata={"mu": mu, "tau": tau, "constants": constants}
    )


@pytest.fixture(scope="module")
def law():
    return _law()


@pytest.fixture(scope="module")
def walls(law):
    return Walls(law, Grains(), Rheology())


# --------------------------------------------------------------------------
# closed forms with no slip
# --------------------------------------------------------------------------
@pytest.mark.parametrize("angle, depth", [(21.5, 0.01), (26.0, 0.02), (32.5, 0.04)])
def test_no_slip_chute_is_bagnolds_profile(walls, angle, depth):
    g, r = Grains(), Rheology()
    flow = chute(angle, depth, "no_slip", walls, points=11)
    theta = math.radians(angle)
    mu = math.tan(theta)
    inertia = r.I_0 * (mu - r.mu_s) / (r.mu_2 - mu)  # mu(I) = tan(theta) everywhere
    y = np.linspace(0, depth, 11)
    root = math.sqrt(g.solid_fraction * g.gravity * math.cos(theta))
    expected = (2 / 3) * inertia * root / g.diameter * (depth**1.5 - (depth - y) ** 1.5)
    np.testing.assert_allclose(flow.velocity, expected, rtol=16 * EPS, atol=0)
    assert flow.slip == (0.0,) and flow.regime == "flowing"
    # q, the integral of the profile: quadrature of the same closed form, to its error estimate
    q, error = quad(lambda s: (2 / 3) * inertia * root / g.diameter * (depth**1.5 - (depth - s) ** 1.5), 0, depth)
    assert abs(flow.flow_rate - q) <= error + 16 * EPS * q
    # the local stress ratio is mu(I) of the local shear rate: d u/dy = I sqrt(phi g cos(theta) (h - y))/d
    rate = np.gradient(flow.velocity, y)[1:-1]
    sigma = g.bulk_density * g.gravity * math.cos(theta) * (depth - y[1:-1])
    local = r.friction(rate * g.diameter / np.sqrt(sigma / g.density))
    np.testing.assert_allclose(local, mu, rtol=2e-2)  # np.gradient's truncation error on 11 points


@pytest.mark.parametrize("speed", [0.01, 0.3, 5.0])
def test_no_slip_plane_shear_is_uniform_shear_at_mu_of_I(walls, speed):
    g, r = Grains(), Rheology()
    H, sigma = 0.02, 800.0
    flow = plane_shear(speed, H, sigma, "no_slip", walls, points=21)
    np.testing.assert_allclose(flow.velocity, speed * np.linspace(0, 1, 21), rtol=4 * EPS, atol=4 * EPS * speed)
    inertia = (speed / H) * g.diameter / math.sqrt(sigma / g.density)
    assert math.isclose(flow.stress_ratio, r.mu_s + (r.mu_2 - r.mu_s) / (r.I_0 / inertia + 1), rel_tol=4 * EPS)
    assert flow.slip == (0.0, 0.0) and flow.regime == "flowing"


def test_vertical_chute_with_no_slip_has_the_plug_and_bands_of_its_stress_balance(walls):
    g, r = Grains(), Rheology()
    W, sigma = 0.02, 300.0
    flow = vertical_chute(sigma, W, "no_slip", walls, points=2001)
    a = g.bulk_density * g.gravity / sigma
    half_plug = r.mu_s * sigma / (g.bulk_density * g.gravity)  # tau(x) = phi rho_s g x reaches mu_s sigma there
    assert math.isclose(flow.plug_width, 2 * half_plug, rel_tol=4 * EPS)
    assert math.isclose(flow.stress_ratio, a * W / 2, rel_tol=4 * EPS)
    x, u = flow.position, flow.velocity
    plug = np.abs(x) <= half_plug
    assert np.all(u[plug] == u[plug][0]) and u[plug][0] == u.max()  # the plug moves as one
    band = (x < -half_plug) & (x >= -W / 2)
    assert np.all(np.diff(u[band]) > 0)  # the band shears from the wall (at rest) to the plug
    assert u[0] == 0 and u[-1] == 0
    assert math.isclose(W / 2 - half_plug, 0.01 - half_plug)  # band width, from the wall to the plug
    # The band's velocity: u(x) = (sqrt(sigma/rho_s)/(d a)) int_{a|x|}^{a W/2} I(s) ds, by quadrature
    unit = math.sqrt(sigma / g.density) / g.diameter
    for i in (10, 100, 150):
        value, error = quad(lambda s: float(r.inertial_number(s)), a * abs(x[i]), a * W / 2, epsabs=0, epsrel=1e-13)
        assert abs(u[i] - unit / a * value) <= unit / a * error + 64 * EPS * u.max()

    # The flux, twice the integral of that velocity over a half-gap: nested quadratures, each asked for 1e-12
    def velocity(position):
        low = max(a * position, r.mu_s)  # I = 0 below mu_s: the kink out of the integrand's range
        return unit / a * quad(lambda s: float(r.inertial_number(s)), low, a * W / 2, epsrel=1e-12)[0]

    q, _ = quad(velocity, 0, W / 2, epsrel=1e-12, points=[half_plug])
    assert abs(flow.flow_rate - 2 * q) <= 1e-10 * flow.flow_rate


def test_band_integrals_are_the_integrals_of_mu_of_I():
    r = Rheology()
    for top in (r.mu_s + 1e-3, 0.5, r.mu_2 - 1e-2):
        F, Y = band_integrals(top, r)
        f, ef = quad(lambda s: float(r.inertial_number(s)), r.mu_s, top, epsabs=0, epsrel=1e-13, limit=200)
        y, ey = quad(lambda s: s * float(r.inertial_number(s)), r.mu_s, top, epsabs=0, epsrel=1e-13, limit=200)
        # rounding of the closed forms: a few ulps of the terms they add, which cancel near mu_s
        w, w0 = r.mu_2 - top, r.mu_2 - r.mu_s
        log = abs(math.log(w / w0))
        F_terms = r.I_0 * ((top - r.mu_s) + w0 * log)
        Y_terms = r.I_0 * (r.mu_2 * w0 * log + (2 * r.mu_2 - r.mu_s) * abs(w - w0) + abs(w * w - w0 * w0) / 2)
        assert abs(F - f) <= ef + 8 * EPS * F_terms and abs(Y - y) <= ey + 8 * EPS * Y_terms
    assert band_integrals(0.3, r) == (0.0, 0.0)


# --------------------------------------------------------------------------
# with the wall law
# --------------------------------------------------------------------------
@pytest.mark.parametrize("speed", [1e-4, 0.05, 0.2, 0.25, 0.5, 2.0, 20.0])
def test_plane_shear_with_the_law_meets_the_imposed_speed(walls, speed):
    flow = plane_shear(speed, 0.02, 1000.0, "wall_law", walls, points=5)
    lower, upper = flow.slip
    bulk = flow.velocity[-1] - flow.velocity[0]
    assert abs(lower + upper + bulk - speed) <= 1e-10 * speed
    assert lower == upper > 0 and flow.velocity[0] == lower
    static = flow.stress_ratio <= Rheology().mu_s
    assert flow.regime == ("bulk_static" if static else "flowing")
    assert (bulk == 0) == static


def test_the_wall_carries_a_small_speed_alone_with_the_bulk_static(walls):
    # below 2 V_w(mu_s) the walls take all of U; above it the bulk shears and takes a growing share
    limit = 2 * float(walls.law_slip(Rheology().mu_s, 1000.0))
    below = plane_shear(0.99 * limit, 0.02, 1000.0, "wall_law", walls)
    above = plane_shear(1.01 * limit, 0.02, 1000.0, "wall_law", walls)
    assert below.regime == "bulk_static" and above.regime == "flowing"
    assert 0.1 < limit < 0.4  # the paper's law, sigma = 1 kPa, 20 d: about 0.2 m/s


def test_slip_vanishes_as_the_wall_shear_does(walls):
    speeds = np.geomspace(1e-1, 1e-7, 7)
    flows = [plane_shear(U, 0.02, 1000.0, "wall_law", walls) for U in speeds]
    forces = [f.wall_force for f in flows]
    slips = [f.slip[0] for f in flows]
    assert np.all(np.diff(forces) < 0) and forces[-1] < 0.05 and np.all(np.diff(slips) < 0) and slips[-1] < 1e-7
    V, theta = walls.law.wall_slip([0.0, 1e-3, 1.0], 1000.0, diameter=1e-3, density=2500.0)
    assert V[0] == 0 and theta[0] == 0 and 0 < V[1] < V[2]


def test_a_very_frictional_wall_tends_to_no_slip(law):
    g, r = Grains(), Rheology()
    no_slip = chute(26.0, 0.02, "no_slip", Walls(law, g, r)).flow_rate
    excess = []
    for mu_w in (1.0, 10.0, 100.0, 1000.0):
        flow = chute(26.0, 0.02, "wall_law", Walls(law, g, r, mu_w))
        excess.append(flow.flow_rate / no_slip - 1)
    assert np.all(np.diff(excess) < 0) and 0 < excess[-1] < 1e-4
    # T' -> 0 as 1/mu_w, and V' ~ mu_w T'^3 (the small-force power): the excess falls as mu_w^-2
    assert 50 < excess[-2] / excess[-1] < 200


def test_coulomb_has_no_steady_state_where_its_wall_slides(law):
    g, r = Grains(), Rheology()
    walls = Walls(law, g, r, friction=0.5)  # tan 26.57 deg
    held = chute(25.0, 0.02, "coulomb", walls)
    assert held.regime == "flowing" and held.slip == (0.0,)
    np.testing.assert_array_equal(held.velocity, chute(25.0, 0.02, "no_slip", walls).velocity)
    slides = chute(28.0, 0.02, "coulomb", walls)
    assert slides.regime == "no_steady_state" and np.all(np.isnan(slides.velocity)) and math.isnan(slides.flow_rate)
    assert vertical_chute(240.0, 0.02, "coulomb", walls).regime == "no_steady_state"  # tau_w/sigma_w = 0.61 > 0.5
    # in plane shear a Coulomb wall slides at tau = mu_w sigma, the bulk shearing at mu(I) = mu_w
    shear = plane_shear(5.0, 0.02, 1000.0, "coulomb", walls)
    assert shear.stress_ratio == 0.5 and shear.regime == "flowing"
    bulk = float(r.inertial_number(0.5)) * math.sqrt(1000.0 / g.density) / g.diameter * 0.02
    assert math.isclose(shear.slip[0], (5.0 - bulk) / 2, rel_tol=8 * EPS)
    # the law's own Coulomb limit: T' = tan(theta)/mu_w >= 1 has no steady state either
    assert chute(28.0, 0.02, "wall_law", walls).regime == "no_steady_state"


def test_a_static_bulk_on_slipping_walls_is_flagged_not_passed_for_a_flow(walls):
    flow = vertical_chute(500.0, 0.02, "wall_law", walls)
    assert flow.regime == "bulk_static" and flow.slip[0] > 0
    np.testing.assert_array_equal(flow.velocity, flow.slip[0])  # a plug sliding on its walls
    assert vertical_chute(500.0, 0.02, "no_slip", walls).regime == "at_rest"
    assert vertical_chute(500.0, 0.02, "navier", walls).regime == "at_rest"


# --------------------------------------------------------------------------
# the slip length: lambda/d = k/(I_0 sqrt(pi d^2/(6 A)))
# --------------------------------------------------------------------------
@pytest.mark.parametrize("area", [None, 0.5e-6, 2e-6, math.pi * 1e-6 / 6])
@pytest.mark.parametrize("mu_w", [None, 0.5, 0.8])
def test_navier_with_the_slip_length_is_the_fixed_yield_navier_reading_under_mu_of_I(law, area, mu_w):
    k = law.constants["slip_length_fixed_yield"]["estimate"]
    assert k != law.constants["slip_length"]["estimate"]  # the fixed-yield fit, not the primary free-yield one
    # the bulk's mu(I) is the fits': mu_s of the fixed yield mu_s/mu, mu_2 = mu (the modified Navier law's)
    mu_s, mu_2, I0 = laws.JOP_MU_S, law.mu, laws.JOP_I0
    g, r = Grains(contact_area=area), Rheology(mu_s=mu_s, mu_2=mu_2, I_0=I0)
    walls = Walls(law, g, r, mu_w)
    assert walls.navier_constant == k
    d, rho, A = g.diameter, g.density, g.diameter**2 if area is None else area
    # lambda = d k/(I0 sqrt(pi d^2/(6 A))), the same at every mu_w
    assert math.isclose(walls.slip_length, d * k / (I0 * math.sqrt(math.pi * d**2 / (6 * A))), rel_tol=4 * EPS)
    if area is not None and math.isclose(area, math.pi * 1e-6 / 6):
        assert math.isclose(walls.slip_length, d * k / I0, rel_tol=4 * EPS)  # the paper's I is mu(I)'s
    mu_w = law.mu if mu_w is None else mu_w
    T = np.linspace(mu_s / mu_w + 0.01, min(0.98, mu_2 / mu_w - 0.01), 40)
    sigma = 750.0
    # the bulk's shear rate at the wall's stress ratio, from the pressure-based mu(I) written out here
    x = mu_w * T
    rate = I0 * (x - mu_s) / (mu_2 - x) * math.sqrt(sigma / rho) / d
    m = rho * math.pi * d**3 / 6
    V = walls.navier_slip(rate) * np.sqrt(m / (sigma * A * d))  # V' with <P> = sigma A
    np.testing.assert_allclose(V, laws.velocity_navier_mu_of_I(T, k, mu_s / mu_w, mu_2 / mu_w), rtol=64 * EPS)
    if mu_w == law.mu:  # at the run's mu, mu_2 = mu: the fitted fixed-yield curve itself
        np.testing.assert_allclose(V, laws.velocity_navier_modified(T, k, mu_s / mu_w), rtol=64 * EPS)


def test_the_free_yield_reading_is_reported_beside_the_navier_condition(law):
    from stickslip.flows.product import navier_readings

    g, r = Grains(), Rheology()
    out = navier_readings(law, g, r)
    for reading, name in (("fixed_yield", "slip_length_fixed_yield"), ("free_yield", "slip_length")):
        k = law.constants[name]["estimate"]
        assert out[f"navier_{reading}_constant"] == k
        assert math.isclose(out[f"navier_{reading}_slip_length"], 1e-3 * k / (0.279 * math.sqrt(math.pi / 6)))
    assert math.isclose(Walls(law, g, r).free_yield_slip_length, out["navier_free_yield_slip_length"])


def test_a_law_without_the_fixed_yield_constant_has_no_navier_condition(law):
    rescaled = law.at(mu=0.5)
    assert "slip_length_fixed_yield" not in rescaled.constants  # no exact scaling moves its yield mu_s/mu
    with pytest.raises(ValueError, match="slip_length_fixed_yield"):
        Walls(rescaled, Grains(), Rheology())


# --------------------------------------------------------------------------
# WallLaw.at: the exact mu tau scaling
# --------------------------------------------------------------------------
def test_a_law_rescaled_from_mu_tau_one_is_the_law_simulated_there():
    base = _law(mu=1.0, tau=1.0)
    T = np.linspace(0.0, 0.99, 199)
    for mu, tau in ((0.5, 2.0), (0.5, 1.0), (2.0, 1.5)):
        simulated = _law(mu=mu, tau=tau)
        rescaled = base.at(mu=mu, tau=tau)
        s = mu * tau
        # the simulated nodes: the same replica forces, so mu tau times the mu = tau = 1 ones to rounding
        np.testing.assert_allclose(simulated.nodes["velocity"], s * base.nodes["velocity"], rtol=1e-12)
        np.testing.assert_allclose(simulated.nodes["temperature"], s**2 * base.nodes["temperature"], rtol=1e-12)
        np.testing.assert_allclose(rescaled.slip_velocity(T), simulated.slip_velocity(T), rtol=1e-11)
        V = simulated.slip_velocity(T)
        np.testing.assert_allclose(rescaled.temperature(V), simulated.temperature(V), rtol=1e-10)
        assert math.isclose(rescaled.coulomb_constant, simulated.coulomb_constant, rel_tol=1e-14)
        assert rescaled.mu == mu and rescaled.tau == tau
        for name in ("slip_length", "lambda_over_d"):  # the Navier constant and its slip length, as V'
            for key in ("estimate", "ci_low", "ci_high"):
                assert math.isclose(rescaled.constants[name][key], s * base.constants[name][key], rel_tol=1e-14)
        assert rescaled.constants["T_yield"] == base.constants["T_yield"]
    exact = _law(mu=0.5, tau=2.0)
    np.testing.assert_array_equal(exact.nodes["velocity"], base.nodes["velocity"])  # mu tau = 1: bit-identical
    np.testing.assert_array_equal(exact.nodes["temperature"], base.nodes["temperature"])


def test_region_names_the_rule(law):
    assert law.region(0.01) == "small_force_power"
    assert law.region([0.5, 0.97]).tolist() == ["simulated", "coulomb_asymptote"]


# --------------------------------------------------------------------------
# bad input, refused before any work and by name
# --------------------------------------------------------------------------
@pytest.mark.parametrize(
    "build, message",
    [
        (lambda w: chute(20.0, 0.02, "no_slip", w), r"angle = 20\.0 degrees is outside the flowing range"),
        (lambda w: chute(33.0, 0.02, "no_slip", w), r"angle = 33\.0 degrees is outside the flowing range"),
        (lambda w: chute(26.0, 0.0, "no_slip", w), r"depth = 0\.0: must be finite and > 0"),
        (lambda w: chute(26.0, -1.0, "wall_law", w), r"depth = -1\.0"),
        (lambda w: chute(26.0, 0.02, "frictionless", w), r"condition = 'frictionless'"),
        (lambda w: plane_shear(0.0, 0.02, 1e3, "wall_law", w), r"speed = 0\.0"),
        (lambda w: vertical_chute(300.0, 0.0, "wall_law", w), r"width = 0\.0"),
        (lambda w: Rheology(mu_s=0.5, mu_2=0.5), r"mu_2 = 0\.5 must be above mu_s = 0\.5"),
        (lambda w: Rheology(I_0=0.0), r"I_0 = 0\.0: must be finite and > 0"),
        (lambda w: Rheology(I_0=-1), r"I_0 = -1\.0"),
        (lambda w: Grains(contact_area=0.0), r"contact_area = 0\.0: must be finite and > 0"),
        (lambda w: Grains(solid_fraction=1.2), r"solid_fraction = 1\.2: must be at most 1"),
        (lambda w: w.law.at(mu=0.0), r"at: mu = 0\.0"),
        (lambda w: w.law.wall_slip(1.0, 0.0, diameter=1e-3, density=2500.0), r"wall_slip: normal_stress = 0\.0"),
        (lambda w: w.law.wall_slip(1.0, 10.0, diameter=1e-3, density=2500.0, contact_area=0), r"contact_area = 0"),
    ],
)
def test_bad_input_is_refused_naming_it(walls, build, message):
    with pytest.raises(ValueError, match=message):
        build(walls)


def _flows_config(edit):
    config = yaml.safe_load((REPO / "config/test.yaml").read_text())
    config.setdefault("flows", {})["enabled"] = True
    edit(config["flows"])
    return yaml.safe_load(yaml.safe_dump(config))


@pytest.mark.parametrize(
    "edit, expected",
    [
        (lambda f: f.update(chute={"angles": [25.0, 35.0]}), "flows.chute.angles[1] = 35.0: 35.0 degrees is outside"),
        (lambda f: f.update(chute={"angles": [15.0]}), "flows.chute.angles[0] = 15.0"),
        (lambda f: f.update(chute={"depths": [0.0]}), "flows.chute.depths.0 = 0.0"),
        (lambda f: f.update(rheology={"mu_s": 0.5}), "flows: Additional properties are not allowed ('rheology'"),
        (lambda f: f.update(grains={"contact_area": -1e-6}), "flows.grains.contact_area = -1e-06"),
        (lambda f: f.update(wall_friction=[0.5, 0]), "flows.wall_friction.1 = 0"),
    ],
)
def test_bad_flows_config_is_refused_naming_the_key(edit, expected):
    with pytest.raises(ConfigError) as refused:
        check_runs(_flows_config(edit), REPO / "config", REPO / "config/schema.yaml")
    assert expected in str(refused.value)


@pytest.mark.parametrize(
    "fit, expected",
    [
        ({"mu_s": 0.7}, "fit.mu_2 = 0.6434683848584607 must be above fit.mu_s = 0.7"),
        ({"mu_s": 0.5, "mu_2": 0.45}, "fit.mu_2 = 0.45 must be above fit.mu_s = 0.5"),
        ({"I0": 0}, "fit.I0"),
    ],
)
def test_the_flows_rheology_is_the_fits_and_a_bad_one_is_refused_naming_the_key(fit, expected):
    config = _flows_config(lambda f: None)
    config.setdefault("fit", {}).update(fit)
    with pytest.raises(ConfigError) as refused:
        check_runs(config, REPO / "config", REPO / "config/schema.yaml")
    assert expected in str(refused.value)


def test_the_flows_bulk_is_the_mu_of_I_of_the_fits(law):
    fit = {"mu_s": 0.4, "mu_2": 0.7, "I0": 0.3}
    setup = flow_setup(_checked_flows(), fit)
    assert setup["rheology"] == Rheology(mu_s=0.4, mu_2=0.7, I_0=0.3)
    assert flow_setup(_checked_flows(), {"mu_s": None, "mu_2": None, "I0": None})["rheology"] == Rheology()
    fitted = WallLaw.from_curve(
        law.nodes["T"],
        law.nodes["velocity"],
        law.nodes["temperature"],
        exact_limits(MUETH, mu=law.mu, tau=1.0, fluctuating="P"),
        metadata={**law.metadata, "rheology": fit},
    )
    ds = flows_dataset(fitted, _checked_flows(profile_points=5))
    assert (ds.attrs["rheology_mu_s"], ds.attrs["rheology_mu_2"], ds.attrs["rheology_I_0"]) == (0.4, 0.7, 0.3)


def _checked_flows(**values):
    config = _flows_config(lambda f: f.update(values))
    check_runs(config, REPO / "config", REPO / "config/schema.yaml")  # fills the defaults in
    return config["flows"]


def test_the_flows_use_the_curve_named_or_the_first(tmp_path):
    from stickslip.flows.product import run_law

    path = tmp_path / "wall_law.nc"
    import xarray as xr

    xr.Dataset(
        {
            "velocity": (("curve", "T"), [[0.1, 0.2], [0.3, 0.6]]),
            "temperature": (("curve", "T"), [[0.01, 0.04], [0.09, 0.36]]),
            "coulomb_T": ("curve", [1.0, 1.0]),
            "coulomb_constant": ("curve", [0.2, 0.4]),
            "yield_T": ("curve", [np.nan, np.nan]),
            "small_force_velocity_exponent": ("curve", [np.nan, np.nan]),
            "small_force_beta": ("curve", [np.nan, np.nan]),
            "constant_estimate": (("curve", "constant"), [[0.1], [0.2]]),
            "constant_ci_low": (("curve", "constant"), [[0.1], [0.2]]),
            "constant_ci_high": (("curve", "constant"), [[0.1], [0.2]]),
            "constant_convention": (("curve", "constant"), [["navier"], ["navier"]]),
            **{
                name: ("curve", ["x", "y"]) for name in ("fluctuating", "integrator", "distribution", "distribution_id")
            },
            "distribution_spec": ("curve", ["{}", "{}"]),
            "mu": ("curve", [0.5, 1.0]),
            "tau": ("curve", [1.0, 1.0]),
        },
        coords={"curve": ["mu=0.5", "mu=1.0"], "T": [0.3, 0.6], "constant": ["slip_length"]},
    ).to_netcdf(path)
    # Beside its checksum, as the pipeline writes it: from_file then reads no child process's check.
    write_checksum(path)
    assert run_law(path).curve == "mu=0.5" and run_law(path, "mu=1.0").curve == "mu=1.0"


# --------------------------------------------------------------------------
# the dataset
# --------------------------------------------------------------------------
def test_the_dataset_describes_every_variable_and_flags_by_name(law):
    config = _flows_config(lambda f: f.update(wall_friction=[0.5, 0.6438], profile_points=11))
    check_runs(config, REPO / "config", REPO / "config/schema.yaml")  # fills the defaults in
    settings = config["flows"]
    ds = flows_dataset(law, settings)
    for name, variable in ds.variables.items():
        assert "long_name" in variable.attrs, name
        if variable.dtype.kind == "f":
            assert "units" in variable.attrs, name
    assert set(np.unique(ds["chute_regime"].values)) <= {"flowing", "no_steady_state"}
    assert "bulk_static" in set(ds["shear_regime"].values.ravel())
    assert ds.attrs["rheology_I_0"] == 0.279 and ds.attrs["grains_contact_area"] == 1e-6
    # the chute's flowing range at mu_w = 0.5: the law and Coulomb have no steady state above 26.57 degrees
    sel = ds["chute_regime"].sel(wall_friction=0.5, condition="coulomb").values
    steep = ds["chute_angle"].values > math.degrees(math.atan(0.5))
    assert np.all(sel[:, steep] == "no_steady_state") and np.all(sel[:, ~steep] == "flowing")
    assert flow_setup(settings)["wall_friction"] == [0.5, 0.6438]
