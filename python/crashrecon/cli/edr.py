"""``crashrecon edr check FILE [-o plot.png] [--json]``: validate, summarise and plot an EDR record.

A valid record prints a summary table (one row per channel: samples, range, unit as written,
stated resolution and accuracy) and, with ``-o``, writes a PNG of every channel. A malformed
file exits with code 2 naming the line and column of each problem; nothing is written.
Registered by :func:`register`.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any, Optional

import typer

from . import _common

__all__ = ["plot_record", "register", "summary_rows"]

# SI → the unit the summary and the plot show, per kind
_DISPLAY = {"speed": ("km/h", 3.6), "time": ("s", 1.0), "dimensionless": ("%", 100.0),
            "angle": ("deg", 180.0 / math.pi), "angular_velocity": ("deg/s", 180.0 / math.pi),
            "acceleration": ("m/s²", 1.0)}


def _display(channel: str, kind: str | None) -> tuple[str, float]:
    if channel == "engine_speed":
        return "rpm", 60.0 / (2.0 * math.pi)
    if kind is None:
        return "on/off", 1.0
    return _DISPLAY.get(kind, ("SI", 1.0))


def summary_rows(record: Any) -> list[dict[str, Any]]:
    """One row per channel: table, channel, samples, min, max, display unit, resolution, accuracy."""
    import numpy as np

    from ..edr import PRE_CRASH_CHANNELS, PULSE_CHANNELS

    rows = []
    for table, defs in (("pre_crash", PRE_CRASH_CHANNELS), ("crash_pulse", PULSE_CHANNELS)):
        series = getattr(record, table)
        if series is None:
            continue
        for name, values in series.channels.items():
            d = defs[name]
            unit, scale = _display(name, d.kind)
            ok = values[np.isfinite(values)]
            rows.append({
                "table": table, "channel": name, "samples": int(ok.size), "missing": int(values.size - ok.size),
                "t_first": float(series.time[0]), "t_last": float(series.time[-1]),
                "min": float(ok.min() * scale) if ok.size else None, "max": float(ok.max() * scale) if ok.size else None,
                "unit": unit, "unit_in_file": series.units.get(name, ""),
                "resolution": record.resolution.get(name, math.nan) * scale if name in record.resolution else None,
                "accuracy": record.accuracy.get(name, math.nan) * scale if name in record.accuracy else None,
            })
    return rows


def plot_record(record: Any, path: Path) -> Path:
    """Every channel of ``record`` against time, one panel each (PNG, written atomically)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from ..edr import PRE_CRASH_CHANNELS
    from ..output.atomic import atomic_open

    pre = record.pre_crash
    panels: list[tuple[str, np.ndarray, np.ndarray, str, bool]] = []
    if pre is not None:
        for name, values in pre.channels.items():
            unit, scale = _display(name, PRE_CRASH_CHANNELS[name].kind)
            panels.append((name.replace("_", " "), pre.time, values * scale, f"{unit}, t in s", PRE_CRASH_CHANNELS[name].boolean))
    n = len(panels) + (1 if record.crash_pulse is not None else 0)
    cols = 2 if n > 1 else 1
    rows = math.ceil(n / cols)
    fig = Figure(figsize=(10, 2.4 * rows + 0.8), layout="constrained")
    FigureCanvasAgg(fig)
    title = f"EDR {record.header.recorder.make}" + (f" {record.header.recorder.model}" if record.header.recorder.model else "")
    if record.synthetic:
        title += " — SYNTHETIC DATA"
    fig.suptitle(title)
    for k, (label, t, v, unit, boolean) in enumerate(panels):
        ax = fig.add_subplot(rows, cols, k + 1)
        if boolean:
            ax.step(t, v, where="post", color="#b91c1c")
            ax.set_yticks([0, 1], ["off", "on"])
        else:
            ax.plot(t, v, "o-", ms=3, color="#1d4ed8")
        ax.set_title(f"{label} ({unit})", fontsize=10)
        ax.grid(alpha=0.3)
        ax.axvline(0.0, color="0.4", lw=0.8, ls="--")
    if record.crash_pulse is not None:
        p = record.crash_pulse
        ax = fig.add_subplot(rows, cols, n)
        for name, colour in (("delta_v_longitudinal", "#1d4ed8"), ("delta_v_lateral", "#059669")):
            if name in p.channels:
                ax.plot(p.time * 1000.0, p.channels[name] * 3.6, "o-", ms=2, color=colour, label=name.replace("delta_v_", "Δv "))
        ax.set_title("crash pulse (km/h, t in ms)", fontsize=10)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    with atomic_open(path, "wb") as handle:
        fig.savefig(handle, format="png", dpi=110, facecolor="white", metadata={"Software": "crashrecon"})
    return path


