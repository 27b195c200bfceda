"""Sonar models: what each of the eight transducers reads in a world, selectable by name.

What each model is, and what every model shares, is data (``MODEL_DESCRIPTIONS``), so the report's
assumption ledger prints the simulator's own words without parsing documentation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from functools import lru_cache
from typing import Any

import numpy as np

from nav_impl.geometry import body_to_world, sonar_points_body
from nav_impl.sim.kinematics import Pose
from nav_impl.sim.world import Array, World
from spec.errors import InputError
from spec.params import Params
from spec.ranges import check_fields

#: Model name -> what it is (reST ``code`` marks kept); the ``*`` entry is what every model shares.
MODEL_DESCRIPTIONS: dict[str, str] = {
    "ray": "the paper's idealisation, one ray per sensor along its axis (Table 1 pose, Eq. 6).",
    "cone": (
        "the whole beam of ``aperture_rad`` (25 degrees; P3-DX sonars have roughly 15-30) about the axis; the nearest"
        " echo anywhere in it is the reading, since a real transducer reports the first echo in its beam, not the"
        " direction it came from. The nearest point in the beam is computed exactly (``World.sector_cast``), the"
        " limit of infinitely many rays: a version sampling a few rays across the beam let thin poles slip between"
        " its samples, which no real beam does."
    ),
    "specular": (
        "one ray, but a surface met more than ``critical_angle_rad`` away from its normal reflects the sound away"
        " and returns no echo (the reading is range_max), as smooth walls do."
    ),
    "*": (
        "Every model composes with range noise (Gaussian, ``noise_std_m``), dropouts (``dropout_prob``: no echo,"
        " range_max), garbled readings (``invalid_prob``: NaN, which the supervisor's guard turns into Pause) and a"
        " minimum range (``min_range_m``: an echo that returns while the transducer is still ringing is lost, so the"
        " reading is range_max). Readings are clipped to [0, range_max]. Random draws come from the episode's"
        " generator in a fixed order, so a seed fixes every reading. Obstacles are assumed taller than the sonar"
        " ring (0.215 m)."
    ),
}

_LIMITS: dict[str, tuple[float, float]] = {
    "aperture_rad": (0.0, 3.0),
    "critical_angle_rad": (1e-6, math.pi / 2),
    "noise_std_m": (0.0, 1.0),
    "dropout_prob": (0.0, 1.0),
    "invalid_prob": (0.0, 1.0),
    "min_range_m": (0.0, 5.0),
}


@dataclass(frozen=True)
class SonarModel:
    """A named sonar model and its composable imperfections (see the module docstring)."""

    name: str = "ray"
    aperture_rad: float = 0.0  # full beam width; 0: a single ray along the axis
    critical_angle_rad: float = math.pi / 2  # pi/2: every incidence echoes
    noise_std_m: float = 0.0
    dropout_prob: float = 0.0
    invalid_prob: float = 0.0
    min_range_m: float = 0.0

    def __post_init__(self) -> None:
        if self.name not in SONAR_MODELS:
            raise InputError(f"sonar.model={self.name!r}: expected one of {', '.join(SONAR_MODELS)}")
        check_fields(self, _LIMITS, InputError, prefix="sonar.")

    @property
    def random(self) -> bool:
        """Whether readings draw from the random generator."""
        return self.noise_std_m > 0.0 or self.dropout_prob > 0.0 or self.invalid_prob > 0.0

    def to_dict(self) -> dict[str, Any]:
        """Plain data for scenario files (``model`` names the preset)."""
        out: dict[str, Any] = {"model": self.name}
        out.update({f.name: getattr(self, f.name) for f in fields(self) if f.name != "name"})
        return out


#: The names a model can have (each is also a preset with these defaults).
SONAR_MODELS = ("ray", "cone", "specular")
#: Named presets of the models above added by plugins (navproof.plugins), e.g. a wider cone.
PLUGIN_PRESETS: dict[str, SonarModel] = {}


def sonar_model(name: str, **overrides: Any) -> SonarModel:
    """The preset of that name with optional field overrides (noise, dropouts, ...)."""
    if name not in SONAR_MODELS and name not in PLUGIN_PRESETS:
        raise InputError(f"sensor={name!r}: expected one of {', '.join([*SONAR_MODELS, *PLUGIN_PRESETS])}")
    preset = (
        PLUGIN_PRESETS.get(name)
        or {
            "ray": SonarModel("ray"),
            "cone": SonarModel("cone", aperture_rad=math.radians(25.0)),
            "specular": SonarModel("specular", critical_angle_rad=math.radians(30.0)),
        }[name]
    )
    unknown = set(overrides) - set(_LIMITS)
    if unknown:
        key = sorted(unknown)[0]
        raise InputError(f"sonar.{key}={overrides[key]!r}: unknown field (allowed: model, {', '.join(_LIMITS)})")
    return replace(preset, **overrides)


@lru_cache(maxsize=32)
def _mounts(params: Params) -> tuple[Array, Array, Array, Array]:
    """Every sensor's body-frame position x, y and axis cos, sin (Table 1 order), built once."""
    s = params.sensors.sonars
    a = np.array([p.delta_rad for p in s])
    return np.array([p.x_m for p in s]), np.array([p.y_m for p in s]), np.cos(a), np.sin(a)


def scan(world: World, pose: Pose, params: Params, model: SonarModel, rng: np.random.Generator | None) -> Array:
    """Raw readings d_i (Table 1 order) of every sonar at ``pose``; ``rng`` is required when
    the model draws random numbers."""
    bx, by, bc, bs = _mounts(params)
    X, Y, th = pose
    c, s = math.cos(th), math.sin(th)
    origins = np.stack([X + c * bx - s * by, Y + s * bx + c * by], axis=1)
    axes = np.stack([c * bc - s * bs, s * bc + c * bs], axis=1)  # Eq. 6: alpha_i = theta + delta_i
    if model.aperture_rad > 0.0:
        dist, cos_inc = world.sector_cast(origins, axes, model.aperture_rad / 2)
    else:
        hits = world.ray_cast(origins, axes)
        dist, cos_inc = hits.distance_m[:, None], hits.cos_incidence[:, None]
    rmax = params.range_max_m
    # An echo is lost when it glances off (specular), returns while the transducer still rings
    # (min range) or comes from beyond range; the nearest echo that is not lost is the reading.
    lost = (cos_inc < math.cos(model.critical_angle_rad)) | (dist < model.min_range_m) | (dist > rmax)
    dist[lost] = np.inf
    d = np.min(dist, axis=1)
    n = len(params.sensors)
    echo = np.isfinite(d)
    d[~echo] = rmax
    if model.random:
        assert rng is not None, "a random sonar model needs a generator"
        noise = rng.normal(0.0, 1.0, n) * model.noise_std_m
        d = np.clip(np.where(echo, d + noise, d), 0.0, rmax)
        d = np.where(rng.random(n) < model.dropout_prob, rmax, d)
        d = np.where(rng.random(n) < model.invalid_prob, np.nan, d)
    return d


def echo_points(poses: Array, readings: Array, params: Params) -> Array:
    """World points [K, N, 2] the robot would plot from readings [K, N] taken at poses [K, 3]
    (Eq. 3 then Eq. 7); NaN where a reading is range_max (no echo) or invalid."""
    xb, yb = sonar_points_body(readings, params)
    X, Y = body_to_world(poses, xb, yb)
    seen = np.isfinite(readings) & (readings < params.range_max_m)
    return np.stack([np.where(seen, X, np.nan), np.where(seen, Y, np.nan)], axis=-1)
