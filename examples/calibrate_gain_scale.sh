#!/bin/bash
# Sweep of gain.gain_scale (docs/model.md, "Calibrating the gain scale"): for each scale and
# scene, `vantage compare` runs the paper's method with the paper's protocol and the table row of
# expected_uncertainty is collected into one Markdown table on stdout.
#
# usage: examples/calibrate_gain_scale.sh OUT_DIR [SCALES] [SCENES] [STARTS] [VIEWS] [EXTRA FLAGS...]
#   defaults: SCALES="1 0.3 0.1 0.03 0.01", SCENES="all bundled", STARTS=2, VIEWS=15,
#             EXTRA FLAGS="--size 128 --frame-rate 5" (a lighter simulated camera: the sweep
#             concerns the balance of gain and cost, not the map's fine detail)
set -euo pipefail
out=${1:?usage: $0 OUT_DIR [SCALES] [SCENES] [STARTS] [VIEWS] [EXTRA FLAGS...]}
scales=${2:-"1 0.3 0.1 0.03 0.01"}
scenes=${3:-"gz_house_1 gz_office_building gz_gas_station"}
starts=${4:-2}
views=${5:-15}
shift $(( $# < 5 ? $# : 5 ))
extra=("$@")
[ ${#extra[@]} -eq 0 ] && extra=(--size 128 --frame-rate 5)
vantage=${VANTAGE:-$(dirname "$0")/../build/bin/vantage}

mkdir -p "$out"
echo "| scene | gain_scale | decision time mean [s] | final global uncertainty | explored voxels | path length [m] | direction changes < 100 deg |"
echo "|---|---|---|---|---|---|---|"
for scene in $scenes; do
  for scale in $scales; do
    dir="$out/$scene/scale_$scale"
    mkdir -p "$dir"
    # The paper's form of the balance and of the map update, as in the 2026-12-13 sweep
    # (docs/model.md, decisions 19 and 20).
    printf 'gain:\n  balance: gain_scale\n  path_gain: sum_of_frames\n  gain_scale: %s\ncost:\n  turn_includes_view_legs: false\nmap:\n  protect_surface: false\n' \
      "$scale" > "$dir/mission.yaml"
    "$vantage" compare --scene "$scene" --config "$dir/mission.yaml" --methods expected_uncertainty \
      --starts "$starts" --views "$views" "${extra[@]}" --out "$dir" > "$dir/compare.log" 2>&1
    # | method | runs | time mean | time std | uncertainty | explored | path | share |
    row=$(grep '^| expected_uncertainty ' "$dir/summary.md")
    echo "$row" | awk -F'|' -v s="$scene" -v g="$scale" \
      '{printf "| %s | %s |%s|%s|%s|%s|%s|\n", s, g, $4, $6, $7, $8, $9}'
  done
done
