"""The batched evaluator's operators on columns: one small layer between its closures and numpy.

Every operation the batched form performs on data goes through the ``Ops`` object its batch
carries, so the very closures ``nav_impl.compile`` builds can run on numpy columns (``NUMPY``,
the only implementation here) or, in the translation validation, on a one-row symbolic batch
(``proofs.smt`` supplies an implementation with numpy's semantics over z3 terms), the way
CrossHair runs code on symbolic values. Arithmetic attributes are the numpy ufuncs themselves,
so the indirection costs one attribute lookup; nav_impl never imports z3.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Protocol, final

import numpy as np
from numpy.typing import ArrayLike, NDArray


class Ops(Protocol):
    """The operators of the batched form; a column is one value per row of the batch."""

    @property
    def add(self) -> Callable[..., Any]: ...
    @property
    def subtract(self) -> Callable[..., Any]: ...
    @property
    def multiply(self) -> Callable[..., Any]: ...
    @property
    def divide(self) -> Callable[..., Any]: ...
    @property
    def negative(self) -> Callable[..., Any]: ...
    @property
    def sqrt(self) -> Callable[..., Any]: ...
    @property
    def abs(self) -> Callable[..., Any]: ...
    @property
    def tan(self) -> Callable[..., Any]: ...
    @property
    def cos(self) -> Callable[..., Any]: ...
    @property
    def sin(self) -> Callable[..., Any]: ...
    @property
    def arctan2(self) -> Callable[..., Any]: ...
    @property
    def minimum(self) -> Callable[..., Any]: ...
    @property
    def where(self) -> Callable[..., Any]: ...
    @property
    def less(self) -> Callable[..., Any]: ...
    @property
    def less_equal(self) -> Callable[..., Any]: ...
    @property
    def greater(self) -> Callable[..., Any]: ...
    @property
    def greater_equal(self) -> Callable[..., Any]: ...

    def inputs(self, d: Any, rho: Any, xi: Any, n: int) -> tuple[Any, Any, Any]: ...
    def column(self, d: Any, i: int) -> Any: ...
    def full(self, d: Any, value: float) -> Any: ...
    def memory(self, d: Any, m: Any, i: int) -> Any: ...
    def all_of(self, cols: Sequence[Any]) -> Any: ...
    def any_of(self, cols: Sequence[Any]) -> Any: ...
    def invert(self, col: Any) -> Any: ...
    def both(self, a: Any, b: Any) -> Any: ...
    def any(self, mask: Any) -> bool: ...
    def every_row(self, d: Any) -> Any: ...
    def zeros(self, d: Any) -> Any: ...
    def index_column(self, d: Any, value: int) -> Any: ...
    def put(self, out: Any, mask: Any, value: Any) -> None: ...
    def put_rows(self, out: Any, mask: Any, values: Any) -> None: ...
    def assigned(self, out: Any) -> bool: ...
    def take(self, table: NDArray[Any], index: Any) -> Any: ...
    def equal(self, col: Any, value: int) -> Any: ...
    def stack(self, cols: Sequence[Any], rows: Any) -> Any: ...


@final
class NumpyOps:
    """numpy's operators on float64 columns [B] (call inside np.errstate(all="ignore"): NaN and
    inf are values here, and np.where evaluates both sides of every Select)."""

    add = np.add
    subtract = np.subtract
    multiply = np.multiply
    divide = np.divide
    negative = np.negative
    sqrt = np.sqrt
    abs = np.abs
    tan = np.tan
    cos = np.cos
    sin = np.sin
    arctan2 = np.arctan2
    minimum = np.minimum
    where = staticmethod(np.where)
    less = np.less
    less_equal = np.less_equal
    greater = np.greater
    greater_equal = np.greater_equal

    def inputs(
        self, d: ArrayLike, rho: ArrayLike, xi: ArrayLike, n: int
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Readings d[B, N] as floats, rho and xi broadcast to [B]."""
        d = np.asarray(d, dtype=float)
        assert d.ndim == 2 and d.shape[1] == n, d.shape
        rows = d.shape[:1]
        return d, np.broadcast_to(np.asarray(rho, dtype=float), rows), np.broadcast_to(np.asarray(xi, dtype=float), rows)

    def column(self, d: NDArray[np.float64], i: int) -> NDArray[np.float64]:
        """Reading i of every row."""
        return d[:, i]

    def full(self, d: NDArray[np.float64], value: float) -> NDArray[np.float64]:
        """A constant column."""
        return np.full(d.shape[0], value)

    def memory(self, d: NDArray[np.float64], m: ArrayLike, i: int) -> NDArray[np.float64]:
        """Memory slot i of every row (m is [M] for every row, or [B, M])."""
        return np.broadcast_to(np.atleast_2d(np.asarray(m, dtype=float))[:, i], d.shape[:1])

    def all_of(self, cols: Sequence[NDArray[np.bool_]]) -> NDArray[np.bool_]:
        """Row-wise and of conditions."""
        return np.logical_and.reduce(cols)

    def any_of(self, cols: Sequence[NDArray[np.bool_]]) -> NDArray[np.bool_]:
        """Row-wise or of conditions."""
        return np.logical_or.reduce(cols)

    def invert(self, col: NDArray[np.bool_]) -> NDArray[np.bool_]:
        """Row-wise not."""
        return ~col

    def both(self, a: NDArray[np.bool_], b: NDArray[np.bool_]) -> NDArray[np.bool_]:
        """Row-wise and of two masks."""
        return a & b

    def any(self, mask: NDArray[np.bool_]) -> bool:
        """Whether any row is selected (an empty mask skips a subtree)."""
        return bool(mask.any())

    def every_row(self, d: NDArray[np.float64]) -> NDArray[np.bool_]:
        """The mask that selects every row."""
        return np.ones(d.shape[0], dtype=bool)

    def zeros(self, d: NDArray[np.float64]) -> NDArray[np.float64]:
        """A float column of zeros to assign rows into."""
        return np.zeros(d.shape[0])

    def index_column(self, d: NDArray[np.float64], value: int) -> NDArray[np.int32]:
        """An int32 column filled with ``value``."""
        return np.full(d.shape[0], value, dtype=np.int32)

    def put(self, out: NDArray[Any], mask: NDArray[np.bool_], value: Any) -> None:
        """``out[mask] = value``."""
        out[mask] = value

    def put_rows(self, out: NDArray[Any], mask: NDArray[np.bool_], values: NDArray[Any]) -> None:
        """``out[mask] = values[mask]``."""
        out[mask] = values[mask]

    def assigned(self, out: NDArray[np.int32]) -> bool:
        """Whether every row got a leaf."""
        return bool((out >= 0).all())

    def take(self, table: NDArray[Any], index: NDArray[np.int32]) -> NDArray[Any]:
        """``table[index]``."""
        return table[index]

    def equal(self, col: NDArray[Any], value: int) -> NDArray[np.bool_]:
        """``col == value``."""
        return col == value

    def stack(self, cols: Sequence[NDArray[Any]], rows: NDArray[Any]) -> NDArray[Any]:
        """Columns side by side, each broadcast to ``rows``' shape: [B, len(cols)]."""
        return np.stack([np.broadcast_to(c, rows.shape) for c in cols], axis=1)


NUMPY = NumpyOps()

__all__ = ["NUMPY", "NumpyOps", "Ops"]
