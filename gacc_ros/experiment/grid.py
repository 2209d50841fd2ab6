"""The experiment grid on Ray (sections 4, 5, 6): methods x environments x team sizes x runs.

Each run is one Ray task: evolve (gacc_ros.evolution.start.start_or_resume), then the test phase
of its fittest team (4.5), then, for the methods in `lesion_methods`, the lesion study (6.2)
on the same test seeds. A local Ray instance is started by default
(ray.init(num_cpus=..., include_dashboard=False)); `address` joins an existing cluster (every
node needs this package installed, and OUT on a shared filesystem for resuming killed runs;
finished runs' rows come back to the driver in any case).

Config (YAML; config/experiment_tiny.yaml, config/experiment_local.yaml)::

    name: tiny
    methods: [cone, mesp, ccga]          # any of gacc_ros.evolution.registry
    envs: ["1", "4"]                     # Table 3 environments
    teams: [4]                           # team sizes
    runs: 2                              # runs per (method, env, team)
    seed: 0                              # grid seed
    test_lifetimes: 100                  # 4.5
    lesion_methods: [cone]               # 6.2
    cpus_per_run: 1                      # Ray num_cpus per task = evaluation processes
    shaping: {generations: 10, population: 100, seed: 1}   # 4.2 once per grid; or null
    shaped: docs/results/x/shaped.json   # or: a shaped controller file as every run's start (no shaping)
    seeding: paired                      # every method of a cell gets the same run seeds (or per_method)
    results: docs/results/x              # each finished run's small files kept here (experiment/store.py)
    params: {generations: 20, epochs: 3, iterations: 500}  # Table 1 overrides (gacc_ros.params)

Paths in a config (`shaped`, `results`, `out`) are relative to the working directory: run
`gacc experiment` from the repository root.

Layout of OUT::

    grid.json                         the resolved config (a different grid in the same OUT is refused)
    shaping/shaped_controller.json    when shaping is on
    runs/<method>/env<E>/team<N>/run<R>/  checkpoint.npz, generations.jsonl, best_team.json,
                                      rows.csv, robots.csv, done.json (the marker, written last)
    results.csv                       ONE tidy table: a row per run, test lifetime and lesion state

Determinism: a run's seed is a pure function of (grid seed, env, team, run) with `seeding:
paired` (`paired_seed`: the methods of a cell share run seeds and test layouts), of (grid seed,
method, env, team, run) with `seeding: per_method` (`run_seed`, the grids before pairing);
evolution depends only on its seed, and test lifetimes on the run seed
(analysis.protocol.test_phase.testing_seeds), so a task gives the same rows on any worker, in any order.
Resuming: a run with a done.json that records this run is skipped (its files are not touched);
one with a checkpoint continues from it (start_or_resume); the rest start fresh. A
done.json that cannot be read, or that records another run, is not trusted: the run runs again,
and the driver says so.
"""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import hashlib
import io
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from gacc_ros import params as P
from gacc_ros.analysis.writers import csv_text, write_csv
from gacc_ros.io.atomic import write_atomic
from gacc_ros.errors import ConfigError
from gacc_ros.evolution.rundir import DONE as MARKER, ROBOTS, ROWS, read_done
from gacc_ros.seeds import sub_seed

RESULTS = "results.csv"
GRID_FILE = "grid.json"
SHAPING_DIR = "shaping"

KEYS = {"name", "methods", "envs", "teams", "runs", "seed", "test_lifetimes", "lesion_methods", "cpus_per_run",
        "shaping", "params", "out", "cells", "seeding", "shaped", "results"}
SEEDINGS = ("paired", "per_method")  # a config without `seeding` is paired; the committed older grids say per_method
CELL_KEYS = ("methods", "envs", "teams", "runs")  # what one entry of `cells` may set

RUN_COLUMNS = ["method", "env", "team", "run", "seed", "generations", "population", "epochs", "iterations",
               "budget", "credit", "lifetimes", "genotype_evaluations", "best_fitness", "evolve_seconds",
               "seconds_per_generation", "test_seconds", "max_placeable", "max_placeable_exact"]


def columns() -> list[str]:
    from gacc_ros.analysis.protocol.test_phase import CONSTRUCTOR_IDLE, GROUPS, LABEL_KEYS

    return (RUN_COLUMNS + ["lifetime", "test_seed", "lesioned", "n_lesioned", "placed", "placed_total", "drops",
                           "zone_drops", "zone_grips", "mean_S", "n_specialised"]
            + [f"n_{k}" for k in list(LABEL_KEYS.values()) + [CONSTRUCTOR_IDLE]]
            + [f"team_{g}" for g in GROUPS])


