"""User-written properties: a versioned TOML file of claims in the rule language of the tree files.

A property is stated over the quantities and conditions of the controller it is checked against
(its tree file's ``quantities`` and ``conditions``), the file's own extra ones, the parameters, the
goal quantities ``rho`` and ``xi`` and the leaf states::

    format = "navproof-properties"
    version = 1

    [quantities]                     # optional, in the tree file's forms
    DB = { region = [120, -120] }

    [[property]]
    id = "USER-REAR-WATCHED"         # upper case, not a catalogue id
    statement = "An echo behind inside the security zone means the robot never backs up."
    when = { lt = ["DB", "zone"] }   # a condition ...
    never = ["Backward"]             # ... under which the state is none of these
    # domain = "sonar"               # sonar (default), nonfinite or double
    # semantics = ["real", "double"] # both by default

    [[property]]
    id = "USER-CAN-BACK-UP"
    statement = "Some input makes the robot back up."
    reach = "Backward"               # some realisable input yields this state

    [[property]]
    id = "USER-SLOW-NEAR"
    statement = "An echo ahead nearer than oP2 keeps the speed at or below 0.1 m/s."
    when = { lt = ["DC", "op2_m"] }  # a condition ...
    command = { speed_at_most = 0.1 }  # ... under which the command (v, omega) keeps this
    # command = { turn_rate_at_most = 0.5 }            |omega| <= 0.5 rad/s
    # command = { forbid = ["reverses"] }               no v < 0 (and moves-forward, rotates-left/right)
    # domain = "sonar"                                  sonar (default), nonfinite or double

Each becomes one SMT obligation per configuration, decided by z3 like the catalogue's ``never``
and ``reach`` properties (witnesses replayed on the compiled controller); a ``command`` property
like the command-level catalogue (``spec.commands``), over the whole pipeline's (v, omega) in IEEE
doubles. A bound is any expression of the rule language (a number, a parameter, a quantity); a
NaN command exceeds no bound (CMD-FINITE is about NaN). Every malformed file is
one InputError naming the path inside the file. JSON Schema: proofs/properties.schema.json
(``python -m spec.propfile > proofs/properties.schema.json``).
"""

from __future__ import annotations

import json
import re
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NoReturn

from spec.errors import InputError, VersionError
from spec.params import Params
from spec.properties import BY_ID, DOMAINS, SEMANTICS, Claims, Label, Never, Property
from spec.rules import Abs, Cmp, Cond, Const, Expr, Or, State
from spec.tomlfile import read_toml
from spec.treefile import Builder, ControllerFile, parse_source
from spec.treefile import schema as tree_schema

FORMAT = "navproof-properties"
#: Version of the file format; a reader refuses any other (VersionError).
VERSION = 1
TOP_KEYS = ("format", "version", "description", "quantities", "conditions", "property")
PROPERTY_KEYS = ("id", "statement", "when", "never", "reach", "command", "domain", "semantics")
#: What a ``command`` table may require of (v, omega): a bound on |v| or |omega|, or forbidden motions.
COMMAND_KEYS = ("speed_at_most", "turn_rate_at_most", "forbid")
#: Forbidden motions, as ``spec.commands``' violations: v > 0, v < 0, omega > 0, omega < 0.
MOTIONS = ("moves-forward", "reverses", "rotates-left", "rotates-right")
#: A property id: upper-case words and digits joined by hyphens, as the catalogue's.
ID = re.compile(r"[A-Z][A-Z0-9]*(-[A-Z0-9]+)*")
STATES = tuple(s.value for s in State)


@dataclass(frozen=True)
class UserProperty:
    """One checked property of a file: its claim is built per controller and sensor array."""

    id: str
    statement: str
    index: int  # its place in the file's ``property`` list
    kind: str  # never, reach or command
    states: tuple[str, ...]
    domain: str
    semantics: tuple[str, ...]


