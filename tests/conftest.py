"""Hypothesis profiles: ``dev`` (quick), ``ci`` (deterministic, the default under CI) and
``thorough``; pick one with HYPOTHESIS_PROFILE. Loads pytester for the pytest plugin's tests, and
gives the tests of user properties one way to write and load a properties file."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import pytest
from hypothesis import HealthCheck, settings

if TYPE_CHECKING:
    from spec.propfile import PropertyFile

# tests/navproof/test_pytest_plugin.py runs the navproof pytest plugin on a sample project.
pytest_plugins = ("pytester",)

settings.register_profile("dev", max_examples=50, deadline=None)
settings.register_profile(
    "ci",
    max_examples=200,
    deadline=None,
    derandomize=True,
    database=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("thorough", max_examples=5000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture
def properties_file(tmp_path: Path) -> Callable[[str], PropertyFile]:
    """Write a properties file's text to ``tmp_path/props.toml`` and load it over corrected's names."""
    from spec.propfile import load_properties
    from spec.supervisor import builtin

    def load(text: str) -> PropertyFile:
        path = tmp_path / "props.toml"
        path.write_text(text, encoding="utf-8")
        return load_properties(path, builtin("corrected"))

    return load
