#!/usr/bin/env python3
"""The include graph of include/fetire has no cycle: neither between files nor between folders.

Reads every `#include "fetire/..."` line of the library's headers. A folder of
include/fetire (core, tire, contact, ...) includes another when one of its headers includes
one of the other's; the umbrella headers (include/fetire/<folder>.hpp, fetire.hpp) only hand
names on and are left out of the folder graph. A cycle between folders is an arrow running
back up the layers of docs/architecture.md, and it fails the check as a cycle between files
does. Prints the layers (folders by floor, the ground first) and exits 1 on a cycle, naming it.

    tools/check-includes.py [REPOSITORY_ROOT]
"""
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"(fetire/[^"]+)"', re.MULTILINE)


def include_graph(root):
    base = root / "include"
    graph = {}
    for header in sorted((base / "fetire").rglob("*.hpp")):
        name = header.relative_to(base).as_posix()
        graph[name] = sorted(set(INCLUDE.findall(header.read_text(encoding="utf-8"))))
    return graph


def folder(name):
    parts = name.split("/")
    return parts[1] if len(parts) > 2 else None  # None: an umbrella header


def find_cycle(graph):
    """A cycle of the directed graph as a list of nodes (first == last), or None."""
    state = {}
    stack = []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for target in graph.get(node, ()):
            if state.get(target) == "open":
                return stack[stack.index(target):] + [target]
            if target not in state:
                found = visit(target)
                if found:
                    return found
        stack.pop()
        state[node] = "done"
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def floors(graph):
    """Folders by floor: a folder stands one above the highest it includes."""
    floor = {}

    def height(node):
        if node not in floor:
            floor[node] = 0  # guards against cycles, which are reported separately
            floor[node] = 1 + max((height(t) for t in graph[node]), default=0)
        return floor[node]

    for node in graph:
        height(node)
    return floor


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[1])
    graph = include_graph(root)
    failed = False
    missing = [(h, t) for h, targets in graph.items() for t in targets if t not in graph]
    for header, target in missing:
        print(f"{header} includes {target}, which is not a header of include/fetire")
        failed = True
    cycle = find_cycle(graph)
    if cycle:
        print("cycle between files: " + " -> ".join(cycle))
        failed = True
    folders = {}
    for header, targets in graph.items():
        source = folder(header)
        if source is None:
            continue
        folders.setdefault(source, set())
        for target in targets:
            other = folder(target)
            if other is not None and other != source:
                folders[source].add(other)
    for source in list(folders):
        for target in folders[source]:
            folders.setdefault(target, set())
    cycle = find_cycle({k: sorted(v) for k, v in folders.items()})
    if cycle:
        print("cycle between folders (an include running back up): " + " -> ".join(cycle))
        for a, b in zip(cycle, cycle[1:]):
            culprits = [f"{h} -> {t}" for h, ts in graph.items() if folder(h) == a for t in ts if folder(t) == b]
            print(f"  {a} -> {b}: " + ", ".join(culprits))
        failed = True
    else:
        by_floor = {}
        for name, level in floors({k: sorted(v) for k, v in folders.items()}).items():
            by_floor.setdefault(level, []).append(name)
        for level in sorted(by_floor):
            print(f"floor {level}: " + ", ".join(sorted(by_floor[level])))
    print(f"{len(graph)} headers, {sum(len(t) for t in graph.values())} includes: "
          + ("FAILED" if failed else "no cycle"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
