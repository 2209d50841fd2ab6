"""CONE parent selection (2.4 step 4): the SDM picks populations, the GDM sub-populations.

Decisions (docs/evolution.md):
- SDM (2.3.2): P_i and P_l are candidates iff |S_i - S_l| < SST and their fittest controllers
  carry the same specialization label; a non-specialised controller has no label, so it is
  never behaviourally similar to another ("both ... specialized to the same action").
- GDM (2.3.1): between candidate populations, sub-population j of P_i is compared with
  sub-population j of P_l (the same hidden-neuron position, so recurrent and output weights
  mean the same thing), on their elite portions; similar iff average weight difference < GST.
- A sub-population recombines with at most one partner per generation: candidate pairs are
  accepted greedily from the most similar (smallest difference) down, ties by index.
- Without the GDM (CONE-1) every same-position pair of SDM-similar populations is similar,
  ordered by |S_i - S_l|, ties broken by the run's random stream; without the SDM (CONE-2) every population pair is a candidate;
  without both (CONE-3) inter-population recombination is unregulated: candidate population
  pairs come in a random order. MESP has no inter-population recombination at all.
"""

from __future__ import annotations

import numpy as np

from gacc_ros.core.specialization import NON_SPECIALISED


def sdm_similar(s: np.ndarray, labels: np.ndarray, sst: float, below=np.less) -> np.ndarray:
    """(n, n) bool: behaviourally similar pairs (2.3.2 conditions 1 and 2); diagonal False.
    below(difference, sst): the comparison (np.less, the paper's "< SST", unless quantiles)."""
    s = np.asarray(s, dtype=np.float64)
    labels = np.asarray(labels)
    close = below(np.abs(s[:, None] - s[None, :]), sst)
    same = (labels[:, None] == labels[None, :]) & (labels[:, None] != NON_SPECIALISED)
    out = close & same
    np.fill_diagonal(out, False)
    return out


def gdm_differences(elites: np.ndarray, i: int, others: np.ndarray) -> np.ndarray:
    """Average weight difference of P_i's sub-populations to the same ones of `others`.

    elites (n, u, e, L) -> (len(others), u).
    """
    a = elites[i][None, :, :, None, :]  # (1, u, e, 1, L)
    b = elites[others][:, :, None, :, :]  # (k, u, 1, e, L)
    return np.abs(a - b).mean(axis=(2, 3, 4))


def all_gdm_differences(elites: np.ndarray) -> np.ndarray:
    """(n, n, u) average weight differences of every pair's same-position sub-populations
    (symmetric; the diagonal is 0)."""
    n, u = elites.shape[:2]
    out = np.zeros((n, n, u))
    for i in range(n - 1):
        others = np.arange(i + 1, n)
        out[i, i + 1:] = gdm_differences(elites, i, others)
        out[i + 1:, i] = out[i, i + 1:]
    return out


def quantile_thresholds(diffs: np.ndarray, s: np.ndarray, gst: float, sst: float) -> tuple[float, float]:
    """GST and SST read as quantiles (threshold_scale 1, E-10b): the GST-quantile of this
    generation's GDM distances over all population pairs and positions, and the SST-quantile of
    its |S_i - S_l| over all population pairs. A pair at or below them is similar, so about a
    GST (SST) share of the pairs pass, whatever the distances' scale."""
    n = len(s)
    iu = np.triu_indices(n, 1)
    if len(iu[0]) == 0:
        return 0.0, 0.0
    ds = np.abs(np.asarray(s, dtype=np.float64)[:, None] - np.asarray(s, dtype=np.float64)[None, :])[iu]
    return float(np.quantile(diffs[iu].reshape(-1), gst)), float(np.quantile(ds, sst))


def select_partners(elites: np.ndarray, s: np.ndarray, labels: np.ndarray, gst: float, sst: float,
                    gdm: bool, sdm: bool, rng: np.random.Generator,
                    quantiles: bool = False) -> tuple[np.ndarray, dict[str, float | None]]:
    """Partner population of each sub-population for recombination, and what the metrics judged.

    Returns partner (n, u) int (-1 = recombine within) and metrics: `sdm_similar`, the fraction
    of population pairs that the SDM judges similar; `gdm_similar`, the fraction of candidate
    same-position sub-population pairs (of SDM-similar populations, or of all populations
    without the SDM) that the GDM judges similar (None when there is no candidate). Both are
    measured for every variant, whether or not it acts on them. With `quantiles`, GST and SST
    are quantiles of this generation's distances (quantile_thresholds), else distances.
    """
    n, u = elites.shape[:2]
    diffs = all_gdm_differences(elites)
    if quantiles:
        gst, sst = quantile_thresholds(diffs, s, gst, sst)

    def below(d, threshold):  # "less than GST" (2.3.1); a quantile includes the pairs at it
        return d <= threshold if quantiles else d < threshold

    sdm_pairs = sdm_similar(s, labels, sst, below)
    similar = sdm_pairs if sdm else ~np.eye(n, dtype=bool)
    # CONE-1 breaks ties of |S_i - S_l| with it, CONE-3 orders by it (E-7)
    random_key = None if gdm else rng.random((n, n))
    cands: list[tuple[float, float, int, int, int]] = []
    judged = close = 0
    for i in range(n - 1):
        others = np.nonzero(similar[i, i + 1:])[0] + i + 1
        if len(others) == 0:
            continue
        diff = diffs[i, others]
        judged += diff.size
        close += int(np.count_nonzero(below(diff, gst)))
        if gdm:
            for k, j in zip(*np.nonzero(below(diff, gst))):
                cands.append((float(diff[k, j]), 0.0, i, int(others[k]), int(j)))
        else:
            for l in others:
                if sdm:
                    key = (abs(float(s[i]) - float(s[l])), float(random_key[i, l]))
                else:
                    key = (float(random_key[i, l]), 0.0)
                cands.extend(key + (i, int(l), j) for j in range(u))
    partner = np.full((n, u), -1, dtype=np.int64)
    for _, _, i, l, j in sorted(cands):
        if partner[i, j] < 0 and partner[l, j] < 0:
            partner[i, j], partner[l, j] = l, i
    pairs = n * (n - 1) // 2
    metrics = {"sdm_similar": float(np.triu(sdm_pairs, 1).sum()) / pairs if pairs else None,
               "gdm_similar": close / judged if judged else None,
               "gst_distance": float(gst), "sst_distance": float(sst)}  # the thresholds as distances
    return partner, metrics
