#!/usr/bin/env python3
"""ctest driver for `fetire fit`, run as a user would (tests/CMakeLists.txt).

    check_fit.py run FETIRE RIGFILE DIR   `fetire fit RIGFILE --rated-load 3000 --nmz 2 --out DIR`:
        exit 0; DIR holds the tabular and the TMEasy model file, fit.json, fit_curves.csv; the
        tabular file, evaluated by `fetire massless`, returns every rig point (Fx at 3 kN, 6 %
        and Fy, Mz at 3 kN, 4 deg among them) to 1e-9 relative; the TMEasy file at every rig
        point differs from the rig minus the free-rolling value by at most sqrt(points) times the
        curve's reported rms (the largest error a curve of that rms can have), and the rms
        recomputed from these evaluations is the reported one; fit.json has the rms per load
        and curve; both files' vertical stiffness is the rated load over the rig's deflection
        at the rated load, R0 and the rolling radii the rig's; the PNGs are written where
        matplotlib imports, else a warning. Then --nmz 1 --vertical-damping 250 --no-plots into
        DIR/nmz1: exit 0, a tmeasy file with nMz 1 and Dz 250, no PNG. Last --max-iterations 3
        into DIR/unconverged: exit 2, every file written, fit.json's converged false, stderr
        saying that the fit did not converge and Ipopt's status.
    check_fit.py bad-options FETIRE RIGFILE   a rated load of 5000 N (outside 2..4 kN), --nmz 3,
        no --rated-load, a rig file with "curves": [] and a missing rig file each exit 1 with a
        message naming the rated load, --nmz, --rated-load, curves and the file.
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

from check_common import check, check_pngs, failures

PNGS = ["Fx_sx_fit.png", "Fy_alpha_fit.png", "Mz_alpha_fit.png"]
RATED_LOAD = 3000.0


def fetire_fit(fetire, *arguments):
    return subprocess.run([fetire, "fit"] + [str(a) for a in arguments], capture_output=True, text=True)


def massless(fetire, model_file, load, sx, alpha_deg):
    """Fx, Fy, Mz of `fetire massless`, or None (with a failed check) when it does not answer."""
    p = subprocess.run([fetire, "massless", model_file, "--load", repr(load), f"--sx={sx!r}",
                        f"--alpha-deg={alpha_deg!r}"], capture_output=True, text=True)
    if p.returncode != 0:
        check(False, f"fetire massless {model_file} at {load} N, s_x {sx}, alpha {alpha_deg}: exit 0 (got "
                     f"{p.returncode}: {p.stderr.strip()!r})")
        return None
    return json.loads(p.stdout)


def close(a, b, relative):
    return abs(a - b) <= relative * max(1.0, abs(b))


def rig_deflection_at(rig, load):
    """The rig's static deflection at `load`, m, linear between its loads."""
    loads, mm = rig["loads_N"], rig["static"]["deflection_mm"]
    for k in range(len(loads) - 1):
        if loads[k] <= load <= loads[k + 1]:
            t = (load - loads[k]) / (loads[k + 1] - loads[k])
            return 1e-3 * (mm[k] + t * (mm[k + 1] - mm[k]))
    raise ValueError(f"load {load} outside the rig's loads {loads}")


def rig_points(rig):
    """(load, curve, sx, alpha_deg, value) of every rig point: s_x as a fraction, alpha in deg."""
    for c in rig["curves"]:
        load = c["load_N"]
        for sx_percent, fx in zip(c["longitudinal"]["sx_percent"], c["longitudinal"]["Fx_N"]):
            yield load, "Fx", sx_percent / 100.0, 0.0, fx
        for alpha, fy, mz in zip(c["lateral"]["alpha_deg"], c["lateral"]["Fy_N"], c["lateral"]["Mz_Nm"]):
            yield load, "Fy", 0.0, alpha, fy
            yield load, "Mz", 0.0, alpha, mz


KEY = {"Fx": "Fx_N", "Fy": "Fy_N", "Mz": "Mz_Nm"}


def check_tabular(fetire, rig, tabular_file):
    c3 = next(c for c in rig["curves"] if c["load_N"] == RATED_LOAD)
    at6 = c3["longitudinal"]["sx_percent"].index(6.0)
    at4 = c3["lateral"]["alpha_deg"].index(4.0)
    r = massless(fetire, tabular_file, RATED_LOAD, 0.06, 0.0)
    if r:
        check(close(r["Fx_N"], c3["longitudinal"]["Fx_N"][at6], 1e-9),
              f"tabular at 3 kN, s_x 6 %: Fx {r['Fx_N']!r} = the rig's {c3['longitudinal']['Fx_N'][at6]!r}")
    r = massless(fetire, tabular_file, RATED_LOAD, 0.0, 4.0)
    if r:
        check(close(r["Fy_N"], c3["lateral"]["Fy_N"][at4], 1e-9) and close(r["Mz_Nm"], c3["lateral"]["Mz_Nm"][at4], 1e-9),
              f"tabular at 3 kN, alpha 4 deg: Fy {r['Fy_N']!r}, Mz {r['Mz_Nm']!r} = the rig's "
              f"{c3['lateral']['Fy_N'][at4]!r}, {c3['lateral']['Mz_Nm'][at4]!r}")
    worst = 0.0
    for load, curve, sx, alpha, value in rig_points(rig):
        r = massless(fetire, tabular_file, load, sx, alpha)
        if r:
            worst = max(worst, abs(r[KEY[curve]] - value) / max(1.0, abs(value)))
    check(worst <= 1e-9, f"tabular: every rig point returned to 1e-9 relative (worst {worst:.3g})")


