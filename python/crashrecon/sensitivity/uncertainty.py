"""Uncertainty of a reconstruction: Monte Carlo of the outputs, posterior of the speeds.

**Inputs.** Uncertain inputs come from the case's ``uncertain`` section (a case path and a
distribution), from a study file's ``uncertain`` (a case path, or a study-B parameter key
whose *level* follows the distribution: ``collision_angle ~ normal(0, 2°)``), or — when
neither declares any — from study B's Table 2: every applicable parameter uniform over its
variation limits.

**Monte Carlo** (:func:`run_monte_carlo`): N samples of the inputs (inversion of seeded
uniforms), one engine batch, and the distributions of rest poses, rest times, Δv and
dissipated energy of each impact: mean, standard deviation, 2.5/5/50/95/97.5 % quantiles.

**Posterior** (:func:`run_posterior`): the free parameters of the case (priors: their
``prior`` within their ``bounds``, else uniform on the bounds) and, as nuisance
parameters, the uncertain inputs declared in the case or study file, conditioned on the
evidence with a Gaussian measurement model: a tolerance is ``tolerance_sigmas``
(default 2) standard deviations of the error of each coordinate, so

    log L = −½ Σ_items Σ_components (residual / (tolerance / k))²

over rest positions (x and y) and headings (wrapped), impact Δv, impact speeds and the
impulse point of an explicit impact. Evidence the batch summaries cannot evaluate
(intermediate positions, tire marks, speeds at other times) is listed as unused. EDR records
(``edr`` section): the Δv is a batch Δv term; the speeds and the brake onset need histories,
so each distinct particle is simulated once more with its history and their likelihood is
averaged over the trigger alignment window (:mod:`crashrecon.edr_evidence`). The
sampler is likelihood-tempered SMC (:mod:`.smc`) with every population one engine batch.
The impact speed of each vehicle is its initial speed when the simulation starts at the
impact, and otherwise its speed just before the first impact, simulated for each distinct
posterior particle. Results: medians, equal-tailed 90 % and 95 % credible intervals,
histograms, and a tornado of how each other parameter moves the speed (the posterior
median of the speed among the particles in the lowest and in the highest 20 % of that
parameter).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import CaseError, Problem
from .distributions import Distribution, from_spec, uniform
from .execution import STATUS_AT_REST, Runner, check_failures, failed, status_counts
from .metrics import wrap
from .parameters import STUDY_B, Parameter, Scene, apply_all, path_parameter
from .smc import SMCResult, smc
from .study import PreparedCase, Study, _display_unit

__all__ = [
    "MonteCarloResult",
    "PosteriorResult",
    "UncertainInput",
    "evidence_terms",
    "first_impact_speeds",
    "resolve_inputs",
    "run_monte_carlo",
    "run_posterior",
    "tornado",
]

#: Quantiles reported for every output.
QUANTILES = (0.025, 0.05, 0.5, 0.95, 0.975)

_BY_KEY = {p.key: p for p in STUDY_B}


@dataclass
class UncertainInput:
    """One sampled input: how its level changes the spec, and the level's distribution."""

    name: str
    parameter: Parameter
    distribution: Distribution
    #: "case", "study file" or "study B default"
    source: str

    @property
    def unit(self) -> str:
        """Display unit of the level."""
        return self.parameter.unit

    def describe(self) -> str:
        """The distribution in display units."""
        return self.distribution.describe(self.parameter.scale, self.parameter.unit)


def _case_path_parameter(case: Any, path: str, label: str | None, where: str) -> Parameter:
    from ..case import parameter_kind
    from ..compile import spec_paths

    try:
        _, kind = parameter_kind(path, None)
        paths = spec_paths(case, path)
    except ValueError as exc:
        raise CaseError([Problem(f"{where}.path", str(exc))], case.source) from None
    if not paths:
        raise CaseError([Problem(f"{where}.path", f"`{path}` cannot be varied through the engine's batch API")], case.source)
    unit, scale = _display_unit(kind)
    return path_parameter(paths, label=label or path, low=-math.inf, high=math.inf, mode="absolute", kind=kind,
                          key=path, unit=unit, scale=scale)


def resolve_inputs(prepared: PreparedCase, study: Study | None = None, *, defaults: bool = True) -> list[UncertainInput]:
    """The uncertain inputs of a prepared case (module doc); study B's defaults when
    nothing is declared and ``defaults``."""
    from ..case import parameter_kind
    from .study import _distribution

    study = study or Study()
    case = prepared.case
    out: list[UncertainInput] = []
    for i, item in enumerate(case.uncertain):
        p = _case_path_parameter(case, item.path, item.label, f"uncertain[{i}]")
        out.append(UncertainInput(item.label or item.path, p, from_spec(item.distribution), "case"))
    problems: list[Problem] = []
    for item in study.uncertain:
        if "parameter" in item:
            p = _BY_KEY[item["parameter"]]
            why = p.why_not(prepared.spec, prepared.frame)
            if why:
                problems.append(Problem(f"uncertain: {p.key}", f"does not apply to {prepared.name}: {why}"))
                continue
            out.append(UncertainInput(item.get("label") or p.title, p, from_spec(item["distribution"]), "study file"))
        else:
            p = _case_path_parameter(case, item["path"], item.get("label"), item["where"])
            _, kind = parameter_kind(item["path"], None)
            dist = _distribution(item["raw_distribution"], kind, f"{item['where']}.distribution", problems)
            if dist is not None:
                out.append(UncertainInput(item.get("label") or item["path"], p, from_spec(dist), "study file"))
    if problems:
        raise CaseError(problems, study.source)
    if not out and defaults:
        for p in STUDY_B:
            if p.why_not(prepared.spec, prepared.frame) or p.key in study.disabled:
                continue
            lo, hi = study.ranges.get(p.key, (p.low, p.high))
            out.append(UncertainInput(p.title, p.with_range(lo, hi), uniform(lo, hi), "study B default"))
    return out


