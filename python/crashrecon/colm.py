"""Conservation of linear momentum (COLM): pre-impact speed windows of a two-vehicle impact.

Step 1 of the Virtual CRASH procedure (``source-studies.md`` A): from the masses, the
approach directions θ₁, θ₂ and the post-impact velocities (speed v′ₖ, direction φₖ) the
momentum balance gives the impact speeds, and the input tolerances give speed windows.

Equations (``docs/methods.md`` §3.1, ground frame, angles from +X counter-clockwise, external
impulses during the impact neglected)::

    P_X = m₁v₁′cosφ₁ + m₂v₂′cosφ₂,      P_Y = m₁v₁′sinφ₁ + m₂v₂′sinφ₂
    v₁ = (P_X sinθ₂ − P_Y cosθ₂) / (m₁ sin(θ₂ − θ₁))
    v₂ = (P_Y cosθ₁ − P_X sinθ₁) / (m₂ sin(θ₂ − θ₁))

Post-impact speeds come either from a straight slide to stop (§3.2)::

    v′ = sqrt(2 f g d),     f = μ n_b cos θ_g + sin θ_g

(d the slide distance, μ the road friction, n_b the braking efficiency — the share of the
available friction the wheels use —, θ_g the grade along the slide, positive uphill), or,
when only the rest evidence is known, from a post-impact simulation: each vehicle alone
starts at its impact pose with an unknown departure speed, course and yaw rate, which are
fitted so that it comes to rest at its measured rest pose (study A; PC-Crash's approach
"rather than empirically-derived spin-out coefficients"). The fit is least squares first
(as many residuals as unknowns; a few dozen simulations where it converges), and a global
CMA-ES search, a whole population per ``engine.batch`` call, only where that misses. A
rest heading does not count turns, so each
rotation hypothesis is fitted separately and the combinations of the two vehicles'
hypotheses are ranked by angular momentum about the impulse point (§3.1's consistency
check); :func:`impact_seed` turns a hypothesis into impulse-point, plane, ε and μ values
that reproduce its impulse with the Kudlich–Slibar model (a seed for the full fit).

Uncertainty (§3.3): inputs carry standard deviations (tolerances are read as one standard
deviation) and optionally correlations. First order: σ_v² = g Σ gᵀ with g the central
finite-difference gradient; Monte Carlo: the same function on samples drawn from the
multivariate normal (non-physical draws — mass ≤ 0, negative speed or slide distance,
drag factor ≤ 0 — are rejected and counted). Windows are the central ``confidence``
interval: Monte Carlo percentiles, or ±z σ to first order.

The momentum solution is ill-conditioned when the approach directions are nearly
collinear: ∂v/∂θ grows as 1/sin²(θ₂ − θ₁). A warning is issued below
:data:`COLLINEAR_WARNING_ANGLE`.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from statistics import NormalDist
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .engine import G  # the core's gravity, m/s²
from .optimize import minimize

__all__ = [
    "G",
    "COLLINEAR_WARNING_ANGLE",
    "ColmInputs",
    "ColmResult",
    "DepartureFit",
    "DepartureFits",
    "DEFAULT_SD",
    "LEVER_ARM_ACCEPT",
    "LEVER_ARM_CHI2",
    "ROTATION_HYPOTHESES",
    "Propagation",
    "SlideToStop",
    "SpeedWindow",
    "colm_from_case",
    "angular_momentum_residual",
    "departure_fits",
    "departure_from_rest",
    "drag_factor",
    "grade_along",
    "impact_seed",
    "joint_departures",
    "momentum_speeds",
    "propagate",
    "single_vehicle_spec",
    "slide_to_stop_speed",
    "solve_colm",
]


#: Below this angle between the approach directions the solution is flagged as
#: ill-conditioned (rad, 15°): at 15° a 1° direction error already moves a speed by
#: about 1/sin²(15°) ≈ 15 % of the momentum per unit mass.
COLLINEAR_WARNING_ANGLE = math.radians(15.0)


# --------------------------------------------------------------------------------------
# the momentum balance and the slide to stop
# --------------------------------------------------------------------------------------


def momentum_speeds(
    m1: float, m2: float, theta1: float, theta2: float,
    phi1: float, phi2: float, v1_after: float, v2_after: float,
) -> tuple[float, float]:
    """Impact speeds (v₁, v₂) from the momentum balance (module doc); NaN when collinear."""
    # total momentum after the impact = total momentum before
    px = m1 * v1_after * math.cos(phi1) + m2 * v2_after * math.cos(phi2)
    py = m1 * v1_after * math.sin(phi1) + m2 * v2_after * math.sin(phi2)
    s = math.sin(theta2 - theta1)
    if s == 0.0:
        return math.nan, math.nan
    # v1 = (P_X sinθ₂ − P_Y cosθ₂) / (m₁ sin(θ₂ − θ₁))
    v1 = (px * math.sin(theta2) - py * math.cos(theta2)) / (m1 * s)
    # v2 = (P_Y cosθ₁ − P_X sinθ₁) / (m₂ sin(θ₂ − θ₁))
    v2 = (py * math.cos(theta1) - px * math.sin(theta1)) / (m2 * s)
    return v1, v2


def grade_along(grade_angle: float, downhill_direction: float, travel_direction: float) -> float:
    """Grade met by a vehicle travelling in ``travel_direction`` (rad, positive uphill).

    A plane inclined by ``grade_angle`` whose steepest descent points along
    ``downhill_direction`` rises by −tan(α)·cos(β) per metre of horizontal travel at angle β
    from the downhill direction.
    """
    beta = travel_direction - downhill_direction
    return math.atan(-math.tan(grade_angle) * math.cos(beta))


def drag_factor(mu: float, braking: float = 1.0, grade: float = 0.0) -> float:
    """Drag factor f = μ n_b cos θ_g + sin θ_g (θ_g along the slide, positive uphill)."""
    return mu * braking * math.cos(grade) + math.sin(grade)


def slide_to_stop_speed(distance: float, drag: float) -> float:
    """Speed at the start of a straight slide to stop: v = sqrt(2 f g d), m/s."""
    if distance < 0 or drag <= 0:
        return math.nan
    return math.sqrt(2.0 * drag * G * distance)


# --------------------------------------------------------------------------------------
# uncertainty propagation
# --------------------------------------------------------------------------------------


@dataclass
class Propagation:
    """First-order and Monte Carlo uncertainty of a vector function of named inputs."""

    names: list[str]
    values: np.ndarray
    nominal: np.ndarray
    #: (outputs, inputs) central-difference partial derivatives
    jacobian: np.ndarray
    #: (outputs,) first-order standard deviations
    sd_first_order: np.ndarray
    #: (outputs, inputs) share of each input in the first-order variance (independent part)
    variance_share: np.ndarray
    #: (accepted samples, outputs) Monte Carlo outputs, or None
    samples: np.ndarray | None
    rejected: int
    #: (inputs,) standard deviations of the inputs
    sd_inputs: np.ndarray | None = None


def propagate(
    func: Callable[[np.ndarray], np.ndarray],
    names: Sequence[str],
    values: Sequence[float],
    covariance: np.ndarray,
    *,
    n_samples: int = 0,
    seed: int = 0,
    valid: Callable[[np.ndarray], bool] | None = None,
    rows: Callable[[np.ndarray], np.ndarray] | None = None,
    valid_rows: Callable[[np.ndarray], np.ndarray] | None = None,
) -> Propagation:
    """Propagate the input covariance through ``func`` (inputs → outputs, both 1-D).

    ``valid(x)`` rejects non-physical Monte Carlo draws; outputs that are not finite are
    rejected too. Deterministic for a given ``seed``. ``rows`` / ``valid_rows``: the same
    function and test on all draws at once ((N, inputs) → (N, outputs) / (N,) booleans),
    used for the Monte Carlo samples when given (20,000 draws in milliseconds instead of
    half a second of Python calls).
    """
    x0 = np.asarray(values, dtype=float)
    cov = np.asarray(covariance, dtype=float)
    y0 = np.asarray(func(x0), dtype=float)
    sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    jac = np.zeros((y0.size, x0.size))
    for j in range(x0.size):
        # central difference ∂y/∂x_j with a step small against the input's own spread
        h = 1e-3 * sd[j] if sd[j] > 0 else 1e-6 * max(1.0, abs(x0[j]))
        xp, xm = x0.copy(), x0.copy()
        xp[j] += h
        xm[j] -= h
        jac[:, j] = (np.asarray(func(xp)) - np.asarray(func(xm))) / (2.0 * h)
    # σ_y² = J Σ Jᵀ (correlations included)
    var = np.einsum("ij,jk,ik->i", jac, cov, jac)
    independent = (jac**2) * (sd**2)[None, :]
    total = independent.sum(axis=1, keepdims=True)
    share = np.divide(independent, total, out=np.zeros_like(independent), where=total > 0)
    samples = None
    rejected = 0
    if n_samples > 0:
        rng = np.random.default_rng(seed)
        draws = rng.multivariate_normal(x0, cov, size=n_samples, method="svd") if np.any(cov) else np.tile(x0, (n_samples, 1))
        if rows is not None:
            keep = np.ones(len(draws), dtype=bool)
            if valid_rows is not None:
                keep &= valid_rows(draws)
            with np.errstate(all="ignore"):
                ys = np.asarray(rows(draws[keep]), dtype=float).reshape(-1, y0.size)
            finite = np.all(np.isfinite(ys), axis=1)
            samples = ys[finite]
            rejected = int(len(draws) - len(samples))
        else:
            out = []
            for x in draws:
                if valid is not None and not valid(x):
                    rejected += 1
                    continue
                y = np.asarray(func(x), dtype=float)
                if not np.all(np.isfinite(y)):
                    rejected += 1
                    continue
                out.append(y)
            samples = np.array(out).reshape(-1, y0.size)
    return Propagation(list(names), x0, y0, jac, np.sqrt(np.clip(var, 0.0, None)), share, samples, rejected, sd)


# --------------------------------------------------------------------------------------
# the COLM problem
# --------------------------------------------------------------------------------------


@dataclass
class SlideToStop:
    """A straight post-impact slide to stop: distance (m), road μ, braking efficiency n_b
    (1 = all wheels locked) and grade along the slide (rad, positive uphill), each with a
    standard deviation."""

    distance: float
    mu: float
    braking: float = 1.0
    grade: float = 0.0
    sd_distance: float = 0.0
    sd_mu: float = 0.0
    sd_braking: float = 0.0
    sd_grade: float = 0.0

    def speed(self) -> float:
        """v′ = sqrt(2 f g d)."""
        return slide_to_stop_speed(self.distance, drag_factor(self.mu, self.braking, self.grade))


@dataclass
class ColmInputs:
    """Inputs of a two-vehicle COLM calculation (SI, rad), each with a standard deviation.

    Post-impact speed of vehicle k: ``speed_after[k]`` or, when that is ``None``,
    ``slide[k]``. ``correlations`` holds extra covariances between named inputs,
    ``{("v1_after", "phi1"): cov}`` (names as in :meth:`names`).
    """

    mass: tuple[float, float]
    approach: tuple[float, float]
    departure: tuple[float, float]
    speed_after: tuple[float | None, float | None] = (None, None)
    slide: tuple[SlideToStop | None, SlideToStop | None] = (None, None)
    sd_mass: tuple[float, float] = (0.0, 0.0)
    sd_approach: tuple[float, float] = (0.0, 0.0)
    sd_departure: tuple[float, float] = (0.0, 0.0)
    sd_speed_after: tuple[float, float] = (0.0, 0.0)
    correlations: dict[tuple[str, str], float] = field(default_factory=dict)
    #: optional yaw inertias and post-impact yaw rates, for the energy check only
    yaw_inertia: tuple[float | None, float | None] = (None, None)
    yaw_rate_after: tuple[float, float] = (0.0, 0.0)

    def _vector(self) -> tuple[list[str], list[float], list[float]]:
        names, values, sds = [], [], []

        def add(name: str, value: float, sd: float) -> None:
            names.append(name)
            values.append(float(value))
            sds.append(float(sd))

        for k in (0, 1):
            add(f"m{k + 1}", self.mass[k], self.sd_mass[k])
        for k in (0, 1):
            add(f"theta{k + 1}", self.approach[k], self.sd_approach[k])
        for k in (0, 1):
            add(f"phi{k + 1}", self.departure[k], self.sd_departure[k])
        for k in (0, 1):
            if self.speed_after[k] is not None:
                add(f"v{k + 1}_after", self.speed_after[k], self.sd_speed_after[k])
            elif self.slide[k] is not None:
                s = self.slide[k]
                add(f"d{k + 1}", s.distance, s.sd_distance)
                add(f"mu{k + 1}", s.mu, s.sd_mu)
                add(f"nb{k + 1}", s.braking, s.sd_braking)
                add(f"grade{k + 1}", s.grade, s.sd_grade)
            else:
                raise ValueError(f"vehicle {k + 1}: give its post-impact speed or a slide to stop")
        return names, values, sds

    def names(self) -> list[str]:
        """Input names in the order of the propagation vector."""
        return self._vector()[0]


def _speeds_from_vector(names: Sequence[str]) -> Callable[[np.ndarray], np.ndarray]:
    index = {n: i for i, n in enumerate(names)}

    def after(x: np.ndarray, k: int) -> float:
        if f"v{k}_after" in index:
            return x[index[f"v{k}_after"]]
        f = drag_factor(x[index[f"mu{k}"]], x[index[f"nb{k}"]], x[index[f"grade{k}"]])
        return slide_to_stop_speed(x[index[f"d{k}"]], f)

    def func(x: np.ndarray) -> np.ndarray:
        v1p, v2p = after(x, 1), after(x, 2)
        v1, v2 = momentum_speeds(x[index["m1"]], x[index["m2"]], x[index["theta1"]], x[index["theta2"]],
                                 x[index["phi1"]], x[index["phi2"]], v1p, v2p)
        return np.array([v1, v2, v1p, v2p])

    return func


def _speeds_from_rows(names: Sequence[str]) -> Callable[[np.ndarray], np.ndarray]:
    """:func:`_speeds_from_vector` on many draws at once, (N, inputs) → (N, 4)."""
    index = {n: i for i, n in enumerate(names)}

    def after(X: np.ndarray, k: int) -> np.ndarray:
        if f"v{k}_after" in index:
            return X[:, index[f"v{k}_after"]]
        grade = X[:, index[f"grade{k}"]]
        f = X[:, index[f"mu{k}"]] * X[:, index[f"nb{k}"]] * np.cos(grade) + np.sin(grade)
        d = X[:, index[f"d{k}"]]
        ok = (d >= 0) & (f > 0)
        return np.where(ok, np.sqrt(np.where(ok, 2.0 * f * G * d, 0.0)), np.nan)

    def rows(X: np.ndarray) -> np.ndarray:
        v1p, v2p = after(X, 1), after(X, 2)
        m1, m2 = X[:, index["m1"]], X[:, index["m2"]]
        t1, t2 = X[:, index["theta1"]], X[:, index["theta2"]]
        p1, p2 = X[:, index["phi1"]], X[:, index["phi2"]]
        px = m1 * v1p * np.cos(p1) + m2 * v2p * np.cos(p2)
        py = m1 * v1p * np.sin(p1) + m2 * v2p * np.sin(p2)
        s = np.sin(t2 - t1)
        s = np.where(s == 0.0, np.nan, s)
        v1 = (px * np.sin(t2) - py * np.cos(t2)) / (m1 * s)
        v2 = (py * np.cos(t1) - px * np.sin(t1)) / (m2 * s)
        return np.column_stack([v1, v2, v1p, v2p])

    return rows


def _valid_rows(names: Sequence[str]) -> Callable[[np.ndarray], np.ndarray]:
    """:func:`_valid_draw` on many draws at once."""
    index = {n: i for i, n in enumerate(names)}
    positive = [index[n] for n in names if n[:1] == "m" and n[1:].isdigit()]
    nonneg = [index[n] for n in names if n.endswith("_after") or (n[:1] == "d" and n[1:].isdigit())]
    fractions = [index[n] for n in names if n.startswith("nb")]
    mus = [index[n] for n in names if n.startswith("mu")]

    def valid(X: np.ndarray) -> np.ndarray:
        ok = np.ones(len(X), dtype=bool)
        for i in positive + mus:
            ok &= X[:, i] > 0
        for i in nonneg:
            ok &= X[:, i] >= 0
        for i in fractions:
            ok &= (X[:, i] > 0) & (X[:, i] <= 1.0)
        return ok

    return valid


def _valid_draw(names: Sequence[str]) -> Callable[[np.ndarray], bool]:
    index = {n: i for i, n in enumerate(names)}
    positive = [index[n] for n in names if n[:1] == "m" and n[1:].isdigit()]
    nonneg = [index[n] for n in names if n.endswith("_after") or (n[:1] == "d" and n[1:].isdigit())]
    fractions = [index[n] for n in names if n.startswith("nb")]
    mus = [index[n] for n in names if n.startswith("mu")]

    def valid(x: np.ndarray) -> bool:
        return (all(x[i] > 0 for i in positive) and all(x[i] >= 0 for i in nonneg)
                and all(0 < x[i] <= 1.0 for i in fractions) and all(x[i] > 0 for i in mus))

    return valid


@dataclass
class SpeedWindow:
    """Impact speed of one vehicle: nominal value, first-order σ, Monte Carlo statistics and
    the window (m/s)."""

    vehicle: int
    nominal: float
    sd_first_order: float
    window_first_order: tuple[float, float]
    mc_mean: float | None = None
    mc_sd: float | None = None
    window_mc: tuple[float, float] | None = None

    @property
    def window(self) -> tuple[float, float]:
        """The Monte Carlo window when sampled, else the first-order one."""
        return self.window_mc if self.window_mc is not None else self.window_first_order

    def as_dict(self) -> dict[str, Any]:
        """Plain data (m/s)."""
        return {
            "vehicle": self.vehicle,
            "nominal": self.nominal,
            "sd_first_order": self.sd_first_order,
            "window_first_order": list(self.window_first_order),
            "mc_mean": self.mc_mean,
            "mc_sd": self.mc_sd,
            "window_mc": list(self.window_mc) if self.window_mc is not None else None,
            "window": list(self.window),
        }


@dataclass
class ColmResult:
    """Speeds, windows, sensitivities and warnings of a COLM calculation."""

    inputs: ColmInputs
    speeds: list[SpeedWindow]
    speed_after: tuple[float, float]
    propagation: Propagation
    confidence: float
    warnings: list[str]
    energy_before: float
    energy_after: float
    #: post-impact simulation fits, when the departures came from rest evidence
    departures: list[DepartureFit] = field(default_factory=list)
    #: vehicle indices (in the case) of body 1 and body 2
    vehicles: tuple[int, int] = (0, 1)
    #: rotation hypotheses of the post-impact fits: rotations, momentum speeds, lever-arm
    #: residuals (m), score (their sum of magnitudes) and lever_arm_distance (their
    #: Mahalanobis distance² from zero, :func:`lever_arm_consistency`; None where not
    #: determined); the first is the one used
    hypotheses: list[dict[str, Any]] = field(default_factory=list)
    #: engine simulations the calculation ran (post-impact fits)
    simulations: int = 0
    #: index in the spec's `impacts` of the explicit impact analysed (None: automatic)
    impact_index: int | None = None

    def as_dict(self) -> dict[str, Any]:
        """Plain data (SI units, rad) for JSON."""
        prop = self.propagation
        return {
            "vehicles": list(self.vehicles),
            "confidence": self.confidence,
            "speeds": [s.as_dict() for s in self.speeds],
            "speed_after": list(self.speed_after),
            "inputs": {n: float(v) for n, v in zip(prop.names, prop.values)},
            "input_sd": {n: float(v) for n, v in zip(prop.names, prop.sd_inputs)},
            "partials": {n: [float(prop.jacobian[0, j]), float(prop.jacobian[1, j])] for j, n in enumerate(prop.names)},
            "variance_share": {n: [float(prop.variance_share[0, j]), float(prop.variance_share[1, j])] for j, n in enumerate(prop.names)},
            "mc_samples": 0 if prop.samples is None else int(prop.samples.shape[0]),
            "mc_rejected": prop.rejected,
            "energy_before": self.energy_before,
            "energy_after": self.energy_after,
            "simulations": self.simulations,
            "warnings": list(self.warnings),
            "departures": [d.as_dict() for d in self.departures],
            "hypotheses": list(self.hypotheses),
        }


def solve_colm(inputs: ColmInputs, *, n_samples: int = 20000, seed: int = 0, confidence: float = 0.95) -> ColmResult:
    """Impact speeds with first-order and Monte Carlo windows (module doc)."""
    names, values, sds = inputs._vector()
    cov = np.diag(np.square(sds))
    index = {n: i for i, n in enumerate(names)}
    for (a, b), c in inputs.correlations.items():
        if a in index and b in index:
            cov[index[a], index[b]] = cov[index[b], index[a]] = c
    func = _speeds_from_vector(names)
    prop = propagate(func, names, values, cov, n_samples=n_samples, seed=seed, valid=_valid_draw(names),
                     rows=_speeds_from_rows(names), valid_rows=_valid_rows(names))
    z = NormalDist().inv_cdf(0.5 + confidence / 2.0)
    v1p, v2p = float(prop.nominal[2]), float(prop.nominal[3])
    speeds = []
    for k in (0, 1):
        nominal, sd = float(prop.nominal[k]), float(prop.sd_first_order[k])
        w = SpeedWindow(k, nominal, sd, (nominal - z * sd, nominal + z * sd))
        if prop.samples is not None and len(prop.samples) > 1:
            col = prop.samples[:, k]
            lo, hi = np.percentile(col, [50.0 * (1 - confidence), 50.0 * (1 + confidence)])
            w.mc_mean, w.mc_sd, w.window_mc = float(col.mean()), float(col.std(ddof=1)), (float(lo), float(hi))
        speeds.append(w)

    warnings = []
    # conditioning of the 2×2 momentum system
    gap = abs(math.sin(inputs.approach[1] - inputs.approach[0]))
    if gap < math.sin(COLLINEAR_WARNING_ANGLE):
        warnings.append(
            f"approach directions are nearly collinear ({math.degrees(math.asin(min(gap, 1.0))):.1f} deg from "
            f"parallel, below {math.degrees(COLLINEAR_WARNING_ANGLE):.0f} deg): the momentum balance is "
            "ill-conditioned and the speeds are very sensitive to the directions; use energy (crush) or "
            "the full-simulation fit instead"
        )
    ratio = max(inputs.mass) / min(inputs.mass)
    if ratio > 3.0:
        warnings.append(f"mass ratio {ratio:.1f}: the lighter vehicle's speed is poorly determined by momentum")
    for w in speeds:
        if w.nominal < 0:
            warnings.append(f"vehicle {w.vehicle + 1}: negative speed {w.nominal:.2f} m/s along its approach "
                            "direction: the inputs are inconsistent (check directions)")
    if prop.samples is not None and prop.rejected > 0.05 * max(n_samples, 1):
        warnings.append(f"{prop.rejected} of {n_samples} Monte Carlo draws were non-physical and rejected")

    # energy check: kinetic energy may not grow in the impact
    m1, m2 = inputs.mass
    e_before = 0.5 * m1 * speeds[0].nominal**2 + 0.5 * m2 * speeds[1].nominal**2
    e_after = 0.5 * m1 * v1p**2 + 0.5 * m2 * v2p**2
    for k in (0, 1):
        inertia = inputs.yaw_inertia[k]
        if inertia:
            e_after += 0.5 * inertia * inputs.yaw_rate_after[k] ** 2
    if e_after > e_before * (1.0 + 1e-9):
        warnings.append(f"kinetic energy after the impact ({e_after / 1e3:.1f} kJ) exceeds the energy before "
                        f"({e_before / 1e3:.1f} kJ): the post-impact inputs are inconsistent")
    return ColmResult(inputs, speeds, (v1p, v2p), prop, confidence, warnings, e_before, e_after)


# --------------------------------------------------------------------------------------
# post-impact simulation: departure velocity from the rest pose
# --------------------------------------------------------------------------------------


def _shift_sequence(seq: Mapping[str, Any] | None, offset: float) -> dict[str, list[float]] | None:
    """A piecewise-linear sequence seen from abscissa ``offset`` on (new abscissa 0)."""
    if seq is None:
        return None
    at = [float(a) for a in seq["at"]]
    value = [float(v) for v in seq["value"]]
    if offset <= at[0]:
        return {"at": [a - offset for a in at], "value": value}
    v0 = float(np.interp(offset, at, value))
    new_at, new_value = [0.0], [v0]
    for a, v in zip(at, value):
        if a > offset:
            new_at.append(a - offset)
            new_value.append(v)
    return {"at": new_at, "value": new_value}


def single_vehicle_spec(
    spec: Mapping[str, Any], vehicle: int, pose: Sequence[float], *, time_offset: float = 0.0,
    distance_offset: float = 0.0,
) -> dict[str, Any]:
    """A spec with only ``vehicle``, starting at ``pose`` [X, Y, ψ] (rest of the scene kept:
    road, obstacles, options). Its driver inputs are seen from the impact on: time sequences
    shifted by ``time_offset``, distance sequences by ``distance_offset``."""
    out = copy.deepcopy(dict(spec))
    v = out["vehicles"][vehicle]
    v["initial"] = {"x": float(pose[0]), "y": float(pose[1]), "heading": float(pose[2]),
                    "speed": 0.0, "course": float(pose[2]), "yaw_rate": 0.0}
    inputs = v.get("inputs") or {}
    offset = distance_offset if inputs.get("over") == "distance" else time_offset
    if offset:
        for name in ("steer", "steering_wheel", "drive_force"):
            if inputs.get(name) is not None:
                inputs[name] = _shift_sequence(inputs[name], offset)
        inputs["brake"] = [_shift_sequence(b, offset) for b in inputs.get("brake") or []]
    out["vehicles"] = [v]
    out["impacts"] = []
    out.setdefault("options", {})
    return out


@dataclass
class DepartureFit:
    """Post-impact (separation) velocity of one vehicle, fitted to its rest pose."""

    vehicle: int
    impact_pose: tuple[float, float, float]
    rest_target: tuple[float, float, float | None]
    speed: float
    course: float
    yaw_rate: float
    rest_pose: tuple[float, float, float]
    position_error: float
    heading_error: float | None
    #: 3×3 (or 2×2 without heading) covariance of (speed, course[, yaw_rate]) from the rest
    #: tolerances, first order
    covariance: np.ndarray
    evaluations: int
    warnings: list[str] = field(default_factory=list)
    #: targeted rotation from the impact heading (rad), None without a rest heading
    rotation: float | None = None
    objective: float = 0.0
    within_tolerance: bool = True

    @property
    def sd(self) -> np.ndarray:
        """Standard deviations of (speed, course[, yaw_rate])."""
        return np.sqrt(np.clip(np.diag(self.covariance), 0.0, None))

    def as_dict(self) -> dict[str, Any]:
        """Plain data (SI, rad)."""
        sd = self.sd
        return {
            "vehicle": self.vehicle,
            "impact_pose": list(self.impact_pose),
            "rest_target": list(self.rest_target),
            "speed": self.speed,
            "course": self.course,
            "yaw_rate": self.yaw_rate,
            "sd_speed": float(sd[0]),
            "sd_course": float(sd[1]),
            "sd_yaw_rate": float(sd[2]) if len(sd) > 2 else None,
            "rest_pose": list(self.rest_pose),
            "position_error": self.position_error,
            "heading_error": self.heading_error,
            "evaluations": self.evaluations,
            "rotation": self.rotation,
            "within_tolerance": self.within_tolerance,
            "warnings": list(self.warnings),
        }


def _wrap(a: np.ndarray | float) -> np.ndarray | float:
    return (np.asarray(a) + np.pi) % (2.0 * np.pi) - np.pi


def _trust_region_step(jac: np.ndarray, r: np.ndarray, radius: float) -> np.ndarray:
    """argmin |r + J d| subject to |d| ≤ radius: the Gauss–Newton step where it fits, else
    the Levenberg–Marquardt step (JᵀJ + λI) d = −Jᵀr whose length is the radius (λ by
    bisection on log λ; Nocedal & Wright §4.3), which turns towards steepest descent as the
    radius shrinks."""
    gn = np.linalg.lstsq(jac, -r, rcond=None)[0]
    if float(np.linalg.norm(gn)) <= radius:
        return gn
    a = jac.T @ jac
    g = jac.T @ r
    eye = np.eye(len(g))

    def step(lam: float) -> np.ndarray:
        return np.linalg.solve(a + lam * eye, -g)

    lo_l, hi_l = -12.0, 12.0  # log10 λ
    scale = max(float(np.max(np.abs(np.diag(a)))), 1e-300)
    for _ in range(60):
        mid = 0.5 * (lo_l + hi_l)
        if float(np.linalg.norm(step(scale * 10.0**mid))) > radius:
            lo_l = mid
        else:
            hi_l = mid
    d = step(scale * 10.0**hi_l)
    norm = float(np.linalg.norm(d))
    return d * (radius / norm) if norm > radius else d


@dataclass
class _Solved:
    """Result of :func:`rest_pose_least_squares` (and of a departure fit's search)."""

    x: np.ndarray
    f: float
    evaluations: int


def rest_pose_least_squares(
    residuals: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    lower: Sequence[float], upper: Sequence[float], start: Sequence[float], *,
    max_evals: int = 200, ftol: float = 1e-12, rtol: float = 1e-3,
) -> _Solved:
    """Bounded trust-region Gauss–Newton on a small residual system (Nocedal & Wright,
    *Numerical Optimization*, 2nd ed., 2006, §4.1-4.3 and §10.3: the step that minimises
    the linearised residual within the trust radius, the radius updated from the gain ratio
    ρ of actual to predicted reduction).

    ``residuals(X)`` maps rows of points (N, n) to (values (N,), residual rows (N, m)), the
    value being proportional to the squared sum of the row. Coordinates are scaled to the
    unit box (radius 0.1 to start; quartered below ρ = 0.25, doubled above 0.75 at the
    boundary); steps are projected onto the box. The trial point is run alone, and only an
    accepted one gets its forward-difference Jacobian (steps 1e-4 of each range, inward at
    a bound; n runs in one engine batch). Stops at ``max_evals`` runs, at a value ≤
    ``ftol``, when an accepted step lowers the value by less than ``rtol`` of itself (a
    minimum whose residual is not zero), or when the radius collapses (no step descends).

    A hand-made solver, not scipy's ``least_squares``: importing ``scipy.optimize`` alone
    takes about 0.5 s, half of the ``colm`` command's budget, and these problems (three or
    six unknowns, as many residuals) need none of its generality. On the Quick-start case's
    departure fits it needs 35-60 runs where scipy's ``trf`` took 45-85.
    """
    lo = np.asarray(lower, dtype=float)
    span = np.asarray(upper, dtype=float) - lo
    n = lo.size
    h = 1e-4

    def value(u: np.ndarray) -> tuple[float, np.ndarray]:
        f, R = residuals((lo + u * span)[None, :])
        return float(f[0]), np.asarray(R, dtype=float)[0]

    def jacobian(u: np.ndarray, r: np.ndarray) -> np.ndarray:
        steps = np.where(u + h <= 1.0, h, -h)
        _, R = residuals(lo + (u[None, :] + np.diag(steps)) * span)
        return (np.asarray(R, dtype=float) - r[None, :]).T / steps[None, :]

    u = np.clip((np.asarray(start, dtype=float) - lo) / span, 0.0, 1.0)
    f, r = value(u)
    scale = f / max(float(r @ r), 1e-300) if f > 0 else 1.0  # value = scale * |r|^2
    jac = jacobian(u, r)
    evals = n + 1
    radius = 0.1  # trust region in the unit box
    while evals + 1 <= max_evals and f > ftol and radius > 1e-9:
        step = _trust_region_step(jac, r, radius)
        trial = np.clip(u + step, 0.0, 1.0)
        d = trial - u
        if not np.any(d):
            break
        f_new, r_new = value(trial)
        evals += 1
        predicted = scale * (float(r @ r) - float(np.sum((r + jac @ d) ** 2)))
        rho = (f - f_new) / predicted if predicted > 0 else -1.0
        if rho < 0.25 or not np.isfinite(f_new):
            radius = 0.25 * float(np.linalg.norm(d))
        elif rho > 0.75 and np.linalg.norm(d) >= 0.99 * radius:
            radius = min(2.0 * radius, 1.0)
        if np.isfinite(f_new) and f_new < f:
            converged = f - f_new <= rtol * f  # converged to a residual that is not zero
            u, f, r = trial, f_new, r_new
            if converged or evals + n > max_evals:
                break
            jac = jacobian(u, r)
            evals += n
    return _Solved(lo + u * span, f, evals)


def departure_fits(
    spec: Mapping[str, Any],
    vehicle: int,
    impact_pose: Sequence[float],
    rest_position: Sequence[float],
    rest_heading: float | None,
    *,
    position_tolerance: float = 0.5,
    heading_tolerance: float = math.radians(5.0),
    time_offset: float = 0.0,
    distance_offset: float = 0.0,
    threads: int | None = None,
    seed: int = 0,
    max_evals: int = 1500,
    rotations: Sequence[int] | None = None,
    keep_all: bool = False,
    cancel: Any = None,
) -> DepartureFits:
    """Departure speed, course and yaw rate of ``vehicle`` that bring it, simulated alone
    from ``impact_pose``, to rest at the measured rest pose — one fit per rotation
    hypothesis.

    A rest heading says nothing about whole turns, so the fits target explicit rotations
    from the impact heading: the least one, ρ₀ = wrap(ψ_rest − ψ_impact), the same heading
    reached the other way round, ρ₀ ∓ 2π, with one more turn, ρ₀ ± 2π, and so on to two
    turns either way (ρ₀ ∓ 4π, ρ₀ ± 4π). Objective:
    (distance / position_tolerance)² + ((ψ_sim − ψ_impact − ρ) / heading_tolerance)² with
    ψ_sim unwrapped. Without a rest heading the yaw rate is held at 0 and only speed and
    course are fitted (one fit). ``rotations``: indices into that list of hypotheses to fit
    (default all). Returned: the fits that meet the rest pose within tolerance, least
    rotation first (the best fit alone when none does; every fit with ``keep_all``). The first-order
    covariance of each fit's values follows from the rest tolerances (read as one standard
    deviation) through the inverse Jacobian of the rest pose.
    """
    from . import engine

    base = single_vehicle_spec(spec, vehicle, impact_pose, time_offset=time_offset, distance_offset=distance_offset)
    x0, y0, psi0 = (float(c) for c in impact_pose)
    rx, ry = (float(c) for c in rest_position)
    dist = math.hypot(rx - x0, ry - y0)
    toward = math.atan2(ry - y0, rx - x0) if dist > 1e-6 else psi0
    mu = float((spec.get("road") or {}).get("mu", 0.8))
    # seed: a straight slide to stop towards the rest position, v = sqrt(2 μ g d); the
    # rotation spread evenly over the slide time 2d/v
    v_seed = max(math.sqrt(2.0 * mu * G * max(dist, 0.1)), 0.5)
    with_heading = rest_heading is not None
    v_max = max(3.0 * v_seed, 10.0)
    paths = ["vehicles[0].initial.speed", "vehicles[0].initial.course"]
    lower = [0.0, toward - math.radians(90.0)]
    upper = [v_max, toward + math.radians(90.0)]
    if with_heading:
        paths.append("vehicles[0].initial.yaw_rate")
        lower.append(-10.0)
        upper.append(10.0)

    def rest_poses(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        out = engine.batch(base, paths, x, threads=threads, cancel=cancel)
        return np.asarray(out["rest_pose"])[:, 0, :], np.asarray(out["status"])

    if with_heading:
        least = float(_wrap(rest_heading - psi0))
        turn = 2.0 * math.pi * (1.0 if least >= 0 else -1.0)
        hypotheses: list[float | None] = [least, least - turn, least + turn, least - 2 * turn, least + 2 * turn]
    else:
        hypotheses = [None]
    chosen = range(len(hypotheses)) if rotations is None else [m for m in rotations if 0 <= m < len(hypotheses)]
    fits: list[DepartureFit] = []
    for m in chosen:
        rotation = hypotheses[m]
        start = [v_seed, toward]
        stds = [0.25, 0.15]
        psi_target = psi0
        if rotation is not None:
            r_seed = rotation * v_seed / (2.0 * max(dist, 0.5))
            start.append(min(max(r_seed, -9.0), 9.0))
            stds.append(0.1)
            psi_target = psi0 + rotation

        def residuals(x: np.ndarray, rotation=rotation, psi_target=psi_target) -> tuple[np.ndarray, np.ndarray]:
            pose, status = rest_poses(x)
            cols = [(pose[:, 0] - rx) / position_tolerance, (pose[:, 1] - ry) / position_tolerance]
            if rotation is not None:
                cols.append((pose[:, 2] - psi_target) / heading_tolerance)
            R = np.column_stack(cols)
            bad = (status > 1) | ~np.all(np.isfinite(R), axis=1)
            R[bad] = 1e3 / math.sqrt(R.shape[1])  # a failed run counts 1e6, as in the search below
            return np.sum(R**2, axis=1), R

        def objective(x: np.ndarray, rotation=rotation, psi_target=psi_target) -> np.ndarray:
            pose, status = rest_poses(x)
            f = ((pose[:, 0] - rx) ** 2 + (pose[:, 1] - ry) ** 2) / position_tolerance**2
            if rotation is not None:
                f = f + ((pose[:, 2] - psi_target) / heading_tolerance) ** 2
            return np.where((status <= 1) & np.isfinite(f), f, 1e6)

        # first Newton-like: the rest pose is a smooth function of the departure near a
        # solution, and as many residuals as unknowns; least squares from the seed needs a
        # few dozen simulations where it converges. Only where it misses does the global
        # search (CMA-ES, restarts, Nelder-Mead polish) run, and the better result is kept.
        opt = rest_pose_least_squares(residuals, lower, upper, start, max_evals=LEAST_SQUARES_EVALS)
        if opt.f > DEPARTURE_TARGET:
            searched = minimize(objective, np.array(lower), np.array(upper), np.array(start), stds=np.array(stds),
                                seed=seed + 7919 * m, max_evals=max_evals, restarts=1, target=DEPARTURE_TARGET,
                                polish="nelder-mead", polish_evals=150)
            evaluations = searched.evaluations + opt.evaluations
            opt = searched if searched.f <= opt.f else opt
            opt = _Solved(np.asarray(opt.x, dtype=float), float(opt.f), evaluations)
        fits.append(_departure_fit(rest_poses, opt, vehicle, (x0, y0, psi0), (rx, ry, rest_heading), rotation,
                                   position_tolerance, heading_tolerance, lower, upper))
    if keep_all:
        good = fits
    else:
        good = [f for f in fits if f.within_tolerance] or ([min(fits, key=lambda f: f.objective)] if fits else [])
    out = DepartureFits(good)
    out.evaluations = sum(f.evaluations for f in fits)
    return out


class DepartureFits(list):
    """The departure fits of :func:`departure_fits`, with ``evaluations``: the single-vehicle
    simulations all hypotheses took."""

    evaluations: int = 0


#: A departure fit is done when its objective (squared rest-pose misses in tolerances) is
#: at most this: 1 % of the tolerance.
DEPARTURE_TARGET = 1e-4

#: Simulations the least-squares departure fit may take before the global search is tried.
LEAST_SQUARES_EVALS = 200

#: Number of rotation hypotheses :func:`departure_fits` knows (least, ∓1, ±1, ∓2, ±2 turns).
ROTATION_HYPOTHESES = 5

#: A combination of rotation hypotheses whose lever-arm mismatch (sum over both vehicles)
#: is below this is accepted without fitting further hypotheses, m: about the uncertainty
#: of an impulse point placed by eye in the crush zone.
LEVER_ARM_ACCEPT = 0.25

#: ... or whose two lever-arm mismatches lie within this Mahalanobis distance² of zero, with
#: their first-order covariance from the departure fits (:func:`lever_arm_consistency`):
#: the 95 % quantile of χ² with 2 degrees of freedom. A rest pose fixes the departure yaw
#: rate only loosely, so a mismatch of a metre can be within its uncertainty.
LEVER_ARM_CHI2 = 5.991


def _consistent(h: Mapping[str, Any]) -> bool:
    """A combination of rotation hypotheses consistent with angular momentum (either test)."""
    d2 = h.get("lever_arm_distance")
    return h["score"] <= LEVER_ARM_ACCEPT or (d2 is not None and d2 <= LEVER_ARM_CHI2)


def _positive(h: Mapping[str, Any]) -> bool:
    return h["speeds"][0] >= 0 and h["speeds"][1] >= 0


def _within(h: Mapping[str, Any]) -> str:
    d2 = h.get("lever_arm_distance")
    if d2 is None:
        return "its uncertainty not determined"
    return f"{'within' if d2 <= LEVER_ARM_CHI2 else 'beyond'} its 95 % uncertainty (d² = {d2:.2f})"


def _departure_fit(rest_poses, opt, vehicle, impact_pose, target, rotation, position_tolerance,
                   heading_tolerance, lower, upper) -> DepartureFit:
    best = opt.x
    rx, ry, rest_heading = target
    pose, _ = rest_poses(best[None, :])
    pose = pose[0]
    pos_err = float(math.hypot(pose[0] - rx, pose[1] - ry))
    head_err = float(_wrap(pose[2] - rest_heading)) if rest_heading is not None else None
    within = pos_err <= position_tolerance and (head_err is None or abs(head_err) <= heading_tolerance)
    if rotation is not None:
        within = within and abs(pose[2] - impact_pose[2] - rotation) <= heading_tolerance
    warnings = []
    if not within:
        warnings.append(
            f"vehicle {vehicle + 1}: the post-impact simulation misses the rest pose by {pos_err:.2f} m"
            + (f", {math.degrees(abs(head_err)):.1f} deg" if head_err is not None else "")
            + " (beyond tolerance): the departure values are approximate"
        )
    for j, name in enumerate(("speed", "course", "yaw rate")[: len(best)]):
        span = upper[j] - lower[j]
        if min(best[j] - lower[j], upper[j] - best[j]) < 1e-3 * span:
            warnings.append(f"vehicle {vehicle + 1}: fitted departure {name} is at its search bound")

    # covariance of the fitted values: rest = F(departure), cov_dep = J⁻¹ cov_rest J⁻ᵀ
    n = len(best)
    h = np.array([0.01 * max(best[0], 1.0), 1e-3, 1e-3][:n])
    rows = []
    for j in range(n):
        for sgn in (1.0, -1.0):
            x = best.copy()
            x[j] += sgn * h[j]
            rows.append(x)
    pose_fd, _ = rest_poses(np.array(rows))
    jac = np.zeros((n, n))
    for j in range(n):
        d = pose_fd[2 * j] - pose_fd[2 * j + 1]
        jac[:, j] = d[:n] / (2.0 * h[j])
    cov_rest = np.diag([position_tolerance**2, position_tolerance**2, heading_tolerance**2][:n])
    try:
        inv = np.linalg.inv(jac)
        cov = inv @ cov_rest @ inv.T
        if not np.all(np.isfinite(cov)):
            raise np.linalg.LinAlgError
    except np.linalg.LinAlgError:
        inv = np.linalg.pinv(jac)
        cov = inv @ cov_rest @ inv.T
        warnings.append(f"vehicle {vehicle + 1}: the rest pose is locally insensitive to a departure value; "
                        "its uncertainty is not determined")
    return DepartureFit(
        vehicle=vehicle,
        impact_pose=tuple(float(c) for c in impact_pose),
        rest_target=(rx, ry, rest_heading),
        speed=float(best[0]),
        course=float(best[1]),
        yaw_rate=float(best[2]) if n > 2 else 0.0,
        rest_pose=(float(pose[0]), float(pose[1]), float(pose[2])),
        position_error=pos_err,
        heading_error=head_err,
        covariance=cov,
        evaluations=opt.evaluations + len(rows) + 1,
        warnings=warnings,
        rotation=rotation,
        objective=float(opt.f),
        within_tolerance=bool(within),
    )


def departure_from_rest(spec: Mapping[str, Any], vehicle: int, impact_pose: Sequence[float],
                        rest_position: Sequence[float], rest_heading: float | None, **kwargs: Any) -> DepartureFit:
    """The departure fit with the least rotation that meets the rest pose
    (:func:`departure_fits`; same arguments)."""
    return departure_fits(spec, vehicle, impact_pose, rest_position, rest_heading, **kwargs)[0]


def angular_momentum_residual(
    mass: float, yaw_inertia: float, cg: Sequence[float], point: Sequence[float],
    velocity_before: Sequence[float], yaw_rate_before: float,
    velocity_after: Sequence[float], yaw_rate_after: float,
) -> float:
    """Lever-arm mismatch (m) of one vehicle's impulse about its CG.

    With P = m (v′ − v) the impulse on the vehicle and r = point − CG, angular momentum
    requires I (ω′ − ω) = (r × P)_z, i.e. the impulse line passes at the lever arm
    h = I (ω′ − ω) / |P| from the CG; the residual is h − (r × P)_z / |P|.
    """
    px = mass * (velocity_after[0] - velocity_before[0])
    py = mass * (velocity_after[1] - velocity_before[1])
    p = math.hypot(px, py)
    if p < 1e-9:
        return math.nan
    rx, ry = point[0] - cg[0], point[1] - cg[1]
    return (yaw_inertia * (yaw_rate_after - yaw_rate_before) - (rx * py - ry * px)) / p


def _kudlich_slibar(m1, m2, i1, i2, c1, c2, v1, v2, w1, w2, point, plane_angle, eps, mu):
    """The impulse on body 1 of the planar Kudlich–Slibar model (docs/methods.md §1.3, steps
    2–4, without the guards); None when the bodies separate at the point."""
    def perp(r):
        return np.array([-r[1], r[0]])

    r1, r2 = point - c1, point - c2
    k = (1.0 / m1 + 1.0 / m2) * np.eye(2) + np.outer(perp(r1), perp(r1)) / i1 + np.outer(perp(r2), perp(r2)) / i2
    u = (v1 + w1 * perp(r1)) - (v2 + w2 * perp(r2))
    t = np.array([math.cos(plane_angle), math.sin(plane_angle)])
    n = perp(t)
    if n @ (c1 - c2) < 0:
        n = -n
    if u @ n >= 0:
        return None, k, u, n, t
    # full impact: P = (1 + ε) P_c with the sticking impulse P_c = −K⁻¹u, if it is inside
    # the friction cone; else sliding on it, d = n + μ t̂, λ from normal restitution
    pc = -np.linalg.solve(k, u)
    pcn = pc @ n
    pct = pc - pcn * n
    if pcn > 0 and np.hypot(*pct) <= mu * pcn:
        return (1.0 + eps) * pc, k, u, n, t
    that = pct / max(np.hypot(*pct), 1e-12)
    d = n + mu * that
    den = n @ k @ d
    if den <= 0:
        return None, k, u, n, t
    return -(1.0 + eps) * (u @ n) / den * d, k, u, n, t


def impact_seed(
    mass: Sequence[float], yaw_inertia: Sequence[float], poses: Sequence[Sequence[float]],
    velocity_before: Sequence[Sequence[float]], yaw_rate_before: Sequence[float],
    velocity_after: Sequence[Sequence[float]], yaw_rate_after: Sequence[float],
    point_estimate: Sequence[float], plane_angle: float, *,
    plane_range: tuple[float, float] | None = None, point_range: float = 1.5,
    friction_max: float = 1.2,
) -> dict[str, Any]:
    """Impulse point, contact-plane angle, restitution and inter-vehicle friction that make
    the Kudlich–Slibar impulse reproduce given pre- and post-impact velocities of both
    vehicles (a seed for the full-simulation fit).

    The impulse on vehicle 1 is P = m₁(v₁′ − v₁). Angular momentum puts the impulse line at
    the lever arms h₁ = I₁Δω₁/|P| and h₂ = −I₂Δω₂/|P| (vehicle 2 receives −P) from the CGs;
    the point lies on the mean of the two lines. Along that line (±``point_range`` around
    the estimate's projection) and over the planes in ``plane_range`` (default: only
    ``plane_angle``), two readings of P are tried: sliding (μ = |P·t| / P·n, ε from normal
    restitution u′·n = −ε u·n with u′ = u + K P) and full (ε = |P|/|P_c| − 1 with the
    sticking impulse P_c = −K⁻¹u, μ at ``friction_max``). The model's own impulse for each
    candidate (docs/methods.md §1.3) is compared with P; the best match wins, the candidate
    nearest the estimate on ties. ``mismatch`` is |P_model − P| / |P|.
    """
    m1, m2 = float(mass[0]), float(mass[1])
    i1, i2 = float(yaw_inertia[0]), float(yaw_inertia[1])
    c1, c2 = np.asarray(poses[0][:2], float), np.asarray(poses[1][:2], float)
    v1, v2 = np.asarray(velocity_before[0], float), np.asarray(velocity_before[1], float)
    v1p = np.asarray(velocity_after[0], float)
    w1, w2 = float(yaw_rate_before[0]), float(yaw_rate_before[1])
    w1p, w2p = float(yaw_rate_after[0]), float(yaw_rate_after[1])
    impulse = m1 * (v1p - v1)
    size = float(np.hypot(*impulse))
    estimate = np.asarray(point_estimate, float)
    if size < 1e-9:
        return {"point": [float(estimate[0]), float(estimate[1])], "plane_angle": plane_angle,
                "restitution": None, "friction": None, "mismatch": math.inf}
    unit = impulse / size
    q = np.array([-unit[1], unit[0]])
    # (p − c)×P̂ = h  ⇔  p·q = c·q − h
    h1 = i1 * (w1p - w1) / size
    h2 = -i2 * (w2p - w2) / size
    target = 0.5 * ((c1 @ q - h1) + (c2 @ q - h2))
    foot = estimate + (target - estimate @ q) * q
    planes = [plane_angle] if plane_range is None else list(np.linspace(plane_range[0], plane_range[1], 13))
    best = None
    for s in np.linspace(-point_range, point_range, 31):
        point = foot + s * unit
        for a in planes:
            _, k, u, n, t = _kudlich_slibar(m1, m2, i1, i2, c1, c2, v1, v2, w1, w2, point, a, 0.0, 0.0)
            un = float(u @ n)
            if un >= 0:
                continue
            trials = []
            pn = float(impulse @ n)
            if pn > 1e-9:
                mu = min(abs(float(impulse @ t)) / pn, friction_max)
                eps = float(np.clip(-1.0 - (n @ k @ impulse) / un, 0.0, 1.0))
                trials.append((eps, mu))
            pc = -np.linalg.solve(k, u)
            if np.hypot(*pc) > 1e-9:
                trials.append((float(np.clip(size / np.hypot(*pc) - 1.0, 0.0, 1.0)), friction_max))
            for eps, mu in trials:
                p_model = _kudlich_slibar(m1, m2, i1, i2, c1, c2, v1, v2, w1, w2, point, a, eps, mu)[0]
                if p_model is None:
                    continue
                mismatch = float(np.hypot(*(p_model - impulse))) / size
                key = (round(mismatch, 4), float(np.hypot(*(point - estimate))) + abs(a - plane_angle))
                if best is None or key < best[0]:
                    best = (key, point, a, eps, mu, mismatch)
    if best is None:
        return {"point": [float(foot[0]), float(foot[1])], "plane_angle": plane_angle,
                "restitution": None, "friction": None, "mismatch": math.inf}
    _, point, a, eps, mu, mismatch = best
    return {"point": [float(point[0]), float(point[1])], "plane_angle": float(a), "restitution": eps,
            "friction": mu, "mismatch": mismatch}


def joint_departures(
    spec: Mapping[str, Any], pair: tuple[int, int], poses: Sequence[Sequence[float]], impact_index: int,
    fits: Sequence[DepartureFit], rest: Mapping[int, Any], *, threads: int | None = None, seed: int = 0,
    max_evals: int = 400, cancel: Any = None,
) -> dict[str, Any] | None:
    """Refine the departures of both vehicles together: one simulation of the two from their
    impact poses with the six post-impulse values (speed, course, yaw rate each) unknown, so
    that contacts after the impulse are simulated too; least squares on the rest-pose
    residuals (targets: each fit's rotation hypothesis). The case's explicit impact stays in
    place: with post-impulse velocities the bodies separate at its point, so it exchanges no
    impulse and only marks the pair as separating, as after the real impulse.

    Returns ``{"speed", "course", "yaw_rate"}`` (per vehicle), ``"rms"`` (rest residual in
    tolerances) and ``"evaluations"``, or None when the case has no explicit impact.
    """
    from . import engine

    base = copy.deepcopy(dict(spec))
    base.setdefault("options", {})["record"] = False
    imp = base["impacts"][impact_index]
    imp["restitution"] = 0.0
    imp["friction"] = 0.0
    paths, lower, upper, start, targets = [], [], [], [], []
    for i, k in enumerate(pair):
        f = fits[i]
        init = base["vehicles"][k]["initial"]
        init.update(x=float(poses[i][0]), y=float(poses[i][1]), heading=float(poses[i][2]))
        for name, value, lo, hi in (("speed", f.speed, 0.0, max(3.0 * f.speed, 10.0)),
                                    ("course", f.course, f.course - math.pi / 2, f.course + math.pi / 2),
                                    ("yaw_rate", f.yaw_rate, -10.0, 10.0)):
            paths.append(f"vehicles[{k}].initial.{name}")
            lower.append(lo)
            upper.append(hi)
            start.append(min(max(value, lo), hi))
        e = rest[k]
        psi_target = float(poses[i][2]) + (f.rotation if f.rotation is not None else 0.0)
        targets.append((k, e.position, psi_target if e.heading is not None else None, e.tolerance))

    def residuals(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        out = engine.batch(base, paths, X, threads=threads, cancel=cancel)
        pose = np.asarray(out["rest_pose"])
        cols = []
        for k, pos, psi, tol in targets:
            cols += [(pose[:, k, 0] - pos[0]) / tol.position, (pose[:, k, 1] - pos[1]) / tol.position]
            if psi is not None:
                cols.append((pose[:, k, 2] - psi) / tol.heading)
        R = np.column_stack(cols)
        bad = np.asarray(out["status"]) >= 2
        R[bad] = 1e3
        return np.sum(R**2, axis=1) / R.shape[1], R

    opt = rest_pose_least_squares(residuals, lower, upper, start, max_evals=max_evals)
    x = opt.x
    return {"speed": [float(x[0]), float(x[3])], "course": [float(x[1]), float(x[4])],
            "yaw_rate": [float(x[2]), float(x[5])], "rms": float(math.sqrt(opt.f)), "evaluations": opt.evaluations}


# --------------------------------------------------------------------------------------
# from a case
# --------------------------------------------------------------------------------------

#: Standard deviations used when a case gives no uncertainty for an input.
DEFAULT_SD = {
    "mass_fraction": 0.03,            # loaded mass: occupants, cargo, fuel (±3 %)
    "approach": math.radians(2.0),    # pre-impact direction from road geometry / marks
}


def _case_sd(case: Any, path: str) -> float | None:
    """σ of a parameter from the case's `uncertain` (or `free` prior) section."""
    for section in ("uncertain", "free"):
        for item in getattr(case, section, None) or []:
            if item.path.replace(" ", "") != path:
                continue
            dist = item.distribution if section == "uncertain" else item.prior
            if dist is None:
                continue
            if dist.sd is not None:
                return float(dist.sd)
            if dist.low is not None and dist.high is not None:
                # uniform / triangular: σ of a uniform over [low, high]
                return (float(dist.high) - float(dist.low)) / math.sqrt(12.0)
    return None


@dataclass
class _ImpactConfiguration:
    pair: tuple[int, int]
    poses: list[tuple[float, float, float]]
    approach: list[float]
    yaw_rates: list[float]
    point: tuple[float, float] | None
    time: float
    lengths: list[float]
    #: contact-plane angle of an explicit impact, and its index in `impacts`
    plane_angle: float | None = None
    impact_index: int | None = None


def _impact_configuration(case: Any, spec: Mapping[str, Any], cancel: Any = None) -> _ImpactConfiguration:
    """Body indices, impact poses, approach directions and yaw rates, impulse point, impact
    time and path lengths up to the impact.

    An explicit vehicle–vehicle impact at t ≈ 0: the initial state and the impact's point.
    Otherwise the first vehicle–vehicle impact of a nominal simulation.
    """
    from . import engine

    pair = None
    for index, imp in enumerate(spec.get("impacts") or []):
        partner = imp.get("partner") or {}
        if "vehicle" in partner:
            pair = (int(imp["vehicle"]), int(partner["vehicle"]))
            if float(imp.get("time", 0.0)) <= 0.5 * float((spec.get("options") or {}).get("dt", 0.002)):
                poses, approach, rates = [], [], []
                for k in pair:
                    init = spec["vehicles"][k]["initial"]
                    poses.append((float(init["x"]), float(init["y"]), float(init["heading"])))
                    course = init.get("course")
                    approach.append(float(course if course is not None else init["heading"]))
                    rates.append(float(init.get("yaw_rate") or 0.0))
                point = (float(imp["point"][0]), float(imp["point"][1]))
                return _ImpactConfiguration(pair, poses, approach, rates, point, 0.0, [0.0, 0.0],
                                            float(imp["plane_angle"]), index)
            break
    result = engine.simulate(spec, cancel=cancel)
    for rec in result.impacts:
        partner = rec.get("partner") or {}
        if "vehicle" not in partner:
            continue
        if pair is not None and {int(rec["vehicle"]), int(partner["vehicle"])} != set(pair):
            continue
        bodies = {int(b["vehicle"]): b for b in rec["bodies"]}
        pair = (int(rec["vehicle"]), int(partner["vehicle"]))
        poses = [tuple(float(c) for c in bodies[k]["pose"]) for k in pair]
        approach = [math.atan2(bodies[k]["velocity_before"][1], bodies[k]["velocity_before"][0]) for k in pair]
        rates = [float(bodies[k]["velocity_before"][2]) for k in pair]
        t = float(rec["time"])
        lengths = []
        hist = result.history
        for k in pair:
            if hist and len(hist.get("time", [])) > 1:
                time = np.asarray(hist["time"])
                xy = np.asarray(hist["pose"])[k, :, :2]
                seg = np.hypot(*np.diff(xy, axis=0).T)
                cum = np.concatenate([[0.0], np.cumsum(seg)])
                lengths.append(float(np.interp(t, time, cum)))
            else:
                lengths.append(0.0)
        return _ImpactConfiguration(pair, poses, approach, rates, (float(rec["point"][0]), float(rec["point"][1])),
                                    t, lengths)
    raise ValueError("the case's nominal simulation has no vehicle-vehicle impact; place one "
                     "(`impacts:`) or start the vehicles so that they collide")


def lever_arm_consistency(lever_arms: Callable[[Sequence[float]], tuple[list[float], Any]], x: Sequence[float],
                          residual: Sequence[float], fits: Sequence[DepartureFit]) -> float:
    """Mahalanobis distance² of the two lever-arm mismatches from zero, with their first-order
    covariance from the departure fits' covariances (central differences of ``lever_arms`` in
    the six departure values); ∞ where it is not defined (no impulse point, a singular or
    non-finite covariance)."""
    r = np.asarray(residual, dtype=float)
    if not np.all(np.isfinite(r)) or not np.any(r):
        return math.inf if not np.all(np.isfinite(r)) else 0.0
    cov = np.zeros((6, 6))
    for i, f in enumerate(fits):
        c = np.asarray(f.covariance, dtype=float)
        n = c.shape[0]  # 3, or 2 without a rest heading (yaw rate held at 0)
        cov[3 * i:3 * i + n, 3 * i:3 * i + n] = c
    jac = np.zeros((2, 6))
    for j in range(6):
        h = 1e-6 * max(abs(float(x[j])), 1.0)
        up, dn = list(x), list(x)
        up[j] += h
        dn[j] -= h
        jac[:, j] = (np.asarray(lever_arms(up)[0]) - np.asarray(lever_arms(dn)[0])) / (2.0 * h)
    s = jac @ cov @ jac.T
    if not np.all(np.isfinite(s)) or np.linalg.cond(s) > 1e12:
        return math.inf
    return float(r @ np.linalg.solve(s, r))


def colm_from_case(
    case: Any,
    *,
    post_impact: str = "simulate",
    n_samples: int = 20000,
    seed: int = 0,
    confidence: float = 0.95,
    threads: int | None = None,
    sd_mass: Sequence[float] | None = None,
    sd_approach: Sequence[float] | None = None,
    spec: Mapping[str, Any] | None = None,
    joint: int = 2,
    cancel: Any = None,
) -> ColmResult:
    """COLM speed windows for the first two-vehicle impact of a case.

    Impact poses and approach directions: the vehicles' initial poses and courses when the
    case places an explicit vehicle–vehicle impact at t = 0, else the first impact of a
    nominal simulation. Departures: ``post_impact="simulate"`` fits each vehicle's
    post-impact motion to its rest evidence (:func:`departure_from_rest`); ``"slide"`` takes
    a straight slide from the impact to the rest position with the drag factor of the road
    μ, the vehicle's brake factor at the impact and the grade along the slide.

    Standard deviations: rest tolerances from the evidence; masses and approach directions
    from the case's ``uncertain`` section (or a ``free`` prior) on ``vehicles[i].mass`` and
    ``vehicles[i].initial.course``/``heading``, else :data:`DEFAULT_SD`; the arguments
    override both. ``spec``: the compiled spec to use instead of compiling ``case`` (e.g.
    with free parameters at their start values). ``joint``: how many of the best rotation
    hypotheses are refined with both vehicles in one post-impact simulation
    (:func:`joint_departures`, explicit impacts only), which catches contacts after the
    impulse that the vehicles-alone fits miss. ``cancel``: a :class:`~crashrecon.engine.CancelToken`
    passed to every engine call; once cancelled, the next call raises
    :class:`~crashrecon.engine.Cancelled` (a calculation not cancelled is unchanged).
    """
    if spec is None:
        from .compile import compile_case

        spec = compile_case(case)
    config = _impact_configuration(case, spec, cancel)
    pair, poses, approach, t_impact, lengths = config.pair, config.poses, config.approach, config.time, config.lengths
    rest = {int(e.vehicle): e for e in case.evidence.rest}
    missing = [k for k in pair if k not in rest]
    if missing:
        names = ", ".join(case.vehicle_name(k) for k in missing)
        raise ValueError(f"COLM needs the rest position of both vehicles; the evidence has none for {names}")
    mass = tuple(float(spec["vehicles"][k]["mass"]) for k in pair)
    s_mass = list(sd_mass) if sd_mass is not None else [
        _case_sd(case, f"vehicles[{k}].mass") or DEFAULT_SD["mass_fraction"] * mass[i] for i, k in enumerate(pair)]
    s_appr = list(sd_approach) if sd_approach is not None else [
        _case_sd(case, f"vehicles[{k}].initial.course") or _case_sd(case, f"vehicles[{k}].initial.heading")
        or DEFAULT_SD["approach"] for k in pair]
    departures: list[DepartureFit] = []
    warnings: list[str] = []
    hypotheses: list[dict[str, Any]] = []
    simulations = 0
    if post_impact == "simulate":
        from . import engine

        inertia = [float(engine.geometry(spec)["vehicles"][k]["yaw_inertia"]) for k in pair]
        # rotation hypotheses are fitted lazily: the least rotations first, one more per
        # vehicle while no combination is consistent with angular momentum
        candidates: list[list[DepartureFit]] = [[], []]
        best_any: list[DepartureFit | None] = [None, None]
        tried = [0, 0]
        n_rot = [ROTATION_HYPOTHESES if rest[k].heading is not None else 1 for k in pair]

        def add(i: int) -> None:
            nonlocal simulations
            k = pair[i]
            e = rest[k]
            fits = departure_fits(spec, k, poses[i], e.position, e.heading,
                                  position_tolerance=e.tolerance.position, heading_tolerance=e.tolerance.heading,
                                  time_offset=t_impact, distance_offset=lengths[i], threads=threads,
                                  seed=seed + 101 * i, rotations=[tried[i]], keep_all=True, cancel=cancel)
            tried[i] += 1
            simulations += fits.evaluations
            for f in fits:
                if f.within_tolerance:
                    candidates[i].append(f)
                if best_any[i] is None or f.objective < best_any[i].objective:
                    best_any[i] = f

        def combine() -> None:
            hypotheses.clear()
            lists = [candidates[i] or [best_any[i]] for i in (0, 1)]
            for f1 in lists[0]:
                for f2 in lists[1]:
                    hypotheses.append(_hypothesis(f1, f2))

        def lever_arms(x: Sequence[float]) -> tuple[list[float], tuple[float, float]]:
            # x = (speed, course, yaw rate) after the impact, vehicle 1 then vehicle 2
            v1, v2 = momentum_speeds(mass[0], mass[1], approach[0], approach[1], x[1], x[4], x[0], x[3])
            residual = []
            for i, v in enumerate((v1, v2)):
                before = (v * math.cos(approach[i]), v * math.sin(approach[i]))
                after = (x[3 * i] * math.cos(x[3 * i + 1]), x[3 * i] * math.sin(x[3 * i + 1]))
                residual.append(angular_momentum_residual(mass[i], inertia[i], poses[i][:2], config.point,
                                                          before, config.yaw_rates[i], after, x[3 * i + 2])
                                if config.point is not None else 0.0)
            return residual, (v1, v2)

        def _hypothesis(f1: DepartureFit, f2: DepartureFit) -> dict[str, Any]:
            x = [f1.speed, f1.course, f1.yaw_rate, f2.speed, f2.course, f2.yaw_rate]
            residual, (v1, v2) = lever_arms(x)
            score = sum(abs(r) for r in residual)
            consistency = lever_arm_consistency(lever_arms, x, residual, (f1, f2))
            seed_values = state = None
            if config.point is not None and config.plane_angle is not None and math.isfinite(v1 + v2):
                state = (list(mass), list(inertia), [list(p) for p in poses],
                         [(v * math.cos(a), v * math.sin(a)) for v, a in ((v1, approach[0]), (v2, approach[1]))],
                         list(config.yaw_rates),
                         [(f.speed * math.cos(f.course), f.speed * math.sin(f.course)) for f in (f1, f2)],
                         [f1.yaw_rate, f2.yaw_rate], list(config.point))
                seed_values = impact_seed(*state, plane_angle=config.plane_angle)
            return {"rotations": [f1.rotation, f2.rotation], "speeds": [v1, v2], "lever_arm_residual": residual,
                    "score": score if math.isfinite(score) else math.inf,
                    "lever_arm_distance": consistency if math.isfinite(consistency) else None,
                    "impact_seed": seed_values,
                    "departures_state": state, "fits": (f1, f2)}

        add(0)
        add(1)
        while True:
            combine()
            if any(_positive(h) and _consistent(h) for h in hypotheses):
                break
            more = [i for i in (0, 1) if tried[i] < n_rot[i]]
            if not more:
                break
            for i in more:
                add(i)
        # positive speeds first, then the combinations consistent with angular momentum, then
        # the least mismatch
        hypotheses.sort(key=lambda h: (not _positive(h), not _consistent(h), h["score"]))
        if joint and config.impact_index is not None:
            # the best hypotheses again, both vehicles in one simulation (contacts after the
            # impulse included); a refined hypothesis that meets the rest poses comes first
            for h in hypotheses[:joint]:
                jd = joint_departures(spec, pair, poses, config.impact_index, h["fits"], rest, threads=threads,
                                      seed=seed, cancel=cancel)
                simulations += jd["evaluations"]
                h["joint_rms"] = jd["rms"]
                if jd["rms"] > 1.0:
                    continue
                fits = []
                for i, f in enumerate(h["fits"]):
                    g = copy.copy(f)
                    g.speed, g.course, g.yaw_rate = jd["speed"][i], jd["course"][i], jd["yaw_rate"][i]
                    fits.append(g)
                refined = _hypothesis(*fits)
                refined["joint_rms"] = jd["rms"]
                h.update(refined)
            hypotheses.sort(key=lambda h: (not _positive(h), h.get("joint_rms", math.inf) > 1.0, not _consistent(h),
                                           h["score"]))
        departures = list(hypotheses[0]["fits"])
        if len(hypotheses) > 1:
            warnings.append(
                f"{len(hypotheses)} combinations of post-impact rotations meet the rest poses; chosen by angular "
                f"momentum about the impulse point (lever-arm mismatch {hypotheses[0]['score']:.2f} m, "
                f"{_within(hypotheses[0])}; next {hypotheses[1]['score']:.2f} m, {_within(hypotheses[1])})")
        elif hypotheses and not _consistent(hypotheses[0]):
            warnings.append(
                f"no combination of post-impact rotations is consistent with angular momentum about the impulse "
                f"point (least lever-arm mismatch {hypotheses[0]['score']:.2f} m, {_within(hypotheses[0])})")
        for f in departures:
            warnings += f.warnings
        sd_dep = tuple(float(d.sd[1]) for d in departures)
        corr = {}
        for i, d in enumerate(departures):
            corr[(f"v{i + 1}_after", f"phi{i + 1}")] = float(d.covariance[0, 1])
        inputs = ColmInputs(
            mass=mass, approach=tuple(approach), departure=tuple(d.course for d in departures),
            speed_after=tuple(d.speed for d in departures),
            sd_mass=tuple(s_mass), sd_approach=tuple(s_appr), sd_departure=sd_dep,
            sd_speed_after=tuple(float(d.sd[0]) for d in departures), correlations=corr,
            yaw_inertia=tuple(inertia), yaw_rate_after=tuple(d.yaw_rate for d in departures),
        )
    elif post_impact == "slide":
        mu = float(spec["road"]["mu"])
        grade = spec["road"].get("grade")
        slides, dirs, sd_dir = [], [], []
        for i, k in enumerate(pair):
            e = rest[k]
            x0, y0, _ = poses[i]
            d = math.hypot(e.position[0] - x0, e.position[1] - y0)
            direction = math.atan2(e.position[1] - y0, e.position[0] - x0)
            brake = _brake_at(spec["vehicles"][k], t_impact)
            g = grade_along(grade["angle"], grade["downhill_direction"], direction) if grade else 0.0
            slides.append(SlideToStop(d, mu, brake, g, sd_distance=e.tolerance.position, sd_mu=0.05 * mu))
            dirs.append(direction)
            sd_dir.append(math.atan2(e.tolerance.position, max(d, 1e-3)))
            if brake <= 0:
                raise ValueError(f"{case.vehicle_name(k)} is not braked after the impact: a slide to stop needs a drag "
                                 "factor; use the post-impact simulation instead")
        warnings.append("slide to stop: straight slides with the departure direction towards the rest position; "
                        "rotation after the impact is ignored (use the post-impact simulation for spinning vehicles)")
        inputs = ColmInputs(mass=mass, approach=tuple(approach), departure=tuple(dirs), slide=tuple(slides),
                            sd_mass=tuple(s_mass), sd_approach=tuple(s_appr), sd_departure=tuple(sd_dir))
    else:
        raise ValueError(f"post_impact must be 'simulate' or 'slide', got {post_impact!r}")
    result = solve_colm(inputs, n_samples=n_samples, seed=seed, confidence=confidence)
    result.warnings = warnings + result.warnings
    result.departures = departures
    result.vehicles = pair
    result.hypotheses = [{k: v for k, v in h.items() if k != "fits"} for h in hypotheses]
    result.simulations = simulations
    result.impact_index = config.impact_index
    return result


def _brake_at(vehicle: Mapping[str, Any], t: float) -> float:
    """Mean brake factor of the four wheels at time ``t`` (time-based inputs)."""
    brakes = (vehicle.get("inputs") or {}).get("brake") or []
    if not brakes:
        return 0.0
    values = [float(np.interp(t, b["at"], b["value"])) for b in brakes]
    if len(values) == 1:
        return values[0]
    return float(np.mean(values))
