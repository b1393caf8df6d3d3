"""The simulators a run can use, by name: kept on the floor layer so that the command line
lists them without importing the scenarios (and MuJoCo with them)."""

SIMS = ("mujoco", "kinematic")
"""Names of the simulators of `locoman.scenarios.run_scenario` and ``locoman run``."""
DEFAULT_SIM = "mujoco"
"""The simulator of `run_scenario` and ``locoman run`` when none is named."""
