"""Event data recorder records as evidence: a simulation compared with a case's ``edr``
entries (``docs/edr.md``).

Each entry gives up to three kinds of item:

* **speed** — every recorded pre-crash speed v_k at its stated time s_k (relative to the
  trigger) against the simulated CG speed at t_trig + s_k + τ, residual
  r_k = v_sim − v_k, tolerance ``record.tolerance("speed")`` (half the resolution plus the
  stated accuracy). With ``error_sources.wheel_slip`` and the brake or ABS on at the sample,
  the wheel-speed-based value may read low by up to the entry's ``braking_slip`` fraction s,
  so a simulated speed above it is free up to v_k s / (1 − s) (one-sided):
  r_k = max(0, r_k − v_k s / (1 − s)) when r_k > 0. A time at or after the impulse takes
  the speed just before it (the pre-crash table ends at the trigger).
* **brake** — the brake-switch onset: the true onset lies between the last sample with the
  switch off and the first with it on; measured onset their midpoint, tolerance half the
  sample interval; simulated onset the first time the spec's brake input rises above 0.
* **delta_v** — the peak resultant Δv of the crash pulse (or at ``delta_v_time``) against the
  simulated |Δv| of the trigger impact (the collision model's impulse is instantaneous: the
  whole Δv); tolerance the hypot of the Δv channels' tolerances; with
  ``error_sources.pulse_truncation`` the record is a lower bound, only a simulated Δv below it
  is penalised. A record with one Δv channel only is compared as that signed component of the
  simulated Δv in the vehicle frame (:func:`simulated_delta_v_component`).

**Alignment.** The trigger is the impulse of the vehicle's first simulated impact (or the
entry's ``impact``). The recorder samples asynchronously and its trigger is not the model's
impulse, so the record's times are shifted by one common offset τ, free within
±w, w = ``pre_crash.time_uncertainty`` + ``trigger_uncertainty``, on a grid of
:data:`ALIGNMENT_STEPS` offsets. The fit (least squares) takes the best τ of the window (the
profile: the offset is a nuisance the data pin as well as the speeds, and a least-squares
objective has no prior to integrate over); the posterior (``sensitivity/uncertainty.py``)
averages the likelihood over τ, uniform on the window (marginalisation: the credible
intervals then carry the alignment's uncertainty instead of conditioning on its best value).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

__all__ = ["ALIGNMENT_STEPS", "EdrTerms", "brake_onset_of_spec", "compare_edr", "edr_loglike", "posterior_loglike",
           "posterior_terms", "prepare", "trigger_of"]

#: Offsets τ tried across the alignment window (odd: τ = 0 is one of them).
ALIGNMENT_STEPS = 41


def _get(obj: Any, name: str, default: Any = None) -> Any:
    if isinstance(obj, Mapping):
        return obj.get(name, default)
    return getattr(obj, name, default)


@dataclass(frozen=True)
class EdrTerms:
    """What one ``edr`` entry compares, from its record alone (SI)."""

    index: int
    vehicle: int
    label: str
    uses: tuple[str, ...]
    #: stated times (s, relative to the trigger), recorded speeds (m/s), one-sided allowance (m/s)
    stated: np.ndarray
    recorded: np.ndarray
    allowance: np.ndarray
    tol_speed: float
    #: measured brake onset (s, relative to the trigger; midpoint), its tolerance
    onset: Optional[float]
    tol_onset: float
    onset_note: Optional[str]
    #: recorded |Δv| (m/s) at ``dv_time``, its tolerance, lower bound?, direction (rad, vehicle frame)
    dv: Optional[float]
    dv_time: Optional[float]
    tol_dv: float
    dv_lower_bound: bool
    dv_direction: Optional[float]
    #: the alignment offsets tried (s)
    taus: np.ndarray
    impact: Optional[int]
    before_start: str
    #: ``None``: ``dv`` is the resultant |Δv| (the record holds both Δv channels);
    #: ``"longitudinal"`` / ``"lateral"``: the record holds only that channel, ``dv`` is its
    #: signed value (vehicle frame, + = forward / left), compared with the same component of
    #: the simulated Δv (many recorders store only the longitudinal Δv)
    dv_component: Optional[str] = None


def prepare(entry: Any, index: int) -> EdrTerms:
    """The comparison of case entry ``edr[index]`` (its record read at load)."""
    rec = entry.loaded
    uses = tuple(entry.uses())
    pre = rec.pre_crash
    stated = recorded = allowance = np.zeros(0)
    if "speed" in uses and pre is not None and "speed" in pre.channels:
        v = pre.channels["speed"]
        ok = np.isfinite(v)
        stated, recorded = pre.time[ok], v[ok]
        braking = np.zeros(stated.size, dtype=bool)
        for name in ("service_brake", "abs_active"):
            if name in pre.channels:
                braking |= pre.channels[name][ok] == 1.0
        s = float(entry.braking_slip) if rec.header.error_sources.wheel_slip else 0.0
        # truth up to v / (1 − s): the record reads low by at most the fraction s
        allowance = np.where(braking, recorded * s / max(1.0 - s, 1e-9), 0.0)
    onset, tol_onset, onset_note = None, 0.0, None
    if "brake" in uses and pre is not None and "service_brake" in pre.channels:
        b = pre.channels["service_brake"]
        on = next((i for i in range(1, b.size) if b[i] == 1.0 and b[i - 1] == 0.0), None)
        if on is None:
            onset_note = "the record shows no brake onset (off then on)"
        else:
            onset = 0.5 * float(pre.time[on - 1] + pre.time[on])
            tol_onset = 0.5 * float(pre.time[on] - pre.time[on - 1])
    dv = dv_time = direction = component = None
    tol_dv = 0.0
    pulse = rec.crash_pulse
    if "delta_v" in uses and pulse is not None:
        has_lon, has_lat = "delta_v_longitudinal" in pulse.channels, "delta_v_lateral" in pulse.channels
        lon = np.nan_to_num(pulse.channels.get("delta_v_longitudinal", np.zeros_like(pulse.time)))
        lat = np.nan_to_num(pulse.channels.get("delta_v_lateral", np.zeros_like(pulse.time)))
        mag = np.hypot(lon, lat)
        if entry.delta_v_time is None:
            i = int(np.argmax(mag))
            dv_time, dv, direction = float(pulse.time[i]), float(mag[i]), float(math.atan2(lat[i], lon[i]))
            x, y = float(lon[i]), float(lat[i])
        else:
            t = float(entry.delta_v_time)
            x, y = float(np.interp(t, pulse.time, lon)), float(np.interp(t, pulse.time, lat))
            dv_time, dv, direction = t, math.hypot(x, y), math.atan2(y, x)
        if has_lon != has_lat:
            # one channel only: the resultant of the simulation would be compared with one of
            # its components, so compare that component instead (signed)
            component = "longitudinal" if has_lon else "lateral"
            dv, direction = (x, None) if has_lon else (y, None)
        tol_dv = math.hypot(*(rec.tolerance(c) for c in ("delta_v_longitudinal", "delta_v_lateral") if c in pulse.channels))
        if tol_dv <= 0:
            tol_dv = 0.5 * 0.1  # no stated resolution: 0.1 m/s steps
    w = (pre.time_uncertainty if pre is not None else 0.0) + float(entry.trigger_uncertainty)
    taus = np.linspace(-w, w, ALIGNMENT_STEPS) if w > 0 else np.zeros(1)
    label = entry.label or f"EDR of vehicle {entry.vehicle}"
    return EdrTerms(index, int(entry.vehicle), label, uses, stated, recorded, allowance, rec.tolerance("speed"),
                    onset, tol_onset, onset_note, dv, dv_time, tol_dv, bool(rec.header.error_sources.pulse_truncation),
                    direction, taus, entry.impact, entry.before_start, component)


def simulated_delta_v_component(body: Mapping, component: str) -> float:
    """One component of a body's simulated Δv in its vehicle frame at the impulse (ISO 8855:
    + = forward / left), from the impact record's world Δv and the body's heading."""
    dvx, dvy = (float(c) for c in _get(body, "delta_v"))
    heading = float(_get(body, "pose")[2])
    c, s = math.cos(heading), math.sin(heading)
    return c * dvx + s * dvy if component == "longitudinal" else -s * dvx + c * dvy


def trigger_of(terms: EdrTerms, impacts: list[Any]) -> tuple[int, Mapping] | None:
    """(impact index, the vehicle's body record) of the trigger impact, or None."""
    order = sorted(range(len(impacts)), key=lambda k: float(_get(impacts[k], "time")))
    candidates = [terms.impact] if terms.impact is not None else order
    for k in candidates:
        if k is None or not 0 <= k < len(impacts):
            continue
        for body in _get(impacts[k], "bodies") or []:
            if int(_get(body, "vehicle")) == terms.vehicle:
                return k, body
    return None


def brake_onset_of_spec(spec: Mapping[str, Any] | None, vehicle: int) -> tuple[Optional[float], Optional[str]]:
    """First simulation time the vehicle's brake input rises above 0 (the start of that
    ramp; 0 if it is on from the start), or (None, why)."""
    if spec is None:
        return None, "the spec is not available"
    inputs = spec["vehicles"][vehicle].get("inputs") or {}
    if inputs.get("over", "time") != "time":
        return None, "the brake input is given over distance"
    first = math.inf
    for seq in inputs.get("brake") or []:
        at, value = list(seq.get("at") or []), list(seq.get("value") or [])
        for i, v in enumerate(value):
            if v > 0:
                first = min(first, 0.0 if i == 0 else float(at[i - 1]))
                break
    return (first, None) if math.isfinite(first) else (None, "the simulated vehicle never brakes")


def _speed_history(result: Any, vehicle: int, t_trig: float, body: Mapping) -> tuple[np.ndarray, np.ndarray] | None:
    """(times, CG speeds) of the vehicle up to the impulse, ending with the speed just before it."""
    history = _get(result, "history")
    if not history:
        return None
    time = np.asarray(_get(history, "time"), dtype=float)
    vel = np.asarray(_get(history, "velocity"), dtype=float)[vehicle]
    keep = time < t_trig - 1e-9
    vb = _get(body, "velocity_before")
    t = np.append(time[keep], t_trig)
    v = np.append(np.hypot(vel[keep, 0], vel[keep, 1]), math.hypot(vb[0], vb[1]))
    return t, v


def speed_residuals(terms: EdrTerms, t: np.ndarray, v: np.ndarray, t_trig: float,
                    initial_speed: float) -> tuple[np.ndarray, np.ndarray]:
    """(simulated speeds, residuals v_sim − v_rec with the one-sided braking allowance),
    each (τ, samples); NaN for a sample before the simulation's start when
    ``before_start`` is ``skip``."""
    when = t_trig + terms.stated[None, :] + terms.taus[:, None]
    sim = np.interp(when, t, v, left=initial_speed, right=v[-1])
    if terms.before_start == "skip":
        sim = np.where(when < t[0], np.nan, sim)
    r = sim - terms.recorded[None, :]
    return sim, np.where(r > 0, np.maximum(r - terms.allowance[None, :], 0.0), r)


def onset_residuals(terms: EdrTerms, onset_sim: Optional[float], t_trig: float) -> np.ndarray | None:
    """(τ,) simulated − measured brake onset, or None when it cannot be compared."""
    if terms.onset is None or onset_sim is None:
        return None
    return (onset_sim - t_trig) - (terms.onset + terms.taus)


def _base(terms: EdrTerms, kind: str, key: str, sub: str) -> dict[str, Any]:
    return {"kind": kind, "section": "edr", "index": terms.index, "path": f"edr[{terms.index}].{sub}",
            "label": terms.label, "vehicle": terms.vehicle, "measured": {}, "simulated": {}, "residual": {key: None},
            "tolerance": {}, "normalised_error": None, "within_tolerance": None, "note": None}


def _finish(item: dict[str, Any]) -> dict[str, Any]:
    key, r = next(iter(item["residual"].items()))
    tol = item["tolerance"].get(key)
    if r is not None and tol and math.isfinite(r):
        item["normalised_error"] = abs(r) / tol
        item["within_tolerance"] = item["normalised_error"] <= 1.0
    return item


def compare_edr(case: Any, result: Any, spec: Mapping[str, Any] | None = None) -> list[dict[str, Any]]:
    """Evidence items (as :func:`crashrecon.evidence.compare_evidence`) of every ``edr``
    entry: one per pre-crash speed sample, the brake onset, the Δv (module doc). The number
    of items depends on the case only; an item that cannot be compared has a ``None``
    residual and a ``note``; a sample skipped before the simulation's start also has
    ``skipped: True`` (it counts as a zero term in the fit)."""
    items: list[dict[str, Any]] = []
    impacts = list(_get(result, "impacts") or [])
    spec = spec if spec is not None else _get(result, "spec")
    for i, entry in enumerate(getattr(case, "edr", None) or []):
        terms = prepare(entry, i)
        speed_items = []
        for k in range(terms.stated.size):
            it = _base(terms, "edr_speed", "speed", f"speed[{k}]")
            it["measured"] = {"speed": float(terms.recorded[k]), "time": float(terms.stated[k])}
            it["tolerance"] = {"speed": terms.tol_speed}
            speed_items.append(it)
        onset_item = None
        if "brake" in terms.uses:
            onset_item = _base(terms, "edr_brake", "time", "brake_onset")
            onset_item["measured"] = {"time": terms.onset}
            onset_item["tolerance"] = {"time": terms.tol_onset or None}
        dv_item = None
        if terms.dv is not None:
            dv_item = _base(terms, "edr_delta_v", "delta_v", "delta_v")
            dv_item["measured"] = {"delta_v": terms.dv, "time": terms.dv_time, "direction": terms.dv_direction}
            if terms.dv_component is not None:
                dv_item["measured"]["component"] = terms.dv_component
            dv_item["tolerance"] = {"delta_v": terms.tol_dv}
        own = speed_items + [x for x in (onset_item, dv_item) if x is not None]
        trig = trigger_of(terms, impacts)
        if trig is None:
            why = (f"vehicle {terms.vehicle} takes no part in simulated impact {terms.impact}" if terms.impact is not None
                   else f"vehicle {terms.vehicle} has no simulated impact (no trigger)")
            for it in own:
                it["note"] = f"not evaluated: {why}"
            items += own
            continue
        k_imp, body = trig
        t_trig = float(_get(impacts[k_imp], "time"))
        hist = _speed_history(result, terms.vehicle, t_trig, body)
        cost = np.zeros(terms.taus.size)
        speed_r = None
        if speed_items and hist is not None:
            init = spec["vehicles"][terms.vehicle]["initial"] if spec is not None else {}
            v0 = float(init.get("speed", hist[1][0])) if isinstance(init, Mapping) else float(hist[1][0])
            speed_sim, speed_r = speed_residuals(terms, hist[0], hist[1], t_trig, v0)
            cost += np.nansum((speed_r / terms.tol_speed) ** 2, axis=1)
        onset_sim, onset_why = brake_onset_of_spec(spec, terms.vehicle) if onset_item is not None else (None, None)
        onset_r = onset_residuals(terms, onset_sim, t_trig) if onset_item is not None else None
        if onset_r is not None:
            cost += (onset_r / terms.tol_onset) ** 2
        # the best alignment in the window (ties: the smallest |τ|)
        best = int(np.lexsort((np.abs(terms.taus), cost))[0])
        tau = float(terms.taus[best])
        for k, it in enumerate(speed_items):
            if speed_r is None:
                it["note"] = "not evaluated: no recorded history (simulation.record is off)"
                continue
            r = float(speed_r[best, k])
            when = t_trig + float(terms.stated[k]) + tau
            it["simulated"] = {"time": when, "offset": tau}
            if math.isnan(r):
                it["skipped"] = True
                it["note"] = "before the simulation's start: not compared (edr.before_start: skip)"
                continue
            it["simulated"]["speed"] = float(speed_sim[best, k])
            it["residual"]["speed"] = r
            if terms.allowance[k] > 0:
                it["note"] = (f"brake on: the record may read up to {100 * entry.braking_slip:.0f} % low (wheel slip); "
                              "a simulated speed above it is free up to that")
            _finish(it)
        if onset_item is not None:
            if terms.onset is None:
                onset_item["skipped"] = True
                onset_item["note"] = f"not compared: {terms.onset_note}"
            elif onset_r is None:
                onset_item["note"] = f"not evaluated: {terms.onset_note or onset_why}"
            else:
                onset_item["simulated"] = {"time": onset_sim - t_trig, "offset": tau}
                onset_item["residual"]["time"] = float(onset_r[best])
                _finish(onset_item)
        if dv_item is not None:
            if terms.dv_component is None:
                sim = float(_get(body, "delta_v_magnitude"))
                r = sim - terms.dv
            else:
                sim = simulated_delta_v_component(body, terms.dv_component)
                r = sim - terms.dv if not terms.dv_lower_bound else abs(sim) - abs(terms.dv)
            if terms.dv_lower_bound:
                r = min(r, 0.0)
                dv_item["note"] = "pulse truncated: the record is a lower bound"
            dv_item["simulated"] = {"delta_v": sim, "impact": k_imp}
            dv_item["residual"]["delta_v"] = r
            _finish(dv_item)
        items += own
    return items


def edr_loglike(terms: EdrTerms, t: np.ndarray, v: np.ndarray, t_trig: float, initial_speed: float,
                onset_sim: Optional[float], k_sigma: float) -> float:
    """log L of the speed and brake-onset evidence of one record for one simulation, the
    Gaussian likelihood (σ = tolerance / k_sigma) averaged over the alignment offsets τ
    (uniform on the window): log( mean_τ exp(−½ Σ z²) )."""
    ll = np.zeros(terms.taus.size)
    if terms.stated.size:
        _, r = speed_residuals(terms, t, v, t_trig, initial_speed)
        ll -= 0.5 * np.nansum((r * k_sigma / terms.tol_speed) ** 2, axis=1)
    onset_r = onset_residuals(terms, onset_sim, t_trig)
    if onset_r is not None:
        ll -= 0.5 * (onset_r * k_sigma / terms.tol_onset) ** 2
    top = float(np.max(ll))
    return top + math.log(float(np.mean(np.exp(ll - top))))


def posterior_terms(case: Any) -> list[EdrTerms]:
    """The entries whose speed or brake-onset evidence needs a simulated history."""
    out = []
    for i, entry in enumerate(getattr(case, "edr", None) or []):
        terms = prepare(entry, i)
        if terms.stated.size or terms.onset is not None:
            out.append(terms)
    return out


def posterior_loglike(terms: list[EdrTerms], spec: Mapping[str, Any], paths: list[str], values: np.ndarray,
                      k_sigma: float, threads: int | None = None) -> np.ndarray:
    """(N,) log-likelihood of the EDR speed and brake-onset evidence for each row of
    ``values`` (spec ``paths``), each distinct row simulated once with its history
    (``engine.simulate`` on a thread pool); −inf where the simulation fails or the vehicle
    has no trigger impact. The alignment is marginalised (:func:`edr_loglike`)."""
    import copy
    from concurrent.futures import ThreadPoolExecutor

    from . import engine
    from .spec_paths import set_spec_path

    values = np.atleast_2d(np.asarray(values, dtype=float))
    if not terms or len(values) == 0:
        return np.zeros(len(values))
    uniq, inverse = np.unique(values, axis=0, return_inverse=True)

    def one(row: np.ndarray) -> float:
        s = copy.deepcopy(dict(spec))
        s.setdefault("options", {})["record"] = True
        for path, v in zip(paths, row):
            set_spec_path(s, path, float(v))
        try:
            result = engine.simulate(s)
        except Exception:  # an invalid sample has zero likelihood, the population goes on
            return -math.inf
        impacts = list(result.impacts)
        total = 0.0
        for t in terms:
            trig = trigger_of(t, impacts)
            if trig is None:
                return -math.inf
            k, body = trig
            t_trig = float(impacts[k]["time"])
            hist = _speed_history(result, t.vehicle, t_trig, body)
            if hist is None:
                return -math.inf
            onset_sim = brake_onset_of_spec(s, t.vehicle)[0] if t.onset is not None else None
            v0 = float(s["vehicles"][t.vehicle]["initial"].get("speed", hist[1][0]))
            total += edr_loglike(t, hist[0], hist[1], t_trig, v0, onset_sim, k_sigma)
        return total

    with ThreadPoolExecutor(max_workers=threads or None) as pool:
        table = np.array(list(pool.map(one, list(uniq))), dtype=float)
    return table[np.asarray(inverse).reshape(-1)]
