#!/usr/bin/env python3
"""Compile times of fetire's build, from ninja's log, and the cost of including each header.

    tools/compile-times.py log BUILD_DIR [--top N]
        Per translation unit (object file) the seconds it took, the N longest (default 15),
        and the sum and the span of the last build recorded in BUILD_DIR/.ninja_log. Ninja
        runs nproc + 2 jobs at once, so a unit's seconds are wall seconds beside others.

    tools/compile-times.py headers [--compiler g++] [--flags "..."] [--top N] [HEADER ...]
        Compiles, one at a time, a translation unit that only includes HEADER (all of
        include/fetire when none is named) with the Release flags, and prints the user CPU
        seconds of each, the most expensive first: what a header costs every unit that
        includes it. Run it on an idle machine.
"""
import argparse
import pathlib
import resource
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
RELEASE_FLAGS = ("-O3 -DNDEBUG -march=native -mno-avx512f -std=gnu++20 -DHAVE_CSTDDEF -I{root}/include -isystem /usr/include/eigen3 "
                 "-isystem /usr/include/suitesparse -isystem /usr/include/coin")


def last_build(log):
    """The entries of the last build in a .ninja_log (v5): (start ms, end ms, output)."""
    entries = []
    for line in log.read_text().splitlines()[1:]:
        start, end, _, output, _ = line.split("\t")
        entries.append((int(start), int(end), output))
    # A new build restarts the clock: its first entry starts below the previous one's end.
    first = 0
    for i in range(1, len(entries)):
        if entries[i][0] < entries[i - 1][0] and entries[i][1] < entries[i - 1][0]:
            first = i
    latest = {}
    for start, end, output in entries[first:]:
        latest[output] = (start, end)
    return latest


def print_log(build, top):
    latest = last_build(pathlib.Path(build) / ".ninja_log")
    objects = {o: (e - s) / 1000.0 for o, (s, e) in latest.items() if o.endswith(".o")}
    span = (max(e for s, e in latest.values()) - min(s for s, e in latest.values())) / 1000.0
    print(f"{len(objects)} translation units, {sum(objects.values()):.0f} s summed, build span {span:.0f} s")
    for output, seconds in sorted(objects.items(), key=lambda x: -x[1])[:top]:
        print(f"{seconds:8.1f}  {output}")


def print_headers(compiler, flags, top, headers):
    include = ROOT / "include"
    names = headers or sorted(p.relative_to(include).as_posix() for p in (include / "fetire").rglob("*.hpp"))
    costs = []
    with tempfile.TemporaryDirectory() as work:
        source = pathlib.Path(work) / "one.cpp"
        for name in names:
            source.write_text(f'#include "{name}"\n')
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
            done = subprocess.run([compiler, *flags.split(), "-c", str(source), "-o", str(source.with_suffix(".o"))],
                                  capture_output=True, text=True)
            seconds = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime - before
            if done.returncode != 0:
                print(f"{name}: does not compile alone\n{done.stderr[:2000]}", file=sys.stderr)
                seconds = float("nan")
            costs.append((seconds, name))
            print(f"{seconds:7.2f}  {name}", file=sys.stderr, flush=True)
    print(f"{len(costs)} headers, {sum(c for c, _ in costs if c == c):.0f} s summed")
    for seconds, name in sorted(costs, key=lambda x: -x[0] if x[0] == x[0] else 0)[:top]:
        print(f"{seconds:7.2f}  {name}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    log = sub.add_parser("log")
    log.add_argument("build")
    log.add_argument("--top", type=int, default=15)
    headers = sub.add_parser("headers")
    headers.add_argument("--compiler", default="g++")
    headers.add_argument("--flags", default=RELEASE_FLAGS.format(root=ROOT))
    headers.add_argument("--top", type=int, default=30)
    headers.add_argument("header", nargs="*")
    args = parser.parse_args()
    if args.command == "log":
        print_log(args.build, args.top)
    else:
        print_headers(args.compiler, args.flags, args.top, args.header)


if __name__ == "__main__":
    main()
