#!/usr/bin/env python3
"""ctest driver for `fetire rig`, run as a user would (tests/CMakeLists.txt).

All three modes run the quick series (QUICK below: a coarse mesh, loads 2 and 3 kN, two
s_x levels and two slip angles, short holds; about 25 s on 2 cores) and check the files of
docs/file-formats.md, "Rig result (`fetire rig --out DIR`)".

    check_rig.py run FETIRE TIRE DIR       the quick series with --paraview 3:lateral: exit 0;
        rig.json has the keys of the issue with one value per load and is physically sane
        (deflection rising with the load, R0 - deflection < r_e0 < R0, Fx > 0 rising with
        s_x, |Fx|, |Fy| <= 1.02 f0 N, M_z,max within 10 % of k_mz f0 N); the CSV tables have
        their headers and one row per load or level; the PNG plots are written where
        matplotlib is installed, and a warning replaces them where it is not; DIR/paraview
        holds the tire's and the contact's .pvd of lateral_3kN, each listing >= 2 existing
        .vtu files with increasing times.
    check_rig.py resume FETIRE TIRE DIR    the quick series stopped by SIGINT once the first
        load is in rig.json: exit 2, completed false, one load, stderr pointing to --resume;
        the tire file's rotational accuracy weight in its settings; --resume with another
        --speed, --rotational-weight or with a hub coupling is refused (exit 1, naming
        --speed, --rotational-weight, --hub-coupling); --resume goes on:
        exit 0, two loads, completed; every number of its rig.json (but wall_time_s) equals
        that of a fresh uninterrupted run into DIR-fresh to a relative 1e-9.
    check_rig.py bad-options FETIRE TIRE   descending loads, a 100 % slip, a --paraview load
        that is not a load, an unknown --paraview test, a hub stiffness of two values, a
        negative hub damping, a missing tire file and --resume into an empty directory each
        exit 1 with a message naming what was wrong.
"""
import csv
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ElementTree

from check_common import check, check_pngs, failures

QUICK = ["--n-s", "8", "--n-alpha", "24", "--loads", "2,3", "--sx-max", "4", "--sx-step", "2", "--alpha-max", "2",
         "--alpha-step", "1", "--transition-time", "0.05", "--hold-time-x", "0.1", "--hold-time-y", "0.1",
         "--averaging-time", "0.05", "--free-rolling-time", "0.1", "--settle-time", "0.05", "--turn-time", "0.1"]
LOADS_N = [2000, 3000]
SX_PERCENT = [2, 4]
ALPHA_DEG = [1, 2]
F0 = 0.8  # friction coefficient of the bundled tire (data/tires/195_70R15.json)
STATIC_KEYS = ["deflection_mm", "contact_patch_length_mm", "effective_radius_m", "rot_z_sticking_factor_m",
               "Kx_N_per_m", "Ky_N_per_m", "Kz_N_per_m", "Kaz_Nm_per_rad"]
CSV_HEADERS = {
    "static": ["load_N", "deflection_mm", "contact_patch_length_mm", "effective_radius_m", "rot_z_sticking_factor_m",
               "Kx_N_per_m", "Ky_N_per_m", "Kz_N_per_m", "Kaz_Nm_per_rad", "max_yaw_moment_Nm",
               "max_yaw_moment_estimate_Nm"],
    "longitudinal": ["sx_percent", "Fx_N", "Fy_N", "Mz_Nm", "N_N", "FrPower_W", "wear_index_x"],
    "lateral": ["alpha_deg", "Fy_N", "Mz_Nm", "Fx_N", "N_N", "FrPower_W", "wear_index_y"],
}
PNGS = ["static.png", "Fx_sx.png", "Fy_alpha.png", "Mz_alpha.png", "wear_x_sx.png", "wear_y_alpha.png"]


def fresh_directory(path):
    if os.path.exists(path):
        shutil.rmtree(path)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)


def quick_with(extra):
    """QUICK with the options of `extra` ("--flag value" pairs or lone flags) in place of its own
    (fetire rig refuses a repeated option, and would append a repeated --loads)."""
    extra = list(extra)
    given = {a for a in extra if a.startswith("--")}
    options = []
    for k in range(0, len(QUICK), 2):
        if QUICK[k] not in given:
            options += QUICK[k:k + 2]
    return options + extra


