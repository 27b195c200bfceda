"""How a run stopped, classified from the run's own record (states, commands, readings, poses),
the controller's decisions replayed on the recorded readings, and the paper's Options 1-3.

The option of a decision is the prose's: Option 1 when the corners are clear (min(D_1, D_6) >=
oP1) and the centre too (D^C >= oP2), Option 2 when the corners are clear and the centre is not,
Option 3 when a corner is blocked. With the D_s reduction (spec.dsred) the options and the zone
are those of the D_s the tree decided at.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from functools import cache

from nav_impl.compile import CompiledTree, compile_tree
from nav_impl.controller import Controller, Decision
from nav_impl.sim.episode import Episode
from spec.derived import rectangle_distances, zone_m
from spec.dsred import in_force, passage
from spec.params import Params
from spec.regions import regions
from spec.rules import Branch, Leaf, State
from spec.supervisor import quantities

REACHED = "reached"
#: A cycle counts as alternation when at least this share of its ticks switch between the pair.
_ALTERNATION_SHARE = 0.3


@cache
def _passage_test(params: Params) -> CompiledTree:
    """spec.dsred's passage condition compiled alone (Pause leaf: in a passage)."""
    return compile_tree(Branch(passage(quantities(regions(params))), Leaf(State.Pause), Leaf(State.Forward)), params)


def _in_force(controller: Controller, readings: Sequence[float]) -> Params:
    """The parameters the tree decided at: with the D_s reduction (spec.dsred), the open D_s
    outside a passage."""
    p = controller.params
    if not in_force(p) or _passage_test(p).state(readings) is State.Pause:
        return p
    return p.replace(security_distance_m=p.open_security_distance_m)


def _option(controller: Controller, d: Decision, readings: Sequence[float]) -> int:
    params = _in_force(controller, readings)
    reg = regions(params)
    rect = rectangle_distances(params)
    corners = min(d.D[reg.corner_pair[0]], d.D[reg.corner_pair[1]])
    if corners < rect.op1_m:
        return 3
    return 1 if d.DC >= rect.op2_m else 2


def _window(episode: Episode, controller: Controller) -> int:
    """Ticks of the last no-progress window (the span the deadlock rule looked at)."""
    return max(1, min(episode.ticks, int(round(30.0 / controller.params.period_s))))


def _replay(episode: Episode, controller: Controller, goal: tuple[float, float], k: int) -> tuple[Decision, list[float]]:
    readings = episode.readings[k].tolist()
    return controller.decide_pose(readings, tuple(episode.poses[k]), goal), readings


def stop_class(episode: Episode, controller: Controller, goal: tuple[float, float]) -> str:
    """One line naming how ``episode`` ended (``reached`` for a success)."""
    if episode.outcome == REACHED:
        return REACHED
    states = episode.states
    if episode.outcome == "collision":
        return f"collision in {states[-1] if states else 'Pause'}"
    if not states:
        return episode.outcome
    last = states[-1]
    if last in ("Pause", "NoRule") and episode.reason.startswith("stall"):
        start = len(states) - 1
        while start > 0 and states[start - 1] == last:
            start -= 1
        d, readings = _replay(episode, controller, goal, start)
        if last == "NoRule":
            return f"no rule (Option {_option(controller, d, readings)})"
        before = states[start - 1] if start > 0 else "start"
        zone = zone_m(_in_force(controller, readings))
        inside = [i for i, v in enumerate(d.D) if v < zone]
        reg = regions(controller.params)
        checked = {*reg.corner_pair, *reg.centre}
        unchecked = [i for i in inside if i not in checked]
        if before == "Forward" and inside and len(unchecked) == len(inside):
            return "Forward skim, then absorbing Pause (sonar " + ", ".join(str(i) for i in unchecked) + " unchecked by Forward)"
        if inside:
            # Which sonar saw the echo inside the zone: a side sonar (0 or 7 of Table 1) crossing it
            # while the robot turns past an obstacle is the common stop of the Section 4 worlds.
            return f"absorbing Pause (entered from {before}; sonar " + ", ".join(str(i) for i in inside) + " inside the zone)"
        return f"absorbing Pause (entered from {before})"
    n = _window(episode, controller)
    tail = states[-n:]
    pairs = Counter(frozenset((a, b)) for a, b in zip(tail, tail[1:]) if a != b)
    turn, fb = frozenset(("TurnLeft", "TurnRight")), frozenset(("Forward", "Backward"))
    switches = max(1, len(tail) - 1)
    if pairs[turn] / switches >= _ALTERNATION_SHARE:
        options = Counter(_option(controller, *_replay(episode, controller, goal, len(states) - n + i)) for i in range(n))
        return f"TurnLeft/TurnRight flip-flop (Option {options.most_common(1)[0][0]})"
    if pairs[fb] / switches >= _ALTERNATION_SHARE:
        return "Forward/Backward alternation"
    common = "/".join(s for s, _ in Counter(tail).most_common(2))
    return f"{episode.outcome}: {'no progress' if 'progress' in episode.reason else episode.reason} ({common})"
