#!/usr/bin/env bash
# Builds the FMU and runs the Figure 7 scenario of the paper through it (FMPy's FMU2Slave,
# inputs with exact first and second input derivatives at every 1 ms communication point).
# Writes out/figure7_fmu.csv and out/figure7_fmu.png.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build-fmu.sh
.venv/bin/python python/run_scenario.py figure7 --fmu fmu/ASST.fmu --out out
