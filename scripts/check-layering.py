#!/usr/bin/env python3
"""Checks that lib/pose's includes run down its rooms only.

lib/pose is in rooms, one folder a layer. Each room's README.md has a line
    May use: ROOM, ROOM
naming the rooms its files may include ("top" is lib/pose's own folder: the
skeleton tables and geometry; lib/pose/README.md gives its line too). A file
may always include its own room. lib/pose may not include GStreamer.

  scripts/check-layering.py [REPO]            check; exit 1 naming each bad include
  scripts/check-layering.py --report [REPO]   also print rooms, floors and arrows

--report --units treats each unit of lib/pose's top folder as a room of its own
(the view before lib/pose had rooms), for comparing a tree from before.
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+[<"]([^>"]+)[>"]', re.M)
SOURCE_EXTS = ('.h', '.hpp', '.cpp', '.c', '.cl')


def room_of(rel, units):
    """The room of a path under lib/pose ('net/x.h' -> 'net', 'models.h' -> 'top')."""
    parts = rel.split('/')
    if len(parts) > 1:
        return parts[0]
    if units:
        return 'top:' + os.path.splitext(parts[0])[0]
    return 'top'


def read_rules(pose_dir):
    rules = {}
    for room in ['top'] + sorted(os.listdir(pose_dir)):
        readme = os.path.join(pose_dir, 'README.md') if room == 'top' else \
            os.path.join(pose_dir, room, 'README.md')
        if room != 'top' and not os.path.isdir(os.path.join(pose_dir, room)):
            continue
        if not os.path.isfile(readme):
            rules[room] = None
            continue
        m = re.search(r'^May use:\s*(.*)$', open(readme, encoding='utf-8').read(), re.M)
        if not m:
            rules[room] = None
            continue
        names = [n.strip() for n in m.group(1).split(',')]
        rules[room] = {n for n in names if n and n.lower() != 'nothing'}
    return rules


def include_edges(pose_dir, units):
    """(from_room, to_room, file, included) for every include of lib/pose by lib/pose."""
    edges = []
    gst = []
    for dirpath, _, files in os.walk(pose_dir):
        for name in sorted(files):
            if not name.endswith(SOURCE_EXTS):
                continue
            path = os.path.join(dirpath, name)
            rel = os.path.relpath(path, pose_dir)
            src_room = room_of(rel, units)
            text = open(path, encoding='utf-8', errors='replace').read()
            for inc in INCLUDE.findall(text):
                if inc.startswith('gst/'):
                    gst.append((rel, inc))
                if not inc.startswith('pose/'):
                    continue
                target = inc[len('pose/'):]
                if not os.path.exists(os.path.join(pose_dir, target)):
                    continue  # generated headers (model_catalogue.h)
                dst_room = room_of(target, units)
                if dst_room != src_room:
                    edges.append((src_room, dst_room, rel, inc))
    return edges, gst


def floors_and_back_arrows(rooms, arrows):
    """Floors by longest path down; back arrows are the DFS back edges (a cycle each)."""
    graph = {r: sorted({b for a, b in arrows if a == r}) for r in rooms}
    state, back = {}, set()

    def dfs(node):
        state[node] = 1
        for nxt in graph[node]:
            if state.get(nxt) == 1:
                back.add((node, nxt))
            elif nxt not in state:
                dfs(nxt)
        state[node] = 2

    for r in sorted(rooms):
        if r not in state:
            dfs(r)
    floor = {}

    def depth(node):
        if node not in floor:
            floor[node] = 0
            floor[node] = 1 + max([depth(n) for n in graph[node] if (node, n) not in back] or [-1])
        return floor[node]

    for r in rooms:
        depth(r)
    return floor, sorted(back)


def main(argv):
    report = '--report' in argv
    units = '--units' in argv
    args = [a for a in argv if not a.startswith('--')]
    repo = args[0] if args else os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
    pose_dir = os.path.join(repo, 'lib', 'pose')
    edges, gst = include_edges(pose_dir, units)
    problems = [f'lib/pose/{rel} includes <{inc}>: lib/pose has no GStreamer types' for rel, inc in gst]
    if not units:
        rules = read_rules(pose_dir)
        for room, allowed in sorted(rules.items()):
            if allowed is None:
                problems.append(f'lib/pose/{"" if room == "top" else room + "/"}README.md: '
                                'no "May use:" line (which rooms this room may include)')
        for src, dst, rel, inc in edges:
            allowed = rules.get(src)
            if allowed is not None and dst not in allowed:
                problems.append(f'lib/pose/{rel} includes "{inc}": room {src} may use '
                                f'{", ".join(sorted(allowed)) or "nothing"}, not {dst} '
                                f'(lib/pose/{"" if src == "top" else src + "/"}README.md)')
    rooms = set()
    for dirpath, _, files in os.walk(pose_dir):
        for name in files:
            if name.endswith(SOURCE_EXTS):
                rooms.add(room_of(os.path.relpath(os.path.join(dirpath, name), pose_dir), units))
    arrows = sorted({(a, b) for a, b, _, _ in edges})
    floor, back = floors_and_back_arrows(rooms, arrows)
    if report:
        print(f'rooms: {len(rooms)}, floors: {max(floor.values()) + 1}, '
              f'arrows: {len(arrows)}, arrows running back up: {len(back)}')
        for f in range(max(floor.values()) + 1):
            print(f'  floor {f}: {", ".join(sorted(r for r in rooms if floor[r] == f))}')
        for a, b in back:
            print(f'  back arrow: {a} -> {b}')
    if back and not units:
        for a, b in back:
            problems.append(f'rooms {a} and {b} include each other (a cycle)')
    for p in problems:
        print(p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
