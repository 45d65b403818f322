"""fmu/DrillingSystem.ssp as SSP engines read it (docs/importers.md has OMSimulator's run of it):
every connector carries the unit its FMU declares, both ends of every connection have the same
unit, every unit is defined in the SSD with the base units the FMUs give it, and the vendor
annotations OMSimulator needs are there (its fixed-step master at the case's step)."""

import pathlib
import xml.etree.ElementTree as ET
import zipfile

import pytest
from fmpy import read_model_description

import drilling_system as ds

ROOT = pathlib.Path(__file__).resolve().parents[2]
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
}
BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


@pytest.fixture(scope="module")
def ssd():
    with zipfile.ZipFile(ROOT / "fmu" / "DrillingSystem.ssp") as z:
        return ET.fromstring(z.read("SystemStructure.ssd"))


@pytest.fixture(scope="module")
def fmus():
    return {c: read_model_description(str(ROOT / "fmu" / f)) for c, f in ds.COMPONENTS.items()}


def fmu_unit(md, name: str) -> str:
    v = next(v for v in md.modelVariables if v.name == name)
    return v.unit or (v.declaredType.unit if v.declaredType is not None else None) or ""


def test_every_connector_carries_its_fmus_unit_and_every_connection_one_unit(ssd, fmus):
    unit = {}
    for comp in ssd.iterfind("ssd:System/ssd:Elements/ssd:Component", NS):
        for con in comp.iterfind("ssd:Connectors/ssd:Connector", NS):
            real = con.find("ssc:Real", NS)
            unit[comp.get("name"), con.get("name")] = real.get("unit", "")
    assert len(unit) == 2 * len(ds.CONNECTIONS) == 88
    for (comp, name), u in unit.items():
        assert u == fmu_unit(fmus[comp], name) != "", (comp, name)
    connections = list(ssd.iterfind("ssd:System/ssd:Connections/ssd:Connection", NS))
    assert len(connections) == len(ds.CONNECTIONS) == 44
    for c in connections:
        a, b = (c.get("startElement"), c.get("startConnector")), (c.get("endElement"), c.get("endConnector"))
        assert unit[a] == unit[b], (a, b)


def test_every_unit_is_defined_with_the_base_units_the_fmus_give_it(ssd, fmus):
    defined = {}
    for u in ssd.iterfind("ssd:Units/ssc:Unit", NS):
        b = u.find("ssc:BaseUnit", NS)
        defined[u.get("name")] = {k: int(b.get(k, "0")) for k in BASE}
    used = {con.find("ssc:Real", NS).get("unit") for con in ssd.iterfind(".//ssd:Connector", NS)}
    assert used == set(defined), (used, set(defined))
    for md in fmus.values():
        for u in md.unitDefinitions:
            if u.name in defined:
                assert defined[u.name] == {k: getattr(u.baseUnit, k) for k in BASE}, u.name
    # A torque is a force times a length, an inertia a mass times a length squared.
    assert defined["N.m"] == dict(defined["N"], m=2)
    assert defined["kg.m2"] == dict(defined["kg"], m=2)


def test_the_vendor_annotations_give_omsimulator_its_master_and_experiment(ssd):
    system = ssd.find("ssd:System", NS)
    # Annotations are the last element of a system (SSP 1.0 schema).
    assert system[-1].tag == f"{{{NS['ssd']}}}Annotations"
    annotation = system.find("ssd:Annotations/ssc:Annotation[@type='org.openmodelica']", NS)
    master = annotation.find("oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", NS)
    assert master.get("description") == "oms-ma"
    assert float(master.get("stepSize")) == ds.CASES["pendulum"].h
    experiment = ssd.find("ssd:DefaultExperiment", NS)
    assert float(experiment.get("stopTime")) == ds.CASES["pendulum"].t_end
    info = experiment.find("ssd:Annotations/ssc:Annotation[@type='org.openmodelica']/oms:Annotations/"
                           "oms:SimulationInformation", NS)
    assert info is not None
