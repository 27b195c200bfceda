"""The controller file format: a supervisor rule tree in a versioned TOML (or JSON) file.

A file names its quantities (a region minimum over the sensors whose ray angle lies in a range
[lo, hi] in degrees or sector widths, through the rear when lo > hi,
one sensor by index or by its Eq. 10-11 role, or an expression), optionally names conditions,
and writes the tree under ``rules`` in the node types of spec/rules.py. The tree is built for a
sensor array when it is asked for (``ControllerFile.tree(params)``): regions are angle ranges, so
one file serves any array. The paper's three trees ship in this format (spec/trees/); the file
is their only source. Every malformed file is one InputError naming the path inside the file.
The JSON Schema of the format is derived from the tables below (``schema``) and shipped as
proofs/tree.schema.json: regenerate it with ``python -m spec.treefile > proofs/tree.schema.json``.
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path
from typing import Any, NoReturn

from spec.errors import InputError, VersionError
from spec.params import RANGES, Params
from spec.rules import (
    Abs,
    Add,
    And,
    Bearing,
    Branch,
    Cmp,
    Cond,
    Const,
    Dist,
    Div,
    Expr,
    Goal,
    Invalid,
    Leaf,
    Memory,
    Min,
    Mul,
    Named,
    Neg,
    Not,
    Or,
    Param,
    Select,
    State,
    Sub,
    Tree,
)
from spec.tomlfile import read_toml

FORMAT = "navproof-tree"
#: Version of the file format; a reader refuses any other (VersionError).
VERSION = 1

TOP_KEYS = ("format", "version", "name", "description", "law", "policy", "memory", "quantities", "conditions", "rules")
#: Keys of one memory slot: its value before the first decision, every value it may hold, what
#: it holds after each state's decision (a state not named keeps the slot's value), and the
#: mirror image of each value (a left-right symmetry; omitted: every value is its own image).
MEMORY_KEYS = ("initial", "values", "next", "mirror")
#: The velocity law and direction policy a user's controller runs with unless its file names others.
DEFAULT_LAW, DEFAULT_POLICY = "arc", "sector"
#: Comparison keys and the operator each stands for.
COMPARISONS = {"lt": "<", "le": "<=", "gt": ">", "ge": ">="}
#: Expression keys taking a list of operands, with the operand count (None: two or more).
OPERATORS: dict[str, int | None] = {"min": None, "add": 2, "sub": 2, "mul": 2, "div": 2}
UNARY = ("neg", "abs")
#: Names every expression may use besides the file's quantities: the goal distance and bearing.
BUILTIN_NAMES = {"rho": "goal distance (Eq. 8)", "xi": "goal bearing in the body frame (Eq. 8)"}
#: Parameters a rule may compare with: every scalar Params field and the derived oP1, oP2, phi_0.
PARAMETERS = (*RANGES, "op1_m", "op2_m", "phi0_rad")
#: Sensors a quantity may name by their role in the Eq. 10-11 rectangle (spec.regions).
ROLES = ("corner-left", "corner-right", "edge-left", "edge-right")
LEAVES = tuple(s.value for s in State)


@dataclass(frozen=True)
class ControllerFile:
    """A checked controller file: its name, where it came from and its text; the tree is built per array."""

    name: str
    origin: str
    description: str
    law: str
    policy: str
    source: str
    path: str = ""  # the absolute path it was read from ("" for a controller made from text)

    @property
    def sha256(self) -> str:
        """The SHA-256 of the file's text: what a saved scenario records to reload this controller."""
        text = self.source[5:] if self.source.startswith("json:") else self.source
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    def tree(self, params: Params) -> Tree:
        """The unguarded rule tree over the sensor array of ``params``."""
        return _built(self.source, self.origin, params)

    def memory(self, params: Params) -> tuple[MemorySlot, ...]:
        """The file's memory slots over the sensor array of ``params`` (none for a memoryless file)."""
        return _memory(self.source, self.origin, params)


