"""flows.nc: the three steady flows of a run under every wall condition, self-describing.

:func:`flow_setup` turns the run's ``flows`` settings into the grains, the
rheology and the solved parameters, refusing a bad value by its key before
any work (the config check calls it too); :func:`flows_dataset` solves every
geometry, wall condition, wall friction and parameter and puts them on named
dimensions.
"""

from __future__ import annotations

import json
import math

import numpy as np

from .geometries import GEOMETRIES, REGIMES, chute, plane_shear, vertical_chute
from .materials import Grains, Rheology
from .walls import CONDITIONS, Walls

__all__ = ["flow_setup", "flows_dataset", "navier_readings", "run_law"]

#: T' of the law and Navier curves in V' space (the Navier figure).
LAW_T = np.round(np.arange(0.0, 0.99 + 1e-9, 0.01), 10)


def run_law(path, curve: str | None = None):
    """The wall law the flows of a run use: the curve ``curve`` names of its wall_law.nc, or its first curve.

    Parameters
    ----------
    path : str or pathlib.Path
        A ``wall_law.nc``.
    curve : str, optional
        A curve (as :meth:`stickslip.analysis.wall_law.law.WallLaw.from_file` takes it); None: the file's first.
    """
    from ..analysis.wall_law.files import curves_in
    from ..analysis.wall_law.law import WallLaw

    return WallLaw.from_file(path, curve=curves_in(path)[0] if curve is None else curve)


def navier_readings(law, grains: Grains, rheology: Rheology) -> dict:
    """The Navier constant k and slip length lambda (m) of the law's two Navier fits, at its simulated mu.

    Returns
    -------
    dict
        ``navier_fixed_yield_constant``, ``navier_fixed_yield_slip_length``
        (the Navier condition of the flows: yield at mu_s/mu, the Navier slip
        of the bulk's mu(I)) and ``navier_free_yield_constant``,
        ``navier_free_yield_slip_length`` (the primary fit, yield free: the
        paper's own reading, what its constant would give as a slip length),
        with ``navier_slip_length_comment``. NaN where the law lacks the constant.
    """
    out = {}
    for reading, name in (("fixed_yield", "slip_length_fixed_yield"), ("free_yield", "slip_length")):
        k = float(law.constants.get(name, {}).get("estimate", math.nan))
        out[f"navier_{reading}_constant"] = k
        out[f"navier_{reading}_slip_length"] = grains.navier_slip_length(k, rheology.I_0) if math.isfinite(k) else k
    out["navier_slip_length_comment"] = (
        "lambda = d k/(I_0 sqrt(pi d^2/(6 A))) in m, k at the law's simulated mu; fixed_yield is the Navier "
        "condition of the flows (yield mu_s/mu), free_yield the primary fit's k (its yield fitted)"
    )
    return out


def _listed(settings: dict, key: str, check) -> list[float]:
    values = settings[key]
    out = []
    for i, value in enumerate(values):
        try:
            out.append(check(value))
        except ValueError as error:
            raise ValueError(f"{key}[{i}] = {value!r}: {str(error).split(': ', 1)[-1]}") from None
    return out