# --------------------------------------------------------------------------------------
# Monte Carlo
# --------------------------------------------------------------------------------------


@dataclass
class Output:
    """One output quantity of a Monte Carlo study (SI values, display scale and unit)."""

    key: str
    label: str
    unit: str
    scale: float
    values: np.ndarray

    def summary(self) -> dict[str, Any]:
        """Mean, sd, quantiles (display units) over the finite values."""
        v = self.values[np.isfinite(self.values)] * self.scale
        row: dict[str, Any] = {"output": self.key, "label": self.label, "unit": self.unit, "n": len(v)}
        if len(v):
            row["mean"] = float(v.mean())
            row["sd"] = float(v.std(ddof=1)) if len(v) > 1 else 0.0
            for q, x in zip(QUANTILES, np.quantile(v, QUANTILES)):
                row[f"p{100 * q:g}"] = float(x)
        return row


@dataclass
class MonteCarloResult:
    """Samples of the inputs and the outputs."""

    case: str
    inputs: list[UncertainInput]
    levels: np.ndarray
    outputs: list[Output]
    status: np.ndarray
    errors: list[str | None]
    seed: int
    notes: list[str] = field(default_factory=list)
    #: study-B parameters that apply and are not sampled (taken as exact)
    held_fixed: list[str] = field(default_factory=list)

    @property
    def samples(self) -> int:
        """N."""
        return len(self.status)

    def status_counts(self) -> dict[str, int]:
        """Samples per status."""
        return status_counts(self.status)

    @property
    def failed(self) -> int:
        """Samples that failed (every status but at rest and time limit)."""
        return int(failed(self.status).sum())

    @property
    def time_limited(self) -> int:
        """Samples still moving at ``t_max`` (no rest pose: left out of the rest outputs)."""
        return int(((self.status != STATUS_AT_REST) & ~failed(self.status)).sum())

    def summary(self) -> list[dict[str, Any]]:
        """One row per output."""
        return [o.summary() for o in self.outputs]

    def output(self, key: str) -> Output:
        """An output by key."""
        return next(o for o in self.outputs if o.key == key)

    def failure_notes(self) -> list[str]:
        """What was left out of which statistics, in words."""
        notes = []
        if self.failed:
            notes.append(f"{self.failed} of {self.samples} samples failed ("
                         + ", ".join(f"{k}: {v}" for k, v in status_counts(self.status[failed(self.status)]).items())
                         + "); they are in mc_samples.csv with their status and message and left out of every statistic")
        if self.time_limited:
            notes.append(f"{self.time_limited} of {self.samples} samples were still moving at the time limit "
                         "(status time limit): they have no rest pose and are left out of the rest positions, headings "
                         "and times; their Δv and energies are counted")
        return notes


def sample_levels(inputs: Sequence[UncertainInput], n: int, seed: int) -> np.ndarray:
    """(n, P) levels: inversion of one seeded generator's uniforms."""
    rng = np.random.default_rng(seed)
    u = rng.random((n, len(inputs)))
    if not inputs:
        return np.zeros((n, 0))
    return np.column_stack([inp.distribution.ppf(u[:, j]) for j, inp in enumerate(inputs)])


def batch_outputs(prepared: PreparedCase, out: dict[str, Any]) -> list[Output]:
    """Rest poses, rest times, Δv and energies of a batch, one :class:`Output` each.

    Rest poses and times count only samples at rest (a time-limited sample's pose at
    ``t_max`` is not a rest pose); Δv and energy count every sample that ran."""
    names = prepared.vehicle_names
    res: list[Output] = []
    usable = ~failed(out["status"])
    at_rest = out["status"] == STATUS_AT_REST

    def keep(a: np.ndarray) -> np.ndarray:
        return np.where(usable, a, np.nan)

    def rest(a: np.ndarray) -> np.ndarray:
        return np.where(at_rest, a, np.nan)

    for i, name in enumerate(names):
        pose = out["rest_pose"][:, i]
        res.append(Output(f"rest_x[{i}]", f"{name} rest x", "m", 1.0, rest(pose[:, 0])))
        res.append(Output(f"rest_y[{i}]", f"{name} rest y", "m", 1.0, rest(pose[:, 1])))
        res.append(Output(f"rest_heading[{i}]", f"{name} rest heading", "deg", 180 / math.pi, rest(pose[:, 2])))
        res.append(Output(f"rest_time[{i}]", f"{name} rest time", "s", 1.0, rest(out["rest_time"][:, i])))
    impacts = list(prepared.result.impacts)
    for k in range(out["delta_v"].shape[1]):
        bodies = impacts[k]["bodies"] if k < len(impacts) else []
        for b in range(2):
            who = names[int(bodies[b]["vehicle"])] if b < len(bodies) else f"body {b + 1}"
            dv = keep(out["delta_v"][:, k, b])
            if np.isfinite(dv).any():
                res.append(Output(f"delta_v[{k}][{b}]", f"impact {k}: {who} Δv", "km/h", 3.6, dv))
        res.append(Output(f"energy[{k}]", f"impact {k}: dissipated energy", "kJ", 1e-3, keep(out["energy"][:, k])))
    return res


