#!/usr/bin/env bash
# The example of docs/sweeps.md: the P x K_b map of the largest stroke and of the time activated
# under the Section 4 loading (Figure 7's Table 2 otherwise), 64 x 64 runs of 5 s, with the paper's
# three pre-loads (Figure 8: 0.5e5, 1e5, 1.25e5 N) and two springs (Figures 7 and 9: 9.5e5,
# 9.5e6 N/m) marked. Writes out/sweep-example/ and the two maps into docs/.
#   scripts/sweep-example.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked --quiet -p asst-cli
out=out/sweep-example
marks=(--mark P=5e4,1e5,1.25e5 --mark K_b=9.5e5,9.5e6)
target/release/asst sweep figure7 --out "$out" \
    --grid P=2e4:1.6e5:64 --grid K_b=5e5:2e7:64:log
for metric in max_stroke t_activated; do
    target/release/asst map "$out" --metric "$metric" "${marks[@]}" --png "docs/sweep-$metric.png"
done
