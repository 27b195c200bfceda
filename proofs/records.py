"""The typed details and witnesses a result carries, one pair per kind of obligation.

Each producer (symbolic checks, the z3 prover, the campaigns, the paper experiment) builds these
frozen objects where it decides; every renderer reads their fields. ``proofs.schema`` turns them
into JSON and back and derives the published JSON Schema from these very classes.
"""

from __future__ import annotations

import enum
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from proofs.results import Verdict

#: One named value: a number (non-finite allowed), a flag, a text (a symbolic value that holds for
#: all parameters, a name) or a vector of numbers.
Value = bool | float | str | tuple[float | str, ...]


@dataclass(frozen=True)
class Coordinate:
    """One named value of a point; the name carries the unit (``x_p_m``, ``theta_rad``)."""

    name: str
    value: Value


@dataclass(frozen=True)
class Point:
    """Named values: a witness point of a symbolic check, or the quantities a check computed."""

    coordinates: tuple[Coordinate, ...] = ()

    def __post_init__(self) -> None:
        names = [c.name for c in self.coordinates]
        assert len(set(names)) == len(names), names  # JSON writes a point as an object of its names

    @staticmethod
    def of(values: Mapping[Any, Any]) -> Point:
        """A point from name -> value (nested mappings flattened to ``outer.inner`` names)."""
        return Point(tuple(_coordinates("", values)))

    def __iter__(self) -> Iterator[Coordinate]:
        return iter(self.coordinates)

    def __len__(self) -> int:
        return len(self.coordinates)

    def __getitem__(self, name: str) -> Value:
        for c in self.coordinates:
            if c.name == name:
                return c.value
        raise KeyError(name)

    def names(self) -> tuple[str, ...]:
        """The names of the values, in order."""
        return tuple(c.name for c in self.coordinates)

    def get(self, name: str) -> Value | None:
        """The value named ``name``, if the point has it."""
        return next((c.value for c in self.coordinates if c.name == name), None)

    def line(self, digits: int = 6, sep: str = ",") -> str:
        """``name=value`` pairs in one line, numbers to ``digits`` significant digits."""
        return " ".join(f"{c.name}={value_line(c.value, digits, sep)}" for c in self.coordinates)


def value_line(v: object, digits: int = 6, sep: str = ",") -> str:
    """One value in one short line (floats to ``digits`` significant digits, vectors bracketed)."""
    if isinstance(v, (list, tuple)):
        return "[" + sep.join(value_line(x, digits, sep) for x in v) + "]"
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    return str(v)


def _coordinates(prefix: str, values: Mapping[Any, Any]) -> Iterator[Coordinate]:
    for k, v in values.items():
        name = f"{prefix}{k}"
        if isinstance(v, Mapping):
            yield from _coordinates(name + ".", v)
        elif isinstance(v, (list, tuple)) and any(isinstance(x, Mapping) for x in v):
            for i, x in enumerate(v):
                yield from (
                    _coordinates(f"{name}[{i}].", x) if isinstance(x, Mapping) else iter([Coordinate(f"{name}[{i}]", _value(x))])
                )
        else:
            yield Coordinate(name, _value(v))


def _value(v: Any) -> Value:
    if isinstance(v, bool) or isinstance(v, str):
        return v
    if isinstance(v, (list, tuple)):
        return tuple(x if isinstance(x, str) else _number(x) for x in v)
    if v is None:
        return "none"
    return _number(v)


def _number(v: Any) -> float | str:
    try:
        return float(v)
    except (TypeError, ValueError):
        return str(v)  # a symbolic value (sympy text) that has no number


# --- symbolic ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Step:
    """One named step of a symbolic check, its verdict and (when it refutes) its witness."""

    name: str
    verdict: Verdict
    witness: Point | None = None


@dataclass(frozen=True)
class Formula:
    """A printed or corrected form: its text, and its presentation MathML when it is a formula.

    ``prose`` marks text that reads as a sentence (shown as text, not as code).
    """

    text: str
    mathml: str = ""
    prose: bool = False


@dataclass(frozen=True)
class Erratum:
    """One finding about the paper: what it prints, what is wrong, the numbers, the correction."""

    equation: str
    printed: tuple[Formula, ...]
    finding: str
    witness: Point
    corrected: tuple[Formula, ...]

    def __post_init__(self) -> None:
        assert self.witness.coordinates, "an erratum needs a numeric witness"
        for c in self.witness:
            assert _numeric(c.value), (c.name, c.value)


