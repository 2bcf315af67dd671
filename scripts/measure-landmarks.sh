#!/bin/bash
# Hands and faces on the shared video, measured (docs/HANDS_FACES.md):
#  - frame rate of the full pipeline without and with `posehand ! poseface`,
#    in one run (the two pipelines one after the other, each timed whole);
#  - consistency: each hand's point 0 against the body's wrist (in forearm
#    lengths), the share of face points inside OpenPose's head box;
#  - jitter: how far the hand's points move from frame to frame relative to
#    the hand's own wrist point (so whole-hand motion does not count), in
#    pixels and in hand sizes.
# Usage: bash scripts/measure-landmarks.sh [frames] (default 100), from the
# repository root after `ninja -C build` and scripts/fetch-model.sh.
# HAND_PROPS and FACE_PROPS add properties to posehand and poseface
# (e.g. HAND_PROPS=max-people=2).
set -euo pipefail
frames=${1:-100}
video=../shared/data/video/video.avi
export GST_PLUGIN_PATH=${GST_PLUGIN_PATH:-build/gst}
export GST_POSE_MODEL_DIR=${GST_POSE_MODEL_DIR:-models}
mkdir -p out
head="filesrc location=$video ! decodebin ! videoconvert ! identity eos-after=$frames ! posepaf ! poseparse ! posetrack"
run() {  # name, middle
  local start end
  start=$(date +%s.%N)
  gst-launch-1.0 -q $head $2 ! posemeta location=out/landmarks-$1.jsonl ! fakesink sync=false
  end=$(date +%s.%N)
  python3 -c "print('$1: %d frames in %.1f s, %.2f fps' % ($frames, $end - $start, $frames / ($end - $start)))"
}
run body ""
run hands-faces "! posehand ${HAND_PROPS:-} ! poseface ${FACE_PROPS:-}"
python3 - out/landmarks-hands-faces.jsonl <<'PY'
import json, math, statistics, sys
frames = [json.loads(l) for l in open(sys.argv[1])]
wrist_d, face_in, jitter_px, jitter_rel = [], [], [], []
hands = faces = arms = 0
prev = {}
def dist(a, b): return math.hypot(a[0] - b[0], a[1] - b[1])
for f in frames:
    cur = {}
    for p in f["people"]:
        k = p["keypoints"]
        for key, (s, e, w) in (("hand_right", (2, 3, 4)), ("hand_left", (5, 6, 7))):
            if min(k[s][2], k[e][2], k[w][2]) > 0.1: arms += 1
            h = p.get(key)
            if not h: continue
            hands += 1
            forearm = dist(k[w], k[e])
            if forearm > 0: wrist_d.append(dist(h[0], k[w]) / forearm)
            cur[(p["id"], key)] = h
            old = prev.get((p["id"], key))
            if old and p["id"] >= 0:
                size = max(max(q[0] for q in h) - min(q[0] for q in h),
                           max(q[1] for q in h) - min(q[1] for q in h))
                d = statistics.mean(dist((h[i][0] - h[0][0], h[i][1] - h[0][1]),
                                         (old[i][0] - old[0][0], old[i][1] - old[0][1]))
                                    for i in range(1, 21))
                jitter_px.append(d)
                if size > 0: jitter_rel.append(d / size)
        fc = p.get("face")
        if fc:
            faces += 1
            xs = [q[0] for q in fc]; ys = [q[1] for q in fc]
            # the head box: the face crop's rule in lib/pose/landmarks/crops.h
            nose, neck, reye, leye, rear, lear = (k[i] for i in (0, 1, 14, 15, 16, 17))
            est = []
            if nose[2] > 0.1 and neck[2] > 0.1:
                est.append(((nose[0] + neck[0]) / 2, (nose[1] + neck[1]) / 2, 2 * dist(nose, neck)))
            if reye[2] > 0.1 and leye[2] > 0.1:
                est.append(((reye[0] + leye[0]) / 2, (reye[1] + leye[1]) / 2, 3 * dist(reye, leye)))
            if rear[2] > 0.1 and lear[2] > 0.1:
                est.append(((rear[0] + lear[0]) / 2, (rear[1] + lear[1]) / 2, 2 * dist(rear, lear)))
            if est:
                cx = statistics.mean(e[0] for e in est); cy = statistics.mean(e[1] for e in est)
                side = statistics.mean(e[2] for e in est)
                face_in.append(sum(abs(x - cx) <= side / 2 and abs(y - cy) <= side / 2
                                   for x, y in zip(xs, ys)) / len(xs))
    prev = cur
def q(v, p): return sorted(v)[min(len(v) - 1, int(p * len(v)))] if v else float("nan")
print("frames %d, arms with wrist/elbow/shoulder > 0.1: %d, hands %d, faces %d" % (len(frames), arms, hands, faces))
print("wrist distance (forearms): median %.3f, 90th %.3f, max %.3f" % (q(wrist_d, .5), q(wrist_d, .9), max(wrist_d, default=float('nan'))))
print("face points inside the head box: median %.3f, min %.3f" % (q(face_in, .5), min(face_in, default=float('nan'))))
print("hand jitter relative to its wrist: median %.2f px (%.3f hand sizes), 90th %.2f px, %d frame pairs" % (q(jitter_px, .5), q(jitter_rel, .5), q(jitter_px, .9), len(jitter_px)))
PY
