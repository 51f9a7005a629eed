#!/usr/bin/env bash
# Wall time of a 4-case sweep with --jobs 1 (one case at a time on all threads) and --jobs 2
# (two cases at a time, threads split between them) on the same machine in one sitting, and
# a check that both give the same summary.csv.
# Usage: [REGOLITH=BIN] bench/sweep_jobs.sh [THREADS]   (default: 2)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
T=${1:-2}
# REGOLITH=path/to/regolith uses that binary instead of building one.
reg=${REGOLITH:-}
if [ -z "$reg" ]; then
    cargo build --release --quiet --manifest-path "$here/Cargo.toml" -p regolith-cli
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
j1=$(t "$reg" sweep "$here/bench/sweep_jobs.toml" --out "$work/j1" --jobs 1 --threads "$T" -q)
j2=$(t "$reg" sweep "$here/bench/sweep_jobs.toml" --out "$work/j2" --jobs 2 --threads "$T" -q)
cmp "$work/j1/summary.csv" "$work/j2/summary.csv"
python3 - "$j1" "$j2" <<'PY'
import sys
a, b = map(float, sys.argv[1:])
print(f"jobs1_seconds={a:.2f} jobs2_seconds={b:.2f} ratio={b / a:.2f}")
PY
