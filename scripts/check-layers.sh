#!/bin/sh
# The layer rule over include paths (docs/architecture.md, "The layers"):
#   base/ includes nothing of the project outside base/;
#   graph/ (the engine) includes base/ and graph/ only: no stage, no runner;
#   a stage's library (the files of nodes/<stage>/'s add_library, and the
#   headers of the same names) includes base/ and other stage libraries,
#   never the engine (graph/), a value type (nodes/values/) nor an adapter
#   (a *_node(s).cpp, a module), and the stage libraries form no cycle.
# Exit 1 listing each include that breaks it.
#
#   scripts/check-layers.sh [ROOT]
#   scripts/check-layers.sh --self-test   # a tree with a crossing of each kind and a cycle fails, naming them
set -eu
if [ "${1:-}" = "--self-test" ]; then  # a tree with one crossing of each kind: all four named
  dir=$(mktemp -d)
  trap 'rm -rf "$dir"' EXIT
  mkdir -p "$dir/base" "$dir/graph" "$dir/nodes/st"
  printf '#include "graph/value.h"\n' > "$dir/base/a.cpp"
  printf '#include "nodes/x.h"\n' > "$dir/graph/b.cpp"
  printf 'add_library(furrow_st STATIC lib.cpp)\n' > "$dir/nodes/st/CMakeLists.txt"
  printf '#include "graph/registry.h"\n#include "nodes/st/st_node.h"\n' > "$dir/nodes/st/lib.cpp"
  mkdir -p "$dir/nodes/a" "$dir/nodes/b"  # and two stage libraries that include each other
  printf 'add_library(furrow_a STATIC a.cpp)\n' > "$dir/nodes/a/CMakeLists.txt"
  printf 'add_library(furrow_b STATIC b.cpp)\n' > "$dir/nodes/b/CMakeLists.txt"
  printf '#include "nodes/b/b.h"\n' > "$dir/nodes/a/a.cpp"
  printf '#include "nodes/a/a.h"\n' > "$dir/nodes/b/b.cpp"
  out=$("$0" "$dir") && { echo "self-test: crossings passed"; exit 1; }
  n=$(echo "$out" | grep -c ' includes ')
  [ "$n" -eq 4 ] || { echo "self-test: $n of 4 crossings named: $out"; exit 1; }
  echo "$out" | grep -q 'in a cycle' || { echo "self-test: the cycle not named: $out"; exit 1; }
  echo "self-test: the four crossings and the cycle named"
  exit 0
fi
root=${1:-$(dirname "$0")/..}
cd "$root"
bad=""
includes() { grep -Hn '^#include "' "$@" 2>/dev/null | sed 's/^\([^:]*\):\([0-9]*\):#include "\([^"]*\)".*/\1:\2 \3/'; }
report() { bad="$bad
$1"; }

for line in $(includes $(find base -name '*.h' -o -name '*.cpp') | tr ' ' '|'); do
  case "${line#*|}" in base/*) ;; *) report "base must include only base/: ${line%|*} includes ${line#*|}" ;; esac
done
for line in $(includes $(find graph -name '*.h' -o -name '*.cpp') | tr ' ' '|'); do
  case "${line#*|}" in base/*|graph/*) ;; *) report "graph/ must include only base/ and graph/: ${line%|*} includes ${line#*|}" ;; esac
done
# The stage libraries' sources, from their add_library lists; and which
# stage each library includes, for the cycle check below.
edges=""
for cm in nodes/*/CMakeLists.txt; do
  dir=$(dirname "$cm")
  stage=$(basename "$dir")
  for src in $(awk '/add_library\(/{on=1} on{print} on&&/\)/{on=0}' "$cm" | tr ' ()' '\n\n\n' | grep '\.cpp$'); do
    files="$dir/$src"
    [ -f "$dir/${src%.cpp}.h" ] && files="$files $dir/${src%.cpp}.h"
    for line in $(includes $files | tr ' ' '|'); do
      inc=${line#*|}
      case "$inc" in
        graph/*|runner/*|plugins/*) report "a stage library must not include the engine or the runner: ${line%|*} includes $inc" ;;
        *_node.h|*_nodes.h|*_module.h) report "a stage library must not include an adapter: ${line%|*} includes $inc" ;;
        nodes/values/*) report "a stage library must not include a value type (values sit above the stages): ${line%|*} includes $inc" ;;
        nodes/*/*)
          other=${inc#nodes/}
          other=${other%%/*}
          [ "$other" != "$stage" ] && edges="$edges
$other $stage" ;;
      esac
    done
  done
done
# The stage libraries build on one another without a cycle (tsort names one).
cycle=$(printf '%s\n' "$edges" | grep . | tsort 2>&1 >/dev/null || true)
[ -n "$cycle" ] && report "the stage libraries include one another in a cycle: $(echo "$cycle" | tr '\n' ' ')"
if [ -n "$bad" ]; then
  echo "includes across the layers:$bad"
  exit 1
fi
echo "base, graph and every stage library include only the layers below them"
