"""CONE internals: SDM/GDM similarity (2.3), parent selection (2.4 step 4), GST/SST adaptation
(2.3.1, 2.3.2, step 7) on synthetic histories, and the two evaluation rounds (steps 2-3)."""

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.evolution import registry
from gacc_ros.evolution.adaptation import Adaptation, gst_direction, sst_direction
from gacc_ros.evolution.selection import gdm_differences, sdm_similar, select_partners
from gacc_ros.evaluation.synthetic import SyntheticEvaluator

pytestmark = [pytest.mark.fast]

RNG = np.random.default_rng(0)


def test_sdm_needs_close_s_and_same_specialised_label():
    s = np.array([0.10, 0.15, 0.40, 0.12])
    lab = np.array([1, 1, 1, 2])
    sim = sdm_similar(s, lab, 0.1)
    assert sim[0, 1] and sim[1, 0]
    assert not sim[0, 2]  # |0.1 - 0.4| = 0.3 >= SST
    assert not sim[0, 3]  # close S, different label
    assert not sim[0, 0]
    assert not sdm_similar(np.array([0.6, 0.6]), np.array([-1, -1]), 0.5)[0, 1]  # non-specialised
    assert not sdm_similar(np.array([0.1, 0.2]), np.array([1, 1]), 0.1)[0, 1]  # strict <


def test_gdm_difference_same_position_by_hand():
    el = np.zeros((2, 2, 1, 2))
    el[1, 0, 0] = [0.2, 0.4]  # 0.3 from population 0's sub-population 0
    el[1, 1, 0] = [1.0, 1.0]  # 1.0 from sub-population 1
    assert np.allclose(gdm_differences(el, 0, np.array([1])), [[0.3, 1.0]])


def _elites(diffs):
    """3 populations, u = 1, e = 1, L = 1: population values chosen to give pairwise differences."""
    return np.array(diffs, dtype=float).reshape(3, 1, 1, 1)


def test_select_partners_greedy_by_smallest_difference():
    el = _elites([0.0, 0.1, 0.25])  # d01 = 0.1, d12 = 0.15, d02 = 0.25
    s, lab = np.zeros(3), np.ones(3, dtype=int)
    part, _ = select_partners(el, s, lab, gst=0.2, sst=0.5, gdm=True, sdm=True, rng=RNG)
    assert part[:, 0].tolist() == [1, 0, -1]  # 0-1 taken first, so 2 recombines within
    part, _ = select_partners(el, s, lab, gst=0.05, sst=0.5, gdm=True, sdm=True, rng=RNG)
    assert part[:, 0].tolist() == [-1, -1, -1]  # GST below every difference
    lab2 = np.array([1, 2, 2])  # SDM now only allows 1-2
    part, _ = select_partners(el, s, lab2, gst=0.2, sst=0.5, gdm=True, sdm=True, rng=RNG)
    assert part[:, 0].tolist() == [-1, 2, 1]


def test_select_partners_ablations():
    el = _elites([0.0, 0.9, 1.8])  # genetically far apart
    s, lab = np.array([0.1, 0.12, 0.3]), np.ones(3, dtype=int)
    # CONE-1 (no GDM): SDM alone; 0-1 closest in S, 2 is 0.18 away from 1 (< SST 0.2) but 1 is taken
    part, _ = select_partners(el, s, lab, gst=0.0, sst=0.2, gdm=False, sdm=True, rng=RNG)
    assert part[:, 0].tolist() == [1, 0, -1]
    # CONE-2 (no SDM): labels ignored, GDM decides; all differences >= 0.9
    part, _ = select_partners(el, s, np.array([1, 2, 3]), gst=1.0, sst=0.0, gdm=True, sdm=False, rng=RNG)
    assert part[:, 0].tolist() == [1, 0, -1]
    # CONE-3: unregulated, exactly one pair among three populations
    part, _ = select_partners(el, s, lab, gst=0.0, sst=0.0, gdm=False, sdm=False, rng=np.random.default_rng(1))
    assert sorted(part[:, 0].tolist()).count(-1) == 1


def test_gst_rules_by_hand():
    assert gst_direction([10, 12, 12, 14, 15, 20], 5) == -1  # R(g)=20 > R(g-5)=10: restrict
    assert gst_direction([10, 12, 12, 14, 15, 10], 5) == 1  # stagnated: allow more
    assert gst_direction([30, 0, 0, 0, 0, 5], 5) == 1  # decreased


def test_sst_rules_by_hand():
    then, w = np.array([0.2, 0.3]), 2
    assert sst_direction([then, then, [0.25, 0.3]], w) == -1  # one S increased, none decreased
    assert sst_direction([then, then, [0.1, 0.3]], w) == 1  # one decreased
    assert sst_direction([then, then, [0.3, 0.25]], w) == -1  # both: mean change +0.025
    assert sst_direction([then, then, [0.21, 0.1]], w) == 1  # both: mean change -0.095
    assert sst_direction([then, then, then], w) == 0


