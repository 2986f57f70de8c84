"""The wall law of a run, exported for continuum solvers.

It is one object, :class:`WallLaw`, with the monotone Hermite interpolant
and the argument checks that only it uses: the interpolant's end slopes and
exact inverse and the checks of a solver's values together make the law's
contract (continuous slopes, T'(V') the inverse of V'(T'), a clear error
for a value out of range), so they stay beside the class.

A continuum solver needs the effective boundary condition as functions it
can call on every wall face: the slip velocity for a given wall shear,
V'(T'), its inverse T'(V'), and the wall granular temperature theta'(V').
:func:`stickslip.analysis.wall_law.product.wall_law_dataset` makes them, for every curve of a run, from the
run's ``dataset.nc`` and ``fits.nc``; :class:`WallLaw` (also
``stickslip.WallLaw``) reads them back as vectorised callables.

Why the simulated curve and not the fits
----------------------------------------
The callables interpolate the replica-pooled simulated means, not eq1 and
eq2. A fit is a summary with two constants; where it misses the data by
more than their standard errors (eq1's chi^2/dof on the paper's run is
recorded per curve in ``constant_chi2_dof``), a solver using it would be
wrong by more than the simulation's own error. Eq1 also has the wrong
T' -> 1 limit: V'(1 - T') -> alpha c1 instead of the exact mu tau sigma^2/2
(:func:`stickslip.model.laws.eq1_limit_report`). The fitted constants are stored
beside the curve, with their intervals, and eq1 and eq2 evaluated at the
simulated points (``velocity_eq1``, ``temperature_eq2``), so that the gap is
visible in the file itself.

Interpolation
-------------
Between the first and the last simulated T' the law is the monotone cubic
Hermite interpolant (PCHIP: the slopes and cubics of
:class:`scipy.interpolate.PchipInterpolator`, computed here in numpy) of
the pooled <V'> against T', and of theta' against <V'>. PCHIP passes through
every point, keeps the data's monotonicity, and adds no extremum. At its two
ends, where an exact limit takes over, its slope is that limit's (clipped to
what keeps the cubic monotone, Fritsch & Carlson 1980), so that the law is
continuously differentiable there, as a solver's Newton iteration likes,
unless that limit's slope exceeds 3 times the end segment's secant: then it is
clipped and the slope jumps at that junction (:attr:`WallLaw.slope_jumps`
lists where: at most the first and the last simulated T', and the same ends
of theta'(V')); everywhere else the law is C1. <V'> is
monotone in T' in every replica exactly (all T' of a replica see the same
forces, and a larger T' - P'(t) never gives a smaller reflected velocity), so
the pooled means are too, and a curve that is not is refused.
The inverse T'(V') is the exact inverse of that interpolant (a safeguarded
Halley iteration on the monotone cubic, from the inverse's own cubic, to
the last bit of T'), not a second interpolant: the two
directions are one law, and ``slip_velocity(tangential_force(V))`` returns V
up to rounding.

Outside the simulated T' the law follows the exact limits of the package:

* T' -> 1, the Coulomb limit (:func:`stickslip.model.laws.coulomb_limit`):
  <V'>(1 - T') -> mu tau sigma^2/2. Beyond the last simulated T'_N,
  V' = mu tau sigma^2/2/(1 - T') + b, with b fixed by continuity at T'_N: the
  exact asymptote and a constant, monotone by construction
  (dV'/dT' = mu tau sigma^2/2/(1 - T')^2 > 0). theta' -> V'^2 there (V' is a
  reflected random walk with an exponential stationary law,
  :mod:`stickslip.analysis.checks.limits`), so beyond V'_N, theta' = V'^2 + d V', d fixed by
  continuity at V'_N (monotone: dtheta'/dV' >= V'_N + theta'_N/V'_N > 0).
* Below the first simulated T'_1, by the curve's small-force behaviour
  (:func:`stickslip.model.asymptotics.small_force_exponent`):

  - a cut-off gives a yield T'_Y > 0 (:func:`stickslip.model.asymptotics.predicted_yield`:
    the lower end of the support with P fluctuating, 1 over its upper end
    with T fluctuating): no slip, V' = 0 exactly for T' <= T'_Y, then PCHIP
    from (T'_Y, 0) through the data (region ``no_slip``, then
    ``interpolated_below_data`` up to T'_1);
  - a small-force exponent k is known: the predicted leading power
    V' ~ T'^n_V (:func:`stickslip.model.asymptotics.predicted_exponents`) through the
    first simulated point, V' = V'_1 (T'/T'_1)^n_V, and
    theta' = theta'_1 (V'/V'_1)^(n_theta/n_V) (region ``small_force_power``);
  - neither (T fluctuating with no upper cut-off, where small T' is an
    upper-tail effect and the package has no law): PCHIP from the exact
    V'(0) = 0, theta'(0) = 0 through the data (region
    ``interpolated_below_data``); it stays between 0 and V'_1.

The Coulomb T' is 1 for unit-mean forces. For the paper's "as written"
normalisation (mean m of P' not 1) it is m with P fluctuating and 1/m with T
fluctuating, and the limit constant follows from the same law at T'/m and
mu m (:mod:`stickslip.forces.distributions`); the callables then refuse T' from there on.

Standard errors on the dense grid are the replica jackknife of the whole
construction (the law rebuilt without each replica in turn) at fixed T'. At
the simulated T' the jackknife standard error of <V'> equals the dataset's
``velocity_mean_se`` exactly (the mean is linear); that of theta' differs
from ``temperature_se``, which is the spread of the per-replica variances.
They are statistical errors only; the interpolation error between points and
the error of the extrapolation rules are not in them.

Everything is in the paper's reduced units: T' = T/(mu <P>),
V' = V sqrt(m/(<P> d)), theta' = theta m/(<P> d).
"""

from __future__ import annotations

import json
import math
import numbers
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ...storage import none_for_nan