def flow_setup(settings: dict, fit: dict | None = None) -> dict:
    """The flows' grains, rheology and parameters from a run's ``flows`` settings, checked.

    Parameters
    ----------
    settings : dict
        The run's ``flows`` section (config/schema.yaml), defaults filled in.
    fit : dict, optional
        The run's ``fit`` section, or its fits' settings: its ``mu_s``,
        ``mu_2``, ``I0`` are the bulk's mu(I) (:meth:`Rheology.of_fit`), the
        one the fits' Navier reading assumes. None: Jop et al.'s glass beads.

    Returns
    -------
    dict
        ``grains`` (:class:`Grains`), ``rheology`` (:class:`Rheology`),
        ``wall_friction`` (list of mu_w, or None: the law's), ``angles``,
        ``depths``, ``speeds``, ``normal_stresses`` (lists), ``gap``,
        ``shear_normal_stress``, ``width``, ``points``, ``curve``.

    Raises
    ------
    ValueError
        Naming the key (``fit.mu_2`` <= ``fit.mu_s``, ``fit.I0`` <= 0; the
        others relative to ``flows``): a contact area <= 0, an angle outside
        the flowing range, a depth <= 0, ...
    """
    from .materials import checked_positive

    def part(name, build):
        try:
            return build()
        except ValueError as error:
            raise ValueError(f"{name}.{error}") from None

    g = settings["grains"]
    grains = part("grains", lambda: Grains(**{k: g[k] for k in Grains.__dataclass_fields__ if k in g}))
    rheology = Rheology.of_fit(fit)
    low, high = (math.degrees(math.atan(m)) for m in (rheology.mu_s, rheology.mu_2))

    def angle(value):
        value = checked_positive("angle", value)
        if not low < value < high:
            raise ValueError(
                f"angle: {value!r} degrees is outside the flowing range ({low:.4g}, {high:.4g}) of mu(I) "
                "(atan mu_s, atan mu_2): below it the layer is static, above it it accelerates"
            )
        return value

    friction = settings.get("wall_friction")
    chute_, shear, vertical = settings["chute"], settings["plane_shear"], settings["vertical_chute"]
    return {
        "grains": grains,
        "rheology": rheology,
        "curve": settings.get("curve"),
        "wall_friction": None
        if friction is None
        else _listed(settings, "wall_friction", lambda v: checked_positive("wall_friction", v)),
        "angles": part("chute", lambda: _listed(chute_, "angles", angle)),
        "depths": part("chute", lambda: _listed(chute_, "depths", lambda v: checked_positive("depth", v))),
        "speeds": part("plane_shear", lambda: _listed(shear, "speeds", lambda v: checked_positive("speed", v))),
        "gap": part("plane_shear", lambda: checked_positive("gap", shear["gap"])),
        "shear_normal_stress": part("plane_shear", lambda: checked_positive("normal_stress", shear["normal_stress"])),
        "normal_stresses": part(
            "vertical_chute",
            lambda: _listed(vertical, "normal_stresses", lambda v: checked_positive("normal_stress", v)),
        ),
        "width": part("vertical_chute", lambda: checked_positive("width", vertical["width"])),
        "points": int(settings["profile_points"]),
    }


def flows_dataset(law, settings: dict, *, fit: dict | None = None, config: dict | None = None, source: str = ""):
    """Every flow of a run's settings under every wall condition, as a self-describing dataset.

    Parameters
    ----------
    law : stickslip.analysis.wall_law.law.WallLaw
        The run's wall law (mu and tau known, fitted ``slip_length`` among its constants).
    settings : dict
        The run's ``flows`` settings (:func:`flow_setup`).
    fit : dict, optional
        mu_s, mu_2, I0 of the bulk's mu(I) (:func:`flow_setup`). None: the
        law's own (its ``metadata["rheology"]``, the ``fit`` settings its
        Navier constants were fitted under), else Jop et al.'s.
    config : dict, optional
        The run's config, recorded in the provenance attributes.
    source : str
        Where the law came from (a wall_law.nc), recorded.

    Returns
    -------
    xarray.Dataset
        The variables of :data:`VARIABLES` on their dims: ``condition``
        (:data:`CONDITIONS`), ``wall_friction`` (mu_w), ``chute_depth``,
        ``chute_angle``, ``chute_point``, ``shear_speed``, ``shear_point``,
        ``vchute_case`` (labelled by the coordinate ``vchute_normal_stress``),
        ``vchute_point``, ``wall`` (the two walls), ``base`` (the chute's
        one) and ``law_T``; the coordinates of :data:`COORDINATES`. Per
        geometry (prefix ``chute_``, ``shear_``, ``vchute_``): ``velocity``
        (the profile), ``slip_velocity``, ``flow_rate``, ``regime`` (names of
        :data:`REGIMES`), ``stress_ratio``, ``wall_force`` (T'), and
        ``vchute_plug_width``; ``navier_slip_length`` and ``navier_constant``
        per mu_w; ``law_velocity``, ``navier_velocity`` and
        ``navier_fitted_velocity`` (V' against T'). SI units; attributes
        hold the rheology, the grains and the law's provenance.
    """
    import xarray as xr

    setup = flow_setup(settings, law.metadata.get("rheology") if fit is None else fit)
    frictions = setup["wall_friction"] or [law.mu]
    values = _solve(law, setup, frictions)
    values.update(
        condition=np.array(list(CONDITIONS)),
        wall_friction=np.array(frictions, dtype=float),
        chute_depth=np.array(setup["depths"]),
        chute_angle=np.array(setup["angles"], dtype=float),
        shear_speed=np.array(setup["speeds"], dtype=float),
        vchute_case=np.arange(len(setup["normal_stresses"])),
        vchute_normal_stress=np.array(setup["normal_stresses"], dtype=float),
        points=np.arange(setup["points"]),
        walls=np.array(["first", "second"]),
        base=np.array(["base"]),
        law_T=LAW_T,
    )

    def variable(name, dims, long_name, units, key, extra):
        return dims, values[key], {"long_name": long_name, **({} if units is None else {"units": units}), **extra}

    return xr.Dataset(
        {row[0]: variable(*row) for row in VARIABLES},
        coords={row[0]: variable(*row) for row in COORDINATES},
        attrs=_attributes(law, setup, settings, config, source),
    )


