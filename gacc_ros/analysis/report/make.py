"""`gacc report`'s one entry: read and check every input, then write the tables, the figures and
report.md (the module docstring of gacc_ros.analysis.report lists the files)."""

from __future__ import annotations

import dataclasses
import json
from collections import defaultdict
from pathlib import Path

import numpy as np

from gacc_ros.analysis.report.figures import figures
from gacc_ros.analysis.report.findings import findings, paired_view
from gacc_ros.analysis.report.results import (ABLATIONS, MAIN, PAPER, env_key, incomplete_cells, load_results,
                                              normality, run_table, significance)
from gacc_ros.analysis.report.summaries import dynamics_table, label_table, projection_md, spec_table, table6
from gacc_ros.analysis.studies import reference_cells
from gacc_ros.analysis.studies.world_study import REFERENCE
from gacc_ros.analysis.writers import md_table, write_csv
from gacc_ros.errors import ConfigError
from gacc_ros.io.atomic import write_atomic
from gacc_ros.params import load_yaml


def _json_input(path, what: str, kind: type):
    from gacc_ros.validation.files import read_text

    try:
        data = json.loads(read_text(path, what))
    except (ValueError, RecursionError):
        raise ConfigError(f"{path}: {what} is not valid JSON") from None
    if not isinstance(data, kind) or (kind is list and not all(isinstance(r, dict) and isinstance(r.get("name"), str)
                                                              for r in data)):
        raise ConfigError(f"{path}: {what} is not a JSON {'list of named records' if kind is list else 'mapping'}")
    return data


@dataclasses.dataclass
class _Report:
    """Everything the report says, read, checked and computed before anything is written."""
    results: Path
    grid_cfg: dict | None
    rows: list[dict]
    runs: list[dict]
    paper: dict
    bench: list[dict] | None
    ref_path: Path
    ref: list[dict] | None
    dyn: list[dict]
    dyn_md: str
    sig: list[dict]
    norm: list[dict]
    t6: list[dict]
    t6_md: str
    found: list[tuple]
    found_paired: list[tuple] | None
    bench_md: str | None


def make_report(results: str | Path, out: str | Path, paper_path: str | Path | None = None,
                bench_path: str | Path | None = None, command: str | None = None) -> Path:
    """Read and check every input, then write the tables, the figures and report.md into `out`."""
    rep = _read(Path(results), paper_path, bench_path)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    tables = _write_tables(rep, out)
    figs = figures(rep.runs, out, rep.paper, rep.ref)
    if rep.bench is not None:
        write_atomic(out / "bench_experiment.json", json.dumps(rep.bench, indent=1) + "\n")
    md = (_head_md(rep, command) + _findings_md(rep) + _table6_md(rep, out) + _figures_and_tests_md(figs, tables)
          + _dynamics_md(rep, out) + _cost_md(rep))
    write_atomic(out / "report.md", "\n".join(md))
    return out / "report.md"


def _read(results: Path, paper_path, bench_path) -> _Report:
    """Every input read and checked, and every table computed, before anything is written."""
    from gacc_ros.analysis.kept import check_grid

    grid_file = results.parent / "grid.json" if results.is_file() else results / "grid.json"
    grid_cfg = check_grid(_json_input(grid_file, "grid file", dict), str(grid_file)) if grid_file.exists() else None
    rows = load_results(results, grid_cfg)  # every input is read and checked before anything is written
    paper = load_yaml(paper_path or PAPER)
    bench = _json_input(bench_path, "benchmark file", list) if bench_path else None
    ref_path = (results.parent if results.is_file() else results) / reference_cells.FILE
    ref = reference_cells.load(ref_path) if ref_path.exists() else None
    runs = run_table(rows)
    dyn, dyn_md = dynamics_table(results.parent if results.is_file() else results, runs)  # read before writing
    sig = significance(rows, runs)
    norm = normality(rows, runs)
    try:
        t6, t6_md = table6(runs, paper)
        found = findings(runs, sig, norm, paper)
        paired = paired_view(sig)
        found_paired = findings(runs, paired, norm, paper) if paired else None
        bench_md = projection_md(bench) if bench else None
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as exc:
        if paper_path is None and bench_path is None:
            raise
        raise ConfigError(f"{paper_path or bench_path}: not in the format gacc report reads "
                          f"({type(exc).__name__}: {exc})") from None
    return _Report(results, grid_cfg, rows, runs, paper, bench, ref_path, ref, dyn, dyn_md, sig, norm, t6, t6_md, found,
                   found_paired, bench_md)


