"""The wall_law.nc product as a file: its damage found before it is opened, its curves, the curve a label names.

A damaged file must never reach the NetCDF library of the process that reads
it (:func:`sound_file`): the guide says what to do with one
(``docs/guide/reproducing.md``, "Interruptions and damaged files").
"""

from __future__ import annotations

import json
from pathlib import Path

#: What the message on a damaged wall-law product tells the user to do.
DAMAGED_REMEDY = "delete it and run snakemake, which writes it anew"

# Reads every variable and attribute of the file named by argv[1], as from_file does.
_READ_ALL = """
import sys
import netCDF4
with netCDF4.Dataset(sys.argv[1]) as nc:
    nc.set_auto_mask(False)
    [nc.getncattr(name) for name in nc.ncattrs()]
    for var in nc.variables.values():
        var[...]
        [var.getncattr(name) for name in var.ncattrs()]
"""


def damage_before_opening(path: Path) -> str | None:
    """Why ``path`` is damaged, found without opening it in this process; None if it is not.

    With its checksum file (``wall_law.nc.sha256``, written with it by the
    pipeline), the bytes are compared with the size and sha256 recorded:
    every damage is found, and the file is read only as bytes. Without one
    (a copy of the file alone), a child process opens it and reads all of
    it with the NetCDF library, so that a failure or a crash of the library
    on a damaged file stays there.
    """
    from ...products.integrity import checksum_path, content_damage

    if checksum_path(path).is_file():
        problem = content_damage(path, DAMAGED_REMEDY)
        return None if problem is None else f"wall law file {str(path)!r} is damaged: {problem}"
    import subprocess
    import sys

    try:
        child = subprocess.run(
            [sys.executable, "-c", _READ_ALL, str(path)], capture_output=True, text=True, timeout=300, check=False
        )
    except (OSError, subprocess.TimeoutExpired) as error:
        return f"wall law file {str(path)!r} could not be checked in a child process: {error}"
    if child.returncode == 0:
        return None
    if child.returncode < 0:
        reason = f"the NetCDF library crashed on it (signal {-child.returncode})"
    else:
        reason = (child.stderr.strip().splitlines() or [f"exit status {child.returncode}"])[-1]
    return f"wall law file {str(path)!r} cannot be read as NetCDF: {reason} (the file is damaged or truncated)"


def rheology_of(fit_settings: str) -> dict:
    """mu_s, mu_2 and I0 of the mu(I) a wall_law.nc's Navier constants were read under: its fits' ``fit`` settings."""
    from ...model import laws

    fit = json.loads(fit_settings or "{}")
    defaults = {"mu_s": laws.JOP_MU_S, "mu_2": laws.JOP_MU_2, "I0": laws.JOP_I0}
    return {key: default if fit.get(key) is None else float(fit[key]) for key, default in defaults.items()}


def sound_file(path) -> Path:
    """``path`` as a Path, once it is known to be an undamaged wall_law.nc; else the error naming it."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"wall law file {str(path)!r} does not exist")
    if path.suffix != ".nc":
        raise ValueError(
            f"wall law file {str(path)!r}: expected the NetCDF product wall_law.nc "
            "(wall_law.csv is the plain table for other solvers)"
        )
    # A damaged file must never reach the NetCDF library of this process:
    # on some damage it fails, and then fails on every file opened after
    # it, good ones too, or crashes the process.
    problem = damage_before_opening(path)
    if problem is not None:
        raise ValueError(problem)
    return path


def curves_in(path) -> list[str]:
    """The curve labels of a wall_law.nc, in its order, checked for damage as :meth:`WallLaw.from_file` does.

    Raises
    ------
    FileNotFoundError, ValueError
        As :meth:`WallLaw.from_file`, naming the file.
    """
    import netCDF4

    with netCDF4.Dataset(sound_file(path)) as nc:
        return [str(label) for label in nc["curve"][:]]


def choose_curve(curve, labels: list[str], nc, path) -> str:
    """The label of the curve ``curve`` names: its label, or a value that only one curve has.

    A curve's label names the axes its run varies (``"distribution=mine"``,
    ``"mu=0.45, tau=1.0"``); ``"mine"``, the distribution's label in the
    run's config, or ``"mu=0.45"``, one of its parts, name it as well when
    no other curve matches them.
    """
    where = str(path)
    if curve is None:
        if len(labels) != 1:
            raise ValueError(
                f"wall law file {where!r} holds {len(labels)} curves: "
                f"choose one with curve= ({', '.join(map(repr, labels))})"
            )
        return labels[0]
    if not isinstance(curve, str):
        raise TypeError(f"curve = {curve!r}: must be a curve label (str), got {type(curve).__name__}")
    if curve in labels:
        return curve
    wanted = {part.strip() for part in curve.split(",")}

    def names(j):
        parts = {part.strip() for part in labels[j].split(",")}
        # A part's value alone ("mine" for "distribution=mine"), and the distribution's config label.
        values = {part.split("=", 1)[1] for part in parts if "=" in part}
        distribution = {str(nc["distribution"][j])} if "distribution" in nc.variables else set()
        return parts | values | distribution

    matches = [labels[j] for j in range(len(labels)) if wanted <= names(j)]
    if len(matches) == 1:
        return matches[0]
    if matches:
        raise ValueError(
            f"curve = {curve!r} names {len(matches)} curves of {where!r}: choose one of {', '.join(map(repr, matches))}"
        )
    raise ValueError(f"curve = {curve!r} is not in {where!r}: choose one of {', '.join(map(repr, labels))}")


def check_product(nc, path) -> None:
    """ValueError naming ``path`` unless the open ``nc`` holds the variables of a wall-law product."""
    missing = [n for n in ("velocity", "temperature", "coulomb_T", "coulomb_constant") if n not in nc.variables]
    if missing or "curve" not in nc.dimensions or "curve" not in nc.variables:
        raise ValueError(f"wall law file {str(path)!r} is not a wall-law product (no {', '.join(missing) or 'curve'})")


def curve_constants(nc, i: int) -> dict:
    """The fitted constants of curve ``i`` of an open wall_law.nc: {name: {estimate, ci_low, ci_high, convention}}."""
    names = [str(n) for n in nc["constant"][:]]
    estimate, low, high = (nc[f"constant_{k}"][i] for k in ("estimate", "ci_low", "ci_high"))
    convention = nc["constant_convention"][i]
    return {
        name: {
            "estimate": float(estimate[j]),
            "ci_low": float(low[j]),
            "ci_high": float(high[j]),
            "convention": str(convention[j]),
        }
        for j, name in enumerate(names)
    }


def curve_metadata(nc, i: int, path) -> dict:
    """What :attr:`stickslip.analysis.wall_law.law.WallLaw.metadata` holds for curve ``i`` of an open wall_law.nc read from ``path``."""

    def text(name):
        return str(nc[name][i])

    return {
        "mu": float(nc["mu"][i]),
        "tau": float(nc["tau"][i]),
        "fluctuating": text("fluctuating"),
        "integrator": text("integrator"),
        "distribution": text("distribution"),
        "distribution_id": text("distribution_id"),
        "distribution_spec": json.loads(text("distribution_spec")),
        "estimator": nc.getncattr("estimator") if "estimator" in nc.ncattrs() else "",
        "constants": curve_constants(nc, i),
        "rheology": rheology_of(nc.getncattr("fit_settings") if "fit_settings" in nc.ncattrs() else "{}"),
        "source": str(path),
    }
