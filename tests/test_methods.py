"""Every registry entry (cone, mesp, ccga, cone-1, cone-2, cone-3): contract, determinism,
exact state round trip, and progress on the synthetic evaluator."""

import numpy as np
import pytest

from gacc_ros.evolution.rundir import BEST_TEAM
from gacc_ros import params as P
from gacc_ros.errors import ConfigError
from gacc_ros.evolution import registry
from gacc_ros.evaluation.synthetic import SyntheticEvaluator

pytestmark = [pytest.mark.fast]

PARAMS = P.load(epochs=1, iterations=20, genotypes_per_population=24)
N = 4


def generation(algo, ev):
    rounds = 0
    while True:
        teams, seeds = algo.ask()
        assert teams.ndim == 4 and teams.shape[1:] == (N, 4, 24) and seeds.shape == (teams.shape[0],)
        assert np.all(np.abs(teams) <= 1.0)
        algo.tell(ev.evaluate(teams, seeds))
        rounds += 1
        if algo.done_generation:
            return rounds


def run(name, seed, gens, algo=None):
    ev = SyntheticEvaluator(N, PARAMS)
    algo = algo or registry.create(name, N, PARAMS, seed)
    for _ in range(gens):
        assert generation(algo, ev) == 2  # all genotypes, then the elite
    return algo


def same_state(a, b):
    sa, sb = a.state(), b.state()
    assert sa.keys() == sb.keys()
    return all(np.array_equal(sa[k], sb[k]) for k in sa)


def test_registry_has_the_papers_methods():
    assert registry.names() == ["cone", "mesp", "ccga", "cone-1", "cone-2", "cone-3"]
    with pytest.raises(ConfigError):
        registry.create("esp", N, PARAMS, 0)


@pytest.mark.parametrize("name", registry.names())
def test_deterministic_and_seed_sensitive(name):
    assert same_state(run(name, 3, 3), run(name, 3, 3))
    assert not same_state(run(name, 3, 3), run(name, 4, 3))


@pytest.mark.parametrize("name", registry.names())
def test_state_round_trip_continues_exactly(name):
    whole = run(name, 7, 6)
    half = run(name, 7, 3)
    state = {k: np.array(v) for k, v in half.state().items()}
    resumed = run(name, 7, 3, registry.from_state(name, state, PARAMS))
    assert resumed.generation == 6
    assert same_state(whole, resumed)
    for v in state.values():
        assert v.dtype != object  # plain arrays: savez/load without pickle


@pytest.mark.parametrize("name", registry.names())
def test_summary_and_progress(name):
    algo = run(name, 11, 15)
    s = algo.summary
    assert set(s) >= {"generation", "best", "mean", "best_ever", "gst", "sst", "inter", "intra"}
    assert s["generation"] == 15 and len(algo.history["fitness"]) == 15
    assert algo.best_fitness > algo.history["fitness"][0]  # selection makes progress
    assert algo.best_team.shape == (N, 4, 24)
    if name == "mesp" or name == "ccga":
        assert sum(algo.history["inter"]) == 0
    if name == "cone-3":
        assert sum(algo.history["inter"]) > 0  # unregulated inter-population recombination


def test_ccga_lifetimes_per_generation():
    algo = registry.create("ccga", N, PARAMS, 0)
    teams, _ = algo.ask()
    assert teams.shape[0] == 24  # P whole-network genotypes, each evaluated once
    algo.tell(SyntheticEvaluator(N, PARAMS).evaluate(teams, np.zeros(24, dtype=np.int64)))
    elite, _ = algo.ask()
    assert elite.shape[0] == 5  # 20% of 24, the 4.4 elite re-evaluation
    flat = elite.reshape(5, N, 96)
    for i in range(N):  # each population's elite genotypes all appear, once
        assert len({tuple(row) for row in flat[:, i]}) == 5


def test_from_state_refuses_another_method():
    state = run("cone", 0, 1).state()
    with pytest.raises(ConfigError):
        registry.from_state("mesp", state, PARAMS)


