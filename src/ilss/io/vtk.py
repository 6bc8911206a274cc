"""ParaView export: a results file as VTK XML PolyData files (.vtp) and a collection (.pvd).

Layout of ``out_dir`` (k = frame index, five digits)::

    ilss.pvd                  collection: one DataSet per file per frame, timestep = frame_time [s],
                              part 0 = floes, 1 = floe points, 2 = structures
    floes_{k:05d}.vtp         every floe as a closed faceted surface of its dilated disk
    floe_points_{k:05d}.vtp   one vertex per floe (for glyphs)
    structures_{k:05d}.vtp    the structure panels at the frame's pose (only with structures)

Opening in ParaView: File > Open ``ilss.pvd``; the parts come as blocks of one animated data set
(the time of each frame is its ``frame_time``). Colour the floes by ``speed`` and the structures by
``panel_pressure``. For many floes, glyph the floe points instead of drawing ``floes``: Extract Block
(floe points), then Glyph with Glyph Type = Cylinder (Resolution = 16, Radius = 0.5,
Height = thickness/diameter of the ice), Orientation Array = ``normal``, Scale Array = ``diameter``,
Scale Factor = 1 and Glyph Transform Rotate = (0, 0, 90): the cylinder source's axis is its y axis and
the Glyph filter turns the glyph's x axis onto the orientation vector, so the rotation puts the
cylinder axis on the disk normal.

Encoding: binary, appended raw (``<AppendedData encoding="raw">``), little-endian, with a UInt64 byte
count before each array (file format version 1.0, ``header_type="UInt64"``); the offset of each
DataArray counts from the first byte after the ``_`` that opens the appended data (VTK file formats,
"XML File Formats": https://docs.vtk.org/en/latest/vtk_file_formats/vtkxml_file_format.html).
The Verts and Polys ``offsets`` arrays hold the end of each cell in ``connectivity``, as that
document describes. Every number is Float64 [SI units]; ids are Int32, connectivity Int32 (Int64
above 2^31 points).

Floe surface (body frame, z = disk normal): rings at polar angle phi_j from +90 deg to -90 deg in
``RIM_SEGMENTS`` steps, ring j at radius R + r cos(phi_j) and height r sin(phi_j), ``sides`` points
each (theta_s = 2 pi s / sides). Cells: the top cap (ring 0, one polygon), RIM_SEGMENTS x sides quads
of the rounded rim, the bottom cap (last ring); all outward. Every point lies on the dilated disk's
surface, so the faceting only cuts inwards, by at most (R + r)(1 - cos(pi/sides)) across the rim.
Size per floe and frame: ``sides*(RIM_SEGMENTS+1)`` points, ``2 + RIM_SEGMENTS*sides`` cells (with
sides = 16: 80 points, 66 cells, about 6.8 kB); floes are processed in chunks of ``CHUNK`` so memory
stays bounded for 100k floes.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from ..results import sample_holding, written_count

#: polar segments of the rounded rim, from the top cap edge (+90 deg) to the bottom one (-90 deg); even,
#: so the widest ring (phi = 0, radius R + r) is a ring
RIM_SEGMENTS = 4
#: floes per chunk when building the floe surfaces
CHUNK = 8192

_VTK_TYPE = {"<f8": "Float64", "<i4": "Int32", "<i8": "Int64"}


@dataclass
class _Array:
    """One DataArray: name, little-endian dtype, components, tuples and a producer of its data in chunks."""

    name: str
    dtype: str
    ncomp: int
    ntuples: int
    chunks: Callable[[], Iterable[np.ndarray]]

    @property
    def nbytes(self) -> int:
        return self.ntuples * self.ncomp * np.dtype(self.dtype).itemsize


def _whole(name: str, values, dtype: str = "<f8") -> _Array:
    a = np.ascontiguousarray(values, dtype=dtype)
    ncomp = 1 if a.ndim == 1 else a.shape[1]
    return _Array(name, dtype, ncomp, len(a), lambda: [a])


def _write_vtp(path: Path, npoints: int, points: _Array, point_data=(), cell_data=(), verts=None, polys=None,
               nverts: int = 0, npolys: int = 0) -> None:
    """Write one PolyData file with raw appended data; verts/polys = (connectivity, offsets) arrays."""
    order: list[tuple[str, _Array]] = []
    xml = ['<?xml version="1.0"?>',
           '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">',
           "<PolyData>",
           f'<Piece NumberOfPoints="{npoints}" NumberOfVerts="{nverts}" NumberOfLines="0" NumberOfStrips="0" '
           f'NumberOfPolys="{npolys}">']
    offset = 0

    def arrays(tag: str, items) -> None:
        nonlocal offset
        xml.append(f"<{tag}>")
        for a in items:
            name = f" Name={quoteattr(a.name)}" if a.name else ""
            xml.append(f'<DataArray type="{_VTK_TYPE[a.dtype]}"{name} NumberOfComponents="{a.ncomp}" '
                       f'format="appended" offset="{offset}"/>')
            order.append((tag, a))
            offset += 8 + a.nbytes
        xml.append(f"</{tag}>")

    arrays("PointData", point_data)
    arrays("CellData", cell_data)
    arrays("Points", [points])
    arrays("Verts", verts or [])
    arrays("Lines", [])
    arrays("Strips", [])
    arrays("Polys", polys or [])
    xml += ["</Piece>", "</PolyData>", '<AppendedData encoding="raw">', "_"]
    with open(path, "wb") as f:
        f.write("\n".join(xml).encode())
        for _, a in order:
            f.write(np.uint64(a.nbytes).astype("<u8").tobytes())
            written = 0
            for chunk in a.chunks():
                c = np.ascontiguousarray(chunk, dtype=a.dtype)
                if c.size:
                    f.write(memoryview(c).cast("B"))
                written += c.nbytes
            if written != a.nbytes:
                raise RuntimeError(f"VTK export: array {a.name!r} gave {written} bytes, expected {a.nbytes}")
        f.write(b"\n</AppendedData>\n</VTKFile>\n")


def body_axes(q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World directions of the body x, y, z axes (each (n, 3)) of unit quaternions q (n, 4) = (w, x, y, z)."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    ex = np.column_stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)])
    ey = np.column_stack([2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)])
    ez = np.column_stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])
    return ex, ey, ez


def disk_template(sides: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One floe's surface: (cos phi, sin phi) of the rings, theta of the sides, connectivity and cell ends."""
    phi = np.linspace(np.pi / 2, -np.pi / 2, RIM_SEGMENTS + 1)
    theta = 2 * np.pi * np.arange(sides) / sides
    ring = np.arange(sides)
    nxt = np.roll(ring, -1)
    cells = [ring]  # top cap: counter-clockwise seen from +normal
    for j in range(RIM_SEGMENTS):
        a, b = j * sides, (j + 1) * sides
        cells += list(np.column_stack([a + ring, b + ring, b + nxt, a + nxt]))  # outward quads
    cells.append(RIM_SEGMENTS * sides + ring[::-1])  # bottom cap: clockwise seen from +normal
    conn = np.concatenate(cells)
    ends = np.cumsum([len(c) for c in cells])
    return np.column_stack([np.cos(phi), np.sin(phi)]), theta, conn, ends