def check_tmeasy(fetire, rig, report, tmeasy_file):
    """Per load and curve: each point within sqrt(n) rms of rig - free-rolling value, and the rms
    of the file's errors equal to the report's (the file holds the fitted model to the last bit)."""
    per_load = {l["load_N"]: l for l in report["loads"]}
    errors = {}
    for load, curve, sx, alpha, value in rig_points(rig):
        r = massless(fetire, tmeasy_file, load, sx, alpha)
        if r is None:
            return
        offset = per_load[load]["free_rolling_" + KEY[curve]]
        errors.setdefault((load, curve), []).append(r[KEY[curve]] - (value - offset))
    for (load, curve), e in sorted(errors.items()):
        reported = per_load[load][curve]
        rms = math.sqrt(sum(x * x for x in e) / len(e))
        bound = math.sqrt(len(e)) * reported["rms"] * (1.0 + 1e-9)
        largest = max(abs(x) for x in e)
        check(len(e) == reported["points"] and largest <= bound and math.isclose(rms, reported["rms"], rel_tol=1e-6),
              f"TMEasy {curve} at {load:g} N: {len(e)} points, largest error {largest:.4g} <= sqrt(n) rms = "
              f"{bound:.4g}, rms of the file {rms:.6g} = reported {reported['rms']:.6g}")


def check_vertical(rig, model, name, damping):
    v = model["vertical"]
    Kz = RATED_LOAD / rig_deflection_at(rig, RATED_LOAD)
    check(math.isclose(v["Kz_N_per_m"], Kz, rel_tol=1e-12),
          f"{name}: Kz {v['Kz_N_per_m']:.6g} N/m = rated load / deflection at the rated load = {Kz:.6g} N/m")
    check(v["R0_m"] == rig["static"]["R0_m"] and v["effective_radius_loads_N"] == rig["loads_N"] and
          v["effective_radius_m"] == rig["static"]["effective_radius_m"] and v["Dz_N_s_per_m"] == damping,
          f"{name}: R0, the rolling radii per load are the rig's, Dz = {damping}")


