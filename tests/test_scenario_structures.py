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


def test_a_motion_out_of_a_periodic_box_is_warned_of_and_a_side_passed_at_the_start_is_not():
    from ilss.structures import MotionWarning, leaves_domain

    def body(domain, position, heading):
        sc = scenario_from_dict({"domain": {"x_min": -40.0, "x_max": 40.0, "y_min": -20.0, "y_max": 20.0, **domain},
                                 "time": {"duration_s": 20.0},
                                 "structures": [{"name": "p", "shape": {"kind": "pile", "diameter_m": 2.0},
                                                 "position_m": position, "heading_deg": heading,
                                                 "motion": {"kind": "constant", "speed_m_s": 1.0}}]})
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", MotionWarning)
            return build_bodies(sc)[0], sc

    # along +y at 1 m/s from y = 0: its side (radius 1 m) reaches y_max = 20 m at t = 19 s; periodic: the run stops
    text = leaves_domain(*body({"periodic_y": True}, [0.0, 0.0, 0.0], 90.0))
    assert "past domain.y_max = 20 m at t = 19" in text and "the run will stop there" in text
    assert "past domain.y_max = 20 m at t = 19" in leaves_domain(*body({"periodic_y": False}, [0.0, 0.0, 0.0], 90.0))
    # a pile that starts past x_min and moves away from it (+x, 20 m in the run) is not warned of, unless the box is
    # periodic there (the run is refused at its start)
    assert leaves_domain(*body({"periodic_x": False}, [-40.5, 0.0, 0.0], 0.0)) is None
    assert "past domain.x_min = -40 m at the start" in leaves_domain(*body({"periodic_x": True}, [-40.5, 0, 0], 0.0))


def test_a_ship_mesh_with_its_bow_at_minus_x_or_exported_y_up_is_warned_of(tmp_path):
    """A barge 60 x 12 x 6 m with a wedge bow 15 m long: as it should be, no hint; bow at -x, or y up, one hint
    each; a pile towed through the ice (taller than wide, its waterline a circle) none."""
    import trimesh

    from ilss.mesh import TriMesh
    from ilss.structures import orientation_hints

    corners = [(x, y, z) for x in (-30.0, 15.0) for y in (-6.0, 6.0) for z in (-4.0, 2.0)]
    corners += [(30.0, 0.0, -4.0), (30.0, 0.0, 2.0)]
    hull = trimesh.convex.convex_hull(np.array(corners))
    v, tri = np.asarray(hull.vertices), np.asarray(hull.faces)
    assert orientation_hints(TriMesh(v, tri, "barge"), 0.0) == []
    pile = trimesh.creation.cylinder(radius=1.0, height=20.0)
    assert orientation_hints(TriMesh(np.asarray(pile.vertices), np.asarray(pile.faces), "pile"), 0.0) == []
    (reversed_,) = orientation_hints(TriMesh(v * [-1.0, 1.0, 1.0], tri[:, ::-1], "barge"), 0.0)
    assert "much fuller near +x (half breadth 6 m) than near -x (1.2 m)" in reversed_ and "180 deg about z" in reversed_
    y_up = TriMesh(v[:, [0, 2, 1]] + [0.0, 0.0, 0.0], tri[:, ::-1], "barge")  # y <-> z: 6 m wide, 12 m tall
    assert any("taller (z: 12 m) than wide (y: 6 m)" in h for h in orientation_hints(y_up, 0.0))
    # and through build_bodies, for a moving ship from a file
    write_ilss_hull(TriMesh(v * [-1.0, 1.0, 1.0], tri[:, ::-1], "barge"), tmp_path / "aft.txt")
    data = {"domain": {"x_min": -50.0, "x_max": 100.0, "y_min": -20.0, "y_max": 20.0},
            "structures": [{"name": "b", "shape": {"kind": "file", "path": "aft.txt"},
                            "motion": {"kind": "constant", "speed_m_s": 1.0}}]}
    with pytest.warns(MeshWarning, match="much fuller near \\+x"):
        build_bodies(scenario_from_dict(data), tmp_path)