def _numeric(v: Value) -> bool:
    if isinstance(v, tuple):
        return all(_numeric(x) for x in v)
    if isinstance(v, str):  # non-finite floats travel as "inf"/"nan", as in the results schema
        return v in ("inf", "-inf", "nan")
    return isinstance(v, float) and not isinstance(v, bool)


@dataclass(frozen=True)
class Span:
    """The range one input was sampled over (its finite values), and how many were not finite."""

    name: str
    low: float
    high: float
    non_finite: int = 0

    def union(self, other: Span) -> Span:
        """The span of both samples of the same input."""
        assert other.name == self.name, (self.name, other.name)
        lows = [x for x in (self.low, other.low) if x == x]  # nan: no finite value in that sample
        highs = [x for x in (self.high, other.high) if x == x]
        return Span(
            self.name,
            min(lows) if lows else self.low,
            max(highs) if highs else self.high,
            self.non_finite + other.non_finite,
        )


@dataclass(frozen=True)
class Sampling:
    """A comparison on sampled points (a sample, not a proof): the fewest points any one
    comparison used, and the span of each input over the samples."""

    points: int
    domain: tuple[Span, ...]

    def line(self) -> str:
        """``N points, x in [a, b], ...`` in one line."""
        spans = ", ".join(
            f"{s.name} in [{s.low:.4g}, {s.high:.4g}]" + (f" (+{s.non_finite} non-finite)" if s.non_finite else "")
            for s in self.domain
        )
        return f"at least {self.points} sampled points per comparison" + (f": {spans}" if spans else "")


# --- blind regions (SENSE-BLIND-*) ---------------------------------------------------------------


@dataclass(frozen=True)
class BlindPoint:
    """The largest circle every beam misses, centred on a gap's bisector ``range_m`` along it."""

    range_m: float
    x_m: float
    y_m: float
    radius_m: float


@dataclass(frozen=True)
class BlindReach:
    """How far along a gap's bisector a circle of ``radius_m`` stays unseen (inf: to range_max;
    nan: never hidden outside the body), the nearest echo's D_i once it is seen, and whether that
    D_i is at least R + D_s (the controller never sees it inside its security zone)."""

    radius_m: float
    hidden_to_m: float
    first_echo_m: float
    unseen_in_zone: bool


@dataclass(frozen=True)
class BlindGap:
    """The gap between beams ``left`` and ``right`` (Table 1 order): its edge angles, bisector
    (foot of the body origin, unit direction), where it closes (inf: opens), and its tables."""

    left: int
    right: int
    kind: str  # closing, opening or parallel
    left_edge_rad: float
    right_edge_rad: float
    foot_m: tuple[float, ...]
    direction: tuple[float, ...]
    closes_m: float
    points: tuple[BlindPoint, ...]
    reaches: tuple[BlindReach, ...]


@dataclass(frozen=True)
class SymbolicDetails:
    """What a symbolic check did: its steps, its erratum, its sampling (when it only sampled) and
    the quantities it computed on the way (names carry units)."""

    steps: tuple[Step, ...] = ()
    erratum: Erratum | None = None
    sampling: Sampling | None = None
    quantities: Point = field(default_factory=Point)
    blind: tuple[BlindGap, ...] = ()  # SENSE-BLIND-*: the gaps between neighbouring beams


# --- smt -----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Inputs:
    """One controller input: raw readings (Table 1 order), goal distance, chosen parameters."""

    ranges_m: tuple[float, ...]
    rho_m: float
    params: Point = field(default_factory=Point)  # parameters a parametric encoding chose
    memory: tuple[float, ...] = ()  # what a stateful controller remembered (empty: its initial memory)

    def line(self, digits: int = 6, sep: str = ",") -> str:
        """The input in one line."""
        out = f"ranges_m={value_line(self.ranges_m, digits, sep)} rho_m={value_line(self.rho_m, digits)}"
        out += f" memory={value_line(self.memory, digits, sep)}" if self.memory else ""
        return out + (f" {self.params.line(digits, sep)}" if self.params.coordinates else "")


@dataclass(frozen=True)
class Behaviour:
    """What the compiled controller does on an input: state and leaf path, and what the question
    needed to show (the claim violated, the mirrored input's state, the lifted property)."""

    state: str
    leaf: str
    claim: str = ""
    mirrored_state: str = ""
    property: str = ""

    def line(self) -> str:
        """The behaviour in one line."""
        parts = [("claim", self.claim), ("property", self.property), ("state", self.state), ("leaf", self.leaf)]
        parts.append(("mirrored_state", self.mirrored_state))
        return " ".join(f"{k}={v}" for k, v in parts if v or k == "leaf")


