"""Writes fmu/documentation/index.html from modelDescription.xml and a Figure 7 run.

The variable tables are generated from the XML that the FMU ships (itself generated from the
crate's one variable table), so the page cannot drift from the binary. The Figure 7 plot is the
model library's exact solution as `asst run figure7` plots it (the README's docs/figure7.png),
embedded as a PNG. The page is generated at packaging time (scripts/build-fmu.sh), not committed.

usage: python python/gen_docs.py [--xml modelDescription/modelDescription.xml] [--out fmu/documentation]
"""

from __future__ import annotations

import argparse
import base64
import html
import math
import pathlib
import re
import subprocess
import tempfile
import xml.etree.ElementTree as ET

ROOT = pathlib.Path(__file__).resolve().parents[1]

CAUSALITY_ORDER = ["input", "output", "parameter", "calculatedParameter", "local", "independent"]
SECTION_TITLES = {
    "input": "Inputs",
    "output": "Outputs",
    "parameter": "Parameters",
    "calculatedParameter": "Calculated parameters",
    "local": "Local variables",
    "independent": "Independent variable",
}


def variables(xml_path) -> tuple[dict, list[dict]]:
    """The model's attributes and its variables with name, vr, causality, variability, type, unit."""
    root = ET.parse(xml_path).getroot()
    units = {}
    for st in root.iterfind("TypeDefinitions/SimpleType"):
        for child in st:
            if child.get("unit"):
                units[st.get("name")] = child.get("unit")
    out = []
    for sv in root.iterfind("ModelVariables/ScalarVariable"):
        typ = next(iter(sv))
        unit = typ.get("unit") or units.get(typ.get("declaredType") or "", "")
        out.append(
            dict(
                name=sv.get("name"),
                vr=sv.get("valueReference"),
                causality=sv.get("causality", "local"),
                variability=sv.get("variability", "continuous"),
                type=typ.tag,
                unit=unit,
                start=typ.get("start", ""),
                min=typ.get("min", ""),
                max=typ.get("max", ""),
                description=sv.get("description", ""),
            )
        )
    attrs = dict(root.attrib)
    de = root.find("DefaultExperiment")
    attrs["experiment"] = dict(de.attrib) if de is not None else {}
    return attrs, out


def figure7_png() -> bytes:
    """The Figure 7 plot as `asst run figure7` draws it: the same file as docs/figure7.png."""
    # The model library's command line, built from these sources (debug: same IEEE results).
    subprocess.run(
        ["cargo", "build", "--locked", "--quiet", "-p", "asst-cli", "--bin", "asst"], check=True, cwd=ROOT, timeout=1800
    )
    cmd = [str(ROOT / "target" / "debug" / "asst")]
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(cmd + ["run", "figure7", "--out", tmp], check=True, cwd=ROOT, timeout=600, stdout=subprocess.DEVNULL)
        return (pathlib.Path(tmp) / "figure7.png").read_bytes()


NUMBER = r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?"


def _number(text: str) -> str:
    """A bound as a reader writes it: 0 rather than 0.0, pi/2 rather than 1.5707963267948966."""
    x = float(text)
    if math.isclose(x, math.pi / 2, rel_tol=1e-15):
        return "\u03c0/2"
    return f"{x:g}"


def range_text(v: dict) -> str:
    """The values a variable takes, in interval notation: the XML's min and max, open where the
    description says the bound is strict ("> 0", "< pi/2") or bounded by another parameter
    ("atan(mu) < theta"); Integers by their values."""
    lo, hi, desc, name = v["min"], v["max"], v["description"], v["name"]
    if not lo and not hi:
        return ""
    if v["type"] == "Integer" and lo and hi and int(hi) - int(lo) <= 3:
        return " or ".join(str(k) for k in range(int(lo), int(hi) + 1)).replace(" or ", ", ", int(hi) - int(lo) - 1)

    def strict(op: str, bound: str) -> bool:
        # Said of the variable: "..., > 0" closing the description, or "theta < pi/2".
        for m in re.finditer(rf"(?:,\s*|\b{re.escape(name)}\s*){op}(?!=)\s*({NUMBER}|pi/2)", desc):
            value = math.pi / 2 if m.group(1) == "pi/2" else float(m.group(1))
            if math.isclose(value, float(bound), rel_tol=1e-15, abs_tol=0.0):
                return True
        return False

    relation = re.search(rf"([\w()/.]+)\s*<\s*{re.escape(name)}\b", desc)
    if relation:
        left = f"({html.escape(relation.group(1))}"
    elif lo:
        left = ("(" if strict(">", lo) else "[") + _number(lo)
    else:
        left = "(-\u221e"
    if hi:
        right = _number(hi) + (")" if strict("<", hi) else "]")
    else:
        right = "\u221e)"
    return f"{left}, {right}"


