"""Which winds leave a falling balloon catchable: the strongest steady wind and the latest wind
change under which a robot can still stand with its palms where the balloon comes down
(docs/scenarios/balloon.md, "Envelope: what the robot can catch").

The robot's stance moves at most ``speed`` = the longest forward step (its profile's
``step_limits.dx`` upper bound, less the planner's step margin) per step period (single plus
double support): no walk is faster (a step backward or sideways is shorter). Part of the run
covers no ground: the start delay and initial double support before the first step, the final
double support after the last, and the reach's CoM transfer (``reach_duration``) before the
palms are up; after ``n`` steps the stance's centre is at most ``(n - 1/2) dx`` from the start,
and the palms' midpoint ``reach`` beyond it. So in a fall of ``T`` seconds the palms get at most

    L(T) = reach + speed (T - overhead) - dx / 2

from the start. A steady wind w from the release on carries the balloon a drift D(w) (the
flight model, `BalloonFlight`); blowing straight away from the robot, from the farthest release
point of the envelope (distance c), the catch needs c + D(w) <= L(T(w)): `max_wind` is the
largest such w. A change of the wind must be seen before the walk's last step is planned:
the walk ends by T - (final double support + reach_duration), and the predictor
(`LandingPredictor`) needs ``delay`` to see the change in the balloon's motion; later changes
move the landing point more than the hands follow within a stance (``reach_bound``, 0.1 m):
`latest_change`. `out_of_reach` flies a given schedule and says whether its landing point is
beyond L(T) (`locoman run balloon` refuses such a wind, exit 2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from locoman.robots import Robot
from locoman.scenarios.settings import RunSettings
from locoman.sim.balloon_flight import BalloonFlight, WindSchedule
from locoman.sim.objects import Balloon

DETECTION_DELAY = 1.0
"""[s] how long after a wind change the predicted landing point has moved (10 perception
updates; tests/scenarios/test_landing.py)."""
FLIGHT_STEP = 0.01  # [s] the flights' integration step here


@dataclass(frozen=True)
class Walker:
    """How far and how fast a robot gets its palms to a catch point.

    Attributes:
        step: the longest forward step [m].
        period: one step's time [s].
        before: time before the first step leaves the ground [s].
        after: time from the last step's landing to the palms being up [s].
        reach: the palms' midpoint ahead of the final stance's centre [m].
    """

    step: float
    period: float
    before: float
    after: float
    reach: float

    @classmethod
    def of(cls, robot: Robot, reach: float, settings: RunSettings | None = None) -> Walker:
        """The walker of ``robot``'s profile under the run's ``settings`` (defaults: None),
        its palms ``reach`` [m] ahead of its stance."""
        settings = (settings or RunSettings()).for_robot(robot)
        timing = settings.control.timing
        assert timing is not None  # for_robot fills it
        margin = settings.planner.step_margin[0]
        return cls(
            step=robot.description.step_limits.dx[1] - margin,
            period=timing.single_support + timing.double_support,
            before=timing.start_delay + timing.initial_double_support,
            after=timing.final_double_support + settings.control.reach_duration,
            reach=reach,
        )

    @property
    def speed(self) -> float:
        """[m/s] the stance's top speed."""
        return self.step / self.period

    def distance(self, duration: float) -> float:
        """[m] the farthest the palms' midpoint gets from the start within ``duration`` [s]."""
        walking = duration - self.before - self.after
        return self.reach + max(self.speed * walking - 0.5 * self.step, 0.0)


def fall(balloon: Balloon, wind: WindSchedule, height: float) -> tuple[float, np.ndarray]:
    """The time [s] ``balloon`` let go at rest takes to come down to ``height`` [m] in
    ``wind``, and its (2,) horizontal drift by then [m]."""
    flight = BalloonFlight(balloon, wind, substep=FLIGHT_STEP)
    while flight.position[2] > height:
        flight.advance(flight.time + FLIGHT_STEP)
    return flight.time, flight.position[:2] - np.asarray(balloon.position[:2], dtype=float)


def max_wind(walker: Walker, balloon: Balloon, height: float, distance: float) -> float:
    """[m/s] the strongest steady wind, blowing straight away from the robot from the release
    on, under which the balloon let go ``distance`` [m] from it is caught at ``height`` [m]."""
    start = replace(balloon, position=(distance, 0.0, balloon.position[2]))

    def short(speed: float) -> float:
        time, drift = fall(start, WindSchedule([(0.0, speed, 0.0)]), height)
        return distance + float(drift[0]) - walker.distance(time)

    if short(0.0) > 0.0:
        return 0.0
    lo, hi = 0.0, 1.0
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if short(mid) <= 0.0 else (lo, mid)
    return lo


def latest_change(walker: Walker, balloon: Balloon, height: float) -> float:
    """[s] the latest wind change the walk can still follow: seen `DETECTION_DELAY` after it,
    before the last step of a walk that ends in time for the palms (still air's fall)."""
    time, _ = fall(balloon, WindSchedule(), height)
    return max(time - walker.after - walker.period - DETECTION_DELAY, 0.0)


def reach_of(robot: Robot, settings: RunSettings | None = None) -> float:
    """[m] how far ahead of its final stance's centre ``robot`` holds the palms' midpoint: a
    plan of the default catch (1.2 m ahead, 1 m high)."""
    from locoman.planning import FootstepPlanner  # one plan, only when asked

    settings = (settings or RunSettings()).for_robot(robot)
    planner = FootstepPlanner(
        robot,
        com_margin=settings.planner.com_margin,
        step_margin=settings.planner.step_margin,
        joint_margin=settings.control.limit_margin,
    )
    target = np.array([1.2, 0.0, 1.0])
    plan = planner.plan(target, hand="both")
    stance = np.mean([(f.x, f.y) for f in plan.footsteps[-2:]], axis=0)
    return float(np.linalg.norm(target[:2] - stance))


def out_of_reach(walker: Walker, balloon: Balloon, wind: WindSchedule, height: float) -> str | None:
    """Why ``balloon`` in ``wind`` comes down at ``height`` [m] beyond the palms' reach L(T)
    from the start (the origin), or None when it is within."""
    time, drift = fall(balloon, wind, height)
    landing = np.asarray(balloon.position[:2], dtype=float) + drift
    distance, reach = float(np.linalg.norm(landing)), walker.distance(time)
    if distance <= reach:
        return None
    return (
        f"in this wind the balloon comes down {distance:.2f} m from the robot at {time:.1f} s, "
        f"farther than its walk gets its palms by then ({reach:.2f} m): outside the balloon "
        "scenario's envelope"
    )


def floor_to(value: float, unit: float) -> float:
    """``value`` rounded down to a multiple of ``unit``."""
    return math.floor(value / unit + 1e-9) * unit
