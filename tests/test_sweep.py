"""Parameter sweeps on Dask: cases, a local cluster, a worker killed mid-case, reruns, failures, errors."""

import errno
import json
import math
import os
import signal
import threading
import time

import numpy as np
import pytest
import tomli_w
import xarray as xr
from test_loads import small_ship

from ilss.hullforms import icebreaker_hull
from ilss.loads import ice_resistance
from ilss.mesh import write_ilss_hull
from ilss.scenario import ScenarioError, parse_scenario
from ilss.sweep import WORKER_ENV, case_dir, cases, collect, load_sweep, plot_sweep, run_case, run_sweep


def tiny_ship(**kw) -> dict:
    """small_ship for 2 s with the ice from x = 2 m (the bow in it from the start), steady from 0.5 s."""
    data = small_ship(duration=2.0, **kw)
    data["ice"]["region"]["x_min"] = 2.0
    data["loads"]["steady_start_s"] = 0.5
    return data


def write_sweep(folder, parameters, base=None, run=None, name="sweep.toml"):
    data = {"base": tiny_ship() if base is None else base, "parameters": parameters}
    if run:
        data["run"] = run
    path = folder / name
    path.write_text(tomli_w.dumps(data))
    return path


@pytest.fixture(scope="module")
def cluster():
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, env=dict(WORKER_ENV),
                      dashboard_address=":0") as c:
        yield c


def test_cases_are_the_product_and_set_the_scenario_keys(tmp_path):
    path = write_sweep(tmp_path, {"speed_m_s": [0.5, 1.0], "seed": [1, 2, 3],
                                  "contact.friction_ice_structure": [0.05]}, run={"duration_s": 2.5})
    sweep = load_sweep(path)
    cs = cases(sweep)
    assert len(cs) == 6
    assert cs[0]["name"] == "speed_m_s=0.5,seed=1,contact.friction_ice_structure=0.05"
    assert cs[-1]["values"] == {"speed_m_s": 1.0, "seed": 3, "contact.friction_ice_structure": 0.05}
    sc = cs[-1]["scenario"]
    assert sc["structures"][0]["motion"]["speed_m_s"] == 1.0 and sc["seed"] == 3
    assert sc["contact"]["friction_ice_structure"] == 0.05 and sc["time"]["duration_s"] == 2.5
    assert sweep.base["structures"][0]["motion"]["speed_m_s"] == 1.0  # the base is left as it was
    assert len({case_dir(c["name"]) for c in cs}) == 6
    assert case_dir("path=a/b") != case_dir("path=a_b") and "/" not in case_dir("path=a/b")
    # a base file relative to the sweep file; its folder is where its mesh files are looked up
    (tmp_path / "in").mkdir()
    (tmp_path / "in" / "ship.toml").write_text(tomli_w.dumps(tiny_ship()))
    (tmp_path / "s2.toml").write_text('base = "in/ship.toml"\n[parameters]\nthickness_m = [0.3, 0.4]\n')
    sweep = load_sweep(tmp_path / "s2.toml")
    assert sweep.base_dir == (tmp_path / "in").resolve()
    assert [c["scenario"]["ice"]["thickness_m"] for c in cases(sweep)] == [0.3, 0.4]
    assert cases(sweep)[0]["base_dir"] == str((tmp_path / "in").resolve())
    # the short names for the ice's initial drift and the current set the x component of each, and only that
    (tmp_path / "s3.toml").write_text('base = "in/ship.toml"\n[parameters]\ndrift_m_s = [0.1]\n'
                                      'current_m_s = [0.4]\n')
    (case,) = cases(load_sweep(tmp_path / "s3.toml"))
    assert case["scenario"]["ice"]["drift_m_s"][0] == 0.1 and case["scenario"]["water"]["current_m_s"][0] == 0.4
    assert case["scenario"]["water"]["current_m_s"][1:] == tiny_ship().get("water", {}).get("current_m_s",
                                                                                           [0.0, 0.0, 0.0])[1:]


