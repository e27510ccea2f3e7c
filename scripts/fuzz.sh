#!/usr/bin/env bash
# make fuzz: builds the loaders' libFuzzer targets (tests/fuzz) with clang,
# AddressSanitizer and UBSan into $BUILD (build-fuzz), gathers a seed corpus
# of the project's own files, and runs each target for $FUZZ_SECONDS (60 by
# default; the issue-16 check ran 600 each). A crash, a sanitizer report, a
# leak or an input taking over 10 s stops that target with its reproducer
# saved under $BUILD/findings/<target>/, and the script exits non-zero.
#   FUZZ_SECONDS=600 make fuzz        # ten minutes per target
#   FUZZ_TARGETS="ply obj" make fuzz  # some of them
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$here/build-fuzz}
seconds=${FUZZ_SECONDS:-60}
targets=${FUZZ_TARGETS:-"obj ply npy capture graph"}
jobs=${JOBS:-2}

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DFURROW_FUZZ=ON -DFURROW_WITH_TORCH=OFF -DFURROW_BUILD_TESTS=OFF
fi
cmake --build "$build" -j "$jobs" --target $(for t in $targets; do printf 'fuzz_%s ' "$t"; done)

# Seeds: the project's own files of each kind, and a few written here.
seeds=$build/seeds
rm -rf "$seeds"
mkdir -p "$seeds"/{obj,ply,npy,capture,graph}
find "$here/graphs" "$here/tests/data" -name '*.yaml' -exec cp -t "$seeds/graph" {} + 2>/dev/null || true
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1\nf 2/2 4/4 3/3\n' > "$seeds/obj/quad.obj"
printf 'o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\nf -1 -2 -3\ng b\nusemtl m\ns 1\n' > "$seeds/obj/polygon.obj"
printf 'ply\nformat ascii 1.0\ncomment seed\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float u\nproperty float v\nproperty uchar red\nelement face 2\nproperty list uchar int vertex_indices\nproperty list uchar float texcoord\nend_header\n0 0 0 0 0 1\n1 0 0 1 0 2\n0 1 0 0 1 3\n1 1 0 1 1 4\n3 0 1 2 6 0 0 1 0 0 1\n4 1 3 2 0 0\n' > "$seeds/ply/ascii.ply"
{ printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n'
  printf '\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x00\x00'
  printf '\x03\x00\x00\x00\x00\x01\x00\x00\x00\x02\x00\x00\x00'; } > "$seeds/ply/binary_le.ply"
{ printf 'ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\nelement face 1\nproperty list uchar ushort vertex_indices\nend_header\n'
  printf '\x00\x00\x00\x00\x00\x00\x00\x00%.0s' 1 2 3 4 5 6 7 8 9
  printf '\x03\x00\x00\x00\x01\x00\x02'; } > "$seeds/ply/binary_be.ply"
npy_header="{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }"
while [ $(( (${#npy_header} + 11) % 64 )) -ne 0 ]; do npy_header="$npy_header "; done
{ printf '\x93NUMPY\x01\x00'; printf "\\x$(printf %02x $(( (${#npy_header} + 1) % 256 )))\\x00"; printf '%s\n' "$npy_header"
  printf '\x00\x00\x80\x3f%.0s' 1 2 3 4 5 6; } > "$seeds/npy/f4.npy"
printf 'format: furrow-capture 1\nsubject: s01\nfps: 30\nframes: 12\nunits: cm\nface_model: procedural\nvideo: video.avi\ntopology: topology.obj\ncoarse: coarse/%%06d.npy\ndisplacement: displacement/%%06d.npy\nweights: weights.csv\nexpression_names: [neutral, smile]\n' > "$seeds/capture/capture.yaml"

status=0
for t in $targets; do
  corpus=$build/corpus/$t findings=$build/findings/$t
  mkdir -p "$corpus" "$findings"
  echo "== fuzz_$t: $seconds s from $(ls "$seeds/$t" | wc -l) seeds (corpus kept in $corpus)"
  # Leaks are reported too (ASan's default); -timeout makes a slow input a finding.
  if ! ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "$build/bin/fuzz_$t" "$corpus" "$seeds/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -artifact_prefix="$findings/" -print_final_stats=1 > "$build/fuzz_$t.log" 2>&1; then
    echo "fuzz_$t: FOUND a problem; see $build/fuzz_$t.log and $findings/"
    tail -30 "$build/fuzz_$t.log"
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::new_units_added" "$build/fuzz_$t.log" | tr '\n' ' '
    echo
  fi
done
exit $status
