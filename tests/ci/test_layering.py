#!/usr/bin/env python3
"""lib/pose's includes run down its rooms only (scripts/check-layering.py).

The real tree must pass; a tree with an include against a room's `May use:` line,
a cycle, a GStreamer include or a room without its line must each fail, naming it.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, '..', '..'))
CHECK = os.path.join(REPO, 'scripts', 'check-layering.py')


def run(repo, *extra):
    return subprocess.run([sys.executable, CHECK, *extra, repo], capture_output=True, text=True)


class Layering(unittest.TestCase):
    def test_tree_passes(self):
        r = run(REPO, '--report')
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn('arrows running back up: 0', r.stdout)

    def make_tree(self, files):
        root = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, root)
        for rel, text in files.items():
            path = os.path.join(root, 'lib', 'pose', rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, 'w') as f:
                f.write(text)
        return root

    def base(self):
        return {
            'README.md': 'May use: nothing\n',
            'models.h': '#pragma once\n',
            'parse/README.md': 'May use: top\n',
            'parse/parse.h': '#include "pose/models.h"\n',
            'net/README.md': 'May use: top, parse\n',
            'net/runner.h': '#include "pose/parse/parse.h"\n',
        }

    def test_small_tree_passes(self):
        self.assertEqual(run(self.make_tree(self.base())).returncode, 0)

    def test_include_up_fails(self):
        files = self.base()
        files['parse/peaks.cpp'] = '#include "pose/net/runner.h"\n'
        r = run(self.make_tree(files))
        self.assertEqual(r.returncode, 1)
        self.assertIn('lib/pose/parse/peaks.cpp includes "pose/net/runner.h"', r.stderr)
        self.assertIn('room parse may use top, not net', r.stderr)

    def test_cycle_fails_even_when_allowed(self):
        files = self.base()
        files['parse/README.md'] = 'May use: top, net\n'
        files['parse/peaks.cpp'] = '#include "pose/net/runner.h"\n'
        r = run(self.make_tree(files))
        self.assertEqual(r.returncode, 1)
        self.assertIn('include each other', r.stderr)

    def test_gstreamer_include_fails(self):
        files = self.base()
        files['parse/peaks.cpp'] = '#include <gst/gst.h>\n'
        r = run(self.make_tree(files))
        self.assertEqual(r.returncode, 1)
        self.assertIn('no GStreamer types', r.stderr)

    def test_room_without_rule_fails(self):
        files = self.base()
        files['track/tracker.h'] = '#include "pose/models.h"\n'
        r = run(self.make_tree(files))
        self.assertEqual(r.returncode, 1)
        self.assertIn('lib/pose/track/README.md: no "May use:" line', r.stderr)


if __name__ == '__main__':
    unittest.main()
