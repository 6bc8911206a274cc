"""Structures from scenarios: every shape kind, mesh files relative to the scenario, clear errors."""

import warnings

import numpy as np
import pytest

from ilss.floes import generate_ice_field
from ilss.kernels.structure import min_gaps
from ilss.kernels import integrate
from ilss.mesh import write_ilss_hull
from ilss.hullforms import box
from ilss.scenario import ScenarioError, load_scenario, scenario_from_dict
from ilss.simulation import Simulation
from ilss.structures import MeshSet, MeshWarning, build_bodies, clear_of_structures

SHAPES = [{"kind": "icebreaker", "length_m": 60.0, "beam_m": 10.0, "draught_m": 4.0, "depth_m": 7.0},
          {"kind": "cone"}, {"kind": "cone", "upward": False}, {"kind": "pile"}, {"kind": "multi_leg"},
          {"kind": "plate"}, {"kind": "tank", "x_min": -20.0, "x_max": 20.0, "y_min": -10.0, "y_max": 10.0}]


@pytest.mark.parametrize("shape", SHAPES, ids=[s["kind"] + str(k) for k, s in enumerate(SHAPES)])
def test_every_shape_kind_builds_a_closed_outward_mesh(shape):
    sc = scenario_from_dict({"structures": [{"name": "s", "shape": shape}]})
    (body,) = build_bodies(sc)
    assert body.mesh.is_closed and body.mesh.volume > 0
    assert len(body.mesh.triangles) > 10


def test_mesh_file_is_found_beside_the_scenario_and_broken_files_are_named(tmp_path):
    write_ilss_hull(box((-10, -3, -2), (10, 3, 1)), tmp_path / "barge.txt")
    (tmp_path / "s.toml").write_text('[[structures]]\nname = "barge"\nshape = { kind = "file", path = "barge.txt" }\n')
    sc = load_scenario(tmp_path / "s.toml")
    (body,) = build_bodies(sc, tmp_path)
    assert len(body.mesh.triangles) == 12 and body.mesh.volume == pytest.approx(20 * 6 * 3)
    (tmp_path / "barge.txt").write_text("8 12\n0 0 0\n1 0 x\n")
    with pytest.raises(ScenarioError, match=r"barge\.txt.*line 3"):
        build_bodies(sc, tmp_path)


def test_hull_open_below_the_waterline_is_refused_and_repairs_can_be_refused(tmp_path):
    mesh = box((-10, -3, -2), (10, 3, 1))
    bottom = np.nonzero(mesh.normals[:, 2] < -0.5)[0]
    open_hull = type(mesh)(mesh.vertices, np.delete(mesh.triangles, bottom, axis=0), "open")
    write_ilss_hull(open_hull, tmp_path / "open.txt")
    sc = scenario_from_dict({"structures": [{"name": "h", "shape": {"kind": "file", "path": "open.txt"}}]})
    with pytest.raises(ScenarioError, match="waterline"):
        build_bodies(sc, tmp_path)
    flipped = mesh.triangles.copy()
    flipped[0] = flipped[0, ::-1]
    write_ilss_hull(type(mesh)(mesh.vertices, flipped, "flipped"), tmp_path / "flipped.txt")
    data = {"structures": [{"name": "h", "shape": {"kind": "file", "path": "flipped.txt"}}]}
    with pytest.warns(MeshWarning):
        (body,) = build_bodies(scenario_from_dict(data), tmp_path)
    assert body.mesh.volume > 0
    data["structures"][0]["repair"] = False
    with pytest.raises(ScenarioError, match="repair"):
        build_bodies(scenario_from_dict(data), tmp_path)


def test_a_mesh_in_millimetres_is_warned_of_and_the_empty_field_says_why(tmp_path):
    write_ilss_hull(box((-10000, -3000, -2000), (10000, 3000, 1000)), tmp_path / "mm.txt")
    data = {"domain": {"x_min": -40.0, "x_max": 40.0, "y_min": -20.0, "y_max": 20.0},
            "structures": [{"name": "barge", "shape": {"kind": "file", "path": "mm.txt"}}]}
    with pytest.warns(MeshWarning, match="spans 20000 m; if its coordinates are millimetres set shape.scale = 0.001"):
        with pytest.raises(ScenarioError, match="the structures overlap or enclose all [0-9]+ floes"):
            Simulation(scenario_from_dict(data), base_dir=tmp_path)
    sparse = {"ice": {"concentration": 0.001, "region": {"x_min": 0.0, "x_max": 2.0, "y_min": 0.0, "y_max": 2.0}},
              "structures": [{"name": "p", "shape": {"kind": "pile"}}]}
    with warnings.catch_warnings():  # no floe drawn at all: said so, without numpy's warnings on an empty field
        warnings.simplefilter("error")
        with pytest.raises(ScenarioError, match="the ice field is empty: raise ice.concentration"):
            Simulation(scenario_from_dict(sparse))
    data["structures"][0]["shape"]["scale"] = 0.001
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshWarning)
        (body,) = build_bodies(scenario_from_dict(data), tmp_path)
    assert np.ptp(body.mesh.vertices[:, 0]) == pytest.approx(20.0)


def test_a_hull_file_with_its_keel_at_the_waterline_is_warned_of(tmp_path):
    write_ilss_hull(box((-10, -3, 0), (10, 3, 4)), tmp_path / "keel0.txt")  # keel at z = 0: wholly above water
    data = {"structures": [{"name": "barge", "shape": {"kind": "file", "path": "keel0.txt"}}]}
    with pytest.warns(MeshWarning, match=r"wholly above the waterline \(its lowest point at z = 0 m\).*"
                                         r"position_m\[2\] = -draught"):
        build_bodies(scenario_from_dict(data), tmp_path)
    data["structures"][0]["position_m"] = [0.0, 0.0, -2.0]
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshWarning)
        build_bodies(scenario_from_dict(data), tmp_path)


def test_floes_overlapping_or_inside_a_structure_are_left_out():
    sc = scenario_from_dict({
        "domain": {"x_min": -40.0, "x_max": 40.0, "y_min": -20.0, "y_max": 20.0},
        "ice": {"concentration": 0.6, "thickness_m": 0.4,
                "diameter": {"distribution": "uniform", "mean_m": 3.0, "spread_m": 1.0, "min_m": 1.0}},
        "structures": [{"name": "ship", "shape": SHAPES[0]}]})
    floes, _ = generate_ice_field(sc)
    bodies = build_bodies(sc)
    kept, removed = clear_of_structures(floes, bodies)
    assert removed > 20 and kept.n == floes.n - removed
    # every kept floe is clear of the hull: its centre disk is farther than r from every panel
    meshes = MeshSet(bodies, 0.0, 10.0)
    nrm = np.zeros((kept.n, 3))
    integrate.update_normals(kept.q, nrm)
    ids, start, tri = meshes.candidates(kept.x, kept.R + kept.r + 1.0)
    assert np.all(min_gaps(ids, start, tri, meshes.tri0, kept.x, nrm, kept.R) > kept.r[ids])
    # and none is inside the hull's waterplane
    inside = (np.abs(kept.x[:, 0]) < 20) & (np.abs(kept.x[:, 1]) < 3)
    assert not inside.any()


def test_structure_beyond_a_periodic_boundary_is_refused():
    sc = scenario_from_dict({"domain": {"x_min": 0.0, "x_max": 100.0, "y_min": 0.0, "y_max": 60.0},
                             "structures": [{"name": "pile", "shape": {"kind": "pile"}}]})
    with pytest.raises(ScenarioError, match="periodic"):
        Simulation(sc)