@dataclasses.dataclass(frozen=True)
class GridConfig:
    name: str
    methods: tuple[str, ...]
    envs: tuple[str, ...]
    teams: tuple[int, ...]
    runs: int
    seed: int
    test_lifetimes: int
    lesion_methods: tuple[str, ...]
    cpus_per_run: int
    shaping: dict | None
    params: dict  # the full, validated parameter set
    out: str | None = None
    # blocks of the grid: (methods, envs, teams, runs) each; by default the one full cross product
    cells: tuple = ()
    seeding: str = "paired"
    shaped: str | None = None  # a shaped controller file, every run's start (instead of `shaping`)
    results: str | None = None  # the folder that keeps each finished run's small files (experiment.store)

    def blocks(self) -> tuple:
        return self.cells or ((self.methods, self.envs, self.teams, self.runs),)

    def as_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d.pop("out")
        d.pop("results")  # where the small files are kept changes no result
        if not d["cells"]:
            d.pop("cells")  # grids written before cells existed keep their fingerprint
        if d["seeding"] == "per_method":
            d.pop("seeding")  # ... and so do grids written before pairing
        if d["shaped"] is None:
            d.pop("shaped")
        return json.loads(json.dumps(d))

    def run_seed(self, method: str, env: str, team: int, run: int) -> int:
        if self.seeding == "paired":
            return paired_seed(self.seed, env, team, run)
        return run_seed(self.seed, method, env, team, run)

    def specs(self) -> list["GridRun"]:
        """Every run, block by block in config order; a run two blocks share is listed once.
        Within a block, a paired grid lists run by run (run 0 of every method, then run 1, ...),
        so that the pairs finish together; a per-method grid lists method by method, as before."""
        seen, out = set(), []
        for methods, envs, teams, runs in self.blocks():
            if self.seeding == "paired":
                keys = [(m, e, n, r) for r in range(runs) for n in teams for e in envs for m in methods]
            else:
                keys = [(m, e, n, r) for m in methods for e in envs for n in teams for r in range(runs)]
            for m, e, n, r in keys:
                if (m, e, n, r) not in seen:
                    seen.add((m, e, n, r))
                    out.append(GridRun(m, e, n, r, self.run_seed(m, e, n, r)))
        return out


@dataclasses.dataclass(frozen=True)
class GridRun:
    """One run of the grid: its cell (method, env, team), its number in the cell and its seed;
    `execute_run` turns it into the evolution's evolution.start.RunSpec."""

    method: str
    env: str
    team: int
    run: int
    seed: int

    @property
    def key(self) -> str:
        return f"{self.method} env {self.env} team {self.team} run {self.run}"

    def directory(self, out: Path) -> Path:
        return Path(out) / "runs" / self.method / f"env{self.env}" / f"team{self.team}" / f"run{self.run:02d}"


def _hashed_seed(grid_seed: int, text: str) -> int:
    digest = hashlib.sha256(text.encode()).digest()
    words = [int(grid_seed)] + [int.from_bytes(digest[i:i + 4], "little") for i in range(0, 16, 4)]
    return sub_seed(*words)


def run_seed(grid_seed: int, method: str, env: str, team: int, run: int) -> int:
    """A run's seed with `seeding: per_method`: a pure function of the grid seed and (method,
    env, team, run), in [0, 2^62). The committed grids before pairing used it."""
    return _hashed_seed(grid_seed, f"{method}|{env}|{int(team)}|{int(run)}")


def paired_seed(grid_seed: int, env: str, team: int, run: int) -> int:
    """A run's seed with `seeding: paired`: the same for every method of an (env, team) cell, so
    run r of CONE and run r of CCGA evolve from one seed and meet the same test layouts
    (analysis.protocol.test_phase.testing_seeds) - the pairs of report's paired t-tests."""
    return _hashed_seed(grid_seed, f"paired|{env}|{int(team)}|{int(run)}")


def _list(raw: dict, key: str, where: str, kind=str) -> tuple:
    value = raw.get(key)
    if isinstance(value, (str, int)) and not isinstance(value, bool):
        value = [value]
    if not isinstance(value, list) or not value:
        raise ConfigError(f"{where}: '{key}' must be a non-empty list")
    try:
        out = tuple(kind(v) for v in value)
    except (TypeError, ValueError):
        raise ConfigError(f"{where}: '{key}' holds a value that is not {kind.__name__}") from None
    if len(set(out)) != len(out):
        raise ConfigError(f"{where}: '{key}' repeats a value")
    return out


