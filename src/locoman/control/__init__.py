"""The stack-of-tasks controller (docs/control.md): prioritized tasks resolved at 200 Hz.

```python
from locoman.control import WholeBodyController

controller = WholeBodyController(robot)          # law="projected" (eq. 11-13) or "hqp"
controller.set_posture(q_ref); controller.set_gaze_target(p_world_target)
controller.track(walk_sample)                    # feet, CoM, waist from the pattern generator
step = controller.step(q)                        # step.v (nv,), step.q_des (nq,)
```
"""

from locoman.control.activation import Activation, HandActivation, Ramp
from locoman.control.controller import (
    LAWS,
    ControlStep,
    WholeBodyController,
    upper_body_rows,
    walking_waist,
)
from locoman.control.gains import Gains
from locoman.control.hqp_law import HqpLaw
from locoman.control.profile import smooth_step
from locoman.control.projected import ProjectedLaw
from locoman.control.reach_transfer import ReachTransfer
from locoman.control.stabilizer import FootForceDifference
from locoman.control.stack import LevelRows, ResolutionLaw, StackLevel, StackTask
from locoman.control.standing import standing_configuration
from locoman.control.state import robot_state
from locoman.control.walking_stabilizer import MeasuredRobot, WalkingStabilizer

__all__ = [
    "LAWS",
    "Activation",
    "ControlStep",
    "FootForceDifference",
    "Gains",
    "HandActivation",
    "HqpLaw",
    "LevelRows",
    "MeasuredRobot",
    "ProjectedLaw",
    "Ramp",
    "ReachTransfer",
    "ResolutionLaw",
    "StackLevel",
    "StackTask",
    "WalkingStabilizer",
    "WholeBodyController",
    "robot_state",
    "smooth_step",
    "standing_configuration",
    "upper_body_rows",
    "walking_waist",
]
