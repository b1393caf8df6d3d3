"""The live viewer in a real browser: the page connects, the meshes arrive, typed targets
replan (the footprints are the planner's), a target out of reach is refused and the old plan
stays, Walk moves the robot, the target moved while it walks replans live (the new footprints in
the browser are the replanner's) and the walk ends with the hand on the moved target."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

from locoman.planning import Replanner
from locoman.robots import Robot
from locoman.viewer.live import LiveViewer
from locoman.viewer.server import start_server, stop_server, url
from locoman.viewer.session import PlanSession

from .helpers import (
    SHOTS,
    footprints_in,
    free_port,
    non_blank,
    scene_nodes,
    scenes,
    settled_screenshot,
    wait_for,
)


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


@pytest.fixture(scope="module")
def live(robot: Robot) -> Iterator[tuple[LiveViewer, list[str]]]:
    lines: list[str] = []
    server = start_server("127.0.0.1", free_port())
    viewer = LiveViewer(server, PlanSession(robot, "ball"), out=lines.append)
    yield viewer, lines
    viewer.close()
    stop_server(server)


@pytest.fixture(scope="module")
def page(browser, live):  # type: ignore[no-untyped-def]
    viewer, _ = live
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    page.set_default_timeout(120_000)  # software WebGL on a loaded machine is slow
    frames: list[bytes] = []
    page.on(
        "websocket",
        lambda ws: ws.on(
            "framereceived", lambda f: frames.append(f if isinstance(f, bytes) else f.encode())
        ),
    )
    page.goto(url(viewer.server))
    page.get_by_text("Connected").wait_for()  # the default timeout: a loaded machine is slow
    page.frames_received = frames  # type: ignore[attr-defined]
    yield page
    page.close()


def page_shows(page, text: str) -> None:  # type: ignore[no-untyped-def]
    """Wait until the page's text contains ``text``."""
    page.wait_for_function(
        "t => document.body.innerText.includes(t)", arg=text, polling=200, timeout=90_000
    )


def type_target(page, axis: str, value: float) -> None:  # type: ignore[no-untyped-def]
    field = page.get_by_label(f"target {axis}")
    field.fill(f"{value}")
    field.press("Enter")


def test_the_page_connects_and_receives_the_robot_meshes(page, live) -> None:  # type: ignore[no-untyped-def]
    viewer, lines = live
    names = viewer.robot.mesh_names
    assert len(names) >= 20  # JVRC-1's links
    wait_for(
        lambda: set(names) <= set(scene_nodes(page.frames_received)), what="the meshes", page=page
    )
    nodes = scene_nodes(page.frames_received)
    assert all(nodes[n]["type"] == "MeshMessage" for n in names)
    assert lines and lines[0].startswith("plan: reached ")
    std, share = settled_screenshot(page, SHOTS / "viewer_plan.png")
    assert std > 8 and share > 0.03, (std, share)


def test_typing_target_x_replans_with_the_planners_footprints(page, live, robot) -> None:  # type: ignore[no-untyped-def]
    viewer, lines = live
    session = PlanSession(robot, "ball")  # an independent state through the same targets
    session.set_target(viewer.position)
    before = len(lines)
    type_target(page, "x", 2.4)
    wait_for(lambda: viewer.position[0] == 2.4 and len(lines) > before, what="the replan")
    expected = session.set_target(viewer.position)
    assert expected.accepted and viewer.last_event is not None and viewer.last_event.accepted
    assert expected.plan is not None
    assert viewer.plan_view.footprints == expected.plan.footsteps
    planned = [(f.x, f.y, f.yaw) for f in expected.plan.footsteps]

    def in_browser() -> bool:
        sent = footprints_in(scene_nodes(page.frames_received))
        return len(sent) == len(planned) and np.allclose(
            np.angle(np.exp(1j * (np.array(sent) - planned))), 0.0, atol=1e-5
        )

    wait_for(in_browser, timeout=180, what="the planner's footprints in the browser", page=page)
    # the same line but its compute time: only the "ms" field is swapped (a plain replace also
    # rewrote the target's "2.4" in "2.400" whenever the time printed as 2.4 ms)
    words = expected.line().split()
    words[4] = lines[-1].split()[4]
    assert lines[-1] == " ".join(words)
    last = expected.plan.footsteps[-1]
    assert f"| {last.x:.3f} | {last.y:.3f} |" in viewer.controls.table.content


