"""The committed reports are what `gacc report` makes of the committed runs today: every table,
figure and report.md of docs/results/*/report is rewritten from its grid's folder and compared
byte for byte, so a results page never quotes a report that the code no longer makes."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from gacc_ros.analysis.report.make import make_report

pytestmark = [pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[1]
REPORTS = sorted(p.parent for p in (ROOT / "docs" / "results").glob("*/report/report.md"))


def test_there_are_committed_reports_to_check():
    assert {p.parent.name for p in REPORTS} >= {"paper_length", "ten_epochs", "team50"}


@pytest.mark.parametrize("report", REPORTS, ids=[p.parent.name for p in REPORTS])
def test_a_committed_report_is_remade_byte_for_byte(report, tmp_path, monkeypatch):
    made_by = re.search(r"Made by:\n\n```\n(.+)\n```", (report / "report.md").read_text())
    assert made_by, f"{report}/report.md does not say which command made it"
    monkeypatch.chdir(ROOT)  # the report names its source folder as the command gave it
    make_report(report.parent.relative_to(ROOT), tmp_path, command=made_by.group(1))
    committed = sorted(p.name for p in report.iterdir())
    assert sorted(p.name for p in tmp_path.iterdir()) == committed
    changed = [name for name in committed if (tmp_path / name).read_bytes() != (report / name).read_bytes()]
    assert not changed, f"{report.relative_to(ROOT)}: remade differently: {changed}"
