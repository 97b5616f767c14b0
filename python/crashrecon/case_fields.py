"""Building blocks of the case schema: physical-value fields (kind, SI conversion, range),
points and polygons, references, and the base model whose validators report every problem
of an object at once. `case.py` and the section modules (`case_body3d.py`, `terrain.py`)
build the case file from these."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, ValidationInfo, WithJsonSchema, model_validator
from pydantic_core import InitErrorDetails, PydanticCustomError

from .units import describe_value, format_number, kind as get_kind, to_si
from .errors import UnitError

# --------------------------------------------------------------------------------------
# physical values
# --------------------------------------------------------------------------------------


def _fail(message: str) -> PydanticCustomError:
    # the message goes through the context so that braces in user input stay literal
    return PydanticCustomError("crashrecon", "{detail}", {"detail": message})


def _bound_text(value: float, kind_name: str) -> str:
    k = get_kind(kind_name)
    if value == 0:
        return "0"
    if k.name == "angle":
        return f"{format_number(value)} rad ({format_number(math.degrees(value))} deg)"
    return f"{format_number(value)} {k.symbol}".rstrip()


@dataclass(frozen=True)
class QuantityInfo:
    """Marks a model field as a physical value: its kind and the range it must lie in."""

    kind: str
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None

    def check(self, raw: Any) -> float:
        """Convert ``raw`` to SI and check the range; raises ``PydanticCustomError``."""
        try:
            value = to_si(raw, self.kind)
        except UnitError as exc:
            raise _fail(str(exc)) from None
        given = describe_value(raw, self.kind)
        for bound, ok, sign in (
            (self.gt, lambda b: value > b, ">"),
            (self.ge, lambda b: value >= b, ">="),
            (self.lt, lambda b: value < b, "<"),
            (self.le, lambda b: value <= b, "<="),
        ):
            if bound is not None and not ok(bound):
                raise _fail(f"must be {sign} {_bound_text(bound, self.kind)}, got {given}")
        return value

    def range_text(self) -> str:
        """``> 0``, ``0 … 1``: the range for documentation."""
        parts = []
        if self.gt is not None:
            parts.append(f"> {_bound_text(self.gt, self.kind)}")
        if self.ge is not None:
            parts.append(f">= {_bound_text(self.ge, self.kind)}")
        if self.lt is not None:
            parts.append(f"< {_bound_text(self.lt, self.kind)}")
        if self.le is not None:
            parts.append(f"<= {_bound_text(self.le, self.kind)}")
        return ", ".join(parts)


def Q(kind_name: str, *, gt=None, ge=None, lt=None, le=None) -> Any:
    """An annotated float field holding a physical value of ``kind_name`` (SI after parse)."""
    info = QuantityInfo(kind_name, gt, ge, lt, le)
    k = get_kind(kind_name)
    number: dict[str, Any] = {"type": "number"}
    for key, bound in (("exclusiveMinimum", gt), ("minimum", ge), ("exclusiveMaximum", lt),
                       ("maximum", le)):
        if bound is not None:
            number[key] = bound
    schema = {
        "anyOf": [number, {"type": "string", "examples": list(k.examples)}],
        "x-kind": k.name,
        "x-si-unit": k.symbol or "1",
    }
    return Annotated[float, BeforeValidator(info.check), WithJsonSchema(schema), info]


def _check_point(raw: Any) -> Any:
    if not isinstance(raw, (list, tuple)) or len(raw) != 2:
        raise _fail(f"must be a point [x, y] of two lengths, got {describe_value(raw, 'length')}")
    return raw


Length = Q("length")
Point = Annotated[tuple[Length, Length], BeforeValidator(_check_point)]
Polygon = Annotated[list[Point], Field(min_length=3)]
Fraction = Q("dimensionless", ge=0, le=1)
Coordinate = Q("length", ge=-1e6, le=1e6)
CoordinatePoint = Annotated[tuple[Coordinate, Coordinate], BeforeValidator(_check_point)]
WorldPolygon = Annotated[list[CoordinatePoint], Field(min_length=3)]


def _check_ref(raw: Any) -> Any:
    if isinstance(raw, bool) or not isinstance(raw, (int, str)):
        raise _fail(f"must be an index (0, 1, …) or a name, got {describe_value(raw, 'dimensionless')}")
    if isinstance(raw, int) and raw < 0:
        raise _fail(f"must be an index >= 0 or a name, got {raw}")
    if isinstance(raw, str) and not raw.strip():
        raise _fail("must be an index (0, 1, …) or a name, got an empty string")
    return raw


#: A reference to a vehicle or obstacle: index (from 0) or its ``name``; an index after load.
Ref = Annotated[
    Any,
    BeforeValidator(_check_ref),
    WithJsonSchema({"anyOf": [{"type": "integer", "minimum": 0}, {"type": "string"}]}),
]


def _check_raw_value(raw: Any) -> Any:
    if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
        raise _fail(f"must be a number or a string with unit, got {describe_value(raw, 'dimensionless')}")
    if isinstance(raw, float) and not math.isfinite(raw):
        raise _fail(f"must be a finite number, got {format_number(raw)}")
    return raw


#: A value whose kind depends on another field (sequence abscissae, parameter bounds);
#: converted to SI once the kind is known.
RawValue = Annotated[
    Any,
    BeforeValidator(_check_raw_value),
    WithJsonSchema({"anyOf": [{"type": "number"}, {"type": "string"}]}),
]


class _Model(BaseModel):
    # defer_build: a model's validator is built when first used, from the case down in one
    # pass, instead of one per class when the module is imported (0.2 s of import). A
    # command that validates a case pays it then: `check` measured within the noise
    # (0.52 -> 0.48 s CPU, 15 interleaved runs each)
    model_config = ConfigDict(extra="forbid", validate_default=False, hide_input_in_errors=False, defer_build=True)

    @model_validator(mode="wrap")
    @classmethod
    def _with_raw_checks(cls, data: Any, handler, info: ValidationInfo):
        # consistency checks normally run after the fields validated; when a field fails,
        # the checks that can be made on the raw input still run, so that every problem
        # is reported at once
        try:
            return handler(data)
        except ValidationError as exc:
            extra = cls._raw_problems(data, info) if isinstance(data, dict) else []
            if not extra:
                raise
            raise _merge_errors(exc, extra, cls.__name__) from None

    @classmethod
    def _raw_problems(cls, data: dict, info: ValidationInfo) -> list[tuple[tuple, str, Any]]:
        """Problems visible in the raw input of this object (used only when a field failed)."""
        return []


def _merge_errors(exc: ValidationError, extra: list[tuple[tuple, str, Any]], title: str) -> ValidationError:
    """``exc``'s problems plus ``extra``; ``exc`` unchanged if its errors cannot be rebuilt."""
    details: list[InitErrorDetails] = []
    try:
        for err in exc.errors(include_url=False):
            ctx = err.get("ctx")
            if err["type"] == "crashrecon":
                details.append(InitErrorDetails(type=_fail(str((ctx or {}).get("detail", err["msg"]))), loc=tuple(err["loc"]), input=err.get("input")))
            elif ctx:
                details.append(InitErrorDetails(type=err["type"], loc=tuple(err["loc"]), input=err.get("input"), ctx=ctx))
            else:
                details.append(InitErrorDetails(type=err["type"], loc=tuple(err["loc"]), input=err.get("input")))
        details += [InitErrorDetails(type=_fail(m), loc=loc, input=v) for loc, m, v in extra]
        return ValidationError.from_exception_data(title, details)
    except Exception:  # an error type that cannot be rebuilt: keep the original problems
        return exc


def _errors(errors: list[tuple[tuple, str, Any]], title: str) -> ValidationError:
    """Several located problems raised from one validator."""
    return ValidationError.from_exception_data(
        title,
        [InitErrorDetails(type=_fail(message), loc=loc, input=value) for loc, message, value in errors],
    )


def check_relative_path(raw: Any, what: str) -> str:
    """A file path a case names (an EDR record, a terrain file): a non-empty string relative to
    the case file, without NUL or backslash, not absolute and not a URL; `what` names the
    file in the first message ("an EDR record (.csv)")."""
    if not isinstance(raw, str) or not raw.strip():
        raise _fail(f"must be the path of {what} relative to the case file, got {describe_value(raw, 'dimensionless')}")
    if "\x00" in raw or "\\" in raw:
        raise _fail("must not contain NUL or backslash characters (write folders with `/`)")
    if raw.startswith("/") or (len(raw) > 1 and raw[1] == ":") or "://" in raw:
        raise _fail(f"must be relative to the case file (no absolute path or URL), got '{raw}'")
    return raw

