#!/usr/bin/env bash
# Checks that a restructure changed no result: the CSV and events JSON that `asst run` writes for
# the five scenarios of Section 4, and the Figure 7 CSV through the packaged FMU (the README's
# first command), against the SHA-256 of the files main wrote before the workspace restructure
# (at 1af10ca). A change that is meant to alter results (rounding, physics) updates the
# list below in the same commit and says why.
# Updated: the Taylor series of a segment now serves to omega_max s = 1e-2 (was 1e-4),
# where it is more exact than the closed form; results move by rounding: events by at most
# 1.2e-14 s, dPhi by 9.5e-14 rad, and the agreement with the Taylor reference
# (crates/asst-model/tests/model/reference.rs) is the same or better in every scenario.
# Updated: the Taylor series is evaluated with its derivatives in one Horner pass (no
# table of scaled rows); x is bit for bit the same, its derivatives move by rounding: every CSV
# column by at most 2.6e-15 of its range (1.9e-15 through the FMU), events by at most 4.4e-16 s
# (compared at 83236df, whose FMU CSV was still the one before).
#   scripts/compare-outputs.sh          # builds what it needs; FMU part with --fmu
set -euo pipefail
cd "$(dirname "$0")/.."
expected=$(cat <<'LIST'
7c9d490790c35bedce19939d90123ee7287d7535f306561b03b5ad9d79182ec9  figure7.csv
9ceec51e1ed3e23fc7432420a81b9543bc3ade72ed3a9a37def19b544243945d  figure7_events.json
2bd5141b7d62c4775ac76c57a4fc76d934c818913413a28b21df4fecee65f807  figure8a.csv
11a654103b3f3419c5a5252e91481b5e14433ab7f99b3f2f9392a979ded63e4e  figure8a_events.json
7c9d490790c35bedce19939d90123ee7287d7535f306561b03b5ad9d79182ec9  figure8b.csv
9ceec51e1ed3e23fc7432420a81b9543bc3ade72ed3a9a37def19b544243945d  figure8b_events.json
85f1eee7405de6ae0c16e835c3d8a4631938ddf9d4325a4f95ce899f5e7fb1f1  figure8c.csv
8cc6224028238f1a3d1847207b06e10bb357894ae97af94222e11b11e3cd1b12  figure8c_events.json
d131cce9d6e135d99605159d4fac3680744ee9bc66c273a00e2827ae484060ce  figure9.csv
fd10a19bb07fb6f04f361f29744bb5173f28a360d74955db5db86f48ae9e9740  figure9_events.json
LIST
)
fmu_expected="fdcb33d31432f282ed3ebbd0ddccc3ffda77ae4307d6cc812fb5b69dbd42b740  figure7_fmu.csv"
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
