#!/usr/bin/env bash
# Lists the functions in engine/ and app/ longer than N lines (default 80), longest first, as
# "LINES FILE:LINE NAME" (universal-ctags; docs/ARCHITECTURE.md, convention 13: a function
# reads in one screen, and a longer one says why).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
command -v ctags >/dev/null || { echo "function_lengths.sh: needs universal-ctags (apt-get install universal-ctags)" >&2; exit 2; }
ctags -R --languages=C++ --kinds-C++=f --fields=+ne -x --_xformat='%{end} %n %F %N' engine app |
  awk -v n="${1:-80}" '$1 != "-" { len = $1 - $2 + 1; if (len > n) print len, $3 ":" $2, $4 }' |
  sort -rn
