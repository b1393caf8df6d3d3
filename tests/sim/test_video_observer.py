"""A video as a run's observer: one frame per 1/fps of simulated time, footprints redrawn only
when they change."""

from __future__ import annotations

from dataclasses import dataclass

from locoman.errors import RendererUnavailable
from locoman.sim import gl_backend


@dataclass(frozen=True)
class Step:
    side: str
    x: float
    y: float
    yaw: float


def test_observe_captures_at_the_frame_rate_and_redraws_changed_footprints(
    robot, make_sim, tmp_path, monkeypatch, without_renderer
):
    try:
        gl_backend()
    except RendererUnavailable as e:
        without_renderer(e)
    from locoman.viz.video import VideoRecorder

    sim = make_sim([])
    sim.reset()
    q = robot.half_sitting()
    first = (Step("left", 0.4, 0.1, 0.0), Step("right", 0.6, -0.1, 0.0))
    second = (*first, Step("left", 0.8, 0.1, 0.0))
    drawn: list[int] = []
    with VideoRecorder(sim, tmp_path / "walk.mp4", width=160, height=90) as video:
        original = video.set_footprints
        monkeypatch.setattr(
            video, "set_footprints", lambda f: (drawn.append(len(tuple(f))), original(f))
        )
        while sim.time < 1.0 - 1e-9:
            video.observe(first if sim.time < 0.5 else second)
            sim.step(q)
        frames = video.frames
    assert frames == 30  # t = 0, 1/30, ..., 29/30 s
    assert drawn == [2, 3]  # once per change of footprints
    assert (tmp_path / "walk.mp4").stat().st_size > 1000
