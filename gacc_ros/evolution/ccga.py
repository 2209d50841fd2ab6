"""CCGA (Potter and De Jong 2000) as section 4.4 uses it.

n populations (one per robot) of P whole-network genotypes of 96 genes (Table 1). One
generation is two ask/tell rounds:
- round 1: P lifetimes; in lifetime t every population contributes one genotype (in an order
  shuffled each generation), so each genotype is evaluated once, its collaborators drawn at
  random from the other populations, and receives its robot's credit in that lifetime (E-16,
  E-17: the `credit` parameter). (Collaborating with
  the others' single best would take n times as many lifetimes; the elite round below is
  where genotypes meet elite collaborators.)
- round 2 (4.4's elite re-evaluation): e lifetimes; "elite portion genotypes are
  systematically selected and evaluated together with genotypes randomly selected from the
  elite portions of the other populations": lifetime k takes, from each population, elite
  genotype k of a per-population random permutation of its elite. The credit overwrites.
Reproduction uses the same operators as CONE's within-sub-population recombination: the
elite survives, children come from one-point crossover of elite genotypes, then burst mutation.
"""

from __future__ import annotations

import numpy as np

from gacc_ros.control.network import from_ccga
from gacc_ros.evaluation.base import EvalResult
from gacc_ros.evolution import operators as ops
from gacc_ros.evolution.base import Algorithm
from gacc_ros.params import population_size

LIFETIMES_BUDGET = 1  # params["budget"]: 0 genotypes (4.4), 1 lifetimes


class Ccga(Algorithm):
    name = "ccga"

    @classmethod
    def population(cls, params, team_size):
        """E-12a: under the lifetimes budget CCGA gets the lifetimes CONE spends, P / hidden
        genotypes of whole networks per population (CONE's sub-population size m)."""
        full = population_size(params, team_size)
        if params["budget"] == LIFETIMES_BUDGET:
            return max(2, full // params["hidden"])
        return full

    def __init__(self, team_size, params, seed, init_controller=None):
        super().__init__(team_size, params, seed)
        self.e = ops.elite_count(self.pop_size, params["elite_fraction"])
        shape = (self.n, self.pop_size, 96)
        g = params["gene_range"]
        if init_controller is None:
            self.pop = self.rng.uniform(-g, g, shape)
        else:  # 4.4: burst-mutated copies of the flattened shaped controller
            flat = np.asarray(init_controller, dtype=np.float64).reshape(96)
            self.pop = self._mutate(np.broadcast_to(flat, shape))

    def ask(self):
        if self.round == 0:
            self._start_generation()
            self.order = np.argsort(self.rng.random((self.n, self.pop_size)), axis=-1)
            idx = self.order
        else:
            perm = np.argsort(self.rng.random((self.n, self.e)), axis=-1)  # random elite collaborators
            idx = np.take_along_axis(self.elite_idx, perm, axis=1)
        self.idx = idx
        genomes = np.take_along_axis(self.pop, idx[..., None], axis=1)  # (n, T, 96)
        self.teams = np.ascontiguousarray(from_ccga(genomes.transpose(1, 0, 2)))
        return self.teams, self._seeds(self.teams.shape[0])

    def _tell(self, result: EvalResult) -> None:
        if self.round == 0:
            fit = np.empty((self.n, self.pop_size))
            np.put_along_axis(fit, self.order, self._credit(result).T, axis=1)
            self.mean_fitness = float(np.mean(result.fitness))
            self.elite_idx = np.argsort(-fit, axis=1, kind="stable")[:, : self.e]
            self.utility = float(np.take_along_axis(fit, self.elite_idx[:, :1], axis=1).mean())
            self.round = 1
            return
        k = self._record_best(result, self.teams)
        rank = np.stack([ops.rank_order(c) for c in self._credit(result).T])  # (n, e) per population
        elites = np.take_along_axis(self.pop, np.take_along_axis(self.idx, rank, axis=1)[..., None], axis=1)
        kids = self.pop_size - self.e
        new = np.empty_like(self.pop)
        new[:, : self.e] = elites
        for i in range(self.n):
            new[i, self.e:] = ops.breed_within(elites[i], kids, self.rng)
        new[:, self.e:] = self._mutate(new[:, self.e:])
        self.pop = new
        best_f = float(result.fitness[k])
        self.history["fitness"].append(best_f)
        self.history["inter"].append(0)
        self.history["intra"].append(self.n * kids)
        self.summary = {"best": best_f, "mean": self.mean_fitness,
                        "best_ever": self.best_fitness, "gst": None, "sst": None, "inter": 0,
                        "intra": self.n * kids, "utility": self.utility, "specialised": None,
                        "lifetimes": self.pop_size + self.e, "genotype_evaluations": self.n * (self.pop_size + self.e),
                        "population": self.pop_size}
        self.round = 0
        self.generation += 1

