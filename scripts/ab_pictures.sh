#!/usr/bin/env bash
# A/B pictures: renders a fixed set of views with two atmoglobe binaries and reports, per view,
# the RMSE and max error (8-bit units) between them. A refactor that promises the same pictures
# should print "max 0" on every line. Usage: scripts/ab_pictures.sh BASE_BIN NEW_BIN [OUT_DIR]
set -euo pipefail
base=$1 new=$2 out=${3:-$(mktemp -d)}
mkdir -p "$out/a" "$out/b"
grid=(--grid 125x125x25)
views=(
  "storm_oblique|--var QCLOUD --time 24 --vscale 20 --camera -74.5,30.5,1200,-20,-50 --size 320x180"
  "storm_blend|--var QCLOUD --time 23.5 --vscale 20 --camera -74.5,30.5,1200,-20,-50 --size 320x180 ${grid[*]}"
  "comparison_k1|--layers volume --vscale 1 --size 240x180 ${grid[*]} --time 24"
  "comparison_k25_paper|--layers volume --vscale 25 --method paper --size 240x180 ${grid[*]} --time 24"
  "comparison_r8_noskip|--layers volume --vscale 10 --format r8 --no-skipping --size 240x180 ${grid[*]} --time 24"
  "diverging_w|--var W --layers volume,globe --vscale 15 --size 240x180 ${grid[*]} --time 30"
  "extent_antimeridian|--layers volume --extent 170,20,-170,40 --vscale 20 --size 240x180 ${grid[*]}"
  "coastlines_crude|--layers globe,coastlines,borders --camera 0,0,20000 --size 200x150"
  "coastlines_low|--layers globe,coastlines,borders --camera -75,32,3000 --size 200x150"
  "coastlines_intermediate|--layers globe,coastlines,borders --camera -75,32,800 --size 200x150"
  "translucent|--globe-opacity 0.5 --vscale 20 --size 240x180 ${grid[*]} --time 24 --camera -74.5,30.5,1500,0,-60"
)
if [ -f /usr/share/ncarg/data/nug/rectilinear_grid_3D.nc ]; then
  views+=("echam_nonuniform|/usr/share/ncarg/data/nug/rectilinear_grid_3D.nc --var t --layers volume --vscale 20 --camera 0,60,15000,0,-60 --size 240x180")
fi
for v in "${views[@]}"; do
  name=${v%%|*} args=${v#*|}
  # shellcheck disable=SC2086
  "$base" render $args --log-level warn --out "$out/a/$name.png" >/dev/null
  # shellcheck disable=SC2086
  result=$("$new" render $args --log-level warn --out "$out/b/$name.png" --compare "$out/a/$name.png" | tail -1)
  echo "$name: $result"
done
