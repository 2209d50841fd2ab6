"""Section 5's statistics: the values are scipy's, and the Bonferroni factor is the number of comparisons."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats as st

from gacc_ros.analysis import stats

pytestmark = [pytest.mark.fast]


def test_ttest_is_scipys_student_t():
    a = [8.0, 9.0, 7.0, 8.5, 9.5, 7.5]
    b = [5.0, 6.0, 5.5, 4.5, 6.5, 5.0]
    res = stats.ttest("cone", a, "ccga", b)
    ref = st.ttest_ind(a, b, equal_var=True)
    assert res.t == pytest.approx(float(ref.statistic), rel=1e-12)
    assert res.p == pytest.approx(float(ref.pvalue), rel=1e-12)
    # by hand: pooled-variance t with n_a + n_b - 2 degrees of freedom
    x, y = np.array(a), np.array(b)
    sp = math.sqrt(((len(x) - 1) * x.var(ddof=1) + (len(y) - 1) * y.var(ddof=1)) / (len(x) + len(y) - 2))
    t = (x.mean() - y.mean()) / (sp * math.sqrt(1 / len(x) + 1 / len(y)))
    assert res.t == pytest.approx(t, rel=1e-12)
    assert res.p == pytest.approx(2 * st.t.sf(abs(t), len(x) + len(y) - 2), rel=1e-10)
    assert (res.mean_a, res.mean_b, res.n_a, res.n_b) == (pytest.approx(x.mean()), pytest.approx(y.mean()), 6, 6)


def test_ttest_of_identical_constant_samples_is_no_difference():
    res = stats.ttest("a", [0, 0, 0], "b", [0, 0, 0])
    assert math.isnan(res.t) and res.p == 1.0
    assert stats.ttest("a", [1, 1, 1], "b", [0, 0, 0]).p == 0.0


def test_normality_matches_scipy_kstest_on_standardised_data():
    x = np.random.default_rng(3).normal(5.0, 2.0, size=40)
    res = stats.normality(x)
    z = (x - x.mean()) / x.std(ddof=1)
    ref = st.kstest(z, "norm")
    assert res.ks_statistic == pytest.approx(float(ref.statistic), rel=1e-12)
    assert res.ks_p == pytest.approx(float(ref.pvalue), rel=1e-12)
    gof = st.goodness_of_fit(st.norm, x, statistic="ks", n_mc_samples=999, rng=np.random.default_rng(0))
    assert res.lilliefors_p == pytest.approx(float(gof.pvalue))
    assert res.normal is True and res.n == 40


def test_normality_rejects_clearly_non_normal_data():
    x = np.r_[np.zeros(30), np.ones(30) * 10]  # two spikes
    res = stats.normality(x)
    assert res.normal is False and res.lilliefors_p < 0.05


def test_normality_not_testable_on_tiny_or_constant_sets():
    assert stats.normality([1.0, 2.0]).normal is None
    assert stats.normality([3.0] * 10).normal is None


def test_bonferroni_factor_is_the_number_of_comparisons():
    p = [0.01, 0.02, 0.04]
    adj, sig, m = stats.bonferroni(p)
    assert m == 3
    np.testing.assert_allclose(adj, [0.03, 0.06, 0.12])
    assert sig.tolist() == [True, False, False]  # 0.05 / 3 = 0.0167
    adj, sig, m = stats.bonferroni([0.5, 0.9])
    assert adj.tolist() == [1.0, 1.0] and m == 2
    adj, sig, m = stats.bonferroni([0.01, float("nan")])
    assert m == 2 and sig.tolist() == [True, False]


def test_compare_per_cell_and_over_the_whole_table():
    rng = np.random.default_rng(0)
    cell = lambda shift: {"ccga": rng.normal(0, 1, 20), "mesp": rng.normal(0, 1, 20),  # noqa: E731
                          "cone": rng.normal(shift, 1, 20)}
    groups = {("4", 50): cell(3.0), ("10", 50): cell(3.0)}
    pairs = [("ccga", "mesp"), ("ccga", "cone"), ("mesp", "cone"), ("cone", "cone-1")]  # cone-1 absent: skipped
    rows = stats.compare(groups, pairs)
    assert len(rows) == 6 and all(r["bonferroni_m"] == 3 for r in rows)
    for r in rows:
        ref = st.ttest_ind(groups[r["cell"]][r["a"]], groups[r["cell"]][r["b"]])
        assert r["p"] == pytest.approx(float(ref.pvalue), rel=1e-12)
        assert r["p_bonferroni"] == pytest.approx(min(1.0, 3 * r["p"]))
        assert r["significant"] == (r["p"] < 0.05 / 3)
    assert all(r["significant"] and r["higher"] == "cone" for r in rows if "cone" in (r["a"], r["b"]))
    rows_all = stats.compare(groups, pairs, family="all")
    assert all(r["bonferroni_m"] == 6 for r in rows_all)
    with pytest.raises(ValueError):
        stats.compare(groups, pairs, family="everything")


def test_paired_ttest_is_scipys_ttest_rel_over_shared_keys():
    a = {"s1": 8.0, "s2": 9.0, "s3": 7.0, "s4": 8.5, "only_a": 100.0}
    b = {"s1": 5.0, "s2": 6.5, "s3": 5.5, "s4": 4.5, "only_b": -100.0}
    res = stats.paired_ttest(a, b)
    ref = st.ttest_rel([8.0, 9.0, 7.0, 8.5], [5.0, 6.5, 5.5, 4.5])
    assert res.n_pairs == 4 and res.mean_diff == pytest.approx(2.75)
    assert res.t == pytest.approx(float(ref.statistic), rel=1e-12) and res.p == pytest.approx(float(ref.pvalue), rel=1e-12)
    # by hand: the one-sample t of the differences
    d = np.array([3.0, 2.5, 1.5, 4.0])
    assert res.t == pytest.approx(d.mean() / (d.std(ddof=1) / math.sqrt(4)), rel=1e-12)
    assert math.isnan(stats.paired_ttest({"x": 1.0}, {"x": 2.0}).p)  # one pair is no test
    assert stats.paired_ttest({"x": 1.0, "y": 2.0}, {"x": 1.0, "y": 2.0}).p == 1.0  # every difference 0


def test_compare_gives_the_paired_test_where_values_are_keyed():
    x = [8.0, 9.0, 7.0, 8.5, 9.5, 7.5]
    y = [v - 0.5 + 0.01 * k for k, v in enumerate(x)]  # the same runs, a little lower: paired shows it
    groups = {("4", 20): {"cone": x, "ccga": y, "mesp": [1.0, 2.0, 3.0]}}
    keyed = {("4", 20): {"cone": dict(enumerate(x)), "ccga": dict(enumerate(y))}}  # mesp: no pairs
    rows = stats.compare(groups, [("ccga", "cone"), ("mesp", "cone")], keyed=keyed)
    ccga, mesp = rows
    assert ccga["p"] > 0.05 and ccga["p_paired"] < 1e-6 and ccga["n_pairs"] == 6
    assert ccga["p_paired_bonferroni"] == pytest.approx(min(1.0, 2 * ccga["p_paired"]))  # m = 2 in the cell
    assert ccga["significant_paired"] and ccga["higher_paired"] == "cone" and not ccga["significant"]
    assert "p_paired" not in mesp and mesp["bonferroni_m"] == 2
