#!/usr/bin/env bash
# The scaling relations of Slonaker et al. (Phys. Rev. E 95, 052901, 2017) in the DEM and in
# RFT (docs/src/rft.md "Scaling relations"): wheel B is wheel A with its lengths times L = 2
# and gravity times G = 1/2, in the same grains (the relations treat the medium as a
# continuum: grains, their stiffness and the time step are not scaled). In the 2D scene of
# fixed thickness masses scale by L^2, inertia by L^4, forces by L^2 G, times by sqrt(L/G),
# angular speeds by sqrt(G/L), RFT's zeta by G. Each wheel runs on three
# packings (the hcp lattice with radii drawn in 1.9-2.0 mm by bed.seed 1, 2, 3), in slip mode
# at slip 0.2; studies/rft_scaling.py writes the dimensionless drawbar pull DP / W and
# sinkage z / R into studies/results/rft_scaling.json.
# Usage: studies/rft_scaling.sh [REGOLITH] [OUT]   (default: `regolith`, runs/rft_scaling)
# On two shared cores about ten minutes, nearly all of it wheel B in the DEM. Finished runs
# are kept: run it again to resume.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
reg=${1:-regolith}
out=${2:-runs/rft_scaling}
mkdir -p "$out"
out=$(cd "$out" && pwd)
zeta=3e5

common=(control.mode=slip control.slip=0.2 bed.radius_min=0.0019 bed.radius_max=0.002)
# Wheel A: the default wheel on a shorter, shallower bed and a shorter drive.
wheel_a=(bed.length=0.6 bed.depth=0.1 settle_time=1.0 duration=2.0)
# Wheel B: A scaled by L = 2, G = 1/2: mass by L^2 = 4, inertia by L^4 = 16, load by
# L^2 G = 2, times by sqrt(L/G) = 2, omega by sqrt(G/L) = 1/2.
wheel_b=(bed.length=1.2 bed.depth=0.2 wheel.radius=0.2 wheel.lug_length=0.02
    wheel.lug_width=0.01 wheel.x0=0.3 wheel.mass=2.0 wheel.inertia=0.04 wheel.load=39.2
    control.omega=1.0 "gravity=[0.0, -4.905]" output.interval=0.02 settle_time=2.0
    duration=4.0)

sets() { for kv in "$@"; do printf -- '--set\n%s\n' "$kv"; done; }
# Runs one case unless its run directory is finished (a stopped study resumes).
once() { # DIR COMMAND...
    local dir=$1
    shift
    [ -f "$dir/summary.json" ] || "$@" --out "$dir" --quiet
}
# RFT's elements scale with the wheel (0.5 mm on A: the default, the grain radius, leaves
# the 5 mm lugs a few elements and moves DP / W by about 5%).
for seed in 1 2 3; do
    mapfile -t a < <(sets "${common[@]}" "${wheel_a[@]}" bed.seed=$seed)
    mapfile -t b < <(sets "${common[@]}" "${wheel_b[@]}" bed.seed=$seed)
    once "$out/a_rft/seed$seed" "$reg" rft predict wheel --zeta "$zeta" --element 0.0005 \
        "${a[@]}"
    once "$out/b_rft/seed$seed" "$reg" rft predict wheel --zeta "$(python3 -c "print($zeta / 2)")" \
        --element 0.001 "${b[@]}"
    once "$out/a_dem/seed$seed" "$reg" run wheel "${a[@]}"
    once "$out/b_dem/seed$seed" "$reg" run wheel "${b[@]}"
done
python3 "$here/studies/rft_scaling.py" "$out" "$here/studies/results/rft_scaling.json"
