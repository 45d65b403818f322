#!/usr/bin/env bash
# Valgrind memcheck of a full Figure 7 simulation (0..5 s at 1 ms) driven through the FMI 2.0 C API
# by the native host tests/host/host.c, plus an RSS check of 10 000
# instantiate/step/free cycles without valgrind.
#
#   scripts/valgrind.sh            # debug build of the cdylib (the test build)
#   ASST_FMU_SO=path/to/ASST.so scripts/valgrind.sh   # any other build, e.g. the packaged release
#
# Exit status 0 only if memcheck reports no error and no leak ("definitely", "indirectly" or
# "possibly" lost) and the cycles grow the RSS by less than 64 pages (256 KiB).
set -euo pipefail
cd "$(dirname "$0")/.."
out=target/robust
mkdir -p "$out"
if [[ -z "${ASST_FMU_SO:-}" ]]; then
    cargo build -q --lib
    ASST_FMU_SO=target/debug/libasst.so
fi
gcc -O1 -g -Wall -Werror -o "$out/host" tests/host/host.c -ldl -lm
xml=modelDescription/modelDescription.xml
if [[ ! -f $xml ]]; then   # the build's own copy
    xml=$(ls -t target/debug/build/asst-*/out/modelDescription.xml | head -1)
fi

echo "== native run"
"$out/host" "$ASST_FMU_SO" "$xml" simulate

echo "== RSS over 10000 instantiate/step/free cycles"
line=$("$out/host" "$ASST_FMU_SO" "$xml" cycles 10000)
echo "$line"
growth=$(sed -n 's/.*growth_pages=\(-\?[0-9]*\).*/\1/p' <<<"$line")
if (( growth > 64 )); then echo "FAIL: RSS grew by $growth pages"; exit 1; fi

echo "== valgrind memcheck, full simulation"
command -v valgrind >/dev/null || { echo "valgrind not installed (apt-get install valgrind)"; exit 1; }
valgrind --tool=memcheck --error-exitcode=1 --leak-check=full --show-leak-kinds=definite,indirect,possible \
    --errors-for-leak-kinds=definite,indirect,possible --track-origins=yes -q \
    "$out/host" "$ASST_FMU_SO" "$xml" simulate
echo "== valgrind memcheck, 200 instantiate/step/free cycles"
valgrind --tool=memcheck --error-exitcode=1 --leak-check=full --show-leak-kinds=definite,indirect,possible \
    --errors-for-leak-kinds=definite,indirect,possible -q \
    "$out/host" "$ASST_FMU_SO" "$xml" cycles 200
echo "valgrind: no error, no leak"
