"""Charts of the sensitivity and uncertainty studies, as PNG bytes.

Pareto charts (ranked mean errors with the cumulative share, study B's Graphs 2 and 3),
error-vs-parameter plots with the fitted parabolas (study B's Graph 1: vehicle 1 blue,
vehicle 2 red), bar charts of Morris/Sobol indices with confidence intervals, histograms
of Monte Carlo outputs and posterior speeds, and tornado charts. Every function builds its
own ``Figure`` (no pyplot state), so charts can be drawn from any thread.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = [
    "error_vs_parameter_png",
    "global_bars_png",
    "histograms_png",
    "pareto_grid_png",
    "pareto_png",
    "posterior_png",
    "tornado_png",
]

#: Study B's colours: vehicle 1 (bullet) blue, vehicle 2 (target) red; the total black.
ROLE_COLORS = {"V1": "#1f5fbf", "V2": "#c62828", "total": "#222222"}

_MEASURE_TEXT = {"dxy": "distance error δ_xy", "dpsi": "angular error δ_ψ", "dT": "trajectory error δ_T"}


def _png(fig: Figure, dpi: int = 110) -> bytes:
    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def _pareto_axes(ax, rows: Sequence[dict[str, Any]], top: int | None, title: str, ylabel: str) -> None:
    rows = list(rows)[: top or None]
    if not rows:
        ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
        ax.set_title(title, fontsize=9)
        return
    x = np.arange(len(rows))
    means = [r["mean"] for r in rows]
    ax.bar(x, means, color="#5b7fa6")
    ax.set_xticks(x)
    ax.set_xticklabels([str(r["number"]) if r.get("number") is not None else r["key"][:8] for r in rows], fontsize=8)
    ax.set_ylabel(ylabel, fontsize=8)
    ax.set_title(title, fontsize=9)
    ax.tick_params(axis="y", labelsize=8)
    twin = ax.twinx()
    twin.plot(x, [r["cumulative"] for r in rows], color="#c0392b", marker="o", markersize=3, linewidth=1.2)
    twin.axhline(80.0, color="#c0392b", linewidth=0.6, linestyle=":")
    twin.set_ylim(0, 105)
    twin.set_ylabel("cumulative %", fontsize=8, color="#c0392b")
    twin.tick_params(axis="y", labelsize=8, colors="#c0392b")


def pareto_png(rows: Sequence[dict[str, Any]], *, title: str = "Pareto of mean trajectory error",
               ylabel: str = "mean δ_T (%)", top: int | None = None) -> bytes:
    """Ranked bars (study B parameter numbers) with the cumulative share of the sum."""
    fig = Figure(figsize=(9, 4.2))
    ax = fig.add_subplot(111)
    _pareto_axes(ax, rows, top, title, ylabel)
    labels = "; ".join(f"{r['number'] if r.get('number') is not None else r['key']}: {r['label']}" for r in list(rows)[: top or None])
    fig.text(0.01, 0.01, _wrap(labels, 170), fontsize=6.5, va="bottom")
    fig.subplots_adjust(bottom=0.28, top=0.9, left=0.08, right=0.9)
    return _png(fig)


def _wrap(text: str, width: int) -> str:
    words, lines, line = text.split(" "), [], ""
    for w in words:
        if len(line) + len(w) + 1 > width:
            lines.append(line)
            line = w
        else:
            line = f"{line} {w}".strip()
    lines.append(line)
    return "\n".join(lines)


def pareto_grid_png(result: Any, *, top: int = 10) -> bytes:
    """Study B's Graph 2: distance, angular and trajectory error for V1, V2 and in total."""
    fig = Figure(figsize=(13, 9))
    for r, m in enumerate(("dxy", "dpsi", "dT")):
        for c, role in enumerate(("V1", "V2", "total")):
            measure = m if role == "total" else f"{m}_{role}"
            ax = fig.add_subplot(3, 3, 3 * r + c + 1)
            _pareto_axes(ax, result.ranking(measure), top, f"{_MEASURE_TEXT[m]}, {role}", "mean (%)")
    fig.subplots_adjust(hspace=0.45, wspace=0.55, left=0.06, right=0.94, top=0.95, bottom=0.05)
    return _png(fig, dpi=95)


