"""`Glide`: the reach's hand target between two goals (docs/reliability.md class 92)."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.scenarios.phases.glide import Glide


def test_a_glide_moves_at_a_constant_rate_from_its_start_to_its_end_exactly():
    """200 drawn glides sampled at 5 ms: the start before, the end (the same bits) after, and
    between them steps of ``|end - start| dt / duration``: no step of the target at once."""
    rng = np.random.default_rng(0)
    dt = 0.005
    for _ in range(200):
        start, end = rng.normal(size=3), rng.normal(size=3)
        t0, duration = rng.uniform(0.0, 20.0), rng.uniform(0.05, 0.5)
        glide = Glide(start, end, t0, duration)
        times = t0 + dt * np.arange(-3, int(duration / dt) + 4)
        points = np.array([glide.at(t) for t in times])
        np.testing.assert_array_equal(points[0], start)
        np.testing.assert_array_equal(points[-1], end)
        steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
        assert np.max(steps) <= np.linalg.norm(end - start) * dt / duration * (1 + 1e-9)
        assert glide.done(t0 + duration) and not glide.done(t0 + duration - dt)


def test_a_glide_needs_a_positive_duration():
    with pytest.raises(InvalidInput, match=r"a glide's duration must be positive \[s\], got 0.0"):
        Glide(np.zeros(3), np.ones(3), 0.0, 0.0)
