"""Simulation-level behaviour: reproducibility, conservation in a crowded field, neighbour list, guard, results."""

import os
import subprocess
import sys
import warnings

import numpy as np
import pytest
import xarray as xr

from ilss.floes import FloeSet
from ilss.kernels import grid
from ilss.scenario import ScenarioError, ScenarioWarning
from ilss.simulation import ResultsReporter, Simulation, SimulationUnstable
from ilss.verification import make_scenario


def field_scenario(**extra):
    over = {
        "domain": {"x_min": 0.0, "x_max": 60.0, "y_min": 0.0, "y_max": 50.0, "periodic_x": True,
                   "periodic_y": True, "z_min": -3.0, "z_max": 3.0},
        "ice": {"concentration": 0.75, "diameter": {"distribution": "uniform", "mean_m": 4.0, "spread_m": 1.5,
                                                   "min_m": 1.0}},
        "water": {"current_m_s": [0.6, 0.2, 0.0], "waves": {"height_m": 0.5, "length_m": 30.0}},
        "time": {"duration_s": 0.5},
        "output": {"frame_interval_s": 0.1, "series_interval_s": 0.02},
        "seed": 11,
    }
    over.update(extra)
    return make_scenario(over)


def _random_velocities(sim, seed=0):
    rng = np.random.default_rng(seed)
    sim.v[:] = rng.normal(0, 1.0, sim.v.shape)
    sim.v[:, 2] *= 0.1


def test_same_seed_same_threads_bit_identical():
    runs = []
    for _ in range(2):
        sim = Simulation(field_scenario(), threads=1)
        _random_velocities(sim)
        sim.step(300)
        runs.append((sim.x.copy(), sim.v.copy(), sim.q.copy(), sim.L.copy(), sim.hist.copy()))
    assert sim.contacts > 10
    for a, b in zip(*runs):
        assert np.array_equal(a, b)
    # another seed, another field (compared as generated, before any step)
    first, other = (Simulation(field_scenario(seed=s), threads=1).x for s in (11, 12))
    assert len(first) != len(other) or not np.array_equal(first, other)


def test_one_and_two_threads_bit_identical(monkeypatch):
    monkeypatch.setattr(Simulation, "FLOES_PER_THREAD", 50)  # several force chunks for this small field
    out = []
    for threads in (1, 2, 2):
        sim = Simulation(field_scenario(), threads=threads)
        _random_velocities(sim)
        sim.step(200)
        out.append((sim.x.copy(), sim.L.copy()))
    assert sim.nchunks > 1 and sim.contacts > 10
    for x, L in out[1:]:
        assert np.array_equal(x, out[0][0]) and np.array_equal(L, out[0][1])


def test_waves_must_fit_a_periodic_box():
    with pytest.raises(ScenarioError, match=r"water.waves.length_m = 35: .*periodic in x .*whole number, e.g. "
                                            r"length_m = 30"):
        Simulation(field_scenario(water={"waves": {"height_m": 0.5, "length_m": 35.0}}), threads=1)


def test_bad_thread_count():
    with pytest.raises(ScenarioError, match="threads = 0: allowed 1 to"):
        Simulation(field_scenario(), threads=0)


def test_dry_crowded_field_conserves_momentum():
    sc = field_scenario(water={"enabled": False}, gravity_m_s2=0.0,
                        contact={"restitution": 0.5, "friction_ice_ice": 0.3})
    sim = Simulation(sc, threads=1)
    sim.x[:, 2] = 0.0
    _random_velocities(sim, 3)
    sim.v[:, 2] = 0.0
    sim.L[:] = 0.0
    p0 = sim.momentum().copy()
    scale = float(np.sum(sim.m * np.linalg.norm(sim.v, axis=1)))
    contacts = 0
    for _ in range(20):
        sim.step(25)
        contacts += sim.contacts
    assert contacts > 100
    assert np.abs(sim.momentum() - p0).max() < 1e-12 * scale


def test_pair_list_matches_brute_force():
    sim = Simulation(field_scenario(), threads=1)
    _random_velocities(sim, 5)
    sim.step(100)
    sim._rebuild()
    lx, ly = sim.box[0], sim.box[1]
    d = sim.x[None, :, :] - sim.x[:, None, :]
    d[..., 0] -= lx * np.rint(d[..., 0] / lx)
    d[..., 1] -= ly * np.rint(d[..., 1] / ly)
    cut = sim.rb[:, None] + sim.rb[None, :] + sim.skin
    i, j = np.nonzero(np.triu(np.linalg.norm(d, axis=2) < cut, k=1))
    assert set(zip(i.tolist(), j.tolist())) == set(zip(sim.pi.tolist(), sim.pj.tolist()))


