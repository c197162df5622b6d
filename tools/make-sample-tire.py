#!/usr/bin/env python3
"""Writes data/tires/195_70R15.json, fetire's bundled 195/70 R15 passenger tire.

The geometry follows the ETRTO size 195/70 R15 (section width 195 mm, aspect ratio 70 %,
rim 15 in = 381 mm, overall diameter 381 + 2 x 0.70 x 195 = 654 mm) on a 5.5J rim. The
shell reference surface is the carcass mid-line. Layer data are typical literature values;
see docs/theory/material.md for their sources. Run from the repository root:
    python3 tools/make-sample-tire.py
"""
import json
import math

mm = 1e-3

# --- profile of the carcass mid-line, right half (y < 0), in mm: (y, r) ----------------
bead = [(-62.0, 200.0), (-66.0, 210.0), (-71.5, 219.5), (-77.5, 228.0)]
sidewall = [(-77.5, 228.0), (-83.5, 238.0), (-88.5, 248.0), (-91.3, 258.0), (-92.0, 266.0),
            (-91.2, 275.0), (-88.8, 284.0), (-84.8, 292.0), (-79.0, 299.0)]
shoulder = [(-79.0, 299.0), (-74.5, 304.4), (-69.0, 308.5), (-63.5, 310.9)]


def crown_radius(y):
    """Crown of the carcass: 315 mm at the centre, dropping 5 mm at 75 mm off centre."""
    return 315.0 - 5.0 * (y / 75.0) ** 2


crown = [(y, crown_radius(y)) for y in [-58.0 + 116.0 * k / 12 for k in range(13)]]
shoulder.append(crown[0])  # the shoulder ends where the crown begins


def mirrored(points):
    return [(-y, r) for (y, r) in reversed(points)]


def piece(zone, points, density=1.0):
    entry = {"zone": zone, "points_m": [[round(y * mm, 7), round(r * mm, 7)] for (y, r) in points]}
    if density != 1.0:
        entry["mesh_density"] = density
    return entry


profile = [piece("bead", bead), piece("sidewall", sidewall), piece("shoulder", shoulder, 1.3),
           piece("crown", crown, 1.3),
           piece("shoulder", mirrored(shoulder), 1.3), piece("sidewall", mirrored(sidewall)),
           piece("bead", mirrored(bead))]

# --- materials -------------------------------------------------------------------------
skim = {"young_modulus_Pa": 6.0e6, "poisson_ratio": 0.49, "density_kg_per_m3": 1150.0}


def rubber(name, thickness_mm, modulus_MPa, density=1150.0):
    return {"type": "rubber", "name": name, "thickness_m": thickness_mm * mm,
            "young_modulus_Pa": modulus_MPa * 1e6, "poisson_ratio": 0.49, "density_kg_per_m3": density}


def ply(name, thickness_mm, angle_deg, cord):
    return {"type": "cord_ply", "name": name, "thickness_m": thickness_mm * mm, "angle_deg": angle_deg,
            "micromechanics": "halpin-tsai", "cord": cord, "rubber": skim}


# Steel 2+2x0.25 belt cord: metallic area 4 x pi/4 x 0.25^2 = 0.196 mm^2, i.e. a 0.50 mm
# equivalent solid diameter; cord modulus below the wire's 200 GPa because of the twist.
steel_cord = {"young_modulus_Pa": 160e9, "poisson_ratio": 0.3, "diameter_m": 0.50 * mm,
              "density_kg_per_m3": 7850.0, "ends_per_m": 850.0}
# Polyester (PET) 1100 dtex/2 carcass cord.
polyester_cord = {"young_modulus_Pa": 4.0e9, "poisson_ratio": 0.3, "diameter_m": 0.66 * mm,
                  "density_kg_per_m3": 1380.0, "ends_per_m": 1000.0}
# Nylon 6.6 940 dtex/2 cap-ply cord, wound at 0 degrees.
nylon_cord = {"young_modulus_Pa": 3.0e9, "poisson_ratio": 0.3, "diameter_m": 0.55 * mm,
              "density_kg_per_m3": 1140.0, "ends_per_m": 1000.0}