def _int(raw: dict, key: str, where: str, default: int, low: int) -> int:
    value = raw.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise ConfigError(f"{where}: '{key}' must be a whole number >= {low}, got {value!r}")
    return value


def _name(raw: dict, where: str) -> str:
    """The grid's name names its default folder runs/<name>: one plain folder name, never a path."""
    name = raw.get("name", Path(where).stem)
    if not isinstance(name, (str, int)) or isinstance(name, bool):
        raise ConfigError(f"{where}: 'name' must be a folder name, got {name!r}")
    name = str(name)
    if name in ("", ".", "..") or any(c in name for c in "/\\\x00") or not name.isprintable():
        raise ConfigError(f"{where}: 'name' must be one plain folder name (no '/', not '..'), got {name!r}")
    return name


def _relative(raw: dict, key: str, where: str) -> str | None:
    """A path a config names that must stay inside the working directory (the repository)."""
    value = raw.get(key)
    if value is None:
        return None
    path = Path(value) if isinstance(value, str) and value and "\x00" not in value else None
    if path is None or path.is_absolute() or ".." in path.parts:
        raise ConfigError(f"{where}: '{key}' must be a relative path inside the repository (no '..'), got {value!r}")
    return str(path)


def _out(raw: dict, where: str) -> str | None:
    """The config's default --out: one path as text (a list would name a folder "['a', 'b']")."""
    value = raw.get("out")
    if value is None:
        return None
    if not isinstance(value, str) or not value or not value.isprintable():
        raise ConfigError(f"{where}: 'out' must be a folder path (printable text), got {value!r}")
    return value


def parse_config(raw: Any, where: str = "config") -> GridConfig:
    """Validate a grid config mapping; every problem raises one ConfigError line."""
    from gacc_ros.experiment.sizes import check_grid_sizes, check_grid_totals

    if not isinstance(raw, dict):
        raise ConfigError(f"{where}: expected a mapping")
    check_grid_sizes(raw, where)  # exact types and documented maxima before planning anything
    unknown = sorted(set(raw) - KEYS)
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {unknown} (known: {', '.join(sorted(KEYS))})")
    methods, envs, teams, runs = _block(raw, where, None)
    cells = raw.get("cells")
    if cells is not None:
        if not isinstance(cells, list) or not cells:
            raise ConfigError(f"{where}: 'cells' must be a non-empty list of mappings of {', '.join(CELL_KEYS)}")
        base = {"methods": methods, "envs": envs, "teams": teams, "runs": runs}
        cells = tuple(_block(c, f"{where}: cells[{i}]", base) for i, c in enumerate(cells))
        methods = tuple(dict.fromkeys(m for c in cells for m in c[0]))
    lesion = tuple(raw.get("lesion_methods", ["cone"]) or ())
    bad = [m for m in lesion if m not in methods]
    if bad:
        raise ConfigError(f"{where}: lesion_methods {bad} are not among the grid's methods")
    shaping = raw.get("shaping")
    if shaping is not None:
        if not isinstance(shaping, dict) or set(shaping) - {"generations", "population", "seed"}:
            raise ConfigError(f"{where}: 'shaping' must be null or a mapping of generations, population, seed")
    params_raw = raw.get("params") or {}
    if not isinstance(params_raw, dict):
        raise ConfigError(f"{where}: 'params' must be a mapping of parameter names to values")
    params = P.merge(P.defaults(), params_raw, f"{where}: params")
    if shaping is not None:
        sh = {"shaping_generations": shaping.get("generations", params["shaping_generations"]),
              "shaping_population": shaping.get("population", params["shaping_population"])}
        params = P.merge(params, sh, f"{where}: shaping")
        shaping = {"generations": params["shaping_generations"], "population": params["shaping_population"],
                   "seed": _int(shaping, "seed", f"{where}: shaping", 0, 0)}
    seeding = raw.get("seeding", "paired")
    if seeding not in SEEDINGS:
        raise ConfigError(f"{where}: 'seeding' must be one of {', '.join(SEEDINGS)}, got {seeding!r}")
    shaped = _relative(raw, "shaped", where)
    if shaped is not None and shaping is not None:
        raise ConfigError(f"{where}: 'shaped' names the grid's start; 'shaping' must then be null")
    blocks = cells or ((methods, envs, teams, runs),)
    check_grid_totals(blocks, params, where)
    name = _name(raw, where)
    return GridConfig(name=name, methods=methods, envs=envs, teams=teams, runs=runs, cells=cells or (),
                      seeding=seeding, shaped=shaped, results=_relative(raw, "results", where),
                      seed=_int(raw, "seed", where, 0, 0), test_lifetimes=_int(raw, "test_lifetimes", where, 100, 1),
                      lesion_methods=lesion, cpus_per_run=_int(raw, "cpus_per_run", where, 1, 1), shaping=shaping,
                      params=params, out=_out(raw, where))


