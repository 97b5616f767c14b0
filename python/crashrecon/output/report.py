"""`report.html`: one self-contained page a reviewer can read and archive.

Sections: identification (case, engine version, input hashes), headline results per vehicle,
impacts (Δv, PDOF, energy, EES, full or sliding, guards), evidence comparison, the scene
diagram, speed / yaw-rate / Δv plots, the event log, the model assumptions (`ASSUMPTIONS`),
and every input: key parameters as tables, the defaults the case compiler applied, the full
core spec and the case as written. Pictures are embedded as base64 PNG; the page references
nothing outside itself.
"""

from __future__ import annotations

import base64
import io
import json
import math
from collections.abc import Mapping, Sequence
from html import escape
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .. import provenance
from .atomic import write_text_atomic
from .resultdoc import build_result_document, case_as_dict, to_jsonable, vehicle_names
from .scene import primary_impacts, scene_png_bytes, vehicle_color

__all__ = ["ASSUMPTIONS", "render_report_html", "write_report"]

#: Model choices behind every result, as (topic, statement). Shown in every report.
ASSUMPTIONS: tuple[tuple[str, str], ...] = (
    ("Vehicle model",
     "Planar rigid body with three degrees of freedom (X, Y, yaw) and four wheels (FL, FR, "
     "RL, RR); no roll, pitch or suspension dynamics, wheel inertia neglected (no wheel "
     "spin dynamics)."),
    ("Tire model",
     "Linear tire with saturation (PC-Crash 'linear' tire, SAE 960886): the lateral force "
     "grows linearly with the slip angle up to alpha_max and is constant at μF_z beyond it."),
    ("Friction circle",
     "Longitudinal and lateral tire forces share the friction circle √(F_l² + F_s²) ≤ μF_z, "
     "rolling and sliding friction equal. A brake demand beyond what the circle leaves locks "
     "the wheel, which then slides with μF_z against its contact-point velocity; with ABS a "
     "wheel never locks. Rolling resistance f_r F_z acts on rolling wheels."),
    ("Wheel loads",
     "Quasi-static load transfer from the body-frame CG accelerations of the previous step "
     "through the CG height (massless suspension); the roll moment is shared between the "
     "axles in proportion to the static axle loads unless given; a road grade scales the "
     "normal load by cos θ and adds a downhill gravity component."),
    ("Road",
     "One plane with friction coefficient μ, replaced inside each friction-zone polygon by the "
     "zone's μ; obstacles are fixed bodies of infinite mass."),
    ("Impact model",
     "Kudlich–Slibar instantaneous point impulse between rigid bodies (as in PC-Crash and "
     "Virtual CRASH): positions do not change during the impulse; restitution ε on the normal "
     "impulse; a full impact reaches a common velocity at the impulse point at the end of "
     "compression, a sliding impact is limited by the inter-body friction μ (|T| = μN)."),
    ("Contact detection",
     "With automatic detection, outlines (convex polygons) are checked for overlap after "
     "every step; the impulse is exchanged at maximum engagement (penetration_time after "
     "first contact, or earlier when the overlap stops growing), on the struck face (the edge "
     "of either outline along which they overlap least at first contact) at the overlap "
     "centroid (on an obstacle's face, projected onto it; plus point_offset), unless the "
     "plane is fixed. While the "
     "outlines still overlap after an impulse, the contact is resolved every step by plastic "
     "impulses inside the friction cone at up to two points of the struck face and reported "
     "per contact (sustained: per_step, the default), or by a secondary impulse every "
     "penetration time while the bodies approach (sustained: secondary_impulses, PC-Crash's "
     "procedure; at the overlap centroid or the fastest-approaching point)."),
    ("Deformation energy and EES",
     "The dissipated kinetic energy is split between two vehicles as between two springs in "
     "series under equal force, E_1/E_2 = k_2/k_1, with crush stiffness k proportional to the "
     "vehicle mass unless crush_stiffness is given (so the lighter vehicle takes the larger "
     "share); against an obstacle the vehicle takes all of it. EES = √(2 E_def / m)."),
    ("Rest",
     "A vehicle is put at rest when its CG speed and yaw rate are below rest_speed and "
     "rest_yaw_rate and its wheels can hold the driving and grade forces."),
    ("Numerics",
     "Fixed time step dt; histories are samples at the record interval. A non-finite value "
     "stops the run at the last finite state and is reported as a numerical failure."),
)

