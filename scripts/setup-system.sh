#!/usr/bin/env bash
# The Debian packages the tests need: libclang-dev (bindgen, for the fmi importer crate of the Rust
# tests), binutils (nm, readelf, objdump for the binary checks), gcc and valgrind (the C host and
# logger shim of the robustness tests, and their memcheck run), chromium (the FMU's documentation
# page checked in a headless browser, tests/python/test_docs_browser.py). Installs what is missing
# when run as root; otherwise says what to install.
#
#   scripts/setup-system.sh --cross   # also what the cross builds of scripts/cross-build.sh and
#                                     # their tests need (below)
#
# --cross: Debian's Rust with the standard library's source, which builds std for any target
# (rustc-web, cargo-web, rust-web-src, libstd-rust-web-dev); mingw-w64's gcc (the win64 linker, and
# the test host built for Windows) and wine64 (runs it); LLVM 14's ld64.lld (the darwin64 linker),
# llvm-lipo and llvm-objcopy (llvm-14); qemu-user and the aarch64 glibc and libgcc of Debian's cross
# sysroot /usr/aarch64-linux-gnu (run the aarch64 test host).
set -euo pipefail
packages=(libclang-dev binutils gcc libc6-dev valgrind chromium)
case ${1:-} in
    "") ;;
    --cross)
        packages+=(rustc-web cargo-web rust-web-src libstd-rust-web-dev gcc-mingw-w64-x86-64 wine64 lld-14 llvm-14
            qemu-user libc6-arm64-cross libgcc-s1-arm64-cross)
        ;;
    *)
        echo "usage: scripts/setup-system.sh [--cross]" >&2
        exit 1
        ;;
esac
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0
if [[ $(id -u) -ne 0 ]]; then
    echo "missing Debian packages: ${missing[*]} (install them: sudo apt-get install ${missing[*]})" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" </dev/null >/dev/null
