"""Reconstruction: fit a case's free unknowns to its evidence.

Two steps, as in Virtual CRASH (``source-studies.md`` A) but automatic: the momentum
calculation (:mod:`crashrecon.colm`) gives impact-speed windows from the rest evidence,
then CMA-ES with restarts over full simulations, seeded by those windows, minimises the
evidence objective (:mod:`.objective`), and a local polish finishes. Deterministic for a
seed. See ``docs/reconstruction.md``.

>>> from crashrecon.reconstruct import reconstruct          # doctest: +SKIP
>>> fit = reconstruct("examples/ricsac-style-60deg.yaml")  # doctest: +SKIP
>>> fit.values["vehicles[0].initial.speed"]                 # doctest: +SKIP
"""

from __future__ import annotations

import copy
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .objective import FreeParameter, Objective, get_spec_path, set_spec_path, spec_case
from ..optimize import FAILED, OptimizeResult, RaceResult, TracePoint, minimize, race

__all__ = ["FreeParameter", "ReconstructionResult", "objective_of", "reconstruct", "resolve_free"]


# --------------------------------------------------------------------------------------
# inputs
# --------------------------------------------------------------------------------------


def _bounds_from_prior(prior: Any) -> tuple[float, float] | None:
    if prior is None:
        return None
    if prior.low is not None and prior.high is not None:
        return float(prior.low), float(prior.high)
    if prior.mean is not None and prior.sd is not None:
        return float(prior.mean) - 4.0 * float(prior.sd), float(prior.mean) + 4.0 * float(prior.sd)
    return None


def resolve_free(case: Any, spec: Mapping[str, Any], items: Sequence[Any] | None = None, *, spec_terms: bool = False) -> list[FreeParameter]:
    """The case's ``free`` entries (or ``items``) as :class:`FreeParameter`s.

    Each entry has ``path``, ``bounds`` and/or ``prior``, optionally ``start`` and
    ``label`` (attributes of :class:`crashrecon.case.FreeParameter`, or dict keys in SI
    units). Start: ``start``, else the case's value, else the middle of the bounds; clipped
    into the bounds. ``spec_terms``: the paths are spec paths (a bare spec).
    """
    from ..errors import CaseError, Problem

    entries = list(case.free if items is None else items)
    out: list[FreeParameter] = []
    problems: list[Problem] = []
    for i, item in enumerate(entries):
        get = (lambda k, d=None: item.get(k, d)) if isinstance(item, Mapping) else (lambda k, d=None: getattr(item, k, d))
        path = str(get("path")).replace(" ", "")
        where = f"free[{i}]"
        if spec_terms:
            paths = [path]
        else:
            from ..compile import spec_paths

            try:
                paths = spec_paths(case, path)
            except ValueError as exc:
                problems.append(Problem(f"{where}.path", str(exc)))
                continue
            if not paths:
                problems.append(Problem(f"{where}.path", f"`{path}` cannot be varied through the engine's batch API; "
                                        "choose a parameter the compiled spec holds"))
                continue
        prior = get("prior")
        if isinstance(prior, Mapping):
            prior = type("Prior", (), {k: prior.get(k) for k in ("distribution", "mean", "sd", "low", "high", "mode")})
        bounds = get("bounds")
        if bounds is None:
            bounds = _bounds_from_prior(prior)
        if bounds is None:
            problems.append(Problem(where, "give `bounds` or a prior that bounds the search"))
            continue
        lo, hi = float(bounds[0]), float(bounds[1])
        start = get("start")
        if start is None:
            start = get_spec_path(spec, paths[0])
            if start is None and path.endswith("initial.course"):
                start = get_spec_path(spec, paths[0].rsplit(".", 1)[0] + ".heading")
        if start is None or not math.isfinite(float(start)):
            start = 0.5 * (lo + hi)
        start = min(max(float(start), lo), hi)
        mean = sd = None
        if prior is not None and getattr(prior, "distribution", None) in ("normal", "truncated_normal"):
            mean, sd = float(prior.mean), float(prior.sd)
        out.append(FreeParameter(path, list(paths), lo, hi, start, get("label"), mean, sd))
    if problems:
        raise CaseError(problems, getattr(case, "source", None))
    if not out:
        raise CaseError([Problem("free", "the case marks no free parameter to reconstruct")], getattr(case, "source", None))
    return out


