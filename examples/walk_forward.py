"""Walk ten steps forward with the ZMP preview-control pattern generator and plot it.

Run: ``python examples/walk_forward.py [OUT_DIR]``; writes ``walk_forward.png``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from locoman.robots import Robot
from locoman.viz.walk_plot import plot_walk
from locoman.walking import Footstep, PatternGenerator, generate_walk, walk_footsteps


def main(out_dir: str = "out") -> Path:
    """Generate the walk, print its summary, save the plot; returns the PNG path."""
    robot = Robot()
    q = robot.half_sitting()
    feet = {}
    for side in ("left", "right"):
        p = robot.frame_placement(robot.sole_frame(side), q).translation
        feet[side] = Footstep(side, float(p[0]), float(p[1]), 0.0)
    steps = walk_footsteps(feet["left"], feet["right"], 10, dx=0.2)
    zc = float(robot.com(q)[2])
    generator = PatternGenerator(feet["left"], feet["right"], zc=zc, steps=steps)
    walk = generate_walk(generator, settle=0.5)
    error = abs(walk.zmp - walk.zmp_ref).max()
    print(f"{len(steps)} steps in {walk.t[-1]:.1f} s, max |ZMP - reference| {error * 1000:.1f} mm")
    path = Path(out_dir) / "walk_forward.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    plot_walk(walk, path, sole=robot.description.sole, title="10 steps forward")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:])
