#!/usr/bin/env python3
"""Rerun (twice at most) the sanitized tests that failed only because LeakSanitizer crashed.

LeakSanitizer checks for leaks at process exit by stopping every thread with a
"tracer" and scanning their stacks and thread-local storage. That tracer
sometimes dies with SIGSEGV ("Tracer caught signal 11 ... LeakSanitizer has
encountered a fatal error") when a thread is half-way through starting or
exiting as it is stopped: a known, intermittent fault of the sanitizer runtime
(google/sanitizers#1353, #1170), not a finding about the program. Our test
processes hold many threads at exit (GStreamer's task pool, OpenCV's and
PoCL's workers), and CI saw it once, after every check of test_launch_lines
had passed.

A failure counts as such a crash only when its output has the tracer's own
message and none of the signs of a real finding: a leak report, an
AddressSanitizer or UndefinedBehaviorSanitizer report, a GstCheck failure or
error, or a FAIL line of our own tests. Anything else fails CI at once. Each
crashed test is run again, alone, up to twice; it must then pass for real.

Usage: rerun-lsan-crashes.py [--dry-run] LOG -- MESON_TEST_COMMAND...
LOG is meson's JSON test log of the failed run (BUILD/meson-logs/testlog-SETUP.json);
each rerun is MESON_TEST_COMMAND with the test's name appended, the very command that
failed, so both runs use the same setup and options.
Exit status: 0 when every failure was a tracer crash and passed on a rerun,
1 otherwise.
"""
import json
import re
import subprocess
import sys

TRACER_CRASH = re.compile(r"Tracer caught signal \d+.*?LeakSanitizer has encountered a fatal error",
                          re.S)
REAL_FINDING = re.compile(
    r"ERROR: LeakSanitizer: detected memory leaks"
    r"|ERROR: AddressSanitizer"
    r"|runtime error:"
    r"|Failures: [1-9]|Errors: [1-9]"
    r"|^\s*FAIL\b"
    r"|[1-9]\d* failures\b",
    re.M)
PASSED = {"OK", "SKIP", "EXPECTEDFAIL"}
ATTEMPTS = 2


def classify(result):
    """'passed', 'tracer-crash' or 'failed' for one entry of meson's JSON test log."""
    if result.get("result") in PASSED:
        return "passed"
    output = (result.get("stdout") or "") + "\n" + (result.get("stderr") or "")
    if TRACER_CRASH.search(output) and not REAL_FINDING.search(output):
        return "tracer-crash"
    return "failed"


def read_log(path):
    with open(path, encoding="utf-8") as log:
        return [json.loads(line) for line in log if line.strip()]


def short_name(meson_name):
    # "gst-pose / test_launch_lines" -> "test_launch_lines"
    return meson_name.split(" / ")[-1]


def main(argv):
    args = argv[1:]
    dry_run = "--dry-run" in args
    if dry_run:
        args.remove("--dry-run")
    if len(args) < 3 or args[1] != "--":
        print(__doc__, file=sys.stderr)
        return 2
    log_path, command = args[0], args[2:]
    try:
        results = read_log(log_path)
    except (OSError, ValueError) as e:
        print(f"rerun-lsan-crashes: cannot read {log_path}: {e}", file=sys.stderr)
        return 1

    verdicts = {r["name"]: classify(r) for r in results}
    real = [n for n, v in verdicts.items() if v == "failed"]
    crashed = [n for n, v in verdicts.items() if v == "tracer-crash"]
    for name in real:
        print(f"rerun-lsan-crashes: {name} failed for real; not rerun")
    if real:
        return 1
    if not crashed:
        print("rerun-lsan-crashes: no failed test in the log", file=sys.stderr)
        return 1

    for name in crashed:
        print(f"rerun-lsan-crashes: {name}: LeakSanitizer's tracer crashed at exit "
              f"(no finding in its output); running it again", flush=True)
        if dry_run:
            continue
        for attempt in range(1, ATTEMPTS + 1):
            if subprocess.call(command + [short_name(name)]) == 0:
                print(f"rerun-lsan-crashes: {name} passed on rerun {attempt}")
                break
            again = [r for r in read_log(log_path) if r["name"] == name]
            if not again or classify(again[-1]) != "tracer-crash":
                print(f"rerun-lsan-crashes: {name} failed on rerun {attempt}")
                return 1
        else:
            print(f"rerun-lsan-crashes: {name}: tracer crashed on {ATTEMPTS} reruns too")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
