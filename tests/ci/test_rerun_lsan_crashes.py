#!/usr/bin/env python3
"""CI reruns a sanitized test only when LeakSanitizer's tracer crashed and nothing else went
wrong (.ci/rerun-lsan-crashes.py). These cases pin that rule: a crash after a clean run is
rerun; a real leak, an ASan or UBSan report, a GstCheck failure or a failed launch line never
is, even when the tracer crashed too; the rerun is the given command with the test's name,
at most twice; and --dry-run decides without running anything.
"""
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", ".ci", "rerun-lsan-crashes.py")
spec = importlib.util.spec_from_file_location("rerun", SCRIPT)
rerun = importlib.util.module_from_spec(spec)
spec.loader.exec_module(rerun)

# The stderr tail CI printed for test_launch_lines (stop 9), all 11 lines ok before it.
TRACER = ("Tracer caught signal 11: addr=0x7ab8 pc=0x7fccca2e80f0 sp=0x7fccb6165d10\n"
          "==25228==LeakSanitizer has encountered a fatal error.\n"
          "==25228==HINT: For debugging, try setting environment variable "
          "LSAN_OPTIONS=verbosity=1:log_threads=1\n")
LAUNCH_OK = "gst_posepaf.cpp: ...\n  ok\n11 documented lines run, 0 failures\n"
CHECK_OK = "Running suite(s): posepaf\n100%: Checks: 14, Failures: 0, Errors: 0\n"


def entry(name, result, stdout="", stderr=""):
    return {"name": "gst-pose / " + name, "result": result, "returncode": -6,
            "stdout": stdout, "stderr": stderr}


class Classify(unittest.TestCase):
    def test_passed_tests_are_passed(self):
        self.assertEqual(rerun.classify(entry("t", "OK", CHECK_OK)), "passed")
        self.assertEqual(rerun.classify(entry("t", "SKIP", "SKIP: no data")), "passed")

    def test_tracer_crash_after_clean_run(self):
        self.assertEqual(rerun.classify(entry("test_launch_lines", "FAIL", LAUNCH_OK, TRACER)),
                         "tracer-crash")
        self.assertEqual(rerun.classify(entry("test_posepaf", "FAIL", CHECK_OK, TRACER)),
                         "tracer-crash")

    def test_real_findings_are_never_rerun(self):
        leak = ("==1==ERROR: LeakSanitizer: detected memory leaks\n"
                "Direct leak of 40 byte(s) in 1 object(s) allocated from:\n")
        asan = "==1==ERROR: AddressSanitizer: heap-use-after-free on address 0x6020\n"
        ubsan = "pose/parse/parse.cpp:10:5: runtime error: signed integer overflow\n"
        check_fail = ("test_posepaf.cpp:88:F:posepaf:test_x:0: Assertion 'n == 3' failed\n"
                      "92%: Checks: 14, Failures: 1, Errors: 0\n")
        check_error = "92%: Checks: 14, Failures: 0, Errors: 1\n"
        launch_fail = "gst_posemeta.cpp: ...\n  FAIL: error: no such file\n" \
                      "11 documented lines run, 1 failures\n"
        for out in (leak, asan, ubsan, check_fail, check_error, launch_fail):
            with self.subTest(out=out.splitlines()[0]):
                self.assertEqual(rerun.classify(entry("t", "FAIL", out, TRACER)), "failed")
                self.assertEqual(rerun.classify(entry("t", "FAIL", out)), "failed")

    def test_other_failures_without_tracer_message(self):
        self.assertEqual(rerun.classify(entry("t", "TIMEOUT", CHECK_OK)), "failed")
        self.assertEqual(rerun.classify(entry("t", "FAIL", CHECK_OK, "Segmentation fault\n")),
                         "failed")


class Reruns(unittest.TestCase):
    def run_on(self, entries, dry_run=True, rerun_rc=0):
        """The script on a log of `entries`; each rerun appends the test's name to a file
        and exits with rerun_rc."""
        with tempfile.TemporaryDirectory() as build:
            log = os.path.join(build, "testlog-sanitized.json")
            with open(log, "w") as f:
                for e in entries:
                    f.write(json.dumps(e) + "\n")
            reruns = os.path.join(build, "reruns")
            command = ["sh", "-c", f'echo "$0" >> {reruns}; exit {rerun_rc}']
            p = subprocess.run([sys.executable, SCRIPT] + (["--dry-run"] if dry_run else []) +
                               [log, "--"] + command, capture_output=True, text=True)
            ran = open(reruns).read().split() if os.path.exists(reruns) else []
            return p.returncode, p.stdout + p.stderr, ran

    def test_only_crashes_reruns_them(self):
        rc, out, ran = self.run_on([entry("test_posepaf", "OK", CHECK_OK),
                                    entry("test_launch_lines", "FAIL", LAUNCH_OK, TRACER)])
        self.assertEqual(rc, 0, out)
        self.assertIn("test_launch_lines: LeakSanitizer's tracer crashed", out)
        self.assertNotIn("test_posepaf", out)
        self.assertEqual(ran, [])  # --dry-run decides without running

    def test_rerun_is_the_failed_command_with_the_test_name(self):
        rc, out, ran = self.run_on([entry("test_posepaf", "OK", CHECK_OK),
                                    entry("test_launch_lines", "FAIL", LAUNCH_OK, TRACER)],
                                   dry_run=False)
        self.assertEqual(rc, 0, out)
        self.assertEqual(ran, ["test_launch_lines"])
        self.assertIn("passed on rerun 1", out)

    def test_rerun_that_fails_again_fails_ci(self):
        rc, out, ran = self.run_on([entry("test_launch_lines", "FAIL", LAUNCH_OK, TRACER)],
                                   dry_run=False, rerun_rc=1)
        self.assertEqual(rc, 1, out)
        self.assertEqual(ran, ["test_launch_lines", "test_launch_lines"])  # two reruns, no more

    def test_one_real_failure_fails_at_once(self):
        rc, out, ran = self.run_on([entry("test_posepaf", "FAIL", "Failures: 1\n", TRACER),
                                    entry("test_launch_lines", "FAIL", LAUNCH_OK, TRACER)],
                                   dry_run=False)
        self.assertEqual(rc, 1, out)
        self.assertIn("test_posepaf failed for real", out)
        self.assertEqual(ran, [])

    def test_missing_log_fails(self):
        with tempfile.TemporaryDirectory() as build:
            p = subprocess.run([sys.executable, SCRIPT, os.path.join(build, "none.json"), "--",
                                "true"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 1)
        self.assertIn("cannot read", p.stderr)


if __name__ == "__main__":
    unittest.main()
