#!/usr/bin/python3
"""No cycle between the project's top-level folders: when files of A include "B/..." headers,
no file of B (or of a folder B reaches) includes "A/..." headers. Prints the graph, and each
cycle with a file on every edge of it."""
import os
import re
import sys

root = sys.argv[1]
folders = sorted(d for d in os.listdir(root)
                 if os.path.isdir(os.path.join(root, d)) and not d.startswith((".", "build")))
include = re.compile(r'\s*#\s*include\s*"([^"/]+)/')
edges = {}  # (from, to) -> first file seen
for folder in folders:
    for directory, _, files in os.walk(os.path.join(root, folder)):
        for name in files:
            if not name.endswith((".h", ".hh", ".hpp", ".cc", ".cpp")):
                continue
            path = os.path.join(directory, name)
            with open(path, errors="replace") as f:
                for line in f:
                    m = include.match(line)
                    if m and m.group(1) in folders and m.group(1) != folder:
                        edges.setdefault((folder, m.group(1)), os.path.relpath(path, root))

graph = {f: sorted(t for (s, t) in edges if s == f) for f in folders}
print("includes between folders:", {f: t for f, t in graph.items() if t})


def find_cycle(start):
    stack = [(start, [start])]
    while stack:
        node, path = stack.pop()
        for nxt in graph[node]:
            if nxt == start:
                return path + [start]
            if nxt not in path:
                stack.append((nxt, path + [nxt]))
    return None


def canonical(cycle):  # the same cycle found from each of its folders, once
    ring = cycle[:-1]
    i = ring.index(min(ring))
    return tuple(ring[i:] + ring[:i] + [ring[i]])


cycles = {canonical(c) for c in (find_cycle(f) for f in folders) if c}
for cycle in sorted(cycles):
    print("cycle: " + " -> ".join(cycle))
    for a, b in zip(cycle, cycle[1:]):
        print(f"  {edges[(a, b)]} includes {b}/")
sys.exit(1 if cycles else 0)
