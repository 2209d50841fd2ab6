"""E-12a: the two budget accountings over every registered method, counted by the evaluator.

- `budget: genotypes` (4.4): every genotype evaluated once a generation plus the elite round,
  with Table 1's population for every method; CCGA then spends 4x CONE's lifetimes.
- `budget: lifetimes`: every method the same team lifetimes per generation.
Each generation's log line states both counts; here they are checked against what the
evaluator actually ran and against each other."""

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.errors import ConfigError
from gacc_ros.evolution import registry
from gacc_ros.evolution.base import run_generation
from gacc_ros.evaluation.synthetic import SyntheticEvaluator

pytestmark = [pytest.mark.fast]

N = 5


class Counting(SyntheticEvaluator):
    """The synthetic evaluator, counting lifetimes and the genotypes in them."""

    lifetimes = 0

    def evaluate(self, teams, seeds):
        self.lifetimes += len(seeds)
        return super().evaluate(teams, seeds)


def generation(method, budget, population=40):
    params = P.merge(P.defaults(), {"budget": budget, "epochs": 1, "iterations": 10,
                                    "genotypes_per_population": population})
    algo = registry.create(method, N, params, 3)
    ev = Counting(N, params)
    summary, _, lifetimes = run_generation(algo, ev.evaluate)
    assert lifetimes == ev.lifetimes == summary["lifetimes"]
    return algo, summary


@pytest.mark.parametrize("method", registry.names())
def test_genotype_budget_evaluates_every_genotype_once_plus_the_elite(method):
    algo, s = generation(method, "genotypes")
    assert algo.pop_size == 40 and s["population"] == 40
    # 20% elite of every population (CONE: of every sub-population) evaluated again
    assert s["genotype_evaluations"] == N * (40 + 8)
    whole = 1 if method == "ccga" else int(P.defaults()["hidden"])  # genotypes per controller
    assert s["lifetimes"] * N * whole == s["genotype_evaluations"]


@pytest.mark.parametrize("method", registry.names())
def test_lifetime_budget_gives_every_method_cones_lifetimes(method):
    _, cone = generation("cone", "lifetimes")
    algo, s = generation(method, "lifetimes")
    assert s["lifetimes"] == cone["lifetimes"] == 10 + 2  # m = 40 / 4 genotypes per sub-population, 2 elite
    assert algo.pop_size == (10 if method == "ccga" else 40)


def test_budgets_differ_only_for_ccga():
    for method in registry.names():
        _, g = generation(method, "genotypes")
        _, lt = generation(method, "lifetimes")
        if method == "ccga":
            assert g["lifetimes"] == 4 * lt["lifetimes"]
        else:
            assert g == lt


def test_budget_takes_names_and_numbers_and_refuses_others():
    assert P.merge(P.defaults(), {"budget": "lifetimes"})["budget"] == 1
    assert P.merge(P.defaults(), {"budget": 0})["budget"] == 0
    assert P.merge(P.defaults(), {"credit": "team"})["credit"] == 0
    assert P.merge(P.defaults(), {"credit": "provenance"})["credit"] == 2
    assert P.merge(P.defaults(), {"individual_credit": "team"})["credit"] == 0  # files before the rename
    with pytest.raises(ConfigError, match="'budget' must be a number or one of genotypes, lifetimes"):
        P.merge(P.defaults(), {"budget": "compute"})
    with pytest.raises(ConfigError, match="outside"):
        P.merge(P.defaults(), {"budget": 2})


@pytest.mark.slow
def test_budget_flag(tmp_path, capsys):
    from gacc_ros.cli import main

    out = tmp_path / "run"
    assert main(["evolve", "--method", "ccga", "--env", "1", "--team", "3", "--generations", "1", "--epochs", "1", "--iterations", "10",
                 "--population", "20", "--budget", "lifetimes", "--out", str(out), "--quiet", "--no-bag"]) == 0
    import json
    line = json.loads((out / "generations.jsonl").read_text().splitlines()[0])
    assert line["population"] == 5 and line["lifetimes"] == 5 + 1
    capsys.readouterr()  # the first run's stderr: a machine that compiles the kernels adds its notice there
    assert main(["evolve", "--env", "1", "--budget", "compute", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "budget" in err[0]
