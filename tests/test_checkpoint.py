"""Checkpoints: a run killed (SIGKILL) or interrupted (SIGINT) and resumed ends bit for bit as an uninterrupted one."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import tomli_w
import xarray as xr

SCENARIO = {
    "name": "restart", "seed": 5,
    "domain": {"x_min": -10.0, "x_max": 50.0, "y_min": -10.0, "y_max": 10.0, "z_min": -4.0, "z_max": 3.0,
               "periodic_x": False, "periodic_y": True},
    "ice": {"concentration": 0.6, "thickness_m": 0.3, "region": {"x_min": 8.0, "x_max": 48.0},
            "drift_m_s": [-0.3, 0.0, 0.0],
            "diameter": {"distribution": "lognormal", "mean_m": 1.8, "spread_m": 0.5, "min_m": 1.0, "max_m": 3.5}},
    "water": {"current_m_s": [-0.2, 0.05, 0.0]},
    "contact": {"youngs_modulus_Pa": 1.0e8},
    "structures": [{"name": "barge", "shape": {"kind": "icebreaker", "length_m": 12.0, "beam_m": 3.0,
                                               "draught_m": 1.0, "depth_m": 2.0},
                    "motion": {"kind": "constant", "speed_m_s": 1.0}}],
    "time": {"duration_s": 4.0, "steps_per_contact": 15},
    "output": {"frame_interval_s": 0.5, "series_interval_s": 0.05, "checkpoint_every_steps": 1000,
               "checkpoint_wall_s": 0.0},
}
FRAME_VARS = ("position", "quaternion", "velocity", "angular_velocity", "frame_time", "structure_position")
SERIES_VARS = ("time", "kinetic_energy", "contacts", "structure_force", "structure_moment", "structure_force_peak",
               "structure_force_peak_along")
#: per-panel interval means: a freshly compiled kernel and the same kernel loaded from Numba's cache were seen
#: to differ in one panel by 1 ulp (the floe state stays bitwise equal), so these compare to 1e-13
PANEL_RTOL = 1e-13


def _ilss(*args, wait=True):
    cmd = [sys.executable, "-m", "ilss.cli", "run", *args, "-q", "--threads", "1"]
    if wait:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    root = tmp_path_factory.mktemp("restart")
    (root / "s.toml").write_text(tomli_w.dumps(SCENARIO))
    res = _ilss(str(root / "s.toml"), "-o", str(root / "ref"))
    assert res.returncode == 0, res.stderr
    return root


def _stop_after_checkpoint(root, out, how, writes, fraction):
    """Start the run; signal it (how) a fraction of a checkpoint interval after its checkpoint has been written
    `writes` times (>= 2). Counted in the run's own steps (the run writes 13 checkpoints, one per 1000 steps), so
    where it stops does not depend on how fast the machine is."""
    proc = _ilss(str(root / "s.toml"), "-o", str(out), wait=False)
    ckpt = out / "checkpoint.npz"
    seen, stamps = None, []
    t0 = time.monotonic()
    while len(stamps) < writes:
        assert proc.poll() is None, f"the run ended before the signal ({writes} writes): {proc.stderr.read()}"
        assert time.monotonic() - t0 < 300
        try:
            st = ckpt.stat()
        except FileNotFoundError:
            st = None
        if st is not None and (st.st_ino, st.st_mtime_ns) != seen:
            seen = (st.st_ino, st.st_mtime_ns)
            stamps.append(time.monotonic())
        time.sleep(0.002)
    time.sleep(fraction * (stamps[-1] - stamps[-2]))
    proc.send_signal(how)
    proc.wait(timeout=120)
    return proc


def _same_results(a, b):
    da, db = xr.open_dataset(a / "results.nc"), xr.open_dataset(b / "results.nc")
    assert db.attrs["status"] == "complete"
    for name in FRAME_VARS + SERIES_VARS:
        np.testing.assert_array_equal(da[name].values, db[name].values, err_msg=name)
    np.testing.assert_allclose(da["panel_normal_force"].values, db["panel_normal_force"].values, rtol=PANEL_RTOL,
                               atol=PANEL_RTOL * float(np.abs(da["panel_normal_force"].values).max()))
    assert np.all(np.diff(db["time"].values) > 0)  # every sample exactly once
    assert (a / "loads_barge.csv").read_text() == (b / "loads_barge.csv").read_text()


def test_sigkill_at_a_random_step_then_resume_is_bitwise_identical(reference):
    rng = np.random.default_rng(int(time.time()))
    writes, fraction = int(rng.integers(2, 11)), float(rng.uniform(0.0, 1.0))
    out = reference / "killed"
    proc = _stop_after_checkpoint(reference, out, signal.SIGKILL, writes, fraction)
    assert proc.returncode == -signal.SIGKILL, f"the run ended before the kill ({writes} writes + {fraction:.2f})"
    res = _ilss(str(reference / "s.toml"), "-o", str(out), "--resume")
    assert res.returncode == 0, res.stderr
    _same_results(reference / "ref", out)


def test_sigint_writes_a_checkpoint_and_says_how_to_resume(reference):
    out = reference / "interrupted"
    proc = _stop_after_checkpoint(reference, out, signal.SIGINT, 2, 0.5)
    err = proc.stderr.read()
    assert proc.returncode == 130 and "--resume" in err
    status = xr.open_dataset(out / "results.nc").attrs["status"]
    assert status.startswith("interrupted") and "SIGINT" in status and "checkpoint written" in status
    res = _ilss(str(reference / "s.toml"), "-o", str(out), "--resume")
    assert res.returncode == 0, res.stderr
    _same_results(reference / "ref", out)


def test_resume_refuses_another_scenario_or_a_missing_checkpoint(reference, tmp_path):
    other = dict(SCENARIO, seed=6)
    (tmp_path / "o.toml").write_text(tomli_w.dumps(other))
    res = _ilss(str(tmp_path / "o.toml"), "-o", str(reference / "ref"), "--resume")
    assert res.returncode == 2 and "different scenario" in res.stderr
    res = _ilss(str(tmp_path / "o.toml"), "-o", str(tmp_path / "none"), "--resume")
    assert res.returncode == 2 and "no checkpoint" in res.stderr
    assert os.path.exists(reference / "ref" / "results.nc")


#: a reader in a process of its own, as the live viewer is: prints the status and the floes, or fails
READER = ("import sys, xarray as xr\n"
          "with xr.open_dataset(sys.argv[1], engine='h5netcdf') as ds:\n"
          "    print(ds.attrs['status'], ds.sizes['floe'])")


def test_results_file_can_be_read_while_the_run_writes_it(reference):
    out = reference / "live"
    # ten times as long as the others and writing a sample every 2 s of simulated time, so that it is still
    # running when read and the reader finds the file between two writes; stopped once read
    (reference / "long.toml").write_text(tomli_w.dumps(dict(
        SCENARIO, time={**SCENARIO["time"], "duration_s": 40.0},
        output={**SCENARIO["output"], "frame_interval_s": 4.0, "series_interval_s": 2.0})))
    proc = _ilss(str(reference / "long.toml"), "-o", str(out), wait=False)
    try:
        t0 = time.monotonic()
        while True:  # the file is complete on disk at start-up, then every few seconds
            assert proc.poll() is None, proc.stderr.read()
            read = subprocess.run([sys.executable, "-c", READER, str(out / "results.nc")], capture_output=True,
                                  text=True)
            if read.returncode == 0:  # else opened in the middle of an append (or not yet there): try again
                break
            assert time.monotonic() - t0 < 60, read.stderr
        status, floes = read.stdout.split()
        assert status == "running" and int(floes) > 10
        while not (out / "checkpoint.npz").exists():  # the run loop, with its signal handlers, has started
            assert proc.poll() is None, proc.stderr.read()
            time.sleep(0.02)
    finally:
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=300)
    assert proc.returncode == 130


def test_a_checkpoint_mid_interval_keeps_the_walls_running_mean(tmp_path):
    """A floe against a wall, saved in the middle of a series interval: the resumed run's mean wall force over that
    interval is bit for bit the uninterrupted run's (the sum so far and its step count travel in the checkpoint)."""
    from ilss.checkpoint import load_checkpoint, save_checkpoint
    from ilss.floes import FloeSet
    from ilss.simulation import Simulation
    from ilss.verification import make_scenario

    sc = make_scenario({"domain": {"walls": [{"point": [10.0, 0.0, 0.0], "normal": [-1.0, 0.0, 0.0]}]},
                        "gravity_m_s2": 0.0}, wet=False)
    run = Simulation(sc, FloeSet.from_arrays([1.0], [0.25], 920.0, [[8.7, 0.0, 0.0]], v=[[2.0, 0.0, 0.0]]), threads=1)
    run.step(int(0.03 / run.dt))  # it touches the wall after 0.025 s
    assert run.wall_contacts and np.abs(run.wall_load_sum).max() > 0  # mid-contact, mid-interval
    save_checkpoint(run, tmp_path / "c.npz", {})
    resumed, _ = load_checkpoint(tmp_path / "c.npz", threads=1)
    run.step(30)
    resumed.step(30)
    assert np.array_equal(resumed.take_wall_interval(), run.take_wall_interval())
