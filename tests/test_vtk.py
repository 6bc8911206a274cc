"""ParaView export (ilss.io.vtk): the files are read back with VTK's own XML reader."""

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import xarray as xr

vtk = pytest.importorskip("vtk")
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

from ilss.floes import FloeSet  # noqa: E402
from ilss.io.vtk import RIM_SEGMENTS, export_vtk  # noqa: E402
from ilss.simulation import ResultsReporter, Simulation  # noqa: E402
from ilss.verification import make_scenario  # noqa: E402
from shared_cases import pile_scenario, run_to_file  # noqa: E402

SIDES = 16
PTS = SIDES * (RIM_SEGMENTS + 1)  # points per floe
CELLS = 2 + RIM_SEGMENTS * SIDES  # cells per floe


def read(path):
    rd = vtk.vtkXMLPolyDataReader()
    rd.SetFileName(str(path))
    rd.Update()
    assert rd.GetErrorCode() == 0
    return rd.GetOutput()


def arr(data, name):
    a = data.GetArray(name)
    assert a is not None, name
    return vtk_to_numpy(a)


def polys(pd):
    """The polygons of a PolyData as a list of point-id arrays."""
    off = vtk_to_numpy(pd.GetPolys().GetOffsetsArray())
    conn = vtk_to_numpy(pd.GetPolys().GetConnectivityArray())
    return [conn[a:b] for a, b in zip(off[:-1], off[1:])]


def rotate(q, v):
    """v rotated by the unit quaternion q = (w, x, y, z): q v q*, by quaternion products."""
    def mul(a, b):
        return np.array([a[0] * b[0] - a[1:] @ b[1:], *(a[0] * b[1:] + b[0] * a[1:] + np.cross(a[1:], b[1:]))])
    q = np.asarray(q, float) / np.linalg.norm(q)
    return mul(mul(q, np.r_[0.0, v]), q * [1, -1, -1, -1])[1:]


def distance_to_core_disk(p, c, n, R):
    d = p - c
    h = d @ n
    radial = np.linalg.norm(d - np.outer(h, n), axis=1)
    return np.where(radial <= R, np.abs(h), np.hypot(np.maximum(radial - R, 0), h))


@pytest.fixture(scope="module")
def pile_run(tmp_path_factory):
    """Floes drifting at 2 m/s onto a pile that moves at 0.5 m/s: 4 frames (0 to 0.9 s), samples every 0.1 s."""
    return run_to_file(pile_scenario(0.9, frame_interval_s=0.3), tmp_path_factory.mktemp("pile") / "results.nc")


@pytest.fixture(scope="module")
def two_floes(tmp_path_factory):
    """A level floe at rest and a tilted, drifting one, dry and without gravity: 3 frames."""
    path = tmp_path_factory.mktemp("two") / "results.nc"
    sc = make_scenario({"time": {"duration_s": 0.1}, "output": {"frame_interval_s": 0.05, "series_interval_s": 0.05}},
                       wet=False)
    tilt = math.radians(35.0) / 2
    axis = np.array([1.0, 2.0, 0.5]) / np.linalg.norm([1.0, 2.0, 0.5])
    floes = FloeSet.from_arrays([1.2, 0.8], [0.25, 0.15], 920.0, [[0.0, 0.0, 0.0], [6.0, 1.0, 0.5]],
                                q=[[1.0, 0.0, 0.0, 0.0], [math.cos(tilt), *(math.sin(tilt) * axis)]],
                                v=[[0.0, 0.0, 0.0], [0.3, -0.2, 0.0]])
    with Simulation(sc, floes) as sim:
        sim.reporters.append(ResultsReporter(sim, path))
        sim.run()
    return path


