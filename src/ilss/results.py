"""The results file: one NetCDF-4 (HDF5) file per run, appended while the run goes.

Readable with ``xarray.open_dataset(path)``. Dimensions: ``floe``, ``frame``
(3D snapshots at the frame interval), ``sample`` (time series at the series
interval), ``wall``, ``xyz`` and ``quat`` (w, x, y, z). Every variable carries
``units`` and ``long_name``; the global attribute ``scenario`` holds the
scenario as TOML text and ``status`` says whether the run completed.
"""

from __future__ import annotations

import time as wallclock
from pathlib import Path

import h5netcdf
import numpy as np

from . import __version__

# name: (dims, units, long name)
_STATIC = {
    "core_radius": (("floe",), "m", "centre disk radius R"),
    "dilation_radius": (("floe",), "m", "dilation (sphere) radius r = thickness/2"),
    "diameter": (("floe",), "m", "outer diameter D = 2(R + r)"),
    "thickness": (("floe",), "m", "floe thickness h = 2r"),
    "mass": (("floe",), "kg", "floe mass"),
}
_FRAME = {
    "frame_time": (("frame",), "s", "simulated time of the frame"),
    "position": (("frame", "floe", "xyz"), "m", "floe centre position"),
    "quaternion": (("frame", "floe", "quat"), "1", "orientation quaternion (w, x, y, z), normal = body z"),
    "velocity": (("frame", "floe", "xyz"), "m s-1", "floe centre velocity"),
    "angular_velocity": (("frame", "floe", "xyz"), "rad s-1", "floe angular velocity (world frame)"),
    "contact_force": (("frame", "floe", "xyz"), "N", "force of the contacts and bonds on the floe (last step)"),
}
_SERIES = {
    "time": (("sample",), "s", "simulated time"),
    "kinetic_energy": (("sample",), "J", "total kinetic energy (translation + rotation)"),
    "kinetic_energy_rotation": (("sample",), "J", "rotational kinetic energy"),
    "momentum": (("sample", "xyz"), "kg m s-1", "total linear momentum of the floes"),
    "contacts": (("sample",), "1", "number of floe-floe contacts"),
    "wall_contacts": (("sample",), "1", "number of floe-wall contacts"),
    "max_overlap_fraction": (("sample",), "1", "largest overlap delta/(r_i + r_j) since the previous sample "
                             "(walls and structures: delta/r; where ice crushes at a structure, its elastic part)"),
    "deep_contacts": (("sample",), "1", "floe-floe contacts whose centre disks intersect (too large dt or speed)"),
    "wall_force": (("sample", "wall", "xyz"), "N", "force of the ice on each wall, mean over the sample's interval"),
    "submerged_volume": (("sample",), "m3", "total submerged ice volume"),
}
# with bonds (level ice, bonded floes)
_BOND_STATIC = {
    "bond_floes": (("bond", "end"), "1", "the two floes (elements) a bond joins"),
}
_BOND_FRAME = {
    "cluster": (("frame", "floe"), "1", "floe (cluster) id: connected component of the intact bonds"),
    "bond_intact": (("frame", "bond"), "1", "1 while the bond holds, 0 once broken"),
}
#: how each bond broke, as of the last frame (rewritten at every frame)
_BOND_FAILURE = {
    "bond_failure_time": (("bond",), "s", "simulated time at which the bond broke (NaN while intact)"),
    "bond_failure_stress": (("bond", "bond_stress"), "Pa",
                            "the bond's stresses when it broke: N/A (tension positive), the out-of-plane bending "
                            "stress as judged (the plate stress along the bond), |M_z|/W_z (in-plane bending), tau "
                            "(shear and twist); NaN while intact"),
}
_BOND_SERIES = {
    "broken_bonds": (("sample",), "1", "bonds broken since the start"),
    "clusters": (("sample",), "1", "number of floes (connected components of intact bonds, single elements too)"),
}
_INTEGER = {"bond_floes", "cluster", "bond_intact", "broken_bonds", "clusters"}
#: the writer takes no HDF5 file lock, so that a reader (xarray.open_dataset) can open the file mid-run
_WRITE = {"locking": False}
#: a complete, consistent file on disk at least this often while a run writes [s of wall time]
SYNC_EVERY_S = 5.0
#: per-panel series: large and sparse, so stored compressed
_COMPRESSED = {"panel_normal_force"}
# with structures
_STRUCTURE_STATIC = {
    "structure_vertices": (("vertex", "xyz"), "m", "structure mesh vertices at t = 0 (world frame)"),
    "vertex_structure": (("vertex",), "1", "structure index of each vertex"),
    "structure_triangles": (("panel", "corner"), "1", "vertex indices of each panel (triangle), outward normal"),
    "panel_structure": (("panel",), "1", "structure index of each panel"),
    "panel_area": (("panel",), "m2", "panel area"),
    "panel_normal": (("panel", "xyz"), "1", "outward unit normal of each panel"),
    "structure_reference_point": (("structure", "xyz"), "m", "moment reference point at t = 0 (world frame)"),
    "structure_heading": (("structure",), "degree", "heading of the body x axis from +x towards +y"),
    "structure_load_axis": (("structure", "xyz"), "1",
                            "unit vector along which the ice load is reported: -heading for a body moving ahead, "
                            "heading for one going astern, the ice's horizontal velocity for a fixed one (attribute "
                            "structure_load_along names it)"),
}
_STRUCTURE_FRAME = {
    "structure_position": (("frame", "structure", "xyz"), "m", "body origin (world frame)"),
    "structure_quaternion": (("frame", "structure", "quat"), "1", "body orientation quaternion (w, x, y, z)"),
}
_STRUCTURE_SERIES = {
    "structure_force": (("sample", "structure", "xyz"), "N", "ice force on the structure, mean over the interval"),
    "structure_moment": (("sample", "structure", "xyz"), "N m",
                         "ice moment about the reference point, mean over the interval"),
    "structure_force_peak": (("sample", "structure", "xyz"), "N",
                             "ice force component of largest magnitude within the interval"),
    "structure_force_peak_along": (("sample", "structure"), "N",
                                   "largest ice force along structure_load_axis within the interval"),
    "structure_contacts": (("sample", "structure"), "1", "floe-structure contacts, mean over the interval"),
    "structure_speed": (("sample", "structure"), "m s-1", "speed along the heading"),
    "structure_origin": (("sample", "structure", "xyz"), "m", "body origin (world frame)"),
    "panel_normal_force": (("sample", "panel"), "N", "normal ice force on each panel, mean over the interval"),
}


