#!/bin/sh
# Twin experiment of studies/calibrate_column.toml (issue 18): the "measurement" is the
# built-in `column` (friction 0.5, K_n = 5e5 N/m) on packing seeds 1-3, averaged, with 2%
# Gaussian noise on every sample and figure (Python's random, seed 18). Writes
# studies/calibrate_column/truth/ (the runs) and studies/calibrate_column/exp/timeseries.csv
# and prints the noisy summary targets to paste into the plan.
#   sh studies/calibrate_column/make_targets.sh [path/to/regolith]
set -e
R=${1:-regolith}
D=$(dirname "$0")
for s in 1 2 3; do
    "$R" run column --out "$D/truth/seed$s" --set bed.seed=$s --set output.profile_interval=1 -q
done
python3 - "$D" <<'PY'
import csv, json, random, sys
d = sys.argv[1]
rng = random.Random(18)
runs = [list(csv.DictReader(open(f"{d}/truth/seed{s}/timeseries.csv"))) for s in (1, 2, 3)]
n = min(len(r) for r in runs)
cols = ["front", "height"]
with open(f"{d}/exp/timeseries.csv", "w") as f:
    f.write("t," + ",".join(cols) + "\n")
    for k in range(n):
        t = runs[0][k]["t"]
        vals = [sum(float(r[k][c]) for r in runs) / 3 * (1 + 0.02 * rng.gauss(0, 1)) for c in cols]
        f.write(t + "," + ",".join(repr(v) for v in vals) + "\n")
for key in ["runout_normalized", "final_height_normalized"]:
    m = sum(json.load(open(f"{d}/truth/seed{s}/summary.json"))[key] for s in (1, 2, 3)) / 3
    print(f"{key}: mean {m!r}, target {m * (1 + 0.02 * rng.gauss(0, 1))!r}")
PY