def test_local_sweep_gives_a_dataset_and_a_rerun_runs_nothing(tmp_path, capsys):
    path = write_sweep(tmp_path, {"speed_m_s": [0.5, 1.0], "concentration": [0.3, 0.5]})
    sweep = load_sweep(path)
    out = tmp_path / "out"
    t0 = time.perf_counter()
    ds = run_sweep(sweep, out, workers=2, progress=False)
    print(f"2 x 2 sweep on 2 workers: {time.perf_counter() - t0:.1f} s")
    assert ds["resistance_mean"].shape == (2, 2) and ds["resistance_mean"].dims == ("speed_m_s", "concentration")
    assert (ds["status"].values == "complete").all()
    assert np.isfinite(ds["resistance_mean"].values).all() and (ds["resistance_mean"].values > 0).all()
    assert np.isfinite(ds["resistance_std"].values).all()
    assert (ds["resistance_peak"].values >= ds["resistance_max"].values).all()
    assert (ds["resistance_max"].values >= ds["resistance_mean"].values).all()
    assert (ds["resistance_p99"].values > ds["resistance_p95"].values).all()
    # the ship heads along +x, so its resistance is -Fx over the same window; every component has its statistics
    assert np.allclose(ds["Fx_mean"].values, -ds["resistance_mean"].values, rtol=1e-9)
    assert np.allclose(ds["Fx_std"].values, ds["resistance_std"].values, rtol=1e-6)
    assert ((ds["Fy_min"] <= ds["Fy_mean"]) & (ds["Fy_mean"] <= ds["Fy_max"])).all()
    assert ds["Mz_max"].attrs["units"] == "N m" and ds["Fz_std"].attrs["units"] == "N"
    assert (ds["steady_start_s"].values == 0.5).all()  # the base's loads.steady_start_s
    assert np.isfinite(ds["Mz_max"].values).all() and (ds["Fz_std"].values > 0).all()
    # each entry is that case's own results file, run with that case's values
    case = next(c for c in cases(sweep) if c["values"] == {"speed_m_s": 1.0, "concentration": 0.3})
    results = out / case_dir(case["name"]) / "results.nc"
    with xr.open_dataset(results, engine="h5netcdf") as r:
        sc = parse_scenario(r.attrs["scenario"])
        expected = ice_resistance(r)[0].mean_N
    assert sc.structures[0].motion.speed_m_s == 1.0 and sc.ice.concentration == 0.3
    assert ds["resistance_mean"].sel(speed_m_s=1.0, concentration=0.3).item() == pytest.approx(expected, rel=1e-12)
    with xr.open_dataset(out / "sweep.nc", engine="h5netcdf") as saved:
        assert np.allclose(saved["resistance_mean"].values, ds["resistance_mean"].values)
        assert list(saved["status"].values.ravel()) == ["complete"] * 4
    files = plot_sweep(ds, tmp_path / "plots")
    assert [f.name for f in files] == ["resistance_vs_speed_m_s.png", "resistance_vs_concentration.png"]
    assert all(f.stat().st_size > 1000 for f in files)
    # a second run finds every case complete and runs none
    mtimes = {p: p.stat().st_mtime_ns for p in out.glob("*/results.nc")}
    assert len(mtimes) == 4
    again = run_sweep(load_sweep(path), out, workers=2, progress=True)
    assert (again["status"].values == "skipped").all()
    assert {p: p.stat().st_mtime_ns for p in out.glob("*/results.nc")} == mtimes
    assert np.array_equal(again["resistance_mean"].values, ds["resistance_mean"].values)
    # run_case alone skips too
    assert run_case(case, str(out))["status"] == "skipped"
    # nor is it in the Dataset gathered from the folders (their records say complete, of the other scenario)
    other = load_sweep(write_sweep(tmp_path, {"speed_m_s": [0.5, 1.0], "concentration": [0.3, 0.5]},
                                   run={"duration_s": 1.0}, name="c.toml"))
    assert (collect(other, out)["status"].values == "missing").all()
    # a changed sweep (another duration) is not mistaken for the finished one
    changed = load_sweep(write_sweep(tmp_path, {"speed_m_s": [0.5]}, run={"duration_s": 1.0}, name="b.toml"))
    assert run_case(cases(changed)[0], str(tmp_path / "other"))["status"] == "complete"


