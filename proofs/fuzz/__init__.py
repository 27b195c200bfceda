"""Falsification with hypothesis: generated worlds and sonar vectors against the simulator.

``obligations`` gives one ``SIM-NO-COLLISION-<SENSOR>`` and one ``SIM-NO-DEADLOCK-<SENSOR>``
campaign (kind ``fuzz``) per configuration and sonar model; ``paper_obligations`` gives the
``SIM-PAPER-EXPERIMENT`` distribution (kind ``sim``) per configuration. A search that finds nothing is
``not_refuted`` with ``details["examples"]``, never ``proved``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import partial

from nav_impl.fast import run_episode
from nav_impl.sim.sonar import SONAR_MODELS
from proofs.fuzz.campaign import PROPERTIES, EpisodeRunner, run_campaign
from proofs.fuzz.paper import FAST_WORLDS, STATEMENT, run_paper_experiment
from proofs.obligation import Obligation, Outcome
from spec.configs import Config, Selected
from spec.errors import InputError

#: Told (examples done, examples planned) as a campaign goes, in the campaign's process.
ExampleProgress = Callable[[int, int], None]

#: The guided arm's points a seed, per hypothesis example: a seed whose hypothesis search finds
#: nothing then searches the property's planted boxes with CMA-ES (``proofs.fuzz.campaign._guided``),
#: so that a campaign's verdict depends less on which examples its seed drew.
GUIDED_PER_EXAMPLE = 2


def _campaign_check(
    prop_id: str,
    sel: Selected,
    sensor: str,
    examples: int,
    seed: int,
    seeds: int,
    save_dir: str | None,
    progress: ExampleProgress | None,
    runner: EpisodeRunner,
    budget_s: float,
) -> Outcome:
    return run_campaign(
        prop_id,
        sel.config,
        sensor,
        examples=examples,
        seed=seed,
        seeds=seeds,
        budget_s=budget_s,
        save_dir=save_dir,
        progress=progress,
        runner=runner,
        guided=GUIDED_PER_EXAMPLE * examples,
    )


def obligations(
    selected: Sequence[Selected],
    *,
    examples: int,
    seed: int,
    sensors: Sequence[str],
    save_dir: str | None,
    progress: ExampleProgress | None = None,
    seeds: int = 1,
    runner: EpisodeRunner = run_episode,
) -> list[Obligation]:
    """Collision and deadlock campaigns for every selected configuration and sonar model, each at
    seeds ``seed`` .. ``seed + seeds - 1`` with ``examples`` each; ``runner`` runs the episodes."""
    if isinstance(examples, bool) or not isinstance(examples, int) or examples < 1:
        raise InputError(f"examples={examples!r}: expected a positive integer")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"seed={seed!r}: expected a non-negative integer")
    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1:
        raise InputError(f"seeds={seeds!r}: expected a positive integer")
    for s in sensors:
        if s not in SONAR_MODELS:
            raise InputError(f"sensor={s!r}: expected one of {', '.join(SONAR_MODELS)}")
    out = []
    for sel in selected:
        for sensor in sensors:
            for prop in PROPERTIES.values():
                ob_id = f"{prop.id}-{sensor.upper()}"
                check = partial(_campaign_check, prop.id, sel, sensor, examples, seed, seeds, save_dir, progress, runner)
                out.append(
                    Obligation(
                        id=ob_id,
                        kind="fuzz",
                        statement=f"{prop.statement} (sonar model {sensor})",
                        role=sel.role,
                        variant=sel.config.name,
                        check=check,
                        stage="fuzz",
                    )
                )
    return out


def _paper_check(_budget_s: float, config: Config, sensor: str, worlds: int) -> Outcome:
    """The experiment's distribution (bounded by its worlds and episode limits, not by the budget)."""
    return run_paper_experiment(config, sensor, worlds=worlds)


def paper_obligations(selected: Sequence[Selected], *, sensor: str = "ray", worlds: int | None = None) -> list[Obligation]:
    """The Section 4 experiment over ``worlds`` generated worlds (None: FAST_WORLDS), one
    distribution per configuration."""
    if sensor not in SONAR_MODELS:
        raise InputError(f"sensor={sensor!r}: expected one of {', '.join(SONAR_MODELS)}")
    worlds = FAST_WORLDS if worlds is None else worlds
    if isinstance(worlds, bool) or not isinstance(worlds, int) or worlds < 1:
        raise InputError(f"worlds={worlds!r}: expected a positive integer")
    return [
        Obligation(
            id="SIM-PAPER-EXPERIMENT",
            kind="sim",
            statement=STATEMENT,
            role=sel.role,
            variant=sel.config.name,
            check=partial(_paper_check, config=sel.config, sensor=sensor, worlds=worlds),
            stage="sim",
        )
        for sel in selected
    ]


__all__ = ["ExampleProgress", "obligations", "paper_obligations"]
