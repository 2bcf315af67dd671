#!/usr/bin/python3
"""pose_print.py: runs pose estimation on a video and prints the people of each
frame, read from GstPoseMeta through GObject introspection (GstPose-1.0).

From the source tree (the repository root, after `ninja -C build`):

    meson devenv -C build --workdir . /usr/bin/python3 examples/pose_print.py ../shared/data/video/video.avi 5

Installed (`meson install`, then `gst-pose-fetch-model`; a prefix other than
/usr also needs GI_TYPELIB_PATH=<prefix>/lib/<arch>/girepository-1.0), the same
without meson:

    /usr/bin/python3 examples/pose_print.py ../shared/data/video/video.avi 5

MAX_FRAMES: at most that many frames (0 or none: the whole video). Use Debian's
/usr/bin/python3 (python3-gi), not a virtualenv without gi.
"""
import os
import sys

import gi

gi.require_version("Gst", "1.0")
try:
    gi.require_version("GstPose", "1.0")
except ValueError:
    sys.exit("the GstPose-1.0 typelib is not found: from the source tree run this under "
             "`meson devenv -C build --workdir .`; installed, set GI_TYPELIB_PATH to the "
             "prefix's lib/<arch>/girepository-1.0 (docs/USAGE.md, \"Installing\")")
from gi.repository import GLib, Gst, GstPose  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_VIDEO = os.path.join(HERE, "..", "..", "shared", "data", "video", "video.avi")


def main():
    Gst.init(None)
    video = sys.argv[1] if len(sys.argv) > 1 else DEFAULT_VIDEO
    try:
        max_frames = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    except ValueError:
        max_frames = -1
    if max_frames < 0:
        sys.exit(f"MAX_FRAMES must be a whole number (0: every frame), not {sys.argv[2]!r}")
    if not os.path.exists(video):
        sys.exit(f"video {video!r} not found")
    if Gst.ElementFactory.find("posepaf") is None:
        sys.exit("the pose plugin is not found: from the source tree run this under "
                 "`meson devenv -C build --workdir .` (it sets GST_PLUGIN_PATH); installed, "
                 "see whether `gst-inspect-1.0 -b` lists it as blacklisted "
                 "(docs/USAGE.md, \"Installing\")")
    pipeline = Gst.parse_launch(
        f'filesrc location="{video}" ! decodebin ! videoconvert name=convert ! '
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

    # MAX_FRAMES is exact: videoconvert's output lets that many frames through,
    # then sends EOS once and drops the rest (identity eos-after lets a few more
    # through once decodebin has queued them).
    remaining = [max_frames]

    def limit_frames(pad, info):
        if remaining[0] > 0:
            remaining[0] -= 1
            return Gst.PadProbeReturn.OK
        if remaining[0] == 0:
            remaining[0] = -1
            pad.push_event(Gst.Event.new_eos())
        return Gst.PadProbeReturn.DROP

    if max_frames > 0:
        pipeline.get_by_name("convert").get_static_pad("src").add_probe(
            Gst.PadProbeType.BUFFER, limit_frames)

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
