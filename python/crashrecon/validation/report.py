"""Write the validation report: ``ricsac.json`` (every number) and ``ricsac.md`` (tables).

The Markdown holds no number of its own: every figure is read from the report dict that
:func:`crashrecon.validation.run.run_ricsac` computed from the data files and the engine.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from ..output.atomic import write_bytes_atomic, write_text_atomic
from ..output.resultdoc import to_jsonable

__all__ = ["render_markdown", "write_report"]

MPS_TO_KMH = 3.6


def _f(x: Any, digits: int = 1, signed: bool = False) -> str:
    if x is None:
        return "–"
    try:
        v = float(x)
    except (TypeError, ValueError):
        return str(x)
    if not math.isfinite(v):
        return "–"
    return f"{v:+.{digits}f}" if signed else f"{v:.{digits}f}"


def _cell(text: str) -> str:
    # a literal bar inside a cell (|Δv|) must not end the cell
    return str(text).replace("|", "\\|")


def _table(head: list[str], rows: Iterable[list[str]]) -> str:
    lines = ["| " + " | ".join(_cell(h) for h in head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    lines += ["| " + " | ".join(_cell(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _stat_cells(s: dict[str, Any] | None, digits: int = 1) -> list[str]:
    """mean / SD / mean |e| / max |e| (n)."""
    if not s or not s.get("n"):
        return ["–", "–", "–", "–"]
    return [_f(s["mean"], digits, True), _f(s["sd"], digits), _f(s["mean_abs"], digits),
            f"{_f(s['max_abs'], digits)} ({s['n']})"]


def _mark(row: dict[str, Any]) -> str:
    return "" if row.get("in_statistics", True) and row.get("valid_rest", True) else " †"


def _vehicle_label(row: dict[str, Any]) -> str:
    return f"{row['test']} {row['vehicle']} {row['name']}{_mark(row)}"


# --------------------------------------------------------------------------------------------


def _headline(rep: dict[str, Any]) -> str:
    t = rep["tables"]
    out = ["## Headline figures\n"]
    blind = t["blind"]
    a = blind.get("study_a") if not blind.get("pending") else None
    if blind.get("pending"):
        out.append(f"- **Table 3b (blind impact speeds from the rest poses)**: pending — {blind['pending']}.")
    else:
        s, sb = blind["summary"]["error_pct"], blind["summary"]
        out.append(f"- **Table 3b (blind impact speeds from the rest poses, RICSAC {', '.join(str(n) for n in sorted({r['test'] for r in blind['rows']}))})**: "
                   f"error {_f(s['mean'], 1, True)} % ± {_f(s['sd'])} % (mean ± SD), mean |error| {_f(s['mean_abs'])} %, "
                   f"max |error| {_f(s['max_abs'])} % over {s['n']} vehicles; Virtual CRASH on RICSAC "
                   f"{', '.join(str(n) for n in a['tests'])} (study A): {_f(a['vc_speed_pct']['mean'], 1, True)} % ± "
                   f"{_f(a['vc_speed_pct']['sd'])} %, max |error| {_f(a['vc_speed_pct']['max_abs'])} %."
                   + (f" Like for like on the tests both reconstructed (RICSAC {', '.join(str(n) for n in sb['shared_tests'])}): "
                      f"mean |error| {_f(sb['shared_error_pct']['mean_abs'])} %, max {_f(sb['shared_error_pct']['max_abs'])} %, "
                      f"Virtual CRASH {_f(sb['shared_vc_pct']['mean_abs'])} %, max {_f(sb['shared_vc_pct']['max_abs'])} %."
                      if sb.get("shared_tests") else ""))
    prof = t.get("speed_profile") or {}
    if prof and not prof.get("pending"):
        out.append("- **Table 3c (what limits 3b)**: holding the speeds at k × the measured ones, the best rest-pose fit lies at "
                   + ", ".join(f"k = {_f(r['k_best'], 1)} (RICSAC {r['test']})" for r in prof["tests"])
                   + f": a search that always found the best fit would still be off by mean {_f(prof['implied_mean_abs_pct'])} %, "
                   f"max {_f(prof['implied_max_abs_pct'])} %.")
    tw = t.get("twin_profile") or {}
    if tw and not tw.get("pending"):
        missed = [f"RICSAC {r['test']}" for r in tw["tests"] if r["search_missed"]]
        out.append("- **Table 3f (evidence or search)**: on a synthetic twin of each test (the model exact), rest poses "
                   "fitted as well as the model fits the real tests leave the speeds undetermined by mean "
                   f"{_f(tw['undetermined_mean_pct'])} %, max {_f(tw['undetermined_max_pct'])} % (grid end: a lower bound); "
                   + (f"the search misses the twin's exact fit on {', '.join(missed)}." if missed else
                      "the search finds the twin's exact fit on every test."))
    be = t.get("blind_energy") or {}
    if be and not be.get("pending"):
        s = be["summary"]["error_pct"]
        out.append(f"- **Table 3e (3b with the crush energy as evidence too)**: mean |error| {_f(s['mean_abs'])} %, "
                   f"max |error| {_f(s['max_abs'])} % over {s['n']} vehicles.")
    s4 = t["speeds"]["summary"]
    out.append(f"- **Table 4 (blind impact speeds from the separation velocities)**: engine mean |error| "
               f"{_f(s4['engine_error_pct']['mean_abs'])} %, max {_f(s4['engine_error_pct']['max_abs'])} %; plain COLM on the same data "
               f"{_f(s4['colm_error_pct']['mean_abs'])} %, max {_f(s4['colm_error_pct']['max_abs'])} % ({s4['engine_error_pct']['n']} vehicles).")
    for key, label in (("trajectory_rule", "Table 3a, one rule"), ("trajectory_fitted", "Table 3a, post-impact conditions fitted"),
                       ("trajectory_fitted_locks", "Table 3a, fitted with the damaged wheels' lock-ups (Day's procedure)")):
        tab = t.get(key) or {"pending": "not in this report"}
        if tab.get("pending"):
            out.append(f"- **{label}**: pending — {tab['pending']}.")
            continue
        sm = tab["summary"]
        out.append(f"- **{label}**: mean range error vehicle 1 {_f(sm['v1']['range_pct']['mean_abs'])} %, vehicle 2 "
                   f"{_f(sm['v2']['range_pct']['mean_abs'])} %; SIMON on the same vehicles {_f(sm['v1']['simon']['range_pct']['mean_abs'])} % / "
                   f"{_f(sm['v2']['simon']['range_pct']['mean_abs'])} %, EDSMAC4 {_f(sm['v1']['edsmac4']['range_pct']['mean_abs'])} % / "
                   f"{_f(sm['v2']['edsmac4']['range_pct']['mean_abs'])} % (Day 2004 Table 8).")
    s2 = t["impulse"]["summary"]
    out.append(f"- **Table 2 (impulse step)**: mean |error| of the separation velocity vector engine "
               f"{_f(s2['engine_error']['velocity_vector']['mean_abs'], 2)} m/s, Brach's PIM {_f(s2['brach_error']['velocity_vector']['mean_abs'], 2)} m/s; "
               f"yaw rate {_f(s2['engine_error']['yaw_rate']['mean_abs'], 2)} / {_f(s2['brach_error']['yaw_rate']['mean_abs'], 2)} rad/s.")
    s6 = (t.get("stiffness") or {}).get("summary")
    if s6:
        out.append(f"- **Table 6 (crush stiffness model, blind)**: mean |error| of |Δv| {_f(s6['delta_v_pct']['mean_abs'])} %, "
                   f"max {_f(s6['delta_v_pct']['max_abs'])} % (impulse model under the same rule "
                   f"{_f(s6['delta_v_impulse_pct']['mean_abs'])} %, {_f(s6['delta_v_impulse_pct']['max_abs'])} %); contact "
                   f"{_f(s6['duration_s']['mean'] * 1000.0, 0)} ms on average; residual crush: mean depth off by "
                   f"{_f(s6['crush_mean_pct']['mean_abs'])} % (mean |error|), largest depth by {_f(s6['crush_max_pct']['mean_abs'])} %.")
    s7 = (t.get("posterior") or {}).get("summary") or {}
    for level, name in (("trajectory", "from the rest poses"), ("trajectory+energy", "from the rest poses and the crush energy"),
                        ("impulse", "from the separation velocities")):
        s = s7.get(level) or {}
        if s.get("vehicles"):
            out.append(f"- **Table 7 (posterior, {name})**: the 90 % credible interval contains the measured speed for "
                       f"{s['covered_90']} of {s['vehicles']} vehicles, mean half-width {_f(s['half_width_90_pct']['mean'])} % of "
                       f"the speed; posterior-median mean |error| {_f(s['median_error_pct']['mean_abs'])} %, max "
                       f"{_f(s['median_error_pct']['max_abs'])} %.")
    s1 = t["consistency"]["summary"]["momentum_residual_pct_of_sum"]
    rows1 = t["consistency"]["rows"]
    lo = min(r["momentum_residual_pct_of_sum"] for r in rows1)
    hi = max(r["momentum_residual_pct_of_sum"] for r in rows1)
    out.append(f"- **Table 1 (data floor)**: the measured separation velocities miss linear momentum by {_f(lo)}–{_f(hi)} % of "
               f"Σ m|v| (mean {_f(s1['mean'])} % over the tests in the statistics).")
    return "\n".join(out) + "\n"


def _data_section(rep: dict[str, Any]) -> str:
    out = ["## Data, choices and estimates\n",
           "One data file per test in `python/crashrecon/data/validation/ricsac/`, every value with its source "
           "(list at the end). † marks a row left out of the summary statistics (reason below). "
           "Vehicle geometry that no source gives — wheelbase, CG-to-front-axle distance, tracks, CG height, tire "
           "α_max — comes from the vehicle database record named per vehicle (estimates with their reasoning, "
           "`docs/vehicles.md`); lengths, widths, CG-to-bumper distances and yaw inertias are the App. D values "
           "(CRASH3 size-category defaults, not measurements).\n"]
    rows = []
    for d in rep["data_files"]:
        sp = d["speeds"]
        rows.append([str(d["test"]), d["title"].split(": ", 1)[-1], f"{d['models']['v1']} / {d['models']['v2']}",
                     f"{_f(sp['v1']['value'], 2)} / {_f(sp['v2']['value'], 2)} ({sp['v1']['chosen']})",
                     "yes" if d["in_statistics"] else f"no: {d['statistics_note']}"])
    out.append(_table(["test", "vehicles", "database records (estimated geometry)", "impact speeds m/s (choice)", "in statistics"], rows))
    est_rows = []
    for e in rep.get("estimates", []):
        v = e["values"]

        def cell(key, digits=3, scale=1.0, v=v):
            item = v.get(key)
            if not item:
                return "–"
            return _f(item["value"] * scale, digits) + ("" if item["estimated"] else " (S)")
        est_rows.append([e["model"], cell("wheelbase"), cell("cg_to_front_axle"), f"{cell('track_front', 2)} / {cell('track_rear', 2)}",
                         cell("cg_height", 2), cell("alpha_max", 1, 180.0 / math.pi), cell("rolling_resistance", 3)])
    if est_rows:
        out.append("Estimated vehicle values used (vehicle database; (S) = cited, else estimated):\n")
        out.append(_table(["record", "wheelbase m", "CG–front axle m", "track F / R m", "CG height m", "α_max °", "rolling resistance"], est_rows))
    notes = [f"- RICSAC {d['test']}: {d['speeds']['v1']['why']}" for d in rep["data_files"]
             if "conflict" in d["speeds"]["v1"]["why"] or d["speeds"]["v1"]["chosen"] != "vossou2018_magnitude"]
    if notes:
        out.append("Speed choices where the sources differ or Vossou 2018 has no data:\n\n" + "\n".join(notes) + "\n")
    return "\n".join(out)


def _settings_section(rep: dict[str, Any]) -> str:
    s = rep["settings"]
    f, i, b, sf = s["forward"], s["impulse"], s["blind"], s["speed_fit"]
    lines = [
        "## Rules (the same for every test; `crashrecon/validation/settings.py`)\n",
        "- **Impulse point**: centroid of each vehicle's crush region (between the undeformed App. D face and the "
        "residual crush profile C1–C6 over L at offset D); with both CG positions known the midpoint of the two "
        "vehicles' centroids, otherwise vehicle 2 placed so that the centroids coincide. **Contact plane**: the "
        "struck face (side: along the struck car's heading; rear: across it; front-to-front: the bisector).",
        f"- **Separation**: the engine state {_f(i['separation_delay'], 3)} s after the impulse (tire forces included) "
        "is compared with the measured separation state.",
        f"- **Road**: μ = {_f(f['road_mu'], 2)} (ASTM skid number 87, Day 2004). **No braking or steering** unless fitted.",
        f"- **3a rule**: ε = {_f(f['restitution'], 2)}, μ = {_f(f['friction'], 2)}, secondary contacts "
        f"{'on' if f['secondary_contact'] else 'off'}, one post-impact rolling resistance for every wheel, fitted over the four tests.",
        f"- **3a fitted / 3b blind** (reconstruction optimizer, CMA-ES, budget {b['budget']} simulations, {b['restarts']} restarts, seed {b['seed']}): "
        f"ε ∈ [{_f(b['restitution_bounds'][0], 2)}, {_f(b['restitution_bounds'][1], 2)}], μ ∈ [{_f(b['friction_bounds'][0], 2)}, {_f(b['friction_bounds'][1], 2)}], "
        f"impulse point ± {_f(b['point_offset_bound'], 2)} m per axis, post-impact steer ± {_f(math.degrees(b['steer_bound']), 1)}° and rolling resistance "
        f"∈ [{_f(b['rolling_resistance_bounds'][0], 2)}, {_f(b['rolling_resistance_bounds'][1], 2)}] per vehicle; 3b adds the speeds of the moving "
        f"vehicles ∈ [{_f(b['speed_bounds'][0], 1)}, {_f(b['speed_bounds'][1], 1)}] m/s (start {_f(b['start_speed'], 1)} m/s and the COLM windows of the rest evidence) "
        f"and a truncated-normal prior on each rolling resistance (SD {_f(b['drag_prior_sd'], 2)}) centred on the median of the values fitted in 3a "
        "for the *other* tests (leave one out). A car standing still at impact is known to stand (RICSAC 3's Pinto). "
        f"3b and 3e run the search from {b.get('blind_starts', 1)} seeds (seed, seed + 1, ...) and keep the fit with the lowest objective.",
        "- **3e**: as 3b, plus the CRASH3 crush energy of both vehicles as evidence on the first impulse's dissipated "
        "energy, its tolerance the leave-one-out RMS relative error of the crush energy on the other tests (Table 1); "
        "the fit is the better (lower objective) of its own search and the 3b fit.",
        f"- **Table 4**: speeds ∈ [{_f(sf['speed_bounds'][0], 1)}, {_f(sf['speed_bounds'][1], 1)}] m/s, ε ∈ [{_f(sf['restitution_bounds'][0], 2)}, "
        f"{_f(sf['restitution_bounds'][1], 2)}], μ ∈ [{_f(sf['friction_bounds'][0], 2)}, {_f(sf['friction_bounds'][1], 2)}], impulse point ± "
        f"{_f(sf['point_offset_bound'], 2)} m per axis around the rule point, least squares from {len(sf['start_speeds'])} fixed starts and the best {sf.get('sample_starts', 0)} of "
        f"{sf.get('sample_size', 0)} seeded uniform samples of the box (sample first: a full impulse is flat in μ above its critical value); "
        f"COLM's 95 % intervals (±1.96 σ, first order) from σ = {_f(sf['sigma_velocity'], 2)} m/s per separation velocity "
        f"component, {_f(sf['sigma_yaw_rate'], 2)} rad/s per yaw rate and {_f(sf['sigma_heading_deg'], 1)}° per pre-impact heading; "
        "the engine's interval is Table 7's posterior (same σ, scaled by the model's leave-one-out misfit).",
    ]
    return "\n".join(lines) + "\n"


def _table1(t: dict[str, Any]) -> str:
    c = t["consistency"]
    out = ["## Table 1 — data consistency (the floor of Tables 2 and 4)\n",
           "Measured pre-impact and separation velocities (Vossou & Koulocheris 2018, Table 1) with the test masses "
           "and inertias. Momentum residual = |Σ m v′ − Σ m v|, as a percentage of Σ m|v| and of |Σ m v|; energy "
           "loss against Brach 1987's experimental energy loss (same tests). *Crush*: the CRASH3 crush energy of both "
           "vehicles' residual crush profiles with the App. D stiffness coefficients A, B (`crashrecon.crush`, no PDOF "
           "correction), against the measured loss — what an energy (EES) estimate from the damage would have given.\n"]
    rows = []
    for r in c["rows"]:
        rows.append([f"{r['test']}{'' if r['in_statistics'] else ' †'}", _f(r["momentum_residual_x"], 0), _f(r["momentum_residual_y"], 0),
                     _f(r["momentum_residual_pct_of_sum"]), _f(r["momentum_residual_pct_of_total"]),
                     _f(r["energy_initial"] / 1e3), _f(r["energy_separation"] / 1e3), _f(r["energy_loss"] / 1e3),
                     _f((r.get("brach_energy_loss") or math.nan) / 1e3), _f(r.get("energy_loss_diff_pct"), 1, True),
                     _f((r.get("crush_energy") or math.nan) / 1e3), _f(r.get("crush_energy_diff_pct"), 1, True)])
    out.append(_table(["test", "ΔP_x N·s", "ΔP_y N·s", "|ΔP| % of Σm|v|", "|ΔP| % of |P|", "T kJ", "T′ kJ", "loss kJ",
                       "Brach loss kJ", "loss diff %", "crush kJ", "crush diff %"], rows))
    s = c["summary"]
    out.append(_table(["summary (tests in statistics)", "mean", "SD", "mean |e|", "max |e| (n)"], [
        ["momentum residual, % of Σ m|v|"] + _stat_cells(s["momentum_residual_pct_of_sum"]),
        ["momentum residual, % of |P|"] + _stat_cells(s["momentum_residual_pct_of_total"]),
        ["energy loss vs Brach 1987, %"] + _stat_cells(s["energy_loss_diff_pct"]),
        ["crush energy (CRASH3) vs measured loss, %"] + _stat_cells(s.get("crush_energy_diff_pct")),
    ]))
    rows = []
    for r in c["delta_v_rows"]:
        rows.append([_vehicle_label(r), _f(r["delta_v_measured_vectors"], 2), _f(r.get("brach_smith_2002"), 2),
                     _f(r.get("brach_smith_2002_diff_pct"), 1, True), _f(r.get("mchenry_1997"), 2), _f(r.get("mchenry_1997_diff_pct"), 1, True)])
    out.append("Per vehicle: |Δv| of the measured vectors against the corrected accelerometer Δv of Brach & Smith 2002 and "
               "McHenry & McHenry 1997 (both via Neades 2011 Table 5.3):\n")
    out.append(_table(["vehicle", "|Δv| vectors m/s", "Brach–Smith m/s", "diff %", "McHenry m/s", "diff %"], rows))
    out.append(_table(["summary (vehicles in statistics)", "mean", "SD", "mean |e|", "max |e| (n)"], [
        ["vectors vs Brach–Smith, %"] + _stat_cells(s["delta_v_vs_brach_smith_pct"]),
        ["vectors vs McHenry, %"] + _stat_cells(s["delta_v_vs_mchenry_pct"]),
    ]))
    return "\n".join(out)


def _table2(t: dict[str, Any]) -> str:
    c = t["impulse"]
    out = ["## Table 2 — impulse step, forward\n",
           "Errors (model − measured) of the separation velocity components and yaw rate (frame of Vossou 2018, "
           "m/s, m/s, rad/s). *Engine*: Kudlich–Slibar impulse with Brach's fitted e and |μ| as friction limit, then "
           "the tire forces until separation. *Brach PIM*: the closed form (docs/methods.md §1.4) with the same point, "
           "plane, e and μ. *Vossou*: their published least-squares PIM errors (Table 4, FC1). "
           "Gap = distance between the two crush centroids where both CG positions are known.\n"]
    rows = []
    for r in c["rows"]:
        e, b = r["engine_error"], r["brach_error"]
        v = r["vossou_pim_error"] or {}
        rows.append([_vehicle_label(r), f"{_f(r['restitution'], 3)} / {_f(r['impulse_ratio'], 3)}", r["engine_kind"],
                     _f(e["vx"], 2, True), _f(e["vy"], 2, True), _f(e["yaw_rate"], 2, True),
                     _f(b["vx"], 2, True), _f(b["vy"], 2, True), _f(b["yaw_rate"], 2, True),
                     _f(v.get("vx"), 2, True), _f(v.get("vy"), 2, True), _f(v.get("yaw_rate"), 2, True),
                     "placed" if r["placed"] else _f(r["centroid_gap"], 2)])
    out.append(_table(["vehicle", "e / μ", "engine", "eng ΔVx", "eng ΔVy", "eng ΔΩ", "PIM ΔVx", "PIM ΔVy", "PIM ΔΩ",
                       "Vossou ΔVx", "Vossou ΔVy", "Vossou ΔΩ", "gap m"], rows))
    s = c["summary"]
    srows = []
    for key, label in (("engine_error", "engine (Brach's e, μ)"), ("engine_impulse_only_error", "engine, impulse only (no tires)"),
                       ("rule_error", "engine, 3a rule ε and μ"), ("brach_error", "Brach PIM"), ("vossou_pim_error", "Vossou 2018 PIM (published)")):
        for comp, unit in (("vx", "m/s"), ("vy", "m/s"), ("yaw_rate", "rad/s"), ("velocity_vector", "m/s")):
            srows.append([f"{label}: {comp} ({unit})"] + _stat_cells(s[key][comp], 2))
    out.append(_table(["summary (vehicles in statistics)", "mean", "SD", "mean |e|", "max |e| (n)"], srows))
    return "\n".join(out)


def _traj_rows(tab: dict[str, Any]) -> list[list[str]]:
    rows = []
    for r in tab["rows"]:
        simon, eds = r["day"].get("simon") or {}, r["day"].get("edsmac4") or {}
        where = "" if r.get("valid_rest", True) else " (at the box)"
        rows.append([_vehicle_label(r) + where, _f(r.get("l_act_m"), 1), _f(r.get("range_m"), 2), _f(r.get("range_pct")),
                     _f(r.get("heading_deg"), 1, True), _f(simon.get("range_pct")), _f(simon.get("heading_deg"), 1, True),
                     _f(eds.get("range_pct")), _f(eds.get("heading_deg"), 1, True)])
    return rows


def _traj_summary(tab: dict[str, Any]) -> str:
    sm = tab["summary"]
    rows = []
    for g, label in (("v1", "vehicle 1"), ("v2", "vehicle 2"), ("all", "all")):
        rows.append([f"{label}: range %"] + _stat_cells(sm[g]["range_pct"]) + [_f(sm[g]["simon"]["range_pct"]["mean_abs"]),
                                                                              _f(sm[g]["edsmac4"]["range_pct"]["mean_abs"])])
        rows.append([f"{label}: heading °"] + _stat_cells(sm[g]["heading_deg"]) + [_f(sm[g]["simon"]["heading_deg"]["mean_abs"]),
                                                                                   _f(sm[g]["edsmac4"]["heading_deg"]["mean_abs"])])
    return _table(["summary (free rests)", "mean", "SD", "mean |e|", "max |e| (n)", "SIMON mean |e|", "EDSMAC4 mean |e|"], rows)


_TRAJ_HEAD = ["vehicle", "L_act m", "Δxy m", "range %", "heading °", "SIMON range %", "SIMON heading °",
              "EDSMAC4 range %", "EDSMAC4 heading °"]


def _drag_pair(v: dict[str, Any]) -> str:
    """Fitted post-impact rolling resistance of both vehicles, ``v1 / v2``."""
    return f"{_f(v.get('vehicles[0].rolling_resistance'), 3)} / {_f(v.get('vehicles[1].rolling_resistance'), 3)}"


def _steer_pair(v: dict[str, Any]) -> str:
    """Fitted post-impact steer of both vehicles, degrees, ``v1 / v2``."""
    return " / ".join(_f(math.degrees(v.get(f"vehicles[{i}].inputs.steer.value[0]", math.nan)), 1, True) for i in (0, 1))


def _param_label(path: str) -> str:
    """``vehicles[1].inputs.brake[2].value[0]`` → ``vehicles[1] brake[2]`` (short, unambiguous)."""
    return (path.replace("impacts[0].", "").replace(".inputs.steer.value[0]", " steer").replace(".inputs.", " ")
            .replace(".value[0]", "").replace(".rolling_resistance", " rolling resistance"))


def _fitted_section(fit: dict[str, Any], title: str, intro: str, locks: bool = False) -> str:
    out = [title]
    if fit.get("pending"):
        out.append(f"Pending: {fit['pending']}.\n")
        return "\n".join(out)
    out.append(intro)
    out.append(_table(_TRAJ_HEAD, _traj_rows(fit)))
    out.append(_traj_summary(fit))
    rows = []
    for n, f in sorted(fit["fits"].items(), key=lambda kv: int(kv[0])):
        v = f["values"]
        row = [str(n), _f(100 * (f["delta_T"] or math.nan)), _f(v.get("impacts[0].restitution"), 3), _f(v.get("impacts[0].friction"), 2),
               _drag_pair(v),
               _steer_pair(v)]
        if locks:
            names = ("FL", "FR", "RL", "RR")
            row.append(" / ".join(", ".join(f"{names[j]} {_f(v.get(f'vehicles[{i}].inputs.brake[{j}].value[0]'), 2)}" for j in wheels)
                                  for i, wheels in enumerate(f.get("damage_wheels") or [[], []])))
        row.append(", ".join(_param_label(p) for p in f["at_bound"]) or "–")
        rows.append(row)
    head = ["test", "δ_T %", "ε", "μ", "rolling resistance v1 / v2", "steer v1 / v2 °"]
    out.append(_table(head + (["brake factor v1 / v2"] if locks else []) + ["at a bound"], rows))
    return "\n".join(out)


def _table3(t: dict[str, Any]) -> str:
    out = ["## Table 3 — impact to rest, RICSAC 2, 3, 6, 10\n",
           "Day's definitions (SAE 2004-01-1207): range error = |rest_sim − rest_measured| / L_act, L_act = distance "
           "from the impact position to the measured rest; heading error = simulated − measured rest heading in Day's "
           "frame. SIMON and EDSMAC4 from Day's Table 8 (its signs as printed; Day used estimated wheel lock-ups). "
           "RICSAC 10's Torino hit a transformer box: compared where the simulated path passes closest to the "
           "measured point at the box, not counted in the rest statistics (†).\n"]
    rule = t["trajectory_rule"]
    out.append(f"### 3a — forward, one rule\n\nMeasured impact speeds and states; the rule of the settings section; common "
               f"post-impact rolling resistance {_f(rule['post_impact_rolling_resistance'], 2)} ({rule['drag_note']}). "
               f"With free rolling instead (the database value) the mean range error is "
               f"{_f(rule['free_rolling_summary']['all']['range_pct']['mean_abs'])} %.\n")
    out.append(_table(_TRAJ_HEAD, _traj_rows(rule)))
    out.append(_traj_summary(rule))
    out.append(_fitted_section(
        t["trajectory_fitted"], "### 3a — forward, post-impact conditions fitted to the rest poses (reported as fitted)\n",
        "Measured impact speeds; ε, μ, impulse-point offset, and each vehicle's post-impact steer and rolling "
        "resistance fitted by the reconstruction optimizer. δ_T = the optimizer's trajectory error.\n"))
    out.append(_fitted_section(
        t.get("trajectory_fitted_locks") or {"pending": "not in this report"},
        "### 3a — fitted as above, with the lock-up of the wheels at the damage free too (Day's procedure)\n",
        "As 3a fitted, and the brake factor (0 rolling … 1 locked) of each wheel the damage can jam is free: both "
        "wheels of a damaged front or rear, or the wheel of a damaged side nearest the damage centre "
        "(`scenario.damage_wheels`). Day fitted SIMON's and EDSMAC4's wheel lock-ups to the test data in the same way, "
        "so this is the like-for-like comparison with their columns. Not used in 3b: with the speeds free as well the "
        "extra freedom lets the fit reach the rests at speeds further from the measured ones.\n", locks=True))
    blind = t["blind"]
    out.append("### 3b — blind: impact speeds reconstructed from the rest poses\n")
    if blind.get("pending"):
        out.append(f"Pending: {blind['pending']}.\n")
    else:
        a = blind["study_a"]
        out.append("Impact speeds of the moving vehicles free, with everything 3a (fitted) frees; evidence: impact area "
                   "and pre-impact headings (fixed), rest poses. Virtual CRASH (study A, Scurlock Table 3) and study A's "
                   "COLM windows (Table 1) beside, where the test is one of RICSAC 1, 2, 6, 7.\n")
        rows = []
        for r in blind["rows"]:
            sa = r.get("study_a") or {}
            w = r.get("within_tolerance_range")
            # the speed of a car whose rest is not free still counts; only its rest term differs
            label = _vehicle_label({**r, "valid_rest": True}) + ("" if r.get("valid_rest", True) else " (path to the box)")
            rows.append([label, _f(r["measured"], 2), _f(r["estimated"], 2), _f(r["error_pct"], 1, True),
                         f"{_f(w[0], 1)}–{_f(w[1], 1)}" if w else "–",
                         _f(r.get("range_pct")), _f(r.get("heading_deg"), 1, True), _f(100 * (r["delta_T"] or math.nan)),
                         _f(sa.get("vc_speed_pct"), 1, True), _f(sa.get("colm_pct"), 1, True)])
        out.append("*Within tolerance*: the range of the speed over the evaluated samples whose every evidence item "
                   "(rest 0.5 m, 5°) is within tolerance — a lower bound on the set of speeds the evidence cannot tell "
                   "apart, not a confidence interval.\n")
        out.append(_table(["vehicle", "measured m/s", "estimated m/s", "error %", "within tolerance m/s", "range %", "heading °", "δ_T %",
                           "Virtual CRASH %", "VC COLM %"], rows))
        sm = blind["summary"]
        rows = [["this engine, speed error %"] + _stat_cells(sm["error_pct"]),
                [f"Virtual CRASH, RICSAC {', '.join(str(n) for n in a['tests'])} (study A)"] + _stat_cells(a["vc_speed_pct"]),
                ["study A COLM windows (centre)"] + _stat_cells(a["colm_pct"])]
        if sm.get("shared_tests"):
            shared = ", ".join(str(n) for n in sm["shared_tests"])
            rows += [[f"like for like, RICSAC {shared}: this engine"] + _stat_cells(sm["shared_error_pct"]),
                     [f"like for like, RICSAC {shared}: Virtual CRASH"] + _stat_cells(sm["shared_vc_pct"])]
        out.append(_table(["summary", "mean", "SD", "mean |e|", "max |e| (n)"], rows))
        rows = []
        for n, f in sorted(blind["fits"].items(), key=lambda kv: int(kv[0])):
            v = f["values"]
            rows.append([str(n), _f(f.get("drag_prior_mean"), 3), _f(v.get("impacts[0].restitution"), 3), _f(v.get("impacts[0].friction"), 2),
                         _drag_pair(v),
                         _starts_cell(f), ", ".join(_param_label(p) for p in f["at_bound"]) or "–", str(f["simulations"])])
        out.append(_table(["test", "rolling-resistance prior", "ε", "μ", "rolling resistance v1 / v2",
                           "J ×10⁴ of each start (kept in bold)", "at a bound", "simulations"], rows))
    out.append(_table3c(t))
    out.append(_table3d(t))
    out.append(_table3e(t))
    out.append(_table3f(t))
    out.append(_table3g(t))
    return "\n".join(out)


def _table3g(t: dict[str, Any]) -> str:
    nd = t.get("needle") or {}
    if not nd or nd.get("pending"):
        return ""
    out = ["### 3g — the needle: how wide is each twin's exact fit?\n",
           f"Around the exact parameters of each 3f twin (speeds as measured): the median δ_T of {nd['samples']} seeded "
           "uniform samples in a box of ± the given share of every free parameter's search range, and in brackets the "
           f"share of those samples with δ_T below {_f(100 * nd['threshold'], 0)} %; then the parameter that alone, moved "
           f"by ± {_f(100 * nd['oat_fraction'], 0)} % of its range, raises δ_T the most. Beside: the δ_T the 3f search "
           "reached at k = 1.\n"]
    tests = nd["tests"]
    fracs = [b["fraction"] for b in tests[0]["boxes"]] if tests else []
    rows = []
    for r in tests:
        top = r["one_at_a_time"][0] if r["one_at_a_time"] else None
        rows.append([str(r["test"])] + [f"{_f(100 * b['median_delta_T'], 1)} ({_f(100 * b['share_below_threshold'], 0)} %)"
                                        for b in r["boxes"]]
                    + [f"{_param_label(top['path'])}: {_f(100 * top['max_delta_T'], 1)}" if top else "–",
                       _f(100 * r["search_delta_T_at_one"], 1) if r.get("search_delta_T_at_one") is not None else "–"])
    out.append(_table(["test"] + [f"± {_f(100 * x, 1)} %" for x in fracs]
                      + [f"largest alone (± {_f(100 * nd['oat_fraction'], 0)} %), δ_T %", "3f search δ_T at k = 1 %"], rows))
    if tests:
        worst = max(tests, key=lambda r: r["boxes"][0]["median_delta_T"])
        best = min(tests, key=lambda r: r["boxes"][0]["median_delta_T"])
        out.append(f"Within ± {_f(100 * fracs[0], 1)} % of every range the median δ_T is {_f(100 * worst['boxes'][0]['median_delta_T'], 1)} % "
                   f"on RICSAC {worst['test']} against {_f(100 * best['boxes'][0]['median_delta_T'], 1)} % on RICSAC {best['test']}: "
                   f"where it is several percent, the exact fit is a needle narrower than {_f(100 * fracs[0], 1)} % of the "
                   "search range in every parameter at once, and a search of a few thousand simulations over the whole box "
                   "does not find it (the 3f miss, measured).\n")
    return "\n".join(out)


def _starts_cell(fit: dict[str, Any]) -> str:
    """The objective of each start of a blind fit, the kept one in bold."""
    js = fit.get("start_objectives") or []
    return ", ".join(f"**{1e4 * j:.2f}**" if k == fit.get("start_kept") else f"{1e4 * j:.2f}"
                     for k, j in enumerate(js)) or "–"


def _profile_cells(r: dict[str, Any]) -> list[str]:
    """Test label and δ_T % at each speed factor of a 3c or 3f row, the smallest in bold."""
    cells = [str(r["test"]) + ("" if r["in_statistics"] else " †")]
    for p in r["points"]:
        c = _f(100 * p["delta_T"], 1)
        cells.append(f"**{c}**" if p["k"] == r["k_best"] else c)
    return cells


def _table3c(t: dict[str, Any]) -> str:
    prof = t.get("speed_profile") or {"pending": "not in this report"}
    out = ["### 3c — how well the rest poses fix the impact speeds (speed profile)\n"]
    if prof.get("pending"):
        out.append(f"Pending: {prof['pending']}.\n")
        return "\n".join(out)
    out.append("The impact speeds held at k × the measured speeds (measured ratio kept) and everything else 3a (fitted) "
               "frees fitted to the rest poses by the same optimizer (search effort in the settings, `LimitSettings`): "
               "δ_T % at each k, the smallest in bold. A blind fit that only minimises the rest-pose misfit ends near "
               "k_best, so (k_best − 1) is the speed error the model and this evidence leave even to a perfect search; "
               "*as good as measured*: the k whose fit is at least as good as the fit at the measured speeds.\n")
    head = ["test"] + [f"k = {_f(k, 1)}" for k in prof["factors"]] + ["k_best", "implied error %", "as good as measured"]
    rows = []
    for r in prof["tests"]:
        lo, hi = r["k_as_good"]
        rows.append(_profile_cells(r) + [_f(r["k_best"], 1), _f(r["implied_error_pct"], 0, True), f"{_f(lo, 1)}–{_f(hi, 1)}"])
    out.append(_table(head, rows))
    out.append(f"Implied speed error over the tests in the statistics: mean |error| {_f(prof['implied_mean_abs_pct'])} %, "
               f"max {_f(prof['implied_max_abs_pct'])} % (grid step {_f(prof['factors'][1] - prof['factors'][0], 1)}).\n")
    return "\n".join(out)


def _alike_cell(r: dict[str, Any], factors: list[float]) -> tuple[str, str]:
    """(k range, undetermined %) of a 3f row; '≥' where the range reaches an end of the grid."""
    if not r["k_alike"]:
        return "–", "0"
    lo, hi = r["k_alike"]
    edge = lo <= min(factors) + 1e-9 or hi >= max(factors) - 1e-9
    return f"{_f(lo, 1)}–{_f(hi, 1)}", ("≥ " if edge else "") + _f(r["undetermined_pct"], 0)


def _table3f(t: dict[str, Any]) -> str:
    tw = t.get("twin_profile") or {"pending": "not in this report"}
    out = ["### 3f — the speed profile on a synthetic twin: evidence or search?\n"]
    if tw.get("pending"):
        out.append(f"Pending: {tw['pending']}.\n")
        return "\n".join(out)
    out.append("Each test's 3a (fitted) parameters, at the measured speeds, are simulated, and the simulated rest poses "
               "(RICSAC 10's Torino: the pose where its path passes closest to the box) replace the measured ones: the "
               "test as it would be if the model were exact. Then the profile of 3c, same search, on this twin. The twin "
               "has an exact fit at k = 1 (δ_T = 0), so a twin δ_T at k = 1 well above zero is the *search* failing. "
               "*Alike*: the k whose twin fit is no worse than the model's misfit on the real test at the measured speeds "
               "(3c, k = 1): evidence of that quality cannot tell those speeds apart even with an exact model "
               "(*identifiability*); *undetermined*: the largest |k − 1| among them, ≥ where the range reaches the end "
               "of the grid.\n")
    head = (["test"] + [f"k = {_f(k, 1)}" for k in tw["factors"]]
            + ["twin k_best", "real δ_T at k = 1", "alike", "undetermined %"])
    rows = []
    for r in tw["tests"]:
        alike, und = _alike_cell(r, tw["factors"])
        rows.append(_profile_cells(r) + [_f(r["k_best"], 1), _f(100 * r["real_delta_T_at_one"], 1), alike, und])
    out.append(_table(head, rows))
    out.append(_twin_sentence(t) + "\n")
    return "\n".join(out)


def _twin_sentence(t: dict[str, Any]) -> str:
    """What Table 3f says, from its numbers: identifiability per test, and where the search
    misses the twin's exact fit."""
    tw = t.get("twin_profile") or {}
    if not tw or tw.get("pending"):
        return "Table 3f (pending in this report) separates the evidence from the search."
    parts = []
    for r in tw["tests"]:
        alike, und = _alike_cell(r, tw["factors"])
        parts.append(f"RICSAC {r['test']} {alike} ({und} %)")
    text = ("At the model's misfit on the real tests, the rest poses cannot tell apart the speed factors "
            + ", ".join(parts) + f" even for an exact model (undetermined: mean {_f(tw['undetermined_mean_pct'])} %, max {_f(tw['undetermined_max_pct'])} % "
            "over the tests in the statistics, a lower bound where the range reaches the end of the grid).")
    missed = [r for r in tw["tests"] if r["search_missed"]]
    if missed:
        text += (" The search misses the twin's exact fit at k = 1 on " + ", ".join(
            f"RICSAC {r['test']} (δ_T {_f(100 * r['delta_T_at_one'], 1)} % at k = 1 against {_f(100 * min(p['delta_T'] for p in r['points']), 1)} % "
            f"at k = {_f(r['k_best'], 1)})" for r in missed)
            + ": it reports a better fit at a wrong speed than at the true one, so there the objective is too rough for "
            "the search, and the real test's profile (3c) and blind fit (3b) are limited by the search as well as by the "
            "evidence.")
    else:
        text += (" On every test the search's fit at k = 1 is within the margin of the best (settings, "
                 "`twin_search_margin`): the search is not what limits the profile.")
    return text


