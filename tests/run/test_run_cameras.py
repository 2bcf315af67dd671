#!/usr/bin/python3
"""gst-pose-run with three real RTSP cameras (examples/rtsp_camera, a real
gst-rtsp-server on loopback), cam0 and cam1 also recorded in 2 s MP4 segments.

- cam1's server is killed mid-stream, then started again on the same port:
  cam1 goes offline, then comes back online within its backoff, its JSON file
  appended to (frames from both builds, the source counter running on);
- cam0 and cam2 go on untouched meanwhile: no reconnect, their processed
  counters rise during the outage and their JSON lines have no gap in time;
- /metrics is scraped and parsed: processed and dropped agree with the JSON
  lines (sum of "dropped" over the first `processed` lines);
- SIGTERM: exit status 0, every MP4 segment decodes to frames: cam0's, and
  cam1's from before its drop (finalised when it failed) and after it.
Skips (77) without the shared video or the models."""
import calendar
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(__file__))
from run_helpers import Camera, Runner, free_port, need_data, read_jsonl, scrape, wait_for  # noqa: E402

runner_exe, camera_exe = sys.argv[1], sys.argv[2]
need_data()
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
    return ok


def online(samples, cam):
    return samples.get(("gst_pose_camera_online", cam, None)) == 1.0


