"""The report's figures: Figures 6-9 (task performance per method, and of CONE's ablations) and
the chart of the specializations that emerged (5.2)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gacc_ros.analysis.report.results import ABLATIONS, ENV_GROUPS, LESIONED, SHOWN_GROUPS, placed_mean, env_key
from gacc_ros.analysis.report.summaries import spec_table
from gacc_ros.io.atomic import write_atomic

COLORS = {"ccga": "#1f77b4", "mesp": "#ff7f0e", "cone": "#2ca02c", "cone-1": "#9467bd", "cone-2": "#8c564b",
          "cone-3": "#e377c2", LESIONED: "#7f7f7f"}


def _bars(ax, runs, envs, team, names, paper_rows=None, paper_idx=None):
    width = 0.8 / max(1, len(names))
    x = np.arange(len(envs))
    for k, ds in enumerate(names):
        ms = [placed_mean(runs, ds, e, team) for e in envs]
        mean = [m[0] if m else np.nan for m in ms]
        sd = [m[1] if m else 0 for m in ms]
        ax.bar(x + (k - (len(names) - 1) / 2) * width, mean, width, yerr=sd, capsize=2, color=COLORS.get(ds),
               label=("lesioned CONE" if ds == LESIONED else ds.upper()))
        if paper_rows and paper_idx is not None:
            pv = [paper_rows.get(str(e), {}).get(ds, [np.nan, np.nan])[paper_idx] for e in envs]
            ax.plot(x + (k - (len(names) - 1) / 2) * width, pv, "o", mfc="none", mec=COLORS.get(ds), ms=6)
    caps = [next((r["max_placeable"] for r in runs if r["env"] == e), np.nan) for e in envs]
    ax.plot(x, caps, "k_", ms=18, label="most placeable per epoch")
    ax.set_xticks(x, [f"env {e}" for e in envs])
    ax.set_ylabel("blocks placed in correct sequence (per epoch)")
    ax.legend(fontsize=7)


def _save(fig, out: Path, name: str) -> str:
    """Write and close a figure; its file name."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    write_atomic(out / name, lambda fh: fig.savefig(fh, format="png", dpi=110))
    plt.close(fig)
    return name


def figures(runs: list[dict], out: Path, paper: dict, ref: list[dict] | None = None) -> list[str]:
    """Figures 6-9 and the specializations chart; `ref` (reference_cells.load): the best
    hand-written team of each cell drawn beside the methods."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    made = []
    envs = sorted({r["env"] for r in runs}, key=env_key)
    teams = sorted({r["team"] for r in runs})
    prow = (paper or {}).get("table6", {}).get("rows", {})
    for n in teams:
        present = {r["dataset"] for r in runs if r["team"] == n}  # a figure draws only what ran at this size
        idx = 0 if n <= 75 else 1  # the paper's nearest team size: 50 (Figure 6) or 100 (Figure 7)
        names = [m for m in ("ccga", "mesp", "cone") if m in present]
        if names:
            fig, ax = plt.subplots(figsize=(max(5, 1.4 * len(envs) + 2), 4))
            _bars(ax, runs, envs, n, names, prow, idx)
            best = [max((r["placed"] for r in ref or () if r["env"] == e and r["team"] == n), default=np.nan)
                    for e in envs]
            if not np.all(np.isnan(best)):
                ax.plot(np.arange(len(envs)), best, "_", color="0.45", ms=22, mew=2.5, linestyle="none",
                        label="best hand-written team")
                ax.legend(fontsize=7)
            ax.set_title(f"Figures 6/7: test-phase task performance, team {n}\n"
                         f"(bars: ours, mean +- SD over runs; circles: paper, team {(50, 100)[idx]})", fontsize=9)
            made.append(_save(fig, out, f"figure6-7_methods_team{n}.png"))
        names = [m for m in ("cone",) + ABLATIONS if m in present]
        # only the environments the ablations ran in: elsewhere a panel would hold CONE alone
        ablated = [e for e in envs if any(r["env"] == e and r["team"] == n and r["dataset"] in ABLATIONS for r in runs)]
        if len(names) > 1 and ablated:
            fig, ax = plt.subplots(figsize=(max(6.5, 1.4 * len(ablated) + 4), 4))
            _bars(ax, runs, ablated, n, names)
            ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)  # clear of the bars
            ax.set_title(f"Figures 8/9: CONE and its ablations, team {n}, mean +- SD over runs\n"
                         f"(CONE-1: without GDM, CONE-2: without SDM, CONE-3: without both)", fontsize=9)
            made.append(_save(fig, out, f"figure8-9_ablations_team{n}.png"))
    recs, _ = spec_table(runs)
    if recs:
        made.append(_specialization_figure(runs, recs, out))
    return made


def _display_name(dataset: str) -> str:
    return "lesioned CONE" if dataset == LESIONED else dataset.upper()


def _envs_ran(runs: list[dict], dataset: str, group: str) -> str:
    """The environments of a data set's environment group that have runs, e.g. '4, 6, 9, 10'."""
    members = dict(ENV_GROUPS)[group]
    return ", ".join(sorted({r["env"] for r in runs if r["dataset"] == dataset and r["env"] in members}, key=env_key))


def _specialization_figure(runs: list[dict], recs: list[dict], out: Path) -> str:
    """The fraction of fittest teams with each specialization, per data set: only the
    specializations some team shows get a bar and a legend entry; the others are named."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 4))
    labels = [f"{_display_name(r['dataset'])}\nenv{'s' if ',' in _envs_ran(runs, r['dataset'], r['envs']) else ''} "
              f"{_envs_ran(runs, r['dataset'], r['envs'])}" for r in recs]
    x = np.arange(len(recs))
    groups = SHOWN_GROUPS[:-1]
    shown = [g for g in groups if any(r[g] > 0 for r in recs)] or list(groups[:1])
    w = 0.8 / len(shown)
    colours = dict(zip(groups, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    for k, g in enumerate(shown):
        ax.bar(x + (k - (len(shown) - 1) / 2) * w, [r[g] for r in recs], w, label=g, color=colours.get(g))
    ax.set_xticks(x, labels, fontsize=8)
    ax.set_ylabel("fraction of teams")
    ax.set_ylim(0, 1.05)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)  # beside, not over, the bars
    absent = [g for g in groups if g not in shown]
    none = f"; no team had a {', '.join(absent)} robot" if absent else ""
    ax.set_title(f"Specializations that emerged (5.2): fraction of fittest teams with >= 1 such robot{none}", fontsize=9)
    return _save(fig, out, "figure_specialization.png")
