"""The browser viewer (viser): live planning and walking (`LiveViewer`), replay of runs
(`ReplayViewer`); ``locoman view`` (`locoman.viewer.command`)."""

STRATEGIES = ("frozen", "full")
"""Replanning strategies offered by the viewer (the real-time one first)."""