_CSS = """
:root { --ink:#111827; --muted:#6b7280; --line:#e5e7eb; --head:#f3f4f6; --accent:#1f5fa8; }
* { box-sizing: border-box; }
body { margin: 0 auto; max-width: 1180px; padding: 24px 28px 60px; color: var(--ink);
       font: 14px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; }
h1 { font-size: 24px; margin: 0 0 4px; }
h2 { font-size: 18px; margin: 32px 0 8px; padding-bottom: 4px; border-bottom: 2px solid var(--line); }
h3 { font-size: 15px; margin: 18px 0 6px; }
.muted { color: var(--muted); }
table { border-collapse: collapse; margin: 6px 0 12px; font-variant-numeric: tabular-nums; }
th, td { border: 1px solid var(--line); padding: 4px 8px; text-align: left; vertical-align: top; }
th { background: var(--head); font-weight: 600; }
td.num { text-align: right; white-space: nowrap; }
table.kv th { width: 230px; }
.status-ok { color: #15803d; font-weight: 600; } .status-bad { color: #b91c1c; font-weight: 600; }
.flag { display: inline-block; padding: 0 6px; border-radius: 8px; background: #fef3c7; color: #92400e;
        font-size: 12px; margin: 1px 2px; }
.pass { color: #15803d; font-weight: 600; } .fail { color: #b91c1c; font-weight: 600; }
.sw { display: inline-block; width: 10px; height: 10px; border-radius: 2px; margin-right: 6px; }
figure { margin: 10px 0 18px; } figure img { max-width: 100%; border: 1px solid var(--line); }
figcaption { color: var(--muted); font-size: 12px; }
pre { background: #f8fafc; border: 1px solid var(--line); padding: 10px 12px; overflow-x: auto;
      font-size: 12px; line-height: 1.4; }
ol.assumptions li { margin-bottom: 4px; }
code { font-size: 12.5px; background: #f3f4f6; padding: 0 3px; border-radius: 3px; }
.hash { font-family: ui-monospace, Menlo, Consolas, monospace; font-size: 12px; word-break: break-all; }
@media print { body { padding: 0; max-width: none; } h2 { break-after: avoid; } figure, table { break-inside: avoid; } }
"""


# --------------------------------------------------------------------------------------
# formatting helpers
# --------------------------------------------------------------------------------------


def _num(value: Any, digits: int = 2, scale: float = 1.0) -> str:
    if value is None or isinstance(value, bool):
        return "—" if value is None else ("yes" if value else "no")
    try:
        value = float(value) * scale
    except (TypeError, ValueError):
        return escape(str(value))
    if not math.isfinite(value):
        return "—"
    return f"{value:,.{digits}f}".replace(",", "\u2009")


def _general(value: Any) -> str:
    """A number with up to 6 significant digits (inputs are shown as given)."""
    value = float(value)
    return f"{value:.6g}" if math.isfinite(value) else "—"


def _compact_json(value: Any, indent: int = 0) -> str:
    """Indented JSON that keeps short arrays of numbers (points, polygons) on one line."""
    pad, inner = " " * indent, " " * (indent + 2)

    def flat(v: Any) -> bool:
        return not isinstance(v, (Mapping, list)) or (
            isinstance(v, list) and all(not isinstance(x, (Mapping, list)) for x in v))

    if isinstance(value, Mapping):
        if not value:
            return "{}"
        items = [f"{inner}{json.dumps(str(k))}: {_compact_json(v, indent + 2)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(value, list):
        if all(flat(v) for v in value):
            text = json.dumps(value, ensure_ascii=False)
            if len(text) <= 100:
                return text
        items = [f"{inner}{_compact_json(v, indent + 2)}" for v in value]
        return "[\n" + ",\n".join(items) + "\n" + pad + "]"
    return json.dumps(value, ensure_ascii=False)


def _cell(value: Any) -> str:
    """A table cell for an arbitrary value (numbers right-aligned)."""
    if isinstance(value, bool):
        return f"<td>{'yes' if value else 'no'}</td>"
    if isinstance(value, (int, np.integer)):
        return f'<td class="num">{int(value)}</td>'
    if isinstance(value, (float, np.floating)):
        return f'<td class="num">{_general(value)}</td>'
    if value is None:
        return "<td>—</td>"
    if isinstance(value, (list, tuple)) and all(isinstance(v, (int, float)) for v in value):
        return f'<td class="num">[{", ".join(_general(v) for v in value)}]</td>'
    if isinstance(value, (Mapping, list, tuple)):
        return f"<td><code>{escape(json.dumps(to_jsonable(value), ensure_ascii=False))}</code></td>"
    return f"<td>{escape(str(value))}</td>"


def _table(headers: Sequence[str], rows: Sequence[Sequence[str]], cls: str = "") -> str:
    head = "".join(f"<th>{h}</th>" for h in headers)
    body = "".join("<tr>" + "".join(r) + "</tr>" for r in rows)
    cls_attr = f' class="{cls}"' if cls else ""
    return f"<table{cls_attr}><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _kv_table(pairs: Sequence[tuple[str, str]]) -> str:
    rows = "".join(f"<tr><th>{k}</th><td>{v}</td></tr>" for k, v in pairs)
    return f'<table class="kv"><tbody>{rows}</tbody></table>'


def _swatch(index: int, name: str) -> str:
    return f'<span class="sw" style="background:{vehicle_color(index)}"></span>{escape(name)}'


def _png_data_uri(data: bytes) -> str:
    return "data:image/png;base64," + base64.b64encode(data).decode("ascii")


def _figure_png(fig: Figure, dpi: int = 130) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, facecolor="white", metadata={"Software": "crashrecon"})
    return buffer.getvalue()


# --------------------------------------------------------------------------------------
# plots
# --------------------------------------------------------------------------------------