# Only numpy (and netCDF4 in from_file) on the path of a solver that reads a
# wall law: the modules that build the product (xarray, pandas, scipy, and
# numba through the simulation) load in the functions that build it.
if TYPE_CHECKING:
    import os

    from numpy.typing import ArrayLike

__all__ = ["REGIONS", "REGION_CODES", "WallLaw", "curves_in"]


#: What the law does at a T', by code (the ``region`` flag of the product, a word in the CSV).
REGIONS = {
    0: ("no_slip", "V' = 0 exactly: T' at or below the yield T'_Y of a cut-off (no node can start a slide)"),
    1: ("small_force_power", "below the first simulated T': the predicted small-force power V' ~ T'^n_V through it"),
    2: (
        "interpolated_below_data",
        "below the first simulated T': PCHIP from the exact V' = 0 (at T' = 0 or the yield T'_Y)",
    ),
    3: ("simulated", "PCHIP of the replica-pooled simulated <V'> between the first and last simulated T'"),
    4: ("coulomb_asymptote", "beyond the last simulated T': V' = mu tau sigma^2/2/(T'_C - T') + b, continuous"),
    5: ("no_steady_state", "T' at or beyond the Coulomb limit T'_C: no steady state, no value"),
}
#: Region name -> its code in :data:`REGIONS`.
REGION_CODES = {name: code for code, (name, _) in REGIONS.items()}


#: Most passes of the inverse of :meth:`WallLaw.tangential_force`: Newton
#: converges in a handful, and a bisection step (where Newton would leave the
#: bracket) halves it, so 2^-100 of a segment of width <= 1 bounds the worst case.
_MAX_NEWTON = 100


