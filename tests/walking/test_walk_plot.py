"""Smoke test of the walk plot (locoman.viz.walk_plot)."""

from __future__ import annotations

from locoman.viz.walk_plot import plot_walk
from locoman.walking import PatternGenerator, generate_walk

from ._support import LEFT, RIGHT, WALKS, ZC


def test_plot_walk_writes_a_png(tmp_path):
    trajectory = generate_walk(PatternGenerator(LEFT, RIGHT, zc=ZC, steps=WALKS["turn"]))
    path = tmp_path / "walk.png"
    plot_walk(trajectory, path, title="turn")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 20_000