def _history(result: Any) -> Mapping[str, Any]:
    history = result.get("history") if isinstance(result, Mapping) else getattr(result, "history", None)
    return history or {}


def _time_plots(result: Any, names: Sequence[str], impact_times: Sequence[float]) -> bytes | None:
    """Speed and yaw rate against time, one line per vehicle, impacts marked."""
    history = _history(result)
    time = np.asarray(history.get("time", np.zeros(0)), dtype=float)
    velocity = history.get("velocity")
    if time.size == 0 or velocity is None:
        return None
    velocity = np.asarray(velocity, dtype=float)
    fig = Figure(figsize=(10.5, 6.2), layout="constrained")
    FigureCanvasAgg(fig)
    ax_speed, ax_yaw = fig.subplots(2, 1, sharex=True)
    for i in range(velocity.shape[0]):
        name = names[i] if i < len(names) else f"V{i + 1}"
        ax_speed.plot(time, np.hypot(velocity[i, :, 0], velocity[i, :, 1]) * 3.6,
                      color=vehicle_color(i), linewidth=1.6, label=name)
        ax_yaw.plot(time, np.degrees(velocity[i, :, 2]), color=vehicle_color(i), linewidth=1.6,
                    label=name)
    for ax in (ax_speed, ax_yaw):
        for k, t in enumerate(impact_times):
            ax.axvline(t, color="#b91c1c", linewidth=1.0, linestyle=(0, (4, 2)),
                       label="impact" if k == 0 else None)
        ax.grid(True, color="#e5e7eb")
        for side in ("top", "right"):
            ax.spines[side].set_visible(False)
    ax_yaw.axhline(0.0, color="#9ca3af", linewidth=0.8)
    ax_speed.set_ylabel("speed (km/h)")
    ax_speed.set_ylim(bottom=0)
    ax_yaw.set_ylabel("yaw rate (°/s)")
    ax_yaw.set_xlabel("time (s)")
    ax_speed.legend(loc="upper right", fontsize=9, frameon=False)
    ax_speed.set_title("CG speed and yaw rate", loc="left", fontsize=11, fontweight="bold")
    return _figure_png(fig)


def _delta_v_plot(document: Mapping[str, Any], names: Sequence[str]) -> bytes | None:
    """Δv (solid) and EES (hatched) per impact and vehicle."""
    bars = []
    for impact in document.get("impacts") or []:
        for body in impact.get("bodies") or []:
            bars.append((impact["index"], body["vehicle"], body.get("delta_v_kmh"), body.get("ees_kmh")))
    if not bars:
        return None
    fig = Figure(figsize=(min(10.5, 3.0 + 1.7 * len(bars)), 3.4), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    labels = []
    for n, (impact, vehicle, dv, ees) in enumerate(bars):
        name = names[vehicle] if vehicle < len(names) else f"V{vehicle + 1}"
        labels.append(f"impact {impact + 1}\n{name}")
        color = vehicle_color(vehicle)
        for offset, value, hatch, alpha, label in ((-0.19, dv, None, 0.9, "Δv"),
                                                   (0.19, ees, "///", 0.35, "EES")):
            if value is None:
                continue
            ax.bar(n + offset, value, width=0.36, color=color, alpha=alpha, hatch=hatch,
                   edgecolor=color, linewidth=1.0, label=label if n == 0 else None)
            ax.annotate(f"{value:.1f}", xy=(n + offset, value), xytext=(0, 3),
                        textcoords="offset points", ha="center", fontsize=9)
    ax.set_xticks(range(len(bars)), labels, fontsize=9)
    ax.set_xlim(-0.6, len(bars) - 0.4)
    ax.set_ylabel("km/h")
    ax.margins(y=0.15)
    ax.grid(True, axis="y", color="#e5e7eb")
    ax.set_axisbelow(True)
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)
    ax.set_title("Δv of the CG (solid) and energy-equivalent speed EES (hatched)", loc="left",
                 fontsize=11, fontweight="bold")
    ax.legend(loc="upper left", fontsize=9, frameon=False)
    return _figure_png(fig)


# --------------------------------------------------------------------------------------
# sections
# --------------------------------------------------------------------------------------


def _results_section(document: Mapping[str, Any]) -> str:
    rows = []
    for v in document.get("vehicles") or []:
        x, y, _ = (v.get("rest_pose") or [None] * 3)[:3]
        rows.append([
            f"<td>{_swatch(v['index'], v['name'])}</td>",
            f'<td class="num">{_num(x, 2)}</td>', f'<td class="num">{_num(y, 2)}</td>',
            f'<td class="num">{_num(v.get("rest_heading_deg"), 1)}</td>',
            f'<td class="num">{_num(v.get("rest_heading_deg_wrapped"), 1)}</td>',
            f'<td class="num">{_num(v.get("rotation_deg"), 1)}</td>',
            f'<td class="num">{_num(v.get("path_length"), 2)}</td>',
            f'<td class="num">{_num(v.get("rest_time"), 2)}</td>',
            f"<td>{'yes' if v.get('at_rest') else '<span class=status-bad>no</span>'}</td>",
        ])
    return _table(
        ["vehicle", "rest X (m)", "rest Y (m)", "heading ψ (°, unwrapped)", "heading (°, ±180)",
         "rotation (°)", "path length (m)", "rest time (s)", "at rest"],
        rows,
    )


