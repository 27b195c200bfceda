"""The ``navproof.plugins`` entry-point group: packages add sonar presets, direction policies,
velocity laws, world families and properties files without editing navproof.

A plugin package names a function in its metadata::

    [project.entry-points."navproof.plugins"]
    mine = "my_robot.navproof_plugin:register"

and the function adds its contributions by kind::

    def register(plugin):
        plugin.add("sonar_models", "wide-cone", SonarModel("cone", aperture_rad=0.7))
        plugin.add("direction_policies", "cautious", Steering("cautious", turn_bearing_rad=0.5))
        plugin.add("velocity_laws", "creep", creep)  # (x_k, y_k, d_obs, tag) -> (v, omega), rule-language Exprs
        plugin.add("world_families", "doors", doors)  # a hypothesis composite: (params) -> FuzzCase strategy
        plugin.add("properties", "my-robot", Path(__file__).with_name("props.toml"))

``install()`` loads every entry point once per process and puts each contribution where its
consumer looks it up. Scanning the group costs a few tenths of a second, so nothing scans it at
start-up: a lookup that can name a plugin's contribution scans it when it needs the name (a
``--sensor``, ``--family`` or ``--properties`` value, a controller file or a scenario that
names a law, policy or preset no registry knows: ``when_missing``): a sonar preset runs as
``--sensor wide-cone``, a policy as a controller file's ``policy``, a velocity law as its ``law``
(a function building (v, omega) in the rule language, so every backend compiles it and the CMD-*
properties are proved of it like of a built-in law), a family as ``campaign
--family doors``, a properties file as ``--properties my-robot``. A name already taken (built in,
or by another plugin), an object of the wrong type, an unknown kind or an entry point that does
not load is one PluginError line naming the entry point.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from functools import cache
from importlib.metadata import EntryPoint, entry_points
from pathlib import Path
from typing import Any, TypeVar

from spec.errors import NavproofError

GROUP = "navproof.plugins"
T = TypeVar("T")
KINDS = ("sonar_models", "direction_policies", "velocity_laws", "world_families", "properties")

#: Properties files plugins added, by name (``--properties NAME``).
PROPERTY_FILES: dict[str, str] = {}


class PluginError(NavproofError, ValueError):
    """A plugin that cannot be installed: the message names its entry point."""


@dataclass(frozen=True)
class Contribution:
    """One object a plugin adds: its kind, name and the entry point it came from."""

    kind: str
    name: str
    obj: Any
    source: str


class Plugin:
    """What a plugin's ``register`` function receives: ``add(kind, name, obj)`` records a contribution."""

    def __init__(self, source: str) -> None:
        self.source = source
        self.added: list[Contribution] = []

    def add(self, kind: str, name: str, obj: Any) -> None:
        """Record ``obj`` as the ``kind`` named ``name`` (checked when installed)."""
        if kind not in KINDS:
            raise PluginError(f"plugin {self.source}: kind={kind!r}: expected one of {', '.join(KINDS)}")
        if not isinstance(name, str) or not name or name.strip() != name or "," in name:
            raise PluginError(
                f"plugin {self.source}: {kind} name={name!r}: expected a non-empty name without spaces at its ends or commas"
            )
        self.added.append(Contribution(kind, name, obj, self.source))


def _source(ep: EntryPoint) -> str:
    dist = getattr(ep, "dist", None)
    return f"{ep.name} = {ep.value!r}" + (f" ({dist.name} {dist.version})" if dist is not None else "")


def collect(eps: Iterable[EntryPoint]) -> list[Contribution]:
    """Every contribution of ``eps``, in entry-point order (loading and calling each one)."""
    out: list[Contribution] = []
    for ep in sorted(eps, key=lambda e: e.name):
        source = _source(ep)
        try:
            register = ep.load()
        except Exception as exc:  # a plugin's import error is the plugin's, reported as one line
            raise PluginError(f"plugin {source}: does not load ({type(exc).__name__}: {exc})") from None
        if not callable(register):
            raise PluginError(f"plugin {source}: expected a function register(plugin), got {register!r}")
        plugin = Plugin(source)
        register(plugin)
        out += plugin.added
    return out


