"""The wall law of one curve for continuum solvers, :class:`WallLaw`: V'(T'), its inverse T'(V') and theta'(V').

Read back from the pipeline's ``wall_law.nc`` (:mod:`stickslip.analysis.wall_law.product`
writes it); how it interpolates the simulated curve and extrapolates it by the
exact limits is in the guide (``docs/guide/wall-law.md``).
"""

from __future__ import annotations

import math
import numbers
from typing import TYPE_CHECKING, Any

import numpy as np

from ...storage import none_for_nan
from .arguments import checked_array, real_array, shaped_like
from .files import check_product, choose_curve, curve_metadata, sound_file
from .pchip import HermiteInterpolant, monotone_hermite

# Only numpy (and netCDF4 in from_file) on the path of a solver that reads a
# wall law: the modules that build the product (xarray, pandas, scipy, and
# numba through the simulation) load in the functions that build it.
if TYPE_CHECKING:
    import os

    from numpy.typing import ArrayLike

__all__ = ["REGIONS", "REGION_CODES", "WallLaw"]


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


def _check_curve(T, V, theta, coulomb_T, coulomb_constant, where: str) -> np.ndarray:
    """The simulated curve checked for what the law needs; where <V'> > 0 (bool, the shape of T)."""
    if not (T.ndim == 1 and T.shape == V.shape == theta.shape and T.size >= 2):
        raise ValueError(
            f"{where}: T, velocity and temperature must be 1-D of one length >= 2 "
            f"(shapes {T.shape}, {V.shape}, {theta.shape})"
        )
    for name, x in (("T", T), ("velocity", V), ("temperature", theta)):
        if not np.all(np.isfinite(x)) or np.any(x < 0):
            raise ValueError(f"{where}: {name} = {x.tolist()}: must be finite and >= 0")
    if not (math.isfinite(coulomb_T) and coulomb_T > 0 and math.isfinite(coulomb_constant) and coulomb_constant > 0):
        raise ValueError(f"{where}: coulomb_T = {coulomb_T!r}, coulomb_constant = {coulomb_constant!r}: must be > 0")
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

    return positive


def _below_first(T, V, yield_T, velocity_exponent, where: str):
    """The rule below the first simulated T' (``mode``), the yield as a float or None, and the nodes of V'(T')."""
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
        mode = "no_slip"
        T_nodes = np.concatenate(([0.0, yield_T] if yield_T > 0 else [0.0], T[~below]))
        V_nodes = np.concatenate((np.zeros(T_nodes.size - (~below).sum()), V[~below]))
    elif velocity_exponent is not None and T[0] > 0:
        mode = "small_force_power"
        T_nodes, V_nodes = T, V
    else:
        mode = "interpolated_below_data"
        T_nodes = T if T[0] == 0 else np.concatenate(([0.0], T))
        V_nodes = V if T[0] == 0 else np.concatenate(([0.0], V))
    return mode, yield_T, T_nodes, V_nodes


