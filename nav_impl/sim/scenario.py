"""Scenario files: a world, a start pose and goal, a configuration, a sonar model, a seed, the
episode limits and (for a saved counterexample) the expected outcome, as JSON.

Format (``format_version`` 1; every length in metres, every angle in radians)::

    {"format": "navproof-scenario", "format_version": 1, "navproof_version": "0.1.0",
     "name": "...", "notes": "...",
     "variant": "corrected", "law": "arc", "policy": "sector",      # optional: default corrected's
     "controller": {"path": "/abs/tree.toml", "sha256": "..."},     # a user controller's file
     "params": {"robot_radius_m": 0.3, ...},                       # optional, over the variant's
     "sonar": {"model": "ray", "noise_std_m": 0.0, ...},           # optional, default ray
     "seed": 0, "limits": {"time_limit_s": 120.0, ...},            # optional
     "start": [x, y, theta], "goal": [x, y],
     "world": {"obstacles": [{"type": "circle", "x_m": 1, "y_m": 2, "radius_m": 0.1},
                             {"type": "segment", "a": [x, y], "b": [x, y]},
                             {"type": "polygon", "vertices": [[x, y], ...]}]},
     "expected": {"outcome": "collision", "time_s": 3.2, "final_pose": [...],
                  "min_clearance_m": 0.0, "digest": "sha256 of the run"}}   # optional

Floats are written with ``repr`` and so read back bit for bit. A file whose ``format_version``
is an integer other than 1 raises VersionError; any other defect raises a one-line InputError
naming the field (its JSON path), e.g. ``world.obstacles[2].radius_m=-1: out of range [1e-06,
1000.0]``: a non-integer ``format_version`` (true, 1.0, "1"), a value of the wrong type anywhere,
NaN/Infinity literals, a file over ``MAX_BYTES``, nested deeper than ``MAX_DEPTH``, not UTF-8,
more than ``MAX_OBSTACLES`` obstacles, coordinates, headings and radii outside
``spec.ranges.WORLD``, and degenerate obstacles (see ``nav_impl.sim.world``; a polygon's closing
vertex equal to its first is the one defect that is cleaned, not rejected). A scenario of a
user's controller records the controller file (absolute path and SHA-256 of its text), so that a
new process reloads it; a file changed since it was saved is an InputError.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from nav_impl.controller import Controller
from nav_impl.sim.collision import Footprint, clearance
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import OUTCOMES, Episode, run_episode
from nav_impl.sim.kinematics import Pose
from nav_impl.sim.sonar import SONAR_MODELS, SonarModel, sonar_model
from nav_impl.sim.world import Circle, Obstacle, Polygon, Segment, World
from spec.configs import CONFIGS, configs
from spec.errors import InputError, ParameterError, VersionError
from spec.params import Params, params_from_dict
from spec.pipeline import LAWS, STEERING
from spec.ranges import WORLD, checked

FORMAT = "navproof-scenario"
FORMAT_VERSION = 1
#: A scenario file's size, bracket nesting and obstacle count are bounded, so that no file can
#: exhaust memory, the parser's recursion or the simulator's per-tick cost.
MAX_BYTES = 4 * 1024 * 1024
MAX_DEPTH = 32
MAX_OBSTACLES = 10_000
_TOP_KEYS = {
    "format",
    "format_version",
    "navproof_version",
    "name",
    "notes",
    "variant",
    "controller",
    "law",
    "policy",
    "params",
    "sonar",
    "seed",
    "limits",
    "start",
    "goal",
    "world",
    "expected",
}


@dataclass(frozen=True)
class Expected:
    """What a saved run produced, to be reproduced on replay."""

    outcome: str
    time_s: float
    final_pose: Pose
    min_clearance_m: float
    digest: str = ""


@dataclass(frozen=True)
class Scenario:
    """Everything needed to run one episode and to reproduce it."""

    world: World
    start: Pose
    goal: tuple[float, float]
    variant: str = "corrected"
    law: str = "arc"
    policy: str = "sector"
    params: Params = CONFIGS["corrected"].params
    sonar: SonarModel = field(default_factory=lambda: sonar_model("ray"))
    seed: int = 0
    limits: Limits = field(default_factory=Limits)
    name: str = ""
    notes: str = ""
    expected: Expected | None = None

    def controller(self) -> Controller:
        """The compiled controller this scenario runs."""
        return Controller(self.variant, self.params, law=self.law, policy_name=self.policy)

    def run(self) -> Episode:
        """Run the episode."""
        return run_episode(self.controller(), self.world, self.start, self.goal, self.sonar, seed=self.seed, limits=self.limits)

    def with_expected(self, episode: Episode) -> Scenario:
        """This scenario recording ``episode`` as what it must reproduce."""
        exp = Expected(episode.outcome, episode.time_s, episode.final_pose, episode.min_clearance_m, episode.digest())
        return Scenario(
            self.world,
            self.start,
            self.goal,
            self.variant,
            self.law,
            self.policy,
            self.params,
            self.sonar,
            self.seed,
            self.limits,
            self.name,
            self.notes,
            exp,
        )

    def to_dict(self, navproof_version: str) -> dict[str, Any]:
        """The JSON document of this scenario (full parameters, so it does not depend on defaults)."""
        out: dict[str, Any] = {
            "format": FORMAT,
            "format_version": FORMAT_VERSION,
            "navproof_version": navproof_version,
            "name": self.name,
            "notes": self.notes,
            "variant": self.variant,
            **_controller_block(self.variant),
            "law": self.law,
            "policy": self.policy,
            "params": self.params.to_dict(),
            "sonar": self.sonar.to_dict(),
            "seed": self.seed,
            "limits": self.limits.to_dict(),
            "start": list(self.start),
            "goal": list(self.goal),
            "world": {"obstacles": [_obstacle_to_dict(o) for o in self.world.obstacles]},
        }
        if self.expected is not None:
            e = self.expected
            out["expected"] = {
                "outcome": e.outcome,
                "time_s": e.time_s,
                "final_pose": list(e.final_pose),
                # An obstacle-free world has no clearance to record (inf): JSON has no infinity.
                "min_clearance_m": e.min_clearance_m if e.min_clearance_m < float("inf") else None,
                "digest": e.digest,
            }
        return out

    def dumps(self, navproof_version: str) -> str:
        """JSON text, one top-level field and one obstacle per line (non-finite numbers are not
        allowed in a scenario)."""
        return dumps_document(self.to_dict(navproof_version))


def dumps_document(doc: dict[str, Any]) -> str:
    """A scenario document as compact, diff-friendly JSON text."""
    lines = []
    for key, value in doc.items():
        if key == "world":
            obs = ",\n".join("  " + json.dumps(o, allow_nan=False) for o in value["obstacles"])
            text = '{"obstacles": [\n' + obs + "\n ]}" if obs else '{"obstacles": []}'
        else:
            text = json.dumps(value, allow_nan=False)
        lines.append(f" {json.dumps(key)}: {text}")
    return "{\n" + ",\n".join(lines) + "\n}\n"


def _obstacle_to_dict(o: Obstacle) -> dict[str, Any]:
    if isinstance(o, Circle):
        return {"type": "circle", "x_m": o.x_m, "y_m": o.y_m, "radius_m": o.radius_m}
    if isinstance(o, Segment):
        return {"type": "segment", "a": [o.ax_m, o.ay_m], "b": [o.bx_m, o.by_m]}
    return {"type": "polygon", "vertices": [list(v) for v in o.vertices_m]}


# ---- reading and validating ---------------------------------------------------------------------


def _vec(where: str, value: object, fields: tuple[str, ...]) -> tuple[float, ...]:
    """A list of numbers, element i in ``spec.ranges.WORLD[fields[i]]``'s range."""
    if not isinstance(value, list) or len(value) != len(fields):
        raise InputError(f"{where}={_short(value)}: expected a list of {len(fields)} numbers")
    return tuple(checked(f"{where}[{i}]", v, *WORLD[f], error=InputError) for i, (v, f) in enumerate(zip(value, fields)))