@dataclass(frozen=True)
class MemorySlot:
    """One memory slot of a stateful controller: its node, the values it may hold and, per state
    (State order), the expression of what it holds after a decision in that state."""

    node: Memory
    values: tuple[float, ...]
    next: tuple[Expr, ...]


def load_controller(path: str | Path) -> ControllerFile:
    """Read and check a controller file (.toml, or .json); every problem is one InputError line."""
    p = Path(path)
    if p.suffix == ".json":
        try:
            text = p.read_text(encoding="utf-8")
            data = json.loads(text)
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise InputError(f"controller={str(p)!r}: cannot read as JSON ({exc})") from None
        # Keep one text form: the JSON document is the source, parsed again on each build.
        return replace(_checked(data, p.name, "json:" + text), path=str(p.resolve()))
    data = read_toml(p, "controller", InputError)  # the file's OS, encoding and syntax errors, one line each
    return replace(_checked(data, p.name, p.read_text(encoding="utf-8")), path=str(p.resolve()))


def controller_from_text(text: str, origin: str) -> ControllerFile:
    """A controller from TOML text (``origin`` names it in messages)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"controller={origin!r}: not valid TOML ({exc})") from None
    return _checked(data, origin, text)


def _checked(data: Any, origin: str, source: str) -> ControllerFile:
    from spec.pipeline import LAWS, STEERING  # spec.pipeline builds on this module: imported here

    b = Builder(origin, data, None)
    b.build()  # structure, names and types: everything but the sensor array
    law, policy = data.get("law", DEFAULT_LAW), data.get("policy", DEFAULT_POLICY)
    if law not in LAWS:
        b.fail("law", f"{law!r}: expected one of {', '.join(LAWS)}")
    if policy not in STEERING:
        b.fail("policy", f"{policy!r}: expected one of {', '.join(STEERING)}")
    return ControllerFile(name=b.name, origin=origin, description=b.description, law=law, policy=policy, source=source)


def parse_source(source: str) -> Any:
    """A controller's stored text parsed again (TOML, or JSON behind the ``json:`` prefix)."""
    return json.loads(source[5:]) if source.startswith("json:") else tomllib.loads(source)


@lru_cache(maxsize=256)
def _built(source: str, origin: str, params: Params) -> Tree:
    return Builder(origin, parse_source(source), params).build()


@lru_cache(maxsize=256)
def _memory(source: str, origin: str, params: Params) -> tuple[MemorySlot, ...]:
    b = Builder(origin, parse_source(source), params)
    b.build()
    return b.memory_slots()


