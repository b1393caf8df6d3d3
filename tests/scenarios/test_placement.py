"""Randomized object placement: seeded, within each scenario's documented ranges."""

import pytest

from locoman import cli
from locoman.errors import InvalidInput
from locoman.scenarios import SCENARIOS, make_scenario
from locoman.scenarios.ball import RANDOM as BALL_RANGES


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_a_placement_seed_is_reproducible_and_changes_the_scene(name):
    first, again, other = (make_scenario(name, placement=s) for s in (3, 3, 4))
    assert repr(first.objects()) == repr(again.objects())
    assert repr(first.objects()) != repr(other.objects())


def test_ball_placements_stay_in_the_documented_ranges():
    for seed in range(20):
        x, y, z = make_scenario("ball", placement=seed).center
        assert BALL_RANGES["x"][0] <= x <= BALL_RANGES["x"][1]
        assert BALL_RANGES["y"][0] <= y <= BALL_RANGES["y"][1]
        assert z == pytest.approx(0.10)


def test_a_target_and_a_placement_together_are_refused(capsys):
    with pytest.raises(InvalidInput, match="either a target or a random placement"):
        make_scenario("ball", target=(2.0, 0.0, 0.1), placement=1)
    argv = ["run", "ball", "--sim", "kinematic", "--target", "2", "0", "0.1", "--placement", "1"]
    assert cli.main(argv) == cli.EXIT_BAD_INPUT
    assert "either a target or a random placement" in capsys.readouterr().err
