#!/usr/bin/env bash
# Prints the rows of docs/DATA.md's table of Debian's sample files ("Debian's sample files"):
# for every file of the ncarg cdf and nug samples (libncarg-data) and ferret's datasets
# (ferret-datasets), what `atmoglobe info` makes of it: a volume's grid, a file of 2D fields
# only (drawn over the ground) or the reason it is refused. tests/app/test_samples.cpp runs the
# table as docs/DATA.md has it; run this to make the rows anew after a reader changes, and
# check each reason before pasting them in.
# Usage: scripts/sample_table.sh [path/to/atmoglobe]
set -u
exe=${1:-build/bin/atmoglobe}
for f in /usr/share/ncarg/data/cdf/*.cdf /usr/share/ncarg/data/cdf/*.nc \
         /usr/share/ncarg/data/nug/*.nc /usr/share/ferret-vis/data/*.cdf /usr/share/ferret-vis/data/*.nc; do
  [ -f "$f" ] || continue
  out=$("$exe" info "$f" --log-level error 2>&1)
  rc=$?
  if [ "$rc" = 0 ]; then
    grid=$(printf '%s\n' "$out" | sed -n 's/^  grid *\([0-9].*\(levels\|(2D fields)\)\).*/\1/p' | head -1)
    echo "| \`$f\` | opens | $grid |"
  else
    reason=$(printf '%s\n' "$out" | tail -1 | sed "s|^atmoglobe info: error: $f: ||")
    echo "| \`$f\` | refused | $reason |"
  fi
done
