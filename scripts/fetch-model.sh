#!/usr/bin/env bash
# Puts the default COCO-18 model (tf-pose-estimation MobileNetV2-small, Apache-2.0)
# into models/tf-pose-mobilenet-v2-small/graph_opt.pb and checks its sha256.
# Order: an existing good copy, ../shared/models (linked), the upstream repository.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
name=tf-pose-mobilenet-v2-small
file=graph_opt.pb
sha=428a9d6e7bfc0319e1ce4de8c0191a9111cd281bea6ae2b496fd42c92d574160
commit=9aaf34708e9863eeab9685a7ec52a45f3b576e2d
url="https://raw.githubusercontent.com/ildoonet/tf-pose-estimation/${commit}/models/graph/mobilenet_v2_small/graph_opt.pb"
dest_dir="$root/models/$name"
dest="$dest_dir/$file"
shared="$root/../shared/models"

good() { [ -f "$1" ] && [ "$(sha256sum "$1" | cut -d' ' -f1)" = "$sha" ]; }

mkdir -p "$dest_dir"
if good "$dest"; then
  echo "model: $dest (sha256 ok)"
else
  rm -f "$dest"
  if good "$shared/$name/$file"; then
    ln -s "$(cd "$shared/$name" && pwd)/$file" "$dest"
    echo "model: linked $dest -> $shared/$name/$file (sha256 ok)"
  else
    echo "model: ../shared/models/$name not found; downloading from upstream"
    if curl -fL --retry 2 -o "$dest.part" "$url" && good "$dest.part"; then
      mv "$dest.part" "$dest"
      echo "model: downloaded $dest (sha256 ok)"
    else
      rm -f "$dest.part"
      cat >&2 <<MSG
model: could not get the default model.
  Put graph_opt.pb (sha256 $sha) at
    $dest
  It is models/graph/mobilenet_v2_small/graph_opt.pb of
  https://github.com/ildoonet/tf-pose-estimation at commit $commit,
  or set GST_POSE_MODEL_DIR to a folder holding $name/$file.
MSG
      exit 1
    fi
  fi
fi
# The other models of the family (TensorFlow Lite, MIT) are optional.
if [ -d "$shared/pinto-mobilenetv2-pose" ] && [ ! -e "$root/models/pinto-mobilenetv2-pose" ]; then
  ln -s "$(cd "$shared/pinto-mobilenetv2-pose" && pwd)" "$root/models/pinto-mobilenetv2-pose"
  echo "model: linked models/pinto-mobilenetv2-pose -> $shared/pinto-mobilenetv2-pose"
fi
