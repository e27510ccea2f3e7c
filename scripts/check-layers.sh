#!/bin/sh
# The layer rule over include paths (docs/architecture.md, "The layers"). A
# file's folder is its layer, and it includes only its own layer and those
# below it:
#   base/io          < base/geometry                 (the bottom room)
#   graph/api        < graph/load, graph/store < graph/run   (the engine; on base/io only)
#   base             < nodes/stages < nodes/values < nodes/adapters < nodes/modules/<m> < runner
#   plugins/<p>: base, the engine, the stages and the values, never an adapter or a module;
# and the stage libraries (nodes/stages/<stage>/) form no cycle, a module
# includes no other module, libtorch (<torch/...>) is included only by the
# learning stage and module, and every source under nodes/ sits in one of its
# four layers. tests/ and bench/ may include anything. And params are the
# engine's business: a node under nodes/ or plugins/ binds its params to an
# options struct (graph/api/param_binding.h) and never declares or reads one
# by name (NodeSpec::param_*, Params::get_*). Exit 1 listing each include or
# param access that breaks the rule.
#
#   scripts/check-layers.sh [ROOT]
#   scripts/check-layers.sh --self-test   # a tree with a crossing of each kind and a cycle fails, naming them
set -eu
if [ "${1:-}" = "--self-test" ]; then
  dir=$(mktemp -d)
  trap 'rm -rf "$dir"' EXIT
  mkdir -p "$dir/base/io" "$dir/base/geometry" "$dir/graph/api" "$dir/graph/load" "$dir/nodes/stages/a" "$dir/nodes/stages/b" \
    "$dir/nodes/values" "$dir/nodes/adapters/mesh" "$dir/nodes/modules/video" "$dir/nodes/modules/learning" "$dir/nodes/stray" \
    "$dir/plugins/p"
  printf '#include "base/geometry/tri_mesh.h"\n' > "$dir/base/io/a.cpp"           # io under geometry
  printf '#include "graph/api/value.h"\n' > "$dir/base/geometry/b.cpp"            # base under the engine
  printf '#include "base/geometry/tri_mesh.h"\n' > "$dir/graph/api/c.cpp"          # the engine on the mesh kernel
  printf '#include "graph/load/graph_def.h"\n' > "$dir/graph/api/d.cpp"            # api under load
  printf '#include "nodes/values/mesh.h"\n' > "$dir/nodes/stages/a/a.cpp"          # a stage on a value type
  printf '#include "nodes/stages/b/b.h"\n#include "graph/api/node.h"\n' > "$dir/nodes/stages/a/a2.cpp"  # ...and the engine
  printf '#include "nodes/stages/a/a.h"\n' > "$dir/nodes/stages/b/b.cpp"           # and a cycle a <-> b
  printf '#include "nodes/adapters/mesh/x.h"\n' > "$dir/nodes/values/v.cpp"        # a value on an adapter
  printf '#include "nodes/modules/video/y.h"\n' > "$dir/nodes/adapters/mesh/m.cpp" # an adapter on a module
  printf '#include "nodes/modules/video/y.h"\n' > "$dir/nodes/modules/learning/l.cpp"  # one module on another
  printf '#include <torch/torch.h>\n' > "$dir/nodes/adapters/mesh/t.cpp"          # libtorch outside learning
  printf '#include "nodes/adapters/mesh/x.h"\n' > "$dir/plugins/p/n.cpp"           # a plugin on an adapter
  printf 'int x;\n' > "$dir/nodes/stray/s.cpp"                                   # a file in no layer
  printf 's.param_int("n", 1, "doc");\nint n = ctx.params().get_int("n");\n' > "$dir/nodes/adapters/mesh/p.cpp"  # params by name
  out=$("$0" "$dir") && { echo "self-test: crossings passed"; exit 1; }
  n=$(echo "$out" | grep -c ' includes \|in no layer\|by name')
  [ "$n" -eq 14 ] || { echo "self-test: $n of 14 crossings named: $out"; exit 1; }
  echo "$out" | grep -q 'in a cycle' || { echo "self-test: the cycle not named: $out"; exit 1; }
  echo "self-test: the 14 crossings and the cycle named"
  exit 0
