"""A user's black-box controller ``decide(readings, goal, pose) -> (v, omega)``: loaded, probed, called.

A malformed controller (module or file not found, no such attribute, not callable, a signature
that does not take three positional arguments, an exception or a wrong return shape on the probe
input) is a one-line ``BlackBoxError`` (the CLI's exit 2). Once the probe passed, an exception or
a wrong return on some other input is the controller's own bug: ``ControllerFault`` carries the
input, and the checks report it as a ``refuted`` verdict, not as a crash of navproof.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from spec.errors import NavproofError
from spec.params import Params

#: The user's function: readings (metres, Table 1 order), goal (x, y), pose (x, y, theta) -> (v, omega).
DecideFn = Callable[[tuple[float, ...], tuple[float, float], tuple[float, float, float]], Any]


class BlackBoxError(NavproofError, ValueError):
    """The black-box controller cannot be loaded or does not have the ``decide`` interface."""


@dataclass(frozen=True)
class Call:
    """One input of the function: readings, goal and pose, as the function receives them."""

    readings: tuple[float, ...]
    goal: tuple[float, float]
    pose: tuple[float, float, float]

    def line(self) -> str:
        """The input in one line (repr keeps every float exact)."""
        return f"readings={list(self.readings)!r} goal={list(self.goal)!r} pose={list(self.pose)!r}"


class ControllerFault(Exception):
    """The function raised or returned something other than two floats on ``call``: a finding."""

    def __init__(self, call: Call, problem: str) -> None:
        super().__init__(f"{problem} on {call.line()}")
        self.call = call
        self.problem = problem


@dataclass(frozen=True)
class BlackBox:
    """A user's function with the name it was loaded by and the robot it drives."""

    name: str
    function: DecideFn
    params: Params

    def command(self, call: Call) -> tuple[float, float]:
        """(v, omega) of the function on ``call``; ``ControllerFault`` if it raises or returns
        anything but two real numbers (NaN and inf are numbers: the properties judge them)."""
        try:
            out = self.function(call.readings, call.goal, call.pose)
        except Exception as exc:  # any exception of the user's code is a finding about it
            raise ControllerFault(call, f"raised {type(exc).__name__}: {exc}") from exc
        return _pair(out, call)

    def __call__(self, readings: Sequence[float], goal: Sequence[float], pose: Sequence[float]) -> tuple[float, float]:
        """``command`` on plain sequences."""
        return self.command(as_call(readings, goal, pose))


def as_call(readings: Sequence[float], goal: Sequence[float], pose: Sequence[float]) -> Call:
    """The function's input with every value a Python float (tuples: the function cannot mutate them)."""
    g, p = tuple(float(x) for x in goal), tuple(float(x) for x in pose)
    assert len(g) == 2 and len(p) == 3, (g, p)
    return Call(tuple(float(x) for x in readings), (g[0], g[1]), (p[0], p[1], p[2]))


def _pair(out: object, call: Call) -> tuple[float, float]:
    if not isinstance(out, tuple | list) or len(out) != 2:
        raise ControllerFault(call, f"returned {out!r}, not a pair (v, omega)")
    v, w = out
    if not all(isinstance(x, int | float) and not isinstance(x, bool) for x in (v, w)):
        raise ControllerFault(call, f"returned {out!r}: v and omega must be int or float")
    return float(v), float(w)


def probe(params: Params) -> Call:
    """A nominal input: nothing in view, goal 2 m ahead of a robot at the origin."""
    return as_call([params.range_max_m] * len(params.sensors), (2.0, 0.0), (0.0, 0.0, 0.0))


def _module(spec: str, where: str) -> Any:
    """The module ``where`` names: a ``.py`` file path or an importable dotted name."""
    if where.endswith(".py"):
        path = Path(where)
        if not path.is_file():
            raise BlackBoxError(f"controller={spec!r}: no file {where!r}")
        name = f"navproof_blackbox_{path.stem}"
        loader_spec = importlib.util.spec_from_file_location(name, path)
        assert loader_spec is not None and loader_spec.loader is not None, where
        module = importlib.util.module_from_spec(loader_spec)
        sys.modules[name] = module  # inspect.getsource (the symbolic mode) finds the file through it
        try:
            loader_spec.loader.exec_module(module)
        except Exception as exc:
            raise BlackBoxError(f"controller={spec!r}: importing {where!r} raised {type(exc).__name__}: {exc}") from None
        return module
    try:
        return importlib.import_module(where)
    except ModuleNotFoundError as exc:
        raise BlackBoxError(f"controller={spec!r}: module {exc.name!r} not found") from None
    except Exception as exc:
        raise BlackBoxError(f"controller={spec!r}: importing {where!r} raised {type(exc).__name__}: {exc}") from None


def load_function(spec: str) -> DecideFn:
    """The function ``spec`` names: ``package.module:function`` or ``path/file.py:function``
    (``:decide`` when the function part is left out)."""
    where, _, attr = spec.rpartition(":") if ":" in spec else (spec, "", "decide")
    if not where or not attr:
        raise BlackBoxError(f"controller={spec!r}: expected MODULE:FUNCTION or FILE.py:FUNCTION")
    module = _module(spec, where)
    fn = getattr(module, attr, None)
    if fn is None:
        raise BlackBoxError(f"controller={spec!r}: {where!r} has no attribute {attr!r}")
    if not callable(fn):
        raise BlackBoxError(f"controller={spec!r}: {attr!r} is a {type(fn).__name__}, not callable")
    return fn


def black_box(function: object, params: Params, name: str = "") -> BlackBox:
    """Check ``function``'s interface (three positional arguments, two numbers back on the probe
    input) and wrap it; every failure here is a one-line ``BlackBoxError``."""
    label = name or getattr(function, "__qualname__", repr(function))
    if not callable(function):
        raise BlackBoxError(f"controller={label!r}: a {type(function).__name__} is not callable")
    try:
        inspect.signature(function).bind(None, None, None)
    except TypeError as exc:
        raise BlackBoxError(f"controller={label!r}: cannot be called as decide(readings, goal, pose): {exc}") from None
    except ValueError:
        pass  # a builtin without a signature: the probe call decides
    box = BlackBox(label, function, params)
    try:
        box.command(probe(params))  # NaN or inf back is the properties' to judge, not the interface's
    except ControllerFault as fault:
        raise BlackBoxError(f"controller={label!r}: {fault.problem} on the probe input {fault.call.line()}") from None
    return box


__all__ = ["BlackBox", "BlackBoxError", "Call", "ControllerFault", "DecideFn", "as_call", "black_box", "load_function", "probe"]
