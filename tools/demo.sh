#!/usr/bin/env bash
# fetire's main job, from a fresh machine: install what is missing, build the fetire program
# (Release), and run the virtual test rig's automatic series (33.3.14) on the bundled
# 195/70 R15 tire at 2, 3 and 4 kN: R0, deflection, contact patch, r_e0, k_mz, Kx, Ky, Kz,
# Kaz, the standing wheel's Mz max, and the curves Fx (s_x), Fy and Mz (alpha) with the
# wear indices. The results go to rig-195_70R15/ (rig.json, CSV tables, PNG plots); a
# ParaView file of the mesh goes to build/release/195_70R15.vtu.
#
# The settings are a demonstration's: the 12 x 60 mesh (the rig tests' mesh; the tire file's
# own is 24 x 60), slip levels every 2 % and 2 deg, each held 0.15 s (the manual's example
# holds 0.3 s). About 3 minutes for the series on 2 cores (more with other work beside it), after a
# build of about 7.
# Interrupted (Ctrl-C), the finished loads stay in rig-195_70R15/rig.json and
#   bash tools/demo.sh --resume
# goes on from the next load.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake --preset release
cmake --build --preset release --target fetire_cli
./build/release/tools/fetire info data/tires/195_70R15.json --vtu build/release/195_70R15.vtu
./build/release/tools/fetire rig data/tires/195_70R15.json --n-s 12 --n-alpha 60 --loads 2,3,4 --speed 4 \
  --sx-max 12 --sx-step 2 --alpha-max 10 --alpha-step 2 --transition-time 0.05 --hold-time-x 0.15 \
  --hold-time-y 0.15 --averaging-time 0.05 --free-rolling-time 0.2 --settle-time 0.05 --out rig-195_70R15 "$@"
echo "demo: the rig's results are in rig-195_70R15/ (rig.json, static.csv, the curves' CSVs, the PNG plots)"