def _block(raw: Any, where: str, base: dict | None) -> tuple:
    """(methods, envs, teams, runs) of the top level (base None) or of one entry of `cells`,
    which inherits what it does not set from base."""
    from gacc_ros.evolution import registry
    from gacc_ros.experiment.sizes import check_grid_sizes
    from gacc_ros.task import environments

    if not isinstance(raw, dict):
        raise ConfigError(f"{where}: expected a mapping")
    if base is not None:
        unknown = sorted(set(raw) - set(CELL_KEYS))
        if unknown:
            raise ConfigError(f"{where}: unknown key(s) {unknown} (a cell sets {', '.join(CELL_KEYS)})")
        check_grid_sizes(raw, where)
        raw = {**base, **raw}
    methods = raw["methods"] if base is not None and raw["methods"] is base["methods"] else _list(raw, "methods", where)
    for m in methods:
        registry._get(m)
    envs = raw["envs"] if base is not None and raw["envs"] is base["envs"] else _list(raw, "envs", where, str)
    for e in envs:
        if environments.get(e).robots is not None:
            raise ConfigError(f"{where}: '{e}' is a shaping task, not a GACC environment")
    teams = raw["teams"] if base is not None and raw["teams"] is base["teams"] else _list(raw, "teams", where, int)
    if min(teams) < 1:
        raise ConfigError(f"{where}: team sizes must be at least 1")
    return tuple(methods), tuple(envs), tuple(teams), _int(raw, "runs", where, 1, 1)


def load_config(path: str | os.PathLike) -> GridConfig:
    return parse_config(P.load_yaml(path), str(path))


# ---------------------------------------------------------------- files

def _write_text_atomic(path: Path, text: str) -> None:
    write_atomic(path, text)


def read_csv(path: str | os.PathLike) -> list[dict]:
    from gacc_ros.analysis.tables import MAX_TABLE_BYTES
    from gacc_ros.validation.files import read_text

    return list(csv.DictReader(io.StringIO(read_text(path, "run rows", MAX_TABLE_BYTES), newline="")))


def run_state(run_dir: Path, spec: "GridRun | None" = None, grid: dict | None = None) -> tuple[bool, str | None]:
    """(done, why a marker that is there is not trusted). Done: done.json is a JSON mapping that
    records this run (its spec, when given) and rows.csv is UTF-8 text with the results table's
    run columns; with `grid` (the fingerprint, grid.json's mapping), every file of the run also
    passes the checks of a fresh run's files and belongs to that grid (analysis.kept.check_run).
    Anything else runs again: a corrupt marker must never count as a finished run."""
    from gacc_ros.validation.files import read_text

    d = Path(run_dir)
    if not (d / MARKER).exists():
        return False, None
    try:
        marker = read_done(d / MARKER)
    except ConfigError:  # unreadable in any way (bytes, JSON, shape): the run runs again
        return False, f"{d / MARKER}: not a readable run marker"
    if spec is not None and marker.get("spec") != dataclasses.asdict(spec):
        return False, f"{d / MARKER}: records another run ({marker.get('spec')!r})"
    try:
        header = read_text(d / ROWS, "run rows").split("\n", 1)[0].strip().split(",")
    except ConfigError as exc:
        return False, str(exc)
    lacking = [c for c in RUN_COLUMNS[:5] + ["lifetime", "lesioned", "placed"] if c not in header]
    if lacking:
        return False, f"{d / ROWS}: not a run's rows (lacks column {lacking[0]})"
    if grid is not None and spec is not None:
        from gacc_ros.analysis.kept import check_run

        try:
            check_run(d, dataclasses.asdict(spec), grid)
        except ConfigError as exc:
            return False, str(exc)
    return True, None


def is_done(run_dir: Path, spec: "GridRun | None" = None, grid: dict | None = None) -> bool:
    return run_state(run_dir, spec, grid)[0]


# ---------------------------------------------------------------- one run

