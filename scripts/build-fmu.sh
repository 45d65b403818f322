#!/usr/bin/env bash
# Builds the FMUs: fmu/ASST.fmu and its companions fmu/DrillString.fmu and fmu/BitRock.fmu (the
# release cdylibs cross-built with cargo-zigbuild for glibc 2.17, so that they load on enterprise
# Linux back to glibc 2.17), each packaged by its package-fmu bin; ASST.fmu with the documentation
# page generated from its modelDescription.xml. Then the coupled system fmu/DrillingSystem.ssp.
# The same binaries with the FMI 3.0 descriptions make fmu/fmi3/ASST.fmu, DrillString.fmu,
# BitRock.fmu and fmu/fmi3/DrillingSystem.ssp (docs/fmi3.md).
#
#   scripts/build-fmu.sh                   # binaries/linux64 only
#   scripts/build-fmu.sh --all-platforms   # also win64, darwin64 (universal) and aarch64-linux,
#                                          # cross-built by scripts/cross-build.sh (docs/fmu.md)
set -euo pipefail
cd "$(dirname "$0")/.."
platforms=()
case ${1:-} in
    "") ;;
    --all-platforms) platforms=(win64 darwin64 aarch64-linux) ;;
    *)
        echo "usage: scripts/build-fmu.sh [--all-platforms]" >&2
        exit 1
        ;;
esac
scripts/setup-venv.sh
export PATH="$PWD/.venv/bin:$PATH"
target=x86_64-unknown-linux-gnu.2.17
cargo zigbuild --release --locked --target "$target" -p asst -p drillstring -p bitrock --lib
lib=target/x86_64-unknown-linux-gnu/release
# The command-line tools (asst for the Figure 7 plot, the package-fmu bins) run on the host, debug build.
cargo build --locked --quiet -p asst-cli --bin asst
cargo build --locked --quiet -p asst --bin package-fmu
cargo build --locked --quiet -p drillstring --bin package-fmu-drillstring
cargo build --locked --quiet -p bitrock --bin package-fmu-bitrock
python python/gen_docs.py
if [[ ${#platforms[@]} -gt 0 ]]; then
    scripts/cross-build.sh "${platforms[@]}"
fi
# The --binary arguments of one FMU: linux64, then each cross-built platform's library.
binaries() {
    local id=$1 so=$2 p
    echo "--binary linux64=$so"
    for p in "${platforms[@]}"; do
        local ext=so
        [[ $p == win64 ]] && ext=dll
        [[ $p == darwin64 ]] && ext=dylib
        echo "--binary $p=target/cross/fmu/$p/$id.$ext"
    done
}
# Each FMU twice, FMI 2.0 and (--fmi3) FMI 3.0: one binary, both standards' symbols.
for fmi in 2 3; do
    version=()
    [[ $fmi == 3 ]] && version=(--fmi3)
    # shellcheck disable=SC2046 # the paths hold no spaces
    target/debug/package-fmu "${version[@]}" $(binaries ASST "$lib/libasst.so")
    # shellcheck disable=SC2046
    target/debug/package-fmu-drillstring "${version[@]}" $(binaries DrillString "$lib/libdrillstring.so")
    # shellcheck disable=SC2046
    target/debug/package-fmu-bitrock "${version[@]}" $(binaries BitRock "$lib/libbitrock.so")
done
python python/ssp.py
python python/ssp.py --fmu-dir fmu/fmi3 --out fmu/fmi3/DrillingSystem.ssp
echo "built fmu/ASST.fmu, fmu/DrillString.fmu, fmu/BitRock.fmu and fmu/DrillingSystem.ssp, and their FMI 3.0 twins in fmu/fmi3/"