def run_monte_carlo(prepared: PreparedCase, inputs: Sequence[UncertainInput], n: int, *, seed: int = 0,
                    runner: Runner | None = None) -> MonteCarloResult:
    """``n`` Monte Carlo samples of ``inputs`` on the prepared case."""
    levels = sample_levels(inputs, n, seed)
    scene = Scene(prepared.spec, n, prepared.frame)
    apply_all(scene, [i.parameter for i in inputs], levels)
    paths, values = scene.columns()
    if not paths:
        raise CaseError([Problem("uncertain", "no uncertain input applies to this case")], prepared.case.source)
    own = runner is None
    runner = runner or Runner()
    try:
        out = runner.batch(prepared.spec, paths, values, label=f"{prepared.name}: Monte Carlo")
    finally:
        if own:
            runner.close()
    check_failures(out["status"], out["error"], runner.config.max_failure_fraction, f"{prepared.name}: Monte Carlo")
    notes = [f"{i.name}: {why}" for i in inputs if (why := i.parameter.approximation(prepared.spec, prepared.frame))]
    result = MonteCarloResult(prepared.name, list(inputs), levels, batch_outputs(prepared, out), out["status"],
                              list(out["error"]), seed, notes)
    notes.extend(result.failure_notes())
    result.held_fixed = held_fixed(prepared, [i.parameter for i in inputs])
    return result


# --------------------------------------------------------------------------------------
# tornado
# --------------------------------------------------------------------------------------


def tornado(inputs: np.ndarray, names: Sequence[str], output: np.ndarray, fraction: float = 0.2) -> list[dict[str, Any]]:
    """How each input moves ``output``: the median of ``output`` over the samples in the
    lowest and in the highest ``fraction`` of that input, sorted by the difference."""
    ok = np.isfinite(output)
    y = output[ok]
    base = float(np.median(y)) if len(y) else math.nan
    rows = []
    for j, name in enumerate(names):
        x = inputs[ok, j]
        fin = np.isfinite(x)
        x, yj = x[fin], y[fin]
        if len(x) < 10 or np.ptp(x) == 0:
            continue
        lo_cut, hi_cut = np.quantile(x, [fraction, 1 - fraction])
        low = yj[x <= lo_cut]
        high = yj[x >= hi_cut]
        if not len(low) or not len(high):
            continue
        rows.append({"input": name, "low": float(np.median(low)), "high": float(np.median(high)), "base": base,
                     "swing": float(abs(np.median(high) - np.median(low)))})
    rows.sort(key=lambda r: -r["swing"])
    return rows


# --------------------------------------------------------------------------------------
# posterior
# --------------------------------------------------------------------------------------


@dataclass
class Term:
    """One Gaussian evidence term: a residual component and its standard deviation."""

    section: str
    index: int
    label: str
    component: str
    sigma: float


