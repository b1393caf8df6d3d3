"""locoman: humanoid locomotion and manipulation as one prioritized optimization.

Pipeline (see docs/design.md): perception -> replanner (HQP on the robot augmented by its
footprints) -> walking pattern generator (ZMP preview control) -> stack-of-tasks controller ->
simulator (MuJoCo or kinematic). Importing locoman changes neither ``os.environ`` nor the BLAS
threads (`locoman.threads`).
"""

__version__ = "0.1.0"
