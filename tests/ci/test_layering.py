#!/usr/bin/env python3
"""lib/pose's includes run down its rooms only (scripts/check-layering.py).

The real tree must pass; a tree with an include against a room's `May use:` line,
a cycle, a GStreamer include or a room without its line must each fail, naming it.
And docs/ARCHITECTURE.md names every file of lib/, gst/ and tools/ in its tables.
"""
import fnmatch
import os
import re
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


def named_in_architecture_doc():
    """Every file name docs/ARCHITECTURE.md gives in backquotes, braces expanded."""
    text = open(os.path.join(REPO, 'docs', 'ARCHITECTURE.md'), encoding='utf-8').read()
    text = re.sub(r'^```.*?^```', '', text, flags=re.M | re.S)  # diagrams
    names = set()
    for token in re.findall(r'`([^`\n]+)`', text):
        for part in token.split(', '):
            m = re.match(r'^(.*)\{([^}]*)\}(.*)$', part)
            expanded = [m.group(1) + alt + m.group(3) for alt in m.group(2).split(',')] if m else [part]
            names.update(e.strip() for e in expanded if e.strip())
    return names


class ArchitectureDoc(unittest.TestCase):
    """docs/ARCHITECTURE.md's tables name every file of lib/, gst/ and tools/."""

    KINDS = ('.h', '.cpp', '.c', '.in', '.proto', '.fbs', '.cl', '.py', '.map', '.sh')

    def test_every_file_is_named(self):
        names = named_in_architecture_doc()
        files = subprocess.check_output(['git', '-C', REPO, 'ls-files', 'lib', 'gst', 'tools'],
                                        text=True).split()
        missing = []
        for path in files:
            if not path.endswith(self.KINDS):
                continue
            base = os.path.basename(path)
            if not any(n == base or n.endswith('/' + base) or ('*' in n and fnmatch.fnmatch(path, '*' + n))
                       for n in names):
                missing.append(path)
        self.assertEqual(missing, [], 'not in docs/ARCHITECTURE.md: ' + ', '.join(missing))


if __name__ == '__main__':
    unittest.main()
