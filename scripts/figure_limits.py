"""Rule figure_limits: local exponents against T', and eq1 against the limits law."""

import json
import math
from pathlib import Path

from stickslip.io import start_log
from stickslip.plotting import figure_limits_law, figure_local_exponents, save_figure

start_log(snakemake.log[0])
result = json.loads(Path(snakemake.input[0]).read_text())


def number(x):
    return math.nan if x is None else float(x)


exponent_curves, law_curves = [], []
for curve in result["curves"]:
    le, predicted = curve["local_exponents"], curve["predicted"]
    exponent_curves.append({"label": curve["label"], **{k: le[k] for k in ("T_mid", "velocity", "velocity_se", "beta", "beta_se")},
                            "predicted_velocity": number(predicted["velocity"]), "predicted_beta": number(predicted["beta"])})
    law_curves.append({
        "label": curve["label"], "mu": curve["parameters"]["mu"],
        "T": curve["pooled"]["T"], "V": curve["pooled"]["V"], "V_se": curve["pooled"]["V_se"],
        "laws": [
            {"name": name, "form": None if name == "eq1" else fits["window"]["fit"]["form"],
             "params": {k: number(fits["window"]["fit"][k]) for k in (("alpha", "c1") if name == "eq1" else ("K0", "K1", "gamma", "n"))},
             "z": [number(x) for x in fits["window"]["z"]]}
            for name, fits in ((name, curve["laws"][name]) for name in result["laws"])
        ],
    })
save_figure(figure_local_exponents(exponent_curves), Path(snakemake.output.exponents_pdf).with_suffix(""))
save_figure(figure_limits_law(law_curves, result["settings"]["window"]), Path(snakemake.output.law_pdf).with_suffix(""))
