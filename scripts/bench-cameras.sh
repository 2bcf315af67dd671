#!/usr/bin/env bash
# Many live cameras: one process per camera against one gst-pose-run for all,
# interleaved in one run (docs/PERFORMANCE.md, "Cameras").
#
#   scripts/bench-cameras.sh [-d SECONDS] [-w WARMUP] [-n "1 2 4 8"] [-s WxH] [-f FPS] [-1] [BUILD_DIR]
#
# -1: one camera server for all cameras (its stream encoded once and sent to every
#     client as its own RTSP session), so that the servers' H.264 encoders (one per
#     camera otherwise, on the same cores) do not take the CPU being measured.
#
# Serves the shared video as max(N) looping live cameras on loopback
# (examples/rtsp_camera: 1280x720 at 25 fps, H.264, no pose processing), then
# for each N runs, one after the other:
#   process: N gst-pose-run processes, one camera each (the pipeline
#            examples/many_cameras.sh ran per camera: posepaf, poseparse,
#            posetrack, posemeta, a leaky queue in front);
#   shared:  one gst-pose-run with the N cameras.
# Each run is measured over SECONDS after WARMUP (model loading, first frames)
# from the runners' /metrics: aggregate processed fps, per-camera spread
# (max/min fps), p95 latency (capture to publish, worst camera), and from /proc
# the total RSS at the end and the CPU (cores) used over the window. The
# camera servers run on the same machine and their CPU is not counted.
set -euo pipefail

duration=60
warmup=15
counts="1 2 4 8"
size=1280x720
fps=25
servers=0  # 0: one server per camera
while getopts "d:w:n:s:f:1" opt; do
  case $opt in
    d) duration=$OPTARG ;;
    w) warmup=$OPTARG ;;
    n) counts=$OPTARG ;;
    s) size=$OPTARG ;;
    f) fps=$OPTARG ;;
    1) servers=1 ;;
    *) sed -n '2,27p' "$0"; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
runner="$build/tools/gst-pose-run"
camera="$build/examples/rtsp_camera"
video="$root/../shared/data/video/video.avi"
for f in "$runner" "$camera" "$video"; do
  [ -e "$f" ] || { echo "bench-cameras: $f not found (build first: ninja -C $build)" >&2; exit 1; }
done
export GST_PLUGIN_PATH="$build/gst${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}"
export GST_POSE_MODEL_DIR="${GST_POSE_MODEL_DIR:+$GST_POSE_MODEL_DIR:}$root/models"

exec python3 - "$runner" "$camera" "$video" "$duration" "$warmup" "$counts" "$size" "$fps" "$servers" <<'EOF'
import os, re, signal, socket, subprocess, sys, tempfile, time, urllib.request

runner, camera, video, duration, warmup, counts, size, fps, server_count = sys.argv[1:]
duration, warmup, fps = float(duration), float(warmup), int(fps)
counts = [int(n) for n in counts.split()]
width, height = size.split("x")
tck = os.sysconf("SC_CLK_TCK")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_port(port, seconds=15):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return True
        time.sleep(0.1)
    return False


def scrape(port):
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/metrics", timeout=60) as r:
        text = r.read().decode()
    out = {}
    for m in re.finditer(r'^([a-z_]+)\{camera="([^"]*)"(?:,quantile="([^"]*)")?\} (\S+)$', text, re.M):
        out[(m.group(1), m.group(2), m.group(3))] = float(m.group(4))
    return out


def cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / tck


def rss_mib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return 0.0


servers = []
ports = []
for i in range(int(server_count) or max(counts)):
    port = free_port()
    p = subprocess.Popen([camera, "--port", str(port), "--width", width, "--height", height,
                          "--fps", str(fps), video], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    if not wait_port(port):
        sys.exit("bench-cameras: rtsp_camera did not start")
    servers.append(p)
    ports.append(port)
uris = [f"rtsp://127.0.0.1:{ports[i % len(ports)]}/camera" for i in range(max(counts))]


def start(uri_list, tmp, tag):
    port = free_port()
    log = open(os.path.join(tmp, f"{tag}.log"), "w")
    p = subprocess.Popen([runner, "--metrics-port", str(port), "--table-interval", "0"] + uri_list,
                         stdout=subprocess.DEVNULL, stderr=log)
    return p, port


def measure(n, mode):
    with tempfile.TemporaryDirectory() as tmp:
        if mode == "process":
            procs = [start([uris[i]], tmp, f"cam{i}") for i in range(n)]
        else:
            procs = [start(uris[:n], tmp, "shared")]
        for _, port in procs:
            if not wait_port(port, 60):
                sys.exit(f"bench-cameras: a runner did not serve /metrics ({mode}, N={n})")
        time.sleep(warmup)
        t0 = time.monotonic()
        first = {}
        for _, port in procs:
            first.update({(port,) + k: v for k, v in scrape(port).items()})
        cpu0 = sum(cpu_s(p.pid) for p, _ in procs)
        time.sleep(duration)
        last = {}
        for _, port in procs:
            last.update({(port,) + k: v for k, v in scrape(port).items()})
        cpu1 = sum(cpu_s(p.pid) for p, _ in procs)
        window = time.monotonic() - t0
        rss = sum(rss_mib(p.pid) for p, _ in procs)
        for p, _ in procs:
            p.send_signal(signal.SIGTERM)
        for p, _ in procs:
            try:
                p.wait(timeout=60)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
    rates, p95s, dropped = [], [], 0.0
    for key, v in last.items():
        if key[1] == "gst_pose_frames_processed_total":
            rates.append((v - first.get(key, 0.0)) / window)
        if key[1] == "gst_pose_frames_dropped_total":
            dropped += v - first.get(key, 0.0)
        if key[1] == "gst_pose_latency_seconds" and key[3] == "0.95":
            p95s.append(v)
    spread = max(rates) / min(rates) if rates and min(rates) > 0 else float("inf")
    return {"fps": sum(rates), "spread": spread, "p95": max(p95s) if p95s else float("nan"),
            "rss": rss, "cpu": (cpu1 - cpu0) / window, "dropped": dropped / window, "per": rates}


print(f"bench-cameras: {len(counts)} camera counts x 2 layouts, {warmup:.0f} s warm-up + {duration:.0f} s each, "
      f"cameras {width}x{height} at {fps} fps on loopback; {os.cpu_count()} cores")
print(f"{'N':>2} {'layout':<8} {'fps (sum)':>9} {'spread':>7} {'p95 s':>6} {'RSS MiB':>8} {'CPU cores':>9} {'dropped/s':>9}  per camera fps")
try:
    for n in counts:
        for mode in ("process", "shared"):
            r = measure(n, mode)
            per = " ".join(f"{x:.1f}" for x in r["per"])
            print(f"{n:>2} {mode:<8} {r['fps']:>9.1f} {r['spread']:>7.2f} {r['p95']:>6.2f} {r['rss']:>8.0f} "
                  f"{r['cpu']:>9.2f} {r['dropped']:>9.1f}  {per}", flush=True)
finally:
    for p in servers:
        p.terminate()
        p.wait(timeout=10)
EOF
