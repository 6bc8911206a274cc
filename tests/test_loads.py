"""Ship runs: motion laws, load output (results file, CSV), resistance statistics and its trends."""

import math

import numpy as np
import pytest
import xarray as xr

from ilss.cli import main
from ilss.floes import FloeSet
from ilss.loads import ice_resistance, load_direction, panel_pressure, panel_pressure_series, steady_start
from ilss.scenario import Motion, parse_scenario, scenario_from_dict
from ilss.simulation import LoadsCsv, ResultsReporter, Simulation
from ilss.structures import Body, submerged
from ilss.hullforms import box, icebreaker_hull
from ilss.verification import make_scenario


def small_ship(speed=1.0, concentration=0.4, thickness=0.3, duration=14.0, seed=3) -> dict:
    """A 20 m icebreaker entering a 15 m wide channel of small floes (soft contacts: E = 1e8 Pa)."""
    return {
        "seed": seed,
        "domain": {"x_min": -15.0, "x_max": 60.0, "y_min": -7.5, "y_max": 7.5, "z_min": -4.0, "z_max": 3.0,
                   "periodic_x": False, "periodic_y": False,
                   "walls": [{"point": [0, -7.5, 0], "normal": [0, 1, 0]},
                             {"point": [0, 7.5, 0], "normal": [0, -1, 0]}]},
        "ice": {"concentration": concentration, "thickness_m": thickness, "region": {"x_min": 9.0, "x_max": 55.0},
                "diameter": {"distribution": "lognormal", "mean_m": 1.6, "spread_m": 0.4, "min_m": 1.0,
                             "max_m": 3.0}},
        "structures": [{"name": "ship", "shape": {"kind": "icebreaker", "length_m": 20.0, "beam_m": 4.0,
                                                  "draught_m": 1.5, "depth_m": 3.0},
                        "motion": {"kind": "constant", "speed_m_s": speed}}],
        "contact": {"youngs_modulus_Pa": 1.0e8},
        "time": {"duration_s": duration, "steps_per_contact": 15},
        "output": {"frame_interval_s": 1.0, "series_interval_s": 0.05},
        "loads": {"steady_start_s": min(4.0, duration / 2)},
    }


def run_resistance(tmp_path, name, **kw) -> float:
    sc = scenario_from_dict(small_ship(**kw))
    with Simulation(sc) as sim:
        sim.reporters.append(ResultsReporter(sim, tmp_path / name / "results.nc"))
        sim.run()
    return ice_resistance(tmp_path / name / "results.nc")[0].mean_N


def test_ship_run_writes_loads_to_the_results_file_and_csv(tmp_path):
    import tomli_w

    data = small_ship(duration=3.0)
    (tmp_path / "ship.toml").write_text(tomli_w.dumps(data))
    assert main(["run", str(tmp_path / "ship.toml"), "-o", str(tmp_path / "out"), "-q"]) == 0
    ds = xr.open_dataset(tmp_path / "out" / "results.nc")
    assert ds.attrs["status"] == "complete" and ds.attrs["structure_names"] == "ship"
    # the readers open a file this process already holds open with HDF5's locking (xarray's default)
    assert ice_resistance(tmp_path / "out" / "results.nc", start_s=0.0)[0].samples > 0
    for name in ("structure_force", "structure_moment", "structure_contacts", "panel_normal_force",
                 "structure_position", "structure_vertices", "structure_triangles"):
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    assert ds.sizes["frame"] == 4 and ds.sizes["sample"] == 61
    # the ship moved 1 m/s and its frames say so
    assert ds["structure_position"].values[-1, 0, 0] == pytest.approx(3.0, rel=1e-9)
    csv = (tmp_path / "out" / "loads_ship.csv").read_text().splitlines()
    assert csv[0] == LoadsCsv.HEADER
    rows = np.array([[float(v) for v in line.split(",")] for line in csv[1:]])
    assert len(rows) == ds.sizes["sample"]
    assert np.allclose(rows[:, 0], ds["time"].values)
    assert np.allclose(rows[:, 1:4], ds["structure_force"].values[:, 0], rtol=1e-8, atol=1e-6)
    assert np.allclose(rows[:, 7], ds["structure_contacts"].values[:, 0])
    assert rows[:, 7].max() > 0  # the bow met the ice
    # the panels' normal forces F_n and the load F = sum of the contacts' (F_n m + friction, |friction| <= mu F_n):
    # |F| <= sqrt(1 + mu^2) sum F_n, equal when every contact slides the same way (here: 0.995 |F| = sum F_n);
    # a sum much above |F| would need contacts pressing against each other, which this bow meets nowhere
    mu = parse_scenario(ds.attrs["scenario"]).contact.friction_ice_structure
    total_n = ds["panel_normal_force"].values.sum(axis=1)
    load = np.linalg.norm(ds["structure_force"].values[:, 0], axis=1)
    touching = total_n > 0
    assert touching.sum() > 10 and np.all(total_n >= 0)
    ratio = total_n[touching] / load[touching]
    assert np.all(ratio >= 1 / np.sqrt(1 + mu ** 2) - 1e-9) and np.all(ratio < 1.5)
    mean_p, peak_p = panel_pressure(ds)
    assert np.all(peak_p >= mean_p - 1e-9) and peak_p.max() > 0