def _fmt(x: Any, digits: int = 2) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return f"{x:.{digits}f}"


def _check(file: Path, output: Optional[Path], as_json: bool) -> None:
    from rich.table import Table

    from ..edr import load_edr
    from ..errors import CrashreconError

    if output is not None and output.suffix.lower() != ".png":
        raise CrashreconError(f"-o/--output: expected a .png file name, got '{output}'")
    record = load_edr(file)
    rows = summary_rows(record)
    if output is not None:
        plot_record(record, output)
    h = record.header
    if as_json:
        doc = {"file": str(file), "format": h.format, "synthetic": h.synthetic, "recorder": h.recorder.model_dump(),
               "trigger": h.trigger.model_dump(), "error_sources": h.error_sources.model_dump(), "channels": rows,
               "plot": str(output) if output else None}
        sys.stdout.write(json.dumps(doc, indent=2, ensure_ascii=False) + "\n")
        return
    out = _common.stdout_console()
    recorder = " ".join(x for x in (h.recorder.make, h.recorder.model, h.recorder.module and f"({h.recorder.module})") if x)
    out.print(f"ok: {file}: {h.format}, recorder {recorder}, trigger {h.trigger.kind}")
    if record.synthetic:
        out.print(f"SYNTHETIC DATA: {h.synthetic}")
    table = Table(title="channels", title_justify="left")
    for col in ("table", "channel", "samples", "t (s)", "min", "max", "unit", "resolution", "accuracy ±"):
        table.add_column(col, justify="left" if col in ("table", "channel", "unit") else "right")
    for r in rows:
        table.add_row(r["table"], r["channel"], str(r["samples"]) + (f" ({r['missing']} blank)" if r["missing"] else ""),
                      f"{r['t_first']:g} … {r['t_last']:g}", _fmt(r["min"]), _fmt(r["max"]),
                      r["unit"] + (f" (file: {r['unit_in_file']})" if r["unit_in_file"] and r["unit_in_file"] != r["unit"] else ""),
                      _fmt(r["resolution"], 3), _fmt(r["accuracy"], 3))
    out.print(table)
    e = h.error_sources
    notes = []
    if e.wheel_slip:
        notes.append("speed from wheel speeds: reads low while the wheels slip under braking (or in a yaw), high under wheel spin")
    if record.pre_crash is not None and record.pre_crash.time_uncertainty:
        notes.append(f"pre-crash sample times uncertain by ±{record.pre_crash.time_uncertainty:g} s")
    if e.pulse_truncation:
        notes.append("crash pulse truncated: the last Δv is a lower bound")
    if e.notes:
        notes.append(e.notes)
    for note in notes:
        out.print(f"error source: {note}")
    if output is not None:
        out.print(f"written: {output}")


def register(app: typer.Typer) -> None:
    """Add the ``edr`` command group to the main ``crashrecon`` app."""
    edr_app = typer.Typer(help="Event data recorder (EDR) records (format crashrecon-edr/1, docs/edr.md).",
                          no_args_is_help=True)
    app.add_typer(edr_app, name="edr")

    @edr_app.command("check")
    def check_command(
        file: Path = typer.Argument(..., metavar="FILE", help="EDR record (CSV with a YAML header)."),
        output: Optional[Path] = typer.Option(None, "-o", "--output", help="Write a plot of every channel (PNG)."),
        as_json: bool = typer.Option(False, "--json", help="Print the summary as JSON (display units)."),
    ) -> None:
        """Validate an EDR record, print its channels and optionally plot them."""
        _common.guarded(_check)(file, output, as_json)
