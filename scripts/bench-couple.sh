#!/usr/bin/env bash
# The cost of the coupled system (pendulum case of fmu/DrillingSystem.ssp) under the project's
# master, `asst couple`'s crates/cosim, in one run:
# - instructions per communication step counted by callgrind as (3 runs - 1 run) / (2 n), so that
#   loading and start-up cancel, for Gauss-Seidel and Jacobi; and, inside them, the instructions
#   of each FMU's fmi2DoStep (its own step) and of the FMI calls a master makes (get, set,
#   derivatives): the master's own overhead is what is left;
# - CPU time of a 20 s run at 1 ms (min and median of ROUNDS), against libcosim's own C++ loop
#   (libcosimpy's simulate_until, no observer) on the same SSP, run in turn.
# The FMUs are this tree's release cdylibs (built for the host), packaged into
# target/bench-couple/ with python/ssp.py, so that the profile has their symbols.
#   scripts/bench-couple.sh [ROUNDS]      # needs valgrind and the venv (scripts/setup-venv.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-5}
out=target/bench-couple
mkdir -p "$out/fmu"
cargo build --release --locked --quiet -p asst -p drillstring -p bitrock --lib
cargo build --locked --quiet -p asst --bin package-fmu -p drillstring --bin package-fmu-drillstring -p bitrock --bin package-fmu-bitrock
target/debug/package-fmu --binary target/release/libasst.so --out "$out/fmu/ASST.fmu" >/dev/null
target/debug/package-fmu-drillstring --binary target/release/libdrillstring.so --out "$out/fmu/DrillString.fmu" >/dev/null
target/debug/package-fmu-bitrock --binary target/release/libbitrock.so --out "$out/fmu/BitRock.fmu" >/dev/null
ssp=$PWD/$out/DrillingSystem.ssp
.venv/bin/python python/ssp.py --fmu-dir "$out/fmu" --out "$ssp" >/dev/null
cargo bench --locked --quiet -p cosim --bench master --no-run 2>/dev/null
bench=$(ls -t target/release/deps/master-* | grep -v '\.d$' | head -1)
.venv/bin/python python/bench_couple.py --bench "$bench" --ssp "$ssp" --rounds "$rounds"
