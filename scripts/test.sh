#!/usr/bin/env bash
# Runs every test: the Rust workspace tests, the FMU test suite (FMPy, fmu-manipulation-toolbox,
# libcosimpy) and the binary checks, on a freshly built fmu/ASST.fmu. Every stage runs; the exit
# status is non-zero if any failed.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-system.sh
# The debug cdylib and bins first: the Rust importer tests load target/debug/libasst.so.
cargo build --workspace --locked
scripts/build-fmu.sh

failed=()
stage() {
    local name=$1
    shift
    echo "== $name"
    if ! "$@"; then
        failed+=("$name")
    fi
}

stage "cargo test (workspace)" cargo test --workspace --locked

# Further test steps of other parts (e.g. fuzz corpus replay): every scripts/test-*.sh, in order.
for extra in scripts/test-*.sh; do
    [[ -e $extra ]] || continue
    stage "$extra" bash "$extra"
done

pytest_suite() {
    local rc=0
    ASST_BIN="$PWD/target/debug/asst" .venv/bin/python -m pytest -q -p no:cacheprovider tests/python || rc=$?
    if [[ $rc -eq 5 ]]; then
        echo "pytest collected no tests: that is a failure" >&2
    fi
    return $rc
}
stage "pytest (the FMU through real importers, binary checks)" pytest_suite

if [[ ${#failed[@]} -gt 0 ]]; then
    printf 'FAILED: %s\n' "${failed[@]}" >&2
    exit 1
fi
echo "all test stages passed"
