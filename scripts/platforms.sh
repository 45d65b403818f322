#!/usr/bin/env bash
# The FMUs for every platform FMI tools run on, and their tests. Not part of scripts/test.sh: the
# cross builds take longer than CI allows (docs/fmu.md has the times).
#
#   scripts/platforms.sh build   # installs the cross tools (scripts/setup-system.sh --cross), then
#                                # scripts/build-fmu.sh --all-platforms: fmu/*.fmu with linux64,
#                                # win64, darwin64 and aarch64-linux binaries
#   scripts/platforms.sh test    # build, then the platform tests (tests/python/test_platforms.py:
#                                # win64 under wine and aarch64-linux under qemu against linux64,
#                                # the darwin64 file checks) and the linux64 binary checks, none
#                                # of them allowed to skip
set -euo pipefail
cd "$(dirname "$0")/.."
case ${1:-} in
    build | test) ;;
    *)
        echo "usage: scripts/platforms.sh build|test" >&2
        exit 1
        ;;
esac
scripts/setup-system.sh --cross
scripts/build-fmu.sh --all-platforms
if [[ $1 == test ]]; then
    ASST_ALL_PLATFORMS=1 .venv/bin/python -m pytest -q -s -p no:cacheprovider \
        tests/python/test_platforms.py tests/python/test_binary.py tests/python/test_companions.py
fi