fi
root=${1:-$(dirname "$0")/..}
cd "$root"
bad=""
report() { bad="$bad
$1"; }
# The layers a file's folder may include, as path prefixes ("" when it is in no layer).
allowed() {
  case "$1" in
    base/io/*) echo "base/io/" ;;
    base/geometry/*) echo "base/" ;;
    base/*) echo "" ;;
    graph/api/*) echo "base/io/ graph/api/" ;;
    graph/load/*) echo "base/io/ graph/api/ graph/load/" ;;
    graph/store/*) echo "base/io/ graph/api/ graph/store/" ;;
    graph/run/*) echo "base/io/ graph/" ;;
    graph/*) echo "" ;;
    nodes/stages/*) echo "base/ nodes/stages/" ;;
    nodes/values/*) echo "base/ graph/ nodes/stages/ nodes/values/" ;;
    nodes/adapters/*) echo "base/ graph/ nodes/stages/ nodes/values/ nodes/adapters/" ;;
    nodes/modules/*)
      m=${1#nodes/modules/}
      echo "base/ graph/ nodes/stages/ nodes/values/ nodes/adapters/ nodes/modules/${m%%/*}/" ;;
    nodes/*) echo "" ;;
    plugins/*)
      p=${1#plugins/}
      echo "base/ graph/ nodes/stages/ nodes/values/ plugins/${p%%/*}/" ;;
    runner/*) echo "base/ graph/ nodes/ runner/" ;;
    *) echo "*" ;;
  esac
}
edges=""
for f in $(find base graph nodes plugins runner \( -name '*.h' -o -name '*.cpp' \) 2>/dev/null | sort); do
  ok=$(allowed "$f")
  if [ -z "$ok" ]; then
    report "$f is in no layer (base/io, base/geometry, graph/{api,load,store,run}, nodes/{stages,values,adapters,modules})"
    continue
  fi
  case "$f" in nodes/stages/learning/*|nodes/modules/learning/*) ;; *)
    for n in $(grep -n '^#include <torch/' "$f" | cut -d: -f1); do
      report "only the learning stage and module include libtorch: $f:$n includes torch"
    done ;;
  esac
  case "$f" in nodes/*|plugins/*)
    for n in $(grep -nE '\.param_(bool|int|float|string|choice|choices|path|floats|strings)\(|\.get_(bool|int|float|string|strings|floats)\("' "$f" | cut -d: -f1); do
      report "a node declares or reads a param by name (bind it: graph/api/param_binding.h): $f:$n"
    done ;;
  esac
  [ "$ok" = "*" ] && continue
  for inc in $(sed -n 's/^#include "\([^"]*\)".*/\1/p' "$f"); do
    case "$inc" in */*) ;; *) continue ;; esac  # generated headers (build_info.h) and same-folder names
    hit=""
    for p in $ok; do case "$inc" in "$p"*) hit=1 ;; esac; done
    [ -n "$hit" ] || report "$f's layer must not include another above it or beside it: $f includes $inc"
    case "$f" in nodes/stages/*)
      case "$inc" in nodes/stages/*)
        from=${f#nodes/stages/}; to=${inc#nodes/stages/}
        [ "${from%%/*}" != "${to%%/*}" ] && edges="$edges
${to%%/*} ${from%%/*}" ;;
      esac ;;
    esac
  done
done
# The stage libraries build on one another without a cycle (tsort names one).
cycle=$(printf '%s\n' "$edges" | grep . | tsort 2>&1 >/dev/null || true)
[ -n "$cycle" ] && report "the stage libraries include one another in a cycle: $(echo "$cycle" | tr '\n' ' ')"
if [ -n "$bad" ]; then
  echo "includes across the layers:$bad"
  exit 1
fi
echo "every file under base, graph, nodes, plugins and runner includes only its own layer and those below it; no node reads a param by name"