def table(vars_: list[dict]) -> str:
    rows = []
    for v in vars_:
        rng = range_text(v)
        rows.append(
            "<tr>"
            f"<td><code>{html.escape(v['name'])}</code></td><td>{v['vr']}</td>"
            f"<td>{html.escape(v['causality'])}</td><td>{html.escape(v['variability'])}</td>"
            f"<td>{html.escape(v['type'])}</td><td>{html.escape(v['unit'])}</td>"
            f"<td>{html.escape(v['start'])}</td><td>{rng}</td><td>{html.escape(v['description'])}</td>"
            "</tr>"
        )
    head = (
        "<tr><th>name</th><th>vr</th><th>causality</th><th>variability</th><th>type</th>"
        "<th>unit</th><th>start</th><th>range</th><th>description</th></tr>"
    )
    return f"<table>\n{head}\n" + "\n".join(rows) + "\n</table>"


PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>ASST: Anti Stick-Slip Tool FMU</title>
<style>
body {{ font-family: sans-serif; max-width: 70em; margin: 2em auto; line-height: 1.45; padding: 0 1em; }}
table {{ border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.92em; }}
th, td {{ border: 1px solid #bbb; padding: 0.25em 0.5em; vertical-align: top; text-align: left; }}
th {{ background: #eee; }}
code {{ background: #f4f4f4; padding: 0 0.2em; }}
img {{ max-width: 100%; border: 1px solid #ccc; }}
</style>
</head>
<body>
<h1>ASST: the Anti Stick-Slip Tool as an FMI 2.0 Co-Simulation FMU</h1>

<p>The anti stick-slip tool (ASST) is a device placed in a drill string above the bit. A helical
spline joins its top section to its bottom section, preloaded by an axial spring. When the
torque on the bit rises above the activation torque, the spline turns relative motion into axial
motion: the bit lags in rotation and retracts upwards, compressing the spring, which relieves the
torque and damps stick-slip. This FMU implements the internal mechanics of the paper
"Internal Mechanics of Anti Stick-Slip Tool" (Sections 2-4, Eqs 1-16, Tables 1-2): the four states
of the tool and the switches between them, solved exactly within each communication step, with
every event located inside the step.</p>

<p>Model identifier <code>{model_identifier}</code>, FMI {fmi_version}, GUID <code>{guid}</code>,
generated by {generation_tool}. Default experiment: {start} s to {stop} s, step {step} s.</p>

<h2>Using the FMU</h2>
<p>Connect the top section's motion from the drill string above (<code>Phi_t</code>, <code>U_t</code>)
and the rock's loads on the bit (<code>W_b</code>, <code>T_b</code>); read the bit's motion and the
loads the tool passes up. The paper's Figure 7 through FMPy (the loading of Section 4.1 every 1 ms,
from one row before t = 0, as FMPy gives the first row of a table a zero derivative):</p>
<pre><code>import numpy as np
from fmpy import read_model_description, simulate_fmu

t = np.arange(-1, 5001) * 1e-3
# Every input a column (FMPy warns of a missing one): the rock's slopes and the motion they are
# of stay 0, the loads as given.
inputs = [v.name for v in read_model_description("ASST.fmu").modelVariables if v.causality == "input"]
table = np.zeros(len(t), dtype=[(name, float) for name in ["time", *inputs]])
table["time"] = t
table["Phi_t"] = np.pi * t  # the top turns at pi rad/s; U_t stays 0
table["W_b"] = 1e4 * (8 + np.sin(2 * np.pi * t))
table["T_b"] = 1e3 * (8 + np.sin(2 * np.pi * t))

res = simulate_fmu("ASST.fmu", stop_time=5.0, output_interval=1e-3,
                   start_values={{"omega_t_start": np.pi}}, input=table, timeout=60)
assert res["time"][-1] == 5.0  # a timeout returns a shorter result without a word
print(f"T_e peaks at {{max(res['T_e']) / 1e3:.2f}} kN m, the stroke at {{1e3 * max(res['dU']):.2f}} mm")
# T_e peaks at 13.96 kN m, the stroke at 80.33 mm</code></pre>
<p><code>omega_t_start</code> is the top's velocity at t = 0: FMPy passes values only, and without it
the top starts from rest and reaches pi rad/s over the first step, an acceleration that T_e (Eq 11)
feels as I_b Phi_t''. Give input derivatives when you can (<code>fmi2SetRealInputDerivatives</code>,
orders 1 and 2; below).</p>

<h3>The default experiment</h3>
<p><code>fmpy simulate ASST.fmu</code>, or any importer run without inputs, holds the inputs at their
start values: the top at rest (Phi_t = U_t = 0) under the mean loads of Section 4.1
(W_b = {W_b} N, T_b = {T_b} N m). Then T_e = r_i W_b + T_b = {T_e:.2f} kN m exceeds
T_a = r_i (P + M_b g) = {T_a:.2f} kN m from t = 0, so the tool <b>activates at t = 0</b> and, the top
not turning, the torque on the bit <b>turns the bit backwards</b> (Phi_b &lt; 0) against the spring:
dPhi swings from 0 to 2 (T_e - T_a) / (K_b alpha r_i) = {swing:.3f} rad (dU up to {stroke:.1f} mm)
and back, about once every {period:.2f} s, with a return and a re-activation in every swing (D_b = 0:
nothing damps it). That is the model's answer to that loading, not a fault. For the paper's
scenarios give the loading of Section 4.1, as above.</p>

<h2>Conventions</h2>
<ul>
<li><b>Rotations</b> Phi_t (top, input) and Phi_b (bottom, output) in rad, same positive sense.
The relative rotation is <code>dPhi = Phi_t - Phi_b &gt;= 0</code>: the bit lags the top.</li>
<li><b>Axial displacements</b> U_t (top, input) and U_b (bottom, output) in m, <b>positive
downwards</b> (Eq 6 carries +M_b g and -W_b). The spline gives <code>dU = U_t - U_b = alpha dPhi</code>
(Eq 1), so in compression dU &gt; 0 and the bit retracts upwards. alpha = r_s tan(theta).</li>
<li><b>Loads</b>: W_b is the weight on bit (the rock's axial force on the bit, acting upwards on
it), T_b the torque on bit (the rock's resisting torque).</li>
<li><b>Torques</b> (Eqs 11-13): T_e is the external torque on the internal constraint,
<code>T_e = r_i M_b U_t'' + I_b Phi_t'' + r_i W_b + T_b</code>, with r_i = r_s tan(theta - atan(mu)).
T_a = r_i (P + M_b g) is the activation torque, T_i = T_a + D_b alpha r_i dPhi' + K_b alpha r_i dPhi
the internal torque of the activated tool.</li>
<li><b>Activation is level-triggered</b>: the tool activates as soon as T_e &gt; T_a, also at
t = 0 and right after a return. A <b>return</b> (dPhi reaches 0 while expanding) is a plastic stop;
if T_e &gt; T_a at that instant, the tool re-activates at once.</li>
<li>T_top and F_top are the torque and axial force that the top section passes to the lower part
(Eqs 6-7): what a drill-string model above needs for two-way coupling.</li>
</ul>

<h3>State codes (Integer output <code>state</code>)</h3>
<table>
<tr><th>code</th><th>state (Table 1)</th><th>meaning</th></tr>
<tr><td>0</td><td>non-activated</td><td>dPhi = 0, dPhi' = 0: top and bottom move as one rigid body (Eq 15)</td></tr>
<tr><td>1</td><td>compression</td><td>dPhi' &gt; 0: the bit lags and retracts, the spring is compressed (Eq 16)</td></tr>
<tr><td>2</td><td>transient equilibrium</td><td>dPhi' = 0 with dPhi &gt; 0, lasting: a turn instant lasts zero time, so a
sample shows 2 only for a lasting equilibrium</td></tr>
<tr><td>3</td><td>expansion</td><td>dPhi' &lt; 0: the spring extends the tool again</td></tr>
</table>
<p>The state sampled at time t is the state holding just after t.</p>

<h3>Events</h3>
<p>Events are located inside each step to about 1e-12 s: <b>activation</b> (T_e rises above T_a),
<b>turn</b> (dPhi' changes sign with dPhi &gt; 0: compression to expansion, or back, as in Figure 9),
<b>return</b> (plastic stop at dPhi = 0) and <b>reactivation</b> (a return with T_e &gt; T_a).
The Integer outputs <code>n_activations</code> (activations including re-activations),
<code>n_turns</code> and <code>n_returns</code> count them, so that a master at any step size sees
every event. With logging on, each event is logged under the category <code>logEvents</code> with its
exact time and kind.</p>

<h3>Inputs over a step</h3>
<p>The FMU can interpolate inputs: derivatives of order 1 and 2 set with
<code>fmi2SetRealInputDerivatives</code> are used over the next step. The loads W_b and T_b are then
quadratics in time over the step (held without derivatives). The top's velocity is continuous, as
that of a real drill string: each step starts with the velocity the FMU's own top had at the end of
the last step, and a constant acceleration a + (w - w_own) / h takes it to the velocity w + a h that
the master's model has at the end of the step (w, a: the stated velocity and acceleration). A
mismatch between the master's velocity and the FMU's is a correction spread over the step, never an
impact: it cannot activate the tool or count an event. Without input derivatives, w is the mean
velocity of the last step (before the first step: the parameters <code>omega_t_start</code> and
<code>v_t_start</code>); without a stated acceleration, the acceleration is the rate of the
velocities over the last step (for values only: the second divided difference of the samples). The
outputs after <code>fmi2DoStep(t, h)</code> are those at t + h under this input model; the output
derivatives of order 1 are available through <code>fmi2GetRealOutputDerivatives</code>.</p>

<h3>Coupling outputs</h3>
<ul>
<li><code>T_top_mean</code>, <code>F_top_mean</code>: T_top and F_top averaged over the last step, the
impulses of the tool's stops included: h T_top_mean is exactly the angular momentum the tool passed
up over the step (and likewise axially). Advance a drill string with them and no momentum is lost.</li>
<li><code>T_top0</code>, <code>F_top0</code> and the interface inertia <code>J_tt</code>,
<code>J_tu</code>, <code>J_ut</code>, <code>J_uu</code>: T_top = T_top0 + J_tt Phi_t'' + J_tu U_t'' and
F_top = F_top0 + J_ut Phi_t'' + J_uu U_t'' in the state holding. A master adds J to the inertia of
its lowest element and couples explicitly, stably, whatever that element's mass
(see docs/coupling.md of the project).</li>
</ul>

<h3>Beyond the paper (parameters; defaults reproduce the paper)</h3>
<ul>
<li><code>friction_model</code> (Integer): 0 is the paper's single effective radius r_i (Eq 8); 1 is a
power screw: r_c = r_s tan(theta + atan(mu)) while the torque drives the spline (compression),
r_e = r_s tan(theta - atan(mu)) while the spring drives it back (expansion), each slide Eq (9) with
its own radius. Between the two laws the spline <b>sticks</b>: with dPhi' = 0 the tool holds its
stroke (state 2, lasting) while the torque it passes lies between r_e and r_c times the axial load
on the spline, and slips at the edge (events <code>stick</code>, <code>slip</code>; a change of sign of
the axial load swaps the flanks, event <code>flank</code>). From rest it activates only above
r_c (P + M_b g - W_b - M_b U_t''). T_e, T_i and T_a are shown with the radius of the law in force.
The calculated parameters <code>r_c</code> and <code>r_e</code> give both radii.</li>
<li><code>stroke</code> [m] (0: unlimited): at dU = stroke the spline meets its end stop, an impact
with restitution <code>e_stroke</code>; with e_stroke = 0 the tool rides the stop (state 2) while the
load holds it there.</li>
<li><code>e_return</code>: restitution at the return stop dU = 0 (0: the paper's plastic stop). Bounces
that would go on forever in finite time end at rest at their accumulation point, computed.</li>
<li><code>energy</code> (Integer): 1 integrates the energy outputs <code>W_top</code>, <code>W_bit</code>,
<code>W_g</code>, <code>dE_stored</code>, <code>D_friction</code>, <code>D_damper</code>,
<code>D_impact</code> (all 0 otherwise), with W_top + W_bit + W_g = dE_stored + D_friction + D_damper +
D_impact to rounding. With the screw model D_friction never decreases; with the paper's it does in
compression (r_i &lt; alpha: friction that does work).</li>
</ul>
<p>The Integer outputs <code>n_sticks</code>, <code>n_stroke_ends</code>, <code>n_bounces</code> and
<code>n_flanks</code> count the new events. The derivation and a study of the regimes are in the
project's docs/physics.md.</p>

<h3>Capabilities</h3>
<p>Variable communication step size, input interpolation, FMU state get/set and serialization,
several instances per process. Parameters are fixed: they can be set until the end of
initialization.</p>

{tables}

<h2>Figure 7</h2>
<p>The paper's loading (Section 4.1): Phi_t = pi t, U_t = 0, W_b = 1e4 (8 + sin 2 pi t) N,
T_b = 1e3 (8 + sin 2 pi t) N m, Table 2 parameters, 0 to 5 s. The response is periodic: every period
has a stretch of compression (C), of expansion (E) and of rest (R), shaded on the time histories;
the transient equilibrium between compression and expansion is an instant (a turn, the circle on
the phase portraits), so it is not shaded.</p>
<img alt="Figure 7: histories of the rotations, axial motion, torques and state" src="data:image/png;base64,{png}">

</body>
</html>
"""


def default_experiment(vars_: list[dict]) -> dict:
    """What the default experiment does, from the start values of the XML by the paper's
    equations: T_e (Eq 11 with a top at rest), T_a (Eq 13), the swing of the undamped oscillator of
    Eq (9) started from rest (twice its static deflection), its stroke (Eq 1) and its period."""
    v = {x["name"]: float(x["start"]) for x in vars_ if x["start"] not in ("", None)}
    alpha = v["r_s"] * math.tan(v["theta"])
    r_i = v["r_s"] * math.tan(v["theta"] - math.atan(v["mu"]))
    t_e = r_i * v["W_b"] + v["T_b"]
    t_a = r_i * (v["P"] + v["M_b"] * v["g"])
    k = v["K_b"] * alpha * r_i
    m_eq = v["M_b"] * alpha * r_i + v["I_b"]
    swing = 2 * (t_e - t_a) / k
    return dict(W_b=f"{v['W_b']:g}", T_b=f"{v['T_b']:g}", T_e=t_e / 1e3, T_a=t_a / 1e3, swing=swing,
                stroke=1e3 * alpha * swing, period=2 * math.pi / math.sqrt(k / m_eq))


def render(xml_path, png: bytes) -> str:
    attrs, vars_ = variables(xml_path)
    groups = []
    for c in CAUSALITY_ORDER:
        vs = [v for v in vars_ if v["causality"] == c]
        if vs:
            groups.append(f"<h2>{SECTION_TITLES[c]}</h2>\n" + table(vs))
    root = ET.parse(xml_path).getroot()
    cs = root.find("CoSimulation")
    de = attrs["experiment"]
    return PAGE.format(
        model_identifier=html.escape(cs.get("modelIdentifier") if cs is not None else "?"),
        fmi_version=html.escape(attrs.get("fmiVersion", "")),
        guid=html.escape(attrs.get("guid", "")),
        generation_tool=html.escape(attrs.get("generationTool", "")),
        start=html.escape(de.get("startTime", "0")),
        stop=html.escape(de.get("stopTime", "")),
        step=html.escape(de.get("stepSize", "")),
        tables="\n\n".join(groups),
        png=base64.b64encode(png).decode(),
        **default_experiment(vars_),
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--xml", default=str(ROOT / "modelDescription" / "modelDescription.xml"))
    ap.add_argument("--out", default=str(ROOT / "fmu" / "documentation"))
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    png = figure7_png()
    (out / "figure7.png").write_bytes(png)
    (out / "index.html").write_text(render(args.xml, png))
    from console import say

    say(f"wrote {out / 'index.html'} and {out / 'figure7.png'}")


if __name__ == "__main__":
    main()