def _table3d(t: dict[str, Any]) -> str:
    ro = t.get("runout")
    out = ["### 3d — run-out from the measured separation states (RICSAC 3, 6, 10)\n"]
    if not ro:
        out.append("Pending: not in this report.\n")
        return "\n".join(out)
    out.append("Each vehicle starts at its impact pose with its measured separation velocity and yaw rate (Vossou 2018), "
               "without the impulse and without secondary contact: the impulse model is out of the comparison. "
               f"*Rule*: the 3a rule's common rolling resistance {_f(ro['rule_drag'], 2)}, no steer. *Fitted*: rolling "
               "resistance and steer of each vehicle fitted to the rest poses (3b bounds). *θ_min*: the least turn before "
               "a rigid car spinning at the measured yaw rate stops on Coulomb friction (road μ, App. D yaw inertia, "
               "static axle loads; an estimate, `limits.py`); *measured turn*: impact to rest heading, the smallest "
               "turn, positive in the sense of the separation yaw rate. A measured turn near or below θ_min leaves the "
               "tires no friction for the translation.\n")
    fitted = {(r["test"], r["vehicle"]): r for r in ro["fit_rows"]}
    rows = []
    for r in ro["rule_rows"]:
        f = fitted.get((r["test"], r["vehicle"]), {})
        where = "" if r.get("valid_rest", True) else " (at the box)"
        rows.append([_vehicle_label(r) + where, _f(r["separation_yaw_rate"], 2, True), _f(r["measured_turn_deg"], 0, True),
                     _f(r["coulomb_min_turn_deg"], 0), _f(r.get("range_pct")), _f(r.get("heading_deg"), 1, True),
                     _f(f.get("range_pct")), _f(f.get("heading_deg"), 1, True)])
    out.append(_table(["vehicle", "yaw rate rad/s", "measured turn °", "θ_min °", "rule range %", "rule heading °",
                       "fitted range %", "fitted heading °"], rows))
    if ro["fits"]:
        rows = []
        for n, f in sorted(ro["fits"].items(), key=lambda kv: int(kv[0])):
            v = f["values"]
            rows.append([str(n), _f(100 * f["delta_T"]),
                         _drag_pair(v),
                         _steer_pair(v),
                         ", ".join(_param_label(p) for p in f["at_bound"]) or "–"])
        out.append(_table(["test", "fitted δ_T %", "rolling resistance v1 / v2", "steer v1 / v2 °", "at a bound"], rows))
    return "\n".join(out)


