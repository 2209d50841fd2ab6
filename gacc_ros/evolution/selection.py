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
  ordered by |S_i - S_l|; without the SDM (CONE-2) every population pair is a candidate;
  without both (CONE-3) inter-population recombination is unregulated: candidate population
  pairs come in a random order. MESP has no inter-population recombination at all.
"""

from __future__ import annotations

import numpy as np

from gacc_ros.core.specialization import NON_SPECIALISED


def sdm_similar(s: np.ndarray, labels: np.ndarray, sst: float) -> np.ndarray:
    """(n, n) bool: behaviourally similar pairs (2.3.2 conditions 1 and 2); diagonal False."""
    s = np.asarray(s, dtype=np.float64)
    labels = np.asarray(labels)
    close = np.abs(s[:, None] - s[None, :]) < sst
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


def select_partners(elites: np.ndarray, s: np.ndarray, labels: np.ndarray, gst: float, sst: float,
                    gdm: bool, sdm: bool, rng: np.random.Generator) -> np.ndarray:
    """(n, u) int: partner population of sub-population (i, j) for recombination, -1 = within."""
    n, u = elites.shape[:2]
    similar = sdm_similar(s, labels, sst) if sdm else ~np.eye(n, dtype=bool)
    random_key = None if (gdm or sdm) else rng.random((n, n))  # CONE-3 only draws here
    cands: list[tuple[float, int, int, int]] = []
    for i in range(n - 1):
        others = np.nonzero(similar[i, i + 1:])[0] + i + 1
        if len(others) == 0:
            continue
        if gdm:
            diff = gdm_differences(elites, i, others)
            for k, j in zip(*np.nonzero(diff < gst)):
                cands.append((float(diff[k, j]), i, int(others[k]), int(j)))
        else:
            for l in others:
                key = abs(float(s[i]) - float(s[l])) if sdm else float(random_key[i, l])
                cands.extend((key, i, int(l), j) for j in range(u))
    partner = np.full((n, u), -1, dtype=np.int64)
    for _, i, l, j in sorted(cands):
        if partner[i, j] < 0 and partner[l, j] < 0:
            partner[i, j], partner[l, j] = l, i
    return partner
