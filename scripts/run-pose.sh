#!/usr/bin/env bash
# The main job: pose estimation on a video, written as an annotated MP4 and one
# JSON line per frame.
#
#   scripts/run-pose.sh [INPUT] [OUTDIR]
#
# INPUT defaults to ../shared/data/video/video.avi (an MP4 with H.264 video and
# an AAC track, which is ignored); OUTDIR defaults to out/. Uses the plugin in
# build/gst (override with GST_POSE_BUILD_DIR). Extra posepaf properties can be
# passed in GST_POSE_PAF_ARGS (e.g. GST_POSE_PAF_ARGS="net-height=256").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

input="${1:-$root/../shared/data/video/video.avi}"
outdir="${2:-$root/out}"
build="${GST_POSE_BUILD_DIR:-$root/build}"
# oneDNN's OpenMP threads sleep instead of spinning while they wait, so they
# do not take the cores from the decoder and encoder (docs/PERFORMANCE.md,
# "1 and 2 threads, and OpenMP's wait policy"); libgomp reads this once, at
# load, so only the environment can set it. A value the caller exported wins.
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"

if [ ! -f "$input" ]; then
  echo "run-pose: input '$input' not found; give a video file as the first argument" >&2
  exit 1
fi
if ! ls "$build"/gst/libgstpose.* >/dev/null 2>&1; then
  echo "run-pose: no plugin in $build/gst; build first: meson setup build && ninja -C build" >&2
  exit 1
fi
command -v gst-launch-1.0 >/dev/null || {
  echo "run-pose: gst-launch-1.0 not found (apt-get install gstreamer1.0-tools)" >&2
  exit 1
}

mkdir -p "$outdir"
input="$(cd "$(dirname "$input")" && pwd)/$(basename "$input")"
outdir="$(cd "$outdir" && pwd)"
stem="$(basename "${input%.*}")"
video_out="$outdir/$stem-pose.mp4"
json_out="$outdir/$stem-pose.jsonl"
rm -f "$video_out" "$json_out"

export GST_PLUGIN_PATH="$build/gst${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}"
# The source tree's models (scripts/fetch-model.sh), after any folders already set.
export GST_POSE_MODEL_DIR="${GST_POSE_MODEL_DIR:+$GST_POSE_MODEL_DIR:}$root/models"
gst-inspect-1.0 posepaf >/dev/null 2>&1 || {
  echo "run-pose: the pose plugin in $build/gst does not load (gst-inspect-1.0 posepaf)" >&2
  exit 1
}

echo "run-pose: $input -> $outdir"
start=$(date +%s.%N)
# x264enc speed-preset=superfast: 13 ms of CPU per 1280x720 frame here against
# veryfast's 23, which on 2 cores decides whether the job keeps up with a 25 fps
# video (docs/PERFORMANCE.md, "Frames in parallel"); the bitrate is the same.
# decodebin decodes whatever the container holds; gst-launch links only its
# video pad here, and an unlinked audio pad does not stop the pipeline while
# the video stream is linked.
# shellcheck disable=SC2086
gst-launch-1.0 -e \
  filesrc location="$input" ! decodebin name=dec \
  dec. ! queue ! videoconvert ! posepaf ${GST_POSE_PAF_ARGS:-} ! poseparse \
  ! posemeta location="$json_out" \
  ! poseoverlay ! progressreport update-freq=2 name=progress \
  ! videoconvert ! x264enc speed-preset=superfast ! mp4mux ! filesink location="$video_out"
end=$(date +%s.%N)

if [ ! -s "$json_out" ]; then
  echo "run-pose: no JSON lines were written to $json_out" >&2
  exit 1
fi
/usr/bin/python3 - "$json_out" "$start" "$end" <<'EOF'
import json, sys
path, start, end = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
frames = people = with_people = 0
for line in open(path):
    line = line.strip()
    if not line:
        continue
    n = len(json.loads(line).get("people", []))
    frames += 1
    people += n
    with_people += n > 0
secs = end - start
print(f"run-pose: {frames} frames in {secs:.1f} s ({frames / secs:.1f} fps), "
      f"{people / max(frames, 1):.2f} people per frame on average, "
      f"{with_people} frames with people")
EOF
echo "run-pose: annotated video: $video_out"
echo "run-pose: keypoints (JSON lines): $json_out"
