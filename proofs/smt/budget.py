"""z3 budgets in z3's own resource units, so a verdict decided by a budget does not depend on load.

An obligation's budget is given in seconds (the CLI's ``--timeout``, a catalogue budget). A wall
clock would make the same query ``proved`` on an idle machine and ``unknown`` on a loaded one;
z3's resource counter (``rlimit``) counts the solver's work, the same on every run of the same z3.
``UNITS_PER_S`` converts seconds into units: it was measured on this project's queries (the
``prove --variant corrected`` run: a median of 1.6 million units per CPU second, 10th-90th
percentile 1.2-2.1 million) and set near the high end, so almost every query gets at least its
budget in CPU time on the machine it was measured on. A wall backstop, ``WALL_FACTOR`` times the
budget, still ends a check on a machine many times slower than that; an answer cut by the
backstop says so, since it is the one verdict that depends on the machine.

A ``Budget`` is a meter: each check draws the units it used, and a ``part`` of a budget (a capped
share for one check or one stage) draws on its parent as well.
"""

from __future__ import annotations

import time

import z3

#: z3 resource units that stand for one second of a budget.
UNITS_PER_S = 2_000_000
#: Wall time a budget may take, as a multiple of its seconds, before its checks are cut off.
WALL_FACTOR = 10.0

#: What z3's ``reason_unknown`` says when a limit (resource or time) stopped it.
_LIMIT_REASONS = ("canceled", "timeout", "max. resource limit exceeded", "resource limits reached")
#: How near the wall deadline a check must end for the backstop to count as what stopped it.
_WALL_SLACK_S = 0.05


def units(seconds: float) -> int:
    """The resource units of a budget of ``seconds``."""
    return max(1, int(seconds * UNITS_PER_S))


def _count(s: z3.Solver | z3.Optimize) -> int:
    """The context's resource count so far (z3 keeps one counter for every solver of a context)."""
    st = s.statistics()
    return int(st.get_key_value("rlimit count")) if "rlimit count" in st.keys() else 0


class Budget:
    """What is left of a z3 budget: resource units, and a wall backstop."""

    def __init__(self, seconds: float, parent: Budget | None = None) -> None:
        self.seconds = seconds
        self.left = units(seconds)
        self.wall_deadline = time.monotonic() + WALL_FACTOR * seconds
        self.parent = parent
        self.backstop_hit = False
        if parent is not None:
            # A part caps the units only: its wall backstop is its parent's, so a loaded machine
            # that slows every check alike does not cut a short part before the whole is spent.
            self.left = min(self.left, parent.left)
            self.wall_deadline = parent.wall_deadline

    def part(self, seconds: float) -> Budget:
        """A share of at most ``seconds`` of this budget's units: what it uses is drawn from this one too."""
        return Budget(seconds, parent=self)

    @property
    def spent(self) -> bool:
        """Whether nothing is left: no units, or the wall backstop passed."""
        if self.left <= 0:
            return True
        if time.monotonic() >= self.wall_deadline:
            self._backstop()
            return True
        return False

    def _backstop(self) -> None:
        b: Budget | None = self
        while b is not None:
            b.backstop_hit = True
            b = b.parent

    def _draw(self, used: int) -> None:
        b: Budget | None = self
        while b is not None:
            b.left -= used
            b = b.parent

    def check(self, s: z3.Solver | z3.Optimize, *assumptions: z3.BoolRef) -> z3.CheckSatResult | None:
        """``s.check()`` within what is left, drawing the units it used; None when nothing is left."""
        if self.spent:
            return None
        given = self.left
        s.set("rlimit", given)
        s.set("timeout", max(1, int((self.wall_deadline - time.monotonic()) * 1000)))
        before = _count(s)
        r = s.check(*assumptions)
        used = max(0, _count(s) - before)
        self._draw(used)
        # z3 says "canceled" for either limit: the units tell which one stopped it.
        if r == z3.unknown and used < given and time.monotonic() >= self.wall_deadline - _WALL_SLACK_S:
            self._backstop()
        return r

    def why(self, s: z3.Solver | z3.Optimize | None = None) -> str:
        """Why a check gave no answer, in words: the budget, the wall backstop, or z3's own reason."""
        if self.backstop_hit:
            top = self
            while top.parent is not None:
                top = top.parent
            return f"wall backstop reached ({WALL_FACTOR:g} x the {top.seconds:g} s budget: a machine far slower than expected)"
        if s is None or s.reason_unknown() in _LIMIT_REASONS or self.left <= 0:
            outer: Budget = self  # the widest budget that ran out is the one to name
            b = self.parent
            while b is not None:
                if b.left <= 0:
                    outer = b
                b = b.parent
            return f"z3 budget spent ({units(outer.seconds):,} resource units, {outer.seconds:g} s)"
        return f"z3: {s.reason_unknown()}"
