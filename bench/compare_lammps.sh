#!/usr/bin/env bash
# Times regolith and LAMMPS on the same peer bed in one sitting and prints the ratio.
# Usage: bench/compare_lammps.sh [NX] [STEPS] [REPEATS]   (defaults 100 2000 5: 10,000 grains)
# The three runs (LAMMPS 1 core, regolith 1 thread, regolith 2 threads) are interleaved REPEATS
# times, so a slow spell of a shared machine hits all of them alike; the best and the median
# of each are printed, and the ratios of bests and of medians.
# With BEFORE=/path/to/an/older/regolith, that binary runs in the same interleave too and the
# ratios after/before are printed (a change's effect on speed, measured in one sitting).
# Needs `apt-get install -y lammps` (the LAMMPS inputs are in bench/lammps/).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
NX=${1:-100}; STEPS=${2:-2000}; REPEATS=${3:-5}
# Built from the repository's folder, so that its .cargo/config.toml (the CPU's vector units)
# applies wherever the script is started from.
(cd "$here" && cargo build --release --quiet -p regolith-cli)
reg="$here/target/release/regolith"
rate() { sed -n 's/^grain_steps_per_second=//p'; }
before=${BEFORE:-}
lmp=(); r1=(); r2=(); b1=(); b2=()
for _ in $(seq "$REPEATS"); do
  lmp+=("$(bash "$here/bench/lammps/run.sh" "$NX" "$NX" "$STEPS" hooke | rate)")
  r1+=("$("$reg" bench --grains $((NX * NX)) --steps "$STEPS" --threads 1 | rate)")
  r2+=("$("$reg" bench --grains $((NX * NX)) --steps "$STEPS" --threads 2 | rate)")
  if [ -n "$before" ]; then
    b1+=("$("$before" bench --grains $((NX * NX)) --steps "$STEPS" --threads 1 | rate)")
    b2+=("$("$before" bench --grains $((NX * NX)) --steps "$STEPS" --threads 2 | rate)")
  fi
done
python3 - "${lmp[*]}" "${r1[*]}" "${r2[*]}" "${b1[*]:-}" "${b2[*]:-}" <<'PY'
import statistics, sys
l, a, b, c, d = ([float(v) for v in s.split()] for s in sys.argv[1:])
for name, f in (("best", max), ("median", statistics.median)):
    print(f"{name}: lammps_1_core={f(l):.3e} regolith_1_thread={f(a):.3e} "
          f"regolith_2_threads={f(b):.3e} ratio_1_thread={f(a) / f(l):.2f} "
          f"speedup_2_threads={f(b) / f(a):.2f}")
    if c:
        print(f"{name}: before_1_thread={f(c):.3e} before_2_threads={f(d):.3e} "
              f"after_over_before_1_thread={f(a) / f(c):.3f} "
              f"after_over_before_2_threads={f(b) / f(d):.3f}")
PY