def floe_surface_points(x, q, R, r, sides: int) -> np.ndarray:
    """Surface points (n, (RIM_SEGMENTS+1)*sides, 3) [m] of dilated disks: centre x (n, 3), quaternion q, R, r [m]."""
    cs, theta, _, _ = disk_template(sides)
    ex, ey, ez = body_axes(q)
    R = np.asarray(R, float)[:, None]
    r = np.asarray(r, float)[:, None]
    rad = R + r * cs[:, 0]  # (n, rings)
    hz = r * cs[:, 1]
    lx = rad[:, :, None] * np.cos(theta)  # (n, rings, sides)
    ly = rad[:, :, None] * np.sin(theta)
    p = (np.asarray(x, float)[:, None, None, :] + lx[..., None] * ex[:, None, None, :]
         + ly[..., None] * ey[:, None, None, :] + hz[:, :, None, None] * ez[:, None, None, :])
    return p.reshape(len(R), -1, 3)


def _open(results_path):
    import xarray as xr

    if isinstance(results_path, xr.Dataset):
        return results_path
    return xr.open_dataset(results_path, engine="h5netcdf", decode_times=False, decode_timedelta=False)


def _chunks(n: int) -> Iterator[slice]:
    for a in range(0, n, CHUNK):
        yield slice(a, min(a + CHUNK, n))


