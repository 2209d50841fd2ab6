"""An experiment grid config's sizes, before any run is planned: exact types, documented maxima.

`teams: [4.7]` must not run a team of 4, and `runs: 10**12` must not plan a trillion runs;
both are refused in one line naming the config file and the key (docs/limits.md). The same
limits hold for the grid as a whole once its `cells` are expanded (check_grid_totals): cells
that each stay under a limit must not add up to a grid beyond it.
"""

from __future__ import annotations

from gacc_ros import params as P
from gacc_ros.analysis.kept import MAX_GRID_RUNS  # one limit for configs and the grid.json a report reads
from gacc_ros.errors import ConfigError


def _whole(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _int(raw: dict, key: str, where: str, low: int, high: int) -> None:
    if key in raw and not (_whole(raw[key]) and low <= raw[key] <= high):
        raise ConfigError(f"{where}: '{key}' must be a whole number in [{low}, {high}], got {raw[key]!r}")


def check_grid_sizes(raw, where: str) -> None:
    if not isinstance(raw, dict):
        return  # parse_config names that
    teams = raw.get("teams")
    teams = [] if teams is None else [teams] if not isinstance(teams, list) else teams
    for n in teams:
        if not (_whole(n) and 1 <= n <= P.MAX_TEAM):
            raise ConfigError(f"{where}: 'teams' holds {n!r}; team sizes are whole numbers in [1, {P.MAX_TEAM}]")
    from gacc_ros.evolution import registry

    for key in ("methods", "envs"):
        values = raw.get(key)
        for v in values if isinstance(values, list) else ([] if values is None else [values]):
            if isinstance(v, (bool, float)) or not isinstance(v, (str, int)):
                raise ConfigError(f"{where}: '{key}' holds {v!r}, not a name")
            if key == "methods" and v not in registry.names():
                raise ConfigError(f"{where}: unknown method {v!r} (one of {', '.join(registry.names())})")
    _int(raw, "runs", where, 1, P.MAX_RUNS)
    _int(raw, "test_lifetimes", where, 1, P.MAX_LIFETIMES)
    _int(raw, "seed", where, 0, P.MAX_SEED)
    _int(raw, "cpus_per_run", where, 1, P.max_workers())
    size = 1
    for key in ("methods", "envs", "teams"):
        size *= len(raw[key]) if isinstance(raw.get(key), list) else 1
    size *= raw.get("runs", 1)
    if size > MAX_GRID_RUNS:
        raise ConfigError(f"{where}: the grid has {size} runs, more than the limit of {MAX_GRID_RUNS}")
    gp = (raw.get("params") or {}).get("genotypes_per_population") if isinstance(raw.get("params"), dict) else None
    if _whole(gp) and gp > 0:
        for n in teams:
            if n * gp > P.MAX_GENOTYPES:
                raise ConfigError(f"{where}: team {n} x {gp} genotypes per population is more than the "
                                  f"limit of {P.MAX_GENOTYPES} genotypes")


def check_grid_totals(blocks, params: dict, where: str) -> None:
    """The grid's totals after its cells are expanded: the runs summed over the blocks (a run two
    blocks share counts in each) and, for every team size of every block, robots x genotypes
    per population (params.check_size) with the grid's resolved parameters."""
    total = sum(len(m) * len(e) * len(n) * r for m, e, n, r in blocks)
    if total > MAX_GRID_RUNS:
        raise ConfigError(f"{where}: its cells add up to {total} runs, more than the limit of {MAX_GRID_RUNS}")
    for n in sorted({n for _, _, teams, _ in blocks for n in teams}):
        P.check_size(params, n, where)