with tempfile.TemporaryDirectory() as tmp:
    cams = [Camera(camera_exe, free_port()) for _ in range(3)]
    for c in cams:
        c.start()
    rec = os.path.join(tmp, "rec")
    jdir = os.path.join(tmp, "json")
    conf = os.path.join(tmp, "cameras.conf")
    with open(conf, "w") as f:
        for i, c in enumerate(cams):
            f.write(f"[cam{i}]\nuri={c.uri}\nmodel=fast\nstall-timeout=10\nbackoff-min=0.5\n"
                    f"backoff-max=2\n")
            if i < 2:
                f.write(f"record={rec}\nsegment-seconds=2\noverlay=true\n")
    runner = Runner(runner_exe, ["--config", conf, "--json-dir", jdir, "--metrics-port", "0",
                                 "--table-interval", "2"], tmp)
    try:
        port = runner.metrics_port()
        if not wait_for(lambda: all(online(scrape(port), f"cam{i}") for i in range(3)), 120):
            sys.exit("FAIL: the three cameras did not come online:\n" + runner.stderr())
        # Every camera has output (and cam1 a recording under way) before the drop.
        if not wait_for(lambda: all(len(read_jsonl(os.path.join(jdir, f"cam{i}.jsonl"))) >= 10
                                    for i in range(3)), 90):
            sys.exit("FAIL: the cameras wrote no JSON lines:\n" + runner.stderr())
        time.sleep(2)
        before = scrape(port)
        cam1_lines_before = len(read_jsonl(os.path.join(jdir, "cam1.jsonl")))
        cams[1].kill()
        killed_at = time.time()
        went_offline = wait_for(lambda: not online(scrape(port), "cam1"), 30)
        check(went_offline, "cam1 was not reported offline after its server was killed")
        time.sleep(2)
        during = scrape(port)
        cams[1].start()
        restarted = time.monotonic()
        back = wait_for(lambda: online(scrape(port), "cam1"), 30)
        check(back, "cam1 did not come back online after its server restarted")
        if back:
            took = time.monotonic() - restarted
            # backoff-max=2 s, plus the RTSP set-up and the first decoded frame on a loaded machine.
            check(took < 15, f"cam1 took {took:.1f} s to come back (backoff-max 2 s)")
        # cam1 runs on after its return (its new recording gets frames).
        check(wait_for(lambda: len(read_jsonl(os.path.join(jdir, "cam1.jsonl"))) >= cam1_lines_before + 10, 90),
              "cam1 wrote fewer than 10 lines after its return")
        after = scrape(port)
        for cam in ("cam0", "cam2"):
            key = ("gst_pose_frames_processed_total", cam, None)
            check(during[key] > before[key] and after[key] > during[key],
                  f"{cam} stopped processing while cam1 was away: {before[key]} {during[key]} {after[key]}")
            check(after[("gst_pose_reconnects_total", cam, None)] == 0, f"{cam} was reconnected")
        check(after[("gst_pose_reconnects_total", "cam1", None)] >= 1, "cam1 counted no reconnect")
        # The counters agree with the JSON outputs: lines are written before the
        # frame is counted, so the file holds at least `processed` lines.
        for cam in ("cam0", "cam2"):
            s = scrape(port)
            lines = read_jsonl(os.path.join(jdir, f"{cam}.jsonl"))
            processed = int(s[("gst_pose_frames_processed_total", cam, None)])
            dropped = int(s[("gst_pose_frames_dropped_total", cam, None)])
            if check(len(lines) >= processed, f"{cam}: {len(lines)} JSON lines < {processed} processed"):
                got = sum(l["dropped"] for l in lines[:processed])
                check(got == dropped, f"{cam}: metrics dropped {dropped}, JSON dropped {got}")
                frames = [l["source_frame"] for l in lines[:processed]]
                check(frames == sorted(frames) and len(set(frames)) == len(frames),
                      f"{cam}: source_frame not increasing")
                check(frames[-1] - frames[0] + 1 == processed + dropped - lines[0]["dropped"],
                      f"{cam}: source frames {frames[0]}..{frames[-1]} != processed {processed} + dropped {dropped}")
            check(s[("gst_pose_frames_in_total", cam, None)] >= processed + dropped,
                  f"{cam}: frames in < processed + dropped")
            check(s[("gst_pose_latency_seconds", cam, "0.95")] > 0, f"{cam}: no latency p95")
            # No gap in the other cameras' outputs while cam1 was away.
            stamps = [calendar.timegm(time.strptime(l["timestamp"][:19], "%Y-%m-%dT%H:%M:%S"))
                      for l in lines]
            around = [t for t in stamps if killed_at - 5 <= t <= killed_at + 10]
            gaps = [b - a for a, b in zip(around, around[1:])]
            check(around and max(gaps or [0]) <= 3, f"{cam}: output gap of {max(gaps or [0])} s while cam1 was away")
        cam1 = read_jsonl(os.path.join(jdir, "cam1.jsonl"))
        check(len(cam1) > cam1_lines_before > 0, f"cam1's file not appended to after the reconnect ({cam1_lines_before} -> {len(cam1)})")
        frames = [l["source_frame"] for l in cam1]
        check(frames == sorted(frames), "cam1: source_frame went back after the reconnect")
        status = runner.stop(signal.SIGTERM)
        check(status == 0, f"SIGTERM: exit status {status}")
        log = runner.stderr()
        check("cam1: offline" in log and "cam1: reconnecting" in log, "no offline/reconnecting lines in the log")
        segments = sorted(f for f in os.listdir(rec) if f.endswith(".mp4")) if os.path.isdir(rec) else []
        check(len([s for s in segments if s.startswith("cam0-")]) >= 2, f"cam0 recorded {segments}")
        # cam1's recording of before the drop was finalised when it failed, and a new one begun.
        check(len({s.rsplit("-", 1)[0] for s in segments if s.startswith("cam1-")}) >= 2,
              f"cam1 has no recording from both sides of its drop: {segments}")
        for seg in segments:
            r = subprocess.run(["gst-launch-1.0", "-q", "filesrc", f"location={os.path.join(rec, seg)}", "!",
                                "qtdemux", "!", "h264parse", "!", "avdec_h264", "!", "fakesink"],
                               capture_output=True, text=True, timeout=60)
            check(r.returncode == 0, f"segment {seg} does not decode: {r.stderr.strip()[-300:]}")
        print(open(runner.out_path).read()[-2000:])
    finally:
        runner.close()
        for c in cams:
            c.kill()
    if failures:
        print(runner.stderr()[-4000:])
        sys.exit("FAIL:\n  " + "\n  ".join(failures))
    print("ok: reconnect, metrics, JSON and recordings as expected")
