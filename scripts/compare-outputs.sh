#!/usr/bin/env bash
# Checks that a restructure changed no result: the CSV and events JSON that `asst run` writes for
# the five scenarios of Section 4, and the Figure 7 CSV through the packaged FMU (the README's
# first command), against the SHA-256 of the files main wrote before the workspace restructure
# (issue 8, at 1af10ca). A change that is meant to alter results (rounding, physics) updates the
# list below in the same commit and says why.
# Updated (issue 12): the Taylor series of a segment now serves to omega_max s = 1e-2 (was 1e-4),
# where it is more exact than the closed form; results move by rounding: events by at most
# 1.2e-14 s, dPhi by 9.5e-14 rad, and the agreement with the Taylor reference
# (tests/model_reference.rs) is the same or better in every scenario.
#   scripts/compare-outputs.sh          # builds what it needs; FMU part with --fmu
set -euo pipefail
cd "$(dirname "$0")/.."
expected=$(cat <<'LIST'
942939664540390cf6970c059914305228a5ca12c340d840aa41579382085e55  figure7.csv
336fa2b8bd862ac1234196f92fdb2abaa5c594a88c1b7309c1242b339460567a  figure7_events.json
31dbb620ca3c7b2127e6b6447f82350a0eda3f5e143536f5ad6211fa0d0a4966  figure8a.csv
1aea63e254d059bb662d4deea6f1444e056121266804ff57d26c6ac524c3614e  figure8a_events.json
942939664540390cf6970c059914305228a5ca12c340d840aa41579382085e55  figure8b.csv
336fa2b8bd862ac1234196f92fdb2abaa5c594a88c1b7309c1242b339460567a  figure8b_events.json
95db847d711e5e924eb7e192284cbc0f2fd0b18962e3deaf947bb93c582d7959  figure8c.csv
22ff9230669ecf6c217b0352cee8e7b7ee7001f2094fd9701e1f2ca0580ac523  figure8c_events.json
538597e6aee888a62150a653f83d65a5d8a48ac5fd8043235e59effc7c47acd7  figure9.csv
5449ff569927cd76005ef3514aa64c776d196b67d17181004a874f128a8116d1  figure9_events.json
LIST
)
fmu_expected="ef614d8df78f22ae0c6ac790b7244932908b7e53d1b735f8007115e50eda21a9  figure7_fmu.csv"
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
