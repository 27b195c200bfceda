"""Witnesses as concrete controller inputs, replayed through the scalar and the numpy forms.

A z3 model is only evidence once it is a vector of raw readings (plus rho, and the parameters
when they were free) on which the executable controller, compiled from the same tree, shows the
claimed behaviour in both of its forms. Everything here is plain floats; nothing imports z3.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from nav_impl.compile import CompiledTree, compile_tree
from proofs.records import Coordinate, Inputs, Point
from spec.params import Params
from spec.rules import Branch, Cond, Leaf, Memory, State, Tree, memory_nodes


@dataclass(frozen=True)
class Witness:
    """One controller input: raw readings (Table 1 order), goal distance and the parameters."""

    ranges: tuple[float, ...]
    rho: float
    params: Params
    free_params: tuple[str, ...] = ()  # parameter fields a parametric encoding chose
    memory: tuple[float, ...] = ()  # what a stateful controller remembered (empty: its initial memory)

    def inputs(self) -> Inputs:
        """The witness as the results record: readings, goal distance, chosen parameters."""
        chosen = tuple(Coordinate(k, float(getattr(self.params, k))) for k in self.free_params)
        return Inputs(self.ranges, self.rho, Point(chosen), self.memory)

    def mirrored(self, slots: Sequence[Memory] = ()) -> Witness:
        """The same world seen in a mirror: reading i becomes the reading of i's mirror sensor, and
        what each of ``slots`` (the tree's memory, by slot) remembered becomes its mirror image."""
        ranges = tuple(self.ranges[j] for j in self.params.sensors.mirror_map())
        remembered = self.memory or tuple(n.initial for n in slots)
        memory = tuple(n.image(v) for n, v in zip(slots, remembered)) if slots else self.memory
        return Witness(ranges, self.rho, self.params, self.free_params, memory)


@lru_cache(maxsize=512)
def _compiled(tree: Tree, params: Params) -> CompiledTree:
    return compile_tree(tree, params)


@dataclass(frozen=True)
class Replay:
    """What both forms of the compiled controller do on one witness."""

    scalar_leaf: str
    batch_leaf: str
    scalar_state: State
    batch_state: State

    @property
    def agree(self) -> bool:
        """Whether the scalar and numpy forms took the same leaf."""
        return self.scalar_leaf == self.batch_leaf

    def both(self, test: Callable[[State], bool]) -> bool:
        """Whether ``test`` holds for the state of each form."""
        return test(self.scalar_state) and test(self.batch_state)


def replay(tree: Tree, w: Witness) -> Replay:
    """Run ``tree`` compiled at the witness's parameters on it, scalar and batched."""
    c = _compiled(tree, w.params)
    # A memoryless tree (a premise compiled alone, say) takes no memory, whatever the witness remembered.
    mem = w.memory if w.memory and memory_nodes(tree) else ()
    s = c.scalar(list(w.ranges), w.rho, mem) if mem else c.scalar(list(w.ranges), w.rho)
    memory = np.array([mem]) if mem else None
    with np.errstate(over="ignore"):  # a witness may read 1e308 (the double domain): d*d overflows to inf
        b = int(c.batch(np.array([w.ranges], dtype=float), np.array([w.rho]), memory)[0])
    return Replay(c.leaf_paths[s], c.leaf_paths[b], c.leaf_states[s], c.leaf_states[b])


def holds(cond: Cond, w: Witness) -> bool:
    """Whether a rule-language condition holds on the witness in both executable forms.

    The condition is compiled by the controller's own compiler (as the test of a two-leaf tree),
    so a premise is evaluated with exactly the float operations the supervisor uses.
    """
    r = replay(Branch(cond, Leaf(State.Forward), Leaf(State.Pause)), w)
    return r.both(lambda s: s is State.Forward)
