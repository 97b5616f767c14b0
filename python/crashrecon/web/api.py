"""What each endpoint of the web workspace does, without HTTP (``server.py`` does that).

Every handler takes the parsed query (``dict[str, str]``) and body and returns a
:class:`Reply`, or raises :class:`ApiError` with a status, a code and — for an invalid
case — the same path-and-message problems as the command line. The API holds no editing
state: the page sends the whole case with every request, so any request can be repeated
and an undo is just an older copy.

The endpoints and their JSON are documented in ``openapi.json`` (served at
``/openapi.json``) and ``docs/web.md``.
"""

from __future__ import annotations

import json
import math
import posixpath
import re
import threading
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import Any

from ..errors import CaseError, CrashreconError, Problem
from .casefile import (EditError, apply_edits, dump_case_yaml, header_problem, json_safe, leading_comments,
                       locate_path, lone_surrogate, read_raw_checked)
from .jobs import JobLimitError, JobManager
from .workspace import CASE_SUFFIXES, IMAGE_SUFFIXES, Workspace, WorkspaceError, sidecar_path

__all__ = ["Api", "ApiError", "ClientGone", "Reply", "LIMITS"]

#: Request limits (bytes, counts) the server enforces and ``/api/info`` reports.
LIMITS = {
    "json_body_bytes": 4 * 1024 * 1024,
    "upload_bytes": 16 * 1024 * 1024,
    "reconstruct_max_evals": 20000,
    "sensitivity_levels": 25,
    "uncertainty_samples": 20000,
    "uncertainty_particles": 2000,
    "running_jobs": 1,
    "connections": 32,
    "request_seconds": 30,
}

_IMAGE_TYPES = {".png": "image/png", ".jpg": "image/jpeg", ".jpeg": "image/jpeg"}
_UPLOAD_DIR = "underlays"
_SAFE_NAME = re.compile(r"[^A-Za-z0-9._-]+")
_JOB_ID = re.compile(r"^job-\d{1,9}$")


@dataclass
class Reply:
    """An answer: JSON data (``body``) or raw bytes with their content type."""

    body: Any = None
    status: int = 200
    content_type: str = "application/json"
    raw: bytes | None = None
    headers: dict[str, str] = field(default_factory=dict)


class ApiError(Exception):
    """A request that cannot be served; answered as ``{"error", "message", "problems"}``."""

    def __init__(self, status: int, code: str, message: str, problems: list[Problem] | None = None,
                 extra: dict[str, Any] | None = None):
        self.status = status
        self.code = code
        self.message = message
        self.problems = list(problems or [])
        self.extra = dict(extra or {})
        #: the YAML text the request sent: problems are then located in it (line, column)
        self.text: str | None = None
        super().__init__(message)

    def body(self) -> dict[str, Any]:
        """The JSON error document."""
        out = {"error": self.code, "message": self.message, "problems": _problems_json(self.problems, self.text)}
        out.update(self.extra)
        return out


class ClientGone(Exception):
    """The client closed its connection while its request ran the engine: the run was
    cancelled and there is nobody to answer."""


def _problems_json(problems: list[Problem], text: str | None = None) -> list[dict[str, Any]]:
    """Problems as JSON; with the YAML ``text`` they came from, each also has the ``line``
    and ``column`` (from 1) where its path is written (see :func:`casefile.locate_path`)."""
    out: list[dict[str, Any]] = []
    for p in problems:
        item: dict[str, Any] = {"path": p.path, "message": p.message}
        where = locate_path(text, p.path, p.message) if text is not None else None
        if where is not None:
            item["line"], item["column"] = where
        out.append(item)
    return out


def _search_split(budget: int, polish_evals: int, n_params: int, restarts: int) -> tuple[int, int]:
    """``(max_evals, polish_evals)`` for :func:`crashrecon.reconstruct.reconstruct` so that
    its search (CMA-ES and polish, without the momentum seed) runs at most ``budget``
    simulations: the optimizer may finish the population it started (at most the largest
    population of its restarts) and Nelder-Mead its simplex step (n + 1) past its limits,
    so that margin is kept free; the polish takes at most a quarter of the budget."""
    polish = min(polish_evals, budget // 4)
    population = 4 + int(3 * math.log(max(n_params, 2)))
    margin = int(round(population * 1.5 ** restarts)) + n_params + 2
    return max(budget - polish - margin, 1), polish


#: δ_T above which the page warns before a fit is applied (and the API says so): a fit
#: that misses the evidence by more than this is not a reconstruction of it.
FIT_WARNING_DELTA_T = 0.20


def _fit_quality(delta_t: float | None, items: list[dict[str, Any]]) -> dict[str, Any]:
    """Whether a fit warrants a warning before it is applied: its trajectory error
    ``delta_T`` (a fraction) above :data:`FIT_WARNING_DELTA_T`, or an evidence item outside
    its tolerance; the message gives the figures."""
    percent = delta_t * 100 if delta_t is not None and math.isfinite(delta_t) else None
    missed = [it for it in items if it.get("within_tolerance") is False]
    reasons = []
    if percent is not None and delta_t > FIT_WARNING_DELTA_T:
        reasons.append(f"trajectory error δ_T = {percent:.1f} % (above {FIT_WARNING_DELTA_T * 100:.0f} %)")
    if missed:
        names = ", ".join(f"{it.get('path')}" + (f" ({it['normalised_error']:.1f} × tolerance)" if it.get("normalised_error") is not None else "")
                          for it in missed[:4])
        reasons.append(f"{len(missed)} of {len(items)} evidence items outside their tolerance: {names}" + (" …" if len(missed) > 4 else ""))
    message = ("the fit misses the evidence: " + "; ".join(reasons) + ". Check the evidence, the free parameters "
               "and their bounds, or a larger budget, before applying it") if reasons else None
    return {"warn": bool(reasons), "delta_T_percent": percent, "threshold_percent": FIT_WARNING_DELTA_T * 100,
            "missed": len(missed), "message": message}


def _text_of(body: dict[str, Any]) -> str | None:
    """The YAML text a request sent (``text`` with format yaml), else ``None``."""
    text = body.get("text") if "case" not in body else None
    return text if isinstance(text, str) and body.get("format", "yaml") == "yaml" else None


def _from_workspace(exc: WorkspaceError) -> ApiError:
    return ApiError(exc.status, exc.code, exc.message, [Problem("path", exc.message)])


def _engine():
    try:
        from .. import engine
    except ImportError as exc:
        raise ApiError(503, "engine_unavailable",
                       f"the compiled engine crashrecon._core is not available ({exc}); build it with `pip install -e .`") from None
    return engine


def _refuse_surrogates(data: Any) -> None:
    """422 when the case data (loaded from YAML text) holds a lone UTF-16 surrogate."""
    found = lone_surrogate(data)
    if found is not None:
        problem = Problem(*found)
        raise ApiError(422, "invalid_case", str(problem), [problem])


def _require_object(body: Any) -> dict[str, Any]:
    if not isinstance(body, dict):
        raise ApiError(400, "bad_request", "the request body must be a JSON object")
    return body


def _bounded_int(body: dict[str, Any], key: str, default: int, low: int, high: int, where: str) -> int:
    value = body.get(key, default)
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, int):
        raise ApiError(400, "bad_request", f"`{where}.{key}` must be a whole number",
                       [Problem(f"{where}.{key}", f"must be a whole number, got {json.dumps(value)[:40]}")])
    if not low <= value <= high:
        raise ApiError(400, "bad_request", f"`{where}.{key}` must lie in {low} … {high}",
                       [Problem(f"{where}.{key}", f"must be between {low} and {high}, got {value}")])
    return value


