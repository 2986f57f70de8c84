"""Steady, fully developed flows under mu(I), each solved with a wall condition (:mod:`stickslip.flows.walls`).

Each is closed form or one scalar root (scipy's brentq); y or x is the
distance across the flow, velocities are along it, in SI units.

Inclined chute (:func:`chute`)
    A layer of depth h on a flat frictional base at angle theta, free
    surface on top. The weight gives sigma(y) = phi rho_s g cos(theta) (h - y)
    and tau(y) = tan(theta) sigma(y): the stress ratio is tan(theta)
    everywhere, so I is uniform, I = I(tan theta), and the shear rate
    gamma_dot = I sqrt(phi g cos(theta) (h - y))/d gives Bagnold's profile
    u(y) = u_b + (2/3) (I/d) sqrt(phi g cos theta) (h^(3/2) - (h - y)^(3/2)),
    u_b the base slip. Flow rate per unit width
    q = u_b h + (2/5) (I/d) sqrt(phi g cos theta) h^(5/2). The bulk flows for
    mu_s < tan(theta) < mu_2 only: other angles are refused.
Plane shear (:func:`plane_shear`)
    A gap H between two flat walls at relative speed U, under a normal
    stress sigma (no gravity). The stress ratio mu = tau/sigma is uniform; the
    bulk shears at gamma_dot(mu) = I(mu) sqrt(sigma/rho_s)/d (0 for
    mu <= mu_s), and mu is the root of 2 V_w(mu) + gamma_dot(mu) H = U, V_w the
    slip at each wall (the walls are alike, so they slip alike).
Vertical chute (:func:`vertical_chute`)
    Grains falling between two flat vertical walls a width W apart. The
    closure for the normal stress: uniform across the gap, sigma_w, set by
    the user (the saturated stress of a tall silo, which Janssen's argument
    makes uniform far below the top). The weight phi rho_s g is carried by the
    shear stress, linear across the gap, tau(x) = phi rho_s g x from the
    centre line, so the stress ratio is a abs(x) with a = phi rho_s g/sigma_w: a
    plug where a abs(x) < mu_s (half-width mu_s/a), shear bands from there to
    the walls, where the ratio is a W/2, and slip at the walls. The bands'
    velocity is the integral of I(a x) in closed form (:func:`band_integrals`).

Where the law applies
---------------------
The wall law's slip comes from the fluctuations of the forces on the wall
particles, which need a flowing bulk. Where the bulk is static
(abs(tau/sigma) <= mu_s everywhere) and a wall still slips, the solution is a
plug sliding on its walls, outside what the law was derived for: it is
computed (the law's value), and flagged ``bulk_static`` so that a product
never shows it as a flow (:data:`REGIMES`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .materials import Rheology, checked_positive
from .walls import CONDITIONS, Walls

__all__ = ["GEOMETRIES", "REGIMES", "Flow", "band_integrals", "chute", "plane_shear", "vertical_chute"]

#: The geometries, with what each is.
GEOMETRIES = {
    "chute": "inclined chute: a layer of depth h on a flat frictional base at angle theta",
    "plane_shear": "plane shear: a gap H between two flat walls at relative speed U, normal stress sigma",
    "vertical_chute": "vertical chute: grains falling between two flat walls W apart, normal stress sigma_w",
}

#: What a solution is, by name.
REGIMES = {
    "flowing": "the bulk shears (abs(tau/sigma) > mu_s somewhere) and the wall condition holds as derived",
    "bulk_static": (
        "the bulk is static (abs(tau/sigma) <= mu_s everywhere) and slides on its walls as a plug: the wall "
        "condition's value, outside the flowing bulk the wall law was derived for"
    ),
    "at_rest": "nothing moves: the bulk is static and the walls hold it",
    "no_steady_state": "no steady flow: the wall slides without bound (Coulomb, or T' at the law's Coulomb limit) "
    "or the bulk cannot carry the stress (abs(tau/sigma) >= mu_2); values NaN",
}


@dataclass(frozen=True)
class Flow:
    """One steady flow: its profile, slips, flow rate and regime.

    Attributes
    ----------
    geometry, condition, regime : str
        Names in :data:`GEOMETRIES`, :data:`stickslip.flows.walls.CONDITIONS` and :data:`REGIMES`.
    position : ndarray, shape (n,)
        Distance across the flow, m: from the base (chute), from the lower
        wall (plane shear), from the centre line (vertical chute).
    velocity : ndarray, shape (n,)
        Velocity along the flow, m/s (NaN without a steady state).
    slip : tuple of float
        Slip velocity at each wall (the chute's base; the lower and upper,
        or left and right, walls), m/s, >= 0: the grains' speed relative to the wall.
    flow_rate : float
        Volume flux per unit width of the flow (solid and voids), m^2/s.
    stress_ratio : float
        abs(tau_w/sigma_w) at the wall(s).
    wall_force : float
        The wall law's T' = abs(tau_w/sigma_w)/mu_w there.
    plug_width : float
        Width of the region where abs(tau/sigma) <= mu_s, m (vertical chute; 0 elsewhere
        unless the whole bulk is static).
    """

    geometry: str
    condition: str
    regime: str
    position: np.ndarray
    velocity: np.ndarray
    slip: tuple[float, ...]
    flow_rate: float
    stress_ratio: float
    wall_force: float
    plug_width: float = 0.0


def _condition(condition: str) -> str:
    if condition not in CONDITIONS:
        raise ValueError(f"condition = {condition!r}: must be one of {', '.join(CONDITIONS)}")
    return condition


def _points(points: object) -> int:
    if isinstance(points, bool) or not isinstance(points, (int, np.integer)) or points < 2:
        raise ValueError(f"profile_points = {points!r}: must be an integer >= 2")
    return int(points)


def _none(geometry, condition, position, n_walls, ratio, walls) -> Flow:
    nan = math.nan
    return Flow(
        geometry, condition, "no_steady_state", position, np.full(position.shape, nan), (nan,) * n_walls, nan,
        float(ratio), float(walls.rescaled_force(ratio)), nan,
    )  # fmt: skip


def chute(angle: float, depth: float, condition: str, walls: Walls, *, points: int = 41) -> Flow:
    """Steady flow down an inclined chute on a flat base (module docstring).

    Parameters
    ----------
    angle : float
        Inclination theta, degrees, with mu_s < tan(theta) < mu_2 (the flowing range).
    depth : float
        Depth of the layer h, m, > 0.
    condition : str
        A wall condition of :data:`stickslip.flows.walls.CONDITIONS`, at the base.
    walls : Walls
        The base's friction, wall law, grains and rheology.
    points : int
        Points of the profile, from the base (y = 0) to the surface (y = h).

    Returns
    -------
    Flow
        ``regime`` ``flowing``, or ``no_steady_state`` when the base slides
        without bound (Coulomb at tan(theta) >= mu_w; the law at T' >= T'_C).

    Raises
    ------
    ValueError
        Naming ``angle`` outside the flowing range, ``depth`` <= 0, or a bad condition.
    """
    rheology, grains = walls.rheology, walls.grains
    h = checked_positive("depth", depth)
    theta = math.radians(float(angle))
    ratio = math.tan(theta) if 0 < theta < math.pi / 2 else math.nan
    if not rheology.mu_s < ratio < rheology.mu_2:
        low, high = (math.degrees(math.atan(m)) for m in (rheology.mu_s, rheology.mu_2))
        raise ValueError(
            f"angle = {angle!r} degrees is outside the flowing range ({low:.4g}, {high:.4g}) of mu(I): "
            "below it the layer is static, above it mu(I) cannot carry the weight"
        )
    _condition(condition)
    y = np.linspace(0.0, h, _points(points))
    g_normal = grains.solid_fraction * grains.gravity * math.cos(theta)
    sigma_w = grains.density * g_normal * h
    inertia = float(rheology.inertial_number(ratio))
    scale = inertia * math.sqrt(g_normal) / grains.diameter  # gamma_dot = scale sqrt(h - y)
    if condition == "no_slip" or (condition == "coulomb" and not walls.slides(ratio)):
        base = 0.0
    elif condition == "navier":
        base = float(walls.navier_slip(scale * math.sqrt(h)))
    elif condition == "wall_law" and walls.law_holds(ratio):
        base = float(walls.law_slip(ratio, sigma_w))
    else:
        return _none("chute", condition, y, 1, ratio, walls)
    u = base + (2.0 / 3.0) * scale * (h**1.5 - (h - y) ** 1.5)
    q = base * h + 0.4 * scale * h**2.5
    return Flow("chute", condition, "flowing", y, u, (base,), q, ratio, float(walls.rescaled_force(ratio)))


def plane_shear(
    speed: float, gap: float, normal_stress: float, condition: str, walls: Walls, *, points: int = 41
) -> Flow:
    """Steady plane shear between two flat walls at imposed relative speed and normal stress (module docstring).

    Parameters
    ----------
    speed : float
        Relative speed of the walls U, m/s, > 0.
    gap : float
        Distance between the walls H, m, > 0.
    normal_stress : float
        Normal stress sigma, Pa, > 0.
    condition : str
        The condition at both walls.
    walls : Walls
    points : int
        Points of the profile, from the lower wall (at rest) to the upper (at U).

    Returns
    -------
    Flow
        ``flowing`` where the bulk shears; ``bulk_static`` where the stress
        ratio that meets U is at most mu_s (the walls carry all of U).
        Coulomb walls slide at tau = mu_w sigma (each taking half the
        slip) once the bulk at that ratio cannot carry U.

    Raises
    ------
    ValueError
        Naming ``speed``, ``gap`` or ``normal_stress`` not > 0, or a bad condition.
    """
    from scipy.optimize import brentq

    rheology, grains = walls.rheology, walls.grains
    U = checked_positive("speed", speed)
    H = checked_positive("gap", gap)
    sigma = checked_positive("normal_stress", normal_stress)
    _condition(condition)
    y = np.linspace(0.0, H, _points(points))
    rate_unit = math.sqrt(sigma / grains.density) / grains.diameter  # gamma_dot = I rate_unit

    def bulk(ratio):  # the bulk's share of U
        return float(rheology.inertial_number(ratio)) * rate_unit * H

    # The shear rate from the speeds where they give it, so that no round trip through mu(I) rounds it.
    if condition == "no_slip" or (
        condition == "coulomb" and (walls.friction >= rheology.mu_2 or U <= bulk(walls.friction))
    ):
        rate, slip = U / H, 0.0
        ratio = float(rheology.friction(rate / rate_unit))
    elif condition == "navier":
        rate = U / (H + 2 * walls.slip_length)
        ratio, slip = float(rheology.friction(rate / rate_unit)), float(walls.navier_slip(rate))
    elif condition == "coulomb":
        ratio, slip = walls.friction, 0.5 * (U - bulk(walls.friction))
        rate = float(rheology.inertial_number(ratio)) * rate_unit
    else:
        top = min(rheology.mu_2, walls.friction * walls.law.T_max)

        def excess(ratio):
            return 2.0 * float(walls.law_slip(ratio, sigma)) + bulk(ratio) - U

        # The upper end of the bracket: towards the nearer asymptote until the speed exceeds U.
        for digits in range(1, 17):
            high = top * (1.0 - 10.0**-digits)
            if excess(high) > 0:
                break
        else:
            raise ValueError(f"speed = {U!r} m/s: beyond any steady plane shear this wall law gives")
        ratio = brentq(excess, 0.0, high, xtol=1e-300, rtol=4 * np.finfo(float).eps, maxiter=200)
        slip = float(walls.law_slip(ratio, sigma))
        rate = float(rheology.inertial_number(ratio)) * rate_unit
    u = slip + rate * y
    regime = "flowing" if ratio > rheology.mu_s else "bulk_static"
    force = float(walls.rescaled_force(ratio))
    plug = H if regime == "bulk_static" else 0.0
    return Flow("plane_shear", condition, regime, y, u, (slip, slip), 0.5 * U * H, float(ratio), force, plug)


def band_integrals(ratio: ArrayLike, rheology: Rheology) -> tuple[np.ndarray, np.ndarray]:
    """F(r) = int_{mu_s}^r I(s) ds and Y(r) = int_{mu_s}^r s I(s) ds, in closed form (0 for r <= mu_s).

    For mu_s < r < mu_2, with w = mu_2 - s:
    F = I_0 [-(r - mu_s) - (mu_2 - mu_s) ln((mu_2 - r)/(mu_2 - mu_s))] and
    Y = Phi(r) - Phi(mu_s), Phi = -I_0 [mu_2 (mu_2 - mu_s) ln w - (2 mu_2 - mu_s) w + w^2/2].
    """
    mu_s, mu_2, I_0 = rheology.mu_s, rheology.mu_2, rheology.I_0
    r = np.maximum(np.asarray(ratio, dtype=float), mu_s)
    w, w0 = mu_2 - r, mu_2 - mu_s
    F = I_0 * (-(r - mu_s) - w0 * np.log(w / w0))
    Y = -I_0 * (mu_2 * w0 * np.log(w / w0) - (2 * mu_2 - mu_s) * (w - w0) + (w * w - w0 * w0) / 2)
    return F, Y


def vertical_chute(normal_stress: float, width: float, condition: str, walls: Walls, *, points: int = 41) -> Flow:
    """Steady flow between two flat vertical walls, normal stress uniform across the gap (module docstring).

    Parameters
    ----------
    normal_stress : float
        The normal stress sigma_w, uniform across the gap, Pa, > 0.
    width : float
        Distance between the walls W, m, > 0.
    condition : str
        The condition at both walls.
    walls : Walls
    points : int
        Points of the profile, from the left wall (x = -W/2) to the right.

    Returns
    -------
    Flow
        Velocity downwards. ``flowing`` with shear bands (a W/2 > mu_s);
        with a static bulk (a W/2 <= mu_s) ``bulk_static`` when the walls
        slip (the law's plug sliding), ``at_rest`` when they hold;
        ``no_steady_state`` when a W/2 >= mu_2 (the bulk cannot carry its
        weight), or the walls slide without bound (Coulomb at a W/2 >= mu_w,
        the law at T' >= T'_C).

    Raises
    ------
    ValueError
        Naming ``normal_stress`` or ``width`` not > 0, or a bad condition.
    """
    rheology, grains = walls.rheology, walls.grains
    sigma = checked_positive("normal_stress", normal_stress)
    W = checked_positive("width", width)
    _condition(condition)
    x = np.linspace(-W / 2, W / 2, _points(points))
    a = grains.bulk_density * grains.gravity / sigma  # the stress ratio is a abs(x)
    ratio = a * W / 2
    if ratio >= rheology.mu_2:
        return _none("vertical_chute", condition, x, 2, ratio, walls)
    rate_unit = math.sqrt(sigma / grains.density) / grains.diameter
    if condition == "no_slip" or (condition == "coulomb" and not walls.slides(ratio)):
        slip = 0.0
    elif condition == "navier":
        slip = float(walls.navier_slip(float(rheology.inertial_number(ratio)) * rate_unit))
    elif condition == "wall_law" and walls.law_holds(ratio):
        slip = float(walls.law_slip(ratio, sigma))
    else:
        return _none("vertical_chute", condition, x, 2, ratio, walls)
    F_w, Y_w = band_integrals(ratio, rheology)
    F_x, _ = band_integrals(a * np.abs(x), rheology)
    u = slip + rate_unit / a * (F_w - F_x)
    q = W * slip + 2 * rate_unit / a**2 * float(Y_w)
    plug = min(2 * rheology.mu_s / a, W)
    if ratio > rheology.mu_s:
        regime = "flowing"
    else:
        regime = "bulk_static" if slip > 0 else "at_rest"
    return Flow(
        "vertical_chute", condition, regime, x, u, (slip, slip), q, ratio, float(walls.rescaled_force(ratio)), plug
    )