def rig(fetire, tire, out, extra=()):
    """Runs `fetire rig` on the quick series to the end; prints and returns the completed process."""
    command = [fetire, "rig", tire] + quick_with(extra) + ["--out", out]
    print("$ " + " ".join(command), flush=True)
    start = time.monotonic()
    p = subprocess.run(command, capture_output=True, text=True)
    seconds = time.monotonic() - start
    print(p.stdout + p.stderr + f"(exit {p.returncode}, {seconds:.1f} s)\n", flush=True)
    return p


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as error:
        check(False, f"{path} reads as JSON ({error})")
        return None


def is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def numbers(x, n):
    return isinstance(x, list) and len(x) == n and all(is_number(v) for v in x)


def check_keys(result, loads):
    """The keys of the issue, one value per finished load."""
    n = len(loads)
    check(result.get("loads_N") == loads, f"loads_N == {loads} ({result.get('loads_N')})")
    check(isinstance(result.get("tire"), str) and result["tire"] != "", f"tire is a name ({result.get('tire')!r})")
    s = result.get("static", {})
    check(is_number(s.get("R0_m")) and s["R0_m"] > 0, f"static.R0_m > 0 ({s.get('R0_m')})")
    bad = [k for k in STATIC_KEYS if not numbers(s.get(k), n)]
    check(not bad, f"static has {n} numbers for each of {', '.join(STATIC_KEYS)} (not: {bad})")
    curves = result.get("curves", [])
    check(isinstance(curves, list) and len(curves) == n, f"curves has {n} entries ({len(curves)})")
    for i, c in enumerate(curves[:n]):
        lon, lat = c.get("longitudinal", {}), c.get("lateral", {})
        check(c.get("load_N") == loads[i], f"curves[{i}].load_N == {loads[i]} ({c.get('load_N')})")
        check(lon.get("sx_percent") == SX_PERCENT, f"curves[{i}].longitudinal.sx_percent == {SX_PERCENT} "
              f"({lon.get('sx_percent')})")
        bad = [k for k in ("Fx_N", "wear_index_x") if not numbers(lon.get(k), len(SX_PERCENT))]
        check(not bad, f"curves[{i}].longitudinal has Fx_N and wear_index_x per level (not: {bad})")
        check(lat.get("alpha_deg") == ALPHA_DEG, f"curves[{i}].lateral.alpha_deg == {ALPHA_DEG} "
              f"({lat.get('alpha_deg')})")
        bad = [k for k in ("Fy_N", "Mz_Nm", "wear_index_y") if not numbers(lat.get(k), len(ALPHA_DEG))]
        check(not bad, f"curves[{i}].lateral has Fy_N, Mz_Nm and wear_index_y per level (not: {bad})")
    turns = result.get("standing_turn", [])
    check(isinstance(turns, list) and len(turns) == n, f"standing_turn has {n} entries ({len(turns)})")


def check_physics(result):
    s = result["static"]
    loads = result["loads_N"]
    R0, deflection, r_e0 = s["R0_m"], s["deflection_mm"], s["effective_radius_m"]
    check(all(d > 0 for d in deflection) and all(b > a for a, b in zip(deflection, deflection[1:])),
          f"the deflection is > 0 and rises with the load ({deflection} mm)")
    for load, d, r in zip(loads, deflection, r_e0):
        check(R0 - 1e-3 * d < r < R0, f"{load} N: R0 - deflection = {R0 - 1e-3 * d:.5f} m < r_e0 = {r:.5f} m "
              f"< R0 = {R0:.5f} m")
    for c in result["curves"]:
        load, fx, fy = c["load_N"], c["longitudinal"]["Fx_N"], c["lateral"]["Fy_N"]
        check(all(f > 0 for f in fx) and all(b > a for a, b in zip(fx, fx[1:])),
              f"{load} N: Fx > 0 and rising with s_x ({fx} N)")
        limit = 1.02 * F0 * load
        check(all(abs(f) <= limit for f in fx + fy), f"{load} N: |Fx|, |Fy| <= 1.02 f0 N = {limit:.0f} N "
              f"(Fx {fx}, Fy {fy})")
    for t in result["standing_turn"]:
        m, estimate = t.get("max_yaw_moment_Nm"), t.get("max_yaw_moment_estimate_Nm")
        check(t.get("turned") is True and is_number(m) and is_number(estimate) and estimate > 0 and
              abs(m - estimate) <= 0.1 * estimate,
              f"{t.get('load_N')} N: standing turn M_z,max = {m} N m within 10 % of k_mz f0 N = {estimate} N m")


