#!/usr/bin/env bash
# The accuracy fingerprint of a build: COCO keypoint AP (6 decimals) and a hash of
# the keypoints found, per model and engine, on the regression-guard set
# (coco_val2017_mmpose) and on the pooled evaluation set. Two builds whose lines
# are equal found the same keypoints to the last bit; a refactor must keep them so.
#
#   scripts/ap-identity.sh [BUILD_DIR] > fingerprint.txt
#   diff before.txt after.txt
#
# Needs ../shared/data/eval and the models (scripts/fetch-model.sh). About 3-5
# minutes on 2 idle cores.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-build}"
case "$build" in /*) ;; *) build="$root/$build" ;; esac
tool="$build/tools/gst-pose-eval"
data="$root/../shared/data/eval"
[ -x "$tool" ] || { echo "ap-identity: $tool not found: build first (ninja -C $build)" >&2; exit 2; }
[ -d "$data" ] || { echo "ap-identity: $data not found (shared data)" >&2; exit 2; }
export GST_PLUGIN_PATH="$build/gst" OPENCV_LOG_LEVEL=ERROR
export GST_POSE_MODEL_DIR="$root/models"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
# The pooled set as tools/eval-all.sh makes it: every set in one file.
python3 - "$data" "$out/pooled.json" <<'PY'
import json, sys
data, dest = sys.argv[1], sys.argv[2]
names = ["coco_val2017_mmpose", "coco_train2017_cocomini", "crowdpose_mmpose",
         "ochuman_mmpose", "aic_mmpose", "mhp_mmpose"]
pooled = {"images": [], "annotations": [], "categories": [{"id": 1, "name": "person"}]}
for n, name in enumerate(names, 1):
    d = json.load(open(f"{data}/{name}/annotations.json"))
    off = n * 100000000
    for im in d["images"]:
        pooled["images"].append(dict(im, id=im["id"] + off, file_name=f"{name}/images/{im['file_name']}"))
    for a in d["annotations"]:
        pooled["annotations"].append(dict(a, id=a["id"] + off, image_id=a["image_id"] + off))
json.dump(pooled, open(dest, "w"))
PY
# model, then extra gst-pose-eval options
runs=(
  "default|"
  "default|--set engine=opencv"
  "accurate|"
  "fast|"
  "fast|--set engine=opencv"
  "fast|--set engine=onednn"
  "mobilenet-v2-1.4|"
  "mobilenet-v2-1.4|--set engine=opencv"
  "mobilenet-v2-1.4-uint8|"
  "lightweight-openpose-float|"
)
only="${AP_IDENTITY_ONLY:-}"
for run in "${runs[@]}"; do
  [ -n "$only" ] && [[ "$run" != *"$only"* ]] && continue
  model="${run%%|*}" extra="${run#*|}"
  for set in guard pooled; do
    if [ "$set" = guard ]; then ann="$data/coco_val2017_mmpose/annotations.json" img="$data/coco_val2017_mmpose/images"
    else ann="$out/pooled.json" img="$data"; fi
    # shellcheck disable=SC2086
    ap=$("$tool" -q -m "$model" $extra -a "$ann" -i "$img" -r "$out/r.json" 2>&1 | sed -n 's/^AP=//p')
    hash=$(python3 -c 'import json,sys,hashlib; r=json.load(open(sys.argv[1])); print(hashlib.sha256(json.dumps(sorted((d["image_id"],d["keypoints"],round(d["score"],9)) for d in r)).encode()).hexdigest()[:16])' "$out/r.json")
    printf '%-28s %-22s %-6s AP=%s keypoints=%s\n' "$model" "${extra:--}" "$set" "${ap:-FAILED}" "$hash"
  done
done