def execute_run(spec: dict, params: dict, out: str, test_lifetimes: int, lesion: bool, workers: int = 1,
                init_controller: list | None = None, grid: str | None = None) -> dict:
    """Evolve, test and (optionally) lesion one run; writes its files, returns {'rows', 'robots', ...}.
    grid: the digest of the grid's fingerprint (analysis.kept.grid_digest), recorded in done.json.

    Pure function of its arguments (all randomness from spec['seed']). Runs in a Ray worker.
    """
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from gacc_ros.analysis.protocol.lesion import run_lesion
    from gacc_ros.analysis.protocol.test_phase import lifetime_rows, robot_rows, run_test_phase
    from gacc_ros.evaluation import make_evaluator
    from gacc_ros.evolution.start import RunSpec, start_or_resume
    from gacc_ros.evolution.rundir import CHECKPOINT, LOG, read_log
    from gacc_ros.task.capacity import max_placeable

    s = GridRun(**spec)
    d = s.directory(Path(out))
    d.mkdir(parents=True, exist_ok=True)
    resume = (d / CHECKPOINT).exists()  # reported in the results row
    init = None if init_controller is None else np.asarray(init_controller, dtype=np.float64)
    run = RunSpec(s.method, s.env, s.team, params, s.seed, params["generations"], init, source=str(d))
    res = start_or_resume(run, d, workers=workers, progress=False)
    log = read_log(d / LOG)
    evolve_s = float(sum(g.get("seconds", 0.0) for g in log))
    mp, exact = max_placeable(s.env)
    common = {"method": s.method, "env": s.env, "team": s.team, "run": s.run, "seed": s.seed,
              "generations": len(log), "population": int(res["algorithm"].pop_size),
              "epochs": params["epochs"], "iterations": params["iterations"],
              "budget": params["budget"], "credit": params["credit"],
              "lifetimes": int(sum(g["lifetimes"] for g in log)),
              "genotype_evaluations": int(sum(g["genotype_evaluations"] for g in log)),
              "best_fitness": round(float(res["best_fitness"]), 6), "evolve_seconds": round(evolve_s, 3),
              "seconds_per_generation": round(evolve_s / max(1, len(log)), 4), "max_placeable": mp,
              "max_placeable_exact": bool(exact)}
    thr = params["specialization_threshold"]
    ev = make_evaluator(s.env, s.team, params, workers=workers)
    try:
        team = res["best_team"]
        base = run_test_phase(ev, team, s.seed, test_lifetimes, threshold=thr)
        rows = lifetime_rows(base, {**common, "test_seconds": round(base.seconds, 3)}, False, 0, thr)
        robots = [{"lesioned": False, **r} for r in robot_rows(base)]
        if lesion:
            mask, les = run_lesion(ev, team, s.seed, base)
            rows += lifetime_rows(les, {**common, "test_seconds": round(les.seconds if mask.any() else 0.0, 3)},
                                  True, int(mask.sum()), thr)
            robots += [{"lesioned": True, **r} for r in robot_rows(les)]
    finally:
        ev.close()
    cols = columns()
    write_csv(d / ROWS, rows, cols)
    write_csv(d / ROBOTS, robots)
    summary = {"spec": spec, "node": _ray_node(), "best_fitness": common["best_fitness"], "evolve_seconds": evolve_s,
               "generations": len(log), "test_mean": float(np.mean([r["placed"] for r in rows if not r["lesioned"]])),
               "resumed": resume, "kernel": params["kernel"], **({"grid": grid} if grid else {})}
    _write_text_atomic(d / MARKER, json.dumps(summary, indent=1) + "\n")
    return {**summary, "rows_csv": csv_text(rows, cols), "robots_csv": csv_text(robots)}


def _ray_node() -> str | None:
    """The Ray node this run ran on (None outside Ray): done.json records where each run went."""
    try:
        import ray

        return ray.get_runtime_context().get_node_id() if ray.is_initialized() else None
    except Exception:  # noqa: BLE001 - where a run ran is a note, never a reason to fail it
        return None


# ---------------------------------------------------------------- the grid

def fingerprint(cfg: GridConfig) -> dict:
    """What grid.json holds: the resolved config and, with `shaped`, the shaped file's SHA-256."""
    want = cfg.as_dict()
    if cfg.shaped:
        want["shaped_sha256"] = hashlib.sha256(_shaped_bytes(cfg)).hexdigest()
    return want


def _fingerprint_check(out: Path, cfg: GridConfig, want: dict | None = None) -> None:
    from gacc_ros.validation.files import read_text

    path = out / GRID_FILE
    want = fingerprint(cfg) if want is None else want
    if path.exists():
        try:
            have = json.loads(read_text(path, "grid file"))
        except (ValueError, RecursionError):
            raise ConfigError(f"{path}: unreadable grid file") from None
        if not isinstance(have, dict):
            raise ConfigError(f"{path}: unreadable grid file")
        from gacc_ros.analysis.kept import comparable

        have_c, want_c = comparable(have), comparable(want)
        _same_kernel(out, have_c, want_c)
        if have_c != want_c:
            diff = sorted(k for k in set(have_c) | set(want_c) if have_c.get(k) != want_c.get(k))
            raise ConfigError(f"{out} holds a different grid (differs in {', '.join(diff)}); use another --out")
    else:
        _write_text_atomic(path, json.dumps(want, indent=1) + "\n")


