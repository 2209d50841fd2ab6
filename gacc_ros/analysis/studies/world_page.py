"""The page `gacc study` writes: the world study's measurements (world_study.json, .md and
cone_metrics.png) and the reference strategies' table (reference.csv, .md); docs/interpretations.md
I-3b, I-9a, I-17, I-22."""

from __future__ import annotations

import json
from pathlib import Path

from gacc_ros.analysis.run_pictures import metrics_figure
from gacc_ros.analysis.studies import world_study as ws
from gacc_ros.analysis.writers import csv_text, md_table
from gacc_ros.io.atomic import write_atomic


def _three(v) -> str:
    return "-" if v is None else f"{v:.3f}" if isinstance(v, float) else str(v)


def _table(rows: list[dict], cols: list[str]) -> str:
    """rows as a markdown table of `cols`, floats to 3 places, without its last newline."""
    return md_table(cols, [[r.get(c) for c in cols] for r in rows], fmt=_three)[:-1]


def write_reference(out: Path, rows: list[dict], lifetimes: int, epochs: int, iterations: int,
                    drop_reading: int) -> str:
    """Write OUT/reference.csv and OUT/reference.md for the rows of world_study.reference; return
    the markdown section (reference.md keeps its conditions in its title)."""
    write_atomic(out / "reference.csv", csv_text(rows, ws.REFERENCE_COLS).encode())
    md = [f"## Reference strategies ({lifetimes} lifetimes of {epochs} x {iterations} iterations, "
          f"seeds 0-{lifetimes - 1}, drop reading {drop_reading})", "",
          "Blocks placed per epoch by hand-written teams (placed_sd: over lifetimes; drops and grips inside the zone "
          "per epoch; capacity: the most a perfect team can place).", ""]
    md += [f"- {name}: {what}" for name, what in ws.REFERENCE.items()] + [""]
    md += [_table(rows, ws.REFERENCE_COLS), ""]
    write_atomic(out / "reference.md", "\n".join([md[0].replace("## ", "# ", 1)] + md[1:]).encode())
    return "\n".join(md)


def write_world_study(out: Path, data: dict, env: str, robots: int, command: str, reference_md: str) -> Path:
    """Write OUT/world_study.json (`data`: reachability, rule_binding, s_distribution and
    metric_logs), cone_metrics.png where there are logs, and world_study.md; its path."""
    write_atomic(out / "world_study.json", json.dumps(data, indent=1).encode())
    logs = data["metric_logs"]
    if logs:
        metrics_figure(logs, out / "cone_metrics.png")
    md = _measurements_md(data, env, robots, command)
    if logs:
        md += ["## CONE's metrics per generation", "", "![CONE metrics](cone_metrics.png)", ""]
        summary = [{"run": name, "generations": len(rows), "GST moves": ws.moves([r["gst"] for r in rows]),
                    "SST moves": ws.moves([r["sst"] for r in rows]),
                    "SDM fraction in (0, 1)": sum(1 for r in rows if r["sdm_similar"] not in (None, 0.0, 1.0)),
                    "inter children (mean)": sum(r["inter"] for r in rows) / max(len(rows), 1)}
                   for name, rows in logs.items()]
        md += [_table(summary, list(summary[0])), ""]
    md += [reference_md, ""]
    write_atomic(out / "world_study.md", "\n".join(md).encode())
    return out / "world_study.md"


def _measurements_md(data: dict, env: str, robots: int, command: str) -> list[str]:
    """The page's head and its reachability, assembly rule and S sections."""
    reach, binding, dist = data["reachability"], data["rule_binding"], data["s_distribution"]
    return [f"# Can specialization emerge? (env {env}, {robots} robots, 2 x 1000 iterations)", "",
            f"Made by `{command}`; numbers in world_study.json.", "",
            "## Reaching type B (I-9a)", "",
            "reached_b: the share of robots that reach both B settings of Table 4 by their own actions "
            "(type_choice 1: one B light action; 0: a B light action and a B gripper action); initial_light 1: "
            "every robot starts on A, 3: on A or B at random (today's default, I-7a); carried_b: robots that "
            "ever carried a B block.", "",
            _table(reach, ["source", "type_choice", "initial_light", "robots", "reached_b", "light_action_a",
                           "carried_b", "fitness"]), "",
            "## Does the assembly rule bind? (I-3b)", "",
            "The heuristic team of 6.2 (it retries a refused block every iteration), blocks placed per epoch and "
            "refused placement attempts per epoch; rule 0 = local pairs (the old reading), 1 = sequence.", "",
            _table(binding, ["env", "rule", "controller", "placed", "placed_sd", "refused_per_epoch", "refused_share",
                             "capacity", "blocks", "table6_lesioned_50"]), "",
            "## S and labels (I-17)", "",
            _table([{**r, "labels": ", ".join(f"{k} {v:.2f}" for k, v in sorted(r["labels"].items(),
                                                                              key=lambda kv: -kv[1]))}
                    for r in dist], ["controller", "reading", "S_mean", "S_q10", "S_median", "S_q90", "specialised",
                                     "labels"]), ""]