def _impacts_section(document: Mapping[str, Any]) -> str:
    impacts = document.get("impacts") or []
    if not impacts:
        return '<p class="muted">No impulse was exchanged.</p>'
    rows = []
    primary = primary_impacts(impacts)
    for im, first in zip(impacts, primary, strict=True):
        flags = "".join(f'<span class="flag">{escape(str(f))}</span>' for f in im.get("flags") or []) or "—"
        impulse = im.get("impulse") or [math.nan, math.nan]
        direction = math.degrees(math.atan2(impulse[1], impulse[0])) if all(
            isinstance(c, (int, float)) for c in impulse) else math.nan
        point = im.get("point") or [None, None]
        rows.append([
            f'<td class="num">{im["index"] + 1}</td>', f'<td class="num">{_num(im.get("time"), 3)}</td>',
            f"<td>{escape(im.get('vehicle_name', ''))} – {escape(im.get('partner_name', ''))}</td>",
            f"<td>{escape(str(im.get('kind')))}{' (automatic)' if im.get('automatic') else ' (placed)'}"
            f"{'' if first else '<br><span class=muted>secondary, same contact</span>'}</td>",
            f'<td class="num">{_num(point[0], 2)}, {_num(point[1], 2)}</td>',
            f'<td class="num">{_num(im.get("impulse_magnitude"), 2, 1e-3)}</td>',
            f'<td class="num">{_num(direction, 1)}</td>',
            f'<td class="num">{_num(im.get("normal_velocity_before"), 2)} → '
            f'{_num(im.get("normal_velocity_after"), 2)}</td>',
            f'<td class="num">{_num(im.get("energy_dissipated"), 1, 1e-3)}</td>',
            f"<td>{flags}</td>",
        ])
    table = _table(["#", "time (s)", "bodies", "kind", "impulse point X, Y (m)", "|P| (kN·s)",
                    "P direction (° from +X)", "normal velocity (m/s)", "energy dissipated (kJ)",
                    "guards"], rows)
    body_rows = []
    for im in impacts:
        for b in im.get("bodies") or []:
            dv_xy = list(b.get("delta_v") or []) + [None, None]
            body_rows.append([
                f'<td class="num">{im["index"] + 1}</td>', f"<td>{_swatch(b['vehicle'], b.get('name', ''))}</td>",
                f'<td class="num">{_num(b.get("speed_before"), 1, 3.6)} → {_num(b.get("speed_after"), 1, 3.6)}</td>',
                f'<td class="num"><b>{_num(b.get("delta_v_magnitude"), 1, 3.6)}</b></td>',
                f'<td class="num">{_num(dv_xy[0], 2)}, {_num(dv_xy[1], 2)}</td>',
                f'<td class="num">{_num(b.get("delta_yaw_rate"), 1, 180 / math.pi)}</td>',
                f'<td class="num">{_num(b.get("pdof_deg"), 0)}° '
                f'({escape(str(b.get("pdof_clock", "—")))} o\'clock)</td>',
                f'<td class="num">{_num(b.get("deformation_energy"), 1, 1e-3)}</td>',
                f'<td class="num"><b>{_num(b.get("ees"), 1, 3.6)}</b></td>',
            ])
    bodies = _table(["#", "vehicle", "speed before → after (km/h)", "|Δv| (km/h)", "Δv X, Y (m/s)",
                     "Δ yaw rate (°/s)", "PDOF", "deformation energy (kJ)", "EES (km/h)"], body_rows)
    return table + "<h3>Per vehicle</h3>" + bodies + _pulse_table(document) + _contacts_table(document)


def _pulse_table(document: Mapping[str, Any]) -> str:
    """Impacts of the crush stiffness model: contact duration, peak force, crush per vehicle."""
    rows = []
    for im in document.get("impacts") or []:
        pulse = im.get("pulse")
        if not pulse:
            continue
        peak = max(pulse.get("normal_force_n") or [math.nan])
        for k, b in enumerate(im.get("bodies") or []):
            crush = (pulse.get("residual_crush_m") or [[]] * (k + 1))[k]
            energy = (pulse.get("crush_energy_j") or [None] * (k + 1))[k]
            rows.append([
                f'<td class="num">{im["index"] + 1}</td>', f"<td>{_swatch(b['vehicle'], b.get('name', ''))}</td>",
                f'<td class="num">{_num(pulse.get("duration_s"), 3)}</td>',
                f'<td class="num">{_num(peak, 0, 1e-3)}</td>',
                f'<td class="num">{_num(pulse.get("max_crush_m"), 2)}</td>',
                f'<td class="num">{", ".join(_num(c, 0, 100.0) for c in crush) or "—"}</td>',
                f'<td class="num">{_num(energy, 1, 1e-3)}</td>',
            ])
    if not rows:
        return ""
    return ('<h3>Crush stiffness impacts</h3><p class="muted">CRASH3 force per width A + B·C integrated through the '
            "contact (positions held); residual crush across the contact width, C1 at the plane tangent's negative "
            "end (docs/methods.md §1.5).</p>"
            + _table(["#", "vehicle", "contact (s)", "peak force (kN)", "largest mutual crush (m)",
                      "residual crush C1…Cn (cm)", "crush energy (kJ)"], rows))


