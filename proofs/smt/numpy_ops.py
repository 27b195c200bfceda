"""numpy's semantics of ``nav_impl.ops`` over z3 doubles: a one-row symbolic batch.

The batched form's closures run unchanged on this implementation (CrossHair's idea of a thin
concrete-or-symbolic operator layer): a column is one z3 term, a mask one z3 Bool, an index
column a cell holding a z3 Int. Each operator is numpy's on float64 as measured on this
platform: IEEE round-to-nearest arithmetic, ``divide`` giving +-inf or NaN on a zero divisor,
``sqrt`` NaN below zero (and -0.0 at -0.0), comparisons false on NaN, ``minimum(a, b)`` NaN when
either is NaN and otherwise ``a if a < b else b`` (so ``minimum(0.0, -0.0)`` is -0.0), ``where``
selecting per row. tan, cos, sin and arctan2 are the model's uninterpreted functions. ``any``
answers True, so every subtree is explored; its assignments are masked, so an empty mask
assigns nothing, exactly as skipping it would. The operations that raise (the leaf assertion)
add their condition to ``raises``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, final

import z3
from numpy.typing import NDArray

from proofs.smt.doubles import F64, RNE, fp
from proofs.smt.interpret import libm


def _double(x: Any) -> z3.FPRef:
    return x if isinstance(x, z3.FPRef) else fp(float(x))


@final
class Z3NumpyOps:
    """nav_impl.ops.Ops over z3 terms for one row; ``raises`` is when the batch code raises."""

    def __init__(self) -> None:
        self.raises: list[z3.BoolRef] = []

    # ---- arithmetic (numpy ufuncs on float64) -------------------------------------------------------

    def add(self, a: Any, b: Any) -> z3.FPRef:
        return z3.fpAdd(RNE, _double(a), _double(b))

    def subtract(self, a: Any, b: Any) -> z3.FPRef:
        return z3.fpSub(RNE, _double(a), _double(b))

    def multiply(self, a: Any, b: Any) -> z3.FPRef:
        return z3.fpMul(RNE, _double(a), _double(b))

    def divide(self, a: Any, b: Any) -> z3.FPRef:
        return z3.fpDiv(RNE, _double(a), _double(b))

    def negative(self, a: Any) -> z3.FPRef:
        return z3.fpNeg(_double(a))

    def sqrt(self, a: Any) -> z3.FPRef:
        return z3.fpSqrt(RNE, _double(a))

    def abs(self, a: Any) -> z3.FPRef:
        return z3.fpAbs(_double(a))

    def tan(self, a: Any) -> z3.FPRef:
        return libm("tan", 1)(_double(a))

    def cos(self, a: Any) -> z3.FPRef:
        return libm("cos", 1)(_double(a))

    def sin(self, a: Any) -> z3.FPRef:
        return libm("sin", 1)(_double(a))

    def arctan2(self, y: Any, x: Any) -> z3.FPRef:
        return libm("atan2", 2)(_double(y), _double(x))

    def minimum(self, a: Any, b: Any) -> z3.FPRef:
        a, b = _double(a), _double(b)
        return z3.If(z3.Or(z3.fpIsNaN(a), z3.fpIsNaN(b)), z3.fpNaN(F64), z3.If(z3.fpLT(a, b), a, b))

    def where(self, c: z3.BoolRef, a: Any, b: Any) -> z3.FPRef:
        return z3.If(c, _double(a), _double(b))

    def less(self, a: Any, b: Any) -> z3.BoolRef:
        return z3.fpLT(_double(a), _double(b))

    def less_equal(self, a: Any, b: Any) -> z3.BoolRef:
        return z3.fpLEQ(_double(a), _double(b))

    def greater(self, a: Any, b: Any) -> z3.BoolRef:
        return z3.fpGT(_double(a), _double(b))

    def greater_equal(self, a: Any, b: Any) -> z3.BoolRef:
        return z3.fpGEQ(_double(a), _double(b))

    # ---- batch structure ------------------------------------------------------------------------------

    def inputs(self, d: Any, rho: Any, xi: Any, n: int) -> tuple[Any, Any, Any]:
        assert len(d) == n, (len(d), n)
        return tuple(d), rho, xi

    def column(self, d: Sequence[z3.FPRef], i: int) -> z3.FPRef:
        return d[i]

    def memory(self, d: Any, m: Sequence[z3.FPRef], i: int) -> z3.FPRef:
        return m[i]

    def full(self, d: Any, value: float) -> z3.FPRef:
        return fp(float(value)) if not math.isnan(value) else z3.fpNaN(F64)

    def all_of(self, cols: Sequence[z3.BoolRef]) -> z3.BoolRef:
        return z3.And(list(cols))

    def any_of(self, cols: Sequence[z3.BoolRef]) -> z3.BoolRef:
        return z3.Or(list(cols))

    def invert(self, col: z3.BoolRef) -> z3.BoolRef:
        return z3.Not(col)

    def both(self, a: z3.BoolRef, b: z3.BoolRef) -> z3.BoolRef:
        return z3.And(a, b)

    def any(self, mask: z3.BoolRef) -> bool:
        return True

    def every_row(self, d: Any) -> z3.BoolRef:
        return z3.BoolVal(True)

    def zeros(self, d: Any) -> list[z3.FPRef]:
        return [fp(0.0)]

    def index_column(self, d: Any, value: int) -> list[z3.ArithRef]:
        return [z3.IntVal(value)]

    def put(self, out: list[Any], mask: z3.BoolRef, value: Any) -> None:
        out[0] = z3.If(mask, z3.IntVal(value) if isinstance(value, int) else value, out[0])

    def put_rows(self, out: list[Any], mask: z3.BoolRef, values: Any) -> None:
        out[0] = z3.If(mask, _double(values), out[0])

    def assigned(self, out: list[z3.ArithRef]) -> bool:
        self.raises.append(out[0] < 0)  # the AssertionError of a row without a leaf
        return True

    def take(self, table: NDArray[Any], index: list[z3.ArithRef]) -> list[z3.ArithRef]:
        return [map_ints(index[0], lambda i: int(table[i]) if 0 <= i < len(table) else -1)]

    def equal(self, col: list[z3.ArithRef], value: int) -> z3.BoolRef:
        return col[0] == value

    def stack(self, cols: Sequence[Any], rows: Any) -> tuple[Any, ...]:
        return tuple(cols)


def map_ints(term: z3.ExprRef, f: Any) -> z3.ArithRef:
    """``term`` (nested z3 Ifs over int constants) with every constant i replaced by f(i): a table
    lookup pushed through the branches (exact: the lookup of an If is the If of the lookups)."""
    if z3.is_int_value(term):
        return z3.IntVal(f(term.as_long()))
    if z3.is_app_of(term, z3.Z3_OP_ITE):
        c, a, b = term.children()
        return z3.If(c, map_ints(a, f), map_ints(b, f))
    raise AssertionError(f"term={term}: not an If over int constants")


__all__ = ["Z3NumpyOps", "map_ints"]
