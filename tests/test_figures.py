"""The report's and the study's figures say what they show: the specialization chart names the
environments that ran and shows only the specializations some team has, Figures 8/9 draw only
the environments the ablations ran in, and cone_metrics.png labels its axes and spells out
its acronyms. The figures are drawn from the committed paper-length results."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import pytest

from gacc_ros.analysis.studies import world_study as ws
from gacc_ros.analysis.report.make import make_report
from gacc_ros.analysis.run_pictures import metrics_figure

pytestmark = [pytest.mark.fast]

RESULTS = Path(__file__).resolve().parents[1] / "docs" / "results" / "paper_length"


@pytest.fixture
def kept(monkeypatch):
    """Every figure drawn while the test runs, by its suptitle-less first axes' title."""
    monkeypatch.setattr(plt, "close", lambda *a, **k: None)
    plt.close("all")
    yield lambda: [plt.figure(n) for n in plt.get_fignums()]
    for n in plt.get_fignums():
        plt.figure(n).clear()
    monkeypatch.undo()
    plt.close("all")


def _named(figs, start: str):
    found = [f for f in figs if f.axes and f.axes[0].get_title().startswith(start)]
    assert len(found) == 1, [f.axes[0].get_title() for f in figs if f.axes]
    return found[0].axes[0]


def test_the_report_figures_show_only_what_ran(kept, tmp_path):
    make_report(RESULTS, tmp_path)
    figs = kept()
    spec = _named(figs, "Specializations that emerged")
    ticks = [t.get_text() for t in spec.get_xticklabels()]
    assert "CONE\nenvs 4, 6, 9, 10" in ticks and "CONE-1\nenv 9" in ticks and "lesioned CONE\nenvs 4, 6, 9, 10" in ticks
    assert not any("4-10" in t or "cone_lesioned" in t for t in ticks), ticks
    legend = [t.get_text() for t in spec.get_legend().get_texts()]
    heights = {label: max(b.get_height() for b in c) for label, c in zip(legend, spec.containers)}
    assert all(h > 0 for h in heights.values()), heights  # every colour in the legend is on the chart
    ablations = _named(figs, "Figures 8/9")
    assert [t.get_text() for t in ablations.get_xticklabels()] == ["env 9"]


def test_cone_metrics_labels_its_axes_and_spells_out_its_acronyms(kept, tmp_path):
    log = ws.metric_log(RESULTS / "runs" / "cone" / "env9" / "team20" / "run00" / "generations.jsonl")
    metrics_figure({"cone": log}, tmp_path / "cone_metrics.png")
    (fig,) = kept()
    assert all(ax.get_ylabel() for ax in fig.axes)
    titles = " ".join(ax.get_title() for ax in fig.axes)
    assert "specialization distance metric (SDM" in titles and "genotype distance metric (GDM" in titles
