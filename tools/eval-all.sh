#!/usr/bin/env bash
# Reproduces the accuracy tables of docs/ACCURACY.md: COCO keypoint AP of the
# default model on every shared evaluation set, for each network size and
# scale count, then one post-processing setting at a time.
#
#   tools/eval-all.sh [BUILD_DIR] [SECTION...]
#
# BUILD_DIR defaults to build/. SECTION is any of: sizes, postproc, score
# (default: all). Results and logs go to out/eval/<config>/<set>.{json,log};
# the Markdown tables go to stdout (and out/eval/tables.md).
# Needs ../shared/data/eval and the default model (scripts/fetch-model.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-build}"
shift || true
sections=("$@")
[ ${#sections[@]} -eq 0 ] && sections=(sizes postproc score)
case "$build" in /*) ;; *) build="$root/$build" ;; esac
tool="$build/tools/gst-pose-eval"
data="$root/../shared/data/eval"
out="$root/out/eval"
[ -x "$tool" ] || { echo "eval-all: $tool not found: build first (ninja -C $build)" >&2; exit 2; }
[ -d "$data" ] || { echo "eval-all: $data not found (shared data)" >&2; exit 2; }
export GST_PLUGIN_PATH="$build/gst${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}"
export OPENCV_LOG_LEVEL=ERROR
mkdir -p "$out"
sets=(coco_val2017_mmpose coco_train2017_cocomini crowdpose_mmpose ochuman_mmpose aic_mmpose mhp_mmpose)
tables="$out/tables.md"
: > "$tables"

emit() { echo "$*" | tee -a "$tables"; }

# run NAME ARGS...: evaluates every set with the extra tool arguments; prints
# one table row "| NAME | AP set1 | ... | mean |" (AP to 3 decimals).
run() {
  local name="$1"; shift
  local dir="$out/$name" row="| $name |" sum=0 n=0 ap t0 t1
  mkdir -p "$dir"
  t0=$(date +%s)
  for s in "${sets[@]}"; do
    if ! "$tool" --annotations "$data/$s/annotations.json" --images "$data/$s/images" \
        --results "$dir/$s.json" "$@" > "$dir/$s.txt" 2> "$dir/$s.log"; then
      echo "eval-all: $name on $s failed, see $dir/$s.log" >&2
      row="$row failed |"
      continue
    fi
    ap=$(sed -n 's/^AP=//p' "$dir/$s.txt")
    row="$row $(printf '%.3f' "$ap") |"
    sum=$(awk -v a="$sum" -v b="$ap" 'BEGIN { print a + b }')
    n=$((n + 1))
  done
  t1=$(date +%s)
  row="$row $(awk -v a="$sum" -v n="$n" 'BEGIN { printf "%.3f", n ? a / n : 0 }') | $((t1 - t0)) s |"
  emit "$row"
}

header() {
  emit ""
  emit "$1"
  emit ""
  local h="| configuration |" sep="|---|"
  for s in "${sets[@]}"; do h="$h $s |"; sep="$sep---|"; done
  emit "$h mean | time |"
  emit "$sep---|---|"
}

for section in "${sections[@]}"; do
  case "$section" in
    sizes)
      header "### Network size and scales (poseparse defaults)"
      run "432x368-s1" --net-width 432 --net-height 368 --scale-number 1
      run "432x368-s3" --net-width 432 --net-height 368 --scale-number 3
      run "-1x368-s1" --net-width -1 --net-height 368 --scale-number 1
      run "-1x368-s3" --net-width -1 --net-height 368 --scale-number 3
      ;;
    postproc)
      # One setting at a time against the defaults (432x368, one scale).
      header "### Post-processing, one setting at a time (432x368, one scale)"
      run "defaults"
      for v in 0.02 0.1 0.15 0.2; do run "peak-threshold=$v" --set "peak-threshold=$v"; done
      for v in 0.01 0.1 0.2; do run "paf-threshold=$v" --set "paf-threshold=$v"; done
      for v in 0.5 0.7 0.8 0.9; do run "min-above-fraction=$v" --set "min-above-fraction=$v"; done
      for v in 2 4 6; do run "min-parts=$v" --set "min-parts=$v"; done
      for v in 0.05 0.2 0.3 0.5 0.6; do run "min-score=$v" --set "min-score=$v"; done
      ;;
    score)
      header "### Person score written to the results"
      run "score=openpose"
      run "score=mean" --person-score mean
      ;;
    *) echo "eval-all: unknown section '$section' (sizes, postproc, score)" >&2; exit 2 ;;
  esac
done
echo "tables written to $tables" >&2
