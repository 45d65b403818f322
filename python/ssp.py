"""Writes fmu/DrillingSystem.ssp (System Structure and Parameterization 1.0): the three FMUs of
fmu/ as resources, their connectors (with the units the FMUs declare, defined in the SSD's
ssd:Units) and connections, one parameter set per component: the `pendulum` case of
python/drilling_system.py at its consistent start (parameters and initial inputs found by
`initial_values`), and the vendor annotations SSP engines need (below). Components, connections
and cases are declared once, in python/drilling_system.py.

`python python/ssp.py [--case NAME] [--out PATH]`; scripts/build-fmu.sh runs it after packaging.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import zipfile
from xml.sax.saxutils import quoteattr

from drilling_system import CASES, COMPONENTS, CONNECTIONS, DERIVATIVES, INTEGER_PARAMETERS, ROOT, Case, initial_values


# What SSP engines need beyond SSP 1.0, in one place: vendor annotations, which SSP allows
# wherever it has ssd:Annotations (ssc:Annotation holds any content of its `type`'s vendor).
# OMSimulator (acb56d9) makes a system only when the SSD says how to step it in its own annotation
# (without it, "[NewSystem] internal error" and an abort), and warns "Wrong/deprecated content"
# for a DefaultExperiment without its annotation. Another engine's is one more function in a list.
NAMESPACES = {"oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"}


def openmodelica_system(case: Case) -> list[str]:
    """OMSimulator's master for the system: its fixed-step master, at the case's step."""
    return [
        '<ssc:Annotation type="org.openmodelica">',
        "  <oms:Annotations>",
        "    <oms:SimulationInformation>",
        f'      <oms:FixedStepMaster description="oms-ma" stepSize="{case.h!r}" relativeTolerance="0.0001"/>',
        "    </oms:SimulationInformation>",
        "  </oms:Annotations>",
        "</ssc:Annotation>",
    ]


def openmodelica_experiment(case: Case) -> list[str]:
    """OMSimulator's part of the default experiment: no result file or signal filter of its own
    (its command line names them), every signal logged at every step."""
    return [
        '<ssc:Annotation type="org.openmodelica">',
        "  <oms:Annotations>",
        '    <oms:SimulationInformation resultFile="" loggingInterval="0" bufferSize="10"/>',
        "  </oms:Annotations>",
        "</ssc:Annotation>",
    ]


def asst_master(case: Case) -> list[str]:
    """The vendor annotation of `asst couple`'s master (crates/cosim): which outputs are the time
    derivatives of others, so that its Gauss-Seidel algorithm passes them as input derivatives
    (the string's end to the tool's top, as python/drilling_system.py's run_fmpy does). Other SSP
    engines ignore an annotation of a type they do not know."""
    lines = ['<ssc:Annotation type="org.asst-fmu.cosim">', '  <cosim:Derivatives xmlns:cosim="urn:asst-fmu:cosim:1">']
    for comp, output, of in DERIVATIVES:
        lines.append(f'    <cosim:Derivative element="{comp}" output="{output}" of="{of}"/>')
    return lines + ["  </cosim:Derivatives>", "</ssc:Annotation>"]


SYSTEM_ANNOTATIONS = [openmodelica_system, asst_master]
EXPERIMENT_ANNOTATIONS = [openmodelica_experiment]


def annotations(vendors, case: Case, indent: str) -> list[str]:
    """The ssd:Annotations element of the vendors' annotations (none for none)."""
    if not vendors:
        return []
    body = [indent + "  " + line for vendor in vendors for line in vendor(case)]
    return [indent + "<ssd:Annotations>", *body, indent + "</ssd:Annotations>"]


def connectors(comp: str) -> list[tuple[str, str]]:
    """(name, kind) of every connector of `comp` that a connection uses."""
    out = []
    for src, o, dst, i in CONNECTIONS:
        if src == comp:
            out.append((o, "output"))
        if dst == comp:
            out.append((i, "input"))
    return sorted(set(out))


BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


def units(fmu_dir: pathlib.Path) -> tuple[dict, dict]:
    """The units the FMUs declare: {unit name: its ssc:BaseUnit attributes}, and the unit of each
    connected variable, {(component, variable): unit name} ("" for none)."""
    from fmpy import read_model_description

    definitions, of = {}, {}
    for comp, fmu in COMPONENTS.items():
        md = read_model_description(str(fmu_dir / fmu))
        for u in md.unitDefinitions:
            b = u.baseUnit
            attrs = {k: str(getattr(b, k)) for k in BASE_UNITS if getattr(b, k)}
            attrs |= {k: repr(float(getattr(b, k))) for k, one in (("factor", 1.0), ("offset", 0.0)) if getattr(b, k) != one}
            if definitions.setdefault(u.name, attrs) != attrs:
                raise ValueError(f"unit {u.name} of {fmu} differs from the other FMUs': {attrs} against {definitions[u.name]}")
        variables = {v.name: v for v in md.modelVariables}
        for name, _ in connectors(comp):
            v = variables[name]
            of[comp, name] = v.unit or (v.declaredType.unit if v.declaredType is not None else None) or ""
    return definitions, of


def system_structure(case: Case, fmu_dir: pathlib.Path) -> str:
    start = initial_values(case, fmu_dir)
    definitions, unit_of = units(fmu_dir)
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        '<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"',
        '    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"',
        '    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"',
        *(f'    xmlns:{prefix}="{uri}"' for prefix, uri in NAMESPACES.items()),
        '    version="1.0" name="DrillingSystem" generationTool="python/ssp.py">',
        '  <ssd:System name="DrillingSystem" description="Top drive, drill string, anti stick-slip tool, bit-rock">',
        "    <ssd:Elements>",
    ]
    for comp, fmu in COMPONENTS.items():
        lines.append(f'      <ssd:Component name="{comp}" type="application/x-fmu-sharedlibrary" '
                     f'source="resources/{fmu}">')
        lines.append("        <ssd:Connectors>")
        for name, kind in connectors(comp):
            unit = unit_of[comp, name]
            real = f"<ssc:Real unit={quoteattr(unit)}/>" if unit else "<ssc:Real/>"
            lines.append(f'          <ssd:Connector name="{name}" kind="{kind}">{real}</ssd:Connector>')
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
    lines += annotations(SYSTEM_ANNOTATIONS, case, "    ")
    lines.append("  </ssd:System>")
    lines.append("  <ssd:Units>")
    for name in sorted({u for u in unit_of.values() if u}):
        base = " ".join(f"{k}={quoteattr(v)}" for k, v in definitions[name].items())
        lines.append(f"    <ssc:Unit name={quoteattr(name)}><ssc:BaseUnit {base}/></ssc:Unit>")
    lines.append("  </ssd:Units>")
    lines.append(f'  <ssd:DefaultExperiment startTime="0.0" stopTime="{case.t_end!r}">')
    lines += annotations(EXPERIMENT_ANNOTATIONS, case, "    ")
    lines.append("  </ssd:DefaultExperiment>")
    lines.append("</ssd:SystemStructureDescription>")
    return "\n".join(lines) + "\n"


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
