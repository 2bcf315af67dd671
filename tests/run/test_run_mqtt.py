#!/usr/bin/python3
"""gst-pose-run --mqtt against a real mosquitto restarted while the runner
runs: one RTSP camera (examples/rtsp_camera), a QoS 1 subscriber with a
persistent session (mosquitto_sub -c), the broker stopped for 3 s mid-stream
and started again with its saved sessions. Nothing is lost within max-queued:
every frame in the camera's JSON file arrives over MQTT. Its state is
published retained to gst-pose/cam0/status ("online", then "ended" after
SIGTERM, which exits 0). Skips (77) without mosquitto, the video or the models."""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(__file__))
from run_helpers import SKIP, Broker, Camera, Runner, free_port, need_data, read_jsonl, wait_for  # noqa: E402

runner_exe, camera_exe = sys.argv[1], sys.argv[2]
need_data()
if not shutil.which("mosquitto_sub") or not (shutil.which("mosquitto") or os.path.exists("/usr/sbin/mosquitto")):
    print("skipping: mosquitto or mosquitto-clients not installed")
    sys.exit(SKIP)
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def retained_status(port):
    r = subprocess.run(["mosquitto_sub", "-p", str(port), "-t", "gst-pose/cam0/status", "-C", "1", "-W", "5"],
                       capture_output=True, text=True, timeout=20)
    return json.loads(r.stdout) if r.stdout.strip() else None


with tempfile.TemporaryDirectory() as tmp:
    port = free_port()
    broker = Broker(tmp, port)
    broker.start()
    cam = Camera(camera_exe, free_port())
    cam.start()
    received = os.path.join(tmp, "received.txt")
    sub_out = open(received, "w")
    sub = subprocess.Popen(["mosquitto_sub", "-p", str(port), "-i", "run-test-sub", "-c", "-q", "1",
                            "-t", "gst-pose/cam0/poses"], stdout=sub_out, stderr=subprocess.DEVNULL)
    time.sleep(1)
    jdir = os.path.join(tmp, "json")
    runner = Runner(runner_exe, ["--json-dir", jdir, "--mqtt", f"mqtt://127.0.0.1:{port}",
                                 "--table-interval", "0", cam.uri], tmp)
    jsonl = os.path.join(jdir, "cam0.jsonl")
    try:
        if not wait_for(lambda: len(read_jsonl(jsonl)) >= 10, 90):
            sys.exit("FAIL: the camera produced no messages:\n" + runner.stderr())
        status = retained_status(port)
        check(status and status["state"] == "online", f"retained status is {status}, not online")
        broker.stop()
        down_from = len(read_jsonl(jsonl))
        time.sleep(3)
        down_to = len(read_jsonl(jsonl))
        check(down_to > down_from, "the camera stopped while the broker was away")
        broker.start()
        time.sleep(4)
        code = runner.stop(signal.SIGTERM)
        check(code == 0, f"SIGTERM: exit status {code}")
        status = retained_status(port)
        check(status and status["state"] == "ended" and status["reason"] == "stopped",
              f"retained status after SIGTERM is {status}")
        lines = read_jsonl(jsonl)
        want = {l["source_frame"] for l in lines}
        got = set()
        wait_for(lambda: len(open(received).read().splitlines()) >= len(want), 15)
        with open(received) as f:
            for line in f:
                got.add(json.loads(line)["source_frame"])
        missing = sorted(want - got)
        check(not missing, f"{len(missing)} of {len(want)} frames never arrived over MQTT "
                           f"({down_to - down_from} written while the broker was away): {missing[:10]}")
        print(f"{len(want)} frames written, {len(got)} received, {down_to - down_from} while the broker was away")
    finally:
        runner.close()
        sub.kill()
        sub.wait()
        sub_out.close()
        cam.kill()
        broker.stop()
    if failures:
        print(runner.stderr()[-4000:])
        sys.exit("FAIL:\n  " + "\n  ".join(failures))
    print("ok: nothing lost across a broker restart, state retained")
