#!/usr/bin/python3
"""Every example-program command the docs show runs as written.

    test_doc_commands.py BUILD_ROOT SOURCE_ROOT

What counts as a documented command: a line of a ``` block of README.md,
docs/USAGE.md or examples/*.md, an indented line of an examples/*.py
docstring, a `//   ` line of an examples/*.cpp header comment, or an inline
`code` span with arguments in those Markdown files, that runs an example program: its first
word (after any VAR=value words, and after `meson devenv -C build --workdir .`)
is build/examples/NAME, examples/NAME or `/usr/bin/python3 examples/NAME`.
A synopsis runs with example values: [VIDEO] the shared video, [MAX_FRAMES]
5, [PORT] 8556, option groups ([--loop]) left out; one with other
placeholders is not run. gst-launch-1.0 lines are
tests/check/test_launch_lines' (the same rules as here: as written, from the
repository root).

Each runs from the source root, exactly as written except that `build` (the
documented build folder) is this build tree, in a clean environment: PATH and
HOME only, a fresh GStreamer registry, no GST_PLUGIN_PATH, GST_POSE_MODEL_DIR,
GI_TYPELIB_PATH or LD_LIBRARY_PATH, so a command that needs a setting the docs
leave out fails here as it would for a user. Then:
  - pose_print / pose_print.py VIDEO N: exit 0 and exactly N frames printed;
  - rtsp_serve_pose, rtsp_camera: a server (a trailing & as the docs start
    it in the background), so it runs until it prints the rtsp:// URL it
    serves, which must carry the port the command asks for (the second
    argument or --port; 8554 by default), answers an RTSP DESCRIBE with a
    video stream there, and is then stopped;
  - anything else: exit 0 within 120 s.
Not run here: a docstring's commands for an installed prefix (after a
paragraph that starts with "Installed": tests/install/test_install.sh runs
them from one), and build/examples/pose_mqtt_consumer (a broker and cameras:
tests/examples/test_pose_mqtt_consumer.py runs it with gst-pose-run).
Exit 77 (skipped) without ../shared/data or the default model.
"""
import glob
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import tempfile
import time

SKIP = 77
NOT_HERE = ("build/examples/pose_mqtt_consumer",)
SERVERS = ("rtsp_serve_pose", "rtsp_camera")
PROGRAM = re.compile(r"^(?:/usr/bin/python3\s+)?(?:build/examples/|examples/)\S+")
ASSIGN = re.compile(r"^[A-Z_][A-Z0-9_]*=\S*$")


def markdown_commands(path):
    """(line number, command) of the ``` blocks' lines and the inline spans."""
    out = []
    code = False
    joined, start = "", 0
    for number, raw in enumerate(open(path, encoding="utf-8"), 1):
        line = raw.rstrip()
        if line.lstrip().startswith("```"):
            code = not code
            joined = ""
            continue
        if code:
            if not joined:
                start = number
            if line.endswith("\\"):
                joined += line[:-1] + " "
                continue
            out.append((start, (joined + line).strip()))
            joined = ""
        else:  # a span with arguments; a bare name is a mention
            out += [(number, span) for span in re.findall(r"`([^`]+)`", line) if " " in span]
    return out


def docstring_commands(path):
    """Indented lines; those after a paragraph that starts with "Installed" are
    for an installed prefix (tests/install runs them), marked INSTALLED."""
    text = open(path, encoding="utf-8").read()
    m = re.search(r'"""(.*?)"""', text, re.S)
    if not m:
        return []
    first = text[: m.start()].count("\n") + 1
    out, installed, previous, joined = [], False, "", ""
    for i, line in enumerate(m.group(1).split("\n")):
        if line and not line.startswith(" ") and not previous.strip():  # a paragraph's start
            installed = line.startswith("Installed")
        previous = line
        if line.startswith("    "):
            if line.rstrip().endswith("\\"):
                joined += line.rstrip()[:-1].strip() + " "
                continue
            out.append((first + i, ("INSTALLED " if installed else "") + joined + line.strip()))
        joined = ""
    return out


