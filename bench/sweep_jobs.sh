#!/usr/bin/env bash
# Wall time of a 4-case sweep with --jobs 1 (one case at a time on all threads) and --jobs 2
# (two cases at a time, threads split between them) on the same machine in one sitting, and
# a check that both give the same summary.csv.
# Usage: [REGOLITH=BIN] bench/sweep_jobs.sh [THREADS] [REPEATS]   (defaults: 2 3)
# The two sweeps alternate REPEATS times (a shared machine varies from minute to minute); each
# pair's ratio is printed, then the median ratio.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
T=${1:-2}; REPEATS=${2:-3}
# REGOLITH=path/to/regolith uses that binary instead of building one.
reg=${REGOLITH:-}
if [ -z "$reg" ]; then
    (cd "$here" && cargo build --release --quiet -p regolith-cli)
    reg="${CARGO_TARGET_DIR:-$here/target}/release/regolith"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
t() {
    local s e
    s=$(date +%s.%N)
    "$@" >/dev/null 2>&1
    e=$(date +%s.%N)
    python3 -c "print($e - $s)"
}
ratios=()
for k in $(seq "$REPEATS"); do
    rm -rf "$work/j1" "$work/j2"
    j1=$(t "$reg" sweep "$here/bench/sweep_jobs.toml" --out "$work/j1" --jobs 1 --threads "$T" -q)
    j2=$(t "$reg" sweep "$here/bench/sweep_jobs.toml" --out "$work/j2" --jobs 2 --threads "$T" -q)
    cmp "$work/j1/summary.csv" "$work/j2/summary.csv"
    ratio=$(python3 -c "print(f'{$j2 / $j1:.2f}')")
    echo "jobs1_seconds=$j1 jobs2_seconds=$j2 ratio=$ratio"
    ratios+=("$ratio")
done
python3 -c "import statistics, sys; print(f'median_ratio={statistics.median(map(float, sys.argv[1:])):.2f}')" "${ratios[@]}"
