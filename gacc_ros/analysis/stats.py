"""Section 5's statistics, from scipy (never hand-written tests).

- Normality per data set: Kolmogorov-Smirnov (scipy.stats.kstest) of the standardised data
  against N(0, 1). Standardising with the sample's own mean and SD makes the classic KS
  p-value conservative (Lilliefors' point), so we also give the Lilliefors p-value:
  scipy.stats.goodness_of_fit(norm, statistic='ks'), which re-estimates the parameters on
  Monte-Carlo samples. A data set with fewer than 3 values or zero variance is not tested.
- Independent (Student's, equal variances, as the paper's "independent t-test") two-sided
  t-tests between methods, per environment and team size: scipy.stats.ttest_ind.
- Paired two-sided t-tests (scipy.stats.ttest_rel) beside them, where the values of two data
  sets are matched by a key (the run seed: a paired grid gives every method of a cell the same
  run seeds and test layouts; the lesion is always paired with its unlesioned team). Only keys
  both data sets have are paired; fewer than 2 pairs is no test.
- Bonferroni correction at 0.95 confidence: with m comparisons in a family, a comparison is
  significant iff p < 0.05 / m; the adjusted p-value is min(1, m p). The family is by default
  one (environment, team size) cell (the paper: "for a given team size and environment"), or
  every comparison of the table (family='all'). m is recorded with every row.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Iterable, Mapping, Sequence

import numpy as np
from scipy import stats as st

ALPHA = 0.05  # 0.95 confidence


@dataclasses.dataclass(frozen=True)
class Normality:
    n: int
    ks_statistic: float
    ks_p: float  # kstest on standardised data (conservative)
    lilliefors_p: float  # goodness_of_fit(norm, 'ks'): parameters estimated (Lilliefors)
    normal: bool | None  # Lilliefors p >= alpha; None when not testable

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


def normality(data: Sequence[float], alpha: float = ALPHA, mc_samples: int = 999, seed: int = 0) -> Normality:
    """KS normality test of one data set (see the module docstring)."""
    x = np.asarray(data, dtype=np.float64).ravel()
    x = x[np.isfinite(x)]
    n = len(x)
    if n < 3 or float(np.std(x)) == 0.0:
        return Normality(n, math.nan, math.nan, math.nan, None)
    z = (x - x.mean()) / x.std(ddof=1)
    ks = st.kstest(z, "norm")
    gof = st.goodness_of_fit(st.norm, x, statistic="ks", n_mc_samples=mc_samples, rng=np.random.default_rng(seed))
    lp = float(gof.pvalue)
    return Normality(n, float(ks.statistic), float(ks.pvalue), lp, bool(lp >= alpha))


@dataclasses.dataclass(frozen=True)
class TTest:
    a: str
    b: str
    n_a: int
    n_b: int
    mean_a: float
    mean_b: float
    t: float
    p: float

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


def ttest(a_name: str, a: Sequence[float], b_name: str, b: Sequence[float]) -> TTest:
    """Two-sided independent Student's t-test (scipy.stats.ttest_ind, equal_var=True).

    Identical constant samples (e.g. both all zero) give t = nan, p = 1: no evidence of a difference.
    """
    x = np.asarray(a, dtype=np.float64)
    y = np.asarray(b, dtype=np.float64)
    if len(x) < 2 or len(y) < 2:
        t, p = math.nan, math.nan
    elif np.ptp(x) == 0 and np.ptp(y) == 0:  # both constant: t undefined
        t, p = math.nan, (1.0 if float(x[0]) == float(y[0]) else 0.0)
    else:
        res = st.ttest_ind(x, y, equal_var=True)
        t, p = float(res.statistic), float(res.pvalue)
    return TTest(a_name, b_name, len(x), len(y), float(x.mean()) if len(x) else math.nan,
                 float(y.mean()) if len(y) else math.nan, t, p)


@dataclasses.dataclass(frozen=True)
class PairedTTest:
    n_pairs: int
    mean_diff: float  # mean of a - b over the pairs
    t: float
    p: float


def paired_ttest(a: Mapping, b: Mapping) -> PairedTTest:
    """Two-sided paired t-test (scipy.stats.ttest_rel) over the keys a and b share.

    Identical differences (e.g. every pair equal) give t = nan and p = 1 when they are all 0,
    p = 0 otherwise, as ttest does for constant samples."""
    keys = sorted(set(a) & set(b), key=repr)
    x = np.asarray([a[k] for k in keys], dtype=np.float64)
    y = np.asarray([b[k] for k in keys], dtype=np.float64)
    d = x - y
    if len(d) < 2:
        return PairedTTest(len(d), float(d.mean()) if len(d) else math.nan, math.nan, math.nan)
    if np.ptp(d) == 0:
        return PairedTTest(len(d), float(d[0]), math.nan, 1.0 if float(d[0]) == 0.0 else 0.0)
    res = st.ttest_rel(x, y)
    return PairedTTest(len(d), float(d.mean()), float(res.statistic), float(res.pvalue))


def bonferroni(pvalues: Sequence[float], alpha: float = ALPHA) -> tuple[np.ndarray, np.ndarray, int]:
    """(adjusted p (m,), significant (m,) bool, m): p_adj = min(1, m p), significant iff p < alpha / m.

    m is the number of comparisons given, NaN p-values included (they still count as
    comparisons made, and are never significant)."""
    p = np.asarray(pvalues, dtype=np.float64)
    m = len(p)
    if m == 0:
        return p, np.zeros(0, dtype=bool), 0
    adj = np.minimum(1.0, p * m)
    sig = np.where(np.isnan(p), False, p < alpha / m)
    return adj, sig, m


def compare(groups: Mapping[tuple, Mapping[str, Sequence[float]]], pairs: Iterable[tuple[str, str]],
            family: str = "cell", alpha: float = ALPHA, keyed: Mapping | None = None) -> list[dict]:
    """t-tests of each (a, b) in `pairs` within each cell, Bonferroni-corrected.

    groups: cell key (e.g. (env, team)) -> data-set name -> values. Pairs whose data sets are
    not both in a cell are skipped. family 'cell': m = comparisons made in the cell; 'all': m =
    comparisons made in the whole table. Returns one dict per comparison with cell, a, b,
    means, t, p, p_bonferroni, bonferroni_m, significant, higher. keyed: the same cells and
    data sets, each value under its pairing key (a data set whose keys are not one per value is
    left out); where both data sets of a comparison are there, also the paired test over their shared keys
    (n_pairs, mean_diff = mean of a - b, t_paired, p_paired, p_paired_bonferroni with the same m, significant_paired,
    higher_paired).
    """
    if family not in ("cell", "all"):
        raise ValueError("family must be 'cell' or 'all'")
    pairs = list(pairs)
    rows: list[dict] = []
    for cell, sets in groups.items():
        for a, b in pairs:
            if a in sets and b in sets:
                row = {"cell": cell, **ttest(a, sets[a], b, sets[b]).as_dict()}
                ka, kb = ((keyed or {}).get(cell) or {}).get(a), ((keyed or {}).get(cell) or {}).get(b)
                if ka is not None and kb is not None:
                    pt = paired_ttest(ka, kb)
                    row.update(n_pairs=pt.n_pairs, mean_diff=pt.mean_diff, t_paired=pt.t, p_paired=pt.p)
                rows.append(row)
    if family == "all":
        blocks = [rows]
    else:
        blocks = [[r for r in rows if r["cell"] == cell] for cell in groups]
    for block in blocks:
        adj, sig, m = bonferroni([r["p"] for r in block], alpha)
        for r, pa, s in zip(block, adj, sig):
            r["p_bonferroni"] = float(pa)
            r["bonferroni_m"] = m
            r["significant"] = bool(s)
            r["higher"] = (r["a"] if r["mean_a"] > r["mean_b"] else r["b"]) if s else ""
        paired = [r for r in block if "p_paired" in r]
        if paired:
            adj, sig, _ = bonferroni([r["p_paired"] for r in paired] + [math.nan] * (len(block) - len(paired)), alpha)
            for r, pa, s in zip(paired, adj, sig):
                r["p_paired_bonferroni"] = float(pa)
                r["significant_paired"] = bool(s)
                r["higher_paired"] = (r["a"] if r["mean_diff"] > 0 else r["b"]) if s else ""
    return rows

