"""``crashrecon sensitivity`` and ``crashrecon uncertainty`` (see ``docs/sensitivity.md``)."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any, Optional

import typer

from . import _common

__all__ = ["register"]

_SCHEDULER_HELP = "Run on a Dask distributed scheduler at this address (tcp://HOST:PORT)."
_DASK_LOCAL_HELP = "Run on a local Dask cluster with N worker processes."
_MAX_FAILURES_HELP = ("Largest fraction of failed samples (invalid model, numerical failure, …) a study accepts "
                      "before it stops with exit code 2 (default 0.01).")


def _progress_display(enabled: bool):
    """(callback, context manager) showing a rich progress bar on stderr."""
    import contextlib

    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
    )

    console = Console(stderr=True)
    if not enabled or not console.is_terminal:
        return None, contextlib.nullcontext()
    progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                        console=console, transient=True)
    task = progress.add_task("", total=1)

    def callback(done: int, total: int, label: str) -> None:
        progress.update(task, completed=done, total=max(total, 1), description=label[:50])

    return callback, progress


def _runner(scheduler: Optional[str], dask_local: Optional[int], threads: Optional[int], chunk_size: Optional[int],
            store: Optional[Path], progress: Any, max_failures: Optional[float] = None):
    from ..errors import CrashreconError
    from ..sensitivity.execution import MAX_FAILURE_FRACTION, ExecutionConfig, Runner

    if scheduler is not None and dask_local is not None:
        raise CrashreconError("give either --scheduler or --dask-local, not both")
    if scheduler is not None and not scheduler.startswith(("tcp://", "tls://", "inproc://", "ws://", "wss://")):
        raise CrashreconError(f"--scheduler must be an address such as tcp://HOST:PORT, got '{scheduler}'")
    config = ExecutionConfig(scheduler=scheduler, dask_local=dask_local, threads=threads, chunk_size=chunk_size,
                             store=store, progress=progress,
                             max_failure_fraction=MAX_FAILURE_FRACTION if max_failures is None else max_failures)
    try:
        return Runner(config)
    except (OSError, TimeoutError) as exc:
        raise CrashreconError(f"cannot reach the Dask scheduler {scheduler or '(local cluster)'}: {exc}") from None


def _store_path(outdir: Path, fresh: bool) -> Path:
    path = outdir / "partial-results.bin"
    if fresh:
        path.unlink(missing_ok=True)
    return path


#: What `sensitivity` and `uncertainty` write into their output folder (replaced as a whole;
#: the partial-results file of an interrupted run stays in the folder until a run completes).
STUDY_OUTPUTS = (
    "summary.html", "oat.json", "morris.json", "sobol.json", "uncertainty.json", "variations.csv", "ranking.csv",
    "parabolas.csv", "indices.csv", "pareto_total.png", "pareto_grid.png", "error_vs_parameter", "bars_*.png",
    "court_section.html", "court_section.md", "posterior_speeds.png", "posterior_samples.csv", "tornado_speed_*.png",
    "mc_summary.csv", "mc_samples.csv", "mc_histograms.png", "mc_tornado.png", "partial-results.bin",
)


def _keep_store(store: Path, work: Path, keep: bool) -> None:
    # the store lives in the output folder (an interrupted run resumes from it); it goes with
    # the old folder unless asked to keep it
    if keep and store.exists():
        store.replace(work / store.name)


def _say(text: str) -> None:
    sys.stdout.write(text + "\n")
    sys.stdout.flush()


def _chunk_failures_exit_1(fn):
    """A chunk that failed on every attempt: its message and exit code 1 (the execution
    failed, not the input; a rerun resumes from the partial results file)."""
    import functools

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        from ..sensitivity.execution import ChunkFailure

        try:
            return fn(*args, **kwargs)
        except ChunkFailure as exc:
            sys.stderr.write(f"error: {exc}\n")
            raise typer.Exit(1) from None

    return wrapper


def _execution_lines(stats: Any) -> list[str]:
    """Resumed chunks, failed attempts and statuses, for the console."""
    lines = [f"chunks: {stats.chunks} run, {stats.chunks_reused} resumed from the partial results file, "
             f"{len(stats.failed_attempts)} failed attempts ({stats.chunks_retried} chunks rerun successfully)"]
    for a in stats.failed_attempts[:5]:
        lines.append(f"  failed: {a['label']} chunk {a['chunk']} (samples {a['samples'][0]}–{a['samples'][1] - 1}), "
                     f"attempt {a['attempt']}: {a['error']}")
    lines.append("samples by status: " + (", ".join(f"{k}: {v}" for k, v in stats.status.items()) or "none"))
    return lines


def register(app: typer.Typer) -> None:
    """Add the ``sensitivity`` and ``uncertainty`` commands to the ``crashrecon`` app."""
    @app.command()
    @_common.guarded
    @_chunk_failures_exit_1
    def sensitivity(
        case_paths: list[Path] = typer.Argument(..., metavar="CASE...", help="Case files (YAML or JSON)."),
        method: str = typer.Option("oat", "--method", help="oat (study B, one at a time), morris or sobol."),
        levels: Optional[int] = typer.Option(None, "--levels", min=2, help="OAT levels per parameter (default 13, or the study file's)."),
        samples: Optional[int] = typer.Option(None, "--samples", min=2, help="Sobol base sample N (power of two, default 256) or Morris trajectories (default 20)."),
        study_path: Optional[Path] = typer.Option(None, "--study", help="Study file: parameter limits, extra parameters (docs/sensitivity.md)."),
        only: Optional[str] = typer.Option(None, "--only", help="Comma-separated study-B parameter keys to vary (default: all 20)."),
        reference: str = typer.Option("auto", "--reference", help="Reference of the errors: optimum (the reconstruction's fit), case (as given), or auto (optimum where possible)."),
        reference_evals: int = typer.Option(1500, "--reference-evals", min=10, help="Simulation budget of each reference reconstruction."),
        seed: int = typer.Option(0, "--seed", help="Seed of the Morris/Sobol design and of the reconstruction."),
        outdir: Optional[Path] = typer.Option(None, "-o", "--output", help="Output directory (default: sensitivity-<method>)."),
        scheduler: Optional[str] = typer.Option(None, "--scheduler", help=_SCHEDULER_HELP),
        dask_local: Optional[int] = typer.Option(None, "--dask-local", min=1, help=_DASK_LOCAL_HELP),
        threads: Optional[int] = typer.Option(None, "--threads", min=1, help="Local threads (default: all cores)."),
        chunk_size: Optional[int] = typer.Option(None, "--chunk-size", min=1, help="Samples per chunk."),
        fresh: bool = typer.Option(False, "--fresh", help="Ignore a partial results file left by an interrupted run."),
        keep_partial: bool = typer.Option(False, "--keep-partial", help="Keep the partial results file after success."),
        max_failures: float = typer.Option(0.01, "--max-failures", min=0.0, max=1.0, help=_MAX_FAILURES_HELP),
    ) -> None:
        """Sensitivity of a reconstruction to its inputs: study B's OAT study, Morris or Sobol."""
        from .. import engine
        from ..case import load_case
        from ..errors import CrashreconError
        from ..sensitivity import report
        from ..sensitivity.global_ import run_global
        from ..sensitivity.oat import run_oat
        from ..sensitivity.study import load_study, prepare_case, study_parameters

        if method not in ("oat", "morris", "sobol"):
            raise CrashreconError(f"--method must be oat, morris or sobol, got '{method}'")
        study = load_study(study_path)
        if only:
            keys = [k.strip() for k in only.split(",") if k.strip()]
            from ..sensitivity.parameters import STUDY_B_KEYS

            bad = [k for k in keys if k not in STUDY_B_KEYS]
            if bad:
                raise CrashreconError(f"--only: unknown parameter(s) {', '.join(bad)} (known: {', '.join(STUDY_B_KEYS)})")
            study.only = keys
        from ..output.atomic import atomic_directory, check_replaceable, relocated

        target = outdir if outdir is not None else Path(f"sensitivity-{method}")
        check_replaceable(target, STUDY_OUTPUTS)
        cases = []
        for p in case_paths:
            case = load_case(p)
            prepared = prepare_case(case, reference=reference, reference_evals=reference_evals, seed=seed,
                                    name=case.name or p.stem)
            if any(c.name == prepared.name for c in cases):
                prepared.name = f"{prepared.name} ({p.stem})"
            _say(f"{prepared.name}: reference = {prepared.note}")
            cases.append(prepared)
        params = study_parameters(study, cases)
        store = _store_path(target, fresh)
        callback, display = _progress_display(True)
        t0 = time.perf_counter()
        with display, _runner(scheduler, dask_local, threads, chunk_size, store, callback, max_failures) as runner, \
                atomic_directory(target, STUDY_OUTPUTS) as work:
            if method == "oat":
                result = run_oat(cases, params, levels=levels or study.levels, runner=runner)
                written = report.write_oat(result, work, engine_version=engine.version(), runner_text=runner.describe(),
                                           seconds=time.perf_counter() - t0, execution=runner.stats.to_dict())
                top = result.ranking("dT")[:10]
                _say("top parameters by mean total trajectory error δ_T:")
                for r in top:
                    _say(f"  {r['rank']:2d}. {r['title']:<48} {r['mean']:8.2f} %   cumulative {r['cumulative']:5.1f} %")
                cmp = report.compare_with_study_b(result.ranking("dT"))
                _say(f"in common with study B's top ten: {cmp['common_count']} ({', '.join(map(str, cmp['common']))})")
            else:
                results = [run_global(c, params, method, n=samples, seed=seed, runner=runner) for c in cases]
                written = report.write_global(results, work, engine_version=engine.version(), runner_text=runner.describe(),
                                              execution=runner.stats.to_dict())
                for r in results:
                    _say(f"{r.case}: {r.samples} simulations; by {'ST' if method == 'sobol' else 'mu*'} of δ_T:")
                    for p, v, ci in r.ranking("dT")[:10]:
                        _say(f"  {p.title:<48} {v:8.3f} ± {ci:.3f}")
            stats, where = runner.stats, runner.describe()
            _keep_store(store, work, keep_partial)
        written = relocated(written, work, target)
        _say(f"{stats.samples} simulations in {time.perf_counter() - t0:.1f} s ({where})")
        for line in _execution_lines(stats):
            _say(line)
        _say(f"written: {written['summary']} and {len(written) - 1} more files in {target}")

    @app.command()
    @_common.guarded
    @_chunk_failures_exit_1
    def uncertainty(
        case_path: Path = typer.Argument(..., metavar="CASE", help="Case file (YAML or JSON)."),
        samples: int = typer.Option(10000, "--samples", min=0, help="Monte Carlo samples of the uncertain inputs (0: none)."),
        particles: int = typer.Option(1000, "--particles", min=0, help="Posterior particles (0: no posterior)."),
        study_path: Optional[Path] = typer.Option(None, "--study", help="Study file: input distributions, tolerance reading (docs/sensitivity.md)."),
        reference: str = typer.Option("case", "--reference", help="Base point of the Monte Carlo: case (as given) or optimum."),
        seed: int = typer.Option(0, "--seed", help="Seed of the samples and the sampler."),
        calibration: Optional[Path] = typer.Option(None, "--calibration", help="calibration.json of benchmarks/calibration_bench.py, quoted in the court section."),
        outdir: Optional[Path] = typer.Option(None, "-o", "--output", help="Output directory (default: <case>-uncertainty)."),
        scheduler: Optional[str] = typer.Option(None, "--scheduler", help=_SCHEDULER_HELP),
        dask_local: Optional[int] = typer.Option(None, "--dask-local", min=1, help=_DASK_LOCAL_HELP),
        threads: Optional[int] = typer.Option(None, "--threads", min=1, help="Local threads (default: all cores)."),
        chunk_size: Optional[int] = typer.Option(None, "--chunk-size", min=1, help="Samples per chunk."),
        fresh: bool = typer.Option(False, "--fresh", help="Ignore a partial results file left by an interrupted run."),
        keep_partial: bool = typer.Option(False, "--keep-partial", help="Keep the partial results file after success."),
        max_failures: float = typer.Option(0.01, "--max-failures", min=0.0, max=1.0, help=_MAX_FAILURES_HELP),
    ) -> None:
        """Monte Carlo of a case's outputs and the evidence-conditioned range of its impact speeds."""
        import json

        from .. import engine
        from ..case import case_hash, load_case
        from ..errors import CrashreconError
        from ..sensitivity import report
        from ..sensitivity.study import load_study, prepare_case
        from ..sensitivity.uncertainty import (
            resolve_inputs,
            run_monte_carlo,
            run_posterior,
        )

        if samples == 0 and particles == 0:
            raise CrashreconError("nothing to do: --samples and --particles are both 0")
        study = load_study(study_path)
        calib = None
        if calibration is not None:
            try:
                calib = json.loads(calibration.read_text(encoding="utf-8"))
            except (OSError, ValueError) as exc:
                raise CrashreconError(f"cannot read {calibration}: {exc}") from None
        from ..output.atomic import atomic_directory, check_replaceable, relocated

        case = load_case(case_path)
        target = outdir if outdir is not None else Path(f"{case_path.stem}-uncertainty")
        check_replaceable(target, STUDY_OUTPUTS)
        prepared = prepare_case(case, reference=reference, seed=seed, name=case.name or case_path.stem)
        store = _store_path(target, fresh)
        callback, display = _progress_display(True)
        t0 = time.perf_counter()
        mc = post = None
        with display, _runner(scheduler, dask_local, threads, chunk_size, store, callback, max_failures) as runner, \
                atomic_directory(target, STUDY_OUTPUTS) as work:
            if samples:
                inputs = resolve_inputs(prepared, study)
                mc = run_monte_carlo(prepared, inputs, samples, seed=seed, runner=runner)
            if particles:
                if not case.free:
                    _say("no free parameters in the case: posterior skipped")
                else:
                    post = run_posterior(prepared, study, particles=particles, seed=seed, runner=runner, threads=threads)
            written = report.write_uncertainty(prepared, work, mc=mc, post=post, engine_version=engine.version(),
                                               case_sha256=case_hash(case), runner_text=runner.describe(), calibration=calib,
                                               execution=runner.stats.to_dict())
            stats, where = runner.stats, runner.describe()
            _keep_store(store, work, keep_partial)
        written = relocated(written, work, target)
        if mc is not None:
            _say(f"Monte Carlo: {mc.samples} samples; " + ", ".join(f"{k}: {v}" for k, v in mc.status_counts().items()))
            for note in mc.failure_notes():
                _say(f"  {note}")
            _say("  held fixed (taken as exact): " + ("; ".join(mc.held_fixed) or "none of study B's parameters"))
        if post is not None:
            for r in post.speed_rows(prepared.vehicle_names):
                lo, hi = r["ci90"]
                if not r["n"]:
                    _say(f"{r['name']}: impact speed undefined (no posterior sample has an impact of {r['name']})")
                    continue
                left = f" (over {r['n']} of {r['particles']} samples; the rest have no impact)" if r["n"] < r["particles"] else ""
                _say(f"{r['name']}: impact speed {3.6 * r['median']:.1f} km/h, 90 % interval {3.6 * lo:.1f}–{3.6 * hi:.1f} km/h{left}")
            _say("posterior: held fixed (taken as exact, not in the intervals): "
                 + ("; ".join(post.held_fixed) or "none of study B's parameters"))
            nuisance = post.names[post.n_free:]
            if nuisance:
                _say("posterior: nuisance inputs sampled: " + "; ".join(nuisance))
            if post.failed_evaluations or post.status.get("time limit"):
                _say("posterior: samples by status: " + ", ".join(f"{k}: {v}" for k, v in post.status.items()))
        _say(f"{stats.samples} simulations in {time.perf_counter() - t0:.1f} s ({where})")
        for line in _execution_lines(stats):
            _say(line)
        _say(f"written: {written['summary']} and {len(written) - 1} more files in {target}")