def _point(where: str, value: object) -> tuple[float, float]:
    x, y = _vec(where, value, ("coordinate_m", "coordinate_m"))
    return x, y


def _pose(where: str, value: object) -> Pose:
    x, y, theta = _vec(where, value, ("coordinate_m", "coordinate_m", "heading_rad"))
    return x, y, theta


def _short(value: object) -> str:
    """``repr(value)`` cut to one readable line (an error message never dumps a whole file)."""
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _obj(where: str, value: object) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise InputError(f"{where}={_short(value)}: expected an object")
    return value


def _require(where: str, data: dict[str, Any], key: str) -> Any:
    if key not in data:
        raise InputError(f"{where + '.' if where else ''}{key}=None: missing field")
    return data[key]


def _obstacle(where: str, data: object) -> Obstacle:
    d = _obj(where, data)
    kind = _require(where, d, "type")
    keys = {"circle": {"type", "x_m", "y_m", "radius_m"}, "segment": {"type", "a", "b"}, "polygon": {"type", "vertices"}}
    if not isinstance(kind, str) or kind not in keys:
        raise InputError(f"{where}.type={_short(kind)}: expected circle, segment or polygon")
    extra = set(d) - keys[kind]
    if extra:
        k = sorted(extra)[0]
        raise InputError(f"{where}.{k}={_short(d[k])}: unknown field for a {kind}")
    # The constructors check ranges and degenerate geometry; their messages name the field.
    try:
        if kind == "circle":
            return Circle(_require(where, d, "x_m"), _require(where, d, "y_m"), _require(where, d, "radius_m"))
        if kind == "segment":
            a = _point(f"{where}.a", _require(where, d, "a"))
            b = _point(f"{where}.b", _require(where, d, "b"))
            return Segment(a[0], a[1], b[0], b[1])
        vs = _require(where, d, "vertices")
        lo, hi = WORLD["vertices"]
        if not isinstance(vs, list) or not lo <= len(vs) <= hi + 1:
            raise InputError(f"vertices={_short(vs)}: expected a list of {int(lo)} to {int(hi)} points")
        return Polygon(tuple(_point(f"{where}.vertices[{i}]", v) for i, v in enumerate(vs)))
    except InputError as exc:
        text = str(exc)
        raise InputError(text if text.startswith(where) else f"{where}.{text}") from None


