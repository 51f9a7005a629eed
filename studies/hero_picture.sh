#!/usr/bin/env bash
# The README's picture: force chains under the lugged wheel (`regolith render`'s zoom on the
# wheel) beside the same frame as a photoelastic camera would film it (`regolith photoelastic
# render`), from one short run of the built-in wheel. Writes docs/src/img/hero_forces.png and
# docs/src/img/hero_photoelastic.png; the README shows them side by side.
# Usage: studies/hero_picture.sh [REGOLITH]   (default: `regolith` on the PATH; a few minutes)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
reg=${1:-regolith}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$reg" run wheel --out "$work/wheel" -q --set settle_time=0.4 --set duration=0.4 \
    --set output.frames=0.4 --set 'output.frame_formats=["vtp", "contacts"]' \
    --set output.render=true --set output.photoelastic=true \
    --set photoelastic.view=zoom --set photoelastic.px_per_radius=10 \
    --set photoelastic.fsigma=1500
last=$(find "$work/wheel/forces" -name 'zoom_*.png' | sort | tail -1)
frame=$(basename "$last" .png)
frame=${frame#zoom_}
mkdir -p "$here/docs/src/img"
cp "$last" "$here/docs/src/img/hero_forces.png"
cp "$work/wheel/photoelastic/$frame.png" "$here/docs/src/img/hero_photoelastic.png"
echo "wrote docs/src/img/hero_forces.png and hero_photoelastic.png (frame $frame)"
