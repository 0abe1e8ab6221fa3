"""The success intervals of results.json: over training seeds and episodes."""

import pytest

from idagc_bench.results import bootstrap_interval, success_by_method


def test_the_interval_is_a_point_when_every_episode_of_every_seed_agrees():
    assert bootstrap_interval([[1] * 50, [1] * 50, [1] * 50]) == [100.0, 100.0]


def test_the_seed_spread_widens_the_interval_beyond_the_episode_spread():
    one_seed = bootstrap_interval([[1] * 30 + [0] * 20] * 3)  # three seeds of 60 %
    spread = bootstrap_interval([[1] * 45 + [0] * 5, [1] * 30 + [0] * 20, [1] * 15 + [0] * 35])  # 90 / 60 / 30 %
    assert one_seed[0] < 60 < one_seed[1] and spread[0] < 60 < spread[1]
    assert spread[1] - spread[0] > 2 * (one_seed[1] - one_seed[0])


def test_rows_of_other_seeds_are_grouped_under_their_method():
    def result(success):
        return {"T-v0": {"success": success, "progress": success, "episodes": 2,
                         "episode_successes": [int(success >= 50), int(success >= 100)]}}

    grouped = success_by_method({"IDAGC": result(100.0), "IDAGC (seed 1001)": result(50.0), "ACT": result(0.0)}, 1000)
    assert set(grouped) == {"IDAGC", "ACT"}
    assert set(grouped["IDAGC"]["T-v0"]["per_seed"]) == {"1000", "1001"}
    assert grouped["IDAGC"]["T-v0"]["mean"]["success"] == pytest.approx(75.0)
    assert grouped["ACT"]["T-v0"]["mean"]["ci95"] == [0.0, 0.0]
