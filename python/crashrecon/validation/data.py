"""The RICSAC validation data files: one YAML file per staged collision.

Files live in ``crashrecon/data/validation/ricsac/ricsac-NN.yaml`` (``NN`` = test number);
the suite runs every file it finds there, so a test is added by adding a file. Each file is
built from published sources and cites them value by value::

    mass: {value: 1950.0, unit: kg, printed: 1950 kg, source: NEADES2011, at: Appendix D ...}

``value`` is SI (m, kg, s, m/s, rad/s, J) except angles, which are degrees as printed;
``printed`` is the number as the source prints it; ``source`` is a key of the file's
``sources:`` block (the full citation). What each top-level block holds:

- ``vehicles.v1 / v2``: test mass and yaw inertia, outline and CG-to-bumper distances (App. D
  category defaults), the vehicle-database record (``model``) that supplies the geometry no
  source gives (wheelbase, CG position, track, CG height: estimates, see ``docs/vehicles.md``),
  the damage (face, damage length L, offset D, crush C1–C6), the printed impact speeds and
  the one chosen (``impact_speed.chosen`` with the reason), published Δv sets.
- ``measured_velocities`` (optional): pre-impact and separation velocities and yaw rates in
  the frame ``vossou2018`` (see :mod:`crashrecon.validation.frames`) and the vehicle axis
  angles θ (modulo 180°).
- ``brach1987`` (optional): Brach's fitted restitution e and impulse ratio μ, energies.
- ``day2004`` (optional): impact and rest poses in the frame ``day2004``, SIMON and EDSMAC4
  rest poses and Table 8 errors, ``rest_valid`` when a rest is not a free rest.
- ``virtual_crash_study_a``, ``study_b`` (optional): the published Virtual CRASH results.
- ``use.statistics``: whether the test enters the summary statistics (with the reason).

Nothing here computes anything: :func:`load_tests` parses and checks the files and hands
out :class:`RicsacTest` objects with typed accessors.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ..errors import CrashreconError

__all__ = [
    "Damage",
    "DataFileError",
    "Pose",
    "RicsacTest",
    "TestVehicle",
    "default_directory",
    "load_tests",
]

SCHEMA = "crashrecon-validation-ricsac/1"
ROLES = ("v1", "v2")
FACES = ("front", "rear", "left", "right")
_ENV = "CRASHRECON_VALIDATION_DIR"


class DataFileError(CrashreconError):
    """A validation data file that cannot be used (path and reason in the message)."""


def default_directory() -> Path | Any:
    """``$CRASHRECON_VALIDATION_DIR`` or the package folder ``data/validation/ricsac``."""
    env = os.environ.get(_ENV)
    if env:
        return Path(env)
    return resources.files("crashrecon").joinpath("data", "validation", "ricsac")


@dataclass(frozen=True)
class Damage:
    """Crush damage of one vehicle (CRASH3 measurement, SI).

    ``face`` is the damaged side; ``length`` the damage width L along that face;
    ``offset`` the offset D of the damage centre (front/rear: from the centre line, positive
    to the vehicle's right; sides: from the CG, positive forward — SAE axes as in CRASH3);
    ``crush`` the six equally spaced crush depths C1…C6.
    """

    face: str
    length: float
    offset: float
    crush: tuple[float, ...]
    #: CRASH3 crush stiffness A (N/m) and B (N/m²) of the face, None where the file has none
    stiffness_a: float | None = None
    stiffness_b: float | None = None

    def crush_energy(self) -> float | None:
        """CRASH3 crush energy of the profile, J (:mod:`crashrecon.crush`, no PDOF
        correction), None without stiffness coefficients."""
        if self.stiffness_a is None or self.stiffness_b is None:
            return None
        from ..crush import Stiffness, crush_energy

        return crush_energy(self.crush, self.length, Stiffness(self.stiffness_a, self.stiffness_b))


@dataclass(frozen=True)
class Pose:
    """A CG position and heading in a named frame: m, m, degrees."""

    x: float
    y: float
    heading_deg: float
    frame: str


@dataclass(frozen=True)
class TestVehicle:
    """One vehicle of a test, as the data file gives it (SI, angles in degrees)."""

    role: str
    name: str
    model: str
    mass: float
    yaw_inertia: float
    length: float
    width: float
    cg_to_front_bumper: float
    cg_to_rear_bumper: float
    damage: Damage
    impact_speed: float
    impact_speed_choice: str
    impact_speed_why: str
    raw: dict[str, Any] = field(repr=False, compare=False)

    @property
    def radius_of_gyration(self) -> float:
        """k = √(I / m), m."""
        return math.sqrt(self.yaw_inertia / self.mass)


@dataclass(frozen=True)
class RicsacTest:
    """One RICSAC staged collision: the parsed data file."""

    number: int
    title: str
    group: str
    path: str
    vehicles: tuple[TestVehicle, TestVehicle]
    in_statistics: bool
    statistics_why: str
    raw: dict[str, Any] = field(repr=False, compare=False)

    # --- identification ---------------------------------------------------------------
    @property
    def id(self) -> str:
        """``RICSAC 6``."""
        return f"RICSAC {self.number}"

    def vehicle(self, role: str) -> TestVehicle:
        """``v1`` or ``v2``."""
        return self.vehicles[ROLES.index(role)]

    def sources(self) -> dict[str, str]:
        """Source key → full citation."""
        return dict(self.raw.get("sources") or {})

    # --- measured velocities (frame vossou2018) -------------------------------------------
    @property
    def has_velocities(self) -> bool:
        """Whether measured pre-impact and separation velocities are given."""
        return "measured_velocities" in self.raw

    def velocities(self, role: str, phase: str) -> np.ndarray:
        """[V_x, V_y, Ω] (m/s, m/s, rad/s) of ``role`` at ``initial`` or ``separation``,
        frame ``vossou2018``."""
        return np.array(self.raw["measured_velocities"][role][phase]["value"], dtype=float)

    def axis_angle_deg(self, role: str) -> float:
        """Vossou's vehicle-axis angle θ (degrees, modulo 180°), frame ``vossou2018``."""
        return float(self.raw["measured_velocities"][role]["axis_angle_theta"]["value"])

    # --- Brach 1987 -------------------------------------------------------------------------
    @property
    def has_brach(self) -> bool:
        """Whether Brach's fitted e and μ are given."""
        return "brach1987" in self.raw

    def brach(self, key: str) -> float:
        """``restitution_e``, ``impulse_ratio_mu``, ``initial_system_energy``,
        ``experimental_energy_loss`` (J)."""
        return float(self.raw["brach1987"][key]["value"])

    # --- Day 2004 geometry ------------------------------------------------------------------
    @property
    def has_geometry(self) -> bool:
        """Whether impact and rest poses are given (Day 2004)."""
        return "day2004" in self.raw

    def day_pose(self, role: str, which: str) -> Pose:
        """Impact or rest pose of ``role`` (frame ``day2004``); ``which`` = impact | rest."""
        p = self.raw["day2004"][role][which]
        return Pose(float(p["x"]["value"]), float(p["y"]["value"]), float(p["heading"]["value"]), "day2004")

    def day_program_rest(self, program: str, role: str) -> Pose | None:
        """SIMON or EDSMAC4 rest pose from Day's Table 7 (frame ``day2004``)."""
        prog = self.raw["day2004"].get(program)
        if not prog:
            return None
        p = prog["rest"][role]
        return Pose(float(p["x"]["value"]), float(p["y"]["value"]), float(p["heading"]["value"]), "day2004")

    def day_table8(self, program: str) -> dict[str, float] | None:
        """Day's Table 8 errors for ``simon`` or ``edsmac4`` (percent, ft, deg as printed)."""
        prog = self.raw["day2004"].get(program)
        return None if not prog else dict(prog["table8"])

    def rest_valid(self, role: str) -> tuple[bool, str]:
        """Whether the measured rest of ``role`` is a free rest, and why not."""
        rv = self.raw.get("day2004", {}).get("rest_valid")
        if not rv:
            return True, ""
        return bool(rv.get(role, True)), str(rv.get("why", ""))

    # --- published Virtual CRASH results ---------------------------------------------------
    @property
    def study_a(self) -> dict[str, Any] | None:
        """Virtual CRASH on RICSAC 1/2/6/7 (Scurlock), if this test is one of them."""
        return self.raw.get("virtual_crash_study_a")

    @property
    def study_b(self) -> dict[str, Any] | None:
        """Bogdanović et al. Table 1 (Virtual CRASH with test-known inputs), if present."""
        return self.raw.get("study_b")


# --------------------------------------------------------------------------------------------
# parsing
# --------------------------------------------------------------------------------------------


def _number(doc: Any, path: str, where: str) -> float:
    node = doc
    for key in path.split("."):
        if not isinstance(node, dict) or key not in node:
            raise DataFileError(f"{where}: {path}: missing")
        node = node[key]
    if isinstance(node, dict):
        node = node.get("value")
    try:
        x = float(node)
    except (TypeError, ValueError):
        raise DataFileError(f"{where}: {path}: must be a number, got {node!r}") from None
    if not math.isfinite(x):
        raise DataFileError(f"{where}: {path}: must be finite, got {node!r}")
    return x


def _vehicle(doc: dict[str, Any], role: str, where: str) -> TestVehicle:
    v = doc["vehicles"].get(role)
    if not isinstance(v, dict):
        raise DataFileError(f"{where}: vehicles.{role}: missing")
    p = f"vehicles.{role}"
    dmg = v.get("damage") or {}
    face = dmg.get("face")
    if face not in FACES:
        raise DataFileError(f"{where}: {p}.damage.face: must be one of {', '.join(FACES)}, got {face!r}")
    crush = dmg.get("crush", {}).get("value")
    if not (isinstance(crush, list) and len(crush) == 6):
        raise DataFileError(f"{where}: {p}.damage.crush: must list six depths C1..C6")
    speed = v.get("impact_speed") or {}
    for key in ("mass", "yaw_inertia", "length", "width", "cg_to_front_bumper", "cg_to_rear_bumper"):
        if _number(doc, f"{p}.{key}", where) <= 0:
            raise DataFileError(f"{where}: {p}.{key}: must be > 0")
    return TestVehicle(
        role=role,
        name=str(v.get("name") or role),
        model=str(v.get("model") or ""),
        mass=_number(doc, f"{p}.mass", where),
        yaw_inertia=_number(doc, f"{p}.yaw_inertia", where),
        length=_number(doc, f"{p}.length", where),
        width=_number(doc, f"{p}.width", where),
        cg_to_front_bumper=_number(doc, f"{p}.cg_to_front_bumper", where),
        cg_to_rear_bumper=_number(doc, f"{p}.cg_to_rear_bumper", where),
        damage=Damage(
            face=face,
            length=_number(doc, f"{p}.damage.length_L", where),
            offset=_number(doc, f"{p}.damage.offset_D", where),
            crush=tuple(float(c) for c in crush),
            stiffness_a=_number(doc, f"{p}.damage.stiffness_A", where) if "stiffness_A" in dmg else None,
            stiffness_b=_number(doc, f"{p}.damage.stiffness_B", where) if "stiffness_B" in dmg else None,
        ),
        impact_speed=_number(doc, f"{p}.impact_speed", where),
        impact_speed_choice=str(speed.get("chosen", "")),
        impact_speed_why=str(speed.get("why", "")),
        raw=v,
    )


def parse_test(doc: Any, where: str = "<data>") -> RicsacTest:
    """Check one parsed data file and wrap it; :class:`DataFileError` on a problem."""
    if not isinstance(doc, dict):
        raise DataFileError(f"{where}: must be a mapping")
    if doc.get("schema") != SCHEMA:
        raise DataFileError(f"{where}: schema must be '{SCHEMA}', got {doc.get('schema')!r}")
    number = doc.get("test")
    if not isinstance(number, int) or number < 1:
        raise DataFileError(f"{where}: test: must be a positive integer, got {number!r}")
    if not isinstance(doc.get("vehicles"), dict):
        raise DataFileError(f"{where}: vehicles: missing")
    sources = doc.get("sources") or {}
    _check_sources(doc, sources, where)
    use = doc.get("use") or {}
    vehicles = (_vehicle(doc, "v1", where), _vehicle(doc, "v2", where))
    if "measured_velocities" in doc:
        for role in ROLES:
            for phase in ("initial", "separation"):
                vals = doc["measured_velocities"].get(role, {}).get(phase, {}).get("value")
                if not (isinstance(vals, list) and len(vals) == 3):
                    raise DataFileError(f"{where}: measured_velocities.{role}.{phase}: must be [V_x, V_y, yaw rate]")
    return RicsacTest(
        number=number,
        title=str(doc.get("title") or f"RICSAC {number}"),
        group=str((doc.get("configuration") or {}).get("group", "")),
        path=where,
        vehicles=vehicles,
        in_statistics=bool(use.get("statistics", True)),
        statistics_why=str(use.get("why", "")),
        raw=doc,
    )


def _check_sources(doc: dict[str, Any], sources: dict[str, Any], where: str) -> None:
    """Every ``source:`` key used in the file must be cited in its ``sources:`` block."""
    missing: set[str] = set()

    def walk(node: Any) -> None:
        if isinstance(node, dict):
            src = node.get("source")
            if isinstance(src, str) and src not in sources:
                missing.add(src)
            for key, value in node.items():
                if key != "sources":
                    walk(value)
        elif isinstance(node, list):
            for value in node:
                walk(value)

    walk(doc)
    if missing:
        raise DataFileError(f"{where}: sources: no citation for {', '.join(sorted(missing))}")


def load_tests(directory: str | os.PathLike[str] | Any | None = None) -> list[RicsacTest]:
    """Every ``*.yaml`` data file in ``directory`` (default :func:`default_directory`),
    sorted by test number."""
    if directory is None:
        directory = default_directory()
    elif isinstance(directory, (str, os.PathLike)):
        directory = Path(directory)
    try:
        entries = sorted((e for e in directory.iterdir() if e.name.endswith(".yaml") and not e.name.startswith(".")),
                         key=lambda e: e.name)
    except (OSError, FileNotFoundError) as exc:
        raise DataFileError(f"validation data folder {directory} cannot be read: {exc}") from None
    tests = []
    for entry in entries:
        try:
            doc = yaml.safe_load(entry.read_text(encoding="utf-8"))
        except (OSError, yaml.YAMLError) as exc:
            raise DataFileError(f"{entry.name}: cannot be read: {exc}".replace("\n", " ")) from None
        tests.append(parse_test(doc, entry.name))
    numbers = [t.number for t in tests]
    if len(set(numbers)) != len(numbers):
        raise DataFileError(f"{directory}: a test number appears in more than one file: {numbers}")
    return sorted(tests, key=lambda t: t.number)
