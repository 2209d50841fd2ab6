"""Self-regulation of GST and SST (sections 2.3, 2.3.1, 2.3.2, 2.4 step 7).

Bookkeeping (a paper gap, docs/evolution.md):
- the fitness tracked is F(g), the fitness of the fittest elite team of generation g (the
  team of the fittest n controllers, step 3); generation g *progresses* iff F(g) is above
  every earlier F;
- a stagnation counter per threshold counts generations without progress; it restarts at 0
  on progress and after each adaptation, so "not progressed in V generations" fires once
  every V stagnant generations (V = 5 for GST, W = 10 for SST);
- "recombinations between populations increased over the previous V generations" compares
  R(g), this generation's inter-population recombinations, with R(g - V), the count at the
  start of the stagnant window: R(g) > R(g - V) -> decrement GST (rule 1), else increment (rule 2);
- "the S of at least one of the fittest controllers increased (decreased) over the last W
  generations" compares S_i(g) with S_i(g - W) per population's fittest controller. Only
  increases -> decrement SST (rule 1); only decreases -> increment (rule 2); both -> the sign
  of the mean change decides (2.3.2 explains the rules by the *average* S); no change -> none.
- GST stays in [0, 2 * gene_range] (the largest possible average weight difference), SST in
  [0, 1] (S lies in [0, 1]).
"""

from __future__ import annotations

import numpy as np


def gst_direction(inter_history: np.ndarray, v: int) -> int:
    """-1 (restrict) if R(g) > R(g - V), else +1 (allow more): rules 1 and 2 of 2.3.1."""
    r = np.asarray(inter_history)
    return -1 if r[-1] > r[-1 - v] else 1


def sst_direction(s_history: np.ndarray, w: int) -> int:
    """Rules 1 and 2 of 2.3.2 on s_history (generations, n): -1, +1 or 0."""
    s = np.asarray(s_history, dtype=np.float64)
    change = s[-1] - s[-1 - w]
    up, down = bool(np.any(change > 0)), bool(np.any(change < 0))
    if up and not down:
        return -1
    if down and not up:
        return 1
    if up and down:
        mean = float(change.mean())
        return -1 if mean > 0 else (1 if mean < 0 else 0)
    return 0


class Adaptation:
    """GST/SST and their stagnation counters; `update` runs once per generation, after recombination."""

    def __init__(self, gst: float, sst: float, params: dict, gdm: bool, sdm: bool):
        self.gst, self.sst = float(gst), float(sst)
        self.gdm, self.sdm = gdm, sdm
        self.v, self.w = int(params["stagnation_v"]), int(params["stagnation_w"])
        self.delta_gst, self.delta_sst = float(params["delta_gst"]), float(params["delta_sst"])
        self.gst_max = 2.0 * float(params["gene_range"])
        self.stagnant_v = 0
        self.stagnant_w = 0
        self.best = -np.inf

    def update(self, fitness: float, inter_history: np.ndarray, s_history: np.ndarray) -> None:
        """fitness F(g); histories up to and including generation g."""
        if fitness > self.best:
            self.best = float(fitness)
            self.stagnant_v = self.stagnant_w = 0
            return
        self.stagnant_v += 1
        self.stagnant_w += 1
        if self.stagnant_v >= self.v:
            self.stagnant_v = 0
            if self.gdm:
                step = gst_direction(inter_history, self.v) * self.delta_gst
                self.gst = float(np.clip(self.gst + step, 0.0, self.gst_max))
        if self.stagnant_w >= self.w:
            self.stagnant_w = 0
            if self.sdm:
                step = sst_direction(s_history, self.w) * self.delta_sst
                self.sst = float(np.clip(self.sst + step, 0.0, 1.0))

    def state(self) -> dict[str, np.ndarray]:
        return {"gst": np.float64(self.gst), "sst": np.float64(self.sst), "best_f": np.float64(self.best),
                "stagnant": np.array([self.stagnant_v, self.stagnant_w], dtype=np.int64)}

    def load(self, state: dict[str, np.ndarray]) -> None:
        self.gst, self.sst, self.best = float(state["gst"]), float(state["sst"]), float(state["best_f"])
        self.stagnant_v, self.stagnant_w = (int(x) for x in state["stagnant"])
