"""The report of the flows (flows.md): how much the wall law changes each flow against no slip and Coulomb.

Read from the flows dataset (:func:`stickslip.flows.product.flows_dataset`),
so that the report says what flows.nc holds. Flow rates and slips are shown
at the walls' friction closest to the law's own; a flow whose bulk is
static but whose walls slip is marked "bulk static" and kept out of the
summary sentences' ranges, as the law was derived for a flowing bulk.
"""

from __future__ import annotations

import math

import numpy as np

from .. import render
from ..render import Bullets, Heading, Paragraph, Table, number

__all__ = ["flows_document", "flows_markdown"]

_REGIME_TEXT = {
    "flowing": "flowing",
    "bulk_static": "bulk static (law extrapolated)",
    "at_rest": "at rest",
    "no_steady_state": "no steady state",
}


def _law_friction(ds) -> int:
    return int(np.argmin(np.abs(ds["wall_friction"].values - float(ds.attrs["law_mu"]))))


def _cell(value, regime, digits=3):
    if regime == "no_steady_state":
        return "no steady state"
    text = number(float(value), digits)
    return f"{text} (bulk static)" if regime == "bulk_static" else text


def _span(values) -> str:
    values = [v for v in values if math.isfinite(v)]
    if not values:
        return "–"
    low, high = min(values), max(values)
    return number(low) if math.isclose(low, high, rel_tol=1e-3) else f"{number(low)}–{number(high)}"


def _setting_section(ds, j) -> list:
    a = ds.attrs
    d = float(a["grains_diameter"])
    k = float(ds["navier_constant"].values[j])
    lam = float(ds["navier_slip_length"].values[j])
    factor = float(a["paper_inertial_factor"])
    return [
        Heading("The wall law at work: steady flows", 1),
        Paragraph(
            f"The wall law of curve `{a['law_curve']}` (μ = {float(a['law_mu']):.4g}, τ = {float(a['law_tau']):g}) "
            "in three steady, fully developed flows under μ(I) = μs + (μ2 − μs)/(I₀/I + 1), "
            f"μs = {float(a['rheology_mu_s']):.4g}, μ2 = {float(a['rheology_mu_2']):.4g}, "
            f"I₀ = {float(a['rheology_I_0']):.4g} (I = γ̇d/√(σ/ρs)), each with four wall conditions: no slip; "
            "Coulomb (the wall holds while |τ_w/σ_w| < μ_w, slides at μ_w otherwise); the simulated wall law "
            "at the walls' μ_w (V' ∝ μ exactly); Navier slip V = λγ̇ with the slip length of the law's fixed-yield Navier fit."
        ),
        Paragraph(
            f"Grains: d = {d * 1e3:g} mm, ρs = {float(a['grains_density']):g} kg/m³, "
            f"φ = {float(a['grains_solid_fraction']):g}, g = {float(a['grains_gravity']):g} m/s², wall area per "
            f"contact A = {float(a['grains_contact_area']) / d**2:.4g} d² (⟨P⟩ = σ_n A)."
        ),
        Paragraph(
            "Slip length: the Navier condition imposes V = λγ̇, which under the bulk's μ(I) reads "
            "V' = k (T' − μs/μ_w)/(μ2/μ_w − T'), a yield at μs/μ_w: it is the Navier fit of the law with its "
            f"yield fixed at μs/μ, k = {k:.4g} at the run's μ = {float(a['law_mu']):.4g}. The paper's k is λI₀/d "
            f"in its force-based I, which is √(πd²/(6A)) = {factor:.4g} times the I of μ(I), so "
            f"λ/d = k/(I₀ · {factor:.4g}) = {lam / d:.4g}, λ = {lam * 1e3:.3g} mm, one slip length for every "
            f"μ_w. Imposing λ/d = k instead imposes a slip {1 / (float(a['rheology_I_0']) * factor):.3g} "
            "times too small."
        ),
        Paragraph(
            f"The free-yield fit (the paper's own reading, yield fitted) has k = "
            f"{float(a['navier_free_yield_constant']):.4g}: as a slip length, "
            f"λ/d = {float(a['navier_free_yield_slip_length']) / d:.4g}; its yield is not μs/μ, so it is "
            "no Navier slip of this μ(I)."
        ),
    ]