@dataclass(frozen=True)
class Output:
    """What one side of a translation validation computes on an input: the state and (v, omega);
    ``error`` is the exception the code raised instead, if it did."""

    state: str
    v_mps: float
    omega_radps: float
    error: str = ""
    memory: tuple[float, ...] = ()  # what a stateful controller remembers after the decision

    def line(self) -> str:
        """The output in one line."""
        if self.error:
            return f"raises={self.error}"
        mem = f" memory={value_line(self.memory, 17)}" if self.memory else ""
        return f"state={self.state} v_mps={value_line(self.v_mps, 17)} omega_radps={value_line(self.omega_radps, 17)}{mem}"


@dataclass(frozen=True)
class Distinguishing:
    """An input on which the generated code and the z3 model differ (``output`` names what
    differs), replayed through the code and through the model's terms evaluated at the input."""

    form: str
    output: str
    ranges_m: tuple[float, ...]
    rho_m: float
    xi_rad: float
    code: Output
    model: Output
    memory: tuple[float, ...] = ()  # what the stateful controller remembered before the decision

    def line(self) -> str:
        """The distinguishing input and both outputs in one line."""
        mem = f"memory={value_line(self.memory, 17)} " if self.memory else ""
        return (
            f"form={self.form} differs={self.output} ranges_m={value_line(self.ranges_m, 17)} "
            f"rho_m={value_line(self.rho_m, 17)} xi_rad={value_line(self.xi_rad, 17)} {mem}"
            f"code: {self.code.line()} model: {self.model.line()}"
        )


@dataclass(frozen=True)
class CommandReplay:
    """A command-level witness replayed: the goal bearing, what the scalar and the numpy forms of
    the compiled pipeline command on it, which forms commit the forbidden command, how it was found."""

    xi_rad: float
    scalar_state: str
    scalar_leaf: str
    scalar_v_mps: float
    scalar_omega_radps: float
    numpy_state: str
    numpy_v_mps: float
    numpy_omega_radps: float
    violated_by: tuple[str, ...]  # "scalar", "numpy"
    found_by: str = ""  # "sampling" or "z3 (<form> min)"

    def line(self) -> str:
        """The replay in one line."""
        return (
            f"xi_rad={value_line(self.xi_rad)} scalar=({self.scalar_state}, v={value_line(self.scalar_v_mps)}, "
            f"omega={value_line(self.scalar_omega_radps)}) numpy=({self.numpy_state}, v={value_line(self.numpy_v_mps)}, "
            f"omega={value_line(self.numpy_omega_radps)}) violated_by={','.join(self.violated_by)} found_by={self.found_by}"
        )


@dataclass(frozen=True)
class Margin:
    """How far a witness sits from the nearest threshold of the tree: the smallest |a - b| over
    every comparison a op b the tree makes (at the input, and at its mirror image for a mirror
    question), in metres, under exact rational geometry and in the controller's doubles.

    ``floor_m`` is the margin the solver was asked to keep (0: none), ``first_exact_m`` the exact
    margin of the first witness it gave before that search. A knife-edge witness (exact margin
    below 1 mm) is reported only when no question of the property gave one with more margin;
    ``note`` says whether that is proved (unsat with a 1 mm margin) or only not found in the budget.
    """

    exact_m: float
    double_m: float
    nearest: str
    floor_m: float = 0.0
    first_exact_m: float = 0.0
    knife_edge: bool = False
    note: str = ""

    def line(self) -> str:
        """The margin in one line."""
        edge = "KNIFE-EDGE " if self.knife_edge else ""
        return f"{edge}margin_m={value_line(self.exact_m, 3)} (double {value_line(self.double_m, 3)}) at {self.nearest}"


@dataclass(frozen=True)
class SmtWitness:
    """A replayed input (with its behaviour and semantics), or the unreachable state, or dead
    paths; a refuted input's margin to the nearest threshold; a command-level witness also carries
    its replayed command."""

    inputs: Inputs | None = None
    behaviour: Behaviour | None = None
    semantics: str = ""
    unreachable_state: str = ""
    dead_paths: tuple[str, ...] = ()
    distinguishing: Distinguishing | None = None  # IMPL-CONTROLLER-EQUIV
    command: CommandReplay | None = None
    margin: Margin | None = None

    def line(self) -> str:
        """The witness in one line (its margin first, so a narrow table still shows it)."""
        if self.distinguishing is not None:
            return self.distinguishing.line()
        if self.inputs is not None:
            b = f" {self.behaviour.line()}" if self.behaviour is not None else ""
            c = f" {self.command.line()}" if self.command is not None else ""
            m = f"{self.margin.line()}; " if self.margin is not None else ""
            return f"{m}{self.inputs.line()}{b}{c} semantics={self.semantics}"
        if self.unreachable_state:
            return f"unreachable={self.unreachable_state}"
        return f"dead=[{','.join(self.dead_paths)}]"