def test_adaptation_on_synthetic_fitness_history():
    params = P.load(stagnation_v=5, stagnation_w=10, delta_gst=0.05, delta_sst=0.05)
    ad = Adaptation(0.5, 0.5, params, gdm=True, sdm=True)
    fit = [1, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 3]
    inter = [0, 5, 6, 7, 8, 9, 9, 9, 9, 9, 9, 9, 9]  # rising until g=5, flat after
    s = [[0.2]] * 11 + [[0.3]] * 2
    gst, sst = [], []
    for g in range(len(fit)):
        ad.update(fit[g], np.array(inter[: g + 1]), np.array(s[: g + 1]))
        gst.append(round(ad.gst, 6))
        sst.append(round(ad.sst, 6))
    # g=1 progresses; g=6 is the 5th stagnant generation: R(6)=9 > R(1)=5 -> GST 0.45;
    # g=11 is the next 5th: R(11)=9 = R(6) -> GST back to 0.5, and the 10th for SST:
    # S(11)=0.3 > S(1)=0.2 -> SST 0.45; g=12 progresses: nothing changes.
    assert gst == [0.5] * 6 + [0.45] * 5 + [0.5, 0.5]
    assert sst == [0.5] * 11 + [0.45, 0.45]
    off = Adaptation(0.5, 0.5, params, gdm=False, sdm=False)
    for g in range(len(fit)):
        off.update(fit[g], np.array(inter[: g + 1]), np.array(s[: g + 1]))
    assert (off.gst, off.sst) == (0.5, 0.5)


def test_adaptation_clips_thresholds():
    params = P.load(stagnation_v=1, stagnation_w=1, delta_gst=0.3, delta_sst=0.3, threshold_scale=0)
    ad = Adaptation(0.1, 0.9, params, gdm=True, sdm=True)
    ad.update(1.0, np.array([5]), np.array([[0.5]]))
    ad.update(1.0, np.array([5, 9]), np.array([[0.5], [0.2]]))  # GST -0.3, SST +0.3
    assert (ad.gst, ad.sst) == (0.0, 1.0)


@pytest.fixture
def small():
    params = P.load(epochs=1, iterations=20, genotypes_per_population=20)
    return params, SyntheticEvaluator(3, params)


def test_round_one_evaluates_every_genotype_once(small):
    params, ev = small
    algo = registry.create("cone", 3, params, 5)
    assert (algo.u, algo.m, algo.e) == (4, 5, 1)
    teams, seeds = algo.ask()
    assert teams.shape == (5, 3, 4, 24) and seeds.dtype == np.int64
    for i in range(3):
        for j in range(4):
            used = teams[:, i, j]
            assert np.array_equal(np.sort(used, axis=0), np.sort(algo.pop[i, j], axis=0))
    algo.tell(ev.evaluate(teams, seeds))
    assert not algo.done_generation
    elite_teams, _ = algo.ask()
    assert elite_teams.shape[0] == algo.e
    best = np.argmax(algo.fit, axis=2)  # the elite controller is built from the fittest genotypes
    assert np.array_equal(elite_teams[0], np.take_along_axis(algo.pop, best[..., None, None], 2)[:, :, 0])


@pytest.mark.parametrize("method", registry.names())
@pytest.mark.parametrize("credit", ["individual", "team", "provenance"])
def test_each_credit_goes_to_each_robots_genotypes(small, method, credit):
    """Round 1: population i's fittest genotype comes from the lifetime that credited robot i
    most: its own placements (individual), the team's fitness (team), or its placements plus
    0.5 for each block it handed on (provenance, E-17), which ranks the lifetimes otherwise."""
    params, ev = small
    algo = registry.create(method, 3, P.merge(params, {"credit": credit, "provenance_weight": 0.5}), 5)
    teams, seeds = algo.ask()
    res = ev.evaluate(teams, seeds)
    T = len(teams)
    rng = np.random.default_rng(0)
    res.robot_fitness = rng.permutation(T * 3).reshape(T, 3).astype(float)  # no ties
    res.robot_assists = 10.0 * rng.permutation(T * 3).reshape(T, 3)  # outweighs the placements
    algo.tell(res)
    credit = {"individual": res.robot_fitness, "team": np.repeat(res.fitness[:, None], 3, axis=1),
              "provenance": res.robot_fitness + 0.5 * res.robot_assists}[credit]
    for i in range(3):
        order, best = algo.order[i], algo.elite_idx[i]
        if order.ndim == 1:  # CCGA: (P,) genotypes per lifetime
            lifetimes = [int(np.flatnonzero(order == best[0])[0])]
        else:  # CONE family: every sub-population's fittest neuron
            lifetimes = [int(np.flatnonzero(order[j] == best[j, 0])[0]) for j in range(order.shape[0])]
        for t in lifetimes:
            assert credit[t, i] == credit[:, i].max()


