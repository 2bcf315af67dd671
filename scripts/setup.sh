#!/usr/bin/env bash
# One command from a fresh Debian bookworm machine to annotated video:
#   1. installs the Debian packages in scripts/deps.txt (apt-get, as root or via sudo),
#   2. puts the default model into models/ (scripts/fetch-model.sh),
#   3. configures and builds into build/ (meson + ninja),
#   4. runs the main job (scripts/run-pose.sh) on the shared video, or on the file given.
# Set GST_POSE_SKIP_APT=1 to skip step 1 and GST_POSE_SKIP_RUN=1 to skip step 4.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

if [ "${GST_POSE_SKIP_APT:-0}" != 1 ]; then
  mapfile -t pkgs < <(grep -v '^#' scripts/deps.txt | sed '/^$/d')
  missing=()
  for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
    sudo=""
    [ "$(id -u)" = 0 ] || sudo="sudo"
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get update
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
  else
    echo "setup: all Debian packages present"
  fi
fi

bash scripts/fetch-model.sh

if [ ! -f build/build.ninja ]; then
  meson setup build
fi
ninja -C build

if [ "${GST_POSE_SKIP_RUN:-0}" != 1 ]; then
  bash scripts/run-pose.sh "$@"
fi