#: Wall conditions, with what each says, in the attribute of the ``condition`` coordinate.
CONDITION_COMMENT = "; ".join(f"{k}: {v}" for k, v in CONDITIONS.items())
#: The regimes, with what each is, in the attribute of each ``*_regime`` variable and of flows.nc.
REGIME_COMMENT = "; ".join(f"{k}: {v}" for k, v in REGIMES.items())

#: Each geometry's prefix in flows.nc: its title, the dims of its parameters, its walls' dim and what they are.
GEOMETRY_PARTS = {
    "chute": ("inclined chute", ("chute_depth", "chute_angle"), "base", "base"),
    "shear": ("plane shear", ("shear_speed",), "wall", "lower and upper wall"),
    # A case index with sigma_w beside it: a pressure as a dimension would read as a vertical axis in CF.
    "vchute": ("vertical chute", ("vchute_case",), "wall", "left and right wall"),
}


def _geometry_variables(g: str) -> list[tuple]:
    """The rows of :data:`VARIABLES` of one geometry, from the fields of its flows (:class:`Flow`)."""
    title, parameters, wall, walls = GEOMETRY_PARTS[g]
    d = ("condition", "wall_friction", *parameters)
    return [
        (f"{g}_velocity", (*d, f"{g}_point"), f"{title}: velocity profile along the flow", "m s-1"),
        (
            f"{g}_slip_velocity",
            (*d, wall),
            f"{title}: slip velocity at the {walls} (grains relative to the wall)",
            "m s-1",
        ),
        (f"{g}_flow_rate", d, f"{title}: volume flow rate per unit width", "m2 s-1"),
        (f"{g}_stress_ratio", d, f"{title}: stress ratio abs(tau_w/sigma_w) at the wall", "1"),
        (f"{g}_wall_force", d, f"{title}: the wall law's T' = abs(tau_w/sigma_w)/mu_w at the wall", "1"),
        (f"{g}_regime", d, f"{title}: what the solution is (a name of the flows' regimes)", None),
    ]


#: The data variables of flows.nc: name, dims, long_name, units (None: none, a name), the key of its values
#: (:func:`_solve`), more attributes. The geometries' rows take their values from their flows' fields.
VARIABLES = (
    *(
        (*row, row[0], {"comment": REGIME_COMMENT} if row[0].endswith("_regime") else {})
        for g in GEOMETRY_PARTS
        for row in _geometry_variables(g)
    ),
    (
        "vchute_plug_width",
        ("condition", "wall_friction", "vchute_case"),
        "vertical chute: width of the plug, where abs(tau/sigma) <= mu_s",
        "m",
        "vchute_plug_width",
        {},
    ),
    (
        "shear_static_speed",
        ("wall_friction",),
        "plane shear with the wall law: the largest speed the two walls carry alone, the bulk static, 2 V_w(mu_s)",
        "m s-1",
        "static_speed",
        {},
    ),
    (
        "navier_slip_length",
        ("wall_friction",),
        "slip length lambda of the Navier condition, d k/(I_0 sqrt(pi d^2/(6 A))), k of the fixed-yield fit "
        "at the run's mu (one lambda for every mu_w)",
        "m",
        "navier_length",
        {},
    ),
    (
        "navier_constant",
        ("wall_friction",),
        "the Navier constant k of the condition, lambda I_0 sqrt(pi d^2/(6 A))/d: the law's fixed-yield fit "
        "(T'_Y = mu_s/mu) at the run's mu, the same at every mu_w",
        "1",
        "navier_k",
        {},
    ),
    (
        "law_velocity",
        ("wall_friction", "law_T"),
        "the wall law at mu_w: mean slip velocity V' = V sqrt(m/(<P> d)) (NaN at T' >= T'_C)",
        "1",
        "law_V",
        {},
    ),
    (
        "navier_velocity",
        ("wall_friction", "law_T"),
        "the Navier condition in V' space under mu(I): k (T' - mu_s/mu_w)/(mu_2/mu_w - T') "
        "(0 up to mu_s/mu_w, inf from mu_2/mu_w on)",
        "1",
        "navier_V",
        {},
    ),
    (
        "navier_fitted_velocity",
        ("wall_friction", "law_T"),
        "the law's primary modified Navier fit at mu_w, k (T' - T'_Y)/(1 - T') with its free yield T'_Y "
        "(not the Navier condition's reading)",
        "1",
        "fitted_V",
        {},
    ),
)

