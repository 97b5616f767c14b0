"""Bounded global search for a population-evaluated objective: CMA-ES with restarts, then a
local polish.

The objective of a reconstruction is discontinuous (impact or none, a spin more or less, a
wheel that locks), so the search is derivative-free and global: CMA-ES (``cma``, Hansen)
in coordinates normalised to the unit box, a whole population per objective call (one
``engine.batch`` call), restarts with a doubled population (IPOP) from points drawn by a
seeded restart sampler, and a final Nelder–Mead (scipy) or small CMA-ES polish from the
best point. Everything random draws from generators seeded by ``seed``, so a run is
deterministic.
"""

from __future__ import annotations

import contextlib
import math
import threading
import warnings
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

__all__ = ["OptimizeResult", "RaceResult", "TracePoint", "minimize", "race"]

#: Objective value given to samples that fail (invalid model, non-finite result).
FAILED = 1e6


@dataclass
class TracePoint:
    """Convergence record after one objective call."""

    evaluations: int
    best: float
    generation_best: float
    phase: str
    run: int


@dataclass
class OptimizeResult:
    """Best point (physical units), its value, counts and the convergence trace."""

    x: np.ndarray
    f: float
    evaluations: int
    calls: int
    trace: list[TracePoint]
    runs: list[dict]
    stop: str
    #: every evaluated point and its value, for solution-space summaries
    samples_x: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 0)))
    samples_f: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))


class _Budget(Exception):
    pass


class _Strategy:
    """``cma.CMAEvolutionStrategy`` in the unit box; a one-dimensional problem (which CMA-ES
    does not support) runs in two dimensions with the second coordinate ignored. cma's
    warnings are silenced around its calls; ``warnings.catch_warnings`` swaps process-wide
    state, so those calls hold :data:`_CMA_LOCK` (they are cheap next to the simulations)."""

    def __init__(self, cma, start_u, sigma0: float, opts: dict) -> None:
        self.pad = len(start_u) == 1
        start = list(start_u) + [0.5] if self.pad else list(start_u)
        if self.pad and "CMA_stds" in opts:
            opts = {**opts, "CMA_stds": list(opts["CMA_stds"]) + [0.25]}
        with _quiet_cma():
            self.es = cma.CMAEvolutionStrategy(start, sigma0, opts)
        self._asked: np.ndarray | None = None

    def stop(self):
        return self.es.stop()

    def ask(self) -> np.ndarray:
        with _quiet_cma():
            self._asked = np.clip(np.array(self.es.ask()), 0.0, 1.0)
        return self._asked[:, :1] if self.pad else self._asked

    def tell(self, values) -> None:
        with _quiet_cma():
            self.es.tell(list(self._asked), list(values))


#: Serialises the calls into cma (see :class:`_Strategy`).
_CMA_LOCK = threading.Lock()


@contextlib.contextmanager
def _quiet_cma():
    with _CMA_LOCK, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        yield


