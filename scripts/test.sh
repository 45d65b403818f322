#!/usr/bin/env bash
# Runs every test: the Rust workspace tests, the FMU test suite (FMPy, fmu-manipulation-toolbox,
# libcosimpy) and the binary checks, on a freshly built fmu/ASST.fmu.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build-fmu.sh

echo "== cargo test (workspace)"
cargo test --workspace --locked

# Further test steps of other parts (e.g. fuzz corpus replay): every scripts/test-*.sh, in order.
for extra in scripts/test-*.sh; do
    [[ -e $extra ]] || continue
    echo "== $extra"
    bash "$extra"
done

echo "== pytest (FMU through real importers, binary checks)"
set +e
.venv/bin/python -m pytest -q -p no:cacheprovider tests/python
rc=$?
set -e
if [[ $rc -eq 5 ]]; then
    echo "pytest collected no tests: that is a failure" >&2
    exit 1
fi
exit $rc
