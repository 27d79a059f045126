#!/usr/bin/env bash
# Imagery and DEMs of any size (issue 41; docs/BENCHMARKS.md, "Imagery and DEMs through GDAL"):
# the same views rendered with the default globe and with
#   - a 21600 x 10800 image (xplanet's earth.jpg enlarged: the size of NASA's Blue Marble) as a
#     Cloud-Optimized GeoTIFF and as a plain JPEG;
#   - an SRTM-sized tile set: 16 one-degree tiles of 3601 x 3601 samples at 1" (etopo5 over
#     80..76 W, 35..39 N, enlarged) in a VRT (gdalbuildvrt), without and with overviews;
# each a whole `render` process: wall seconds and peak resident memory, and the picture's RMSE
# (0..255 levels, ImageMagick) against the default's. The enlarged files carry no more detail
# than their sources, so the RMSE measures what the tiling and resampling change. Makes its
# files once (about 1 GB) under DIR; never in CI.
#
#   scripts/bench_imagery.sh [DIR]      (default build/bench-imagery)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/scripts/deps.sh"
atmo_install_missing gdal-bin
atmo_display
bin=${ATMOGLOBE:-$root/build/bin/atmoglobe}
[ -x "$bin" ] || atmo_build atmoglobe
dir=${1:-$root/build/bench-imagery}
mkdir -p "$dir"
cd "$dir"
earth=/usr/share/xplanet/images/earth.jpg
etopo5=/usr/share/ferret-vis/data/etopo5.cdf

if [ ! -f big_cog.tif ]; then
  echo "making the 21600x10800 image (COG and JPEG)"
  gdal_translate -q -of GTiff -a_srs EPSG:4326 -a_ullr -180 90 180 -90 "$earth" earth_geo.tif
  gdal_translate -q -outsize 21600 10800 -r bilinear -of COG -co COMPRESS=JPEG -co QUALITY=90 \
    earth_geo.tif big_cog.tif
  gdal_translate -q -of JPEG -co QUALITY=90 big_cog.tif big.jpg
fi
if [ ! -f srtm/tiles.vrt ]; then
  echo "making 16 SRTM-sized tiles (3601x3601 at 1 arc-second) from etopo5"
  mkdir -p srtm
  # etopo5's longitudes run 0..360: 280..284 E is 80..76 W.
  gdal_translate -q -projwin 279 40 285 34 "$etopo5" srtm/etopo5_cut.tif
  gdal_translate -q -a_srs EPSG:4326 -a_ullr -81 40 -75 34 srtm/etopo5_cut.tif srtm/etopo5_ll.tif
  for lat in 35 36 37 38; do
    for lon in 80 79 78 77; do
      w=$((-lon)); n=$((lat + 1))
      gdalwarp -q -overwrite -te_srs EPSG:4326 \
        -te $(echo "$w - 1/7200" | bc -l) $(echo "$lat - 1/7200" | bc -l) \
        $(echo "$w + 1 + 1/7200" | bc -l) $(echo "$n + 1/7200" | bc -l) \
        -ts 3601 3601 -r cubicspline -ot Int16 srtm/etopo5_ll.tif "srtm/N${lat}W0${lon}.tif"
    done
  done
  gdalbuildvrt -q srtm/tiles.vrt srtm/N*.tif
  cp srtm/tiles.vrt srtm/tiles_ovr.vrt
  gdaladdo -q -r average -ro srtm/tiles_ovr.vrt 2 4 8 16 32 64
fi

size=${SIZE:-640x360}
views=("-78,37,3000,0,-90" "-78.5,37.5,300,0,-60" "-78.6,37.4,50,20,-30")
run() {  # NAME VIEWINDEX OPTIONS...
  local name=$1 v=$2
  shift 2
  local out="$dir/$name.$v.png"
  /usr/bin/time -f "%e %M" -o "$dir/time.txt" "$bin" render synthetic:isabel --size "$size" \
    --layers globe,terrain,imagery,coastlines --camera="${views[$v]}" --vscale 5 --no-legend \
    --log-level warn --out "$out" "$@" >/dev/null
  read -r secs kb <"$dir/time.txt"
  local rmse="-"
  if [ "$name" != default ] && [ "$name" != etopo5 ]; then
    local ref="$dir/default.$v.png"
    case $name in srtm*) ref="$dir/etopo5.$v.png" ;; esac
    # compare exits 1 when the pictures differ at all.
    rmse=$( (compare -metric RMSE "$ref" "$out" null: 2>&1 || true) | sed -E 's/.*\((.*)\).*/\1/' |
      awk '{printf "%.2f", $1 * 255}')
  fi
  printf "| %s | %s | %.2f | %d | %s |\n" "$name" "${views[$v]}" "$secs" $((kb / 1024)) "$rmse"
}
echo "| configuration | camera (lon,lat,km,heading,pitch) | wall s | peak MB | RMSE vs default |"
echo "| --- | --- | --- | --- | --- |"
for v in 0 1 2; do
  run default $v
  run cog_21600 $v --imagery big_cog.tif
  run jpeg_21600 $v --imagery big.jpg
  run etopo5 $v --terrain etopo5
  run srtm_vrt $v --terrain srtm/tiles.vrt
  run srtm_vrt_overviews $v --terrain srtm/tiles_ovr.vrt
done
