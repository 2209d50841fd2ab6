"""`make bench`: run every benchmarks/bench_*.py, write benchmarks/out/<name>.json, print a table.

    python benchmarks/run.py            # all of them
    python benchmarks/run.py bag world  # only bench_bag.py and bench_world.py

Each bench_<name>.py defines `run() -> list[dict]`, records of the form
{"name": str, "value": number, "unit": str, ...conditions} (conditions such as robots, env,
batch, processes). benchmarks/out/<name>.json holds that list as JSON. A benchmark that
raises or returns malformed records is reported and makes the exit status 1; the others
still run.
"""

from __future__ import annotations

import importlib.util
import json
import math
import sys
import time
import traceback
from numbers import Real
from pathlib import Path

HERE = Path(__file__).resolve().parent
OUT = HERE / "out"


def discover(selected: list[str]) -> list[Path]:
    files = sorted(HERE.glob("bench_*.py"))
    if selected:
        known = {f.stem.removeprefix("bench_"): f for f in files}
        unknown = [s for s in selected if s not in known]
        if unknown:
            raise SystemExit(f"bench: unknown benchmark(s) {', '.join(unknown)}; have: {', '.join(known) or 'none'}")
        files = [known[s] for s in selected]
    return files


def check(records: object) -> list[dict]:
    if not isinstance(records, list):
        raise TypeError(f"run() returned {type(records).__name__}, not a list of records")
    for i, rec in enumerate(records):
        if not isinstance(rec, dict):
            raise TypeError(f"record {i} is {type(rec).__name__}, not a dict")
        missing = [k for k in ("name", "value", "unit") if k not in rec]
        if missing:
            raise TypeError(f"record {i} lacks {', '.join(missing)}")
        if not isinstance(rec["name"], str) or not isinstance(rec["unit"], str):
            raise TypeError(f"record {i}: name and unit must be strings")
        if not isinstance(rec["value"], Real) or isinstance(rec["value"], bool) or not math.isfinite(rec["value"]):
            raise TypeError(f"record {i} ({rec['name']}): value {rec['value']!r} is not a finite number")
    json.dumps(records)  # raises on anything JSON cannot hold
    return records


def run_one(path: Path) -> list[dict]:
    spec = importlib.util.spec_from_file_location(f"bench_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    if not callable(getattr(module, "run", None)):
        raise TypeError(f"{path.name} has no run() function")
    return check(module.run())


def fmt(value: float) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def table(rows: list[tuple[str, dict]]) -> str:
    body = [(bench, r["name"], fmt(r["value"]), r["unit"],
             " ".join(f"{k}={v}" for k, v in r.items() if k not in ("name", "value", "unit")))
            for bench, r in rows]
    head = ("bench", "name", "value", "unit", "conditions")
    widths = [max(len(x) for x in col) for col in zip(head, *body)] if body else [len(h) for h in head]
    line = lambda cells: "  ".join(c.ljust(w) if i != 2 else c.rjust(w)  # noqa: E731
                                   for i, (c, w) in enumerate(zip(cells, widths))).rstrip()
    return "\n".join([line(head), line(["-" * w for w in widths])] + [line(r) for r in body])


def main(argv: list[str]) -> int:
    files = discover(argv)
    if not files:
        print("bench: no benchmarks/bench_*.py yet")
        return 0
    OUT.mkdir(exist_ok=True)
    rows: list[tuple[str, dict]] = []
    failed: list[str] = []
    for path in files:
        name = path.stem.removeprefix("bench_")
        print(f"bench: {name} ...", flush=True)
        start = time.perf_counter()
        try:
            records = run_one(path)
        except Exception as exc:  # report and go on with the others
            traceback.print_exc()
            print(f"bench: {name} FAILED: {type(exc).__name__}: {exc}", file=sys.stderr)
            failed.append(name)
            continue
        (OUT / f"{name}.json").write_text(json.dumps(records, indent=2) + "\n")
        print(f"bench: {name}: {len(records)} records in {time.perf_counter() - start:.1f} s "
              f"-> {(OUT / f'{name}.json').relative_to(HERE.parent)}", flush=True)
        rows += [(name, r) for r in records]
    print()
    print(table(rows))
    if failed:
        print(f"\nbench: failed: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
