#!/usr/bin/env bash
# Pipeline benchmark: the full pipeline (decode, posepaf, poseparse, posemeta,
# poseoverlay, encode) against the same pipeline without poseparse, posemeta
# and poseoverlay, on the same video in one run, alternating the two so that
# machine drift hits both. Prints frames per second (frames / wall time of
# gst-launch-1.0) and peak memory (maximum resident set size from
# /usr/bin/time -v), best of RUNS per variant.
#
#   scripts/bench-pipeline.sh [INPUT] [RUNS]      (defaults: shared video, 2)
#
# Uses the plugin in build/gst (GST_POSE_BUILD_DIR overrides).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
input="${1:-$root/../shared/data/video/video.avi}"
runs="${2:-2}"
build="${GST_POSE_BUILD_DIR:-$root/build}"
[ -f "$input" ] || { echo "bench-pipeline: input '$input' not found" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "bench-pipeline: /usr/bin/time missing (apt-get install time)" >&2; exit 1; }
export GST_PLUGIN_PATH="$build/gst"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

decode="filesrc location=$input ! qtdemux ! h264parse ! avdec_h264 ! videoconvert"
encode="videoconvert ! x264enc speed-preset=veryfast ! mp4mux ! filesink location=$tmp/out.mp4"
declare -A desc
desc[paf]="$decode ! posepaf ! $encode"
desc[full]="$decode ! posepaf ! poseparse ! posemeta location=$tmp/out.jsonl ! poseoverlay ! $encode"

frames=""
declare -A best_s best_rss
for ((i = 1; i <= runs; i++)); do
  for v in paf full; do
    # shellcheck disable=SC2086
    /usr/bin/time -v -o "$tmp/time.txt" gst-launch-1.0 -q ${desc[$v]} >"$tmp/log.txt" 2>&1 || {
      echo "bench-pipeline: the $v pipeline failed:" >&2
      tail -20 "$tmp/log.txt" >&2
      exit 1
    }
    wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$tmp/time.txt")
    secs=$(echo "$wall" | awk -F: '{ if (NF == 3) print $1*3600 + $2*60 + $3; else print $1*60 + $2 }')
    rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$tmp/time.txt")
    if [ "$v" = full ]; then frames=$(grep -c . "$tmp/out.jsonl" || true); fi
    echo "run $i $v: ${secs} s, max RSS ${rss} kB" >&2
    if [ -z "${best_s[$v]:-}" ] || awk -v a="$secs" -v b="${best_s[$v]}" 'BEGIN {exit !(a < b)}'; then
      best_s[$v]=$secs
    fi
    if [ -z "${best_rss[$v]:-}" ] || [ "$rss" -gt "${best_rss[$v]}" ]; then best_rss[$v]=$rss; fi
  done
done

echo
echo "input: $input ($frames frames), best of $runs runs"
printf '| %-62s | %8s | %8s | %12s |\n' "pipeline" "wall s" "fps" "max RSS MiB"
printf '|%s|%s|%s|%s|\n' "----------------------------------------------------------------" "----------" "----------" "--------------"
for v in paf full; do
  label="decode ! posepaf ! encode"
  [ "$v" = full ] && label="decode ! posepaf ! poseparse ! posemeta ! poseoverlay ! encode"
  awk -v l="$label" -v s="${best_s[$v]}" -v f="$frames" -v r="${best_rss[$v]}" \
    'BEGIN { printf "| %-62s | %8.2f | %8.2f | %12.1f |\n", l, s, f / s, r / 1024 }'
done
awk -v a="${best_s[paf]}" -v b="${best_s[full]}" \
  'BEGIN { printf "\nparse + export + overlay add %.1f%% wall time to the posepaf-only pipeline (target < 5%%)\n", (b - a) / a * 100 }'
