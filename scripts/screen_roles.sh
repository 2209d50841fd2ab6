#!/usr/bin/env bash
# The roles screening factorial (credit x drop reading, config/screening/), cell by cell, each
# cell's finished runs committed as they come (scripts/commit_grid_results.sh --once), then the
# table (scripts/summarise_screening.py). Resumes: finished runs are kept in the results folder.
#
#   scripts/screen_roles.sh [CELL ...]     # default: every cell, the likeliest to pay first
set -euo pipefail
cd "$(dirname "$0")/.."
cells=("$@")
if [[ ${#cells[@]} -eq 0 ]]; then
    cells=(provenance_drop1 individual_drop1 team_drop1 provenance_drop0 team_drop0 individual_drop0)
fi
for cell in "${cells[@]}"; do
    config="config/screening/roles_${cell}.yaml"
    [[ -f "$config" ]] || { echo "screen_roles: $config: no such cell" >&2; exit 2; }
    echo "screen_roles: $cell ($(date -u +%H:%M:%S))"
    gacc experiment --config "$config" --num-cpus 2
    scripts/commit_grid_results.sh --once "docs/results/roles_screening/$cell"
done
