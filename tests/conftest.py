"""Hypothesis profiles: ``dev`` (quick), ``ci`` (deterministic, the default under CI) and
``thorough``; pick one with HYPOTHESIS_PROFILE. Loads pytester for the pytest plugin's tests."""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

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