class Api:
    """The endpoints, bound to one workspace folder."""

    def __init__(self, workspace: Workspace, initial_case: str | None = None, *, max_running_jobs: int = 1,
                 request_seconds: float | None = None):
        from ..vehicles import load_database

        self.workspace = workspace
        self.initial_case = initial_case
        #: the engine time one request may use (``/api/simulate``, ``/api/report``)
        self.request_seconds = float(request_seconds if request_seconds is not None else LIMITS["request_seconds"])
        self.jobs = JobManager(max_running=max_running_jobs)
        self.vehicle_db = load_database()
        self._upload_lock = threading.Lock()
        # the first case parse loads the unit registry (~0.5 s): do it before the page asks,
        # and let requests wait for it rather than build the registry a second time
        self._warm = threading.Event()
        # numpy before any thread starts: a first import running in a request thread shows a
        # half-initialised module in sys.modules to code elsewhere that looks there
        import numpy  # noqa: F401

        threading.Thread(target=self._warm_up, name="crashrecon-warm-up", daemon=False).start()

    def _warm_up(self) -> None:
        from ..case import parse_case

        try:
            parse_case({"schema": "crashrecon/1", "vehicles": [{"mass": "1 t", "cg_to_front_axle": 1, "wheelbase": 2,
                        "track_front": 1, "track_rear": 1, "length": 4, "width": 2, "front_overhang": 1,
                        "initial": {"x": "0 m", "y": 0, "heading": "0 deg", "speed": "1 km/h"}}]},
                       vehicle_db=self.vehicle_db)
        except Exception:  # warming up is an optimisation only
            pass
        finally:
            self._warm.set()
        try:  # the studies' modules (SciPy among them), so that the first study starts at once
            from ..sensitivity import oat, study, uncertainty  # noqa: F401
        except Exception:
            pass
        try:  # and the reconstruction's (CMA-ES takes a second or more): an import cannot be cancelled
            import cma  # noqa: F401

            from .. import colm, plausibility  # noqa: F401
            from .. import optimize, reconstruct  # noqa: F401
        except Exception:
            pass

    # ----------------------------------------------------------------------------------
    # cases
    # ----------------------------------------------------------------------------------

    def _case_data(self, body: dict[str, Any], what: str = "case") -> tuple[Any, str | None]:
        """The raw case of a request (``case`` object or ``text`` YAML) and its source path."""
        source = body.get("source")
        if source is not None and not isinstance(source, str):
            raise ApiError(400, "bad_request", "`source` must be a string (the case's workspace path)")
        if "case" in body:
            data = body["case"]
            if not isinstance(data, dict):
                raise ApiError(422, "invalid_case", "invalid case",
                               [Problem("", "a case must be a mapping (key: value) at the top level")])
            try:
                return json_safe(data), source
            except (ValueError, RecursionError) as exc:
                raise ApiError(422, "invalid_case", "invalid case", [Problem("", str(exc))]) from None
        if "text" in body:
            text = body["text"]
            fmt = body.get("format", "yaml")
            if not isinstance(text, str) or fmt not in ("yaml", "json"):
                raise ApiError(400, "bad_request", "`text` must be a string and `format` yaml or json")
            data, refused = read_raw_checked(text, fmt)
            if refused is not None:
                raise ApiError(422, "invalid_case", refused, [Problem("", refused)], {"case": None})
            if data is None:
                self._parse(None, source, text=text, fmt=fmt)  # raises with the loader's message
            _refuse_surrogates(data)
            return data, source
        raise ApiError(400, "bad_request", f"give the {what} as `case` (an object) or `text` (YAML)")

    def _parse(self, data: Any, source: str | None, *, text: str | None = None, fmt: str = "yaml"):
        from ..case import loads_case, parse_case

        self._warm.wait(timeout=60)
        try:
            if text is not None:
                return loads_case(text, fmt=fmt, source=source, vehicle_db=self.vehicle_db)
            return parse_case(data, vehicle_db=self.vehicle_db, source=source)
        except CaseError as exc:
            raise ApiError(422, "invalid_case", exc.render(), exc.problems, {"case": data}) from None
        except CrashreconError as exc:
            raise ApiError(422, "invalid_case", str(exc), [Problem("", str(exc))], {"case": data}) from None

    def _compile(self, case: Any, data: Any):
        from ..compile import compile_with_origins, validate_spec

        spec, origins = compile_with_origins(case)
        try:
            validate_spec(spec, origins, case.source)
        except CaseError as exc:
            raise ApiError(422, "invalid_case", exc.render(), exc.problems, {"case": data}) from None
        return spec, origins

    def _simulate_case(self, case: Any, data: Any, cancel: Any = None) -> tuple[dict[str, Any], Any, dict[str, Any]]:
        """Compile and simulate, within the request's time budget; ``cancel``: the
        request's token (cancelled when its client leaves)."""
        from ..compile import _model_error_parts
        from ..evidence import evaluate_evidence

        spec, origins = self._compile(case, data)
        engine = _engine()
        try:
            result = engine.simulate(spec, cancel=cancel, time_budget_s=self.request_seconds)
        except engine.Cancelled as exc:
            if exc.reason != "time_budget":
                raise ClientGone from None
            steps = spec.get("options", {}).get("t_max", 0) / max(spec.get("options", {}).get("dt", 1), 1e-12)
            message = (f"the simulation was stopped after {self.request_seconds:g} s, the time one request may use "
                       f"(it runs up to {steps:,.0f} steps: t_max / dt); shorten simulation.t_max or lengthen "
                       "simulation.dt, or run it with `crashrecon simulate`, which has no such limit")
            raise ApiError(503, "time_budget", message, [Problem("simulation", message)], {"case": data}) from None
        except Exception as exc:
            parts = _model_error_parts(exc)
            if parts is None:
                raise
            problem = Problem(origins.case_path(parts[0]), parts[1])
            raise ApiError(422, "invalid_case", str(problem), [problem], {"case": data}) from None
        return spec, result, evaluate_evidence(case, result)

    def _edited(self, body: dict[str, Any], data: Any) -> Any:
        edits = body.get("edits")
        if edits is None:
            return data
        try:
            return apply_edits(data, edits)
        except EditError as exc:
            raise ApiError(400, "bad_edit", exc.message, [Problem(exc.path, exc.message)]) from None

    def info(self, query: dict[str, str], body: Any) -> Reply:
        """``GET /api/info``."""
        version = None
        try:
            version = _engine().version()
        except ApiError:
            pass
        try:
            from ..reconstruct import reconstruct  # noqa: F401

            can_reconstruct = True
        except ImportError:
            can_reconstruct = False
        try:
            from ..sensitivity import run_oat  # noqa: F401

            can_study = True
        except ImportError:
            can_study = False
        return Reply({
            "engine_version": version,
            "workspace": str(self.workspace.root),
            "case": self.initial_case,
            "limits": LIMITS,
            "analyses": {"reconstruct": can_reconstruct, "sensitivity": can_study, "uncertainty": can_study},
        })

    def files(self, query: dict[str, str], body: Any) -> Reply:
        """``GET /api/files``."""
        return Reply(self.workspace.list_files())

    def vehicles(self, query: dict[str, str], body: Any) -> Reply:
        """``GET /api/vehicles``: the records of the vehicle database a case's ``model`` may
        name (id, name, class, make, model, years and the values it gives, as written), and
        the files that could not be read."""
        self._warm.wait(timeout=60)
        records, problems = [], []
        for vehicle_id in self.vehicle_db.ids():
            try:
                r = self.vehicle_db.get(vehicle_id)
            except CrashreconError as exc:
                problems.append({"path": vehicle_id, "message": str(exc)})
                continue
            records.append({"id": r.id, "name": r.name, "class": r.vehicle_class, "make": r.make, "model": r.model,
                            "years": list(r.years) if r.years else None, "values": json_safe(r.case_values())})
        return Reply({"vehicles": records, "problems": problems})

    def quantity(self, query: dict[str, str], body: Any) -> Reply:
        """``GET /api/quantity?text=32.8 ft&kind=length``: the SI value of a typed quantity,
        read by the case file's unit edge (a bare number is SI); 400 with its message if it
        cannot be read."""
        from ..units import KINDS, UnitError, to_si

        text, kind = query.get("text"), query.get("kind", "length")
        if kind not in KINDS:
            raise ApiError(400, "bad_request", f"`kind` must be one of {', '.join(KINDS)}, got {kind[:40]!r}",
                           [Problem("kind", f"unknown kind {kind[:40]!r}")])
        if not text or len(text) > 200:
            raise ApiError(400, "bad_request", "`text` must be a quantity such as `10 m` (at most 200 characters)",
                           [Problem("text", "required, at most 200 characters")])
        try:
            value = to_si(text.strip(), kind)
        except (UnitError, ValueError, TypeError) as exc:
            raise ApiError(400, "bad_quantity", f"{text[:40]!r}: {exc}", [Problem("text", str(exc))]) from None
        if not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ApiError(400, "bad_quantity", f"{text[:40]!r} is not a finite {kind}", [Problem("text", "not finite")])
        return Reply({"text": text, "kind": kind, "value": float(value)})

    def get_case(self, query: dict[str, str], body: Any) -> Reply:
        """``GET /api/case?path=``: the file's text, raw data, problems and workspace state."""
        try:
            path = self.workspace.resolve(query.get("path"), CASE_SUFFIXES)
        except WorkspaceError as exc:
            raise _from_workspace(exc) from None
        rel = self.workspace.relative(path)
        if path.stat().st_size > LIMITS["json_body_bytes"]:
            raise ApiError(413, "too_large", f"{rel} is larger than {LIMITS['json_body_bytes']} bytes")
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise ApiError(422, "invalid_case", "not a text file (UTF-8 expected)",
                           [Problem("", "not a text file (UTF-8 expected)")]) from None
        fmt = "json" if path.suffix.lower() == ".json" else "yaml"
        data, refused = read_raw_checked(text, fmt)
        problems: list[Problem] = []
        found = lone_surrogate(data)
        if refused is not None:
            problems = [Problem("", refused)]
        elif found is not None:
            # data the page could not send back: the page shows the text and the problem
            data, problems = None, [Problem(*found)]
        else:
            try:
                self._parse(None, rel, text=text, fmt=fmt)
            except ApiError as exc:
                problems = exc.problems
        return Reply({
            "path": rel,
            "format": fmt,
            "text": text,
            "case": data,
            "valid": not problems,
            "problems": _problems_json(problems, text if fmt == "yaml" else None),
            "workspace": self._underlay_of_case(data, rel) or self._read_sidecar(rel),
        })

    def validate(self, query: dict[str, str], body: Any) -> Reply:
        """``POST /api/validate``: ``{"valid", "problems"}`` (schema and core model checks)."""
        body = _require_object(body)
        data = None
        text = _text_of(body)
        render = body.get("render", False)
        if not isinstance(render, bool):
            raise ApiError(400, "bad_request", "`render` must be true or false")
        header = self._header(body, None)
        try:
            data, source = self._case_data(body)
            data = self._edited(body, data)
            case = self._parse(data, source)
            self._compile(case, data)
        except ApiError as exc:
            if exc.code != "invalid_case":
                raise
            out = {"valid": False, "problems": _problems_json(exc.problems, text), "case": data}
            if render and isinstance(data, dict):
                out["text"] = dump_case_yaml(data, header)
            return Reply(out)
        out = {"valid": True, "problems": [], "case": data}
        if render:
            out["text"] = dump_case_yaml(data, header)
        return Reply(out)

    def _header(self, body: dict[str, Any], target: Path | None) -> str:
        """The comment block a written case starts with: the request's ``header``, else the
        leading comments of the case it was opened from (``source``), else of ``target``
        (the file it overwrites)."""
        if "header" in body and body["header"] is not None:
            problem = header_problem(body["header"])
            if problem is not None:
                raise ApiError(400, "bad_request", f"`header` {problem}", [Problem("header", problem)])
            return body["header"]
        candidates: list[Path] = []
        source = body.get("source")
        if isinstance(source, str):
            try:
                candidates.append(self.workspace.resolve(source, CASE_SUFFIXES))
            except WorkspaceError:
                pass
        if target is not None:
            candidates.append(target)
        for path in candidates:
            if path.exists() and path.is_file() and path.stat().st_size <= LIMITS["json_body_bytes"]:
                try:
                    return leading_comments(path.read_text(encoding="utf-8"))
                except (OSError, UnicodeDecodeError):
                    continue
        return ""

    def simulate(self, query: dict[str, str], body: Any, cancel: Any = None) -> Reply:
        """``POST /api/simulate``: apply ``edits``, validate, simulate, compare the evidence.
        ``cancel``: a token that stops the engine (the server cancels it when the client
        leaves); the run has :attr:`request_seconds`."""
        from ..case import case_to_dict
        from .compact import compact_result

        body = _require_object(body)
        try:
            data, source = self._case_data(body)
            data = self._edited(body, data)
            case = self._parse(data, source)
            spec, result, evidence = self._simulate_case(case, data, cancel)
        except ApiError as exc:
            exc.text = _text_of(body)
            raise
        return Reply({
            "case": data,
            "normalised": case_to_dict(case),
            "problems": [],
            "result": compact_result(case, spec, result, evidence),
        })

    def save(self, query: dict[str, str], body: Any) -> Reply:
        """``POST /api/save``: write the case (YAML as the CLI reads it) and its workspace state."""
        body = _require_object(body)
        try:
            path = self.workspace.resolve(body.get("path"), CASE_SUFFIXES, must_exist=False)
        except WorkspaceError as exc:
            raise _from_workspace(exc) from None
        rel = self.workspace.relative(path)
        data, _ = self._case_data(body)
        data = self._edited(body, data)
        sidecar = None
        if "workspace" in body:
            # the page's underlay goes into the case's `underlay` section
            sidecar = self._check_sidecar(body["workspace"])
            data = self._with_underlay(data, sidecar, rel)
        problems: list[Problem] = []
        try:
            self._compile(self._parse(data, rel), data)
        except ApiError as exc:
            problems = exc.problems
        allow_invalid = body.get("allow_invalid", False)
        if not isinstance(allow_invalid, bool):
            raise ApiError(400, "bad_request", "`allow_invalid` must be true or false")
        if problems and not allow_invalid:
            raise ApiError(422, "invalid_case", "the case is not valid; not saved (set allow_invalid to save anyway)",
                           problems, {"case": data})
        header = self._header(body, path)
        if path.suffix.lower() == ".json":
            text = json.dumps(data, indent=2, ensure_ascii=False, allow_nan=False) + "\n"
        else:
            text = dump_case_yaml(data, header)
        from ..output.atomic import write_text_atomic

        if path.exists() and not path.is_file():
            raise ApiError(400, "not_a_file", f"not a file: {rel}")
        write_text_atomic(path, text)
        if "workspace" in body:
            # an old sidecar of this case (before the underlay was stored in the case) is
            # superseded by the case's own `underlay` section
            try:
                side = self.workspace.resolve(sidecar_path(rel), (".json",), must_exist=False)
                if side.is_file():
                    side.unlink()
            except (WorkspaceError, OSError):
                pass
        workspace = sidecar or {}
        if "workspace" not in body:
            workspace = self._underlay_of_case(data, rel) or {}
        return Reply({"path": rel, "text": text, "bytes": len(text.encode("utf-8")), "valid": not problems,
                      "problems": _problems_json(problems), "case": data, "workspace": workspace})

    # ----------------------------------------------------------------------------------
    # workspace state: the underlay, stored in the case's `underlay` section
    # ----------------------------------------------------------------------------------

    def _underlay_of_case(self, data: Any, case_rel: str) -> dict[str, Any] | None:
        """The page's underlay state (SI, image relative to the workspace) from the case's
        ``underlay`` section; ``None`` if it has none, it is invalid or its image lies
        outside the workspace."""
        from pydantic import ValidationError

        from ..case import Underlay

        raw = data.get("underlay") if isinstance(data, dict) else None
        if not isinstance(raw, dict):
            return None
        try:
            u = Underlay.model_validate(raw)
        except (ValidationError, ValueError, TypeError):
            return None
        parent = str(PurePosixPath(case_rel).parent)
        image = posixpath.normpath(posixpath.join(parent, u.image) if parent != "." else u.image)
        try:
            self.workspace.resolve(image, IMAGE_SUFFIXES, must_exist=False)
        except WorkspaceError:
            return None
        out: dict[str, Any] = {"image": image, "x": float(u.offset[0]), "y": float(u.offset[1]),
                               "scale": float(u.metres_per_pixel()), "rotation": float(u.rotation),
                               "opacity": float(u.opacity)}
        if u.scale_points is not None:
            out["scale_points"] = {"pixels": [list(map(float, p)) for p in u.scale_points.pixels],
                                   "distance": float(u.scale_points.distance)}
        return {"underlay": out}

    def _with_underlay(self, data: Any, sidecar: dict[str, Any] | None, case_rel: str) -> Any:
        """A copy of ``data`` whose ``underlay`` section holds the page's underlay (removed
        when there is none). Values the file already gives are kept as written."""
        from ..units import to_si
        from .casefile import format_quantity

        if not isinstance(data, dict):
            return data
        out = dict(data)
        if not sidecar:
            out.pop("underlay", None)
            return out
        u = sidecar["underlay"]
        old = out.get("underlay") if isinstance(out.get("underlay"), dict) else {}

        def keep(raw: Any, value: float, kind: str) -> Any:
            if raw is not None and not isinstance(raw, (bool, list, dict)):
                try:
                    if math.isclose(to_si(raw, kind), value, rel_tol=1e-9, abs_tol=1e-12):
                        return raw
                except Exception:  # noqa: BLE001 - an unreadable old value is replaced
                    pass
            return None

        def quantity(raw: Any, value: float, kind: str) -> Any:
            kept = keep(raw, value, kind)
            return kept if kept is not None else format_quantity(value, kind, raw)

        parent = str(PurePosixPath(case_rel).parent)
        section: dict[str, Any] = {"image": posixpath.relpath(u["image"], parent) if parent != "." else u["image"]}
        points = u.get("scale_points")
        old_points = old.get("scale_points") if isinstance(old.get("scale_points"), dict) else {}
        if points and math.isclose(points["distance"] / math.dist(*points["pixels"]), u["scale"], rel_tol=1e-3):
            section["scale_points"] = {"pixels": [[round(c, 2) for c in p] for p in points["pixels"]],
                                       "distance": quantity(points.get("distance_text") or old_points.get("distance"),
                                                            points["distance"], "length")}
        else:
            kept = keep(old.get("scale"), u["scale"], "length")
            if kept is not None:
                section["scale"] = kept
            elif isinstance(old.get("scale"), (int, float)) and not isinstance(old.get("scale"), bool):
                section["scale"] = float(f"{u['scale']:.9g}")
            else:
                section["scale"] = f"{u['scale'] * 1000:.6g} mm"
        old_offset = old.get("offset") if isinstance(old.get("offset"), list) and len(old["offset"]) == 2 else [None, None]
        section["offset"] = [quantity(old_offset[0], u["x"], "length"), quantity(old_offset[1], u["y"], "length")]
        section["rotation"] = quantity(old.get("rotation"), u["rotation"], "angle")
        section["opacity"] = quantity(old.get("opacity"), u["opacity"], "dimensionless")
        out["underlay"] = section
        return out

    def _check_sidecar(self, value: Any) -> dict[str, Any] | None:
        """The page's workspace state, checked: ``{"underlay": {...}}`` or empty."""
        if value is None or value == {}:
            return None
        if not isinstance(value, dict) or set(value) - {"underlay"}:
            raise ApiError(400, "bad_request", "`workspace` must be an object with an `underlay` entry",
                           [Problem("workspace", "allowed keys: underlay")])
        underlay = value.get("underlay")
        if underlay is None:
            return None
        if not isinstance(underlay, dict):
            raise ApiError(400, "bad_request", "`workspace.underlay` must be an object",
                           [Problem("workspace.underlay", "must be an object")])
        out: dict[str, Any] = {}
        try:
            self.workspace.resolve(underlay.get("image"), IMAGE_SUFFIXES)
        except WorkspaceError as exc:
            raise ApiError(exc.status if exc.status != 404 else 400, exc.code, exc.message,
                           [Problem("workspace.underlay.image", exc.message)]) from None
        out["image"] = underlay["image"]
        ranges = {"x": (-1e6, 1e6, 0.0), "y": (-1e6, 1e6, 0.0), "scale": (1e-6, 1e3, 0.05),
                  "rotation": (-100.0, 100.0, 0.0), "opacity": (0.0, 1.0, 0.5)}
        for key, (low, high, default) in ranges.items():
            v = underlay.get(key, default)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not low <= v <= high:
                raise ApiError(400, "bad_request", f"`workspace.underlay.{key}` must be a number in {low} … {high}",
                               [Problem(f"workspace.underlay.{key}", f"must be a number between {low} and {high}")])
            out[key] = float(v)
        points = underlay.get("scale_points")
        if points is not None:
            text = points.get("distance_text") if isinstance(points, dict) else None
            ok = (isinstance(points, dict) and set(points) - {"distance_text"} == {"pixels", "distance"}
                  and (text is None or (isinstance(text, str) and 0 < len(text) <= 60))
                  and isinstance(points["pixels"], list) and len(points["pixels"]) == 2
                  and all(isinstance(p, list) and len(p) == 2 and all(
                      isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c) and abs(c) <= 1e6 for c in p)
                      for p in points["pixels"])
                  and isinstance(points["distance"], (int, float)) and not isinstance(points["distance"], bool)
                  and math.isfinite(points["distance"]) and 0 < points["distance"] <= 1e6)
            if not ok or points["pixels"][0] == points["pixels"][1]:
                raise ApiError(400, "bad_request", "`workspace.underlay.scale_points` must be {pixels: [[x1, y1], [x2, y2]], distance: m}",
                               [Problem("workspace.underlay.scale_points", "must be {pixels: [[x1, y1], [x2, y2]] (two different image points), distance: metres > 0}")])
            out["scale_points"] = {"pixels": [[float(c) for c in p] for p in points["pixels"]], "distance": float(points["distance"])}
            if text is not None:
                out["scale_points"]["distance_text"] = text
        extra = set(underlay) - set(ranges) - {"image", "scale_points"}
        if extra:
            raise ApiError(400, "bad_request", f"unknown key(s) in `workspace.underlay`: {', '.join(sorted(extra))}",
                           [Problem(f"workspace.underlay.{sorted(extra)[0]}", "unknown key")])
        return {"underlay": out}

    def _read_sidecar(self, case_rel: str) -> dict[str, Any]:
        try:
            side = self.workspace.resolve(sidecar_path(case_rel), (".json",))
            return self._check_sidecar(json.loads(side.read_text(encoding="utf-8"))) or {}
        except (WorkspaceError, ApiError, ValueError, OSError, RecursionError):
            return {}

    # ----------------------------------------------------------------------------------
    # files: images and reports
    # ----------------------------------------------------------------------------------

    def get_file(self, query: dict[str, str], body: Any) -> Reply:
        """``GET /api/file?path=``: an underlay image from the workspace."""
        try:
            path = self.workspace.resolve(query.get("path"), IMAGE_SUFFIXES)
        except WorkspaceError as exc:
            raise _from_workspace(exc) from None
        if path.stat().st_size > LIMITS["upload_bytes"]:
            raise ApiError(413, "too_large", f"image larger than {LIMITS['upload_bytes']} bytes")
        return Reply(raw=path.read_bytes(), content_type=_IMAGE_TYPES[path.suffix.lower()])

    def upload(self, query: dict[str, str], body: bytes) -> Reply:
        """``POST /api/upload?name=``: store a PNG/JPEG underlay under ``underlays/``."""
        name = query.get("name") or "underlay"
        if not isinstance(body, (bytes, bytearray)) or not body:
            raise ApiError(400, "bad_request", "the request body must be the image bytes")
        if body[:8] == b"\x89PNG\r\n\x1a\n":
            suffix = ".png"
        elif body[:3] == b"\xff\xd8\xff":
            suffix = ".jpg"
        else:
            raise ApiError(415, "unsupported_media_type", "only PNG and JPEG images can be used as underlays")
        stem = _SAFE_NAME.sub("-", PurePosixPath(name.replace("\\", "/")).stem).strip("-.")[:60] or "underlay"
        folder = self.workspace.root / _UPLOAD_DIR
        with self._upload_lock:
            if folder.is_symlink() or (folder.exists() and not folder.is_dir()):
                raise ApiError(409, "conflict", f"`{_UPLOAD_DIR}` in the workspace is not a plain folder")
            folder.mkdir(exist_ok=True)
            target = folder / f"{stem}{suffix}"
            n = 1
            while target.exists():
                if target.is_file() and target.read_bytes() == bytes(body):
                    break
                target = folder / f"{stem}-{n}{suffix}"
                n += 1
                if n > 999:
                    raise ApiError(409, "conflict", "too many underlays with this name")
            rel = f"{_UPLOAD_DIR}/{target.name}"
            self.workspace.resolve(rel, IMAGE_SUFFIXES, must_exist=False)
            if not target.exists():
                from ..output.atomic import write_bytes_atomic

                write_bytes_atomic(target, bytes(body))
        return Reply({"path": rel, "bytes": len(body)}, status=201)

    def report(self, query: dict[str, str], body: Any, cancel: Any = None) -> Reply:
        """``POST /api/report``: write the HTML report of the case into the workspace
        (``cancel`` and the time budget as for :meth:`simulate`)."""
        from ..case import applied_defaults, case_hash
        from ..output import write_report

        body = _require_object(body)
        data, source = self._case_data(body)
        data = self._edited(body, data)
        out = body.get("path")
        if out is None:
            stem = PurePosixPath(source).stem if isinstance(source, str) and source else "case"
            parent = str(PurePosixPath(source).parent) if isinstance(source, str) and source else "."
            out = f"{stem}-report.html" if parent == "." else f"{parent}/{stem}-report.html"
        try:
            target = self.workspace.resolve(out, (".html",), must_exist=False)
        except WorkspaceError as exc:
            raise _from_workspace(exc) from None
        if target.exists() and not target.is_file():
            raise ApiError(400, "not_a_file", f"not a file: {out}")
        case = self._parse(data, source)
        spec, result, evidence = self._simulate_case(case, data, cancel)
        engine = _engine()
        write_report(case, spec, result, target, evidence=evidence["items"], engine_version=engine.version(),
                     case_sha256=case_hash(case), applied_defaults=applied_defaults(case))
        rel = self.workspace.relative(target)
        return Reply({"path": rel, "url": f"/api/report?path={rel}"}, status=201)

    def get_report(self, query: dict[str, str], body: Any) -> Reply:
        """``GET /api/report?path=``: a report page written by ``POST /api/report``."""
        try:
            path = self.workspace.resolve(query.get("path"), (".html",))
        except WorkspaceError as exc:
            raise _from_workspace(exc) from None
        if path.stat().st_size > 64 * 1024 * 1024:
            raise ApiError(413, "too_large", "report too large")
        return Reply(raw=path.read_bytes(), content_type="text/html; charset=utf-8",
                     headers={"Content-Security-Policy": "default-src 'none'; img-src data:; style-src 'unsafe-inline'"})

    # ----------------------------------------------------------------------------------
    # analyses
    # ----------------------------------------------------------------------------------

    def start_reconstruct(self, query: dict[str, str], body: Any) -> Reply:
        """``POST /api/reconstruct``: start fitting the case's ``free`` parameters."""
        try:
            from ..reconstruct import reconstruct
        except ImportError:
            raise ApiError(501, "not_available", "the reconstruction package is not available") from None
        body = _require_object(body)
        data, source = self._case_data(body)
        data = self._edited(body, data)
        options = body.get("options") or {}
        if not isinstance(options, dict):
            raise ApiError(400, "bad_request", "`options` must be an object")
        unknown = set(options) - {"max_evals", "seed", "restarts", "polish_evals", "colm"}
        if unknown:
            raise ApiError(400, "bad_request", f"unknown option(s): {', '.join(sorted(unknown))}",
                           [Problem(f"options.{sorted(unknown)[0]}", "unknown option")])
        max_evals = _bounded_int(options, "max_evals", 3000, 10, LIMITS["reconstruct_max_evals"], "options")
        seed = _bounded_int(options, "seed", 0, 0, 2**31 - 1, "options")
        restarts = _bounded_int(options, "restarts", 2, 0, 5, "options")
        polish_evals = _bounded_int(options, "polish_evals", 400, 0, 5000, "options")
        use_colm = options.get("colm", True)
        if not isinstance(use_colm, bool):
            raise ApiError(400, "bad_request", "`options.colm` must be true or false",
                           [Problem("options.colm", "must be true or false")])
        case = self._parse(data, source)
        spec, _ = self._compile(case, data)
        from ..reconstruct import resolve_free

        try:
            params = resolve_free(case, spec)
        except CaseError as exc:
            raise ApiError(422, "invalid_case", exc.render(), exc.problems, {"case": data}) from None
        budget = max_evals
        search_evals, polish_evals = _search_split(budget, polish_evals, len(params), restarts)

        def work(job) -> dict[str, Any]:
            def progress(point) -> None:
                job.progress(point.evaluations, float(point.best), str(point.phase))

            job.progress(0, None, "momentum (COLM) seed" if use_colm else "starting")
            # extend=1: no restarts past the budget when the fit still misses the evidence
            fit = reconstruct(case, seed=seed, max_evals=search_evals, restarts=restarts, use_colm=use_colm,
                              polish_evals=polish_evals, polish="nelder-mead" if polish_evals else None,
                              extend=1.0, progress=progress, cancel=job.token)
            return self._fit_payload(fit, data, budget)

        def on_error(exc: BaseException) -> dict[str, Any] | None:
            if isinstance(exc, CaseError):
                return {"error": "invalid_case", "message": exc.render(), "problems": _problems_json(exc.problems)}
            if isinstance(exc, CrashreconError):
                return {"error": "failed", "message": str(exc), "problems": []}
            return None

        try:
            job = self.jobs.start("reconstruct", budget, work, on_error)
        except JobLimitError as exc:
            raise ApiError(409, "busy", str(exc)) from None
        return Reply({"job": job.snapshot()}, status=202)

    # sensitivity and uncertainty studies ------------------------------------------------

    def _study_case(self, body: dict[str, Any], allowed: set[str], cancel: Any = None) -> tuple[Any, Any, dict[str, Any]]:
        """The case of a study request (parsed, compiled, prepared: its reference
        simulation) and its checked options object. The reference is simulated first within
        the request's time budget (``cancel``: the request's token), so that a case too long
        to simulate is refused (503) before the study's own, unbudgeted, run of it; a
        simulation is deterministic, so that run takes as long."""
        try:
            from ..sensitivity.study import prepare_case
        except ImportError:
            raise ApiError(501, "not_available", "the sensitivity package is not available") from None
        data, source = self._case_data(body)
        data = self._edited(body, data)
        options = body.get("options") or {}
        if not isinstance(options, dict):
            raise ApiError(400, "bad_request", "`options` must be an object")
        unknown = set(options) - allowed
        if unknown:
            raise ApiError(400, "bad_request", f"unknown option(s): {', '.join(sorted(unknown))}",
                           [Problem(f"options.{sorted(unknown)[0]}", "unknown option")])
        case = self._parse(data, source)
        self._simulate_case(case, data, cancel)
        try:
            prepared = prepare_case(case, reference="case", name=case.name or "case")
        except CaseError as exc:
            raise ApiError(422, "invalid_case", exc.render(), exc.problems, {"case": data}) from None
        except CrashreconError as exc:
            raise ApiError(422, "invalid_case", str(exc), [Problem("", str(exc))], {"case": data}) from None
        return data, prepared, options

    @staticmethod
    def _study_error(exc: BaseException) -> dict[str, Any] | None:
        if isinstance(exc, CaseError):
            return {"error": "invalid_case", "message": exc.render(), "problems": _problems_json(exc.problems)}
        if isinstance(exc, (CrashreconError, RuntimeError)):
            return {"error": "failed", "message": str(exc), "problems": []}
        return None

    def start_sensitivity(self, query: dict[str, str], body: Any, cancel: Any = None) -> Reply:
        """``POST /api/sensitivity``: start a one-at-a-time study (study B's parameters)."""
        body = _require_object(body)
        data, prepared, options = self._study_case(body, {"levels", "only"}, cancel)
        from ..sensitivity.execution import ExecutionConfig, Runner
        from ..sensitivity.oat import run_oat
        from ..sensitivity.parameters import STUDY_B_KEYS
        from ..sensitivity.study import Study, study_parameters

        levels = _bounded_int(options, "levels", 5, 3, LIMITS["sensitivity_levels"], "options")
        only = options.get("only")
        if only is not None:
            if not isinstance(only, list) or not only or not all(isinstance(k, str) for k in only):
                raise ApiError(400, "bad_request", "`options.only` must be a non-empty list of parameter keys",
                               [Problem("options.only", "must be a non-empty list of study-B parameter keys")])
            bad = [k for k in only if k not in STUDY_B_KEYS]
            if bad:
                raise ApiError(400, "bad_request", f"unknown parameter(s): {', '.join(bad[:5])}",
                               [Problem("options.only", f"unknown study-B parameter {bad[0][:40]!r} (known: {', '.join(STUDY_B_KEYS)})")])
        params = study_parameters(Study(levels=levels, only=list(only) if only else None))
        total = 0
        for p in params:
            if p.why_not(prepared.spec, prepared.frame):
                continue
            extra = 1 if p.approximation(prepared.spec, prepared.frame) and p.neutral is not None else 0
            total += levels + extra
        if total == 0:
            problem = Problem("", "none of the chosen study-B parameters applies to this case (it needs an impact)")
            raise ApiError(422, "invalid_case", problem.message, [problem], {"case": data})

        def work(job) -> dict[str, Any]:
            import time as _time

            t0 = _time.perf_counter()
            holder: dict[str, Any] = {}

            def progress(done: int, n: int, label: str) -> None:
                runner = holder.get("runner")
                before = runner.stats.samples if runner is not None else 0
                job.progress(before + done, None, label.split(": ", 1)[-1])

            runner = Runner(ExecutionConfig(chunk_size=64, progress=progress))
            holder["runner"] = runner
            with runner:
                job.progress(0, None, "starting")
                result = run_oat([prepared], params, levels=levels, runner=runner)
            return self._oat_payload(result, prepared, runner.stats.samples, _time.perf_counter() - t0)

        try:
            job = self.jobs.start("sensitivity", total, work, self._study_error)
        except JobLimitError as exc:
            raise ApiError(409, "busy", str(exc)) from None
        return Reply({"job": job.snapshot()}, status=202)

    @staticmethod
    def _oat_payload(result: Any, prepared: Any, simulations: int, seconds: float) -> dict[str, Any]:
        from ..output.resultdoc import to_jsonable

        ranking = result.ranking("dT")
        roles = prepared.roles
        names = prepared.vehicle_names
        series = []
        for row in ranking:
            row["mean_V1"] = result.mean_error(row["key"], "dT_V1")
            row["mean_V2"] = result.mean_error(row["key"], "dT_V2")
            for s in result.by_parameter(row["key"]):
                row["failed"] = s.failed
                series.append({"key": row["key"], "title": row["title"], "unit": s.parameter.unit,
                               "x": s.x, "dT": s.errors["dT"], "dT_V1": s.errors["dT_V1"], "dT_V2": s.errors["dT_V2"],
                               "dT_vs_evidence": s.evidence_dT})
        titles = {p.key: p.title for p in result.parameters}
        return to_jsonable({
            "case": prepared.name,
            "reference": prepared.note,
            "levels": result.levels,
            "vehicles": {role: (names[i] if i is not None else None) for role, i in roles.items()},
            "ranking": ranking,
            "series": series,
            "skipped": [{"key": k, "title": titles.get(k, k), "reason": why} for (_, k), why in result.skipped.items()],
            "approximations": [{"key": k, "title": titles.get(k, k), "reason": why} for (_, k), why in result.approximations.items()],
            "simulations": simulations,
            "seconds": round(seconds, 3),
        })

    def start_uncertainty(self, query: dict[str, str], body: Any, cancel: Any = None) -> Reply:
        """``POST /api/uncertainty``: start a Monte Carlo study of the case's uncertain inputs
        and/or the posterior of its impact speeds given the evidence."""
        body = _require_object(body)
        data, prepared, options = self._study_case(body, {"samples", "particles", "seed"}, cancel)
        from ..sensitivity.execution import ExecutionConfig, Runner
        from ..sensitivity.study import Study
        from ..sensitivity.uncertainty import evidence_terms, free_parameters, resolve_inputs, run_monte_carlo, run_posterior

        samples = _bounded_int(options, "samples", 1000, 0, LIMITS["uncertainty_samples"], "options")
        particles = _bounded_int(options, "particles", 200, 0, LIMITS["uncertainty_particles"], "options")
        seed = _bounded_int(options, "seed", 0, 0, 2**31 - 1, "options")
        if particles and particles < 20:
            raise ApiError(400, "bad_request", "`options.particles` must be 0 (no posterior) or at least 20",
                           [Problem("options.particles", f"must be 0 or between 20 and {LIMITS['uncertainty_particles']}, got {particles}")])
        if samples == 0 and particles == 0:
            raise ApiError(400, "bad_request", "nothing to do: `options.samples` and `options.particles` are both 0",
                           [Problem("options.samples", "give samples > 0 (Monte Carlo) or particles > 0 (posterior)")])
        study = Study()
        notes: list[str] = []

        def invalid(exc: CaseError) -> ApiError:
            return ApiError(422, "invalid_case", exc.render(), exc.problems, {"case": data})

        inputs = []
        if samples:
            try:
                inputs = resolve_inputs(prepared, study)
            except CaseError as exc:
                raise invalid(exc) from None
            if not inputs:
                problem = Problem("uncertain", "no uncertain input applies to this case (declare `uncertain` inputs, or give it an impact for study B's defaults)")
                raise ApiError(422, "invalid_case", problem.message, [problem], {"case": data})
        posterior = False
        if particles:
            why = None
            if not prepared.case.free:
                why = "the case declares no free parameters"
            else:
                try:
                    free_parameters(prepared)
                except CaseError as exc:
                    raise invalid(exc) from None
                if not evidence_terms(prepared, study.tolerance_sigmas)[0]:
                    why = "the case has no evidence the posterior can use (rest poses, Δv, impact speeds)"
            if why and not samples:
                problem = Problem("free" if "free" in why else "evidence", f"no posterior of the impact speeds: {why}")
                raise ApiError(422, "invalid_case", problem.message, [problem], {"case": data})
            if why:
                notes.append(f"posterior skipped: {why}")
            posterior = why is None
        # progress: the Monte Carlo's samples, then the posterior's tempering (0 … 1),
        # weighted by an estimate of its simulations
        post_weight = 30 * particles if posterior else 0
        weight = samples + post_weight

        def work(job) -> dict[str, Any]:
            import time as _time

            t0 = _time.perf_counter()
            state = {"phase": "Monte Carlo", "phi": 0.0, "runner": None}

            def fraction(done_mc: int) -> float:
                return (done_mc + state["phi"] * post_weight) / weight

            def on_chunk(done: int, n: int, label: str) -> None:
                runner = state["runner"]
                total_done = (runner.stats.samples if runner is not None else 0) + done
                if state["phase"] == "Monte Carlo":
                    job.progress(total_done, None, "Monte Carlo", fraction(done))
                else:
                    job.progress(total_done, None, state["phase"], fraction(samples))

            def on_stage(phi: float, evaluations: int) -> None:
                state["phi"] = float(phi)
                state["phase"] = f"posterior (tempering {phi:.2f} of 1)"
                runner = state["runner"]
                job.progress(runner.stats.samples if runner is not None else evaluations, None, state["phase"], fraction(samples))

            runner = Runner(ExecutionConfig(chunk_size=128, progress=on_chunk))
            state["runner"] = runner
            mc = post = None
            with runner:
                if samples:
                    mc = run_monte_carlo(prepared, inputs, samples, seed=seed, runner=runner)
                if posterior:
                    state["phase"] = "posterior (tempering 0.00 of 1)"
                    job.progress(runner.stats.samples, None, state["phase"], fraction(samples))
                    post = run_posterior(prepared, study, particles=particles, seed=seed, runner=runner, progress=on_stage)
            simulations = runner.stats.samples
            with job._lock:
                job.total = simulations
            return self._uncertainty_payload(prepared, mc, post, notes, simulations, _time.perf_counter() - t0)

        try:
            job = self.jobs.start("uncertainty", samples + post_weight, work, self._study_error)
        except JobLimitError as exc:
            raise ApiError(409, "busy", str(exc)) from None
        return Reply({"job": job.snapshot()}, status=202)

    @staticmethod
    def _uncertainty_payload(prepared: Any, mc: Any, post: Any, notes: list[str], simulations: int,
                             seconds: float) -> dict[str, Any]:
        import numpy as np

        from ..output.resultdoc import to_jsonable

        def histogram(values: Any, scale: float = 1.0, bins: int = 24) -> dict[str, Any] | None:
            v = np.asarray(values, dtype=float)
            v = v[np.isfinite(v)] * scale
            if not len(v):
                return None
            lo, hi = float(v.min()), float(v.max())
            if hi <= lo:
                lo, hi = lo - 0.5, hi + 0.5
            counts, edges = np.histogram(v, bins=bins, range=(lo, hi))
            return {"edges": edges, "counts": counts}

        out: dict[str, Any] = {"case": prepared.name, "notes": list(notes), "simulations": simulations,
                               "seconds": round(seconds, 3), "monte_carlo": None, "posterior": None}
        if mc is not None:
            outputs = []
            for o in mc.outputs:
                row = o.summary()
                row["histogram"] = histogram(o.values, o.scale)
                outputs.append(row)
            out["monte_carlo"] = {
                "samples": mc.samples,
                "seed": mc.seed,
                "inputs": [{"name": i.name, "source": i.source, "unit": i.unit, "distribution": i.describe()} for i in mc.inputs],
                "outputs": outputs,
                "status": mc.status_counts(),
                "notes": mc.notes,
            }
        if post is not None:
            speeds = []
            for r in post.speed_rows(prepared.vehicle_names):
                r["histogram"] = histogram(post.speeds[r["vehicle"]], 3.6)
                speeds.append(r)
            out["posterior"] = {
                "particles": len(post.smc.theta),
                "distinct": post.smc.unique(),
                "evaluations": post.smc.evaluations,
                "speed_source": post.speed_source,
                "speeds": speeds,
                "parameters": post.parameter_rows(),
                "checks": post.checks,
                "consistent": post.consistent,
                "unused": post.unused,
                "tolerance_sigmas": post.tolerance_sigmas,
                "notes": post.notes,
            }
        return to_jsonable(out)

    def _fit_payload(self, fit: Any, data: Any, budget: int | None = None) -> dict[str, Any]:
        from ..case import case_to_dict
        from ..output.resultdoc import to_jsonable
        from .compact import compact_result

        values = fit.values
        edits = [{"op": "set", "path": p, "value": float(v)} for p, v in values.items()]
        fitted = apply_edits(data, edits)
        doc = fit.as_dict()
        simulation = compact_result(fit.case, fit.spec, fit.result, fit.evidence)
        try:
            normalised = case_to_dict(self._parse(fitted, None))
        except ApiError:
            normalised = None
        return to_jsonable({
            "values": values,
            "parameters": doc.get("parameters"),
            "objective": doc.get("objective"),
            "delta_T": doc.get("delta_T"),
            "warnings": fit.warnings,
            "search": {k: v for k, v in (doc.get("search") or {}).items() if k != "trace"},
            "budget": budget,
            "simulations": {"search": int(fit.optimizer.evaluations),
                            "momentum_seed": int(fit.colm.simulations) if fit.colm is not None else 0,
                            "total": int(fit.simulations)},
            "fit_quality": _fit_quality(fit.delta_T, list((fit.evidence or {}).get("items") or [])),
            "case": fitted,
            "normalised": normalised,
            "result": simulation,
        })

    def get_job(self, job_id: str) -> Reply:
        """``GET /api/jobs/{id}``."""
        job = self.jobs.get(job_id) if _JOB_ID.match(job_id) else None
        if job is None:
            raise ApiError(404, "not_found", f"no job {job_id[:40]!r}")
        return Reply({"job": job.snapshot()})

    def cancel_job(self, job_id: str) -> Reply:
        """``POST /api/jobs/{id}/cancel``."""
        job = self.jobs.get(job_id) if _JOB_ID.match(job_id) else None
        if job is None:
            raise ApiError(404, "not_found", f"no job {job_id[:40]!r}")
        job.cancel()
        return Reply({"job": job.snapshot()}, status=202)


def static_root() -> Path:
    """The folder of the page's files."""
    return Path(__file__).with_name("static")


def shared_scripts() -> dict[str, Path]:
    """Page files kept beside the HTML outputs and served to the workspace too: the vendored
    three.js and the 3D view (``output/view3d.js``), by the name the page loads them with."""
    from ..output.animation3d import SCRIPT_PATHS

    return dict(SCRIPT_PATHS)
