#!/usr/bin/env bash
# Puts the models posepaf knows by name (lib/pose/model_presets.cpp) under
# models/ and checks each one's sha256:
#   tf-pose-mobilenet-v2-small/graph_opt.pb   tf-pose-estimation, Apache-2.0
#   pinto-mobilenetv2-pose/*.tflite           PINTO0309, MIT
#   omz-human-pose-estimation-0001/FP16-INT8/  Open Model Zoo (Lightweight
#                                              OpenPose, OpenVINO IR .xml + .bin), Apache-2.0
# For each file, in order: an existing good copy, ../shared/models (linked),
# the upstream repository. The default model (DEFAULT below, the file of
# posepaf model=default) must be found; the others are optional and only
# warned about.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
models="$root/models"
shared="$root/../shared/models"

tfpose_commit=9aaf34708e9863eeab9685a7ec52a45f3b576e2d
tfpose_url="https://raw.githubusercontent.com/ildoonet/tf-pose-estimation/${tfpose_commit}/models/graph/mobilenet_v2_small"
pinto_commit=d4a4b5419ea4506a41deb960a2573759de40bd6e
pinto_url="https://raw.githubusercontent.com/PINTO0309/MobileNetV2-PoseEstimation/${pinto_commit}/models/train/test/tflite"
# The Open Model Zoo 2021.2 release (model.yml in ../shared/models/omz-human-pose-estimation-0001).
omz_url="https://download.01.org/opencv/2021/openvinotoolkit/2021.2/open_model_zoo/models_bin/3/human-pose-estimation-0001/FP16-INT8"
omz="omz-human-pose-estimation-0001/FP16-INT8/human-pose-estimation-0001"

# folder/file  sha256  upstream URL
catalogue=(
  "tf-pose-mobilenet-v2-small/graph_opt.pb 428a9d6e7bfc0319e1ce4de8c0191a9111cd281bea6ae2b496fd42c92d574160 $tfpose_url/graph_opt.pb"
  "pinto-mobilenetv2-pose/mobilenet_v2_pose_dm05_368_432_weight_quant.tflite 675e862f911f980af495ecfb1feb3cff9598d4a04252dce8f6932f0a54e283b4 $pinto_url/mobilenet_v2_pose_dm05_368_432_weight_quant.tflite"
  "pinto-mobilenetv2-pose/mobilenet_v2_pose_dm07_368_432_weight_quant.tflite e9041ac26a9d9ba67036f840a8360cb7403a48ed165f20c7f0ed0f4ef31dc83b $pinto_url/mobilenet_v2_pose_dm07_368_432_weight_quant.tflite"
  "pinto-mobilenetv2-pose/mobilenet_v2_pose_dm10_368_432_weight_quant.tflite d6c2cd7a13b5e996c2be18c15ba3a67cd0a53abe1d64c163295679d5f8895061 $pinto_url/mobilenet_v2_pose_dm10_368_432_weight_quant.tflite"
  "pinto-mobilenetv2-pose/mobilenet_v2_pose_dm14_368_432_weight_quant.tflite 44ca354020f47ae9976fefbc2febd6410000aa8a059ca750300b2cbbb6d2b7d7 $pinto_url/mobilenet_v2_pose_dm14_368_432_weight_quant.tflite"
  "pinto-mobilenetv2-pose/mobilenet_v2_1.4_224_uint8.tflite d413980638121ea0b176e90d7594feb900a41b676d6ea777550cdcc0e7ff3f48 $pinto_url/mobilenet_v2_1.4_224_uint8.tflite"
  "$omz.xml c3a47de94906e6b3256eb16af7274141b2fc9f6c7889a02d96ef430b9bc321d3 $omz_url/human-pose-estimation-0001.xml"
  "$omz.bin fc7e9dde0f4a34876cfbbd266388a59526a8c8c1bc9394ce4827b7a007d20f82 $omz_url/human-pose-estimation-0001.bin"
)
# Must match the "default" alias in lib/pose/model_presets.cpp.
DEFAULT="tf-pose-mobilenet-v2-small/graph_opt.pb"

good() { [ -f "$1" ] && [ "$(sha256sum "$1" | cut -d' ' -f1)" = "$2" ]; }

# An older set-up linked the whole pinto folder; files are linked one by one now.
[ -L "$models/pinto-mobilenetv2-pose" ] && rm "$models/pinto-mobilenetv2-pose"

missing_default=0
for entry in "${catalogue[@]}"; do
  read -r rel sha url <<< "$entry"
  dest="$models/$rel"
  mkdir -p "$(dirname "$dest")"
  if good "$dest" "$sha"; then
    echo "model: $rel (sha256 ok)"
    continue
  fi
  rm -f "$dest"
  if good "$shared/$rel" "$sha"; then
    ln -s "$(cd "$(dirname "$shared/$rel")" && pwd)/$(basename "$rel")" "$dest"
    echo "model: linked models/$rel -> ../shared/models/$rel (sha256 ok)"
    continue
  fi
  echo "model: ../shared/models/$rel not found; downloading from upstream"
  if curl -fsL --retry 2 -o "$dest.part" "$url" && good "$dest.part" "$sha"; then
    mv "$dest.part" "$dest"
    echo "model: downloaded models/$rel (sha256 ok)"
    continue
  fi
  rm -f "$dest.part"
  if [ "$rel" = "$DEFAULT" ]; then
    missing_default=1
    cat >&2 <<MSG
model: could not get the default model.
  Put $(basename "$rel") (sha256 $sha) at
    $dest
  It is $url,
  or set GST_POSE_MODEL_DIR to a folder holding $rel.
MSG
  else
    echo "model: warning: models/$rel not installed (optional; posepaf's model presets that" \
         "need it fail with a message naming it). Get it from $url (sha256 $sha)." >&2
  fi
done
exit "$missing_default"