def _write_tables(rep: _Report, out: Path) -> dict[str, str]:
    """The CSV and markdown tables beside report.md; their markdown by name."""
    runs, rows, sig = rep.runs, rep.rows, rep.sig
    sp, sp_md = spec_table(runs, rep.paper)
    lab, lab_md = label_table(rows)
    write_csv(out / "labels.csv", lab)
    write_csv(out / "table6.csv", rep.t6)
    write_atomic(out / "table6.md", rep.t6_md)
    write_csv(out / "significance.csv", sig)
    write_csv(out / "normality.csv", rep.norm)
    write_csv(out / "specialization.csv", sp)
    write_atomic(out / "specialization.md", sp_md)
    write_csv(out / "runs.csv", runs)
    sig_md = _significance_md(sig)
    write_atomic(out / "significance.md", sig_md)
    return {"significance": sig_md, "specialization": sp_md, "labels": lab_md}


def _significance_md(sig: list[dict]) -> str:
    """The run-level tests as a markdown table."""
    sig_run = [r for r in sig if r["unit"] == "run"]
    sig_md = md_table(["family", "env", "team", "a", "b", "n a", "n b", "mean a", "mean b", "t", "p", "m",
                       "p Bonferroni", "significant", "higher", "pairs", "p paired", "p paired Bonferroni",
                       "significant paired"],
                      [[r["family"], r["env"], r["team"], r["a"], r["b"], r["n_a"], r["n_b"], r["mean_a"], r["mean_b"],
                        r["t"], r["p"], r["bonferroni_m"], r["p_bonferroni"], "yes" if r["significant"] else "no",
                        r["higher"], r.get("n_pairs", 0), r.get("p_paired"), r.get("p_paired_bonferroni"),
                        "-" if r.get("n_pairs", 0) < 2 else "yes" if r["significant_paired"] else "no"]
                       for r in sig_run])
    return sig_md


def _head_md(rep: _Report, command: str | None) -> list[str]:
    """The title, how it was made, what it reads, and the grid's scale beside the paper's."""
    results, rows, runs, grid_cfg = rep.results, rep.rows, rep.runs, rep.grid_cfg
    md = ["# Reproduction report: CONE vs CCGA/MESP on GACC (sections 5 and 6)\n"]
    if command:
        md.append(f"Made by:\n\n```\n{command}\n```\n")
    md.append(f"Source table: `{results}` ({len(rows)} rows, {len({(r['dataset'], r['env'], r['team'], r['run']) for r in runs})} "
              f"test phases).\n")
    gens = sorted({(r["generations"], r["epochs"], r["iterations"]) for r in runs if r["generations"] is not None})
    if gens:
        md.append("Runs of " + "; ".join(f"{g} generations of {e} x {i}-iteration lifetimes" for g, e, i in gens)
                  + " (`runs.csv` gives each run's).\n")
    missing = incomplete_cells(runs, grid_cfg)
    if missing:
        md.append(f"**Incomplete grid**: {len(missing)} cell(s) have fewer finished runs than grid.json plans; "
                  "their statistics use the runs there: "
                  + "; ".join(f"{m} env {e} team {t}: {k} of {n}" for m, e, t, k, n in missing) + ".\n")
    return md + (_scale_md(grid_cfg) if grid_cfg else [])


def _scale_md(grid_cfg: dict) -> list[str]:
    p = grid_cfg["params"]
    md = ["## Scale\n"]
    blocks = grid_cfg.get("cells") or [[grid_cfg["methods"], grid_cfg["envs"], grid_cfg["teams"], grid_cfg["runs"]]]
    shape = " + ".join(f"{', '.join(m)} x environments {', '.join(e)} x teams {', '.join(map(str, n))} x {r} runs"
                       for m, e, n, r in blocks)
    md.append(f"Grid `{grid_cfg['name']}`: {shape}; budget "
              f"{('genotypes', 'lifetimes')[int(p.get('budget', 0))]} (E-12a); "
              f"{('team', 'individual', 'provenance')[int(p.get('credit', p.get('individual_credit', 1)))]} credit (E-16, E-17); "
              f"{p['generations']} generations; "
              f"{p['genotypes_per_population'] or '10000 / team'} genotypes per population; lifetimes of "
              f"{p['epochs']} epochs x {p['iterations']} iterations; {grid_cfg['test_lifetimes']} test lifetimes; "
              f"lesion on {', '.join(grid_cfg['lesion_methods']) or 'none'}; shaping "
              f"{'off' if not grid_cfg['shaping'] else json.dumps(grid_cfg['shaping'])}; grid seed {grid_cfg['seed']}.\n")
    md.append("Paper: CCGA, MESP, CONE and CONE-1/2/3 x environments 1-10 x teams 50, 100 x 20 runs; 100 "
              "generations; 200 / 100 genotypes per population (Table 1); lifetimes of 10 epochs x 1000 "
              "iterations; 100 test lifetimes.\n")
    return md


