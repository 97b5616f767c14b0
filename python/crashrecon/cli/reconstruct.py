"""The ``crashrecon colm`` and ``crashrecon reconstruct`` commands.

Registered on the main ``crashrecon`` app by :func:`register` (called from ``cli/__init__.py``). Values given on the command line follow the case-file rule: a bare number is
SI (m, kg, m/s, rad), a string carries its unit (``"30 deg"``, ``"50 km/h"``, ``"40 ft"``).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional

import typer

from ..errors import CaseError, CrashreconError, Problem, UnitError
from . import _common

if TYPE_CHECKING:
    from rich.console import Console

__all__ = ["register"]

#: What `reconstruct` writes into its output folder (replaced as a whole).
RECONSTRUCTION_OUTPUTS = ("reconstruction.json", "convergence.png", "scene.png", "fitted-case.yaml", "posterior")


def _stdout() -> Console:
    from rich.console import Console

    return Console(highlight=False, soft_wrap=False)


def _pair(option: str, text: Optional[str], kind: str, *, required: bool = True) -> tuple[float, float] | None:
    """``"1500 kg,1200 kg"`` → (1500.0, 1200.0) in SI; one value is used for both."""
    from ..units import to_si

    if text is None:
        if required:
            raise CaseError([Problem(option, "required (two values, one per vehicle: `A,B`)")])
        return None
    parts = [p.strip() for p in text.split(",")]
    if len(parts) == 1:
        parts = parts * 2
    if len(parts) != 2 or not all(parts):
        raise CaseError([Problem(option, f"must be one value or two separated by a comma, got '{text}'")])
    out = []
    for p in parts:
        try:
            out.append(to_si(float(p), kind) if _is_number(p) else to_si(p, kind))
        except UnitError as exc:
            raise CaseError([Problem(option, str(exc))]) from None
    return out[0], out[1]


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _fmt(x: Any, digits: int = 2) -> str:
    if x is None or not isinstance(x, (int, float)) or not math.isfinite(x):
        return "–"
    return f"{x:.{digits}f}"


# --------------------------------------------------------------------------------------
# colm
# --------------------------------------------------------------------------------------


def _print_colm(result: Any, names: list[str]) -> None:
    from rich.table import Table

    out = _stdout()
    conf = int(round(100 * result.confidence))
    t = Table(title=f"impact speeds from conservation of linear momentum; {conf} % windows, first order and "
                    "Monte Carlo", title_justify="left")
    for col in ("vehicle", "v (m/s)", "v (km/h)", "σ (m/s)", "1st order (km/h)", "Monte Carlo (km/h)"):
        t.add_column(col, justify="left" if col == "vehicle" else "right")
    for w, name in zip(result.speeds, names):
        fo = w.window_first_order
        mc = w.window_mc
        t.add_row(name, _fmt(w.nominal), _fmt(3.6 * w.nominal, 1), _fmt(w.sd_first_order),
                  f"{_fmt(3.6 * fo[0], 1)} … {_fmt(3.6 * fo[1], 1)}",
                  f"{_fmt(3.6 * mc[0], 1)} … {_fmt(3.6 * mc[1], 1)}" if mc else "–")
    out.print(t)
    prop = result.propagation
    s = Table(title="inputs and their share of the first-order variance", title_justify="left")
    for col in ("input", "value", "σ", "∂v₁/∂x", "share v₁", "∂v₂/∂x", "share v₂"):
        s.add_column(col, justify="left" if col == "input" else "right")
    for j, name in enumerate(prop.names):
        value, sd = prop.values[j], prop.sd_inputs[j]
        is_angle = name.startswith(("theta", "phi", "grade"))
        shown = f"{math.degrees(value):.2f} deg" if is_angle else f"{value:.4g}"
        sd_shown = f"{math.degrees(sd):.2f} deg" if is_angle else f"{sd:.3g}"
        s.add_row(name, shown, sd_shown, f"{prop.jacobian[0, j]:.4g}", f"{100 * prop.variance_share[0, j]:.0f} %",
                  f"{prop.jacobian[1, j]:.4g}", f"{100 * prop.variance_share[1, j]:.0f} %")
    out.print(s)
    out.print(f"post-impact speeds: {_fmt(result.speed_after[0])} / {_fmt(result.speed_after[1])} m/s; "
              f"kinetic energy {_fmt(result.energy_before / 1e3, 1)} kJ before, "
              f"{_fmt(result.energy_after / 1e3, 1)} kJ after the impact")
    for d in result.departures:
        rot = f", rotation {math.degrees(d.rotation):.0f} deg" if d.rotation is not None else ""
        out.print(f"  {names[result.vehicles.index(d.vehicle)] if d.vehicle in result.vehicles else d.vehicle}: "
                  f"departure {_fmt(d.speed)} ± {_fmt(float(d.sd[0]))} m/s at {math.degrees(d.course):.1f} ± "
                  f"{math.degrees(float(d.sd[1])):.1f} deg, yaw rate {_fmt(d.yaw_rate)} rad/s{rot} "
                  f"(rest missed by {d.position_error:.3f} m)")
    if result.simulations:
        joint = "; then both together" if result.impact_index is not None else ""
        out.print(f"ran: {result.simulations} post-impact simulations (each vehicle alone from its impact pose, "
                  f"fitted to its rest pose per rotation hypothesis, until a combination is consistent with "
                  f"angular momentum{joint}), {_samples(result)} Monte Carlo samples of the momentum balance")
    elif prop.samples is not None:
        out.print(f"ran: {_samples(result)} Monte Carlo samples of the momentum balance (no simulation)")
    for w in result.warnings:
        sys.stderr.write(f"warning: {w}\n")


def _samples(result: Any) -> str:
    prop = result.propagation
    kept = 0 if prop.samples is None else int(prop.samples.shape[0])
    return f"{kept + prop.rejected:,} ({prop.rejected:,} rejected as non-physical)"


def colm_command(
    case_path: Optional[Path] = typer.Argument(None, metavar="[CASE]", help="Case file: its first two-vehicle impact and rest evidence."),
    post_impact: str = typer.Option("simulate", "--post-impact", help="With a case: `simulate` (fit each vehicle's post-impact motion to its rest pose) or `slide` (straight slide to stop)."),
    mass: Optional[str] = typer.Option(None, "--mass", help="Masses `m1,m2` (\"1500 kg,1200 kg\")."),
    approach: Optional[str] = typer.Option(None, "--approach", help="Approach directions θ1,θ2 from +X (\"0 deg,90 deg\")."),
    departure: Optional[str] = typer.Option(None, "--departure", help="Departure directions φ1,φ2 from +X."),
    speed_after: Optional[str] = typer.Option(None, "--speed-after", help="Post-impact speeds v1',v2' (or give --slide)."),
    slide: Optional[str] = typer.Option(None, "--slide", help="Slide-to-stop distances d1,d2 (instead of --speed-after)."),
    mu: Optional[str] = typer.Option(None, "--mu", help="Road friction for the slides (one value or two)."),
    braking: str = typer.Option("1", "--braking", help="Braking efficiency n_b of the slides (1 = all wheels locked)."),
    grade: str = typer.Option("0", "--grade", help="Grade along each slide, positive uphill (\"2 deg\" or \"3 %\")."),
    sd_mass: Optional[str] = typer.Option(None, "--sd-mass", help="σ of the masses (default 3 %)."),
    sd_approach: Optional[str] = typer.Option(None, "--sd-approach", help="σ of the approach directions (default 2 deg)."),
    sd_departure: str = typer.Option("3 deg", "--sd-departure", help="σ of the departure directions (flags only)."),
    sd_speed_after: str = typer.Option("0", "--sd-speed-after", help="σ of the post-impact speeds (flags only)."),
    sd_slide: str = typer.Option("0.5 m", "--sd-slide", help="σ of the slide distances."),
    sd_mu: str = typer.Option("0.05", "--sd-mu", help="σ of the road friction of the slides."),
    samples: int = typer.Option(20000, "--samples", help="Monte Carlo samples (0: first order only)."),
    confidence: float = typer.Option(0.95, "--confidence", help="Coverage of the speed windows."),
    seed: int = typer.Option(0, "--seed", help="Random seed (Monte Carlo, post-impact fits)."),
    threads: Optional[int] = typer.Option(None, "--threads", help="Engine threads (default: all cores)."),
    as_json: bool = typer.Option(False, "--json", help="Print the result as JSON."),
) -> None:
    """Impact speeds and speed windows from conservation of linear momentum (two vehicles)."""
    from ..colm import ColmInputs, SlideToStop, colm_from_case, solve_colm

    if not 0 < confidence < 1:
        raise CaseError([Problem("--confidence", f"must be between 0 and 1, got {confidence}")])
    if samples < 0:
        raise CaseError([Problem("--samples", f"must be >= 0, got {samples}")])
    if case_path is not None:
        from ..case import load_case

        case = load_case(case_path)
        if len(case.vehicles) < 2:
            raise CaseError([Problem("vehicles", "COLM needs two vehicles")], case.source)
        try:
            result = colm_from_case(
                case, post_impact=post_impact, n_samples=samples, seed=seed, confidence=confidence, threads=threads,
                sd_mass=_pair("--sd-mass", sd_mass, "mass", required=False),
                sd_approach=_pair("--sd-approach", sd_approach, "angle", required=False),
            )
        except ValueError as exc:
            raise CrashreconError(f"{case.source}: {exc}") from None
        names = [case.vehicle_name(k) for k in result.vehicles]
    else:
        m = _pair("--mass", mass, "mass")
        th = _pair("--approach", approach, "angle")
        ph = _pair("--departure", departure, "angle")
        sm = _pair("--sd-mass", sd_mass, "mass", required=False) or (0.03 * m[0], 0.03 * m[1])
        sa = _pair("--sd-approach", sd_approach, "angle", required=False) or (math.radians(2.0),) * 2
        sdp = _pair("--sd-departure", sd_departure, "angle")
        if (speed_after is None) == (slide is None):
            raise CaseError([Problem("--speed-after", "give either --speed-after or --slide (with --mu)")])
        if speed_after is not None:
            inputs = ColmInputs(mass=m, approach=th, departure=ph, speed_after=_pair("--speed-after", speed_after, "speed"),
                                sd_mass=sm, sd_approach=sa, sd_departure=sdp,
                                sd_speed_after=_pair("--sd-speed-after", sd_speed_after, "speed"))
        else:
            d = _pair("--slide", slide, "length")
            f = _pair("--mu", mu, "dimensionless")
            nb = _pair("--braking", braking, "dimensionless")
            g = _grade_pair(grade)
            sd_d = _pair("--sd-slide", sd_slide, "length")
            sd_f = _pair("--sd-mu", sd_mu, "dimensionless")
            slides = tuple(SlideToStop(d[k], f[k], nb[k], g[k], sd_distance=sd_d[k], sd_mu=sd_f[k]) for k in (0, 1))
            inputs = ColmInputs(mass=m, approach=th, departure=ph, slide=slides, sd_mass=sm, sd_approach=sa,
                                sd_departure=sdp)
        result = solve_colm(inputs, n_samples=samples, seed=seed, confidence=confidence)
        names = ["V1", "V2"]
    if as_json:
        from ..output.resultdoc import to_jsonable

        sys.stdout.write(json.dumps(to_jsonable(result.as_dict()), indent=2, allow_nan=False) + "\n")
        for w in result.warnings:
            sys.stderr.write(f"warning: {w}\n")
        return
    _print_colm(result, names)


def _grade_pair(text: str) -> tuple[float, float]:
    """Grades as angles; ``"3 %"`` is read as a slope (rise over run)."""
    parts = [p.strip() for p in text.split(",")]
    if len(parts) == 1:
        parts *= 2
    out = []
    for p in parts:
        if p.endswith("%"):
            try:
                out.append(math.atan(float(p[:-1]) / 100.0))
            except ValueError:
                raise CaseError([Problem("--grade", f"cannot read '{p}'")]) from None
        else:
            out.append(_pair("--grade", p, "angle")[0])
    if len(out) != 2:
        raise CaseError([Problem("--grade", f"must be one value or two, got '{text}'")])
    return out[0], out[1]


# --------------------------------------------------------------------------------------
# reconstruct
# --------------------------------------------------------------------------------------


def _print_fit(fit: Any, case: Any) -> None:
    from rich.table import Table

    out = _stdout()
    t = Table(title=f"{case.name or 'case'}: best fit ({fit.optimizer.evaluations} simulations, "
                    f"{fit.wall_time:.1f} s, seed {fit.seed})", title_justify="left")
    for col in ("parameter", "value", "bounds", "start"):
        t.add_column(col, justify="left" if col == "parameter" else "right")
    for p, v in zip(fit.parameters, fit.x):
        t.add_row(p.name, *(_show(p.path, x) for x in (v,)), f"{_show(p.path, p.lower)} … {_show(p.path, p.upper)}",
                  _show(p.path, p.start))
    out.print(t)
    out.print(_common.evidence_table(fit.evidence["items"]))
    te = fit.evidence["trajectory_error"]
    if te["delta_T"] is not None:
        out.print(f"trajectory error δ_T = {te['percent']:.2f} % (δ_xy = {_fmt(te['delta_xy'], 4)}, "
                  f"δ_ψ = {_fmt(te['delta_psi'], 4)}); objective J = {fit.objective:.3g}")
    s = fit.evidence["summary"]
    out.print(f"{s['within_tolerance']} of {s['evaluated']} evidence items within tolerance; search stopped: "
              f"{fit.optimizer.stop}")
    if fit.colm is not None:
        w = ", ".join(f"{case.vehicle_name(k)} {3.6 * s.window[0]:.1f}–{3.6 * s.window[1]:.1f} km/h"
                      for k, s in zip(fit.colm.vehicles, fit.colm.speeds))
        out.print(f"momentum (COLM) windows used as the seed: {w}")
    for w in fit.warnings:
        sys.stderr.write(f"warning: {w}\n")


def _show(path: str, value: float) -> str:
    """A parameter value in the unit a reader expects (deg for angles, km/h for speeds)."""
    from ..case import parameter_kind

    try:
        _, kind = parameter_kind(path)
    except ValueError:
        kind = "dimensionless"
    if kind == "angle":
        return f"{math.degrees(value):.2f} deg"
    if kind == "speed":
        return f"{value:.3f} m/s ({3.6 * value:.1f} km/h)"
    if kind == "length":
        return f"{value:.3f} m"
    return f"{value:.4g}"


def reconstruct_command(
    case_path: Path = typer.Argument(..., metavar="CASE", help="Case file with `free` unknowns and `evidence`."),
    outdir: Optional[Path] = typer.Option(None, "-o", "--output", help="Output directory (default: <case name>-reconstruction)."),
    seed: int = typer.Option(0, "--seed", help="Random seed: a run is deterministic for its seed."),
    max_evals: int = typer.Option(3000, "--max-evals", help="Simulation budget of the global search."),
    restarts: int = typer.Option(2, "--restarts", help="CMA-ES restarts after a run that ends above the threshold."),
    extend: float = typer.Option(12.0, "--extend", help="While the fit misses the evidence, restart up to this many times the budget (1: never)."),
    polish: str = typer.Option("least-squares", "--polish", help="Local polish: least-squares, nelder-mead, cma or none."),
    no_colm: bool = typer.Option(False, "--no-colm", help="Do not seed the speeds with the momentum windows."),
    threads: Optional[int] = typer.Option(None, "--threads", help="Engine threads (default: all cores)."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress display."),
    as_json: bool = typer.Option(False, "--json", help="Print reconstruction.json to stdout instead of the tables."),
    posterior: int = typer.Option(0, "--posterior", min=0, help="Also sample the posterior with this many particles (0: no): the impact speeds' credible intervals and the court section, in <output>/posterior/."),
) -> None:
    """Fit a case's free parameters to its evidence (CMA-ES seeded by COLM, then a polish);
    with ``--posterior N``, also the posterior of the impact speeds (as ``crashrecon
    uncertainty``), the best fit marked on it."""
    from ..case import load_case
    from ..reconstruct import reconstruct

    if polish not in ("least-squares", "nelder-mead", "cma", "none"):
        raise CaseError([Problem("--polish", f"must be least-squares, nelder-mead, cma or none, got '{polish}'")])
    if max_evals < 10:
        raise CaseError([Problem("--max-evals", f"must be >= 10, got {max_evals}")])
    from ..output.atomic import atomic_directory, check_replaceable, relocated

    case = load_case(case_path)
    from rich.console import Console

    show = not quiet and not as_json and Console(stderr=True).is_terminal
    if extend < 1:
        raise CaseError([Problem("--extend", f"must be >= 1, got {extend}")])
    target = outdir if outdir is not None else Path(f"{case_path.stem}-reconstruction")
    check_replaceable(target, RECONSTRUCTION_OUTPUTS)
    fit = reconstruct(case, seed=seed, max_evals=max_evals, restarts=restarts, extend=extend,
                      polish=None if polish == "none" else polish, use_colm=not no_colm, threads=threads,
                      progress=show)
    post = prepared = None
    if posterior:
        from ..sensitivity.study import load_study, prepare_case
        from ..sensitivity.uncertainty import run_posterior

        prepared = prepare_case(case, seed=seed, name=case.name or case_path.stem)
        post = run_posterior(prepared, load_study(None), particles=posterior, seed=seed, threads=threads)
    with atomic_directory(target, RECONSTRUCTION_OUTPUTS) as work:
        paths = fit.write(work)
        if post is not None:
            from .. import engine
            from ..case import case_hash
            from ..sensitivity.report import write_uncertainty
            from ..sensitivity.uncertainty import first_impact_speeds

            best = first_impact_speeds(fit.result.impacts, list(post.speeds))
            written = write_uncertainty(prepared, work / "posterior", post=post, engine_version=engine.version(),
                                        case_sha256=case_hash(case), marks=dict(zip(post.speeds, best)),
                                        mark_label="best fit")
            paths["posterior"] = written["court_md"].parent
    paths = relocated(paths, work, target)
    if as_json:
        sys.stdout.write(Path(paths["result"]).read_text(encoding="utf-8"))
        return
    _print_fit(fit, case)
    if post is not None:
        from ..sensitivity.report import speed_sentence

        for r in post.speed_rows(prepared.vehicle_names):
            _stdout().print(speed_sentence(r))
    _stdout().print("written: " + ", ".join(str(p) for p in paths.values()))


# --------------------------------------------------------------------------------------
# registration
# --------------------------------------------------------------------------------------


def register(app: typer.Typer) -> None:
    """Add ``colm`` and ``reconstruct`` to ``app`` (once)."""
    names = {c.name for c in app.registered_commands}
    if "colm" not in names:
        app.command("colm")(_common.guarded(colm_command))
    if "reconstruct" not in names:
        app.command("reconstruct")(_common.guarded(reconstruct_command))
