"""Imports run one way, down the layers that docs/architecture.md states (a layering contract).

The checker reads every import statement in gacc_ros/ (function-level ones included) and
reports each that reaches a package of its own layer or of a layer above. It is shown to
fail on a deliberately added upward import in a copy of the tree.
"""

from __future__ import annotations

import ast
import re
import shutil
from pathlib import Path

import pytest

pytestmark = [pytest.mark.fast]

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "gacc_ros"
DOC = ROOT / "docs" / "architecture.md"

def layers(doc: Path = DOC) -> dict[str, int]:
    """package -> layer number, from the rows of the layer table in docs/architecture.md."""
    text = doc.read_text()
    table = text[text.index("<!-- layers:"):]
    out = {}
    for line in table.splitlines()[1:]:
        if not line.startswith("|"):
            if out:
                break
            continue
        cells = [c.strip() for c in line.strip("|").split("|")]
        if cells[0].isdigit():
            for name in re.findall(r"`([\w.]+)`", cells[1]):
                out[name] = int(cells[0])
    return out


def within(name: str, order: dict[str, int]) -> str:
    """The package of the table a dotted module name (below gacc_ros) belongs to: the longest
    prefix the table names (analysis.report.make -> analysis.report), else its first part."""
    parts = name.split(".")
    for k in range(len(parts), 0, -1):
        if ".".join(parts[:k]) in order:
            return ".".join(parts[:k])
    return parts[0]


def package_of(path: Path, root: Path, order: dict[str, int] | None = None) -> str | None:
    """The package of the layer table a file belongs to (a subpackage where the table names
    one, as analysis.protocol); None for gacc_ros/__init__.py."""
    rel = path.relative_to(root)
    if len(rel.parts) == 1:
        return None if rel.stem == "__init__" else rel.stem
    return within(".".join(rel.parts[:-1]), layers() if order is None else order)


def imported_modules(tree: ast.AST):
    """(line, dotted name below gacc_ros) of every import in a module; for `from X import y`,
    X.y (y may be a module or a name in X)."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [f"{node.module}.{a.name}" for a in node.names]
        else:
            continue
        for name in names:
            parts = name.split(".")
            if parts[0] == "gacc_ros" and len(parts) > 1:
                yield node.lineno, ".".join(parts[1:])


def upward_imports(root: Path, order: dict[str, int]) -> list[tuple[str, int, str]]:
    """(file relative to root, line, imported package) of every import that does not run down."""
    bad = []
    for path in sorted(root.rglob("*.py")):
        own = package_of(path, root, order)
        if own is None:
            continue
        for line, name in imported_modules(ast.parse(path.read_text(), str(path))):
            target = within(name, order)
            if target == own or target not in order:
                continue  # its own package; a name that is no package (__version__)
            if order[target] >= order[own]:
                bad.append((path.relative_to(root).as_posix(), line, target))
    return bad


def test_every_package_has_a_layer():
    order = layers()
    found = {package_of(p, PACKAGE) for p in PACKAGE.rglob("*.py")} - {None}
    assert sorted(found - set(order)) == []


def test_imports_run_down():
    bad = upward_imports(PACKAGE, layers())
    assert bad == [], "imports that run up the layers of docs/architecture.md"


@pytest.mark.parametrize("line, where, target", [
    ("from gacc_ros.evolution import registry", "world/state.py", "evolution"),  # world -> evolution
    ("    from gacc_ros.nodes.entry import run_node", "evaluation/batch.py", "nodes"),  # inside a function
    ("import gacc_ros.interface.topics", "io/atomic.py", "interface"),  # same layer
    ("from gacc_ros.analysis.report import make", "analysis/studies/roles.py", "analysis.report"),  # a subpackage above
    ("from gacc_ros.analysis.studies.roles import role_fractions", "analysis/protocol/lesion.py",
     "analysis.studies"),  # a subpackage of the same layer
    ("from gacc_ros.analysis import protocol", "analysis/stats.py", "analysis.protocol"),  # named in its parent
])
def test_an_added_upward_import_fails(tmp_path, line, where, target):
    copy = tmp_path / "gacc_ros"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    before = upward_imports(copy, layers())
    path = copy / where
    if line.startswith(" "):
        path.write_text(path.read_text() + "\n\ndef _added():\n" + line + "\n")
    else:
        path.write_text(path.read_text() + "\n" + line + "\n")
    added = [b for b in upward_imports(copy, layers()) if b not in before]
    assert [(f, t) for f, _, t in added] == [(where, target)]



def top_level_imports(path: Path) -> set[str]:
    """Top-level modules a file imports (function-level imports included)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.add(node.module.split(".")[0])
    return out


def test_only_the_live_view_imports_the_foxglove_sdk():
    # the core (task, world, control, evaluation, evolution) loads without it; the view needs no ROS
    users = {package_of(p, PACKAGE) for p in PACKAGE.rglob("*.py") if "foxglove" in top_level_imports(p)}
    assert users == {"view"}
    assert not [p.name for p in (PACKAGE / "view").glob("*.py") if "rclpy" in top_level_imports(p)]


def test_only_the_bag_reader_decodes_by_a_schema():
    # one decoder of a message by its ros2msg schema (bag_reader.schema_decoder), not a copy per user
    users = sorted(p.relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("*.py")
                   if "mcap_ros2" in top_level_imports(p))
    assert users == ["io/bag_reader.py"]


def test_the_readme_layout_and_documentation_tables_match_the_tree():
    readme = (ROOT / "README.md").read_text()
    layout = readme[readme.index("## Layout"):]
    listed = set(re.findall(r"gacc_ros/([\w/]+)/", layout)) | set(re.findall(r"(?:^|, )(\w+)/", layout, re.M))
    packages = {p.parent.relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("__init__.py")} - {"."}
    assert sorted(packages - listed) == [], "packages the README's Layout does not list"
    assert sorted(listed - packages) == [], "the README's Layout lists packages that do not exist"
    docs = {p.relative_to(ROOT).as_posix() for p in (ROOT / "docs").glob("*.md")}
    table = readme[readme.index("## Documentation"):readme.index("## Setup")]
    assert sorted(docs - set(re.findall(r"\((docs/[\w.]+\.md)\)", table))) == [], "docs the README's table omits"