def test_a_run_that_ends_between_samples_and_frames_writes_its_end_state(tmp_path):
    """3.03 s with samples every 0.05 s and frames every 1 s: a last sample (the mean over the steps after 3.0 s)
    and a last frame at 3.03 s; the interval means times their intervals then sum to the ship's impulse. Ending at
    3.01 s, less than half an interval after a sample, gives the last frame but no last sample."""
    path = tmp_path / "results.nc"
    with Simulation(scenario_from_dict(small_ship(duration=3.03))) as sim:
        sim.reporters.append(ResultsReporter(sim, path))
        sim.run()
    end, impulse = sim.time, sim.structures.impulse[0].copy()
    assert end == pytest.approx(3.03, abs=sim.dt)
    ds = xr.open_dataset(path)
    assert ds["frame_time"].values[-2:] == pytest.approx([3.0, end])
    assert ds["time"].values[-3:] == pytest.approx([2.95, 3.0, end])
    assert np.array_equal(ds["position"].values[-1], sim.x)
    t, force = ds["time"].values, ds["structure_force"].values[:, 0]
    assert abs(impulse[0]) > 100  # the bow is in the ice (375 N s)
    assert (force[1:] * np.diff(t)[:, None]).sum(axis=0) == pytest.approx(impulse, rel=1e-9, abs=1e-6)
    csv = (tmp_path / "loads_ship.csv").read_text().splitlines()
    assert float(csv[-1].split(",")[0]) == pytest.approx(end)
    short = tmp_path / "short.nc"
    with Simulation(scenario_from_dict(small_ship(duration=3.01))) as sim:
        sim.reporters.append(ResultsReporter(sim, short))
        sim.run()
    ds = xr.open_dataset(short)
    assert ds["time"].values[-1] == pytest.approx(3.0) and ds["frame_time"].values[-1] == pytest.approx(sim.time)


def test_a_second_close_after_a_stopped_run_changes_nothing(tmp_path):
    path = tmp_path / "results.nc"
    sim = Simulation(scenario_from_dict(small_ship(duration=1.0)))
    rep = ResultsReporter(sim, path)
    sim.reporters.append(rep)
    sim.run(0.2)
    sim.step(3)
    sim.close("unstable: made up")
    sim.close()  # as a with block's exit after the error was caught
    ds = xr.open_dataset(path)
    assert ds.attrs["status"] == "unstable: made up" and ds["time"].values[-1] == pytest.approx(0.2)


def test_a_fixed_structure_reports_its_load_along_the_ice_velocity_not_drift_plus_current():
    """The ice's velocity over the ground is ice.drift_m_s (or the current that carries ice that starts at rest);
    the current is the water's velocity over the ground, not one to add to the drift."""
    data = small_ship()
    data["structures"][0]["motion"] = {"kind": "fixed"}
    fixed = xr.Dataset({"structure_heading": ("structure", [0.0]),
                        "structure_origin": (("sample", "structure", "xyz"), np.zeros((3, 1, 3)))})
    for drift, current, along in (([0.3, 0.4, 0.0], [1.0, 0.0, 0.0], [0.6, 0.8, 0.0]),
                                  ([0.0, 0.0, 0.0], [0.0, -0.7, 0.0], [0.0, -1.0, 0.0])):
        data["ice"]["drift_m_s"], data["water"] = drift, {"current_m_s": current}
        e, how = load_direction(fixed, 0, scenario_from_dict(data))
        assert how == "drift" and e == pytest.approx(along, abs=1e-15)