def evidence_terms(prepared: PreparedCase, k_sigma: float) -> tuple[list[dict[str, Any]], list[str]]:
    """Evidence usable with batch summaries (dicts with what to compare) and notes on the rest."""
    case = prepared.case
    ev = case.evidence
    frame = prepared.frame
    used: list[dict[str, Any]] = []
    unused: list[str] = []
    impacts = list(prepared.result.impacts)
    for j, e in enumerate(ev.rest):
        used.append({"kind": "rest", "index": j, "vehicle": e.vehicle, "position": tuple(e.position), "heading": e.heading,
                     "sigma_xy": e.tolerance.position / k_sigma, "sigma_psi": e.tolerance.heading / k_sigma,
                     "label": e.label or f"rest of {prepared.vehicle_names[e.vehicle]}"})
    for j, e in enumerate(ev.delta_v):
        body = None
        if e.impact < len(impacts):
            for b, rec in enumerate(impacts[e.impact]["bodies"]):
                if int(rec["vehicle"]) == e.vehicle:
                    body = b
        if body is None:
            unused.append(f"evidence.delta_v[{j}]: vehicle {e.vehicle} takes no part in impact {e.impact} of the reference simulation")
            continue
        used.append({"kind": "delta_v", "index": j, "impact": e.impact, "body": body, "value": e.delta_v,
                     "sigma": e.tolerance / k_sigma, "label": e.label or f"Δv of {prepared.vehicle_names[e.vehicle]}"})
    for j, e in enumerate(ev.energy):
        if e.vehicle is not None:
            unused.append(f"evidence.energy[{j}]: one vehicle's share of the energy is not in the batch summaries")
            continue
        used.append({"kind": "energy", "index": j, "impact": e.impact, "value": e.energy,
                     "sigma": e.tolerance / k_sigma, "label": e.label or f"deformation energy of impact {e.impact + 1}"})
    for j, e in enumerate(ev.speeds):
        at_start = (e.time is not None and e.time == 0.0) or (e.impact == 0 and frame is not None and frame.starts_at_impact)
        if not at_start:
            unused.append(f"evidence.speeds[{j}]: a speed after t = 0 needs the time history, which batch runs do not keep")
            continue
        used.append({"kind": "speed", "index": j, "vehicle": e.vehicle, "value": e.speed, "sigma": e.tolerance / k_sigma,
                     "label": e.label or f"speed of {prepared.vehicle_names[e.vehicle]}"})
    for j, e in enumerate(ev.impact_points):
        if e.impact == 0 and frame is not None and frame.explicit_index is not None:
            used.append({"kind": "point", "index": j, "impact": frame.explicit_index, "position": tuple(e.position),
                         "sigma": e.tolerance / k_sigma, "label": e.label or "point of impact"})
        else:
            unused.append(f"evidence.impact_points[{j}]: the point of a detected impact is not in the batch summaries")
    for j, _ in enumerate(ev.positions):
        unused.append(f"evidence.positions[{j}]: intermediate positions need the time history")
    for j, _ in enumerate(ev.tire_marks):
        unused.append(f"evidence.tire_marks[{j}]: tire marks need the time history")
    _edr_delta_v_terms(prepared, k_sigma, used, unused)
    return used, unused


def _edr_delta_v_terms(prepared: PreparedCase, k_sigma: float, used: list[dict[str, Any]], unused: list[str]) -> None:
    """The Δv of each EDR record (``edr`` section) as a batch-summary Δv term; its speeds
    and brake onset are evaluated apart, by simulation (:func:`run_posterior`)."""
    from ..edr_evidence import prepare, trigger_of

    impacts = list(prepared.result.impacts)
    for i, entry in enumerate(getattr(prepared.case, "edr", None) or []):
        t = prepare(entry, i)
        if t.dv is None:
            continue
        trig = trigger_of(t, impacts)
        if trig is None:
            unused.append(f"edr[{i}].delta_v: vehicle {t.vehicle} has no trigger impact in the reference simulation")
            continue
        if t.dv_lower_bound:
            unused.append(f"edr[{i}].delta_v: a truncated pulse is a lower bound, not a Gaussian measurement")
            continue
        if t.dv_component is not None:
            unused.append(f"edr[{i}].delta_v: the record holds only the {t.dv_component} Δv, and the batch summary "
                          "has only the resultant |Δv| (the fit and the evidence check compare the component)")
            continue
        body = next(b for b, rec in enumerate(impacts[trig[0]]["bodies"]) if int(rec["vehicle"]) == t.vehicle)
        used.append({"kind": "delta_v", "index": i, "impact": trig[0], "body": body, "value": t.dv,
                     "sigma": t.tol_dv / k_sigma, "label": f"{t.label}: Δv"})


def normalised_residuals(t: dict[str, Any], scene: Scene, out: dict[str, Any]) -> list[np.ndarray]:
    """Residual components of one evidence term over its σ, per sample (NaN: the sample
    has no such impact)."""
    n = len(out["status"])
    if t["kind"] == "rest":
        # only a sample at rest has a rest pose (a time-limited one is still moving: NaN)
        pose = np.where((np.asarray(out["status"]) == STATUS_AT_REST)[:, None], out["rest_pose"][:, t["vehicle"]], np.nan)
        comps = [(pose[:, 0] - t["position"][0]) / t["sigma_xy"], (pose[:, 1] - t["position"][1]) / t["sigma_xy"]]
        if t["heading"] is not None:
            comps.append(wrap(pose[:, 2] - t["heading"]) / t["sigma_psi"])
        return comps
    if t["kind"] == "delta_v":
        k = t["impact"]
        dv = out["delta_v"][:, k, t["body"]] if out["delta_v"].shape[1] > k else np.full(n, np.nan)
        return [(dv - t["value"]) / t["sigma"]]
    if t["kind"] == "energy":
        k = t["impact"]
        energy = out["energy"][:, k] if out["energy"].shape[1] > k else np.full(n, np.nan)
        return [(energy - t["value"]) / t["sigma"]]
    if t["kind"] == "speed":
        return [(scene.get(f"vehicles[{t['vehicle']}].initial.speed") - t["value"]) / t["sigma"]]
    p = t["position"]
    return [(scene.get(f"impacts[{t['impact']}].point[0]") - p[0]) / t["sigma"],
            (scene.get(f"impacts[{t['impact']}].point[1]") - p[1]) / t["sigma"]]


