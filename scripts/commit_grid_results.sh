#!/usr/bin/env bash
# Commit a grid's kept results (grid config key `results`) as its runs finish.
#
#   scripts/commit_grid_results.sh DIR [SECONDS]     # loop: every SECONDS (default 300)
#   scripts/commit_grid_results.sh --once DIR        # one pass, then exit
#
# Each pass stages only DIR (never anything else of the working tree), leaves out the hidden
# `.partial-*` folders a run being written has, and commits only DIR's changes (`git commit --
# DIR`: whatever else is staged stays staged and uncommitted). Nothing new: no commit. Run it
# from anywhere inside the repository, in the background while the grid runs:
#
#   nohup scripts/commit_grid_results.sh docs/results/paper_length > /tmp/commit_grid.log 2>&1 &
#
# It commits on the current branch and never pushes. Stop it with `kill PID`.
set -euo pipefail

once=0
if [[ "${1:-}" == "--once" ]]; then
    once=1
    shift
fi
dir="${1:-}"
every="${2:-300}"
if [[ -z "$dir" || ! "$every" =~ ^[1-9][0-9]*$ ]]; then
    echo "usage: $0 [--once] DIR [SECONDS]" >&2
    exit 2
fi
if [[ ! -d "$dir" ]]; then
    echo "$0: $dir: no such folder" >&2
    exit 2
fi

# DIR is a folder name, never a pathspec: ':(literal)' keeps git from reading `k*` as a glob
# (which would take kother/ too) or `:(top)` and `:!k` as magic (the whole tree). The
# exclusion of .partial-* is a glob, so DIR's own glob characters are escaped in it.
literal=":(literal)$dir"
escaped=$(printf '%s' "$dir" | sed 's/[][*?\\]/\\&/g')
partial=":(exclude,glob)$escaped/**/.partial-*/**"

pass() {
    git add -A -- "$literal" "$partial"
    if git diff --cached --quiet -- "$literal"; then
        return 0
    fi
    local runs
    runs=$(git diff --cached --name-only -- "$literal" | grep -c '/done\.json$' || true)
    git commit --quiet -m "grid results: $runs run(s) finished in $dir" -- "$literal"
    echo "$(date '+%F %T') committed $runs run(s) of $dir"
}

while true; do
    pass
    [[ $once == 1 ]] && exit 0
    sleep "$every"
done