@dataclass(frozen=True)
class UserCommand:
    """A ``command`` property built against one controller: when ``when`` holds, (v, omega) keeps its bound."""

    id: str
    statement: str
    domain: str
    when: Cond
    requirement: str  # the file's words: "|v| <= ...", "no reverses", ...
    speed_at_most: Expr | None = None
    turn_rate_at_most: Expr | None = None
    forbid: tuple[str, ...] = ()

    def violated(self, v: Expr, omega: Expr) -> Cond:
        """The command (v, omega) breaks the requirement (comparisons are false on NaN)."""
        zero = Const(0.0)
        parts: list[Cond] = []
        if self.speed_at_most is not None:
            parts.append(Cmp(">", Abs(v), self.speed_at_most))
        if self.turn_rate_at_most is not None:
            parts.append(Cmp(">", Abs(omega), self.turn_rate_at_most))
        motion = {
            "moves-forward": Cmp(">", v, zero),
            "reverses": Cmp("<", v, zero),
            "rotates-left": Cmp(">", omega, zero),
            "rotates-right": Cmp("<", omega, zero),
        }
        parts += [motion[m] for m in self.forbid]
        return parts[0] if len(parts) == 1 else Or(tuple(parts))


@dataclass(frozen=True)
class PropertyFile:
    """A checked properties file: where it came from, its text and its properties."""

    origin: str
    source: str
    properties: tuple[UserProperty, ...]

    def catalogue(self, controller: ControllerFile, params: Params) -> tuple[Property, ...]:
        """The file's properties as catalogue entries about ``controller`` on the array of ``params``."""
        b = _builder(self, controller, params)
        out = []
        for p in self.properties:
            if p.kind == "command":
                continue
            if p.kind == "reach":
                said = f"written by the user in {self.origin}; navproof does not judge whether it restates a rule"
                label = Label("consequence", said)
                out.append(
                    Property(p.id, p.statement, "reach", label, domain=p.domain, semantics=p.semantics, state=State(p.states[0]))
                )
                continue
            when = b.cond(_data(self)["property"][p.index]["when"], f"property[{p.index}].when")
            out.append(Property(p.id, p.statement, "never", domain=p.domain, semantics=p.semantics, claims=_claims(p, when)))
        return tuple(out)

    def premise(self, pid: str, controller: ControllerFile, params: Params) -> Cond:
        """The ``when`` of the never or command property ``pid``, about ``controller`` on the array of ``params``."""
        (p,) = [p for p in self.properties if p.id == pid]
        assert p.kind != "reach", pid
        return _builder(self, controller, params).cond(_data(self)["property"][p.index]["when"], f"property[{p.index}].when")

    def commands(self, controller: ControllerFile, params: Params) -> tuple[UserCommand, ...]:
        """The file's ``command`` properties about ``controller`` on the array of ``params``."""
        b = _builder(self, controller, params)
        rows = _data(self)["property"]
        return tuple(_command(b, rows[p.index], p) for p in self.properties if p.kind == "command")


def _command(b: Builder, row: Mapping[str, Any], p: UserProperty) -> UserCommand:
    """One ``command`` row built (the row was checked at load: paths only for what the array decides)."""
    at = f"property[{p.index}]"
    when = b.cond(row["when"], f"{at}.when")
    table = row["command"]
    bound = {k: b.expr(table[k], f"{at}.command.{k}") for k in ("speed_at_most", "turn_rate_at_most") if k in table}
    words = [f"|v| <= {table['speed_at_most']!r}"] if "speed_at_most" in table else []
    words += [f"|omega| <= {table['turn_rate_at_most']!r}"] if "turn_rate_at_most" in table else []
    words += [f"never {m}" for m in table.get("forbid", ())]
    return UserCommand(
        p.id,
        p.statement,
        p.domain,
        when,
        ", ".join(words),
        bound.get("speed_at_most"),
        bound.get("turn_rate_at_most"),
        tuple(table.get("forbid", ())),
    )


def _check_command(b: Builder, row: Mapping[str, Any], at: str, fail: Any) -> None:
    """A ``command`` table: one or more of COMMAND_KEYS, bounds as expressions, motions by name."""
    table = row["command"]
    if not isinstance(table, Mapping) or not table:
        fail(f"{at}.command", f"expected a table of {', '.join(COMMAND_KEYS)}, got {table!r}")
    for key in table:
        if key not in COMMAND_KEYS:
            fail(f"{at}.command.{key}", f"unknown key (allowed: {', '.join(COMMAND_KEYS)})")
    for key in ("speed_at_most", "turn_rate_at_most"):
        if key in table:
            if isinstance(table[key], bool) or (isinstance(table[key], int | float) and not table[key] >= 0):
                fail(f"{at}.command.{key}", f"expected a bound >= 0, got {table[key]!r}")
            b.expr(table[key], f"{at}.command.{key}")
    if "forbid" in table:
        motions = table["forbid"]
        if not isinstance(motions, list) or not motions:
            fail(f"{at}.command.forbid", f"expected a list of motions, got {motions!r}")
        for j, m in enumerate(motions):
            if m not in MOTIONS:
                fail(f"{at}.command.forbid[{j}]", f"unknown motion {m!r} (motions: {', '.join(MOTIONS)})")