def minimize(
    fun: Callable[[np.ndarray], np.ndarray],
    lower: np.ndarray,
    upper: np.ndarray,
    x0: np.ndarray,
    *,
    stds: np.ndarray | None = None,
    sigma0: float = 1.0,
    seed: int = 0,
    max_evals: int = 4000,
    restarts: int = 3,
    popsize: int | None = None,
    target: float | None = None,
    restart_above: float | None = None,
    polish: str | None = "nelder-mead",
    polish_evals: int = 400,
    restart_sampler: Callable[[np.random.Generator], np.ndarray] | None = None,
    incpopsize: float = 1.5,
    stagnation: int = 30,
    callback: Callable[[TracePoint], None] | None = None,
    tolx: float = 1e-6,
    residuals: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]] | None = None,
    global_search: bool = True,
) -> OptimizeResult:
    """Minimise ``fun`` (rows of physical points (N, n) → values (N,)) within bounds.

    ``stds``: initial step per coordinate as a fraction of its range (default 0.25),
    scaled by ``sigma0``. ``target``: stop as soon as the best value is at or below it.
    ``restarts``: further CMA-ES runs (population × ``incpopsize`` each time) after a run
    that ends above ``target`` (and above ``restart_above`` when given), starting from
    ``restart_sampler(rng)`` (default: uniform in the box). A run also ends when its best
    value improved by less than 5 % over its last ``stagnation`` generations: in a basin
    that is not the global one it would only creep.
    ``polish``: ``"least-squares"`` (scipy's bounded trust-region least squares on the
    residual vector, needs ``residuals(X) → (values, residual rows)`` whose squared sum is
    proportional to the value; the finite-difference Jacobian is one call of n rows),
    ``"nelder-mead"``, ``"cma"`` (a small run around the best point) or ``None``.
    ``global_search=False`` skips the CMA-ES runs (polish only). The total number of
    evaluations stays within ``max_evals`` (+ one population) plus ``polish_evals``.
    """
    # cma (about 1.5 s to import with the scipy.stats it pulls in) only where a CMA-ES run
    # can happen: a least-squares polish alone needs scipy.optimize
    cma = None
    if global_search or polish == "cma":
        import cma

    lower = np.asarray(lower, dtype=float)
    upper = np.asarray(upper, dtype=float)
    span = upper - lower
    if np.any(span <= 0):
        raise ValueError("every upper bound must exceed its lower bound")
    n = lower.size
    rng = np.random.default_rng(seed)
    stds_u = np.full(n, 0.25) if stds is None else np.clip(np.asarray(stds, dtype=float), 1e-4, 1.0)

    def to_x(u: np.ndarray) -> np.ndarray:
        return lower + np.clip(u, 0.0, 1.0) * span

    def to_u(x: np.ndarray) -> np.ndarray:
        return np.clip((np.asarray(x, dtype=float) - lower) / span, 0.0, 1.0)

    state = {"evals": 0, "calls": 0, "best_f": math.inf, "best_u": to_u(x0)}
    trace: list[TracePoint] = []
    all_u: list[np.ndarray] = []
    all_f: list[np.ndarray] = []

    limit = {"evals": max_evals}

    def evaluate(us: np.ndarray, phase: str, run: int, want_residuals: bool = False):
        if state["evals"] >= limit["evals"]:
            raise _Budget
        us = np.atleast_2d(us)
        R = None
        if want_residuals:
            f, R = residuals(to_x(us))
            f = np.asarray(f, dtype=float).reshape(-1)
        else:
            f = np.asarray(fun(to_x(us)), dtype=float).reshape(-1)
        f = np.where(np.isfinite(f), f, FAILED)
        state["evals"] += len(us)
        state["calls"] += 1
        all_u.append(us.copy())
        all_f.append(f.copy())
        i = int(np.argmin(f))
        if f[i] < state["best_f"]:
            state["best_f"] = float(f[i])
            state["best_u"] = us[i].copy()
        point = TracePoint(state["evals"], state["best_f"], float(f[i]), phase, run)
        trace.append(point)
        if callback is not None:
            callback(point)
        return (f, R) if want_residuals else f

    def reached() -> bool:
        return target is not None and state["best_f"] <= target

    runs: list[dict] = []
    stop = "restarts exhausted" if global_search else "polished"
    base_pop = popsize or 4 + int(3 * math.log(max(n, 2)))
    try:
        evaluate(to_u(x0)[None, :], "start", 0)
        for run in range(restarts + 1 if global_search else 0):
            if reached():
                stop = "target reached"
                break
            start = to_u(x0) if run == 0 else to_u(restart_sampler(rng) if restart_sampler else lower + rng.random(n) * span)
            pop = int(round(base_pop * incpopsize**run))
            run_stop = _cma_run(cma, evaluate, start, sigma0, stds_u, pop, rng, max_evals - state["evals"],
                                tolx, f"cma run {run + 1}", run, reached, stagnation)
            runs.append({"run": run, "popsize": pop, "stop": run_stop, "best": state["best_f"],
                         "evaluations": state["evals"]})
            if reached():
                stop = "target reached"
                break
            if restart_above is not None and state["best_f"] <= restart_above:
                stop = "converged within the restart threshold"
                break
    except _Budget:
        stop = "evaluation budget"
    if polish and not reached():
        limit["evals"] = state["evals"] + polish_evals
        try:
            if polish == "least-squares":
                if residuals is None:
                    raise ValueError("polish='least-squares' needs residuals=")
                _least_squares(evaluate, state, n, tolx)
            elif polish == "nelder-mead":
                _nelder_mead(evaluate, state, n, polish_evals, tolx)
            elif polish == "cma":
                _cma_run(cma, evaluate, state["best_u"].copy(), 0.05, stds_u, base_pop, rng,
                         polish_evals, tolx * 0.1, "polish", len(runs), reached, stagnation)
            else:
                raise ValueError(f"unknown polish {polish!r}: use 'least-squares', 'nelder-mead', 'cma' or None")
        except _Budget:
            pass
        if reached():
            stop = "target reached"
    su = np.concatenate(all_u) if all_u else np.zeros((0, n))
    sf = np.concatenate(all_f) if all_f else np.zeros(0)
    return OptimizeResult(
        x=to_x(state["best_u"]), f=state["best_f"], evaluations=state["evals"], calls=state["calls"],
        trace=trace, runs=runs, stop=stop, samples_x=to_x(su) if len(su) else su, samples_f=sf,
    )