def _table3e(t: dict[str, Any]) -> str:
    tab = t.get("blind_energy") or {"pending": "not in this report"}
    out = ["### 3e — blind as 3b, with the crush energy as evidence too\n"]
    if tab.get("pending"):
        out.append(f"Pending: {tab['pending']}.\n")
        return "\n".join(out)
    out.append("As 3b, and the energy the first impulse dissipates is compared with the CRASH3 crush energy of both "
               "vehicles (Table 1's *crush* column), the energy estimate a reconstructionist has from the damage "
               "profiles. Its tolerance is measured on the *other* tests (leave one out): the RMS relative error of "
               "their crush energies against their measured energy loss (Table 1, tests in the statistics), times "
               "this test's crush energy. One tolerance weighs as much as a rest position missed by its tolerance "
               "(the objective's rule). The 3b fit is a candidate too: the fit is whichever of 3e's own search and "
               "the 3b fit has the lower objective (second table).\n")
    blind = {(r["test"], r["vehicle"]): r for r in (t.get("blind") or {}).get("rows", [])}
    rows = []
    for r in tab["rows"]:
        b = blind.get((r["test"], r["vehicle"]), {})
        label = _vehicle_label({**r, "valid_rest": True}) + ("" if r.get("valid_rest", True) else " (path to the box)")
        rows.append([label, _f(r["measured"], 2), _f(r["estimated"], 2), _f(r["error_pct"], 1, True), _f(b.get("error_pct"), 1, True),
                     f"{_f(r['crush_energy'] / 1e3)} ± {_f(r['crush_energy_tolerance'] / 1e3)}",
                     _f((r.get("impact_energy") or math.nan) / 1e3), _f(r.get("range_pct")), _f(r.get("heading_deg"), 1, True),
                     _f(100 * (r["delta_T"] or math.nan))])
    out.append(_table(["vehicle", "measured m/s", "estimated m/s", "error %", "3b error %", "crush energy kJ", "fit's impulse energy kJ",
                       "range %", "heading °", "δ_T %"], rows))
    rows = [["with crush energy, speed error %"] + _stat_cells(tab["summary"]["error_pct"])]
    blind_sum = ((t.get("blind") or {}).get("summary") or {}).get("error_pct")
    if blind_sum:
        rows.append(["3b (rest poses only), speed error %"] + _stat_cells(blind_sum))
    out.append(_table(["summary", "mean", "SD", "mean |e|", "max |e| (n)"], rows))
    rows = []
    for n, f in sorted(tab["fits"].items(), key=lambda kv: int(kv[0])):
        ce = f["crush_energy"]
        rows.append([str(n), f"{_f(100 * ce['tolerance_rel'], 0)} % ({ce['calibration_tests']} tests)",
                     _f(1e4 * f["search_objective"], 2), _f(1e4 * f.get("objective_at_3b", math.nan), 2), f["chosen"],
                     ", ".join(_param_label(p) for p in f["at_bound"]) or "–", str(f["simulations"])])
    out.append("Per test: the tolerance's calibration; the objective J (× 10⁴, with the energy term) of 3e's own "
               "search and of the 3b fit, the lower of which is the 3e fit above. Close values mean the evidence does "
               "not tell the two speed sets apart.\n")
    out.append(_table(["test", "tolerance (leave one out)", "J of the 3e search ×10⁴", "J at the 3b fit ×10⁴", "fit",
                       "at a bound of the search", "simulations"], rows))
    return "\n".join(out)


