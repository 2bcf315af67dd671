#!/usr/bin/env bash
# The C and C++ sources follow .clang-format (Google style, 100 columns;
# comments are not reflowed, so gtk-doc's gst-launch lines stay whole).
#
#   scripts/check-format.sh          exit 1 and list the files that drift
#   scripts/check-format.sh --fix    rewrite them in place
#
# .ci/run runs the check. clang-format 14 is the version pinned here: another
# version formats a few constructs differently.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cf=${CLANG_FORMAT:-clang-format-14}
command -v "$cf" >/dev/null || { echo "check-format: $cf not found (apt-get install clang-format-14)" >&2; exit 2; }
mapfile -t files < <(git ls-files -- 'lib/*.cpp' 'lib/*.h' 'lib/*.c' 'gst/*.cpp' 'gst/*.h' \
  'tests/*.cpp' 'tests/*.h' 'tests/*.c' 'tools/*.cpp' 'tools/*.h' 'examples/*.cpp' 'examples/*.c' 'examples/*.h')
if [[ ${1:-} == --fix ]]; then
  "$cf" -i "${files[@]}"
  exit 0
fi
drift=()
for f in "${files[@]}"; do
  "$cf" --dry-run -Werror "$f" >/dev/null 2>&1 || drift+=("$f")
done
if [[ ${#drift[@]} -gt 0 ]]; then
  echo "check-format: ${#drift[@]} of ${#files[@]} files differ from .clang-format (scripts/check-format.sh --fix):" >&2
  printf '  %s\n' "${drift[@]}" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files follow .clang-format"