def _cma_run(cma, evaluate, start_u, sigma0, stds_u, popsize, rng, budget, tolx, phase, run, reached,
             stagnation) -> str:
    """One CMA-ES run in the unit box; returns why it stopped."""
    if budget <= 0:
        raise _Budget
    # cma's own seeding reseeds numpy's *global* generator and samples from it, so two
    # searches in one process (threads: Dask workers, the web server, a thread pool over
    # tests) would draw from one interleaved stream and change each other's results. Each
    # run gets a private generator instead: ``RandomState(seed).randn`` is the stream cma
    # would have drawn after ``np.random.seed(seed)``, so a lone search is unchanged.
    randn = np.random.RandomState(int(rng.integers(1, 2**31 - 1))).randn
    opts = {
        "bounds": [0.0, 1.0],
        "popsize": int(popsize),
        "seed": float("nan"),  # no global reseeding: the samples come from ``randn``
        "randn": randn,
        "CMA_stds": list(stds_u),
        "maxfevals": int(budget),
        "tolx": tolx,
        "tolfun": 1e-14,
        "tolfunhist": 1e-14,
        "tolflatfitness": 20,
        "verbose": -9,
        "verb_log": 0,
        "verb_disp": 0,
    }
    es = _Strategy(cma, start_u, sigma0, opts)
    history: list[float] = []
    while not es.stop():
        us = es.ask()
        f = evaluate(us, phase, run)
        es.tell(f)
        if reached():
            return "target reached"
        history.append(min(float(np.min(f)), history[-1]) if history else float(np.min(f)))
        if stagnation and len(history) > stagnation and history[-1] > 0.95 * history[-1 - stagnation]:
            return "stagnation"
    return ", ".join(sorted(es.stop())) or "stopped"


def _least_squares(evaluate, state, n, tolx) -> None:
    """Bounded trust-region least squares (scipy ``trf``) from the best point in the unit
    box; forward-difference Jacobian with steps of 1e-4 of each range (inward at a bound)."""
    from scipy.optimize import least_squares

    h = 1e-4
    last: dict[str, np.ndarray] = {}

    def residual(u: np.ndarray) -> np.ndarray:
        u = np.clip(u, 0.0, 1.0)
        _, R = evaluate(u[None, :], "polish (least squares)", -1, want_residuals=True)
        last["u"], last["r"] = u.copy(), R[0].copy()
        return R[0]

    def jacobian(u: np.ndarray) -> np.ndarray:
        u = np.clip(u, 0.0, 1.0)
        r0 = last["r"] if "u" in last and np.array_equal(last["u"], u) else residual(u)
        steps = np.where(u + h <= 1.0, h, -h)
        rows = np.tile(u, (n, 1)) + np.diag(steps)
        _, R = evaluate(rows, "polish (least squares)", -1, want_residuals=True)
        return (R - r0[None, :]).T / steps[None, :]

    start = state["best_u"].copy()
    r0 = residual(start)
    if r0.size == 0:
        return
    with np.errstate(all="ignore"):  # thread-local, unlike warnings.catch_warnings (see _Strategy)
        least_squares(residual, start, jac=jacobian, bounds=(0.0, 1.0), method="trf", x_scale="jac",
                      xtol=max(tolx * 1e-3, 1e-12), ftol=1e-12, gtol=1e-12)


def _nelder_mead(evaluate, state, n, max_evals, tolx) -> None:
    """Bounded Nelder–Mead from the best point (one simulation per call)."""
    from scipy.optimize import minimize as sp_minimize

    start = state["best_u"].copy()
    # initial simplex: steps of 2 % of each range, inward from the bounds
    simplex = [start]
    for j in range(n):
        p = start.copy()
        p[j] = p[j] + 0.02 if p[j] + 0.02 <= 1.0 else p[j] - 0.02
        simplex.append(p)

    def f1(u: np.ndarray) -> float:
        return float(evaluate(np.clip(u, 0.0, 1.0)[None, :], "polish", -1)[0])

    with np.errstate(all="ignore"):
        sp_minimize(f1, start, method="Nelder-Mead", bounds=[(0.0, 1.0)] * n,
                    options={"maxfev": int(max_evals), "xatol": tolx, "fatol": 1e-14,
                             "initial_simplex": np.array(simplex), "adaptive": n > 4})


@dataclass
class RaceResult:
    """Outcome of :func:`race`: per start its best full point and value, the winner, the
    counts, the trace and every evaluated (full) point."""

    x: list[np.ndarray]
    f: list[float]
    winner: int
    evaluations: int
    calls: int
    trace: list[TracePoint]
    samples_x: np.ndarray
    samples_f: np.ndarray


