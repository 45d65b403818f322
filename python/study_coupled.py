"""The maps and tables of the coupled study (docs/study-coupled.md) from the sweeps that
scripts/study-coupled.sh runs: where the tool mitigates stick-slip on the 2-DOF pendulum and on
the distributed string, and with which pre-load P, spring K_b and friction model.

    python python/study_coupled.py OUT [--docs DIR] [--seconds S]

OUT holds one directory per sweep (sweep.csv, sweep.json) and the rigid baselines at the design
maps' operating point. The figures go to DIR (default OUT) as study-*.png; the tables are printed
as Markdown and written to OUT/summary.md.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import pathlib
import sys

import numpy as np

MEASURES = ("stick_fraction", "peak_bit_over_top", "TOB_swing", "T_drive_swing", "time_activated", "max_stroke")
ROOT = pathlib.Path(__file__).resolve().parents[1]
# The design maps' operating point: inside stick-slip for both strings (docs/study-coupled.md).
W_OB, OMEGA_TD = 5e4, 2.0


def read_sweep(d: pathlib.Path) -> tuple[list[str], dict]:
    """The swept names and the columns of DIR/sweep.csv (failed rows NaN)."""
    plan = json.loads((d / "sweep.json").read_text())
    names = [a["name"] for a in plan["grid"]] + [a["name"] for a in plan["random"]]
    with open(d / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for key in names + list(MEASURES):
        cols[key] = np.array([float(r[key]) if r["status"] == "ok" or key in names else math.nan for r in rows])
    cols["ok"] = np.array([r["status"] == "ok" for r in rows])
    return names, cols


def grid2(cols: dict, x: str, y: str, z: str):
    """z on the grid of x (across) and y (up): the sorted axis values and z[iy, ix]."""
    xs, ys = np.unique(cols[x]), np.unique(cols[y])
    out = np.full((len(ys), len(xs)), math.nan)
    for xv, yv, zv in zip(cols[x], cols[y], cols[z]):
        out[np.searchsorted(ys, yv), np.searchsorted(xs, xv)] = zv
    return xs, ys, out


def ssp_parameters() -> dict:
    """The SSP's parameter sets: {component: {name: value}}."""
    import zipfile
    import xml.etree.ElementTree as ET

    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
    with zipfile.ZipFile(ROOT / "fmu" / "DrillingSystem.ssp") as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    out = {}
    for comp in root.iterfind("ssd:System/ssd:Elements/ssd:Component", ns):
        values = {}
        for p in comp.iterfind(".//ssv:Parameter", ns):
            v = next(iter(p))
            values[p.get("name")] = float(v.get("value"))
        out[comp.get("name")] = values
    return out


def omega_h(w: np.ndarray, p: dict) -> np.ndarray:
    """The speed below which steady sliding of the rigid pendulum is unstable (docs/coupling.md,
    "Steady sliding and its switch at Omega_H"): (v_f / gamma_b) ln(gamma_b W R_b (mu_sb - mu_cb) /
    (v_f (c_t + c_b))), from the defaults of the FMUs' Karnopp law and the pendulum's c_t."""
    # The FMUs' defaults (crates/bitrock-model/src/params.rs, crates/drillstring-model/src/params.rs).
    r_b, mu_sb, mu_cb, gamma_b, v_f, c_b, c_t = 0.155575, 0.8, 0.5, 0.9, 1.0, 50.0, 172.3067
    c_b = p["rock"].get("c_b", c_b)
    return (v_f / gamma_b) * np.log(gamma_b * w * r_b * (mu_sb - mu_cb) / (v_f * (c_t + c_b)))