def test_history_carried_over_rebuild():
    old_start = np.array([0, 2, 3, 3])
    old_j = np.array([1, 2, 2], dtype=np.int32)
    old_h = np.array([[1.0, 0, 0], [2.0, 0, 0], [3.0, 0, 0]])
    new_start = np.array([0, 1, 2, 2])
    new_j = np.array([2, 2], dtype=np.int32)
    new_h = np.full((2, 3), -1.0)
    grid.carry_history(old_start, old_j, old_h, new_start, new_j, new_h)
    assert new_h[:, 0].tolist() == [2.0, 3.0]


def test_unstable_run_stops_with_diagnosis_and_keeps_results(tmp_path):
    sim = Simulation(field_scenario(), threads=1)
    path = tmp_path / "r.nc"
    sim.reporters.append(ResultsReporter(sim, path))
    sim.run(0.1)
    sim.v[3] = [500.0, 0.0, 0.0]
    with pytest.raises(SimulationUnstable, match=r"unstable at t = .*max_speed_m_s.*try time.dt_s"):
        sim.run(0.2)
    ds = xr.open_dataset(path)
    assert ds.attrs["status"].startswith("unstable")
    assert ds.sizes["frame"] >= 1 and ds.sizes["sample"] >= 1


def _sheet_onto_a_pile(held: list[str]):
    """A 4 m x 10 m level sheet, 0.4 m thick, 1 m elements, drifting at 1 m/s towards a fixed 2 m pile 1.2 m away
    (its held sides pass 2.75 m beside the pile)."""
    return make_scenario({
        "domain": {"x_min": -4.0, "x_max": 8.0, "y_min": -6.0, "y_max": 6.0, "periodic_x": False,
                   "periodic_y": False, "z_min": -4.0, "z_max": 4.0},
        "ice": {"field": "level", "thickness_m": 0.4, "drift_m_s": [-1.0, 0.0, 0.0],
                "region": {"x_min": 2.2, "x_max": 6.2, "y_min": -5.0, "y_max": 5.0},
                "level": {"element_diameter_m": 1.0, "fixed_edges": held}},
        "structures": [{"name": "pile", "shape": {"kind": "pile", "diameter_m": 2.0}}],
        "time": {"duration_s": 3.0}})


def test_held_floes_driven_into_a_structure_are_warned_of_and_named_when_the_run_stops():
    with pytest.warns(ScenarioWarning, match=r"held floes .* reach structure 'pile' at t = ") as seen:
        sim = Simulation(_sheet_onto_a_pile(["x_min"]), threads=1)  # the edge facing the pile
    # an element (radius 0.5 m) at (x, y) meets the pile (radius 1 m) after x - sqrt(1.5^2 - y^2) m at 1 m/s; the
    # paths are sampled every quarter element (0.25 m)
    x, y = sim.x[:, 0], sim.x[:, 1]
    first = np.min(np.where(np.abs(y) < 1.5, x - np.sqrt(np.maximum(1.5 ** 2 - y ** 2, 0.0)), np.inf))
    reached = float(str(seen[0].message).split("at t = ")[1].split(" s")[0])
    assert first <= reached <= first + 0.25
    with pytest.raises(SimulationUnstable, match="held floes .* press on a structure") as err:
        sim.run()
    assert "try time.dt_s" not in str(err.value)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ScenarioWarning)
        Simulation(_sheet_onto_a_pile(["x_max", "y_min", "y_max"]), threads=1)  # upstream and the sides


def test_results_file_complete(tmp_path):
    sc = field_scenario()
    sim = Simulation(sc, threads=1)
    path = tmp_path / "r.nc"
    sim.reporters.append(ResultsReporter(sim, path))
    with sim:
        sim.run()
    ds = xr.open_dataset(path)
    assert ds.attrs["status"] == "complete"
    assert ds.sizes["frame"] == 6 and ds.sizes["sample"] == 26
    assert np.allclose(ds.frame_time.values, np.arange(6) * 0.1)
    assert np.array_equal(ds.position.values[-1], sim.x)
    for name, var in ds.data_vars.items():
        assert "units" in var.attrs and "long_name" in var.attrs, name
    assert "[ice]" in ds.attrs["scenario"]


