#!/usr/bin/env bash
# The server loads only the PCL modules its detector uses and no VTK: the
# runtime image installs the server's libraries and nothing of PCL's io or
# visualization, which bring VTK, LLVM, mesa, MPI and PROJ (hundreds of MB;
# deploy/README.md, "Image"). pcl_common and pcl_filters are what
# lib/detect/voxel_downsample.cc links (VoxelGrid); libpcl_filters.so itself
# needs sample_consensus, search, kdtree and octree. Fails naming each
# library that is not allowed; prints the number of libraries ldd lists.
#   server_links_test.sh SERVER_BINARY
set -euo pipefail
binary=${1:?usage: server_links_test.sh SERVER_BINARY}
if [[ ! -x "$binary" ]]; then
  echo "FAIL: $binary is not an executable"
  exit 1
fi
libraries=$(ldd "$binary")
if grep -q 'not found' <<<"$libraries"; then
  echo "FAIL: $(basename "$binary") has unresolved libraries:"
  grep 'not found' <<<"$libraries"
  exit 1
fi
allowed_pcl='^libpcl_(common|filters|sample_consensus|search|kdtree|octree)\.so'
failed=0
for library in $(grep -Eo 'lib(pcl|vtk)[^ ]*' <<<"$libraries" | sort -u); do
  if [[ "$library" == libvtk* ]]; then
    echo "FAIL: $(basename "$binary") loads VTK: $library"
    failed=1
  elif [[ ! "$library" =~ $allowed_pcl ]]; then
    echo "FAIL: $(basename "$binary") loads a PCL module the detector does not use: $library"
    failed=1
  fi
done
# Guards the test itself: the server serves gRPC, so a list without
# libgrpc++ means ldd's output is no longer what the patterns above read.
if ! grep -q 'libgrpc++\.so' <<<"$libraries"; then
  echo "FAIL: ldd lists no libgrpc++ for $(basename "$binary"): is this the server?"
  failed=1
fi
[[ "$failed" -eq 0 ]] &&
  echo "ok: $(basename "$binary") loads no VTK and no PCL module beyond common and filters with their dependencies" \
    "($(wc -l <<<"$libraries") libraries)"
exit "$failed"
