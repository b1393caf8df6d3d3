"""Synthetic RGB images for testing perception in clutter that the MuJoCo scene does not have.

A tiny ray caster: spheres (Lambert + Phong shading) and textured planes (tiles drawn from a
cluttered palette of non-orange colours, including greyish browns that only the saturation mask
rejects), seen through a `CameraModel` from a world pose, anti-aliased by supersampling, with
Gaussian pixel noise. Exact geometry, so that measured errors come from the image pipeline only.
A bar (a door's handle) is a row of overlapping spheres (`bar`), in front of a plane for the
door's leaf (`handle_on_leaf`).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import ArrayLike

from locoman.perception.camera import CameraModel, Pose, pose_rt

Vec3 = tuple[float, float, float]

BALL_RGB: Vec3 = (1.0, 0.3, 0.0)
"""The orange of the scenarios' ball (`locoman.sim.Ball`; hue 18 degrees, OpenCV hue 9)."""

CLUTTER_PALETTE: tuple[Vec3, ...] = (
    (0.50, 0.50, 0.50),
    (0.30, 0.30, 0.32),
    (0.78, 0.78, 0.75),
    (0.20, 0.30, 0.70),
    (0.25, 0.55, 0.30),
    (0.20, 0.50, 0.55),
    (0.45, 0.30, 0.60),
    (0.60, 0.65, 0.20),
    (0.50, 0.42, 0.35),
    (0.80, 0.66, 0.56),
)
"""Background colours: greys, blues, greens, purple, olive, and low-saturation browns/skin."""

GREY_PALETTE: tuple[Vec3, ...] = (
    (0.50, 0.50, 0.50),
    (0.30, 0.30, 0.32),
    (0.78, 0.78, 0.75),
    (0.85, 0.85, 0.90),
    (0.50, 0.42, 0.35),
)
"""Background colours without hue for the green handle: greys and a low-saturation brown."""


@dataclass(frozen=True)
class Sphere:
    """A uniformly coloured sphere: centre in the world [m], radius [m], RGB in [0, 1]."""

    center: Vec3
    radius: float
    rgb: Vec3 = BALL_RGB


@dataclass(frozen=True)
class TexturedPlane:
    """An infinite plane through ``point`` with unit ``normal`` (world), tiled with squares of
    side ``tile`` [m] coloured from ``palette`` by a hash seeded with ``seed``."""

    point: Vec3
    normal: Vec3
    tile: float = 0.2
    seed: int = 0
    palette: tuple[Vec3, ...] = CLUTTER_PALETTE


