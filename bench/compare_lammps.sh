#!/usr/bin/env bash
# Times regolith and LAMMPS on the same peer bed in one sitting and prints the ratio.
# Usage: bench/compare_lammps.sh [NX] [STEPS]   (defaults 100 2000: 10,000 grains)
# Needs `apt-get install -y lammps` and ../shared/bench/lammps/ beside the project.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
NX=${1:-100}; STEPS=${2:-2000}
cargo build --release --quiet --manifest-path "$here/Cargo.toml" -p regolith-cli
reg="$here/target/release/regolith"
lmp_rate=$(bash "$here/../shared/bench/lammps/run.sh" "$NX" "$NX" "$STEPS" hooke | sed -n 's/^grain_steps_per_second=//p')
r1=$("$reg" bench --grains $((NX * NX)) --steps "$STEPS" --threads 1 | sed -n 's/^grain_steps_per_second=//p')
r2=$("$reg" bench --grains $((NX * NX)) --steps "$STEPS" --threads 2 | sed -n 's/^grain_steps_per_second=//p')
python3 - "$lmp_rate" "$r1" "$r2" <<'PY'
import sys
l, a, b = map(float, sys.argv[1:])
print(f"lammps_1_core={l:.3e} regolith_1_thread={a:.3e} regolith_2_threads={b:.3e}")
print(f"ratio_1_thread={a / l:.2f} speedup_2_threads={b / a:.2f}")
PY
