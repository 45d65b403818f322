#!/usr/bin/env bash
# How the cost of the model grows with the work (docs/benchmarks.md): instructions per
# step and per simulated second of the model loop (benches/model.rs `profile ... pre=1`: set_inputs
# + advance_to + outputs, the loading evaluated before the loop), counted by callgrind as
# (2 runs - 1 run) / steps, against the communication step, the spring stiffness K_b (the natural
# frequency) and the number of events per step.
#   scripts/bench-cost.sh          # needs valgrind
set -euo pipefail
cd "$(dirname "$0")/.."
cargo bench --locked --quiet --no-run --bench model 2> /dev/null
model=$(ls -t target/release/deps/model-* | grep -v '\.d$' | head -1)

count() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
# One row: scenario, extra settings; prints steps, events per run, instructions per step and per
# simulated second (the scenarios run 5 s).
measure() {
    local scenario=$1
    shift
    local info one two steps events
    info=$("$model" profile "$scenario" 1 pre=1 "$@")
    steps=$(sed -n 's/.* \([0-9]*\) steps per run.*/\1/p' <<< "$info")
    events=$(sed -n 's/.* \([0-9]*\) events per run.*/\1/p' <<< "$info")
    one=$(count "$model" profile "$scenario" 1 pre=1 "$@")
    two=$(count "$model" profile "$scenario" 2 pre=1 "$@")
    awk -v d=$((two - one)) -v n="$steps" -v e="$events" 'BEGIN {
        printf "%d | %d | %.3g | %.0f | %.3g", n, e, e / n, d / n, d / 5 }'
}
echo "Figure 7 (Table 2), against the communication step:"
echo
echo "| step [s] | steps | events | events per step | instructions per step | instructions per simulated second |"
echo "| --- | --- | --- | --- | --- | --- |"
for dt in 1e-5 1e-4 1e-3 1e-2 1e-1; do
    echo "| $dt | $(measure figure7 dt=$dt) |"
done
echo
echo "1 ms steps, against the spring stiffness (natural frequency omega_n = sqrt(K_b alpha r_i / M_eq)):"
echo
echo "| K_b [N/m] | steps | events | events per step | instructions per step | instructions per simulated second |"
echo "| --- | --- | --- | --- | --- | --- |"
for k in 9.5e4 9.5e5 9.5e6 9.5e7 9.5e8; do
    echo "| $k | $(measure figure7 K_b=$k) |"
done
echo
echo "Figure 9 (K_b = 9.5e6, three sub-cycles per period), against the events per step:"
echo
echo "| step [s] | steps | events | events per step | instructions per step | instructions per simulated second |"
echo "| --- | --- | --- | --- | --- | --- |"
for dt in 1e-3 1e-2 5e-2 1e-1 5e-1; do
    echo "| $dt | $(measure figure9 dt=$dt) |"
done
