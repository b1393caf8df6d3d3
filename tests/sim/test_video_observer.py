"""A video as a run's observer: one frame per 1/fps of simulated time, footprints redrawn only
when they change."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from locoman.errors import RendererUnavailable
from locoman.sim import gl_backend


@dataclass(frozen=True)
class Step:
    side: str
    x: float
    y: float
    yaw: float


@pytest.fixture
def empty_sim(make_sim, without_renderer):
    """A MuJoCo scene of the robot alone, reset; without a headless OpenGL backend, skipped
    (failed under CI, `without_renderer`)."""
    try:
        gl_backend()
    except RendererUnavailable as e:
        without_renderer(e)
    sim = make_sim([])
    sim.reset()
    return sim


def test_observe_captures_at_the_frame_rate_and_redraws_changed_footprints(
    robot, empty_sim, tmp_path, monkeypatch
):
    from locoman.viz.video import VideoRecorder

    sim = empty_sim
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


def test_a_run_video_films_the_run_it_observes(robot, empty_sim, tmp_path):
    from types import SimpleNamespace

    from locoman.viz.video import RunVideo

    sim = empty_sim
    q = robot.half_sitting()
    feet = (Step("left", 0.0, 0.1, 0.0), Step("right", 0.0, -0.1, 0.0))
    with RunVideo(tmp_path / "run.mp4", width=160, height=90) as video:
        while sim.time < 0.5 - 1e-9:
            sim.step(q)
            video.on_tick(
                SimpleNamespace(simulator=sim, reference=SimpleNamespace(footprints=feet))
            )
        assert video.recorder is not None
        frames = video.recorder.frames
    assert frames == 15  # from the first period on, one frame per 1/30 s
    assert (tmp_path / "run.mp4").stat().st_size > 1000


def test_a_run_video_needs_mujoco(robot):
    from types import SimpleNamespace

    from locoman.errors import InvalidInput
    from locoman.sim.kinematic import KinematicSim
    from locoman.viz.video import RunVideo

    video = RunVideo("unused.mp4")
    with pytest.raises(InvalidInput, match="a video needs the mujoco simulator, not KinematicSim"):
        video.on_tick(SimpleNamespace(simulator=KinematicSim(robot, [])))