def error_vs_parameter_png(result: Any, key: str) -> bytes:
    """δ_T of V1 (blue), V2 (red) and in total (black) against the level, one panel per
    case, with each series' least-squares parabola."""
    series = result.by_parameter(key)
    n = max(1, len(series))
    cols = min(3, n)
    rows = math.ceil(n / cols)
    fig = Figure(figsize=(4.2 * cols, 3.3 * rows))
    for k, s in enumerate(series):
        ax = fig.add_subplot(rows, cols, k + 1)
        x = s.x
        xx = np.linspace(x.min(), x.max(), 100)
        for measure, role in (("dT_V1", "V1"), ("dT_V2", "V2"), ("dT", "total")):
            y = s.errors[measure]
            if not np.isfinite(y).any():
                continue
            ax.plot(x, y, "o", color=ROLE_COLORS[role], markersize=3.5, label=role)
            fit = s.parabola(measure)
            if math.isfinite(fit["a"]):
                ax.plot(xx, np.polyval([fit["a"], fit["b"], fit["c"]], xx), "-", color=ROLE_COLORS[role], linewidth=1)
        ax.set_title(s.case[:48], fontsize=8)
        ax.set_xlabel(f"{s.parameter.label} ({s.parameter.unit})" if s.parameter.unit else s.parameter.label, fontsize=8)
        ax.set_ylabel("δ_T (%)", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(fontsize=7)
    if not series:
        fig.add_subplot(111).text(0.5, 0.5, "not applicable to any case", ha="center", va="center")
    title = series[0].parameter.title if series else key
    fig.suptitle(f"{title}: trajectory error and fitted parabolas", fontsize=10)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.55 / (3.3 * rows), top=1 - 0.6 / (3.3 * rows), wspace=0.3, hspace=0.6)
    return _png(fig, dpi=80)


def global_bars_png(result: Any, measure: str = "dT") -> bytes:
    """Sobol S1 and ST, or Morris μ* (with σ), with their confidence intervals."""
    ind = result.indices.get(measure)
    names = [p.title for p in result.parameters]
    order = [p for p, _, _ in result.ranking(measure)] if ind is not None else []
    idx = [result.parameters.index(p) for p in order]
    fig = Figure(figsize=(10, 0.32 * max(len(idx), 4) + 1.6))
    ax = fig.add_subplot(111)
    y = np.arange(len(idx))
    if ind is None:
        ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
    elif result.method == "sobol":
        ax.barh(y - 0.2, ind["ST"][idx], 0.4, xerr=ind["ST_conf"][idx], color="#5b7fa6", label="total ST", capsize=2)
        ax.barh(y + 0.2, ind["S1"][idx], 0.4, xerr=ind["S1_conf"][idx], color="#e0a458", label="first order S1", capsize=2)
        ax.set_xlabel(f"Sobol index of {measure} (with {100 * result.conf_level:g} % confidence intervals)")
        ax.axvline(0, color="k", linewidth=0.5)
    else:
        ax.barh(y, ind["mu_star"][idx], 0.6, xerr=ind["mu_star_conf"][idx], color="#5b7fa6", label="μ*", capsize=2)
        ax.plot(ind["sigma"][idx], y, "d", color="#c0392b", label="σ")
        ax.set_xlabel(f"Morris μ* of {measure} (%), with confidence intervals; σ marks interaction/non-linearity")
    ax.set_yticks(y)
    ax.set_yticklabels([names[j] for j in idx], fontsize=8)
    ax.invert_yaxis()
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title(f"{result.case}: {result.method} ({result.samples} simulations)", fontsize=10)
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return _png(fig)