def test_two_attempts_at_one_case_at_once_both_complete_and_spoil_nothing(tmp_path, monkeypatch):
    """A worker the scheduler gives up on may still be running its case when the case is run again. Each attempt
    writes into a folder of its own: with one shared file (and a reopen after every sample) the first attempt
    failed with KeyError: 'sample' when the second replaced the file under it."""
    import ilss.results

    import ilss.simulation

    monkeypatch.setattr(ilss.results, "SYNC_EVERY_S", -1.0)  # reopen the file by its path after every sample
    case = cases(load_sweep(write_sweep(tmp_path, {"speed_m_s": [0.5]})))[0]
    out = tmp_path / "out"
    run_case(case, str(tmp_path / "compiled"))
    results, reached = {}, [threading.Event(), threading.Event()]
    report = ilss.simulation.ResultsReporter.report

    def report_and_meet(self, sim):
        """At the 10th sample each attempt waits for the other: both are then writing at once."""
        report(self, sim)
        if sim.step_count == 10 * self.series_every:
            k = int(threading.current_thread().name[-1])
            reached[k].set()
            assert reached[1 - k].wait(120), "the other attempt never got this far"

    monkeypatch.setattr(ilss.simulation.ResultsReporter, "report", report_and_meet)

    def attempt(k):
        results[k] = run_case(case, str(out))

    threads = [threading.Thread(target=attempt, args=(k,), name=f"attempt-{k}") for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert [results[k]["status"] for k in range(2)] == ["complete", "complete"]
    folder = out / case_dir(case["name"])
    assert sorted(f.name for f in folder.iterdir()) == [".lock", "case.json", "loads_ship.csv", "results.nc"]
    with xr.open_dataset(folder / "results.nc", engine="h5netcdf") as r:
        assert r.attrs["status"] == "complete"
        assert np.allclose(r["time"].values, 0.05 * np.arange(41))  # 2 s at 0.05 s, nothing lost or repeated


def test_the_folder_of_a_killed_attempt_is_removed_and_a_live_one_kept(tmp_path):
    fcntl = pytest.importorskip("fcntl")

    case = cases(load_sweep(write_sweep(tmp_path, {"speed_m_s": [0.5]}, run={"duration_s": 0.6})))[0]
    folder = tmp_path / case_dir(case["name"])
    killed, live = folder / ".attempt-killed", folder / ".attempt-live"
    for f in (killed, live):
        f.mkdir(parents=True)
        (f / "results.nc").write_bytes(b"half written")
    (killed / ".lock").touch()
    with open(live / ".lock", "a") as held:
        fcntl.flock(held, fcntl.LOCK_EX)  # what a running attempt holds
        assert run_case(case, str(tmp_path))["status"] == "complete"
        assert not killed.exists() and (live / "results.nc").is_file()
    assert sorted(f.name for f in folder.iterdir()) == [".attempt-live", ".lock", "case.json", "loads_ship.csv",
                                                         "results.nc"]


def test_a_failed_attempt_leaves_a_complete_result_in_place_and_a_folder_without_flock_still_runs(tmp_path,
                                                                                                    monkeypatch):
    import ilss.sweep as sweep

    pytest.importorskip("fcntl")

    case = cases(load_sweep(write_sweep(tmp_path, {"speed_m_s": [0.5]}, run={"duration_s": 0.6})))[0]
    folder = tmp_path / case_dir(case["name"])
    assert run_case(case, str(tmp_path))["status"] == "complete"
    complete = (folder / "results.nc").read_bytes()
    # an attempt at the same case that started before the first finished, and then failed
    work, held = sweep._start_attempt(folder)
    (work / "results.nc").write_bytes(b"half written")
    failed = {"name": case["name"], "status": "failed", "error": "RuntimeError: unstable", "seconds": 1.0}
    assert sweep._finish_attempt(folder, work, held, case, failed) == {**failed, "status": "skipped", "error": None}
    assert (folder / "results.nc").read_bytes() == complete and not work.exists()
    assert json.loads((folder / "case.json").read_text())["status"] == "complete"
    # NFS without lockd: flock fails with ENOLCK; the case runs without locks and removes no other folder
    def no_lockd(f, how):
        raise OSError(errno.ENOLCK, "No locks available")

    monkeypatch.setattr(sweep.fcntl, "flock", no_lockd)
    (folder / ".attempt-unknown").mkdir()
    (folder / "results.nc").unlink()
    assert run_case(case, str(tmp_path))["status"] == "complete"
    assert (folder / ".attempt-unknown").is_dir() and (folder / "results.nc").is_file()


def test_sweep_survives_a_worker_killed_in_the_middle(tmp_path, cluster):
    from distributed import Client

    path = write_sweep(tmp_path, {"speed_m_s": [0.5, 1.0], "seed": [1, 2]})
    out = tmp_path / "out"
    killed = []
    stop = threading.Event()
    spy = Client(cluster.scheduler_address)

    def kill_a_busy_worker():
        """After the first case is done, SIGKILL a worker that is running a case."""
        while not stop.is_set():
            if any(out.glob("*/case.json")):
                busy = [w for w, keys in spy.processing().items() if keys]
                if busy:
                    pid = spy.run(os.getpid, workers=[busy[0]])[busy[0]]
                    os.kill(pid, signal.SIGKILL)
                    killed.append(pid)
                    return
            time.sleep(0.02)

    thread = threading.Thread(target=kill_a_busy_worker, daemon=True)
    thread.start()
    try:
        t0 = time.perf_counter()
        ds = run_sweep(load_sweep(path), out, scheduler=cluster.scheduler_address, progress=False)
        print(f"2 x 2 sweep, one worker killed: {time.perf_counter() - t0:.1f} s")
    finally:
        stop.set()
        thread.join(5)
        spy.close()
    assert killed, "no worker was killed: the test did not test anything"
    assert ds["resistance_mean"].dims == ("speed_m_s", "seed") and ds["resistance_mean"].shape == (2, 2)
    # a case whose worker died after writing its results is found complete ("skipped") when it is rerun
    records = [json.loads(f.read_text()) for f in out.glob("*/case.json")]
    assert np.isin(ds["status"].values, ["complete", "skipped"]).all(), [r for r in records if r.get("traceback")]
    assert np.isfinite(ds["resistance_mean"].values).all()
    assert len(list(out.glob("*/results.nc"))) == 4
    # seeds: the error bars of the plot are the spread of the seeds' means
    assert ds["resistance_mean"].std("seed").min() > 0
    assert [f.name for f in plot_sweep(ds, tmp_path)] == ["resistance_vs_speed_m_s.png"]


def test_a_failed_case_is_reported_the_others_complete_and_a_rerun_retries_it(tmp_path, cluster, capsys):
    write_ilss_hull(icebreaker_hull(length_m=20.0, beam_m=4.0, draught_m=1.5, depth_m=3.0), tmp_path / "hull.txt")
    base = tiny_ship()
    base["structures"][0]["shape"] = {"kind": "file", "path": "hull.txt"}
    path = write_sweep(tmp_path, {"structures.0.shape.path": ["hull.txt", "late.txt"]}, base=base)
    out = tmp_path / "out"
    ds = run_sweep(load_sweep(path), out, scheduler=cluster.scheduler_address, progress=False)
    status = ds["status"].to_series().to_dict()
    assert status == {"hull.txt": "complete", "late.txt": "failed"}
    assert "late.txt" in ds["error"].sel({"structures.0.shape.path": "late.txt"}).item()
    assert math.isnan(ds["resistance_mean"].sel({"structures.0.shape.path": "late.txt"}).item())
    assert np.isfinite(ds["resistance_mean"].sel({"structures.0.shape.path": "hull.txt"}).item())
    assert "failed" in capsys.readouterr().err
    failed = [r for r in (json.loads(f.read_text()) for f in out.glob("*/case.json")) if r["status"] == "failed"]
    assert len(failed) == 1 and "Traceback" in failed[0]["traceback"]  # for a diagnosis, beside the error
    with xr.open_dataset(out / "sweep.nc", engine="h5netcdf") as saved:
        assert saved["status"].sel({"structures.0.shape.path": "late.txt"}).item() == "failed"
    # the missing mesh turns up: the rerun runs the failed case only
    write_ilss_hull(icebreaker_hull(length_m=20.0, beam_m=4.0, draught_m=1.5, depth_m=3.0), tmp_path / "late.txt")
    again = run_sweep(load_sweep(path), out, scheduler=cluster.scheduler_address, progress=False)
    assert again["status"].to_series().to_dict() == {"hull.txt": "skipped", "late.txt": "complete"}
    assert np.isfinite(again["resistance_mean"].values).all()


@pytest.mark.parametrize("parameters, words", [
    ({"concentration": [0.5, 1.5]}, ["parameters.concentration", "1.5", "ice.concentration", "line {line}"]),
    ({"ice.concentratio": [0.5]}, ["parameters.ice.concentratio", "unknown key", "concentration"]),
    ({"speed": [1.0]}, ["parameters.speed", "unknown parameter 'speed'; allowed: the short names speed_m_s"]),
    ({"thickness_m": 0.3}, ["parameters.thickness_m", "non-empty list"]),
    ({"seed": []}, ["parameters.seed", "non-empty list"]),
    ({"seed": [1, 1]}, ["parameters.seed", "repeated"]),
    ({"structures.3.friction": [0.1]}, ["parameters.structures.3.friction", "no entry 3"]),
    ({"ice.concentration.x": [0.1]}, ["parameters.ice.concentration.x", "not a table"]),
    ({"time.dt_s": ["fast"]}, ["parameters.time.dt_s", "fast"]),
])
def test_load_sweep_errors_name_the_file_and_the_key(tmp_path, parameters, words):
    path = write_sweep(tmp_path, parameters)
    with pytest.raises(ScenarioError) as err:
        load_sweep(path)
    message = str(err.value)
    assert str(path) in message
    lines = path.read_text().splitlines()
    line = 2 + lines.index("[parameters]")  # the first parameter's line
    for word in (w.format(line=line) for w in words):
        assert word in message, message


def test_a_sweep_with_cases_that_are_not_valid_scenarios_is_refused_before_any_runs(tmp_path):
    """Each value is valid on its own; together with the base (elements 0.8 m wide) a 1.2 m thickness is not, and the
    refusal names each such case and why."""
    base = tiny_ship()
    base["ice"] = {**base["ice"], "field": "level", "level": {"element_diameter_m": 0.8}}
    path = write_sweep(tmp_path, {"thickness_m": [0.3, 1.2, 1.5], "seed": [1, 2]}, base=base)
    with pytest.raises(ScenarioError) as err:
        load_sweep(path)
    message = str(err.value)
    assert message.startswith(f"{path}: 4 of 6 cases are not valid scenarios, so none was run")
    for case in ("thickness_m=1.2,seed=1", "thickness_m=1.5,seed=2"):
        assert f"case {case}" in message
    assert "element_diameter_m = 0.8 m must be at least thickness_m = 1.2 m" in message
    assert "thickness_m=0.3" not in message
    assert not (tmp_path / "out").exists()


def test_load_sweep_errors_in_the_base_and_run_tables(tmp_path):
    path = tmp_path / "s.toml"
    (tmp_path / "ship.toml").write_text(tomli_w.dumps(tiny_ship()))
    for text, words in [
        ('base = "missing.toml"\n', ["key 'base'", "missing.toml"]),
        ('base = "builtin:nothing"\n', ["key 'base'", "nothing"]),
        ('parameters = {seed = [1]}\n', ["'base' is missing"]),
        ('base = "builtin:default"\nrepeats = 3\n', ["unknown key 'repeats'"]),
        ('base = "builtin:default"\n[run]\nduration_s = -1\n', ["run.duration_s", "-1"]),
        ('base = "builtin:default"\n[run]\nthreads = 2\n', ["run.threads", "unknown key"]),
        ('base = "ship.toml"\n[run]\nduration_s = 0.3\n', ["run.duration_s = 0.3", "steady_start_s = 0.5 s leaves"]),
        ('base = "builtin:default"\n[parameters]\nice.concentration = [0.5]\n', ["parameters.ice", "quotes"]),
        ('base = "builtin:cone"\n[parameters]\nspeed_m_s = [1.0]\n', ["parameters.speed_m_s", "motion.kind"]),
        ('base = "ship.toml"\n[parameters]\n"ice.diameter.mean_m" = [-0.5]\n', ["line 3", "diameter.mean_m"]),
        ('base = [1', ["not valid TOML"]),
    ]:
        path.write_text(text)
        with pytest.raises(ScenarioError) as err:
            load_sweep(path)
        assert str(path) in str(err.value)
        for word in words:
            assert word in str(err.value), (text, str(err.value))
