#!/usr/bin/env bash
# A/B benchmark of posepaf settings and OpenMP environments on one pipeline
# (scripts/bench-pipeline.sh's variant, "full" by default): each config is run
# once per round, in turn, RUNS rounds, so that machine drift hits all of them;
# prints the median fps and CPU seconds of each and its ratio to the first.
#
#   scripts/bench-configs.sh [INPUT] [RUNS] 'LABEL|ENV|POSEPAF PROPERTIES' ...
#
# e.g. scripts/bench-configs.sh "" 3 \
#        'spin|OMP_WAIT_POLICY=|model=lightweight-openpose net-width=-1' \
#        'passive|OMP_WAIT_POLICY=passive|model=lightweight-openpose net-width=-1'
# ENV is a space-separated list of VAR=VALUE set for that config's gst-launch
# (VAR= unsets it). BENCH_VARIANT picks the pipeline (default full).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
input="${1:-$root/../shared/data/video/video.avi}"
runs="${2:-3}"
shift 2 || { echo "usage: $0 [INPUT] [RUNS] 'LABEL|ENV|PROPS' ..." >&2; exit 1; }
[ $# -gt 0 ] || { echo "bench-configs: no configs given" >&2; exit 1; }
variant="${BENCH_VARIANT:-full}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

declare -A fps cpu steady
labels=()
for c in "$@"; do labels+=("${c%%|*}"); done
for ((i = 1; i <= runs; i++)); do
  for c in "$@"; do
    IFS='|' read -r label envs props <<<"$c"
    env_args=()
    for e in $envs; do
      if [[ "$e" == *= ]]; then env_args+=(-u "${e%=}"); else env_args+=("$e"); fi
    done
    env "${env_args[@]}" BENCH_VARIANTS="$variant" BENCH_POSEPAF="$props" \
      bash "$root/scripts/bench-pipeline.sh" "$input" 1 >"$tmp/out.txt" 2>&1 || {
        cat "$tmp/out.txt" >&2
        exit 1
      }
    line=$(grep -E '^\| (decode|same)' "$tmp/out.txt" | tail -1)
    f=$(echo "$line" | awk -F'|' '{gsub(/ /, "", $4); print $4}')
    u=$(echo "$line" | awk -F'|' '{gsub(/ /, "", $5); print $5}')
    st=$(echo "$line" | awk -F'|' '{gsub(/ /, "", $8); print $8}')
    echo "round $i: $label: $f fps ($st after start-up), CPU $u s (load $(cut -d' ' -f1 /proc/loadavg))" >&2
    fps[$label]="${fps[$label]:-} $f"
    steady[$label]="${steady[$label]:-} $st"
    cpu[$label]="${cpu[$label]:-} $u"
  done
done

median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
echo
echo "input: $input, pipeline $variant, median of $runs rounds"
echo "| config | fps | CPU s | fps vs ${labels[0]} | fps after start-up | vs ${labels[0]} |"
echo "|---|---:|---:|---:|---:|---:|"
base=$(echo "${fps[${labels[0]}]}" | median)
base_steady=$(echo "${steady[${labels[0]}]}" | median)
for l in "${labels[@]}"; do
  f=$(echo "${fps[$l]}" | median)
  st=$(echo "${steady[$l]}" | median)
  awk -v l="$l" -v f="$f" -v c="$(echo "${cpu[$l]}" | median)" -v b="$base" -v st="$st" -v bs="$base_steady" \
    'BEGIN { printf "| %s | %.2f | %.2f | %.2fx | %.2f | %.2fx |\n", l, f, c, f / b, st, st / bs }'
done