def test_resistance_statistics_of_a_synthetic_signal(tmp_path):
    """Mean, standard deviation, peak and the automatic steady window of a known load signal."""
    sc = make_scenario({"structures": [{"name": "s", "shape": {"kind": "pile"},
                                        "motion": {"kind": "constant", "speed_m_s": 1.0}}]}, wet=False)
    t = np.arange(0, 100.0, 0.1)
    fx = -(5e5 + 1e5 * np.sin(2 * np.pi * 0.5 * t))  # mean 500 kN, std 100/sqrt(2) kN
    ds = xr.Dataset(
        {"time": ("sample", t),
         "structure_force": (("sample", "structure", "xyz"), np.stack([fx, 0 * t, 0 * t], -1)[:, None]),
         "structure_force_peak": (("sample", "structure", "xyz"), np.stack([1.2 * fx, 0 * t, 0 * t], -1)[:, None]),
         "structure_contacts": (("sample", "structure"), np.ones((len(t), 1))),
         "structure_origin": (("sample", "structure", "xyz"), np.stack([t - 50, 0 * t, 0 * t], -1)[:, None]),
         "structure_heading": (("structure",), [0.0]),
         "structure_vertices": (("vertex", "xyz"), [[-60.0, 0, 0], [-40.0, 0, 0]]),  # world, t = 0
         "vertex_structure": (("vertex",), [0, 0]),
         "position": (("frame", "floe", "xyz"), [[[0.0, 0, 0], [30.0, 0, 0]]])},
        attrs={"scenario": sc.to_toml(), "structure_names": "s"})
    # the stern (x = -60 at t = 0) passes the ice edge x = 0 at t = 60 s
    start, how = steady_start(ds, 0)
    assert start == pytest.approx(60.0) and "in the ice" in how
    # the edge is the floes' outer edge: floes 4 m across centred at x = 2 m put it at x = 0 too
    shifted = ds.assign(position=ds["position"] + np.array([2.0, 0.0, 0.0]), diameter=("floe", [4.0, 4.0]))
    assert steady_start(shifted, 0)[0] == pytest.approx(60.0)
    # the same ship going astern into ice behind it: its bow (now trailing) passes the edge x = 0 at t = 60 s
    astern = ds.assign(structure_origin=-ds["structure_origin"], structure_vertices=-ds["structure_vertices"],
                       position=-ds["position"])
    assert steady_start(astern, 0) == (pytest.approx(60.0), "fully in the ice")
    res = ice_resistance(ds)[0]
    sel = t >= 60.0
    assert res.mean_N == pytest.approx(-fx[sel].mean(), rel=1e-12)
    assert res.mean_N == pytest.approx(5e5, rel=1e-2)
    assert res.std_N == pytest.approx(1e5 / math.sqrt(2), rel=2e-2)
    assert res.peak_N == pytest.approx(1.2 * 6e5, rel=1e-3)
    assert res.largest_mean_N == pytest.approx(6e5, rel=1e-3)  # the crest of the interval means


def test_resistance_rises_with_concentration_thickness_and_speed(tmp_path):
    """Concentration 0.4 -> 0.7, thickness 0.3 -> 0.6 m, speed 1 -> 2 m/s: each at least 1.3 x the base.

    Pack-ice correlations give about C^2, h^1 and v^1-2 (physics-formulas 7.3), so the expected ratios
    are 2-3; 1.3 leaves room for the scatter of 10 s windows with a few tens of floes at the bow.
    """
    base = run_resistance(tmp_path, "base")
    assert base > 0
    assert run_resistance(tmp_path, "dense", concentration=0.7) > 1.3 * base
    assert run_resistance(tmp_path, "thick", thickness=0.6) > 1.3 * base
    assert run_resistance(tmp_path, "fast", speed=2.0) > 1.3 * base


def _far_floe():
    return FloeSet.from_arrays([1.0], [0.25], 920.0, [[0.0, 80.0, 0.0]])


def test_prescribed_speed_table_is_integrated_exactly():
    motion = Motion(kind="series", times_s=[0.0, 1.0, 2.0], speeds_m_s=[0.0, 2.0, 1.0])
    ship = Body("ship", box((-5, -2, -2), (5, 2, 2)), np.zeros(3), heading_deg=90.0, motion=motion)
    sim = Simulation(make_scenario(wet=False), floes=_far_floe(), bodies=[ship])
    sim.step(int(round(3.0 / sim.dt)))
    # distance = 1 (ramp to 2 m/s) + 1.5 (2 -> 1 m/s) + 1 (held at 1 m/s), along +y
    assert sim.structures.disp[0] == pytest.approx([0.0, 3.5, 0.0], abs=1e-9)
    assert sim.structures.speed[0] == pytest.approx(1.0)


