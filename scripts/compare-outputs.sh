#!/usr/bin/env bash
# Checks that a restructure changed no result: the CSV and events JSON that `asst run` writes for
# the five scenarios of Section 4, and the Figure 7 CSV through the packaged FMU (the README's
# first command), against the SHA-256 of the files main wrote before the workspace restructure
# (issue 8, at 1af10ca). A change that is meant to alter results (rounding, physics) updates the
# list below in the same commit and says why.
#   scripts/compare-outputs.sh          # builds what it needs; FMU part with --fmu
set -euo pipefail
cd "$(dirname "$0")/.."
expected=$(cat <<'LIST'
54e6e3242ca434c352540d26d6d63c280c7fd66a2f0abf897a0b9c5af3d136ea  figure7.csv
486d0696d8e950f77e54684934ea0effe08c4bd866c776431548e39f0946923e  figure7_events.json
695d7f532456ef6192507fecfd95a79e8794ed89b10fcf1fa451c24ae8845499  figure8a.csv
d3fc423110a262d9a6ee9f58da806ce8bd3be3a25174a4f9c90af529bf34f074  figure8a_events.json
54e6e3242ca434c352540d26d6d63c280c7fd66a2f0abf897a0b9c5af3d136ea  figure8b.csv
486d0696d8e950f77e54684934ea0effe08c4bd866c776431548e39f0946923e  figure8b_events.json
f3539cdfb7d1b96d399e6846267fbdeaa4e489441d9666203469c695d4a77ebf  figure8c.csv
f60a36248a715a20b2e15021a245818be0fae307114ecffc4986017c523e6af4  figure8c_events.json
0c327939545093d2c3035955ec5601ce79c9828c467079e4d4bd84a726e9fb6c  figure9.csv
033c48ae3f9fb1c6797733cbb22dfeec3133038254fed60fedb347ccaf532274  figure9_events.json
LIST
)
fmu_expected="19f830788c14e08df523038608d7b989799d8eabc043cabed8bf52218dd8a357  figure7_fmu.csv"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cargo build --release --locked --quiet -p asst-cli --bin asst
for s in figure7 figure8a figure8b figure8c figure9; do
    target/release/asst run "$s" --out "$out" --no-plots > /dev/null
done
status=0
(cd "$out" && sha256sum --quiet -c - <<< "$expected") || status=1
if [[ ${1:-} == --fmu ]]; then
    scripts/build-fmu.sh > /dev/null
    .venv/bin/python python/run_scenario.py figure7 --fmu fmu/ASST.fmu --out "$out" > /dev/null
    (cd "$out" && sha256sum --quiet -c - <<< "$fmu_expected") || status=1
fi
if [[ $status -eq 0 ]]; then
    echo "all outputs are byte-identical to those before the restructure"
fi
exit $status
