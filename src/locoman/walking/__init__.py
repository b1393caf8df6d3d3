"""locoman.walking: ZMP preview control walking pattern generation (pure numerics).

Kajita's cart-table preview control with integral action (`preview_gains`), footsteps and their
timing, the ZMP reference, swing-foot trajectories, and `PatternGenerator`, an online generator
whose plan may change at any tick except for steps already started. docs/walking.md has the math.
"""

from locoman.geometry import Footstep, Side
from locoman.walking.cart_table import CartTable, cart_table
from locoman.walking.foot_trajectory import FootState, swing_state
from locoman.walking.footsteps import stance_half_width, walk_footsteps
from locoman.walking.gains import PreviewGains, preview_gains
from locoman.walking.generator import PatternGenerator, WalkSample
from locoman.walking.schedule import Support
from locoman.walking.timing import StepTiming
from locoman.walking.trajectory import FootTrajectory, WalkTrajectory, generate_walk
from locoman.walking.zmp_reference import zmp_reference

__all__ = [
    "CartTable",
    "FootState",
    "FootTrajectory",
    "Footstep",
    "PatternGenerator",
    "PreviewGains",
    "Side",
    "StepTiming",
    "Support",
    "WalkSample",
    "WalkTrajectory",
    "cart_table",
    "generate_walk",
    "preview_gains",
    "stance_half_width",
    "swing_state",
    "walk_footsteps",
    "zmp_reference",
]