def _pchip_slopes(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The node slopes of PCHIP (Fritsch & Butland; scipy's PchipInterpolator, whose formulas these are).

    Interior: the weighted harmonic mean of the two secants, 0 where they
    differ in sign or one is 0. Ends: the one-sided three-point estimate,
    kept between 0 and 3 times the end secant (Moler, Numerical Computing
    with MATLAB, 3.6).
    """
    h = np.diff(x)
    m = np.diff(y) / h
    if x.size == 2:
        return np.array([m[0], m[0]])
    d = np.zeros_like(y)
    flat = (np.sign(m[1:]) != np.sign(m[:-1])) | (m[1:] == 0) | (m[:-1] == 0)
    w1 = 2 * h[1:] + h[:-1]
    w2 = h[1:] + 2 * h[:-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        mean = (w1 / m[:-1] + w2 / m[1:]) / (w1 + w2)
    d[1:-1] = np.where(flat, 0.0, 1.0 / np.where(flat, 1.0, mean))

    def edge(h0, h1, m0, m1):
        e = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
        if np.sign(e) != np.sign(m0):
            return 0.0
        if np.sign(m0) != np.sign(m1) and abs(e) > 3.0 * abs(m0):
            return 3.0 * m0
        return e

    d[0] = edge(h[0], h[1], m[0], m[1])
    d[-1] = edge(h[-1], h[-2], m[-1], m[-2])
    return d


class _Hermite:
    """A cubic Hermite interpolant in numpy: value, slope and exact inverse on [x_0, x_n].

    Coefficients per segment as scipy's CubicHermiteSpline makes them, so that
    it gives the numbers the scipy construction gave.
    """

    def __init__(self, x: np.ndarray, y: np.ndarray, slopes: np.ndarray):
        self.x, self.y, self.slopes = x, y, slopes
        h = np.diff(x)
        secant = np.diff(y) / h
        t = (slopes[:-1] + slopes[1:] - 2 * secant) / h
        self._c = (y[:-1], slopes[:-1], (secant - slopes[:-1]) / h - t, t / h)  # powers 0..3 of x - x_k

    def _segment(self, x: np.ndarray) -> np.ndarray:
        return np.clip(np.searchsorted(self.x, x, side="right") - 1, 0, self.x.size - 2)

    def _poly(self, k, u):
        c0, c1, c2, c3 = (c[k] for c in self._c)
        return c0 + c1 * u + c2 * (u * u) + c3 * (u * u * u)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        k = self._segment(x)
        return self._poly(k, x - self.x[k])

    def slope(self, x: np.ndarray) -> np.ndarray:
        k = self._segment(x)
        u = x - self.x[k]
        _, c1, c2, c3 = (c[k] for c in self._c)
        return c1 + u * (2 * c2 + 3 * c3 * u)

    def inverse(self, y: np.ndarray) -> np.ndarray:
        """sup{x: p(x) <= y} for a non-decreasing interpolant p and y in [y_0, y_n].

        Safeguarded Newton within each y's segment: from the secant's guess,
        a Newton step where it stays inside the bracket, else bisection, to
        the last bit of x. Vectorised over ``y``: a few passes over the
        values that have not converged.
        """
        xn, yn = self.x, self.y
        # side="right": at y equal to a run of equal nodes (no-slip zeros) the last of them, the supremum
        k = np.clip(np.searchsorted(yn, y, side="right") - 1, 0, xn.size - 2)
        x0, width, rise = xn[k], xn[k + 1] - xn[k], yn[k + 1] - yn[k]
        c0, c1, c2, c3 = (c[k] for c in self._c)
        target = y - c0
        # First guess: the inverse's own cubic Hermite on the segment (values 0 and the width, slopes
        # 1/p' at its ends, kept monotone), within O(width^4) of the root: Newton needs a few steps only.
        d0, d1 = self.slopes[k], self.slopes[k + 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(rise > 0, np.clip(target / rise, 0.0, 1.0), 0.0)
            m0 = np.minimum(rise / d0, 3 * width)  # dx/dt at the ends, d = 0 giving inf, then 3 widths
            m1 = np.minimum(rise / d1, 3 * width)
        t2 = t * t
        u = np.clip(width * (3 * t2 - 2 * t2 * t) + m0 * (t2 * t - 2 * t2 + t) + m1 * (t2 * t - t2), 0.0, width)
        u = np.where(rise > 0, u, 0.0)
        out = x0 + u
        # Only the values of a rising segment move; each pass keeps those not yet converged.
        active = np.flatnonzero(rise > 0)
        lo, hi = np.zeros(active.size), width[active]
        u, target, x0 = u[active], target[active], x0[active]
        c1, c2, c3 = c1[active], c2[active], c3[active]
        for _ in range(_MAX_NEWTON):
            if active.size == 0:
                break
            residual = u * (c1 + u * (c2 + u * c3)) - target
            below = residual <= 0
            lo = np.where(below, u, lo)
            hi = np.where(below, hi, u)
            slope = c1 + u * (2 * c2 + 3 * c3 * u)
            with np.errstate(divide="ignore", invalid="ignore"):
                # Halley's step (cubic convergence; the cubic's second derivative is at hand)
                step = u - 2 * residual * slope / (2 * slope * slope - residual * (2 * c2 + 6 * c3 * u))
            # Converged: a step within the spacing of doubles at x (rounding, which may point
            # out of the bracket: no bisection then), or an exact hit, or a bracket that narrow.
            tolerance = 2 * np.spacing(np.abs(x0) + np.abs(u))
            close = (np.abs(step - u) <= tolerance) | (residual == 0)
            inside = (step > lo) & (step < hi)  # False for NaN
            new = np.where(close, u, np.where(inside, step, 0.5 * (lo + hi)))
            done = close | (hi - lo <= tolerance)
            out[active[done]] = x0[done] + new[done]
            keep = ~done
            active, u, lo, hi, target, x0 = active[keep], new[keep], lo[keep], hi[keep], target[keep], x0[keep]
            c1, c2, c3 = c1[keep], c2[keep], c3[keep]
        return np.where(y >= yn[-1], xn[-1], out)


def _monotone_hermite(x, y, *, slope_first=None, slope_last=None) -> _Hermite:
    """PCHIP through (x, y), with the slopes at the ends replaced by those of the laws that continue it.

    Fritsch & Carlson (1980): a cubic Hermite segment with secant s > 0 is
    monotone when both end slopes lie in [0, 3 s]; PCHIP's own slopes do, and
    a replaced slope is clipped to that range. With the continuing law's
    slope the whole law is continuously differentiable at the junction
    unless clipped (:attr:`WallLaw.slope_jumps` lists where it is); PCHIP's
    one-sided end formula does not give it (it often sets the slope to 0
    there, a flat spot where the inverse is ill-conditioned).
    """
    slopes = _pchip_slopes(x, y)
    for end, slope, secant in (
        (0, slope_first, (y[1] - y[0]) / (x[1] - x[0])),
        (-1, slope_last, (y[-1] - y[-2]) / (x[-1] - x[-2])),
    ):
        if slope is not None and secant > 0:
            slopes[end] = min(max(float(slope), 0.0), 3.0 * secant)
    return _Hermite(x, y, slopes)


def _real_array(values, name: str, method: str) -> np.ndarray:
    """``values`` as a float array of its shape, or TypeError for what is not real numbers.

    The contract of the callables of :class:`WallLaw`: real numbers in (a
    Python or numpy number, a nested sequence of them, an array of integer
    or floating dtype, an ``xarray.DataArray`` or ``pandas.Series`` of
    them), the same shape out. Refused with TypeError: None, strings and
    bytes (``"0.5"`` is not read as 0.5), booleans, complex numbers, other
    objects, and masked arrays (the law has no value for a masked element,
    and ignoring the mask would compute one: pass ``.filled(...)`` or
    ``.compressed()``).
    """
    if isinstance(values, np.ma.MaskedArray):
        raise TypeError(
            f"{method}: {name} is a masked array; the law has no value for a masked element: "
            "pass values.filled(...) or values.compressed()"
        )
    if values is None or isinstance(values, (str, bytes, bool, np.bool_)):
        raise TypeError(f"{method}: {name} = {values!r}: must be real numbers, got {type(values).__name__}")
    x = np.asarray(values)
    if x.dtype.kind == "O":  # a sequence holding something other than numbers (None, a string, ...)
        flat = x.ravel()
        bad = [v for v in flat if isinstance(v, bool) or not isinstance(v, numbers.Real)]
        if bad:
            i = next(j for j, v in enumerate(flat) if v is bad[0])
            raise TypeError(
                f"{method}: {name} = {bad[0]!r} (element {i} of {flat.size}): must be a real number, "
                f"got {type(bad[0]).__name__}"
            )
        x = x.astype(float)
    if x.dtype.kind not in "iuf":
        kind = {"b": "booleans", "c": "complex numbers", "U": "strings", "S": "bytes", "M": "dates", "m": "durations"}
        raise TypeError(
            f"{method}: {name} holds {kind.get(x.dtype.kind, x.dtype.name)} ({x.dtype}): must be real numbers"
        )
    return x.astype(float, copy=False)


def _checked(values, name: str, method: str, *, high: float | None, high_text: str = "") -> np.ndarray:
    """``values`` as a float array (:func:`_real_array`), refusing NaN, negative values and values at or above ``high``."""
    x = _real_array(values, name, method)
    flat = x.ravel()

    def first(bad):
        i = int(np.flatnonzero(bad.ravel())[0])
        return i, float(flat[i])

    bad = np.isnan(x)
    if bad.any():
        i, _ = first(bad)
        raise ValueError(f"{method}: {name} = nan (element {i} of {x.size}): not a number")
    bad = x < 0
    if bad.any():
        i, value = first(bad)
        hint = {
            "slip_velocity": "the law is odd: a reversed shear -T' slips at -V'(T')",
            "region": "the law is odd: a reversed shear -T' slips at -V'(T')",
            "tangential_force": "the law is odd: a reversed slip -V' needs -T'(V')",
            "temperature": "theta' depends on the slip's magnitude only: use theta'(|V'|)",
            "wall_slip": "give the shear stress's magnitude: the law is odd, a reversed shear slips the other way",
        }[method]
        raise ValueError(f"{method}: {name} = {value!r} (element {i} of {x.size}) is negative: {hint}")
    if high is None:
        bad = ~np.isfinite(x)
        if bad.any():
            i, value = first(bad)
            raise ValueError(f"{method}: {name} = {value!r} (element {i} of {x.size}): {name}' must be finite")
    else:
        bad = x >= high
        if bad.any():
            i, value = first(bad)
            raise ValueError(
                f"{method}: {name} = {value!r} (element {i} of {x.size}) is outside [0, {high:g}){high_text}"
            )
    return x


def _like(values, result: np.ndarray, name: str, long_name: str):
    """``result`` in the form of the input ``values``: a DataArray keeps its dims and coordinates, a Series its index.

    (A DataFrame keeps its index and columns.)

    Neither xarray nor pandas is imported here: an input of theirs means they
    are loaded already. Anything else gives a numpy array of the input's
    shape, or a numpy float (a Python float) for a scalar.
    """
    module = type(values).__module__.split(".")[0]
    if module == "xarray" and hasattr(values, "coords"):
        out = values.copy(data=result)
        out.name = name
        out.attrs = {"long_name": long_name, "units": "1"}
        return out
    if module == "pandas" and hasattr(values, "columns"):  # a DataFrame: its index and columns
        return type(values)(result, index=values.index, columns=values.columns)
    if module == "pandas" and hasattr(values, "index"):
        return type(values)(result, index=values.index, name=name)
    return result[()] if result.ndim == 0 else result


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


def _damage_before_opening(path: Path) -> str | None:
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


def _rheology(fit_settings: str) -> dict:
    """mu_s, mu_2 and I0 of the mu(I) a wall_law.nc's Navier constants were read under: its fits' ``fit`` settings."""
    from ...model import laws

    fit = json.loads(fit_settings or "{}")
    defaults = {"mu_s": laws.JOP_MU_S, "mu_2": laws.JOP_MU_2, "I0": laws.JOP_I0}
    return {key: default if fit.get(key) is None else float(fit[key]) for key, default in defaults.items()}


def _sound_file(path) -> Path:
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
    problem = _damage_before_opening(path)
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

    with netCDF4.Dataset(_sound_file(path)) as nc:
        return [str(label) for label in nc["curve"][:]]


def _choose_curve(curve, labels: list[str], nc, path) -> str:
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


class WallLaw:
    """The effective wall law of one curve: V'(T'), its inverse T'(V'), and theta'(V').

    Build it with :meth:`from_file` (a ``wall_law.nc`` product) or
    :meth:`from_curve` (arrays); the module docstring says how it
    interpolates and extrapolates.

    The callables' contract: real numbers in, the same shape out. A Python
    or numpy number gives a numpy float (a Python float); a sequence or an
    array of integer or floating dtype an array of its shape; an
    ``xarray.DataArray`` a DataArray with its dims and coordinates (named
    after the output, units "1"); a ``pandas.Series`` a Series with its
    index. TypeError for what is not real numbers: None, strings and bytes,
    booleans, complex numbers, other objects, masked arrays. ValueError,
    naming the method, the argument, the value and its position: NaN,
    negative values, T' at or beyond the Coulomb limit, infinite V'.

    Parameters
    ----------
    T, velocity, temperature : array_like, shape (n,)
        Simulated T' (strictly increasing, in [0, T'_C)), the pooled <V'>
        (non-decreasing, >= 0) and theta' (>= 0) there; at least two
        points with <V'> > 0.
    coulomb_T : float
        The Coulomb T'_C (1 for unit-mean forces): V' -> infinity there.
    coulomb_constant : float
        The exact limit of <V'>(T'_C - T') as T' -> T'_C (mu tau sigma^2/2
        for unit-mean forces), > 0.
    yield_T : float or None
        The T'_Y at and below which V' = 0 exactly (None: no yield).
    velocity_exponent, beta_exponent : float or None
        The predicted small-force powers n_V (<V'> ~ T'^n_V) and n_theta/n_V
        (theta' ~ V'^(n_theta/n_V)) used below the first simulated T'
        (None: no such law). Ignored when ``yield_T`` is given.
    curve : str
        Label of the curve.
    metadata : dict, optional
        Anything else to keep (mu, the distribution, the fitted constants),
        available as :attr:`metadata`.

    Attributes
    ----------
    mode : {"no_slip", "small_force_power", "interpolated_below_data"}
        The rule below the first simulated T' (:data:`REGIONS`).
    T_max : float
        The T' the callables accept end before it: min(1, T'_C).
    nodes : dict of ndarray
        The simulated ``T``, ``velocity`` and ``temperature`` the law passes through.
    """

    def __init__(
        self,
        T: ArrayLike,
        velocity: ArrayLike,
        temperature: ArrayLike,
        *,
        coulomb_T: float,
        coulomb_constant: float,
        yield_T: float | None = None,
        velocity_exponent: float | None = None,
        beta_exponent: float | None = None,
        curve: str = "",
        metadata: dict | None = None,
    ) -> None:
        T = np.asarray(T, dtype=float)
        V = np.asarray(velocity, dtype=float)
        theta = np.asarray(temperature, dtype=float)
        where = f"wall law of curve {curve!r}"
        if not (T.ndim == 1 and T.shape == V.shape == theta.shape and T.size >= 2):
            raise ValueError(
                f"{where}: T, velocity and temperature must be 1-D of one length >= 2 "
                f"(shapes {T.shape}, {V.shape}, {theta.shape})"
            )
        for name, x in (("T", T), ("velocity", V), ("temperature", theta)):
            if not np.all(np.isfinite(x)) or np.any(x < 0):
                raise ValueError(f"{where}: {name} = {x.tolist()}: must be finite and >= 0")
        if not (
            math.isfinite(coulomb_T) and coulomb_T > 0 and math.isfinite(coulomb_constant) and coulomb_constant > 0
        ):
            raise ValueError(
                f"{where}: coulomb_T = {coulomb_T!r}, coulomb_constant = {coulomb_constant!r}: must be > 0"
            )
        if np.any(np.diff(T) <= 0):
            raise ValueError(f"{where}: T = {T.tolist()} must be strictly increasing")
        if T[-1] >= coulomb_T:
            raise ValueError(
                f"{where}: simulated T' = {float(T[-1])!r} is at or beyond the Coulomb limit "
                f"T'_C = {coulomb_T!r}, where there is no steady state"
            )
        drops = np.flatnonzero(np.diff(V) < 0)
        if drops.size:
            i = drops[0]
            raise ValueError(
                f"{where}: <V'> decreases from {float(V[i])!r} at T' = {float(T[i])!r} to {float(V[i + 1])!r} at "
                f"T' = {float(T[i + 1])!r}; the law is monotone, so this curve has no monotone interpolant "
                "(time and node averages are monotone in every replica; the sliding estimator need not be)"
            )
        positive = V > 0
        if positive.sum() < 2:
            raise ValueError(
                f"{where}: <V'> > 0 at {int(positive.sum())} simulated T' ({T.tolist()}); "
                "the law needs sliding at two of them at least"
            )
        if np.any(theta[~positive] != 0):
            raise ValueError(f"{where}: theta' = {theta.tolist()} is not 0 where <V'> = 0")

        self.curve = curve
        self.metadata = dict(metadata or {})
        self.coulomb_T = float(coulomb_T)
        self.coulomb_constant = float(coulomb_constant)
        #: Upper end (excluded) of the T' the law accepts: T'_C, and never beyond 1.
        self.T_max = min(1.0, self.coulomb_T)
        self.nodes = {"T": T.copy(), "velocity": V.copy(), "temperature": theta.copy()}

        # Below the first simulated T'
        if yield_T is not None:
            yield_T = float(yield_T)
            below = T <= yield_T
            if np.any(V[below] != 0):
                raise ValueError(
                    f"{where}: <V'> = {V[below].tolist()} at T' = {T[below].tolist()} <= the yield "
                    f"T'_Y = {yield_T!r}, where it is exactly 0"
                )
            if yield_T >= T[-1]:
                raise ValueError(f"{where}: the yield T'_Y = {yield_T!r} is not below the last simulated T'")
            self.mode = "no_slip"
            T_nodes = np.concatenate(([0.0, yield_T] if yield_T > 0 else [0.0], T[~below]))
            V_nodes = np.concatenate((np.zeros(T_nodes.size - (~below).sum()), V[~below]))
        elif velocity_exponent is not None and T[0] > 0:
            self.mode = "small_force_power"
            T_nodes, V_nodes = T, V
        else:
            self.mode = "interpolated_below_data"
            T_nodes = T if T[0] == 0 else np.concatenate(([0.0], T))
            V_nodes = V if T[0] == 0 else np.concatenate(([0.0], V))
        self.yield_T = yield_T
        self.velocity_exponent = None if velocity_exponent is None else float(velocity_exponent)
        self.beta_exponent = None if beta_exponent is None else float(beta_exponent)
        if self.mode == "small_force_power" and self.beta_exponent is None:
            raise ValueError(f"{where}: velocity_exponent given without beta_exponent")
        self._T_nodes, self._V_nodes = T_nodes, V_nodes
        # Slopes at the junctions: those of the small-force power and of the Coulomb asymptote (C1 law)
        power = self.mode == "small_force_power"
        self._velocity = _monotone_hermite(
            T_nodes,
            V_nodes,
            slope_first=self.velocity_exponent * V[0] / T[0] if power else None,
            slope_last=self.coulomb_constant / (self.coulomb_T - T[-1]) ** 2,
        )

        # theta'(V') on the sliding points; from (0, 0) unless the small-force power applies below them
        V_pos, theta_pos = V[positive], theta[positive]
        if np.any(np.diff(V_pos) <= 0):
            raise ValueError(f"{where}: <V'> = {V_pos.tolist()} is not strictly increasing where it is > 0")
        if self.mode != "small_force_power":
            V_pos, theta_pos = np.concatenate(([0.0], V_pos)), np.concatenate(([0.0], theta_pos))
        # Slopes at the junctions: d theta'/dV' of the small-force power and of theta' = V'^2 + d V'
        self._temperature = _monotone_hermite(
            V_pos,
            theta_pos,
            slope_first=self.beta_exponent * theta_pos[0] / V_pos[0] if power else None,
            slope_last=V[-1] + theta[-1] / V[-1],
        )

        # Beyond the last simulated T': the exact asymptotes plus a constant fixed by continuity
        self._T_last, self._V_last, self._theta_last = float(T[-1]), float(V[-1]), float(theta[-1])
        self._offset_V = self._V_last - self.coulomb_constant / (self.coulomb_T - self._T_last)
        self._offset_theta = (self._theta_last - self._V_last**2) / self._V_last
        first = np.flatnonzero(positive)[0]
        self._V_first_pos, self._theta_first_pos = float(V[first]), float(theta[first])

    # ------------------------------------------------------------------
    @classmethod
    def from_file(cls, path: str | os.PathLike[str], curve: str | None = None) -> WallLaw:
        """The wall law of one curve of a ``wall_law.nc`` product.

        Parameters
        ----------
        path : str or pathlib.Path
            A ``results/<run>/wall_law.nc`` written by the pipeline (rule ``wall_law``).
        curve : str, optional
            Label of the curve (the product's ``curve`` coordinate); may be
            left out when the file holds a single curve.

        Returns
        -------
        WallLaw
            With :attr:`metadata` holding mu, tau, the fluctuating force, the
            integrator, the distribution (label, id, spec), the estimator, the
            ``rheology`` its Navier constants were read under ({mu_s, mu_2, I0}: the fits' ``fit``), and
            the fitted constants ({name: {estimate, ci_low, ci_high, convention}}).

        Raises
        ------
        FileNotFoundError
            No such file.
        ValueError
            Not a wall-law product, no such curve (the message lists the
            curves), or a damaged file (naming it): one that differs from the
            checksum written beside it (``wall_law.nc.sha256``) or, without
            one, that the NetCDF library fails to read in a child process.
            A damaged file is never opened in this process, where the
            library could fail on every later file or crash.
        """
        path = _sound_file(path)
        # netCDF4 directly, not xarray: xarray loads pandas, time and memory
        # a solver that only reads this file should not pay.
        import netCDF4

        try:
            nc = netCDF4.Dataset(path)
        except OSError as error:
            raise ValueError(f"wall law file {str(path)!r} cannot be read as NetCDF: {error}") from error
        try:
            with nc:
                nc.set_auto_mask(False)
                missing = [
                    n for n in ("velocity", "temperature", "coulomb_T", "coulomb_constant") if n not in nc.variables
                ]
                if missing or "curve" not in nc.dimensions or "curve" not in nc.variables:
                    raise ValueError(
                        f"wall law file {str(path)!r} is not a wall-law product (no {', '.join(missing) or 'curve'})"
                    )
                labels = [str(c) for c in nc["curve"][:]]
                i = labels.index(_choose_curve(curve, labels, nc, path))

                def text(name):
                    return str(nc[name][i])

                def number(name):
                    return float(nc[name][i])

                names = [str(n) for n in nc["constant"][:]]
                estimate, low, high = (nc[f"constant_{k}"][i] for k in ("estimate", "ci_low", "ci_high"))
                convention = nc["constant_convention"][i]
                constants = {
                    name: {
                        "estimate": float(estimate[j]),
                        "ci_low": float(low[j]),
                        "ci_high": float(high[j]),
                        "convention": str(convention[j]),
                    }
                    for j, name in enumerate(names)
                }
                metadata = {
                    "mu": number("mu"),
                    "tau": number("tau"),
                    "fluctuating": text("fluctuating"),
                    "integrator": text("integrator"),
                    "distribution": text("distribution"),
                    "distribution_id": text("distribution_id"),
                    "distribution_spec": json.loads(text("distribution_spec")),
                    "estimator": nc.getncattr("estimator") if "estimator" in nc.ncattrs() else "",
                    "constants": constants,
                    "rheology": _rheology(nc.getncattr("fit_settings") if "fit_settings" in nc.ncattrs() else "{}"),
                    "source": str(path),
                }
                return cls(
                    np.array(nc["T"][:], dtype=float),
                    np.array(nc["velocity"][i], dtype=float),
                    np.array(nc["temperature"][i], dtype=float),
                    coulomb_T=number("coulomb_T"),
                    coulomb_constant=number("coulomb_constant"),
                    yield_T=none_for_nan(number("yield_T")),
                    velocity_exponent=none_for_nan(number("small_force_velocity_exponent")),
                    beta_exponent=none_for_nan(number("small_force_beta")),
                    curve=labels[i],
                    metadata=metadata,
                )
        except (RuntimeError, AttributeError) as error:
            # The NetCDF library's own errors on a damaged file name no file.
            if isinstance(error, AttributeError) and not str(error).startswith("NetCDF:"):
                raise
            raise ValueError(
                f"wall law file {str(path)!r} cannot be read as NetCDF: {error} (the file is damaged or truncated)"
            ) from error

    @classmethod
    def from_curve(
        cls,
        T: ArrayLike,
        velocity: ArrayLike,
        temperature: ArrayLike,
        limits_: dict,
        *,
        curve: str = "",
        metadata: dict | None = None,
    ) -> WallLaw:
        """A wall law from arrays and the exact limits of :func:`stickslip.analysis.wall_law.product.exact_limits`."""
        return cls(
            T,
            velocity,
            temperature,
            coulomb_T=limits_["coulomb_T"],
            coulomb_constant=limits_["coulomb_constant"],
            yield_T=limits_["yield_T"],
            velocity_exponent=limits_["velocity_exponent"],
            beta_exponent=limits_["beta_exponent"],
            curve=curve,
            metadata=metadata,
        )

    # ------------------------------------------------------------------
    @property
    def slope_jumps(self) -> list[dict]:
        """Where the law is not continuously differentiable: the junctions whose two slopes differ.

        The law is C1 everywhere (PCHIP between its nodes, the continuing
        laws' slopes at its ends) except at a junction with an exact limit
        whose slope a monotone cubic cannot take: more than 3 times the
        secant of the end segment (Fritsch & Carlson's bound), where the
        cubic's end slope is clipped to that bound. That can happen at the
        last simulated T' (the Coulomb asymptote, steep near T'_C), at the
        first (the small-force power), and at the same two ends of
        theta'(V'). Each is a dict: ``function`` ("slip_velocity" or
        "temperature"), ``at`` (the T' or V' of the junction), ``left`` and
        ``right`` (the one-sided slopes there). An empty list: C1 everywhere.
        """
        junctions = []
        V_curve, theta_curve = self._velocity, self._temperature
        if self.mode == "small_force_power":
            assert self.velocity_exponent is not None and self.beta_exponent is not None  # the mode's two powers
            T1, V1 = float(self.nodes["T"][0]), float(self.nodes["velocity"][0])
            junctions.append(("slip_velocity", T1, self.velocity_exponent * V1 / T1, V_curve.slopes[0]))
            Vp, thp = self._V_first_pos, self._theta_first_pos
            junctions.append(("temperature", Vp, self.beta_exponent * thp / Vp, theta_curve.slopes[0]))
        slope = self.coulomb_constant / (self.coulomb_T - self._T_last) ** 2
        junctions.append(("slip_velocity", self._T_last, V_curve.slopes[-1], slope))
        junctions.append(
            ("temperature", self._V_last, theta_curve.slopes[-1], self._V_last + self._theta_last / self._V_last)
        )
        return [
            {"function": f, "at": float(at), "left": float(left), "right": float(right)}
            for f, at, left, right in junctions
            if not math.isclose(left, right, rel_tol=1e-12, abs_tol=0.0)
        ]

    @property
    def mu(self) -> float:
        """Friction coefficient of the curve (NaN when not known)."""
        return float(self.metadata.get("mu", math.nan))

    @property
    def constants(self) -> dict:
        """Fitted constants of the curve with their 95 % intervals (empty when not known)."""
        return self.metadata.get("constants", {})

    def region(self, T: ArrayLike) -> np.ndarray | str:
        """Which rule gives V' at each T': its name in :data:`REGIONS` (str array, the shape of ``T``).

        The names are ``no_slip``, ``small_force_power``,
        ``interpolated_below_data``, ``simulated`` and ``coulomb_asymptote``
        (``no_steady_state`` is refused, as by :meth:`slip_velocity`);
        :data:`REGION_CODES` maps them to the codes of the product's
        ``region`` flag. ``T`` is checked as in :meth:`slip_velocity`.
        """
        codes = self._region_codes(T)
        names = np.array([name for name, _ in REGIONS.values()])
        out = names[codes]
        return str(out) if np.ndim(out) == 0 else out

    def _region_codes(self, T) -> np.ndarray:
        T = _checked(T, "T", "region", high=self.T_max, high_text=self._high_text())
        T_first = float(self.nodes["T"][0])
        out = np.full(T.shape, REGION_CODES["simulated"], dtype=np.int8)
        out[T > self._T_last] = REGION_CODES["coulomb_asymptote"]
        below = T < T_first
        out[below] = REGION_CODES[
            "small_force_power" if self.mode == "small_force_power" else "interpolated_below_data"
        ]
        if self.yield_T is not None:
            out[T <= self.yield_T] = REGION_CODES["no_slip"]
        return out

    @property
    def tau(self) -> float:
        """Rearrangement time of the curve, in relaxation times (NaN when not known)."""
        return float(self.metadata.get("tau", math.nan))

    def at(self, mu: float | None = None, tau: float | None = None) -> WallLaw:
        """The same law at another friction coefficient and rearrangement time, by the exact scaling.

        Substituting s = t'/tau in dV'/dt' = alpha mu (T' - P'(t')) (alpha the
        stick indicator, P' piecewise linear between nodes every tau) gives
        V'(T'; mu, tau) = mu tau G(T') and theta'(T'; mu, tau) = (mu tau)^2 H(T')
        for every force distribution, as a replica's forces depend on neither
        mu nor tau. So the law at (mu, tau) is this one with V' times
        s = (mu tau)/(mu_0 tau_0) and theta' times s^2, at the same T': the
        nodes, the Coulomb constant (mu tau sigma^2/2) and, by the same
        factor, the interpolant and its limits. The yield T'_Y, the Coulomb
        T'_C and the small-force powers do not move.

        Parameters
        ----------
        mu : float, optional
            Particle-wall friction coefficient, > 0 (default: this law's).
        tau : float, optional
            Rearrangement time between force nodes, in relaxation times, > 0
            (default: this law's).

        Returns
        -------
        WallLaw
            A new law; its :attr:`metadata` holds the new mu and tau, and
            its fitted constants rescaled the same way (c1, slip_length and
            lambda_over_d as s, c2 as s^(2 - beta), K0 as tau; alpha, beta, T_yield and
            gamma unchanged), intervals included. ``slip_length_fixed_yield``
            is left out: its yield mu_s/mu moves with mu, so no scaling gives
            it (it is the simulated mu's, in this law).

        Raises
        ------
        ValueError
            A mu or tau that is not a finite number > 0, or a law whose mu or tau is not known.
        """
        values: dict[str, float] = {}
        for name, value, own in (("mu", mu, self.mu), ("tau", tau, self.tau)):
            if not math.isfinite(own):
                raise ValueError(f"at: this law's {name} is not known (metadata), so it cannot be rescaled")
            if value is None:
                value = own
            if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) or value <= 0:
                raise ValueError(f"at: {name} = {value!r}: must be a finite number > 0")
            values[name] = float(value)
        s = (values["mu"] / self.mu) * (values["tau"] / self.tau)
        beta = self.constants.get("beta", {}).get("estimate", math.nan)
        powers = {"c1": s, "slip_length": s, "lambda_over_d": s, "c2": s ** (2 - beta), "K0": values["tau"] / self.tau}
        constants = {
            name: {
                key: (value * powers.get(name, 1.0) if key != "convention" else value) for key, value in entry.items()
            }
            for name, entry in self.constants.items()
            if name != "slip_length_fixed_yield"
        }
        n = self.nodes
        return WallLaw(
            n["T"],
            n["velocity"] * s,
            n["temperature"] * s**2,
            coulomb_T=self.coulomb_T,
            coulomb_constant=self.coulomb_constant * s,
            yield_T=self.yield_T,
            velocity_exponent=self.velocity_exponent,
            beta_exponent=self.beta_exponent,
            curve=self.curve,
            metadata={**self.metadata, **values, "constants": constants, "rescaled_by": s},
        )

    def wall_slip(self, shear_stress, normal_stress, *, diameter: float, density: float, contact_area=None):
        """Slip velocity and wall granular temperature in SI units, from the wall's stresses.

        With the grain mass m = rho_s pi d^3/6 and the mean normal force on
        one wall particle <P> = sigma_n A: T' = tau_w/(mu sigma_n),
        V = V'(T') sqrt(<P> d/m) and theta = theta'(V') <P> d/m.

        Parameters
        ----------
        shear_stress : array_like
            Magnitude of the shear stress on the wall tau_w, Pa (>= 0).
        normal_stress : array_like
            Normal stress on the wall sigma_n, Pa (> 0); broadcast with ``shear_stress``.
        diameter : float
            Grain diameter d, m.
        density : float
            Density of the grains' material rho_s, kg/m^3.
        contact_area : float, optional
            Wall area per wall particle A, m^2 (default d^2).

        Returns
        -------
        velocity, temperature : ndarray
            The mean slip velocity V (m/s) and the wall temperature theta
            (m^2/s^2), the broadcast shape.

        Raises
        ------
        ValueError
            A grain property or stress that is not finite and > 0 (shear
            stress >= 0), naming it, or T' at or beyond the Coulomb limit
            (:meth:`slip_velocity`'s message).
        """
        for name, value in (("diameter", diameter), ("density", density), ("contact_area", contact_area)):
            if name == "contact_area" and value is None:
                continue
            if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) or value <= 0:
                raise ValueError(f"wall_slip: {name} = {value!r}: must be a finite number > 0")
        area = diameter**2 if contact_area is None else float(contact_area)
        tau_w = _checked(shear_stress, "shear_stress", "wall_slip", high=None)
        sigma = _real_array(normal_stress, "normal_stress", "wall_slip")
        if not np.all(np.isfinite(sigma) & (sigma > 0)):
            bad = sigma[~(np.isfinite(sigma) & (sigma > 0))].ravel()[0]
            raise ValueError(f"wall_slip: normal_stress = {float(bad)!r}: must be finite and > 0")
        tau_w, sigma = np.broadcast_arrays(tau_w, sigma)
        mass = density * math.pi * diameter**3 / 6
        unit = np.sqrt(sigma * area * diameter / mass)
        V = np.asarray(self.slip_velocity(tau_w / (self.mu * sigma)))
        theta = np.asarray(self.temperature(V))
        return V * unit, theta * unit**2

    def _high_text(self) -> str:
        if self.T_max == 1.0 and self.coulomb_T == 1.0:
            return ": T' >= 1 is at or beyond the Coulomb limit (no steady state)"
        return f": the Coulomb limit of this curve is T'_C = {self.coulomb_T:.6g} (no steady state beyond)"

    def slip_velocity(self, T: ArrayLike) -> Any:
        """Mean slip velocity V'(T') at rescaled tangential forces T' in [0, 1).

        Parameters
        ----------
        T : array_like
            T' = T/(mu <P>), in [0, T'_C) (T'_C = 1 for unit-mean forces).

        Returns
        -------
        ndarray or numpy.float64
            V' >= 0, non-decreasing in T'; the shape of ``T``.

        Raises
        ------
        ValueError
            Naming the argument, its value and its position: NaN, T' < 0 or T' >= T'_C.
        """
        given = T
        T = _checked(T, "T", "slip_velocity", high=self.T_max, high_text=self._high_text())
        V = np.empty(T.shape)
        beyond = T > self._T_last
        with np.errstate(divide="ignore"):
            V[beyond] = self.coulomb_constant / (self.coulomb_T - T[beyond]) + self._offset_V
        inside = ~beyond
        if self.mode == "small_force_power":
            T1, V1 = float(self.nodes["T"][0]), float(self.nodes["velocity"][0])
            small = T < T1
            V[small] = V1 * (T[small] / T1) ** self.velocity_exponent
            inside &= ~small
        V[inside] = self._velocity(T[inside])
        V[T == self._T_last] = self._V_last  # the last node exactly (PCHIP evaluates it at the end of a segment)
        # PCHIP is exact at the nodes up to a few ulps; a cubic Hermite between
        # non-negative, non-decreasing values stays >= 0, but rounding may not.
        np.maximum(V, 0.0, out=V)
        return _like(given, V, "slip_velocity", "mean slip velocity V'(T')")

    def tangential_force(self, V: ArrayLike) -> Any:
        """The inverse: rescaled tangential force T'(V') at mean slip velocities V' >= 0.

        Where the law has no slip (V' = 0 on [0, T'_Y] for a truncated
        distribution, or at simulated T' where no replica slid), V' = 0 holds
        for a whole interval of T'; the largest T' of it is returned (the
        force the wall holds before it slips).

        Parameters
        ----------
        V : array_like
            V' >= 0, finite.

        Returns
        -------
        ndarray or numpy.float64
            T' in [0, T'_C), the shape of ``V``; ``slip_velocity`` of it is ``V``
            up to rounding.

        Raises
        ------
        ValueError
            Naming the argument, its value and its position: NaN, V' < 0 or not finite.
        """
        given = V
        V = _checked(V, "V", "tangential_force", high=None)
        T = np.empty(V.shape)
        beyond = V > self._V_last
        T[beyond] = self.coulomb_T - self.coulomb_constant / (V[beyond] - self._offset_V)
        inside = ~beyond
        if self.mode == "small_force_power" and self.nodes["velocity"][0] > 0:
            assert self.velocity_exponent is not None  # the mode's power
            T1, V1 = float(self.nodes["T"][0]), float(self.nodes["velocity"][0])
            small = V < V1
            T[small] = T1 * (V[small] / V1) ** (1.0 / self.velocity_exponent)
            inside &= ~small
        T[inside] = self._velocity.inverse(V[inside])
        return _like(given, T, "tangential_force", "rescaled tangential force T'(V')")

    def temperature(self, V: ArrayLike) -> Any:
        """Wall granular temperature theta'(V') at mean slip velocities V' >= 0.

        Parameters
        ----------
        V : array_like
            V' >= 0, finite.

        Returns
        -------
        ndarray or numpy.float64
            theta' >= 0, the shape of ``V``; non-decreasing where the simulated
            theta' is.

        Raises
        ------
        ValueError
            Naming the argument, its value and its position: NaN, V' < 0 or not finite.
        """
        given = V
        V = _checked(V, "V", "temperature", high=None)
        theta = np.empty(V.shape)
        beyond = V > self._V_last
        theta[beyond] = V[beyond] ** 2 + self._offset_theta * V[beyond]
        inside = ~beyond
        if self.mode == "small_force_power":
            small = V < self._V_first_pos
            theta[small] = self._theta_first_pos * (V[small] / self._V_first_pos) ** self.beta_exponent
            inside &= ~small
        theta[inside] = self._temperature(V[inside])
        theta[V == self._V_last] = self._theta_last
        np.maximum(theta, 0.0, out=theta)
        return _like(given, theta, "wall_temperature", "wall granular temperature theta'(V')")

    def __repr__(self) -> str:
        return (
            f"WallLaw(curve={self.curve!r}, {self.nodes['T'].size} simulated T' in "
            f"[{self.nodes['T'][0]:g}, {self.nodes['T'][-1]:g}], below: {self.mode}, T'_C = {self.coulomb_T:g})"
        )