def _energy_sentence(t: dict[str, Any]) -> str:
    c = (t.get("consistency") or {}).get("rows", [])
    diffs = [r["crush_energy_diff_pct"] for r in c if r["in_statistics"] and r.get("crush_energy_diff_pct") is not None]
    tab = t.get("blind_energy") or {}
    if not diffs:
        return ""
    text = (f" An energy estimate from the damage does not settle it either: the CRASH3 crush energies with the App. D "
            f"stiffness coefficients miss the measured energy loss by {_f(min(diffs), 0, True)} to {_f(max(diffs), 0, True)} % "
            "(Table 1)")
    if tab and not tab.get("pending"):
        s = tab["summary"]["error_pct"]
        text += (f", and as evidence in the blind fit (Table 3e) they give mean |error| {_f(s['mean_abs'])} %, max "
                 f"{_f(s['max_abs'])} %")
    return text + "."


#: The RICSAC series: staged tests 1 to 12 (Calspan for NHTSA, 1978).
RICSAC_TESTS = tuple(range(1, 13))
#: Why a test has no velocity data (the reference data's README and test 2's data file).
_ABSENT_WHY = (((4, 9, 11), "tests 4, 9 and 11 are not in the transcribed source copy"),
               ((2,), "test 2's accelerometers failed"))


