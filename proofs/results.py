"""Verdicts and results: frozen objects that every output (table, JSON, JUnit, report) renders.

``proved`` only ever comes from a solver answering unsat (or a symbolic identity simplifying to
zero); ``not_refuted`` is what a search that found nothing reports, and never counts as proved.
"""

from __future__ import annotations

import enum
import json
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from spec.errors import InputError


class Verdict(enum.StrEnum):
    """What an obligation's check concluded."""

    proved = "proved"
    refuted = "refuted"
    not_refuted = "not_refuted"
    unknown = "unknown"
    error = "error"


KINDS = ("symbolic", "smt", "fuzz", "sim")
ROLES = ("requirement", "audit")


@dataclass(frozen=True)
class Result:
    """The outcome of one obligation for one configuration."""

    id: str
    kind: str
    variant: str | None
    role: str
    verdict: Verdict
    seconds: float
    statement: str
    witness: Mapping[str, Any] | None = None
    message: str = ""
    details: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        assert self.kind in KINDS, self.kind
        assert self.role in ROLES, self.role
        assert isinstance(self.verdict, Verdict), self.verdict
        # Falsification can fail to refute, never prove; proofs never merely "not refute".
        assert not (self.kind in ("fuzz", "sim") and self.verdict is Verdict.proved), self.id
        assert not (self.verdict is Verdict.refuted and self.witness is None), self.id

    @property
    def passes(self) -> bool:
        """Whether this result lets a run succeed: proved, or (for a search) not refuted."""
        if self.verdict is Verdict.proved:
            return True
        return self.verdict is Verdict.not_refuted and self.kind in ("fuzz", "sim")

    @property
    def fails_run(self) -> bool:
        """A requirement that does not pass fails the run; audits never do."""
        return self.role == "requirement" and not self.passes

    def witness_line(self) -> str:
        """The witness in one short line for tables."""
        if not self.witness:
            return ""
        parts = []
        for k, v in self.witness.items():
            if isinstance(v, (list, tuple)):
                v = "[" + ",".join(_short(x) for x in v) + "]"
            else:
                v = _short(v)
            parts.append(f"{k}={v}")
        return " ".join(parts)

    def to_json(self) -> dict[str, Any]:
        """The documented JSON object of one obligation."""
        return {
            "id": self.id,
            "kind": self.kind,
            "variant": self.variant,
            "role": self.role,
            "verdict": self.verdict.value,
            "seconds": round(self.seconds, 6),
            "statement": self.statement,
            "witness": _jsonable(self.witness),
            "message": self.message,
            "details": _jsonable(dict(self.details)),
        }

    @staticmethod
    def from_json(obj: Mapping[str, Any]) -> Result:
        """Inverse of ``to_json`` (raises InputError naming the bad field)."""
        try:
            return Result(
                id=str(obj["id"]),
                kind=obj["kind"],
                variant=obj["variant"],
                role=obj["role"],
                verdict=Verdict(obj["verdict"]),
                seconds=float(obj["seconds"]),
                statement=str(obj["statement"]),
                witness=obj.get("witness"),
                message=str(obj.get("message", "")),
                details=obj.get("details") or {},
            )
        except KeyError as exc:
            raise InputError(f"obligation.{exc.args[0]}=None: missing field") from None
        except (ValueError, AssertionError) as exc:
            raise InputError(f"obligation={obj.get('id')!r}: malformed ({exc})") from None


def _short(x: object) -> str:
    if isinstance(x, float):
        return f"{x:.6g}"
    return str(x)


def _jsonable(x: Any) -> Any:
    """JSON-safe copy: non-finite floats become strings ("nan", "inf", "-inf")."""
    if isinstance(x, float):
        return x if math.isfinite(x) else repr(x)
    if isinstance(x, Mapping):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, enum.Enum):
        return x.value
    if x is None or isinstance(x, (str, int, bool)):
        return x
    if hasattr(x, "item"):  # numpy scalars
        return _jsonable(x.item())
    return str(x)


@dataclass(frozen=True)
class RunResults:
    """All results of one run, with the context a report needs."""

    results: tuple[Result, ...]
    params: Mapping[str, Any]
    navproof_version: str
    environment: Mapping[str, Any] = field(default_factory=dict)

    @property
    def exit_code(self) -> int:
        """0 when no requirement fails, 1 otherwise (2 is the CLI's, for usage errors)."""
        return 1 if any(r.fails_run for r in self.results) else 0

    def to_json(self) -> dict[str, Any]:
        """The documented results document."""
        return {
            "navproof_version": self.navproof_version,
            "params": _jsonable(dict(self.params)),
            "environment": _jsonable(dict(self.environment)),
            "obligations": [r.to_json() for r in self.results],
        }

    def dumps(self) -> str:
        """JSON text of ``to_json``."""
        return json.dumps(self.to_json(), indent=2, allow_nan=False) + "\n"

    @staticmethod
    def from_json(obj: Mapping[str, Any]) -> RunResults:
        """Inverse of ``to_json``."""
        if not isinstance(obj, Mapping) or "obligations" not in obj:
            raise InputError("results.obligations=None: missing field")
        return RunResults(
            results=tuple(Result.from_json(o) for o in obj["obligations"]),
            params=obj.get("params") or {},
            navproof_version=str(obj.get("navproof_version")),
            environment=obj.get("environment") or {},
        )


def counts(results: Iterable[Result]) -> dict[str, int]:
    """Number of results per verdict."""
    out = {v.value: 0 for v in Verdict}
    for r in results:
        out[r.verdict.value] += 1
    return out
