#!/usr/bin/env bash
# Frames per second of the full pipeline (decode, posepaf, poseparse, posemeta,
# poseoverlay, encode; scripts/bench-pipeline.sh's "full") for every posepaf
# model preset at 432x368 and -1x368, median of RUNS runs each. The models
# are taken in turn within each round, so that drift hits all of them.
#
#   scripts/bench-models.sh [INPUT] [RUNS]     (defaults: shared video, 3)
#
# BENCH_MODELS overrides the list (preset names, or paths to model files).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
input="${1:-$root/../shared/data/video/video.avi}"
runs="${2:-3}"
models="${BENCH_MODELS:-lightweight-openpose mobilenet-v2-small lightweight-openpose-float mobilenet-v2-0.5 mobilenet-v2-0.75 mobilenet-v2-1.0 mobilenet-v2-1.4 mobilenet-v2-1.4-uint8 $root/../shared/models/pinto-mobilenetv2-pose/mobilenet_v2_1.0_224_uint8.tflite}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

declare -A fps
for ((i = 1; i <= runs; i++)); do
  for m in $models; do
    for w in 432 -1; do
      case "$m" in */*) prop="model-file=$m" ;; *) prop="model=$m" ;; esac
      key="$(basename "$m"),$w"
      BENCH_VARIANTS=full BENCH_POSEPAF="$prop net-width=$w" \
        bash "$root/scripts/bench-pipeline.sh" "$input" 1 > "$tmp/out.txt" 2>&1 || {
          cat "$tmp/out.txt" >&2
          exit 1
        }
      f=$(awk -F'|' '/poseoverlay ! encode/ {gsub(/ /, "", $4); print $4}' "$tmp/out.txt")
      echo "round $i: $key: $f fps" >&2
      fps[$key]="${fps[$key]:-} $f"
    done
  done
done

median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
echo
echo "input: $input, full pipeline, median fps of $runs runs"
echo "| model | 432x368 fps | -1x368 fps |"
echo "|---|---:|---:|"
for m in $models; do
  b="$(basename "$m")"
  printf '| %s | %.2f | %.2f |\n' "$b" "$(echo "${fps[$b,432]}" | median)" "$(echo "${fps[$b,-1]}" | median)"
done