def loglike_from_batch(terms: Sequence[dict[str, Any]], scene: Scene, out: dict[str, Any]) -> np.ndarray:
    """Gaussian log-likelihood of every sample of a batch (−inf where it failed, and for
    rest evidence where it did not come to rest)."""
    ll = np.zeros(len(out["status"]))
    for t in terms:
        for z in normalised_residuals(t, scene, out):
            # a sample without the impact an item refers to cannot explain it (NaN → −inf)
            ll -= np.where(np.isfinite(z), 0.5 * z**2, np.inf)
    return np.where(~failed(out["status"]) & np.isfinite(ll), ll, -np.inf)


@dataclass
class PosteriorResult:
    """Posterior of the free parameters and the impact speeds."""

    case: str
    names: list[str]
    parameters: list[Parameter]
    priors: list[Distribution]
    #: index of the first nuisance parameter (the free parameters come first)
    n_free: int
    smc: SMCResult
    #: vehicle index → (N,) impact speeds, m/s
    speeds: dict[int, np.ndarray]
    speed_source: str
    terms: list[dict[str, Any]]
    unused: list[str]
    tolerance_sigmas: float
    seed: int
    notes: list[str] = field(default_factory=list)
    #: per evidence term: label, posterior median of its rms normalised residual, flag
    checks: list[dict[str, Any]] = field(default_factory=list)
    #: free parameters whose posterior piles up at an end of its prior's support
    at_bounds: list[str] = field(default_factory=list)
    #: display names of the vehicles
    vehicle_names: list[str] = field(default_factory=list)
    #: samples per status over every likelihood evaluation of the sampler
    status: dict[str, int] = field(default_factory=dict)
    #: failed chunk attempts while sampling (each rerun, see :class:`.execution.RunStats`)
    failed_attempts: list[dict[str, Any]] = field(default_factory=list)
    #: what was held fixed (taken as exact): study-B parameters that apply and are not sampled
    held_fixed: list[str] = field(default_factory=list)
    #: vehicle → particles whose re-simulation failed (their impact speed is unknown)
    speed_failures: dict[int, int] = field(default_factory=dict)

    def without_impact(self, vehicle: int) -> int:
        """Posterior particles in which the vehicle has no impact (undefined impact speed)."""
        return int((~np.isfinite(self.speeds[vehicle])).sum()) - self.speed_failures.get(vehicle, 0)

    @property
    def failed_evaluations(self) -> int:
        """Likelihood evaluations whose simulation failed (any status but at rest / time limit)."""
        return sum(c for k, c in self.status.items() if k not in ("at rest", "time limit"))

    @property
    def consistent(self) -> bool:
        """Whether the posterior reproduces every evidence item within 2 σ (median)."""
        return not any(c["flag"] for c in self.checks)

    def interval(self, values: np.ndarray, level: float = 0.90) -> tuple[float, float]:
        """Equal-tailed credible interval over the finite values (NaN, NaN without any)."""
        a = (1.0 - level) / 2.0
        v = values[np.isfinite(values)]
        if not len(v):
            return math.nan, math.nan
        lo, hi = np.quantile(v, [a, 1.0 - a])
        return float(lo), float(hi)

    def speed_rows(self, names: Sequence[str]) -> list[dict[str, Any]]:
        """Median and 90 %/95 % intervals of each vehicle's impact speed (m/s).

        Every statistic is over the same particles: those in which the vehicle has an
        impact (``n``); the others are counted (``without_impact``, ``failed``). A
        statistic is NaN (``null`` in JSON) when no particle has an impact."""
        rows = []
        for i, v in self.speeds.items():
            finite = v[np.isfinite(v)]
            lo90, hi90 = self.interval(v, 0.90)
            lo95, hi95 = self.interval(v, 0.95)
            rows.append({"vehicle": i, "name": names[i], "n": int(len(finite)), "particles": int(len(v)),
                         "without_impact": self.without_impact(i), "failed": self.speed_failures.get(i, 0),
                         "median": float(np.median(finite)) if len(finite) else math.nan,
                         "mean": float(np.mean(finite)) if len(finite) else math.nan,
                         "sd": float(np.std(finite, ddof=1)) if len(finite) > 1 else math.nan,
                         "ci90": (lo90, hi90), "ci95": (lo95, hi95)})
        return rows

    def parameter_rows(self) -> list[dict[str, Any]]:
        """Median and intervals of every sampled parameter (display units)."""
        rows = []
        for j, (name, p) in enumerate(zip(self.names, self.parameters)):
            v = self.smc.theta[:, j]
            lo90, hi90 = self.interval(v, 0.90)
            lo95, hi95 = self.interval(v, 0.95)
            rows.append({"parameter": name, "role": "free" if j < self.n_free else "nuisance", "unit": p.unit,
                         "prior": self.priors[j].describe(p.scale, p.unit), "median": float(np.median(v)) * p.scale,
                         "ci90": (lo90 * p.scale, hi90 * p.scale), "ci95": (lo95 * p.scale, hi95 * p.scale)})
        return rows

    def tornado(self, vehicle: int) -> list[dict[str, Any]]:
        """Tornado of the vehicle's impact speed over the other sampled parameters."""
        speed = self.speeds[vehicle]
        cols, names = [], []
        for j, name in enumerate(self.names):
            if np.allclose(self.smc.theta[:, j], speed):
                continue  # the speed itself
            cols.append(self.smc.theta[:, j])
            names.append(name)
        for i, v in self.speeds.items():
            if i != vehicle and not any(np.array_equal(v, c, equal_nan=True) for c in cols):
                cols.append(v)
                names.append(f"impact speed of {self.vehicle_names[i] if i < len(self.vehicle_names) else f'vehicle {i}'}")
        if not cols:
            return []
        return tornado(np.column_stack(cols), names, speed)


