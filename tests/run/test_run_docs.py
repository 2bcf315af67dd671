#!/usr/bin/python3
"""docs/USAGE.md's "Cameras" commands, as written: the config shown there must
be examples/cameras.conf (its keys and values, comments aside), and the
commands of the block that runs `gst-pose-run --config examples/cameras.conf`
are run as the docs give them (from the source tree, gst-pose-run on the PATH
as `meson devenv` puts it), with only their port numbers moved to free ports.
README's quick-start command runs too (3 people in one
line). Both cameras must come online, write JSON lines, `yard`'s re-stream must give
decodable frames to an RTSP client, and SIGTERM must exit 0 with `door`'s MP4
segment decodable. Skips (77) without the shared video or the models."""
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(__file__))
from run_helpers import free_port, need_data, read_jsonl, root, scrape, wait_for, wait_port  # noqa: E402

runner_exe, camera_exe = sys.argv[1], sys.argv[2]
need_data()
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


usage = open(os.path.join(root, "docs", "USAGE.md")).read()
section = usage[usage.index("## Cameras"):]
blocks = re.findall(r"```(\w*)\n(.*?)```", section, re.S)
run_block = next(b for lang, b in blocks if lang == "sh" and "gst-pose-run --config examples/cameras.conf" in b)
ini_block = next(b for lang, b in blocks if lang == "ini")
conf_text = open(os.path.join(root, "examples", "cameras.conf")).read()


def settings(text):
    return [l.strip() for l in text.splitlines() if l.strip() and not l.strip().startswith("#")]


check(settings(ini_block) == settings(conf_text),
      "the config in docs/USAGE.md is not examples/cameras.conf:\n" + "\n".join(settings(ini_block)))
commands = [l.strip() for l in run_block.splitlines() if l.strip() and not l.strip().startswith("#")]
ports = {p: str(free_port()) for p in sorted(set(re.findall(r"\b(85\d\d|9100)\b", run_block + conf_text)))}


def moved(text):
    return re.sub(r"\b(85\d\d|9100)\b", lambda m: ports[m.group(1)], text)


build = os.path.dirname(os.path.dirname(os.path.abspath(runner_exe)))
with tempfile.TemporaryDirectory() as top:
    # The source tree as the docs' commands see it: build/, examples/cameras.conf
    # and ../shared beside it.
    tmp = os.path.join(top, "src")
    os.makedirs(tmp)
    os.symlink(os.path.abspath(os.path.join(root, "..", "shared")), os.path.join(top, "shared"))
    os.symlink(build, os.path.join(tmp, "build"))
    os.makedirs(os.path.join(tmp, "examples"))
    with open(os.path.join(tmp, "examples", "cameras.conf"), "w") as f:
        f.write(moved(conf_text))
    env = dict(os.environ)
    env["PATH"] = os.path.dirname(os.path.abspath(runner_exe)) + os.pathsep + env["PATH"]
    # README's quick start: a still image as a camera.
    readme = open(os.path.join(root, "README.md")).read()
    quick = re.search(r"^(gst-pose-run --json-dir .*)$", readme, re.M)
    check(quick, "README names no gst-pose-run command")
    if quick:
        r = subprocess.run(quick.group(1).split(), cwd=tmp, env=env, capture_output=True, text=True, timeout=120)
        lines = read_jsonl(os.path.join(tmp, "out", "cameras", "cam0.jsonl"))
        check(r.returncode == 0 and len(lines) == 1 and len(lines[0]["people"]) == 3,
              f"README's command: status {r.returncode}, {len(lines)} lines: {r.stderr[-500:]}")
    procs = []
    log = open(os.path.join(tmp, "run.log"), "w")
    runner = None
    try:
        for cmd in commands:
            background = cmd.endswith("&")
            argv = moved(cmd.rstrip("&").strip()).split()
            p = subprocess.Popen(argv, cwd=tmp, env=env, stdout=subprocess.DEVNULL, stderr=log)
            if background:
                procs.append(p)
                port = next(a for a in argv if a.isdigit())
                check(wait_port(int(port), 15), f"'{cmd}' did not listen")
            else:
                runner = p
        check(runner is not None, "no gst-pose-run command in the block")
        metrics = int(ports["9100"])
        check(wait_port(metrics, 60), "no /metrics on the documented port")
        both = wait_for(lambda: all(scrape(metrics).get(("gst_pose_camera_online", c, None)) == 1.0
                                    for c in ("door", "yard")), 120)
        check(both, "door and yard did not both come online")
        for cam in ("door", "yard"):
            path = os.path.join(tmp, "out", "cameras", f"{cam}.jsonl")
            check(wait_for(lambda: len(read_jsonl(path)) >= 3, 60), f"{cam}: no JSON lines in out/cameras")
        client = subprocess.run(["gst-launch-1.0", "-q", "rtspsrc", f"location=rtsp://127.0.0.1:{ports['8556']}/yard",
                                 "!", "rtph264depay", "!", "h264parse", "!", "avdec_h264", "!",
                                 "identity", "eos-after=5", "!", "fakesink"],
                                capture_output=True, text=True, timeout=90)
        check(client.returncode == 0, f"yard's re-stream gave no frames: {client.stderr[-500:]}")
        runner.send_signal(signal.SIGTERM)
        code = runner.wait(timeout=60)
        check(code == 0, f"SIGTERM: exit status {code}")
        rec = os.path.join(tmp, "rec")
        segments = [f for f in os.listdir(rec) if f.startswith("door-") and f.endswith(".mp4")] if os.path.isdir(rec) else []
        check(segments, "door recorded nothing in rec/")
        for seg in segments:
            r = subprocess.run(["gst-launch-1.0", "-q", "filesrc", f"location={os.path.join(rec, seg)}", "!",
                                "qtdemux", "!", "h264parse", "!", "avdec_h264", "!", "fakesink"],
                               capture_output=True, text=True, timeout=60)
            check(r.returncode == 0, f"{seg} does not decode")
    finally:
        if runner and runner.poll() is None:
            runner.kill()
            runner.wait()
        for p in procs:
            p.kill()
            p.wait()
        log.close()
    if failures:
        print(open(os.path.join(tmp, "run.log")).read()[-4000:])
        sys.exit("FAIL:\n  " + "\n  ".join(failures))
print("ok: the documented cameras config and commands run as written")