class _Arrays:
    """The dataset's variables as numpy arrays, indexed by condition name and position (xarray's .sel costs more)."""

    def __init__(self, ds):
        self.ds = ds
        self.conditions = [str(c) for c in ds["condition"].values]
        self._cache = {}

    def __call__(self, name, condition, *index):
        if name not in self._cache:
            self._cache[name] = self.ds[name].values
        values = self._cache[name]
        if "condition" in self.ds[name].dims:
            values = values[self.conditions.index(condition)]
        return values[index]


def _chute_section(ds, j) -> list:
    v = _Arrays(ds)
    rows, gains, slips = [], [], []
    mu_w = ds["wall_friction"].values[j]
    for a, depth in enumerate(ds["chute_depth"].values):
        for b, angle in enumerate(ds["chute_angle"].values):
            q = {c: float(v("chute_flow_rate", c, j, a, b)) for c in v.conditions}
            slip = {c: float(v("chute_slip_velocity", c, j, a, b, 0)) for c in v.conditions}
            regime = {c: str(v("chute_regime", c, j, a, b)) for c in v.conditions}
            gain = q["wall_law"] / q["no_slip"]
            if regime["wall_law"] == "flowing":
                gains.append(gain)
                slips.append(slip["wall_law"])
            rows.append(
                [
                    f"{depth * 1e3:g}",
                    f"{angle:g}",
                    number(float(v("chute_wall_force", "wall_law", j, a, b))),
                    number(q["no_slip"]),
                    _cell(slip["wall_law"], regime["wall_law"]),
                    _cell(gain, regime["wall_law"]),
                    _cell(slip["coulomb"], regime["coulomb"]),
                    _cell(q["navier"] / q["no_slip"], regime["navier"]),
                ]
            )
    return [
        Heading("Inclined chute"),
        Paragraph(
            f"On a flat base of friction μ_w = {float(mu_w):.4g}, the wall law makes the base slip at {_span(slips)} m/s "
            f"and the flow rate {_span(gains)} times the no-slip one, where Coulomb's wall holds "
            "(no slip) below tan θ = μ_w and has no steady state above. Navier slip with the fixed-yield slip length "
            "adds a fixed fraction, 2.5 λ/h, whatever θ: it misses how fast the law's slip grows towards the Coulomb limit."
        ),
        Table(
            [
                "h (mm)",
                "θ (°)",
                "T'",
                "q, no slip (m²/s)",
                "base slip, law (m/s)",
                "q law / no slip",
                "base slip, Coulomb (m/s)",
                "q Navier / no slip",
            ],
            rows,
        ),
    ]


def _shear_section(ds, j) -> list:
    v = _Arrays(ds)
    rows = []
    for a, speed in enumerate(ds["shear_speed"].values):
        cells = [f"{speed:g}"]
        for c in ("wall_law", "coulomb", "navier"):
            regime = str(v("shear_regime", c, j, a))
            cells.append(_cell(2 * float(v("shear_slip_velocity", c, j, a, 0)) / speed, regime))
        cells.append(number(float(v("shear_stress_ratio", "wall_law", j, a))))
        cells.append(number(float(v("shear_stress_ratio", "no_slip", j, a))))
        rows.append(cells)
    limit = float(ds["shear_static_speed"].values[j])
    gap = float(ds["shear_position"].values[-1]) / float(ds.attrs["grains_diameter"])
    sigma = json_value(ds, "plane_shear", "normal_stress")
    return [
        Heading("Plane shear"),
        Paragraph(
            f"Between two walls {gap:g} d apart at σ = {sigma:g} Pa, the wall law lets the two walls alone carry any "
            f"imposed speed up to {number(limit)} m/s with the bulk below μs: a plug sliding on its walls, flagged "
            "bulk static, outside the flowing bulk the law was derived for (its value is reported, marked). Above it "
            "the bulk shears and the walls' share of the speed falls. No slip puts all of it in the bulk; Coulomb "
            "walls slip only once the bulk's stress ratio would pass μ_w."
        ),
        Table(
            [
                "U (m/s)",
                "slip share, law",
                "slip share, Coulomb",
                "slip share, Navier",
                "τ/σ, law",
                "τ/σ, no slip",
            ],
            rows,
        ),
    ]


