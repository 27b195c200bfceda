"""The ``navproof.plugins`` entry-point group, with a sample plugin installed as a dist-info on sys.path."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

import pytest

from navproof import plugins

PLUGIN = """\
from pathlib import Path

from hypothesis import strategies as st

from nav_impl.sim.sonar import SonarModel
from proofs.fuzz.worlds import FuzzCase
from nav_impl.sim.world import Circle, World
from spec.pipeline import Steering
from spec.rules import Const, Mul, Param, Select, ge


def creep(xk, yk, d_obs, tag):
    slow = Mul(Const(0.25), Param("v_max_mps"))
    return Select(ge(xk, Const(0.0)), slow, Mul(Const(-1.0), slow)), Const(0.0)


@st.composite
def one_pole(draw, params):
    y = draw(st.floats(-0.3, 0.3))
    return FuzzCase("one_pole", World((Circle(1.5, y, 0.1),)), (0.0, 0.0, 0.0), (3.0, 0.0))


def register(plugin):
    plugin.add("sonar_models", "wide-cone", SonarModel("cone", aperture_rad=0.7))
    plugin.add("direction_policies", "gentle", Steering("gentle", turn_bearing_rad=0.3))
    plugin.add("velocity_laws", "creep", creep)
    plugin.add("world_families", "one_pole", one_pole)
    plugin.add("properties", "sample-props", Path(__file__).with_name("sample_props.toml"))
"""

PROPS = """\
format = "navproof-properties"
version = 1

[[property]]
id = "SAMPLE-PAUSES"
statement = "Some input makes the robot pause."
reach = "Pause"
"""


def _dist(site: Path, module: str, body: str, entry: str) -> None:
    """A package ``module`` and its dist-info naming ``entry`` in the navproof.plugins group."""
    (site / f"{module}.py").write_text(body, encoding="utf-8")
    info = site / f"{module}-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {module}\nVersion: 0.1\n", encoding="utf-8")
    (info / "entry_points.txt").write_text(f"[navproof.plugins]\n{module} = {entry}\n", encoding="utf-8")


@pytest.fixture
def site(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """A folder on sys.path for sample distributions; every registry is restored afterwards."""
    from nav_impl.sim import sonar
    from proofs.fuzz import worlds
    from spec import pipeline

    plugins._targets()  # built-in names read before any test adds one
    registries: list[dict[str, Any]] = [
        sonar.PLUGIN_PRESETS,
        pipeline.STEERING,
        pipeline.LAWS,
        worlds._BUILDERS,
        plugins.PROPERTY_FILES,
    ]
    saved = [dict(r) for r in registries]
    monkeypatch.syspath_prepend(str(tmp_path))
    yield tmp_path
    for registry, before in zip(registries, saved):
        registry.clear()  # in place: consumers hold these very dicts
        registry.update(before)
    for name in ("sample_plugin", "bad_plugin", "plug_a", "plug_b", "broken_plugin"):
        sys.modules.pop(name, None)


def _sample(site: Path) -> None:
    _dist(site, "sample_plugin", PLUGIN, "sample_plugin:register")
    (site / "sample_props.toml").write_text(PROPS, encoding="utf-8")


def test_sample_plugin_adds_every_kind_where_its_consumer_looks(site: Path) -> None:
    """After install, the plugin's sonar preset, policy, world family and properties file are usable by name."""
    from nav_impl.sim.sonar import sonar_model
    from proofs.fuzz.worlds import families
    from spec.pipeline import LAWS, STEERING

    _sample(site)
    plugins.apply(plugins.collect(entry_points(group=plugins.GROUP)))
    assert sonar_model("wide-cone").aperture_rad == 0.7
    assert STEERING["gentle"].turn_bearing_rad == 0.3
    assert "creep" in LAWS
    assert "one_pole" in families()
    assert Path(plugins.PROPERTY_FILES["sample-props"]).name == "sample_props.toml"


def test_plugin_world_family_draws_cases(site: Path) -> None:
    """A plugin's world family is drawn by fuzz_cases like a built-in one."""
    from hypothesis import given, settings

    from proofs.fuzz.worlds import fuzz_cases
    from spec.params import CORRECTED

    _sample(site)
    plugins.apply(plugins.collect(entry_points(group=plugins.GROUP)))
    seen = []

    @settings(max_examples=5, database=None, derandomize=True)
    @given(fuzz_cases(CORRECTED, ("one_pole",)))
    def draw(case: object) -> None:
        seen.append(case)

    draw()
    assert seen and all(c.family == "one_pole" for c in seen)  # type: ignore[attr-defined]


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ('plugin.add("sonar_models", "ray", SonarModel("cone"))', r"sonar_models 'ray': a built-in name"),
        ('plugin.add("direction_policies", "bent", 3)', r"direction_policies 'bent': expected a spec.pipeline.Steering, got 3"),
        ('plugin.add("sensor_arrays", "x", 1)', r"kind='sensor_arrays': expected one of"),
        ('plugin.add("velocity_laws", "eq16", lambda *a: None)', r"velocity_laws 'eq16': a built-in name"),
        ('plugin.add("velocity_laws", "flat", lambda x, y, d, t: (1.0, 0.0))', r"velocity_laws 'flat': expected a function"),
        ('plugin.add("properties", "p", "/nonexistent/props.toml")', r"properties 'p': expected the path of a properties file"),
    ],
)
def test_bad_contribution_is_one_line_naming_the_entry_point(site: Path, line: str, message: str) -> None:
    """A taken name, a wrong object or an unknown kind is one PluginError line naming the entry point."""
    body = "from nav_impl.sim.sonar import SonarModel\n\n\ndef register(plugin):\n    " + line + "\n"
    _dist(site, "bad_plugin", body, "bad_plugin:register")
    with pytest.raises(
        plugins.PluginError, match=rf"^plugin bad_plugin = 'bad_plugin:register' \(bad_plugin 0\.1\): {message}"
    ) as err:
        plugins.apply(plugins.collect(entry_points(group=plugins.GROUP)))
    assert "\n" not in str(err.value)


