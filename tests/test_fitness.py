"""Fitness functions (section 3 and interpretation I-11) and Table 1 population sizes (I-1)."""

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.task.fitness import lifetime_fitness
from gacc_ros.core import layout as F

pytestmark = [pytest.mark.fast]

CFG = F.make_cfg(P.defaults())


def stats(**values):
    s = np.zeros((1, 2, F.NSTAT))
    s[..., F.ST_MIN_DIST] = np.inf
    for name, v in values.items():
        s[..., F.STAT_NAMES.index(name)] = v
    return s


def test_gacc_fitness_is_the_mean_over_epochs_of_blocks_placed():
    s = stats()
    s[0, :, F.ST_PLACED] = [3, 6]
    assert lifetime_fitness("gacc", s, 10, 100, CFG)[0] == 4.5


def test_avoid_rewards_distance_and_penalises_time_near_obstacles():
    # 2 robots x 100 iterations; the most they can cover is 200 x 0.05 m = 10 m
    assert lifetime_fitness("avoid", stats(moved=5.0, near_obstacle=50), 2, 100, CFG)[0] == pytest.approx(0.5 * 0.75)


def test_grip_and_detect_fitness():
    assert lifetime_fitness("grip_b", stats(grips_b=1, min_block_dist=0.0), 1, 10, CFG)[0] == 1.5
    assert lifetime_fitness("grip_a", stats(min_block_dist=0.25), 1, 10, CFG)[0] == pytest.approx(0.25)
    # 10 iterations, set for A in 5 of them, best readings summing to 4.0 then
    assert lifetime_fitness("detect_a", stats(light_a=4.0, set_a=5), 1, 10, CFG)[0] == pytest.approx((1.0 + 3.2) / 10)
    assert lifetime_fitness("detect_b", stats(light_a=4.0, set_a=5), 1, 10, CFG)[0] == 0.0
    assert lifetime_fitness("detect_grip_a", stats(light_a=4.0, set_a=5, grips_a=1, min_block_dist=0.0), 1, 10,
                            CFG)[0] == pytest.approx(0.5 * 0.42 + 1.5)


def test_table_1_population_sizes():
    params = P.defaults()
    assert P.population_size(params, 50) == 200 and P.population_size(params, 100) == 100
    assert P.population_size({**params, "genotypes_per_population": 400}, 50) == 400


@pytest.mark.parametrize("key,value", [("mutation_prob", 1.5), ("epochs", 0), ("arena_size", float("nan")), ("nope", 1)])
def test_bad_parameters_are_refused_with_the_key_named(key, value):
    from gacc_ros.errors import ConfigError

    with pytest.raises(ConfigError, match=key):
        P.merge(P.defaults(), {key: value})


def test_malformed_yaml_is_one_clear_error(tmp_path):
    from gacc_ros.errors import ConfigError

    bad = tmp_path / "p.yaml"
    bad.write_text("epochs: [1,\n")
    with pytest.raises(ConfigError, match="malformed YAML"):
        P.load(bad)