class Builder:
    """Builds one file's tree; with ``params`` None it checks everything the sensor array does not decide.
    A properties file (spec.propfile) builds its conditions with it over the controller's names."""

    def __init__(self, origin: str, data: Any, params: Params | None) -> None:
        self.origin, self.params = origin, params
        if not isinstance(data, Mapping):
            self.fail("", f"expected a table, got {data!r}")
        self.data = data
        self.quantities = self.table("quantities")
        self.conditions = self.table("conditions")
        self.memory = self.table("memory")
        self._slots = {name: self.slot_node(i, name) for i, name in enumerate(self.memory)}
        self._exprs: dict[str, Expr] = {}
        self._conds: dict[str, Cond] = {}
        self._resolving: list[str] = []
        self.name = self.text("name")
        self.description = self.text("description", optional=True)

    def fail(self, path: str, why: str) -> NoReturn:
        raise InputError(f"{self.origin}: {path}: {why}" if path else f"{self.origin}: {why}")

    def slot_node(self, i: int, name: str) -> Memory:
        path = f"memory.{name}"
        spec = self.memory[name]
        if not isinstance(spec, Mapping) or set(spec) - set(MEMORY_KEYS) or not {"initial", "values"} <= set(spec):
            self.fail(path, f"expected a table with initial, values and optionally next and mirror; got {spec!r}")
        if name in BUILTIN_NAMES or name in PARAMETERS or name in self.quantities:
            self.fail(path, f"{name!r} is already a quantity or built-in name")
        values = spec["values"]
        if not isinstance(values, list) or not values or not all(_is_number(v) for v in values):
            self.fail(f"{path}.values", f"expected a non-empty list of numbers, got {values!r}")
        if not _is_number(spec["initial"]) or spec["initial"] not in values:
            self.fail(f"{path}.initial", f"expected one of values={values!r}, got {spec['initial']!r}")
        mirror = spec.get("mirror", values)
        if not isinstance(mirror, list) or not all(_is_number(v) for v in mirror) or sorted(mirror) != sorted(values):
            self.fail(f"{path}.mirror", f"expected the image of each of values={values!r}, a permutation of them; got {mirror!r}")
        image = () if mirror == values else tuple(float(v) for v in mirror)
        return Memory(i, name, float(spec["initial"]), tuple(float(v) for v in values), image)

    def memory_slots(self) -> tuple[MemorySlot, ...]:
        out = []
        for name, node in self._slots.items():
            spec = self.memory[name]
            nxt = spec.get("next", {})
            if not isinstance(nxt, Mapping) or set(nxt) - set(LEAVES):
                self.fail(f"memory.{name}.next", f"expected a table keyed by states ({', '.join(LEAVES)}), got {nxt!r}")
            exprs = tuple(self.expr(nxt[s.value], f"memory.{name}.next.{s.value}") if s.value in nxt else node for s in State)
            out.append(MemorySlot(node, tuple(float(v) for v in spec["values"]), exprs))
        return tuple(out)

    def table(self, key: str) -> Mapping[str, Any]:
        value = self.data.get(key, {})
        if not isinstance(value, Mapping):
            self.fail(key, f"expected a table, got {value!r}")
        return value

    def text(self, key: str, optional: bool = False) -> str:
        value = self.data.get(key, "" if optional else None)
        if not isinstance(value, str) or not (value or optional):
            self.fail(key, f"expected a non-empty string, got {value!r}")
        return value

    def build(self) -> Tree:
        for key in self.data:
            if key not in TOP_KEYS:
                self.fail(key, f"unknown key (allowed: {', '.join(TOP_KEYS)})")
        if self.data.get("format") != FORMAT:
            self.fail("format", f"expected {FORMAT!r}, got {self.data.get('format')!r}")
        version = self.data.get("version")
        if version != VERSION:
            raise VersionError(f"{self.origin}: version: {version!r}, this navproof reads version {VERSION}")
        for name in self.quantities:
            self.named_expr(name)
        for name in self.conditions:
            self.named_cond(name)
        self.memory_slots()  # every next-value expression checked with the rest of the file
        if "rules" not in self.data:
            self.fail("rules", "missing: the file has no rule tree")
        return self.tree(self.data["rules"], "rules", ())

    # ---- quantities and conditions by name -----------------------------------------------------

    def named_expr(self, name: str) -> Expr:
        if name in self._exprs:
            return self._exprs[name]
        path = f"quantities.{name}"
        if name in BUILTIN_NAMES or name in PARAMETERS:
            self.fail(path, f"{name!r} is a built-in name and cannot be redefined")
        if name in self._resolving:
            self.fail(path, f"defined in terms of itself ({' -> '.join([*self._resolving, name])})")
        spec = self.quantities[name]
        if not isinstance(spec, Mapping) or len(spec) != 1:
            self.fail(path, f"expected one of region = [lo, hi], sensor = ..., expr = ...; got {spec!r}")
        ((kind, value),) = spec.items()
        self._resolving.append(name)
        try:
            if kind == "region":
                out: Expr = self.region(name, value, f"{path}.region")
            elif kind == "sensor":
                out = self.sensor(value, f"{path}.sensor")
            elif kind == "expr":
                out = self.expr(value, f"{path}.expr")
            else:
                self.fail(f"{path}.{kind}", "unknown quantity kind (allowed: region, sensor, expr)")
        finally:
            self._resolving.pop()
        self._exprs[name] = out
        return out

    def named_cond(self, name: str) -> Cond:
        if name in self._conds:
            return self._conds[name]
        if name in self._resolving:
            self.fail(f"conditions.{name}", f"defined in terms of itself ({' -> '.join([*self._resolving, name])})")
        self._resolving.append(name)
        try:
            out = self.cond(self.conditions[name], f"conditions.{name}")
        finally:
            self._resolving.pop()
        self._conds[name] = out
        return out

    def angle(self, value: Any, path: str) -> float | None:
        """A bound in radians: degrees as a number, or ``{ sectors = k }`` (k sector widths)."""
        if _is_number(value):
            return math.radians(float(value))
        if isinstance(value, Mapping) and set(value) == {"sectors"} and _is_number(value["sectors"]):
            return None if self.params is None else float(value["sectors"]) * self.params.sector_width_rad
        self.fail(path, f"expected an angle in degrees or {{ sectors = k }}, got {value!r}")

    def region(self, name: str, value: Any, path: str) -> Expr:
        if not isinstance(value, list) or len(value) != 2:
            self.fail(path, f"expected [lo, hi], got {value!r}")
        lo, hi = self.angle(value[0], f"{path}[0]"), self.angle(value[1], f"{path}[1]")
        if self.params is None or lo is None or hi is None:
            return Named(name, Min(()))
        tol = self.params.sector_tol_rad

        def inside(a: float) -> bool:
            # lo > hi is a range through the rear: [150, -150] is every ray within 30 degrees of behind.
            return lo - tol <= a <= hi + tol if lo <= hi else a >= lo - tol or a <= hi + tol

        members = tuple(Dist(i) for i, s in enumerate(self.params.sensors.sonars) if inside(s.delta_rad))
        if not members:
            angles = [round(s.delta_rad, 4) for s in self.params.sensors.sonars]
            self.fail(path, f"no sensor of sensors={angles!r} has its ray in [{lo:.4f}, {hi:.4f}] rad (widened by {tol!r})")
        return Named(name, Min(members))

    def sensor(self, value: Any, path: str) -> Expr:
        if isinstance(value, str) and value in ROLES:
            if self.params is None:
                return Dist(0)
            from spec.regions import regions

            reg = regions(self.params)
            side = 0 if value.endswith("left") else 1
            return Dist((reg.corner_pair if value.startswith("corner") else reg.edge_pair)[side])
        return self.dist(value, path)

    def dist(self, value: Any, path: str) -> Dist:
        if not isinstance(value, int) or isinstance(value, bool) or value < 0:
            self.fail(path, f"expected a sensor index or one of {', '.join(ROLES)}, got {value!r}")
        if self.params is not None and value >= len(self.params.sensors):
            self.fail(path, f"sensor {value!r} does not exist (the array has {len(self.params.sensors)})")
        return Dist(value)

    # ---- expressions, conditions, trees --------------------------------------------------------

    def expr(self, value: Any, path: str) -> Expr:
        if _is_number(value):
            return Const(float(value))
        if isinstance(value, str):
            if value in self.quantities:
                return self.named_expr(value)
            if value in self._slots:
                return self._slots[value]
            if value == "rho":
                return Goal()
            if value == "xi":
                return Bearing()
            if value in PARAMETERS:
                return Param(value)
            if value in self.conditions:
                self.fail(path, f"{value!r} is a condition, expected an expression")
            self.fail(path, f"unknown quantity {value!r}")
        if isinstance(value, Mapping) and set(value) == {"if", "then", "else"}:
            # A conditional value (what a memory slot holds next, say): only the chosen side counts.
            return Select(
                self.cond(value["if"], f"{path}.if"),
                self.expr(value["then"], f"{path}.then"),
                self.expr(value["else"], f"{path}.else"),
            )
        key, arg = self.single(value, path, "an expression")
        at = f"{path}.{key}"
        if key in OPERATORS:
            args = self.operands(arg, at, OPERATORS[key])
            parts = tuple(self.expr(a, f"{at}[{i}]") for i, a in enumerate(args))
            if key == "min":
                return Min(parts)
            a, b = parts
            return Add(a, b) if key == "add" else Sub(a, b) if key == "sub" else Mul(a, b) if key == "mul" else Div(a, b)
        if key in UNARY:
            return (Neg if key == "neg" else Abs)(self.expr(arg, at))
        if key == "dist":
            return self.dist(arg, at)
        if key in COMPARISONS or key in ("and", "or", "not", "invalid"):
            self.fail(at, f"{key!r} is a condition, expected an expression")
        self.fail(at, f"unknown node {key!r} (expressions: {', '.join([*OPERATORS, *UNARY, 'dist'])})")

    def cond(self, value: Any, path: str) -> Cond:
        if isinstance(value, str):
            if value in self.conditions:
                return self.named_cond(value)
            if value in self.quantities or value in PARAMETERS or value in BUILTIN_NAMES:
                self.fail(path, f"{value!r} is an expression, expected a condition")
            self.fail(path, f"unknown condition {value!r}")
        key, arg = self.single(value, path, "a condition")
        at = f"{path}.{key}"
        if key in COMPARISONS:
            a, b = self.operands(arg, at, 2)
            return Cmp(COMPARISONS[key], self.expr(a, f"{at}[0]"), self.expr(b, f"{at}[1]"))
        if key in ("and", "or"):
            parts = tuple(self.cond(c, f"{at}[{i}]") for i, c in enumerate(self.operands(arg, at, None)))
            return And(parts) if key == "and" else Or(parts)
        if key == "not":
            return Not(self.cond(arg, at))
        if key == "invalid":
            return Invalid(self.dist(arg, at).index)
        if key in OPERATORS or key in UNARY or key == "dist":
            self.fail(at, f"{key!r} is an expression, expected a condition")
        self.fail(at, f"unknown node {key!r} (conditions: {', '.join([*COMPARISONS, 'and', 'or', 'not', 'invalid'])})")

    def tree(self, value: Any, path: str, decided: tuple[tuple[Cond, bool, str], ...]) -> Tree:
        if isinstance(value, str):
            if value not in LEAVES:
                self.fail(path, f"unknown leaf {value!r} (leaves: {', '.join(LEAVES)})")
            return Leaf(State(value))
        if not isinstance(value, Mapping):
            self.fail(path, f"expected a leaf name or a table with if, then, else; got {value!r}")
        for key in value:
            if key not in ("if", "then", "else"):
                self.fail(f"{path}.{key}", "unknown key in a branch (allowed: if, then, else)")
        for key in ("if", "then", "else"):
            if key not in value:
                self.fail(f"{path}.{key}", "missing: a branch needs if, then and else")
        cond = self.cond(value["if"], f"{path}.if")
        for earlier, held, where in decided:
            if earlier == cond:
                dead = "else" if held else "then"
                self.fail(f"{path}.{dead}", f"unreachable: the condition was already decided {str(held).lower()} at {where}")
        then = self.tree(value["then"], f"{path}.then", (*decided, (cond, True, path)))
        else_ = self.tree(value["else"], f"{path}.else", (*decided, (cond, False, path)))
        return Branch(cond, then, else_)

    def single(self, value: Any, path: str, what: str) -> tuple[str, Any]:
        if not isinstance(value, Mapping) or len(value) != 1:
            self.fail(path, f"expected {what} (a name or a one-key table), got {value!r}")
        ((key, arg),) = value.items()
        return str(key), arg

    def operands(self, value: Any, path: str, count: int | None) -> list[Any]:
        if not isinstance(value, list) or (len(value) != count if count is not None else len(value) < 2):
            want = f"{count} operands" if count is not None else "two or more operands"
            self.fail(path, f"expected a list of {want}, got {value!r}")
        return value


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


