#!/usr/bin/env python3
"""ctest driver for `fetire bounce`, run as a user would (tests/CMakeLists.txt).

    check_bounce.py run FETIRE TIRE OUT.json    a 0.1 m drop on a coarse mesh: exit 0;
        the JSON has every documented key (docs/file-formats.md, "Bounce result") and an
        impact at the free-fall speed sqrt(2 g 0.1) = 1.40 m/s (3 %); the CSV has the
        header and one row per accepted step plus the initial state; the PNG is written
        where matplotlib is installed, and a warning replaces it where it is not.
    check_bounce.py bad-options FETIRE TIRE      a negative height, a zero time and a
        missing tire file each exit 1 with a message naming what was wrong.
"""
import csv
import json
import math
import os
import subprocess
import sys

from check_common import check, failures, has_matplotlib

KEYS = ["beta_s", "impact_velocities_m_per_s", "apex_heights_m", "velocity_ratios", "height_ratios", "tire",
        "tire_file", "element", "n_s", "n_alpha", "coordinates", "drop_height_m", "duration_s", "completed",
        "end_time_s", "message", "steps", "failed_steps", "factorizations", "newton_iterations", "wall_time_s",
        "history_csv"]
HEADER = ["time_s", "centre_height_m", "centre_velocity_m_per_s", "normal_force_N"]


def run(fetire, tire, out):
    for stale in (out, out[:-5] + ".csv", out[:-5] + ".png"):
        if os.path.exists(stale):
            os.remove(stale)
    p = subprocess.run([fetire, "bounce", tire, "--height", "0.1", "--time", "0.35", "--n-s", "8", "--n-alpha", "16",
                        "--out", out], capture_output=True, text=True)
    print(p.stdout + p.stderr)
    check(p.returncode == 0, f"exit status 0 (got {p.returncode})")
    with open(out) as f:
        result = json.load(f)
    missing = [k for k in KEYS if k not in result]
    check(not missing, f"JSON has every documented key (missing: {missing})")
    check(result.get("completed") is True, "the integration completed")
    free_fall = math.sqrt(2 * 9.81 * 0.1)
    v = result.get("impact_velocities_m_per_s", [])
    check(any(abs(x - free_fall) < 0.03 * free_fall for x in v), f"an impact at {free_fall:.3f} m/s within 3 % ({v})")
    check(result.get("apex_heights_m", [None])[0] is not None and abs(result["apex_heights_m"][0] - 0.1) < 0.003,
          "h_1 is the drop, 0.1 m")

    csv_path = result["history_csv"]
    check(csv_path == out[:-5] + ".csv", "the CSV has the JSON's stem")
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    check(rows[0] == HEADER, f"CSV header {','.join(HEADER)}")
    check(len(rows) - 1 == result["steps"] + 1, f"one CSV row per accepted step and the start ({len(rows) - 1} rows)")
    check(all(len(r) == 4 and all(math.isfinite(float(x)) for x in r) for r in rows[1:]), "CSV rows of 4 numbers")
    check(any(float(r[3]) > 0 for r in rows[1:]), "the CSV shows a contact (normal force > 0)")

    png = out[:-5] + ".png"
    if has_matplotlib():
        with open(png, "rb") as f:
            check(f.read(8) == b"\x89PNG\r\n\x1a\n", "the PNG is written")
    else:
        check(not os.path.exists(png) and "warning: no plot" in p.stderr, "without matplotlib: a warning, no PNG")


def bad_options(fetire, tire):
    cases = [(["--height", "-1"], "bounce drop height [m] = -1: expected > 0"),
             (["--time", "0"], "bounce duration [s] = 0: expected > 0")]
    for extra, message in cases:
        p = subprocess.run([fetire, "bounce", tire, "--no-plots", "--out", os.devnull] + extra,
                           capture_output=True, text=True)
        check(p.returncode == 1 and message in p.stderr, f"{' '.join(extra)}: exit 1 and '{message}' ({p.stderr!r})")
    p = subprocess.run([fetire, "bounce", "no-such-tire.json"], capture_output=True, text=True)
    check(p.returncode == 1 and "no-such-tire.json" in p.stderr, f"missing tire file: exit 1 naming it ({p.stderr!r})")


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "run":
        run(*sys.argv[2:])
    elif len(sys.argv) == 4 and sys.argv[1] == "bad-options":
        bad_options(*sys.argv[2:])
    else:
        sys.exit(__doc__)
    sys.exit(1 if failures else 0)
