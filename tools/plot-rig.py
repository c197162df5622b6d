#!/usr/bin/env python3
"""Plots the result of the rig's test series (rig.json, written by `fetire rig --out DIR`;
docs/file-formats.md, "Rig result") into PNGs beside it:
    static.png        deflection and contact patch length against the load (two panels, as
                      the manual's Figure 33.117)
    Fx_sx.png         Fx (s_x), one line per load
    Fy_alpha.png      Fy (alpha)
    Mz_alpha.png      Mz (alpha)
    wear_x_sx.png     wear index w_x (s_x)
    wear_y_alpha.png  wear index w_y (alpha)
`fetire rig` runs it itself (unless --no-plots):
    python3 tools/plot-rig.py DIR/rig.json
Exit status: 0 written, 1 bad arguments or JSON, 2 matplotlib missing.
"""
import json
import os
import sys

from plot_common import import_pyplot

STATIC_KEYS = ["deflection_mm", "contact_patch_length_mm"]
# (file, curve, abscissa key, ordinate key, x label, y label, title)
CURVE_PLOTS = [
    ("Fx_sx.png", "longitudinal", "sx_percent", "Fx_N", "longitudinal slip $s_x$ [%]", "$F_x$ [N]",
     "longitudinal force"),
    ("Fy_alpha.png", "lateral", "alpha_deg", "Fy_N", r"slip angle $\alpha$ [deg]", "$F_y$ [N]", "lateral force"),
    ("Mz_alpha.png", "lateral", "alpha_deg", "Mz_Nm", r"slip angle $\alpha$ [deg]", "$M_z$ [N m]",
     "aligning moment"),
    ("wear_x_sx.png", "longitudinal", "sx_percent", "wear_index_x", "longitudinal slip $s_x$ [%]", "$w_x$",
     "wear index (longitudinal)"),
    ("wear_y_alpha.png", "lateral", "alpha_deg", "wear_index_y", r"slip angle $\alpha$ [deg]", "$w_y$",
     "wear index (lateral)"),
]


def fail(path, what):
    sys.exit(f"plot-rig.py: {path}: {what}")


def numbers(path, value, key, count=None):
    if not isinstance(value, list) or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in value):
        fail(path, f"key '{key}': expected an array of numbers")
    if count is not None and len(value) != count:
        fail(path, f"key '{key}': expected {count} numbers, found {len(value)}")
    return [float(x) for x in value]


def read_result(path):
    """The loads, the static columns and the curves, checked."""
    try:
        with open(path) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        fail(path, e)
    if not isinstance(doc, dict):
        fail(path, "expected a JSON object")
    for key in ("loads_N", "static", "curves"):
        if key not in doc:
            fail(path, f"key '{key}' missing")
    loads = numbers(path, doc["loads_N"], "loads_N")
    static = doc["static"]
    if not isinstance(static, dict):
        fail(path, "key 'static': expected an object")
    columns = {}
    for key in STATIC_KEYS:
        if key not in static:
            fail(path, f"key 'static.{key}' missing")
        columns[key] = numbers(path, static[key], "static." + key, len(loads))
    curves = doc["curves"]
    if not isinstance(curves, list) or len(curves) != len(loads):
        fail(path, f"key 'curves': expected an array of {len(loads)} objects")
    for i, c in enumerate(curves):
        for name, x_key, ys in (("longitudinal", "sx_percent", ("Fx_N", "wear_index_x")),
                                ("lateral", "alpha_deg", ("Fy_N", "Mz_Nm", "wear_index_y"))):
            where = f"curves[{i}].{name}"
            if not isinstance(c, dict) or not isinstance(c.get(name), dict):
                fail(path, f"key '{where}': expected an object")
            x = numbers(path, c[name].get(x_key), f"{where}.{x_key}")
            for y in ys:
                numbers(path, c[name].get(y), f"{where}.{y}", len(x))
    return doc, loads, columns


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    path = argv[1]
    plt = import_pyplot(argv)
    if plt is None:
        return 2
    doc, loads, columns = read_result(path)
    directory = os.path.dirname(os.path.abspath(path))
    tire = doc.get("tire", "")
    partial = "" if doc.get("completed", True) else " (partial)"
    loads_kN = [load / 1e3 for load in loads]

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    top.plot(loads_kN, columns["deflection_mm"], "o-", color="tab:blue")
    top.set_ylabel("deflection [mm]")
    bottom.plot(loads_kN, columns["contact_patch_length_mm"], "o-", color="tab:red")
    bottom.set_ylabel("contact patch length [mm]")
    bottom.set_xlabel("load [kN]")
    for axes in (top, bottom):
        axes.grid(True, linewidth=0.3)
    top.set_title(f"{tire}: static tests{partial}")
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "static.png"), dpi=120)
    plt.close(fig)

    for name, curve, x_key, y_key, x_label, y_label, title in CURVE_PLOTS:
        fig, axes = plt.subplots(figsize=(7, 5))
        for load, c in zip(loads_kN, doc["curves"]):
            x, y = c[curve][x_key], c[curve][y_key]
            axes.plot(x, y, "o-", markersize=3, label=f"{load:g} kN")
        axes.axhline(0.0, color="0.5", linewidth=0.6)
        axes.set_xlabel(x_label)
        axes.set_ylabel(y_label)
        axes.grid(True, linewidth=0.3)
        if loads:
            axes.legend(title="load")
        axes.set_title(f"{tire}: {title}{partial}")
        fig.tight_layout()
        fig.savefig(os.path.join(directory, name), dpi=120)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
