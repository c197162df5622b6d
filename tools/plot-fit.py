#!/usr/bin/env python3
"""Plots the massless models of `fetire fit --out DIR` against the rig's points, the
specification's Figures 33.126 (tabular model) and 33.127-33.128 (TMEasy with nMz = 1, 2),
into PNGs beside fit.json:
    Fx_sx_fit.png     Fx (s_x)
    Fy_alpha_fit.png  Fy (alpha)
    Mz_alpha_fit.png  Mz (alpha)
Each has one colour per load: the rig's points as markers, the tabular model as a solid line,
TMEasy as a dashed line. TMEasy is drawn with the load's free-rolling value added, as the fit
compared it with the rig (docs/theory/massless.md (F5)): the model itself is odd in the slip
and has no rolling resistance, ply steer or free-rolling moment. It reads DIR/fit_curves.csv
(the points and both models, written by `fetire fit`; docs/file-formats.md, "Fit output") and
DIR/fit.json for the titles. `fetire fit` runs it itself (unless --no-plots):
    python3 tools/plot-fit.py DIR/fit.json
Exit status: 0 written, 1 bad arguments or files, 2 matplotlib missing.
"""
import csv
import json
import os
import sys

from plot_common import import_pyplot

# (file, curve, x label, y label, title)
PLOTS = [
    ("Fx_sx_fit.png", "Fx", "longitudinal slip $s_x$ [%]", "$F_x$ [N]", "longitudinal force"),
    ("Fy_alpha_fit.png", "Fy", r"slip angle $\alpha$ [deg]", "$F_y$ [N]", "lateral force"),
    ("Mz_alpha_fit.png", "Mz", r"slip angle $\alpha$ [deg]", "$M_z$ [N m]", "aligning moment"),
]
KINDS = ("rig", "tabular", "tmeasy", "tmeasy_plus_free_rolling")


def fail(path, what):
    sys.exit(f"plot-fit.py: {path}: {what}")


def read_report(path):
    try:
        with open(path) as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        fail(path, e)
    if not isinstance(report, dict):
        fail(path, "expected a JSON object")
    for key in ("tire", "rated_load_N", "nMz"):
        if key not in report:
            fail(path, f"key '{key}' missing")
    return report


def read_curves(path):
    """{curve: {load: {kind: ([level], [value])}}} in the file's order, checked."""
    curves = {}
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            if reader.fieldnames != ["load_N", "curve", "level", "kind", "value"]:
                fail(path, f"expected the header load_N,curve,level,kind,value, found {reader.fieldnames}")
            for line, row in enumerate(reader, start=2):
                if row["curve"] not in ("Fx", "Fy", "Mz") or row["kind"] not in KINDS:
                    fail(path, f"line {line}: unknown curve '{row['curve']}' or kind '{row['kind']}'")
                try:
                    load, level, value = float(row["load_N"]), float(row["level"]), float(row["value"])
                except (TypeError, ValueError):
                    fail(path, f"line {line}: expected numbers in load_N, level, value")
                levels, values = curves.setdefault(row["curve"], {}).setdefault(load, {}).setdefault(
                    row["kind"], ([], []))
                levels.append(level)
                values.append(value)
    except OSError as e:
        fail(path, e)
    return curves


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    report_path = argv[1]
    plt = import_pyplot(argv)
    if plt is None:
        return 2
    report = read_report(report_path)
    directory = os.path.dirname(os.path.abspath(report_path))
    curves = read_curves(os.path.join(directory, "fit_curves.csv"))
    nMz = report["nMz"]
    converged = "" if report.get("converged", True) else ", fit NOT converged"
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    for name, curve, x_label, y_label, title in PLOTS:
        fig, axes = plt.subplots(figsize=(7, 5))
        for i, (load, kinds) in enumerate(sorted(curves.get(curve, {}).items())):
            colour = colours[i % len(colours)]
            kN = f"{load / 1e3:g} kN"
            if "tabular" in kinds:
                axes.plot(*kinds["tabular"], "-", color=colour, linewidth=1.2, label=f"{kN} tabular")
            if "tmeasy_plus_free_rolling" in kinds:
                axes.plot(*kinds["tmeasy_plus_free_rolling"], "--", color=colour, linewidth=1.2,
                          label=f"{kN} TMEasy")
            if "rig" in kinds:
                axes.plot(*kinds["rig"], "o", color=colour, markersize=5, markerfacecolor="none",
                          label=f"{kN} rig")
        axes.axhline(0.0, color="0.5", linewidth=0.6)
        axes.set_xlabel(x_label)
        axes.set_ylabel(y_label)
        axes.grid(True, linewidth=0.3)
        axes.legend(fontsize="small", ncol=3)
        axes.set_title(f"{report['tire']}: {title}\ntabular model and TMEasy (nMz = {nMz}, "
                       f"F_N = {report['rated_load_N']:g} N{converged}) against the rig", fontsize="medium")
        fig.tight_layout()
        fig.savefig(os.path.join(directory, name), dpi=120)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