def named_path(path: str, vehicle_names: Sequence[str]) -> str:
    """A case path with the vehicle's name: ``vehicles[0].initial.speed (Eastbound)``."""
    import re

    m = re.match(r"vehicles\[(\d+)\]", path)
    if m and int(m.group(1)) < len(vehicle_names):
        return f"{path} ({vehicle_names[int(m.group(1))]})"
    return path


def touched_paths(prepared: PreparedCase, parameter: Parameter) -> set[str]:
    """The spec paths a parameter changes on this case."""
    scene = Scene(prepared.spec, 1, prepared.frame)
    level = parameter.high if math.isfinite(parameter.high) else 1.0
    try:
        parameter.apply(scene, np.array([level]))
    except (ValueError, KeyError, IndexError, TypeError):
        return set()
    return set(scene.columns()[0])


#: Study-B parameters the posterior samples as nuisance inputs when the case and the study
#: file declare none: restitution (±30 %), inter-vehicle friction (0.8–1.2 ×) and the
#: road's deceleration (slowing down, ±1 m/s²), uniform over study B's Table 2 limits
#: (Bogdanović et al., Promet 2012/2013; ``docs/sensitivity.md``).
DEFAULT_NUISANCE = ("restitution", "inter_vehicle_friction", "slowing_down")


def default_nuisance(prepared: PreparedCase, study: Study, free: Sequence[Parameter]) -> list[UncertainInput]:
    """:data:`DEFAULT_NUISANCE` where it applies and sets no path a free parameter sets."""
    taken = set().union(*(touched_paths(prepared, p) for p in free)) if free else set()
    out = []
    for key in DEFAULT_NUISANCE:
        p = _BY_KEY[key]
        if key in study.disabled or p.why_not(prepared.spec, prepared.frame):
            continue
        lo, hi = study.ranges.get(key, (p.low, p.high))
        p = p.with_range(lo, hi)
        paths = touched_paths(prepared, p)
        if not paths or paths & taken:
            continue
        out.append(UncertainInput(p.title, p, uniform(lo, hi), "study B default (Table 2 limits)"))
    return out


def held_fixed(prepared: PreparedCase, sampled: Sequence[Parameter]) -> list[str]:
    """Study-B parameters that apply to the case and that no sampled input touches: the
    inputs a study takes as exact (besides everything study B does not list)."""
    taken = set().union(*(touched_paths(prepared, p) for p in sampled)) if sampled else set()
    names = prepared.vehicle_names
    roles = {f", vehicle {k}": prepared.roles.get(f"V{k}") for k in (1, 2)}
    out = []
    for p in STUDY_B:
        if p.why_not(prepared.spec, prepared.frame):
            continue
        paths = touched_paths(prepared, p)
        if paths and not paths & taken:
            label = p.label
            for text, i in roles.items():
                if i is not None and label.endswith(text):
                    label = label[: -len(text)] + f" of {names[i]}"
            out.append(label)
    return out


def free_parameters(prepared: PreparedCase) -> tuple[list[Parameter], list[Distribution], list[str]]:
    """The case's free parameters as absolute path parameters, their priors and names."""
    from ..case import parameter_kind
    from ..compile import spec_paths

    case = prepared.case
    params, priors, names = [], [], []
    problems: list[Problem] = []
    for i, f in enumerate(case.free):
        where = f"free[{i}]"
        try:
            _, kind = parameter_kind(f.path, None)
            paths = spec_paths(case, f.path)
        except ValueError as exc:
            problems.append(Problem(f"{where}.path", str(exc)))
            continue
        if not paths:
            problems.append(Problem(f"{where}.path", f"`{f.path}` cannot be varied through the engine's batch API"))
            continue
        bounds = tuple(f.bounds) if f.bounds is not None else None
        try:
            prior = from_spec(f.prior, bounds) if f.prior is not None else uniform(*bounds)
        except (ValueError, TypeError) as exc:
            problems.append(Problem(f"{where}.prior", str(exc)))
            continue
        unit, scale = _display_unit(kind)
        lo, hi = prior.support
        params.append(path_parameter(paths, label=f.label or named_path(f.path, prepared.vehicle_names), low=lo, high=hi,
                                     mode="absolute", kind=kind,
                                     key=f.path, unit=unit, scale=scale))
        priors.append(prior)
        names.append(f.label or named_path(f.path, prepared.vehicle_names))
    if problems:
        raise CaseError(problems, case.source)
    return params, priors, names


def _speed_paths(params: Sequence[Parameter]) -> dict[int, int]:
    """vehicle → column of a free parameter that sets its initial speed."""
    import re

    out = {}
    for j, p in enumerate(params):
        m = re.fullmatch(r"vehicles\[(\d+)\]\.initial\.speed", p.key)
        if m:
            out[int(m.group(1))] = j
    return out