@dataclass(frozen=True)
class NodeCoverage:
    """Whether a node of the rule tree is reachable (None: undecided), with a replayed witness."""

    path: str
    reachable: bool | None
    state: str = ""  # a leaf's state ("" for a branch)
    semantics: str = ""
    witness: Inputs | None = None
    via: str = ""  # for a branch: the leaf whose witness reaches it
    status: str = ""  # for an undecided leaf: the solver's answer (unknown, unrealisable)


@dataclass(frozen=True)
class EquivQuery:
    """One question of a translation validation: is ``output`` the same at ``leaf`` (the model's
    leaf path, "" for every input at once)? ``answer``: identical (the same z3 term), unsat
    (proved by the solver), sat (a distinguishing model) or unknown."""

    output: str
    leaf: str
    answer: str
    seconds: float


@dataclass(frozen=True)
class Equivalence:
    """What a translation validation proved, over which inputs, under which assumptions: the
    form, the equality used, the helpers whose models were proved equal to an IEEE operation, the
    outputs whose terms call an uninterpreted trigonometric function, and every question."""

    form: str
    equality: str
    domain: str
    assumptions: tuple[str, ...]
    helpers: tuple[str, ...]
    trig_outputs: tuple[str, ...]
    queries: tuple[EquivQuery, ...]
    build_s: float


@dataclass(frozen=True)
class SmtDetails:
    """What the prover asked: questions, semantics, per-node coverage, and an unreplayed model."""

    questions: int = 0
    semantics: tuple[str, ...] = ()
    coverage: tuple[NodeCoverage, ...] = ()
    dead_paths: tuple[str, ...] = ()
    unreplayed: Inputs | None = None
    equivalence: Equivalence | None = None  # IMPL-CONTROLLER-EQUIV
    claim: str = ""  # spec.properties.CLAIMS: "restates" a rule, states a "consequence", or "undetermined"
    claim_reason: str = ""
    restated: tuple[str, ...] = ()  # the questions (claim labels) one rule of the tree decides, by z3

    def node(self, path: str) -> NodeCoverage | None:
        """The coverage record of the node at ``path``, if there is one."""
        return next((n for n in self.coverage if n.path == path), None)


# --- fuzz ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Tally:
    """How many episodes ended one way (an outcome) or drew one world family."""

    name: str
    count: int


@dataclass(frozen=True)
class SonarSetup:
    """The sonar model a campaign read the world with (nav_impl.sim.sonar.SonarModel's fields)."""

    model: str
    aperture_rad: float
    critical_angle_rad: float
    noise_std_m: float
    dropout_prob: float
    invalid_prob: float
    min_range_m: float


@dataclass(frozen=True)
class EpisodeLimits:
    """When an episode stops and counts as deadlocked (nav_impl.sim.deadlock.Limits's fields)."""

    time_limit_s: float
    stall_s: float
    still_v_mps: float
    still_omega_radps: float
    progress_window_s: float
    progress_m: float
    contact_tol_m: float


@dataclass(frozen=True)
class SeedRun:
    """One seed's search at the campaign's budget: its verdict and the examples it drew (up to and
    including the first failure); ``cut`` when the time budget ended it early."""

    seed: int
    verdict: Verdict
    examples: int
    cut: bool = False


@dataclass(frozen=True)
class SeedStability:
    """The campaign run at several seeds with the same examples each: its verdict is stable when
    every seed agrees, else seed-dependent, refuted at ``refuted`` of ``len(runs)`` seeds."""

    examples_per_seed: int
    runs: tuple[SeedRun, ...]
    refuted: int
    stable: bool

    def __post_init__(self) -> None:
        assert self.runs, "a stability record needs at least one seed"
        assert self.refuted == sum(r.verdict is Verdict.refuted for r in self.runs), (self.refuted, self.runs)
        assert self.stable == (self.refuted in (0, len(self.runs))), (self.stable, self.refuted)

    @staticmethod
    def of(examples_per_seed: int, runs: tuple[SeedRun, ...]) -> SeedStability:
        """The record of ``runs``, with its counts."""
        refuted = sum(r.verdict is Verdict.refuted for r in runs)
        return SeedStability(examples_per_seed, runs, refuted, refuted in (0, len(runs)))

    @property
    def seeds(self) -> tuple[int, ...]:
        """The seeds searched, in order."""
        return tuple(r.seed for r in self.runs)

    def rate(self) -> str:
        """``refuted at 3/10 seeds``."""
        return f"refuted at {self.refuted}/{len(self.runs)} seeds"

    def line(self) -> str:
        """``seed-dependent: refuted at 3/10 seeds (0, 4, 7), 50 examples each`` or ``stable: ...``."""
        at = [str(r.seed) for r in self.runs if r.verdict is Verdict.refuted]
        which = f" ({', '.join(at)})" if at and not self.stable else ""
        span = f"seeds {self.runs[0].seed}-{self.runs[-1].seed}"
        kind = "stable" if self.stable else "seed-dependent"
        return f"{kind}: {self.rate()}{which} over {span}, {self.examples_per_seed} examples each"


