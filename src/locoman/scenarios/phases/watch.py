"""The scenario's watch as a phase judged alongside the walk and the reach (`ControlLoop`'s
watches): it moves what the scene scripts (the balloon's flight) and ends the run at the
scenario's verdict (`Scenario.watch`)."""

from __future__ import annotations

from typing import Protocol

from locoman.scenarios.verdict import Verdict
from locoman.sim.protocol import Simulator


class Watched(Protocol):
    """What a watch needs of a scenario (`Scenario.watch`); a protocol, so that the phases do
    not import the scenario that hands them out."""

    def watch(self, simulator: Simulator) -> Verdict | None:
        """The scenario's verdict on the simulated world, or None while it goes on."""


class Watch:
    """`Scenario.watch` of ``scenario`` on ``simulator`` after every control period."""

    def __init__(self, scenario: Watched, simulator: Simulator):
        self.scenario = scenario
        self.simulator = simulator

    def tick(self, t: float) -> Verdict | None:
        """The scenario's verdict on the world after the period that ends at ``t`` [s]."""
        del t
        return self.scenario.watch(self.simulator)