def _speeds_by_simulation(prepared: PreparedCase, parameters: Sequence[Parameter], theta: np.ndarray,
                          vehicles: Sequence[int], threads: int | None) -> tuple[dict[int, np.ndarray], int]:
    """Speed just before the first impact of each vehicle, for each particle (simulated
    once per distinct particle; NaN where the vehicle has no impact), and the number of
    particles whose simulation failed (NaN too, counted apart)."""
    import copy

    from .. import engine, spec_paths

    uniq, inverse = np.unique(theta, axis=0, return_inverse=True)
    inverse = np.asarray(inverse).reshape(-1)
    scene = Scene(prepared.spec, len(uniq), prepared.frame)
    apply_all(scene, parameters, uniq)
    paths, values = scene.columns()

    def one(row: np.ndarray) -> list[float]:
        spec = copy.deepcopy(prepared.spec)
        spec["options"]["record"] = False
        for path, v in zip(paths, row):
            cur: Any = spec
            loc = spec_paths.parse(path)
            for part in loc[:-1]:
                cur = cur[part]
                if cur is None:
                    break
            if cur is not None:
                cur[loc[-1]] = float(v)
        try:
            res = engine.simulate(spec)
        except Exception:  # counted by the caller (a row of inf), never read as "no impact"
            return [math.inf] * len(vehicles)
        return first_impact_speeds(res.impacts, vehicles)

    with ThreadPoolExecutor(max_workers=threads or None) as pool:
        table = np.array(list(pool.map(one, values)), dtype=float).reshape(len(uniq), len(vehicles))
    broken = np.isinf(table[inverse, 0]) if len(vehicles) else np.zeros(len(theta), dtype=bool)
    table[np.isinf(table)] = np.nan
    return {i: table[inverse, c] for c, i in enumerate(vehicles)}, int(broken.sum())


def first_impact_speeds(impacts: Sequence[dict[str, Any]], vehicles: Sequence[int]) -> list[float]:
    """Each vehicle's speed just before its first impact, m/s (NaN without an impact): the
    "impact speed" of the posterior."""
    speeds = []
    for i in vehicles:
        found = math.nan
        for imp in sorted(impacts, key=lambda r: r["time"]):
            for b in imp["bodies"]:
                if int(b["vehicle"]) == i:
                    found = math.hypot(b["velocity_before"][0], b["velocity_before"][1])
                    break
            if math.isfinite(found):
                break
        speeds.append(found)
    return speeds