@dataclass(frozen=True)
class FuzzDetails:
    """What a campaign searched: property, sonar, seed, counts, closest call, the saved scenario."""

    property: str
    sensor: str
    sonar: SonarSetup
    seed: int
    examples: int
    shrink_episodes: int
    outcomes: tuple[Tally, ...]
    families: tuple[Tally, ...]
    min_clearance_m: float
    limits: EpisodeLimits
    infeasible_worlds: int | None = None
    scenario_file: str = ""  # where the counterexample was saved
    scenario_json: str = ""  # the counterexample's scenario document, when it was not saved
    replayed: bool | None = None  # whether the saved counterexample replays bit for bit
    stability: SeedStability | None = None  # the verdict over several seeds (check's budgets)


@dataclass(frozen=True)
class FuzzWitness:
    """A shrunk counterexample: its scenario file and how its episode ended."""

    scenario: str
    family: str
    outcome: str
    time_s: float
    pose: tuple[float, ...]
    state: str
    obstacles: int
    min_clearance_m: float
    obstacle: str = ""  # "index:type" of the obstacle hit, for a collision
    sector: str = ""  # collision: the sonar sector of the touching point (nav_impl.sim.contact)
    reason: str = ""  # why the episode ended, for anything but a collision
    feasible: bool | None = None  # whether the goal is reachable at all, where the property needs it

    def line(self) -> str:
        """The counterexample in one line."""
        parts: list[tuple[str, object]] = [
            ("scenario", self.scenario),
            ("family", self.family),
            ("outcome", self.outcome),
            ("time_s", self.time_s),
            ("pose", self.pose),
            ("state", self.state),
            ("obstacles", self.obstacles),
            ("min_clearance_m", self.min_clearance_m),
        ]
        parts += [(k, v) for k, v in (("obstacle", self.obstacle), ("sector", self.sector), ("reason", self.reason)) if v]
        if self.feasible is not None:
            parts.append(("feasible", self.feasible))
        return " ".join(f"{k}={value_line(v)}" for k, v in parts)


# --- campaign (Monte-Carlo) ----------------------------------------------------------------------


@dataclass(frozen=True)
class Rate:
    """How often the episodes of a Monte-Carlo campaign ended one way, with the 95 % Wilson interval."""

    outcome: str
    count: int
    episodes: int
    rate: float
    low: float
    high: float

    def line(self) -> str:
        """``collision 2.10% [1.38%, 3.19%] (21/1000)``."""
        return f"{self.outcome} {self.rate:.2%} [{self.low:.2%}, {self.high:.2%}] ({self.count}/{self.episodes})"


@dataclass(frozen=True)
class EpisodeRecord:
    """One Monte-Carlo episode: its index (which, with the seed, redraws its world), family, end,
    least clearance and collision robustness, and the scenario file it was saved as (failures)."""

    index: int
    family: str
    outcome: str
    time_s: float
    min_clearance_m: float
    robustness_m: float
    scenario_file: str = ""


@dataclass(frozen=True)
class CampaignDetails:
    """A Monte-Carlo campaign: independent episodes in random worlds of the families, each world
    drawn from (seed, index); outcome rates, the worst episodes by clearance, the saved failures."""

    sensor: str
    sonar: SonarSetup
    seed: int
    episodes: int
    families: tuple[Tally, ...]
    backend: str
    workers: int
    episodes_per_s: float
    rates: tuple[Rate, ...]
    worst: tuple[EpisodeRecord, ...]
    failures: tuple[EpisodeRecord, ...]  # collisions and deadlocks, saved as scenario files (up to a cap)
    failures_total: int
    limits: EpisodeLimits

    def rate(self, outcome: str) -> Rate | None:
        """The rate of ``outcome``, if any episode ended so or it was counted."""
        return next((r for r in self.rates if r.outcome == outcome), None)


# --- the paper's constraints and the reproduction ----------------------------------------------


class ConstraintStatus(enum.StrEnum):
    """What a constraint of Section 4 (spec.paper) says of a world or a run."""

    holds = "holds"
    fails = "fails"
    not_applicable = "not_applicable"


