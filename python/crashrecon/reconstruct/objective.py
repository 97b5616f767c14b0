"""The reconstruction objective: how far a simulation with given free parameters is from
the case's evidence.

Terms (every residual comes from :func:`crashrecon.evidence.compare_evidence`, or, for
rest poses in the fast path, from the same formulas on ``engine.batch`` summaries):

* **Poses** (rest and intermediate positions): the trajectory error of study B (Cliff &
  Moser; ``evidence.py`` and ``docs/methods.md`` §4.2), per vehicle k and target j

      δ_xy,kj = |r_sim − r_ref| / max(s_k, s_min),     δ_ψ,kj = |wrap(ψ_sim − ψ_ref)| / max(Δψ_k, Δψ_min)

  with s_k the distance from vehicle k's CG at its first impact to its measured rest
  position, Δψ_k the (wrapped) rotation from its impact heading to the measured rest
  heading, s_min = 1 m, Δψ_min = 10°, equal weights. The normalisers are computed once,
  from the simulation at the starting point, so the scale of the objective does not move
  during the search (the reported δ_T of the fit is recomputed from the fit itself).
* **Other evidence** (points of impact, tire marks, speeds, Δv, deformation energy, the
  EDR items of :mod:`crashrecon.edr_evidence`, each at the best trigger alignment): e_i = c · r_i / tol_i,
  where c is the median over the pose targets of tol_position / max(s_k, s_min), i.e. one
  tolerance of any item weighs as much as a rest position missed by its tolerance
  (c = 1 when the case has no pose evidence). An item that cannot be evaluated (the
  simulation has no such impact) counts as :data:`UNEVALUATED` tolerances.
* **Priors** of free parameters (normal or truncated normal): c · (x − mean) / sd.

    J = ( Σ δ_xy² + Σ δ_ψ² + Σ e_i² + Σ prior² ) / (number of terms)

so that with pose evidence only, J = δ_T². Samples whose model is invalid or whose
simulation fails get :data:`~crashrecon.optimize.FAILED`.

Evaluation: with only rest evidence (and energy evidence of whole impacts, from the
summaries' dissipated energy) a whole population is one ``engine.batch`` call;
evidence that needs histories or impact records runs ``engine.simulate`` per sample on a
thread pool (the engine releases the GIL).
"""

from __future__ import annotations

import copy
import math
import os
import re
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any, Mapping, Sequence

import numpy as np

from ..evidence import DPSI_MIN, S_MIN, compare_evidence, wrap_angle
from ..optimize import FAILED
from ..spec_paths import get_spec_path, set_spec_path

__all__ = ["FreeParameter", "Objective", "UNEVALUATED", "set_spec_path", "get_spec_path"]

#: An evidence item the simulation cannot evaluate counts as this many tolerances.
UNEVALUATED = 10.0

@dataclass
class FreeParameter:
    """One unknown: its path (case terms, or spec terms for a bare spec), the spec paths it
    sets, bounds, start and optional normal prior (SI units)."""

    path: str
    spec_paths: list[str]
    lower: float
    upper: float
    start: float
    label: str | None = None
    prior_mean: float | None = None
    prior_sd: float | None = None

    @property
    def name(self) -> str:
        """Label, else the path."""
        return self.label or self.path

    def impact_speed_of(self) -> int | None:
        """The vehicle index when this is ``vehicles[k].initial.speed``."""
        m = re.fullmatch(r"vehicles\[(\d+)\]\.initial\.speed", self.path.replace(" ", ""))
        return int(m.group(1)) if m else None


def spec_case(spec: Mapping[str, Any], evidence: Any) -> Any:
    """A stand-in for a :class:`~crashrecon.case.Case` around a bare spec (what
    :func:`compare_evidence` reads: ``evidence`` and the vehicles' initial state and axles)."""
    vehicles = []
    for i, v in enumerate(spec["vehicles"]):
        init = v["initial"]
        vehicles.append(SimpleNamespace(
            name=v.get("name") or f"V{i + 1}",
            initial=SimpleNamespace(x=init["x"], y=init["y"], heading=init["heading"]),
            cg_to_front_axle=v["cg_to_front_axle"], wheelbase=v["wheelbase"],
            track_front=v["track_front"], track_rear=v["track_rear"],
        ))
    ns = SimpleNamespace(evidence=evidence, vehicles=vehicles, free=[], uncertain=[], name=None, source=None)
    ns.vehicle_name = lambda i: vehicles[i].name
    return ns