def _as_case(case_or_spec: Any, evidence: Any) -> tuple[Any, dict[str, Any], bool]:
    """(case-like, compiled spec, is a real case)."""
    from ..case import Case, load_case
    from ..compile import compile_case

    if isinstance(case_or_spec, (str, Path)):
        case_or_spec = load_case(case_or_spec)
    if isinstance(case_or_spec, Case):
        case = case_or_spec
        if evidence is not None:
            from ..case import Evidence

            case = case.model_copy(deep=True)
            case.evidence = evidence if isinstance(evidence, Evidence) else Evidence.model_validate(evidence)
        return case, compile_case(case), True
    if isinstance(case_or_spec, Mapping):
        from ..case import Evidence

        if evidence is None:
            raise ValueError("a bare spec needs `evidence=` (an Evidence or its dict, SI units, vehicle indices)")
        ev = evidence if isinstance(evidence, Evidence) else Evidence.model_validate(evidence)
        spec = copy.deepcopy(dict(case_or_spec))
        return spec_case(spec, ev), spec, False
    raise TypeError(f"reconstruct() takes a Case, a case file path or a spec dict, got {type(case_or_spec).__name__}")


# --------------------------------------------------------------------------------------
# result
# --------------------------------------------------------------------------------------


@dataclass
class ReconstructionResult:
    """What :func:`reconstruct` found. Values are SI (rad for angles)."""

    parameters: list[FreeParameter]
    x: np.ndarray
    objective: float
    delta_T: float | None
    evidence: dict[str, Any]
    spec: dict[str, Any]
    result: Any
    optimizer: OptimizeResult
    delta_T_trace: list[tuple[int, float | None]]
    colm: Any
    plausibility: list[dict[str, Any]]
    solution_ranges: dict[str, Any]
    wall_time: float
    simulations: int
    seed: int
    case: Any = field(repr=False, default=None)
    is_case: bool = True
    messages: list[str] = field(default_factory=list)

    @property
    def values(self) -> dict[str, float]:
        """Best-fit value of every free parameter, by path."""
        return {p.path: float(v) for p, v in zip(self.parameters, self.x)}

    @property
    def warnings(self) -> list[str]:
        """Plausibility warnings and other notes, as text."""
        return [w["message"] for w in self.plausibility] + list(self.messages)

    def as_dict(self) -> dict[str, Any]:
        """Plain data for ``reconstruction.json`` (SI units)."""
        from ..output.resultdoc import to_jsonable

        params = []
        for p, v in zip(self.parameters, self.x):
            span = p.upper - p.lower
            params.append({
                "path": p.path, "label": p.label, "value": float(v), "lower": p.lower, "upper": p.upper,
                "start": p.start, "prior_mean": p.prior_mean, "prior_sd": p.prior_sd,
                "at_bound": bool(min(v - p.lower, p.upper - v) <= 1e-3 * span),
            })
        opt = self.optimizer
        return to_jsonable({
            "schema": "crashrecon-reconstruction/1",
            "seed": self.seed,
            "parameters": params,
            "objective": self.objective,
            "delta_T": self.delta_T,
            "evidence": self.evidence,
            "plausibility": self.plausibility,
            "messages": self.messages,
            "solution_ranges": self.solution_ranges,
            "colm": self.colm.as_dict() if self.colm is not None else None,
            "search": {
                "evaluations": opt.evaluations, "engine_calls": opt.calls, "simulations": self.simulations,
                "wall_time_s": self.wall_time, "stop": opt.stop, "runs": opt.runs,
                "trace": [{"evaluations": t.evaluations, "best": t.best, "phase": t.phase, "run": t.run} for t in opt.trace],
            },
        })

    def fitted_case(self) -> dict[str, Any] | None:
        """The case (normalised, SI) with the free parameters set to the fit."""
        if not self.is_case:
            return None
        from ..case import case_to_dict

        data = case_to_dict(self.case)
        for p, v in zip(self.parameters, self.x):
            set_spec_path(data, p.path, float(v))
        return data

    def write(self, outdir: str | Path, *, title: str | None = None) -> dict[str, Path]:
        """Write ``reconstruction.json``, ``convergence.png``, ``scene.png`` and (for a case)
        ``fitted-case.yaml`` into ``outdir``; returns role → path."""
        import yaml

        from ..output.atomic import write_bytes_atomic, write_text_atomic

        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        paths: dict[str, Path] = {}
        name = title or getattr(self.case, "name", None) or "reconstruction"
        paths["convergence"] = write_bytes_atomic(outdir / "convergence.png", convergence_png(self, title=name))
        try:
            from ..output.scene import write_scene_png

            paths["scene"] = write_scene_png(outdir / "scene.png", self.spec, self.result,
                                             evidence=self.evidence["items"], title=f"{name}: best fit")
        except ImportError:  # renderer not installed: the numbers are still written
            pass
        fitted = self.fitted_case()
        if fitted is not None:
            from ..angle_units import with_angle_units

            # SI values; angles written "<x> rad", since a case file refuses bare angles
            head = "# crashrecon reconstruct: the case with its free parameters at the best fit (SI units)\n"
            text = yaml.safe_dump(with_angle_units(fitted), sort_keys=False, allow_unicode=True)
            paths["fitted_case"] = write_text_atomic(outdir / "fitted-case.yaml", head + text)
        paths["result"] = write_text_atomic(outdir / "reconstruction.json", json.dumps(self.as_dict(), indent=2, allow_nan=False) + "\n")
        return paths


