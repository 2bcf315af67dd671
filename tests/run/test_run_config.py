#!/usr/bin/python3
"""gst-pose-run refuses a bad configuration before anything starts: exit
status 2, one message naming the file, the group and the key, and no camera
started (no "<-" line). A missing path on the command line is refused the
same way. Then a good file camera runs to its end with exit status 0, one JSON
line per frame of the video, source_frame 0..204 and nothing dropped."""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(__file__))
from run_helpers import need_data, read_jsonl, video  # noqa: E402

runner_exe = sys.argv[1]
need_data()
failures = []

cases = [
    ("unknown key", "[door]\nuri=rtsp://127.0.0.1:1/x\nfps=5\n", "[door] key 'fps': unknown key"),
    ("bad URI", "[door]\nuri=ftp://127.0.0.1/x\n", "[door] key 'uri': 'ftp://127.0.0.1/x' is not a camera URI"),
    ("missing file", "[door]\nuri=file:///nonexistent/video.mp4\n", "[door] key 'uri': 'file:///nonexistent/video.mp4': no such file"),
    ("missing model", "[door]\nuri=rtsp://127.0.0.1:1/x\nmodel=no-such-model\n", "[door] key 'model': unknown model 'no-such-model'"),
    ("model file missing", "[door]\nuri=rtsp://127.0.0.1:1/x\nmodel=/nonexistent/net.pb\n", "[door] key 'model': model file '/nonexistent/net.pb' not found"),
    ("duplicate name", "[door]\nuri=rtsp://127.0.0.1:1/x\n[hall]\nuri=rtsp://127.0.0.1:1/y\n[door]\nuri=rtsp://127.0.0.1:1/z\n",
     ":5: [door]: a second camera with this name"),
    ("bad value", "[door]\nuri=rtsp://127.0.0.1:1/x\ninference-interval=often\n", "[door] key 'inference-interval': 'often' is not a whole number"),
    ("no uri", "[door]\nmodel=fast\n", "[door] key 'uri': missing"),
    ("not a key file", "uri=rtsp://x/y\n", "cameras.conf: "),
]

with tempfile.TemporaryDirectory() as tmp:
    conf = os.path.join(tmp, "cameras.conf")
    for what, text, want in cases:
        with open(conf, "w") as f:
            f.write(text)
        r = subprocess.run([runner_exe, "--config", conf], capture_output=True, text=True, timeout=60)
        if r.returncode != 2:
            failures.append(f"{what}: exit status {r.returncode}, not 2")
        if conf + ":" not in r.stderr or want not in r.stderr:
            failures.append(f"{what}: the error does not name file, group and key ('{want}'): {r.stderr.strip()}")
        if "<-" in r.stderr:
            failures.append(f"{what}: a camera started")
    r = subprocess.run([runner_exe, "--mqtt", "mqtt://127.0.0.1:1/topic", video], capture_output=True, text=True, timeout=60)
    if r.returncode != 2 or "--mqtt" not in r.stderr:
        failures.append(f"--mqtt with a topic: status {r.returncode}: {r.stderr.strip()}")

    # A good file camera, given as a path: runs to its end, exit 0, one line per frame.
    jdir = os.path.join(tmp, "json")
    r = subprocess.run([runner_exe, "nonexistent/video.mp4"], capture_output=True, text=True, timeout=60)
    if r.returncode != 2 or "[cam0] key 'uri'" not in r.stderr or "no such file" not in r.stderr:
        failures.append(f"a missing path on the command line: status {r.returncode}: {r.stderr.strip()}")
    with open(conf, "w") as f:
        f.write(f"[door]\nuri=file://{os.path.abspath(video)}\nmodel=fast\n")
    r = subprocess.run([runner_exe, "--config", conf, "--json-dir", jdir, "--table-interval", "0"],
                       capture_output=True, text=True, timeout=600)
    lines = read_jsonl(os.path.join(jdir, "door.jsonl"))
    if r.returncode != 0:
        failures.append(f"file camera: exit status {r.returncode}: {r.stderr[-1000:]}")
    if len(lines) != 205:
        failures.append(f"file camera: {len(lines)} JSON lines, the video has 205 frames")
    elif [l["source_frame"] for l in lines] != list(range(205)) or any(l["dropped"] for l in lines):
        failures.append("file camera: a file waits, so no frame may be dropped or out of order")
    elif "door: ended: end of file" not in r.stderr:
        failures.append("file camera: no 'ended: end of file' state: " + r.stderr[-500:])

if failures:
    sys.exit("FAIL:\n  " + "\n  ".join(failures))
print("ok: every bad configuration refused with file, group and key; a file camera runs to its end")
