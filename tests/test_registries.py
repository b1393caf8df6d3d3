"""Each list of choices is defined once, where the choice is made, and imported elsewhere."""

from locoman.perception import ESTIMATORS
from locoman.planning.replanner import STRATEGIES
from locoman.scenarios import PERCEPTIONS, REPLANS


def test_scenarios_use_the_libraries_registries():
    assert PERCEPTIONS is ESTIMATORS
    assert REPLANS is STRATEGIES