def _same_kernel(out: Path, have: dict, want: dict) -> None:
    """A grid never resumes across kernel versions: its runs would mix two arithmetics."""
    from gacc_ros.analysis.kept import kernel_of

    if kernel_of(have) != kernel_of(want):
        raise ConfigError(f"{out} holds a grid of kernel version {kernel_of(have)}, this config asks for "
                          f"version {kernel_of(want)}; a grid never resumes across kernel versions: use another --out")


def _log(msg: str, quiet: bool) -> None:
    if not quiet:
        print(msg, file=sys.stderr, flush=True)


def _shaped_bytes(cfg: GridConfig) -> bytes:
    from gacc_ros.validation.files import read_bytes

    path = Path(cfg.shaped)
    if not path.exists():
        raise ConfigError(f"{path}: no such shaped controller file (the grid's 'shaped'; make one with "
                          f"gacc shape --out DIR and copy DIR/shaped_controller.json there)")
    _inside_working_dir(path, "shaped")
    return read_bytes(path, "shaped controller file")


def _inside_working_dir(path: Path, key: str) -> None:
    """A config's path stays in the working directory once symbolic links are followed (the
    config's own check, relative and without '..', cannot see a link)."""
    if not path.resolve().is_relative_to(Path.cwd().resolve()):
        raise ConfigError(f"'{key}' {path}: leads outside the repository ({path.resolve()}, through a symbolic link)")


def ensure_shaping(cfg: GridConfig, out: Path, quiet: bool = False) -> np.ndarray | None:
    """The grid's shaped controller (4.2): the `shaped` file when the config names one, else made
    once (in the driver) and reused; None if shaping is off."""
    from gacc_ros.evolution.shaping import SHAPED_FILENAME, run_shaping
    from gacc_ros.io import weights as wio

    if cfg.shaped:
        controller, _ = wio.load(cfg.shaped, robot=0)
        return controller
    if cfg.shaping is None:
        return None

    path = out / SHAPING_DIR / SHAPED_FILENAME
    if not path.exists():
        _log(f"shaping phase: 7 tasks x {cfg.shaping['generations']} generations", quiet)
        run_shaping(out / SHAPING_DIR, cfg.params, int(cfg.shaping["seed"]), resume=True, progress=False)
    controller, _ = wio.load(path, robot=0)
    return controller


def assemble(cfg: GridConfig, out: Path, quiet: bool = True, grid: dict | None = None) -> tuple[Path, list[GridRun]]:
    """Concatenate finished runs' rows (grid order) into OUT/results.csv; returns (path, missing runs).
    Runs whose rows carry other columns (another version's labels) keep theirs: the table has
    this version's columns, then any others, blank where a run lacks one. With `grid` (the
    fingerprint), only runs whose files pass analysis.kept.check_run are merged."""
    cols, tables, missing, other = columns(), [], [], 0
    for s in cfg.specs():
        d = s.directory(out)
        if not is_done(d, s, grid):
            missing.append(s)
            continue
        rows = read_csv(d / ROWS)
        tables.append(rows)
        if rows and list(rows[0]) != cols:
            other += 1
            cols += [c for c in rows[0] if c not in cols]
    if other:
        _log(f"{other} finished run(s) carry the columns of another version; the table's missing cells are blank",
             quiet)
    path = out / RESULTS
    _write_text_atomic(path, csv_text([r for rows in tables for r in rows], cols))
    return path, missing


def run_grid(cfg: GridConfig, out: str | os.PathLike, address: str | None = None, num_cpus: int | None = None,
             quiet: bool = False) -> dict:
    """Run every unfinished run of the grid on Ray; returns {'results', 'ran', 'skipped', 'failed', 'missing'}.

    With `results` in the config, runs whose small files are kept there count as done (they are
    copied into OUT), and each run that finishes is written there at once (experiment.store).
    Runs count as done only once their files pass a fresh run's checks (run_state with the
    fingerprint); a second driver on the same OUT is refused while this one runs."""
    out = Path(out)
    if not str(out).isprintable():
        raise ConfigError(f"--out {str(out)!r}: a folder name with a newline or another control character")
    want = fingerprint(cfg)  # a missing, unreadable or malformed shaped file is refused before anything is written
    shaped = ensure_shaping(cfg, out, quiet=True) if cfg.shaped else None
    kept = _kept_folder(cfg, out)
    out.mkdir(parents=True, exist_ok=True)
    with _driver_lock(out):
        return _run_locked(cfg, out, want, shaped, kept, address, num_cpus, quiet)


