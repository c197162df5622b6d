#!/usr/bin/env python3
"""ctest driver for `fetire massless`, run as a user would (tests/CMakeLists.txt).

    check_massless.py run FETIRE           writes a TMEasy and a tabular model file by hand
        (docs/file-formats.md, "Massless model files") and checks the printed Fx, Fy, Mz
        against values computed here: TMEasy by Rill's published pure-slip formula (T1), its
        load law (T2) and the trail (T7), F = FM at s = sM and F = FS in the sliding range;
        the tabular model at its points, beyond its last point, mirrored (P4), between its two
        loads (linear, P7) and above them (P8).
    check_massless.py bad-options FETIRE   a missing or negative --load, a slip angle of 95 deg,
        a camber, a missing model file, an unknown "model" and a missing key each exit 1 with
        a message naming the option, the file or the key.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

from check_common import check, failures


VERTICAL = {"R0_m": 0.3264, "Kz_N_per_m": 190000.0, "Dz_N_s_per_m": 300.0,
            "effective_radius_loads_N": [2000.0, 4000.0], "effective_radius_m": [0.3206, 0.3196]}


def curve(dF0, sM, FM, sS, FS):
    return {"initial_slope_N": dF0, "slip_at_maximum": sM, "maximum_N": FM, "slip_at_sliding": sS, "sliding_N": FS}


# The sample parameters of tests/massless/test_tmeasy.cpp, with the specification's trail law nMz = 2.
TMEASY = {
    "model": "tmeasy", "tire": "hand-made TMEasy tire", "vertical": VERTICAL,
    "rated_load_N": 3000.0, "nMz": 2, "sG_x": 0.0, "sG_y": 0.0,
    "rated": {"longitudinal": curve(120000.0, 0.1, 4000.0, 0.8, 3600.0),
              "lateral": curve(60000.0, 0.2, 3800.0, 0.9, 3400.0),
              "trail": {"ratio_at_zero": 0.18, "slip_at_zero_trail": 0.2, "slip_at_vanishing": 0.4},
              "contact_length_m": 0.12},
    "doubled": {"longitudinal": curve(200000.0, 0.12, 7000.0, 0.9, 6200.0),
                "lateral": curve(100000.0, 0.25, 6800.0, 1.0, 6000.0),
                "trail": {"ratio_at_zero": 0.16, "slip_at_zero_trail": 0.24},
                "contact_length_m": 0.17},
}


def tan_deg(alpha_deg):
    """s_y = tan(alpha) as fetire computes it: alpha * pi / 180, left to right."""
    return math.tan(alpha_deg * math.pi / 180.0)


# Two loads; the slips of the lateral curves are tan of the rig's angles.
ALPHA = [2.0, 4.0, 6.0, 8.0]
TABULAR = {
    "model": "tabular", "tire": "hand-made tabular tire", "source": "by hand", "vertical": VERTICAL,
    "sG_x": 0.0, "sG_y": 0.0,
    "curves": [
        {"load_N": 2000.0,
         "Fx": {"sx": [0.0, 0.02, 0.04, 0.08], "values_N": [-20.0, 760.0, 1300.0, 1550.0]},
         "Fy": {"sy": [0.0] + [tan_deg(a) for a in ALPHA], "values_N": [50.0, 900.0, 1330.0, 1450.0, 1500.0]},
         "Mz": {"sy": [0.0] + [tan_deg(a) for a in ALPHA], "values_Nm": [-1.0, -11.0, -5.0, -1.6, 0.6]}},
        {"load_N": 4000.0,
         "Fx": {"sx": [0.0, 0.02, 0.04, 0.08], "values_N": [-40.0, 1400.0, 2500.0, 2900.0]},
         "Fy": {"sy": [0.0] + [tan_deg(a) for a in ALPHA], "values_N": [90.0, 1700.0, 2500.0, 2750.0, 2830.0]},
         "Mz": {"sy": [0.0] + [tan_deg(a) for a in ALPHA], "values_Nm": [-2.0, -25.0, -12.0, -4.0, 1.5]}},
    ],
}


# Rill's characteristic (T1), odd in s.
def rill_force(c, s):
    a = abs(s)
    dF0, sM, FM, sS, FS = (c["initial_slope_N"], c["slip_at_maximum"], c["maximum_N"], c["slip_at_sliding"],
                           c["sliding_N"])
    if a <= sM:
        sigma = a / sM
        p = dF0 * sM / FM - 2.0
        f = dF0 * a / (1.0 + sigma * (sigma + p))
    elif a <= sS:
        sigma = (a - sM) / (sS - sM)
        f = FM - (FM - FS) * sigma * sigma * (3.0 - 2.0 * sigma)
    else:
        f = FS
    return math.copysign(f, s)


# (T2): quadratic through 0, Y1 at F_N and Y2 at 2 F_N for dF0, FM, FS; linear for the slips.
def quadratic(y1, y2, q):
    return q * (2.0 * y1 - 0.5 * y2 - (y1 - 0.5 * y2) * q)


def linear(y1, y2, q):
    return y1 + (y2 - y1) * (q - 1.0)


def curve_at_load(direction, load):
    q = load / TMEASY["rated_load_N"]
    c1, c2 = TMEASY["rated"][direction], TMEASY["doubled"][direction]
    return {k: (quadratic if k.endswith("_N") else linear)(c1[k], c2[k], q) for k in c1}


def massless(fetire, model_file, *options):
    return subprocess.run([fetire, "massless", model_file] + [str(o) for o in options], capture_output=True, text=True)


def evaluate(fetire, model_file, load, sx, alpha_deg):
    p = massless(fetire, model_file, "--load", load, f"--sx={sx!r}", f"--alpha-deg={alpha_deg!r}")
    if p.returncode != 0 or len(p.stdout.strip().splitlines()) != 1:
        check(False, f"load {load}, s_x {sx}, alpha {alpha_deg}: exit 0 and one line (got {p.returncode}: "
                     f"{p.stdout!r} {p.stderr!r})")
        return None
    result = json.loads(p.stdout)
    if sorted(result) != ["Fx_N", "Fy_N", "Mz_Nm"]:
        check(False, f"the line holds Fx_N, Fy_N, Mz_Nm ({p.stdout.strip()})")
        return None
    return result


def close(a, b, tolerance=1e-9):
    return abs(a - b) <= tolerance * max(1.0, abs(b))


def expect(fetire, model_file, load, sx, alpha_deg, Fx, Fy, Mz, what):
    r = evaluate(fetire, model_file, load, sx, alpha_deg)
    if r is None:
        return
    ok = close(r["Fx_N"], Fx) and close(r["Fy_N"], Fy) and close(r["Mz_Nm"], Mz)
    check(ok, f"{what}: Fz {load} N, s_x {sx}, alpha {alpha_deg} deg: got ({r['Fx_N']:.10g}, {r['Fy_N']:.10g}, "
              f"{r['Mz_Nm']:.10g}), expected ({Fx:.10g}, {Fy:.10g}, {Mz:.10g})")


def run(fetire):
    with tempfile.TemporaryDirectory(prefix="check_massless_") as scratch:
        tmeasy = os.path.join(scratch, "tmeasy.json")
        tabular = os.path.join(scratch, "tabular.json")
        with open(tmeasy, "w") as f:
            json.dump(TMEASY, f, indent=2)
        with open(tabular, "w") as f:
            json.dump(TABULAR, f, indent=2)

        # TMEasy at the rated load: the book's curve, pure slip.
        x, y = TMEASY["rated"]["longitudinal"], TMEASY["rated"]["lateral"]
        expect(fetire, tmeasy, 3000, x["slip_at_maximum"], 0, x["maximum_N"], 0, 0, "TMEasy Fx = FM at s_x = sM")
        expect(fetire, tmeasy, 3000, 0.05, 0, 120000.0 * 0.05 / 1.75, 0, 0,
               "TMEasy Fx in the rational part, 6000 / 1.75 N at s_x = 0.05")
        expect(fetire, tmeasy, 3000, 0.45, 0, 3800.0, 0, 0, "TMEasy Fx in the cubic blend, 3800 N at s_x = 0.45")
        expect(fetire, tmeasy, 3000, 1.5, 0, x["sliding_N"], 0, 0, "TMEasy Fx = FS in the sliding range")
        expect(fetire, tmeasy, 3000, -0.45, 0, -3800.0, 0, 0, "TMEasy braking mirrors driving")
        # Lateral: s_y = tan(alpha); the trail (T7) (n/L)_0 (1 - |s_y| / sQ0)^2 L, Mz = -n Fy.
        alpha_max = math.degrees(math.atan(y["slip_at_maximum"]))
        sy = tan_deg(alpha_max)
        trail = 0.18 * (1.0 - sy / 0.2) ** 2 * 0.12
        expect(fetire, tmeasy, 3000, 0, alpha_max, 0, y["maximum_N"], -trail * y["maximum_N"],
               "TMEasy Fy = FM at tan(alpha) = sM, Mz = -n Fy")
        sy = tan_deg(5.0)
        Fy = rill_force(y, sy)
        trail = 0.18 * (1.0 - sy / 0.2) ** 2 * 0.12
        expect(fetire, tmeasy, 3000, 0, 5.0, 0, Fy, -trail * Fy, "TMEasy Fy, Mz at 5 deg by (T1), (T7)")
        expect(fetire, tmeasy, 3000, 0, -5.0, 0, -Fy, trail * Fy, "TMEasy at -5 deg mirrors +5 deg")
        expect(fetire, tmeasy, 3000, 0, 60.0, 0, y["sliding_N"], 0, "TMEasy Fy = FS in the sliding range, no trail")
        # At 2 F_N the doubled curves, at 1.5 F_N the load law (T2).
        x2 = TMEASY["doubled"]["longitudinal"]
        expect(fetire, tmeasy, 6000, x2["slip_at_maximum"], 0, x2["maximum_N"], 0, 0, "TMEasy Fx = FM(2 F_N) at 2 F_N")
        expect(fetire, tmeasy, 6000, 2.0, 0, x2["sliding_N"], 0, 0, "TMEasy Fx = FS(2 F_N) at 2 F_N")
        x15 = curve_at_load("longitudinal", 4500.0)
        expect(fetire, tmeasy, 4500, x15["slip_at_maximum"], 0, x15["maximum_N"], 0, 0,
               "TMEasy Fx = FM(1.5 F_N) of the load law (T2) at 1.5 F_N")
        y15 = curve_at_load("lateral", 4500.0)
        expect(fetire, tmeasy, 4500, 0, 70.0, 0, y15["sliding_N"], 0, "TMEasy Fy = FS(1.5 F_N) of (T2)")
        expect(fetire, tmeasy, 0, 0.1, 3.0, 0, 0, 0, "TMEasy at Fz = 0: no force")

        # Tabular: the points themselves (P1), beyond the last point, mirrored about the
        # free-rolling value (P4), linear between two loads (P7), scaled above them (P8).
        c2, c4 = TABULAR["curves"]
        fx2, fy2, mz2 = c2["Fx"]["values_N"], c2["Fy"]["values_N"], c2["Mz"]["values_Nm"]
        fx4, fy4, mz4 = c4["Fx"]["values_N"], c4["Fy"]["values_N"], c4["Mz"]["values_Nm"]
        expect(fetire, tabular, 2000, 0.04, 0, fx2[2], fy2[0], mz2[0], "tabular Fx at its point s_x = 0.04")
        expect(fetire, tabular, 2000, 0.3, 0, fx2[3], fy2[0], mz2[0], "tabular Fx beyond its last point")
        expect(fetire, tabular, 2000, -0.04, 0, 2 * fx2[0] - fx2[2], fy2[0], mz2[0],
               "tabular braking: 2 F_0 - F(s) (P4)")
        expect(fetire, tabular, 2000, 0, 4.0, fx2[0], fy2[2], mz2[2], "tabular Fy, Mz at their point alpha = 4 deg")
        expect(fetire, tabular, 2000, 0, -4.0, fx2[0], 2 * fy2[0] - fy2[2], 2 * mz2[0] - mz2[2],
               "tabular at -4 deg: mirrored about the ply-steer values (P4)")
        expect(fetire, tabular, 4000, 0, 8.0, fx4[0], fy4[4], mz4[4], "tabular Fy, Mz at the last point, 4 kN")
        t = (3000.0 - 2000.0) / (4000.0 - 2000.0)
        expect(fetire, tabular, 3000, 0.02, 0, fx2[1] + t * (fx4[1] - fx2[1]), fy2[0] + t * (fy4[0] - fy2[0]),
               mz2[0] + t * (mz4[0] - mz2[0]), "tabular between its two loads: linear in load (P7)")
        expect(fetire, tabular, 5000, 0, 6.0, fx4[0] * 1.25, fy4[3] * 1.25, mz4[3] * 1.25,
               "tabular above its last load: scaled by the load ratio (P8)")
        expect(fetire, tabular, 1000, 0.08, 0, fx2[3] * 0.5, fy2[0] * 0.5, mz2[0] * 0.5,
               "tabular below its first load: scaled by the load ratio (P8)")


def bad_options(fetire):
    with tempfile.TemporaryDirectory(prefix="check_massless_") as scratch:
        model = os.path.join(scratch, "tmeasy.json")
        with open(model, "w") as f:
            json.dump(TMEASY, f)
        cases = [(["--load=-5"], ["--load", "-5"]),
                 ([], ["--load", "required"]),
                 (["--load", "3000", "--alpha-deg", "95"], ["--alpha-deg", "95"]),
                 (["--load", "3000", "--camber-deg", "2"], ["--camber-deg", "camber"])]
        for extra, needles in cases:
            p = massless(fetire, model, *extra)
            check(p.returncode == 1 and all(n in p.stderr for n in needles) and not p.stdout,
                  f"{' '.join(extra) or 'no --load'}: exit 1 (got {p.returncode}) and {needles} in "
                  f"({p.stderr.strip()!r}), nothing on stdout")

        missing = os.path.join(scratch, "no-such-model.json")
        p = massless(fetire, missing, "--load", "3000")
        check(p.returncode == 1 and missing in p.stderr,
              f"missing model file: exit 1 (got {p.returncode}) naming it ({p.stderr.strip()!r})")

        unknown = os.path.join(scratch, "unknown.json")
        with open(unknown, "w") as f:
            json.dump(dict(TMEASY, model="magic-formula"), f)
        p = massless(fetire, unknown, "--load", "3000")
        check(p.returncode == 1 and unknown in p.stderr and "'model'" in p.stderr and "magic-formula" in p.stderr,
              f"unknown model: exit 1 (got {p.returncode}) naming the file, the key and the value ({p.stderr.strip()!r})")

        broken = os.path.join(scratch, "broken.json")
        document = json.loads(json.dumps(TMEASY))
        del document["rated"]["lateral"]["maximum_N"]
        with open(broken, "w") as f:
            json.dump(document, f)
        p = massless(fetire, broken, "--load", "3000")
        check(p.returncode == 1 and "'rated.lateral.maximum_N'" in p.stderr,
              f"missing key: exit 1 (got {p.returncode}) naming rated.lateral.maximum_N ({p.stderr.strip()!r})")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "run":
        run(sys.argv[2])
    elif len(sys.argv) == 3 and sys.argv[1] == "bad-options":
        bad_options(sys.argv[2])
    else:
        sys.exit(__doc__)
    if failures:
        print(f"\n{len(failures)} check(s) failed:\n  " + "\n  ".join(failures))
    sys.exit(1 if failures else 0)
