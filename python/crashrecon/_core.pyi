"""Type stubs of the compiled engine module (see docs/engine-api.md)."""

from typing import Any

import numpy as np
import numpy.typing as npt

class ModelError(ValueError):
    field: str
    message: str

class Cancelled(Exception):
    reason: str  # "cancelled" | "time_budget"

class CancelToken:
    def __init__(self) -> None: ...
    def cancel(self) -> None: ...
    @property
    def cancelled(self) -> bool: ...

STATUS_CODES: dict[str, int]
MAX_STEPS: float
MAX_RECORDED_SAMPLES: float
STIFFNESS_DEFAULT_STATIONS: int
TERRAIN_MAX_GRID_NODES_PER_SIDE: int
VEHICLE3D_DEFAULTS: dict[str, float]
STIFFNESS_MAX_STATIONS: int
STIFFNESS_DEFAULT_SUBSTEP_S: float
STIFFNESS_MIN_SUBSTEP_S: float
STIFFNESS_MAX_SUBSTEP_S: float

def version() -> str: ...
def build_info() -> dict[str, Any]: ...
def validate(spec_json: str) -> None: ...
def geometry(spec_json: str) -> str: ...
def simulate(
    spec_json: str,
    cancel: CancelToken | None = None,
    time_budget_s: float | None = None,
) -> tuple[str, dict[str, npt.NDArray[Any]]]: ...
def batch(
    spec_json: str,
    paths: list[str],
    values: npt.NDArray[np.float64],
    threads: int | None = None,
    cancel: CancelToken | None = None,
    time_budget_s: float | None = None,
) -> dict[str, Any]: ...