def test_floating_field_stays_afloat():
    """Submerged fraction rho_i/rho_w = 0.8976 at rest: in calm water every floe within 3e-3 after 2 s of
    drifting in the current and colliding (measured 3e-5 for the median); in a 0.5 m wave the median within 0.01
    (measured 0.005), each within 0.15 (heaving). With rho_w = 1000 instead of 1025 it would be 0.92."""
    calm = field_scenario()
    calm.water.waves.height_m = 0.0
    for sc, median_tol, each_tol in ((calm, 3e-3, 3e-3), (field_scenario(), 0.01, 0.15)):
        sim = Simulation(sc, threads=1)
        sim.step(int(2.0 / sim.dt))
        frac = sim.vsub / sim.vol
        assert np.median(frac) == pytest.approx(920 / 1025, abs=median_tol)
        assert np.abs(frac - 920 / 1025).max() < each_tol


def test_floes_whose_cores_intersect_are_pushed_apart_along_the_centre_line():
    """Cores that intersect (overlap >= r_i + r_j) have no closest-point normal: the pair is pushed apart along the
    line between the centres (here horizontal), not vertically, and counted as a deep contact."""
    sc = make_scenario({"gravity_m_s2": 0.0}, wet=False)
    floes = FloeSet.from_arrays([1.75, 1.75], [0.25, 0.25], 920.0, [[0.0, 0.0, 0.0], [2.0, 0.5, 0.0]])
    sim = Simulation(sc, floes, threads=1)
    f = sim.contact_forces()
    along = np.array([2.0, 0.5, 0.0]) / np.hypot(2.0, 0.5)
    assert np.linalg.norm(f[1]) > 0 and f[1] / np.linalg.norm(f[1]) == pytest.approx(along, abs=1e-12)
    assert f[0] == pytest.approx(-f[1], rel=1e-12) and sim.deep_contacts == 1


def test_the_contact_force_written_for_a_floe_at_a_wall_pushes_it_off_the_wall():
    """contact_forces (the frames' contact_force) adds the walls' push on the floe: along the wall's normal."""
    sc = make_scenario({"domain": {"walls": [{"point": [0, 0, 0], "normal": [1, 0, 0]}]}, "gravity_m_s2": 0.0},
                       wet=False)
    sim = Simulation(sc, FloeSet.from_arrays([1.0], [0.25], 920.0, [[1.2, 0.0, 0.0]]), threads=1)  # 5 cm in
    f = sim.contact_forces()[0]
    assert f[0] > 0 and f[1:] == pytest.approx([0.0, 0.0], abs=1e-9 * f[0])
    assert sim.wall_loads()[0] == pytest.approx(-f, rel=1e-12)  # and the floe's push on the wall the opposite


def test_sphere_in_box_with_walls_settles_on_floor():
    sc = make_scenario({"domain": {"walls": [{"point": [0, 0, 0], "normal": [0, 0, 1]}]},
                        "gravity_m_s2": 9.81, "contact": {"normal_stiffness_N_m": 1e6}}, wet=False)
    floes = FloeSet.from_arrays([0.0], [0.1], 920.0, [[0.0, 0.0, 0.5]])
    sim = Simulation(sc, floes)
    sim.step(int(3.0 / sim.dt))
    k = 2.0 * 1e6
    assert sim.x[0, 2] == pytest.approx(0.1 - sim.m[0] * 9.81 / k, abs=1e-6)
    assert sim.wall_loads()[0, 2] == pytest.approx(-sim.m[0] * 9.81, rel=1e-3)  # the ice pushes down


@pytest.mark.parametrize("env, first", [({}, "omp"), ({"NUMBA_THREADING_LAYER_PRIORITY": "workqueue tbb omp"},
                                                      "workqueue")])
def test_openmp_comes_before_tbb_unless_the_user_chose(env, first):
    # TBB stayed ~50x slower after sharing the cores with another process (bench/threading_layers.py)
    clean = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_THREADING_LAYER")}
    out = subprocess.run([sys.executable, "-c", "import numba, ilss.kernels; "
                          "print(numba.config.THREADING_LAYER_PRIORITY[0])"], env={**clean, **env},
                         capture_output=True, text=True, check=True).stdout.split()
    assert out == [first]