def test_elite_survives_unmutated_and_fitness_overwrites(small):
    params, ev = small
    algo = registry.create("cone", 3, params, 6)
    teams, seeds = algo.ask()
    algo.tell(ev.evaluate(teams, seeds))
    elite_teams, seeds = algo.ask()
    res = ev.evaluate(elite_teams, seeds)
    algo.tell(res)
    assert algo.done_generation and algo.generation == 1
    assert np.array_equal(algo.pop[:, :, 0], elite_teams[0])  # elite kept at the front, unchanged
    assert algo.best_fitness == res.fitness.max()
    assert algo.summary["lifetimes"] == 6


def test_shaped_initialisation_maps_neuron_j_to_subpopulation_j():
    params = P.load(genotypes_per_population=400)
    seedc = np.random.default_rng(2).uniform(-1, 1, (4, 24))
    algo = registry.create("cone", 2, params, 0, init_controller=seedc)
    changed = algo.pop != seedc[None, :, None, :]
    assert abs(changed.mean() - 0.05) < 0.01  # burst mutation, p = 0.05 per gene
    ccga = registry.create("ccga", 2, params, 0, init_controller=seedc)
    assert abs((ccga.pop != seedc.reshape(96)).mean() - 0.05) < 0.01


def test_cone_1_breaks_ties_of_delta_s_with_the_run_stream():
    """All S equal: |S_i - S_l| ties for every pair. Under the old reading the pairs came out in
    index order (0-1, 2-3) every generation; now the run's stream orders them, reproducibly."""
    el = np.arange(6, dtype=float).reshape(6, 1, 1, 1)
    s, lab = np.zeros(6), np.ones(6, dtype=int)
    pairings = set()
    for seed in range(8):
        a, _ = select_partners(el, s, lab, gst=0.0, sst=0.5, gdm=False, sdm=True, rng=np.random.default_rng(seed))
        b, _ = select_partners(el, s, lab, gst=0.0, sst=0.5, gdm=False, sdm=True, rng=np.random.default_rng(seed))
        assert np.array_equal(a, b)
        pairings.add(tuple(a[:, 0].tolist()))
    assert len(pairings) > 1 and pairings != {(1, 0, 3, 2, 5, 4)}


def test_selection_reports_what_the_gdm_and_sdm_judged():
    el = _elites([0.0, 0.1, 0.25])  # d01 = 0.1, d12 = 0.15, d02 = 0.25
    s, lab = np.array([0.1, 0.15, 0.6]), np.array([1, 1, 2])
    _, m = select_partners(el, s, lab, gst=0.2, sst=0.1, gdm=True, sdm=True, rng=RNG)
    assert m["sdm_similar"] == pytest.approx(1 / 3)  # only 0-1: same label and |dS| 0.05 < 0.1
    assert m["gdm_similar"] == 1.0  # its one sub-population pair differs by 0.1 < 0.2
    _, m = select_partners(el, s, lab, gst=0.2, sst=0.1, gdm=True, sdm=False, rng=RNG)
    assert m["sdm_similar"] == pytest.approx(1 / 3) and m["gdm_similar"] == pytest.approx(2 / 3)


def test_cone_and_its_ablations_log_different_metrics_from_one_seed():
    """In the batch world (6 robots, short lifetimes) the four variants part ways in their logs."""
    from gacc_ros.evaluation import make_evaluator

    params = P.load(epochs=1, iterations=200, genotypes_per_population=20)
    ev = make_evaluator("4", 6, params)
    logs = {}
    for method in ("cone", "cone-1", "cone-2", "cone-3"):
        algo = registry.create(method, 6, params, 1)
        rows = []
        for _ in range(3):
            while True:
                teams, seeds = algo.ask()
                algo.tell(ev.evaluate(teams, seeds))
                if algo.done_generation:
                    break
            rows.append({k: algo.summary[k] for k in ("sdm_similar", "gdm_similar", "inter", "gst", "sst")})
        logs[method] = rows
        assert all(0.0 <= r["sdm_similar"] <= 1.0 for r in rows)
    assert len({repr(v) for v in logs.values()}) == 4


def test_one_stagnant_controller_adapts_gst_while_the_team_still_progresses():
    """E-10a: population 1's fittest controller stalls for V = 3 generations while population 0
    (and the team) keep progressing: GST adapts once with the per-controller signal, never
    with the team signal (the earlier reading)."""
    fit = [1.0, 2.0, 3.0, 4.0]
    ctrl = [[1.0, 5.0], [2.0, 4.0], [3.0, 4.0], [4.0, 3.0]]
    inter = [0, 0, 0, 0]
    gst = {}
    for signal in (1, 0):
        params = P.load(stagnation_v=3, stagnation_w=50, delta_gst=0.1, stagnation_signal=signal)
        ad = Adaptation(0.5, 0.5, params, gdm=True, sdm=True, n=2)
        for g in range(4):
            ad.update(fit[g], np.array(inter[: g + 1]), np.zeros((g + 1, 2)), np.array(ctrl[g]))
        gst[signal] = round(ad.gst, 6)
    assert gst == {1: 0.6, 0: 0.5}  # R(3) = R(0): "stagnated" -> GST + 0.1