def test_self_propelled_ship_accelerates_as_the_thrust_curve_says():
    """Open water, C_T = 0: ds/dt = a (1 - s)(1 + 2s/3) with s = u/v_ow, a = T_B/(M' v_ow), solved as
    s(t) = (e^(5at/3) - 1)/(e^(5at/3) + 2/3)."""
    mass, pull, vow = 2.0e6, 4.0e5, 5.0
    motion = Motion(kind="self_propelled", mass_kg=mass, added_mass_fraction=0.0, bollard_pull_N=pull,
                    open_water_speed_m_s=vow)
    ship = Body("ship", box((-10, -3, -2), (10, 3, 2)), np.zeros(3), motion=motion)
    sim = Simulation(make_scenario(wet=False), floes=_far_floe(), bodies=[ship])
    sim.step(int(round(20.0 / sim.dt)))
    a = pull / (mass * vow)
    e = math.exp(5 * a * sim.time / 3)
    assert sim.structures.speed[0] == pytest.approx(vow * (e - 1) / (e + 2 / 3), rel=1e-6)


def test_submerged_volume_and_wetted_area_of_a_box():
    vol, area = submerged(box((-5, -2, -3), (5, 2, 1)), 0.0)
    assert vol == pytest.approx(10 * 4 * 3, rel=1e-12)
    assert area == pytest.approx(10 * 4 + 2 * 10 * 3 + 2 * 4 * 3, rel=1e-12)
    hull = icebreaker_hull()
    vol, _ = submerged(hull, 0.0)
    assert 0.6 < vol / (167 * 22.6 * 9.0) < 0.85  # a plausible block coefficient


def test_the_peak_is_the_recorded_peak_along_the_load_axis_and_the_component_estimate_where_it_is_missing():
    """A file of this build: the peak is max of structure_force_peak_along over the window; a sample of an older
    build (NaN there, a resumed run) falls back to the component peaks projected on the axis."""
    sc = make_scenario({"ice": {"drift_m_s": [0.6, 0.8, 0.0]},
                        "structures": [{"name": "pile", "shape": {"kind": "pile"}}]}, wet=False)
    t = np.arange(0.0, 1.0, 0.1)
    force = np.tile([3e4, 4e4, 0.0], (len(t), 1))  # 50 kN along the drift
    along = np.full(len(t), 6e4)
    along[4] = 9e4
    comp = np.tile([1e5, 1e5, 0.0], (len(t), 1))  # projected: 140 kN
    ds = xr.Dataset(
        {"time": ("sample", t), "structure_force": (("sample", "structure", "xyz"), force[:, None]),
         "structure_force_peak": (("sample", "structure", "xyz"), comp[:, None]),
         "structure_force_peak_along": (("sample", "structure"), along[:, None]),
         "structure_load_axis": (("structure", "xyz"), [[0.6, 0.8, 0.0]]),
         "structure_contacts": (("sample", "structure"), np.ones((len(t), 1))),
         "structure_origin": (("sample", "structure", "xyz"), np.zeros((len(t), 1, 3))),
         "structure_heading": (("structure",), [0.0])},
        attrs={"scenario": sc.to_toml(), "structure_names": "pile", "structure_load_along": "drift"})
    res = ice_resistance(ds, start_s=0.0)[0]
    assert res.along == "drift" and res.mean_N == pytest.approx(5e4, rel=1e-12)
    assert res.peak_N == pytest.approx(9e4, rel=1e-12)
    along[7] = np.nan  # a sample written before the run was resumed by this build
    assert ice_resistance(ds.assign(structure_force_peak_along=(("sample", "structure"), along[:, None])),
                          start_s=0.0)[0].peak_N == pytest.approx(1.4e5, rel=1e-12)


@pytest.mark.parametrize("motion, along", [
    ({"kind": "constant", "speed_m_s": 2.0}, "-heading"),
    ({"kind": "constant", "speed_m_s": -1.0}, "heading"),
    ({"kind": "constant", "speed_m_s": 0.0}, "drift"),
    ({"kind": "series", "times_s": [0.0, 5.0], "speeds_m_s": [0.0, 0.0]}, "drift"),
    ({"kind": "series", "times_s": [0.0, 5.0], "speeds_m_s": [0.0, 1.5]}, "-heading"),
    ({"kind": "self_propelled", "bollard_pull_N": 1e6}, "-heading"),
    ({"kind": "self_propelled"}, "drift"),
    ({"kind": "fixed"}, "drift")])
