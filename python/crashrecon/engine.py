"""Thin Python facade over the Rust engine ``crashrecon._core``.

A core spec (a dict in SI units, see ``docs/engine-api.md``) goes in; a
:class:`SimulationResult` with numpy arrays comes out. :func:`batch` runs many variants of
one spec in parallel inside Rust with the GIL released.

Both take ``cancel`` (a :class:`CancelToken`) and ``time_budget_s``: a cancelled or
over-budget call raises :class:`Cancelled` and returns nothing partial; a call that is not
stopped gives exactly the result it gives without them. Called from the main thread, the
core runs in a worker thread while the main thread waits in short slices, so Ctrl-C
(``KeyboardInterrupt``) cancels the core within a fraction of a second and is re-raised.
"""

from __future__ import annotations

import json
import threading
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence, TypeVar

import numpy as np

from crashrecon import _core

__all__ = [
    "ModelError", "Cancelled", "CancelToken", "SimulationResult", "simulate", "batch", "validate",
    "geometry", "version", "G", "STATUS_AT_REST", "STATUS_TIME_LIMIT", "STATUS_NUMERICAL_FAILURE",
    "STATUS_INVALID_MODEL", "STATUS_NON_FINITE_INPUT",
]

#: The one exception the core raises for an invalid model; it carries ``field`` and
#: ``message`` (``str(err)`` is ``"field: message"``).
ModelError = _core.ModelError

#: A cancellation flag shared with running engine calls: ``.cancel()`` (from any thread)
#: stops every call watching it; ``.cancelled`` says whether it was called.
CancelToken = _core.CancelToken

# batch status codes (``status`` column of :func:`batch`, see docs/engine-api.md)
#: Gravitational acceleration the engine uses, m/s² (``crashrecon_core::G``).
G: float = _core.G
STATUS_AT_REST: int = _core.STATUS_CODES["AT_REST"]
STATUS_TIME_LIMIT: int = _core.STATUS_CODES["TIME_LIMIT"]
STATUS_NUMERICAL_FAILURE: int = _core.STATUS_CODES["NUMERICAL_FAILURE"]
STATUS_INVALID_MODEL: int = _core.STATUS_CODES["INVALID_MODEL"]
#: A value of the row is NaN or ±inf; its ``error`` names the path.
STATUS_NON_FINITE_INPUT: int = _core.STATUS_CODES["NON_FINITE_INPUT"]


class Cancelled(Exception):
    """An engine call stopped before it finished; it produced no result.

    ``reason`` is ``"cancelled"`` (its :class:`CancelToken` was cancelled) or
    ``"time_budget"`` (``time_budget_s`` ran out).
    """

    def __init__(self, reason: str, message: str | None = None) -> None:
        super().__init__(message or reason)
        self.reason = reason


#: How often the main thread wakes while the core runs in its worker thread, s.
_WAIT_SLICE_S = 0.02

_T = TypeVar("_T")


def _run_core(call: Callable[[Any], _T], cancel: Any) -> _T:
    """``call(token)`` with core interruptions raised as :class:`Cancelled`.

    On the main thread the call runs in a worker thread and the main thread waits in short
    slices: a KeyboardInterrupt cancels the token (``cancel``, or a private one), waits for
    the core to stop (a few hundred steps) and is re-raised.
    """
    if threading.current_thread() is not threading.main_thread():
        try:
            return call(cancel)
        except _core.Cancelled as exc:
            raise Cancelled(exc.reason, str(exc)) from None
    token = cancel if cancel is not None else CancelToken()
    box: dict[str, Any] = {}

    def work() -> None:
        try:
            box["value"] = call(token)
        except BaseException as exc:  # handed to the waiting thread
            box["error"] = exc

    worker = threading.Thread(target=work, name="crashrecon-engine", daemon=True)
    worker.start()
    try:
        while worker.is_alive():
            worker.join(_WAIT_SLICE_S)
    except KeyboardInterrupt:
        token.cancel()
        worker.join()
        raise
    if "error" in box:
        err = box.pop("error")
        if isinstance(err, _core.Cancelled):
            raise Cancelled(err.reason, str(err)) from None
        raise err
    return box["value"]


def version() -> str:
    """Engine version string."""
    return _core.version()


