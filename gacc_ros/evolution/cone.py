"""CONE (section 2.4, steps 1-8) and its relatives MESP and CONE-1/2/3 (sections 4.4, 6.3).

Populations (n, u, m, 24): population i evolves robot i's controller; sub-population j holds
the genotypes of hidden neuron j (2.1). One generation is two ask/tell rounds:
- round 1 (step 2): m lifetimes; in lifetime t every sub-population contributes one genotype,
  in an order shuffled each generation, so every genotype is evaluated once in a complete
  controller among n - 1 controllers of randomly chosen neurons. Credit assignment (paper
  gap, E-16, E-17): each genotype receives its robot's credit in that lifetime (the `credit`
  parameter: its own blocks placed by default, or the team's fitness, or provenance).
- round 2 (step 3): e elite lifetimes; in lifetime k every population's controller is built
  from the rank-k elite genotype of each sub-population (ranked by utility, the average
  fitness of its genotypes); each robot's credit in that lifetime overwrites its genotypes'
  fitness.
Then parent selection (step 4, selection.py), recombination (step 5), burst mutation of the
children (step 6: the elite is kept unmutated, else it would not be an elite) and GST/SST
adaptation (step 7, adaptation.py).
"""

from __future__ import annotations

import numpy as np

from gacc_ros.core.specialization import degree, labels as spec_labels
from gacc_ros.evaluation.base import EvalResult
from gacc_ros.evolution import operators as ops
from gacc_ros.evolution.adaptation import Adaptation, initial_threshold
from gacc_ros.evolution.base import Algorithm
from gacc_ros.evolution.selection import select_partners