def comment_commands(path):
    out, joined = [], ""
    for number, raw in enumerate(open(path, encoding="utf-8"), 1):
        if not raw.startswith("//"):
            break
        if raw.startswith("//   "):
            line = raw[2:].strip()
            if line.endswith("\\"):
                joined += line[:-1] + " "
                continue
            out.append((number, joined + line))
        joined = ""
    return out


def program_words(command):
    """The words of the program run (after VAR=value words and meson devenv), or None."""
    try:
        words = shlex.split(command, comments=True)
    except ValueError:
        return None
    while words and ASSIGN.match(words[0]):
        words = words[1:]
    if words[:5] == ["meson", "devenv", "-C", "build", "--workdir"] and len(words) > 6:
        words = words[6:]
    if not words or not PROGRAM.match(" ".join(words[:2])):
        return None
    return words


# A synopsis runs too, with these for its optional parts (option groups such
# as [--port PORT] are left out); one with other placeholders is not run.
SYNOPSIS_VALUES = {"[VIDEO]": "../shared/data/video/video.avi", "[MAX_FRAMES]": "5",
                   "[PORT]": "8556"}


def expand_synopsis(command):
    for name, value in SYNOPSIS_VALUES.items():
        command = command.replace(name, value)
    command = re.sub(r"\s*\[--[^\]]*\]", "", command)
    return None if "[" in command else command


def documented(root):
    found = []
    for path in [os.path.join(root, "README.md"), os.path.join(root, "docs", "USAGE.md")] + \
            sorted(glob.glob(os.path.join(root, "examples", "*.md"))):
        found += [(path, n, c) for n, c in markdown_commands(path)]
    for path in sorted(glob.glob(os.path.join(root, "examples", "*.py"))):
        found += [(path, n, c) for n, c in docstring_commands(path)]
    for path in sorted(glob.glob(os.path.join(root, "examples", "*.cpp"))):
        found += [(path, n, c) for n, c in comment_commands(path)]
    out = []
    for path, number, command in found:
        installed = command.startswith("INSTALLED ")
        command = command[len("INSTALLED "):] if installed else command
        if "[" in command:  # a synopsis: run with example values
            command = expand_synopsis(command)
            if command is None:
                continue
        words = program_words(command)
        if words is None:
            continue
        out.append((os.path.relpath(path, root), number, command, words, installed))
    return out


def as_run_here(command, build):
    """`build` as the documented build folder -> this build tree."""
    command = re.sub(r"(^|[\s=])build/", lambda m: m.group(1) + build + "/", command)
    return re.sub(r"(-C\s+)build(\s)", lambda m: m.group(1) + build + m.group(2), command)


def clean_env(tmp):
    return {"PATH": "/usr/bin:/bin", "HOME": tmp, "LANG": "C.UTF-8",
            "GST_REGISTRY_1_0": os.path.join(tmp, "registry.bin"), "OPENCV_LOG_LEVEL": "ERROR"}


def check_frames(words, output):
    """pose_print VIDEO N: exactly N frames. Returns an error or ''."""
    name = os.path.basename(next(w for w in words if "pose_print" in w))
    args = words[words.index(next(w for w in words if "pose_print" in w)) + 1:]
    if len(args) < 2 or not args[1].isdigit() or int(args[1]) == 0:
        return ""
    want = int(args[1])
    frames = len(re.findall(r"^frame \d+ ", output, re.M))
    if frames != want or not re.search(rf"^{want} frames, ", output, re.M):
        return f"{name} asked for {want} frames, printed {frames}"
    return ""


def port_free(port):
    with socket.socket() as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind(("127.0.0.1", port))
            return True
        except OSError:
            return False


def rtsp_describe(host, port, path, timeout=60):
    with socket.create_connection((host, port), timeout=timeout) as s:
        s.sendall(f"DESCRIBE rtsp://{host}:{port}{path} RTSP/1.0\r\nCSeq: 1\r\n"
                  "Accept: application/sdp\r\n\r\n".encode())
        data = b""
        while b"\r\n\r\n" not in data or (b"m=" not in data and not data.startswith(b"RTSP/1.0 4")):
            chunk = s.recv(4096)
            if not chunk:
                break
            data += chunk
    return data.decode(errors="replace")


