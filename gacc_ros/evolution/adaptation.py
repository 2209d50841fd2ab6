"""Self-regulation of GST and SST (sections 2.3, 2.3.1, 2.3.2, 2.4 step 7).

Bookkeeping (a paper gap, docs/evolution.md):
- "If the fitness of one of the fittest controllers has not progressed in V (W) generations"
  (2.4 step 7), `stagnation_signal: 1` (default, E-10a): the fitness tracked is each
  population's fittest controller's fitness in the elite round, f_i(g) (its robot's credit in
  the fittest team it was evaluated in); population i *progresses* in g iff f_i(g) is above
  every earlier f_i. Each population counts its generations without progress; when one of
  them reaches V (W) the threshold adapts once and every population's V (W) count restarts;
- `stagnation_signal: 0` (the earlier default): one signal, F(g), the fitness of the
  fittest elite team; the counters restart on its progress and after each adaptation;
- either way "not progressed in V generations" fires at most once every V generations
  (V = 5 for GST, W = 10 for SST);
- "recombinations between populations increased over the previous V generations" compares
  R(g), this generation's inter-population recombinations, with R(g - V), the count at the
  start of the stagnant window: R(g) > R(g - V) -> decrement GST (rule 1), else increment (rule 2);
- "the S of at least one of the fittest controllers increased (decreased) over the last W
  generations" compares S_i(g) with S_i(g - W) per population's fittest controller. Only
  increases -> decrement SST (rule 1); only decreases -> increment (rule 2); both -> the sign
  of the mean change decides (2.3.2 explains the rules by the *average* S); no change -> none.
- GST stays in [0, 2 * gene_range] (the largest possible average weight difference), SST in
  [0, 1] (S lies in [0, 1]);
- with `threshold_scale: 1` (default, E-10b) GST and SST are quantiles of each generation's
  distances (selection.quantile_thresholds): they start uniformly in [0, 1] mapped onto
  [0.1, 0.9] and stay there, so the metrics always pass some pairs and refuse others;
- R(g) at its ceiling (every sub-population already recombined with another population) counts
  as an increase for rule 1: a larger GST cannot add recombinations, so the GST is decremented.
  Without this, R(g) = R(g - V) at the ceiling made rule 2 raise the GST for ever.
"""

from __future__ import annotations

import numpy as np


QUANTILE_RANGE = (0.1, 0.9)  # GST and SST as quantiles (threshold_scale 1)


def gst_direction(inter_history: np.ndarray, v: int, ceiling: float = np.inf) -> int:
    """-1 (restrict) if R(g) > R(g - V) or R(g) is at its ceiling, else +1 (allow more): rules
    1 and 2 of 2.3.1."""
    r = np.asarray(inter_history)
    return -1 if r[-1] > r[-1 - v] or r[-1] >= ceiling else 1


def initial_threshold(u: float, quantiles: bool) -> float:
    """GST or SST from a uniform draw u in [0, 1] (2.3): u itself, or as a quantile in QUANTILE_RANGE."""
    lo, hi = QUANTILE_RANGE
    return lo + (hi - lo) * u if quantiles else u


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

    def __init__(self, gst: float, sst: float, params: dict, gdm: bool, sdm: bool, n: int = 1,
                 inter_ceiling: float = np.inf):
        self.gst, self.sst = float(gst), float(sst)
        self.gdm, self.sdm = gdm, sdm
        self.v, self.w = params["stagnation_v"], params["stagnation_w"]
        self.delta_gst, self.delta_sst = params["delta_gst"], params["delta_sst"]
        self.quantiles = int(params.get("threshold_scale", 0)) == 1
        self.inter_ceiling = float(inter_ceiling)
        if self.quantiles:
            self.gst_range = self.sst_range = QUANTILE_RANGE
        else:
            self.gst_range, self.sst_range = (0.0, 2.0 * params["gene_range"]), (0.0, 1.0)
        self.per_controller = int(params.get("stagnation_signal", 1)) == 1
        k = n if self.per_controller else 1
        self.stagnant_v = np.zeros(k, dtype=np.int64)
        self.stagnant_w = np.zeros(k, dtype=np.int64)
        self.best = np.full(k, -np.inf)

    def update(self, fitness, inter_history: np.ndarray, s_history: np.ndarray, controllers=None) -> None:
        """fitness F(g) of the fittest team; controllers (n,) f_i(g) of each population's fittest
        controller (used with stagnation_signal 1); histories up to and including generation g."""
        signal = controllers if self.per_controller and controllers is not None else fitness
        f = np.atleast_1d(np.asarray(signal, dtype=np.float64))
        progressed = f > self.best
        self.best = np.where(progressed, f, self.best)
        if not self.per_controller and progressed.all():
            self.stagnant_v[:] = self.stagnant_w[:] = 0  # team signal: progress restarts both
            return
        self.stagnant_v = np.where(progressed, 0, self.stagnant_v + 1)
        self.stagnant_w = np.where(progressed, 0, self.stagnant_w + 1)
        if (self.stagnant_v >= self.v).any():
            self.stagnant_v[:] = 0
            if self.gdm:
                step = gst_direction(inter_history, self.v, self.inter_ceiling) * self.delta_gst
                self.gst = float(np.clip(self.gst + step, *self.gst_range))
        if (self.stagnant_w >= self.w).any():
            self.stagnant_w[:] = 0
            if self.sdm:
                step = sst_direction(s_history, self.w) * self.delta_sst
                self.sst = float(np.clip(self.sst + step, *self.sst_range))

    def state(self) -> dict[str, np.ndarray]:
        return {"gst": np.float64(self.gst), "sst": np.float64(self.sst), "best_f": self.best.copy(),
                "stagnant": np.stack([self.stagnant_v, self.stagnant_w])}

    def load(self, state: dict[str, np.ndarray]) -> None:
        self.gst, self.sst = float(state["gst"]), float(state["sst"])
        self.best = np.array(state["best_f"], dtype=np.float64).reshape(-1)
        stagnant = np.asarray(state["stagnant"], dtype=np.int64).reshape(2, -1)
        self.stagnant_v, self.stagnant_w = stagnant[0].copy(), stagnant[1].copy()
