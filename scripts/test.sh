#!/usr/bin/env bash
# Runs every test: the Rust workspace tests, the FMU test suite (FMPy, fmu-manipulation-toolbox,
# libcosimpy) and the binary checks, on a freshly built fmu/ASST.fmu. Every stage runs; the exit
# status is non-zero if any failed. This is what CI runs (.ci/run).
#
#   scripts/test.sh           # everything
#   scripts/test.sh --quick   # the Rust tests of the FMUs, the layer, the host and the models: the
#                             # workspace but the command line (asst-cli's build and its sweeps),
#                             # no release FMUs, no pytest, no scripts/test-*.sh; under 5 minutes
#                             # on a fresh clone on 2 cores (docs/testing.md, "What takes the time")
set -euo pipefail
cd "$(dirname "$0")/.."
quick=false
case ${1:-} in
    "") ;;
    --quick) quick=true ;;
    *)
        echo "usage: scripts/test.sh [--quick]" >&2
        exit 1
        ;;
esac
scripts/setup-system.sh

failed=()
stage() {
    local name=$1 started=$SECONDS
    shift
    echo "== $name"
    if ! "$@"; then
        failed+=("$name")
    fi
    echo "== $name: $((SECONDS - started)) s"
}

if $quick; then
    stage "cargo test (quick: the workspace but asst-cli)" cargo test --workspace --locked --exclude asst-cli
    if [[ ${#failed[@]} -gt 0 ]]; then
        printf 'FAILED: %s\n' "${failed[@]}" >&2
        exit 1
    fi
    echo "quick test stages passed (the full set: scripts/test.sh)"
    exit 0
fi

# The debug cdylib and bins first: the Rust importer tests load target/debug/libasst.so.
stage "cargo build (workspace, debug)" cargo build --workspace --locked
stage "scripts/build-fmu.sh (the release FMUs)" scripts/build-fmu.sh

stage "cargo test (workspace)" cargo test --workspace --locked
stage "cargo doc (workspace, no warning)" env RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked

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
