"""The run hands its (re)plannings to the observers as they happen (`Tick.replans`): the same
records as the result's ``replans``, each accepted one with the plan the pattern generator
walks from then on."""

from __future__ import annotations

import numpy as np

from locoman.scenarios import Tick, run_scenario
from locoman.scenarios.result import ReplanEvent


class Replans:
    """An observer keeping each replan event with the footprints of the period it came with."""

    def __init__(self) -> None:
        self.events: list[tuple[ReplanEvent, tuple]] = []
        self.ticks = 0

    def on_tick(self, tick: Tick) -> None:
        self.ticks += 1
        for event in tick.replans:
            self.events.append((event, tuple(tick.reference.footprints)))


def test_a_rolling_ball_s_replans_reach_the_observers_with_the_plans_walked():
    seen = Replans()
    result = run_scenario(
        "ball", sim="kinematic", replan="frozen", move=(0.0, 0.3), move_at=1.0, observers=[seen]
    )
    assert result.success, result.reason
    assert [event.replan for event, _ in seen.events] == result.replans
    assert result.replans[0].reason == "initial"
    moved = [r for r in result.replans if "target moved" in r.reason and r.accepted]
    assert moved, result.replans
    for event, footprints in seen.events:
        if not event.replan.accepted:
            assert event.plan is None
            continue
        assert event.plan is not None and event.plan.steps == event.replan.steps
        planned = np.array([(f.x, f.y, f.yaw) for f in event.plan.footsteps[2:]])
        walked = np.array([(f.x, f.y, f.yaw) for f in footprints[2:]])
        # the period after the replan walks its steps (no drift: exactly the plan's)
        assert [f.side for f in footprints[2:]] == [f.side for f in event.plan.footsteps[2:]]
        np.testing.assert_allclose(walked, planned, atol=1e-9)
    final = [e.plan for e, _ in seen.events if e.plan is not None][-1]
    # the last plan's final posture: the base about where the run's robot ended
    assert np.linalg.norm(np.asarray(final.final_q[:2]) - result.trace.q[-1][:2]) < 0.1