def _is_law(obj: Any) -> bool:
    """Whether ``obj`` builds a velocity law: a function returning (v, omega) as rule-language expressions."""
    from spec.rules import Const, Expr

    if not callable(obj):
        return False
    try:
        out = obj(Const(1.0), Const(0.5), Const(1.0), "plugin-check")
    except Exception:  # a law that cannot build its expressions is the wrong object, reported as one line
        return False
    return isinstance(out, tuple) and len(out) == 2 and all(isinstance(x, Expr) for x in out)


@cache
def _targets() -> dict[str, tuple[dict[str, Any], tuple[str, ...], Callable[[Any], bool], str]]:
    """Per kind: the registry it goes into, the built-in names (read before any plugin is installed),
    the object check and what it expects."""
    from nav_impl.sim import sonar
    from proofs.fuzz import worlds
    from spec import pipeline

    return {
        "sonar_models": (sonar.PLUGIN_PRESETS, sonar.SONAR_MODELS, lambda o: isinstance(o, sonar.SonarModel), "a SonarModel"),
        "direction_policies": (
            pipeline.STEERING,
            tuple(pipeline.STEERING),
            lambda o: isinstance(o, pipeline.Steering),
            "a spec.pipeline.Steering",
        ),
        "velocity_laws": (
            pipeline.LAWS,
            tuple(pipeline.LAWS),
            _is_law,
            "a function (x_k, y_k, d_obs, tag) -> (v, omega) of spec.rules expressions",
        ),
        "world_families": (
            worlds._BUILDERS,
            tuple(worlds._BUILDERS),
            callable,
            "a function (params) -> hypothesis strategy of FuzzCase",
        ),
        "properties": (
            PROPERTY_FILES,
            (),
            lambda o: isinstance(o, (str, Path)) and Path(o).is_file(),
            "the path of a properties file",
        ),
    }


def apply(contributions: Iterable[Contribution]) -> None:
    """Check every contribution and put it into its consumer's registry (all or none)."""
    contributions = list(contributions)
    if not contributions:
        return  # nothing to install: the consumers (numpy, hypothesis) stay unimported
    targets = _targets()
    seen: dict[tuple[str, str], str] = {}
    for c in contributions:
        registry, builtins, check, expected = targets[c.kind]
        if c.name in builtins:
            raise PluginError(f"plugin {c.source}: {c.kind} {c.name!r}: a built-in name; choose another")
        taken = seen.get((c.kind, c.name)) or ("an earlier install" if c.name in registry else None)
        if taken:
            raise PluginError(f"plugin {c.source}: {c.kind} {c.name!r}: already added by {taken}")
        if not check(c.obj):
            raise PluginError(f"plugin {c.source}: {c.kind} {c.name!r}: expected {expected}, got {c.obj!r}")
        if c.kind == "direction_policies" and c.obj.name != c.name:
            raise PluginError(f"plugin {c.source}: {c.kind} {c.name!r}: the Steering is named {c.obj.name!r}")
        seen[(c.kind, c.name)] = c.source
    for c in contributions:
        registry = targets[c.kind][0]
        registry[c.name] = str(c.obj) if c.kind == "properties" else c.obj


_installed: list[Contribution] | None = None


def install() -> tuple[Contribution, ...]:
    """Load the ``navproof.plugins`` entry points and install their contributions (once a process)."""
    global _installed
    if _installed is None:
        found = collect(entry_points(group=GROUP))
        apply(found)
        _installed = found
    return tuple(_installed)


def when_missing(load: Callable[[], T]) -> T:
    """``load()``; when it fails with a NavproofError (a name no registry knows, say) before the
    entry points were scanned, scan and install them, then ``load()`` again if they added anything."""
    try:
        return load()
    except NavproofError:
        if _installed is not None or not install():
            raise
    return load()


__all__ = [
    "GROUP",
    "KINDS",
    "PROPERTY_FILES",
    "Contribution",
    "Plugin",
    "PluginError",
    "apply",
    "collect",
    "install",
    "when_missing",
]