def _absent_sentence(c: dict[str, Any]) -> str:
    """Which RICSAC tests Table 4 cannot show: those without a data file (no available
    source gives their data)."""
    present = {r["test"] for r in c["rows"]}
    absent = [n for n in RICSAC_TESTS if n not in present]
    if not absent:
        return ""
    why = [text for tests, text in _ABSENT_WHY if any(n in absent for n in tests)]
    text = (f" RICSAC {', '.join(str(n) for n in absent)} have no row: no available source gives their velocities"
            + (f" ({'; '.join(why)})" if why else "") + ".")
    if 11 in absent and 12 in present:
        text += " Of the two nearly collinear tests only RICSAC 12 is here, with its intervals."
    return text


def _table4(t: dict[str, Any]) -> str:
    c = t["speeds"]
    out = ["## Table 4 — impact speeds from the separation velocities, blind\n",
           "From the measured separation velocities and yaw rates and the pre-impact headings only: the engine's impulse "
           "step (plane rule of Table 2, tires until separation) fitted by least squares (speeds, ε, μ, and the impulse "
           "point near Table 2's rule point, bounds in the rules above, so that the yaw rates place the impulse line); "
           "plain COLM (linear momentum) on the same separation velocities beside. A car standing still at impact is "
           "known to stand. Intervals: the engine's from the posterior (Table 7, 90 %); COLM's 95 %, first order (settings). Approach = angle between the two headings; near 0° "
           "or 180° the momentum balance is ill-conditioned." + _absent_sentence(c) + "\n"]
    post = {(r["test"], r["vehicle"]): r for r in (t.get("posterior") or {}).get("rows", []) if r["level"] == "impulse"}
    rows = []
    for r in c["rows"]:
        iv = (post.get((r["test"], r["vehicle"])) or {}).get("interval_90")
        rows.append([_vehicle_label(r), _f(r["approach_angle_deg"], 0), _f(r["measured"], 2), _f(r["engine"], 2),
                     f"[{_f(iv[0], 1)}, {_f(iv[1], 1)}]" if iv else "–", _f(r["engine_error_pct"], 1, True),
                     _f(r["colm"], 2), f"[{_f(r['colm_interval'][0], 1)}, {_f(r['colm_interval'][1], 1)}]", _f(r["colm_error_pct"], 1, True),
                     f"{_f(r['fitted_restitution'], 2)} / {_f(r['fitted_friction'], 2)}",
                     f"{_f(r['fitted_point_offset'][0], 2)}, {_f(r['fitted_point_offset'][1], 2)}", _f(r["fit_rms_normalised"], 2)])
    out.append(_table(["vehicle", "approach °", "measured m/s", "engine m/s", "90 % (Table 7)", "error %", "COLM m/s", "95 %",
                       "error %",
                       "fitted ε / μ", "point offset m", "rms residual (σ)"], rows))
    out.append(_table(["summary", "mean", "SD", "mean |e|", "max |e| (n)"], [
        ["engine, tests in statistics, %"] + _stat_cells(c["summary"]["engine_error_pct"]),
        ["COLM, tests in statistics, %"] + _stat_cells(c["summary"]["colm_error_pct"]),
        ["engine, all rows, %"] + _stat_cells(c["summary_all"]["engine_error_pct"]),
        ["COLM, all rows, %"] + _stat_cells(c["summary_all"]["colm_error_pct"]),
    ]))
    return "\n".join(out)