class Cone(Algorithm):
    name = "cone"
    gdm = True  # genotype difference metric (2.3.1)
    sdm = True  # specialization difference metric (2.3.2)
    inter = True  # inter-population recombination at all (False: MESP)

    def __init__(self, team_size, params, seed, init_controller=None):
        super().__init__(team_size, params, seed)
        self.u = params["hidden"]
        self.m = max(2, self.pop_size // self.u)
        self.e = ops.elite_count(self.m, params["elite_fraction"])
        shape = (self.n, self.u, self.m, 24)
        g = params["gene_range"]
        if init_controller is None:
            self.pop = self.rng.uniform(-g, g, shape)
        else:  # 4.4: burst-mutated copies of the shaped controller, neuron j -> sub-population j
            seedc = np.asarray(init_controller, dtype=np.float64).reshape(self.u, 24)
            self.pop = self._mutate(np.broadcast_to(seedc[None, :, None, :], shape))
        # 2.3: GST and SST start uniformly in [0, 1] (as quantiles: mapped onto [0.1, 0.9], E-10b)
        self.quantiles = int(params.get("threshold_scale", 0)) == 1
        gst, sst = (initial_threshold(self.rng.uniform(), self.quantiles) for _ in range(2))
        # the most inter-population recombinations a generation can have: every sub-population paired
        ceiling = 2 * (self.n // 2) * self.u * (self.m - self.e)
        self.adapt = Adaptation(gst, sst, params, self.gdm, self.sdm, self.n, ceiling)
        self.s_history: list[np.ndarray] = []

    # --- ask / tell ----------------------------------------------------------------------
    def ask(self):
        if self.round == 0:
            self._start_generation()
            self.order = np.argsort(self.rng.random((self.n, self.u, self.m)), axis=-1)
            idx = self.order  # lifetime t uses genotype order[i, j, t]
        else:
            idx = self.elite_idx
        teams = np.take_along_axis(self.pop, idx[..., None], axis=2)  # (n, u, T, 24)
        self.teams = np.ascontiguousarray(teams.transpose(2, 0, 1, 3))
        return self.teams, self._seeds(self.teams.shape[0])

    def _tell(self, result: EvalResult):
        if self.round == 0:
            self.fit = np.empty((self.n, self.u, self.m))
            credit = self._credit(result).T  # (n, T)
            np.put_along_axis(self.fit, self.order, np.broadcast_to(credit[:, None, :], self.order.shape), axis=2)
            self.mean_fitness = float(np.mean(result.fitness))
            # rank-k elite genotypes of every sub-population form controller k (utility order)
            self.elite_idx = np.argsort(-self.fit, axis=2, kind="stable")[..., : self.e]
            self.utility = np.take_along_axis(self.fit, self.elite_idx, axis=2).mean(axis=1)  # (n, e)
            self.round = 1
            return
        k = self._record_best(result, self.teams)
        s = degree(result.switches[k], result.possible_switches)
        lab = spec_labels(result.behaviour[k], s, self.params["specialization_threshold"])
        # step 3: the elite lifetime's fitness overwrites; re-rank each population's elite by it
        rank = np.stack([ops.rank_order(c) for c in self._credit(result).T])  # (n, e)
        elites = np.take_along_axis(self.pop, np.take_along_axis(self.elite_idx, rank[:, None, :], axis=2)[..., None],
                                    axis=2)
        self._reproduce(elites, s, lab, float(result.fitness[k]), self._credit(result).max(axis=0))
        self.round = 0
        self.generation += 1

    # --- steps 4-7 -----------------------------------------------------------------------
    def _reproduce(self, elites, s, lab, best_f, controller_f):
        gst, sst = self.adapt.gst, self.adapt.sst
        if self.inter:
            # genes in gene-range units, so that GST means the same whatever the range (E-6)
            scaled = elites / self.params["gene_range"]
            partner, judged = select_partners(scaled, s, lab, gst, sst, self.gdm, self.sdm, self.rng, self.quantiles)
        else:
            partner = np.full((self.n, self.u), -1, dtype=np.int64)
            judged = {"sdm_similar": None, "gdm_similar": None, "gst_distance": None, "sst_distance": None}
        kids = self.m - self.e
        new = np.empty_like(self.pop)
        new[:, :, : self.e] = elites
        inter = intra = 0
        for i in range(self.n):
            for j in range(self.u):
                l = int(partner[i, j])
                if l < 0:
                    new[i, j, self.e:] = ops.breed_within(elites[i, j], kids, self.rng)
                    intra += kids
                elif l > i:  # each pair bred once, from its lower population
                    new[i, j, self.e:], new[l, j, self.e:] = ops.breed_between(elites[i, j], elites[l, j], kids, self.rng)
                    inter += 2 * kids
        new[:, :, self.e:] = self._mutate(new[:, :, self.e:])
        self.pop = new
        self.history["fitness"].append(best_f)
        self.history["inter"].append(inter)
        self.history["intra"].append(intra)
        self.s_history.append(np.asarray(s, dtype=np.float64))
        self.adapt.update(best_f, np.array(self.history["inter"]), np.array(self.s_history), controller_f)
        self.summary = {"best": best_f, "mean": self.mean_fitness,
                        "best_ever": self.best_fitness, "gst": gst, "sst": sst, "inter": inter, "intra": intra,
                        "utility": float(self.utility[:, 0].mean()), "specialised": int(np.sum(lab >= 0)),
                        "mean_S": float(np.mean(s)), "labels": int(len(np.unique(lab))), **judged,
                        "lifetimes": self.m + self.e,
                        "genotype_evaluations": self.n * self.u * (self.m + self.e), "population": self.u * self.m}

    # --- state ---------------------------------------------------------------------------
    def state(self):
        st = self._base_state()
        st.update(s_history=np.array(self.s_history, dtype=np.float64).reshape(-1, self.n),
                  **{f"adapt_{k}": v for k, v in self.adapt.state().items()})
        return st

    def _load_extra(self, state):
        self.s_history = [row.copy() for row in np.asarray(state["s_history"], dtype=np.float64)]
        self.adapt.load({k[len("adapt_"):]: v for k, v in state.items() if k.startswith("adapt_")})


class Mesp(Cone):
    """MESP (Yong and Miikkulainen 2007) as the paper uses it: CONE's structure, recombination
    only within sub-populations; GST/SST are kept (and reported) but never used or adapted."""
    name, gdm, sdm, inter = "mesp", False, False, False


class Cone1(Cone):
    """CONE-1 (6.3): without the GDM; the SDM alone decides inter-population recombination."""
    name, gdm = "cone-1", False


class Cone2(Cone):
    """CONE-2 (6.3): without the SDM; the GDM alone decides."""
    name, sdm = "cone-2", False


class Cone3(Cone):
    """CONE-3 (6.3): without GDM and SDM: unregulated inter-population recombination."""
    name, gdm, sdm = "cone-3", False, False
