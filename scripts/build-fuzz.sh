#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with clang, apart from the gcc
# meson build: every source a target needs is compiled here with
# -fsanitize=fuzzer-no-link,address,undefined (the target itself with
# -fsanitize=fuzzer), so the code under test is instrumented for coverage and
# checked by ASan and UBSan; system libraries (GLib, json-glib, GStreamer,
# OpenCV) are used as installed, uninstrumented.
#
#   scripts/build-fuzz.sh [OUTDIR]      (default: build-fuzz)
#
# Needs clang-14 and libclang-rt-14-dev (Debian), flatc, and the -dev packages
# the meson build needs. Prints the paths of the targets it built.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=${1:-build-fuzz}
mkdir -p "$out/obj" "$out/gen"
CXX=${CXX:-clang++-14}
command -v "$CXX" >/dev/null || { echo "build-fuzz: $CXX not found (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 1; }

flatc --cpp -o "$out/gen" lib/pose/net/tflite_schema.fbs

pkgs="gstreamer-1.0 gstreamer-video-1.0 json-glib-1.0 opencv4 libxml-2.0"
# shellcheck disable=SC2086
cflags=$(pkg-config --cflags $pkgs)
# shellcheck disable=SC2086
libs=$(pkg-config --libs $pkgs)
common=(-std=c++17 -g -O1 -fno-omit-frame-pointer -Ilib -Itools -I"$out/gen"
        -fsanitize=address,undefined -fno-sanitize-recover=undefined)
lib_flags=("${common[@]}" -fsanitize=fuzzer-no-link)

# Object per source, rebuilt when the source or any header of lib/ and tools/
# is newer (a header that changed a struct's layout, compiled into one object
# and not another, made the objects disagree: a false heap overflow).
compile() {
  local src=$1 obj="$out/obj/$(echo "$1" | tr / _).o"
  if [[ ! -f $obj || $src -nt $obj || -n $(find lib tools -name '*.h' -newer "$obj" -print -quit) ]]; then
    # shellcheck disable=SC2086
    "$CXX" "${lib_flags[@]}" $cflags -c "$src" -o "$obj" >&2
  fi
  echo "$obj"
}

json_srcs=(lib/gst/pose/pose_json.cpp lib/gst/pose/pose_meta.cpp lib/gst/pose/pose_types.cpp
           lib/gst/pose/pose_tensor_meta.cpp lib/pose/io/json_scan.cpp lib/pose/models.cpp)
declare -A target_srcs=(
  [fuzz_json_lines]="${json_srcs[*]}"
  [fuzz_openpose_json]="${json_srcs[*]}"
  [fuzz_coco_json]="tools/coco_eval.cpp lib/pose/io/json_scan.cpp lib/pose/io/regular_file.cpp"
  [fuzz_tf_graph_patch]="lib/pose/net/tf_graph_patch.cpp"
  [fuzz_tflite_import]="lib/pose/net/tflite_reader.cpp lib/pose/io/regular_file.cpp lib/pose/net/graph.cpp lib/pose/net/tflite_graph.cpp lib/pose/net/opencv_graph.cpp"
  [fuzz_tf_graph]="lib/pose/net/tf_graph.cpp lib/pose/net/graph.cpp lib/pose/io/regular_file.cpp"
  [fuzz_tfjs_import]="lib/pose/net/tfjs_graph.cpp lib/pose/net/tf_graph.cpp lib/pose/net/graph.cpp lib/pose/io/json_scan.cpp lib/pose/io/regular_file.cpp"
)
# MQTT settings against libmosquitto's own checks (needs libmosquitto-dev, libssl-dev).
if pkg-config --exists libmosquitto openssl; then
  target_srcs[fuzz_mqtt_topic]="lib/pose/io/mqtt_publisher.cpp lib/pose/io/regular_file.cpp"
fi
if [[ -f lib/pose/net/openvino_ir.h && -f tests/fuzz/fuzz_openvino_ir.cpp ]]; then
  target_srcs[fuzz_openvino_ir]="lib/pose/net/openvino_ir.cpp lib/pose/net/graph.cpp lib/pose/io/regular_file.cpp"
fi

for target in "${!target_srcs[@]}"; do
  objs=()
  for src in ${target_srcs[$target]}; do objs+=("$(compile "$src")"); done
  # shellcheck disable=SC2086
  "$CXX" "${common[@]}" -fsanitize=fuzzer $cflags "tests/fuzz/$target.cpp" "${objs[@]}" $libs \
    $( [[ $target == fuzz_openvino_ir ]] && pkg-config --libs libxml-2.0 ) \
    $( [[ $target == fuzz_mqtt_topic ]] && pkg-config --libs libmosquitto openssl ) -o "$out/$target"
  echo "$out/$target"
done