def test_unequal_floes_collide_with_the_harmonic_mean_stiffness_and_the_reduced_mass():
    """Spheres of radii 0.25 and 0.5 m head-on (dry, e = 0.5): K_n = 2 k1 k2/(k1 + k2) with k = E h = 2 E r
    (3.33e8 N/m; the arithmetic mean would be 3.75e8, the smaller k 2.5e8) and m* = m1 m2/(m1 + m2) set the
    contact's duration t_c = (w0 t*)/w0, w0 = sqrt(K_n/m*); the restitution is e."""
    from ilss.kernels import contact
    from ilss.simulation import contact_duration

    E, e, v0, r1, r2 = 5e8, 0.5, 1.0, 0.25, 0.5
    sc = make_scenario({"contact": {"restitution": e, "youngs_modulus_Pa": E}, "time": {"steps_per_contact": 200}},
                       wet=False)
    floes = FloeSet.from_arrays([0.0, 0.0], [r1, r2], 920.0, [[0.0, 0.0, 0.0], [r1 + r2 + 1e-3, 0.0, 0.0]],
                                v=[[0.0, 0.0, 0.0], [-v0, 0.0, 0.0]])
    sim = Simulation(sc, floes, threads=1)
    m1, m2 = 920.0 * 4 / 3 * np.pi * r1 ** 3, 920.0 * 4 / 3 * np.pi * r2 ** 3
    assert sim.m == pytest.approx([m1, m2], rel=1e-12)
    k1, k2 = 2 * E * r1, 2 * E * r2
    K, mstar, zeta = 2 * k1 * k2 / (k1 + k2), m1 * m2 / (m1 + m2), contact.damping_ratio(e)
    tc = contact_duration(K, mstar, zeta)
    # the force ends at t_c; the floes then part at e v0 from the overlap left (as verification's collisions)
    w0 = np.sqrt(K / mstar)
    wd = w0 * np.sqrt(1 - zeta ** 2)
    overlap_time = tc + v0 / wd * np.exp(-zeta * w0 * tc) * np.sin(wd * tc) / (e * v0)
    steps = 0
    for _ in range(20000):
        sim.step()
        steps += sim.contacts
        if steps and not sim.contacts:
            break
    assert steps * sim.dt == pytest.approx(overlap_time, rel=0.02)
    rel = sim.v[1, 0] - sim.v[0, 0]
    assert rel / v0 == pytest.approx(e, rel=0.02)


def test_a_tilted_disk_precesses_free_of_torque_about_its_angular_momentum():
    """A disk tilted 30 deg with L = (0, 0, 2 I_d), dry and without gravity: its normal turns about L at
    |L|/I_d (Euler's free symmetric top: n's component along L is constant, and n precesses at |L|/I_perp),
    |n(3 s) - n_exact| < 1e-3."""
    import math

    tilt = math.radians(30.0)
    q = [math.cos(tilt / 2), math.sin(tilt / 2), 0.0, 0.0]
    sim = Simulation(make_scenario({"time": {"duration_s": 10.0}}, wet=False),
                     FloeSet.from_arrays([1.75], [0.25], 920.0, [[0, 0, 0]], q=[q]))
    sim.L[0] = [0.0, 0.0, 2.0 * sim.id[0]]
    n0 = sim.nrm[0].copy()
    sim.step(int(round(3.0 / sim.dt)))
    phi = 2.0 * sim.time
    axis = np.array([0.0, 0.0, 1.0])
    exact = n0 * math.cos(phi) + np.cross(axis, n0) * math.sin(phi) + axis * (axis @ n0) * (1 - math.cos(phi))
    assert np.linalg.norm(sim.nrm[0] - exact) < 1e-3


def test_a_pair_across_the_periodic_seam_feels_the_force_of_the_same_pair_inside():
    """Two spheres overlapping across the corner of a periodic box (both seams), and the same pair mid-box: the
    same force, along the minimum-image line (to 1e-12)."""
    sc = make_scenario({"domain": {"periodic_x": True, "periodic_y": True}}, wet=False)
    r, gap = 0.25, 0.45
    inside = Simulation(sc, FloeSet.from_arrays([0.0, 0.0], [r, r], 920.0, [[0, 0, 0], [gap, 0.1, 0]]))
    # (99.8, 99.95) + (0.45, 0.1) wraps round both seams of the 200 m box to (-99.75, -99.95)
    seam = Simulation(sc, FloeSet.from_arrays([0.0, 0.0], [r, r], 920.0, [[99.8, 99.95, 0], [-99.75, -99.95, 0]]))
    assert inside.contacts == seam.contacts == 1
    assert seam.force == pytest.approx(inside.force, rel=1e-12, abs=1e-9 * np.abs(inside.force).max())
