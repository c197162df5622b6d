#!/usr/bin/env python3
"""Plots the history of a bounce test (the CSV that `fetire bounce` writes beside its
JSON; docs/file-formats.md, "Bounce result"): the wheel centre's height above the touching
position and its vertical velocity against time, in two stacked panels sharing the time
axis, as in the manual's Figure 33.76. Shaded spans are where the tire touches the road.
`fetire bounce` runs it itself (unless --no-plots):
    python3 tools/plot-bounce.py bounce.csv bounce.png [title]
Exit status: 0 written, 1 bad arguments or CSV, 2 matplotlib missing.
"""
import csv
import sys

from plot_common import import_pyplot

COLUMNS = ["time_s", "centre_height_m", "centre_velocity_m_per_s", "normal_force_N"]


def read_history(path):
    try:
        with open(path, newline="") as f:
            rows = csv.reader(f)
            header = next(rows, None)
            if header != COLUMNS:
                sys.exit(f"plot-bounce.py: {path}: header {header}, expected {','.join(COLUMNS)}")
            columns = list(zip(*[[float(x) for x in row] for row in rows]))
    except (OSError, ValueError) as e:
        sys.exit(f"plot-bounce.py: {path}: {e}")
    if not columns:
        sys.exit(f"plot-bounce.py: {path}: no data rows")
    return dict(zip(COLUMNS, columns))


def contact_spans(time, force):
    """(start, end) times of each contact: where the normal force is positive."""
    spans, start = [], None
    for t, f in zip(time, force):
        if f > 0 and start is None:
            start = t
        elif f <= 0 and start is not None:
            spans.append((start, t))
            start = None
    if start is not None:
        spans.append((start, time[-1]))
    return spans


def main(argv):
    if len(argv) not in (3, 4):
        sys.exit(__doc__)
    csv_path, png_path = argv[1], argv[2]
    plt = import_pyplot(argv)
    if plt is None:
        return 2
    h = read_history(csv_path)
    t = h["time_s"]
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    top.plot(t, h["centre_height_m"], color="tab:blue")
    top.set_ylabel("centre height [m]")
    bottom.plot(t, h["centre_velocity_m_per_s"], color="tab:red")
    bottom.set_ylabel("centre velocity [m/s]")
    bottom.set_xlabel("time [s]")
    for axes in (top, bottom):
        axes.axhline(0.0, color="0.5", linewidth=0.6)
        for start, end in contact_spans(t, h["normal_force_N"]):
            axes.axvspan(start, end, color="0.85", linewidth=0)
        axes.grid(True, linewidth=0.3)
    top.set_title(argv[3] if len(argv) == 4 else "bounce test")
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
