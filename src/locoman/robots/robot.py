"""A humanoid loaded through Pinocchio from its description: reduced model, named frames.

The configuration ``q`` is Pinocchio's: free flyer first as x y z qx qy qz qw [m, unit
quaternion], then one angle per unlocked joint [rad]; velocities ``v`` have 6 + n_joints entries
(base twist in the base frame, then joint rates).
"""

from __future__ import annotations

from functools import cached_property
from pathlib import Path

import numpy as np
import pinocchio as pin

from locoman.errors import FrameNotFound, InvalidInput, JointNotFound, RobotDescriptionError
from locoman.geometry import Footstep
from locoman.robots.description import SIDES, RobotDescription
from locoman.robots.registry import DEFAULT, load_description

WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class Robot:
    """A humanoid with its reduced Pinocchio model, its operational frames and its posture.

    Args:
        description: what to load; JVRC-1 by default.
    """

    def __init__(self, description: RobotDescription | None = None):
        if description is None:
            description = load_description()
        self.description = description
        urdf = str(description.resolve_urdf())
        try:
            full = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
        except (RuntimeError, ValueError) as e:
            raise RobotDescriptionError(f"Pinocchio cannot load {urdf}: {e}") from e
        self.full_model = full
        q_lock = pin.neutral(full)
        lock_ids = []
        for name in description.locked_joints:
            jid = self._joint_id_in(full, name)
            lock_ids.append(jid)
            q_lock[full.joints[jid].idx_q] = description.locked_values.get(name, 0.0)
        self.q_locked_reference = q_lock
        self.model: pin.Model = pin.buildReducedModel(full, lock_ids, q_lock)
        for name, spec in description.frames.items():
            if not self.model.existFrame(spec.parent):
                raise RobotDescriptionError(
                    f"{description.source or description.name}: field `frames.{name}.parent` "
                    f"names {spec.parent!r}, not a frame of the URDF {urdf}"
                )
            parent = self.model.getFrameId(spec.parent)
            pf = self.model.frames[parent]
            offset = pin.SE3(pin.rpy.rpyToMatrix(*spec.rpy), np.array(spec.translation))
            self.model.addFrame(
                pin.Frame(
                    name, pf.parentJoint, parent, pf.placement * offset, pin.FrameType.OP_FRAME
                )
            )
        self.data: pin.Data = self.model.createData()
        self._check_joint_names()
        self.mass = float(sum(inertia.mass for inertia in self.model.inertias))

    @staticmethod
    def load(robot: str | Path = DEFAULT) -> Robot:
        """A built-in robot by name (``jvrc1``, ``talos``, ``g1``) or a profile file
        (``.toml``); InvalidInput naming what is wrong."""
        return load_robot(robot)

    def _check_joint_names(self) -> None:
        """RobotDescriptionError naming the field when a group or the half-sitting posture
        names a joint that the reduced model does not have."""
        d = self.description
        fields = [(f"groups.{g}", joints) for g, joints in d.groups.items()]
        fields.append(("half_sitting", tuple(d.half_sitting)))
        for field, joints in fields:
            for joint in joints:
                if not self.model.existJointName(joint):
                    where = d.source or d.name
                    raise RobotDescriptionError(
                        f"{where}: field `{field}` names {joint!r}, not an unlocked joint of "
                        f"the URDF; valid: {', '.join(self.actuated_joint_names)}"
                    )

    # -- names and indices -------------------------------------------------------------------
    @staticmethod
    def _joint_id_in(model: pin.Model, name: str) -> int:
        if not model.existJointName(name):
            raise JointNotFound(name, sorted(str(n) for n in model.names[1:]))
        return int(model.getJointId(name))

    @property
    def nq(self) -> int:
        """Size of a configuration (7 for the free flyer + joints)."""
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        """Size of a velocity (6 for the free flyer + joints)."""
        return int(self.model.nv)

    @cached_property
    def joint_names(self) -> list[str]:
        """Unlocked joints in Pinocchio order, the free flyer ``root_joint`` first."""
        return [str(n) for n in self.model.names[1:]]

    @cached_property
    def actuated_joint_names(self) -> list[str]:
        """Unlocked joints without the free flyer, in Pinocchio order."""
        return self.joint_names[1:]

    def frame_id(self, name: str) -> int:
        """Index of a frame of the reduced model; raises `FrameNotFound` with the valid names."""
        if not self.model.existFrame(name):
            ours = list(self.description.frames)
            urdf = sorted(str(f.name) for f in self.model.frames if f.name not in ours)
            raise FrameNotFound(name, ours + urdf)
        return int(self.model.getFrameId(name))

    def joint_id(self, name: str) -> int:
        """Index of an unlocked joint; raises `JointNotFound` with the valid names."""
        return self._joint_id_in(self.model, name)

    def v_index(self, joint: str) -> int:
        """Index in ``v`` of a one-DoF joint."""
        return int(self.model.joints[self.joint_id(joint)].idx_v)

    def q_index(self, joint: str) -> int:
        """Index in ``q`` of a one-DoF joint."""
        return int(self.model.joints[self.joint_id(joint)].idx_q)

    def group_v_indices(self, group: str) -> np.ndarray:
        """Indices in ``v`` of the joints of a group (``legs``, ``arms``, ``torso``, ...)."""
        groups = self.description.groups
        if group not in groups:
            raise JointNotFound(group, sorted(groups))
        return np.array([self.v_index(j) for j in groups[group]], dtype=int)

    def sole_frame(self, side: str) -> str:
        """Name of the sole frame of a side (``left`` or ``right``)."""
        return f"{_check_side(side)}_sole"

    def palm_frame(self, side: str) -> str:
        """Name of the palm frame of a side (``left`` or ``right``)."""
        return f"{_check_side(side)}_palm"

    # -- limits and postures -----------------------------------------------------------------
    @cached_property
    def lower_limits(self) -> np.ndarray:
        """Lower joint limits of the actuated joints, in ``q`` order after the free flyer [rad]."""
        return np.asarray(self.model.lowerPositionLimit[7:], dtype=float).copy()

    @cached_property
    def upper_limits(self) -> np.ndarray:
        """Upper joint limits of the actuated joints [rad]."""
        return np.asarray(self.model.upperPositionLimit[7:], dtype=float).copy()

    @cached_property
    def _half_sitting(self) -> np.ndarray:
        q = pin.neutral(self.model)
        for name, value in self.description.half_sitting.items():
            q[self.q_index(name)] = value
        # place the base so the soles lie flat at z = 0 with their midpoint at the origin
        pin.framesForwardKinematics(self.model, self.data, q)
        mid = 0.5 * sum(self.data.oMf[self.frame_id(self.sole_frame(s))].translation for s in SIDES)
        q[:3] -= mid
        q.setflags(write=False)
        return q

    def half_sitting(self) -> np.ndarray:
        """The standing posture: soles flat at z = 0, centred on the origin, facing +x."""
        return self._half_sitting.copy()

    def half_sitting_feet(self) -> tuple[Footstep, Footstep]:
        """The left and right footprints of `half_sitting` (sole centres on the ground)."""
        q = self.half_sitting()
        left, right = (self.frame_placement(self.sole_frame(s), q).translation for s in SIDES)
        return Footstep("left", float(left[0]), float(left[1]), 0.0), Footstep(
            "right", float(right[0]), float(right[1]), 0.0
        )

    def clip_to_limits(self, q: np.ndarray) -> np.ndarray:
        """``q`` with its joint angles clipped into the joint limits."""
        out = np.array(q, dtype=float)
        out[7:] = np.clip(out[7:], self.lower_limits, self.upper_limits)
        return out

    # -- kinematics ----------------------------------------------------------------------------
    def forward(self, q: np.ndarray) -> None:
        """Update frame placements and joint Jacobians in ``self.data`` for ``q``."""
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)

    def frame_placement(self, frame: str, q: np.ndarray | None = None) -> pin.SE3:
        """World pose of a frame; with ``q=None``, from the last `forward` call."""
        fid = self.frame_id(frame)
        if q is not None:
            pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[fid].copy()

    def frame_jacobian(self, frame: str, q: np.ndarray | None = None) -> np.ndarray:
        """(6, nv) Jacobian of a frame, linear part first, in the world-aligned frame at its
        origin; with ``q=None``, from the last `forward` call."""
        if q is not None:
            self.forward(q)
        return pin.getFrameJacobian(self.model, self.data, self.frame_id(frame), WORLD_ALIGNED)

    def com(self, q: np.ndarray) -> np.ndarray:
        """Whole-body centre of mass in the world [m]."""
        return np.array(pin.centerOfMass(self.model, self.data, q, False))

    def com_jacobian(self, q: np.ndarray) -> np.ndarray:
        """(3, nv) Jacobian of the centre of mass."""
        return np.array(pin.jacobianCenterOfMass(self.model, self.data, q, False))

    def integrate(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``q`` moved by the velocity ``v`` over unit time, on the configuration manifold."""
        return np.asarray(pin.integrate(self.model, q, v))

    def difference(self, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
        """The velocity that takes ``q0`` to ``q1`` in unit time."""
        return np.asarray(pin.difference(self.model, q0, q1))

    def locked_values(self) -> dict[str, float]:
        """Each locked joint and the angle it is locked at [rad]."""
        values = self.description.locked_values
        return {name: float(values.get(name, 0.0)) for name in self.description.locked_joints}

    def full_configuration(self, q: np.ndarray) -> np.ndarray:
        """``q`` of the reduced model expanded to the full model, locked joints at their value."""
        out = self.q_locked_reference.copy()
        out[:7] = q[:7]
        for name in self.actuated_joint_names:
            jid = self.full_model.getJointId(name)
            out[self.full_model.joints[jid].idx_q] = q[self.q_index(name)]
        return out

    def __repr__(self) -> str:
        return (
            f"Robot({self.description.name!r}, nq={self.nq}, nv={self.nv}, "
            f"mass={self.mass:.1f} kg, locked={len(self.description.locked_joints)})"
        )


def load_robot(robot: str | Path = DEFAULT) -> Robot:
    """The robot of a built-in name or a profile file; InvalidInput (exit 2 on the command
    line) when the name, the file or its fields are wrong, or a needed package is missing."""
    try:
        return Robot(load_description(robot))
    except RobotDescriptionError as e:
        raise InvalidInput(str(e)) from e


def _check_side(side: str) -> str:
    if side not in SIDES:
        from locoman.errors import UnknownChoice

        raise UnknownChoice("side", side, SIDES)
    return side
