#!/usr/bin/python3
"""docs/gst-pose-1.schema.json against real posemeta output: frames without
people (videotestsrc), a custom layout and, when the model and the shared
images are there, the real model on tfpose-p3.jpg (3 people). The schema must
also refuse broken messages, so the check can fail. Skips (77) without
python3-jsonschema or gst-launch-1.0."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
try:
    import jsonschema
except ImportError:
    print("skipping: python3-jsonschema is not installed")
    sys.exit(SKIP)

ROOT = os.environ.get("GST_POSE_SOURCE_ROOT", os.path.join(os.path.dirname(__file__), "..", ".."))
SCHEMA_PATH = os.path.join(ROOT, "docs", "gst-pose-1.schema.json")
LAUNCH = shutil.which("gst-launch-1.0")
if not LAUNCH:
    print("skipping: gst-launch-1.0 not found")
    sys.exit(SKIP)

with open(SCHEMA_PATH) as f:
    SCHEMA = json.load(f)
jsonschema.Draft7Validator.check_schema(SCHEMA)
VALIDATOR = jsonschema.Draft7Validator(SCHEMA)
failures = []


def export(tmp, name, pipeline_head, extra=""):
    out = os.path.join(tmp, name + ".jsonl")
    cmd = [LAUNCH, "-q"] + pipeline_head.split() + ["!", "posemeta", "location=" + out] + \
        extra.split() + ["!", "fakesink"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        failures.append(f"{name}: gst-launch failed: {r.stderr}")
        return []
    with open(out) as f:
        return [json.loads(line) for line in f if line.strip()]


def validate(name, messages, expect_people=None):
    if not messages:
        failures.append(f"{name}: no messages")
    for m in messages:
        errors = list(VALIDATOR.iter_errors(m))
        if errors:
            failures.append(f"{name}: frame {m.get('frame')}: {errors[0].message}")
    if expect_people is not None and messages and len(messages[0]["people"]) != expect_people:
        failures.append(f"{name}: {len(messages[0]['people'])} people, expected {expect_people}")
    print(f"{name}: {len(messages)} messages checked")


with tempfile.TemporaryDirectory() as tmp:
    plain = export(tmp, "videotestsrc", "videotestsrc num-buffers=5 ! video/x-raw,width=64,height=48",
                   "source=cam-a")
    validate("videotestsrc", plain, expect_people=0)
    if plain and plain[0]["source"] != "cam-a":
        failures.append("source property not written")

    image = os.path.join(ROOT, "..", "shared", "data", "images", "tfpose-p3.jpg")
    model_dir = os.path.join(ROOT, "models")
    if os.path.exists(image) and os.path.isdir(model_dir) and os.listdir(model_dir):
        real = export(tmp, "model", f"filesrc location={image} ! jpegdec ! videoconvert ! posepaf ! poseparse")
        validate("model on tfpose-p3.jpg", real, expect_people=3)
        for p in real[0]["people"] if real else []:
            if not 0 <= p["score"] <= 2.5:
                failures.append(f"score {p['score']} outside the documented range")
    else:
        print("model or shared images absent: the real-model part is skipped")

    # The schema can fail: broken copies of a real message are refused.
    if plain:
        good = dict(plain[0])
        good["people"] = [{"id": 0, "score": 0.5, "bbox": [0, 0, 1, 1], "keypoints": [[1, 2, 0.5]] * 18}]
        validate("hand-made person", [good])
        broken = {
            "wrong schema": dict(good, schema="gst-pose/2"),
            "no timestamp": {k: v for k, v in good.items() if k != "timestamp"},
            "bad timestamp": dict(good, timestamp="yesterday"),
            "17 keypoints": dict(good, people=[dict(good["people"][0], keypoints=[[1, 2, 0.5]] * 17)]),
            "custom layout without names": dict(good, layout="horse-9"),
            "negative frame": dict(good, frame=-1),
        }
        for what, m in broken.items():
            if VALIDATOR.is_valid(m):
                failures.append(f"the schema accepts a message with {what}")

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print("all messages follow docs/gst-pose-1.schema.json")
