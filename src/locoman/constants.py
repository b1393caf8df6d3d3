"""Physical constants shared by the models (SI units)."""

GRAVITY = 9.81
"""[m/s^2] standard gravity, the magnitude of the world's -z acceleration."""
