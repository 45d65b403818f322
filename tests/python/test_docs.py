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


def test_ranges_say_which_bounds_are_strict(shipped):
    """A parameter that must be > 0 (its description says so) shows (0, inf), one that may be 0
    shows [0, inf); theta lies strictly between atan(mu) and pi/2; no Python float formatting."""
    xml, page = shipped
    _, vars_ = variables(xml)
    ranges = {html.unescape(n): html.unescape(r) for n, r in
              re.findall(r"<tr><td><code>(.*?)</code></td>(?:<td>.*?</td>){6}<td>(.*?)</td>", page)}
    for v in vars_:
        if v["causality"] != "parameter" or not v["min"]:
            continue
        if v["description"].rstrip().endswith(", > 0"):
            assert ranges[v["name"]] == "(0, \u221e)", v["name"]
        elif v["description"].rstrip().endswith(", >= 0"):
            assert ranges[v["name"]] == "[0, \u221e)", v["name"]
    assert ranges["theta"] == "(atan(mu), \u03c0/2)"
    assert ranges["e_return"] == "[0, 1]" and ranges["friction_model"] == "0 or 1"
    assert not any("inf]" in r or "0.0" in r for r in ranges.values()), ranges


def test_the_default_experiment_is_what_the_page_says(shipped, fmu_path):
    """fmpy simulate with the defaults: the tool activates at t = 0, the bit turns backwards, and
    dPhi swings to 2 (T_e - T_a) / (K_b alpha r_i), the figure the page gives (by the paper's
    equations from the XML's start values), once every period it states."""
    from fmpy import simulate_fmu

    _, page = shipped
    text = re.sub(r"<[^>]+>", "", page.split("<h3>The default experiment</h3>")[1].split("<h2>")[0])
    swing = float(re.search(r"= ([\d.]+) rad", text).group(1))
    period = float(re.search(r"once every ([\d.]+) s", text).group(1))
    assert "activates at t = 0" in text and "turns the bit backwards" in text
    res = simulate_fmu(str(fmu_path), timeout=60)
    assert res["time"][-1] == 5.0
    assert res["state"][0] == 1 and res["n_activations"][0] == 1
    assert res["Phi_b"].min() < -0.4
    # The page gives 3 decimals; at the peak dPhi' = 0, so the output samples miss it by far less.
    assert abs(res["dPhi"].max() - swing) <= 0.0005
    # The activation at t = 0, then a return and a re-activation after every full swing.
    assert res["n_activations"][-1] == int(5.0 // period) + 1


def test_the_usage_example_runs_and_prints_what_it_says(shipped, fmu_path, capsys):
    _, page = shipped
    code = html.unescape(re.search(r"<h2>Using the FMU</h2>.*?<pre><code>(.*?)</code></pre>", page, re.S).group(1))
    said = re.search(r"^# (T_e peaks at .*)$", code, re.M).group(1)
    exec(compile(code.replace('"ASST.fmu"', repr(str(fmu_path))), "usage example", "exec"), {})
    assert capsys.readouterr().out.strip() == said


def test_the_figure7_caption_says_the_states_it_shades(shipped):
    _, page = shipped
    caption = page.split("<h2>Figure 7</h2>")[1].split("<img")[0]
    assert "all four states" not in caption
    assert "compression (C)" in caption and "expansion (E)" in caption and "rest (R)" in caption
    assert "not shaded" in caption
