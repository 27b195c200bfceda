"""The controller's double-precision Eq. 5 for one sensor as a function of its raw reading.

For k_i, c_i >= 0 every IEEE operation of sqrt((d*d + k) + (2d)*c) and of the clip is monotone in
d >= 0 (rounding to nearest is monotone), so the image of an interval of readings lies between
the images of its ends. The double semantics uses that to replace 8 bit-blasted square roots by
interval bounds on D_i, and inverts the function by bisection to turn a model's D_i back into a
raw reading, or to find the gap between two consecutive images that the model fell into.

It is Eq. 5 as written (``spec.pipeline.eq5_distance``, what the encoding's exact D_i is), compiled by
the controller's compiler and nothing downstream of it: not any variant's pipeline, so a substituted
pipeline (a mutant) does not move the image, and mutation analysis does not see every part of a
pipeline read where only Eq. 5 is.
"""

from __future__ import annotations

import math
import struct
from functools import lru_cache

import numpy as np

from nav_impl.compile import CompiledPipeline, compile_pipeline
from spec.derived import eq5_constants, eq5_readings
from spec.params import Params
from spec.pipeline import Command, Pipeline, eq5_distance
from spec.rules import Const, Dist, Invalid, Leaf, State

MAX_DOUBLE = 1.7976931348623157e308


@lru_cache(maxsize=16)
def _eq5(params: Params) -> CompiledPipeline:
    """Eq. 5 as written with its clip, compiled alone: a pipeline whose only content is its distances
    (a Pause leaf commanding (0, 0)), so nothing but Eq. 5 is evaluated."""
    n = len(params.sensors)
    stop = tuple(Command(s, Const(0.0), Const(0.0)) for s in State)
    only = Pipeline(
        distances=tuple(eq5_distance(params, i) for i in range(n)),
        tree=Leaf(State.Pause),
        invalid=tuple(Invalid(i) for i in range(n)),
        reported=tuple(Dist(i) for i in range(n)),
        commands=stop,
    )
    return compile_pipeline(only, params)


def distance(params: Params, i: int, d: float) -> float:
    """D_i for raw reading ``d``, computed by the controller's compiled Eq. 5 and clip (its numpy
    evaluator; the differential tests hold the scalar form to it bit for bit)."""
    x = np.zeros((1, len(params.sensors)))
    x[0, i] = d
    return float(_eq5(params).distance(x, i)[0])


def monotone(params: Params, i: int) -> bool:
    """Whether sensor i's float Eq. 5 is non-decreasing in d >= 0 (k_i >= 0 and c_i >= 0)."""
    k, c = eq5_constants(params)
    return k[i] >= 0.0 and c[i] >= 0.0


def _bits(x: float) -> int:
    return struct.unpack("<q", struct.pack("<d", x))[0]


def _float(b: int) -> float:
    return struct.unpack("<d", struct.pack("<q", b))[0]


def invert(params: Params, i: int, target: float, lo: float, hi: float) -> float | tuple[float, float]:
    """A reading d in [lo, hi] (both >= +0.0) with distance(d) == target, else the open gap
    (a, b) of image values around ``target`` that no reading in [lo, hi] produces."""
    assert monotone(params, i) and 0.0 <= lo <= hi, (i, lo, hi)
    a, b = _bits(abs(lo)), _bits(hi)  # non-negative doubles sort like their bit patterns
    if distance(params, i, _float(b)) < target:
        return (distance(params, i, _float(b)), math.inf)
    # Smallest reading whose image is >= target.
    while a < b:
        m = (a + b) // 2
        if distance(params, i, _float(m)) < target:
            a = m + 1
        else:
            b = m
    d = _float(a)
    img = distance(params, i, d)
    if img == target:
        return d
    below = distance(params, i, _float(a - 1)) if a > _bits(abs(lo)) else -math.inf
    return (below, img)


def invert_negative(params: Params, i: int, target: float, ulps: int = 64) -> float | None:
    """A finite negative reading whose distance is exactly ``target``, if one lies within ``ulps``
    of a real preimage of ``target`` (Eq. 5 is a parabola under the root: two of them)."""
    k, c = eq5_constants(params)
    if not (math.isfinite(target) and target > 0.0):
        return None
    for guess in eq5_readings(k[i], c[i], target) or ():
        if not guess < 0.0:
            continue
        x = guess
        for step in range(2 * ulps + 1):
            # Walk outward from the guess: guess, +1 ulp, -1 ulp, +2 ulps, ...
            x = _float(_bits(guess) + (step + 1) // 2 * (1 if step % 2 else -1))
            if x < 0.0 and math.isfinite(x) and distance(params, i, x) == target:
                return x
    return None
