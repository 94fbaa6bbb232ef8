#!/usr/bin/env bash
# The clients that run on a sensor host or a ground station link no PCL
# (nor VTK, which PCL pulls in): they only move scans and tracks. Fails
# naming each binary and the library it should not load.
#   links_no_pcl_test.sh BINARY...
set -euo pipefail
failed=0
for binary in "$@"; do
  if [[ ! -x "$binary" ]]; then
    echo "FAIL: $binary is not an executable"
    failed=1
    continue
  fi
  found=$(ldd "$binary" | grep -Eo 'lib(pcl|vtk)[^ ]*' | sort -u || true)
  if [[ -n "$found" ]]; then
    echo "FAIL: $(basename "$binary") loads: $(echo "$found" | tr '\n' ' ')"
    failed=1
  else
    echo "ok: $(basename "$binary") loads no PCL or VTK library ($(ldd "$binary" | wc -l) libraries)"
  fi
done
exit "$failed"
