"""results.json: the typed results as JSON, back, and the versioned JSON Schema both follow.

The schema is derived from the classes of ``proofs.records`` and ``proofs.results`` and shipped
as ``proofs/results.schema.json`` (a test keeps the shipped file equal to the derived one);
``load_results`` validates a document against it before it decodes a single field. Non-finite
floats are written as the strings "inf", "-inf" and "nan" (JSON has no such numbers).

Regenerate the shipped file with ``python -m proofs.schema > proofs/results.schema.json``.
"""

from __future__ import annotations

import dataclasses
import enum
import json
import math
import sys
import types
import typing
from collections.abc import Mapping
from functools import cache
from importlib import resources
from typing import Any

from proofs.records import DETAILS, WITNESSES, Coordinate, Judged, Point, Value
from proofs.results import MUTATION, MUTATION_VERDICTS, RESULT_KINDS, ROLES, SEARCH_KINDS, Result, RunResults, Verdict, _jsonable
from spec.errors import InputError

#: Version of the results document; bump it on any change a reader of the old one would misread.
SCHEMA_VERSION = 2
SCHEMA_FILE = "results.schema.json"
_NONFINITE = ("inf", "-inf", "nan")


# --- encoding ------------------------------------------------------------------------------------


def encode(x: Any) -> Any:
    """The JSON value of a record (dataclass), enum, number, text, flag or tuple of them; a Point
    is an object of its named values, in order (as the witnesses of symbolic checks always were)."""
    if isinstance(x, Point):
        return {c.name: encode(c.value) for c in x.coordinates}
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return {f.name: encode(getattr(x, f.name)) for f in dataclasses.fields(x)}
    if isinstance(x, enum.Enum):
        return x.value
    if isinstance(x, float):
        return x if math.isfinite(x) else repr(x)
    if isinstance(x, (tuple, list)):
        return [encode(v) for v in x]
    assert x is None or isinstance(x, (str, int, bool)), type(x)
    return x


def result_json(r: Result) -> dict[str, Any]:
    """The JSON object of one obligation's result."""
    return {
        "id": r.id,
        "kind": r.kind,
        "variant": r.variant,
        "role": r.role,
        "verdict": r.verdict.value,
        "seconds": round(r.seconds, 6),
        "statement": r.statement,
        "message": r.message,
        "witness": encode(r.witness),
        "details": encode(r.details),
    }


def run_json(run: RunResults) -> dict[str, Any]:
    """The results document of a run."""
    return {
        "schema_version": SCHEMA_VERSION,
        "navproof_version": run.navproof_version,
        "params": _jsonable(dict(run.params)),
        "environment": _jsonable(dict(run.environment)),
        "obligations": [result_json(r) for r in run.results],
        "judgement": encode(run.judged),
    }


# --- decoding ------------------------------------------------------------------------------------


def decode(tp: Any, data: Any, where: str) -> Any:
    """The typed value of ``data`` read as ``tp`` (InputError naming ``where`` when it is not one)."""
    if isinstance(tp, types.UnionType) or typing.get_origin(tp) is typing.Union:
        return _decode_union(typing.get_args(tp), data, where)
    if tp is type(None):
        if data is None:
            return None
    elif tp is float:
        if isinstance(data, (int, float)) and not isinstance(data, bool):
            return float(data)
        if data in _NONFINITE:
            return float(data)
    elif tp is bool or tp is str:
        if isinstance(data, tp):
            return data
    elif tp is int:
        if isinstance(data, int) and not isinstance(data, bool):
            return data
    elif isinstance(tp, type) and issubclass(tp, enum.Enum):
        try:
            return tp(data)
        except ValueError:
            pass
    elif typing.get_origin(tp) is tuple:
        if isinstance(data, list):
            args = typing.get_args(tp)
            if len(args) == 2 and args[1] is Ellipsis:
                return tuple(decode(args[0], v, f"{where}[{i}]") for i, v in enumerate(data))
            if len(args) == len(data):
                return tuple(decode(a, v, f"{where}[{i}]") for i, (a, v) in enumerate(zip(args, data)))
    elif tp is Point:
        if isinstance(data, Mapping):
            return Point(tuple(Coordinate(str(k), decode(Value, v, f"{where}.{k}")) for k, v in data.items()))
    elif dataclasses.is_dataclass(tp):
        if isinstance(data, Mapping):
            return _decode_record(tp, data, where)
    raise InputError(f"{where}={data!r}: expected {_name(tp)}")