class Objective:
    """J(x) for rows of free-parameter values (module doc)."""

    def __init__(
        self,
        case: Any,
        spec: Mapping[str, Any],
        params: Sequence[FreeParameter],
        *,
        threads: int | None = None,
        s_min: float = S_MIN,
        dpsi_min: float = DPSI_MIN,
        cancel: Any = None,
    ) -> None:
        from .. import engine

        self.engine = engine
        #: a CancelToken passed to every engine call (None: never cancelled)
        self.cancel = cancel
        self.case = case
        self.params = list(params)
        self.threads = threads
        self.s_min, self.dpsi_min = s_min, dpsi_min
        self.base = copy.deepcopy(dict(spec))
        self.base.setdefault("options", {})
        self.columns: list[str] = []
        self.column_param: list[int] = []
        for j, p in enumerate(self.params):
            for sp in p.spec_paths:
                self.columns.append(sp)
                self.column_param.append(j)
        ev = case.evidence
        self.rest_items = list(ev.rest)
        #: energy items the batch summaries answer (a whole impact's dissipated energy)
        self.energy_items = [e for e in ev.energy if e.vehicle is None]
        self.other_sections = [s for s in ("impact_points", "positions", "tire_marks", "speeds", "delta_v") if getattr(ev, s)]
        if len(self.energy_items) < len(ev.energy):
            self.other_sections.append("energy")
        edr = list(getattr(case, "edr", None) or [])
        if edr:
            self.other_sections.append("edr")
        #: True when every population goes through one engine.batch call
        self.fast = not self.other_sections
        #: recorded histories are needed (positions, tire marks, speeds at a time)
        self.needs_history = bool(ev.positions or ev.tire_marks or any(e.time is not None for e in ev.speeds)
                                  or any("speed" in e.uses() for e in edr))
        self.n_vehicles = len(self.base["vehicles"])
        self.simulations = 0

        # fixed normalisers from the simulation at the start
        start = np.array([p.start for p in self.params])
        nominal = self.simulate(start)
        from ..evidence import _first_impact_pose

        self.s: dict[int, float] = {}
        self.dpsi: dict[int, float] = {}
        rest_ref = {int(e.vehicle): e for e in self.rest_items}
        pose_vehicles = {int(e.vehicle) for e in self.rest_items} | {int(e.vehicle) for e in ev.positions}
        for k in sorted(pose_vehicles):
            x0, y0, psi0 = _first_impact_pose(case, nominal, k)
            ref = rest_ref.get(k)
            if ref is not None:
                s_k = math.hypot(ref.position[0] - x0, ref.position[1] - y0)
                dpsi_k = abs(wrap_angle(ref.heading - psi0)) if ref.heading is not None else 0.0
            else:
                rx, ry, rpsi = nominal.vehicles[k]["rest_pose"]
                s_k, dpsi_k = math.hypot(rx - x0, ry - y0), abs(wrap_angle(rpsi - psi0))
            self.s[k] = max(s_k, s_min)
            self.dpsi[k] = max(dpsi_k, dpsi_min)
        ratios = [e.tolerance.position / self.s[int(e.vehicle)] for e in self.rest_items]
        ratios += [e.tolerance.position / self.s[int(e.vehicle)] for e in ev.positions]
        #: weight c of non-pose terms: one tolerance ≙ a rest position missed by its tolerance
        self.c = float(np.median(ratios)) if ratios else 1.0
        self.nominal = nominal

    # ----------------------------------------------------------------------------------

    def values(self, X: np.ndarray) -> np.ndarray:
        """(N, columns) spec values for rows of parameter values."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        return X[:, self.column_param]

    def spec_at(self, x: Sequence[float]) -> dict[str, Any]:
        """The full spec with the parameters set to ``x``."""
        spec = copy.deepcopy(self.base)
        for col, j in zip(self.columns, self.column_param):
            set_spec_path(spec, col, float(x[j]))
        return spec

    def simulate(self, x: Sequence[float], record: bool = True):
        """Simulate the spec at ``x`` (histories recorded)."""
        spec = self.spec_at(x)
        spec["options"]["record"] = record
        self.simulations += 1
        return self.engine.simulate(spec, cancel=self.cancel)

    # ----------------------------------------------------------------------------------

    def _prior_terms(self, X: np.ndarray) -> np.ndarray:
        cols = []
        for j, p in enumerate(self.params):
            if p.prior_mean is not None and p.prior_sd:
                cols.append(self.c * (X[:, j] - p.prior_mean) / p.prior_sd)
        return np.column_stack(cols) if cols else np.zeros((len(X), 0))

    def evaluate(self, X: np.ndarray) -> dict[str, np.ndarray]:
        """Objective and its parts for rows ``X`` (N, parameters).

        Returns ``J`` (N,), ``delta_T`` (N,) from the pose terms alone (NaN without pose
        evidence), ``max_normalised`` (N,) the largest |residual| / tolerance over all
        evidence items, and ``status`` (N,) (engine status codes; 3 for a failed sample).
        """
        X = np.atleast_2d(np.asarray(X, dtype=float))
        if self.fast:
            return self._evaluate_batch(X)
        return self._evaluate_simulate(X)

    def __call__(self, X: np.ndarray) -> np.ndarray:
        return self.evaluate(X)["J"]

    def _finish(self, pose_sq: np.ndarray, n_pose: int, other_sq: np.ndarray, n_other: int,
                X: np.ndarray, max_norm: np.ndarray, status: np.ndarray,
                residuals: np.ndarray) -> dict[str, np.ndarray]:
        prior = self._prior_terms(X)
        total = pose_sq + other_sq + np.sum(prior**2, axis=1)
        terms = n_pose + n_other + prior.shape[1]
        J = total / max(terms, 1)
        delta_t = np.sqrt(pose_sq / n_pose) if n_pose else np.full(len(X), np.nan)
        bad = (status >= 2) | ~np.isfinite(J)
        J = np.where(bad, FAILED, J)
        # residual vector r with Σ r² / terms = J (a failed sample: one large component)
        R = np.concatenate([residuals, prior], axis=1) / math.sqrt(max(terms, 1))
        R[bad] = 0.0
        if R.shape[1]:
            R[bad, 0] = math.sqrt(FAILED)
        return {"J": J, "delta_T": np.where(bad, np.nan, delta_t), "max_normalised": np.where(bad, np.inf, max_norm),
                "status": status, "residuals": R}

    def _evaluate_batch(self, X: np.ndarray) -> dict[str, np.ndarray]:
        out = self.engine.batch(self.base, self.columns, self.values(X), threads=self.threads, cancel=self.cancel)
        self.simulations += len(X)
        pose = np.asarray(out["rest_pose"], dtype=float)
        status = np.asarray(out["status"], dtype=np.int64)
        pose_sq = np.zeros(len(X))
        max_norm = np.zeros(len(X))
        n_pose = 0
        cols = []
        for e in self.rest_items:
            k = int(e.vehicle)
            dx, dy = pose[:, k, 0] - e.position[0], pose[:, k, 1] - e.position[1]
            d = np.hypot(dx, dy)
            pose_sq += (d / self.s[k]) ** 2
            cols += [dx / self.s[k], dy / self.s[k]]
            max_norm = np.maximum(max_norm, d / e.tolerance.position)
            n_pose += 1
            if e.heading is not None:
                signed = _wrap(pose[:, k, 2] - e.heading)
                dpsi = np.abs(signed)
                pose_sq += (dpsi / self.dpsi[k]) ** 2
                cols.append(signed / self.dpsi[k])
                max_norm = np.maximum(max_norm, dpsi / e.tolerance.heading)
                n_pose += 1
        other_sq = np.zeros(len(X))
        energy = np.asarray(out["energy"], dtype=float)
        for e in self.energy_items:
            sim = energy[:, e.impact] if energy.ndim == 2 and energy.shape[1] > e.impact else np.full(len(X), np.nan)
            ratio = np.where(np.isfinite(sim), (sim - e.energy) / e.tolerance, UNEVALUATED)
            other_sq += (self.c * ratio) ** 2
            cols.append(self.c * ratio)
            max_norm = np.maximum(max_norm, np.abs(ratio))
        residuals = np.column_stack(cols) if cols else np.zeros((len(X), 0))
        return self._finish(pose_sq, n_pose, other_sq, len(self.energy_items), X, max_norm, status, residuals)

    def terms_of(self, items: list[dict[str, Any]]) -> tuple[float, int, float, int, float, list[float]]:
        """(Σ pose², pose terms, Σ other², other terms, max normalised error, residual
        terms) of one comparison (the list from :func:`compare_evidence`)."""
        pose_sq = other_sq = 0.0
        n_pose = n_other = 0
        max_norm = 0.0
        terms: list[float] = []
        for item in items:
            res, tol = item["residual"], item["tolerance"]
            if item["section"] in ("rest", "positions"):
                k = int(item["vehicle"])
                d = res.get("distance")
                n_pose += 1
                if d is None:
                    term = UNEVALUATED * tol.get("distance", 1.0) / self.s.get(k, self.s_min)
                    pose_sq += term**2
                    terms.append(term)
                    max_norm = max(max_norm, UNEVALUATED)
                    continue
                pose_sq += (d / self.s[k]) ** 2
                terms.append(d / self.s[k])
                max_norm = max(max_norm, d / tol["distance"])
                if "heading" in tol:
                    n_pose += 1
                    h = res.get("heading")
                    term = h / self.dpsi[k] if h is not None else UNEVALUATED * tol["heading"] / self.dpsi[k]
                    pose_sq += term**2
                    terms.append(term)
                    if h is not None:
                        max_norm = max(max_norm, abs(h) / tol["heading"])
                continue
            if item.get("skipped"):
                # an EDR sample before the simulation's start: a zero term, so that every
                # sample has the same number of terms
                n_other += 1
                terms.append(0.0)
                continue
            for key, t in tol.items():
                r = res.get(key)
                n_other += 1
                ratio = UNEVALUATED if r is None else r / t
                other_sq += (self.c * ratio) ** 2
                terms.append(self.c * ratio)
                max_norm = max(max_norm, abs(ratio))
        return pose_sq, n_pose, other_sq, n_other, max_norm, terms

    def _simulate_light(self, x: np.ndarray) -> Any:
        """Simulate without histories; only what impact-based evidence reads."""
        import json

        from .. import _core

        spec = self.spec_at(x)
        spec["options"]["record"] = False
        self.simulations += 1
        try:
            doc = json.loads(_core.simulate(json.dumps(spec, allow_nan=False), self.cancel)[0])
        except _core.Cancelled as exc:
            raise self.engine.Cancelled(exc.reason, str(exc)) from None
        return SimpleNamespace(status=doc["status"], vehicles=doc["vehicles"], impacts=doc["impacts"], history=None,
                               geometry=None, spec=spec)

    def _one(self, x: np.ndarray) -> tuple[float, int, float, int, float, int, list[float] | None]:
        try:
            result = self.simulate(x) if self.needs_history else self._simulate_light(x)
        except self.engine.Cancelled:
            raise
        except Exception:  # an invalid sample: flagged, the population goes on
            return 0.0, 0, 0.0, 0, math.inf, 3, None
        if result.status == "numerical_failure":
            return 0.0, 0, 0.0, 0, math.inf, 2, None
        items = compare_evidence(self.case, result)
        ps, npose, osq, nother, mx, terms = self.terms_of(items)
        return ps, npose, osq, nother, mx, 0 if result.status == "at_rest" else 1, terms

    def _evaluate_simulate(self, X: np.ndarray) -> dict[str, np.ndarray]:
        workers = self.threads or os.cpu_count() or 1
        if workers > 1 and len(X) > 1:
            with ThreadPoolExecutor(max_workers=workers) as pool:
                rows = list(pool.map(self._one, list(X)))
        else:
            rows = [self._one(x) for x in X]
        pose_sq = np.array([r[0] for r in rows])
        other_sq = np.array([r[2] for r in rows])
        n_pose = max((r[1] for r in rows), default=0)
        n_other = max((r[3] for r in rows), default=0)
        max_norm = np.array([r[4] for r in rows])
        status = np.array([r[5] for r in rows], dtype=np.int64)
        width = max((len(r[6]) for r in rows if r[6] is not None), default=0)
        residuals = np.zeros((len(rows), width))
        for i, r in enumerate(rows):
            if r[6] is not None and len(r[6]) == width:
                residuals[i] = r[6]
        return self._finish(pose_sq, n_pose, other_sq, n_other, X, max_norm, status, residuals)


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2.0 * np.pi) - np.pi