def check_csv(directory, result):
    """static.csv: one row per load; longitudinal_<load>N.csv, lateral_<load>N.csv: one per level."""
    tables = [("static.csv", "static", len(result["loads_N"]))]
    for load in result["loads_N"]:
        name = f"{load:g}"
        tables += [(f"longitudinal_{name}N.csv", "longitudinal", len(SX_PERCENT)),
                   (f"lateral_{name}N.csv", "lateral", len(ALPHA_DEG))]
    for file, kind, n in tables:
        path = os.path.join(directory, file)
        if not check(os.path.isfile(path), f"{file} is written"):
            continue
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        header = CSV_HEADERS[kind]
        check(rows and rows[0] == header, f"{file}: header {','.join(header)} ({rows[0] if rows else None})")
        check(len(rows) - 1 == n, f"{file}: {n} rows ({len(rows) - 1})")
        try:
            finite = all(len(r) == len(header) and all(math.isfinite(float(x)) for x in r) for r in rows[1:])
        except ValueError:
            finite = False
        check(finite, f"{file}: rows of {len(header)} numbers")
    static = os.path.join(directory, "static.csv")
    if os.path.isfile(static):
        with open(static, newline="") as f:
            rows = list(csv.DictReader(f))
        check([float(r["load_N"]) for r in rows] == [float(x) for x in result["loads_N"]] and
              all(math.isclose(float(r["deflection_mm"]), d, rel_tol=1e-6)
                  for r, d in zip(rows, result["static"]["deflection_mm"])),
              "static.csv has rig.json's loads and deflections")


def check_paraview(directory, stem):
    """DIR/paraview/<stem>_tire.pvd and <stem>_contact.pvd, each listing >= 2 existing .vtu
    files with increasing times; nothing else there."""
    folder = os.path.join(directory, "paraview")
    if not check(os.path.isdir(folder), "DIR/paraview is written"):
        return
    present = sorted(os.listdir(folder))
    pvds = sorted(f for f in present if f.endswith(".pvd"))
    expected = [f"{stem}_contact.pvd", f"{stem}_tire.pvd"]
    check(pvds == expected, f"DIR/paraview has the .pvd files {expected} ({pvds})")
    listed = set()
    for part, array in (("tire", 'Name="displacement"'), ("contact", 'Name="normal_pressure_Pa"')):
        pvd = os.path.join(folder, f"{stem}_{part}.pvd")
        if not os.path.isfile(pvd):
            continue
        try:
            entries = [(float(d.get("timestep")), d.get("file")) for d in ElementTree.parse(pvd).iter("DataSet")]
        except (ElementTree.ParseError, TypeError, ValueError) as error:
            check(False, f"{stem}_{part}.pvd is a ParaView collection ({error})")
            continue
        files = [f for _, f in entries]
        times = [t for t, _ in entries]
        listed.update(files)
        check(len(entries) >= 2, f"{stem}_{part}.pvd lists >= 2 files ({len(entries)})")
        check(all(f.startswith(f"{stem}_{part}_") and f.endswith(".vtu") for f in files),
              f"{stem}_{part}.pvd lists {stem}_{part}_NNNNNN.vtu files ({files[:3]} ...)")
        missing = [f for f in files if not os.path.isfile(os.path.join(folder, f))]
        check(not missing, f"{stem}_{part}.pvd lists existing files (missing: {missing})")
        check(all(math.isfinite(t) for t in times) and all(b > a for a, b in zip(times, times[1:])),
              f"{stem}_{part}.pvd: increasing times ({times[:3]} ... {times[-1:]})")
        if files and not missing:
            with open(os.path.join(folder, files[-1])) as f:
                text = f.read()
            check("UnstructuredGrid" in text and array in text, f"{files[-1]}: a VTK UnstructuredGrid with {array}")
    unlisted = [f for f in present if f.endswith(".vtu") and f not in listed]
    check(not unlisted, f"every .vtu in DIR/paraview is listed in a .pvd (not: {unlisted[:5]})")