#: times at or above this are taken as HDF5 fill values, not data [s]
FILL_TIME_S = 1e30


def written_count(t) -> int:
    """How many leading entries of a time column are written (finite, increasing, not a fill value); a file being
    written may hold an entry not yet filled at its end."""
    t = np.asarray(t, dtype=float)
    bad = ~np.isfinite(t) | (np.abs(t) >= FILL_TIME_S)
    bad[1:] |= t[1:] <= t[:-1]
    return int(np.argmax(bad)) if bad.any() else len(t)


def median_interval(times, default: float) -> float:
    """The median interval between successive times [s]; default with fewer than two of them."""
    times = np.asarray(times, dtype=float)
    return float(np.median(np.diff(times))) if len(times) > 1 else float(default)


def sample_holding(sample_times, t: float) -> int:
    """Index s of the sample whose interval (t_{s-1}, t_s] holds time t [s] (its values, the panel forces among them,
    are the means over that interval): the first sample at or after t, to round-off; the last one for a t after it."""
    times = np.asarray(sample_times, dtype=float)
    slack = 1e-9 * max(1.0, abs(float(t)))
    return int(min(np.searchsorted(times, float(t) - slack, side="left"), len(times) - 1))


def open_h5(path):
    """h5py.File(path, "r") without HDF5's file locking, so that a file a run is still writing opens; where this
    process already has the file open with locking (xarray's default), with it (HDF5 refuses a second flag)."""
    import h5py

    try:
        return h5py.File(path, "r", locking=False)
    except OSError as err:
        if "locking flag" not in str(err):
            raise
        return h5py.File(path, "r")


def check_results_file(path, frames: bool = True) -> Path:
    """``path`` if it is a results file written by ``ilss run`` (HDF5 with the run's scenario attribute, samples and,
    if ``frames``, frames); otherwise an error naming it: missing, truncated, not HDF5, or another program's NetCDF
    file."""
    from .scenario import ScenarioError

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such results file")
    expected = "expected a results.nc written by 'ilss run'"
    try:
        with open_h5(path) as f:
            ok = "scenario" in f.attrs and "time" in f and ("frame_time" in f or not frames)
    except OSError as err:
        raise ScenarioError(f"{path}: unreadable ({err}); {expected}") from err
    if not ok:
        raise ScenarioError(f"{path}: not an ILSS-DEM results file (no scenario attribute, samples"
                            f"{' or frames' if frames else ''}); {expected}")
    return path


