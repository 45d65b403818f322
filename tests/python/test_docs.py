"""The documentation shipped in the FMU describes every variable of the XML it ships with."""

import base64
import html
import re
import zipfile

import pytest

from gen_docs import variables


@pytest.fixture(scope="module")
def shipped(fmu_path, tmp_path_factory):
    d = tmp_path_factory.mktemp("doc")
    with zipfile.ZipFile(fmu_path) as z:
        names = set(z.namelist())
        assert {"modelDescription.xml", "binaries/linux64/ASST.so", "documentation/index.html"} <= names
        z.extract("modelDescription.xml", d)
        page = z.read("documentation/index.html").decode("utf-8")
    return d / "modelDescription.xml", page


def test_every_variable_documented_with_causality_unit_and_description(shipped):
    xml, page = shipped
    _, vars_ = variables(xml)
    assert len(vars_) >= 30
    rows = re.findall(r"<tr><td><code>(.*?)</code></td><td>(\d+)</td><td>(.*?)</td><td>(.*?)</td>"
                      r"<td>(.*?)</td><td>(.*?)</td><td>(.*?)</td><td>(.*?)</td><td>(.*?)</td></tr>", page)
    documented = {html.unescape(r[0]): r for r in rows}
    for v in vars_:
        r = documented.get(v["name"])
        assert r is not None, f"{v['name']} is not documented"
        assert r[1] == v["vr"] and r[2] == v["causality"] and html.unescape(r[5]) == v["unit"], v["name"]
        assert v["description"], f"{v['name']} has no description in the XML"
        assert html.unescape(r[8]) == v["description"], f"{v['name']}: description differs from the XML"
    assert set(documented) == {v["name"] for v in vars_}


def test_conventions_and_state_codes(shipped):
    _, page = shipped
    for text in ("positive\ndownwards", "dPhi = Phi_t - Phi_b &gt;= 0", "non-activated", "compression",
                 "transient equilibrium", "expansion", "logEvents", "reactivation"):
        assert text.replace("\n", " ") in page.replace("\n", " "), text
    for code in range(4):
        assert f"<tr><td>{code}</td>" in page


def test_figure7_plot_embedded(shipped):
    _, page = shipped
    m = re.search(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)
    assert m, "no embedded PNG"
    png = base64.b64decode(m.group(1))
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000