def _contacts_table(document: Mapping[str, Any]) -> str:
    """Sustained contacts after an impulse (resolved every step): duration, impulse, work."""
    contacts = document.get("contacts") or []
    if not contacts:
        return ""
    rows = [[
        f"<td>{escape(c.get('vehicle_name', ''))} – {escape(c.get('partner_name', ''))}</td>",
        f'<td class="num">{_num(c.get("after_impulse_at"), 3)}</td>',
        f'<td class="num">{_num(c.get("start"), 3)} – {_num(c.get("end"), 3)}</td>',
        f'<td class="num">{_num(c.get("duration"), 3)}</td>',
        f'<td class="num">{c.get("steps", "—")}</td>',
        f'<td class="num">{_num(c.get("impulse_magnitude"), 2, 1e-3)}</td>',
        f'<td class="num">{_num(c.get("normal_work"), 1, 1e-3)}</td>',
        f'<td class="num">{_num(c.get("friction_work"), 1, 1e-3)}</td>',
    ] for c in contacts]
    return ('<h3>Sustained contact</h3><p class="muted">While the outlines still overlap after an '
            "impulse, plastic contact impulses act every step inside the friction cone (no events); "
            "their sums per contact:</p>"
            + _table(["bodies", "after the impulse at (s)", "in contact (s)", "duration (s)", "steps",
                      "|ΣP| (kN·s)", "normal work (kJ)", "friction work (kJ)"], rows))


def _quantity(key: str, value: Any) -> str:
    """One measured/simulated/residual/tolerance value with its unit, for people."""
    if value is None:
        return "—"
    if key == "position" and isinstance(value, (list, tuple)) and len(value) == 2:
        return f"({_num(value[0], 2)}, {_num(value[1], 2)}) m"
    if key == "heading":
        return f"{_num(value, 1, 180 / math.pi)}°"
    if key in ("distance", "mean_distance"):
        return f"{_num(value, 2)} m"
    if key in ("speed", "delta_v"):
        return f"{_num(value, 1, 3.6)} km/h"
    if key == "energy":
        return f"{_num(value, 1, 1e-3)} kJ"
    if key == "time":
        return f"{_num(value, 2)} s"
    if key == "impact" and isinstance(value, int):
        return f"#{value + 1}"
    if key == "points" and isinstance(value, list):
        return f"{len(value)} points"
    if isinstance(value, float):
        return _general(value)
    return escape(str(value))


def _quantities(values: Any) -> str:
    if not isinstance(values, Mapping) or not values:
        return "—"
    parts = [f"{escape(str(k).replace('_', ' '))} {_quantity(k, v)}" for k, v in values.items()
             if v is not None or k in ("distance", "heading", "speed", "delta_v", "energy")]
    return "<br>".join(parts) or "—"


def _evidence_section(evidence: Sequence[Mapping[str, Any]], names: Sequence[str]) -> str:
    if not evidence:
        return '<p class="muted">The case gives no evidence to compare against.</p>'
    structured = all(isinstance(item.get("residual"), Mapping) for item in evidence)
    if not structured:
        return _generic_evidence_table(evidence)
    rows = []
    for item in evidence:
        vehicle = item.get("vehicle")
        who = (_swatch(int(vehicle), names[int(vehicle)]) if isinstance(vehicle, int) and vehicle < len(names)
               else "—" if vehicle is None else escape(str(vehicle)))
        label = item.get("label")
        where = escape(str(item.get("path") or item.get("kind", "")))
        if label:
            where += f"<br><span class=muted>{escape(str(label))}</span>"
        within = item.get("within_tolerance")
        verdict = ('<td class="pass">yes</td>' if within is True else '<td class="fail">no</td>'
                   if within is False else "<td>—</td>")
        note = item.get("note")
        rows.append([
            f"<td>{where}</td>", f"<td>{escape(str(item.get('kind', '')))}</td>", f"<td>{who}</td>",
            f"<td>{_quantities(item.get('measured'))}</td>", f"<td>{_quantities(item.get('simulated'))}</td>",
            f"<td>{_quantities(item.get('residual'))}</td>", f"<td>{_quantities(item.get('tolerance'))}</td>",
            f'<td class="num">{_num(item.get("normalised_error"), 2)}</td>', verdict,
            f"<td>{escape(str(note)) if note else ''}</td>",
        ])
    table = _table(["item", "kind", "vehicle", "measured", "simulated", "residual", "tolerance",
                    "|residual| / tolerance", "within tolerance", "note"], rows)
    return table + ('<p class="muted">Residual = simulated − measured; headings wrapped to ±180°. '
                    "An item is within tolerance when its largest |residual| / tolerance is ≤ 1.</p>")