def _decode_union(members: tuple[Any, ...], data: Any, where: str) -> Any:
    # JSON's own type picks the member (records have at most one of each shape in a union).
    for m in members:
        if (
            (data is None and m is type(None))
            or (isinstance(data, bool) and m is bool)
            or (isinstance(data, (int, float)) and not isinstance(data, bool) and m in (int, float))
            or (isinstance(data, str) and (m is str or (m is float and data in _NONFINITE)))
            or (isinstance(data, str) and isinstance(m, type) and issubclass(m, enum.Enum))
            or (isinstance(data, list) and typing.get_origin(m) is tuple)
            or (isinstance(data, Mapping) and dataclasses.is_dataclass(m))
        ):
            if isinstance(data, int) and not isinstance(data, bool) and m is float and int in members:
                continue
            return decode(m, data, where)
    raise InputError(f"{where}={data!r}: expected {' or '.join(_name(m) for m in members)}")


def _decode_record(cls: Any, data: Mapping[str, Any], where: str) -> Any:
    hints = _hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - names)
    if unknown:
        raise InputError(f"{where}.{unknown[0]}={data[unknown[0]]!r}: unknown field of {cls.__name__}")
    kwargs = {}
    for f in dataclasses.fields(cls):
        if f.name in data:
            kwargs[f.name] = decode(hints[f.name], data[f.name], f"{where}.{f.name}")
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise InputError(f"{where}.{f.name}=None: missing field")
    try:
        return cls(**kwargs)
    except AssertionError as exc:
        raise InputError(f"{where}={dict(data)!r}: malformed {cls.__name__} ({exc})") from None


@cache
def _hints(cls: Any) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _name(tp: Any) -> str:
    return getattr(tp, "__name__", str(tp))


def result_from_json(obj: Any, where: str = "obligation") -> Result:
    """Inverse of ``result_json``."""
    if not isinstance(obj, Mapping):
        raise InputError(f"{where}={obj!r}: expected an object")
    for key in ("id", "kind", "variant", "role", "verdict", "seconds", "statement"):
        if key not in obj:
            raise InputError(f"{where}.{key}=None: missing field")
    kind = obj["kind"]
    if kind not in RESULT_KINDS:
        raise InputError(f"{where}.kind={kind!r}: expected one of {', '.join(RESULT_KINDS)}")
    where = f"obligation {obj['id']!r}"
    try:
        return Result(
            id=decode(str, obj["id"], f"{where}.id"),
            kind=kind,
            variant=decode(str | None, obj["variant"], f"{where}.variant"),
            role=obj["role"],
            verdict=decode(Verdict, obj["verdict"], f"{where}.verdict"),
            seconds=decode(float, obj["seconds"], f"{where}.seconds"),
            statement=decode(str, obj["statement"], f"{where}.statement"),
            witness=decode(WITNESSES[kind] | None, obj.get("witness"), f"{where}.witness"),
            message=decode(str, obj.get("message", ""), f"{where}.message"),
            details=decode(DETAILS[kind] | None, obj.get("details"), f"{where}.details"),
        )
    except AssertionError as exc:
        raise InputError(f"{where}: malformed ({exc})") from None


def load_results(obj: Any) -> RunResults:
    """A results document, validated against the shipped schema, as typed results."""
    if not isinstance(obj, Mapping) or "obligations" not in obj:
        raise InputError("results.obligations=None: missing field")
    version = obj.get("schema_version")
    if version != SCHEMA_VERSION:
        raise InputError(f"results.schema_version={version!r}: this navproof reads version {SCHEMA_VERSION}")
    errors = validation_errors(obj)
    if errors:
        raise InputError(errors[0])
    return RunResults(
        results=tuple(result_from_json(o) for o in obj["obligations"]),
        params=obj["params"],
        navproof_version=obj["navproof_version"],
        environment=obj["environment"],
        judged=decode(Judged | None, obj.get("judgement"), "results.judgement"),
    )


# --- the schema ----------------------------------------------------------------------------------


def validation_errors(doc: Any) -> list[str]:
    """Every way ``doc`` breaks the shipped schema, each as ``path: message`` (empty when valid)."""
    import jsonschema  # only readers of results files need it

    validator = jsonschema.Draft202012Validator(shipped_schema())
    return [
        f"results{''.join(f'[{p!r}]' for p in e.absolute_path)}: {e.message}"
        for e in sorted(validator.iter_errors(doc), key=lambda e: list(map(str, e.absolute_path)))
    ]


@cache
def shipped_schema() -> dict[str, Any]:
    """The JSON Schema shipped in the package."""
    return json.loads(resources.files("proofs").joinpath(SCHEMA_FILE).read_text(encoding="utf-8"))


