#!/usr/bin/env bash
# Builds fmu/ASST.fmu: the release cdylib cross-built with cargo-zigbuild for glibc 2.17 (so that
# it loads on enterprise Linux back to glibc 2.17), packaged by the package-fmu bin together with
# the documentation page generated from modelDescription.xml.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-venv.sh
export PATH="$PWD/.venv/bin:$PATH"
target=x86_64-unknown-linux-gnu.2.17
cargo zigbuild --release --locked --target "$target" --lib
so=target/x86_64-unknown-linux-gnu/release/libasst.so
# The command-line tools (asst for the Figure 7 plot, package-fmu) run on the host, debug build.
cargo build --locked --quiet -p asst-cli --bin asst
cargo build --locked --quiet -p asst --bin package-fmu
python python/gen_docs.py
target/debug/package-fmu --binary "$so"
echo "built fmu/ASST.fmu from $so"
