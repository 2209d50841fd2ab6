"""Genetic operators shared by CONE, MESP and CCGA (sections 2.3.1, 2.4 steps 5-6, 4.4).

All functions are pure given a numpy Generator, so a run is fixed by its seed.
"""

from __future__ import annotations

import numpy as np


def burst_mutation(genes: np.ndarray, rng: np.random.Generator, prob: float, scale: float,
                   gene_range: float) -> np.ndarray:
    """Burst mutation (Gomez 2003; 2.4 step 6, 4.4): each gene, with probability `prob`, gets
    Cauchy(0, scale) noise added; genes are then clipped to [-gene_range, gene_range] (Table 1).

    The mask is drawn before the noise over the whole array, so the draw count (and the
    stream) does not depend on how many genes mutate.
    """
    genes = np.asarray(genes, dtype=np.float64)
    mask = rng.random(genes.shape) < prob
    noise = scale * rng.standard_cauchy(genes.shape)
    return np.clip(np.where(mask, genes + noise, genes), -gene_range, gene_range)


def one_point_crossover(a: np.ndarray, b: np.ndarray, cut: int) -> tuple[np.ndarray, np.ndarray]:
    """One-point crossover (Eiben and Smith 2003; Table 1 'single point'): genes [0, cut)
    come from one parent and [cut, L) from the other; the two complementary children."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.shape != b.shape or not 0 < cut < a.shape[-1]:
        raise ValueError(f"cut {cut} must lie inside genotypes of length {a.shape[-1]}")
    return np.concatenate([a[:cut], b[cut:]]), np.concatenate([b[:cut], a[cut:]])


def random_cut(rng: np.random.Generator, length: int) -> int:
    """A crossover point with at least one gene from each parent."""
    return int(rng.integers(1, length))


def rank_order(fitness: np.ndarray) -> np.ndarray:
    """Indices from fittest to least fit; ties keep index order (stable), so it is deterministic."""
    return np.argsort(-np.asarray(fitness, dtype=np.float64), kind="stable")


def rank_match(fitness_a: np.ndarray, fitness_b: np.ndarray) -> list[tuple[int, int]]:
    """2.4 step 5: rank both elite portions by fitness; genotypes of the same rank are paired.

    Returns (index in a, index in b) pairs, rank 0 (the fittest of each) first.
    """
    return list(zip(rank_order(fitness_a).tolist(), rank_order(fitness_b).tolist()))


def average_weight_difference(a: np.ndarray, b: np.ndarray) -> float:
    """GDM (2.3.1; Wineberg and Oppacher 2003): the mean absolute gene difference between the
    genotypes of two sets, averaged over every pair (one from each set). a (k, L), b (l, L)."""
    a = np.atleast_2d(np.asarray(a, dtype=np.float64))
    b = np.atleast_2d(np.asarray(b, dtype=np.float64))
    return float(np.abs(a[:, None, :] - b[None, :, :]).mean())


def elite_count(size: int, fraction: float) -> int:
    """The elite portion (Table 1: 20%) of a (sub-)population of `size`; at least one genotype,
    and at most size - 1 when size > 1 so that every generation breeds at least one child."""
    e = int(round(fraction * size))
    return max(1, min(e, size - 1 if size > 1 else 1))


def breed_within(elite: np.ndarray, n_children: int, rng: np.random.Generator) -> np.ndarray:
    """2.4 step 5, recombination *within* a (sub-)population: elite genotypes are selected in
    turn (rank order, cycling) and crossed one-point with another randomly chosen elite
    genotype; the child keeps the selected parent's head. elite (e, L), rank-ordered."""
    e, length = elite.shape
    children = np.empty((n_children, length))
    for c in range(n_children):
        i = c % e
        j = i if e == 1 else int((i + rng.integers(1, e)) % e)  # any other elite genotype
        children[c] = one_point_crossover(elite[i], elite[j], random_cut(rng, length))[0]
    return children


def breed_between(elite_a: np.ndarray, elite_b: np.ndarray, n_children: int,
                  rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """2.4 step 5, recombination *between* two similar sub-populations: same-rank elite
    genotypes are crossed (rank matching, cycling through the ranks); each cut gives two
    complementary children, one for each sub-population. Both elites (e, L) rank-ordered."""
    e = min(len(elite_a), len(elite_b))
    length = elite_a.shape[1]
    out_a = np.empty((n_children, length))
    out_b = np.empty((n_children, length))
    for c in range(n_children):
        r = c % e
        out_a[c], out_b[c] = one_point_crossover(elite_a[r], elite_b[r], random_cut(rng, length))
    return out_a, out_b