def results_schema() -> dict[str, Any]:
    """The JSON Schema of results.json, derived from the record classes."""
    defs: dict[str, Any] = {"number": {"anyOf": [{"type": "number"}, {"enum": list(_NONFINITE)}]}}
    per_kind = []
    for kind in RESULT_KINDS:
        per_kind.append(
            {
                "if": {"properties": {"kind": {"const": kind}}},
                "then": {
                    "properties": {
                        "details": {"anyOf": [_schema(DETAILS[kind], defs), {"type": "null"}]},
                        "witness": {"anyOf": [_schema(WITNESSES[kind], defs), {"type": "null"}]},
                    }
                },
            }
        )
    rules = [
        # A refutation always carries its witness; a search or a sample never proves.
        {"if": {"properties": {"verdict": {"const": "refuted"}}}, "then": {"properties": {"witness": {"not": {"type": "null"}}}}},
        {
            "if": {"properties": {"kind": {"enum": list(SEARCH_KINDS)}}},
            "then": {"properties": {"verdict": {"not": {"const": "proved"}}}},
        },
        # A mutant is killed, survives or is equivalent (or undecided); an obligation never is.
        {
            "if": {"properties": {"kind": {"const": MUTATION}}},
            "then": {"properties": {"verdict": {"enum": [v.value for v in MUTATION_VERDICTS]}}},
            "else": {"properties": {"verdict": {"not": {"enum": ["killed", "survived", "equivalent"]}}}},
        },
    ]
    fields = ("id", "kind", "variant", "role", "verdict", "seconds", "statement", "message", "witness", "details")
    defs["Obligation"] = {
        "type": "object",
        "description": "The result of one obligation for one configuration (variant null: a claim about the paper).",
        "properties": {
            "id": {"type": "string"},
            "kind": {"enum": list(RESULT_KINDS)},
            "variant": {"type": ["string", "null"]},
            "role": {"enum": list(ROLES)},
            "verdict": {"enum": [v.value for v in Verdict]},
            "seconds": {"type": "number", "minimum": 0},
            "statement": {"type": "string"},
            "message": {"type": "string"},
            "witness": {},
            "details": {},
        },
        "required": list(fields),
        "additionalProperties": False,
        "allOf": per_kind + rules,
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "navproof results",
        "description": "results.json of navproof prove, fuzz and check: every obligation's verdict, witness and details.",
        "type": "object",
        "properties": {
            "schema_version": {"const": SCHEMA_VERSION},
            "navproof_version": {"type": "string"},
            "params": {"type": "object", "description": "The parameters of each configuration, by name."},
            "environment": {"type": "object", "description": "Versions of the tools that produced the evidence."},
            "obligations": {"type": "array", "items": {"$ref": "#/$defs/Obligation"}},
            "judgement": {
                "anyOf": [_schema(Judged, defs), {"type": "null"}],
                "description": "navproof check's overall verdict, acceptances and findings (null for prove and fuzz).",
            },
        },
        "required": ["schema_version", "navproof_version", "params", "environment", "obligations", "judgement"],
        "additionalProperties": False,
        "$defs": dict(sorted(defs.items())),
    }


def _schema(tp: Any, defs: dict[str, Any]) -> dict[str, Any]:
    if isinstance(tp, types.UnionType) or typing.get_origin(tp) is typing.Union:
        return {"anyOf": [_schema(m, defs) for m in typing.get_args(tp)]}
    if tp is type(None):
        return {"type": "null"}
    if tp is float:
        return {"$ref": "#/$defs/number"}
    if tp is int:
        return {"type": "integer"}
    if tp is bool:
        return {"type": "boolean"}
    if tp is str:
        return {"type": "string"}
    if isinstance(tp, type) and issubclass(tp, enum.Enum):
        return {"enum": [m.value for m in tp]}
    if typing.get_origin(tp) is tuple:
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return {"type": "array", "items": _schema(args[0], defs)}
        return {"type": "array", "prefixItems": [_schema(a, defs) for a in args], "minItems": len(args), "maxItems": len(args)}
    if tp is Point:
        if "Point" not in defs:
            defs["Point"] = {
                "type": "object",
                "description": " ".join((Point.__doc__ or "").split()) + " Written as an object of named values, in order.",
                "additionalProperties": _schema(Value, defs),
            }
        return {"$ref": "#/$defs/Point"}
    assert isinstance(tp, type) and dataclasses.is_dataclass(tp), tp
    name = tp.__name__
    if name not in defs:
        defs[name] = {}  # placeholder: records may nest themselves
        hints = _hints(tp)
        doc = " ".join((tp.__doc__ or "").split())
        defs[name] = {
            "type": "object",
            "description": doc,
            "properties": {f.name: _schema(hints[f.name], defs) for f in dataclasses.fields(tp)},
            "required": [f.name for f in dataclasses.fields(tp)],
            "additionalProperties": False,
        }
    return {"$ref": f"#/$defs/{name}"}


if __name__ == "__main__":
    sys.stdout.write(json.dumps(results_schema(), indent=2) + "\n")
