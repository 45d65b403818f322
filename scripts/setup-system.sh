#!/usr/bin/env bash
# The Debian packages the tests need: libclang-dev (bindgen, for the fmi importer crate of the Rust
# tests), binutils (nm, readelf, objdump for the binary checks), gcc and valgrind (the C host and
# logger shim of the robustness tests, and their memcheck run), chromium (the FMU's documentation
# page checked in a headless browser, tests/python/test_docs_browser.py). Installs what is missing
# when run as root; otherwise says what to install.
set -euo pipefail
packages=(libclang-dev binutils gcc libc6-dev valgrind chromium)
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
