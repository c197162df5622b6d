#!/usr/bin/env python3
"""Compares two rig result files (rig.json of `fetire rig`) number by number.

    tools/compare-rig-results.py BEFORE.json AFTER.json [--rtol R] [--skip KEY ...] [--top N]

Walks both JSON trees together; every number of BEFORE must be in AFTER at the same place,
and equal (the default, --rtol 0: bit for bit as JSON writes them) or within the relative
tolerance R of max(|before|, |after|). Keys under which the numbers are wall times or counts
that depend on the machine (by default rig.json's "wall_time_s", and any "*_seconds") are
skipped; the tire file's path is compared as a string like the rest; --skip adds keys. Strings and booleans must be equal, arrays
of the same length. Prints how many numbers were compared and the N largest differences, and
exits 1 when a number differs beyond the tolerance or the trees differ in shape.
Used to check that a change of the code leaves the README demo's results where they were.
"""
import argparse
import json
import math
import sys

TIMING_KEYS = {"seconds", "wall_seconds", "elapsed", "wall_time", "wall_time_s"}


def is_timing(key, extra):
    return key in TIMING_KEYS or key in extra or key.endswith("_seconds")


def walk(before, after, path, extra, out):
    if isinstance(before, dict):
        if not isinstance(after, dict):
            out["shape"].append(f"{path}: an object before, {type(after).__name__} after")
            return
        for key, value in before.items():
            if is_timing(key, extra):
                continue
            if key not in after:
                out["shape"].append(f"{path}/{key}: missing after")
                continue
            walk(value, after[key], f"{path}/{key}", extra, out)
        for key in after:
            if key not in before and not is_timing(key, extra):
                out["added"].append(f"{path}/{key}")
    elif isinstance(before, list):
        if not isinstance(after, list) or len(after) != len(before):
            n = len(after) if isinstance(after, list) else type(after).__name__
            out["shape"].append(f"{path}: {len(before)} entries before, {n} after")
            return
        for i, (b, a) in enumerate(zip(before, after)):
            walk(b, a, f"{path}[{i}]", extra, out)
    elif isinstance(before, bool) or isinstance(before, str) or before is None:
        if before != after:
            out["shape"].append(f"{path}: {before!r} before, {after!r} after")
    elif isinstance(before, (int, float)):
        if isinstance(after, bool) or not isinstance(after, (int, float)):
            out["shape"].append(f"{path}: a number before, {after!r} after")
            return
        out["count"] += 1
        if before == after or (math.isnan(before) and math.isnan(after)):
            return
        scale = max(abs(before), abs(after))
        relative = abs(after - before) / scale if scale > 0 else math.inf
        out["differences"].append((relative, path, before, after))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--rtol", type=float, default=0.0, help="relative tolerance (default 0: equal)")
    parser.add_argument("--skip", nargs="*", default=[], help="further keys to leave out")
    parser.add_argument("--top", type=int, default=10, help="how many of the largest differences to print")
    args = parser.parse_args()
    with open(args.before, encoding="utf-8") as f:
        before = json.load(f)
    with open(args.after, encoding="utf-8") as f:
        after = json.load(f)
    out = {"count": 0, "differences": [], "shape": [], "added": []}
    walk(before, after, "", set(args.skip), out)
    for line in out["shape"]:
        print("shape:", line)
    for line in out["added"]:
        print("only after (not compared):", line)
    differences = sorted(out["differences"], reverse=True)
    beyond = [d for d in differences if d[0] > args.rtol]
    print(f"{out['count']} numbers compared, {len(differences)} differ, "
          f"{len(beyond)} beyond the relative tolerance {args.rtol:g}")
    for relative, path, b, a in differences[:args.top]:
        print(f"  {relative:.3e}  {path}: {b!r} -> {a!r}")
    return 1 if beyond or out["shape"] else 0


if __name__ == "__main__":
    sys.exit(main())
