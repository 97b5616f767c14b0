"""Time–distance and avoidance analysis: where each vehicle was before the impact, when the
hazard became perceptible, and whether braking after a perception–reaction time would have
avoided the crash (``docs/avoidance.md``).

The positions come from the simulated trajectory of the case (``crashrecon.engine.simulate``):
for each vehicle the distance along its CG path to where it was at the impact, and its speed,
for every recorded time; before t = 0 of the simulation a vehicle is extended backwards at its
initial speed (the case starts some way into the approach).

The counterfactuals are closed forms of straight braking at a constant deceleration
``a = mu_b * g`` (level road) from the speed ``v`` at perception, braking starting a reaction
time ``t_r`` after perception, with ``d`` the distance from the perception position to the
impact position:

    stopping distance     S = v t_r + v² / (2 a)                     (avoided iff d ≥ S)
    speed at the impact   v_i = sqrt(v² − 2 a (d − v t_r))           (d > v t_r, else v_i = v)

The Monte Carlo of uncertain inputs (reaction time, braking friction, speed, perception
distance) evaluates these closed forms on numpy arrays: the counterfactual pre-impact phase is
straight braking, for which they are exact, so no further simulation is needed; the
simulation is run once, for the time–distance history. (``crashrecon.engine.batch`` would
be the tool where the pre-impact phase needs the full dynamics — braking in a curve,
steering — but its summaries hold no position-at-time, and 10,000 simulations do not fit the
10 s target on two cores.)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from .engine import G  # the core's gravity, m/s²
from .errors import CrashreconError

__all__ = [
    "PRT_PRESETS",
    "AvoidanceResult",
    "Hazard",
    "PerceptionReaction",
    "analyse",
    "analyse_case_section",
    "html_sections",
    "impact_speed",
    "stopping_distance",
    "trajectories",
]


# --------------------------------------------------------------------------------------
# closed forms
# --------------------------------------------------------------------------------------


def stopping_distance(v: Any, t_r: Any, a: Any) -> Any:
    """S = v t_r + v² / (2 a): distance travelled from perception to standstill (m)."""
    v, t_r, a = np.asarray(v, float), np.asarray(t_r, float), np.asarray(a, float)
    return v * t_r + v * v / (2.0 * a)


def impact_speed(v: Any, t_r: Any, a: Any, d: Any) -> Any:
    """Speed on reaching a point ``d`` ahead of the perception position when braking at
    ``a`` starts ``t_r`` after perception: v (if d ≤ v t_r), sqrt(v² − 2 a (d − v t_r)), or
    0 if the vehicle stops first (m/s)."""
    v, t_r, a, d = (np.asarray(x, float) for x in (v, t_r, a, d))
    braking = np.maximum(d - v * t_r, 0.0)
    # v_i² = v² − 2 a (d − v t_r) while braking, never below 0 (stopped short)
    return np.sqrt(np.maximum(v * v - 2.0 * a * braking, 0.0))


# --------------------------------------------------------------------------------------
# perception–reaction time
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class PerceptionReaction:
    """A perception–reaction time distribution (s) with the source of its figures."""

    name: str
    sample: Callable[[np.random.Generator, int], np.ndarray]
    median: float
    description: str
    source: str

    def quantile_text(self, rng_seed: int = 0) -> str:
        """5 / 50 / 95 % quantiles, for tables."""
        x = self.sample(np.random.default_rng(rng_seed), 20000)
        q = np.quantile(x, [0.05, 0.5, 0.95])
        return f"{q[0]:.2f} / {q[1]:.2f} / {q[2]:.2f} s"


def _lognormal_median_quantile(median: float, value: float, z: float) -> tuple[float, float]:
    # ln T ~ N(m, s²): m = ln median, s = ln(value / median) / z
    return math.log(median), math.log(value / median) / z


def _lognormal_mean_quantile(mean: float, value: float, z: float) -> tuple[float, float]:
    # mean = exp(m + s²/2), quantile = exp(m + z s): s² / 2 − z s + ln(value / mean) = 0
    c = math.log(value / mean)
    s = z - math.sqrt(z * z - 2.0 * c)
    return math.log(mean) - 0.5 * s * s, s


def _lognormal(m: float, s: float) -> Callable[[np.random.Generator, int], np.ndarray]:
    return lambda rng, n: rng.lognormal(m, s, n)


def _preset_lognormal(name: str, m: float, s: float, description: str, source: str) -> PerceptionReaction:
    return PerceptionReaction(name, _lognormal(m, s), math.exp(m), description, source)


_Z95, _Z85 = 1.6448536269514722, 1.0364333894937898
_OLSON = _lognormal_median_quantile(1.1, 1.6, _Z95)
_LERNER = _lognormal_mean_quantile(1.5, 1.9, _Z85)

#: Presets: lognormal fits to published central values and upper percentiles, or the
#: published single values. docs/avoidance.md gives the figures, the sources and their limits.
PRT_PRESETS: dict[str, PerceptionReaction] = {p.name: p for p in (
    _preset_lognormal("olson-sivak-1986", *_OLSON,
                      "unexpected object in the lane, alert drivers on a test road: 1.1 s typical, 1.6 s 95th percentile "
                      "(lognormal through both)",
                      "Olson & Sivak (1986), Perception-response time to unexpected roadway hazards, Human Factors 28(1); "
                      "figures as quoted by Green, 'Let's get real about perception-response time' (visualexpert.com)"),
    _preset_lognormal("lerner-1993", *_LERNER,
                      "unsuspecting drivers on public roads, barrel rolled into the path: mean 1.5 s, 85th percentile 1.9 s "
                      "(lognormal with that mean and percentile)",
                      "Lerner (1993), Brake perception-reaction times of older and younger drivers, Proc. HFES 37(2), 206-210"),
    PerceptionReaction("green-2000-expected", lambda rng, n: rng.uniform(0.70, 0.75, n), 0.725,
                       "fully expected signal: 0.70-0.75 s (uniform over the stated range; no spread published)",
                       "Green (2000), 'How long does it take to stop?', Transportation Human Factors 2(3), 195-216"),
    PerceptionReaction("green-2000-unexpected", lambda rng, n: np.full(n, 1.25), 1.25,
                       "unexpected but common signal (lead car's brake lights): about 1.25 s (a single value)",
                       "Green (2000), 'How long does it take to stop?', Transportation Human Factors 2(3), 195-216"),
    PerceptionReaction("green-2000-surprise", lambda rng, n: np.full(n, 1.5), 1.5,
                       "surprise event (object suddenly moving into the path): about 1.5 s (a single value)",
                       "Green (2000), 'How long does it take to stop?', Transportation Human Factors 2(3), 195-216"),
)}

DEFAULT_PRT = "lerner-1993"


def fixed_prt(seconds: float) -> PerceptionReaction:
    """A perception–reaction time without spread (the user's value)."""
    return PerceptionReaction(f"fixed {seconds:g} s", lambda rng, n: np.full(n, seconds), seconds,
                              f"{seconds:g} s, given by the user", "user input")


def uniform_prt(low: float, high: float) -> PerceptionReaction:
    """A uniform perception–reaction time between ``low`` and ``high`` (the user's range)."""
    return PerceptionReaction(f"uniform {low:g}-{high:g} s", lambda rng, n: rng.uniform(low, high, n), 0.5 * (low + high),
                              f"uniform {low:g}-{high:g} s, given by the user", "user input")


# --------------------------------------------------------------------------------------
# hazard and trajectories
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Hazard:
    """When the hazard became perceptible to the driver of the assessed vehicle.

    Exactly one of: ``point`` (the vehicle's CG passed closest to it), ``time`` (simulation
    time, s), ``distance`` (m before the impact position, along the path), ``sight_line``
    (two points: the moment the CG of ``crossed_by`` crossed the segment between them).
    ``distance_tolerance`` (± m, uniform) expresses how well the perception position is known.
    """

    point: Optional[tuple[float, float]] = None
    time: Optional[float] = None
    distance: Optional[float] = None
    sight_line: Optional[tuple[tuple[float, float], tuple[float, float]]] = None
    crossed_by: Optional[int] = None
    distance_tolerance: float = 0.0

    def describe(self) -> str:
        """One line for tables."""
        if self.point is not None:
            return f"the CG passed the point ({self.point[0]:.2f}, {self.point[1]:.2f}) m"
        if self.time is not None:
            return f"t = {self.time:.2f} s (simulation time)"
        if self.distance is not None:
            return f"{self.distance:.1f} m before the impact position"
        (x1, y1), (x2, y2) = self.sight_line  # type: ignore[misc]
        return f"vehicle {self.crossed_by} crossed the sight line ({x1:.1f}, {y1:.1f})-({x2:.1f}, {y2:.1f}) m"


@dataclass
class Trajectory:
    """One vehicle before (and just after) the impact: time (s), XY (m), speed (m/s), path s (m)."""

    name: str
    time: np.ndarray
    xy: np.ndarray
    speed: np.ndarray
    s: np.ndarray

    def at(self, t: float) -> tuple[float, float]:
        """(path position, speed) at time ``t``."""
        return float(np.interp(t, self.time, self.s)), float(np.interp(t, self.time, self.speed))


def trajectories(result: Any, names: Sequence[str], t_end: float, t_start: float) -> list[Trajectory]:
    """Each vehicle's recorded path up to ``t_end``, extended back to ``t_start`` (< 0) at its
    initial speed and heading of travel."""
    h = result.history
    time = np.asarray(h["time"], float)
    if time.size < 2:
        raise CrashreconError("the simulation recorded no time history (simulation.record must be true)")
    keep = time <= t_end + 1e-9
    out = []
    for v, name in enumerate(names):
        pose = np.asarray(h["pose"][v], float)[keep]
        vel = np.asarray(h["velocity"][v], float)[keep]
        t = time[keep]
        speed = np.hypot(vel[:, 0], vel[:, 1])
        xy = pose[:, :2]
        step = np.hypot(np.diff(xy[:, 0]), np.diff(xy[:, 1]))
        s = np.concatenate([[0.0], np.cumsum(step)])
        if t_start < t[0]:
            # before the start: straight at the initial velocity
            direction = vel[0, :2] / speed[0] if speed[0] > 1e-9 else np.array([math.cos(pose[0, 2]), math.sin(pose[0, 2])])
            step = float(t[1] - t[0]) if t.size > 1 else 0.01
            back = t[0] - step * np.arange(math.ceil((t[0] - t_start) / step), 0, -1)
            dt = back - t[0]
            t = np.concatenate([back, t])
            xy = np.concatenate([xy[0] + np.outer(dt * speed[0], direction), xy])
            s = np.concatenate([dt * speed[0], s])
            speed = np.concatenate([np.full(back.size, speed[0]), speed])
        out.append(Trajectory(name, t, xy, speed, s))
    return out


def _first_impact(result: Any, vehicle: int) -> Mapping[str, Any]:
    for imp in result.impacts:
        partner = imp.get("partner") or {}
        if int(imp["vehicle"]) == vehicle or partner.get("vehicle") == vehicle:
            return imp
    raise CrashreconError(f"vehicle {vehicle} has no impact in the simulation: there is nothing to avoid")


def _perception_time(hazard: Hazard, trajs: list[Trajectory], vehicle: int, t_impact: float) -> float:
    a = trajs[vehicle]
    before = a.time <= t_impact
    if hazard.time is not None:
        if hazard.time >= t_impact:
            raise CrashreconError(f"hazard time {hazard.time:g} s is not before the impact (t = {t_impact:.3f} s)")
        return hazard.time
    if hazard.distance is not None:
        s_i = a.at(t_impact)[0]
        target = s_i - hazard.distance
        if target < a.s[0]:
            raise CrashreconError(f"hazard distance {hazard.distance:g} m reaches back beyond the analysed approach")
        return float(np.interp(target, a.s[before], a.time[before]))
    if hazard.point is not None:
        d2 = np.sum((a.xy[before] - np.asarray(hazard.point)) ** 2, axis=1)
        i = int(np.argmin(d2))
        if math.sqrt(d2[i]) > 5.0:
            raise CrashreconError(f"hazard point lies {math.sqrt(d2[i]):.1f} m from the path of the vehicle "
                                  "(expected a point on its path, within 5 m)")
        return float(a.time[before][i])
    (p, q) = np.asarray(hazard.sight_line, float)
    b = trajs[hazard.crossed_by if hazard.crossed_by is not None else 1 - vehicle]
    sel = b.time <= t_impact
    xy, t = b.xy[sel], b.time[sel]
    # side of the line for each sample: sign of (q − p) × (x − p); a change is a crossing
    side = (q[0] - p[0]) * (xy[:, 1] - p[1]) - (q[1] - p[1]) * (xy[:, 0] - p[0])
    for k in range(side.size - 1):
        if side[k] == 0 or side[k] * side[k + 1] < 0:
            f = 0.0 if side[k] == 0 else side[k] / (side[k] - side[k + 1])
            x = xy[k] + f * (xy[k + 1] - xy[k])
            along = np.dot(x - p, q - p) / np.dot(q - p, q - p)
            if -1e-9 <= along <= 1 + 1e-9:
                return float(t[k] + f * (t[k + 1] - t[k]))
    raise CrashreconError("the crossing vehicle never crosses the sight line before the impact")


# --------------------------------------------------------------------------------------
# analysis
# --------------------------------------------------------------------------------------


@dataclass
class AvoidanceResult:
    """Everything the outputs show; SI throughout."""

    case_name: str
    names: list[str]
    vehicle: int
    hazard: Hazard
    prt: PerceptionReaction
    friction: tuple[float, float]
    speed_limit: Optional[float]
    t_impact: float
    t_perception: float
    d_perception: float                 # path distance perception → impact position, m
    v_perception: float                 # simulated speed at perception, m/s
    v_impact_actual: float              # simulated speed just before the impact, m/s
    deterministic: dict[str, dict[str, float]]
    monte_carlo: dict[str, dict[str, float]]
    samples: int
    seed: int
    trajectories: list[Trajectory] = field(repr=False, default_factory=list)
    speed_sd: float = 0.0

    def summary(self) -> dict[str, Any]:
        """JSON-ready summary (SI plus km/h where a reader expects it)."""
        return {
            "case": self.case_name, "vehicle": self.vehicle, "vehicle_name": self.names[self.vehicle],
            "hazard": self.hazard.describe(), "impact_time_s": self.t_impact, "perception_time_s": self.t_perception,
            "time_perception_to_impact_s": self.t_impact - self.t_perception,
            "distance_perception_to_impact_m": self.d_perception, "speed_at_perception_m_s": self.v_perception,
            "speed_at_impact_simulated_m_s": self.v_impact_actual, "speed_limit_m_s": self.speed_limit,
            "perception_reaction": {"model": self.prt.name, "median_s": self.prt.median, "description": self.prt.description,
                                    "source": self.prt.source},
            "braking_friction": list(self.friction), "speed_sd_m_s": self.speed_sd,
            "distance_tolerance_m": self.hazard.distance_tolerance,
            "deterministic": self.deterministic, "monte_carlo": {"samples": self.samples, "seed": self.seed, **self.monte_carlo},
            "method": "closed-form straight braking at mu_b*g from the simulated speed at perception; Monte Carlo on numpy arrays",
        }


def _scenario(v: float, t_r: float, a: float, d: float) -> dict[str, float]:
    s = float(stopping_distance(v, t_r, a))
    vi = float(impact_speed(v, t_r, a, d))
    return {"speed_m_s": v, "reaction_s": t_r, "deceleration_m_s2": a, "stopping_distance_m": s,
            "margin_m": d - s, "avoided": bool(d >= s), "impact_speed_m_s": 0.0 if d >= s else vi}


def analyse(case: Any, result: Any, *, vehicle: int, hazard: Hazard, prt: PerceptionReaction,
            friction: tuple[float, float], speed_limit: Optional[float] = None, speed_sd: float = 0.0,
            samples: int = 10000, seed: int = 0) -> AvoidanceResult:
    """Time–distance history and avoidance counterfactuals of ``vehicle`` (see module doc).

    ``friction`` is the braking friction mu_b as (low, high), uniform (equal: fixed);
    ``speed_sd`` the standard deviation of the speed at perception (normal, m/s).
    """
    names = [case.vehicle_name(i) for i in range(len(case.vehicles))]
    if not 0 <= vehicle < len(names):
        raise CrashreconError(f"--vehicle: no vehicle {vehicle} (the case has {len(names)})")
    if hazard.sight_line is not None:
        other = hazard.crossed_by if hazard.crossed_by is not None else (1 - vehicle if len(names) == 2 else None)
        if other is None or not 0 <= other < len(names) or other == vehicle:
            raise CrashreconError("sight line: name the vehicle that crosses it (another vehicle of the case)")
        hazard = Hazard(sight_line=hazard.sight_line, crossed_by=other, distance_tolerance=hazard.distance_tolerance)
    imp = _first_impact(result, vehicle)
    t_i = float(imp["time"])
    body = next((b for b in imp.get("bodies", []) if b.get("vehicle") == vehicle), None)
    # how far back the time axis must reach: the perception time, or 10 s before the impact
    t_start = min(-0.0, t_i - 10.0)
    if hazard.time is not None:
        t_start = min(t_start, hazard.time - 1.0)
    trajs = trajectories(result, names, t_i + 0.5, t_start)
    t_p = _perception_time(hazard, trajs, vehicle, t_i)
    s_p, v_p = trajs[vehicle].at(t_p)
    s_i, _ = trajs[vehicle].at(t_i)
    d = s_i - s_p
    v_imp = float(math.hypot(*body["velocity_before"][:2])) if body else trajs[vehicle].at(t_i)[1]
    mu_lo, mu_hi = friction
    a_mid = 0.5 * (mu_lo + mu_hi) * G
    deterministic = {"actual_speed": _scenario(v_p, prt.median, a_mid, d)}
    if speed_limit is not None:
        deterministic["speed_limit"] = _scenario(min(speed_limit, v_p), prt.median, a_mid, d)
    # monte carlo on the closed forms
    rng = np.random.default_rng(seed)
    t_r = prt.sample(rng, samples)
    mu = rng.uniform(mu_lo, mu_hi, samples) if mu_hi > mu_lo else np.full(samples, mu_lo)
    a = mu * G
    v = np.maximum(v_p + speed_sd * rng.standard_normal(samples), 0.0) if speed_sd > 0 else np.full(samples, v_p)
    tol = hazard.distance_tolerance
    dist = np.maximum(d + rng.uniform(-tol, tol, samples), 0.0) if tol > 0 else np.full(samples, d)
    monte_carlo = {"actual_speed": _mc(v, t_r, a, dist)}
    if speed_limit is not None:
        # the same driver and road at the speed limit (never faster than actually driven)
        monte_carlo["speed_limit"] = _mc(np.minimum(speed_limit, v), t_r, a, dist)
    name = case.name or (case.source or "case")
    return AvoidanceResult(name, names, vehicle, hazard, prt, (mu_lo, mu_hi), speed_limit, t_i, t_p, d, v_p, v_imp,
                           deterministic, monte_carlo, samples, seed, trajs, speed_sd)


def analyse_case_section(case: Any, result: Any, *, samples: int = 10000, seed: int = 0) -> Optional[AvoidanceResult]:
    """The analysis the case's ``avoidance:`` section asks for (no command-line overrides:
    what the report of a case shows), or None when the case has none. The braking friction
    defaults to ``road.mu``."""
    section = getattr(case, "avoidance", None)
    if section is None:
        return None
    mu = list(section.friction) if section.friction is not None else [case.road.mu]
    return analyse(case, result, vehicle=int(section.vehicle), hazard=section.hazard.to_hazard(),
                   prt=section.prt_model(), friction=(float(mu[0]), float(mu[-1])), speed_limit=section.speed_limit,
                   speed_sd=float(section.speed_sd), samples=samples, seed=seed)


def _mc(v: np.ndarray, t_r: np.ndarray, a: np.ndarray, d: np.ndarray) -> dict[str, float]:
    s = stopping_distance(v, t_r, a)
    avoided = d >= s
    vi = np.where(avoided, 0.0, impact_speed(v, t_r, a, d))
    q = np.quantile(vi, [0.05, 0.5, 0.95])
    return {"p_avoid": float(avoided.mean()), "impact_speed_q05_m_s": float(q[0]), "impact_speed_median_m_s": float(q[1]),
            "impact_speed_q95_m_s": float(q[2]), "stopping_distance_median_m": float(np.median(s))}


# --------------------------------------------------------------------------------------
# outputs
# --------------------------------------------------------------------------------------


def counterfactual_curve(r: AvoidanceResult, v: float, n: int = 200) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(time relative to the impact, position relative to the impact position, speed) of the
    assessed vehicle braking at the median reaction time from speed ``v`` at perception."""
    a = 0.5 * (r.friction[0] + r.friction[1]) * G
    t_r = r.prt.median
    t_stop = t_r + v / a
    tau = np.linspace(0.0, t_stop, n)
    # x(τ) = v τ before braking, v t_r + v (τ − t_r) − a (τ − t_r)² / 2 after
    braking = np.maximum(tau - t_r, 0.0)
    x = v * tau - 0.5 * a * braking * braking
    speed = np.maximum(v - a * braking, 0.0)
    pos = x - r.d_perception
    # the curve ends where the vehicle reaches the impact position (it collides) or stops
    end = np.searchsorted(pos, 0.0) + 1 if pos[-1] > 0 else n
    return (r.t_perception - r.t_impact) + tau[:end], pos[:end], speed[:end]


def render_diagram(r: AvoidanceResult) -> bytes:
    """The time–distance diagram (top) and the speeds (bottom), PNG bytes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .output.report import _figure_png
    from .output.scene import vehicle_color

    fig = Figure(figsize=(9, 7.5), layout="constrained")
    FigureCanvasAgg(fig)
    ax, ax2 = fig.subplots(2, 1, sharex=True, height_ratios=[3, 2])
    t0 = r.t_impact
    lo = r.t_perception - t0 - 1.0
    for i, tr in enumerate(r.trajectories):
        s_i = tr.at(t0)[0]
        sel = tr.time - t0 >= lo
        ax.plot(tr.time[sel] - t0, tr.s[sel] - s_i, color=vehicle_color(i), lw=2, label=f"{tr.name} (simulated)")
        ax2.plot(tr.time[sel] - t0, tr.speed[sel] * 3.6, color=vehicle_color(i), lw=2, label=tr.name)
    tp, tr_end = r.t_perception - t0, r.t_perception - t0 + r.prt.median
    for a_ in (ax, ax2):
        a_.axvspan(tp, tr_end, color="#fde68a", alpha=0.5, lw=0)
        a_.axvline(tp, color="#b45309", ls="--", lw=1)
        a_.axvline(0.0, color="#b91c1c", lw=1)
        a_.grid(alpha=0.3)
    ax.text(tp, ax.get_ylim()[1], " perception", color="#b45309", va="top", fontsize=9)
    ax.text(tr_end, ax.get_ylim()[1] * 0.9, f" braking (after {r.prt.median:.2f} s)", color="#92400e", va="top", fontsize=9)
    cases = [("braking at perception + reaction", r.v_perception, "-.")]
    if r.speed_limit is not None and r.speed_limit < r.v_perception:
        cases.append((f"… at the speed limit ({r.speed_limit * 3.6:.0f} km/h)", r.speed_limit, ":"))
    for label, v, ls in cases:
        t, x, s = counterfactual_curve(r, v)
        c = vehicle_color(r.vehicle)
        ax.plot(t, x, ls=ls, color=c, lw=1.6, label=f"{r.names[r.vehicle]}: {label}")
        ax2.plot(t, s * 3.6, ls=ls, color=c, lw=1.6)
    ax.plot([0.0], [0.0], marker="*", ms=14, color="#b91c1c", ls="none", label="impact")
    ax.set_ylabel("position along path relative to the impact position (m)")
    ax.set_title(f"{r.case_name}: time–distance (t = 0 at the impact)")
    ax.legend(fontsize=8, loc="lower right")
    ax2.set_xlabel("time relative to the impact (s)")
    ax2.set_ylabel("speed (km/h)")
    ax2.legend(fontsize=8, loc="lower left")
    return _figure_png(fig)


def table_rows(r: AvoidanceResult, step: float = 0.1) -> list[dict[str, float]]:
    """Time–distance table: every ``step`` s from 1 s before perception to the impact."""
    t0 = r.t_impact
    times = np.arange(math.floor((r.t_perception - t0 - 1.0) / step) * step, 1e-9, step)
    rows = []
    for t in times:
        row: dict[str, float] = {"t_rel_impact_s": round(float(t), 6)}
        for i, tr in enumerate(r.trajectories):
            s, v = tr.at(t0 + t)
            row[f"v{i}_position_rel_impact_m"] = s - tr.at(t0)[0]
            row[f"v{i}_speed_m_s"] = v
        rows.append(row)
    return rows


def _km_h(x: float) -> str:
    return f"{x * 3.6:.1f} km/h"


def html_sections(r: AvoidanceResult, png: bytes, level: int = 2) -> list[str]:
    """The analysis as HTML blocks (inputs, counterfactuals, diagram) with headings of
    ``level``: the body of the standalone page and the avoidance section of the case report."""
    from html import escape

    from .output.report import _kv_table, _png_data_uri, _table

    s = r.summary()
    rows = []
    for key, label in (("actual_speed", f"as driven ({_km_h(r.v_perception)} at perception)"), ("speed_limit", "at the speed limit")):
        if key not in r.deterministic:
            continue
        det, mc = r.deterministic[key], r.monte_carlo[key]
        verdict = '<span class="pass">avoided</span>' if det["avoided"] else '<span class="fail">not avoided</span>'
        rows.append([f"<td>{escape(label)}</td>", f'<td class="num">{_km_h(det["speed_m_s"])}</td>',
                     f'<td class="num">{det["stopping_distance_m"]:.1f} m</td>', f'<td class="num">{det["margin_m"]:+.1f} m</td>',
                     f"<td>{verdict}</td>", f'<td class="num">{_km_h(det["impact_speed_m_s"])}</td>',
                     f'<td class="num">{100 * mc["p_avoid"]:.1f} %</td>',
                     f'<td class="num">{_km_h(mc["impact_speed_median_m_s"])} ({_km_h(mc["impact_speed_q05_m_s"])} … {_km_h(mc["impact_speed_q95_m_s"])})</td>'])
    counter = _table(["counterfactual", "speed", "stopping distance (median t<sub>r</sub>)", "margin d − S", "verdict",
                      "impact speed", "P(avoid), Monte Carlo", "impact speed, MC median (5 … 95 %)"], rows)
    inputs = _kv_table([
        ("assessed vehicle", escape(r.names[r.vehicle])),
        ("hazard perceptible when", escape(r.hazard.describe())),
        ("perception time", f"t = {r.t_perception:.2f} s, {r.t_impact - r.t_perception:.2f} s before the impact"),
        ("distance perception → impact", f"{r.d_perception:.1f} m (± {r.hazard.distance_tolerance:.1f} m)"),
        ("speed at perception (simulated)", f"{_km_h(r.v_perception)}" + (f" (sd {_km_h(r.speed_sd)})" if r.speed_sd else "")),
        ("speed at impact (simulated)", _km_h(r.v_impact_actual)),
        ("speed limit", _km_h(r.speed_limit) if r.speed_limit is not None else "–"),
        ("perception–reaction time", f"{escape(r.prt.name)}: {escape(r.prt.description)}; 5/50/95 %: {r.prt.quantile_text()}"),
        ("source", escape(r.prt.source)),
        ("braking friction μ<sub>b</sub>", f"{r.friction[0]:.2f} … {r.friction[1]:.2f} (uniform), a = μ<sub>b</sub> g"),
        ("Monte Carlo", f"{r.samples} samples, seed {r.seed}"),
    ])
    h = f"h{level}"
    return [
        f"<{h}>Inputs</{h}>", inputs,
        f"<{h}>Counterfactuals</{h}>", counter,
        "<p>Avoided means the vehicle stops before reaching the position where it was at the impact "
        "(S = v t<sub>r</sub> + v²/(2a) ≤ d); otherwise it reaches it at v<sub>i</sub> = √(v² − 2a(d − v t<sub>r</sub>)). "
        "The other vehicle is taken to follow its simulated path; whether it would have cleared the conflict point "
        "in time is not assessed.</p>",
        f"<{h}>Time–distance diagram</{h}>",
        f'<figure><img alt="time-distance diagram" src="{_png_data_uri(png)}"><figcaption>Positions along each CG path '
        "relative to the impact position; the shaded band is the median perception–reaction time; dashed: braking at "
        "perception + reaction.</figcaption></figure>",
    ]


def render_html(r: AvoidanceResult, png: bytes) -> str:
    """A standalone page in the style of the case report."""
    from html import escape

    from .output.report import _CSS

    body = [
        f"<h1>{escape(r.case_name)}: avoidance analysis</h1>",
        '<p class="muted">crashrecon avoidance · closed-form straight braking from the simulated speed at perception '
        "(docs/avoidance.md)</p>",
        *html_sections(r, png, level=2),
    ]
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"generator\" content=\"crashrecon\">\n"
            f"<title>{escape(r.case_name)} · avoidance</title>\n<style>{_CSS}</style>\n</head>\n<body>\n"
            + "\n".join(body) + "\n</body>\n</html>\n")


def write_outputs(r: AvoidanceResult, directory: Any) -> dict[str, Any]:
    """avoidance.png, avoidance.csv (time–distance table), avoidance.json, avoidance.html."""
    import csv
    import io
    import json
    from pathlib import Path

    from .output.atomic import write_bytes_atomic, write_text_atomic

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    png = render_diagram(r)
    rows = table_rows(r)
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (f"{v:.4f}" if isinstance(v, float) else v) for k, v in row.items()})
    html = render_html(r, png)
    doc = json.dumps(r.summary(), indent=2, ensure_ascii=False, allow_nan=False) + "\n"
    paths = {"diagram": out / "avoidance.png", "table": out / "avoidance.csv", "summary": out / "avoidance.json",
             "html": out / "avoidance.html"}
    write_bytes_atomic(paths["diagram"], png)
    write_text_atomic(paths["table"], buffer.getvalue())
    write_text_atomic(paths["summary"], doc)
    write_text_atomic(paths["html"], html)
    return paths
