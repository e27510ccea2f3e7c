#!/bin/sh
# The engine (libfurrow_graph.so) links neither OpenMesh nor OpenCV: a plugin
# or a program on the engine alone does not pull the mesh kernel or OpenCV's
# libraries in. ENGINE's dynamic dependencies (ldd) must name oneTBB (it is
# the engine) and neither. With WITNESS, a library that links OpenCV (the
# video module), the check must flag it: it can fail.
#
#   scripts/check-engine-links.sh ENGINE [WITNESS]
set -eu
flagged() { ldd "$1" | grep -Ei 'openmesh|opencv' || true; }
deps=$(ldd "$1") || { echo "ldd cannot read $1"; exit 1; }
echo "$deps" | grep -q 'libtbb' || { echo "$1 does not link oneTBB: not the engine?"; exit 1; }
bad=$(flagged "$1")
if [ -n "$bad" ]; then
  echo "$1 links:"
  echo "$bad"
  exit 1
fi
if [ $# -gt 1 ]; then
  [ -n "$(flagged "$2")" ] || { echo "the check did not flag $2, which links OpenCV"; exit 1; }
fi
echo "$1 links neither OpenMesh nor OpenCV"