def histograms_png(outputs: Sequence[Any], *, title: str = "", cols: int = 4, bins: int = 50) -> bytes:
    """One histogram per output (display units) with its 5 %, 50 % and 95 % quantiles."""
    outputs = [o for o in outputs if np.isfinite(o.values).any()]
    n = max(1, len(outputs))
    cols = min(cols, n)
    rows = math.ceil(n / cols)
    fig = Figure(figsize=(3.4 * cols, 2.5 * rows))
    for k, o in enumerate(outputs):
        ax = fig.add_subplot(rows, cols, k + 1)
        v = o.values[np.isfinite(o.values)] * o.scale
        ax.hist(v, bins=bins, color="#5b7fa6")
        for q, style in ((0.05, ":"), (0.5, "-"), (0.95, ":")):
            ax.axvline(np.quantile(v, q), color="#c0392b", linestyle=style, linewidth=1)
        ax.set_title(o.label[:42], fontsize=8)
        ax.set_xlabel(o.unit, fontsize=7)
        ax.tick_params(labelsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    # keep 0.6 in at the top for the title, 0.5 in at the bottom for the unit labels
    fig.subplots_adjust(left=0.05, right=0.98, bottom=0.5 / (2.5 * rows), top=1 - 0.6 / (2.5 * rows), wspace=0.3, hspace=0.7)
    return _png(fig, dpi=80)


def posterior_png(speeds: dict[str, np.ndarray], *, unit: str = "km/h", scale: float = 3.6, level: float = 0.90,
                  truth: dict[str, float] | None = None, truth_label: str = "truth", columns: int | None = None) -> bytes:
    """Histogram of each vehicle's posterior impact speed, the median and the credible
    interval shaded; ``truth`` (SI) marks a known or claimed value per vehicle, labelled
    ``truth_label``."""
    n = max(1, len(speeds))
    cols = min(n, columns or n)
    lines = -(-n // cols)
    fig = Figure(figsize=(5 * cols, 3.4 * lines))
    a = (1 - level) / 2
    for k, (name, v) in enumerate(speeds.items()):
        ax = fig.add_subplot(lines, cols, k + 1)
        x = v[np.isfinite(v)] * scale
        lo, med, hi = np.quantile(x, [a, 0.5, 1 - a])
        ax.axvspan(lo, hi, color="#f3d9a4", alpha=0.7, label=f"{100 * level:g} % interval")
        ax.hist(x, bins=40, color="#5b7fa6", density=True)
        ax.axvline(med, color="#c0392b", linewidth=1.5, label=f"median {med:.1f}")
        if truth and name in truth:
            ax.axvline(truth[name] * scale, color="k", linestyle="--", label=f"{truth_label} {truth[name] * scale:.1f}")
        ax.set_title(f"{name}: impact speed", fontsize=9)
        ax.set_xlabel(unit, fontsize=8)
        ax.legend(fontsize=7)
        ax.tick_params(labelsize=7)
    fig.tight_layout()
    return _png(fig)


def tornado_png(rows: Sequence[dict[str, Any]], *, title: str, unit: str, scale: float = 1.0, top: int = 12) -> bytes:
    """Bars from the output's median at the low end to the one at the high end of each
    input, about the overall median."""
    rows = list(rows)[:top]
    fig = Figure(figsize=(8, 0.42 * max(len(rows), 3) + 1.4))
    ax = fig.add_subplot(111)
    if not rows:
        ax.text(0.5, 0.5, "no inputs to rank", ha="center", va="center", transform=ax.transAxes)
    else:
        base = rows[0]["base"] * scale
        y = np.arange(len(rows))
        for k, r in enumerate(rows):
            lo, hi = r["low"] * scale, r["high"] * scale
            ax.barh(k, lo - base, left=base, color="#5b7fa6", height=0.6)
            ax.barh(k, hi - base, left=base, color="#e0a458", height=0.6)
        ax.axvline(base, color="k", linewidth=0.8)
        ax.set_yticks(y)
        ax.set_yticklabels([r["input"][:48] for r in rows], fontsize=8)
        ax.invert_yaxis()
        ax.set_xlabel(f"{unit} (blue: input in its lowest 20 %, orange: highest 20 %)", fontsize=8)
    ax.set_title(title, fontsize=10)
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return _png(fig)


def calibration_png(coverage: dict[str, float], lower: np.ndarray, upper: np.ndarray, truth: np.ndarray, *,
                    unit: str = "km/h", scale: float = 3.6) -> bytes:
    """Each synthetic case's 90 % interval and its true value, sorted by the truth."""
    order = np.argsort(truth)
    fig = Figure(figsize=(9, 3.6))
    ax = fig.add_subplot(111)
    k = np.arange(len(order))
    hit = (lower <= truth) & (truth <= upper)
    ax.vlines(k, lower[order] * scale, upper[order] * scale, color=np.where(hit[order], "#5b7fa6", "#c0392b"))
    ax.plot(k, truth[order] * scale, "k.", markersize=3)
    ax.set_xlabel("interval (sorted by true speed)")
    ax.set_ylabel(unit)
    ax.set_title("; ".join(f"{k}: {100 * v:.1f} %" for k, v in coverage.items()), fontsize=9)
    fig.tight_layout()
    return _png(fig)
