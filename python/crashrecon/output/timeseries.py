"""`timeseries.csv` / `timeseries.parquet`: the recorded histories as one tidy table.

One row per vehicle and recorded time, sorted by vehicle, then time. Every column name
ends in its unit (`_m`, `_s`, `_mps`, `_kmh`, `_rad`, `_deg`, `_radps`, `_degps`, `_N`);
wheel columns carry the wheel (`fl`, `fr`, `rl`, `rr`). Boolean columns (`sliding_*`,
`locked_*`) are 0/1 in CSV and booleans in Parquet. The column list is `COLUMNS`;
`docs/result-json.md` documents it next to result.json.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .atomic import atomic_path, write_text_atomic
from .resultdoc import SCHEMA, vehicle_names

__all__ = ["COLUMNS", "COLUMNS_3D", "WHEELS", "timeseries_table", "write_timeseries"]

WHEELS = ("fl", "fr", "rl", "rr")

# (column, description) in output order
_BASE_COLUMNS = [
    ("t_s", "recording time, s"),
    ("vehicle", "vehicle index (0-based)"),
    ("vehicle_name", "vehicle name from the spec"),
    ("x_m", "CG position X (world, east), m"),
    ("y_m", "CG position Y (world, north), m"),
    ("heading_rad", "heading psi, counter-clockwise from +X, unwrapped, rad"),
    ("heading_deg", "heading psi, unwrapped, deg"),
    ("vx_mps", "CG velocity X (world), m/s"),
    ("vy_mps", "CG velocity Y (world), m/s"),
    ("v_long_mps", "CG velocity along the body x axis (forward), m/s"),
    ("v_lat_mps", "CG velocity along the body y axis (left), m/s"),
    ("speed_mps", "CG speed, m/s"),
    ("speed_kmh", "CG speed, km/h"),
    ("yaw_rate_radps", "yaw rate r, rad/s"),
    ("yaw_rate_degps", "yaw rate r, deg/s"),
    ("steer_rad", "front road-wheel steer angle, rad"),
    ("steer_deg", "front road-wheel steer angle, deg"),
]
_WHEEL_COLUMNS = [
    ("wheel_load_{w}_N", "vertical wheel load F_z, N"),
    ("force_long_{w}_N", "longitudinal tire force (tire frame, + forward), N"),
    ("force_lat_{w}_N", "lateral tire force (tire frame, + left), N"),
    ("slip_angle_{w}_deg", "tire slip angle, deg"),
    ("steer_{w}_deg", "wheel steer angle after the steering geometry (Ackermann), deg"),
    ("spin_{w}_radps", "wheel spin rate (TMeasy tire; 0 for the linear tire), rad/s"),
    ("sliding_{w}", "wheel sliding (locked or saturated at mu F_z), 0/1"),
    ("locked_{w}", "wheel locked by braking, 0/1"),
]

#: Every column with its description, in output order.
COLUMNS: list[tuple[str, str]] = _BASE_COLUMNS + [
    (name.format(w=w), f"{w.upper()}: {text}") for name, text in _WHEEL_COLUMNS for w in WHEELS
]

#: Columns added when some vehicle is 3D (`dynamics: 3d`); NaN in the rows of planar vehicles.
COLUMNS_3D: list[tuple[str, str]] = [
    ("roll_deg", "body roll angle (ISO 8855: + right side down), deg"),
    ("pitch_deg", "body pitch angle (ISO 8855: + nose down), deg"),
    ("heave_m", "CG height z (world), m"),
] + [(f"travel_{w}_m", f"{w.upper()}: spring travel from static ride (+ compression), m") for w in WHEELS]

_BOOL_COLUMNS = {f"sliding_{w}" for w in WHEELS} | {f"locked_{w}" for w in WHEELS}


def _history(result: Any) -> Mapping[str, Any]:
    history = result.get("history") if isinstance(result, Mapping) else getattr(result, "history", None)
    return history or {}


def timeseries_table(result: Any, spec: Mapping[str, Any] | None = None) -> dict[str, np.ndarray]:
    """The recorded histories as columns (name → 1-D array), tidy long layout.

    A result recorded without histories gives a table with every column and no rows.
    """
    history = _history(result)
    time = np.asarray(history.get("time", np.zeros(0)), dtype=float)
    pose = np.asarray(history.get("pose", np.zeros((0, time.size, 3))), dtype=float)
    n_vehicles = pose.shape[0] if pose.ndim == 3 else 0
    n_times = time.size
    if spec is None:
        spec = result.get("spec") if isinstance(result, Mapping) else getattr(result, "spec", None)
    names = vehicle_names(spec, n_vehicles)

    def channel(key: str, shape: tuple[int, ...], dtype: Any = float) -> np.ndarray:
        value = history.get(key)
        if value is None:
            fill = False if dtype is bool else math.nan
            return np.full(shape, fill, dtype=dtype)
        return np.asarray(value, dtype=dtype).reshape(shape)

    velocity = channel("velocity", (n_vehicles, n_times, 3))
    steer = channel("steer", (n_vehicles, n_times))
    wheel = {
        key: channel(key, (n_vehicles, n_times, 4))
        for key in ("wheel_load", "wheel_force_long", "wheel_force_lat", "slip_angle", "wheel_steer", "wheel_spin")
    }
    sliding = channel("sliding", (n_vehicles, n_times, 4), bool)
    locked = channel("locked", (n_vehicles, n_times, 4), bool)

    # flatten (vehicle, time) into rows, vehicle-major
    def flat(a: np.ndarray) -> np.ndarray:
        return a.reshape(n_vehicles * n_times, *a.shape[2:])

    heading = flat(pose[..., 2]) if n_vehicles else np.zeros(0)
    vx, vy = flat(velocity[..., 0]), flat(velocity[..., 1])
    cos_h, sin_h = np.cos(heading), np.sin(heading)
    speed = np.hypot(vx, vy)
    yaw_rate = flat(velocity[..., 2])
    steer_flat = flat(steer)
    table: dict[str, np.ndarray] = {
        "t_s": np.tile(time, n_vehicles),
        "vehicle": np.repeat(np.arange(n_vehicles, dtype=np.int64), n_times),
        "vehicle_name": np.repeat(np.array(names, dtype=object), n_times),
        "x_m": flat(pose[..., 0]) if n_vehicles else np.zeros(0),
        "y_m": flat(pose[..., 1]) if n_vehicles else np.zeros(0),
        "heading_rad": heading,
        "heading_deg": np.degrees(heading),
        "vx_mps": vx,
        "vy_mps": vy,
        # body-frame velocity: [u, v] = R(psi)^T [V_X, V_Y]
        "v_long_mps": cos_h * vx + sin_h * vy,
        "v_lat_mps": -sin_h * vx + cos_h * vy,
        "speed_mps": speed,
        "speed_kmh": speed * 3.6,
        "yaw_rate_radps": yaw_rate,
        "yaw_rate_degps": np.degrees(yaw_rate),
        "steer_rad": steer_flat,
        "steer_deg": np.degrees(steer_flat),
    }
    per_wheel = {
        "wheel_load_{w}_N": flat(wheel["wheel_load"]),
        "force_long_{w}_N": flat(wheel["wheel_force_long"]),
        "force_lat_{w}_N": flat(wheel["wheel_force_lat"]),
        "slip_angle_{w}_deg": np.degrees(flat(wheel["slip_angle"])),
        "steer_{w}_deg": np.degrees(flat(wheel["wheel_steer"])),
        "spin_{w}_radps": flat(wheel["wheel_spin"]),
        "sliding_{w}": flat(sliding),
        "locked_{w}": flat(locked),
    }
    for pattern, values in per_wheel.items():
        for k, w in enumerate(WHEELS):
            table[pattern.format(w=w)] = values[:, k] if values.size else values.reshape(0)
    assert list(table) == [name for name, _ in COLUMNS]
    if "heave" in history:
        table["roll_deg"] = np.degrees(flat(channel("roll", (n_vehicles, n_times))))
        table["pitch_deg"] = np.degrees(flat(channel("pitch", (n_vehicles, n_times))))
        table["heave_m"] = flat(channel("heave", (n_vehicles, n_times)))
        travel = flat(channel("suspension_travel", (n_vehicles, n_times, 4)))
        for k, w in enumerate(WHEELS):
            table[f"travel_{w}_m"] = travel[:, k]
    return table


def _csv_text(table: Mapping[str, np.ndarray]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    names = list(table)
    writer.writerow(names)
    columns = []
    for name in names:
        values = table[name]
        if name in _BOOL_COLUMNS:
            columns.append([str(int(v)) for v in values])
        elif values.dtype == object:
            columns.append([str(v) for v in values])
        elif np.issubdtype(values.dtype, np.integer):
            columns.append([str(int(v)) for v in values])
        else:
            # 10 significant digits: sub-micrometre for positions within a kilometre
            columns.append(["" if not math.isfinite(v) else f"{v:.10g}" for v in values.tolist()])
    writer.writerows(zip(*columns, strict=True))
    return buffer.getvalue()


def write_timeseries(
    path: str | Path,
    result: Any,
    spec: Mapping[str, Any] | None = None,
    fmt: str = "csv",
    metadata: Mapping[str, str] | None = None,
) -> Path:
    """Write the histories to `path` as CSV (`fmt="csv"`) or Parquet (`fmt="parquet"`).

    CSV: comma-separated, header row, empty field for a non-finite value. Parquet: the same
    columns (booleans as booleans), with `metadata` (and the schema name) in the file's
    key-value metadata.
    """
    table = timeseries_table(result, spec)
    if fmt == "csv":
        return write_text_atomic(path, _csv_text(table))
    if fmt == "parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        arrays = {}
        for name, values in table.items():
            if values.dtype == object:
                arrays[name] = pa.array([str(v) for v in values], type=pa.string())
            else:
                arrays[name] = pa.array(values)
        meta = {"crashrecon.schema": SCHEMA, **{f"crashrecon.{k}": str(v) for k, v in (metadata or {}).items()}}
        meta.update({f"crashrecon.column.{name}": text for name, text in COLUMNS})
        arrow_table = pa.table(arrays).replace_schema_metadata(meta)
        with atomic_path(path) as tmp:
            pq.write_table(arrow_table, tmp)
        return Path(path)
    raise ValueError(f"unknown time-series format {fmt!r}: use 'csv' or 'parquet'")