def _controller_block(variant: str) -> dict[str, Any]:
    """The ``controller`` field of a user controller's scenario (none for a built-in variant)."""
    from spec.supervisor import VARIANTS, controller

    if variant in VARIANTS:
        return {}
    ctl = controller(variant)
    return {"controller": {"path": ctl.path, "sha256": ctl.sha256}} if ctl.path else {}


def _reload_controller(block: dict[str, Any], variant: object) -> None:
    """Register the controller file a scenario recorded, unless the same text is registered already."""
    from spec.supervisor import register, user_controllers
    from spec.treefile import load_controller

    path, digest = block.get("path"), block.get("sha256")
    if set(block) != {"path", "sha256"} or not isinstance(path, str) or not isinstance(digest, str):
        raise InputError(f"controller={_short(block)}: expected {{'path': FILE, 'sha256': HEX}}")
    for c in user_controllers():
        if c.name == variant and c.sha256 != digest:
            raise InputError(f"controller.sha256={digest!r}: the loaded {c.origin} hashes to {c.sha256!r}; not the file saved")
        if c.name == variant:
            return
    ctl = load_controller(path)
    if ctl.sha256 != digest:
        raise InputError(
            f"controller.sha256={digest!r}: {path} now hashes to {ctl.sha256!r}; it changed since the scenario was saved"
        )
    if ctl.name != variant:
        raise InputError(f"variant={_short(variant)}: the recorded controller {path} is named {ctl.name!r}")
    register(ctl)


