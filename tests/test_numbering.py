"""Generations are numbered from 1 wherever a user reads them: the progress line, `gacc info`,
the titles of `gacc render` and the exported weights' metadata (the generation they come from)."""

from __future__ import annotations

import json
import re

import pytest

from gacc_ros.cli import main

pytestmark = [pytest.mark.fast]


def test_console_info_render_and_export_count_generations_alike(tmp_path, capsys):
    run = tmp_path / "run"
    assert main(["evolve", "--method", "cone", "--env", "1", "--team", "2", "--generations", "3", "--population", "4",
                 "--epochs", "1", "--iterations", "20", "--record-every", "2", "--out", str(run)]) == 0
    console = [int(g) for g in re.findall(r"gen (\d+)/3", capsys.readouterr().err)]
    assert console == [1, 2, 3]
    assert main(["info", str(run / "bag")]) == 0
    assert "(first 1, last 3)" in capsys.readouterr().out
    assert main(["export", str(run), "--out", str(tmp_path / "team.json")]) == 0
    assert json.loads((tmp_path / "team.json").read_text())["meta"]["generation"] == 3
    assert main(["render", str(run / "bag"), "--out", str(tmp_path / "a.png"), "--lifetime", "1"]) == 0
    assert "generation 3's fittest team" in capsys.readouterr().out  # recorded: the first and the third


def test_generation_log_and_bag_count_from_one(tmp_path):
    run = tmp_path / "run"
    assert main(["evolve", "--method", "ccga", "--env", "1", "--team", "2", "--generations", "3", "--population", "4",
                 "--epochs", "1", "--iterations", "20", "--record-every", "2", "--out", str(run), "--quiet"]) == 0
    log = [json.loads(line) for line in (run / "generations.jsonl").read_text().splitlines()]
    assert [r["generation"] for r in log] == [1, 2, 3]
    from gacc_ros.io.bag_reader import read_messages
    from gacc_ros.interface.topics import LIFETIME, SUMMARY

    assert [int(m.generation) for *_, m in read_messages(run / "bag", topics=[SUMMARY])] == [1, 2, 3]
    assert sorted({int(m.generation) for *_, m in read_messages(run / "bag", topics=[LIFETIME])}) == [1, 3]


def _as_written_numbering_from_zero(run):
    """Rewrite a run directory as gacc_ros wrote it before generations counted from 1."""
    import numpy as np

    ck = dict(np.load(run / "checkpoint.npz", allow_pickle=False))
    record = json.loads(str(ck["run"]))
    record.pop("format_version")
    for s in record["log"]:
        s["generation"] -= 1
    ck["run"] = np.array(json.dumps(record))
    np.savez(run / "checkpoint.npz", **ck)
    rows = [json.loads(line) for line in (run / "generations.jsonl").read_text().splitlines()]
    (run / "generations.jsonl").write_text("".join(json.dumps({**r, "generation": r["generation"] - 1}) + "\n"
                                                   for r in rows))


def test_a_run_written_numbering_from_zero_resumes_renumbered(tmp_path):
    args = ["--method", "cone", "--env", "1", "--team", "2", "--population", "4", "--epochs", "1",
            "--iterations", "20", "--no-bag", "--quiet"]
    whole, part = tmp_path / "whole", tmp_path / "part"
    assert main(["evolve", *args, "--generations", "3", "--out", str(whole)]) == 0
    assert main(["evolve", *args, "--generations", "2", "--out", str(part)]) == 0
    _as_written_numbering_from_zero(part)
    assert main(["evolve", "--resume", str(part), "--generations", "3", "--quiet"]) == 0
    strip = lambda p: [{k: v for k, v in json.loads(x).items() if k != "seconds"}  # noqa: E731
                       for x in (p / "generations.jsonl").read_text().splitlines()]
    assert [r["generation"] for r in strip(part)] == [1, 2, 3]
    assert strip(part) == strip(whole)


def test_the_demo_names_the_generations_as_the_log_counts_them(tmp_path, capsys, monkeypatch):
    from gacc_ros.analysis.run_pictures import arena_title
    from gacc_ros.cli import demo
    from gacc_ros.interface.topics import LIFETIME
    from gacc_ros.io.bag_reader import read_messages

    monkeypatch.setitem(demo.DEFAULT, "params", {"epochs": 1, "iterations": 20, "genotypes_per_population": 4})
    out = tmp_path / "demo"
    assert main(["demo", "--out", str(out), "--generations", "8", "--workers", "1"]) == 0
    log = [json.loads(line) for line in (out / "generations.jsonl").read_text().splitlines()]
    best = max(log, key=lambda g: g["best_ever"])  # the first generation that reached the fittest
    assert f"(found in generation {best['generation']}; " in capsys.readouterr().out
    recorded = sorted({int(m.generation) for *_, m in read_messages(out / "bag", topics=[LIFETIME])})
    assert recorded == [1, 3, 5, 7, 8]  # every 8 // 4 = 2 generations from the first, and the last
    assert json.loads((out / "best_team.json").read_text())["meta"]["found_in_generation"] == best["generation"]
    assert arena_title(best["generation"], 1.0, 2).startswith(f"the run's fittest team (found in generation "
                                                                   f"{best['generation']}")
