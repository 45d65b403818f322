"""The FMU's documentation page (documentation/index.html of the packaged FMU) in a real browser,
headless Chromium (Debian's `chromium`, which scripts/setup-system.sh installs): it renders, its
images load, and nothing goes wrong on the way (no script error, no failed resource, no console
error). A checker, put in a copy of the page before anything else of it, records what the page
does; the page itself is the shipped one."""

import json
import re
import shutil
import subprocess
import zipfile

import pytest

CHECKER = """<script>
window.__problems = [];
window.addEventListener("error", e => window.__problems.push(
  e.message ? "script error: " + e.message : "failed to load: " + ((e.target && (e.target.src || e.target.href)) || "?")), true);
for (const level of ["error", "warn"]) {
  const original = console[level];
  console[level] = (...a) => { window.__problems.push("console." + level + ": " + a.join(" ")); original(...a); };
}
window.addEventListener("load", () => {
  const out = document.createElement("pre");
  out.id = "__check";
  out.textContent = JSON.stringify({
    problems: window.__problems,
    images: [...document.images].map(i => ({complete: i.complete, width: i.naturalWidth, height: i.naturalHeight,
                                             shown: i.getBoundingClientRect().width})),
    height: document.documentElement.scrollHeight,
    headings: [...document.querySelectorAll("h2")].map(h => h.textContent),
    rows: document.querySelectorAll("table tr").length,
  });
  document.body.appendChild(out);
});
</script>"""

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--no-first-run", "--virtual-time-budget=10000", "--enable-logging=stderr", "--v=0"]


@pytest.fixture(scope="module")
def browser():
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        pytest.fail("chromium is missing: scripts/setup-system.sh installs it (apt-get install chromium)")
    return path


@pytest.fixture(scope="module")
def page(fmu_path, tmp_path_factory):
    """The shipped page, with the checker first in its head, as a file:// URL."""
    d = tmp_path_factory.mktemp("page")
    with zipfile.ZipFile(fmu_path) as z:
        text = z.read("documentation/index.html").decode("utf-8")
        for name in z.namelist():
            if name.startswith("documentation/") and not name.endswith("/"):
                (d / name).parent.mkdir(parents=True, exist_ok=True)
                (d / name).write_bytes(z.read(name))
    assert text.count("<head>") == 1
    checked = d / "documentation" / "checked.html"
    checked.write_text(text.replace("<head>", "<head>\n" + CHECKER, 1))
    return checked


def chromium(browser, tmp_path, *args):
    done = subprocess.run([browser, *FLAGS, f"--user-data-dir={tmp_path / 'profile'}", *args], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    return done


def test_the_page_renders_its_images_load_and_nothing_fails(browser, page, tmp_path):
    done = chromium(browser, tmp_path, "--dump-dom", page.as_uri())
    m = re.search(r'<pre id="__check">(.*?)</pre>', done.stdout, re.S)
    assert m, "the page never finished loading"
    import html

    check = json.loads(html.unescape(m.group(1)))
    assert check["problems"] == []
    # The browser's own log of the page's console (its errors would show as CONSOLE lines).
    assert not [line for line in done.stderr.splitlines() if "CONSOLE" in line], done.stderr
    assert check["images"], "no image on the page"
    for img in check["images"]:
        # The Figure 7 plot of asst run: 1800 x 1080 pixels, decoded and laid out.
        assert img["complete"] and (img["width"], img["height"]) == (1800, 1080) and img["shown"] > 0, img
    for heading in ("Using the FMU", "Conventions", "Inputs", "Outputs", "Parameters", "Figure 7"):
        assert heading in check["headings"], check["headings"]
    assert check["rows"] > 60 and check["height"] > 3000, check


def test_the_page_draws_as_a_page_with_its_figure(browser, page, tmp_path):
    from PIL import Image

    # The page's height at this width, as the browser lays it out, so that the shot holds all of it.
    done = chromium(browser, tmp_path, "--window-size=1280,1000", "--dump-dom", page.as_uri())
    import html

    height = json.loads(html.unescape(re.search(r'<pre id="__check">(.*?)</pre>', done.stdout, re.S).group(1)))["height"]
    tall = height + 200
    shot = tmp_path / "page.png"
    chromium(browser, tmp_path, f"--screenshot={shot}", f"--window-size=1280,{tall}", "--hide-scrollbars", page.as_uri())
    image = Image.open(shot).convert("RGB")
    assert image.size == (1280, tall)
    colours = image.getcolors(maxcolors=1 << 20) or []
    # The whole page: text and tables in black and grey on white, and at its end the plot, whose
    # state shadings and curves are in colour.
    inked = sum(n for n, (r, g, b) in colours if (r, g, b) != (255, 255, 255))
    coloured = sum(n for n, (r, g, b) in colours if max(r, g, b) - min(r, g, b) > 60)
    assert inked > 0.02 * 1280 * tall and coloured > 20_000, (height, inked, coloured)
