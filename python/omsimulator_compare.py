"""An OMSimulator result of fmu/DrillingSystem.ssp against the masters of python/drilling_system.py
(docs/importers.md): the recorded columns of `drilling_system.RECORD`, the largest difference over
the run relative to each column's range.

    OMSimulator --stopTime=10 --stepSize=1e-3 [--inputExtrapolation=true] --resultFile=r.mat fmu/DrillingSystem.ssp
    python python/omsimulator_compare.py r.mat --t-end 10 --scheme gauss-seidel-values

OMSimulator writes a MAT v4 file (the layout of OpenModelica's results: the matrices name,
description, dataInfo, data_1 and data_2) with every signal at t = 0 and twice after each step:
before its master passes the outputs on and after. The first of the two is what the Jacobi master
and libcosim record, the second what the Gauss-Seidel masters do. Its last step, from its summed
time 10 - 1.03e-13 s to 10 s, is left out (the masters take n steps of h); its final values are
printed beside the masters'.
"""

from __future__ import annotations

import argparse
import struct
import sys
from dataclasses import replace

import numpy as np

import drilling_system as ds

# The element types of a MAT v4 matrix, by the third digit of its type code.
MAT4_TYPES = {0: "<f8", 1: "<f4", 2: "<i4", 3: "<i2", 4: "<u2", 5: "u1"}


def mat4(path) -> dict:
    """The matrices of a little-endian MAT v4 file, by name: arrays (column-major in the file),
    text matrices as lists of their columns' strings."""
    data = open(path, "rb").read()
    out, pos = {}, 0
    while pos < len(data):
        code, rows, cols, _, namelen = struct.unpack_from("<5i", data, pos)
        pos += 20
        name = data[pos:pos + namelen].rstrip(b"\0").decode()
        pos += namelen
        dtype = np.dtype(MAT4_TYPES[(code // 10) % 10])
        values = np.frombuffer(data, dtype=dtype, count=rows * cols, offset=pos).reshape((cols, rows)).T
        pos += dtype.itemsize * rows * cols
        if code % 10 == 1:
            values = ["".join(map(chr, values[:, j])).rstrip("\0 ") for j in range(cols)]
        out[name] = values
    return out


def signals(path) -> dict:
    """Every signal of an OpenModelica-style result file over its time points, by name."""
    m = mat4(path)
    info, data = m["dataInfo"], {1: m["data_1"], 2: m["data_2"]}
    out = {}
    for j, name in enumerate(m["name"]):
        block, index = int(info[0, j]), int(info[1, j])
        block = 2 if block == 0 else block  # the time
        out[name] = np.sign(index) * np.asarray(data[block][abs(index) - 1, :], dtype=float)
    return out


def compare(path, t_end: float, scheme: str, prefix: str = "DrillingSystem.DrillingSystem") -> dict:
    """The largest |OMSimulator - master| over each recorded column, relative to its range."""
    s = signals(path)
    case = replace(ds.CASES["pendulum"], t_end=t_end)
    n = int(round(t_end / case.h))
    t = s["time"]
    if not np.allclose(t[1:2 * n + 1:2], np.arange(1, n + 1) * case.h, rtol=0, atol=1e-9):
        raise ValueError(f"{path}: not two rows per step of {case.h} s up to {t_end} s")
    ref = ds.run_fmpy(case, scheme)
    first = 1 if scheme == "jacobi" else 2
    out = {}
    for comp, var, col in ds.RECORD:
        oms = s[f"{prefix}.{comp}.{var}"]
        master = ref[col][1:]
        out[col] = float(np.max(np.abs(oms[first:2 * n + 1:2] - master)) / (np.ptp(master) or 1.0))
        print(f"{comp + '.' + var:>18} ({col:>9}): max |difference| / range {out[col]:.2e}; "
              f"final OMSimulator {oms[-1]!r}, master {master[-1]!r}")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("result", help="OMSimulator's result file (.mat)")
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--scheme", default="gauss-seidel-values",
                    choices=["jacobi", "gauss-seidel", "gauss-seidel-values", "gauss-seidel-extrapolation"])
    a = ap.parse_args(argv)
    worst = max(compare(a.result, a.t_end, a.scheme).values())
    print(f"largest difference relative to its column's range: {worst:.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
