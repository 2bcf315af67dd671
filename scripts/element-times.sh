#!/usr/bin/env bash
# Time spent in each element of the full pipeline, per frame, measured inside
# one run with GStreamer's latency tracer (flags=element: from a buffer entering
# an element to it leaving, which for these in-place elements in one streaming
# thread is their processing time). Unlike whole-pipeline wall times this does
# not drift with the machine between runs: every element is timed on the same
# frames at the same moment.
#
#   scripts/element-times.sh [INPUT] [POSEPAF-PROPERTIES...]
#
# Prints, per element, frames seen and the mean and median milliseconds, then
# poseparse + posemeta + poseoverlay as a share of posepaf.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
input="${1:-$root/../shared/data/video/video.avi}"
shift || true
build="${GST_POSE_BUILD_DIR:-$root/build}"
[ -f "$input" ] || { echo "element-times: input '$input' not found" >&2; exit 1; }
export GST_PLUGIN_PATH="$build/gst"
# The source tree's models (scripts/fetch-model.sh), after any folders already set.
export GST_POSE_MODEL_DIR="${GST_POSE_MODEL_DIR:+$GST_POSE_MODEL_DIR:}$root/models"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

GST_TRACERS="latency(flags=element)" GST_DEBUG="GST_TRACER:7" GST_DEBUG_NO_COLOR=1 \
  gst-launch-1.0 -q filesrc location="$input" ! decodebin ! videoconvert ! posepaf "$@" \
  ! poseparse ! posemeta location="$tmp/out.jsonl" ! poseoverlay ! videoconvert \
  ! x264enc speed-preset=superfast ! mp4mux ! filesink location="$tmp/out.mp4" 2> "$tmp/trace.log"

python3 - "$tmp/trace.log" <<'PY'
import re, statistics, sys
times = {}
pattern = re.compile(r"element-latency, .*element=\(string\)(\w+), src=\(string\)\w+, time=\(guint64\)(\d+)")
for line in open(sys.argv[1]):
    m = pattern.search(line)
    if m:
        times.setdefault(m.group(1), []).append(int(m.group(2)) / 1e6)
wanted = ["posepaf0", "poseparse0", "posemeta0", "poseoverlay0"]
missing = [w for w in wanted if w not in times]
if missing:
    sys.exit("element-times: no latency records for " + ", ".join(missing))
print("| element | frames | mean ms | median ms |")
print("|---|---:|---:|---:|")
for w in wanted:
    v = times[w]
    print("| %s | %d | %.3f | %.3f |" % (w, len(v), statistics.mean(v), statistics.median(v)))
post = sum(statistics.mean(times[w]) for w in wanted[1:])
paf = statistics.mean(times["posepaf0"])
print("\nposeparse + posemeta + poseoverlay: %.3f ms per frame, %.1f%% of posepaf's %.1f ms"
      % (post, 100 * post / paf, paf))
PY