def _kept_folder(cfg: GridConfig, out: Path) -> Path | None:
    """The grid's `results` folder, checked before anything is written: a folder (or none yet)
    below no file, inside the working directory once symbolic links are followed, and neither
    OUT nor holding OUT (OUT has checkpoints and bags, which the kept folder must not)."""
    if not cfg.results:
        return None
    kept = Path(cfg.results)
    probe = kept
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if probe.exists() and not probe.is_dir():
        raise ConfigError(f"'results' {kept}: {probe} is a file, not a folder")
    _inside_working_dir(kept, "results")
    if kept.resolve() == out.resolve():
        raise ConfigError(f"{out}: is the grid's 'results' folder; --out must be another (it holds checkpoints)")
    if out.resolve().is_relative_to(kept.resolve()):
        raise ConfigError(f"{out}: is inside the grid's 'results' folder {kept}; --out must be outside it "
                          "(it holds checkpoints and bags)")
    return kept


LOCK_FILE = ".experiment.lock"


@contextlib.contextmanager
def _driver_lock(out: Path):
    """One driver per OUT: an exclusive lock on OUT/.experiment.lock, held while the driver runs
    (the system drops it when the process ends, however it ends); a second driver is refused."""
    import fcntl

    fd = os.open(out / LOCK_FILE, os.O_RDWR | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0), 0o666)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise ConfigError(f"{out}: another gacc experiment is running on this folder (it holds "
                              f"{out / LOCK_FILE}); wait for it to end or use another --out") from None
        yield
    finally:
        os.close(fd)


def _run_locked(cfg: GridConfig, out: Path, want: dict, shaped, kept: Path | None, address, num_cpus,
                quiet: bool) -> dict:
    from gacc_ros.experiment import store

    _fingerprint_check(out, cfg, want)
    if kept is not None:
        kept.mkdir(parents=True, exist_ok=True)
        _fingerprint_check(kept, cfg, want)
    specs = cfg.specs()
    todo, restored = [], 0
    for s in specs:
        done, why = run_state(s.directory(out), s, want)
        if not done and kept is not None:
            done, kept_why = run_state(s.directory(kept), s, want)
            if done:
                store.restore(s.directory(kept), s.directory(out))
                restored += 1
            elif kept_why:
                _log(f"{s.key}: {kept_why}; running it again", quiet)
        elif done and kept is not None and not is_done(s.directory(kept), s, want):
            store.publish(s.directory(out), s.directory(kept))  # finished before the driver could keep it
        if not done:
            if why:
                _log(f"{s.key}: {why}; running it again", quiet)
            todo.append(s)
    shape = " + ".join(f"{len(m)} methods x {len(e)} envs x {len(n)} team sizes x {r} runs"
                       for m, e, n, r in cfg.blocks())
    _log(f"grid '{cfg.name}': {len(specs)} runs ({shape}), {len(specs) - len(todo)} already done"
         f"{f' ({restored} from {kept})' if restored else ''}, {len(todo)} to run", quiet)
    failed: list[tuple[GridRun, str]] = []
    if todo:
        init = shaped if cfg.shaped else ensure_shaping(cfg, out, quiet)
        if cfg.shaped:
            _log(f"start: the shaped controller {cfg.shaped}", quiet)
        import ray

        started = False
        if not ray.is_initialized():
            t0 = time.monotonic()
            cpus = num_cpus or os.cpu_count() or 1
            _log(f"joining the Ray cluster at {address} ..." if address else f"starting Ray on {cpus} CPU(s) ...", quiet)
            if address:
                ray.init(address=address, include_dashboard=False, log_to_driver=not quiet)
            else:
                ray.init(num_cpus=cpus, include_dashboard=False, log_to_driver=not quiet, configure_logging=False)
            started = True
            _log(f"Ray is up ({time.monotonic() - t0:.0f} s)", quiet)
        _log(f"{len(todo)} run(s) submitted, {cfg.cpus_per_run} CPU(s) each; a line for each as it finishes "
             f"(the first also compiles the kernels where this machine has not)", quiet)
        try:
            failed = _dispatch(ray, cfg, out, todo, init, quiet, kept, want)
        finally:
            if started:
                ray.shutdown()
    results, missing = assemble(cfg, out, quiet, want)
    _log(f"results: {results} ({len(specs) - len(missing)}/{len(specs)} runs)", quiet)
    return {"results": results, "ran": len(todo) - len(failed), "skipped": len(specs) - len(todo),
            "restored": restored, "failed": failed, "missing": missing}


