"""Genetic operators (2.3.1, 2.4 steps 5-6, 4.4) against hand-computed expectations."""

import math

import numpy as np
import pytest

from gacc_ros.evolution import operators as ops

pytestmark = [pytest.mark.fast]


def test_burst_mutation_zero_and_one_probability():
    genes = np.linspace(-0.5, 0.5, 96).reshape(4, 24)
    rng = np.random.default_rng(0)
    assert np.array_equal(ops.burst_mutation(genes, rng, 0.0, 0.3, 1.0), genes)
    out = ops.burst_mutation(genes, np.random.default_rng(0), 1.0, 0.3, 100.0)
    assert np.all(out != genes)


def test_burst_mutation_probability_is_per_gene():
    genes = np.zeros(200_000)
    out = ops.burst_mutation(genes, np.random.default_rng(1), 0.05, 0.3, 100.0)
    frac = np.mean(out != 0.0)
    sigma = math.sqrt(0.05 * 0.95 / genes.size)  # binomial standard error: 0.00049
    assert abs(frac - 0.05) < 4 * sigma


def test_burst_mutation_noise_is_cauchy():
    delta = ops.burst_mutation(np.zeros(200_000), np.random.default_rng(2), 1.0, 0.3, 1e9)
    # Cauchy(0, s): median |x| = s; P(|x| > 10 s) = 1 - 2/pi * atan(10) = 0.06345 (a normal gives ~0)
    assert abs(np.median(np.abs(delta)) - 0.3) < 0.006
    assert abs(np.mean(np.abs(delta) > 3.0) - (1 - 2 / math.pi * math.atan(10))) < 0.003
    assert abs(np.median(delta)) < 0.006


def test_burst_mutation_stream_and_clipping():
    genes = np.full(10, 0.99)
    rng = np.random.default_rng(3)
    mask = rng.random(10) < 0.5
    noise = 0.3 * rng.standard_cauchy(10)
    expect = np.clip(np.where(mask, genes + noise, genes), -1, 1)
    got = ops.burst_mutation(genes, np.random.default_rng(3), 0.5, 0.3, 1.0)
    assert np.array_equal(got, expect)
    assert got.max() <= 1.0 and got.min() >= -1.0
    big = ops.burst_mutation(np.full(1000, 0.99), np.random.default_rng(4), 1.0, 5.0, 1.0)
    assert np.any(big == 1.0) and np.any(big == -1.0)


def test_one_point_crossover_by_hand():
    a = np.arange(6.0)
    b = np.arange(10.0, 16.0)
    c1, c2 = ops.one_point_crossover(a, b, 2)
    assert c1.tolist() == [0, 1, 12, 13, 14, 15]
    assert c2.tolist() == [10, 11, 2, 3, 4, 5]
    with pytest.raises(ValueError):
        ops.one_point_crossover(a, b, 0)
    with pytest.raises(ValueError):
        ops.one_point_crossover(a, b, 6)


def test_random_cut_keeps_a_gene_from_each_parent():
    rng = np.random.default_rng(5)
    cuts = {ops.random_cut(rng, 24) for _ in range(2000)}
    assert cuts == set(range(1, 24))


def test_rank_match_by_hand():
    # a ranks: 1 (0.9), 2 (0.5), 0 (0.1); b ranks: 0 (3), 2 (2), 1 (1)
    assert ops.rank_match([0.1, 0.9, 0.5], [3.0, 1.0, 2.0]) == [(1, 0), (2, 2), (0, 1)]
    # ties keep index order
    assert ops.rank_order([1.0, 2.0, 1.0, 2.0]).tolist() == [1, 3, 0, 2]


def test_average_weight_difference_by_hand():
    assert ops.average_weight_difference([[0.0, 0.0]], [[0.2, 0.4]]) == pytest.approx(0.3)
    # pairs: (0,0)-(1,0): 0.5; (1,1)-(1,0): 0.5
    assert ops.average_weight_difference([[0, 0], [1, 1]], [[1, 0]]) == pytest.approx(0.5)
    x = np.random.default_rng(6).uniform(-1, 1, (5, 24))
    assert ops.average_weight_difference(x[:1], x[:1]) == 0.0


def test_elite_count():
    assert ops.elite_count(50, 0.2) == 10
    assert ops.elite_count(25, 0.2) == 5
    assert ops.elite_count(2, 0.2) == 1
    assert ops.elite_count(4, 1.0) == 3  # always room for one child


def test_breed_between_children_are_complementary_rank_pairs():
    rng = np.random.default_rng(7)
    ea, eb = rng.uniform(-1, 1, (3, 24)), rng.uniform(-1, 1, (3, 24))
    ca, cb = ops.breed_between(ea, eb, 7, np.random.default_rng(8))
    for c in range(7):
        r = c % 3  # same-rank parents, cycling
        assert np.array_equal(np.sort(np.stack([ca[c], cb[c]]), axis=0), np.sort(np.stack([ea[r], eb[r]]), axis=0))
        assert ca[c][0] == ea[r][0] and ca[c][-1] == eb[r][-1]


def test_breed_within_selects_each_elite_in_turn():
    elite = np.arange(3)[:, None] + np.zeros((3, 24))  # genotype i is all i
    kids = ops.breed_within(elite, 6, np.random.default_rng(9))
    for c in range(6):
        assert kids[c, 0] == c % 3  # head from the systematically selected parent
        assert kids[c, -1] != c % 3  # tail from another elite genotype