#: The coordinates of flows.nc, as the rows of :data:`VARIABLES`.
COORDINATES = (
    ("condition", ("condition",), "wall condition", None, "condition", {"comment": CONDITION_COMMENT}),
    ("wall_friction", ("wall_friction",), "friction coefficient of the walls mu_w", "1", "wall_friction", {}),
    ("chute_depth", ("chute_depth",), "inclined chute: depth of the layer h", "m", "chute_depth", {}),
    ("chute_angle", ("chute_angle",), "inclined chute: inclination theta", "degree", "chute_angle", {}),
    ("chute_point", ("chute_point",), "inclined chute: profile point", "1", "points", {}),
    (
        "chute_height",
        ("chute_depth", "chute_point"),
        "inclined chute: height above the base y",
        "m",
        "chute_position",
        {},
    ),
    ("shear_speed", ("shear_speed",), "plane shear: imposed relative speed of the walls U", "m s-1", "shear_speed", {}),
    ("shear_point", ("shear_point",), "plane shear: profile point", "1", "points", {}),
    (
        "shear_position",
        ("shear_point",),
        "plane shear: distance from the lower wall (at rest) y",
        "m",
        "shear_position",
        {},
    ),
    ("vchute_case", ("vchute_case",), "vertical chute: case (one normal stress each)", "1", "vchute_case", {}),
    (
        "vchute_normal_stress",
        ("vchute_case",),
        "vertical chute: normal stress sigma_w, uniform across the gap",
        "Pa",
        "vchute_normal_stress",
        {},
    ),
    ("vchute_point", ("vchute_point",), "vertical chute: profile point", "1", "points", {}),
    (
        "vchute_position",
        ("vchute_point",),
        "vertical chute: distance from the centre line x",
        "m",
        "vchute_position",
        {},
    ),
    ("wall", ("wall",), "wall: plane shear lower, upper; vertical chute left, right", None, "walls", {}),
    ("base", ("base",), "the inclined chute's one wall, its base", None, "base", {}),
    ("law_T", ("law_T",), "rescaled tangential force T' = tau_w/(mu_w sigma_w)", "1", "law_T", {}),
)

#: The fields of a :class:`Flow` each geometry's variables hold, by their names' end in flows.nc.
FLOW_FIELDS = {
    "velocity": "velocity",
    "slip_velocity": "slip",
    "flow_rate": "flow_rate",
    "stress_ratio": "stress_ratio",
    "wall_force": "wall_force",
    "plug_width": "plug_width",
    "regime": "regime",
}


def _solve(law, setup: dict, frictions: list[float]) -> dict:
    """Every flow and law curve of :func:`flows_dataset`: the values of :data:`VARIABLES` by their keys."""
    rheology = setup["rheology"]
    parameters = {
        "chute": [(depth, angle) for depth in setup["depths"] for angle in setup["angles"]],
        "shear": [(speed,) for speed in setup["speeds"]],
        "vchute": [(sigma,) for sigma in setup["normal_stresses"]],
    }
    shapes = {
        "chute": (len(setup["depths"]), len(setup["angles"])),
        "shear": (len(setup["speeds"]),),
        "vchute": (len(setup["normal_stresses"]),),
    }
    flows = {g: [] for g in parameters}  # wall friction first, then condition, then the parameters
    curves = {key: [] for key in ("static_speed", "navier_length", "navier_k", "law_V", "navier_V", "fitted_V")}
    for mu_w in frictions:
        walls = Walls(law, setup["grains"], rheology, mu_w)
        for key, value in _law_curves(walls, rheology, setup["shear_normal_stress"]).items():
            curves[key].append(value)
        for condition in CONDITIONS:
            for g, values in parameters.items():
                flows[g] += [_flow(g, p, condition, walls, setup) for p in values]
    out = {key: np.array(value) for key, value in curves.items()}
    for g, solved in flows.items():
        for suffix, field in FLOW_FIELDS.items():
            stacked = np.array([getattr(flow, field) for flow in solved], dtype=object if field == "regime" else float)
            stacked = stacked.reshape(len(frictions), len(CONDITIONS), *shapes[g], *stacked.shape[1:]).swapaxes(0, 1)
            out[f"{g}_{suffix}"] = stacked.astype(str) if field == "regime" else stacked
    # The profiles' positions, the same under every condition and wall friction: the chute's per depth.
    out["chute_position"] = np.array(
        [flows["chute"][a * len(setup["angles"])].position for a in range(shapes["chute"][0])]
    )
    out["shear_position"], out["vchute_position"] = flows["shear"][0].position, flows["vchute"][0].position
    return out


