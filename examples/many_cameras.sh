#!/usr/bin/env bash
# Many cameras, one broker: one pose pipeline per source, each publishing its
# people as gst-pose/1 messages to gst-pose/<camera>/poses on an MQTT broker.
# Consume them anywhere with examples/pose_mqtt_consumer (or
# mosquitto_sub -t 'gst-pose/+/poses').
#
#   examples/many_cameras.sh [-b HOST[:PORT]] [-p PREFIX] [-n FRAMES] SOURCE...
#
#   SOURCE   a video file, an image (repeated as a still video) or an rtsp:// URL
#   -b       the broker (default 127.0.0.1:1883); user:password@host:port works too
#   -p       camera name prefix (default: this machine's host name, so that several
#            machines publishing to one broker never share a name): PREFIX0, PREFIX1, ...
#   -n       stop each camera after FRAMES frames (default: the whole file / forever)
#
# Example: two local files and an RTSP camera:
#   examples/many_cameras.sh -b broker.lan ../shared/data/video/video.avi \
#       ../shared/data/images/tfpose-p3.jpg rtsp://127.0.0.1:8554/pose
set -euo pipefail

broker=127.0.0.1:1883
prefix="$(hostname -s 2>/dev/null || echo host)-cam"
frames=""
while getopts "b:p:n:" opt; do
  case $opt in
    b) broker=$OPTARG ;;
    p) prefix=$OPTARG ;;
    n) frames=$OPTARG ;;
    *) sed -n '2,20p' "$0"; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -gt 0 ] || { sed -n '2,20p' "$0"; exit 2; }

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# The plugin of this build tree, unless the caller chose one.
if [ -z "${GST_PLUGIN_PATH:-}${GST_PLUGIN_PATH_1_0:-}" ] && [ -d "$root/build/gst" ]; then
  export GST_PLUGIN_PATH="$root/build/gst"
fi

pids=()
stop_all() { for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done; }
trap stop_all INT TERM

i=0
for src in "$@"; do
  name="$prefix$i"
  # identity eos-after=N passes N - 1 buffers; an image repeats FRAMES times.
  limit=""
  [ -n "$frames" ] && limit="! identity eos-after=$((frames + 1))"
  case "$src" in
    rtsp://*)
      # Live: a leaky queue keeps the latency bounded when inference is slower
      # than the camera.
      head="rtspsrc location=$src latency=200 ! decodebin ! queue leaky=downstream max-size-buffers=2" ;;
    *.jpg|*.jpeg|*.png)
      head="filesrc location=$src ! decodebin ! imagefreeze num-buffers=${frames:-1000000}"
      limit="" ;;
    *)
      head="filesrc location=$src ! decodebin" ;;
  esac
  # shellcheck disable=SC2086
  gst-launch-1.0 -q $head $limit ! videoconvert ! posepaf ! poseparse ! \
    posemeta source="$name" location="mqtt://$broker/gst-pose/{source}/poses" ! fakesink &
  pids+=($!)
  echo "many_cameras: $name <- $src (pid $!)" >&2
  i=$((i + 1))
done

status=0
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
exit $status