def _claims(p: UserProperty, when: Cond) -> Claims:
    """The catalogue's claims function of a never property: its one premise, whatever the quantities."""
    states = frozenset(State(s) for s in p.states)
    return lambda q, n: (Never(p.id.lower(), when, states),)


def _data(pf: PropertyFile) -> Any:
    """The file's parsed text."""
    return parse_source(pf.source)


def _builder(pf: PropertyFile, controller: ControllerFile, params: Params | None) -> Builder:
    """A tree builder over the controller's names and the file's extra ones (names in ``pf``'s messages)."""
    ctl, own = parse_source(controller.source), _data(pf)
    for key in ("quantities", "conditions"):
        for name in own.get(key, {}):
            if name in ctl.get("quantities", {}) or name in ctl.get("conditions", {}):
                raise InputError(f"{pf.origin}: {key}.{name}: already defined by the controller {controller.origin}")
    merged = {
        "format": ctl["format"],
        "version": ctl["version"],
        "name": ctl["name"],
        "quantities": {**ctl.get("quantities", {}), **own.get("quantities", {})},
        "conditions": {**ctl.get("conditions", {}), **own.get("conditions", {})},
    }
    return Builder(pf.origin, merged, params)


def load_properties(path: str | Path, controller: ControllerFile) -> PropertyFile:
    """Read and check a properties file against ``controller``'s names; every problem is one InputError line."""
    p = Path(path)
    data = read_toml(p, "properties", InputError)
    return properties_from_data(data, p.name, p.read_text(encoding="utf-8"), controller)


def properties_from_data(data: Any, origin: str, source: str, controller: ControllerFile) -> PropertyFile:
    """Check parsed TOML as a properties file (``source`` its text, ``origin`` its name in messages)."""

    def fail(path: str, why: str) -> NoReturn:
        raise InputError(f"{origin}: {path}: {why}")

    if not isinstance(data, Mapping):
        raise InputError(f"{origin}: expected a table, got {data!r}")
    for key in data:
        if key not in TOP_KEYS:
            fail(key, f"unknown key (allowed: {', '.join(TOP_KEYS)})")
    if data.get("format") != FORMAT:
        fail("format", f"expected {FORMAT!r}, got {data.get('format')!r}")
    if data.get("version") != VERSION:
        raise VersionError(f"{origin}: version: {data.get('version')!r}, this navproof reads version {VERSION}")
    rows = data.get("property")
    if not isinstance(rows, list) or not rows:
        fail("property", "expected one or more [[property]] tables")
    pf = PropertyFile(origin, source, ())
    b = _builder(pf, controller, None)
    for key in ("quantities", "conditions"):
        table = data.get(key, {})
        if not isinstance(table, Mapping):
            fail(key, f"expected a table, got {table!r}")
        for name in table:
            (b.named_expr if key == "quantities" else b.named_cond)(name)
    out: list[UserProperty] = []
    for i, row in enumerate(rows):
        at = f"property[{i}]"
        if not isinstance(row, Mapping):
            fail(at, f"expected a table, got {row!r}")
        for key in row:
            if key not in PROPERTY_KEYS:
                fail(f"{at}.{key}", f"unknown key (allowed: {', '.join(PROPERTY_KEYS)})")
        pid, statement = row.get("id"), row.get("statement")
        if not isinstance(pid, str) or not ID.fullmatch(pid):
            fail(f"{at}.id", f"expected an upper-case id such as 'USER-REAR-WATCHED', got {pid!r}")
        if pid in BY_ID or any(p.id == pid for p in out):
            fail(f"{at}.id", f"{pid!r} is already a property's id")
        if not isinstance(statement, str) or not statement.strip():
            fail(f"{at}.statement", f"expected the sentence the property claims, got {statement!r}")
        if sum(k in row for k in ("never", "reach", "command")) != 1:
            fail(at, "expected exactly one of never (with when), reach or command (with when)")
        if "command" in row:
            if "when" not in row:
                fail(f"{at}.when", "missing: a command property needs its premise")
            if "semantics" in row:
                fail(f"{at}.semantics", "a command property is decided in IEEE doubles only")
            b.cond(row["when"], f"{at}.when")
            _check_command(b, row, at, fail)
            kind, states, where = "command", [], f"{at}.command"
        elif "reach" in row:
            if "when" in row:
                fail(f"{at}.when", "a reach property has no premise")
            kind, states = "reach", [row["reach"]]
            where = f"{at}.reach"
        else:
            if "when" not in row:
                fail(f"{at}.when", "missing: a never property needs its premise")
            b.cond(row["when"], f"{at}.when")
            kind, states, where = "never", row["never"], f"{at}.never"
            if not isinstance(states, list) or not states:
                fail(where, f"expected a list of states, got {states!r}")
        for j, s in enumerate(states):
            if s not in STATES:
                fail(where if kind == "reach" else f"{where}[{j}]", f"unknown state {s!r} (states: {', '.join(STATES)})")
        domain = row.get("domain", "sonar")
        if domain not in DOMAINS:
            fail(f"{at}.domain", f"{domain!r}: expected one of {', '.join(DOMAINS)}")
        semantics = row.get("semantics", ["double"] if kind == "command" else list(SEMANTICS))
        if not isinstance(semantics, list) or not semantics or any(s not in SEMANTICS for s in semantics):
            fail(f"{at}.semantics", f"expected a list of {', '.join(SEMANTICS)}, got {semantics!r}")
        out.append(UserProperty(pid, statement.strip(), i, kind, tuple(states), domain, tuple(dict.fromkeys(semantics))))
    return PropertyFile(origin, source, tuple(out))


