"""``crashrecon crush-energy``: the CRASH3 crush energy (and EES) of a measured damage profile.

    crashrecon crush-energy --crush "10, 14, 18, 26, 31, 38 cm" --width "117 cm" \\
        --a "624 N/cm" --b "23 N/cm^2" [--pdof "15 deg"] [--mass "1500 kg"] [--json]

prints the energy (and, with ``--mass``, the energy-equivalent speed EES = √(2E/m)), to be
entered as ``evidence.energy`` of a case. Every value takes a unit (a bare number is SI);
bad input exits with code 2 naming the option. Registered by :func:`register`.
"""

from __future__ import annotations

import json
import math
import re
import sys

import typer

from . import _common

__all__ = ["parse_profile", "register"]

_PROFILE = re.compile(r"^\s*((?:[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?[\s,;]*)+?)\s*([A-Za-z].*)?$")


def parse_profile(text: str) -> list[float]:
    """``"10, 14, 18, 26, 31, 38 cm"`` → six depths in m (one unit for all; bare: m)."""
    from ..errors import UnitError
    from ..units import to_si

    m = _PROFILE.match(text or "")
    if m is None:
        raise UnitError(f"--crush: expected six crush depths with one unit, such as \"10, 14, 18, 26, 31, 38 cm\", got {text!r}")
    numbers = [n for n in re.split(r"[\s,;]+", m.group(1).strip()) if n]
    unit = (m.group(2) or "").strip()
    if len(numbers) != 6:
        raise UnitError(f"--crush: expected six crush depths C1..C6, got {len(numbers)} in {text!r}")
    try:
        return [to_si(f"{n} {unit}".strip(), "length") if unit else float(n) for n in numbers]
    except UnitError as exc:
        raise UnitError(f"--crush: {exc}") from None


def _value(option: str, text: str, kind: str) -> float:
    from ..errors import UnitError
    from ..units import to_si

    raw: float | str = float(text) if re.fullmatch(r"\s*[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?\s*", text) else text
    try:
        return to_si(raw, kind)
    except UnitError as exc:
        raise UnitError(f"{option}: {exc}") from None


def _run(crush: str, width: str, a: str, b: str, pdof: str | None, mass: str | None, as_json: bool) -> None:
    from ..crush import Stiffness, crush_energy
    from ..errors import UnitError

    depths = parse_profile(crush)
    values = {"width": _value("--width", width, "length"), "a": _value("--a", a, "crush_stiffness_a"),
              "b": _value("--b", b, "crush_stiffness_b")}
    angle = _value("--pdof", pdof, "angle") if pdof is not None else None
    m = _value("--mass", mass, "mass") if mass is not None else None
    checks = [("--crush", all(d >= 0 for d in depths), "depths ≥ 0"), ("--width", values["width"] > 0, "> 0"),
              ("--a", values["a"] >= 0, "≥ 0"), ("--b", values["b"] > 0, "> 0"),
              ("--pdof", angle is None or abs(angle) <= math.radians(45.0), "within ±45 deg (CRASH3's correction)"),
              ("--mass", m is None or m > 0, "> 0")]
    for option, ok, expected in checks:
        if not ok:
            raise UnitError(f"{option}: must be {expected}")
    energy = crush_energy(depths, values["width"], Stiffness(values["a"], values["b"]), pdof=angle)
    ees = math.sqrt(2.0 * energy / m) if m is not None else None
    if as_json:
        doc = {"energy_j": energy, "ees_m_s": ees, "crush_m": depths, "width_m": values["width"],
               "stiffness_a_n_per_m": values["a"], "stiffness_b_n_per_m2": values["b"],
               "pdof_rad": angle, "mass_kg": m, "model": "CRASH3 linear stiffness (Campbell), crashrecon.crush"}
        sys.stdout.write(json.dumps(doc, indent=2) + "\n")
        return
    sys.stdout.write(f"crush energy: {energy / 1000.0:.2f} kJ")
    if angle is not None:
        sys.stdout.write(f" (PDOF correction ×{1 + math.tan(angle) ** 2:.3f})")
    sys.stdout.write("\n")
    if ees is not None:
        sys.stdout.write(f"EES: {ees:.2f} m/s ({ees * 3.6:.1f} km/h)\n")


def register(app: typer.Typer) -> None:
    """Add the ``crush-energy`` command to the main ``crashrecon`` app."""

    @app.command("crush-energy")
    def crush_energy_command(
        crush: str = typer.Option(..., "--crush", help='Six crush depths C1..C6 with one unit, e.g. "10, 14, 18, 26, 31, 38 cm".'),
        width: str = typer.Option(..., "--width", help='Damage width L, e.g. "117 cm".'),
        a: str = typer.Option(..., "--a", help='Stiffness A (force per width), e.g. "624 N/cm".'),
        b: str = typer.Option(..., "--b", help='Stiffness B (force per width per crush), e.g. "23 N/cm^2".'),
        pdof: str | None = typer.Option(None, "--pdof", help='PDOF off the face normal for the (1 + tan²α) correction, e.g. "15 deg".'),
        mass: str | None = typer.Option(None, "--mass", help='Vehicle mass, to print the EES, e.g. "1500 kg".'),
        as_json: bool = typer.Option(False, "--json", help="Print JSON (SI values)."),
    ) -> None:
        """CRASH3 crush energy of a six-point damage profile (for evidence.energy)."""
        _common.guarded(_run)(crush, width, a, b, pdof, mass, as_json)
