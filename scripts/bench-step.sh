#!/usr/bin/env bash
# The cost of one 1 ms step of the Figure 7 loading, in one run:
# - instructions counted by callgrind (stable on a noisy machine) as (3 runs - 1 run) / 10000, so
#   that start-up cancels, for the C exact-step prototype (../shared/anchors/exact_step.c), the
#   model loop (benches/model.rs `profile`: set_inputs + advance_to + outputs and the loop's own
#   loading; with `pre=1` the loading evaluated before the loop, the model's step alone) for
#   Figure 7, the damped tool (D_b = 2e4) and Figure 9 (K_b = 9.5e6), and the native
#   C-ABI host step (benches/fmu_step.rs: four fmi2SetReal, fmi2DoStep, ten Real and four Integer
#   outputs read), each with its ratio to the prototype;
# - nanoseconds per step, min and median of ROUNDS interleaved rounds (C, model, host in turn), each
#   round timing whole runs as blocks.
#   scripts/bench-step.sh [ROUNDS]       # needs valgrind and gcc; ROUNDS defaults to 7
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-7}
proto=../shared/anchors/exact_step.c
mkdir -p target/bench-step
gcc -O2 -o target/bench-step/exact_step "$proto" -lm
cargo build --release --locked --quiet --lib
cargo bench --locked --quiet --no-run --bench model --bench fmu_step 2> /dev/null
model=$(ls -t target/release/deps/model-* | grep -v '\.d$' | head -1)
host=$(ls -t target/release/deps/fmu_step-* | grep -v '\.d$' | head -1)

# Instructions collected by callgrind for one command.
count() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
per_step() { # command with N in place of the run count
    local one three
    one=$(count "${@/N/1}")
    three=$(count "${@/N/3}")
    echo $(((three - one) / 10000))
}
c=$(per_step target/bench-step/exact_step 1e-3 N)
m=$(per_step "$model" profile figure7 N)
mp=$(per_step "$model" profile figure7 N pre=1)
md=$(per_step "$model" profile figure7 N D_b=2e4)
m9=$(per_step "$model" profile figure9 N)
h=$(per_step "$host" target/release/libasst.so --runs N)

# Interleaved rounds of time: one figure per command per round.
c_ns=() m_ns=() h_ns=()
for ((r = 0; r < rounds; r++)); do
    c_ns+=("$(target/bench-step/exact_step 1e-3 21 | awk 'NR == 1 {print $5}')")
    m_ns+=("$("$model" profile figure7 20 | sed -n 's/.* \([0-9.]*\) ns per 0.001 s step.*/\1/p')")
    h_ns+=("$("$host" target/release/libasst.so --blocks 5 | sed -n 's/.*blocks: \([0-9.]*\) ns.*/\1/p')")
done
stats() { # min / median of the arguments
    printf '%s\n' "$@" | sort -g | awk '{v[NR] = $1} END {printf "%.1f / %.1f", v[1], v[int((NR + 1) / 2)]}'
}
row() { # name instructions ns...
    local name=$1 n=$2
    shift 2
    local ns="—"
    [[ $# -gt 0 ]] && ns=$(stats "$@")
    awk -v name="$name" -v n="$n" -v c="$c" -v ns="$ns" 'BEGIN { printf "| %s | %d | %.2f | %s |\n", name, n, n / c, ns }'
}
echo "| what | instructions per step | ratio to C | ns per step, min / median of $rounds rounds |"
echo "| --- | --- | --- | --- |"
row "C exact-step prototype (Figure 7 only)" "$c" "${c_ns[@]}"
row "model loop, Figure 7 (set_inputs + advance_to + outputs, with the loop's loading)" "$m" "${m_ns[@]}"
row "model step alone, Figure 7 (the loading evaluated before the loop: the target's measure)" "$mp"
row "model loop, damped (D_b = 2e4)" "$md"
row "model loop, Figure 9 (K_b = 9.5e6)" "$m9"
row "native host step (4 fmi2SetReal, fmi2DoStep, 10 + 4 outputs)" "$h" "${h_ns[@]}"