def _flow(g: str, parameter: tuple, condition: str, walls: Walls, setup: dict):
    """One flow of geometry ``g`` (a prefix of :data:`GEOMETRY_PARTS`) at one of its parameters."""
    n = setup["points"]
    if g == "chute":
        depth, angle = parameter
        return chute(angle, depth, condition, walls, points=n)
    if g == "shear":
        return plane_shear(*parameter, setup["gap"], setup["shear_normal_stress"], condition, walls, points=n)
    return vertical_chute(*parameter, setup["width"], condition, walls, points=n)


def _law_curves(walls: Walls, rheology: Rheology, shear_normal_stress: float) -> dict:
    """At one wall friction: the plane shear's static speed, the Navier constants, the law and Navier in V' space."""
    from ..model.laws import velocity_navier_modified, velocity_navier_mu_of_I

    mu_w, law = walls.friction, walls.law
    T = LAW_T[LAW_T < law.T_max]
    # The free-yield (primary) fit at mu_w, by the exact scaling: the paper's own reading of the law.
    free = {name: law.constants.get(name, {}).get("estimate", math.nan) for name in ("slip_length", "T_yield")}
    return {
        "static_speed": 2 * float(walls.law_slip(rheology.mu_s, shear_normal_stress))
        if walls.law_holds(rheology.mu_s)
        else math.inf,
        "navier_length": walls.slip_length,
        "navier_k": walls.navier_constant,
        "law_V": np.interp(LAW_T, T, law.slip_velocity(T), right=np.nan),
        "navier_V": velocity_navier_mu_of_I(LAW_T, walls.navier_constant, rheology.mu_s / mu_w, rheology.mu_2 / mu_w),
        "fitted_V": velocity_navier_modified(LAW_T, free["slip_length"], free["T_yield"]),
    }


def _attributes(law, setup: dict, settings: dict, config: dict | None, source: str) -> dict:
    """The attributes of flows.nc: what it holds, the rheology, the grains, the law's provenance and the run's."""
    from .. import provenance

    grains, rheology, meta = setup["grains"], setup["rheology"], law.metadata
    return {
        "title": f"steady granular flows under mu(I) with no slip, Coulomb, the wall law and Navier slip "
        f"(wall law of curve {law.curve!r})",
        "geometries": "; ".join(f"{k}: {v}" for k, v in GEOMETRIES.items()),
        "regimes": REGIME_COMMENT,
        "vertical_chute_closure": "normal stress uniform across the gap, sigma_w given; shear stress "
        "phi rho_s g x from the centre line",
        "rheology": "mu(I) = mu_s + (mu_2 - mu_s)/(I_0/I + 1), I = gamma_dot d/sqrt(sigma/rho_s) "
        "(Jop, Forterre & Pouliquen 2006)",
        **{f"rheology_{k}": v for k, v in rheology.as_dict().items()},
        **{f"grains_{k}": v for k, v in grains.as_dict().items()},
        "grains_units": "diameter m, density kg m-3, solid_fraction 1, gravity m s-2, contact_area m2",
        "wall_force_convention": "<P> = sigma_n contact_area; V = V' sqrt(<P> d/m), m = rho_s pi d^3/6",
        "rheology_source": "the run's fit.mu_s, fit.mu_2, fit.I0: the mu(I) of the fits' Navier reading",
        "paper_inertial_factor": grains.paper_inertial_factor,
        "paper_inertial_factor_comment": "the paper's force-based I over the pressure-based I of mu(I), "
        "sqrt(pi d^2/(6 A)); lambda/d = k/(I_0 paper_inertial_factor)",
        **navier_readings(law, grains, rheology),
        "law_curve": law.curve,
        "law_mu": law.mu,
        "law_tau": law.tau,
        "law_source": source or str(meta.get("source", "")),
        "law_distribution": str(meta.get("distribution", "")),
        "law_estimator": str(meta.get("estimator", "")),
        "flows_settings": json.dumps(settings, sort_keys=True),
        **provenance.attributes(config),
    }
