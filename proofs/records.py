"""The typed details and witnesses a result carries, one pair per kind of obligation.

Each producer (symbolic checks, the z3 prover, the campaigns, the paper experiment) builds these
frozen objects where it decides; every renderer reads their fields. ``proofs.schema`` turns them
into JSON and back and derives the published JSON Schema from these very classes.
"""

from __future__ import annotations

import enum
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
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

    def line(self, digits: int = 6, sep: str = ",") -> str:
        """The input in one line."""
        out = f"ranges_m={value_line(self.ranges_m, digits, sep)} rho_m={value_line(self.rho_m, digits)}"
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
class SmtWitness:
    """A replayed input (with its behaviour and semantics), or the unreachable state, or dead paths."""

    inputs: Inputs | None = None
    behaviour: Behaviour | None = None
    semantics: str = ""
    unreachable_state: str = ""
    dead_paths: tuple[str, ...] = ()

    def line(self) -> str:
        """The witness in one line."""
        if self.inputs is not None:
            b = f" {self.behaviour.line()}" if self.behaviour is not None else ""
            return f"{self.inputs.line()}{b} semantics={self.semantics}"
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
class SmtDetails:
    """What the prover asked: questions, semantics, per-node coverage, and an unreplayed model."""

    questions: int = 0
    semantics: tuple[str, ...] = ()
    coverage: tuple[NodeCoverage, ...] = ()
    dead_paths: tuple[str, ...] = ()
    unreplayed: Inputs | None = None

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
        parts += [(k, v) for k, v in (("obstacle", self.obstacle), ("reason", self.reason)) if v]
        if self.feasible is not None:
            parts.append(("feasible", self.feasible))
        return " ".join(f"{k}={value_line(v)}" for k, v in parts)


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
    and failure class (for a collision the state at contact and the obstacle type, for a deadlock
    its rule and, for a stall, the state it stalled in). "" where a field does not apply."""

    id: str
    variant: str
    sonar: str
    failure: str  # collision, deadlock, timeout
    state: str = ""
    obstacle: str = ""
    deadlock: str = ""  # stall or no_progress

    def line(self) -> str:
        """The failure class in one line (without id and variant)."""
        parts = [("sonar", self.sonar), ("failure", self.failure), ("state", self.state)]
        parts += [("obstacle", self.obstacle), ("deadlock", self.deadlock)]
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
            return f"{self.verdict.value}: none of {n} requirements is refuted; {evidence}"
        if self.verdict is Overall.accepted_risks:
            return (
                f"{self.verdict.value}: {self.accepted} of {n} requirements are refuted and accepted "
                f"[{self.risk_line()}]; {evidence}" + ("; --strict: fails" if self.strict else "")
            )
        why = [f"{self.failing} of {n} requirements fail"] if self.failing else []
        why += [f"{self.stale} acceptance(s) are stale"] if self.stale else []
        if self.strict and self.accepted and not why:
            why.append(f"{self.accepted} accepted risk(s) under --strict [{self.risk_line()}]")
        return f"{self.verdict.value}: " + " and ".join(why)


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
    oracles that refuted the mutant where the original was not refuted; ``stale`` those whose
    refutation of the original went away (an acceptance gone stale: reported, never a kill);
    ``undecided`` those that timed out or failed on the mutant; ``oracles`` how many ran.
    """

    layer: str
    part: str
    operator: str
    path: str
    description: str
    equivalence: str
    equivalence_note: str = ""
    kills: tuple[OracleVerdict, ...] = ()
    stale: tuple[OracleVerdict, ...] = ()
    undecided: tuple[OracleVerdict, ...] = ()
    oracles: int = 0


@dataclass(frozen=True)
class Judged:
    """What results.json records beside the obligations: the overall verdict, each acceptance
    with its reason and status, and each finding with the acceptance it matched."""

    overall: OverallVerdict
    acceptances: tuple[AcceptanceRecord, ...]
    findings: tuple[FindingRecord, ...]


Details = SymbolicDetails | SmtDetails | FuzzDetails | SimDetails | MutationDetails
Witness = Point | SmtWitness | FuzzWitness | SimWitness | MutationWitness

#: The details and witness class of each kind of obligation.
DETAILS: dict[str, type] = {
    "symbolic": SymbolicDetails,
    "smt": SmtDetails,
    "fuzz": FuzzDetails,
    "sim": SimDetails,
    "mutation": MutationDetails,
}
WITNESSES: dict[str, type] = {
    "symbolic": Point,
    "smt": SmtWitness,
    "fuzz": FuzzWitness,
    "sim": SimWitness,
    "mutation": MutationWitness,
}