def operating_figure(case: str, rigid: dict, tool: dict, path: pathlib.Path, params: dict):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(16, 9), sharex=True, sharey=True)
    for row, (measure, label, cmap) in enumerate((("stick_fraction", "stick fraction", "viridis"),
                                                  ("peak_bit_over_top", "peak bit speed / top-drive speed", "magma"))):
        xs, ys, zr = grid2(rigid, "rock.W_ob", "string.omega_td", measure)
        _, _, zt = grid2(tool, "rock.W_ob", "string.omega_td", measure)
        lo, hi = np.nanmin([zr, zt]), np.nanmax([zr, zt])
        for col, (z, title) in enumerate(((zr, "rigid tool"), (zt, "with the tool (P = 40 kN, the rest Table 2)"))):
            ax = axes[row, col]
            m = ax.pcolormesh(xs / 1e3, ys, z, shading="nearest", cmap=cmap, vmin=lo, vmax=hi)
            fig.colorbar(m, ax=ax, label=label)
            ax.set_title(f"{case}, {title}: {label}", fontsize=10)
        d = zt - zr
        lim = np.nanmax(np.abs(d)) or 1.0
        ax = axes[row, 2]
        m = ax.pcolormesh(xs / 1e3, ys, d, shading="nearest", cmap="RdBu_r", vmin=-lim, vmax=lim)
        fig.colorbar(m, ax=ax, label=f"{label}: tool - rigid")
        ax.set_title(f"{case}: tool - rigid (blue: the tool lowers it)", fontsize=10)
        for ax in axes[row]:
            # The stick-slip boundary of the rigid string: where its stick fraction reaches 2 %.
            _, _, s = grid2(rigid, "rock.W_ob", "string.omega_td", "stick_fraction")
            if np.nanmax(s) > 0.02 > np.nanmin(s):
                ax.contour(xs / 1e3, ys, s, levels=[0.02], colors="white", linewidths=1.5, linestyles="--")
            if case == "pendulum":
                w = np.linspace(xs[0], xs[-1], 100)
                ax.plot(w / 1e3, omega_h(w, params), color="orange", lw=1.5, label="Omega_H (linear stability)")
    if case == "pendulum":
        axes[0, 0].legend(loc="upper left", fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("weight on bit W_ob [kN]")
    for ax in axes[:, 0]:
        ax.set_ylabel("top-drive speed [rad/s]")
    fig.suptitle(f"Stick-slip of the {case} string with and without the tool (dashed white: the rigid "
                 "string's stick-slip boundary, stick fraction 2 %)", fontsize=12)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def design_figure(case: str, design: dict, base: dict, path: pathlib.Path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(13, 9), sharex=True, sharey=True)
    for col, (fm, name) in enumerate(((0.0, "the paper's friction"), (1.0, "the screw model"))):
        sel = {k: v[design["tool.friction_model"] == fm] for k, v in design.items()}
        for row, (measure, label) in enumerate((("stick_fraction", "stick fraction"),
                                                ("peak_bit_over_top", "peak bit speed / top"))):
            xs, ys, z = grid2(sel, "tool.P", "tool.K_b", measure)
            rel = z / base[measure] - 1.0
            lim = np.nanmax(np.abs(rel)) or 1.0
            ax = axes[row, col]
            m = ax.pcolormesh(xs / 1e3, ys, 100 * rel, shading="nearest", cmap="RdBu_r", vmin=-100 * lim, vmax=100 * lim)
            fig.colorbar(m, ax=ax, label=f"{label} against the rigid tool [%]")
            ax.set_yscale("log")
            ax.plot([100], [9.5e5], "k*", ms=12, label="Table 2 (P = 100 kN, K_b = 950 kN/m)")
            ax.set_title(f"{case}, {name}: {label}, {base[measure]:.3g} rigid", fontsize=10)
    axes[0, 0].legend(loc="lower right", fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("pre-load P [kN]")
    for ax in axes[:, 0]:
        ax.set_ylabel("spring K_b [N/m]")
    fig.suptitle(f"The tool's settings on the {case} string at W_ob = {W_OB / 1e3:g} kN, {OMEGA_TD:g} rad/s "
                 "(blue: better than rigid)", fontsize=12)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def best_rows(design: dict, base: dict, k: int = 5) -> list[str]:
    """The k settings that lower the stick fraction most, as Markdown rows."""
    order = np.argsort(np.where(design["ok"], design["stick_fraction"], np.inf))[:k]
    rows = []
    for i in order:
        rows.append("| {:.0f} | {:.3g} | {} | {:.3f} ({:+.0%}) | {:.3f} ({:+.0%}) | {:.0f} ({:+.0%}) | {:.2f} | {:.1f} |".format(
            design["tool.P"][i] / 1e3, design["tool.K_b"][i], "screw" if design["tool.friction_model"][i] else "paper",
            design["stick_fraction"][i], design["stick_fraction"][i] / base["stick_fraction"] - 1,
            design["peak_bit_over_top"][i], design["peak_bit_over_top"][i] / base["peak_bit_over_top"] - 1,
            design["TOB_swing"][i], design["TOB_swing"][i] / base["TOB_swing"] - 1,
            design["time_activated"][i], 1e3 * design["max_stroke"][i]))
    return rows


def broad_summary(broad: dict, rigid: dict) -> list[str]:
    """Over the broad design: at each operating point the best setting against the rigid string
    there, and how often the tool helps, does nothing or hurts."""
    key = lambda w, o: (round(w), round(o, 6))  # noqa: E731
    base = {key(w, o): (s, p) for w, o, s, p in zip(rigid["rock.W_ob"], rigid["string.omega_td"],
                                                   rigid["stick_fraction"], rigid["peak_bit_over_top"])}
    points = {}
    for i in range(len(broad["ok"])):
        if not broad["ok"][i]:
            continue
        k = key(broad["rock.W_ob"][i], broad["string.omega_td"][i])
        if k not in base:
            continue
        s0, p0 = base[k]
        points.setdefault(k, []).append((broad["stick_fraction"][i] - s0, broad["peak_bit_over_top"][i] / p0 - 1, i))
    slipping = [k for k in points if base[k][0] > 0.02]
    helps = [k for k in slipping if min(d for d, _, _ in points[k]) < -0.1 * base[k][0]]
    lines = [f"Operating points of the broad design: {len(points)}, in stick-slip (rigid stick fraction > 2 %): "
             f"{len(slipping)}; where some setting lowers the stick fraction by more than 10 % of the rigid value: "
             f"{len(helps)}."]
    total = sum(len(v) for v in points.values())
    worse = sum(1 for k in slipping for d, _, _ in points[k] if d > 0.1 * base[k][0])
    lines.append(f"Of the {sum(len(points[k]) for k in slipping)} runs at those points, {worse} raise the stick "
                 f"fraction by more than 10 % ({total} runs in all).")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=pathlib.Path)
    ap.add_argument("--docs", type=pathlib.Path, help="where the figures go (default OUT)")
    ap.add_argument("--seconds", type=float, help="how long the sweeps took, for the summary")
    a = ap.parse_args(argv)
    figs = a.docs or a.out
    figs.mkdir(parents=True, exist_ok=True)
    params = ssp_parameters()
    summary = []
    runs = 0
    for case in ("pendulum", "distributed"):
        d = {name: a.out / f"{case}-{name}" for name in ("rigid", "tool", "design")}
        if not all((p / "sweep.csv").is_file() for p in d.values()):
            print(f"error: {a.out} lacks the {case} sweeps (scripts/study-coupled.sh runs them)", file=sys.stderr)
            return 2
        (_, rigid), (_, tool), (_, design) = (read_sweep(p) for p in d.values())
        runs += sum(len(c["ok"]) for c in (rigid, tool, design))
        operating_figure(case, rigid, tool, figs / f"study-{case}-operating.png", params)
        # The rigid string at the design's operating point.
        with open(a.out / f"{case}-baseline" / "metrics.csv") as f:
            names, values = (line.strip().split(",") for line in f)
        base = dict(zip(names, map(float, values)))
        runs += 1
        at = (W_OB, OMEGA_TD)
        design_figure(case, design, base, figs / f"study-{case}-design.png")
        summary += [f"### {case}", "",
                    f"Rigid at W_ob = {at[0] / 1e3:g} kN, {at[1]:g} rad/s: stick fraction {base['stick_fraction']:.3f}, "
                    f"peak {base['peak_bit_over_top']:.3f}, TOB swing {base['TOB_swing']:.0f} N m.", "",
                    "| P [kN] | K_b [N/m] | friction | stick fraction | peak / top | TOB swing [N m] | time activated | largest stroke [mm] |",
                    "| --- | --- | --- | --- | --- | --- | --- | --- |", *best_rows(design, base), ""]
        if case == "pendulum" and (a.out / "pendulum-broad" / "sweep.csv").is_file():
            (_, broad), (_, broad_rigid) = read_sweep(a.out / "pendulum-broad"), read_sweep(a.out / "pendulum-broad-rigid")
            runs += len(broad["ok"]) + len(broad_rigid["ok"])
            summary += broad_summary(broad, broad_rigid) + [""]
    took = f" in {a.seconds / 3600:.2f} h" if a.seconds else ""
    summary.insert(0, f"{runs} coupled runs{took}.\n")
    text = "\n".join(summary) + "\n"
    (a.out / "summary.md").write_text(text)
    print(text)
    print(f"wrote {figs}/study-*.png and {a.out / 'summary.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