def test_the_load_axis_follows_whether_and_which_way_the_body_moves(motion, along):
    """A body that never moves reports the push of the drifting ice; one that moves, its resistance, against its
    motion (astern: along the heading)."""
    sc = make_scenario({"ice": {"drift_m_s": [0.0, 0.5, 0.0]}}, wet=False)
    body = Body("b", box((-1.0, -1.0, -1.0), (1.0, 1.0, 1.0)), np.zeros(3), heading_deg=90.0,
                motion=Motion(**motion))
    e, name = body.load_axis(sc)
    heading = np.array([0.0, 1.0, 0.0])
    expected = {"-heading": -heading, "heading": heading, "drift": heading}[along]
    assert name == along and e == pytest.approx(expected, abs=1e-15)


def test_the_wall_force_series_carries_the_impulse_of_a_short_impact(tmp_path):
    """A dry floe (m = rho V) at 2 m/s into a wall, samples every 0.05 s, the impact some 0.03 s long: the sum of
    wall_force x interval is the floe's momentum change m (v0 - v1) (the samples are interval means, not one step's
    force), to 1e-6."""
    sc = make_scenario({"domain": {"walls": [{"point": [10.0, 0.0, 0.0], "normal": [-1.0, 0.0, 0.0]}]},
                        "gravity_m_s2": 0.0, "time": {"duration_s": 3.0},
                        "output": {"series_interval_s": 0.05}}, wet=False)
    floes = FloeSet.from_arrays([1.0], [0.25], 920.0, [[5.0, 0.0, 0.0]], v=[[2.0, 0.0, 0.0]])
    with Simulation(sc, floes, threads=1) as sim:
        sim.reporters.append(ResultsReporter(sim, tmp_path / "results.nc"))
        sim.run()
        change = sim.m[0] * (np.array([2.0, 0.0, 0.0]) - sim.v[0])
    with xr.open_dataset(tmp_path / "results.nc", engine="h5netcdf") as ds:
        t, f = ds["time"].values, ds["wall_force"].values[:, 0]
    assert sim.v[0, 0] < -0.1  # it rebounded
    assert (np.diff(t)[:, None] * f[1:]).sum(axis=0) == pytest.approx(change, rel=1e-6, abs=1e-6 * change[0])


def test_panel_pressure_series_is_a_moving_mean_of_whole_samples_never_shorter_than_one(tmp_path):
    """Samples every 0.5 s of F_n = 0, 0, 600, 0, 0, ... on a 2 m² panel: a 1 s window (2 samples) gives 150 Pa
    twice; the default 0.1 s window is widened to one sample (300 Pa) and says so; 0.1 s asked for is refused."""
    force = np.zeros((9, 1))
    force[2] = 600.0
    ds = xr.Dataset({"panel_normal_force": (("sample", "panel"), force), "panel_area": (("panel",), [2.0])},
                    coords={"time": ("sample", np.arange(9) * 0.5)},
                    attrs={"scenario": scenario_from_dict({"output": {"series_interval_s": 0.5}}).to_toml()})
    t, p, window = panel_pressure_series(ds, window_s=1.0)
    assert window == 1.0 and t[0] == 0.5 and p[:, 0].tolist() == [0.0, 150.0, 150.0, 0, 0, 0, 0, 0]
    t, p, window = panel_pressure_series(ds)
    assert window == 0.5 and len(t) == 9 and p[:, 0].max() == 300.0
    assert panel_pressure(ds)[1][0] == 300.0 and panel_pressure(ds, start_s=1.5)[1][0] == 0.0
    with pytest.raises(ValueError, match=r"window_s = 0.1 s is shorter than the samples' interval, 0.5 s"):
        panel_pressure_series(ds, window_s=0.1)


def test_a_pressure_window_shorter_than_the_series_interval_is_warned_of():
    from ilss.structures import build_bodies
    from ilss.scenario import ScenarioWarning
    sc = scenario_from_dict({"output": {"series_interval_s": 0.5}, "structures": [{"name": "p", "shape": {
        "kind": "pile"}}]})
    with pytest.warns(ScenarioWarning, match="pressure_window_s = 0.1 s is shorter than output.series_interval_s "
                                             "= 0.5 s: the panel pressures will be means over 0.5 s"):
        build_bodies(sc)