def run_server(words, command, cwd, env):
    """rtsp_serve_pose, rtsp_camera: the URL it prints carries the asked port and serves video."""
    command = command.rstrip().rstrip("&").rstrip()
    args = [w for w in words[1:] if w != "&"]
    port = 8554
    positional = [a for i, a in enumerate(args) if not a.startswith("-")
                  and (i == 0 or args[i - 1] not in ("--port", "--address"))]
    if "--port" in args:
        port = int(args[args.index("--port") + 1])
    if len(positional) > 1 and os.path.basename(words[0]) == "rtsp_serve_pose":
        port = int(positional[1])
    if not port_free(port):
        return None, f"port {port} is in use here: not run"
    proc = subprocess.Popen(["bash", "-c", "exec " + command], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.time() + 60
        line = ""
        while time.time() < deadline:
            line = proc.stdout.readline()
            if not line or "rtsp://" in line:
                break
        m = re.search(r"rtsp://([\d.]+):(\d+)(/\S*)", line)
        if not m:
            return f"no rtsp:// URL printed (last line: {line.strip()!r}, exit {proc.poll()})", ""
        if int(m.group(2)) != port:
            return f"asked for port {port}, serves {m.group(0)}", ""
        answer = rtsp_describe(m.group(1), port, m.group(3))
        if not answer.startswith("RTSP/1.0 200") or "m=video" not in answer:
            return f"DESCRIBE {m.group(0)}: {answer[:200]!r}", ""
        return "", f"serves video at {m.group(0)}"
    finally:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        proc.stdout.close()


def main():
    build, root = os.path.realpath(sys.argv[1]), os.path.realpath(sys.argv[2])
    video = os.path.join(root, "..", "shared", "data", "video", "video.avi")
    model = os.path.join(root, "models", "omz-human-pose-estimation-0001", "FP16-INT8",
                         "human-pose-estimation-0001.xml")
    if not os.path.exists(video) or not os.path.exists(model):
        print("SKIP: ../shared/data or the default model (scripts/fetch-model.sh) not found")
        return SKIP
    commands = documented(root)
    # The docs must show the examples' commands (an extraction that finds
    # nothing would pass silently).
    shown = " ".join(c[2] for c in commands)
    for must in ("build/examples/pose_print ", "examples/pose_print.py ", "build/examples/rtsp_serve_pose"):
        if must not in shown:
            print(f"FAIL: no documented command runs {must.strip()}")
            return 1
    failures = ran = 0
    with tempfile.TemporaryDirectory(prefix="pose-doc-commands-") as tmp:
        env = clean_env(tmp)
        for path, number, command, words, installed in commands:
            where = f"{path}:{number}: {command}"
            if installed:
                print(f"{where}\n  not run here: an installed prefix's command "
                      "(tests/install/test_install.sh runs it there)")
                continue
            if any(w.startswith(n) for w in words[:2] for n in NOT_HERE):
                print(f"{where}\n  not run here (tests/examples/test_pose_mqtt_consumer.py runs it)")
                continue
            here = as_run_here(command, build)
            here_words = program_words(here) or words
            print(f"{where}\n  as: {here}", flush=True)
            ran += 1
            if os.path.basename(words[0]) in SERVERS:
                why, ok = run_server(here_words, here, root, env)
                if why is None:
                    print(f"  note: {ok}")
                    continue
            else:
                try:
                    res = subprocess.run(["bash", "-c", here], cwd=root, env=env, text=True,
                                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                         timeout=120)
                    why = f"exit {res.returncode}: {res.stdout[-600:]}" if res.returncode else ""
                    if not why and any("pose_print" in w for w in words):
                        why = check_frames(words, res.stdout)
                    ok = res.stdout.strip().splitlines()[-1] if res.stdout.strip() else ""
                except subprocess.TimeoutExpired:
                    why = "no exit within 120 s"
            if why:
                print(f"  FAIL: {why}")
                failures += 1
            else:
                print(f"  ok: {ok}")
    print(f"{ran} documented commands run, {failures} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
