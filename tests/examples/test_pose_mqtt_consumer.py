#!/usr/bin/python3
"""docs/USAGE.md's "Many machines, one broker" commands end to end: a mosquitto
broker on a free loopback port (own config, stopped at the end),
examples/pose_mqtt_consumer subscribed to gst-pose/+/poses, and gst-pose-run
--mqtt with two cameras on tfpose-p3.jpg (3 people, one frame each). The
consumer must report both cameras, one message each with 3 people, and the
runner must exit 0 once both files have ended. Skips (77) without mosquitto,
the model or the shared images."""
import os
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
root = os.environ.get("GST_POSE_SOURCE_ROOT", os.path.join(os.path.dirname(__file__), "..", ".."))
# Ports as the gst-pose-run tests find them (tests/run/run_helpers.py).
sys.path.insert(0, os.path.join(root, "tests", "run"))
from run_helpers import free_port, wait_port  # noqa: E402
consumer, runner = sys.argv[1], sys.argv[2]
broker_bin = shutil.which("mosquitto") or ("/usr/sbin/mosquitto" if os.path.exists("/usr/sbin/mosquitto") else None)
image = os.path.join(root, "..", "shared", "data", "images", "tfpose-p3.jpg")
models = os.path.join(root, "models")
if not broker_bin:
    print("skipping: mosquitto not installed")
    sys.exit(SKIP)
if not os.path.exists(image) or not os.path.isdir(models) or not os.listdir(models):
    print("skipping: the shared images or the model (scripts/fetch-model.sh) are absent")
    sys.exit(SKIP)


with tempfile.TemporaryDirectory() as tmp:
    port = free_port()
    conf = os.path.join(tmp, "mosquitto.conf")
    with open(conf, "w") as f:
        # "user": as root, mosquitto would otherwise switch to user mosquitto.
        f.write(f"listener {port} 127.0.0.1\nallow_anonymous true\nuser {os.environ.get('USER') or 'root'}\n")
    broker = subprocess.Popen([broker_bin, "-c", conf], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        if not wait_port(port, 5):
            sys.exit("FAIL: mosquitto did not start")
        cons = subprocess.Popen([consumer, "-h", "127.0.0.1", "-p", str(port), "-t", "gst-pose/+/poses",
                                 "-c", "2", "-w", "90"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # Wait for the subscription before the cameras publish.
        line = cons.stderr.readline()
        if "subscribed" not in line:
            sys.exit("FAIL: consumer did not subscribe: " + line)
        cams = subprocess.run([runner, "--mqtt", f"mqtt://127.0.0.1:{port}", "--table-interval", "0",
                               image, image], capture_output=True, text=True, timeout=240)
        if cams.returncode != 0:
            cons.kill()
            sys.exit("FAIL: gst-pose-run failed:\n" + cams.stderr)
        out, err = cons.communicate(timeout=60)
    finally:
        broker.terminate()
        broker.wait(timeout=10)
    print(out)
    failures = []
    for want in ["summary: 2 cameras, 2 messages",
                 "cam0: 1 messages, 3.00 people per frame, last frame 0, 0 out of order",
                 "cam1: 1 messages, 3.00 people per frame, last frame 0, 0 out of order"]:
        if want not in out:
            failures.append(f"missing '{want}'")
    if "3 people, scores" not in out:
        failures.append("no per-message lines")
    if failures:
        print("\n".join("FAIL: " + f for f in failures))
        sys.exit(1)
print("two cameras, two messages, three people each")