def convergence_png(fit: ReconstructionResult, *, title: str | None = None, dpi: int = 130) -> bytes:
    """Best objective (and δ_T) against the number of simulations, per search phase."""
    import io

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    trace = fit.optimizer.trace
    fig = Figure(figsize=(7.0, 4.0))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    ev = np.array([t.evaluations for t in trace], dtype=float)
    best = np.array([max(t.best, 1e-16) for t in trace])
    gen = np.array([min(max(t.generation_best, 1e-16), FAILED) for t in trace])
    phases = [t.phase for t in trace]
    colours = {}
    palette = ["#1f5fa8", "#c2410c", "#15803d", "#7e22ce", "#a16207", "#475569"]
    for ph in phases:
        colours.setdefault(ph, palette[len(colours) % len(palette)])
    for ph, col in colours.items():
        sel = np.array([p == ph for p in phases])
        ax.scatter(ev[sel], gen[sel], s=6, color=col, alpha=0.45, label=f"{ph}: best of call")
    ax.step(ev, best, where="post", color="#111827", lw=1.6, label="best so far (J)")
    ax.set_yscale("log")
    ax.set_xlabel("simulations")
    ax.set_ylabel("objective J (= δ_T² with pose evidence only)")
    if fit.delta_T_trace and any(d is not None and math.isfinite(d) for _, d in fit.delta_T_trace):
        ax2 = ax.twinx()
        e2 = np.array([e for e, _ in fit.delta_T_trace], dtype=float)
        d = np.array([np.nan if v is None else 100.0 * v for _, v in fit.delta_T_trace])
        ax2.step(e2, d, where="post", color="#b91c1c", lw=1.0, ls="--", label="δ_T of best (%)")
        ax2.set_yscale("log")
        ax2.set_ylabel("δ_T of best (%)", color="#b91c1c")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(f"{title or 'reconstruction'}: convergence ({fit.optimizer.evaluations} simulations, "
                 f"{fit.wall_time:.1f} s)", fontsize=9)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, facecolor="white")
    return buf.getvalue()


# --------------------------------------------------------------------------------------
# the driver
# --------------------------------------------------------------------------------------