def scenario_from_dict(
    data: object, source: str = "scenario", *, variant: str | None = None, sensor: str | None = None
) -> Scenario:
    """Validate plain data as a scenario (raises InputError/VersionError naming the field).

    ``variant`` runs the file under that configuration instead of its own (its variant, law
    and policy; the file's ``params`` still apply, over that configuration's parameters);
    ``sensor`` replaces the file's sonar model with the named preset.
    """
    d = _obj(source, data)
    if d.get("format") != FORMAT:
        raise InputError(f"format={_short(d.get('format'))}: expected {FORMAT!r} (is {source} a navproof scenario?)")
    version = _require("", d, "format_version")
    if type(version) is not int:  # not True, 1.0 or "1": a version is an integer
        raise InputError(f"format_version={_short(version)}: expected the integer {FORMAT_VERSION}")
    if version != FORMAT_VERSION:
        raise VersionError(
            f"format_version={version!r}: this navproof reads scenario format_version {FORMAT_VERSION}"
            f" (file written by navproof {d.get('navproof_version')!r})"
        )
    extra = set(d) - _TOP_KEYS
    if extra:
        k = sorted(extra)[0]
        raise InputError(f"{k}={_short(d[k])}: unknown field (allowed: {', '.join(sorted(_TOP_KEYS))})")
    file_variant = d.get("variant", "corrected")
    if "controller" in d:
        _reload_controller(_obj("controller", d["controller"]), file_variant)
    known = configs()  # the built-in configurations and any registered user controller
    for value in (file_variant, *([] if variant is None else [variant])):
        if not isinstance(value, str) or value not in known:
            raise InputError(f"variant={_short(value)}: expected one of {', '.join(known)}")
    cfg = known[variant or file_variant]
    law, pol = (cfg.law, cfg.policy) if variant else (d.get("law", cfg.law), d.get("policy", cfg.policy))
    for key, value, allowed in (("law", law, LAWS), ("policy", pol, STEERING)):
        if not isinstance(value, str) or value not in allowed:
            raise InputError(f"{key}={_short(value)}: expected one of {', '.join(allowed)}")
    try:
        params = params_from_dict(_obj("params", d.get("params", {})), cfg.params)
    except ParameterError as exc:
        raise InputError(f"params.{exc}") from None
    sonar_d = dict(_obj("sonar", d.get("sonar", {"model": "ray"})))
    model = sonar_d.pop("model", "ray")
    if not isinstance(model, str) or model not in SONAR_MODELS:
        raise InputError(f"sonar.model={_short(model)}: expected one of {', '.join(SONAR_MODELS)}")
    sonar = sonar_model(model, **sonar_d) if sensor is None else sonar_model(sensor)
    seed = d.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**63:
        raise InputError(f"seed={_short(seed)}: expected an integer in [0, 2**63 - 1]")
    lim_d = _obj("limits", d.get("limits", {}))
    unknown = set(lim_d) - set(Limits().to_dict())
    if unknown:
        k = sorted(unknown)[0]
        raise InputError(f"limits.{k}={_short(lim_d[k])}: unknown field (allowed: {', '.join(Limits().to_dict())})")
    limits = Limits(**lim_d)
    start = _pose("start", _require("", d, "start"))
    goal = _point("goal", _require("", d, "goal"))
    world_d = _obj("world", _require("", d, "world"))
    obs = _require("world", world_d, "obstacles")
    if not isinstance(obs, list) or len(obs) > MAX_OBSTACLES:
        raise InputError(f"world.obstacles={_short(obs)}: expected a list of at most {MAX_OBSTACLES} obstacles")
    world = World(tuple(_obstacle(f"world.obstacles[{i}]", o) for i, o in enumerate(obs)))
    c, owner = clearance(world, Footprint.of(params), start)
    if c <= limits.contact_tol_m:
        raise InputError(f"start={list(start)!r}: the footprint touches world.obstacles[{owner}]")
    expected = None
    if "expected" in d:
        e = _obj("expected", d["expected"])
        outcome = _require("expected", e, "outcome")
        if not isinstance(outcome, str) or outcome not in OUTCOMES:
            raise InputError(f"expected.outcome={_short(outcome)}: expected one of {', '.join(OUTCOMES)}")
        digest = e.get("digest", "")
        if not isinstance(digest, str):
            raise InputError(f"expected.digest={_short(digest)}: expected a string")
        expected = Expected(
            outcome,
            checked("expected.time_s", _require("expected", e, "time_s"), 0.0, error=InputError),
            _pose("expected.final_pose", _require("expected", e, "final_pose")),
            float("inf")
            if _require("expected", e, "min_clearance_m") is None
            else checked("expected.min_clearance_m", e["min_clearance_m"], 0.0, error=InputError),
            digest,
        )
    for key in ("name", "notes", "navproof_version"):
        if key in d and not isinstance(d[key], str):
            raise InputError(f"{key}={_short(d[key])}: expected a string")
    return Scenario(
        world=world,
        start=start,
        goal=goal,
        variant=cfg.variant,
        law=law,
        policy=pol,
        params=params,
        sonar=sonar,
        seed=seed,
        limits=limits,
        name=d.get("name", ""),
        notes=d.get("notes", ""),
        expected=expected,
    )