def test_export_of_a_run_with_a_structure_reads_back_in_vtk(pile_run, tmp_path):
    pvd = export_vtk(pile_run, tmp_path / "vtk", sides=SIDES)
    ds = xr.open_dataset(pile_run, engine="h5netcdf")
    nf, n = ds.sizes["frame"], ds.sizes["floe"]
    assert nf == 4 and n > 3
    sets = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
    assert len(sets) == 3 * nf
    assert sorted({float(s.get("timestep")) for s in sets}) == list(ds["frame_time"].values)
    for s in sets:
        k = int(s.get("file")[-9:-4])
        assert float(s.get("timestep")) == ds["frame_time"].values[k]
        assert s.get("file").startswith(("floes_", "floe_points_", "structures_")[int(s.get("part"))])
        assert (pvd.parent / s.get("file")).exists()
    D, h = ds["diameter"].values, ds["thickness"].values
    R, r = ds["core_radius"].values, ds["dilation_radius"].values
    origin0 = ds["structure_origin"].values[0]
    moved = forced = 0
    for k in range(nf):
        x, q, v = (ds[name].values[k] for name in ("position", "quaternion", "velocity"))
        # floe surfaces
        fl = read(pvd.parent / f"floes_{k:05d}.vtp")
        assert fl.GetNumberOfPoints() == n * PTS and fl.GetNumberOfPolys() == n * CELLS == fl.GetNumberOfCells()
        cd = fl.GetCellData()
        np.testing.assert_array_equal(arr(cd, "floe_id"), np.repeat(np.arange(n), CELLS))
        np.testing.assert_array_equal(arr(cd, "diameter"), np.repeat(D, CELLS))
        np.testing.assert_array_equal(arr(cd, "thickness"), np.repeat(h, CELLS))
        np.testing.assert_array_equal(arr(cd, "velocity"), np.repeat(v, CELLS, axis=0))
        np.testing.assert_allclose(arr(cd, "speed"), np.repeat(np.linalg.norm(v, axis=1), CELLS), rtol=1e-15)
        pts = vtk_to_numpy(fl.GetPoints().GetData()).reshape(n, PTS, 3)
        np.testing.assert_allclose(pts.mean(axis=1), x, atol=1e-9)  # symmetric about the centre
        # floe points
        fp = read(pvd.parent / f"floe_points_{k:05d}.vtp")
        assert fp.GetNumberOfPoints() == n == fp.GetNumberOfVerts() == fp.GetNumberOfCells()
        np.testing.assert_array_equal(vtk_to_numpy(fp.GetPoints().GetData()), x)
        pd = fp.GetPointData()
        normal = np.array([rotate(qi, [0.0, 0.0, 1.0]) for qi in q])
        np.testing.assert_allclose(arr(pd, "normal"), normal, atol=1e-12)
        np.testing.assert_array_equal(arr(pd, "diameter"), D)
        np.testing.assert_array_equal(arr(pd, "thickness"), h)
        np.testing.assert_allclose(arr(pd, "radius"), R + r, rtol=1e-15)
        np.testing.assert_array_equal(arr(pd, "velocity"), v)
        np.testing.assert_array_equal(arr(pd, "floe_id"), np.arange(n))
        # each floe's points are on its own disk (with that normal)
        for i in range(n):
            dist = distance_to_core_disk(pts[i], x[i], normal[i], R[i])
            np.testing.assert_allclose(dist, r[i], atol=1e-9)
        # structures
        st = read(pvd.parent / f"structures_{k:05d}.vtp")
        assert st.GetNumberOfPoints() == ds.sizes["vertex"] and st.GetNumberOfPolys() == ds.sizes["panel"]
        shift = ds["structure_position"].values[k] - origin0
        world = ds["structure_vertices"].values + shift[ds["vertex_structure"].values.astype(int)]
        np.testing.assert_allclose(vtk_to_numpy(st.GetPoints().GetData()), world, atol=1e-12)
        moved += np.abs(shift).max() > 0.1
        np.testing.assert_array_equal(np.array(polys(st)), ds["structure_triangles"].values.astype(int))
        cd = st.GetCellData()
        np.testing.assert_array_equal(arr(cd, "structure_id"), ds["panel_structure"].values)
        np.testing.assert_array_equal(arr(cd, "panel_area"), ds["panel_area"].values)
        j = int(np.argmin(np.abs(ds["time"].values - ds["frame_time"].values[k])))
        assert ds["time"].values[j] == pytest.approx(ds["frame_time"].values[k])
        force = ds["panel_normal_force"].values[j]
        np.testing.assert_array_equal(arr(cd, "panel_normal_force"), force)
        np.testing.assert_allclose(arr(cd, "panel_pressure"), force / ds["panel_area"].values, rtol=1e-15)
        forced += force.max() > 0
    assert moved >= 2 and forced >= 1  # the pile moved and the ice pushed on it in some exported frame


