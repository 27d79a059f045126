#!/usr/bin/env bash
# Installs what atmoglobe needs (Debian 12), builds it, and starts the viewer on the default data.
# Without a display (DISPLAY and WAYLAND_DISPLAY unset) it renders the default view headless to a
# PNG and prints its path. Extra arguments go to atmoglobe (e.g. --size 1920x1080).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/deps.sh"
atmo_install_missing
atmo_build atmoglobe  # the executable only: the tests are scripts/test.sh's
exe="$ATMO_BUILD/bin/atmoglobe"
if [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; then
  exec "$exe" view "$@"
fi
out_dir=${ATMO_OUT:-$ATMO_ROOT/out}
mkdir -p "$out_dir"
exec "$exe" render "$@" --out "$out_dir/atmoglobe.png"