def test_shaping_chains_tasks_and_writes_the_shaped_controller(tmp_path):
    from gacc_ros.evolution.shaping import SHAPED_FILENAME, run_shaping
    from gacc_ros.io import weights as wio

    params = P.load(epochs=1, iterations=20, shaping_generations=3, shaping_population=16)
    ctrl = run_shaping(tmp_path, params, 4, tasks=[("synthetic", 2), ("synthetic", 1)], progress=False)
    saved, meta = wio.load(tmp_path / SHAPED_FILENAME)
    assert np.array_equal(saved, ctrl) and meta["kind"] == "controller"
    first, _ = wio.load(tmp_path / "task1-synthetic" / BEST_TEAM)
    second, _ = wio.load(tmp_path / "task2-synthetic" / BEST_TEAM)
    assert np.array_equal(second[0], ctrl)
    # task 2 started from burst-mutated copies of task 1's fittest controller (robot 0)
    start = registry.create("cone", 1, {**params, "genotypes_per_population": 16}, 0, init_controller=first[0])
    assert np.mean(start.pop == first[0][None, :, None, :]) > 0.9
    assert np.mean(np.abs(second[0] - first[0]) < 1e-12) > 0.5


def test_cli_has_a_flag_per_parameter_and_refuses_bad_values(tmp_path, capsys):
    from gacc_ros.cli import build_parser, main

    help_text = build_parser()._subparsers._group_actions[0].choices["evolve"].format_help()
    for key in P.SPECS:
        assert "--" + key.replace("_", "-") in help_text
    assert main(["evolve", "--method", "cone", "--env", "1", "--team", "3", "--out", str(tmp_path),
                 "--elite-fraction", "1.5"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "elite_fraction" in err[0]
    assert main(["evolve", "--method", "mesp", "--env", "1", "--team", "3", "--out", str(tmp_path),
                 "--generations", "2", "--population", "12", "--epochs", "1", "--iterations", "10", "--quiet"]) == 0
    assert len((tmp_path / "generations.jsonl").read_text().splitlines()) == 2
    assert (tmp_path / "bag" / "metadata.yaml").exists()  # the run was recorded


def test_shaping_restarts_keep_the_chain_that_validates_best(tmp_path):
    """I-11a: two restarts; restart 0 is the single chain (same folders, same controller), and
    the shaped controller is the restart whose clone places most on the validation team."""
    from gacc_ros.evolution.shaping import SHAPED_FILENAME, run_shaping, validate
    from gacc_ros.io import weights as wio

    params = P.load(epochs=1, iterations=20, shaping_generations=2, shaping_population=16)
    tasks = [("synthetic", 2)]
    # a fitness that is continuous, so two restarts score apart even after 2 generations
    validation = {"env": "synthetic", "team": 3, "lifetimes": 2, "epochs": 1, "iterations": 20, "seed_word": 5}
    single = run_shaping(tmp_path / "one", P.merge(params, {"shaping_restarts": 1}), 3, tasks=tasks, progress=False)
    both = run_shaping(tmp_path / "two", P.merge(params, {"shaping_restarts": 2}), 3, tasks=tasks, progress=False,
                       validation=validation)
    first, _ = wio.load(tmp_path / "two" / "task1-synthetic" / BEST_TEAM)
    second, _ = wio.load(tmp_path / "two" / "restart1" / "task1-synthetic" / BEST_TEAM)
    assert np.array_equal(first[0], single) and not np.array_equal(first[0], second[0])
    scores = [validate(c[0], params, validation) for c in (first, second)]
    _, meta = wio.load(tmp_path / "two" / SHAPED_FILENAME)
    assert meta["validation"] == [round(v, 6) for v in scores] and scores[0] != scores[1]
    assert np.array_equal(both, (first, second)[int(np.argmax(scores))][0]) and meta["restart"] == np.argmax(scores)