def test_a_target_out_of_reach_is_refused_and_the_old_plan_stays(page, live) -> None:  # type: ignore[no-untyped-def]
    viewer, lines = live
    kept = list(viewer.plan_view.footprints)
    before = len(lines)
    type_target(page, "z", 3.0)
    wait_for(lambda: len(lines) > before, what="the refusal")
    assert lines[-1].startswith("plan: unreachable 0 steps")
    assert viewer.plan_view.footprints == kept and not viewer.plan_view.safe
    page_shows(page, "refused (unreachable)")
    page.screenshot(path=str(SHOTS / "viewer_refused.png"))
    std, share = non_blank(SHOTS / "viewer_refused.png")
    assert std > 8 and share > 0.03, (std, share)
    type_target(page, "z", 0.1)  # back within reach: accepted again
    wait_for(lambda: viewer.plan_view.safe, what="the plan back")


def test_walk_moves_the_robot_and_replans_as_the_target_moves(page, live) -> None:  # type: ignore[no-untyped-def]
    viewer, lines = live
    for axis, value in (("x", 2.4), ("y", 0.0), ("z", 0.1)):  # whichever tests ran before
        if viewer.position["xyz".index(axis)] != value:
            type_target(page, axis, value)
    wait_for(lambda: list(viewer.position) == [2.4, 0.0, 0.1], what="the walk's target")
    wait_for(lambda: viewer.plan_view.safe, what="a plan to walk")
    assert isinstance(viewer.session.replanner, Replanner)
    before = len(lines)
    start = viewer.robot.q[:3].copy()
    page.get_by_label("speed").fill("2")
    page.get_by_label("speed").press("Enter")
    page.get_by_role("button", name="Walk").click()
    wait_for(lambda: viewer.walk.running, timeout=30, what="the walk")
    wait_for(lambda: viewer.robot.q[0] > start[0] + 0.3, what="the robot walking", page=page)
    sent = len(page.frames_received)
    type_target(page, "y", 0.2)  # the ball moves while the robot walks
    moved = " target 2.400 0.200 0.100"
    wait_for(lambda: any(x.endswith(moved) for x in lines[before:]), what="the replan", page=page)
    assert viewer.walk.running  # printed live, not at the end of the walk
    walked = lines[before:]  # the run's plans: the initial one, then its replans
    assert walked[0].startswith("plan: reached ") and walked[0].endswith("target 2.400 0.000 0.100")
    first = next(i for i, e in enumerate(viewer.walk_replans) if "target moved" in e.replan.reason)

    def replanned() -> list:
        """The plans the generator got from the move on: a replan that comes too late is
        refused (no plan) and the next landing's replan, for the moved target, takes over."""
        return [e.plan for e in viewer.walk_replans[first:] if e.plan is not None]

    wait_for(lambda: bool(replanned()), what="a plan for the moved target", page=page)
    planned = np.array([(f.x, f.y, f.yaw) for f in replanned()[0].footsteps[2:]])
    assert np.max(np.abs(planned[:, 1])) > 0.1  # steps toward the ball's new y

    def replanned_in_browser() -> bool:
        # The page gets the footprints of the last replan drawn in a frame: viser culls a
        # node's updates that a later one overrides before it is sent, so under load a replan
        # after the move may be overtaken by the next one.
        after = replanned()
        wanted = [np.array([(f.x, f.y, f.yaw) for f in p.footsteps[2:]]) for p in after]
        for nodes in scenes(page.frames_received[sent:]):
            steps = footprints_in(nodes)[2:]
            for w in wanted:
                if len(steps) == len(w) and np.allclose(steps, w, atol=1e-5):
                    return True
        return False

    wait_for(replanned_in_browser, what="the replanned footprints in the browser", page=page)
    page.screenshot(path=str(SHOTS / "viewer_walk_replan.png"))  # mid-walk, as it is
    std, share = non_blank(SHOTS / "viewer_walk_replan.png")
    assert std > 8 and share > 0.03, (std, share)
    wait_for(lambda: not viewer.walk.running, timeout=240, what="the walk's end", page=page)
    page_shows(page, "walk success")
    page_shows(page, "replans")
    std, share = settled_screenshot(page, SHOTS / "viewer_walk.png")
    assert std > 8 and share > 0.03, (std, share)
    result = viewer.last_result
    assert result is not None and result.success, result
    palm = viewer.session.grasp_point(np.array([2.4, 0.2, 0.1]))
    np.testing.assert_allclose(result.grasp_point, palm, atol=1e-3)
    assert result.task_error < 0.01 and abs(viewer.robot.q[1]) > 0.05
