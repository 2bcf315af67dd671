#!/usr/bin/env python3
"""The shape of the code, for comparing two trees (docs/ARCHITECTURE.md, "Shape").

  scripts/code-report.py [REPO]

Prints, in Markdown: lines per folder (C/C++ sources and headers), the 15
longest functions (universal-ctags' end lines), the files over 800 lines, and
the include graph of lib/pose (scripts/check-layering.py --report --units).
`duplicates` pairs come from the tool of that name where it is installed.
"""
import collections
import os
import shutil
import subprocess
import sys

EXTS = ('.h', '.hpp', '.cpp', '.c')
FOLDERS = ('lib', 'gst', 'tools', 'tests', 'examples')


def sources(repo):
    out = subprocess.check_output(['git', '-C', repo, 'ls-files'] + list(FOLDERS), text=True)
    return [p for p in out.split('\n') if p.endswith(EXTS)]


def folder_of(path):
    parts = path.split('/')
    if parts[0] == 'lib' and len(parts) > 2 and parts[1] == 'pose':
        return 'lib/pose/' + parts[2] if len(parts) > 3 else 'lib/pose (top)'
    if parts[0] in ('lib', 'tests') and len(parts) > 2:
        return '/'.join(parts[:2])
    return parts[0]


def functions(repo, files):
    out = subprocess.run(['ctags', '--c++-kinds=f', '--c-kinds=f', '--fields=+neS', '-o', '-']
                         + files, cwd=repo, capture_output=True, text=True).stdout
    seen = {}
    for line in out.split('\n'):
        cols = line.split('\t')
        if len(cols) < 4:
            continue
        fields = dict(c.split(':', 1) for c in cols[3:] if ':' in c)
        if 'line' not in fields or 'end' not in fields or fields.get('kind', cols[3]) not in ('f', 'function'):
            continue
        scope = next((v for k, v in fields.items() if k in ('class', 'struct', 'namespace', 'function')), '')
        name = (scope.split('::')[-1] + '::' if scope and 'class' in fields or 'struct' in fields else '') + cols[0]
        start, end = int(fields['line']), int(fields['end'])
        key = (cols[1], start)
        seen[key] = (end - start + 1, cols[1], start, name)
    return sorted(seen.values(), reverse=True)


def main(argv):
    repo = argv[0] if argv else os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
    files = sources(repo)
    lines = {f: sum(1 for _ in open(os.path.join(repo, f), encoding='utf-8', errors='replace')) for f in files}
    per = collections.Counter()
    count = collections.Counter()
    for f, n in lines.items():
        per[folder_of(f)] += n
        count[folder_of(f)] += 1
    print('| folder | files | lines |\n|---|---:|---:|')
    for k in sorted(per):
        print(f'| {k} | {count[k]} | {per[k]} |')
    print(f'| all | {len(files)} | {sum(per.values())} |\n')
    prod = [f for f in files if f.startswith(('lib/', 'gst/', 'tools/'))]
    print('The 15 longest functions in lib/, gst/ and tools/:\n')
    print('| lines | function | file:line |\n|---:|---|---|')
    for n, f, start, name in functions(repo, prod)[:15]:
        print(f'| {n} | `{name}` | {f}:{start} |')
    over = sorted(((n, f) for f, n in lines.items() if n > 800 and not f.startswith('tests/')), reverse=True)
    print(f'\nFiles over 800 lines in lib/, gst/ and tools/: {len(over)}\n')
    for n, f in over:
        print(f'- {f}: {n}')
    print('\nInclude graph of lib/pose (each unit of the top folder its own room):\n')
    layering = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'check-layering.py')
    r = subprocess.run([sys.executable, layering, '--report', '--units', repo], capture_output=True, text=True)
    print('```\n' + r.stdout.rstrip() + '\n```')
    if shutil.which('duplicates'):
        d = subprocess.run(['duplicates', '--most', '10', '--seconds', '120'], cwd=repo,
                           capture_output=True, text=True).stdout
        print('\n`duplicates`: ' + d.split('\n', 1)[0])
        print('\n```\n' + d.split('\n', 1)[1].rstrip() + '\n```')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
