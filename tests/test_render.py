"""The viewer's rendering core, offscreen: real VTK rendering (Mesa), no mocks.

Images are read back and checked at pixels whose place is known: the scene's own projection of a floe
centre or a structure face (floe_display_position / world_to_display), and a corner for the background.
"""

import colorsys
from dataclasses import replace
import os
import subprocess
import sys

import h5py
import matplotlib
import numpy as np
import pytest

pv = pytest.importorskip("pyvista")
iio = pytest.importorskip("imageio.v3")
pytest.importorskip("imageio_ffmpeg")

import ilss.viewer.data as viewer_data  # noqa: E402
from ilss.io.threeda import export_3da  # noqa: E402
from ilss.simulation import ResultsReporter, Simulation  # noqa: E402
from shared_cases import PILE_SPEED, pile_scenario, run_to_file  # noqa: E402
from ilss.viewer.data import Animation, StructureMesh  # noqa: E402
from ilss.viewer.export import export_images, export_video  # noqa: E402
from ilss.viewer.offscreen import offscreen_plotter  # noqa: E402
from ilss.viewer import scene as scene_module  # noqa: E402
from ilss.viewer.scene import Scene, ViewSettings  # noqa: E402

SIZE = (320, 200)


def _pile(duration_s: float):
    return pile_scenario(duration_s, walls=True)


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """A real results file: 4 frames (0 .. 0.6 s)."""
    return run_to_file(_pile(0.6), tmp_path_factory.mktemp("pile") / "results.nc")


@pytest.fixture(scope="module")
def threeda(results, tmp_path_factory):
    path = tmp_path_factory.mktemp("3da") / "ANIMATION.3da"
    export_3da(results, path)
    return path