def _write_floes(path: Path, sides: int, x, q, v, R, r, D, h) -> None:
    n = len(x)
    _, _, conn1, ends1 = disk_template(sides)
    per_pt, per_cell, per_conn = (RIM_SEGMENTS + 1) * sides, len(ends1), len(conn1)
    idx = "<i8" if n * per_pt >= 2**31 else "<i4"
    speed = np.linalg.norm(v, axis=1)

    def points():
        for s in _chunks(n):
            yield floe_surface_points(x[s], q[s], R[s], r[s], sides)

    def conn():
        for s in _chunks(n):
            yield np.arange(s.start, s.stop, dtype=idx)[:, None] * per_pt + conn1.astype(idx)

    def ends():
        for s in _chunks(n):
            yield np.arange(s.start, s.stop, dtype=idx)[:, None] * per_conn + ends1.astype(idx)

    def per_floe(name, values, dtype="<f8"):
        values = np.asarray(values)
        ncomp = 1 if values.ndim == 1 else values.shape[1]
        return _Array(name, dtype, ncomp, n * per_cell,
                      lambda: (np.repeat(values[s], per_cell, axis=0) for s in _chunks(n)))

    cell_data = [per_floe("floe_id", np.arange(n), "<i4"), per_floe("diameter", D), per_floe("thickness", h),
                 per_floe("speed", speed), per_floe("velocity", v)]
    _write_vtp(path, n * per_pt, _Array("Points", "<f8", 3, n * per_pt, points), cell_data=cell_data,
               polys=[_Array("connectivity", idx, 1, n * per_conn, conn),
                      _Array("offsets", idx, 1, n * per_cell, ends)],
               npolys=n * per_cell)


def _write_floe_points(path: Path, x, q, v, R, r, D, h) -> None:
    n = len(x)
    point_data = [_whole("normal", body_axes(q)[2] if n else np.zeros((0, 3))), _whole("diameter", D),
                  _whole("thickness", h), _whole("radius", R + r), _whole("velocity", v),
                  _whole("speed", np.linalg.norm(v, axis=1)), _whole("floe_id", np.arange(n), "<i4")]
    idx = "<i8" if n >= 2**31 else "<i4"
    _write_vtp(path, n, _whole("", x), point_data=point_data, nverts=n,
               verts=[_whole("connectivity", np.arange(n), idx), _whole("offsets", np.arange(1, n + 1), idx)])


def _structure_origin0(ds) -> np.ndarray:
    """Body origins (structure, 3) [m] at t = 0, where structure_vertices were recorded."""
    if "structure_origin" in ds and ds.sizes.get("sample", 0) and abs(float(ds["time"][0])) < 1e-12:
        return ds["structure_origin"][0].values
    if abs(float(ds["frame_time"][0])) < 1e-12:
        return ds["structure_position"][0].values
    raise ValueError("VTK export: neither the first sample nor the first frame is at t = 0, so the structures' "
                     "t = 0 pose is unknown")