@dataclass(frozen=True)
class ConstraintCheck:
    """One constraint of spec.paper checked: its status, the measured value and its bound (None
    where the check is a yes/no question), and the paper lines it rests on."""

    id: str
    applies_to: str  # world or run
    basis: str  # stated, derived or reading
    status: ConstraintStatus
    measured: float | None
    bound: float | None
    note: str
    lines: tuple[int, ...]


@dataclass(frozen=True)
class ReadingRun:
    """One configuration at one value of v_max over the generated worlds: the success rate with its
    Wilson interval, the times and final poses of the runs that reached, and how the others stopped."""

    reading: str
    label: str
    v_max_mps: float
    paper_reading: bool  # a reading of the paper's lost v_max, or navproof's own value
    worlds: int
    reached: int
    confidence: float
    rate_low: float
    rate_high: float
    times_s: tuple[float, ...]  # of the runs that reached, in world order
    final_pose_errors_m: tuple[float, ...]  # distance of each reaching run's end from (5.466, 3.496)
    final_heading_errors_rad: tuple[float, ...]
    stops: tuple[Tally, ...]  # stop classes of the runs that did not reach
    world_stops: tuple[str, ...]  # the stop class of every world, in world order ("reached" for a success)
    # The narrow passage (proofs.paper.passage): full runs whose centre entered the pocket through
    # its doorway, and the passage leg (each world started just east of the doorway, facing it).
    entered_pocket: int
    leg_runs: int  # worlds whose leg start leaves the footprint clear
    leg_entered: int
    leg_reached: int
    leg_stops: tuple[Tally, ...]  # stop classes of the legs that did not reach


@dataclass(frozen=True)
class Reproduction:
    """Section 4 as a distribution: the generator, how many worlds it drew and rejected, each v_max
    reading's runs, and the shipped world's and the best-matching world's constraint checks."""

    generator: str
    seed: int
    worlds: int
    drawn: int  # candidate worlds drawn to find ``worlds`` that satisfy every world constraint
    readings: tuple[ReadingRun, ...]
    best_world: str  # the world whose run matches the paper best (plotted) ...
    best_reading: str  # ... and the v_max reading it ran at
    best_world_checks: tuple[ConstraintCheck, ...]
    best_run_checks: tuple[ConstraintCheck, ...]
    shipped_world: str
    shipped_world_checks: tuple[ConstraintCheck, ...]


# --- sim -----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Series:
    """Downsampled time series of an episode, for Fig. 7-like plots."""

    t_s: tuple[float, ...]
    x_m: tuple[float, ...]
    y_m: tuple[float, ...]
    heading_rad: tuple[float, ...]
    v_mps: tuple[float, ...]
    omega_radps: tuple[float, ...]
    state: tuple[str, ...]


@dataclass(frozen=True)
class Obstacle:
    """One obstacle of a world: a segment (two points), a polygon (its vertices) or a circle
    (its centre and radius)."""

    type: str
    points_m: tuple[tuple[float, float], ...]
    radius_m: float | None = None


@dataclass(frozen=True)
class SimDetails:
    """One simulated episode of the paper's experiment, beside the paper's numbers."""

    outcome: str
    reason: str
    time_s: float
    paper_time_s: float
    final_pose: tuple[float, float, float]
    paper_final_pose: tuple[float, float, float]
    final_distance_to_target_m: float
    min_clearance_m: float
    ticks: int
    sensor: str
    variant: str
    law: str
    policy: str
    series: Series
    sonar_points_m: tuple[tuple[float, float], ...]
    world: tuple[Obstacle, ...]
    start: tuple[float, float, float]
    goal: tuple[float, float]
    digest: str
    reproduction: Reproduction | None = None


@dataclass(frozen=True)
class SimWitness:
    """How the experiment's episode ended when it did not reach the target."""

    scenario: str
    outcome: str
    time_s: float
    final_pose: tuple[float, float, float]
    reason: str

    def line(self) -> str:
        """The outcome in one line."""
        return (
            f"scenario={self.scenario} outcome={self.outcome} time_s={value_line(self.time_s)} "
            f"final_pose={value_line(self.final_pose)} reason={self.reason}"
        )


# --- the run's overall verdict -------------------------------------------------------------------


class Overall(enum.StrEnum):
    """The run's one verdict: every output (banner, terminal, results.json, JUnit, exit code) shows it."""

    passed = "PASS"
    accepted_risks = "PASS WITH ACCEPTED RISKS"
    failed = "FAIL"
    empty = "NO REQUIREMENTS"