def test_two_plugins_adding_one_name_is_an_error(site: Path) -> None:
    """Two plugins adding the same policy name is one PluginError naming both."""
    body = "from spec.pipeline import Steering\n\n\ndef register(plugin):\n"
    body += "    plugin.add('direction_policies', 'same', Steering('same'))\n"
    _dist(site, "plug_a", body, "plug_a:register")
    _dist(site, "plug_b", body, "plug_b:register")
    with pytest.raises(plugins.PluginError, match=r"^plugin plug_b = .*'same': already added by plug_a = "):
        plugins.apply(plugins.collect(entry_points(group=plugins.GROUP)))


def test_entry_point_that_does_not_import_is_one_line(site: Path) -> None:
    """An entry point naming a missing module is one PluginError line saying it does not load."""
    _dist(site, "broken_plugin", "import no_such_module_here\n", "broken_plugin:register")
    with pytest.raises(plugins.PluginError, match=r"^plugin broken_plugin = .*: does not load \(ModuleNotFoundError"):
        plugins.collect(entry_points(group=plugins.GROUP))


def test_controller_file_may_name_a_plugin_policy(site: Path, tmp_path: Path) -> None:
    """A controller file naming the plugin's direction policy loads once the plugin is installed, not before."""
    from spec.errors import InputError
    from spec.treefile import load_controller

    tree = tmp_path / "tree.toml"
    tree.write_text(
        'format = "navproof-tree"\nversion = 1\nname = "gentle-user"\npolicy = "gentle"\nrules = "Pause"\n', encoding="utf-8"
    )
    with pytest.raises(InputError, match="policy: 'gentle'"):
        load_controller(tree)
    _sample(site)
    plugins.apply(plugins.collect(entry_points(group=plugins.GROUP)))
    assert load_controller(tree).policy == "gentle"


def test_plugin_velocity_law_commands_the_compiled_pipeline(site: Path) -> None:
    """A pipeline built with the plugin's law compiles, and Forward in free space commands the law's v."""
    from nav_impl.compile import compile_pipeline
    from spec.params import CORRECTED
    from spec.pipeline import pipeline

    _sample(site)
    plugins.apply(plugins.collect(entry_points(group=plugins.GROUP)))
    run = compile_pipeline(pipeline("corrected", CORRECTED, "creep"), CORRECTED).run([CORRECTED.range_max_m] * 8, 3.0, 0.0)
    assert (run.v_mps, run.omega_radps) == (0.25 * CORRECTED.v_max_mps, 0.0)


def test_controller_file_may_name_a_plugin_law(site: Path, tmp_path: Path) -> None:
    """A controller file naming the plugin's velocity law loads once the plugin is installed, not before."""
    from spec.errors import InputError
    from spec.treefile import load_controller

    tree = tmp_path / "tree.toml"
    tree.write_text('format = "navproof-tree"\nversion = 1\nname = "creeper"\nlaw = "creep"\nrules = "Pause"\n', encoding="utf-8")
    with pytest.raises(InputError, match="law: 'creep'"):
        load_controller(tree)
    _sample(site)
    plugins.apply(plugins.collect(entry_points(group=plugins.GROUP)))
    assert load_controller(tree).law == "creep"


def test_a_command_naming_no_plugin_name_does_not_scan(site: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """``decide`` on a built-in variant leaves the entry points unscanned, a plugin on the path or not."""
    from proofs.cli import main

    _sample(site)
    monkeypatch.setattr(plugins, "_installed", None)
    assert main(["decide", "--ranges", ",".join(["5"] * 8), "--json"]) == 0
    assert plugins._installed is None


def test_a_name_no_registry_knows_scans_on_the_miss(site: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Loading a controller file that names a plugin's policy scans the entry points then, and loads."""
    import navproof

    tree = tmp_path / "tree.toml"
    tree.write_text(
        'format = "navproof-tree"\nversion = 1\nname = "gentle-miss"\npolicy = "gentle"\nrules = "Pause"\n', encoding="utf-8"
    )
    _sample(site)
    monkeypatch.setattr(plugins, "_installed", None)
    assert navproof.load_controller(tree).policy == "gentle"
    assert plugins._installed is not None
