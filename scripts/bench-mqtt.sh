#!/usr/bin/env bash
# MQTT publishing throughput: posemeta sends N frames (videotestsrc 16x16, no
# people, ~190-byte messages) as fast as it can to a local mosquitto at QoS 0,
# 1 and 2, EOS waiting until the broker has them all; a subscriber counts what
# arrives. Prints the median of R runs (time from start to EOS, messages/s) and
# the same pipeline writing a file, for comparison. The subscriber takes QoS 1
# (a QoS 2 mosquitto_sub is far slower than the publisher).
#   scripts/bench-mqtt.sh [FRAMES=20000] [RUNS=3]
set -euo pipefail
frames=${1:-20000}
runs=${2:-3}
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export GST_PLUGIN_PATH="${GST_PLUGIN_PATH:-$root/build/gst}"
tmp=$(mktemp -d)
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
printf 'listener %s 127.0.0.1\nallow_anonymous true\nmax_queued_messages 1000000\nuser %s\n' "$port" "$(id -un)" >"$tmp/m.conf"
mosquitto -c "$tmp/m.conf" >/dev/null 2>&1 &
broker=$!
trap 'kill $broker 2>/dev/null; rm -rf "$tmp"' EXIT
sleep 0.5

seconds() {  # "Execution ended after 0:00:01.234567890"
  sed -n 's/.*Execution ended after \([0-9]*\):\([0-9]*\):\([0-9.]*\).*/\1 \2 \3/p' | \
    awk '{ printf "%.3f\n", $1 * 3600 + $2 * 60 + $3 }'
}
median() { sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

run_one() {  # $1: posemeta properties; prints seconds
  gst-launch-1.0 videotestsrc num-buffers="$frames" ! video/x-raw,width=16,height=16 ! \
    posemeta $1 ! fakesink 2>&1 | seconds
}

for qos in 0 1 2; do
  times=()
  for _ in $(seq "$runs"); do
    timeout 120 mosquitto_sub -p "$port" -t "bench/poses" -q 1 -C "$frames" >"$tmp/sub" &
    sub=$!
    sleep 0.3
    times+=("$(run_one "qos=$qos max-queued=$((frames * 2)) flush-timeout=60000 location=mqtt://127.0.0.1:$port/bench/poses")")
    wait $sub || true
    got=$(wc -l <"$tmp/sub")
    [ "$got" = "$frames" ] || echo "qos $qos: subscriber got $got of $frames" >&2
  done
  t=$(printf '%s\n' "${times[@]}" | median)
  awk -v q="$qos" -v t="$t" -v n="$frames" 'BEGIN { printf "mqtt qos=%s: %d frames in %.3f s (median), %.0f messages/s\n", q, n, t, n / t }'
done
times=()
for _ in $(seq "$runs"); do times+=("$(run_one "location=$tmp/out.jsonl")"); done
t=$(printf '%s\n' "${times[@]}" | median)
awk -v t="$t" -v n="$frames" 'BEGIN { printf "file:       %d frames in %.3f s (median), %.0f lines/s\n", n, t, n / t }'
