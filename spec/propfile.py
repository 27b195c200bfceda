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

Each becomes one SMT obligation per configuration, decided by z3 like the catalogue's ``never``
and ``reach`` properties (witnesses replayed on the compiled controller). Every malformed file is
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
from spec.rules import Cond, State
from spec.tomlfile import read_toml
from spec.treefile import Builder, ControllerFile, parse_source
from spec.treefile import schema as tree_schema

FORMAT = "navproof-properties"
#: Version of the file format; a reader refuses any other (VersionError).
VERSION = 1
TOP_KEYS = ("format", "version", "description", "quantities", "conditions", "property")
PROPERTY_KEYS = ("id", "statement", "when", "never", "reach", "domain", "semantics")
#: A property id: upper-case words and digits joined by hyphens, as the catalogue's.
ID = re.compile(r"[A-Z][A-Z0-9]*(-[A-Z0-9]+)*")
STATES = tuple(s.value for s in State)


@dataclass(frozen=True)
class UserProperty:
    """One checked property of a file: its claim is built per controller and sensor array."""

    id: str
    statement: str
    index: int  # its place in the file's ``property`` list
    kind: str  # never or reach
    states: tuple[str, ...]
    domain: str
    semantics: tuple[str, ...]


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
            label = Label(
                "consequence", f"written by the user in {self.origin}; navproof does not judge whether it restates a rule"
            )
            if p.kind == "reach":
                out.append(
                    Property(p.id, p.statement, "reach", label, domain=p.domain, semantics=p.semantics, state=State(p.states[0]))
                )
                continue
            when = b.cond(_data(self)["property"][p.index]["when"], f"property[{p.index}].when")
            out.append(
                Property(p.id, p.statement, "never", label, domain=p.domain, semantics=p.semantics, claims=_claims(p, when))
            )
        return tuple(out)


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
        if ("never" in row) == ("reach" in row):
            fail(at, "expected exactly one of never (with when) or reach")
        if "reach" in row:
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
        semantics = row.get("semantics", list(SEMANTICS))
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
                        "domain": {"enum": list(DOMAINS)},
                        "semantics": {"type": "array", "items": {"enum": list(SEMANTICS)}, "minItems": 1},
                    },
                    "required": ["id", "statement"],
                    "oneOf": [
                        {"required": ["never", "when"], "not": {"required": ["reach"]}},
                        {"required": ["reach"], "not": {"anyOf": [{"required": ["when"]}, {"required": ["never"]}]}},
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


__all__ = ["FORMAT", "VERSION", "PropertyFile", "UserProperty", "load_properties", "properties_from_data", "schema"]