def _dumps(spec: dict[str, Any]) -> str:
    # allow_nan=False: NaN/inf must be caught at the case-file edge, never sent as JSON tokens
    try:
        return json.dumps(spec, allow_nan=False)
    except ValueError as exc:
        raise _model_error("spec", f"contains a non-finite number ({exc})") from None


def _model_error(field_: str, message: str) -> Exception:
    err = ModelError(f"{field_}: {message}")
    err.field = field_
    err.message = message
    return err


def validate(spec: dict[str, Any]) -> None:
    """Raise :data:`ModelError` (with ``.field``) if the spec is not a valid model."""
    _core.validate(_dumps(spec))


def geometry(spec: dict[str, Any]) -> dict[str, Any]:
    """Outlines, wheel positions and derived values (yaw inertia, α_max) of a valid spec."""
    return json.loads(_core.geometry(_dumps(spec)))


@dataclass
class SimulationResult:
    """Everything one simulation produced.

    Attributes mirror ``SimResult`` of the core (``crates/crashrecon-core/src/results.rs``);
    ``history`` holds numpy arrays: ``time`` (T,), ``pose`` and ``velocity`` (V, T, 3),
    per-wheel channels (V, T, 4) (``wheel_steer``: each wheel's steer angle after the
    steering geometry; ``wheel_spin``: TMeasy wheel spin rates), ``steer`` (V, T).
    """

    status: str
    end_time: float
    steps: int
    vehicles: list[dict[str, Any]]
    impacts: list[dict[str, Any]]
    events: list[dict[str, Any]]
    history: dict[str, np.ndarray]
    geometry: dict[str, Any]
    spec: dict[str, Any] = field(repr=False)
    contacts: list[dict[str, Any]] = field(default_factory=list)

    @property
    def rest_poses(self) -> np.ndarray:
        """(V, 3) final poses [X, Y, ψ]."""
        return np.array([v["rest_pose"] for v in self.vehicles], dtype=float)


def simulate(
    spec: dict[str, Any],
    cancel: CancelToken | None = None,
    time_budget_s: float | None = None,
) -> SimulationResult:
    """Simulate a core spec from t = 0 to rest (or ``options.t_max``).

    Raises :class:`Cancelled` if ``cancel`` is cancelled or ``time_budget_s`` (seconds of
    wall time from the call) runs out first.
    """
    text = _dumps(spec)
    result_json, history = _run_core(lambda tok: _core.simulate(text, tok, time_budget_s), cancel)
    doc = json.loads(result_json)
    return SimulationResult(
        status=doc["status"],
        end_time=doc["end_time"],
        steps=doc["steps"],
        vehicles=doc["vehicles"],
        impacts=doc["impacts"],
        events=doc["events"],
        history=dict(history),
        geometry=json.loads(_core.geometry(text)),
        spec=spec,
        contacts=doc.get("contacts", []),
    )


def batch(
    spec: dict[str, Any],
    paths: Sequence[str],
    values: np.ndarray | Sequence[Sequence[float]],
    threads: int | None = None,
    cancel: CancelToken | None = None,
    time_budget_s: float | None = None,
) -> dict[str, Any]:
    """Run ``values`` (N × P) against ``spec``; column j sets the dotted path ``paths[j]``.

    Returns summary arrays (see ``docs/engine-api.md``): ``status`` (N,), ``rest_pose``
    (N, V, 3), ``rest_time`` and ``path_length`` (N, V), ``final_velocity`` (N, V, 3),
    ``impact_count`` (N,),
    ``impact_time`` / ``energy`` / ``impact_kind`` (N, K), ``delta_v`` (N, K, 2) and
    ``error`` (list of N ``str | None``). Results do not depend on ``threads``. A NaN or
    ±inf value flags its row :data:`STATUS_NON_FINITE_INPUT`. Raises :class:`Cancelled`
    (no partial summary) if ``cancel`` is cancelled or ``time_budget_s`` runs out first.
    """
    arr = np.ascontiguousarray(np.asarray(values, dtype=np.float64))
    if arr.ndim == 1:
        arr = arr.reshape(-1, len(paths)) if len(paths) else arr.reshape(0, 0)
    if arr.ndim != 2:
        raise _model_error("values", f"must be a 2-D array (N, {len(paths)}), got shape {arr.shape}")
    text, names = _dumps(spec), list(paths)
    return dict(_run_core(lambda tok: _core.batch(text, names, arr, threads, tok, time_budget_s), cancel))