class WallLaw:
    """The effective wall law of one curve: V'(T'), its inverse T'(V'), and theta'(V').

    Build it with :meth:`from_file` (a ``wall_law.nc`` product) or
    :meth:`from_curve` (arrays); the guide's page on the wall law
    (:doc:`/guide/wall-law`) says how it interpolates and extrapolates.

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
        positive = _check_curve(T, V, theta, coulomb_T, coulomb_constant, where)

        self.curve = curve
        self.metadata = dict(metadata or {})
        self.coulomb_T = float(coulomb_T)
        self.coulomb_constant = float(coulomb_constant)
        #: Upper end (excluded) of the T' the law accepts: T'_C, and never beyond 1.
        self.T_max = min(1.0, self.coulomb_T)
        self.nodes = {"T": T.copy(), "velocity": V.copy(), "temperature": theta.copy()}

        self.mode, self.yield_T, T_nodes, V_nodes = _below_first(T, V, yield_T, velocity_exponent, where)
        self.velocity_exponent = None if velocity_exponent is None else float(velocity_exponent)
        self.beta_exponent = None if beta_exponent is None else float(beta_exponent)
        if self.mode == "small_force_power" and self.beta_exponent is None:
            raise ValueError(f"{where}: velocity_exponent given without beta_exponent")
        self._T_nodes, self._V_nodes = T_nodes, V_nodes
        self._velocity = self._velocity_interpolant(T, V)
        self._temperature = self._temperature_interpolant(V, theta, positive, where)

        # Beyond the last simulated T': the exact asymptotes plus a constant fixed by continuity
        self._T_last, self._V_last, self._theta_last = float(T[-1]), float(V[-1]), float(theta[-1])
        self._offset_V = self._V_last - self.coulomb_constant / (self.coulomb_T - self._T_last)
        self._offset_theta = (self._theta_last - self._V_last**2) / self._V_last
        first = np.flatnonzero(positive)[0]
        self._V_first_pos, self._theta_first_pos = float(V[first]), float(theta[first])

    def _velocity_interpolant(self, T: np.ndarray, V: np.ndarray) -> HermiteInterpolant:
        """V'(T') through the nodes, with the slopes of the small-force power and of the Coulomb asymptote at its ends (a C1 law)."""
        power = self.mode == "small_force_power"
        return monotone_hermite(
            self._T_nodes,
            self._V_nodes,
            slope_first=self.velocity_exponent * V[0] / T[0] if power else None,
            slope_last=self.coulomb_constant / (self.coulomb_T - T[-1]) ** 2,
        )

    def _temperature_interpolant(
        self, V: np.ndarray, theta: np.ndarray, positive: np.ndarray, where: str
    ) -> HermiteInterpolant:
        """theta'(V') on the sliding points, from (0, 0) unless the small-force power applies below them.

        The slopes at its ends: d theta'/dV' of the small-force power and of theta' = V'^2 + d V'.
        """
        V_pos, theta_pos = V[positive], theta[positive]
        if np.any(np.diff(V_pos) <= 0):
            raise ValueError(f"{where}: <V'> = {V_pos.tolist()} is not strictly increasing where it is > 0")
        power = self.mode == "small_force_power"
        if not power:
            V_pos, theta_pos = np.concatenate(([0.0], V_pos)), np.concatenate(([0.0], theta_pos))
        return monotone_hermite(
            V_pos,
            theta_pos,
            slope_first=self.beta_exponent * theta_pos[0] / V_pos[0] if power else None,
            slope_last=V[-1] + theta[-1] / V[-1],
        )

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
        path = sound_file(path)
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
                check_product(nc, path)
                labels = [str(c) for c in nc["curve"][:]]
                i = labels.index(choose_curve(curve, labels, nc, path))
                return cls(
                    np.array(nc["T"][:], dtype=float),
                    np.array(nc["velocity"][i], dtype=float),
                    np.array(nc["temperature"][i], dtype=float),
                    coulomb_T=float(nc["coulomb_T"][i]),
                    coulomb_constant=float(nc["coulomb_constant"][i]),
                    yield_T=none_for_nan(float(nc["yield_T"][i])),
                    velocity_exponent=none_for_nan(float(nc["small_force_velocity_exponent"][i])),
                    beta_exponent=none_for_nan(float(nc["small_force_beta"][i])),
                    curve=labels[i],
                    metadata=curve_metadata(nc, i, path),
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
        T = checked_array(T, "T", "region", high=self.T_max, high_text=self._high_text())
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
        tau_w = checked_array(shear_stress, "shear_stress", "wall_slip", high=None)
        sigma = real_array(normal_stress, "normal_stress", "wall_slip")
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
        T = checked_array(T, "T", "slip_velocity", high=self.T_max, high_text=self._high_text())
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
        return shaped_like(given, V, "slip_velocity", "mean slip velocity V'(T')")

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
        V = checked_array(V, "V", "tangential_force", high=None)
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
        return shaped_like(given, T, "tangential_force", "rescaled tangential force T'(V')")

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
        V = checked_array(V, "V", "temperature", high=None)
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
        return shaped_like(given, theta, "wall_temperature", "wall granular temperature theta'(V')")

    def __repr__(self) -> str:
        return (
            f"WallLaw(curve={self.curve!r}, {self.nodes['T'].size} simulated T' in "
            f"[{self.nodes['T'][0]:g}, {self.nodes['T'][-1]:g}], below: {self.mode}, T'_C = {self.coulomb_T:g})"
        )
