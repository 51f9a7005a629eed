#!/bin/bash
# The photoelastic solver against DEM ground truth (issue 16's acceptance set).
#
#   studies/photoelastic_accuracy.sh [OUT_DIR] [RADII_PX...]      (default: pe_accuracy 40 50 75)
#
# BED=pendulum (default): one pendulum run (a lattice bed); frames 1 and 3 seen through three
# windows (both corners and the middle of the floor: walls, floor, 2-6 contacts a disk), fsigma
# 20 N/m (FSIGMA): fringe orders at the disks' centres up to about 0.3.
# BED=impact: the impact built-in's poured bidisperse bed (2.5 and 3.5 mm disks), frames 152
# (at rest, 41 ms before the release) and 162 (8 ms after the impact: the bed loaded by the
# projectile, some disks still accelerating, out of balance), windows at the left floor
# corner, the middle of the floor and 8 cm up;
# fsigma 60 N/m: orders at the centres median 0.5, up to about 4 (radii: the mean grain's).
# Each set is rendered at every radius in pixels with camera noise 0, 0.05 and 0.11 of full
# scale (SNR 3: the fringes' pixel spread is about 0.33), then all six pictures of a set solved
# in one call (--independent: they are not a sequence). Prints a table of |dF| / mean disk
# force over the disks the border does not cut (median, P90, failed = worst contact off by more
# than 25% or left unsolved), each disk's errors over its own mean force and, "of packing",
# over the mean disk force of its picture, and the time per disk. studies/photoelastic_failures.py
# OUT/solved_R_NOISE tells the failed disks apart: dim, out of balance (accelerating), other. REGOLITH (default: regolith
# on the PATH) names the binary; THREADS (default 1) the solver's threads; RESULTS_JSON, a file
# the table's rows are added to as JSON arrays (studies/validation_figures.py reads it).
set -euo pipefail
B=${REGOLITH:-regolith}
OUT=${1:-pe_accuracy}
shift || true
RADII=${*:-40 50 75}
mkdir -p "$OUT"
cd "$OUT"
BED=${BED:-pendulum}
case "$BED" in
  pendulum)
    [ -d pend ] || "$B" run pendulum -q --out pend --set settle_time=0.02 --set duration=0.03 \
        --set output.frames=0.01 --set 'output.frame_formats=["vtp", "contacts"]' >/dev/null
    FRAMES=1,3; FSIGMA=${FSIGMA:-20}
    VIEWS="-0.002,0.04,-0.002,0.03 0.26,0.30,-0.002,0.03 0.525,0.567,-0.002,0.03" ;;
  impact)
    [ -d pend ] || "$B" run impact -q --out pend --set duration=0.01 --set output.frames=0.005 \
        --set 'output.frame_formats=["vtp", "contacts"]' >/dev/null
    FRAMES=152,162; FSIGMA=${FSIGMA:-60}
    VIEWS="-0.002,0.04,-0.002,0.03 0.19,0.23,-0.002,0.03 0.19,0.23,0.08,0.11" ;;
  *) echo "BED=$BED: allowed pendulum or impact" >&2; exit 2 ;;
esac
echo "| radius [px] | noise | whole disks | median | P90 | failed | all disks failed | of packing: median | P90 | failed | ms per disk (threads: ${THREADS:-1}) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for r in $RADII; do
  for noise in 0 0.05 0.11; do
    set_dir="img_${r}_${noise}"
    rm -rf "$set_dir" "solved_${r}_${noise}"
    mkdir -p "$set_dir"
    w=0
    for view in $VIEWS; do
      w=$((w + 1))
      "$B" photoelastic render pend --frames "$FRAMES" --px-per-radius "$r" --fsigma "$FSIGMA" \
          --noise "$noise" --seed 7 "--view=$view" -q >/dev/null
      for f in pend/photoelastic/*.png; do
        b=$(basename "$f" .png)
        cp "$f" "$set_dir/w${w}_$b.png"
        cp "pend/photoelastic/$b.json" "$set_dir/w${w}_$b.json"
      done
    done
    "$B" photoelastic solve "$set_dir"/*.png --independent --threads "${THREADS:-1}" \
        --out "solved_${r}_${noise}" -q
    python3 - "solved_${r}_${noise}/summary.json" "$r" "$noise" <<'EOF'
import json, os, sys
s = json.load(open(sys.argv[1]))
n = max(1, s["truth_whole_disks_judged"])
print("| %s | %s | %d | %.2f%% | %.2f%% | %d (%.1f%%) | %d of %d | %.2f%% | %.2f%% | %d (%.1f%%) | %.1f |" % (
    sys.argv[2], sys.argv[3], s["truth_whole_disks_judged"],
    100 * s["truth_whole_median_error"], 100 * s["truth_whole_p90_error"],
    s["truth_whole_disks_failed"], 100 * s["truth_whole_disks_failed"] / n,
    s["truth_disks_failed"], s["truth_disks_judged"],
    100 * s["truth_whole_median_error_of_packing"], 100 * s["truth_whole_p90_error_of_packing"],
    s["truth_whole_disks_failed_of_packing"], 100 * s["truth_whole_disks_failed_of_packing"] / n,
    1000 * s["seconds_per_disk"]))
out = os.environ.get("RESULTS_JSON")
if out:
    rows = json.load(open(out)) if os.path.exists(out) else []
    wf, pf = s["truth_whole_disks_failed"], s["truth_whole_disks_failed_of_packing"]
    rows.append([float(sys.argv[2]), float(sys.argv[3]), s["truth_whole_disks_judged"],
        100 * s["truth_whole_median_error"], 100 * s["truth_whole_p90_error"],
        "%d (%r%%)" % (wf, 100 * wf / n), "%d of %d" % (s["truth_disks_failed"], s["truth_disks_judged"]),
        100 * s["truth_whole_median_error_of_packing"], 100 * s["truth_whole_p90_error_of_packing"],
        "%d (%r%%)" % (pf, 100 * pf / n), 1000 * s["seconds_per_disk"]])
    json.dump(rows, open(out, "w"))
EOF
  done
done