def _table5(t: dict[str, Any]) -> str:
    c = t["study_b"]
    out = ["## Table 5 — the work of study B, Table 1 (RICSAC 1, 3, 8, 12)\n",
           "Bogdanović et al.'s collision velocities (test column), restitution Kr and friction → the engine's "
           "post-collision speed (at separation) and |Δv| (of the impulse), km/h, beside the test values and Virtual "
           "CRASH's (as printed in their Table 1).\n"]
    rows = []
    for r in c["rows"]:
        k = MPS_TO_KMH
        rows.append([_vehicle_label(r), _f(r["collision_velocity"] * k), f"{_f(r['restitution'], 2)} / {_f(r['friction'], 2)}",
                     _f(r["post_test"] * k), _f(r["post_engine"] * k), _f(r["post_vc"] * k),
                     _f(r["dv_test"] * k), _f(r["dv_engine"] * k), _f(r["dv_vc"] * k)])
    out.append(_table(["vehicle", "collision km/h", "Kr / μ", "post test", "post engine", "post VC", "Δv test", "Δv engine", "Δv VC"], rows))
    s = c["summary"]
    out.append(_table(["summary (all rows), error vs test %", "mean", "SD", "mean |e|", "max |e| (n)"], [
        ["post-collision speed, engine"] + _stat_cells(s["post_engine_error_pct"]),
        ["post-collision speed, Virtual CRASH"] + _stat_cells(s["post_vc_error_pct"]),
        ["Δv, engine"] + _stat_cells(s["dv_engine_error_pct"]),
        ["Δv, Virtual CRASH"] + _stat_cells(s["dv_vc_error_pct"]),
    ]))
    return "\n".join(out)


def _table6(t: dict[str, Any]) -> str:
    c = t.get("stiffness")
    if not c:
        return ""
    out = ["## Table 6 — the crush stiffness impact model, blind\n",
           "Table 2's impact step with the engine's second impact model (`model: stiffness`, docs/methods.md §1.5) "
           "instead of the instantaneous impulse: each struck face with the CRASH3 A, B of its data file (App. D "
           "category values), over the narrower of the two damage widths L, centred at the crush-centroid point on the "
           f"rule's contact plane, {c['stations']} stations, ε and μ of the forward rule (3a); nothing fitted. |Δv| of the "
           "CG from impact to separation (engine: at the separation delay of Table 2), measured against the data file's "
           "pre-impact and separation velocities, with the impulse model's |Δv| under the same rule beside; the model's "
           "residual crush (C1–C6 across the contact width) against the measured profile (mean and largest depth); the "
           "energy the model's face absorbed against the CRASH3 energy of the measured profile with the same A, B.\n"]
    rows = []
    for r in c["rows"]:
        rows.append([_vehicle_label(r), _f(r["width"], 2), _f(r["duration"] * 1000.0, 0), _f(r["peak_force"] / 1000.0, 0),
                     _f(r["delta_v_measured"], 2), _f(r["delta_v_stiffness"], 2), _f(r["delta_v_error_pct"], 1, True),
                     _f(r["delta_v_impulse"], 2), _f(r["delta_v_impulse_error_pct"], 1, True),
                     f"{_f(r['crush_mean_measured'] * 100.0, 0)} / {_f(r['crush_mean_model'] * 100.0, 0)}",
                     f"{_f(r['crush_max_measured'] * 100.0, 0)} / {_f(r['crush_max_model'] * 100.0, 0)}",
                     ", ".join(_f(x * 100.0, 0) for x in r["crush_model"]),
                     f"{_f(r['energy_crash3'] / 1000.0 if r['energy_crash3'] is not None else None, 1)} / "
                     f"{_f(r['energy_model'] / 1000.0, 1)}"])
    out.append(_table(["vehicle", "width m", "contact ms", "peak kN", "|Δv| meas m/s", "stiffness", "err %", "impulse",
                       "err %", "mean crush meas / model cm", "max crush meas / model cm", "model C1–C6 cm",
                       "crush energy CRASH3 / model kJ"], rows))
    s6 = c["summary"]
    out.append(_table(["summary (tests in statistics), error vs measured %", "mean", "SD", "mean |e|", "max |e| (n)"], [
        ["|Δv|, stiffness model"] + _stat_cells(s6["delta_v_pct"]),
        ["|Δv|, impulse model (same rule)"] + _stat_cells(s6["delta_v_impulse_pct"]),
        ["mean residual crush"] + _stat_cells(s6["crush_mean_pct"]),
        ["largest residual crush"] + _stat_cells(s6["crush_max_pct"]),
        ["crush energy vs CRASH3 of the measured profile"] + _stat_cells(s6["energy_pct"]),
    ]))
    pairs = {}
    for r in c["rows"]:
        pairs.setdefault(r["test"], {})[r["vehicle"]] = r
    uneven = max((p for p in pairs.values() if len(p) == 2),
                 key=lambda p: max(p["v1"]["crush_max_measured"], p["v2"]["crush_max_measured"])
                 / max(min(p["v1"]["crush_max_measured"], p["v2"]["crush_max_measured"]), 1e-3))
    u1, u2 = uneven["v1"], uneven["v2"]
    out.append("The crush splits between the faces by their stiffness alone (equal pressure on both), so with category "
               "A, B the two faces crush alike; the measured profiles are far more uneven (RICSAC "
               f"{u1['test']}: largest depth {_f(u1['crush_max_measured'] * 100.0, 0)} cm against "
               f"{_f(u2['crush_max_measured'] * 100.0, 0)} cm; model {_f(u1['crush_max_model'] * 100.0, 0)} and "
               f"{_f(u2['crush_max_model'] * 100.0, 0)} cm). The residual profile is nearly flat because "
               "the bodies' positions are held through the contact. Δv depends on the faces only through the contact "
               "duration and the friction at the stations, so it is close to the impulse model's.\n")
    return "\n".join(out)


def _interval_cell(iv: list[float] | None) -> str:
    return "–" if not iv else f"[{_f(iv[0], 2)}, {_f(iv[1], 2)}]"


