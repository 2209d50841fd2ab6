"""The one reader of a run's generations.jsonl (evolution.rundir.read_log), used by the kept-run
check, the report and `gacc study --runs`: what it takes and the line it names for what it refuses."""

from __future__ import annotations

import pytest

from gacc_ros.errors import ConfigError
from gacc_ros.evolution.rundir import read_log

pytestmark = [pytest.mark.fast]


def _log(tmp_path, *lines: str):
    path = tmp_path / "generations.jsonl"
    path.write_text("".join(line + "\n" for line in lines))
    return path


@pytest.mark.parametrize("first", [0, 1])  # CONE numbers its first generation 0, CCGA and MESP 1
def test_a_whole_log_is_read_in_order(tmp_path, first):
    rows = read_log(_log(tmp_path, *(f'{{"generation": {first + k}, "best": {k}.5}}' for k in range(3))))
    assert [r["generation"] for r in rows] == [first, first + 1, first + 2] and rows[2]["best"] == 2.5


@pytest.mark.parametrize("lines, message", [
    (['{"generation": 0}', '{"generation": 2}'], "line 2: 'generation' is 2, expected 1"),
    (['{"generation": true}'], "line 1: 'generation' is True, expected 0 or 1"),
    (['{"generation": 0}', '{"generation": 1, "be'], "line 2 is not JSON"),
    (['[0]'], "line 1 is not a JSON object"),
    (['{"generation": 0, "best": NaN}'], "line 1: NaN is not a finite number"),
    (['{"generation": 0, "best": 1e999}'], "line 1: 'best' must be a finite number or null, got inf"),
    (['{"generation": 0, "best": "70"}'], "line 1: 'best' must be a finite number or null, got '70'"),
])
def test_a_damaged_log_is_one_line_naming_the_line(tmp_path, lines, message):
    with pytest.raises(ConfigError, match="generations.jsonl: " + message.replace("(", r"\(")):
        read_log(_log(tmp_path, *lines), numbers=("best",))


def test_a_run_still_going_loses_only_the_line_a_kill_cut_short(tmp_path):
    rows = read_log(_log(tmp_path, '{"generation": 0}', '{"generation": 1}', '{"generation": 2, "be'), strict=False)
    assert [r["generation"] for r in rows] == [0, 1]