def race(
    fun: Callable[[np.ndarray], np.ndarray],
    lower: np.ndarray,
    upper: np.ndarray,
    starts: list[np.ndarray],
    free: list[int],
    *,
    stds: np.ndarray | list[np.ndarray] | None = None,
    seed: int = 0,
    budget: int = 1000,
    popsize: int | None = None,
    good: float | None = None,
    callback: Callable[[TracePoint], None] | None = None,
) -> RaceResult:
    """Successive halving over several starting points: one CMA-ES per start varies the
    coordinates ``free`` (the others stay at the start's values); all surviving
    populations go to ``fun`` in one call per generation; after each round the worse half
    is dropped. ``budget`` is split evenly over ⌈log₂ K⌉ + 1 rounds. The starts themselves
    are evaluated first. ``stds``: initial steps (fractions of the ranges, full length),
    one array for all starts or one per start. Stops early once a start's best value is
    ≤ ``good``.
    """
    import cma

    lower = np.asarray(lower, dtype=float)
    upper = np.asarray(upper, dtype=float)
    span = upper - lower
    free = list(free)
    k = len(starts)
    m = len(free)
    rng = np.random.default_rng(seed)
    pop = popsize or 4 + int(3 * math.log(max(m, 1)))
    if stds is None:
        per_start = [np.full(m, 0.25)] * k
    elif isinstance(stds, list):
        per_start = [np.clip(np.asarray(sd, dtype=float)[free], 1e-4, 1.0) for sd in stds]
    else:
        per_start = [np.clip(np.asarray(stds, dtype=float)[free], 1e-4, 1.0)] * k
    base = [np.asarray(s, dtype=float).copy() for s in starts]
    # the starts themselves first
    f0 = np.asarray(fun(np.array(base)), dtype=float).reshape(-1)
    f0 = np.where(np.isfinite(f0), f0, FAILED)
    best_f = [float(v) for v in f0]
    best_x = [b.copy() for b in base]
    strategies = []
    # the racing strategies share one generator, reseeded as each is made (what cma's own
    # seeding does to numpy's global one), but private to this race (see ``_cma_run``)
    shared = np.random.RandomState()
    for b, stds_u in zip(base, per_start):
        u0 = np.clip((b[free] - lower[free]) / span[free], 0.0, 1.0)
        shared.seed(int(rng.integers(1, 2**31 - 1)))
        strategies.append(_Strategy(cma, u0, 1.0, {
            "bounds": [0.0, 1.0], "popsize": pop, "seed": float("nan"), "randn": shared.randn,
            "CMA_stds": list(stds_u), "tolx": 1e-6, "tolfun": 1e-14, "tolfunhist": 1e-14,
            "verbose": -9, "verb_log": 0, "verb_disp": 0}))
    alive = list(range(k))
    rounds = int(math.ceil(math.log2(k))) + 1 if k > 1 else 1
    per_round = max((budget - k) // rounds, pop)
    evals, calls = k, 1
    overall = float(f0.min())
    trace: list[TracePoint] = [TracePoint(evals, overall, overall, "race: the starts", 0)]
    if callback is not None:
        callback(trace[0])
    all_x: list[np.ndarray] = [np.array(base)]
    all_f: list[np.ndarray] = [f0]
    for r in range(rounds):
        if good is not None and min(best_f[i] for i in alive) <= good:
            break
        spent = 0
        while spent < per_round and alive:
            running = [i for i in alive if not strategies[i].stop()]
            if not running:
                break
            asked = {i: strategies[i].ask() for i in running}
            rows = []
            for i in running:
                X = np.tile(base[i], (len(asked[i]), 1))
                X[:, free] = lower[free] + asked[i] * span[free]
                rows.append(X)
            X = np.concatenate(rows)
            f = np.asarray(fun(X), dtype=float).reshape(-1)
            f = np.where(np.isfinite(f), f, FAILED)
            evals += len(X)
            calls += 1
            spent += len(X)
            all_x.append(X)
            all_f.append(f)
            pos = 0
            for i in running:
                fi = f[pos:pos + len(asked[i])]
                Xi = X[pos:pos + len(asked[i])]
                pos += len(asked[i])
                strategies[i].tell(fi)
                j = int(np.argmin(fi))
                if fi[j] < best_f[i]:
                    best_f[i], best_x[i] = float(fi[j]), Xi[j].copy()
            overall = min(overall, float(f.min()))
            point = TracePoint(evals, overall, float(f.min()), f"race round {r + 1} ({len(alive)} left)", r)
            trace.append(point)
            if callback is not None:
                callback(point)
            if good is not None and min(best_f[i] for i in alive) <= good:
                break
        if good is not None and min(best_f[i] for i in alive) <= good:
            break
        if len(alive) > 1:
            alive.sort(key=lambda i: best_f[i])
            alive = alive[: max(1, (len(alive) + 1) // 2)]
    winner = int(np.argmin(best_f))
    return RaceResult(best_x, best_f, winner, evals, calls, trace,
                      np.concatenate(all_x) if all_x else np.zeros((0, lower.size)),
                      np.concatenate(all_f) if all_f else np.zeros(0))
