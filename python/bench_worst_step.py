"""The slowest single fmi2DoStep the bound on work allows (docs/fmu.md, "Bounded work per call").

Prints the wall time of one long step in cases that push each bound: the cap on events (a long
step of a tool that keeps switching), the cap on cells (a long scan at rest and activated), at
Table 2 and at the fastest tool the parameters allow. A benchmark: it prints figures, asserts
nothing. Run: .venv/bin/python python/bench_worst_step.py [fmu/ASST.fmu]
"""

import sys
import time

from asst_fmu import Model
from asst_oracle import TABLE2

FASTEST = dict(M_b=1.0, I_b=0.1, K_b=2.11e11)  # omega_n = 0.95e5 rad/s, just below MAX_OMEGA_N
CASES = [
    ("Table 2, switching, one step of 1e4 s (event cap)", {}, 1e4, 9e3),
    ("Table 2, at rest, one step of 1.6e4 s (253 000 cells)", {}, 1.6e4, 2e3),
    ("Table 2, activated, one step of 1.6e4 s (cells, events)", {}, 1.6e4, 9e3),
    ("fastest tool, switching, one step of 1 s (event cap)", FASTEST, 1.0, 9e3),
    ("fastest tool, at rest, one step of 1 s (242 000 cells)", FASTEST, 1.0, 0.0),
    ("fastest tool, one step of 100 s (refused before any work)", FASTEST, 100.0, 9e3),
    ("Table 2, the paper's 5 s in one step", {}, 5.0, 8e3),
]


def main(path="fmu/ASST.fmu"):
    with Model(path) as model:
        worst_steps(model)


def worst_steps(model):
    for name, params, h, t_b in CASES:
        inst = model.instance("worst")
        inst.start(dict(TABLE2, **params), 0.0, None, {"Phi_t": (0.0,), "U_t": (0.0,), "W_b": (8e4,), "T_b": (t_b,)})
        best = float("inf")
        for _ in range(3):
            s = inst.fmu.getFMUstate()
            t0 = time.perf_counter()
            try:
                inst.step(0.0, h)
                result = "done"
            except Exception:
                result = "refused (fmi2Error)"
            best = min(best, time.perf_counter() - t0)
            inst.fmu.setFMUstate(s)
            inst.fmu.freeFMUstate(s)
        print(f"{name:60s} {result:20s} {1e3 * best:8.2f} ms")
        inst.fmu.freeInstance()


if __name__ == "__main__":
    main(*sys.argv[1:])