@dataclass(frozen=True)
class Signature:
    """What makes two closed-loop findings the same finding: obligation, configuration, sonar model
    and failure class (for a collision the state at contact, the obstacle type and the sonar sector
    it came through, for a deadlock its rule and, for a stall, the state it stalled in). "" where a
    field does not apply."""

    id: str
    variant: str
    sonar: str
    failure: str  # collision, deadlock, timeout
    state: str = ""
    obstacle: str = ""
    deadlock: str = ""  # stall or no_progress
    sector: str = ""  # collision: beam k, gap i-j or outside (nav_impl.sim.contact.sector)

    def admits(self, other: Signature) -> bool:
        """Whether a finding of signature ``other`` is of the class this one names: every field
        equal, except that a sector of ``gap`` (``beam``) names every gap (beam) of the array."""
        if self.sector in ("gap", "beam") and other.sector.split(" ")[0] == self.sector:
            return replace(self, sector=other.sector) == other
        return self == other

    def line(self) -> str:
        """The failure class in one line (without id and variant)."""
        parts = [("sonar", self.sonar), ("failure", self.failure), ("state", self.state)]
        parts += [("obstacle", self.obstacle), ("sector", self.sector), ("deadlock", self.deadlock)]
        return " ".join(f"{k}={v}" for k, v in parts if v)


@dataclass(frozen=True)
class AcceptanceRecord:
    """One acceptance of the accept file, its reason, and what it did in this run: matched (its
    finding is reported), unobserved (its obligation is refuted by a finding another acceptance of
    it names: a campaign reports one finding), mismatched (its obligation is refuted by a finding of
    a class no acceptance names), stale (its obligation ran and is not refuted) or not_applicable
    (its obligation did not run)."""

    signature: Signature
    reason: str
    where: str
    status: str


@dataclass(frozen=True)
class FindingRecord:
    """A refuted requirement: its signature (None for a proof obligation, which has none) and the
    acceptance that matched it ("" when none did, with why in ``mismatch``)."""

    id: str
    variant: str
    signature: Signature | None
    accepted_by: str
    mismatch: str = ""


@dataclass(frozen=True)
class RiskTally:
    """How many accepted findings have one failure class, and in which sonar models."""

    failure: str
    count: int
    sonars: tuple[str, ...]


@dataclass(frozen=True)
class OverallVerdict:
    """The run's verdict, computed once from the results and the acceptance judgement."""

    verdict: Overall
    exit_code: int
    strict: bool  # accepted risks fail the run (--strict)
    requirements: int
    proved: int
    not_refuted: int  # searched or sampled, not proved
    accepted: int
    failing: int
    stale: int
    risks: tuple[RiskTally, ...]
    # Requirements whose campaign verdict depends on the seed: "ID (variant) refuted at k/n seeds".
    seed_dependent: tuple[str, ...] = ()

    def seed_line(self) -> str:
        """``; seed-dependent: ...`` when some requirement's campaign verdict depends on the seed."""
        return f"; seed-dependent: {', '.join(self.seed_dependent)}" if self.seed_dependent else ""

    def risk_line(self) -> str:
        """``2 collision (ray, specular), 4 deadlock (cone, ray, specular)``."""
        return ", ".join(f"{t.count} {t.failure} ({', '.join(t.sonars)})" for t in self.risks)

    def line(self) -> str:
        """The verdict and why, in one line."""
        n = self.requirements
        if self.verdict is Overall.empty:
            return f"{self.verdict.value}: this run selected no requirement, so nothing was held to one"
        evidence = f"{self.proved} proved, {self.not_refuted} only not_refuted (searched or sampled, not proved)"
        if self.verdict is Overall.passed:
            return f"{self.verdict.value}: none of {n} requirements is refuted; {evidence}{self.seed_line()}"
        if self.verdict is Overall.accepted_risks:
            return (
                f"{self.verdict.value}: {self.accepted} of {n} requirements are refuted and accepted "
                f"[{self.risk_line()}]; {evidence}{self.seed_line()}" + ("; --strict: fails" if self.strict else "")
            )
        why = [f"{self.failing} of {n} requirements fail"] if self.failing else []
        why += [f"{self.stale} acceptance(s) are stale"] if self.stale else []
        if self.strict and self.accepted and not why:
            why.append(f"{self.accepted} accepted risk(s) under --strict [{self.risk_line()}]")
        return f"{self.verdict.value}: " + " and ".join(why) + self.seed_line()


# --- mutation ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Decided:
    """What one compiled pipeline decides on one input: state, v and omega."""

    state: str
    v_mps: float
    omega_radps: float

    def line(self) -> str:
        """The decision in one line."""
        return f"{self.state} v={value_line(self.v_mps)} omega={value_line(self.omega_radps)}"