def test_floe_surface_is_the_dilated_disk(two_floes, tmp_path):
    """Level floe: bounding box D x D x h (within the faceting); every point on the dilated disk; closed, outward."""
    pvd = export_vtk(two_floes, tmp_path, sides=SIDES)
    ds = xr.open_dataset(two_floes, engine="h5netcdf")
    sets = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
    assert len(sets) == 2 * ds.sizes["frame"] and {s.get("part") for s in sets} == {"0", "1"}  # no structures
    assert not list(tmp_path.glob("structures_*"))
    k = ds.sizes["frame"] - 1
    fl = read(tmp_path / f"floes_{k:05d}.vtp")
    pts = vtk_to_numpy(fl.GetPoints().GetData()).reshape(2, PTS, 3)
    R, r, D, h = (ds[name].values for name in ("core_radius", "dilation_radius", "diameter", "thickness"))
    x, q = ds["position"].values[k], ds["quaternion"].values[k]
    np.testing.assert_allclose(q[0], [1, 0, 0, 0], atol=1e-12)  # the first floe stays level
    assert np.abs(q[1, 1:]).max() > 0.2  # the second is tilted
    ext = pts[0].max(axis=0) - pts[0].min(axis=0)
    facet = (R[0] + r[0]) * (1 - math.cos(math.pi / SIDES))
    assert ext[:2] == pytest.approx([D[0], D[0]], abs=2 * facet + 1e-12)
    assert ext[2] == pytest.approx(h[0], abs=1e-12)
    for i in range(2):
        n = rotate(q[i], [0.0, 0.0, 1.0])
        dist = distance_to_core_disk(pts[i], x[i], n, R[i])
        assert dist.max() <= r[i] + 1e-9 and dist.min() >= r[i] - 1e-9
        # extent along the normal is h, across it D (the tilted floe too)
        along = (pts[i] - x[i]) @ n
        assert along.max() - along.min() == pytest.approx(h[i], abs=1e-9)
        assert np.linalg.norm(pts[i] - x[i] - np.outer(along, n), axis=1).max() == pytest.approx(D[i] / 2, abs=1e-9)
    # closed and outward: every edge is shared by exactly two faces, in opposite directions; Newell normals point out
    cells = polys(fl)[:CELLS]
    edges = {}
    for c in cells:
        for a, b in zip(c, np.roll(c, -1)):
            edges[(a, b)] = edges.get((a, b), 0) + 1
    assert all(count == 1 for count in edges.values())
    assert all((b, a) in edges for a, b in edges)
    p = pts[0]
    for c in cells:
        v = p[c]
        newell = np.cross(v, np.roll(v, -1, axis=0)).sum(axis=0)
        assert newell @ (v.mean(axis=0) - x[0]) > 0


def test_paraview_glyph_recipe_gives_the_floe_disk(two_floes, tmp_path):
    """The documented glyph: a cylinder (radius 0.5, height h/D) turned 90 deg about z, oriented by `normal`,
    scaled by `diameter`, is the floe's bounding disk."""
    export_vtk(two_floes, tmp_path, frames=[0])
    ds = xr.open_dataset(two_floes, engine="h5netcdf")
    D, h = ds["diameter"].values[0], ds["thickness"].values[0]
    fp = read(tmp_path / "floe_points_00000.vtp")
    cyl = vtk.vtkCylinderSource()
    cyl.SetResolution(64)
    cyl.SetRadius(0.5)
    cyl.SetHeight(h / D)
    turn = vtk.vtkTransform()
    turn.RotateZ(90.0)
    turned = vtk.vtkTransformFilter()
    turned.SetTransform(turn)
    turned.SetInputConnection(cyl.GetOutputPort())
    glyph = vtk.vtkGlyph3D()
    glyph.SetInputData(fp)
    glyph.SetSourceConnection(turned.GetOutputPort())
    glyph.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, "diameter")
    glyph.SetInputArrayToProcess(1, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, "normal")
    glyph.SetScaleModeToScaleByScalar()
    glyph.SetVectorModeToUseVector()
    glyph.OrientOn()
    glyph.GeneratePointIdsOn()
    glyph.Update()
    out = glyph.GetOutput()
    ids = vtk_to_numpy(out.GetPointData().GetArray("InputPointIds"))
    p = vtk_to_numpy(out.GetPoints().GetData())[ids == 0]
    ext = p.max(axis=0) - p.min(axis=0)
    np.testing.assert_allclose(ext, [D, D, h], rtol=1e-6)


def test_frames_selects_frames(pile_run, tmp_path):
    pvd = export_vtk(pile_run, tmp_path, sides=8, frames=[3, 1, -1])
    times = xr.open_dataset(pile_run, engine="h5netcdf")["frame_time"].values
    sets = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
    assert [(s.get("file"), float(s.get("timestep"))) for s in sets] == [
        (f"{stem}_{k:05d}.vtp", times[k]) for k in (1, 3) for stem in ("floes", "floe_points", "structures")]
    assert sorted(p.name for p in tmp_path.glob("*.vtp")) == sorted(s.get("file") for s in sets)
    n = xr.open_dataset(pile_run, engine="h5netcdf").sizes["floe"]
    assert read(tmp_path / "floes_00003.vtp").GetNumberOfPoints() == n * 8 * (RIM_SEGMENTS + 1)
    with pytest.raises(IndexError):
        export_vtk(pile_run, tmp_path, frames=[4])


def test_a_file_still_being_written_exports_only_its_written_frames(pile_run, tmp_path):
    """A frame whose time is not written yet (a run in progress, or cut off) is left out, not exported at 0."""
    import shutil

    import h5netcdf

    growing = tmp_path / "growing.nc"
    shutil.copyfile(pile_run, growing)
    with h5netcdf.File(growing, "a") as f:
        written = f.dimensions["frame"].size
        f.resize_dimension("frame", written + 1)  # the next frame begun: its time still the fill value
    pvd = export_vtk(growing, tmp_path / "pv", sides=8)
    steps = [float(s.get("timestep")) for s in ET.parse(pvd).getroot().find("Collection").findall("DataSet")]
    assert len(steps) == 3 * written and steps == sorted(steps)
