"""An :class:`~ilss.viewer.data.Animation` from a results file (see :mod:`ilss.results` for its variables).

The file is read with h5py, without HDF5 file locking, so it opens while a run still writes it. Only
complete frames and samples count: the writer stores a frame's time last, so a frame is complete when its
time is finite and later than the one before. Optional per-frame variables used when present:
``contact_force`` (frame, floe, xyz) [N], ``cluster`` (frame, floe), the bonded-ice cluster id, and
``panel_normal_force`` (sample, panel) [N], which over ``panel_area`` gives the ice pressure on the structures.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from ..results import check_results_file, open_h5, written_count
from .data import Animation, Frame, StructureMesh, wall_plates


def _text(value) -> str:
    return value.decode("utf-8") if isinstance(value, bytes) else str(value)


class ResultsSource:
    """Frames of a results file, read on demand from an open (lock-free) handle."""

    def __init__(self, path: Path, n_frames: int, n_structures: int, origin0: np.ndarray,
                 panels: np.ndarray | None = None, area: np.ndarray | None = None) -> None:
        """panels: the file's panel indices in the order of the structures' triangles; area: their areas [m^2]."""
        self.path = path
        self.n_frames = n_frames
        self.n_structures = n_structures
        self.origin0 = origin0
        self.panels = panels
        self.area = area
        self._f: h5py.File | None = None

    def _file(self) -> h5py.File:
        if self._f is None:
            self._f = open_h5(self.path)
        return self._f

    def _with_file(self, read):
        """read(file), again on a reopened file if it fails (the writer changed the file under an open handle)."""
        try:
            return read(self._file())
        except (OSError, KeyError, ValueError, RuntimeError):
            self.close()
            return read(self._file())

    def read(self, k: int) -> Frame:
        return self._with_file(lambda f: self._read(f, k))

    def structure_offset(self, k: int) -> np.ndarray:
        if not self.n_structures:
            return np.zeros((0, 3))
        return self._with_file(lambda f: f["structure_position"][k] - self.origin0)

    def _read(self, f: h5py.File, k: int) -> Frame:
        offset = (f["structure_position"][k] - self.origin0 if self.n_structures else np.zeros((0, 3)))
        pos = f["position"][k]
        return Frame(time=float(f["frame_time"][k]), position=pos, quaternion=f["quaternion"][k],
                     velocity=f["velocity"][k],
                     force=f["contact_force"][k] if "contact_force" in f else None,
                     cluster=f["cluster"][k].astype(np.int64) if "cluster" in f else None,
                     structure_offset=offset, ids=np.arange(len(pos)))

    def pressure_rows(self, a: int, b: int) -> np.ndarray:
        force = self._with_file(lambda f: f["panel_normal_force"][a:b])[:, self.panels]
        return np.divide(force, self.area, out=np.zeros_like(force), where=self.area > 0)

    def reload(self) -> Animation:
        return open_results(self.path)

    def close(self) -> None:
        if self._f is not None:
            self._f.close()
            self._f = None


def _panel_order(f: h5py.File, n_structures: int) -> np.ndarray:
    """The file's panel indices, structure by structure, in the order of each one's triangles (as _structures)."""
    ps = f["panel_structure"][:].astype(np.int64)
    return np.concatenate([np.flatnonzero(ps == b) for b in range(n_structures)])


def _structures(f: h5py.File) -> list[StructureMesh]:
    """Each structure's own vertices and triangles (indices into its vertices)."""
    if "structure_vertices" not in f:
        return []
    names = _text(f.attrs.get("structure_names", "")).split(",")
    verts = f["structure_vertices"][:]
    vs = f["vertex_structure"][:].astype(np.int64)
    tri = f["structure_triangles"][:].astype(np.int64)
    ps = f["panel_structure"][:].astype(np.int64)
    out = []
    for b in range(f["structure"].shape[0]):  # the dimension's scale: one entry per structure
        local = np.full(len(verts), -1)
        mine = np.flatnonzero(vs == b)
        local[mine] = np.arange(len(mine))
        out.append(StructureMesh(name=names[b] if b < len(names) and names[b] else f"structure {b}",
                                 vertices=verts[mine], triangles=local[tri[ps == b]]))
    return out


def _origin0(f: h5py.File, n_samples: int, n_frames: int) -> np.ndarray:
    """Body origins (S, 3) [m] at t = 0, the pose of structure_vertices: the first sample's or first frame's
    origin when that is at t = 0, else the first frame's (the best there is)."""
    if n_samples and "structure_origin" in f and abs(float(f["time"][0])) < 1e-12:
        return f["structure_origin"][0]
    return f["structure_position"][0] if n_frames else np.zeros((0, 3))


def open_results(path) -> Animation:
    """The run in a results file, as far as it is written."""
    from ..scenario import parse_scenario

    path = check_results_file(path)
    with open_h5(path) as f:
        nf = written_count(f["frame_time"][:])
        ns = written_count(f["time"][:]) if "time" in f else 0
        R = f["core_radius"][:]
        h = f["thickness"][:]
        D = f["diameter"][:]
        structures = _structures(f)
        origin0 = _origin0(f, ns, nf) if structures else np.zeros((0, 3))
        loads, pressure_times, panels, area = {}, None, None, None
        if structures and "panel_normal_force" in f and ns:
            pressure_times = f["time"][:ns]
            panels = _panel_order(f, len(structures))
            area = f["panel_area"][:][panels]
        if structures and "structure_force" in f:
            t = f["time"][:ns]
            force = f["structure_force"][:ns]
            loads = {s.name: (t, force[:, b]) for b, s in enumerate(structures)}
        times = f["frame_time"][:nf]
        has_force, has_cluster = "contact_force" in f, "cluster" in f
        sc = parse_scenario(_text(f.attrs["scenario"]), source=f"{path} (attribute scenario)")
    d = sc.domain
    domain = (d.x_min, d.x_max, d.y_min, d.y_max, d.z_min, d.z_max)
    walls = [(np.asarray(w.point, float), np.asarray(w.normal, float) / np.linalg.norm(w.normal)) for w in d.walls]
    return Animation(times=times, radius=R, thickness=h, diameter=D,
                     source=ResultsSource(path, nf, len(structures), origin0, panels, area), structures=structures,
                     domain=domain, walls=walls, plates=wall_plates(domain, walls), loads=loads,
                     has_force=has_force, has_cluster=has_cluster, pressure_times=pressure_times, path=path)
