"""The one markdown-table writer and the one CSV writer of gacc's analyses and grids, so every
table gacc writes has one layout."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Callable, Iterable, Sequence

from gacc_ros.io.atomic import write_atomic


def cell(x, digits: int = 2) -> str:
    """A table cell: '-' for a missing value or NaN, a float to `digits` places (one under 1e-3
    in e notation), anything else as str."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if isinstance(x, float):
        return f"{x:.{digits}f}" if abs(x) >= 1e-3 or x == 0 else f"{x:.1e}"
    return str(x)


def md_table(headers: Sequence[str], body: Iterable[Sequence], fmt: Callable[[object], str] = cell) -> str:
    """A markdown table, every line ended by a newline; `fmt` writes each cell of the body."""
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(fmt(c) for c in row) + " |" for row in body]
    return "\n".join(lines) + "\n"


def csv_text(rows: list[dict], cols: Sequence[str] | None = None) -> str:
    """rows as CSV text with the columns `cols`, by default every key of any row in the order
    they first appear; a key a row lacks is an empty field. No rows and no columns: empty text."""
    if cols is None:
        cols = list(dict.fromkeys(k for r in rows for k in r))
    if not cols:
        return ""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(cols), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: r.get(k, "") for k in cols})
    return buf.getvalue()


def write_csv(path: str | Path, rows: list[dict], cols: Sequence[str] | None = None) -> None:
    """csv_text(rows, cols) written whole or not at all."""
    write_atomic(Path(path), csv_text(rows, cols))
