"""Build (or load from the cache) the compiled MuJoCo model of a robot in a scene."""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco

import locoman
from locoman.errors import RobotDescriptionError, SimulationError
from locoman.robots import SIDES, Robot
from locoman.sim import _spec, meshes, objects, params, robot_model, scenery
from locoman.sim.model_cache import ModelCache, cache_key, default_cache_dir
from locoman.sim.objects import Ground, SceneObject
from locoman.sim.params import SimParams
from locoman.sim.robot_model import add_robot, robot_names

OFFSCREEN_SIZE = (1280, 720)  # [px] largest image the renderers can make
_BUILDER_MODULES = (_spec, meshes, objects, params, robot_model, scenery)
_MESH_FILE = re.compile(r'filename\s*=\s*"([^"]+)"')


@dataclass(frozen=True)
class BuiltModel:
    """A compiled model and where it came from.

    Attributes:
        model: the compiled model, options set.
        objects: the scene objects in it (a ground first if none was given).
        key: its cache key.
        built: True when compiled now, False when loaded from the cache.
    """

    model: mujoco.MjModel
    objects: tuple[SceneObject, ...]
    key: str
    built: bool


def grasp_weld_name(side: str, obj: str) -> str:
    """Name of the (inactive) weld that holds object ``obj`` in the ``side`` hand."""
    return f"grasp_{side}_{obj}"


def scene_objects(given: Sequence[SceneObject] | None) -> tuple[SceneObject, ...]:
    """The objects of a scene: a `Ground` first unless one is given; names must be unique."""
    found = tuple(given or ())
    if not any(isinstance(o, Ground) for o in found):
        found = (Ground(), *found)
    names = [o.name for o in found]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise SimulationError(f"scene objects need unique names; repeated: {', '.join(repeated)}")
    return found


def build_spec(robot: Robot, scene: Sequence[SceneObject], *, params: SimParams) -> mujoco.MjSpec:
    """The spec of the robot in the scene, with an inactive grasp weld per hand and graspable
    object. Hands do not collide with graspable objects: the palm point lies on or inside the
    hand's collision hull, so the hand must reach the surface it grasps (the weld holds)."""
    spec = _spec.new_spec(robot.description.name)
    add_robot(spec, robot, params=params)
    names = robot_names(robot)
    for obj in scene:
        obj.add_to(spec)
        if obj.grasp_geoms:
            for side in SIDES:
                hand = names.palm_bodies[side]
                _spec.add_body_weld(
                    spec, name=grasp_weld_name(side, obj.name), body1=hand, body2=obj.body
                )
                _spec.add(spec.add_exclude, bodyname1=hand, bodyname2=obj.body)
    return spec


def configure(model: mujoco.MjModel, *, params: SimParams) -> None:
    """Global options: step, integrator, friction cones, solver, offscreen buffer."""
    opt = model.opt
    opt.timestep = params.timestep
    opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
    opt.iterations = 50
    opt.ls_iterations = 20
    model.vis.global_.offwidth, model.vis.global_.offheight = OFFSCREEN_SIZE


def _input_files(robot: Robot) -> list[bytes]:
    """The URDF and every mesh file it names, as bytes."""
    urdf = robot.description.resolve_urdf()
    text = urdf.read_bytes()
    files = [text]
    for name in _MESH_FILE.findall(text.decode(errors="replace")):
        rel = name.removeprefix("package://")
        for root in [urdf.parent, *map(Path, robot.description.package_dirs())]:
            path = root / rel
            if path.is_file():
                files.append(path.read_bytes())
                break
    return files


def build_model(
    robot: Robot,
    scene: Sequence[SceneObject] | None = None,
    *,
    params: SimParams | None = None,
    cache_dir: Path | None = None,
) -> BuiltModel:
    """The compiled model of ``robot`` in ``scene``, from the cache when its inputs (URDF and
    meshes, robot description, parameters, objects, locoman and MuJoCo versions, builder code)
    are unchanged. Raises `SimulationError` when it cannot be built."""
    params = params or SimParams.for_robot(robot)
    found = scene_objects(scene)
    try:
        inputs = _input_files(robot)
    except (OSError, RobotDescriptionError) as e:
        raise SimulationError(
            f"cannot build the MuJoCo model of {robot.description.name!r}: {e}"
        ) from e
    key = cache_key(
        [
            locoman.__version__,
            mujoco.__version__,
            *(Path(str(m.__file__)).read_bytes() for m in _BUILDER_MODULES),
            Path(__file__).read_bytes(),
            *inputs,
            repr(robot.description),
            params.key(),
            repr(found),
        ]
    )

    def compile_now() -> mujoco.MjModel:
        try:
            model = build_spec(robot, found, params=params).compile()
        except (ValueError, RobotDescriptionError) as e:
            raise SimulationError(f"MuJoCo cannot compile the scene: {e}") from e
        configure(model, params=params)
        return model

    cache = ModelCache(cache_dir or default_cache_dir())
    model, built = cache.load_or_build(key, compile_now)
    return BuiltModel(model=model, objects=found, key=key, built=built)
