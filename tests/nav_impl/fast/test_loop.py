"""The compiled closed loop against the reference simulator: the same Episode, bit for bit.

Bit for bit means equal ``Episode.digest()`` (every recorded float's bits, the states and the
outcome) and equal ``summary()``; the ulp bound is 0. The numba tests share one xdist group, so
one worker compiles (or loads from the disk cache) the loop once per run.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nav_impl.controller import Controller
from nav_impl.fast import jit, loop, vector
from nav_impl.sim.deadlock import Limits
from nav_impl.sim.episode import Episode, run_episode
from nav_impl.sim.scenario import load_scenario, shipped_scenario
from nav_impl.sim.sonar import SONAR_MODELS, SonarModel, sonar_model
from nav_impl.sim.world import Circle, World
from proofs.fuzz.strategies import sonar_vectors
from proofs.fuzz.worlds import FuzzCase, fuzz_cases
from spec.configs import CONFIGS
from spec.errors import InputError

CORRECTED = CONFIGS["corrected"]
CTL = Controller(CORRECTED.variant, CORRECTED.params, CORRECTED.law, CORRECTED.policy)
LIMITS = Limits(time_limit_s=20.0, stall_s=3.0, progress_window_s=10.0)
REGRESSIONS = sorted((Path(__file__).parents[2] / "scenarios").glob("*.json"))

needs_numba = pytest.mark.skipif(not jit.AVAILABLE, reason="numba is not installed")
numba_group = pytest.mark.xdist_group("numba-loop")


def sonars() -> st.SearchStrategy[SonarModel]:
    """Every sonar model, with noise, dropouts, invalid readings and a minimum range drawn (often off)."""
    off_or = lambda hi: st.one_of(st.just(0.0), st.floats(0.0, hi))  # noqa: E731
    return st.builds(
        sonar_model,
        st.sampled_from(SONAR_MODELS),
        noise_std_m=off_or(0.05),
        dropout_prob=off_or(0.2),
        invalid_prob=off_or(0.05),
        min_range_m=off_or(0.3),
    )


def _same(a: Episode, b: Episode) -> None:
    assert (a.digest(), a.summary(), a.reason) == (b.digest(), b.summary(), b.reason)


@needs_numba
@numba_group
@pytest.mark.parametrize("sensor", SONAR_MODELS)
def test_paper_world_replays_bit_for_bit(sensor: str) -> None:
    """The paper's scenario under each sonar model gives the reference's Episode bit for bit."""
    sc = shipped_scenario("paper", variant="corrected", sensor=sensor)
    args = (sc.controller(), sc.world, sc.start, sc.goal, sc.sonar)
    _same(run_episode(*args, seed=sc.seed, limits=sc.limits), loop.run_episode(*args, seed=sc.seed, limits=sc.limits))


@needs_numba
@numba_group
@pytest.mark.slow
@pytest.mark.parametrize("path", REGRESSIONS, ids=[p.stem for p in REGRESSIONS])
def test_regression_scenarios_replay_bit_for_bit(path: Path) -> None:
    """Every regression scenario (every variant and sensor) gives the reference's Episode bit for bit."""
    sc = load_scenario(path)
    args = (sc.controller(), sc.world, sc.start, sc.goal, sc.sonar)
    _same(run_episode(*args, seed=sc.seed, limits=sc.limits), loop.run_episode(*args, seed=sc.seed, limits=sc.limits))


@needs_numba
@numba_group
@settings(max_examples=30)
@given(case=fuzz_cases(CTL.params), sonar=sonars(), seed=st.integers(0, 2**32 - 1))
def test_drawn_worlds_replay_bit_for_bit(case: FuzzCase, sonar: SonarModel, seed: int) -> None:
    """On drawn worlds of every family, with any sonar model and imperfections, the compiled loop gives
    the reference's Episode bit for bit (the noise draws included)."""
    args = (CTL, case.world, case.start, case.goal, sonar)
    _same(run_episode(*args, seed=seed, limits=LIMITS), loop.run_episode(*args, seed=seed, limits=LIMITS))