class ResultsFile:
    """Writer of one run's results; frames and samples are appended and flushed as they come."""

    def __init__(self, path: str | Path, sim, resume: tuple[int, int] | None = None) -> None:
        """A new file, or with resume = (samples, frames) the existing one cut back to that many and reopened."""
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if resume is not None:
            self._reopen(*resume, sim)
            return
        self._f = h5netcdf.File(self.path, "w", **_WRITE)
        f = self._f
        n = sim.n
        st = sim.structures
        f.dimensions.update({"floe": n, "xyz": 3, "quat": 4, "wall": sim.n_walls, "frame": None,
                             "sample": None})
        variables = {**_STATIC, **_FRAME, **_SERIES}
        if st.n:
            f.dimensions.update({"structure": st.n, "panel": st.ntri, "vertex": len(st.vertices0), "corner": 3})
            variables.update({**_STRUCTURE_STATIC, **_STRUCTURE_FRAME, **_STRUCTURE_SERIES})
        bonds = sim.bonds
        if bonds is not None:
            f.dimensions.update({"bond": bonds.n, "end": 2, "bond_stress": 4})
            variables.update({**_BOND_STATIC, **_BOND_FAILURE, **_BOND_FRAME, **_BOND_SERIES})
        f.attrs.update({
            "title": f"ILSS-DEM results: {sim.scenario.name}",
            "Conventions": "CF-1.10",
            "source": f"ilss-dem {__version__}",
            "scenario": sim.scenario.to_toml(),
            "time_step_s": sim.dt,
            "status": "running",
            "structure_names": ",".join(b.name for b in st.bodies),
            "structure_load_along": ",".join(st.load_along),
            "floes_removed_at_structures": sim.removed,
        })
        self._create(variables)
        f["core_radius"][:] = sim.R
        f["dilation_radius"][:] = sim.r
        f["diameter"][:] = 2 * (sim.R + sim.r)
        f["thickness"][:] = 2 * sim.r
        f["mass"][:] = sim.m
        if st.n:
            f["structure_vertices"][:] = st.vertices0
            f["vertex_structure"][:] = np.repeat(np.arange(st.n), [len(b.mesh.vertices) for b in st.bodies])
            f["structure_triangles"][:] = st.tri_vid
            f["panel_structure"][:] = st.tri_body
            f["panel_area"][:] = st.area
            f["panel_normal"][:] = st.tri_n
            f["structure_reference_point"][:] = st.ref0
            f["structure_heading"][:] = [b.heading_deg for b in st.bodies]
            f["structure_load_axis"][:] = st.load_axis
        if bonds is not None:
            f["bond_floes"][:] = np.column_stack([bonds.bi, bonds.bj])
        self.frames = 0
        self.samples = 0
        self.sync()

    def _create(self, variables: dict) -> None:
        """Create the variables {name: (dimensions, units, long name)} in the open file."""
        f = self._f
        for name, (dims, units, long) in variables.items():
            shape = tuple(f.dimensions[d].size or 1 for d in dims)
            # frames: one per chunk; samples: 1024 per chunk (not one HDF5 chunk per number)
            chunks = tuple((1 if d == "frame" else 1024) if f.dimensions[d].isunlimited() else max(s, 1)
                           for d, s in zip(dims, shape))
            extra = {}
            if name in _COMPRESSED:
                # mostly zeros (panels without ice): small chunks, compressed as they are written
                chunks = (16,) + chunks[1:]
                extra = {"compression": "gzip", "compression_opts": 4, "shuffle": True}
            series = "frame" in dims or "sample" in dims
            if name in ("time", "frame_time"):  # an entry not yet written reads as NaN (not 0, a real time)
                extra["fillvalue"] = np.nan
            var = f.create_variable(name, dims, "i4" if name in _INTEGER else "f8",
                                    chunks=chunks if series else None, **extra)
            var.attrs["units"] = units
            var.attrs["long_name"] = long

    def _reopen(self, samples: int, frames: int, sim) -> None:
        """Append mode: drop what was written after the checkpoint (it will be written again); add what a file of an
        older build lacks."""
        if not self.path.exists():
            raise FileNotFoundError(f"{self.path}: the results file to resume is missing")
        self._f = h5netcdf.File(self.path, "a", **_WRITE)
        if self._f.dimensions["sample"].size < samples or self._f.dimensions["frame"].size < frames:
            raise ValueError(f"{self.path} holds fewer samples/frames than the checkpoint says were written")
        self._f.resize_dimension("sample", samples)
        self._f.resize_dimension("frame", frames)
        if "bond" in self._f.dimensions and "bond_failure_time" not in self._f.variables:
            # written by a build before the bonds' failure record: add it (the next frame fills it)
            if "bond_stress" not in self._f.dimensions:
                self._f.dimensions["bond_stress"] = 4
            self._create(_BOND_FAILURE)
            self._f["bond_failure_time"][:] = np.nan
            self._f["bond_failure_stress"][:] = np.nan
        if "structure" in self._f.dimensions and "structure_force_peak_along" not in self._f.variables:
            # written by a build before the peak along the load axis: add it, NaN for the samples it did not keep
            self._create({k: _STRUCTURE_STATIC[k] for k in ("structure_load_axis",)}
                         | {k: _STRUCTURE_SERIES[k] for k in ("structure_force_peak_along",)})
            self._f["structure_load_axis"][:] = sim.structures.load_axis
            self._f["structure_force_peak_along"][:] = np.nan
            self._f.attrs["structure_load_along"] = ",".join(sim.structures.load_along)
        self._f.attrs["status"] = "running"
        self.samples, self.frames = samples, frames
        self.sync()

    def sync(self) -> None:
        """Close and reopen the file, so that it is complete and consistent on disk (a flush is not enough
        for HDF5: a copy taken after a flush may not open)."""
        self._f.close()
        self._f = h5netcdf.File(self.path, "a", **_WRITE)
        self._synced = wallclock.monotonic()

    def set_attrs(self, **attrs) -> None:
        """Add global attributes to the file (e.g. origin = "ilss demo NAME")."""
        self._f.attrs.update(attrs)

    def write_frame(self, sim) -> None:
        """Append the current 3D state as one frame."""
        f = self._f
        k = self.frames
        f.resize_dimension("frame", k + 1)
        f["position"][k] = sim.x
        f["quaternion"][k] = sim.q
        f["velocity"][k] = sim.v
        f["angular_velocity"][k] = sim.w
        f["contact_force"][k] = sim.contact_forces()
        if sim.bonds is not None:
            f["cluster"][k] = sim.bonds.clusters(sim.n)[1]
            f["bond_intact"][k] = sim.bonds.intact
            f["bond_failure_time"][:] = sim.bonds.failed_at[:, 0]
            f["bond_failure_stress"][:] = sim.bonds.failed_at[:, 1:]
        st = sim.structures
        if st.n:
            f["structure_position"][k] = st.position + st.disp
            half = np.radians([b.heading_deg for b in st.bodies]) / 2
            f["structure_quaternion"][k] = np.column_stack([np.cos(half), 0 * half, 0 * half, np.sin(half)])
        f["frame_time"][k] = sim.time  # last: a frame with a time is complete
        self.frames += 1
        f.flush()

    def write_sample(self, sim, loads=None, walls=None) -> None:
        """Append one time-series sample (energies, contacts, wall forces, structure loads).

        loads = (mean load (B, 7), mean panel force (T,), peak force (B, 3), peak load along the load axis (B,)) over
        the interval (StructureSet.take_interval); walls = the mean force on each wall (W, 3) over it
        (Simulation.take_wall_interval).
        """
        f = self._f
        k = self.samples
        f.resize_dimension("sample", k + 1)
        et, er = sim.kinetic_energy()
        f["kinetic_energy"][k] = et + er
        f["kinetic_energy_rotation"][k] = er
        f["momentum"][k] = sim.momentum()
        f["contacts"][k] = sim.contacts
        f["wall_contacts"][k] = sim.wall_contacts
        f["max_overlap_fraction"][k] = sim.max_overlap_fraction
        f["deep_contacts"][k] = sim.deep_contacts
        if walls is not None:
            f["wall_force"][k] = walls
        f["submerged_volume"][k] = float(np.sum(sim.vsub))
        if sim.bonds is not None:
            f["broken_bonds"][k] = sim.bonds.broken_total
            f["clusters"][k] = sim.bonds.clusters(sim.n)[0]
        st = sim.structures
        if st.n and loads is not None:
            mean, panel, peak, peak_along = loads
            f["structure_force"][k] = mean[:, :3]
            f["structure_moment"][k] = mean[:, 3:6]
            f["structure_force_peak"][k] = peak
            f["structure_force_peak_along"][k] = peak_along
            f["structure_contacts"][k] = mean[:, 6]
            f["structure_speed"][k] = st.speed
            f["structure_origin"][k] = st.position + st.disp
            f["panel_normal_force"][k] = panel
        f["time"][k] = sim.time  # last: a sample with a time is complete
        self.samples += 1
        if wallclock.monotonic() - self._synced > SYNC_EVERY_S:
            self.sync()
        else:
            f.flush()

    @property
    def is_open(self) -> bool:
        """Whether the file is still open for writing."""
        return self._f is not None

    def close(self, status: str = "complete") -> None:
        """Record the run's status and close the file (everything written stays)."""
        if self._f is None:
            return
        self._f.attrs["status"] = status
        self._f.close()
        self._f = None
