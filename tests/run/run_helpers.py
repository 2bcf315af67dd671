"""What the gst-pose-run tests share: free ports, the plain RTSP cameras
(examples/rtsp_camera), a mosquitto broker, the runner with its stderr in a
file, and a Prometheus text parser."""
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request

SKIP = 77
root = os.environ.get("GST_POSE_SOURCE_ROOT", os.path.join(os.path.dirname(__file__), "..", ".."))
video = os.path.join(root, "..", "shared", "data", "video", "video.avi")
models = os.path.join(root, "models")


def need_data():
    if not os.path.exists(video) or not os.path.isdir(models) or not os.listdir(models):
        print("skipping: the shared video or the models (scripts/fetch-model.sh) are absent")
        sys.exit(SKIP)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_port(port, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return True
        time.sleep(0.05)
    return False


def wait_for(predicate, seconds, step=0.2):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(step)
    return None


class Camera:
    """examples/rtsp_camera on a loopback port: the shared video, small and slow
    so that a loaded CI machine keeps up."""

    def __init__(self, exe, port, width=320, height=180, fps=10):
        self.exe, self.port = exe, port
        self.args = [exe, "--port", str(port), "--width", str(width), "--height", str(height),
                     "--fps", str(fps), video]
        self.proc = None

    def start(self):
        self.proc = subprocess.Popen(self.args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        if not wait_port(self.port, 10):
            raise SystemExit(f"FAIL: rtsp_camera did not listen on {self.port}")

    def kill(self):
        if self.proc and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(timeout=10)

    @property
    def uri(self):
        return f"rtsp://127.0.0.1:{self.port}/camera"


class Broker:
    def __init__(self, tmp, port):
        self.bin = shutil.which("mosquitto") or ("/usr/sbin/mosquitto" if os.path.exists("/usr/sbin/mosquitto") else None)
        self.port = port
        self.conf = os.path.join(tmp, "mosquitto.conf")
        db = os.path.join(tmp, "mosquitto-db")
        os.makedirs(db, exist_ok=True)
        with open(self.conf, "w") as f:
            # Persistence: a restart keeps the subscriber's session and its queue.
            f.write(f"listener {port} 127.0.0.1\nallow_anonymous true\n"
                    f"user {os.environ.get('USER') or 'root'}\npersistence true\n"
                    f"persistence_location {db}/\nmax_queued_messages 100000\n")
        self.proc = None

    def start(self):
        self.proc = subprocess.Popen([self.bin, "-c", self.conf], stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        if not wait_port(self.port, 10):
            raise SystemExit("FAIL: mosquitto did not start")

    def stop(self):
        if self.proc and self.proc.poll() is None:
            self.proc.terminate()
            self.proc.wait(timeout=10)


class Runner:
    def __init__(self, exe, args, tmp):
        self.log_path = os.path.join(tmp, "gst-pose-run.log")
        self.out_path = os.path.join(tmp, "gst-pose-run.out")
        self.log = open(self.log_path, "w")
        self.out = open(self.out_path, "w")
        self.proc = subprocess.Popen([exe] + args, stdout=self.out, stderr=self.log)

    def stderr(self):
        with open(self.log_path) as f:
            return f.read()

    def metrics_port(self, seconds=60):
        m = wait_for(lambda: re.search(r":(\d+)/metrics", self.stderr()), seconds)
        if not m:
            raise SystemExit("FAIL: the runner printed no metrics address:\n" + self.stderr())
        return int(m.group(1))

    def stop(self, sig=signal.SIGTERM, seconds=60):
        self.proc.send_signal(sig)
        try:
            return self.proc.wait(timeout=seconds)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            raise SystemExit("FAIL: the runner did not stop within %d s after %s:\n%s" %
                             (seconds, sig, self.stderr()))

    def close(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        self.log.close()
        self.out.close()


def scrape(port):
    """The /metrics text parsed as a scraper does: {(name, labels...): value}."""
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/metrics", timeout=10) as r:
        if r.status != 200 or not r.headers["Content-Type"].startswith("text/plain"):
            raise SystemExit(f"FAIL: /metrics answered {r.status} {r.headers['Content-Type']}")
        text = r.read().decode()
    samples = {}
    for line in text.splitlines():
        if not line or line.startswith("#"):
            continue
        m = re.fullmatch(r'([a-z_]+)\{([^}]*)\} (\S+)', line)
        if not m:
            raise SystemExit("FAIL: not a Prometheus sample line: " + line)
        labels = dict(re.findall(r'(\w+)="((?:[^"\\]|\\.)*)"', m.group(2)))
        samples[(m.group(1), labels.get("camera"), labels.get("quantile"))] = float(m.group(3))
    return samples


def read_jsonl(path):
    """The complete lines of a JSON-lines file (a line being written is left out)."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        text = f.read()
    lines = text.split("\n")[:-1]
    return [json.loads(l) for l in lines if l]