@dataclass(frozen=True)
class MutationWitness:
    """An input on which the mutant and the original decide differently, replayed through both
    compiled pipelines (the distinguishing witness of a survivor: the property it shows missing)."""

    ranges_m: tuple[float, ...]
    rho_m: float
    xi_rad: float
    original: Decided
    mutant: Decided

    def line(self) -> str:
        """The witness in one line."""
        return (
            f"ranges_m={value_line(self.ranges_m)} rho_m={value_line(self.rho_m)} xi_rad={value_line(self.xi_rad)}: "
            f"original {self.original.line()}, mutant {self.mutant.line()}"
        )


@dataclass(frozen=True)
class OracleVerdict:
    """One oracle (an obligation of prove or check) on the mutant beside its verdict on the original."""

    id: str
    variant: str | None
    kind: str
    original: Verdict
    mutant: Verdict
    evidence: str = ""  # the mutant's witness or message, in one line


@dataclass(frozen=True)
class MutationDetails:
    """Where the slip is, how its equivalence was decided, and what each oracle said.

    ``equivalence`` is ``equivalent`` (z3 proved the same (state, v, omega) on every realisable
    input), ``different`` (a replayed distinguishing witness) or ``unknown``. ``kills`` are the
    honest oracles that refuted the mutant where the original was not refuted; ``restated`` the
    refutations by oracles that only restate the rules (never a kill); ``stale`` those whose
    refutation of the original went away (an acceptance gone stale: reported, never a kill);
    ``undecided`` those that timed out or failed on the mutant; ``oracles`` how many ran;
    ``layer_mutants`` how many mutants the layer has in all, so that a partial run says so.
    """

    layer: str
    part: str
    operator: str
    path: str
    description: str
    equivalence: str
    equivalence_note: str = ""
    kills: tuple[OracleVerdict, ...] = ()
    restated: tuple[OracleVerdict, ...] = ()
    stale: tuple[OracleVerdict, ...] = ()
    undecided: tuple[OracleVerdict, ...] = ()
    oracles: int = 0
    layer_mutants: int = 0


@dataclass(frozen=True)
class Judged:
    """What results.json records beside the obligations: the overall verdict, each acceptance
    with its reason and status, and each finding with the acceptance it matched."""

    overall: OverallVerdict
    acceptances: tuple[AcceptanceRecord, ...]
    findings: tuple[FindingRecord, ...]


# --- black box (``navproof blackbox``) -----------------------------------------------------------


@dataclass(frozen=True)
class BlackBoxDetails:
    """How a black-box controller's property was decided: ``z3`` (proof), ``hypothesis`` or
    ``simulation`` (testing, never proved), on how many examples or episodes."""

    method: str
    evidence: str  # "proof" or "testing"
    examples: int
    controller: str  # MODULE:FUNCTION or the function's name


@dataclass(frozen=True)
class BlackBoxWitness:
    """A counterexample replayed on the function: its input and command, or its episode (JSON text)."""

    problem: str
    readings: tuple[float, ...] = ()
    goal: tuple[float, ...] = ()
    pose: tuple[float, ...] = ()
    command: tuple[float, ...] = ()
    rho_m: float | None = None
    xi_rad: float | None = None
    episode: str = ""
    replayed: bool = False

    def line(self) -> str:
        """The witness in one line."""
        if self.episode:
            return f"{self.problem}; episode {self.episode}"
        out = f"{self.problem}; readings={list(self.readings)!r} goal={list(self.goal)!r} pose={list(self.pose)!r}"
        return out + (f" -> (v, omega)={list(self.command)!r}" if self.command else "")


Details = SymbolicDetails | SmtDetails | FuzzDetails | SimDetails | CampaignDetails | MutationDetails | BlackBoxDetails
Witness = Point | SmtWitness | FuzzWitness | SimWitness | MutationWitness | BlackBoxWitness

#: The details and witness class of each kind of obligation.
DETAILS: dict[str, type] = {
    "symbolic": SymbolicDetails,
    "smt": SmtDetails,
    "fuzz": FuzzDetails,
    "sim": SimDetails,
    "campaign": CampaignDetails,
    "mutation": MutationDetails,
    "blackbox": BlackBoxDetails,
}
WITNESSES: dict[str, type] = {
    "symbolic": Point,
    "smt": SmtWitness,
    "fuzz": FuzzWitness,
    "sim": SimWitness,
    "campaign": FuzzWitness,
    "mutation": MutationWitness,
    "blackbox": BlackBoxWitness,
}