@needs_numba
@numba_group
@pytest.mark.slow
@settings(max_examples=150)
@given(variant=st.sampled_from(sorted(CONFIGS)), case=fuzz_cases(CTL.params), sonar=sonars(), seed=st.integers(0, 99))
def test_drawn_worlds_replay_bit_for_bit_in_every_variant(variant: str, case: FuzzCase, sonar: SonarModel, seed: int) -> None:
    """The same, for every shipped configuration (a pipeline compiled per variant, law and policy)."""
    cfg = CONFIGS[variant]
    ctl = Controller(cfg.variant, cfg.params, cfg.law, cfg.policy)
    args = (ctl, case.world, case.start, case.goal, sonar)
    _same(run_episode(*args, seed=seed, limits=LIMITS), loop.run_episode(*args, seed=seed, limits=LIMITS))


def _rows_equal(batch: loop.BatchResult, episodes: list[Episode]) -> None:
    for e, ep in enumerate(episodes):
        contact = (ep.contact.time_s, ep.contact.obstacle) if ep.contact else (math.nan, -1)
        row = (batch.outcome[e], batch.time_s[e], tuple(batch.final_pose[e]), batch.min_clearance_m[e], batch.ticks[e])
        assert row == (ep.outcome, ep.time_s, ep.final_pose, ep.min_clearance_m, ep.ticks)
        assert batch.stagnation_s[e] == ep.stagnation_s
        assert np.array_equal([batch.contact_time_s[e], batch.contact_obstacle[e]], contact, equal_nan=True)


@needs_numba
@numba_group
@settings(max_examples=10)
@given(cases=st.lists(fuzz_cases(CTL.params), min_size=1, max_size=8), sonar=sonars())
def test_batch_rows_are_the_episodes(cases: list[FuzzCase], sonar: SonarModel) -> None:
    """Each row of one compiled batch call is the key numbers of that task's reference episode."""
    seeds = list(range(len(cases)))
    batch = loop.run_batch(
        CTL, [c.world for c in cases], [c.start for c in cases], [c.goal for c in cases], sonar, seeds=seeds, limits=LIMITS
    )
    _rows_equal(batch, [run_episode(CTL, c.world, c.start, c.goal, sonar, seed=s, limits=LIMITS) for c, s in zip(cases, seeds)])


@settings(max_examples=4)
@given(cases=st.lists(fuzz_cases(CTL.params), min_size=1, max_size=6), sonar=sonars())
def test_numpy_batch_rows_are_the_episodes(cases: list[FuzzCase], sonar: SonarModel) -> None:
    """Each row of the numpy lockstep batch (no numba) is the key numbers of that task's reference episode."""
    seeds = list(range(len(cases)))
    lim = Limits(time_limit_s=8.0, stall_s=3.0, progress_window_s=5.0)
    batch = vector.run_batch(
        CTL, [c.world for c in cases], [c.start for c in cases], [c.goal for c in cases], sonar, seeds=seeds, limits=lim
    )
    _rows_equal(batch, [run_episode(CTL, c.world, c.start, c.goal, sonar, seed=s, limits=lim) for c, s in zip(cases, seeds)])


@needs_numba
@numba_group
@settings(max_examples=300)
@given(d=sonar_vectors(CTL.params, allow_invalid=True), rho=st.floats(0.0, 20.0), xi=st.floats(-math.pi, math.pi))
def test_compiled_run_is_the_generated_pipeline(d: list[float], rho: float, xi: float) -> None:
    """numba's lowering of the generated source decides what the scalar Python form decides, bit for bit
    (leaf, invalid flags, reported quantities with NaN equal to NaN, command)."""
    mod = loop._module(CTL)
    leaf, inv, rep, cmd = mod.run(np.array(d), rho, xi)
    r = CTL.program.run(d, rho, xi)
    assert (leaf, tuple(inv), cmd) == (r.leaf, r.invalid, (r.v_mps, r.omega_radps))
    assert np.array_equal(np.array(rep), np.array(r.reported), equal_nan=True)


def test_module_text_holds_the_generated_source_verbatim() -> None:
    """The compiled module is the kernels plus the pipeline's generated source, not a hand copy."""
    text = jit.source(CTL.program)
    assert CTL.program.source in text and text.index("def run(d, rho, xi):\n    d0") > text.index("def episode(")


def test_start_touching_an_obstacle_is_an_input_error() -> None:
    """A start whose footprint touches an obstacle is refused as by the reference."""
    with pytest.raises(InputError, match="touches obstacle"):
        (loop.run_episode if jit.AVAILABLE else run_episode)(
            CTL, World((Circle(0.0, 0.0, 0.5),)), (0.0, 0.0, 0.0), (3.0, 0.0), sonar_model("ray")
        )
