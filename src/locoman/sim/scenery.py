"""Scenery that changes how the scene looks, not how it moves: the lighting and a distractor.

- `Lighting` scales every light of the scene by ``intensity`` (the ground's light from above,
  `Ground`, and MuJoCo's headlight, which shines along the rendering camera's axis) and makes
  the ground's light a directional one (a sun) from ``azimuth`` and ``elevation``.
- `DistractorBall` is a ball that only images: it collides with nothing (a foot or a hand goes
  through it) and the planner does not know it.

Both add themselves to a spec after the `Ground` (`locoman.sim.build.scene_objects` puts the
ground first) and their ``repr`` keys the model cache, like every `SceneObject`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from locoman.checks import positive_attributes
from locoman.errors import InvalidInput
from locoman.sim._spec import add
from locoman.sim.objects import RGBA, SceneObject

HEADLIGHT = (0.1, 0.4)
"""MuJoCo's default headlight (ambient, diffuse), scaled by `Lighting.intensity`."""


def toward_light(azimuth: float, elevation: float) -> np.ndarray:
    """(3,) unit world vector toward a light at ``azimuth`` (from +x, counterclockwise) and
    ``elevation`` (above the horizon) [deg]."""
    az, el = math.radians(azimuth), math.radians(elevation)
    return np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])


@dataclass(frozen=True)
class Lighting(SceneObject):
    """The scene's lights scaled by ``intensity`` (1: the default scene), the ground's light
    coming from ``azimuth`` and ``elevation`` [deg] (90: straight down, the default).

    Attributes:
        ground: name of the `Ground` whose light turns.
    """

    intensity: float = 1.0
    azimuth: float = 0.0
    elevation: float = 90.0
    name: str = "lighting"
    ground: str = "ground"

    def __post_init__(self) -> None:
        positive_attributes(self, intensity=self.intensity)
        if not 0.0 < self.elevation <= 90.0:
            raise InvalidInput(f"light elevation must be in (0, 90] deg, got {self.elevation}")

    def add_to(self, spec: mujoco.MjSpec) -> None:
        light = spec.light(f"{self.ground}_light")
        if light is None:
            raise InvalidInput(f"lighting needs the ground {self.ground!r} in the scene first")
        light.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
        light.dir = (-toward_light(self.azimuth, self.elevation)).tolist()
        light.diffuse = (np.asarray(light.diffuse) * self.intensity).tolist()
        ambient, diffuse = HEADLIGHT
        spec.visual.headlight.ambient = [ambient * self.intensity] * 3
        spec.visual.headlight.diffuse = [diffuse * self.intensity] * 3


@dataclass(frozen=True)
class DistractorBall(SceneObject):
    """A static ball [m] that only images (no contact, no mass), coloured ``rgba``."""

    position: tuple[float, float, float] = (2.0, 1.0, 0.06)
    radius: float = 0.06
    rgba: RGBA = (1.0, 0.3, 0.0, 1.0)
    name: str = "distractor"

    def __post_init__(self) -> None:
        positive_attributes(self, radius=self.radius)

    def add_to(self, spec: mujoco.MjSpec) -> None:
        add(
            spec.worldbody.add_geom,
            name=self.name,
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[self.radius, 0.0, 0.0],
            pos=list(self.position),
            rgba=list(self.rgba),
            contype=0,
            conaffinity=0,
            group=1,
        )