def run_posterior(prepared: PreparedCase, study: Study | None = None, *, particles: int = 1000, seed: int = 0,
                  runner: Runner | None = None, nuisance: Sequence[UncertainInput] | None = None,
                  progress: Any = None, threads: int | None = None) -> PosteriorResult:
    """Posterior of the case's free parameters (and nuisance inputs) given its evidence."""
    study = study or Study()
    params, priors, names = free_parameters(prepared)
    if not params:
        raise CaseError([Problem("free", "the posterior needs free parameters (with bounds or priors)")], prepared.case.source)
    n_free = len(params)
    if nuisance is None:
        nuisance = resolve_inputs(prepared, study, defaults=False) or default_nuisance(prepared, study, params)
    for inp in nuisance:
        params.append(inp.parameter)
        priors.append(inp.distribution)
        names.append(inp.name)
    terms, unused = evidence_terms(prepared, study.tolerance_sigmas)
    from ..edr_evidence import posterior_loglike, posterior_terms

    # EDR speeds and brake onsets need histories: every distinct particle simulated once
    edr_terms = posterior_terms(prepared.case) if prepared.case is not None else []
    if not terms and not edr_terms:
        raise CaseError([Problem("evidence", "no evidence the posterior can use (rest poses, Δv, impact speeds)")], prepared.case.source)
    own = runner is None
    runner = runner or Runner()
    attempts_before = len(runner.stats.failed_attempts)
    statuses: list[np.ndarray] = []
    errors: list[str | None] = []

    def loglike(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        scene = Scene(prepared.spec, len(theta), prepared.frame)
        apply_all(scene, params, theta)
        paths, values = scene.columns()
        # a chunk that fails on every attempt raises here: the sampler never sees its rows
        out = runner.batch(prepared.spec, paths, values, label=f"{prepared.name}: posterior")
        statuses.append(np.asarray(out["status"]))
        errors.extend(out["error"])
        ll = loglike_from_batch(terms, scene, out)
        if edr_terms:
            ll = ll + posterior_loglike(edr_terms, prepared.spec, paths, values, study.tolerance_sigmas, threads)
        return ll, out["rest_pose"].reshape(len(theta), -1)

    try:
        res = smc(loglike, priors, particles, seed=seed, progress=progress)
        evaluated = np.concatenate(statuses) if statuses else np.zeros(0, dtype=np.int8)
        check_failures(evaluated, errors, runner.config.max_failure_fraction, f"{prepared.name}: posterior")
        checks = _posterior_checks(prepared, params, terms, res.theta, runner)
    finally:
        if own:
            runner.close()
    failed_attempts = list(runner.stats.failed_attempts[attempts_before:])
    # impact speeds of the vehicles of the first impact
    frame = prepared.frame
    vehicles = sorted({frame.body1, frame.partner_vehicle} - {None}) if frame is not None else []
    by_free = _speed_paths(params[:n_free])
    notes: list[str] = []
    for t in edr_terms:
        notes.append(f"{t.label}: {t.stated.size} pre-crash speeds (tolerance {3.6 * t.tol_speed:.2f} km/h = "
                     f"{study.tolerance_sigmas:g} σ)" + (", the brake onset" if t.onset is not None else "")
                     + f", the trigger alignment averaged over ±{float(t.taus[-1]):.2f} s (uniform); evaluated by "
                     "simulating every distinct particle with its history (edr_evidence.py)")
    speed_failures: dict[int, int] = {}
    if frame is not None and frame.starts_at_impact and all(i in by_free for i in vehicles):
        speeds = {i: res.theta[:, by_free[i]].copy() for i in vehicles}
        source = "initial speeds (the simulation starts at the impact)"
    elif vehicles:
        speeds, broken = _speeds_by_simulation(prepared, params, res.theta, vehicles, threads)
        speed_failures = {i: broken for i in vehicles} if broken else {}
        source = "speed just before the first impact, simulated for every distinct posterior particle"
    else:
        speeds, source = {}, "the reference simulation has no impact"
    names_v = prepared.vehicle_names
    for i, v in speeds.items():
        missing = int((~np.isfinite(v)).sum())
        if missing:
            broken = speed_failures.get(i, 0)
            notes.append(f"{missing} of {len(v)} posterior particles give {names_v[i]} no impact speed ("
                         + (f"{missing - broken} without an impact of {names_v[i]}" if missing > broken else "")
                         + (", " if broken and missing > broken else "")
                         + (f"{broken} whose re-simulation failed" if broken else "")
                         + "); every statistic of its impact speed is over the other "
                         f"{len(v) - missing} particles")
    evaluated_counts = status_counts(evaluated)
    n_failed = int(failed(evaluated).sum())
    n_moving = int(((evaluated != STATUS_AT_REST) & ~failed(evaluated)).sum())
    if n_failed:
        notes.append(f"{n_failed} of {len(evaluated)} simulations of the sampler failed ("
                     + ", ".join(f"{k}: {c}" for k, c in status_counts(evaluated[failed(evaluated)]).items())
                     + "); they were given zero likelihood")
    if n_moving and any(t["kind"] == "rest" for t in terms):
        notes.append(f"{n_moving} of {len(evaluated)} simulations of the sampler were still moving at the time limit: "
                     "they cannot reproduce a rest position and were given zero likelihood for the rest evidence")
    if failed_attempts:
        notes.append(f"{len(failed_attempts)} chunk attempts failed while sampling and were rerun (the posterior is the "
                     "one the reruns give, identical to a run without the failure): "
                     + "; ".join(f"{a['label']} chunk {a['chunk']} attempt {a['attempt']}: {a['error']}"
                                 for a in failed_attempts[:3]))
    if res.unique() < 0.3 * particles:
        notes.append(f"only {res.unique()} distinct particles of {particles}: increase --particles for smoother intervals")
    at_bounds = []
    for j in range(n_free):
        lo, hi = priors[j].support
        if math.isfinite(lo) and math.isfinite(hi):
            v = res.theta[:, j]
            edge = 0.02 * (hi - lo)
            if np.mean(v <= lo + edge) > 0.25 or np.mean(v >= hi - edge) > 0.25:
                at_bounds.append(names[j])
    if at_bounds:
        notes.append("the posterior piles up at a bound of " + ", ".join(at_bounds)
                     + ": the evidence pushes beyond the prior range, which limits the intervals.")
    conflicts = [c["label"] for c in checks if c["flag"]]
    if conflicts:
        notes.append("not reproduced within 2 standard deviations at the posterior (median): " + "; ".join(conflicts)
                     + ". The evidence is not consistent under the model and its tolerances; the intervals are "
                     "conditional on that and should not be quoted without the discrepancy.")
    return PosteriorResult(prepared.name, names, params, priors, n_free, res, speeds, source, terms, unused,
                           study.tolerance_sigmas, seed, notes, checks, at_bounds, names_v, evaluated_counts,
                           failed_attempts, held_fixed(prepared, params), speed_failures)


def _posterior_checks(prepared: PreparedCase, params: Sequence[Parameter], terms: Sequence[dict[str, Any]],
                      theta: np.ndarray, runner: Runner) -> list[dict[str, Any]]:
    """Posterior median of each term's rms normalised residual (one batch over the particles)."""
    scene = Scene(prepared.spec, len(theta), prepared.frame)
    apply_all(scene, params, theta)
    paths, values = scene.columns()
    out = runner.batch(prepared.spec, paths, values, label=f"{prepared.name}: posterior check")
    rows = []
    for t in terms:
        comps = normalised_residuals(t, scene, out)
        z = np.sqrt(np.mean(np.square(np.column_stack(comps)), axis=1))
        med = float(np.nanmedian(z)) if np.isfinite(z).any() else math.inf
        rows.append({"label": t["label"], "kind": t["kind"], "median_z": med, "flag": bool(med > 2.0)})
    return rows
