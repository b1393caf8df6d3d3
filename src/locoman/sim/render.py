"""Headless rendering: EGL (Mesa) first, OSMesa as fallback, chosen once per process.

MuJoCo's own ``mujoco.Renderer`` takes its GL backend from ``MUJOCO_GL`` when ``mujoco`` is first
imported, and PyOpenGL fixes its platform when first imported; neither can be switched later in
the same process. So each backend is first tried in a subprocess (``MUJOCO_GL`` first if it names
one), and the first that starts is imported here directly, ``PYOPENGL_PLATFORM`` set to match.
"""

from __future__ import annotations

import functools
import importlib
import os
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from locoman.errors import InvalidInput, RendererUnavailable, UnknownChoice

BACKENDS = ("egl", "osmesa")
FIX = (
    "install libegl1 libgl1-mesa-dri (apt-get) for MUJOCO_GL=egl, or libosmesa6 for "
    "MUJOCO_GL=osmesa"
)
_PROBE = """
import mujoco
from mujoco.{backend} import GLContext
ctx = GLContext(16, 16)
ctx.make_current()
mujoco.MjrContext(mujoco.MjModel.from_xml_string("<mujoco/>"), 150)
ctx.free()
"""


def _probe(backend: str) -> str | None:
    """None if ``backend`` starts in a fresh interpreter, else the last line of its error."""
    env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
    try:
        run = subprocess.run(
            [sys.executable, "-c", _PROBE.format(backend=backend)],
            env=env,
            capture_output=True,
            text=True,
            timeout=120,
        )
    except (OSError, subprocess.TimeoutExpired) as e:
        return str(e)
    if run.returncode == 0:
        return None
    lines = run.stderr.strip().splitlines()
    return lines[-1] if lines else f"exit code {run.returncode}"


@functools.cache
def gl_backend() -> str:
    """The headless OpenGL backend of this process (``"egl"`` or ``"osmesa"``), chosen and
    imported on first call; raises `RendererUnavailable` naming the fix."""
    if "OpenGL" in sys.modules:  # PyOpenGL's platform is already fixed in this process
        fixed = os.environ.get("PYOPENGL_PLATFORM", "").lower()
        if fixed not in BACKENDS:
            raise RendererUnavailable(
                f"PyOpenGL was imported for platform {fixed or 'default'!r} before locoman "
                "rendering; set MUJOCO_GL=egl and PYOPENGL_PLATFORM=egl before starting Python"
            )
        candidates: tuple[str, ...] = (fixed,)
    else:
        wanted = os.environ.get("MUJOCO_GL", "").lower()
        candidates = tuple(sorted(BACKENDS, key=lambda b: b != wanted))
    errors = []
    for backend in candidates:
        error = _probe(backend)
        if error is None:
            os.environ["PYOPENGL_PLATFORM"] = backend
            importlib.import_module(f"mujoco.{backend}")
            return backend
        errors.append(f"{backend}: {error}")
    raise RendererUnavailable(f"no headless OpenGL ({'; '.join(errors)}); {FIX}")


@dataclass(frozen=True)
class Marker:
    """A decoration drawn into a scene without being part of the model (e.g. a footprint).

    Attributes:
        type: MuJoCo geom type (``mjGEOM_BOX``...).
        size: MuJoCo size (a box's half extents) [m].
        pos: world position [m].
        rotation: (3, 3) world orientation.
        rgba: colour.
    """

    type: mujoco.mjtGeom
    size: tuple[float, float, float]
    pos: tuple[float, float, float]
    rotation: np.ndarray
    rgba: tuple[float, float, float, float]


