#!/usr/bin/env bash
# Pipeline benchmark: the full pipeline (decode, posepaf, poseparse, posemeta,
# poseoverlay, encode) against the same pipeline without poseparse, posemeta
# and poseoverlay, on the same video in one run. The variants are run in turn,
# RUNS rounds of all of them, so that machine drift hits every variant alike.
# Prints the median frames per second (frames / wall time of gst-launch-1.0),
# the median CPU seconds (user + system, all threads), the largest peak
# memory (maximum resident set size, /usr/bin/time -v) and the frame rate
# after start-up: each round also runs every pipeline on the first frame only
# (identity eos-after=1 after the decoder: loading the model, building the
# network, the first frame), and (frames - 1) / (median wall - median
# first-frame wall) is the rate a longer video or a live stream runs at.
#
#   scripts/bench-pipeline.sh [INPUT] [RUNS]      (defaults: shared video, 3)
#
# Environment:
#   BENCH_VARIANTS    which pipelines, in this order (default "paf full"):
#                       paf        decode ! posepaf ! encode
#                       full       decode ! posepaf ! poseparse ! posemeta ! poseoverlay ! encode
#                       full-undrawn  the same with poseoverlay render-threshold=1 (draws
#                                  nothing: separates drawing from encoding the drawn lines)
#                       paf-sink   decode ! posepaf ! fakesink          (no encoder)
#                       full-sink  decode ! posepaf ! poseparse ! posemeta ! poseoverlay ! fakesink
#                       parse-sink decode ! posepaf ! poseparse ! fakesink
#                       codec      decode ! encode                      (no network)
#   BENCH_POSEPAF     extra posepaf properties, e.g. "net-width=432 model=accurate"
#   BENCH_ENCODER     the encoder (default: the main job's, x264enc speed-preset=superfast)
#   GST_POSE_BUILD_DIR the build whose plugin is used (default build/)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
input="${1:-$root/../shared/data/video/video.avi}"
runs="${2:-3}"
build="${GST_POSE_BUILD_DIR:-$root/build}"
variants="${BENCH_VARIANTS:-paf full}"
paf_props="${BENCH_POSEPAF:-}"
[ -f "$input" ] || { echo "bench-pipeline: input '$input' not found" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "bench-pipeline: /usr/bin/time missing (apt-get install time)" >&2; exit 1; }
export GST_PLUGIN_PATH="$build/gst"
# The source tree's models (scripts/fetch-model.sh), after any folders already set.
export GST_POSE_MODEL_DIR="${GST_POSE_MODEL_DIR:+$GST_POSE_MODEL_DIR:}$root/models"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# decodebin, as in scripts/run-pose.sh, so any container and codec works.
decode="filesrc location=$input ! decodebin ! videoconvert"
decode_first="filesrc location=$input ! decodebin ! identity eos-after=1 ! videoconvert"
# The main job's encoder (scripts/run-pose.sh); BENCH_ENCODER replaces it.
encoder="${BENCH_ENCODER:-x264enc speed-preset=superfast}"
encode="videoconvert ! $encoder ! mp4mux ! filesink location=$tmp/out.mp4"
paf="posepaf $paf_props"
post="poseparse ! posemeta location=$tmp/out.jsonl ! poseoverlay"
declare -A desc label
desc[paf]="$decode ! $paf ! $encode";                 label[paf]="decode ! posepaf ! encode"
desc[full]="$decode ! $paf ! $post ! $encode";        label[full]="decode ! posepaf ! poseparse ! posemeta ! poseoverlay ! encode"
desc[full-undrawn]="$decode ! $paf ! poseparse ! posemeta location=$tmp/out.jsonl ! poseoverlay render-threshold=1 ! $encode"
label[full-undrawn]="same, poseoverlay render-threshold=1 (nothing drawn) ! encode"
desc[paf-sink]="$decode ! $paf ! fakesink";           label[paf-sink]="decode ! posepaf ! fakesink"
desc[full-sink]="$decode ! $paf ! $post ! fakesink";  label[full-sink]="decode ! posepaf ! poseparse ! posemeta ! poseoverlay ! fakesink"
desc[parse-sink]="$decode ! $paf ! poseparse ! fakesink"; label[parse-sink]="decode ! posepaf ! poseparse ! fakesink"
desc[codec]="$decode ! $encode";                      label[codec]="decode ! encode (no pose elements)"
for v in $variants; do
  [ -n "${desc[$v]:-}" ] || { echo "bench-pipeline: unknown variant '$v'" >&2; exit 1; }
