"""The `ilss` command: version, check, run, demo --list, verify, bad input."""

import subprocess
import sys
from pathlib import Path

import pytest

from ilss import __version__
from ilss.cli import EXIT_BAD_INPUT, main


def test_version(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0
    assert __version__ in capsys.readouterr().out


def test_check_of_a_level_sheet_says_its_elements_material_and_what_sets_the_time_step(capsys):
    examples = Path(__file__).resolve().parents[1] / "examples"
    assert main(["check", str(examples / "pile_in_level_ice.toml")]) == 0
    out = capsys.readouterr().out
    assert "elements 0.6 m wide covering" in out and "floes at" not in out
    assert "(t_c/30 of contacts with structures and walls, t_c = " in out  # the pile's stiffer contacts
    assert "ice: sigma_f 0.4 MPa, sigma_c 1.5 MPa, E 0.5 GPa, nu 0.3; 1342 bonds" in out


def test_check_valid_and_invalid(tmp_path, capsys):
    good = tmp_path / "good.toml"
    good.write_text("[domain]\nx_max = 60.0\ny_max = 40.0\n[time]\nduration_s = 1.0\n")
    assert main(["check", str(good)]) == 0
    assert "valid" in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text("[contact]\nrestitution = 3\n")
    assert main(["check", str(bad)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "bad.toml, line 2" in err and "contact.restitution" in err and "1" in err


def test_missing_file(capsys):
    assert main(["run", "/nonexistent.toml"]) == EXIT_BAD_INPUT
    assert "cannot read" in capsys.readouterr().err


def test_demo_list(capsys):
    assert main(["demo", "--list"]) == 0
    assert "default" in capsys.readouterr().out


def test_verify_subset_prints_table():
    res = subprocess.run([sys.executable, "-m", "ilss.cli", "verify", "collisions"], capture_output=True,
                         text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "restitution" in res.stdout and "yes" in res.stdout


def test_scenario_doc(tmp_path):
    out = tmp_path / "s.md"
    assert main(["scenario-doc", "-o", str(out)]) == 0
    assert "## [ice.diameter]" in out.read_text()


def test_run_refuses_to_overwrite_results(tmp_path, capsys):
    sc = tmp_path / "s.toml"
    sc.write_text("[domain]\nx_max = 40.0\ny_max = 40.0\n[time]\nduration_s = 0.05\n")
    (tmp_path / "out").mkdir()
    old = tmp_path / "out" / "results.nc"
    old.write_bytes(b"earlier results")
    assert main(["run", str(sc), "-o", str(tmp_path / "out"), "-q"]) == EXIT_BAD_INPUT
    assert "exists" in capsys.readouterr().err and old.read_bytes() == b"earlier results"
    assert main(["run", str(sc), "-o", str(tmp_path / "out"), "-q", "--overwrite"]) == 0


def test_export_3da_and_vtk_and_read_them_back(tmp_path, capsys):
    from ilss.io.threeda import read_3da

    sc = tmp_path / "s.toml"
    sc.write_text("[domain]\nx_max = 40.0\ny_max = 40.0\n[time]\nduration_s = 0.1\n[output]\nframe_interval_s = 0.05\n")
    assert main(["run", str(sc), "-o", str(tmp_path / "out"), "-q"]) == 0
    results = tmp_path / "out" / "results.nc"
    assert main(["export", str(results), "--3da", str(tmp_path / "ANIMATION"), "--vtk", str(tmp_path / "pv")]) == 0
    anim = read_3da(tmp_path / "ANIMATION")
    assert len(anim.frames) == 3 and len(anim.frames[0].ids) > 10
    assert (tmp_path / "pv" / "ilss.pvd").exists()
    assert main(["export", str(results)]) == EXIT_BAD_INPUT
    assert main(["export", str(tmp_path / "missing.nc"), "--3da", "x"]) == EXIT_BAD_INPUT
    assert "missing.nc" in capsys.readouterr().err


def test_convert_a_parameter_file_with_a_hull(tmp_path, capsys):
    from ilss.hullforms import box
    from ilss.mesh import write_ilss_hull
    from ilss.scenario import load_scenario

    write_ilss_hull(box((-10, -3, -2), (10, 3, 1)), tmp_path / "hull.txt")
    (tmp_path / "PARAMS").write_text("Experiment duration 30\nr1disk = 1.5\nr2disk = 0.25\nreflection coefficient 0.4\n"
                                     "ship speed 1.0\n")
    (tmp_path / "sub").mkdir()
    out = tmp_path / "sub" / "scenario.toml"
    assert main(["convert", str(tmp_path / "PARAMS"), str(tmp_path / "hull.txt"), "-o", str(out)]) == 0
    sc = load_scenario(out)
    assert sc.time.duration_s == 30 and sc.ice.thickness_m == 0.5 and sc.contact.restitution == 0.4
    assert sc.ice.diameter.mean_m == 3.5 and sc.structures[0].motion.speed_m_s == 1.0
    from ilss.structures import build_bodies

    (body,) = build_bodies(sc, out.parent)  # the hull path is found from the scenario's folder
    assert len(body.mesh.triangles) == 12
    # placed in the default domain (stern 5 m inside x_min, centred in y), which is not periodic along x: it checks
    assert sc.structures[0].position_m == [15.0, 50.0, 0.0] and not sc.domain.periodic_x
    assert main(["check", str(out)]) == 0
    (tmp_path / "BAD").write_text("reflection coefficent 0.4\n")
    assert main(["convert", str(tmp_path / "BAD")]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "line 1" in err and "reflection coefficient" in err
    # a hull file that cannot be read, or is open below the waterline, is refused, naming it; nothing is written
    import trimesh

    (tmp_path / "empty.stl").write_text("solid x\nendsolid x\n")
    box = trimesh.creation.box(extents=(20.0, 6.0, 3.0))
    box.update_faces(box.face_normals[:, 2] > -0.5)  # no bottom
    box.export(tmp_path / "open.stl")
    for hull, why in (("missing.txt", "missing.txt"), ("empty.stl", "empty.stl"), ("open.stl", "below the waterline")):
        assert main(["convert", str(tmp_path / "PARAMS"), str(tmp_path / hull), "-o", str(tmp_path / "h.toml")]) \
            == EXIT_BAD_INPUT
        assert why in capsys.readouterr().err and not (tmp_path / "h.toml").exists()


def test_report_command_writes_html_and_prints_the_table(tmp_path, capsys):
    from pathlib import Path

    examples = Path(__file__).resolve().parents[1] / "examples"
    assert main(["run", str(examples / "barge_in_broken_ice.toml"), "-o", str(tmp_path), "-q"]) == 0
    capsys.readouterr()
    assert main(["report", str(tmp_path / "results.nc")]) == 0
    out = capsys.readouterr().out
    assert "Loads over the steady window" in out and "resistance" in out
    assert '<section id="statistics"' in (tmp_path / "report.html").read_text()
    import csv

    from ilss.analysis.statistics import structure_statistics
    with open(tmp_path / "report_statistics.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["quantity"] for r in rows] == ["Fx", "Fy", "Fz", "Mx", "My", "Mz", "resistance"]
    stats = structure_statistics(tmp_path / "results.nc")["barge"]
    assert float(rows[6]["mean"]) == pytest.approx(stats["resistance"].mean, rel=1e-12)
    assert float(rows[5]["p99"]) == pytest.approx(stats["Mz"].p99, rel=1e-12)
    assert main(["report", str(tmp_path / "nothing.nc")]) == EXIT_BAD_INPUT


def test_sweep_command_refuses_a_bad_sweep_file(tmp_path, capsys):
    bad = tmp_path / "sweep.toml"
    bad.write_text('base = "builtin:default"\n[parameters]\nconcentraton = [0.5]\n')
    assert main(["sweep", str(bad), "-o", str(tmp_path / "out")]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "sweep.toml" in err and "concentraton" in err and "the short names speed_m_s, concentration" in err


def _tiny_run(tmp_path, name="out"):
    """A 0.1 s run of the default field in a 40 m box: its results file."""
    sc = tmp_path / "tiny.toml"
    sc.write_text("[domain]\nx_max = 40.0\ny_max = 40.0\n[time]\nduration_s = 0.1\n[output]\nframe_interval_s = 0.05\n")
    assert main(["run", str(sc), "-o", str(tmp_path / name), "-q"]) == 0
    return tmp_path / name / "results.nc"


def test_no_command_writes_over_its_input_or_an_existing_file_unasked(tmp_path, capsys):
    results = _tiny_run(tmp_path)
    before = results.read_bytes()
    assert main(["export", str(results), "--3da", str(results)]) == EXIT_BAD_INPUT
    assert main(["report", str(results), "-o", str(results)]) == EXIT_BAD_INPUT
    assert results.read_bytes() == before and "would overwrite the input" in capsys.readouterr().err
    params = tmp_path / "PARAMS"
    params.write_text("Experiment duration 30\n")
    mine = tmp_path / "mine.toml"
    mine.write_text("# my scenario\n")
    assert main(["convert", str(params), "-o", str(params)]) == EXIT_BAD_INPUT
    assert main(["convert", str(params), "-o", str(mine)]) == EXIT_BAD_INPUT
    assert params.read_text() == "Experiment duration 30\n" and mine.read_text() == "# my scenario\n"
    assert "--overwrite" in capsys.readouterr().err
    assert main(["convert", str(params), "-o", str(params), "--overwrite"]) == EXIT_BAD_INPUT
    assert "would overwrite the input" in capsys.readouterr().err and params.read_text() == "Experiment duration 30\n"
    assert main(["convert", str(params), "-o", str(mine), "--overwrite"]) == 0 and "[time]" in mine.read_text()
    # a demo replaces another demo's results, not those of the user's scenario (refused before anything runs)
    assert main(["demo", "drift", "-o", str(results.parent), "-q"]) == EXIT_BAD_INPUT
    assert results.read_bytes() == before and "exists" in capsys.readouterr().err
    from ilss.cli import _demo_run
    from ilss.scenario import builtin_scenario
    from ilss.simulation import ResultsReporter, Simulation

    with Simulation(builtin_scenario("cone"), threads=1) as sim:
        ResultsReporter(sim, tmp_path / "demo.nc").close("complete")  # an older demo's: known by its scenario
    assert _demo_run(tmp_path / "demo.nc") and not _demo_run(results) and not _demo_run(tmp_path / "none.nc")
    import h5py

    with h5py.File(results, "a") as f:  # a demo's results whose built-in scenario has changed since
        f.attrs["origin"] = "ilss demo drift"
    assert _demo_run(results)


def test_overwrite_keeps_the_checkpoint_of_a_run_when_the_new_scenario_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.nc").write_bytes(b"earlier results")
    (out / "checkpoint.npz").write_bytes(b"earlier checkpoint")
    bad = tmp_path / "bad.toml"
    bad.write_text("[domain]\nx_max = 40.0\ny_max = 40.0\n[time]\nduration_s = 1.0\ndt_s = 0.5\n")
    assert main(["run", str(bad), "-o", str(out), "-q", "--overwrite"]) == EXIT_BAD_INPUT
    assert "dt_s" in capsys.readouterr().err
    assert (out / "checkpoint.npz").read_bytes() == b"earlier checkpoint"
    # a checkpoint that is not one (or is empty) is refused with its name, not a traceback
    for content in (b"earlier checkpoint", b""):
        (out / "checkpoint.npz").write_bytes(content)
        assert main(["run", str(bad), "-o", str(out), "-q", "--resume"]) == EXIT_BAD_INPUT
        assert "checkpoint.npz: unreadable checkpoint" in capsys.readouterr().err


def test_files_that_are_not_results_and_arguments_out_of_range_get_messages(tmp_path, capsys):
    import h5py

    results = _tiny_run(tmp_path)
    text, truncated, foreign = tmp_path / "text.nc", tmp_path / "cut.nc", tmp_path / "other.nc"
    text.write_text("not a results file\n")
    truncated.write_bytes(results.read_bytes()[:4000])
    with h5py.File(foreign, "w") as f:
        f["x"] = [1.0, 2.0]
    for path in (text, truncated, foreign):
        for argv in (["report", str(path)], ["export", str(path), "--3da", str(tmp_path / "A")],
                     ["export", str(path), "--vtk", str(tmp_path / "pv")]):
            assert main(argv) == EXIT_BAD_INPUT, argv
            err = capsys.readouterr().err
            assert str(path) in err and "expected a results.nc written by 'ilss run'" in err
    assert main(["report", str(results), "--start", "100"]) == EXIT_BAD_INPUT
    assert "allowed 0 <= start < 0.1 s" in capsys.readouterr().err
    assert main(["verify", "nosuch"]) == EXIT_BAD_INPUT
    assert "no check named nosuch; allowed: " in capsys.readouterr().err


@pytest.mark.parametrize("toml, expected", [
    ("[time]\nduration_s = inf\n", "line 2: key 'time.duration_s' = inf: Input should be a finite number"),
    ('[ice]\nfield = "level"\nthickness_m = 0.3\n[ice.region]\nx_min = 0.0\nx_max = 0.5\n',
     "holds 0 element(s) of ice.level.element_diameter_m"),
    ("[domain]\nx_max = 10.0\ny_max = 10.0\n[ice.diameter]\nmean_m = 4.0\nmax_m = 8.0\n",
     "ice.region): the largest floe drawn from ice.diameter, 5.27426 m does not fit the 10 m x extent"),
    ('[[structures]]\nname = "jacket"\n[structures.shape]\nkind = "multi_leg"\n'
     "leg_positions_m = [\n  [0.0, 0.0],\n  [4.0, 0.0]\n]\ndiameter_m = -1.0\n",  # an item alone on its line
     "line 9: key 'structures.0.shape.diameter_m'"),
    ("[[ice.level.channels]]\nx_min = 5.0\nx_max = 1.0\ny_min = 0.0\ny_max = 1.0\n",
     "line 3: key 'ice.level.channels.0.x_max'"),
    ("[[ice.level.channels]]\nx_min = 0.0\nx_max = 1.0\ny_min = 0.0\ny_max = 1.0\n"  # the second one's own line
     "[[ice.level.channels]]\nx_min = 5.0\nx_max = 1.0\ny_min = 0.0\ny_max = 1.0\n",
     "line 8: key 'ice.level.channels.1.x_max'"),
    ('name = "[trial #3 \\" [a]"  # a comment [\n[time]\nsegments = 2\n',  # brackets and # in a string
     "line 3: key 'time.segments'"),
    ("[ice.diameter]\nmean_m = 50.0\nmin_m = 2.0\nmax_m = 3.0\ndistribution = \"lognormal\"\nspread_m = 10.0\n",
     "ice field (ice.diameter, ice.concentration, ice.region): lognormal diameters"),
    ('[ice]\nfield = "level"\nthickness_m = 0.3\n[ice.level]\nelement_diameter_m = 0.6\n[[ice.level.channels]]\n'
     "x_min = -1000.0\nx_max = 1000.0\ny_min = -1000.0\ny_max = 1000.0\n", "ice.level.channels leave 0 element(s)"),
    ('[[structures]]\nname = "s"\nshape = { path = "x.stl" }\n',
     "line 3: key 'structures.0.shape': needs kind = one of 'icebreaker', 'cone', 'pile'"),
    ('[[structures]]\nname = "s"\nshape = { kind = "file", path = "none.stl" }\n',
     "structures[0] ('s', none.stl): "),
])
def test_scenarios_refused_with_the_key_and_line(tmp_path, capsys, toml, expected):
    sc = tmp_path / "s.toml"
    sc.write_text(toml)
    assert main(["check", str(sc)]) == EXIT_BAD_INPUT
    assert expected in capsys.readouterr().err


def test_a_sweep_whose_cases_fail_exits_non_zero(tmp_path, capsys):
    sweep = tmp_path / "sweep.toml"
    sweep.write_text('[base]\n[[base.structures]]\nname = "ship"\nshape = { kind = "file", path = "none.stl" }\n'
                     '[parameters]\nseed = [1]\n[run]\nduration_s = 0.1\n')
    assert main(["sweep", str(sweep), "-o", str(tmp_path / "out"), "--workers", "1"]) == 1
    out = capsys.readouterr()
    assert "1 of 1 cases failed" in out.err and (tmp_path / "out" / "sweep.nc").is_file()
    assert "  failed: seed=1: " in out.err and "none.stl" in out.err  # the case and why, on the terminal
    assert "Ice resistance of each case" in out.out and "│ 1    │ failed │ nan" in out.out  # its row in the table


def test_the_sweep_table_of_a_sweep_without_parameters_has_the_base_as_its_one_row(capsys):
    import xarray as xr

    from ilss.cli import _print_sweep
    names = ("steady_start_s", "resistance_mean", "resistance_std", "resistance_max", "resistance_peak")
    ds = xr.Dataset({name: ((), value) for name, value in zip(names, (5.0, 2e4, 3e3, 4e4, 9e5))})
    _print_sweep(ds.assign(status=((), "complete")))
    assert "│ base │ complete │ 5.0 " in capsys.readouterr().out


def test_a_replaced_run_leaves_no_load_series_of_its_own_behind(tmp_path, capsys):
    """run --overwrite (or a demo replacing a demo) removes the replaced run's loads_*.csv and its report; a run
    without structures has no panel pressures, and says so."""
    from ilss.loads import panel_pressure
    from ilss.scenario import ScenarioError

    examples = Path(__file__).resolve().parents[1] / "examples"
    out = tmp_path / "out"
    assert main(["run", str(examples / "barge_in_broken_ice.toml"), "-o", str(out), "-q"]) == 0
    assert (out / "loads_barge.csv").exists()
    assert main(["report", str(out / "results.nc")]) == 0 and (out / "report_statistics.csv").exists()
    assert main(["run", str(examples / "floe_in_current.toml"), "-o", str(out), "-q", "--overwrite"]) == 0
    assert not list(out.glob("loads_*.csv")) and not list(out.glob("report*"))  # nor its report
    with pytest.raises(ScenarioError, match="no structure, so no panel pressures"):
        panel_pressure(out / "results.nc")


def test_a_structure_driven_out_of_its_domain_is_warned_of(tmp_path):
    """The barge example run for 60 s instead of 3: at 1 m/s its bow (x = 10 m) passes the domain's x_max = 40 m at
    t = 30 s; `ilss check` says so in one line and still accepts the scenario. The example as it is gets no warning."""
    import shutil

    examples = Path(__file__).resolve().parents[1] / "examples"
    shutil.copy(examples / "barge.hull", tmp_path)
    text = (examples / "barge_in_broken_ice.toml").read_text()
    assert "duration_s = 3.0" in text
    (tmp_path / "long.toml").write_text(text.replace("duration_s = 3.0", "duration_s = 60.0"))
    (tmp_path / "short.toml").write_text(text)
    for name, warned in (("long.toml", True), ("short.toml", False)):
        res = subprocess.run([sys.executable, "-m", "ilss.cli", "check", str(tmp_path / name)], capture_output=True,
                             text=True, timeout=300)
        assert res.returncode == 0, res.stderr
        line = "warning: structures[0] ('barge', barge.hull): its motion takes it past domain.x_max = 40 m at t = 30"
        assert (line in res.stderr) == warned, res.stderr
