#!/usr/bin/python3
"""pose_print.py: runs pose estimation on a video and prints the people of each
frame, read from GstPoseMeta through GObject introspection (GstPose-1.0).

    GST_PLUGIN_PATH=build/gst GI_TYPELIB_PATH=build/lib/gst/pose \
    LD_LIBRARY_PATH=build/lib/gst/pose /usr/bin/python3 examples/pose_print.py [VIDEO] [MAX_FRAMES]

Use Debian's /usr/bin/python3 (python3-gi), not a virtualenv without gi.
"""
import os
import sys

import gi

gi.require_version("Gst", "1.0")
gi.require_version("GstPose", "1.0")
from gi.repository import GLib, Gst, GstPose  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_VIDEO = os.path.join(HERE, "..", "..", "shared", "data", "video", "video.avi")


def main():
    Gst.init(None)
    video = sys.argv[1] if len(sys.argv) > 1 else DEFAULT_VIDEO
    max_frames = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    if not os.path.exists(video):
        sys.exit(f"video {video!r} not found")
    if Gst.ElementFactory.find("posepaf") is None:
        sys.exit("the pose plugin is not found: set GST_PLUGIN_PATH to build/gst")
    limit = f"identity eos-after={max_frames} ! " if max_frames > 0 else ""
    pipeline = Gst.parse_launch(
        f'filesrc location="{video}" ! decodebin ! videoconvert ! {limit}'
        "posepaf ! poseparse ! fakesink name=sink sync=false")

    totals = {"frames": 0, "people": 0}

    def on_buffer(pad, info):
        buf = info.get_buffer()
        meta = GstPose.get_pose_meta(buf)
        n = meta.get_n_people() if meta else 0
        print(f"frame {totals['frames']} pts {buf.pts / Gst.SECOND:.3f} s: {n} people")
        for p in range(n):
            print(f"  person {p}: id {meta.get_person_id(p)}, "
                  f"score {meta.get_person_score(p):.2f}, "
                  f"{meta.get_n_visible_keypoints(p)}/{meta.get_n_keypoints()} keypoints")
        totals["frames"] += 1
        totals["people"] += n
        return Gst.PadProbeReturn.OK

    pipeline.get_by_name("sink").get_static_pad("sink").add_probe(
        Gst.PadProbeType.BUFFER, on_buffer)

    loop = GLib.MainLoop()
    rc = [0]

    def on_message(bus, msg):
        if msg.type == Gst.MessageType.EOS:
            loop.quit()
        elif msg.type == Gst.MessageType.ERROR:
            err, dbg = msg.parse_error()
            print(f"error: {err.message} ({dbg})", file=sys.stderr)
            rc[0] = 1
            loop.quit()

    bus = pipeline.get_bus()
    bus.add_signal_watch()
    bus.connect("message", on_message)
    pipeline.set_state(Gst.State.PLAYING)
    try:
        loop.run()
    finally:
        pipeline.set_state(Gst.State.NULL)
    frames = totals["frames"]
    print(f"{frames} frames, {totals['people'] / max(frames, 1):.2f} people per frame")
    return rc[0]


if __name__ == "__main__":
    sys.exit(main())
