"""Simulation: the MuJoCo model of the robot and its scene, the physics loop, contact and ZMP
measurement, fall and divergence detection, grasp welds, headless rendering.

```python
from locoman.robots import Robot
from locoman.sim import Ball, MujocoSim

robot = Robot()
sim = MujocoSim(robot, [Ball(position=(1.5, 0.0, 0.10))])
q = robot.half_sitting()
status = sim.step(q)            # one 5 ms control period, servos tracking q
sim.q_measured(), sim.zmp(), status.fallen
```
"""

from locoman.sim.build import BuiltModel, build_model, build_spec
from locoman.sim.cameras import StereoCameras, StereoImages
from locoman.sim.contacts import ContactSnapshot, convex_hull
from locoman.sim.model_cache import default_cache_dir
from locoman.sim.monitor import SimStatus
from locoman.sim.mujoco_sim import MujocoSim
from locoman.sim.objects import (
    Ball,
    Balloon,
    Door,
    Ground,
    ObjectState,
    SceneObject,
    Table,
    Wall,
)
from locoman.sim.params import ContactParams, ServoGains, SimParams
from locoman.sim.render import Marker, Renderer, gl_backend

__all__ = [
    "Ball",
    "Balloon",
    "BuiltModel",
    "ContactParams",
    "ContactSnapshot",
    "Door",
    "Ground",
    "Marker",
    "MujocoSim",
    "ObjectState",
    "Renderer",
    "SceneObject",
    "ServoGains",
    "SimParams",
    "SimStatus",
    "StereoCameras",
    "StereoImages",
    "Table",
    "Wall",
    "build_model",
    "build_spec",
    "convex_hull",
    "default_cache_dir",
    "gl_backend",
]