# ---- the JSON Schema, derived from the tables above ----------------------------------------------


def schema() -> dict[str, Any]:
    """The JSON Schema of a controller file (TOML read as JSON), built from this module's tables."""

    def one_key(key: str, value: dict[str, Any]) -> dict[str, Any]:
        return {"type": "object", "properties": {key: value}, "required": [key], "additionalProperties": False}

    def operands(count: int | None, ref: str) -> dict[str, Any]:
        items: dict[str, Any] = {"type": "array", "items": {"$ref": ref}, "minItems": count or 2}
        if count is not None:
            items["maxItems"] = count
        return items

    index = {"type": "integer", "minimum": 0}
    angle = {"oneOf": [{"type": "number"}, one_key("sectors", {"type": "number"})]}
    expr = {
        "oneOf": [
            {"type": "number"},
            {"type": "string", "description": "a quantity of the file, a parameter, or " + ", ".join(BUILTIN_NAMES)},
            *(one_key(k, operands(n, "#/$defs/expr")) for k, n in OPERATORS.items()),
            *(one_key(k, {"$ref": "#/$defs/expr"}) for k in UNARY),
            one_key("dist", index),
            {
                "type": "object",
                "properties": {
                    "if": {"$ref": "#/$defs/cond"},
                    "then": {"$ref": "#/$defs/expr"},
                    "else": {"$ref": "#/$defs/expr"},
                },
                "required": ["if", "then", "else"],
                "additionalProperties": False,
            },
        ]
    }
    cond = {
        "oneOf": [
            {"type": "string", "description": "a condition of the file"},
            *(one_key(k, operands(2, "#/$defs/expr")) for k in COMPARISONS),
            *(one_key(k, operands(None, "#/$defs/cond")) for k in ("and", "or")),
            one_key("not", {"$ref": "#/$defs/cond"}),
            one_key("invalid", index),
        ]
    }
    tree = {
        "oneOf": [
            {"enum": list(LEAVES)},
            {
                "type": "object",
                "properties": {
                    "if": {"$ref": "#/$defs/cond"},
                    "then": {"$ref": "#/$defs/tree"},
                    "else": {"$ref": "#/$defs/tree"},
                },
                "required": ["if", "then", "else"],
                "additionalProperties": False,
            },
        ]
    }
    quantity = {
        "oneOf": [
            one_key("region", {"type": "array", "items": angle, "minItems": 2, "maxItems": 2}),
            one_key("sensor", {"oneOf": [index, {"enum": list(ROLES)}]}),
            one_key("expr", {"$ref": "#/$defs/expr"}),
        ]
    }
    slot = {
        "type": "object",
        "properties": {
            "initial": {"type": "number"},
            "values": {"type": "array", "items": {"type": "number"}, "minItems": 1},
            "next": {"type": "object", "propertyNames": {"enum": list(LEAVES)}, "additionalProperties": {"$ref": "#/$defs/expr"}},
            "mirror": {"type": "array", "items": {"type": "number"}, "description": "the mirror image of each value"},
        },
        "required": ["initial", "values"],
        "additionalProperties": False,
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": f"https://navproof.invalid/tree.schema.v{VERSION}.json",
        "title": "navproof controller file",
        "type": "object",
        "properties": {
            "format": {"const": FORMAT},
            "version": {"const": VERSION},
            "name": {"type": "string", "minLength": 1},
            "description": {"type": "string"},
            "law": {"type": "string", "description": f"velocity law (default {DEFAULT_LAW})"},
            "policy": {"type": "string", "description": f"direction policy (default {DEFAULT_POLICY})"},
            "memory": {"type": "object", "additionalProperties": {"$ref": "#/$defs/slot"}},
            "quantities": {"type": "object", "additionalProperties": {"$ref": "#/$defs/quantity"}},
            "conditions": {"type": "object", "additionalProperties": {"$ref": "#/$defs/cond"}},
            "rules": {"$ref": "#/$defs/tree"},
        },
        "required": ["format", "version", "name", "rules"],
        "additionalProperties": False,
        "$defs": {"expr": expr, "cond": cond, "tree": tree, "quantity": quantity, "slot": slot},
    }


if __name__ == "__main__":
    sys.stdout.write(json.dumps(schema(), indent=2) + "\n")


__all__ = ["FORMAT", "VERSION", "ControllerFile", "MemorySlot", "controller_from_text", "load_controller", "schema"]
