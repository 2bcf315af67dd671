#!/usr/bin/env bash
# Tracking figures on a video (docs/TRACKING.md): runs the network on every
# frame once (posepaf ! poseparse ! posemeta, the default model), then
# build/tests/bench/track_video_figures on those JSON lines: ids per person,
# keypoint jitter with and without smoothing, and for inference-interval 2
# and 3 how far posetrack's predicted poses lie from what the network finds
# on the skipped frames (OKS), against keeping the stale poses. It then runs
# the element itself with posepaf inference-interval=2 ! posetrack and counts
# the predicted frames and ids in its output.
#
#   scripts/measure-tracking.sh [VIDEO] [OUTDIR]   (defaults: shared video, out/tracking)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
video="${1:-$root/../shared/data/video/video.avi}"
out="${2:-$root/out/tracking}"
build="${GST_POSE_BUILD_DIR:-$root/build}"
mkdir -p "$out"
export GST_PLUGIN_PATH_1_0="$build/gst"
ninja -C "$build" gst/libgstpose.so tests/bench/track_video_figures >/dev/null

decode="filesrc location=$video ! qtdemux ! h264parse ! avdec_h264 ! videoconvert"
if [[ ! -s "$out/raw.jsonl" ]]; then
  gst-launch-1.0 -q $decode ! posepaf ! poseparse ! posemeta location="$out/raw.jsonl" ! fakesink
fi
"$build/tests/bench/track_video_figures" "$out/raw.jsonl"

# The element: every second frame inferred, the others predicted.
gst-launch-1.0 -q $decode ! posepaf inference-interval=2 ! poseparse ! posetrack ! \
  posemeta location="$out/interval2.jsonl" ! fakesink
python3 - "$out/interval2.jsonl" <<'PY'
import json, sys
frames = [json.loads(l) for l in open(sys.argv[1])]
pred = sum(1 for f in frames if any(p.get("predicted") for p in f["people"]))
ids = {p["id"] for f in frames for p in f["people"]}
print(f"\nposetrack, inference-interval=2: {len(frames)} frames, {pred} with predicted people, "
      f"{len(ids)} distinct ids, untracked {sum(1 for f in frames for p in f['people'] if p['id'] < 0)}")
PY
