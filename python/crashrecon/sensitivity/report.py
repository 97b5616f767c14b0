"""Files of the sensitivity and uncertainty studies: CSV, PNG, JSON and HTML summaries.

Every file is written atomically (:mod:`crashrecon.output.atomic`); HTML pages embed their
pictures as base64 PNG and reference nothing outside themselves. The uncertainty page
carries the section a reconstructionist would put in front of a court
(:func:`court_section`), also written on its own as HTML and Markdown.
"""

from __future__ import annotations

import base64
import csv
import io
import json
import math
import platform
from collections.abc import Sequence
from html import escape
from pathlib import Path
from typing import Any

import numpy as np

from .. import provenance
from ..output.atomic import write_bytes_atomic, write_text_atomic
from . import plots
from .oat import MEASURES

__all__ = [
    "STUDY_B_TOP_TEN",
    "compare_with_study_b",
    "court_section",
    "speed_sentence",
    "write_csv",
    "write_global",
    "write_oat",
    "write_uncertainty",
]

#: Study B's ten most influential parameters (Table 2 numbers), in its order (§8 of the
#: paper: "distance, trajectory and angular error in the simulation are most influenced by").
STUDY_B_TOP_TEN = (20, 3, 1, 8, 7, 13, 18, 4, 2, 16)

#: The ten named in the paper's abstract, a different set (Table 2's parameters 1–10).
STUDY_B_ABSTRACT_TEN = (10, 9, 8, 7, 6, 5, 4, 3, 2, 1)


def write_csv(path: str | Path, rows: Sequence[dict[str, Any]], columns: Sequence[str] | None = None) -> Path:
    """Rows as CSV (columns: the first row's keys unless given)."""
    buf = io.StringIO()
    if columns is None:
        # every key of every row, in first-seen order
        seen: dict[str, None] = {}
        for r in rows:
            seen.update(dict.fromkeys(r))
        columns = list(seen)
    cols = list(columns)
    w = csv.DictWriter(buf, fieldnames=cols, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: _cell(r.get(k)) for k in cols})
    return write_text_atomic(path, buf.getvalue())


def _cell(v: Any) -> Any:
    if isinstance(v, float):
        return "" if not math.isfinite(v) else repr(v)
    if isinstance(v, (tuple, list)):
        return " ".join(str(_cell(x)) for x in v)
    return "" if v is None else v


def _json(path: Path, data: Any) -> Path:
    def default(o: Any) -> Any:
        if isinstance(o, np.ndarray):
            return o.tolist()
        if isinstance(o, (np.floating, np.integer)):
            return o.item()
        return str(o)

    def clean(o: Any) -> Any:
        if isinstance(o, float) and not math.isfinite(o):
            return None
        if isinstance(o, dict):
            return {str(k): clean(v) for k, v in o.items()}
        if isinstance(o, (list, tuple)):
            return [clean(v) for v in o]
        if isinstance(o, np.ndarray):
            return clean(o.tolist())
        if isinstance(o, (np.floating, np.integer)):
            return clean(o.item())
        return o

    return write_text_atomic(path, json.dumps(clean(data), indent=2, ensure_ascii=False, default=default) + "\n")


def _img(png: bytes, alt: str) -> str:
    return f'<img alt="{escape(alt)}" src="data:image/png;base64,{base64.b64encode(png).decode()}">'


def _f(x: Any, digits: int = 2) -> str:
    try:
        x = float(x)
    except (TypeError, ValueError):
        return escape(str(x))
    return "–" if not math.isfinite(x) else f"{x:.{digits}f}"


_CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1150px; color: #222; line-height: 1.4; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.8em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: right; }
th { background: #f2f2f2; } td.l, th.l { text-align: left; }
img { max-width: 100%; } .note { color: #555; font-size: 0.9em; }
.court { border: 2px solid #444; padding: 0.5em 1.2em; background: #fcfcf7; }
"""


def _page(title: str, body: str) -> str:
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{escape(title)}</title>"
            f"<style>{_CSS}</style></head><body>\n<h1>{escape(title)}</h1>\n{body}\n</body></html>\n")


def _table(header: Sequence[str], rows: Sequence[Sequence[Any]], left: Sequence[int] = (0,)) -> str:
    h = "".join(f'<th class="{"l" if i in left else ""}">{escape(str(c))}</th>' for i, c in enumerate(header))
    body = []
    for r in rows:
        body.append("<tr>" + "".join(f'<td class="{"l" if i in left else ""}">{c}</td>' for i, c in enumerate(r)) + "</tr>")
    return f"<table><tr>{h}</tr>{''.join(body)}</table>"


def _identification(engine_version: str, extra: dict[str, str] | None = None, seed: int | None = None) -> str:
    # the provenance stamp: which build of which commit, where, with which seed
    stamp = provenance.stamp(seed)
    rows = [("engine", escape(f"{engine_version} / build {provenance.summary(stamp)}")),
            ("package", escape(f"crashrecon {stamp['package_version']}")),
            ("git commit", escape(f"{stamp['git_commit']} (dirty: {stamp['git_dirty']})")),
            *([("source commit", escape(stamp["source_commit"]))]
              if stamp["source_commit"] and stamp["source_commit"] != stamp["git_commit"] else []),
            ("python", escape(platform.python_version())),
            ("machine", escape(f"{platform.system()} {platform.machine()}")),
            ("platform", escape(stamp["platform"])),
            ("seed", escape("none" if seed is None else str(seed)))]
    rows += [(escape(k), escape(v)) for k, v in (extra or {}).items()]
    return _table(["", ""], rows, left=(0, 1))


# --------------------------------------------------------------------------------------
# one-at-a-time
# --------------------------------------------------------------------------------------


def compare_with_study_b(ranking: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Our top ten against study B's (Table 2 numbers): common members, ranks."""
    ours = [r["number"] for r in ranking if r.get("number") is not None][:10]
    rank_of = {r["number"]: r["rank"] for r in ranking if r.get("number") is not None}
    common = [n for n in STUDY_B_TOP_TEN if n in ours]
    return {
        "ours": ours,
        "study_b": list(STUDY_B_TOP_TEN),
        "common": common,
        "common_count": len(common),
        "our_rank_of_study_b": {n: rank_of.get(n) for n in STUDY_B_TOP_TEN},
        "top3_match": [n for n in ours[:3] if n in STUDY_B_TOP_TEN[:3]],
        "abstract_list_common": [n for n in STUDY_B_ABSTRACT_TEN if n in ours],
    }


def write_oat(result: Any, outdir: str | Path, *, engine_version: str = "?", runner_text: str = "local",
              seconds: float | None = None, execution: dict[str, Any] | None = None) -> dict[str, Path]:
    """CSV of every variation, ranking and parabola CSVs, Pareto and error-vs-parameter
    charts, ``oat.json`` and ``summary.html``."""
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    paths: dict[str, Path] = {}
    paths["variations"] = write_csv(out / "variations.csv", result.rows())
    ranking_rows = []
    for m in MEASURES:
        for r in result.ranking(m):
            ranking_rows.append({"measure": m, **r})
    paths["ranking"] = write_csv(out / "ranking.csv", ranking_rows,
                                 ["measure", "rank", "number", "key", "label", "mean", "share", "cumulative", "cases"])
    paths["parabolas"] = write_csv(out / "parabolas.csv", result.fits(),
                                   ["case", "number", "parameter", "measure", "unit", "a", "b", "c", "r2", "points"])
    total = result.ranking("dT")
    pareto = plots.pareto_png(total, title="Pareto: mean trajectory error δ_T over the cases (both vehicles)")
    paths["pareto"] = write_bytes_atomic(out / "pareto_total.png", pareto)
    grid = plots.pareto_grid_png(result)
    paths["pareto_grid"] = write_bytes_atomic(out / "pareto_grid.png", grid)
    curves: dict[str, bytes] = {}
    (out / "error_vs_parameter").mkdir(exist_ok=True)
    for p in result.parameters:
        if result.by_parameter(p.key):
            png = plots.error_vs_parameter_png(result, p.key)
            curves[p.key] = png
            name = f"{p.number:02d}_{p.key}.png" if p.number is not None else f"x_{_safe(p.key)}.png"
            paths[f"curve:{p.key}"] = write_bytes_atomic(out / "error_vs_parameter" / name, png)
    cmp = compare_with_study_b(total)
    doc = {
        "schema": "crashrecon-sensitivity-oat/1",
        "levels": result.levels,
        "engine_version": engine_version,
        "provenance": provenance.stamp(),
        "cases": [{"name": c.name, "reference": c.reference_source, "note": c.note,
                   "reference_rest_pose": c.reference.rest_pose, "normalisers": c.reference.to_dict()} for c in result.cases],
        "parameters": [{"number": p.number, "key": p.key, "label": p.label, "mode": p.mode, "low": p.low, "high": p.high,
                        "range": p.range_text(), "meaning": p.meaning} for p in result.parameters],
        "ranking": {m: result.ranking(m) for m in MEASURES},
        "skipped": [{"case": c, "parameter": k, "why": w} for (c, k), w in result.skipped.items()],
        "approximations": [{"case": c, "parameter": k, "why": w} for (c, k), w in result.approximations.items()],
        "comparison_with_study_b": cmp,
        "run": {"where": runner_text, "seconds": seconds},
        "status": {"failed": sum(s.failed for s in result.series), "time_limited": sum(s.time_limited for s in result.series)},
    }
    if execution is not None:
        doc["execution"] = execution
    paths["json"] = _json(out / "oat.json", doc)
    html = _oat_html(result, total, cmp, pareto, grid, curves, engine_version, runner_text)
    if execution is not None:
        html = html.replace("</body>", f"<p class=\"note\">{escape(_execution_text(execution))}</p>\n</body>", 1)
    paths["summary"] = write_text_atomic(out / "summary.html", html)
    return paths


def _safe(text: str) -> str:
    return "".join(ch if ch.isalnum() else "_" for ch in text)[:60]


def _oat_html(result, total, cmp, pareto, grid, curves, engine_version, runner_text) -> str:
    parts = ["<p>One-at-a-time study after Bogdanović et al. (study B): each parameter over "
             f"{result.levels} evenly spaced levels of its range, the others at the reference; errors δ_xy, δ_ψ and "
             "δ_T (study B eq. (1), equal weights) of the rest poses against each case's reference simulation, so the "
             "reference has error 0 (study B's normalisation). Means over the levels, then over the cases where a "
             "parameter applies.</p>"]
    parts.append(_identification(engine_version, {"run": runner_text}))
    parts.append("<h2>Cases</h2>")
    parts.append(_table(["case", "reference", "vehicles", "first impact"], [
        (escape(c.name), escape(c.note), escape(", ".join(c.vehicle_names)),
         escape("none" if c.frame is None else f"t = {c.frame.time:.3f} s, {'explicit' if c.frame.explicit_index is not None else 'detected'}"))
        for c in result.cases], left=(0, 1, 2, 3)))
    parts.append("<h2>Top parameters (mean total δ_T)</h2>")
    top = [r for r in total][:10]
    parts.append(_table(["rank", "parameter", "mean δ_T (%)", "share (%)", "cumulative (%)", "cases"], [
        (r["rank"], escape(r["title"]), _f(r["mean"]), _f(r["share"], 1), _f(r["cumulative"], 1), r["cases"]) for r in top],
        left=(1,)))
    n80 = next((r["rank"] for r in total if r["cumulative"] >= 80.0), None)
    if n80 is not None:
        parts.append(f"<p>{n80} of {len(total)} ranked parameters make up 80 % of the summed mean error "
                     "(study B: 10 of 20).</p>")
    parts.append("<h2>Comparison with study B's top ten</h2>")
    parts.append(f"<p>Study B (§8): {', '.join(map(str, cmp['study_b']))}. Here: {', '.join(map(str, cmp['ours']))}. "
                 f"In common: {cmp['common_count']} ({', '.join(map(str, cmp['common'])) or 'none'}).</p>")
    parts.append(_table(["study B rank", "parameter", "rank here"], [
        (k + 1, n, cmp["our_rank_of_study_b"].get(n) or "not applicable") for k, n in enumerate(cmp["study_b"])], left=()))
    parts.append("<h2>Pareto charts</h2>" + _img(pareto, "Pareto of total trajectory error") + _img(grid, "Pareto grid"))
    parts.append("<h2>Parameters and how they are applied</h2>")
    parts.append(_table(["#", "parameter", "range", "meaning here"], [
        (p.number if p.number is not None else "", escape(p.label), escape(p.range_text()), escape(p.meaning))
        for p in result.parameters], left=(1, 2, 3)))
    if result.skipped:
        parts.append("<h2>Not applicable</h2>" + _table(["case", "parameter", "why"], [
            (escape(c), escape(k), escape(w)) for (c, k), w in result.skipped.items()], left=(0, 1, 2)))
    if result.approximations:
        parts.append("<h2>Approximations</h2>" + _table(["case", "parameter", "note"], [
            (escape(c), escape(k), escape(w)) for (c, k), w in result.approximations.items()], left=(0, 1, 2)))
    failed = sum(s.failed for s in result.series)
    if failed:
        parts.append(f"<p class=\"note\">{failed} variations failed (invalid model or numerical failure); they are "
                     "listed in variations.csv and left out of the means.</p>")
    moving = sum(s.time_limited for s in result.series)
    if moving:
        parts.append(f"<p class=\"note\">{moving} variations were still moving at the time limit (no rest pose); they "
                     "are listed in variations.csv (status time limit) and left out of the means.</p>")
    parts.append("<h2>Error against parameter value (with fitted parabolas)</h2>")
    for key, png in curves.items():
        parts.append(_img(png, key))
    return _page("Sensitivity: one-at-a-time study of study B's parameters", "\n".join(parts))


# --------------------------------------------------------------------------------------
# global
# --------------------------------------------------------------------------------------


def write_global(results: Sequence[Any], outdir: str | Path, *, engine_version: str = "?",
                 runner_text: str = "local", execution: dict[str, Any] | None = None) -> dict[str, Path]:
    """``indices.csv`` (every case, measure and parameter), bar charts per case, HTML."""
    from .global_ import mean_over_cases

    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    paths: dict[str, Path] = {}
    rows = [row for r in results for row in r.rows()]
    paths["indices"] = write_csv(out / "indices.csv", rows)
    method = results[0].method if results else "?"
    parts = [f"<p>{escape(method.capitalize())} global sensitivity (SALib) of study B's error measures to the same "
             "parameters and ranges as the one-at-a-time study, every parameter sampled uniformly over its range.</p>",
             _identification(engine_version, {"run": runner_text}, seed=getattr(results[0], "seed", None) if results else None)]
    if execution is not None:
        parts.append(f"<p class=\"note\">{escape(_execution_text(execution))}</p>")
    mean = mean_over_cases(results)
    if len(results) > 1 and mean:
        label = "mean ST" if method == "sobol" else "mean μ* / max μ* of its case"
        parts.append(f"<h2>Over the cases ({label}, total δ_T)</h2>")
        parts.append(_table(["parameter", label, "cases"], [(escape(r["title"]), _f(r["mean"], 3), r["cases"]) for r in mean]))
    for r in results:
        png = plots.global_bars_png(r, "dT")
        paths[f"bars:{r.case}"] = write_bytes_atomic(out / f"bars_{_safe(r.case)}.png", png)
        parts.append(f"<h2>{escape(r.case)}</h2>")
        parts.append(f"<p>{r.samples} simulations, seed {r.seed}; {r.failed} failed.</p>")
        for note in r.notes:
            parts.append(f"<p class=\"note\">{escape(note)}</p>")
        parts.append(_img(png, r.case))
        head = ["parameter", *r.columns]
        parts.append(_table(head, [(escape(p.title), *(_f(v, 3) for v in (r.indices["dT"][c][j] for c in r.columns)))
                                   for j, p in enumerate(r.parameters)] if "dT" in r.indices else []))
        if r.skipped:
            parts.append("<p class=\"note\">not applicable: " + escape("; ".join(f"{k} ({w})" for k, w in r.skipped.items())) + "</p>")
    paths["summary"] = write_text_atomic(out / "summary.html", _page(f"Sensitivity: {method} indices", "\n".join(parts)))
    paths["json"] = _json(out / f"{method}.json", {"schema": f"crashrecon-sensitivity-{method}/1", "engine_version": engine_version,
                                                  "provenance": provenance.stamp(getattr(results[0], "seed", None) if results else None),
                                                  "results": [{"case": r.case, "samples": r.samples, "failed": r.failed,
                                                               "notes": r.notes, "skipped": r.skipped,
                                                               "parameters": [p.key for p in r.parameters],
                                                               "indices": r.indices} for r in results],
                                                  "mean_over_cases": mean, "execution": execution})
    return paths


# --------------------------------------------------------------------------------------
# uncertainty
# --------------------------------------------------------------------------------------


def _kmh(v: float) -> str:
    if v is None or not math.isfinite(v):
        return "undefined"
    return f"{3.6 * v:.1f} km/h ({3.6 * v / 1.609344:.1f} mph)"


def speed_sentence(r: dict[str, Any]) -> str:
    """One vehicle's impact speed in words; never a NaN (an undefined statistic is said)."""
    if not r["n"]:
        return (f"{r['name']}: the impact speed is undefined: none of the {r['particles']} posterior samples has an "
                f"impact of {r['name']}" + (f" ({r['failed']} could not be re-simulated)" if r["failed"] else "") + ".")
    text = (f"{r['name']}: most probable impact speed {_kmh(r['median'])}; with 90 % probability between "
            f"{_kmh(r['ci90'][0])} and {_kmh(r['ci90'][1])}; with 95 % probability between "
            f"{_kmh(r['ci95'][0])} and {_kmh(r['ci95'][1])}.")
    left = r["particles"] - r["n"]
    if left:
        why = []
        if r["without_impact"]:
            why.append(f"{r['without_impact']} without an impact of {r['name']}")
        if r["failed"]:
            why.append(f"{r['failed']} whose re-simulation failed")
        text += (f" These figures are over {r['n']} of the {r['particles']} posterior samples; "
                 f"{' and '.join(why)} are left out of every one of them.")
    return text


def _held_fixed_sentence(held: Sequence[str]) -> str:
    listed = "; ".join(held) if held else "none of study B's parameters"
    return ("Held fixed (taken as exact, so their uncertainty is NOT in the intervals): " + listed
            + "; and every other input of the case that is not listed as unknown below (vehicle dimensions, masses "
            "and inertias unless listed, tire properties, driver inputs).")


def _failure_sentence(post: Any) -> str | None:
    parts = []
    n = post.smc.evaluations
    if post.failed_evaluations:
        parts.append(f"{post.failed_evaluations} of the {n} simulations failed ("
                     + ", ".join(f"{k}: {c}" for k, c in post.status.items() if k not in ("at rest", "time limit"))
                     + ") and were given zero likelihood")
    moving = post.status.get("time limit", 0)
    if moving:
        parts.append(f"{moving} were still moving at the time limit and were given zero likelihood for the rest "
                     "evidence")
    if post.failed_attempts:
        parts.append(f"{len(post.failed_attempts)} chunk attempts failed and were rerun (the result is the rerun's)")
    if not parts:
        return None
    return "Failures: " + "; ".join(parts) + "."


def court_section(post: Any, prepared: Any, *, engine_version: str = "?", case_sha256: str = "?",
                  calibration: dict[str, Any] | None = None) -> tuple[str, str]:
    """The report section on the impact speeds, as (HTML fragment, Markdown)."""
    names = prepared.vehicle_names
    speeds = post.speed_rows(names)
    smc = post.smc
    html, md = [], []
    html.append("<h2>Impact speeds supported by the physical evidence</h2>")
    md.append("## Impact speeds supported by the physical evidence\n")
    method = (f"The impact speeds were estimated with the crashrecon simulation engine (version {engine_version}) by "
              "Bayesian inference: every unknown input listed below was given the stated prior range; for each "
              "combination of inputs the collision and the vehicles' motion to rest were simulated and compared with "
              "the physical evidence, assuming measurement errors whose standard deviation is "
              f"1/{post.tolerance_sigmas:g} of each stated tolerance. The posterior was sampled by sequential Monte "
              f"Carlo ({len(smc.theta)} particles, {smc.stages} stages, {smc.evaluations} simulations, seed {post.seed}).")
    html.append(f"<p>{escape(method)}</p>")
    md.append(method + "\n")
    for r in speeds:
        text = speed_sentence(r)
        html.append(f"<p><b>{escape(text)}</b></p>")
        md.append(f"**{text}**\n")
    held = _held_fixed_sentence(post.held_fixed)
    html.append(f"<p><b>{escape(held)}</b></p>")
    md.append(f"**{held}**\n")
    failures = _failure_sentence(post)
    if failures:
        html.append(f"<p><b>{escape(failures)}</b></p>")
        md.append(f"**{failures}**\n")
    fit = {c["label"]: c for c in post.checks}

    def used(t: dict[str, Any]) -> str:
        c = fit.get(t["label"])
        tail = "" if c is None else f" — reproduced to {c['median_z']:.1f} σ" + (" (NOT reproduced)" if c["flag"] else "")
        return _term_text(t, names) + tail

    html.append("<p>Evidence used (and how closely the posterior reproduces it, median rms residual in σ):</p><ul>"
                + "".join(f"<li>{escape(used(t))}</li>" for t in post.terms) + "</ul>")
    md.append("Evidence used (and how closely the posterior reproduces it, median rms residual in σ):\n\n"
              + "".join(f"- {used(t)}\n" for t in post.terms))
    if not post.consistent or post.at_bounds:
        warn = " ".join(n for n in post.notes if n.startswith(("not reproduced", "the posterior piles")))
        html.append(f"<p><b>Caution:</b> {escape(warn)}</p>")
        md.append(f"\n**Caution:** {warn}\n")
    if post.unused:
        html.append("<p>Evidence not used by this calculation:</p><ul>" + "".join(f"<li>{escape(u)}</li>" for u in post.unused) + "</ul>")
        md.append("\nEvidence not used by this calculation:\n\n" + "".join(f"- {u}\n" for u in post.unused))
    prows = post.parameter_rows()
    html.append("<p>Inputs treated as unknown (prior → posterior median, 90 % interval):</p>")
    html.append(_table(["input", "role", "prior", "median", "90 % interval"], [
        (escape(r["parameter"]), r["role"], escape(r["prior"]), _f(r["median"], 3),
         f"{_f(r['ci90'][0], 3)} – {_f(r['ci90'][1], 3)} {escape(r['unit'])}") for r in prows], left=(0, 1, 2)))
    md.append("\n| input | role | prior | median | 90 % interval |\n|---|---|---|---|---|\n" + "".join(
        f"| {r['parameter']} | {r['role']} | {r['prior']} | {r['median']:.3f} | {r['ci90'][0]:.3f} – {r['ci90'][1]:.3f} {r['unit']} |\n"
        for r in prows))
    for r in speeds:
        rows = post.tornado(r["vehicle"])[:3]
        if rows:
            text = f"The estimate for {r['name']} depends most on: " + "; ".join(
                f"{t['input']} (median {3.6 * t['low']:.1f} km/h at its low end, {3.6 * t['high']:.1f} km/h at its high end)" for t in rows) + "."
            html.append(f"<p>{escape(text)}</p>")
            md.append("\n" + text + "\n")
    if calibration:
        text = (f"Check of the method: on {calibration.get('cases', '?')} synthetic collisions with known speeds, the 90 % "
                f"intervals contained the true impact speed in {100 * calibration.get('coverage', float('nan')):.1f} % of "
                f"{calibration.get('intervals', '?')} cases (expected 90 %).")
        html.append(f"<p>{escape(text)}</p>")
        md.append("\n" + text + "\n")
    limits = ("Limitations: the intervals hold for the simulation model (planar vehicle dynamics, rigid-body impulse "
              "impact), for the stated prior ranges and for the measurement tolerances given; inputs not listed as "
              "unknown were taken as exact (see \"Held fixed\" above). Several combinations of inputs can reproduce the same evidence; the "
              "intervals describe that whole set, not a single best fit.")
    html.append(f"<p class=\"note\">{escape(limits)}</p>")
    md.append("\n" + limits + "\n")
    ident = f"Case fingerprint (SHA-256): {case_sha256}; engine {engine_version}; seed {post.seed}."
    html.append(f"<p class=\"note\">{escape(ident)}</p>")
    md.append("\n" + ident + "\n")
    return "<div class=\"court\">" + "\n".join(html) + "</div>", "\n".join(md)


def _execution_text(execution: dict[str, Any]) -> str:
    attempts = execution.get("failed_attempts") or []
    text = (f"Execution: {execution.get('samples', 0)} simulations in {execution.get('chunks', 0)} chunks "
            f"({execution.get('where', '?')}); {execution.get('chunks_resumed', 0)} chunks resumed from the partial "
            f"results file; {len(attempts)} failed chunk attempts, {execution.get('chunks_retried', 0)} chunks rerun "
            "successfully; samples by status: "
            + (", ".join(f"{k}: {v}" for k, v in (execution.get("status") or {}).items()) or "none") + ".")
    if attempts:
        text += " Failed attempts: " + "; ".join(f"{a['label']} chunk {a['chunk']} (samples {a['samples'][0]}–"
                                                 f"{a['samples'][1] - 1}) attempt {a['attempt']}: {a['error']}"
                                                 for a in attempts[:5]) + ("; …" if len(attempts) > 5 else "") + "."
    return text


def _term_text(t: dict[str, Any], names: Sequence[str]) -> str:
    if t["kind"] == "rest":
        h = f", heading ± {math.degrees(t['sigma_psi']):.1f}° (1σ)" if t["heading"] is not None else ""
        return f"{t['label']}: rest position ± {t['sigma_xy']:.2f} m (1σ per coordinate){h}"
    if t["kind"] == "delta_v":
        return f"{t['label']}: Δv {3.6 * t['value']:.1f} ± {3.6 * t['sigma']:.1f} km/h (1σ)"
    if t["kind"] == "energy":
        return f"{t['label']}: deformation energy {t['value'] / 1000:.1f} ± {t['sigma'] / 1000:.1f} kJ (1σ)"
    if t["kind"] == "speed":
        return f"{t['label']}: speed {3.6 * t['value']:.1f} ± {3.6 * t['sigma']:.1f} km/h (1σ)"
    return f"{t['label']}: point of impact ± {t['sigma']:.2f} m (1σ per coordinate)"


def write_uncertainty(prepared: Any, outdir: str | Path, *, mc: Any = None, post: Any = None,
                      engine_version: str = "?", case_sha256: str = "?", runner_text: str = "local",
                      calibration: dict[str, Any] | None = None, execution: dict[str, Any] | None = None,
                      marks: dict[int, float] | None = None, mark_label: str = "claimed") -> dict[str, Path]:
    """Monte Carlo and posterior files: samples and summaries (CSV), histograms, tornado
    charts, the court section (HTML, Markdown), ``uncertainty.json``, ``summary.html``.
    ``marks``: a value per vehicle index (m/s) drawn on the posterior histogram, labelled
    ``mark_label`` (a best fit, a claimed or a measured speed).
    ``execution``: the runner's counts (:meth:`.execution.RunStats.to_dict`): chunks
    resumed, failed attempts and reruns, samples per status."""
    from .uncertainty import tornado

    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    paths: dict[str, Path] = {}
    seed = mc.seed if mc is not None else (post.seed if post is not None else None)
    parts = [_identification(engine_version, {"case": prepared.name, "case sha256": case_sha256, "run": runner_text}, seed=seed)]
    doc: dict[str, Any] = {"schema": "crashrecon-uncertainty/1", "case": prepared.name, "case_sha256": case_sha256,
                           "engine_version": engine_version, "provenance": provenance.stamp(seed)}
    if execution is not None:
        doc["execution"] = execution
        parts.append(f"<p class=\"note\">{escape(_execution_text(execution))}</p>")
    court_html = ""
    if post is not None:
        names = prepared.vehicle_names
        court_html, court_md = court_section(post, prepared, engine_version=engine_version, case_sha256=case_sha256,
                                             calibration=calibration)
        paths["court_html"] = write_text_atomic(out / "court_section.html", _page(f"{prepared.name}: impact speeds", court_html))
        paths["court_md"] = write_text_atomic(out / "court_section.md", court_md)
        shown = {names[i]: float(v) for i, v in (marks or {}).items() if v is not None and math.isfinite(v)}
        speed_png = plots.posterior_png({names[i]: v for i, v in post.speeds.items()}, truth=shown or None,
                                        truth_label=mark_label)
        paths["posterior_png"] = write_bytes_atomic(out / "posterior_speeds.png", speed_png)
        torn = {}
        for i in post.speeds:
            rows = post.tornado(i)
            png = plots.tornado_png(rows, title=f"{names[i]}: impact speed, posterior tornado", unit="km/h", scale=3.6)
            torn[i] = png
            paths[f"tornado:{i}"] = write_bytes_atomic(out / f"tornado_speed_{i}.png", png)
        samples = []
        th = post.smc.theta
        for n in range(len(th)):
            row = {name: float(th[n, j]) for j, name in enumerate(post.names)}
            for i, v in post.speeds.items():
                row[f"impact_speed_{i}_m_s"] = float(v[n])
            row["loglike"] = float(post.smc.loglike[n])
            samples.append(row)
        paths["posterior_samples"] = write_csv(out / "posterior_samples.csv", samples)
        parts.append(court_html)
        parts.append(_img(speed_png, "posterior impact speeds"))
        for png in torn.values():
            parts.append(_img(png, "tornado"))
        parts.append(f"<p class=\"note\">Sampler: {post.smc.stages} tempering stages (φ = "
                     f"{', '.join(f'{p:.3g}' for p in post.smc.phis)}), mean acceptance "
                     f"{100 * float(np.mean(post.smc.acceptance)):.0f} %, {post.smc.unique()} distinct particles, "
                     f"{post.smc.impossible} simulations incompatible with the evidence or failed. Impact speed: "
                     f"{escape(post.speed_source)}.</p>")
        for note in post.notes:
            parts.append(f"<p class=\"note\">{escape(note)}</p>")
        doc["posterior"] = {
            "speeds": [{**r, "ci90": list(r["ci90"]), "ci95": list(r["ci95"])} for r in post.speed_rows(names)],
            "parameters": post.parameter_rows(),
            "tornado": {str(i): post.tornado(i) for i in post.speeds},
            "evidence_used": post.terms, "evidence_unused": post.unused,
            "tolerance_sigmas": post.tolerance_sigmas, "seed": post.seed,
            "sampler": {"particles": len(post.smc.theta), "stages": post.smc.stages, "phis": post.smc.phis,
                        "evaluations": post.smc.evaluations, "acceptance": post.smc.acceptance,
                        "log_evidence": post.smc.log_evidence, "distinct": post.smc.unique()},
            "notes": post.notes, "speed_source": post.speed_source, "checks": post.checks,
            "at_bounds": post.at_bounds, "consistent": post.consistent,
            "held_fixed": post.held_fixed, "status": post.status, "failed_evaluations": post.failed_evaluations,
            "failed_chunk_attempts": post.failed_attempts,
        }
    if mc is not None:
        summary = mc.summary()
        paths["mc_summary"] = write_csv(out / "mc_summary.csv", summary,
                                        ["output", "label", "unit", "n", "mean", "sd", "p2.5", "p5", "p50", "p95", "p97.5"])
        cols: dict[str, Any] = {}
        for j, inp in enumerate(mc.inputs):
            cols[f"in:{inp.parameter.key}"] = mc.levels[:, j]
        for o in mc.outputs:
            cols[o.key] = o.values
        buf = io.StringIO()
        keys = list(cols)
        buf.write(",".join(["sample", *keys, "status", "error"]) + "\n")
        mat = np.column_stack([cols[k] for k in keys]) if keys else np.zeros((mc.samples, 0))
        for n in range(mc.samples):
            vals = ",".join("" if not math.isfinite(x) else repr(float(x)) for x in mat[n])
            err = (mc.errors[n] or "").replace('"', "'")
            buf.write(f"{n},{vals},{int(mc.status[n])},\"{err}\"\n")
        paths["mc_samples"] = write_text_atomic(out / "mc_samples.csv", buf.getvalue())
        # the figure shows rest poses and the first impact; every output is in the CSV files
        shown = [o for o in mc.outputs if not o.key.startswith(("delta_v[", "energy[")) or o.key.startswith(("delta_v[0]", "energy[0]"))]
        hist = plots.histograms_png([o for o in shown if not o.key.startswith("rest_time")],
                                    title=f"{prepared.name}: Monte Carlo outputs ({mc.samples} samples)")
        paths["mc_histograms"] = write_bytes_atomic(out / "mc_histograms.png", hist)
        target = next((o for o in mc.outputs if o.key == "delta_v[0][0]"), mc.outputs[0] if mc.outputs else None)
        mc_torn = []
        if target is not None and mc.inputs:
            mc_torn = tornado(mc.levels, [i.name for i in mc.inputs], target.values)
            png = plots.tornado_png(mc_torn, title=f"Monte Carlo tornado: {target.label}", unit=target.unit, scale=target.scale)
            paths["mc_tornado"] = write_bytes_atomic(out / "mc_tornado.png", png)
        parts.append("<h2>Monte Carlo of the outputs</h2>")
        parts.append(f"<p>{mc.samples} samples (seed {mc.seed}); statuses: "
                     + escape(", ".join(f"{k}: {v}" for k, v in mc.status_counts().items())) + ".</p>")
        for note in mc.notes:
            parts.append(f"<p class=\"note\">{escape(note)}</p>")
        parts.append(_table(["input", "distribution (level)", "source"], [
            (escape(i.name), escape(i.describe()), escape(i.source)) for i in mc.inputs], left=(0, 1, 2)))
        parts.append(_table(["output", "unit", "mean", "sd", "5 %", "50 %", "95 %"], [
            (escape(r["label"]), escape(r["unit"]), _f(r.get("mean")), _f(r.get("sd")), _f(r.get("p5")), _f(r.get("p50")),
             _f(r.get("p95"))) for r in summary], left=(0, 1)))
        parts.append(_img(hist, "Monte Carlo histograms"))
        if mc_torn:
            parts.append(_img(png, "Monte Carlo tornado"))
        parts.append(f"<p><b>{escape(_held_fixed_sentence(mc.held_fixed))}</b></p>")
        doc["monte_carlo"] = {"samples": mc.samples, "seed": mc.seed, "status": mc.status_counts(), "summary": summary,
                              "failed": mc.failed, "time_limited": mc.time_limited, "held_fixed": mc.held_fixed,
                              "inputs": [{"name": i.name, "key": i.parameter.key, "distribution": i.distribution.to_dict(),
                                          "source": i.source} for i in mc.inputs],
                              "tornado": mc_torn, "notes": mc.notes}
    paths["json"] = _json(out / "uncertainty.json", doc)
    paths["summary"] = write_text_atomic(out / "summary.html", _page(f"Uncertainty: {prepared.name}", "\n".join(parts)))
    return paths