def _twin_coverage_sentence(summ: dict[str, Any]) -> str:
    """What the twins say about the calibration of each level, from their numbers."""
    parts = []
    for level in ("trajectory", "impulse"):
        s = summ.get(level) or {}
        if not s.get("vehicles"):
            continue
        n, k = s["vehicles"], s["covered_90"]
        # below 90 % by more than the binomial spread of n twins (two standard deviations)
        low = k / n < 0.9 - 2.0 * math.sqrt(0.9 * 0.1 / n)
        parts.append(f"at the {level} level the twins' 90 % intervals cover {k} of {n}"
                     + (": fewer than a calibrated posterior would (more than two binomial standard deviations below 90 %), "
                        "although the model is exact there, so the sampler or the priors, not only the model, limit this "
                        "level's intervals" if low else ", as a calibrated posterior would"))
    return ("On the synthetic twins " + "; ".join(parts) + ".") if parts else ""


def _table7(t: dict[str, Any]) -> str:
    c = t.get("posterior")
    if not c:
        return ""
    out = ["## Table 7 — blind reconstruction as a posterior\n",
           "The posterior of each impact speed instead of one best fit (`crashrecon/validation/posterior.py`): sequential "
           "Monte Carlo over the unknowns, priors the same for every test (below), likelihood scaled by the model's own "
           "error measured leave one out. **Trajectory level** (RICSAC 2, 3, 6, 10): speeds, ε, μ, impulse point, "
           "post-impact rolling resistance and steer of each vehicle and the road friction unknown; evidence the rest "
           "poses; misfit σ from Table 3a (fitted, speeds as measured) on the *other* tests. **trajectory+energy**: the same "
           "with the energy the first impulse dissipates compared with the CRASH3 crush energy of both vehicles, σ its "
           "leave-one-out tolerance (as 3e). **Impulse level** (every "
           "test with separation velocities): speeds, ε, μ, impulse point and both pre-impact headings unknown; "
           "evidence the separation velocities and yaw rates; σ = Table 4's data σ × the Birge ratio √(χ²/dof) of "
           "the fits at the measured speeds on the other tests in the statistics. Intervals are central credible "
           "intervals; 'in 90 %' = the measured speed lies inside. Point = the error of Table 3b (trajectory), 3e "
           "(trajectory+energy) or Table 4 (impulse) on the same vehicle. Figure: `ricsac_posterior.png`.\n"]
    if c.get("trajectory_pending"):
        out.append(f"*{c['trajectory_pending']}.*\n")
    rows = []
    for r in c["rows"]:
        rows.append([_vehicle_label(r), r["level"], _f(r["measured"], 2), _f(r["median"], 2),
                     _interval_cell(r["interval_50"]), _interval_cell(r["interval_90"]), "yes" if r["inside_90"] else "**no**",
                     _f(r["half_width_90_pct"], 1), _f(r["median_error_pct"], 1, True), _f(r.get("point_error_pct"), 1, True)])
    out.append(_table(["vehicle", "level", "measured m/s", "median m/s", "50 %", "90 %", "in 90 %", "90 % half-width %",
                       "median error %", "point error %"], rows))
    srows = []
    for level in ("trajectory", "trajectory+energy", "impulse"):
        s = c["summary"].get(level) or {}
        if not s.get("vehicles"):
            continue
        srows.append([level, f"{s['covered_90']} of {s['vehicles']} ({_f(s['coverage_90_pct'], 0)} %)",
                      f"{s['covered_50']} of {s['vehicles']} ({_f(s['coverage_50_pct'], 0)} %)",
                      _f(s["half_width_90_pct"]["mean"], 1), _f(s["median_error_pct"]["mean_abs"], 1),
                      _f(s["median_error_pct"]["max_abs"], 1), _f((s.get("point_error_pct") or {}).get("mean_abs"), 1)])
    out.append(_table(["level (tests in statistics)", "in 90 %", "in 50 %", "mean 90 % half-width %",
                       "median mean |e| %", "median max |e| %", "point estimate mean |e| %"], srows))
    sh = (c["summary"].get("trajectory_shared") or {}).get("median_error_pct") or {}
    if sh.get("n"):
        out.append(f"Like for like with Virtual CRASH (RICSAC 2 and 6, study A: 5.8 % mean |error|): posterior-median mean "
                   f"|error| {_f(sh['mean_abs'], 1)} % over {sh['n']} vehicles.\n")
    tw = c.get("twins") or {}
    trows = []
    for level in ("trajectory", "impulse", "all"):
        s = (tw.get("summary") or {}).get(level) or {}
        if s.get("vehicles"):
            trows.append([level, f"{s['covered_90']} of {s['vehicles']} ({_f(s['coverage_90_pct'], 0)} %)",
                          f"{s['covered_50']} of {s['vehicles']} ({_f(s['coverage_50_pct'], 0)} %)",
                          _f(s["half_width_90_pct"]["mean"], 1), _f(s["median_error_pct"]["mean_abs"], 1)])
    if trows:
        out.append("Coverage on synthetic twins (in the style of Davis, SAE 2014-01-0467, whose 90 % intervals caught about "
                   "90 % of measured speeds), the same settings: each twin's evidence is the model's own at the measured "
                   "speeds (trajectory: the simulation at Table 3a's fitted values; impulse: the engine's separation state "
                   "with ε, μ and the point fitted at the measured speeds) plus noise drawn from the likelihood. Where the "
                   "real tests are covered less often than their twins, the model's error is larger than the likelihood "
                   "allows for.\n")
        out.append(_table(["twins", "in 90 %", "in 50 %", "mean 90 % half-width %", "median mean |e| %"], trows))
        out.append(_twin_coverage_sentence(tw.get("summary") or {}) + "\n")
    disc = []

    def sampler(item: dict[str, Any]) -> list[str]:
        return [str(item["sampler"]["simulations"]), str(item["sampler"]["stages"]), _f(item["sampler"]["seconds"], 0)]

    for level, key in (("trajectory", "trajectory"), ("trajectory+energy", "trajectory_energy")):
        for item in c.get(key) or []:
            d, e = item["discrepancy"], item.get("crush_energy")
            scale = f"σ_xy {_f(d['sigma_xy_m'], 2)} m, σ_ψ {_f(d['sigma_heading_deg'], 1)}°"
            scale += (f"; crush energy {_f(e['energy'] / 1000.0, 1)} ± {_f(e['tolerance'] / 1000.0, 1)} kJ" if e
                      else f" (from {d['rests']} rests)")
            disc.append([str(item["test"]), level, scale, "; ".join(item["unused_evidence"]) or "–"] + sampler(item))
    for item in c.get("impulse") or []:
        d = item["discrepancy"]
        disc.append([str(item["test"]), "impulse", f"Birge ratio {_f(d['birge_ratio'], 2)} (χ² {_f(d['chi2'], 1)} / "
                     f"{d['dof']} dof)", "–"] + sampler(item))
    out.append(_table(["test", "level", "likelihood scale (leave one out)", "evidence not used", "simulations", "stages",
                       "seconds"], disc))
    priors = []
    for item in (c.get("trajectory") or [])[:1]:
        priors += [f"- trajectory, {p['label']}: {p['prior']} (SI)" for p in item["priors"]]
    for item in (c.get("impulse") or [])[:1]:
        priors += [f"- impulse, {p['path']}: {p['prior']} (SI)" for p in item["priors"]]
    if priors:
        out.append("Priors (as in the first test of each level; the point and the drag means are per test; sources in "
                   "`PosteriorSettings`, `validation/settings.py`):\n\n" + "\n".join(priors) + "\n")
    return "\n".join(out)


def _profile_sentence(t: dict[str, Any]) -> str:
    prof = t.get("speed_profile") or {}
    if not prof or prof.get("pending"):
        return "Table 3c (pending in this report) measures how far."
    parts = [f"RICSAC {r['test']} k_best {_f(r['k_best'], 1)}" for r in prof["tests"]]
    return (f"Table 3c measures it: with the rest poses as the only evidence the best fits lie at {', '.join(parts)} "
            f"(× the measured speeds), an implied speed error of mean {_f(prof['implied_mean_abs_pct'])} % / max "
            f"{_f(prof['implied_max_abs_pct'])} % for a search that always finds the best fit; 3b's errors are of that "
            "size. " + _twin_sentence(t))


def _runout_sentence(t: dict[str, Any]) -> str:
    ro = t.get("runout") or {}
    rows = [r for r in ro.get("fit_rows", []) if r["test"] == 10 and r["vehicle"] == "v1"]
    if not rows:
        return ""
    r = rows[0]
    below = r["measured_turn_deg"] is not None and 0 < r["measured_turn_deg"] < r["coulomb_min_turn_deg"]
    text = (f" Table 3d separates the run-out from the impulse: started from the *measured* separation state, with drag "
            f"and steer fitted, the Honda's rest heading still misses by {_f(r['heading_deg'], 0, True)}°.")
    if below:
        text += (f" Its measured turn from impact to rest ({_f(r['measured_turn_deg'], 0)}°, part of it during the "
                 f"contact) is less than θ_min = {_f(r['coulomb_min_turn_deg'], 0)}°, the turn a rigid car needs to stop "
                 f"the measured yaw rate ({_f(r['separation_yaw_rate'], 2, True)} rad/s) with all its tire friction "
                 f"spent on the yaw; the Honda also travelled {_f(r.get('l_act_m'), 1)} m from impact to rest, so the tires "
                 "alone do not explain its rest. It needs "
                 "another yaw moment (further contact with the Torino, which Table 3d leaves out, or a jammed wheel), or a "
                 "smaller yaw inertia than the App. D category default, or a smaller yaw rate than measured.")
    return text


