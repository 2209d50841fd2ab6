"""What the repository holds: no tool output committed, docs and comments that state what is
true now (no dates, no issue numbers: history goes into CHANGELOG.md), and a config for the
paper's own scale."""

from __future__ import annotations

import ast
import io
import re
import subprocess
import tokenize
from pathlib import Path

import pytest

from gacc_ros.experiment import grid

pytestmark = [pytest.mark.fast]

ROOT = Path(__file__).resolve().parents[1]
DIARY = re.compile(r"\b20\d\d-\d\d(-\d\d)?\b|\bissues? \d+|#\d+\b", re.IGNORECASE)
CODE_DIRS = ("gacc_ros", "scripts", "benchmarks", "tests")


def prose(source: str) -> list[tuple[int, str]]:
    """(line, text) of each comment and docstring of a Python source."""
    out = [(tok.start[0], tok.string) for tok in tokenize.generate_tokens(io.StringIO(source).readline)
           if tok.type == tokenize.COMMENT]
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            doc = ast.get_docstring(node, clean=False)
            if doc:
                out.append((node.body[0].lineno, doc))
    return out


def diary(name: str, texts: list[tuple[int, str]]) -> list[str]:
    return [f"{name}:{line}: {m.group(0)!r}" for line, text in texts for m in DIARY.finditer(text)]


def test_no_tool_output_is_committed():
    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    assert not [p for p in tracked if Path(p).name in (".coverage", ".pytest_cache") or p.endswith(".pyc")]
    ignored = subprocess.run(["git", "check-ignore", ".coverage"], cwd=ROOT, capture_output=True, text=True)
    assert ignored.returncode == 0, "a new .coverage would be committed"


def test_docs_and_comments_carry_no_dates_or_issue_numbers():
    found = [hit for doc in sorted((ROOT / "docs").glob("*.md"))
             for hit in diary(f"docs/{doc.name}", list(enumerate(doc.read_text().splitlines(), 1)))]
    for folder in CODE_DIRS:
        for path in sorted((ROOT / folder).rglob("*.py")):
            found += diary(str(path.relative_to(ROOT)), prose(path.read_text()))
    assert found == []


def test_the_diary_check_reads_comments_and_docstrings_only():
    source = '''"""Fixed in issue 12."""\nX = "2026-12-16"  # until 2026-12-16\ndef f():\n    """See #7."""\n'''
    assert [hit.split(": ", 1)[1] for hit in diary("m.py", prose(source))] == ["'2026-12-16'", "'issue 12'", "'#7'"]


def test_the_paper_scale_grid_is_the_papers():
    cfg = grid.load_config(ROOT / "config" / "experiment_paper_scale.yaml")
    assert tuple(cfg.teams) == (50,) and cfg.params["epochs"] == 10 and cfg.params["iterations"] == 1000
    assert cfg.params["generations"] == 100 and len(cfg.specs()) == 6 * 10 * 20


def test_ci_starts_from_an_empty_kernel_cache_compiled_before_the_tests():
    script = (ROOT / ".ci" / "run").read_text()
    steps = [line.strip() for line in script.splitlines() if line.strip() and not line.lstrip().startswith("#")]
    at = lambda text: next(k for k, line in enumerate(steps) if text in line)  # noqa: E731
    assert 'NUMBA_CACHE_DIR="$(mktemp -d' in script and "export NUMBA_CACHE_DIR" in script
    assert at("export NUMBA_CACHE_DIR") < at("gacc compile") < at("make test")
