#!/usr/bin/python3
"""GstPoseMeta from Python: keypoints read from an appsink sample and in a pad
probe through the GstPose typelib, and metas built from Python."""
import os
import sys
import tempfile

SKIP = 77

try:
    import gi
    gi.require_version("Gst", "1.0")
    gi.require_version("GstApp", "1.0")
    gi.require_version("GstPose", "1.0")
    from gi.repository import Gst, GstApp, GstPose  # noqa: F401
except (ImportError, ValueError) as e:
    print(f"skipping: python gi or the GstPose typelib is unavailable ({e})")
    sys.exit(SKIP)

# One person on a 320x240 COCO frame: Nose (10.5, 20.25, 0.75), Neck missing,
# RShoulder (30, 40, 0.5).
KEYPOINTS = [[10.5, 20.25, 0.75], [0, 0, 0], [30, 40, 0.5]] + [[0, 0, 0]] * 15
LINE = ('{"frame":0,"pts":0,"width":320,"height":240,"layout":"coco-18","people":'
        '[{"id":4,"score":0.875,"bbox":[10.5,20.25,19.5,19.75],"keypoints":%s}]}'
        % str(KEYPOINTS).replace(" ", ""))

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def check_meta(meta, where):
    check(meta is not None, f"{where}: no GstPoseMeta")
    if meta is None:
        return
    check(meta.get_layout_name() == "coco-18", f"{where}: layout {meta.get_layout_name()}")
    check(meta.get_width() == 320 and meta.get_height() == 240, f"{where}: frame size")
    check(meta.get_n_people() == 1, f"{where}: {meta.get_n_people()} people")
    check(meta.get_n_keypoints() == 18, f"{where}: keypoint count")
    check(meta.get_keypoint_name(0) == "Nose", f"{where}: keypoint name 0")
    check(meta.get_person_id(0) == 4, f"{where}: id")
    check(abs(meta.get_person_score(0) - 0.875) < 1e-6, f"{where}: score")
    ok, kp = meta.get_keypoint(0, 0)
    check(ok and kp.visible and kp.x == 10.5 and kp.y == 20.25 and kp.confidence == 0.75,
          f"{where}: nose {kp.x} {kp.y} {kp.confidence} {kp.visible}")
    ok, kp = meta.get_keypoint(0, 1)
    check(ok and not kp.visible, f"{where}: neck should be missing")
    ok, kp = meta.get_keypoint(0, 2)
    check(ok and kp.x == 30 and kp.y == 40, f"{where}: rshoulder")
    ok, kp = meta.get_keypoint(5, 0)
    check(not ok, f"{where}: person 5 should be out of range")
    ok, a, b = meta.get_pair(0)
    check(ok and (a, b) == (1, 2), f"{where}: pair 0 is ({a}, {b})")
    ok, x, y, w, h = meta.get_person_bbox(0)
    check(ok and (x, y, w, h) == (10.5, 20.25, 19.5, 19.75), f"{where}: bbox")
    # Tracking fields: a detected person, no raw keypoints kept.
    check(not meta.get_person_predicted(0), f"{where}: predicted")
    check(not meta.get_raw_keypoints(0), f"{where}: raw keypoints")


def check_tracking_fields():
    buf = Gst.Buffer.new()
    meta = GstPose.add_pose_meta_from_name(buf, "coco-18", 10, 10)
    meta.add_person(3, 0.5)
    check(meta.set_person_predicted(0, True) and meta.get_person_predicted(0), "set predicted")
    raw = [GstPose.Keypoint() for _ in range(18)]
    raw[1].x, raw[1].confidence, raw[1].visible = 4.0, 0.5, True
    check(meta.set_raw_keypoints(0, raw), "set raw keypoints")
    got = meta.get_raw_keypoints(0)
    check(len(got) == 18 and got[1].x == 4.0 and got[1].visible, "raw keypoints read back")


def main():
    Gst.init(None)
    if Gst.ElementFactory.find("posemeta") is None:
        print("FAIL: the posemeta element is not registered")
        return 1
    check_tracking_fields()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "one.jsonl")
        with open(path, "w") as f:
            f.write(LINE + "\n")
        pipe = Gst.parse_launch(
            "videotestsrc num-buffers=1 ! video/x-raw,width=320,height=240 ! "
            f"poseimport name=pm location={path} ! appsink name=sink")
        probed = []

        def probe(pad, info):
            probed.append(GstPose.get_pose_meta(info.get_buffer()) is not None)
            check_meta(GstPose.get_pose_meta(info.get_buffer()), "pad probe")
            return Gst.PadProbeReturn.OK

        pipe.get_by_name("pm").get_static_pad("src").add_probe(Gst.PadProbeType.BUFFER, probe)
        pipe.set_state(Gst.State.PLAYING)
        sample = pipe.get_by_name("sink").try_pull_sample(10 * Gst.SECOND)
        check(sample is not None, "no sample from appsink")
        if sample is not None:
            check_meta(GstPose.get_pose_meta(sample.get_buffer()), "appsink sample")
        pipe.set_state(Gst.State.NULL)
        check(probed == [True], f"pad probe saw {probed}")

    # Building a meta from Python and the JSON form.
    buf = Gst.Buffer.new()
    meta = GstPose.add_pose_meta_from_name(buf, "body-25", 64, 48)
    check(meta is not None and meta.get_n_keypoints() == 25, "body-25 meta from Python")
    p = meta.add_person(-1, 1.0)
    kp = GstPose.Keypoint()
    kp.x, kp.y, kp.confidence, kp.visible = 1.5, 2.5, 0.5, True
    check(meta.set_keypoint(p, 8, kp), "set_keypoint")
    text = meta.to_json(3, Gst.CLOCK_TIME_NONE, None, 0, 0)
    check(text.startswith('{"frame":3,"pts":null,"width":64,"height":48,"layout":"body-25"'),
          f"json: {text[:80]}")
    layout = GstPose.Layout.new_from_name("mpi-15")
    check(layout.get_n_keypoints() == 15 and layout.get_name() == "mpi-15", "mpi-15 layout")
    print("%d failure(s)" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
