"""Monte-Carlo campaigns: worlds redrawn from (seed, index), honest rates, replayable failures, any backend."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from nav_impl.sim.scenario import load_scenario
from proofs.cli import main
from proofs.fuzz.backends import backend
from proofs.fuzz.montecarlo import Plan, draw_case, run_montecarlo
from proofs.fuzz.rates import wilson
from proofs.records import CampaignDetails, FuzzWitness
from proofs.results import RunResults, Verdict
from spec.configs import CONFIGS
from spec.errors import InputError

CORRECTED = CONFIGS["corrected"]


def test_a_world_is_a_function_of_seed_and_index() -> None:
    """The same (seed, index) draws the same world; another index or seed draws another."""
    plan = Plan(CORRECTED, "ray", ("clutter", "poles", "u_trap"), 7)
    assert draw_case(plan, 3) == draw_case(plan, 3)
    others = {repr(draw_case(plan, i)) for i in range(4)} | {repr(draw_case(Plan(CORRECTED, "ray", plan.families, 8), 3))}
    assert len(others) == 5


def test_wilson_interval_contains_the_rate_and_mirrors() -> None:
    """The interval holds the observed rate, stays in [0, 1], is not empty at 0 events and mirrors k <-> n - k."""
    for k, n in [(0, 10), (3, 10), (10, 10), (0, 1000), (21, 1000)]:
        low, high = wilson(k, n)
        assert 0.0 <= low <= k / n <= high <= 1.0 and high > low
        mlow, mhigh = wilson(n - k, n)
        assert mlow == pytest.approx(1 - high) and mhigh == pytest.approx(1 - low)


def test_rates_count_every_episode(tmp_path: Path) -> None:
    """Every episode ends in exactly one counted outcome, and each failure is saved as a scenario that replays bit for bit."""
    out = run_montecarlo(CORRECTED, "ray", episodes=12, seed=0, families=("poles",), save_dir=str(tmp_path))
    d = out.details
    assert isinstance(d, CampaignDetails) and d.episodes == 12 and sum(r.count for r in d.rates) == 12
    assert d.failures_total == len(d.failures) and all(f.outcome in ("collision", "deadlock") for f in d.failures)
    for f in d.failures:
        sc = load_scenario(f.scenario_file)
        assert sc.expected is not None and sc.run().digest() == sc.expected.digest
    collisions = d.rate("collision")
    assert collisions is not None and (out.verdict is Verdict.refuted) == (collisions.count > 0)
    if out.verdict is Verdict.refuted:
        assert isinstance(out.witness, FuzzWitness) and out.witness.outcome == "collision"


def test_workers_do_not_change_the_episodes() -> None:
    """Two local worker processes run exactly the episodes one process runs."""
    one = run_montecarlo(CORRECTED, "cone", episodes=6, seed=2, families=("clutter", "poles"), workers=1)
    two = run_montecarlo(CORRECTED, "cone", episodes=6, seed=2, families=("clutter", "poles"), workers=2)
    assert isinstance(one.details, CampaignDetails) and isinstance(two.details, CampaignDetails)
    assert one.details.rates == two.details.rates and one.details.worst == two.details.worst


def test_campaign_cli_writes_schema_results(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`navproof campaign` prints the rates and writes a results document that reads back typed."""
    out = tmp_path / "mc.json"
    argv = ["campaign", "-n", "3", "--workers", "1", "--family", "clutter", "--save", str(tmp_path / "s"), "--json", str(out)]
    code = main(argv)
    assert code in (0, 1) and "95% Wilson interval" in capsys.readouterr().out
    run = RunResults.from_json(json.loads(out.read_text(encoding="utf-8")))
    assert [r.kind for r in run.results] == ["campaign"] and isinstance(run.results[0].details, CampaignDetails)


@pytest.mark.parametrize(
    "argv", [["-n", "0"], ["-n", "3", "--workers", "0"], ["-n", "3", "--seed", "-1"], ["-n", "3", "--family", "mars"]]
)
def test_campaign_cli_bad_input_is_one_line_exit_2(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    """Bad episodes, workers, seed or family: one line on stderr, exit 2, nothing run."""
    assert main(["campaign", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("navproof: error:") and len(err.splitlines()) == 1


@pytest.mark.parametrize("name,module", [("ray", "ray"), ("dask", "distributed")])
def test_missing_extra_is_an_input_error(name: str, module: str) -> None:
    """Asking for a backend whose extra is not installed names the pip extra (skipped where it is installed)."""
    if importlib.util.find_spec(module) is not None:
        pytest.skip(f"{module} is installed here, so backend {name!r} is available")
    with pytest.raises(InputError, match=rf"navproof\[{name}\]"):
        backend(name, 1)


@pytest.mark.slow
@pytest.mark.parametrize("name,module", [("dask", "distributed"), ("ray", "ray")])
def test_cluster_backend_runs_the_same_episodes(name: str, module: str) -> None:
    """On a local ray or dask cluster the campaign runs exactly the episodes of local processes."""
    if importlib.util.find_spec(module) is None:
        pytest.skip(f"the {name} extra is not installed (pip install 'navproof[{name}]')")
    local = run_montecarlo(CORRECTED, "ray", episodes=4, seed=1, families=("clutter",), workers=1)
    remote = run_montecarlo(CORRECTED, "ray", episodes=4, seed=1, families=("clutter",), workers=2, backend=backend(name, 2))
    assert isinstance(local.details, CampaignDetails) and isinstance(remote.details, CampaignDetails)
    assert remote.details.backend == name and remote.details.rates == local.details.rates
    assert remote.details.worst == local.details.worst