def _ricsac10_sentence(t: dict[str, Any]) -> str:
    """RICSAC 10 at the measured speeds (3a fitted, with and without the lock-ups) against the
    blind fit (3b) and the speed profile (3c), from the tables."""
    def row(key: str) -> dict[str, Any] | None:
        rows = [r for r in (t.get(key) or {}).get("rows", []) if r["test"] == 10 and r["vehicle"] == "v1"]
        return rows[0] if rows else None

    def delta_t(key: str) -> float | None:
        fit = ((t.get(key) or {}).get("fits") or {}).get(10) or ((t.get(key) or {}).get("fits") or {}).get("10")
        return None if not fit else 100.0 * fit["delta_T"]

    plain, locks, blind = row("trajectory_fitted"), row("trajectory_fitted_locks"), row("blind")
    if not plain or not locks:
        return ""
    text = (f" With the measured speeds, the best fit of test 10's rests has δ_T {_f(delta_t('trajectory_fitted'))} % "
            f"(3a fitted; Honda range {_f(plain['range_pct'])} %, heading {_f(plain['heading_deg'], 1, True)}°), and "
            f"{_f(delta_t('trajectory_fitted_locks'))} % with the lock-up of the Honda's front wheels free as well (3a, "
            f"Day's procedure; Honda range {_f(locks['range_pct'])} %, heading {_f(locks['heading_deg'], 1, True)}°).")
    prof = [r for r in (t.get("speed_profile") or {}).get("tests", []) if r["test"] == 10]
    if blind and blind.get("estimated") is not None:
        text += (f" The blind fit, which does not free the lock-ups, ends with the Honda at {_f(blind['estimated'], 1)} m/s "
                 f"({_f(blind['error_pct'], 1, True)} %) and δ_T {_f(100.0 * blind['delta_T'])} %")
        if prof and prof[0].get("k_best") is not None:
            text += f" (3c: the best rest-pose fit at k = {_f(prof[0]['k_best'], 1)})"
        text += (": with the rest poses as the only evidence, a slow Honda swept along by the Torino fits them better "
                 "than any fit the search found at the measured speeds (3f: on this test the search can miss better fits).")
    return text


def _secondary_sentence(t: dict[str, Any]) -> str:
    """What the contact after the impulse does in RICSAC 10's 3a (fitted) simulation (from
    Table 3f's twin run): the sustained contacts (span, work) and the secondary impulse that
    dissipated the most, with the Honda's yaw rate before and after it."""
    rows = [r for r in (t.get("twin_profile") or {}).get("tests", []) if r["test"] == 10]
    impacts = rows[0].get("fitted_impacts") if rows else None
    if not impacts:
        return ""
    parts = []
    spans = [(f"at t = {_f(c['start'], 3)} s" if c["end"] - c["start"] < 1e-9
              else f"from t = {_f(c['start'], 3)} to {_f(c['end'], 3)} s") + f" ({_f(c['work'] / 1000.0, 1)} kJ)"
             for c in impacts.get("contacts") or []]
    if spans:
        parts.append("the outlines still overlap after an impulse " + " and ".join(spans)
                     + ", held by the contact impulses of every step (work in brackets)")
    sec = impacts.get("largest_secondary")
    n = impacts["count"] - 1
    if sec and 0 in sec["vehicles"]:
        j = sec["vehicles"].index(0)
        which = "; the largest, at" if n > 1 else ", at"
        parts.append(f"{n} further impulse{'s' if n != 1 else ''} between the outlines{which} "
                     f"t = {_f(sec['time'], 3)} s ({_f(sec['energy'] / 1000.0, 1)} kJ) as the spinning Honda strikes "
                     f"the Torino again, takes its yaw rate from {_f(sec['yaw_rate_before'][j], 2, True)} to "
                     f"{_f(sec['yaw_rate_after'][j], 2, True)} rad/s")
    if not parts:
        return ""
    return " In the 3a (fitted) simulation at the measured speeds, " + "; ".join(parts) + "."


def _limits(rep: dict[str, Any]) -> str:
    t = rep["tables"]
    return "\n".join([
        "## What limits the accuracy\n",
        "- **Data floor (Table 1)**: the measured separation velocities do not conserve momentum; no impulse model can "
        "do better than that residual at the impulse level, and the blind speeds of Table 4 inherit it.",
        "- **Unknown post-impact conditions**: no source gives the post-impact wheel drag, lock-up or steer of any test "
        "(the RICSAC Summary Forms do, but were not available). With the impact speeds known they can be fitted "
        "(3a fitted); with the speeds unknown too, speed and drag trade off along the run-out, and the rest poses do "
        "not pin the speeds. " + _profile_sentence(t) + " Virtual CRASH (study A) took the post-impact rolling "
        "resistance of every wheel from the Summary Forms and matched the post-impact trajectories as well; here the "
        "drag is calibrated on the other tests (a weak prior), which does not remove the ambiguity." + _energy_sentence(t)
        + " One common rule (3a rule) cannot serve light and heavy damage alike.",
        "- **RICSAC 10**: the Honda spins fast off the impact and stops turning within 90°." + _runout_sentence(t)
        + _secondary_sentence(t) + _ricsac10_sentence(t),
        "- **Vehicle data**: outlines, CG-to-bumper distances and inertias are CRASH3 category defaults; wheelbase, CG "
        "position, track and CG height are estimates; the crush-profile conventions (side of C1, sign of D) are "
        "assumed. The impulse point follows from these.",
        "- **Frame handedness** of Day's site frame is inferred (geometry notes); a mirrored frame would move the "
        "lateral crush offsets, not the trajectories' shape.",
        "- **Model**: one planar point impulse plus contact between rectangles after it (Tables 2–5; Table 6 integrates "
        "CRASH3 crush stiffness through the impact instead, positions held); no suspension or roll, a "
        "linear-saturating tire.",
    ]) + "\n"


def _sources(rep: dict[str, Any]) -> str:
    seen: dict[str, str] = {}
    for d in rep["data_files"]:
        for k, v in d["sources"].items():
            seen.setdefault(k, v)
    lines = ["## Sources\n"] + [f"- **{k}**: {v}" for k, v in sorted(seen.items())]
    lines.append("- Brach PIM closed form and the engine's impulse model: `docs/methods.md` §1.2–1.4.")
    return "\n".join(lines) + "\n"


def render_markdown(rep: dict[str, Any]) -> str:
    """The report as Markdown (every number from ``rep``)."""
    t = rep["tables"]
    parts = [
        "# Validation on the RICSAC staged collisions\n",
        f"Generated by `crashrecon validate ricsac` with crashrecon {rep['engine']['version']} from the data files in "
        "`python/crashrecon/data/validation/ricsac/`; do not edit by hand (regenerate with "
        "`crashrecon validate ricsac -o docs/validation`). Every number below comes from running the engine on those "
        "files, except the comparison columns, which are the published results named in each table. Machine-readable: "
        "`ricsac.json` beside this file.\n",
        _headline(rep),
        _data_section(rep),
        _settings_section(rep),
        _table1(t),
        _table2(t),
        _table3(t),
        _table4(t),
        _table5(t),
        _table6(t),
        _table7(t),
        _limits(rep),
        f"## CI tracking\n\n`tests/python/test_validation_ricsac.py` reruns every table on every CI run (Tables 3a fitted, "
        f"3b, 3c, 3e and 3f with `CRASHRECON_VALIDATION_FULL=1`, which `scripts/test.sh` sets; about 12 minutes) and "
        f"fails if a tracked blind speed error (mean or max |error| of Tables 3b and 4) is more than "
        f"{_f(rep['tracking_tolerance_pp'], 1)} percentage points worse than in `ricsac.json`. Tracked figures: "
        + ", ".join(f"{k} = {_f(v, 2)}" for k, v in rep["tracked"].items()) + ".\n",
        _sources(rep),
    ]
    return "\n".join(parts)


def _without_samples(node: Any) -> Any:
    """``node`` without the keys that start with ``_`` (posterior samples kept for figures)."""
    if isinstance(node, dict):
        return {k: _without_samples(v) for k, v in node.items() if not (isinstance(k, str) and k.startswith("_"))}
    if isinstance(node, list):
        return [_without_samples(v) for v in node]
    return node


def _posterior_png(rep: dict[str, Any]) -> bytes | None:
    """Table 7's figure: each vehicle's posterior impact speed (trajectory level, then impulse
    level), the 90 % interval shaded and the measured speed marked."""
    from ..sensitivity.plots import posterior_png

    rows = [r for r in (rep["tables"].get("posterior") or {}).get("rows", []) if r.get("_samples") is not None]
    if not rows:
        return None
    speeds = {f"RICSAC {r['test']} {r['vehicle']} ({r['level']})": r["_samples"] for r in rows}
    truth = {f"RICSAC {r['test']} {r['vehicle']} ({r['level']})": r["measured"] for r in rows}
    return posterior_png(speeds, truth=truth, truth_label="measured", columns=4)


def write_report(rep: dict[str, Any], outdir: str | Path) -> dict[str, Path]:
    """Write ``ricsac.json`` and ``ricsac.md`` into ``outdir``; returns role → path."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    png = _posterior_png(rep)
    doc = to_jsonable(_without_samples(rep))
    text = json.dumps(doc, indent=1, allow_nan=False, ensure_ascii=False) + "\n"
    paths = {"json": write_text_atomic(outdir / "ricsac.json", text)}
    paths["markdown"] = write_text_atomic(outdir / "ricsac.md", render_markdown(rep))
    if png is not None:
        paths["posterior_png"] = write_bytes_atomic(outdir / "ricsac_posterior.png", png)
    return paths