def schema() -> dict[str, Any]:
    """The JSON Schema of a properties file (TOML read as JSON); conditions and quantities are the tree file's."""
    tree = tree_schema()
    state = {"enum": list(STATES)}
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": f"https://navproof.invalid/properties.schema.v{VERSION}.json",
        "title": "navproof properties file",
        "type": "object",
        "properties": {
            "format": {"const": FORMAT},
            "version": {"const": VERSION},
            "description": {"type": "string"},
            "quantities": tree["properties"]["quantities"],
            "conditions": tree["properties"]["conditions"],
            "property": {
                "type": "array",
                "minItems": 1,
                "items": {
                    "type": "object",
                    "properties": {
                        "id": {"type": "string", "pattern": f"^{ID.pattern}$"},
                        "statement": {"type": "string", "minLength": 1},
                        "when": {"$ref": "#/$defs/cond"},
                        "never": {"type": "array", "items": state, "minItems": 1},
                        "reach": state,
                        "command": {
                            "type": "object",
                            "properties": {
                                "speed_at_most": {"$ref": "#/$defs/expr"},
                                "turn_rate_at_most": {"$ref": "#/$defs/expr"},
                                "forbid": {"type": "array", "items": {"enum": list(MOTIONS)}, "minItems": 1},
                            },
                            "minProperties": 1,
                            "additionalProperties": False,
                        },
                        "domain": {"enum": list(DOMAINS)},
                        "semantics": {"type": "array", "items": {"enum": list(SEMANTICS)}, "minItems": 1},
                    },
                    "required": ["id", "statement"],
                    "oneOf": [
                        {"required": ["never", "when"], "not": {"anyOf": [{"required": ["reach"]}, {"required": ["command"]}]}},
                        {
                            "required": ["reach"],
                            "not": {"anyOf": [{"required": ["when"]}, {"required": ["never"]}, {"required": ["command"]}]},
                        },
                        {
                            "required": ["command", "when"],
                            "not": {"anyOf": [{"required": ["never"]}, {"required": ["reach"]}, {"required": ["semantics"]}]},
                        },
                    ],
                    "additionalProperties": False,
                },
            },
        },
        "required": ["format", "version", "property"],
        "additionalProperties": False,
        "$defs": tree["$defs"],
    }


if __name__ == "__main__":
    sys.stdout.write(json.dumps(schema(), indent=2) + "\n")


__all__ = [
    "FORMAT",
    "MOTIONS",
    "VERSION",
    "PropertyFile",
    "UserCommand",
    "UserProperty",
    "load_properties",
    "properties_from_data",
    "schema",
]