def _write_structures(path: Path, ds, k: int, t: float, origin0, static) -> None:
    verts, vstruct, tri, pstruct, area, normal = static
    world = verts + (ds["structure_position"][k].values - origin0)[vstruct]
    ntri = len(tri)
    ns = written_count(ds["time"].values) if ds.sizes.get("sample", 0) else 0
    if ns:
        force = ds["panel_normal_force"][sample_holding(ds["time"].values[:ns], t)].values
    else:
        force = np.full(ntri, np.nan)
    pressure = np.divide(force, area, out=np.zeros(ntri), where=area > 0)
    idx = "<i8" if len(verts) >= 2**31 else "<i4"
    cell_data = [_whole("structure_id", pstruct, "<i4"), _whole("panel_area", area), _whole("panel_normal", normal),
                 _whole("panel_normal_force", force), _whole("panel_pressure", pressure)]
    _write_vtp(path, len(world), _whole("", world), point_data=[_whole("structure_id", vstruct, "<i4")],
               cell_data=cell_data, npolys=ntri,
               polys=[_whole("connectivity", tri.ravel(), idx), _whole("offsets", 3 * np.arange(1, ntri + 1), idx)])


def export_vtk(results_path, out_dir, sides: int = 16, frames=None) -> Path:
    """Write the frames of a results file as ParaView files in out_dir; returns the path of ``ilss.pvd``.

    sides = facets around each floe (at least 3); frames = frame indices (negative count from the end;
    default every complete frame). Each file's cell and point data are in SI units (m, m s-1, m2, N, Pa);
    ``panel_normal_force`` [N] is that of the sample whose interval holds the frame time (its mean over that
    interval; ilss.results.sample_holding), ``panel_pressure`` [Pa] = panel_normal_force / panel_area.
    """
    sides = int(sides)
    if sides < 3:
        raise ValueError(f"sides must be at least 3, got {sides}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ds = _open(results_path)
    try:
        times = ds["frame_time"].values.astype(float)
        nf = written_count(times)  # a file being written (or cut off) may end in an unfilled frame
        if frames is None:
            sel = list(range(nf))
        else:
            sel = sorted({range(nf)[int(k)] for k in frames})
        R = ds["core_radius"].values.astype(float)
        r = ds["dilation_radius"].values.astype(float)
        D = ds["diameter"].values.astype(float)
        h = ds["thickness"].values.astype(float)
        has_structures = "structure_vertices" in ds and ds.sizes.get("panel", 0) > 0
        if has_structures:
            static = (ds["structure_vertices"].values.astype(float),
                      ds["vertex_structure"].values.astype(np.int64),
                      ds["structure_triangles"].values.astype(np.int64),
                      ds["panel_structure"].values.astype(np.int64),
                      ds["panel_area"].values.astype(float),
                      ds["panel_normal"].values.astype(float))
            origin0 = _structure_origin0(ds)
        entries = []
        for k in sel:
            t = float(times[k])
            x = ds["position"][k].values.astype(float)
            q = ds["quaternion"][k].values.astype(float)
            v = ds["velocity"][k].values.astype(float)
            names = [f"floes_{k:05d}.vtp", f"floe_points_{k:05d}.vtp"]
            _write_floes(out / names[0], sides, x, q, v, R, r, D, h)
            _write_floe_points(out / names[1], x, q, v, R, r, D, h)
            if has_structures:
                names.append(f"structures_{k:05d}.vtp")
                _write_structures(out / names[2], ds, k, t, origin0, static)
            entries += [(t, part, name) for part, name in enumerate(names)]
    finally:
        if ds is not results_path:
            ds.close()
    lines = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "<Collection>"]
    lines += [f'<DataSet timestep="{t!r}" group="" part="{part}" file={quoteattr(name)}/>'
              for t, part, name in entries]
    lines += ["</Collection>", "</VTKFile>", ""]
    pvd = out / "ilss.pvd"
    pvd.write_text("\n".join(lines))
    return pvd