liner = rubber("inner liner (bromobutyl)", 1.5, 3.0, 1200.0)
liner_thin = rubber("inner liner (bromobutyl)", 1.2, 3.0, 1200.0)
carcass = ply("carcass (polyester, radial)", 1.0, 90.0, polyester_cord)

zones = {
    "bead": {"reference_from_inner_face_m": (1.2 + 0.5) * mm,
             "layers": [liner_thin, carcass, rubber("apex filler", 5.0, 40.0, 1200.0),
                        ply("carcass turn-up", 1.0, 90.0, polyester_cord),
                        rubber("chafer and sidewall base", 3.0, 8.0)]},
    "sidewall": {"reference_from_inner_face_m": (1.2 + 0.5) * mm,
                 "layers": [liner_thin, carcass, rubber("sidewall rubber", 3.5, 3.0, 1100.0)]},
    "shoulder": {"reference_from_inner_face_m": (1.5 + 0.5) * mm,
                 "layers": [liner, carcass, ply("belt 1 (steel, +20 deg)", 1.2, 20.0, steel_cord),
                            rubber("shoulder and tread rubber", 7.0, 4.0, 1150.0)]},
    "crown": {"reference_from_inner_face_m": (1.5 + 0.5) * mm,
              "layers": [liner, carcass,
                         ply("belt 1 (steel, +20 deg)", 1.2, 20.0, steel_cord),
                         ply("belt 2 (steel, -20 deg)", 1.2, -20.0, steel_cord),
                         ply("cap ply (nylon 6.6, 0 deg)", 0.8, 0.0, nylon_cord),
                         rubber("tread rubber (base and tread)", 8.3, 4.0, 1150.0)]},
}

# --- tread -------------------------------------------------------------------------------
# Lateral coordinate and height above the contact curve's centre point, mm.
contact_curve = [(x, 5.0 * (x / 75.0) ** 2) for x in [-75.0 + 150.0 * k / 10 for k in range(11)]]
tread_depth = 8.0
initial_curve = [(x, h + tread_depth) for (x, h) in contact_curve]
ribs = [(-75.0, -49.0), (-41.0, -19.0), (-11.0, 11.0), (19.0, 41.0), (49.0, 75.0)]


def points_m(points):
    return [[round(a * mm, 7), round(b * mm, 7)] for (a, b) in points]


tire = {
    "format": "fetire-tire",
    "format_version": 1,
    "name": "195/70 R15 passenger tire (fetire sample)",
    "description": "A realistic 195/70 R15 radial passenger tire built from typical literature "
                   "material data (docs/theory/material.md); generated by tools/make-sample-tire.py.",
    "inflation_pressure_Pa": 2.2e5,
    "zones": zones,
    "profile": profile,
    "tread": {"contact_curve_m": points_m(contact_curve), "initial_curve_m": points_m(initial_curve),
              "overall_diameter_m": 0.654,
              "pattern": {"style": "circumferential", "instances": 0, "ribs_m": points_m(ribs)}},
    # Figure 33.47 of the manual.
    "contact": {"tread_young_modulus_Pa": 3.16e6, "contact_damping": 0.1, "f0": 0.8, "f_inf": 0.55,
                "v_stribeck_m_per_s": 3.0, "stribeck_exponent": 1.0, "nx": 5, "ny": 5},
    "damping": {"beta_s": 1.0e-3, "modal_damping_ratio": 0.0},
    "fe_options": {"error_tolerance": 1.0e-9, "drilling_frequency_Hz": 1000.0,
                   "drilling_stiffness_factor": 0.01, "rotational_accuracy_weight": 0.1},
    # A 15 x 5.5J steel wheel.
    "rim": {"mass_kg": 7.5, "inertia_kg_m2": [0.12, 0.21, 0.12]},
    "mesh": {"n_s": 24, "n_alpha": 60},
}

with open("data/tires/195_70R15.json", "w") as out:
    json.dump(tire, out, indent=1)
    out.write("\n")
print("wrote data/tires/195_70R15.json")
