"""Writes fmu/DrillingSystem.ssp (System Structure and Parameterization 1.0): the three FMUs of
fmu/ as resources, their connectors and connections, and one parameter set per component: the
`pendulum` case of python/drilling_system.py at its consistent start (parameters and initial
inputs found by `initial_values`). Components, connections and cases are declared once, in
python/drilling_system.py.

`python python/ssp.py [--case NAME] [--out PATH]`; scripts/build-fmu.sh runs it after packaging.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import zipfile
from xml.sax.saxutils import quoteattr

from drilling_system import CASES, COMPONENTS, CONNECTIONS, DERIVATIVES, INTEGER_PARAMETERS, ROOT, Case, initial_values


def connectors(comp: str) -> list[tuple[str, str]]:
    """(name, kind) of every connector of `comp` that a connection uses."""
    out = []
    for src, o, dst, i in CONNECTIONS:
        if src == comp:
            out.append((o, "output"))
        if dst == comp:
            out.append((i, "input"))
    return sorted(set(out))


def system_structure(case: Case, fmu_dir: pathlib.Path) -> str:
    start = initial_values(case, fmu_dir)
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        '<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"',
        '    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"',
        '    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"',
        '    version="1.0" name="DrillingSystem" generationTool="python/ssp.py">',
        '  <ssd:System name="DrillingSystem" description="Top drive, drill string, anti stick-slip tool, bit-rock">',
        "    <ssd:Elements>",
    ]
    for comp, fmu in COMPONENTS.items():
        lines.append(f'      <ssd:Component name="{comp}" type="application/x-fmu-sharedlibrary" '
                     f'source="resources/{fmu}">')
        lines.append("        <ssd:Connectors>")
        for name, kind in connectors(comp):
            lines.append(f'          <ssd:Connector name="{name}" kind="{kind}"><ssc:Real/></ssd:Connector>')
        lines.append("        </ssd:Connectors>")
        lines.append("        <ssd:ParameterBindings>")
        lines.append("          <ssd:ParameterBinding>")
        lines.append("            <ssd:ParameterValues>")
        lines.append(f'              <ssv:ParameterSet version="1.0" name="{case.name}-{comp}">')
        lines.append("                <ssv:Parameters>")
        for name, value in start[comp].items():
            if name in INTEGER_PARAMETERS:
                typed = f'<ssv:Integer value="{int(value)}"/>'
            else:
                typed = f'<ssv:Real value="{float(value)!r}"/>'
            lines.append(f"                  <ssv:Parameter name={quoteattr(name)}>{typed}</ssv:Parameter>")
        lines.append("                </ssv:Parameters>")
        lines.append("              </ssv:ParameterSet>")
        lines.append("            </ssd:ParameterValues>")
        lines.append("          </ssd:ParameterBinding>")
        lines.append("        </ssd:ParameterBindings>")
        lines.append("      </ssd:Component>")
    lines.append("    </ssd:Elements>")
    lines.append("    <ssd:Connections>")
    for src, o, dst, i in CONNECTIONS:
        lines.append(f'      <ssd:Connection startElement="{src}" startConnector="{o}" '
                     f'endElement="{dst}" endConnector="{i}"/>')
    lines.append("    </ssd:Connections>")
    lines.extend(master_annotation())
    lines.append("  </ssd:System>")
    lines.append(f'  <ssd:DefaultExperiment startTime="0.0" stopTime="{case.t_end!r}"/>')
    lines.append("</ssd:SystemStructureDescription>")
    return "\n".join(lines) + "\n"


def master_annotation() -> list[str]:
    """The vendor annotation of `asst couple`'s master (crates/cosim): which outputs are the time
    derivatives of others, so that its Gauss-Seidel algorithm passes them as input derivatives
    (the string's end to the tool's top, as python/drilling_system.py's run_fmpy does). Other SSP
    engines ignore an annotation of a type they do not know."""
    lines = ["    <ssd:Annotations>",
             '      <ssc:Annotation type="org.asst-fmu.cosim">',
             '        <cosim:Derivatives xmlns:cosim="urn:asst-fmu:cosim:1">']
    for comp, output, of in DERIVATIVES:
        lines.append(f'          <cosim:Derivative element="{comp}" output="{output}" of="{of}"/>')
    lines += ["        </cosim:Derivatives>", "      </ssc:Annotation>", "    </ssd:Annotations>"]
    return lines


def write(case: Case, out: pathlib.Path, fmu_dir: pathlib.Path):
    ssd = system_structure(case, fmu_dir)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".ssp.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr(zipfile.ZipInfo("SystemStructure.ssd", (1980, 1, 1, 0, 0, 0)), ssd)
        for fmu in COMPONENTS.values():
            info = zipfile.ZipInfo(f"resources/{fmu}", (1980, 1, 1, 0, 0, 0))
            z.writestr(info, (fmu_dir / fmu).read_bytes(), zipfile.ZIP_STORED)
    tmp.replace(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", choices=sorted(CASES), default="pendulum")
    ap.add_argument("--fmu-dir", default=str(ROOT / "fmu"))
    ap.add_argument("--out", default=str(ROOT / "fmu" / "DrillingSystem.ssp"))
    a = ap.parse_args(argv)
    write(CASES[a.case], pathlib.Path(a.out), pathlib.Path(a.fmu_dir))
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