def run(fetire, rig_file, directory):
    if os.path.exists(directory):
        shutil.rmtree(directory)
    with open(rig_file) as f:
        rig = json.load(f)
    p = fetire_fit(fetire, rig_file, "--rated-load", "3000", "--nmz", "2", "--out", directory)
    print(p.stdout, end="")
    if not check(p.returncode == 0, f"fetire fit --nmz 2: exit 0 (got {p.returncode}; {p.stderr.strip()!r})"):
        return
    files = sorted(os.listdir(directory))
    tabular = [f for f in files if "tabular" in f and f.endswith(".json")]
    tmeasy = [f for f in files if "tmeasy" in f and f.endswith(".json")]
    check(len(tabular) == 1 and len(tmeasy) == 1 and "fit.json" in files and "fit_curves.csv" in files,
          f"DIR holds one tabular and one tmeasy model file, fit.json and fit_curves.csv ({files})")
    if failures:
        return
    tabular_file, tmeasy_file = os.path.join(directory, tabular[0]), os.path.join(directory, tmeasy[0])
    with open(os.path.join(directory, "fit.json")) as f:
        report = json.load(f)
    with open(tabular_file) as f:
        tabular_model = json.load(f)
    with open(tmeasy_file) as f:
        tmeasy_model = json.load(f)

    check(report["converged"] is True and report["nMz"] == 2 and report["rated_load_N"] == RATED_LOAD and
          tmeasy_model["model"] == "tmeasy" and tmeasy_model["nMz"] == 2 and tabular_model["model"] == "tabular",
          f"fit.json: converged ({report['ipopt_status']}), nMz 2, rated load 3000 N; the files hold tmeasy nMz 2 "
          "and tabular")
    loads = [l["load_N"] for l in report["loads"]]
    has_rms = all(isinstance(l[c]["rms"], float) and l[c]["rms"] >= 0.0 and l[c]["points"] > 0 and
                  "relative_rms" in l[c] for l in report["loads"] for c in ("Fx", "Fy", "Mz"))
    check(loads == rig["loads_N"] and has_rms, f"fit.json: rms, relative rms and points per load {loads} and curve")
    check(all(f"{l:g}" in p.stdout for l in loads) and p.stdout.count("Mz(alpha)") == len(loads),
          "stdout: the residual table has a row per load and curve")
    check(report["parameters"]["rated"] == tmeasy_model["rated"], "fit.json: the parameters are the TMEasy file's")

    check_tabular(fetire, rig, tabular_file)
    check_tmeasy(fetire, rig, report, tmeasy_file)
    check_vertical(rig, tabular_model, "tabular file", 0.0)
    check_vertical(rig, tmeasy_model, "TMEasy file", 0.0)

    with open(os.path.join(directory, "fit_curves.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    kinds = {(r["curve"], r["kind"]) for r in rows}
    check(all((c, k) in kinds for c in ("Fx", "Fy", "Mz") for k in ("rig", "tabular", "tmeasy",
                                                                     "tmeasy_plus_free_rolling")),
          "fit_curves.csv: rig points, tabular and TMEasy values of every curve")
    check_pngs(directory, PNGS, p)

    quiet = os.path.join(directory, "nmz1")
    p = fetire_fit(fetire, rig_file, "--rated-load", "3000", "--nmz", "1", "--vertical-damping", "250", "--no-plots",
                   "--out", quiet)
    if check(p.returncode == 0, f"fetire fit --nmz 1 --no-plots: exit 0 (got {p.returncode}; {p.stderr.strip()!r})"):
        tmeasy1 = [f for f in os.listdir(quiet) if "tmeasy" in f and f.endswith(".json")]
        if check(len(tmeasy1) == 1, f"--nmz 1: one tmeasy file ({tmeasy1})"):
            with open(os.path.join(quiet, tmeasy1[0])) as f:
                model = json.load(f)
            check(model["nMz"] == 1, "--nmz 1: the TMEasy file has nMz 1")
            check_vertical(rig, model, "--nmz 1 TMEasy file", 250.0)
        left = [png for png in PNGS if os.path.exists(os.path.join(quiet, png))]
        check(not left, f"--no-plots: no PNG (found {left})")

    unconverged = os.path.join(directory, "unconverged")
    p = fetire_fit(fetire, rig_file, "--rated-load", "3000", "--max-iterations", "3", "--no-plots", "--out", unconverged)
    written = sorted(os.listdir(unconverged)) if os.path.isdir(unconverged) else []
    check(p.returncode == 2 and "did not converge" in p.stderr and "Maximum_Iterations_Exceeded" in p.stderr,
          f"--max-iterations 3: exit 2 (got {p.returncode}) saying why ({p.stderr.strip()!r})")
    check(written == ["fit.json", "fit_curves.csv", "tabular.json", "tmeasy_nmz2.json"],
          f"--max-iterations 3: every file still written ({written})")
    if "fit.json" in written:
        with open(os.path.join(unconverged, "fit.json")) as f:
            report = json.load(f)
        check(report["converged"] is False and report["iterations"] == 3,
              f"--max-iterations 3: fit.json says converged false after 3 iterations ({report['ipopt_status']})")


def bad_options(fetire, rig_file):
    with tempfile.TemporaryDirectory(prefix="check_fit_") as scratch:
        out = os.path.join(scratch, "out")
        with open(rig_file) as f:
            rig = json.load(f)
        no_curves = os.path.join(scratch, "rig_without_curves.json")
        with open(no_curves, "w") as f:
            json.dump(dict(rig, curves=[]), f)
        missing = os.path.join(scratch, "no-such-rig.json")
        cases = [([rig_file, "--rated-load", "5000"], ["rated load", "5000", "[2000, 4000]"], "a rated load of 5000 N"),
                 ([rig_file, "--rated-load", "3000", "--nmz", "3"], ["--nmz", "3"], "--nmz 3"),
                 ([rig_file], ["--rated-load", "required"], "no --rated-load"),
                 ([no_curves, "--rated-load", "3000"], [no_curves, "curves", "without a curve"],
                  'a rig file with "curves": []'),
                 ([missing, "--rated-load", "3000"], [missing], "a missing rig file")]
        for arguments, needles, what in cases:
            p = fetire_fit(fetire, *arguments, "--out", out, "--no-plots")
            check(p.returncode == 1 and all(n in p.stderr for n in needles) and not p.stdout and not os.path.exists(out),
                  f"{what}: exit 1 (got {p.returncode}), {needles} in ({p.stderr.strip()!r}), nothing on stdout, "
                  "no output directory")


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "run":
        run(sys.argv[2], sys.argv[3], sys.argv[4])
    elif len(sys.argv) == 4 and sys.argv[1] == "bad-options":
        bad_options(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)
    if failures:
        print(f"\n{len(failures)} check(s) failed:\n  " + "\n  ".join(failures))
    sys.exit(1 if failures else 0)
