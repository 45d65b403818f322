#!/usr/bin/env bash
# Builds fmu/ASST.fmu: the release cdylib cross-built with cargo-zigbuild for glibc 2.17
# (so that it loads on enterprise Linux back to glibc 2.17), packaged by the package-fmu bin.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-venv.sh
export PATH="$PWD/.venv/bin:$PATH"
target=x86_64-unknown-linux-gnu.2.17
# One cross build gives the FMU binary and the command-line tools (they run here too).
cargo zigbuild --release --locked --target "$target" --lib --bins
out=target/x86_64-unknown-linux-gnu/release
# The documentation page is generated from the committed modelDescription.xml.
python python/gen_docs.py
"$out/package-fmu" --binary "$out/libasst.so"
echo "built fmu/ASST.fmu from $out/libasst.so"
