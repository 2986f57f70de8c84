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
        A curve (as :meth:`stickslip.analysis.wall_law.WallLaw.from_file` takes it); None: the file's first.
    """
    from ..analysis.wall_law import WallLaw, curves_in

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
    law : stickslip.analysis.wall_law.WallLaw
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
        Dims ``condition`` (:data:`CONDITIONS`), ``wall_friction`` (mu_w),
        ``chute_depth``, ``chute_angle``, ``chute_point``, ``shear_speed``,
        ``shear_point``, ``vchute_case`` (labelled by the coordinate
        ``vchute_normal_stress``), ``vchute_point``, ``wall``
        (the two walls) and ``law_T``. Per geometry (prefix ``chute_``,
        ``shear_``, ``vchute_``): ``velocity`` (the profile), ``slip_velocity``,
        ``flow_rate``, ``regime`` (names of :data:`REGIMES`), ``stress_ratio``,
        ``wall_force`` (T'), and ``vchute_plug_width``; ``navier_slip_length``
        and ``navier_constant`` per mu_w; ``law_velocity`` and
        ``navier_velocity`` (V' against T', the law and the Navier reading).
        SI units; attributes hold the rheology, the grains and the law's provenance.
    """
    import xarray as xr

    from .. import provenance

    setup = flow_setup(settings, law.metadata.get("rheology") if fit is None else fit)
    grains, rheology, n = setup["grains"], setup["rheology"], setup["points"]
    frictions = setup["wall_friction"] or [law.mu]
    conditions = list(CONDITIONS)
    angles, depths, speeds, stresses = setup["angles"], setup["depths"], setup["speeds"], setup["normal_stresses"]
    shapes = {
        "chute": (len(depths), len(angles)),
        "shear": (len(speeds),),
        "vchute": (len(stresses),),
    }
    dims = {
        "chute": ("condition", "wall_friction", "chute_depth", "chute_angle"),
        "shear": ("condition", "wall_friction", "shear_speed"),
        # A case index with sigma_w beside it: a pressure as a dimension would read as a vertical axis in CF.
        "vchute": ("condition", "wall_friction", "vchute_case"),
    }
    head = (len(conditions), len(frictions))
    arrays = {}
    for g, shape in shapes.items():
        walls_n = 1 if g == "chute" else 2
        arrays[g] = {
            "velocity": np.full((*head, *shape, n), np.nan),
            "slip": np.full((*head, *shape, walls_n), np.nan),
            "rate": np.full((*head, *shape), np.nan),
            "ratio": np.full((*head, *shape), np.nan),
            "force": np.full((*head, *shape), np.nan),
            "plug": np.full((*head, *shape), np.nan),
            "regime": np.full((*head, *shape), "", dtype=object),
        }
    position = {}
    navier_length, navier_k, static_speed = [], [], []
    law_V, navier_V, fitted_V = [], [], []

    def store(g, index, flow):
        a = arrays[g]
        a["velocity"][index] = flow.velocity
        a["slip"][index] = flow.slip
        a["rate"][index] = flow.flow_rate
        a["ratio"][index] = flow.stress_ratio
        a["force"][index] = flow.wall_force
        a["plug"][index] = flow.plug_width
        a["regime"][index] = flow.regime

    for j, mu_w in enumerate(frictions):
        walls = Walls(law, grains, rheology, mu_w)
        static_speed.append(
            2 * float(walls.law_slip(rheology.mu_s, setup["shear_normal_stress"]))
            if walls.law_holds(rheology.mu_s)
            else math.inf
        )
        navier_length.append(walls.slip_length)
        navier_k.append(walls.navier_constant)
        T = LAW_T[LAW_T < walls.law.T_max]
        law_V.append(np.interp(LAW_T, T, walls.law.slip_velocity(T), right=np.nan))
        from ..model.laws import velocity_navier_modified, velocity_navier_mu_of_I

        navier_V.append(
            velocity_navier_mu_of_I(LAW_T, walls.navier_constant, rheology.mu_s / mu_w, rheology.mu_2 / mu_w)
        )
        # The free-yield (primary) fit at mu_w, by the exact scaling: the paper's own reading of the law.
        free = {
            name: walls.law.constants.get(name, {}).get("estimate", math.nan) for name in ("slip_length", "T_yield")
        }
        fitted_V.append(velocity_navier_modified(LAW_T, free["slip_length"], free["T_yield"]))
        for i, condition in enumerate(conditions):
            for a, depth in enumerate(depths):
                for b, angle in enumerate(angles):
                    flow = chute(angle, depth, condition, walls, points=n)
                    store("chute", (i, j, a, b), flow)
                    position.setdefault(("chute", a), flow.position)
            for a, speed in enumerate(speeds):
                flow = plane_shear(speed, setup["gap"], setup["shear_normal_stress"], condition, walls, points=n)
                store("shear", (i, j, a), flow)
                position["shear"] = flow.position
            for a, sigma in enumerate(stresses):
                flow = vertical_chute(sigma, setup["width"], condition, walls, points=n)
                store("vchute", (i, j, a), flow)
                position["vchute"] = flow.position

    m, ms, one = "m", "m s-1", "1"
    dv = {}

    def put(name, dims_, values, long_name, units, **extra):
        dv[name] = (dims_, values, {"long_name": long_name, "units": units, **extra})

    regime_comment = "; ".join(f"{k}: {v}" for k, v in REGIMES.items())
    texts = {
        "chute": ("inclined chute", ("wall",), "base"),
        "shear": ("plane shear", ("wall",), "lower and upper wall"),
        "vchute": ("vertical chute", ("wall",), "left and right wall"),
    }
    for g, (title, _, walls_text) in texts.items():
        d = dims[g]
        a = arrays[g]
        point = f"{g}_point"
        put(f"{g}_velocity", (*d, point), a["velocity"], f"{title}: velocity profile along the flow", ms)
        slip_dims = (*d, "base") if g == "chute" else (*d, "wall")
        put(
            f"{g}_slip_velocity",
            slip_dims,
            a["slip"],
            f"{title}: slip velocity at the {walls_text} (grains relative to the wall)",
            ms,
        )
        put(f"{g}_flow_rate", d, a["rate"], f"{title}: volume flow rate per unit width", "m2 s-1")
        put(f"{g}_stress_ratio", d, a["ratio"], f"{title}: stress ratio abs(tau_w/sigma_w) at the wall", one)
        put(f"{g}_wall_force", d, a["force"], f"{title}: the wall law's T' = abs(tau_w/sigma_w)/mu_w at the wall", one)
        dv[f"{g}_regime"] = (
            d,
            a["regime"].astype(str),
            {"long_name": f"{title}: what the solution is (a name of the flows' regimes)", "comment": regime_comment},
        )
    put(
        "vchute_plug_width",
        dims["vchute"],
        arrays["vchute"]["plug"],
        "vertical chute: width of the plug, where abs(tau/sigma) <= mu_s",
        m,
    )
    put(
        "shear_static_speed",
        ("wall_friction",),
        np.array(static_speed),
        "plane shear with the wall law: the largest speed the two walls carry alone, the bulk static, 2 V_w(mu_s)",
        ms,
    )
    put(
        "navier_slip_length",
        ("wall_friction",),
        np.array(navier_length),
        "slip length lambda of the Navier condition, d k/(I_0 sqrt(pi d^2/(6 A))), k of the fixed-yield fit "
        "at the run's mu (one lambda for every mu_w)",
        m,
    )
    put(
        "navier_constant",
        ("wall_friction",),
        np.array(navier_k),
        "the Navier constant k of the condition, lambda I_0 sqrt(pi d^2/(6 A))/d: the law's fixed-yield fit "
        "(T'_Y = mu_s/mu) at the run's mu, the same at every mu_w",
        one,
    )
    put(
        "law_velocity",
        ("wall_friction", "law_T"),
        np.array(law_V),
        "the wall law at mu_w: mean slip velocity V' = V sqrt(m/(<P> d)) (NaN at T' >= T'_C)",
        one,
    )
    put(
        "navier_velocity",
        ("wall_friction", "law_T"),
        np.array(navier_V),
        "the Navier condition in V' space under mu(I): k (T' - mu_s/mu_w)/(mu_2/mu_w - T') "
        "(0 up to mu_s/mu_w, inf from mu_2/mu_w on)",
        one,
    )
    put(
        "navier_fitted_velocity",
        ("wall_friction", "law_T"),
        np.array(fitted_V),
        "the law's primary modified Navier fit at mu_w, k (T' - T'_Y)/(1 - T') with its free yield T'_Y "
        "(not the Navier condition's reading)",
        one,
    )
    depth_arr = np.array(depths)
    coords = {
        "condition": ("condition", np.array(conditions), {"long_name": "wall condition", "comment": "; ".join(
            f"{k}: {v}" for k, v in CONDITIONS.items())}),
        "wall_friction": ("wall_friction", np.array(frictions, dtype=float),
                          {"long_name": "friction coefficient of the walls mu_w", "units": one}),
        "chute_depth": ("chute_depth", depth_arr, {"long_name": "inclined chute: depth of the layer h", "units": m}),
        "chute_angle": ("chute_angle", np.array(angles, dtype=float),
                        {"long_name": "inclined chute: inclination theta", "units": "degree"}),
        "chute_point": ("chute_point", np.arange(n), {"long_name": "inclined chute: profile point", "units": one}),
        "chute_height": (("chute_depth", "chute_point"), np.array([position[("chute", a)] for a in range(len(depths))]),
                         {"long_name": "inclined chute: height above the base y", "units": m}),
        "shear_speed": ("shear_speed", np.array(speeds, dtype=float),
                        {"long_name": "plane shear: imposed relative speed of the walls U", "units": ms}),
        "shear_point": ("shear_point", np.arange(n), {"long_name": "plane shear: profile point", "units": one}),
        "shear_position": ("shear_point", position["shear"],
                           {"long_name": "plane shear: distance from the lower wall (at rest) y", "units": m}),
        "vchute_case": ("vchute_case", np.arange(len(stresses)),
                        {"long_name": "vertical chute: case (one normal stress each)", "units": "1"}),
        "vchute_normal_stress": ("vchute_case", np.array(stresses, dtype=float),
                                 {"long_name": "vertical chute: normal stress sigma_w, uniform across the gap",
                                  "units": "Pa"}),
        "vchute_point": ("vchute_point", np.arange(n), {"long_name": "vertical chute: profile point", "units": one}),
        "vchute_position": ("vchute_point", position["vchute"],
                            {"long_name": "vertical chute: distance from the centre line x", "units": m}),
        "wall": ("wall", np.array(["first", "second"]),
                 {"long_name": "wall: plane shear lower, upper; vertical chute left, right"}),
        "base": ("base", np.array(["base"]), {"long_name": "the inclined chute's one wall, its base"}),
        "law_T": ("law_T", LAW_T, {"long_name": "rescaled tangential force T' = tau_w/(mu_w sigma_w)", "units": one}),
    }  # fmt: skip
    meta = law.metadata
    attrs = {
        "title": f"steady granular flows under mu(I) with no slip, Coulomb, the wall law and Navier slip "
        f"(wall law of curve {law.curve!r})",
        "geometries": "; ".join(f"{k}: {v}" for k, v in GEOMETRIES.items()),
        "regimes": regime_comment,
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
    return xr.Dataset(dv, coords=coords, attrs=attrs)
