"""``crashrecon avoidance CASE [-o DIR] [--samples N] …``: time–distance and avoidance analysis.

Simulates the case once, then for the assessed vehicle: when the hazard became perceptible,
and with braking after a perception–reaction time (a distribution), at the speed driven and
at the speed limit, whether it would have stopped short of the impact position or at what
speed it would have got there; with the uncertain inputs, the probability of avoidance by
Monte Carlo (``docs/avoidance.md``). Writes avoidance.png, .csv, .json and .html to DIR.

Every option takes a unit (a bare number is SI); the hazard, speed limit, reaction time and
friction may come from the case's ``avoidance`` section, options override it. Registered by
:func:`register`.
"""

from __future__ import annotations

import re
import time
from pathlib import Path
from typing import Any, Optional

import typer

from . import _common

__all__ = ["register"]

_BARE = re.compile(r"\s*[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?\s*")


def _value(option: str, text: str, kind: str) -> float:
    from ..errors import UnitError
    from ..units import to_si

    raw: float | str = float(text) if _BARE.fullmatch(text) else text
    try:
        return to_si(raw, kind)
    except UnitError as exc:
        raise UnitError(f"{option}: {exc}") from None


def _values(option: str, text: str, kind: str, count: tuple[int, ...]) -> list[float]:
    from ..errors import UnitError

    parts = [p for p in re.split(r"\s*[,;]\s*", text.strip()) if p]
    if len(parts) not in count:
        want = " or ".join(str(c) for c in count)
        raise UnitError(f"{option}: expected {want} comma-separated values, got {len(parts)} in {text!r}")
    return [_value(option, p, kind) for p in parts]


def _vehicle_index(case: Any, ref: str, option: str) -> int:
    from ..errors import CrashreconError

    names = [case.vehicle_name(i) for i in range(len(case.vehicles))]
    if ref.strip().isdigit() and int(ref) < len(names):
        return int(ref)
    if ref in names:
        return names.index(ref)
    raise CrashreconError(f"{option}: no vehicle {ref!r}; vehicles: " + ", ".join(f"{i} ({n})" for i, n in enumerate(names)))


def _prt(text: str):
    from ..avoidance import PRT_PRESETS, fixed_prt, uniform_prt
    from ..errors import UnitError

    if text in PRT_PRESETS:
        return PRT_PRESETS[text]
    if not re.search(r"\d", text):
        raise UnitError(f"--prt: expected a preset ({', '.join(PRT_PRESETS)}), a time such as \"1.5 s\" or a range "
                        f"\"1.0 s, 2.0 s\", got {text!r}")
    values = _values("--prt", text, "time", (1, 2))
    if any(v <= 0 or v > 10 for v in values):
        raise UnitError("--prt: reaction times must lie within 0 … 10 s")
    if len(values) == 2:
        if not values[0] < values[1]:
            raise UnitError("--prt: a range must be low, high with low < high")
        return uniform_prt(*values)
    return fixed_prt(values[0])


