"""The paper's run-time D_s reduction for a narrow passage, as a memoryless rule in the rule language.

The paper says only "For a narrow passage, the robot could move through the passageway by reducing
D_s to a small value" (line 252): no test for "a narrow passage", no value. navproof's rule, stated
as parameters of ``Params``:

- a reading is *in a passage* when a side region reads an echo nearer than the passage width w
  (D^L < w or D^R < w) and the centre reads farther than both sides (D^C > D^L, D^C > D^R): an
  obstacle beside the robot, the way ahead open. One side is enough because a doorway in a thin
  wall is two edges, and off its centre line the sonars see one edge at a time (with "both sides"
  the robot paused in 113 of 200 doorway legs, with "either side" it passed 30 of 30);
- in a passage the tree decides at D_s = ``security_distance_m`` (the reduced value, D_s_min);
  elsewhere the same tree decides at D_s = ``open_security_distance_m`` (the paper's 0.1 m): every
  R + D_s, oP1 and oP2 of the written tree renamed to the open value's;
- the reduction is in force when ``passage_width_m`` > 0 (0, the default, is the written tree).

It is memoryless: the D_s in force is a function of the current readings, so the reduction ends
("restore when the passage is left") on the first tick whose readings are not a passage, and no
controller state is needed. The catalogue is held at the reduced value because that is the D_s
the field ``security_distance_m`` names: every guarantee stated at R + D_s is stated at the least
security distance the controller ever uses.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from spec.errors import ParameterError
from spec.params import Params
from spec.rules import And, Branch, Cond, Expr, Fold, Or, Param, Rebuild, Tree, gt, lt

if TYPE_CHECKING:
    from spec.supervisor import Quantities

#: Each parameter the written tree compares with, and its open-value name (spec.derived.param_values).
OPEN_NAMES = {"security_distance_m": "open_security_distance_m", "op1_m": "op1_open_m", "op2_m": "op2_open_m"}


def in_force(params: Params) -> bool:
    """Whether ``params`` asks for the passage reduction (a positive passage width)."""
    if params.passage_width_m <= 0.0:
        return False
    if params.open_security_distance_m < params.security_distance_m:
        raise ParameterError(
            f"open_security_distance_m={params.open_security_distance_m!r}: must be at least "
            f"security_distance_m={params.security_distance_m!r} (the reduced D_s) when passage_width_m > 0"
        )
    return True


def passage(q: Quantities) -> Cond:
    """A narrow passage: a side nearer than w and the centre farther than both sides."""
    w = Param("passage_width_m")
    return And((Or((lt(q.DL, w), lt(q.DR, w))), gt(q.DC, q.DL), gt(q.DC, q.DR)))


class _AtOpenValue(Rebuild):
    """The tree with every D_s-derived parameter renamed to its open (unreduced) value."""

    def param(self, node: Param) -> Expr:
        return Param(OPEN_NAMES.get(node.name, node.name))


def reduced(tree: Tree, params: Params, q: Quantities) -> Tree:
    """``tree`` with the passage reduction of ``params``: the tree as written (at the reduced D_s)
    in a passage, the same tree at the open D_s elsewhere; ``tree`` itself when not in force."""
    if not in_force(params):
        return tree
    return Branch(passage(q), tree, Fold(_AtOpenValue()).tree(tree))


__all__ = ["OPEN_NAMES", "in_force", "passage", "reduced"]
