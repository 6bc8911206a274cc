"""The HTML load report: sections, embedded images, no external references, headless Chromium rendering."""

import base64
import html
import re
import shutil
import subprocess
from html.parser import HTMLParser

import numpy as np
import pytest
import xarray as xr
from test_loads import small_ship

from ilss.loads import ice_resistance
from ilss.report import _scenario_section, build_report, summary_rows
from ilss.scenario import parse_scenario, scenario_from_dict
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
    late = ice_resistance(ship_results, start_s=1.2)[0].mean_N  # the formulas' DEM column too
    assert f"<td>{late / 1e3:.4g}</td></tr>" in _formulas(out)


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


def _scenario_rows(data) -> dict[str, str]:
    """The scenario section's table rows of a scenario, name -> the text a user sees."""
    html = _scenario_section(scenario_from_dict(data)).split("<h3>")[0]
    return dict(re.findall(r"<tr><td class=l>(.*?)</td><td class=l>(.*?)</td></tr>", html))


def test_the_scenario_table_shows_a_level_sheet_and_its_material_not_broken_ice():
    """A level sheet shows its elements, edges, cracks, channels and the material of its bonds. S = 5 ppt at -10 deg C:
    v_b = 5 (49.185/10 + 0.532) = 27.2525 ppt, sigma_f = 1.76 exp(-5.88 sqrt(0.0272525)) = 0.66674 MPa, E = 10 (1 -
    3.51 * 0.0272525) - 1 = 8.0434 GPa; the bonds' tensile strength 0.66674 * 2/(3 * 0.7) = 0.63499 MPa, cohesion
    2 (1 - sin 30)/(2 cos 30) = 0.57735 MPa."""
    data = small_ship(duration=1.0)
    data["ice"] = {"field": "level", "thickness_m": 0.4, "region": {"x_min": 9.0, "x_max": 30.0},
                   "level": {"element_diameter_m": 0.8, "lattice": "irregular", "fixed_edges": ["x_max", "y_min"],
                             "cracks": [{"start_m": [20.0, -7.5], "end_m": [20.0, 7.5]}],
                             "channels": [{"x_min": 9.0, "x_max": 30.0, "y_min": -1.0, "y_max": 1.0}]},
                   "material": {"salinity_ppt": 5.0, "temperature_C": -10.0}}
    rows = _scenario_rows(data)
    assert "ice concentration" not in rows and "floe diameter" not in rows
    assert rows["ice field"] == "level" and rows["ice thickness"] == "0.4 m"
    assert rows["element diameter"] == "0.8 m" and rows["lattice"] == "irregular"
    assert rows["held edges"] == "x_max, y_min"
    assert rows["cracks"] == "(20, -7.5) to (20, 7.5) m" and rows["channels"] == "x 9 to 30, y -1 to 1 m"
    assert rows["sheet region"] == "x 9 to 30, y -7.5 to 7.5 m"
    assert rows["salinity, temperature"] == "S 5 ppt, T -10 deg C: brine volume v_b 27.25 ppt"
    assert rows["ice material"] == "sigma_f 0.6667 MPa (from S, T), sigma_c 2 MPa, E 8.043 GPa (from S, T), nu 0.3"
    assert rows["bonds"] == "tensile strength 0.635 MPa, cohesion 0.5774 MPa, friction angle 30 deg"
    # given values and defaults say so; no salinity row without salinity
    data["ice"]["material"] = {"flexural_strength_Pa": 0.5e6}
    data["ice"]["bonds"] = {"breakable": False}
    rows = _scenario_rows(data)
    assert "salinity, temperature" not in rows
    assert rows["ice material"] == ("sigma_f 0.5 MPa (given), sigma_c 2 MPa, E 0.1 GPa (contact.youngs_modulus_Pa), "
                                    "nu 0.3")
    assert rows["bonds"] == "tensile strength 0.4762 MPa, cohesion 0.5774 MPa, friction angle 30 deg, unbreakable"
    data["ice"]["level"] = {}
    rows = _scenario_rows(data)
    assert (rows["held edges"], rows["cracks"], rows["channels"]) == ("none", "none", "none")


def test_the_scenario_table_keeps_broken_ice_rows_for_floes_and_shows_bonded_floes():
    data = small_ship(duration=1.0)
    rows = _scenario_rows(data)
    assert rows["ice field"] == "floes" and rows["ice concentration"] == "0.4"
    assert rows["floe diameter"] == "lognormal: mean 1.6 m, spread 0.4 m, 1 to 3 m"
    assert rows["ice region"] == "x 9 to 55, y -7.5 to 7.5 m"
    assert not {"element diameter", "ice material", "bonds"} & set(rows)
    data["ice"].update(field="bonded_floes", level={"element_diameter_m": 0.5})
    rows = _scenario_rows(data)
    assert rows["ice concentration"] == "0.4" and rows["floe size"] == "Voronoi cells of seeds about 1.6 m apart"
    assert rows["element diameter"] == "0.5 m" and rows["ice region"] == "x 9 to 55, y -7.5 to 7.5 m"
    assert "floe diameter" not in rows and "held edges" not in rows and "ice material" in rows


def _formulas(path) -> str:
    return path.read_text(encoding="utf-8").split('<section id="formulas">')[1].split("</section>")[0]


def test_the_formulas_table_names_the_dem_statistic_beside_each_formula(ship_results, ship_report, tmp_path):
    """A ship's formulas give its mean resistance: beside the DEM's window mean, in a column that says so; a window
    that falls back to the run's second half is noted (a full-ship formula does not apply to it)."""
    from ilss.empirical import report_estimates

    formulas = _formulas(ship_report)
    assert ("<tr><th class=l>structure</th><th class=l>method</th><th class=l>the formula gives</th>"
            "<th>estimate [kN]</th><th>DEM window mean [kN]</th></tr>") in formulas
    with xr.open_dataset(ship_results, engine="h5netcdf") as ds:
        [lindqvist, _] = report_estimates(ds, parse_scenario(ds.attrs["scenario"]))
    mean = ice_resistance(ship_results)[0].mean_N
    assert (f"<tr><td class=l>ship</td><td class=l>Lindqvist (1989)</td><td class=l>mean resistance</td>"
            f"<td>{lindqvist['value_N'] / 1e3:.4g}</td><td>{mean / 1e3:.4g}</td></tr>") in formulas
    assert html.escape("a ship's formulas give its mean ice resistance, to compare with the window mean") in formulas
    assert "fallback" not in formulas
    with xr.open_dataset(ship_results, engine="h5netcdf") as ds:
        sc = parse_scenario(ds.attrs["scenario"])
        sc.loads.steady_start_s = None  # the ship is never wholly in the ice in 1.5 s
        ds.attrs["scenario"] = sc.to_toml()
        out = build_report(ds.load(), tmp_path / "fallback.html")
    note = ("ship: the steady window is a fallback, the run's 2nd half (never fully in the ice): it was never wholly "
            "in the ice, so a formula for the whole structure in the ice (a ship's Lindqvist and Riska) does not apply "
            "to that window")
    assert f'<p class="note">{html.escape(note)}</p>' in _formulas(out)