def run(fetire, tire, directory):
    fresh_directory(directory)
    p = rig(fetire, tire, directory, ["--paraview", "3:lateral", "--paraview-every", "20"])
    check(p.returncode == 0, f"exit status 0 (got {p.returncode})")
    result = load_json(os.path.join(directory, "rig.json"))
    if result is None:
        return
    check(result.get("completed") is True, "completed is true")
    check(result.get("message") == "", f"message is empty ({result.get('message')!r})")
    check_keys(result, LOADS_N)
    if failures:
        return
    check_physics(result)
    check_csv(directory, result)
    check_pngs(directory, PNGS, p)
    check_paraview(directory, "lateral_3kN")


def numbers_differ(a, b, where="rig.json"):
    """Where the two JSON documents differ: structure, strings and booleans exactly, numbers
    to a relative 1e-9; wall_time_s is left out."""
    if isinstance(a, dict) and isinstance(b, dict):
        if list(a) != list(b):
            return [f"{where}: keys {list(a)} != {list(b)}"]
        return [d for k in a if k != "wall_time_s" for d in numbers_differ(a[k], b[k], f"{where}.{k}")]
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{where}: {len(a)} entries != {len(b)}"]
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in numbers_differ(x, y, f"{where}[{i}]")]
    if is_number(a) and is_number(b):
        return [] if abs(a - b) <= 1e-9 * max(abs(a), abs(b)) else [f"{where}: {a!r} != {b!r}"]
    return [] if a == b and type(a) is type(b) else [f"{where}: {a!r} != {b!r}"]


def resume(fetire, tire, directory):
    fresh_directory(directory)
    json_file = os.path.join(directory, "rig.json")
    command = [fetire, "rig", tire] + quick_with([]) + ["--out", directory]
    print("$ " + " ".join(command) + "   (SIGINT once rig.json has one load)", flush=True)
    start = time.monotonic()
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        process = subprocess.Popen(command, stdout=out, stderr=err, text=True)
        signalled = None
        while process.poll() is None and time.monotonic() - start < 240:
            try:
                with open(json_file) as f:
                    if len(json.load(f).get("loads_N", [])) == 1:
                        process.send_signal(signal.SIGINT)
                        signalled = time.monotonic() - start
                        break
            except (OSError, ValueError):
                pass  # not there yet (it is written through a rename, never half)
            time.sleep(0.2)
        try:
            status = process.wait(timeout=120)
        except subprocess.TimeoutExpired:
            process.kill()
            status = process.wait()
        out.seek(0)
        err.seek(0)
        stdout, stderr = out.read(), err.read()
    print(stdout + stderr + f"(exit {status}, {time.monotonic() - start:.1f} s; SIGINT at {signalled} s)\n", flush=True)
    if not check(signalled is not None, "rig.json listed one finished load while the series ran; SIGINT sent"):
        return
    check(status == 2, f"interrupted: exit status 2 (got {status})")
    check("--resume" in stderr, "interrupted: stderr points to --resume")
    check("interrupted" in stderr, "interrupted: stderr says it was interrupted")
    interrupted = load_json(json_file)
    if interrupted is None:
        return
    check(interrupted.get("completed") is False, "interrupted: completed is false")
    check(interrupted.get("loads_N") == LOADS_N[:1], f"interrupted: rig.json has the first load only "
          f"({interrupted.get('loads_N')})")
    check(interrupted.get("message", "") != "", f"interrupted: message says why ({interrupted.get('message')!r})")
    check(not any(os.path.exists(os.path.join(directory, png)) for png in PNGS), "interrupted: no plots")
    with open(json_file, "rb") as f:
        before = f.read()

    p = rig(fetire, tire, directory, ["--resume", "--speed", "5"])
    check(p.returncode == 1 and "--speed" in p.stderr,
          f"--resume with another --speed: exit 1 (got {p.returncode}) naming --speed ({p.stderr.strip()!r})")
    weight = interrupted.get("settings", {}).get("integrator", {}).get("rotational_accuracy_weight")
    check(weight == 0.1, f"interrupted: the integrator's rotational accuracy weight is the tire file's 0.1 (got {weight})")
    p = rig(fetire, tire, directory, ["--resume", "--rotational-weight", "1"])
    check(p.returncode == 1 and "--rotational-weight" in p.stderr,
          f"--resume with another --rotational-weight: exit 1 (got {p.returncode}) naming it ({p.stderr.strip()!r})")
    p = rig(fetire, tire, directory, ["--resume", "--hub-stiffness", "2e5,2e5,2e5"])
    check(p.returncode == 1 and "--hub-coupling" in p.stderr,
          f"--resume with a hub coupling the run had not: exit 1 (got {p.returncode}) naming --hub-coupling "
          f"({p.stderr.strip()!r})")
    with open(json_file, "rb") as f:
        check(f.read() == before, "the refused --resume left rig.json as it was")

    p = rig(fetire, tire, directory, ["--resume"])
    check(p.returncode == 0, f"--resume: exit status 0 (got {p.returncode})")
    resumed = load_json(json_file)
    if resumed is None:
        return
    check(resumed.get("completed") is True, "--resume: completed is true")
    check_keys(resumed, LOADS_N)

    fresh = directory.rstrip("/") + "-fresh"
    fresh_directory(fresh)
    p = rig(fetire, tire, fresh)
    check(p.returncode == 0, f"fresh run: exit status 0 (got {p.returncode})")
    reference = load_json(os.path.join(fresh, "rig.json"))
    if reference is None:
        return
    differences = numbers_differ(resumed, reference)
    check(not differences, f"the resumed rig.json equals the fresh run's (but wall_time_s) to 1e-9 "
          f"({len(differences)} differences: {differences[:10]})")