done

# Frame count: decoded frames, counted once (identity reports each buffer).
# shellcheck disable=SC2086
frames=$(gst-launch-1.0 -v $decode ! identity silent=false ! fakesink 2>/dev/null |
           grep -c "last-message = chain" || true)
[ "$frames" -gt 0 ] || { echo "bench-pipeline: could not count the frames of '$input'" >&2; exit 1; }

declare -A times cpus max_rss first_times
for ((i = 1; i <= runs; i++)); do
  for v in $variants; do
    # The first frame alone: start-up.
    first_desc="${desc[$v]/"$decode"/"$decode_first"}"
    # shellcheck disable=SC2086
    /usr/bin/time -f %e -o "$tmp/time1.txt" gst-launch-1.0 -q $first_desc >"$tmp/log.txt" 2>&1 || {
      echo "bench-pipeline: the $v pipeline failed on its first frame:" >&2
      tail -20 "$tmp/log.txt" >&2
      exit 1
    }
    first_times[$v]="${first_times[$v]:-} $(tail -1 "$tmp/time1.txt")"
    # shellcheck disable=SC2086
    /usr/bin/time -v -o "$tmp/time.txt" gst-launch-1.0 -q ${desc[$v]} >"$tmp/log.txt" 2>&1 || {
      echo "bench-pipeline: the $v pipeline failed:" >&2
      tail -20 "$tmp/log.txt" >&2
      exit 1
    }
    wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$tmp/time.txt")
    secs=$(echo "$wall" | awk -F: '{ if (NF == 3) print $1*3600 + $2*60 + $3; else print $1*60 + $2 }')
    rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$tmp/time.txt")
    cpu=$(awk -F': ' '/User time|System time/ {s += $2} END {print s}' "$tmp/time.txt")
    if [[ "$v" == full* ]]; then
      lines=$(grep -c . "$tmp/out.jsonl" || true)
      [ "$lines" -eq "$frames" ] || { echo "bench-pipeline: $v wrote $lines JSON lines for $frames frames" >&2; exit 1; }
    fi
    echo "run $i $v: ${secs} s, CPU ${cpu} s, max RSS ${rss} kB" >&2
    times[$v]="${times[$v]:-} $secs"
    cpus[$v]="${cpus[$v]:-} $cpu"
    if [ -z "${max_rss[$v]:-}" ] || [ "$rss" -gt "${max_rss[$v]}" ]; then max_rss[$v]=$rss; fi
  done
done

median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
declare -A med med_cpu
echo
echo "input: $input ($frames frames), posepaf ${paf_props:-(defaults)}, median of $runs runs"
printf '| %-66s | %8s | %8s | %8s | %12s | %8s | %10s |\n' "pipeline" "wall s" "fps" "CPU s" "max RSS MiB" \
  "start s" "steady fps"
printf '|%s|---------:|---------:|---------:|-------------:|---------:|-----------:|\n' "--------------------------------------------------------------------"
for v in $variants; do
  med[$v]=$(echo "${times[$v]}" | median)
  med_cpu[$v]=$(echo "${cpus[$v]}" | median)
  first=$(echo "${first_times[$v]}" | median)
  awk -v l="${label[$v]}" -v s="${med[$v]}" -v f="$frames" -v c="${med_cpu[$v]}" -v r="${max_rss[$v]}" \
    -v s1="$first" \
    'BEGIN { printf "| %-66s | %8.2f | %8.2f | %8.2f | %12.1f | %8.2f | %10.2f |\n", l, s, f / s, c, r / 1024, s1, (f - 1) / (s - s1) }'
done
echo
for pair in "paf full" "paf full-undrawn" "paf-sink full-sink" "paf-sink parse-sink"; do
  set -- $pair
  if [ -n "${med[$1]:-}" ] && [ -n "${med[$2]:-}" ]; then
    awk -v a="${med[$1]}" -v b="${med[$2]}" -v ca="${med_cpu[$1]}" -v cb="${med_cpu[$2]}" \
      -v x="$1" -v y="$2" \
      'BEGIN { printf "%s over %s: %+.1f%% wall time, %+.1f%% CPU time\n", y, x, (b - a) / a * 100, (cb - ca) / ca * 100 }'
  fi
done
