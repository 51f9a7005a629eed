#!/usr/bin/env bash
# RFT against the DEM of the same scenarios (docs/src/rft.md "Validation"):
#  1. calibrates the RFT maps of the pendulum's and the wheel's media with the DEM
#     (studies/rft_pendulum_plate.toml, studies/rft_wheel_plate.toml: the scenarios' own
#     hexagonal lattices), the wheel's also at the depth it works in
#     (studies/rft_wheel_plate_shallow.toml) and in random packings of its grains
#     (studies/rft_wheel_plate_random.toml, maps only);
#  2. runs the pendulum at 0.818-10 rad/s and the wheel at slips 0.1-0.8 with the DEM and
#     with RFT (the same sweep files, model = "dem" and "rft", RFT with the scale-only fit
#     and with every coefficient fitted; the wheel also with the shallow maps);
#  3. times the default wheel with both;
#  4. runs the SandBot hexapod (studies/robot_sandbot.toml on the hcp bed of
#     studies/robot_gait_falloff.toml) at 1-6 Hz with the DEM and with RFT (the wheel
#     medium's maps: the same grains in the same lattice);
#  5. studies/rft_validation.py writes OUT/results.md and studies/results/rft_validation.json.
# Usage: studies/rft_validation.sh [REGOLITH] [OUT]   (default: `regolith`, runs/rft_validation)
# On two shared cores the whole takes about 25 minutes; calibrations and sweeps
# resume where they stopped. QUICK=1 runs one speed, two slips, two gait frequencies and
# shortened runs and writes no results file: a first look only. ONLY=robot runs the wheel's
# calibration (resumed when it is there) and step 4 alone and replaces only the robot's rows
# of the results file (the 12 robot runs take about 2 minutes).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
reg=${1:-regolith}
out=${2:-runs/rft_validation}
mkdir -p "$out"
out=$(cd "$out" && pwd)
quick=${QUICK:-0}
only=${ONLY:-all}

omegas="[0.818, 2.0, 5.0, 10.0]"
slips="[0.1, 0.2, 0.4, 0.6, 0.8]"
wheel_set='"control.mode" = "slip"'
frequencies="[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]"
robot_duration=2.0
if [ "$quick" = 1 ]; then
    omegas="[10.0]"
    slips="[0.2, 0.4]"
    wheel_set="$wheel_set
settle_time = 0.5
duration = 1.0"
    frequencies="[1.0, 5.0]"
    robot_duration=1.0
fi
# The fall-off study's hcp case (studies/robot_gait_falloff.toml explains the settings).
robot_set="\"controller.stance_angle\" = 2.57
settle_time = 0.6
\"bed.length\" = 1.6
duration = $robot_duration
\"output.frames\" = 0"

"$reg" rft calibrate "$here/studies/rft_wheel_plate.toml" --out "$out/cal_wheel" --quiet
if [ "$only" != robot ]; then
"$reg" rft calibrate "$here/studies/rft_pendulum_plate.toml" --out "$out/cal_pendulum" --quiet
"$reg" rft calibrate "$here/studies/rft_wheel_plate_shallow.toml" --out "$out/cal_wheel_shallow" \
    --quiet
"$reg" rft calibrate "$here/studies/rft_wheel_plate_random.toml" --out "$out/cal_wheel_random" \
    --quiet
fi

sweep_file() { # NAME BASE MODEL MAPS ALL VARY SET
    {
        echo "base = \"$2\""
        echo "model = \"$3\""
        if [ "$3" = rft ]; then printf '[rft]\nmaps = "%s"\nall = %s\n' "$4" "$5"; fi
        printf '[vary]\n%s\n[set]\n%s\n' "$6" "$7"
    } > "$out/$1.toml"
    "$reg" sweep "$out/$1.toml" --out "$out/$1" --quiet
}
for model in dem rft; do
    sweep_file "robot_$model" "$here/studies/robot_sandbot.toml" "$model" cal_wheel/rft.toml \
        false "\"controller.frequency\" = $frequencies" "$robot_set"
done
results=$here/studies/results/rft_validation.json
[ "$quick" = 1 ] && results=$out/rft_validation.json
if [ "$only" = robot ]; then
    python3 "$here/studies/rft_validation.py" "$out" "$results" robot
    exit 0
fi

for fit in dem scale all; do
    model=rft
    [ "$fit" = dem ] && model=dem
    all=false
    [ "$fit" = all ] && all=true
    sweep_file "pendulum_$fit" pendulum "$model" cal_pendulum/rft.toml "$all" \
        "\"pendulum.omega\" = $omegas" ""
    sweep_file "wheel_$fit" wheel "$model" cal_wheel/rft.toml "$all" \
        "\"control.slip\" = $slips" "$wheel_set"
done
sweep_file wheel_shallow wheel rft cal_wheel_shallow/rft.toml false \
    "\"control.slip\" = $slips" "$wheel_set"

# Speed: the default wheel, both models, one after the other on this machine.
short=()
[ "$quick" = 1 ] && short=(--set duration=1.0 --set settle_time=0.5)
t0=$(date +%s.%N)
"$reg" run wheel --out "$out/time_dem" --quiet "${short[@]}"
t1=$(date +%s.%N)
"$reg" rft predict wheel --model "$out/cal_wheel/rft.toml" --out "$out/time_rft" --quiet \
    "${short[@]}"
t2=$(date +%s.%N)

echo "$t0 $t1 $t2" > "$out/times.txt"
python3 "$here/studies/rft_validation.py" "$out" "$results" "$t0" "$t1" "$t2"