def loads_scenario(text: str, source: str = "scenario", *, variant: str | None = None, sensor: str | None = None) -> Scenario:
    """A scenario from JSON text (overrides as for ``scenario_from_dict``)."""
    if len(text) > MAX_BYTES:
        raise InputError(f"scenario={source!r}: {len(text)} characters, more than the {MAX_BYTES} a scenario may have")
    if _depth(text) > MAX_DEPTH:
        raise InputError(f"scenario={source!r}: nested deeper than {MAX_DEPTH} levels")
    try:
        data = json.loads(text, parse_constant=_no_constant)
    except InputError as exc:
        raise InputError(f"scenario={source!r}: {exc}") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"scenario={source!r}: not valid JSON (line {exc.lineno} column {exc.colno}: {exc.msg})") from None
    except ValueError as exc:  # int() refusing a number literal of thousands of digits
        raise InputError(f"scenario={source!r}: not valid JSON ({str(exc).splitlines()[0]})") from None
    return scenario_from_dict(data, source, variant=variant, sensor=sensor)


def _no_constant(name: str) -> float:
    """NaN, Infinity and -Infinity are not JSON: a scenario holds finite numbers only."""
    raise InputError(f"{name} is not a JSON number (a scenario holds finite numbers only)")


def _depth(text: str) -> int:
    """The deepest bracket nesting of JSON text (strings skipped), checked before parsing so
    that a deeply nested file is an error, not a RecursionError."""
    depth = deepest = 0
    in_string = escaped = False
    for ch in text:
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif ch in "]}":
            depth -= 1
    return deepest


def load_scenario(path: str | Path, *, variant: str | None = None, sensor: str | None = None) -> Scenario:
    """A scenario from a JSON file (overrides as for ``scenario_from_dict``)."""
    p = Path(path)
    try:
        if p.stat().st_size > MAX_BYTES:
            raise InputError(f"scenario={str(p)!r}: {p.stat().st_size} bytes, more than the {MAX_BYTES} a scenario may have")
        text = p.read_bytes().decode("utf-8")
    except OSError as exc:
        raise InputError(f"scenario={str(p)!r}: cannot read ({exc.strerror or exc})") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"scenario={str(p)!r}: not UTF-8 (byte {exc.start}: {exc.reason})") from None
    return loads_scenario(text, str(p), variant=variant, sensor=sensor)


def shipped_scenario(name: str, *, variant: str | None = None, sensor: str | None = None) -> Scenario:
    """A scenario shipped with the package (``nav_impl/scenarios/<name>.json``), e.g. ``paper``."""
    res = resources.files("nav_impl.scenarios").joinpath(f"{name}.json")
    if not res.is_file():
        raise InputError(f"scenario={name!r}: no such shipped scenario")
    return loads_scenario(res.read_text(encoding="utf-8"), f"{name}.json", variant=variant, sensor=sensor)