def _dispatch(ray, cfg: GridConfig, out: Path, todo: list[GridRun], init, quiet: bool, kept: Path | None = None,
              want: dict | None = None) -> list:
    from gacc_ros.analysis.kept import grid_digest
    from gacc_ros.experiment import store

    task = ray.remote(execute_run).options(num_cpus=cfg.cpus_per_run, max_retries=0)
    init_list = None if init is None else np.asarray(init).tolist()
    refs = {}
    for s in todo:
        ref = task.remote(dataclasses.asdict(s), cfg.params, str(out.resolve()), cfg.test_lifetimes,
                          s.method in cfg.lesion_methods, cfg.cpus_per_run, init_list,
                          grid_digest(want) if want is not None else None)
        refs[ref] = s
    t0, done, failed = time.monotonic(), 0, []
    pending = list(refs)
    while pending:
        ready, pending = ray.wait(pending, num_returns=1)
        s = refs[ready[0]]
        done += 1
        try:
            res = ray.get(ready[0])
        except Exception as exc:  # a run's failure must not lose the others
            failed.append((s, f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"))
            _log(f"[{done}/{len(todo)}] {s.key}: FAILED {failed[-1][1]}", quiet)
            continue
        d = s.directory(out)
        if not is_done(d, s):  # no shared filesystem with the worker: keep its rows here
            _write_text_atomic(d / ROWS, res["rows_csv"])
            _write_text_atomic(d / ROBOTS, res["robots_csv"])
            _write_text_atomic(d / MARKER, json.dumps({k: res[k] for k in res if not k.endswith("_csv")}) + "\n")
        if kept is not None:
            store.publish(d, s.directory(kept))
        el = time.monotonic() - t0
        eta = el / done * (len(todo) - done)
        _log(f"[{done}/{len(todo)}] {s.key}: best {res['best_fitness']:.3f}, test {res['test_mean']:.3f} blocks, "
             f"evolution {res['evolve_seconds']:.1f} s{' (resumed)' if res['resumed'] else ''}; "
             f"elapsed {el:.0f} s, ETA {eta:.0f} s", quiet)
    return failed


# ---------------------------------------------------------------- projection

def makespan(durations: list[float], cpus: int, cpus_per_run: int = 1) -> float:
    """Wall time of independent runs on `cpus` CPUs, longest first onto the least loaded slot (LPT)."""
    slots = max(1, int(cpus) // max(1, int(cpus_per_run)))
    load = np.zeros(slots)
    for d in sorted(durations, reverse=True):
        load[np.argmin(load)] += d
    return float(load.max()) if len(durations) else 0.0


PAPER_METHODS = ("cone", "mesp", "ccga", "cone-1", "cone-2", "cone-3")


def project_paper_grid(records: list[dict], cpus: int, methods=PAPER_METHODS, envs=tuple(range(1, 11)),
                       teams=(50, 100), runs: int = 20, generations: int = 100, test_lifetimes: int = 100,
                       lesion_methods=("cone",)) -> dict:
    """Projected wall time of the paper's grid on `cpus` CPUs (one run per CPU), from measured records
    (benchmarks/bench_experiment.py): `generation_<cone|ccga>_team<N>` seconds per generation in
    environment 10, and `epoch_env<E>` per-epoch costs that scale the other environments. CONE's
    time stands for MESP and CONE-1/2/3 (same lifetimes per generation). A run's test phase (and
    lesion) costs test_lifetimes lifetimes at the measured seconds per lifetime."""
    gen = {(r["method"], int(r["team"])): r for r in records if r["name"].startswith("generation_")}
    epoch = {str(r["env"]): float(r["value"]) for r in records if r["name"].startswith("epoch_env")}
    ref = epoch.get("10", 1.0)
    durations = []
    for m in methods:
        fam = "ccga" if m == "ccga" else "cone"
        for n in teams:
            g = gen[(fam, int(n))]
            per_lifetime = float(g["value"]) / max(1, int(g.get("lifetimes_per_generation") or 1))
            for e in envs:
                f = epoch.get(str(e), ref) / ref
                test = test_lifetimes * per_lifetime * f * (2 if m in lesion_methods else 1)
                durations += [generations * float(g["value"]) * f + test] * runs
    wall = makespan(durations, cpus)
    return {"runs": len(durations), "core_hours": sum(durations) / 3600, "wall_hours": wall / 3600,
            "longest_run_hours": max(durations) / 3600, "cpus": cpus}