def _generic_evidence_table(evidence: Sequence[Mapping[str, Any]]) -> str:
    keys: list[str] = []
    for item in evidence:
        for key in item:
            if key not in keys:
                keys.append(key)
    rows = []
    for item in evidence:
        row = []
        for key in keys:
            value = item.get(key)
            if key in ("within_tolerance", "ok", "pass", "passed") and isinstance(value, bool):
                row.append(f'<td class="{"pass" if value else "fail"}">{"yes" if value else "no"}</td>')
            elif "heading" in key and isinstance(value, (int, float)) and not isinstance(value, bool):
                row.append(f'<td class="num">{_num(value, 3)} rad ({_num(value, 1, 180 / math.pi)}°)</td>')
            else:
                row.append(_cell(value))
        rows.append(row)
    note = ('<p class="muted">Lengths in m, angles in rad, speeds in m/s, as the evidence '
            "comparison reports them.</p>")
    return _table([escape(k) for k in keys], rows) + note


def _events_section(document: Mapping[str, Any]) -> str:
    events = document.get("events") or []
    if not events:
        return '<p class="muted">No events.</p>'
    rows = [[f'<td class="num">{_num(e.get("time"), 3)}</td>', f"<td><code>{escape(str(e.get('kind')))}</code></td>",
             f"<td>{escape(str(e.get('description', '')))}</td>"] for e in events]
    return _table(["time (s)", "kind", "what happened"], rows)


