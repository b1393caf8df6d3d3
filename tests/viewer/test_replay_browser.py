"""Replay of a run's JSON in a real browser: the configurations the run kept, the slider moves
the robot to them."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.robots import Robot
from locoman.scenarios import RunResult, run_scenario
from locoman.viewer.replay import ReplayViewer, load_run
from locoman.viewer.server import start_server, stop_server, url

from .helpers import SHOTS, free_port, scene_nodes, settled_screenshot, wait_for


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


@pytest.fixture(scope="module")
def run(robot: Robot, tmp_path_factory: pytest.TempPathFactory) -> tuple[RunResult, Path]:
    result = run_scenario("ball", sim="kinematic", replan="frozen", robot=robot)
    path = tmp_path_factory.mktemp("replay") / "ball.json"
    path.write_text(json.dumps(result.to_dict()))
    return result, path


def test_the_run_json_keeps_its_configurations_decimated(run, robot: Robot) -> None:  # type: ignore[no-untyped-def]
    result, path = run
    saved = json.loads(path.read_text())["configurations"]
    dt = float(result.trace.t[1] - result.trace.t[0])
    assert saved["every"] == int(np.ceil(1 / (25.0 * dt) - 1e-9))  # at most 25 per second
    picked = np.arange(0, len(result.trace), saved["every"])
    assert np.allclose(saved["t"], result.trace.t[picked])
    assert np.allclose(saved["q"], result.trace.q[picked])
    assert saved["joint_names"] == robot.joint_names
    # the configurations are the simulated robot's: their CoM is the trace's
    data = robot.model.createData()
    import pinocchio as pin

    com = np.array([pin.centerOfMass(robot.model, data, np.array(q)) for q in saved["q"]])
    assert np.max(np.linalg.norm(com - result.trace.com[picked], axis=1)) < 1e-9


def test_a_json_without_configurations_is_refused(robot: Robot, tmp_path: Path) -> None:
    old = tmp_path / "old.json"
    old.write_text(json.dumps({"scenario": "ball", "trace": {}}))
    with pytest.raises(InvalidInput, match="configurations"):
        load_run(old, robot)
    with pytest.raises(InvalidInput, match="no such file"):
        load_run(tmp_path / "missing.json", robot)


@pytest.fixture(scope="module")
def replay(run, robot: Robot) -> Iterator[ReplayViewer]:  # type: ignore[no-untyped-def]
    server = start_server("127.0.0.1", free_port())
    viewer = ReplayViewer(server, robot, load_run(run[1], robot))
    yield viewer
    viewer.close()
    stop_server(server)


def test_the_slider_moves_the_robot(browser, replay: ReplayViewer, run) -> None:  # type: ignore[no-untyped-def]
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    page.set_default_timeout(120_000)
    frames: list[bytes] = []
    page.on("websocket", lambda ws: ws.on("framereceived", frames.append))
    page.goto(url(replay.server))
    page.get_by_text("Connected").wait_for()
    assert replay.index == 0
    start = replay.robot.q[:3].copy()
    page.get_by_role("slider").press("End")  # the end of the run
    last = len(replay.replay.t) - 1
    wait_for(lambda: replay.index == last, what="the slider's end")
    end = run[0].trace.q[-1]
    assert np.linalg.norm(replay.robot.q[:2] - start[:2]) > 1.0  # it walked to the ball
    assert np.linalg.norm(replay.robot.q[:2] - end[:2]) < 0.05

    def base_in_browser() -> bool:
        node = scene_nodes(frames).get("/robot/joint_1")
        return node is not None and abs(node["position"][0] - replay.robot.q[0]) < 1e-6

    wait_for(base_in_browser, what="the robot's new pose in the browser", page=page)
    std, share = settled_screenshot(page, SHOTS / "viewer_replay.png")
    assert std > 8 and share > 0.03, (std, share)
    page.close()
