"""A plan's CoM margin (taken from the last iteration's CoM polygon rows) is the margin of
its final state."""

import numpy as np

from locoman.planning.augmented import AugmentedRobot
from locoman.planning.chain import FootstepChain


def test_com_margin_is_that_of_the_final_state(planner):
    for target in ((2.0, 0.0, 0.10), (0.35, -0.2, 0.95), (-1.2, 0.2, 0.75)):
        plan = planner.plan(np.array(target))
        assert plan.reached
        poses = np.array([f.pose for f in plan.footsteps])
        chain = FootstepChain(support=poses[1], other=poses[0], support_side=plan.footsteps[1].side)
        state = AugmentedRobot(planner.robot, chain).state(
            plan.final_q, chain.links_from_footsteps(poses[2:])
        )
        assert abs(plan.com_margin - planner.com.com_margin(state)) < 1e-12
        assert plan.com_margin >= planner.com.minimum - 1e-4