def _vehicle_inputs(spec: Mapping[str, Any], names: Sequence[str], result: Any) -> str:
    vehicles = spec.get("vehicles") or []
    if not vehicles:
        return ""
    geometry = (result.get("geometry") if isinstance(result, Mapping) else getattr(result, "geometry", None)) or {}
    used = list(geometry.get("vehicles") or []) if isinstance(geometry, Mapping) else []
    fields = [
        ("mass", "mass (kg)", 1),
        ("cg_to_front_axle", "CG to front axle (m)", 3), ("wheelbase", "wheelbase (m)", 3),
        ("track_front", "track front (m)", 3), ("track_rear", "track rear (m)", 3),
        ("cg_height", "CG height (m)", 3), ("rolling_resistance", "rolling resistance (–)", 3),
    ]
    rows = []
    for key, label, digits in fields:
        rows.append([f"<th>{label}</th>"] + [f'<td class="num">{_num(v.get(key), digits)}</td>' for v in vehicles])
    # values the core derived where the spec left them open
    inertia_row = ["<th>yaw inertia (kg·m²)</th>"]
    alpha_row = ["<th>α_max as used (°, FL FR RL RR)</th>"]
    for i, v in enumerate(vehicles):
        geo = used[i] if i < len(used) else {}
        if v.get("yaw_inertia") is not None:
            inertia_row.append(f'<td class="num">{_num(v["yaw_inertia"], 0)}</td>')
        elif geo.get("yaw_inertia") is not None:
            inertia_row.append(f'<td class="num">{_num(geo["yaw_inertia"], 0)} (derived)</td>')
        else:
            inertia_row.append("<td>—</td>")
        alphas = geo.get("alpha_max")
        alpha_row.append(f'<td class="num">{", ".join(_num(a, 1, 180 / math.pi) for a in alphas)}</td>'
                         if alphas else "<td>—</td>")
    rows.insert(1, inertia_row)
    if any(r != "<td>—</td>" for r in alpha_row[1:]):
        rows.append(alpha_row)
    initial_fields = [("x", "initial X (m)", 2, 1.0), ("y", "initial Y (m)", 2, 1.0),
                      ("heading", "initial heading (°)", 1, 180 / math.pi),
                      ("speed", "initial speed (km/h)", 1, 3.6),
                      ("course", "initial course (°)", 1, 180 / math.pi),
                      ("yaw_rate", "initial yaw rate (°/s)", 1, 180 / math.pi)]
    for key, label, digits, scale in initial_fields:
        rows.append([f"<th>{label}</th>"] + [
            f'<td class="num">{_num((v.get("initial") or {}).get(key), digits, scale)}</td>' for v in vehicles])
    rows.append(["<th>outline</th>"] + [_cell(v.get("outline")) for v in vehicles])
    rows.append(["<th>tires</th>"] + [_cell(v.get("tires")) for v in vehicles])
    rows.append(["<th>driver inputs</th>"] + [_cell(v.get("inputs")) for v in vehicles])
    head = "<th>parameter</th>" + "".join(f"<th>{_swatch(i, names[i])}</th>" for i in range(len(vehicles)))
    body = "".join("<tr>" + "".join(r) + "</tr>" for r in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _applied_defaults(applied: Any) -> str:
    if applied is None:
        return '<p class="muted">The case compiler reported no list of applied defaults.</p>'
    if isinstance(applied, Mapping):
        if not applied:
            return '<p class="muted">No defaults were applied: every value was given in the case.</p>'
        return _table(["field", "default value"], [[f"<td><code>{escape(str(k))}</code></td>", _cell(v)]
                                                    for k, v in applied.items()])
    items = list(applied)
    if not items:
        return '<p class="muted">No defaults were applied: every value was given in the case.</p>'
    if all(isinstance(i, Mapping) for i in items):
        keys: list[str] = []
        for item in items:
            keys.extend(k for k in item if k not in keys)
        return _table([escape(k) for k in keys], [[_cell(i.get(k)) for k in keys] for i in items])
    if all(isinstance(i, (list, tuple)) and len(i) == 2 for i in items):
        return _table(["field", "default value"], [[f"<td><code>{escape(str(k))}</code></td>", _cell(v)]
                                                    for k, v in items])
    return "<ul>" + "".join(f"<li>{escape(str(i))}</li>" for i in items) + "</ul>"


def _inputs_section(case: Any, spec: Mapping[str, Any], result: Any, names: Sequence[str],
                    applied_defaults: Any) -> str:
    road = spec.get("road") or {}
    options = spec.get("options") or {}
    contact = spec.get("contact") or {}
    parts = ["<h3>Vehicles</h3>", _vehicle_inputs(spec, names, result)]
    grade = road.get("grade")
    parts.append("<h3>Road, contact and options</h3>")
    pairs = [
        ("road friction μ", _num(road.get("mu"), 3)),
        ("friction zones", ", ".join(f"{escape(str(z.get('name', 'zone')))} (μ = {_num(z.get('mu'), 2)})"
                                     for z in road.get("friction_zones") or []) or "none"),
        ("grade", f"{_num(grade.get('angle'), 2, 180 / math.pi)}° downhill towards "
                  f"{_num(grade.get('downhill_direction'), 1, 180 / math.pi)}° from +X" if grade else "level"),
        ("obstacles", ", ".join(escape(str(o.get("name") or f"obstacle {j + 1}"))
                                for j, o in enumerate(spec.get("obstacles") or [])) or "none"),
        ("automatic contact detection", _num(contact.get("enabled")) if contact else "—"),
    ]
    pairs += [(f"options.{escape(k)}", _general(v) if isinstance(v, (int, float)) and not isinstance(v, bool)
               else _num(v) if isinstance(v, bool) else escape(str(v))) for k, v in options.items()]
    parts.append(_kv_table(pairs))
    impacts = spec.get("impacts") or []
    if impacts:
        parts.append("<h3>Placed impacts</h3>")
        keys: list[str] = []
        for item in impacts:
            keys.extend(k for k in item if k not in keys)
        parts.append(_table([escape(k) for k in keys], [[_cell(i.get(k)) for k in keys] for i in impacts]))
    parts.append("<h3>Defaults applied by the case compiler</h3>")
    parts.append(_applied_defaults(applied_defaults))
    spec_text = _compact_json(to_jsonable(spec))
    parts.append("<h3>Core spec (exactly what the engine ran; SI units, radians)</h3>")
    parts.append(f"<details open><summary>spec JSON</summary><pre>{escape(spec_text)}</pre></details>")
    case_dict = case_as_dict(case)
    if case_dict:
        case_text = yaml.safe_dump(case_dict, sort_keys=False, allow_unicode=True, width=100)
        parts.append("<h3>Case (as loaded)</h3>")
        parts.append(f"<details open><summary>case YAML</summary><pre>{escape(case_text)}</pre></details>")
    return "".join(parts)


def _provenance_rows(stamp: dict[str, Any] | None) -> list[tuple[str, str]]:
    """Identification rows of the provenance stamp (see ``crashrecon.provenance``)."""
    if not stamp:
        return []
    rows = [("build", escape(provenance.summary(stamp))),
            ("git commit", f'<span class="hash">{escape(str(stamp.get("git_commit")))}</span>'
                           f' (dirty: {escape(str(stamp.get("git_dirty")))})')]
    source = stamp.get("source_commit")
    if source and source != stamp.get("git_commit"):
        rows.append(("source commit", f'<span class="hash">{escape(str(source))}</span> (the core was built from the commit above)'))
    rows += [("package", escape(f"crashrecon {stamp.get('package_version')}")),
             ("platform", escape(f"{stamp.get('platform')}, {stamp.get('python')}")),
             ("seed", escape("none" if stamp.get("seed") is None else str(stamp.get("seed"))))]
    return rows


def _avoidance_section(case: Any, result: Any) -> list[str]:
    """The time–distance and avoidance analysis of the case's ``avoidance:`` section
    (``crashrecon.avoidance``, 10,000 Monte Carlo samples, seed 0; docs/avoidance.md), or
    nothing when the case has none. An analysis the result does not allow (no impact of the
    assessed vehicle, no recorded history) is named in the section, not left out silently."""
    if getattr(case, "avoidance", None) is None:
        return []
    from ..avoidance import analyse_case_section, html_sections, render_diagram
    from ..errors import CrashreconError

    head = ["<h2>Avoidance analysis</h2>",
            '<p class="muted">From the case\'s <code>avoidance</code> section: closed-form straight braking from the '
            "simulated speed at perception, 10,000 Monte Carlo samples, seed 0 (docs/avoidance.md; "
            "<code>crashrecon avoidance CASE</code> writes the same with its table and options).</p>"]
    try:
        r = analyse_case_section(case, result)
    except CrashreconError as exc:
        return head + [f'<p class="fail">Not evaluated: {escape(str(exc))}</p>']
    if r is None:
        return []
    return head + html_sections(r, render_diagram(r), level=3)


def render_report_html(
    case: Any,
    spec: Mapping[str, Any] | None,
    result: Any,
    evidence: Sequence[Mapping[str, Any]] | None = None,
    engine_version: str = "?",
    case_sha256: str = "?",
    applied_defaults: Any = None,
) -> str:
    """The complete report page."""
    spec = spec if spec is not None else (getattr(result, "spec", None) or {})
    evidence = list(evidence or [])
    document = build_result_document(case, spec, result, evidence=evidence,
                                     engine_version=engine_version, case_sha256=case_sha256)
    names = vehicle_names(spec, len(document["vehicles"]))
    title = document["case"]["name"]
    status = document["status"]
    status_cls = "status-ok" if status == "at_rest" else "status-bad"
    impact_times = [im["time"] for im in document["impacts"] if im.get("time") is not None]

    description = case_as_dict(case).get("description")
    header = _kv_table([
        ("case", escape(title)),
        *([("description", escape(str(description)))] if description else []),
        ("engine", f"crashrecon {escape(document['engine']['version'])}"),
        *_provenance_rows(document.get("provenance")),
        ("case SHA-256 (normalised)", f'<span class="hash">{escape(document["case"]["sha256"])}</span>'),
        ("core spec SHA-256", f'<span class="hash">{escape(document["spec_sha256"])}</span>'),
        ("result schema", f"<code>{escape(document['schema'])}</code>"),
        ("status", f'<span class="{status_cls}">{escape(status.replace("_", " "))}</span>'),
        ("simulated time", f"{_num(document.get('end_time'), 3)} s in {escape(str(document.get('steps')))} steps"
                           f" of {_num(document.get('dt'), 4)} s"),
    ])

    scene = scene_png_bytes(spec, result, evidence=evidence, title=title)
    time_png = _time_plots(result, names, impact_times)
    dv_png = _delta_v_plot(document, names)
    plots = []
    if time_png is not None:
        plots.append(f'<figure><img alt="speed and yaw rate against time" src="{_png_data_uri(time_png)}">'
                     "<figcaption>CG speed and yaw rate of every vehicle; dashed red lines mark the "
                     "impacts.</figcaption></figure>")
    else:
        plots.append('<p class="muted">No histories were recorded (options.record is off).</p>')
    if dv_png is not None:
        plots.append(f'<figure><img alt="delta-v per impact" src="{_png_data_uri(dv_png)}">'
                     "<figcaption>Δv of the CG per impact and vehicle, with the energy-equivalent "
                     "speed.</figcaption></figure>")

    assumptions = "".join(f"<li><b>{escape(topic)}.</b> {escape(text)}</li>" for topic, text in ASSUMPTIONS)
    avoidance = _avoidance_section(case, result)
    sections = [
        f"<h1>{escape(title)}</h1>",
        '<p class="muted">Collision reconstruction report generated by crashrecon. Units: SI, '
        "speeds also in km/h; world frame X east, Y north, headings counter-clockwise from +X.</p>",
        header,
        "<h2>Results</h2>", _results_section(document),
        "<h2>Impacts</h2>", _impacts_section(document),
        "<h2>Evidence comparison</h2>", _evidence_section(evidence, names),
        "<h2>Scene</h2>",
        f'<figure><img alt="top-down scene diagram" src="{_png_data_uri(scene)}">'
        "<figcaption>Top-down diagram to scale: outlines at impact (dashed) and at rest (solid), "
        "faint every second; CG paths; tire marks; impulse vector; evidence with "
        "tolerances.</figcaption></figure>",
        "<h2>Plots</h2>", "".join(plots),
        *avoidance,
        "<h2>Event log</h2>", _events_section(document),
        "<h2>Assumptions</h2>", f'<ol class="assumptions">{assumptions}</ol>',
        "<h2>Inputs</h2>", _inputs_section(case, spec, result, names, applied_defaults),
    ]
    return (
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        "<meta name=\"generator\" content=\"crashrecon\">\n"
        f"<title>{escape(title)} · crashrecon report</title>\n<style>{_CSS}</style>\n</head>\n<body>\n"
        + "\n".join(sections)
        + "\n</body>\n</html>\n"
    )


def write_report(
    case: Any,
    spec: Mapping[str, Any] | None,
    result: Any,
    path: str | Path,
    evidence: Sequence[Mapping[str, Any]] | None = None,
    engine_version: str = "?",
    case_sha256: str = "?",
    applied_defaults: Any = None,
) -> Path:
    """Write the self-contained reviewer report to `path`, atomically; returns the path."""
    text = render_report_html(case, spec, result, evidence=evidence, engine_version=engine_version,
                              case_sha256=case_sha256, applied_defaults=applied_defaults)
    path = Path(path)
    if path.parent and not path.parent.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
    return write_text_atomic(path, text)