@dataclass(frozen=True)
class SyntheticScene:
    """Spheres and planes under one directional light.

    Attributes:
        spheres: the objects, e.g. the target ball and distractors.
        planes: the textured background.
        light: direction towards the light, world frame (normalized when used).
        ambient: share of the light that does not depend on orientation, in [0, 1].
        sky_rgb: colour of rays that hit nothing (not lit).
        intensity: scale of all the light (1: the default; shades clip at white).
    """

    spheres: tuple[Sphere, ...] = ()
    planes: tuple[TexturedPlane, ...] = ()
    light: Vec3 = (-0.3, 0.2, 1.0)
    ambient: float = 0.35
    sky_rgb: Vec3 = (0.62, 0.70, 0.82)
    intensity: float = 1.0

    def render(
        self,
        camera: CameraModel,
        T_world_camera: Pose,
        *,
        rng: np.random.Generator | None = None,
        pixel_noise: float = 2.0,
        supersample: int = 4,
    ) -> np.ndarray:
        """RGB image (height, width, 3) uint8 seen by ``camera`` at ``T_world_camera``.

        Pixels along object silhouettes average ``supersample`` x ``supersample`` rays (the
        others take the ray through their centre); ``pixel_noise`` is the standard deviation of
        the Gaussian noise added to each channel [0-255 levels], drawn from ``rng`` (a fresh
        default generator when None).
        """
        centres = np.stack(np.meshgrid(np.arange(camera.width), np.arange(camera.height)), -1)
        _, origin = pose_rt(T_world_camera)
        rgb, ids = self._shade(origin, camera.backproject(centres.reshape(-1, 2), T_world_camera))
        rgb, ids = rgb.reshape(camera.height, camera.width, 3), ids.reshape(camera.shape[:2])
        if supersample > 1:
            # anti-alias object silhouettes: pixels next to a change of object get s x s rays
            edge = np.zeros(ids.shape, dtype=np.uint8)
            edge[:, 1:] |= ids[:, 1:] != ids[:, :-1]
            edge[1:, :] |= ids[1:, :] != ids[:-1, :]
            rows, cols = np.nonzero(cv2.dilate(edge, np.ones((3, 3), np.uint8)))
            if rows.size:  # none when the whole view is one object (the sky)
                offsets = (np.arange(supersample) + 0.5) / supersample - 0.5
                du, dv = (a.ravel() for a in np.meshgrid(offsets, offsets))
                samples = np.stack([cols[:, None] + du, rows[:, None] + dv], axis=-1).reshape(-1, 2)
                fine, _ = self._shade(origin, camera.backproject(samples, T_world_camera))
                rgb[rows, cols] = fine.reshape(rows.size, -1, 3).mean(axis=1)
        image = rgb * 255.0
        if pixel_noise > 0:
            gen = rng if rng is not None else np.random.default_rng()
            image = image + gen.normal(0.0, pixel_noise, image.shape)
        return np.clip(np.rint(image), 0, 255).astype(np.uint8)

    def _shade(self, origin: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """RGB in [0, 1] (N, 3) of rays from ``origin`` along unit directions ``d`` (N, 3), and
        the index of the object each ray hits (planes first, then spheres; -1 for the sky)."""
        n = d.shape[0]
        light = np.asarray(self.light, dtype=float)
        light = light / np.linalg.norm(light)
        depth = np.full(n, np.inf)
        rgb = np.tile(np.asarray(self.sky_rgb, dtype=float), (n, 1))
        ids = np.full(n, -1, dtype=np.int32)
        for k, plane in enumerate(self.planes):
            normal = np.asarray(plane.normal, dtype=float)
            normal = normal / np.linalg.norm(normal)
            denom = d @ normal
            with np.errstate(divide="ignore", invalid="ignore"):
                t = ((np.asarray(plane.point) - origin) @ normal) / denom
            hit = (t > 0) & (t < depth)
            p = origin + t[hit, None] * d[hit]
            facing = np.where(denom[hit, None] < 0, normal, -normal)
            shade = self.ambient + (1 - self.ambient) * np.clip(facing @ light, 0, 1)
            rgb[hit] = _tile_colours(plane, p) * (self.intensity * shade)[:, None]
            depth[hit] = t[hit]
            ids[hit] = k
        for k, sphere in enumerate(self.spheres, start=len(self.planes)):
            oc = origin - np.asarray(sphere.center, dtype=float)
            b = d @ oc
            disc = b * b - (oc @ oc - sphere.radius**2)
            with np.errstate(invalid="ignore"):
                t = -b - np.sqrt(disc)
            hit = (disc >= 0) & (t > 0) & (t < depth)
            normal = (oc + t[hit, None] * d[hit]) / sphere.radius
            lambert = np.clip(normal @ light, 0, 1)
            mirrored = d[hit] - 2 * np.einsum("ij,ij->i", d[hit], normal)[:, None] * normal
            specular = 0.25 * np.clip(mirrored @ light, 0, 1) ** 32
            shade = self.intensity * (self.ambient + (1 - self.ambient) * lambert)
            rgb[hit] = np.asarray(sphere.rgb) * shade[:, None] + self.intensity * specular[:, None]
            depth[hit] = t[hit]
            ids[hit] = k
        return np.clip(rgb, 0.0, 1.0), ids


def _tile_colours(plane: TexturedPlane, p: np.ndarray) -> np.ndarray:
    """Palette colour (N, 3) of the tiles holding plane points ``p`` (N, 3), with a faint
    per-tile brightness variation and a fine stripe pattern."""
    normal = np.asarray(plane.normal, dtype=float)
    normal = normal / np.linalg.norm(normal)
    helper = np.array([1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(normal, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(normal, e1)
    a, b = (p - np.asarray(plane.point)) @ e1, (p - np.asarray(plane.point)) @ e2
    i = np.floor(a / plane.tile).astype(np.int64)
    j = np.floor(b / plane.tile).astype(np.int64)
    key = (i * 73856093) ^ (j * 19349663) ^ (plane.seed * 83492791)
    palette = np.asarray(plane.palette, dtype=float)
    colour = palette[np.abs(key) % len(palette)]
    brightness = 0.85 + 0.15 * ((np.abs(key) // 7) % 5) / 4
    stripes = 0.93 + 0.07 * np.sin(2 * np.pi * 4 * a / plane.tile)
    return colour * (brightness * stripes)[:, None]


def _vec3(a: ArrayLike) -> Vec3:
    x, y, z = np.asarray(a, dtype=float).reshape(3)
    return (float(x), float(y), float(z))


def _distractors(anchor: np.ndarray, e1: np.ndarray, e2: np.ndarray) -> tuple[Sphere, ...]:
    """Green, blue and grey balls around ``anchor``, spread along the unit axes e1 and e2."""
    placements: tuple[tuple[float, float, Vec3], ...] = (
        (0.9, 0.4, (0.2, 0.6, 0.25)),
        (-1.0, -0.3, (0.15, 0.3, 0.8)),
        (0.5, -0.7, (0.6, 0.6, 0.6)),
    )
    return tuple(Sphere(_vec3(anchor + a * e1 + b * e2), 0.12, rgb) for a, b, rgb in placements)


def bar(start: ArrayLike, end: ArrayLike, radius: float, rgb: Vec3) -> tuple[Sphere, ...]:
    """A capsule of ``radius`` [m] along the segment ``start`` to ``end`` (world [m]), as
    spheres a third of the radius apart: its outline ripples by radius / 72 (0.2 mm for the
    handle's 15 mm)."""
    a, b = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    count = max(int(np.ceil(np.linalg.norm(b - a) / (radius / 3.0))), 1) + 1
    return tuple(Sphere(_vec3(a + k * (b - a)), radius, rgb) for k in np.linspace(0, 1, count))


def handle_on_leaf(
    start: ArrayLike, end: ArrayLike, radius: float, rgb: Vec3, *, normal: ArrayLike, seed: int = 0
) -> SyntheticScene:
    """A handle bar from ``start`` (on the leaf's face) to ``end`` (world [m]) before a door
    leaf, the plane through ``start`` facing ``normal`` (toward the robot), over a tiled floor
    z = 0, both tiled with `GREY_PALETTE`."""
    return SyntheticScene(
        spheres=bar(start, end, radius, rgb),
        planes=(
            TexturedPlane((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 0.3, seed, GREY_PALETTE),
            TexturedPlane(_vec3(start), _vec3(normal), 0.5, seed + 1, GREY_PALETTE),
        ),
    )


def ball_on_ground(
    p_world_ball: ArrayLike, *, radius: float = 0.10, seed: int = 0
) -> SyntheticScene:
    """A ball (centre ``p_world_ball``) over a tiled floor z = 0 with a wall at x = 7 m and
    distractor balls on the floor."""
    floor_anchor = np.array([2.2, 0.0, 0.12])
    return SyntheticScene(
        spheres=(
            Sphere(_vec3(p_world_ball), radius),
            *_distractors(floor_anchor, np.array([0.0, 1.0, 0.0]), np.array([1.0, 0.0, 0.0])),
        ),
        planes=(
            TexturedPlane((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), tile=0.3, seed=seed),
            TexturedPlane((7.0, 0.0, 0.0), (-1.0, 0.0, 0.0), tile=0.5, seed=seed + 1),
        ),
    )