def json_value(ds, *keys):
    """A value of the flows settings recorded in the dataset's attributes."""
    import json

    value = json.loads(ds.attrs["flows_settings"])
    for key in keys:
        value = value[key]
    return value


def _vertical_section(ds, j) -> list:
    v = _Arrays(ds)
    rows = []
    d = float(ds.attrs["grains_diameter"])
    for a, sigma in enumerate(ds["vchute_normal_stress"].values):
        q = {c: float(v("vchute_flow_rate", c, j, a)) for c in v.conditions}
        regime = {c: str(v("vchute_regime", c, j, a)) for c in v.conditions}
        rows.append(
            [
                f"{sigma:g}",
                number(float(v("vchute_stress_ratio", "no_slip", j, a))),
                _cell(float(v("vchute_plug_width", "no_slip", j, a)) / d, regime["no_slip"]),
                _REGIME_TEXT[regime["no_slip"]],
                _cell(float(v("vchute_slip_velocity", "wall_law", j, a, 0)), regime["wall_law"]),
                _cell(q["wall_law"] / q["no_slip"], regime["wall_law"])
                if q["no_slip"] > 0
                else _REGIME_TEXT[regime["wall_law"]],
                _REGIME_TEXT[regime["coulomb"]],
            ]
        )
    width = json_value(ds, "vertical_chute", "width")
    return [
        Heading("Vertical chute"),
        Paragraph(
            f"Between two walls {width / d:g} d apart, normal stress σ_w uniform across the gap (the closure), the "
            "weight φρs g carried by a shear stress linear across it: a plug where |τ/σ| < μs, shear bands at the "
            "walls. Where the wall stress ratio is below μs the bulk is static: with no slip, Coulomb or Navier "
            "nothing moves, while the law slides the plug on its walls (bulk static, reported and marked)."
        ),
        Table(
            [
                "σ_w (Pa)",
                "τ_w/σ_w",
                "plug width (d)",
                "no slip",
                "wall slip, law (m/s)",
                "q law / no slip",
                "Coulomb",
            ],
            rows,
        ),
    ]


def flows_document(ds) -> list:
    """The flows report as a document of :mod:`stickslip.render`."""
    j = _law_friction(ds)
    blocks = [
        *_setting_section(ds, j),
        *_chute_section(ds, j),
        *_shear_section(ds, j),
        *_vertical_section(ds, j),
    ]
    if ds.sizes["wall_friction"] > 1:
        blocks += [
            Heading("Other wall frictions"),
            Paragraph(
                "The law at each μ_w is the run's rescaled exactly (V' ∝ μ, θ' ∝ μ²): the flow-rate gain of the "
                "law over no slip on the chute, at the middle depth:"
            ),
            _gain_table(ds),
        ]
    blocks.append(
        Bullets(
            [
                "bulk static: the bulk below μs everywhere and the walls slipping; the law's value, outside "
                "the flowing bulk it was derived for",
                "no steady state: the wall slides without bound (Coulomb; the law at its Coulomb limit) or the "
                "bulk cannot carry the stress (|τ/σ| ≥ μ2)",
            ]
        )
    )
    return blocks


def _gain_table(ds) -> Table:
    v = _Arrays(ds)
    a = (ds.sizes["chute_depth"] - 1) // 2
    depth = ds["chute_depth"].values[a]
    rows = []
    for j, mu_w in enumerate(ds["wall_friction"].values):
        cells = [f"{mu_w:.4g}"]
        for b in range(ds.sizes["chute_angle"]):
            gain = float(v("chute_flow_rate", "wall_law", j, a, b)) / float(v("chute_flow_rate", "no_slip", j, a, b))
            cells.append(_cell(gain, str(v("chute_regime", "wall_law", j, a, b))))
        rows.append(cells)
    return Table([f"μ_w \\ θ (°), h = {depth * 1e3:g} mm", *(f"{t:g}" for t in ds["chute_angle"].values)], rows)


def flows_markdown(ds) -> str:
    """The flows report as Markdown."""
    return render.markdown(flows_document(ds))