def bad_options(fetire, tire):
    with tempfile.TemporaryDirectory(prefix="check_rig_") as scratch:
        cases = [(["--loads", "3,2"], ["--loads"]),
                 (["--sx-max", "100"], ["--sx-max"]),
                 (["--paraview", "7:lateral"], ["--paraview", "7 kN is not one of the --loads"]),
                 (["--paraview", "3:sideways"], ["--paraview", "sideways"]),
                 (["--hub-stiffness", "1e6,2e6"], ["--hub-stiffness", "three values"]),
                 (["--hub-coupling", "--hub-rotational-damping", "1,-1,1"], ["--hub-rotational-damping", ">= 0"])]
        for k, (extra, needles) in enumerate(cases):
            p = rig(fetire, tire, os.path.join(scratch, f"case{k}"), extra + ["--no-plots"])
            check(p.returncode == 1 and all(n in p.stderr for n in needles),
                  f"{' '.join(extra)}: exit 1 (got {p.returncode}) and {needles} in ({p.stderr.strip()!r})")
        p = rig(fetire, "no-such-tire.json", os.path.join(scratch, "missing"), ["--no-plots"])
        check(p.returncode == 1 and "no-such-tire.json" in p.stderr,
              f"missing tire file: exit 1 (got {p.returncode}) naming it ({p.stderr.strip()!r})")
        empty = os.path.join(scratch, "empty")
        os.makedirs(empty)
        p = rig(fetire, tire, empty, ["--resume", "--no-plots"])
        check(p.returncode == 1 and "--resume" in p.stderr and "rig.json" in p.stderr,
              f"--resume into an empty directory: exit 1 (got {p.returncode}) naming --resume and the missing "
              f"rig.json ({p.stderr.strip()!r})")
        check(os.listdir(empty) == [], "the refused --resume wrote nothing")


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "run":
        run(*sys.argv[2:])
    elif len(sys.argv) == 5 and sys.argv[1] == "resume":
        resume(*sys.argv[2:])
    elif len(sys.argv) == 4 and sys.argv[1] == "bad-options":
        bad_options(*sys.argv[2:])
    else:
        sys.exit(__doc__)
    if failures:
        print(f"\n{len(failures)} check(s) failed:\n  " + "\n  ".join(failures))
    sys.exit(1 if failures else 0)
