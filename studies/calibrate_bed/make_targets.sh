#!/bin/sh
# Twin experiment of studies/calibrate_bed.toml (issue 18): the "measurement" is the poured
# bed of that plan (its [set]) at friction 0.422 and K_n = 7256 N/m (0.37 of both parameter
# ranges, K_n on the log scale) on packing seeds 1-3, averaged, with 2% Gaussian noise on
# every sample (Python's random, seed 18). Writes studies/calibrate_bed/truth/ (the runs,
# not committed) and studies/calibrate_bed/exp/timeseries.csv.
#   sh studies/calibrate_bed/make_targets.sh [path/to/regolith]
set -e
R=${1:-regolith}
D=$(dirname "$0")
for s in 1 2 3; do
    "$R" run bed --out "$D/truth/seed$s" -q --set bed.seed=$s \
        --set material.friction=0.422 --set material.kn=7256 \
        --set bed.packing=random --set bed.depth=0.08 --set dt=0.00005 \
        --set bed.radius_min=0.0015 --set bed.radius_max=0.0025 \
        --set material.restitution=0.5 --set output.frames=0 \
        --set 'output.observers=["energy"]'
done
python3 - "$D" <<'PY'
import csv, sys
d = sys.argv[1]
import random
rng = random.Random(18)
runs = [list(csv.DictReader(open(f"{d}/truth/seed{s}/timeseries.csv"))) for s in (1, 2, 3)]
n = min(len(r) for r in runs)
cols = ["energy_elastic", "energy_dissipated_friction"]
with open(f"{d}/exp/timeseries.csv", "w") as f:
    f.write("t," + ",".join(cols) + "\n")
    for k in range(n):
        t = runs[0][k]["t"]
        vals = [sum(float(r[k][c]) for r in runs) / 3 * (1 + 0.02 * rng.gauss(0, 1)) for c in cols]
        f.write(t + "," + ",".join(repr(v) for v in vals) + "\n")
PY