def _run(case_path: Path, outdir: Optional[Path], samples: int, seed: int, vehicle: Optional[str],
         hazard_point: Optional[str], hazard_time: Optional[str], hazard_distance: Optional[str],
         sight_line: Optional[str], crossed_by: Optional[str], distance_tolerance: Optional[str],
         speed_limit: Optional[str], prt: Optional[str], friction: Optional[str], speed_sd: Optional[str]) -> None:
    from ..avoidance import DEFAULT_PRT, PRT_PRESETS, Hazard, analyse, write_outputs
    from ..errors import CrashreconError, UnitError

    if not 1 <= samples <= 10_000_000:
        raise UnitError(f"--samples: must be 1 … 10000000, got {samples}")
    started = time.perf_counter()
    case = _common.load_case_file(case_path)
    section = getattr(case, "avoidance", None)
    # the case's avoidance section, then the options over it
    given = [o for o in (hazard_point, hazard_time, hazard_distance, sight_line) if o is not None]
    if len(given) > 1:
        raise CrashreconError("give one of --hazard-point, --hazard-time, --hazard-distance or --sight-line")
    tol = _value("--distance-tolerance", distance_tolerance, "length") if distance_tolerance else (
        section.hazard.distance_tolerance if section is not None else 0.0)
    if tol < 0:
        raise UnitError("--distance-tolerance: must be >= 0")
    if hazard_point is not None:
        hazard = Hazard(point=tuple(_values("--hazard-point", hazard_point, "length", (2,))), distance_tolerance=tol)
    elif hazard_time is not None:
        hazard = Hazard(time=_value("--hazard-time", hazard_time, "time"), distance_tolerance=tol)
    elif hazard_distance is not None:
        d = _value("--hazard-distance", hazard_distance, "length")
        if d <= 0:
            raise UnitError("--hazard-distance: must be > 0")
        hazard = Hazard(distance=d, distance_tolerance=tol)
    elif sight_line is not None:
        x1, y1, x2, y2 = _values("--sight-line", sight_line, "length", (4,))
        if (x1, y1) == (x2, y2):
            raise UnitError("--sight-line: the two points must differ")
        other = _vehicle_index(case, crossed_by, "--crossed-by") if crossed_by is not None else None
        hazard = Hazard(sight_line=((x1, y1), (x2, y2)), crossed_by=other, distance_tolerance=tol)
    elif section is not None:
        hazard = section.hazard.to_hazard(tol)
    else:
        raise CrashreconError("no hazard: give --hazard-point, --hazard-time, --hazard-distance or --sight-line "
                              "(or an `avoidance` section in the case)")
    if vehicle is not None:
        index = _vehicle_index(case, vehicle, "--vehicle")
    elif section is not None:
        index = int(section.vehicle)
    else:
        index = 0
    limit = _value("--speed-limit", speed_limit, "speed") if speed_limit else (section.speed_limit if section is not None else None)
    if limit is not None and limit <= 0:
        raise UnitError("--speed-limit: must be > 0")
    prt_model = _prt(prt) if prt else (section.prt_model() if section is not None else PRT_PRESETS[DEFAULT_PRT])
    if friction:
        mu = _values("--friction", friction, "dimensionless", (1, 2))
    elif section is not None and section.friction is not None:
        mu = list(section.friction)
    else:
        mu = [case.road.mu]
    mu_pair = (mu[0], mu[-1])
    if not (0 < mu_pair[0] <= mu_pair[1] <= 2):
        raise UnitError(f"--friction: expected 0 < low <= high <= 2, got {mu_pair[0]:g}, {mu_pair[1]:g}")
    sd = _value("--speed-sd", speed_sd, "speed") if speed_sd else (section.speed_sd if section is not None else 0.0)
    if sd < 0:
        raise UnitError("--speed-sd: must be >= 0")
    _, result = _common.run_engine(case)
    t_sim = time.perf_counter() - started
    r = analyse(case, result, vehicle=index, hazard=hazard, prt=prt_model, friction=mu_pair, speed_limit=limit,
                speed_sd=sd, samples=samples, seed=seed)
    t_mc = time.perf_counter() - started - t_sim
    target = outdir if outdir is not None else Path(f"{case_path.stem}-avoidance")
    paths = write_outputs(r, target)
    out = _common.stdout_console()
    out.print(f"{r.names[index]}: hazard perceptible {r.t_impact - r.t_perception:.2f} s and {r.d_perception:.1f} m before "
              f"the impact, at {r.v_perception * 3.6:.1f} km/h ({r.hazard.describe()})")
    out.print(f"perception–reaction time: {prt_model.name} ({prt_model.quantile_text()} at 5/50/95 %)")
    for key, label in (("actual_speed", "as driven"), ("speed_limit", f"at the speed limit")):
        if key not in r.deterministic:
            continue
        det, mc = r.deterministic[key], r.monte_carlo[key]
        verdict = "avoided" if det["avoided"] else f"not avoided, impact at {det['impact_speed_m_s'] * 3.6:.1f} km/h"
        out.print(f"  {label} ({det['speed_m_s'] * 3.6:.1f} km/h): stopping distance {det['stopping_distance_m']:.1f} m "
                  f"vs {r.d_perception:.1f} m: {verdict}; Monte Carlo P(avoid) = {100 * mc['p_avoid']:.1f} %, "
                  f"impact speed median {mc['impact_speed_median_m_s'] * 3.6:.1f} km/h "
                  f"(5–95 %: {mc['impact_speed_q05_m_s'] * 3.6:.1f}–{mc['impact_speed_q95_m_s'] * 3.6:.1f})")
    total = time.perf_counter() - started
    out.print(f"{samples} samples; simulation {t_sim:.2f} s, Monte Carlo {t_mc * 1000:.0f} ms, total {total:.2f} s")
    out.print("written: " + ", ".join(str(p) for p in paths.values()))


def register(app: typer.Typer) -> None:
    """Add the ``avoidance`` command to the main ``crashrecon`` app."""

    @app.command("avoidance")
    def avoidance_command(
        case_path: Path = typer.Argument(..., metavar="CASE", help="Case file (YAML or JSON)."),
        outdir: Optional[Path] = typer.Option(None, "-o", "--output", help="Output directory (default: <case>-avoidance)."),
        samples: int = typer.Option(10000, "--samples", help="Monte Carlo samples."),
        seed: int = typer.Option(0, "--seed", help="Random seed of the Monte Carlo."),
        vehicle: Optional[str] = typer.Option(None, "--vehicle", help="Assessed vehicle: index or name (default: the case's, else 0)."),
        hazard_point: Optional[str] = typer.Option(None, "--hazard-point", help='Perceptible when the CG passed this point: "x, y", e.g. "-40 m, 0 m".'),
        hazard_time: Optional[str] = typer.Option(None, "--hazard-time", help='Perceptible at this simulation time, e.g. "-1.2 s".'),
        hazard_distance: Optional[str] = typer.Option(None, "--hazard-distance", help='Perceptible this far before the impact position, e.g. "45 m".'),
        sight_line: Optional[str] = typer.Option(None, "--sight-line", help='Perceptible when the other vehicle crosses the line "x1, y1, x2, y2".'),
        crossed_by: Optional[str] = typer.Option(None, "--crossed-by", help="The vehicle that crosses the sight line (default: the other one)."),
        distance_tolerance: Optional[str] = typer.Option(None, "--distance-tolerance", help='± uncertainty of the perception position, e.g. "3 m".'),
        speed_limit: Optional[str] = typer.Option(None, "--speed-limit", help='Speed limit, e.g. "50 km/h".'),
        prt: Optional[str] = typer.Option(None, "--prt", help='Perception–reaction time: a preset (lerner-1993, olson-sivak-1986, green-2000-expected, green-2000-unexpected, green-2000-surprise), "1.5 s", or a uniform range "1.0 s, 2.0 s".'),
        friction: Optional[str] = typer.Option(None, "--friction", help='Braking friction mu_b: "0.75" or a uniform range "0.7, 0.8" (default: road.mu).'),
        speed_sd: Optional[str] = typer.Option(None, "--speed-sd", help='Standard deviation of the speed at perception, e.g. "2 km/h".'),
    ) -> None:
        """Time–distance and avoidance analysis: would braking at perception + reaction have avoided the impact?"""
        _common.guarded(_run)(case_path, outdir, samples, seed, vehicle, hazard_point, hazard_time, hazard_distance, sight_line,
                       crossed_by, distance_tolerance, speed_limit, prt, friction, speed_sd)
