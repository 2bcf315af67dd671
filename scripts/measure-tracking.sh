#!/usr/bin/env bash
# Tracking figures on a video (docs/TRACKING.md): runs the network on every
# frame once (posepaf ! poseparse ! posemeta, the default model), then
# build/tests/bench/track_video_figures on those JSON lines: ids per person,
# keypoint jitter with and without smoothing, and for inference-interval 2
# and 3 how far posetrack's predicted poses lie from what the network finds
# on the skipped frames (OKS), by the motion model and by Lucas-Kanade
# optical flow, against keeping the stale poses. It then runs the element
# itself with posepaf inference-interval=2 ! posetrack (POSETRACK_ARGS adds
# properties, e.g. "predict-with=motion") and compares its predicted poses
# with the network's on the same frames. The id figures of docs/ACCURACY.md
# "Tracking" (id switches between consecutive frames among IoU > 0.6 pairs,
# distinct ids) come from track_video_figures on the 1280x720 run (50 fps
# and every second frame, 25 fps) and on a second network run at 640x360,
# 25 fps (videoscale ! videorate, as a live camera would give).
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
"$build/tests/bench/track_video_figures" "$out/raw.jsonl" "$video"

# The same video as a 640x360, 25 fps stream.
if [[ ! -s "$out/raw-640x360-25.jsonl" ]]; then
  gst-launch-1.0 -q $decode ! videoscale ! videorate ! video/x-raw,width=640,height=360,framerate=25/1 ! \
    posepaf ! poseparse ! posemeta location="$out/raw-640x360-25.jsonl" ! fakesink
fi
echo
echo "640x360, 25 fps:"
"$build/tests/bench/track_video_figures" "$out/raw-640x360-25.jsonl" "$video" | sed -n '/^id figures/,/^$/p'

# The element: every second frame inferred, the others predicted.
gst-launch-1.0 -q $decode ! posepaf inference-interval=2 ! poseparse ! posetrack ${POSETRACK_ARGS:-} ! \
  posemeta location="$out/interval2.jsonl" ! fakesink
python3 - "$out/interval2.jsonl" "$out/raw.jsonl" <<'PY'
# Cross-check of track_video_figures' simulation: the element's predicted
# poses against the network's poses on the same frames (OKS, greedy pairing,
# COCO's sigmas for COCO-18 as in lib/pose/track/tracker.cpp).
import json, math, sys
frames = [json.loads(l) for l in open(sys.argv[1])]
raw = [json.loads(l) for l in open(sys.argv[2])]
sig = [.026, .079, .079, .072, .062, .079, .072, .062, .107, .087, .089, .107, .087, .089,
       .025, .025, .035, .035]
def oks(a, b, area):
    s, n = 0.0, 0
    for k, (p, q) in enumerate(zip(a, b)):
        if p[2] <= 0 or q[2] <= 0: continue
        d2 = (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2
        s += math.exp(-d2 / (2 * max(area, 16) * (2 * sig[k]) ** 2)); n += 1
    return s / n if n else None
pred = sum(1 for f in frames if any(p.get("predicted") for p in f["people"]))
ids = {p["id"] for f in frames for p in f["people"]}
total, people = 0.0, 0
for f, r in zip(frames, raw):
    if not any(p.get("predicted") for p in f["people"]): continue
    pairs = []
    for g, t in enumerate(r["people"]):
        for h, q in enumerate(f["people"]):
            o = oks(t["keypoints"], q["keypoints"], t["bbox"][2] * t["bbox"][3])
            if o is not None: pairs.append((o, g, h))
    pairs.sort(reverse=True); gu, hu = set(), set()
    for o, g, h in pairs:
        if g in gu or h in hu: continue
        gu.add(g); hu.add(h); total += o
    people += len(r["people"])
print(f"\nposetrack, inference-interval=2: {len(frames)} frames, {pred} with predicted people, "
      f"{len(ids)} distinct ids, untracked {sum(1 for f in frames for p in f['people'] if p['id'] < 0)}; "
      f"predicted vs network on those frames: mean OKS {total / max(people, 1):.3f} over {people} people")
PY
