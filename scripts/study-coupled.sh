#!/usr/bin/env bash
# The coupled study of docs/study-coupled.md: where the tool mitigates stick-slip and with which
# settings, from coupled sweeps of fmu/DrillingSystem.ssp under the project's master
# (`asst sweep --ssp`, resumable: the same command continues an interrupted study), then the maps
# and tables (python/study_coupled.py).
#
#   scripts/study-coupled.sh [--quick] [OUT]     # OUT defaults to out/study (out/study-quick)
#
# The designs (each a grid; the rigid tool is P = 1e9 N, which it never beats):
#   pendulum-rigid, pendulum-tool   rock.W_ob x string.omega_td, the 2-DOF string (operating map)
#   pendulum-design                 tool.P x tool.K_b x tool.friction_model at W_ob = 50 kN, 2 rad/s
#   pendulum-broad (and -rigid)     W_ob x omega_td x P x K_b x friction_model (and the rigid string)
#   distributed-rigid, -tool        W_ob x omega_td, 1000 m of pipe over 200 m of collars (N = 20)
#   distributed-design              P x K_b x friction_model at 50 kN, 2 rad/s
# --quick runs each design on a coarse grid and short runs (a check of the pipeline, minutes).
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0
if [[ ${1:-} == --quick ]]; then
    quick=1
    shift
fi
out=out/study
[[ $quick == 1 ]] && out=out/study-quick
out=${1:-$out}
ssp=fmu/DrillingSystem.ssp
[[ -f $ssp ]] || { echo "error: $ssp is missing: build it with scripts/build-fmu.sh" >&2; exit 2; }
cargo build --release --locked --quiet -p asst-cli
asst=target/release/asst
scripts/setup-venv.sh

# The distributed string's lowest element, which the tool's stops resolve their impacts against.
read -r i_low m_low < <(.venv/bin/python -c '
import drilling_system as ds
from dataclasses import replace
start = ds.initial_values(ds.CASES["distributed"])
print(start["tool"]["I_t"], start["tool"]["M_t"])')

if [[ $quick == 1 ]]; then
    n_op=(5 5) n_design=(5 5) n_broad=(3 3 3 3) t_pend=20 t_dist=10
else
    n_op=(17 19) n_design=(23 23) n_broad=(7 7 9 9) t_pend=40 t_dist=40
fi
rigid=(--set tool.P=1e9)
distributed=(--set string.model=2 --set string.N=20 --set tool.I_t="$i_low" --set tool.M_t="$m_low" --h 2.5e-4)

started=$(date +%s)
sweep() { # name args...
    local name=$1
    shift
    echo "== $name"
    "$asst" sweep --ssp "$ssp" --out "$out/$name" "$@" || [[ $? == 1 ]] # exit 1: some points failed, their rows say why
}
op=(--grid "rock.W_ob=2e4:1e5:${n_op[0]}" --grid "string.omega_td=0.5:5:${n_op[1]}")
design=(--grid "tool.P=1e4:1.2e5:${n_design[0]}" --grid "tool.K_b=1e5:1e7:${n_design[1]}:log" --grid tool.friction_model=0:1:2)
sweep pendulum-rigid "${op[@]}" "${rigid[@]}" --t-end "$t_pend"
sweep pendulum-tool "${op[@]}" --t-end "$t_pend"
sweep pendulum-design "${design[@]}" --t-end "$t_pend"
broad=(--grid "rock.W_ob=3e4:9e4:${n_broad[0]}" --grid "string.omega_td=1:4:${n_broad[1]}")
sweep pendulum-broad "${broad[@]}" --grid "tool.P=2e4:1e5:${n_broad[2]}" --grid "tool.K_b=3e5:3e6:${n_broad[3]}:log" \
    --grid tool.friction_model=0:1:2 --t-end "$t_pend"
sweep pendulum-broad-rigid "${broad[@]}" "${rigid[@]}" --t-end "$t_pend"
dop=(--grid "rock.W_ob=2e4:1e5:$(((n_op[0] + 1) / 2))" --grid "string.omega_td=0.5:5:$(((n_op[1] + 1) / 2))")
ddesign=(--grid "tool.P=1e4:1.2e5:$(((n_design[0] + 1) / 2))" --grid "tool.K_b=1e5:1e7:$(((n_design[1] + 1) / 2)):log" --grid tool.friction_model=0:1:2)
sweep distributed-rigid "${dop[@]}" "${rigid[@]}" "${distributed[@]}" --t-end "$t_dist"
sweep distributed-tool "${dop[@]}" "${distributed[@]}" --t-end "$t_dist"
sweep distributed-design "${ddesign[@]}" "${distributed[@]}" --t-end "$t_dist"
# The rigid string at the design maps' operating point (python/study_coupled.py's W_OB, OMEGA_TD).
at=(--set rock.W_ob=5e4 --set string.omega_td=2)
"$asst" couple "$ssp" --out "$out/pendulum-baseline" "${at[@]}" "${rigid[@]}" --t-end "$t_pend"
"$asst" couple "$ssp" --out "$out/distributed-baseline" "${at[@]}" "${rigid[@]}" "${distributed[@]}" --t-end "$t_dist"
elapsed=$(($(date +%s) - started))
echo "sweeps done in ${elapsed} s"
.venv/bin/python python/study_coupled.py "$out" --seconds "$elapsed" $([[ $quick == 1 ]] || echo --docs docs)