class Renderer:
    """An offscreen renderer of a model's scenes into RGB arrays.

    Args:
        model: the compiled model.
        width, height: image size [px], at most the model's offscreen buffer.
    """

    def __init__(self, model: mujoco.MjModel, *, width: int, height: int):
        backend = gl_backend()
        limit = (model.vis.global_.offwidth, model.vis.global_.offheight)
        if not (0 < width <= limit[0] and 0 < height <= limit[1]):
            raise InvalidInput(
                f"image {width}x{height} exceeds the offscreen buffer {limit[0]}x{limit[1]}"
            )
        context_cls: Any = importlib.import_module(f"mujoco.{backend}").GLContext
        self.model = model
        self.width, self.height = width, height
        try:
            self._gl = context_cls(width, height)
            self._gl.make_current()
            self._context = mujoco.MjrContext(model, int(mujoco.mjtFontScale.mjFONTSCALE_100))
        except Exception as e:  # backends raise RuntimeError, ImportError or GL errors
            raise RendererUnavailable(f"cannot start {backend} rendering: {e}; {FIX}") from e
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        self.scene = mujoco.MjvScene(model, maxgeom=2000)
        self.option = mujoco.MjvOption()
        self._perturb = mujoco.MjvPerturb()
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._rgb = np.zeros((height, width, 3), dtype=np.uint8)

    def render(
        self,
        data: mujoco.MjData,
        camera: str | mujoco.MjvCamera,
        *,
        markers: Sequence[Marker] = (),
    ) -> np.ndarray:
        """(height, width, 3) uint8 RGB image of ``data`` seen from a model camera (by name) or
        a free `mujoco.MjvCamera`, with ``markers`` drawn in."""
        self._update_scene(data, camera)
        for marker in markers:
            if self.scene.ngeom >= self.scene.maxgeom:
                break
            mujoco.mjv_initGeom(
                self.scene.geoms[self.scene.ngeom],
                int(marker.type),
                np.asarray(marker.size, dtype=float),
                np.asarray(marker.pos, dtype=float),
                np.asarray(marker.rotation, dtype=float).ravel(),
                np.asarray(marker.rgba, dtype=np.float32),
            )
            self.scene.ngeom += 1
        return self._read()

    def render_geoms(self, data: mujoco.MjData, camera: str | mujoco.MjvCamera) -> np.ndarray:
        """(height, width) int32 segmentation of the same view as `render`: the id of the
        model geom seen at each pixel, -1 where none is (sky, decorations)."""
        self._update_scene(data, camera)
        flags = (mujoco.mjtRndFlag.mjRND_SEGMENT, mujoco.mjtRndFlag.mjRND_IDCOLOR)
        for flag in flags:
            self.scene.flags[flag] = True
        try:
            ids = self._read().astype(np.int32)
        finally:
            for flag in flags:
                self.scene.flags[flag] = False
        segment = ids[..., 0] + ids[..., 1] * (1 << 8) + ids[..., 2] * (1 << 16)  # segid + 1
        lookup = np.full(self.scene.ngeom + 1, -1, dtype=np.int32)
        for geom in self.scene.geoms[: self.scene.ngeom]:
            if geom.segid >= 0 and geom.objtype == mujoco.mjtObj.mjOBJ_GEOM:
                lookup[geom.segid + 1] = geom.objid
        return lookup[np.clip(segment, 0, self.scene.ngeom)]

    def _update_scene(self, data: mujoco.MjData, camera: str | mujoco.MjvCamera) -> None:
        if isinstance(camera, str):
            cam = mujoco.MjvCamera()
            cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
            cam.fixedcamid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
            if cam.fixedcamid < 0:
                names = [self.model.camera(i).name for i in range(self.model.ncam)]
                raise UnknownChoice("camera", camera, names)
        else:
            cam = camera
        self._gl.make_current()
        mujoco.mjv_updateScene(
            self.model,
            data,
            self.option,
            self._perturb,
            cam,
            mujoco.mjtCatBit.mjCAT_ALL,
            self.scene,
        )

    def _read(self) -> np.ndarray:
        mujoco.mjr_render(self._rect, self.scene, self._context)
        mujoco.mjr_readPixels(self._rgb, None, self._rect, self._context)
        return np.flipud(self._rgb).copy()

    def close(self) -> None:
        """Free the GL context."""
        if getattr(self, "_gl", None) is not None:
            self._gl.make_current()
            self._context.free()
            self._gl.free()
            self._gl = None

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
