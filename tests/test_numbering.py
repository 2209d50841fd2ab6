"""Generations are numbered from 1 wherever a user reads them: the progress line, `gacc info`,
the titles of `gacc render` and the exported weights' metadata (the generation they come from)."""

from __future__ import annotations

import json
import re

from gacc_ros.cli import main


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
