#!/usr/bin/env bash
# Soak test: FRAMES frames (default 10000) through the whole chain, with the
# process's resident memory sampled as it runs. Memory that keeps growing
# after the warm-up is a leak (or an unbounded cache) and fails the run.
#
#   scripts/soak.sh [FRAMES] [OUTDIR]     (default 10000, build-soak)
#
# The source loops over the shared pictures with people (different sizes, so
# every frame is a caps change for jpegdec; scaled to 640x360 after it):
#   multifilesrc loop=true ! jpegdec ! videoscale ! videoconvert
#     ! posepaf ! poseparse ! poseoverlay ! posemeta location=OUT/soak.jsonl ! fakesink
# RSS (VmRSS of gst-launch-1.0) is sampled every SAMPLE_S seconds (default 5)
# into OUT/rss.csv (seconds, frames written, RSS in KiB). At the end it prints
# the RSS after the warm-up (the first sample with >= 10% of the frames), the
# last and the peak, and fails (exit 1) if the last exceeds the warm-up figure
# by more than MAX_GROWTH_MB (default 50) or the frame count is short.
# PAF_PROPS adds posepaf properties (e.g. PAF_PROPS=inference-interval=25 to
# soak the chain around the network on a slow machine: every frame still goes
# through every element, the network runs on one in 25).
# Needs the meson build in build/ and the default model (scripts/fetch-model.sh).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
frames=${1:-10000}
out=${2:-build-soak}
sample_s=${SAMPLE_S:-5}
max_growth_mb=${MAX_GROWTH_MB:-50}
images=../shared/data/images
[[ -f build/gst/libgstpose.so ]] || { echo "soak: build/ has no plugin (meson setup build && ninja -C build)" >&2; exit 2; }
mkdir -p "$out/frames"
rm -f "$out"/frames/* "$out/soak.jsonl" "$out/rss.csv"
i=0
for name in tfpose-p1.jpg tfpose-p2.jpg tfpose-p3.jpg tfpose-apink2.jpg; do
  [[ -f $images/$name ]] || continue
  ln -s "$(realpath "$images/$name")" "$out/frames/$(printf '%05d' $i).jpg"
  i=$((i + 1))
done
[[ $i -gt 0 ]] || { echo "soak: no pictures in $images" >&2; exit 2; }

export GST_PLUGIN_PATH_1_0=$(pwd)/build/gst GST_REGISTRY_1_0=$out/registry.bin OPENCV_LOG_LEVEL=ERROR
# The source tree's models/ (scripts/fetch-model.sh) first, as meson test does.
export GST_POSE_MODEL_DIR=$(pwd)/models${GST_POSE_MODEL_DIR:+:$GST_POSE_MODEL_DIR}
gst-launch-1.0 -q multifilesrc location="$out/frames/%05d.jpg" index=0 stop-index=$((i - 1)) loop=true \
  num-buffers="$frames" caps=image/jpeg,framerate=25/1 ! jpegdec ! videoscale ! videoconvert \
  ! video/x-raw,width=640,height=360 ! posepaf ${PAF_PROPS:-} ! poseparse ! poseoverlay \
  ! posemeta location="$out/soak.jsonl" ! fakesink sync=false >"$out/gst.log" 2>&1 &
pid=$!
start=$(date +%s)
echo "seconds,frames,rss_kib" >"$out/rss.csv"
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
  done_frames=$( (wc -l <"$out/soak.jsonl") 2>/dev/null || echo 0)
  [[ -n $rss ]] && echo "$(($(date +%s) - start)),$done_frames,$rss" >>"$out/rss.csv"
  sleep "$sample_s"
done
rc=0
wait "$pid" || rc=$?
written=$(wc -l <"$out/soak.jsonl")
python3 - "$out/rss.csv" "$frames" "$written" "$rc" "$max_growth_mb" <<'PY'
import csv, sys
path, frames, written, rc, max_growth = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5])
rows = [(int(r["seconds"]), int(r["frames"]), int(r["rss_kib"])) for r in csv.DictReader(open(path))]
if not rows:
    sys.exit("soak: no RSS sample")
warm = next((r for r in rows if r[1] >= frames // 10), rows[0])
last, peak = rows[-1], max(r[2] for r in rows)
growth = (last[2] - warm[2]) / 1024
secs = max(1, last[0])
print(f"soak: {written}/{frames} frames in {last[0]} s ({written / secs:.1f} fps), exit {rc}")
print(f"soak: RSS after warm-up ({warm[1]} frames) {warm[2] / 1024:.1f} MiB, last ({last[1]} frames) "
      f"{last[2] / 1024:.1f} MiB, peak {peak / 1024:.1f} MiB, growth {growth:+.1f} MiB")
ok = rc == 0 and written == frames and growth <= max_growth
sys.exit(0 if ok else 1)
PY