def field(frames: int = 3, pressure=None) -> Animation:
    """3 x 3 flat floes 6 m apart whose speed rank differs from their size rank, with contact forces and
    cluster ids, and a 3 m box structure at x = 20 m that moves +4 m in x in each frame; pressure (frames, panels)
    [Pa] on its 12 panels, if given."""
    g = np.arange(3) * 6.0
    xy = np.array([(x, y) for y in g for x in g])
    n = len(xy)
    pos = np.repeat(np.column_stack([xy, np.zeros(n)])[None], frames, axis=0)
    quat = np.tile([1.0, 0.0, 0.0, 0.0], (frames, n, 1))
    diameter_rank = np.array([3, 7, 0, 5, 1, 8, 2, 6, 4])
    speed_rank = np.array([8, 0, 4, 2, 6, 1, 7, 3, 5])
    thickness = np.full(n, 0.5)
    radius = (1.5 + 0.25 * diameter_rank) / 2 - thickness / 2
    vel = np.zeros((frames, n, 3))
    vel[:, :, 0] = 0.5 * speed_rank
    force = np.zeros((frames, n, 3))
    force[:, :, 2] = 100.0 * np.arange(n)
    cluster = np.tile(np.arange(n) // 3, (frames, 1))
    box = pv.Cube(center=(20.0, 6.0, 0.0), x_length=3.0, y_length=3.0, z_length=3.0).triangulate()
    hull = StructureMesh("box", np.asarray(box.points), box.regular_faces)
    offset = np.zeros((frames, 1, 3))
    offset[:, 0, 0] = 4.0 * np.arange(frames)
    return Animation.from_arrays(np.arange(frames) * 0.5, pos, quat, vel, radius, thickness, force=force,
                                 cluster=cluster, domain=(-5, 34, -5, 17, -2, 2), structures=[hull],
                                 structure_offset=offset, pressure=pressure)


def top_panels(mesh: StructureMesh) -> np.ndarray:
    """Whether each panel of a box lies on its top face."""
    return np.isclose(mesh.vertices[mesh.triangles][:, :, 2], mesh.vertices[:, 2].max()).all(axis=1)


@pytest.fixture
def scene():
    """A top view of the field on an offscreen plotter."""
    plotter = offscreen_plotter(SIZE)
    sc = Scene(plotter, field())
    sc.set_view("top")
    yield sc
    plotter.close()


def at(img, xy):
    """The pixel (3,) int at display point (x, y) (top-left origin)."""
    x, y = xy
    return img[int(y), int(x)].astype(int)


def hue(rgb) -> float:
    return colorsys.rgb_to_hsv(*(np.asarray(rgb, float) / 255))[0]


def map_position(rgb, cmap: str) -> float:
    """Where (0..1) along a colour map a shaded pixel lies: the entry of nearest chromaticity (lighting scales
    all three channels alike, so r:g:b is kept)."""
    colours = matplotlib.colormaps[cmap](np.linspace(0, 1, 256))[:, :3]
    chroma = colours / colours.sum(axis=1, keepdims=True)
    px = np.asarray(rgb, float) / max(float(np.sum(rgb)), 1.0)
    return float(np.argmin(np.linalg.norm(chroma - px, axis=1)) / 255)


def rgb255(colour) -> np.ndarray:
    return np.round(np.asarray(colour) * 255).astype(int)


# -- data ------------------------------------------------------------------------------------------
def test_results_file_gives_frames_structures_boundaries_and_loads(results):
    a = Animation.open(results)
    assert a.n_frames == 4 and a.times == pytest.approx([0.0, 0.2, 0.4, 0.6])
    assert a.n_floes == len(a.radius) == len(a.thickness) == len(a.diameter) > 0
    assert a.diameter == pytest.approx(2 * a.radius + a.thickness)
    assert [s.name for s in a.structures] == ["pile"]
    assert a.domain == (-12.0, 12.0, -8.0, 8.0, -3.0, 3.0)
    assert len(a.walls) == 2 and len(a.plates) == 2
    for plate, (point, normal) in zip(a.plates, a.walls):
        assert plate.shape == (4, 3) and np.abs((plate - point) @ normal).max() < 1e-9
    t, force = a.loads["pile"]
    assert force.shape == (len(t), 3) and len(t) >= 6
    fr = a.frame(3)
    assert fr.structure_offset[0] == pytest.approx([PILE_SPEED * 0.6, 0.0, 0.0], abs=1e-9)
    assert fr.position.shape == (a.n_floes, 3) and fr.quaternion.shape == (a.n_floes, 4)
    with h5py.File(results, "r", locking=False) as f:  # as the Animation, which holds the file open
        has = {name: name in f for name in ("contact_force", "cluster")}
    assert has == {"contact_force": True, "cluster": False}  # every run writes the forces; this one has no bonds
    assert (fr.force is not None) == has["contact_force"] and (fr.cluster is not None) == has["cluster"]
    if has["contact_force"]:
        assert fr.force.shape == (a.n_floes, 3)
    assert a.quantities() == ["speed", "diameter", "thickness"] + ["force"] * has["contact_force"] + \
        ["cluster"] * has["cluster"]
    assert a.nearest_frame(0.33) == 2
    lo, hi = a.quantity_range("speed")
    assert 0 <= lo < hi
    a.close()


def test_results_file_gives_each_frames_panel_pressure_and_its_running_peak(results, monkeypatch):
    a = Animation.open(results)
    with h5py.File(results, "r", locking=False) as f:
        t = f["time"][:]
        pressure = f["panel_normal_force"][:] / f["panel_area"][:]  # one structure: the file's order
    assert a.has_pressure and a.pressure_times == pytest.approx(t)
    assert np.ptp(pressure, axis=0).max() > 1e4  # the pile is loaded, and not alike in every sample
    monkeypatch.setattr(viewer_data, "PRESSURE_CHUNK", 2)  # the running peak read in pieces
    for k in (3, 1, 2, 0, 3):  # backwards starts the peak again
        s = int(np.argmin(np.abs(t - a.times[k])))
        assert a.pressure(k) == pytest.approx(pressure[s], rel=1e-12)
        assert a.pressure(k, peak=True) == pytest.approx(pressure[:s + 1].max(axis=0), rel=1e-12)
    largest = pressure.max(axis=0)
    assert a.pressure_range(peak=True) == pytest.approx((0.0, np.percentile(largest[largest > 0], 99)), rel=1e-12)
    assert a.pressure_range() == pytest.approx((0.0, np.percentile(pressure[pressure > 0], 99)), rel=1e-12)
    a.pressure(3, peak=True)  # back from the run's end (where the peak's range left it) to an earlier frame
    assert a.pressure(1, peak=True) == pytest.approx(pressure[:int(np.argmin(np.abs(t - a.times[1]))) + 1].max(axis=0))
    a.close()


def test_two_structures_get_their_own_panels_pressures(tmp_path):
    """A fixed pile (24 facets) and a moving one (12): each mesh's panels, in its triangles' order, carry the file's
    force over area of that structure's panels, in every frame."""
    sc = pile_scenario(0.6)
    data = sc.model_dump(exclude_none=True)
    data["structures"] = [{"name": "moving", "shape": {"kind": "pile", "segments": 12}, "position_m": [0.0, -2.0, 0.0],
                           "motion": {"kind": "constant", "speed_m_s": PILE_SPEED}},
                          {"name": "fixed", "shape": {"kind": "pile", "segments": 24}, "position_m": [0.0, 2.0, 0.0]}]
    from ilss.scenario import scenario_from_dict

    path = run_to_file(scenario_from_dict(data), tmp_path / "results.nc")
    a = Animation.open(path)
    with h5py.File(path, "r", locking=False) as f:
        t, force, area = f["time"][:], f["panel_normal_force"][:], f["panel_area"][:]
        owner = f["panel_structure"][:]
    split = np.cumsum([len(m.triangles) for m in a.structures])[:-1]
    loaded = np.zeros(2, dtype=bool)
    for k in range(a.n_frames):
        s = int(np.searchsorted(t, a.times[k] - 1e-9))
        for b, mine in enumerate(np.split(a.pressure(k), split)):
            assert mine == pytest.approx(force[s][owner == b] / area[owner == b], rel=1e-12, abs=0)
            loaded[b] |= mine.max() > 0
    assert loaded.all() and [len(m.triangles) for m in a.structures] != [len(m.triangles) for m in a.structures][::-1]
    a.close()


def test_a_frame_between_samples_shows_the_interval_that_holds_it_and_going_back_reads_less_than_a_chunk(
        monkeypatch):
    """Samples every 1 s, frames every 0.5 s: the frame at 0.5 s shows the mean over (0, 1], at 1.5 s over (1, 2].
    Going back from the last frame re-reads under PRESSURE_CHUNK samples; a NaN in a sample does not spoil the peak."""
    monkeypatch.setattr(viewer_data, "PRESSURE_CHUNK", 2)
    box = field().structures[0]
    n = len(box.triangles)
    samples = np.arange(11) * 1.0
    pressure = np.outer(np.arange(11) % 4, np.ones(n)) * 1e3
    pressure[6, 0] = np.nan
    base = field(frames=21)
    anim = Animation.from_arrays(np.arange(21) * 0.5, *(np.stack([getattr(base.frame(k), q) for k in range(21)])
                                                         for q in ("position", "quaternion", "velocity")),
                                 base.radius, base.thickness, structures=[box], pressure=pressure,
                                 pressure_times=samples)
    assert [anim.pressure(k)[1] / 1e3 for k in (1, 2, 3)] == [1.0, 1.0, 2.0]
    rows = []
    read = anim.source.pressure_rows
    monkeypatch.setattr(anim.source, "pressure_rows", lambda a, b: rows.append(b - a) or read(a, b))
    assert anim.pressure(20, peak=True)[0] == 3e3  # the NaN of sample 6 left out
    rows.clear()
    assert anim.pressure(11, peak=True)[1] == 3e3  # sample 6: from the peak kept over samples 0..5
    assert sum(rows) < 2


def test_3da_file_gives_the_same_floes(results, threeda):
    a, b = Animation.open(results), Animation.open(threeda)
    assert b.time_unit == "step" and b.n_frames == a.n_frames
    assert b.diameter == pytest.approx(a.diameter) and b.thickness == pytest.approx(a.thickness)
    assert b.frame(2).position == pytest.approx(a.frame(2).position)
    assert b.domain == a.domain and len(b.plates) == 2
    a.close()


def test_refresh_picks_up_frames_of_a_growing_file(tmp_path):
    path = tmp_path / "results.nc"
    with Simulation(_pile(0.8)) as sim:
        rep = ResultsReporter(sim, path)
        sim.reporters.append(rep)
        sim.run(0.2)
        rep.file.sync()
        a = Animation.open(path)
        before = a.n_frames
        assert before == 2 and not a.refresh()
        sim.run(0.4)
        rep.file.sync()
        assert a.refresh()
        assert a.n_frames == before + 2 and a.frame(-1).time == pytest.approx(0.6)
        a.close()


# -- scene -----------------------------------------------------------------------------------------
def test_background_colour_appears_at_a_background_pixel(scene):
    colour = (0.25, 0.5, 0.75)
    scene.apply(ViewSettings(background=colour))
    img = scene.image()
    assert img.shape == (SIZE[1], SIZE[0], 3) and img.dtype == np.uint8
    assert np.abs(img[-1, 0].astype(int) - rgb255(colour)).max() <= 1


def test_constant_colour_gives_floe_pixels_of_that_colour(scene):
    colour = (0.2, 0.7, 0.3)
    scene.apply(ViewSettings(colour_by="constant", floe_colour=colour))
    img = scene.image()
    for i in range(scene.animation.n_floes):
        px = at(img, scene.floe_display_position(i))
        assert hue(px) == pytest.approx(hue(rgb255(colour)), abs=0.02), (i, px)
        assert px.max() > 100


def test_speed_and_diameter_colour_the_floes_by_their_own_rank(scene):
    a = scene.animation
    ranks = {}
    for q in ("speed", "diameter"):
        scene.apply(ViewSettings(colour_by=q, colour_map="coolwarm"))
        img = scene.image()
        place = [map_position(at(img, scene.floe_display_position(i)), "coolwarm") for i in range(a.n_floes)]
        ranks[q] = list(np.argsort(place))
    fr = a.frame(0)
    assert ranks["speed"] == list(np.argsort(fr.speed))
    assert ranks["diameter"] == list(np.argsort(a.diameter))
    assert ranks["speed"] != ranks["diameter"]


def test_structure_moves_with_its_offset_and_hiding_removes_its_pixels(scene):
    settings = ViewSettings(background=(0.0, 0.0, 0.0), structure_colour=(0.9, 0.6, 0.1))
    scene.apply(settings)
    scene.show_frame(1)  # offset +4 m in x
    top0 = np.array([20.0, 6.0, 1.5])
    now, before = scene.world_to_display([top0 + [4.0, 0.0, 0.0], top0])
    img = scene.image()
    assert hue(at(img, now)) == pytest.approx(hue(rgb255(settings.structure_colour)), abs=0.02)
    assert at(img, before).max() <= 1  # where it was at frame 0: background
    settings.show_structures = False
    scene.apply(settings)
    assert at(scene.image(), now).max() <= 1


def test_following_the_structures_frames_them_and_keeps_them_in_place(scene):
    box = scene.animation.structures[0]
    scene.apply(ViewSettings(follow_structures=True))
    scene.set_view("top")
    centre = box.vertices.mean(axis=0)
    lo, hi = box.vertices.min(axis=0), box.vertices.max(axis=0)
    pad = max(scene_module.FOLLOW_MARGIN * 3.0, scene_module.FOLLOW_MARGIN_M)  # the box is 3 m wide
    shown = []
    for k in (0, 2, 1):
        scene.show_frame(k)
        offset = scene.animation.frame(k).structure_offset[0]
        assert scene.bounds() == pytest.approx(np.ravel(np.column_stack([lo + offset - pad, hi + offset + pad])))
        shown.append((scene.world_to_display([centre + offset])[0], scene.floe_display_position(4)))
    for box_xy, _ in shown[1:]:
        assert box_xy == pytest.approx(shown[0][0], abs=0.5)  # the box stays where it is in the picture
    assert shown[1][1][0] < shown[0][1][0] - 10  # and the floes, at rest, go by (2 frames: 8 m)
    scene.apply(ViewSettings(follow_structures=False))
    assert scene.bounds() == scene.animation.domain and scene.followed is None


def test_following_a_moving_structure_beside_a_fixed_one_keeps_the_moving_one_in_place():
    base = field()
    moving = base.structures[0]
    fixed = StructureMesh("fixed", moving.vertices + [0.0, -8.0, 0.0], moving.triangles)
    offset = np.zeros((3, 2, 3))
    offset[:, 0, 0] = 4.0 * np.arange(3)
    anim = Animation.from_arrays(base.times, *(np.stack([getattr(base.frame(k), q) for k in range(3)])
                                               for q in ("position", "quaternion", "velocity")),
                                 base.radius, base.thickness, structures=[moving, fixed], structure_offset=offset,
                                 domain=base.domain)
    assert anim.moving_structures() == [0]
    plotter = offscreen_plotter(SIZE)
    sc = Scene(plotter, anim, ViewSettings(follow_structures=True))
    sc.set_view("top")
    centre = moving.vertices.mean(axis=0)
    seen = []
    for k in (0, 2):
        sc.show_frame(k)
        seen.append(sc.world_to_display([centre + offset[k, 0]])[0])
    assert seen[1] == pytest.approx(seen[0], abs=0.5)
    plotter.close()


def test_a_log_scale_hidden_floes_and_an_invisible_hull():
    """On a log scale 10 kPa in a 1-100 kPa range is the middle of the map; hidden floes are not picked; an
    invisible hull shows no pressure bar."""
    box = field().structures[0]
    top = top_panels(box)
    pressure = np.zeros((3, len(top)))
    pressure[:, top] = 10e3
    plotter = offscreen_plotter(SIZE)
    settings = ViewSettings(background=(0.0, 0.0, 0.0), structure_colour_by="pressure", pressure_scale="log",
                            pressure_range_kPa=(1.0, 100.0))
    sc = Scene(plotter, field(pressure=pressure), settings)
    sc.set_view("top")
    px = at(sc.image(), sc.world_to_display([[20.4, 6.3, 1.5]])[0])
    assert map_position(px, scene_module.PRESSURE_MAP) == pytest.approx(0.5, abs=0.04), px
    assert sc.pick_floe(*sc.floe_display_position(4)) == 4
    sc.apply(replace(settings, show_floes=False))
    assert sc.pick_floe(*sc.floe_display_position(4)) is None
    assert sc._pressure_bar.GetVisibility()
    sc.apply(replace(settings, structure_opacity=0.0))
    assert not sc._pressure_bar.GetVisibility()
    with pytest.raises(ValueError, match="a log scale needs lo > 0"):
        ViewSettings(pressure_scale="log", pressure_range_kPa=(0.0, 100.0)).check()
    plotter.close()


def test_an_export_with_a_following_scenes_camera_shows_what_that_scene_shows(scene, tmp_path):
    scene.apply(ViewSettings(follow_structures=True))
    scene.set_view("reset")
    scene.show_frame(2)
    seen = scene.image()
    common = {"frames": [2], "size": SIZE, "settings": scene.settings, "camera": scene.plotter.camera}
    same = export_images(scene.animation, tmp_path / "same", followed=scene.followed, **common)
    lagging = export_images(scene.animation, tmp_path / "lag", **common)  # placed as if for frame 0: 8 m behind
    assert np.abs(iio.imread(same[0])[..., :3].astype(int) - seen).max() <= 2
    assert np.abs(iio.imread(lagging[0])[..., :3].astype(int) - seen).max() > 100


def test_pick_finds_the_floe_at_its_display_position(scene):
    n = scene.animation.n_floes
    for view, parallel in (("top", False), ("reset", False), ("reset", True)):
        scene.set_view(view)
        scene.set_parallel_projection(parallel)
        assert [scene.pick_floe(*scene.floe_display_position(i)) for i in range(n)] == list(range(n)), view
    scene.set_view("bow")  # edge-on along the rows: the floe nearest the camera (largest x) is picked
    assert scene.pick_floe(*scene.floe_display_position(0)) == 2
    scene.set_parallel_projection(False)
    scene.set_view("top")
    assert scene.pick_floe(1.0, SIZE[1] - 2.0) is None  # a background corner
    info = scene.floe_info(4)
    assert info["id"] == 4 and info["force_N"] == pytest.approx((0.0, 0.0, 400.0))
    assert info["cluster"] == 1 and info["speed_m_s"] == pytest.approx(3.0)
    assert info["diameter_m"] == pytest.approx(scene.animation.diameter[4])


def test_light_and_point_detail_and_cluster_colours_render(scene):
    for detail in ("light", "points"):
        scene.apply(ViewSettings(detail=detail, colour_by="cluster", background=(0.0, 0.0, 0.0)))
        img = scene.image()
        assert all(at(img, scene.floe_display_position(i)).max() > 30 for i in range(scene.animation.n_floes))
    with pytest.raises(ValueError, match="colour_by"):
        scene.apply(ViewSettings(colour_by="pressure"))
    with pytest.raises(ValueError, match="structure_colour_by = 'pressure': this data has no panel pressures"):
        scene.apply(ViewSettings(structure_colour_by="pressure"))


def test_hull_panels_take_the_colour_of_their_pressure_and_unloaded_ones_are_grey():
    box = field().structures[0]
    top = top_panels(box)
    pressure = np.zeros((3, len(top)))
    pressure[0, top] = 150e3  # the top face loaded at frame 0 only
    plotter = offscreen_plotter(SIZE)
    sc = Scene(plotter, field(pressure=pressure), ViewSettings(background=(0.0, 0.0, 0.0),
                                                               structure_colour_by="pressure",
                                                               pressure_range_kPa=(0.0, 200.0)))
    sc.set_view("top")
    centre = np.array([20.4, 6.3, 1.5])  # on the top face, off its diagonal
    sc.apply(ViewSettings(background=(0.0, 0.0, 0.0), structure_colour=scene_module.UNLOADED_COLOUR))
    sc.show_frame(1)
    grey = at(sc.image(), sc.world_to_display([centre + [4.0, 0.0, 0.0]])[0])  # a hull of that colour, lit
    for k, by, loaded in ((0, "pressure", True), (1, "pressure", False), (1, "peak_pressure", True)):
        sc.apply(ViewSettings(background=(0.0, 0.0, 0.0), structure_colour_by=by, pressure_range_kPa=(0.0, 200.0)))
        sc.show_frame(k)
        px = at(sc.image(), sc.world_to_display([centre + [4.0 * k, 0.0, 0.0]])[0])
        if loaded:
            assert map_position(px, scene_module.PRESSURE_MAP) == pytest.approx(0.75, abs=0.04), (k, by, px)
        else:
            assert np.abs(px - grey).max() <= 2 and grey.min() > 100, (k, by, px, grey)
    assert sc.pressure_range() == (0.0, 200.0)
    sc.apply(ViewSettings(structure_colour_by="peak_pressure", show_floes=False, background=(0.0, 0.0, 0.0)))
    assert sc.pressure_range() == pytest.approx((0.0, 150.0))  # the data's: 0 to the loaded panels' peak
    img = sc.image()
    assert all(at(img, sc.floe_display_position(i)).max() <= 1 for i in range(sc.animation.n_floes))
    plotter.close()


# -- export ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("fmt", ["png", "bmp"])
def test_image_export_has_the_requested_size(tmp_path, fmt):
    paths = export_images(field(), tmp_path, times=[0.4, 1.0], size=(200, 120), fmt=fmt)
    assert [p.name for p in paths] == [f"frame_00001.{fmt}", f"frame_00002.{fmt}"]
    for p in paths:
        assert iio.imread(p).shape[:2] == (120, 200)


def test_image_export_refuses_a_time_outside_the_frames(tmp_path):
    """Frames at 0, 0.5 and 1 s: up to half an interval beyond the last is its frame, further is refused."""
    assert [p.name for p in export_images(field(), tmp_path / "a", times=[1.2], size=(64, 48))] == ["frame_00002.png"]
    with pytest.raises(ValueError, match=r"time 1.3 is outside the frames' times, 0 to 1 \(3 frames\)"):
        export_images(field(), tmp_path / "b", times=[0.5, 1.3], size=(64, 48))
    assert not (tmp_path / "b").exists()


@pytest.mark.parametrize("name,codec,tag", [("a.mp4", None, None), ("b.avi", None, b"XVID"),
                                            ("c.avi", "mjpeg", b"MJPG")])
def test_video_export_opens_with_imageio_with_the_frame_count_and_size(tmp_path, name, codec, tag):
    path = export_video(field(4), tmp_path / name, size=(160, 96), fps=5, first=1, last=3, codec=codec)
    frames = list(iio.imiter(path))
    assert len(frames) == 3 and all(f.shape[:2] == (96, 160) for f in frames)
    if tag:
        assert tag in path.read_bytes()[:4096]


def test_video_export_rejects_an_odd_size(tmp_path):
    with pytest.raises(ValueError, match="even"):
        export_video(field(), tmp_path / "odd.mp4", size=(161, 96))
    with pytest.raises(ValueError, match="frame range 50..the last: the animation has"):  # ilss render: exit 2
        export_video(field(), tmp_path / "far.mp4", size=(160, 96), first=50)


# -- ilss render with no display -------------------------------------------------------------------
def _headless(*args):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    return subprocess.run([sys.executable, "-m", "ilss.cli", "render", *args, "-q"], env=env,
                          capture_output=True, text=True, timeout=300)


def test_ilss_render_writes_images_of_a_results_file_without_display(results, tmp_path):
    run = _headless(str(results), "--time", "0.2,0.6", "-o", str(tmp_path), "--size", "240x136",
                    "--colour-by", "diameter", "--view", "top")
    assert run.returncode == 0, run.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frame_00001.png", "frame_00003.png"]
    img = iio.imread(tmp_path / "frame_00003.png")
    assert img.shape[:2] == (136, 240) and len(np.unique(img.reshape(-1, img.shape[2]), axis=0)) > 10


def test_ilss_render_takes_the_colour_range_map_and_background(results, tmp_path):
    images = {}
    for name, extra in (("plain", []), ("viridis", ["--colour-map", "viridis"]), ("range", ["--range", "0,1000"])):
        run = _headless(str(results), "--time", "0.2", "-o", str(tmp_path / name), "--size", "240x136",
                        "--background", "#ffffff", "--view", "top", *extra)
        assert run.returncode == 0, run.stderr
        images[name] = iio.imread(tmp_path / name / "frame_00001.png")[..., :3]
    assert (images["plain"][2, 120] == 255).all()  # the top edge: the background asked for
    floes = np.any(images["plain"] != 255, axis=2)  # the same pixels in each, coloured otherwise
    assert floes.sum() > 100
    assert np.abs(images["viridis"][floes].astype(int) - images["plain"][floes]).max() > 60
    assert np.abs(images["range"][floes].astype(int) - images["plain"][floes]).max() > 60
    for bad, why in ((["--range", "2,1"], "LO must be below HI"), (["--range", "0,inf"], "both finite"),
                     (["--colour-map", "nope"], "matplotlib colour map"), (["--background", "white"], "#RRGGBB")):
        run = _headless(str(results), "--time", "0.2", "-o", str(tmp_path / "x"), *bad)
        assert run.returncode == 2 and why in run.stderr


def test_ilss_render_colours_the_hull_by_its_pressure_and_leaves_the_floes_out(results, threeda, tmp_path):
    images = {}
    for name, extra in (("plain", ["--colour-by", "constant"]),
                        ("peak", ["--hull-colour-by", "peak_pressure", "--no-floes"])):
        run = _headless(str(results), "--time", "0.6", "-o", str(tmp_path / name), "--size", "240x136",
                        "--background", "#000000", *extra)
        assert run.returncode == 0, run.stderr
        images[name] = iio.imread(tmp_path / name / "frame_00003.png")[..., :3].astype(int)
    plain, peak = images["plain"], images["peak"]
    scene = np.arange(plain.shape[1]) < 0.8 * plain.shape[1]  # left of the floes' colour bar
    hull = (plain[..., 0] - plain[..., 1] > 60) & scene  # the pile in its red
    floes = (plain[..., 2] > 200) & (plain[..., 2] >= plain[..., 0] + 10) & scene  # the floes in their light blue
    assert hull.sum() > 100 and floes.sum() > 20
    # this short run loads only two small panels: the pile is light grey, the floes are gone
    assert np.mean((np.ptp(peak[hull], axis=1) <= 15) & (peak[hull].min(axis=1) > 60)) > 0.95
    assert np.mean(peak[floes].max(axis=1) <= 1) > 0.9  # where they were: the background (or a box edge behind)
    assert peak[:, :int(0.2 * peak.shape[1])].max(axis=2).sum() > plain[:, :int(0.2 * peak.shape[1])].max(axis=2).sum()
    for bad, why in ((["--pressure-range", "5,1"], "LO must be below HI"),
                     (["--hull-colour-by", "stress"], "invalid choice")):
        run = _headless(str(results), "--time", "0.2", "-o", str(tmp_path / "x"), *bad)
        assert run.returncode == 2 and why in run.stderr
    run = _headless(str(threeda), "--time", "2", "-o", str(tmp_path / "y"), "--follow")
    assert run.returncode == 2 and "--follow: " in run.stderr and "has no structures to follow" in run.stderr
    run = _headless(str(threeda), "--time", "2", "-o", str(tmp_path / "y"), "--hull-colour-by", "pressure")
    assert run.returncode == 2 and "--hull-colour-by pressure: " in run.stderr
    assert "has no panel pressures" in run.stderr
    assert not (tmp_path / "y").exists()


def test_ilss_render_writes_a_video_of_a_3da_file_without_display(threeda, tmp_path):
    out = tmp_path / "anim.mp4"
    run = _headless(str(threeda), "--video", str(out), "--size", "160x96", "--first", "1")
    assert run.returncode == 0, run.stderr
    assert len(list(iio.imiter(out))) == 3
    bad = _headless(str(threeda), "--video", str(tmp_path / "x.mkv"))
    assert bad.returncode == 2 and "expected .mp4 or .avi" in bad.stderr