def _findings_md(rep: _Report) -> list[str]:
    """The paper's findings against ours, by unpaired and by paired tests."""
    md = ["## The paper's findings against ours\n"]
    md.append("Statistics on run-level data sets (each value: a run's mean over its test lifetimes), two-sided "
              "Student's t-tests, Bonferroni at 0.95 with m = the comparisons in the (environment, team, family) cell. "
              "The last column: the same verdict by paired t-tests, runs matched by run seed (the same seeds and "
              "test layouts for every method of a cell in a paired grid; `-`: no pairs in this grid).\n")
    by_paired = {f[0]: f[3] for f in rep.found_paired or ()}
    md.append(md_table(["finding", "paper", "ours", "verdict", "verdict, paired by seed"],
                       [list(f) + [by_paired.get(f[0], "-") if f[0] != "Normality (KS)" else "-"] for f in rep.found]))
    return md


def _table6_md(rep: _Report, out: Path) -> list[str]:
    """Table 6 beside the paper's, and the hand-written reference strategies beside each cell
    (reference_cells.csv written) where the grid has a reference table."""
    md = ["\n## Table 6: blocks placed per epoch, ours beside the paper's\n"]
    md.append("Ours: mean over runs of the test-phase mean; the paper's A / B are teams 50 / 100. "
              "`max/epoch` is the most blocks a perfect team can place (gacc_ros.task.capacity).\n")
    md.append(rep.t6_md)
    if not rep.ref:
        return md
    ref_recs, ref_md = reference_cells.table(rep.ref, rep.runs, env_key)
    write_csv(out / "reference_cells.csv", ref_recs)
    md.append("\n## The hand-written reference strategies beside each cell\n")
    md.append(f"Blocks placed per epoch in the same environment and team size: the evolved methods' test-phase "
              f"means (as in Table 6) beside hand-written teams (`{rep.ref_path}`, made by `gacc study "
              f"--reference-only`; the strategies: gacc_ros/analysis/studies/world_study.py REFERENCE). A ratio well "
              f"above 1 says the world rewards a behaviour that evolution did not find.\n")
    md += [f"- {name}: {what}" for name, what in REFERENCE.items()]
    md.append("")
    md.append(ref_md.rstrip("\n"))  # the next section brings its own blank line
    return md


def _figures_and_tests_md(figs: list[str], tables: dict[str, str]) -> list[str]:
    """The figures, the run-level tests, the specializations and the label distribution."""
    md = ["\n## Figures\n"]
    md += [f"![{f}]({f})\n" for f in figs]
    md.append("\n## Significance (run level)\n")
    md.append(tables["significance"])
    md.append("\nThe lifetime-level tests (n = runs x lifetimes) are in `significance.csv` (unit = lifetime); "
              "normality per data set in `normality.csv`.\n")
    md.append("\n## Specializations (5.2)\n")
    md.append("Fraction of the fittest teams with at least one robot of each specialization over the test phase "
              "(label rules: gacc_ros/core/specialization.py, gacc_ros/analysis/protocol/test_phase.py).\n")
    md.append(tables["specialization"])
    md.append("\nThe label distribution: share of a fittest team's robots with each label in a test lifetime "
              "(mean over lifetimes and runs; `labels.csv`).\n")
    md.append(tables["labels"])
    return md


def _dynamics_md(rep: _Report, out: Path) -> list[str]:
    """How each cell's evolutions went (dynamics.csv written), where run folders are there."""
    if not rep.dyn:
        return []
    write_csv(out / "dynamics.csv", rep.dyn)
    md = ["\n## Evolution dynamics (2.3, 2.4)\n"]
    md.append("Training fitness of the fittest team at the first and last generation, its climb per generation "
              "over the last 10 (the slope; still rising means the runs stopped early), the share of children "
              "made by inter-population recombination, the mean fraction of candidate sub-population pairs the "
              "GDM and of population pairs the SDM judged similar, and the share of generations where that "
              "fraction lay inside (0.1, 0.9) (the metric passes some pairs and refuses others), GST and SST "
              "moves up and down per run, the mean S of the fittest controllers, the distinct labels and "
              "specialised controllers among them (CONE), and the blocks dropped per lifetime in training "
              "(where the log has them) and by the fittest team in its test phase (means over runs; "
              "`dynamics.csv`; analysis/studies/dynamics.py).\n")
    md.append(rep.dyn_md)
    return md


def _cost_md(rep: _Report) -> list[str]:
    """What this grid's runs cost, and the projection of the paper's grid from a benchmark file."""
    per_method = defaultdict(list)
    for r in rep.runs:
        if r["dataset"] in MAIN + ABLATIONS:
            per_method[r["dataset"]].append(r)
    md = ["\n## Cost of this grid\n"]
    md.append(md_table(["method", "runs", "mean evolution s/run", "mean s/generation", "mean best training fitness"],
                       [[m, len(v), float(np.mean([r["evolve_seconds"] for r in v])),
                         float(np.mean([r["seconds_per_generation"] for r in v])),
                         float(np.mean([r["best_fitness"] for r in v]))] for m, v in sorted(per_method.items())]))
    if rep.bench is not None:
        md.append("\n## Projected wall time of the paper's full grid\n")
        md.append(rep.bench_md)
    return md
