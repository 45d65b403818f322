#!/usr/bin/env bash
# Builds the three FMUs and fmu/DrillingSystem.ssp, then runs the coupled system top drive ->
# DrillString -> ASST -> BitRock in two masters (the FMPy master of python/drilling_system.py and
# libcosim loading the SSP), with the tool and with the rigid baseline: CSV and a plot under
# out/drilling/, the stick-slip measures printed, each run's progress on stderr (a line every
# ASST_PROGRESS seconds in a log, default 10). Arguments go to python/drilling_system.py
# (--case pendulum|distributed, --omega, --t-end, --h). On 2 cores the pendulum takes about
# 1 min 20 s once the FMUs are built, the distributed string about 5 min.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "building the FMUs (scripts/build-fmu.sh)" >&2
scripts/build-fmu.sh
.venv/bin/python python/drilling_system.py "$@"
