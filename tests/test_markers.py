"""Every test file declares its tier where its tests are, so a renamed file or test keeps it.

The static check reads each tests/test_*.py: its module-level `pytestmark` names exactly one of
`pytest.mark.fast` and `pytest.mark.slow`, and a test's own tier marker differs from its file's
(else it says nothing). The collection check runs pytest on small files in a scratch folder with
this folder's conftest.py: a test's own tier wins over its file's, and a file that declares no
tier, or both, stops the collection with one line.
"""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

pytestmark = [pytest.mark.fast]

TESTS = Path(__file__).resolve().parent
ROOT = TESTS.parent
TIERS = ("fast", "slow")


def _marks(node: ast.AST) -> list[str]:
    """The names X of every `pytest.mark.X` inside node."""
    return [n.attr for n in ast.walk(node) if isinstance(n, ast.Attribute) and isinstance(n.value, ast.Attribute)
            and n.value.attr == "mark" and isinstance(n.value.value, ast.Name) and n.value.value.id == "pytest"]


def problems(name: str, source: str) -> list[str]:
    """What is wrong with the tier declarations of the test file `name` whose text is source."""
    tree = ast.parse(source)
    declared = []
    for node in tree.body:
        targets = node.targets if isinstance(node, ast.Assign) else [getattr(node, "target", None)]
        if any(isinstance(t, ast.Name) and t.id == "pytestmark" for t in targets):
            declared += [m for m in _marks(node.value) if m in TIERS]
    if len(declared) != 1:
        return [f"{name}: its pytestmark declares {' and '.join(declared) or 'no tier'}; "
                f"declare one of pytest.mark.fast and pytest.mark.slow"]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            own = [m for d in node.decorator_list for m in _marks(d) if m in TIERS]
            if declared[0] in own:
                out.append(f"{name}: {node.name} repeats its file's tier ({declared[0]})")
    return out


def test_every_test_file_declares_one_tier():
    files = sorted(TESTS.glob("test_*.py"))
    assert len(files) > 50
    found = [p for path in files for p in problems(path.name, path.read_text())]
    assert found == []


@pytest.mark.parametrize("source, expected", [
    ("import pytest\n", "its pytestmark declares no tier"),
    ("import pytest\npytestmark = [pytest.mark.ros]\n", "its pytestmark declares no tier"),
    ("import pytest\npytestmark = [pytest.mark.fast, pytest.mark.slow]\n", "declares fast and slow"),
    ("import pytest\npytestmark = [pytest.mark.slow]\n\n@pytest.mark.slow\ndef test_a():\n    pass\n",
     "test_a repeats its file's tier (slow)"),
])
def test_the_check_names_what_is_wrong(source, expected):
    found = problems("test_x.py", source)
    assert len(found) == 1 and expected in found[0]


def test_the_check_accepts_one_tier_and_a_slow_test_in_a_fast_file():
    source = ("import pytest\npytestmark = [pytest.mark.fast, pytest.mark.ros]\n\n"
              "@pytest.mark.slow\n@pytest.mark.parametrize('k', [1, 2])\ndef test_a(k):\n    pass\n")
    assert problems("test_x.py", source) == []


MIXED = """
    import pytest

    pytestmark = [pytest.mark.fast]


    def test_quick():
        pass


    @pytest.mark.slow
    @pytest.mark.parametrize("k", [1, 2])
    def test_long(k):
        pass
"""


def _collect(tmp_path: Path, files: dict[str, str], *args: str) -> subprocess.CompletedProcess:
    shutil.copy(TESTS / "conftest.py", tmp_path / "conftest.py")
    shutil.copy(ROOT / "setup.cfg", tmp_path / "setup.cfg")
    for name, text in files.items():
        (tmp_path / name).write_text(textwrap.dedent(text))
    return subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider",
                           "--rootdir", str(tmp_path), "-c", str(tmp_path / "setup.cfg"), str(tmp_path), *args],
                          capture_output=True, text=True, cwd=tmp_path, timeout=300)


def _selected(result: subprocess.CompletedProcess) -> set[str]:
    assert result.returncode == 0, result.stdout + result.stderr
    return {line.split("::", 1)[1] for line in result.stdout.splitlines() if "::" in line}


def test_a_tests_own_tier_wins_over_its_files(tmp_path):
    files = {"test_mixed.py": MIXED}
    assert _selected(_collect(tmp_path, files, "-m", "not slow")) == {"test_quick"}
    assert _selected(_collect(tmp_path, files, "-m", "fast")) == {"test_quick"}
    assert _selected(_collect(tmp_path, files, "-m", "slow")) == {"test_long[1]", "test_long[2]"}


@pytest.mark.parametrize("mark, expected", [("", "test_bare.py declares no tier"),
                                            ("pytestmark = [pytest.mark.fast, pytest.mark.slow]",
                                             "marked both fast and slow")])
def test_a_file_without_one_tier_stops_the_collection(tmp_path, mark, expected):
    bare = f"import pytest\n{mark}\n\ndef test_a():\n    pass\n"
    result = _collect(tmp_path, {"test_mixed.py": MIXED, "test_bare.py": bare})
    assert result.returncode == pytest.ExitCode.USAGE_ERROR
    assert expected in result.stderr
