"""The HTML load report: sections, embedded images, no external references, headless Chromium rendering."""

import base64
import shutil
import subprocess
from html.parser import HTMLParser

import numpy as np
import pytest
from test_loads import small_ship

from ilss.loads import ice_resistance
from ilss.report import build_report, summary_rows
from ilss.scenario import scenario_from_dict
from ilss.simulation import ResultsReporter, Simulation

SECTIONS = ["scenario", "histories", "statistics", "spectrum", "pressure", "field", "formulas", "run"]
PNG = b"\x89PNG\r\n\x1a\n"


def _run(path, data):
    with Simulation(scenario_from_dict(data)) as sim:
        sim.reporters.append(ResultsReporter(sim, path))
        sim.run()
    return path


@pytest.fixture(scope="module")
def ship_results(tmp_path_factory):
    """1.5 s of the small icebreaker entering the ice (bow contact near t = 1 s); steady window from 0.5 s."""
    data = small_ship(duration=1.5)
    data["loads"] = {"steady_start_s": 0.5}
    return _run(tmp_path_factory.mktemp("ship") / "results.nc", data)


@pytest.fixture(scope="module")
def ship_report(ship_results):
    return build_report(ship_results, ship_results.parent / "report" / "report.html")


class _Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.sections, self.images, self.tags = [], [], set()

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.add(tag)
        if tag == "section":
            self.sections.append(a.get("id"))
        if tag == "img":
            self.images.append(a.get("src", ""))


def _parse(path) -> tuple[str, _Page]:
    text = path.read_text(encoding="utf-8")
    page = _Page()
    page.feed(text)
    return text, page


def _chromium() -> str:
    exe = shutil.which("chromium")
    if exe is None:
        pytest.fail("chromium is missing: install it with `apt-get install -y chromium`")
    return exe


def _render(url: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([_chromium(), "--headless=new", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr",
                           "--v=0", *args, url], capture_output=True, text=True, timeout=180)


def _console_errors(stderr: str) -> list[str]:
    """Console lines on Chromium's stderr (the page has no scripts, so any is an error)."""
    return [line for line in stderr.splitlines() if "Uncaught" in line or ":CONSOLE" in line]


def test_report_has_every_section_and_embeds_every_image(ship_results, ship_report):
    text, page = _parse(ship_report)
    assert page.sections == SECTIONS
    # histories, spectrum, pressure, field: at least one image each, every one an embedded PNG
    assert len(page.images) >= 4
    for src in page.images:
        assert src.startswith("data:image/png;base64,")
        assert base64.b64decode(src.split(",", 1)[1]).startswith(PNG)
    assert "http://" not in text and "https://" not in text
    assert not page.tags & {"script", "link", "iframe", "object", "embed"}
    formulas = text.split('<section id="formulas">')[1].split("</section>")[0]
    assert "Lindqvist (1989)" in formulas and "Riska" in formulas
    assert "no structures" not in text
    # the statistics table is the summary rows: Fx ... Mz and the resistance of the ship, in kN / kN m
    rows = summary_rows(ship_results)
    assert [r["quantity"] for r in rows] == ["Fx", "Fy", "Fz", "Mx", "My", "Mz", "resistance"]
    assert all(r["structure"] == "ship" and r["start_s"] == pytest.approx(0.5) for r in rows)
    stats = text.split('<section id="statistics">')[1].split("</section>")[0]
    for r in rows:
        assert f"{r['mean'] / 1e3:.4g}" in stats and f"{r['p99'] / 1e3:.4g}" in stats
    resistance = rows[-1]
    assert resistance["max"] > 0  # the bow met the ice within the window
    # a negative component's extreme (its min) and the resistance's largest load within a step, as ilss run's peak
    assert all(f"{r['min'] / 1e3:.4g}" in stats for r in rows)
    peak = ice_resistance(ship_results)[0].peak_N
    assert peak > resistance["max"] and f"<td>{peak / 1e3:.4g}</td>" in stats


def test_start_s_overrides_the_steady_window(ship_results, tmp_path):
    rows = summary_rows(ship_results, start_s=1.2)
    assert all(r["start_s"] >= 1.2 for r in rows)
    out = build_report(ship_results, tmp_path / "late.html", start_s=1.2)
    assert "from 1.2 s" in out.read_text(encoding="utf-8")


def test_chromium_renders_the_report_without_console_errors(ship_report, tmp_path):
    url = ship_report.resolve().as_uri()
    dom = _render(url, "--dump-dom")
    assert dom.returncode == 0, dom.stderr[-2000:]
    for sid in SECTIONS:
        assert f'id="{sid}"' in dom.stdout
    assert _console_errors(dom.stderr) == []
    shot = tmp_path / "shot.png"
    run = _render(url, "--window-size=1200,1600", f"--screenshot={shot}")
    assert run.returncode == 0, run.stderr[-2000:]
    assert _console_errors(run.stderr) == []
    assert shot.exists() and shot.read_bytes().startswith(PNG)
    import matplotlib.image as mpimg

    img = mpimg.imread(shot)[..., :3]
    assert img.shape[:2] == (1600, 1200)
    # not blank: many pixels differ from the white page, in several colours
    assert np.mean(img.min(axis=2) < 0.9) > 0.02
    assert len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0)) > 50


def test_console_check_catches_a_script_error(tmp_path):
    """The console check above can fail: an uncaught error on a page shows on Chromium's stderr."""
    bad = tmp_path / "bad.html"
    bad.write_text("<html><body><script>undefinedFunction();</script></body></html>")
    run = _render(bad.as_uri(), "--dump-dom")
    assert any("Uncaught" in line for line in _console_errors(run.stderr))


def test_results_without_structures_give_a_report(tmp_path):
    data = small_ship(duration=0.3)
    del data["structures"]
    results = _run(tmp_path / "ice" / "results.nc", data)
    assert summary_rows(results) == []
    text, page = _parse(build_report(results, tmp_path / "ice.html"))
    assert page.sections == SECTIONS
    for sid in ("histories", "statistics", "spectrum", "pressure"):
        body = text.split(f'<section id="{sid}">')[1].split("</section>")[0]
        assert "no structures" in body
    assert len(page.images) == 1 and page.images[0].startswith("data:image/png;base64,")  # the ice field
    assert "http://" not in text and "https://" not in text