class _Tracker:
    """Wraps the objective: counts, remembers the best sample's δ_T and every sample's
    largest normalised error (for the solution-space summary)."""

    def __init__(self, objective: Objective):
        self.objective = objective
        self.best = math.inf
        self.best_delta_t: float | None = None
        #: (simulations so far, δ_T of the best sample so far) after every call
        self.delta_t_trace: list[tuple[int, float | None]] = []
        self.max_norm: list[np.ndarray] = []
        self.evaluations = 0

    def __call__(self, X: np.ndarray) -> np.ndarray:
        return self.evaluate(X)["J"]

    def residuals(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(J, residual rows) for the least-squares polish."""
        out = self.evaluate(X)
        return out["J"], out["residuals"]

    def evaluate(self, X: np.ndarray) -> dict[str, np.ndarray]:
        out = self.objective.evaluate(X)
        J = out["J"]
        i = int(np.argmin(J))
        if J[i] < self.best:
            self.best = float(J[i])
            d = out["delta_T"][i]
            self.best_delta_t = float(d) if np.isfinite(d) else None
        self.evaluations += len(J)
        self.delta_t_trace.append((self.evaluations, self.best_delta_t))
        self.max_norm.append(np.asarray(out["max_normalised"], dtype=float))
        return out


def _progress(enabled: bool | Callable[[TracePoint], None], max_evals: int, tracker: _Tracker):
    """(callback, context manager) for the progress display."""
    import contextlib

    if callable(enabled):
        return enabled, contextlib.nullcontext()
    if not enabled:
        return None, contextlib.nullcontext()
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
    )

    progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                        TextColumn("{task.fields[info]}"), console=Console(stderr=True), transient=False)
    task = progress.add_task("reconstructing", total=max_evals, info="")

    def callback(point: TracePoint) -> None:
        d = tracker.best_delta_t
        info = f"J {point.best:.3g}" + (f"  δ_T {100 * d:.2f} %" if d is not None else "")
        progress.update(task, completed=min(point.evaluations, max_evals), description=point.phase, info=info)

    return callback, progress


def _offset_callback(callback: Callable[[TracePoint], None] | None, offset: int) -> Callable[[TracePoint], None] | None:
    if callback is None:
        return None

    def inner(p: TracePoint) -> None:
        callback(TracePoint(p.evaluations + offset, p.best, p.generation_best, p.phase, p.run))
    return inner


def _merge(phases: list[Any]) -> OptimizeResult:
    """One result from consecutive searches (a hypothesis race, then the full search): the
    best point, the counts and the trace (evaluations counted across the phases)."""
    if len(phases) == 1:
        return phases[0]
    trace: list[TracePoint] = []
    runs: list[dict] = []
    offset, best = 0, math.inf
    best_x, best_f = None, math.inf
    for p in phases:
        for t in p.trace:
            best = min(best, t.best)
            trace.append(TracePoint(t.evaluations + offset, best, t.generation_best, t.phase, t.run))
        if isinstance(p, RaceResult):
            runs.append({"phase": "hypothesis race", "hypotheses": len(p.f), "best": [float(f) for f in p.f],
                         "winner": p.winner, "evaluations": offset + p.evaluations})
            fx, xx = p.f[p.winner], p.x[p.winner]
        else:
            runs += [{**r, "phase": "all unknowns", "evaluations": r["evaluations"] + offset} for r in p.runs]
            fx, xx = p.f, p.x
        if fx < best_f:
            best_f, best_x = fx, xx
        offset += p.evaluations
    last = phases[-1]
    return OptimizeResult(
        x=np.asarray(best_x), f=float(best_f), evaluations=offset, calls=sum(p.calls for p in phases), trace=trace,
        runs=runs, stop=last.stop, samples_x=np.concatenate([p.samples_x for p in phases]),
        samples_f=np.concatenate([p.samples_f for p in phases]),
    )


#: Initial step (fraction of each bound's range) of the extension rounds that restart at the
#: best point so far.
LOCAL_RESTART_STEP = 0.05


def _phase_best(phase: Any) -> float:
    """Best value of a search phase (a race keeps one value per hypothesis)."""
    return float(np.min(phase.f))


def objective_of(case_or_spec: Any, *, evidence: Any = None, free: Sequence[Any] | None = None,
                 threads: int | None = None) -> Objective:
    """The objective :func:`reconstruct` minimises for these arguments (same normalisers),
    to evaluate other points with: ``objective_of(...).evaluate(X)``."""
    case, spec, is_case = _as_case(case_or_spec, evidence)
    params = resolve_free(case, spec, free, spec_terms=not is_case)
    return Objective(case, spec, params, threads=threads)


def reconstruct(
    case_or_spec: Any,
    *,
    evidence: Any = None,
    free: Sequence[Any] | None = None,
    seed: int = 0,
    threads: int | None = None,
    max_evals: int = 3000,
    restarts: int = 2,
    popsize: int | None = None,
    polish: str | None = "least-squares",
    polish_evals: int = 400,
    use_colm: bool = True,
    max_hypotheses: int = 4,
    race_share: float = 0.4,
    extend: float = 12.0,
    target: float | None = 1e-3,
    progress: bool | Callable[[TracePoint], None] = False,
    cancel: Any = None,
) -> ReconstructionResult:
    """Fit the free unknowns of a case (a :class:`~crashrecon.case.Case`, a case file path,
    or a bare core spec with ``evidence=`` and ``free=`` in spec terms) to its evidence.

    ``target``: stop once the root-mean-square of the evidence terms is below this
    fraction of a tolerance (J ≤ (target · c)², ``objective.py``); ``None`` runs the whole
    budget. ``max_evals`` bounds the CMA-ES simulations, ``polish_evals`` the polish.
    ``max_hypotheses``: how many COLM rotation hypotheses race in the speeds-held search,
    which may use ``race_share`` of ``max_evals``. ``extend``: while the best fit misses the
    evidence (RMS of the terms above one tolerance) after ``max_evals``, further restarts
    run up to ``extend × max_evals`` simulations (1: never).
    ``progress``: show a rich progress bar on stderr, or a callable receiving each
    :class:`~crashrecon.optimize.TracePoint`.
    ``cancel``: a :class:`~crashrecon.engine.CancelToken` passed to every engine call (the
    momentum seed's too); once it is cancelled the running call stops within a few hundred
    steps and :class:`~crashrecon.engine.Cancelled` is raised. A fit that is not cancelled
    is exactly the fit without it.
    """
    from ..engine import Cancelled
    from ..evidence import evaluate_evidence
    from ..plausibility import check_plausibility

    t0 = time.perf_counter()
    case, spec, is_case = _as_case(case_or_spec, evidence)
    params = resolve_free(case, spec, free, spec_terms=not is_case)
    objective = Objective(case, spec, params, threads=threads, cancel=cancel)  # as objective_of
    n = len(params)
    lower = np.array([p.lower for p in params])
    upper = np.array([p.upper for p in params])
    span = upper - lower
    x0 = np.array([p.start for p in params])
    stds = np.full(n, 0.25)
    messages: list[str] = []

    # step 1: momentum windows seed the impact speeds
    colm = None
    windows: dict[int, tuple[float, float]] = {}
    speed_index = {p.impact_speed_of(): j for j, p in enumerate(params) if p.impact_speed_of() is not None}
    if use_colm and speed_index and case.evidence.rest:
        from ..colm import colm_from_case

        try:
            colm = colm_from_case(case, spec=objective.spec_at(x0), n_samples=4000, seed=seed, threads=threads,
                                  cancel=cancel)
        except Cancelled:
            raise
        except Exception as exc:  # COLM is a seed: without it the search starts at the case values
            messages.append(f"momentum (COLM) seed not used: {exc}")
        if colm is not None:
            messages += [f"COLM: {w}" for w in colm.warnings]
            for i, k in enumerate(colm.vehicles):
                j = speed_index.get(k)
                w = colm.speeds[i]
                if j is None or not math.isfinite(w.nominal):
                    continue
                lo, hi = w.window
                windows[j] = (max(lo, lower[j]), min(hi, upper[j]))
                if windows[j][0] >= windows[j][1]:
                    messages.append(f"COLM window of {params[j].name} [{lo:.2f}, {hi:.2f}] m/s lies outside its bounds")
                    windows.pop(j)
                    continue
                x0[j] = min(max(w.nominal, lower[j]), upper[j])
                stds[j] = min(max(0.5 * (hi - lo) / span[j], 0.02), 0.3)

    # the post-impact rotation hypotheses of COLM as speed seeds, COLM's choice first
    # with the impulse point, ε and μ that make each hypothesis consistent (colm.impact_seed)
    seeds: list[dict[int, float]] = []
    hypothesis_of: list[int] = []
    hypothesis_speeds: list[dict[int, float]] = []
    if colm is not None:
        from ..colm import impact_seed

        index = {p.path.replace(" ", ""): j for j, p in enumerate(params)}
        k_imp = colm.impact_index
        for h in colm.hypotheses[:max_hypotheses]:
            alt = {}
            for i, k in enumerate(colm.vehicles):
                j = speed_index.get(k)
                v = h["speeds"][i]
                if j is not None and math.isfinite(v) and lower[j] <= v <= upper[j]:
                    alt[j] = float(v)
            if not alt:
                continue
            variants = [h.get("impact_seed") or {}]
            if k_imp is not None and h.get("departures_state") is not None:
                # the impulse point along the impulse line and, when free, the plane, within
                # the bounds of the search
                j_plane = index.get(f"impacts[{k_imp}].plane_angle")
                j_mu = index.get(f"impacts[{k_imp}].friction")
                state = h["departures_state"]
                plane = (float(spec["impacts"][k_imp]["plane_angle"]) if j_plane is None else float(x0[j_plane]))
                variants = [impact_seed(*state, plane_angle=plane,
                                        plane_range=None if j_plane is None else (lower[j_plane], upper[j_plane]),
                                        friction_max=2.0 if j_mu is None else float(upper[j_mu]))]
            for imp in variants:
                seeded = dict(alt)
                values = {f"impacts[{k_imp}].point[0]": (imp.get("point") or [None, None])[0],
                          f"impacts[{k_imp}].point[1]": (imp.get("point") or [None, None])[1],
                          f"impacts[{k_imp}].restitution": imp.get("restitution"),
                          f"impacts[{k_imp}].friction": imp.get("friction"),
                          f"impacts[{k_imp}].plane_angle": imp.get("plane_angle")} if k_imp is not None else {}
                for path, v in values.items():
                    j = index.get(path)
                    if j is not None and v is not None and math.isfinite(v):
                        seeded[j] = float(min(max(v, lower[j]), upper[j]))
                seeds.append(seeded)
                hypothesis_of.append(len(hypothesis_speeds))
            hypothesis_speeds.append(alt)
    pending: list[np.ndarray] = []

    def restart_sampler(rng: np.random.Generator) -> np.ndarray:
        # odd restarts: anywhere in the bounds (the momentum solution can be wrong when the
        # vehicles touch again after the impact); even ones: the next best hypothesis of
        # step 2a, else speeds in the COLM windows
        x = lower + rng.random(n) * span
        r = restart_sampler.count
        restart_sampler.count += 1
        if r % 2 == 1:
            return x
        if pending:
            return pending.pop(0)
        for j, (lo, hi) in windows.items():
            x[j] = lo + rng.random() * (hi - lo)
        return x

    restart_sampler.count = 0

    # step 2a: with the speeds held at a momentum solution, fit the other unknowns (impact
    # point, plane, ε, μ, …): given the right speeds the rest poses pin them down, while a
    # search that starts with them wrong trades them against the speeds. The rotation
    # hypotheses race (successive halving on full simulations) and the best goes on.
    tracker = _Tracker(objective)
    callback, display = _progress(progress, max_evals + (polish_evals if polish else 0), tracker)
    j_target = None if target is None else (target * objective.c) ** 2
    restart_above = (0.1 * objective.c) ** 2
    phases: list[Any] = []
    with display:
        held = sorted(windows)
        others = [j for j in range(n) if j not in held]
        if hypothesis_speeds and others:
            # each hypothesis with its physics seed and with the case's own impact values;
            # the better of the two starts, with a small step (2 % of the range) on the
            # seeded coordinates only if it already meets the evidence within tolerance
            candidates, owner, seeded_flag = [], [], []
            for h, sp in zip(hypothesis_of, seeds):
                xs = x0.copy()
                for j, v in sp.items():
                    xs[j] = v
                candidates.append(xs)
                owner.append(h)
                seeded_flag.append(True)
            for h, sp in enumerate(hypothesis_speeds):
                plain = x0.copy()
                for j, v in sp.items():
                    plain[j] = v
                candidates.append(plain)
                owner.append(h)
                seeded_flag.append(False)
            f_start = tracker(np.array(candidates))
            starts, start_stds = [], []
            for h in range(len(hypothesis_speeds)):
                mine = [i for i in range(len(candidates)) if owner[i] == h]
                i = min(mine, key=lambda i: f_start[i])
                starts.append(candidates[i])
                sd = stds.copy()
                if seeded_flag[i] and f_start[i] <= objective.c ** 2:
                    sd[others] = 0.02
                start_stds.append(sd)
            pre = race(tracker, lower, upper, starts, others, stds=start_stds, seed=seed,
                       budget=int(race_share * max_evals), popsize=popsize, good=restart_above, callback=callback)
            pre.evaluations += len(candidates)
            pre.calls += 1
            pre.samples_x = np.concatenate([np.array(candidates), pre.samples_x])
            pre.samples_f = np.concatenate([f_start, pre.samples_f])
            phases.append(pre)
            order = sorted(range(len(starts)), key=lambda i: pre.f[i])
            x0 = pre.x[order[0]].copy()
            pending.extend(pre.x[i].copy() for i in order[1:])
            if pre.f[order[0]] <= restart_above:
                # a momentum solution fits: refine around it
                stds[others] = 0.1
            else:
                # none does (secondary contacts, a rotation not tried): search wide
                stds[:] = 0.25
        # step 2b: polish the best start locally; when that does not meet the evidence
        # closely, every unknown with CMA-ES and restarts, then the polish again
        local_polish = polish
        used = sum(p.evaluations for p in phases)
        local = None
        if local_polish and phases:
            local = minimize(tracker, lower, upper, x0, seed=seed + 1, max_evals=1, target=j_target, polish=local_polish,
                             polish_evals=polish_evals, global_search=False, residuals=tracker.residuals,
                             callback=_offset_callback(callback, used))
            phases.append(local)
            x0 = local.x.copy()
            used += local.evaluations
        if local is None or local.f > restart_above:
            opt = minimize(tracker, lower, upper, x0, stds=stds, seed=seed + 2, max_evals=max(max_evals - used, 10),
                           restarts=restarts, popsize=popsize, target=j_target, restart_above=restart_above,
                           polish=local_polish, polish_evals=polish_evals, restart_sampler=restart_sampler,
                           callback=_offset_callback(callback, used), residuals=tracker.residuals)
            phases.append(opt)
            used += opt.evaluations
            # step 2c: the evidence is still missed (RMS of the terms above one tolerance):
            # more restarts, anywhere in the bounds or from the other hypotheses, up to
            # `extend` times the budget; every third round searches close around the best
            # point so far (a narrow basin next to it is found from there, not from afar)
            round_ = 0
            while extend > 1 and tracker.best > objective.c ** 2 and used < extend * max_evals - 10:
                round_ += 1
                if round_ % 3 == 0:
                    start = min(phases, key=_phase_best)
                    start = np.asarray(start.x if np.ndim(start.x) == 1 else start.x[int(np.argmin(start.f))], float)
                    step = LOCAL_RESTART_STEP
                else:
                    start = restart_sampler(np.random.default_rng(seed + 100 + round_))
                    step = 0.25
                more = minimize(tracker, lower, upper, start, stds=np.full(n, step), seed=seed + 100 + round_,
                                max_evals=min(max_evals, int(extend * max_evals) - used), restarts=restarts,
                                popsize=popsize, target=j_target, restart_above=restart_above, polish=local_polish,
                                polish_evals=polish_evals, restart_sampler=restart_sampler,
                                callback=_offset_callback(callback, used), residuals=tracker.residuals)
                phases.append(more)
                used += more.evaluations
                if more.evaluations <= 1:
                    break
    opt = _merge(phases)

    # the fit, compared with every evidence item
    spec_fit = objective.spec_at(opt.x)
    spec_fit["options"]["record"] = True
    result = objective.engine.simulate(spec_fit, cancel=cancel)
    ev = evaluate_evidence(case, result)
    delta_t = ev["trajectory_error"]["delta_T"]

    # solution space: the evaluated samples whose every item is within tolerance
    max_norm = np.concatenate(tracker.max_norm) if tracker.max_norm else np.zeros(0)
    ok = max_norm <= 1.0 if len(max_norm) == len(opt.samples_f) else np.zeros(len(opt.samples_f), bool)
    ranges = {"samples_within_tolerance": int(ok.sum()), "note": (
        "range of each parameter over the evaluated samples whose every evidence item is within "
        "tolerance; the search concentrates its samples, so this is a lower bound on the solution "
        "space, not a confidence interval"), "parameters": {}}
    if ok.any():
        sel = opt.samples_x[ok]
        for j, p in enumerate(params):
            ranges["parameters"][p.path] = [float(sel[:, j].min()), float(sel[:, j].max())]

    fit = ReconstructionResult(
        parameters=params, x=opt.x, objective=opt.f, delta_T=delta_t, evidence=ev, spec=spec_fit, result=result,
        optimizer=opt, delta_T_trace=tracker.delta_t_trace, colm=colm, plausibility=[],
        solution_ranges=ranges, wall_time=0.0, seed=seed,
        simulations=objective.simulations + 1 + (colm.simulations if colm is not None else 0),
        case=case, is_case=is_case, messages=messages,
    )
    fit.plausibility = check_plausibility(case, spec_fit, result, params, opt.x, ev["items"])
    fit.wall_time = time.perf_counter() - t0
    return fit
