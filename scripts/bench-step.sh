#!/usr/bin/env bash
# The cost of one 1 ms step of the Figure 7 loading, in instructions (callgrind, stable on a noisy
# machine) and in nanoseconds, for the C exact-step prototype (../shared/anchors/exact_step.c),
# the model loop (benches/model.rs `profile`: set_inputs + advance_to + outputs and the loop's own
# loading) and the native C-ABI host step (benches/fmu_step.rs: four fmi2SetReal, fmi2DoStep, ten
# Real and four Integer outputs read), each as (3 runs - 1 run) / 10000 so that start-up cancels,
# with the ratio to the prototype measured in the same run (issue 10).
#   scripts/bench-step.sh            # needs valgrind and gcc
set -euo pipefail
cd "$(dirname "$0")/.."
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
h=$(per_step "$host" target/release/libasst.so --runs N)
c_ns=$(target/bench-step/exact_step 1e-3 21 | awk '{print $5}')
m_ns=$("$model" profile figure7 20 | sed -n 's/.* \([0-9.]*\) ns per 1 ms step.*/\1/p')
h_ns=$("$host" target/release/libasst.so | sed -n 's/.*14 outputs: *\([0-9.]*\) ns.*/\1/p' | head -1)
echo "| what | instructions per step | ratio to C | ns per step (median) |"
echo "| --- | --- | --- | --- |"
echo "| C exact-step prototype | $c | 1.00 | ${c_ns:-?} |"
awk -v m="$m" -v c="$c" -v ns="${m_ns:-?}" 'BEGIN { printf "| model loop (set_inputs + advance_to + outputs, with the loop'"'"'s inputs_at) | %d | %.2f | %s |\n", m, m / c, ns }'
awk -v h="$h" -v c="$c" -v ns="${h_ns:-?}" 'BEGIN { printf "| native host step (4 fmi2SetReal, fmi2DoStep, 10 + 4 outputs) | %d | %.2f | %s |\n", h, h / c, ns }'
