"""What the viewer shows, read from a results file (NetCDF-4) or a 3DA ANIMATION text file.

:class:`Animation` is the one object the 3D scene, the window and the exporters read: floe sizes, the
frame times, one :class:`Frame` at a time (read on demand, so a 100k-floe run with many frames is not
held in memory), the structure meshes with their offset per frame, the static boundaries (domain box,
walls), the ice load time series and the ice pressure on the structures' panels. Lengths are in m,
velocities in m/s, forces in N, pressures in Pa, times in s (``time_unit == "step"`` for a 3DA file,
which carries step numbers but no time step).

A results file may still be growing (a run writes it and makes it consistent on disk every few seconds);
:meth:`Animation.refresh` reopens it and picks up the new frames.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import numpy as np

from ..results import sample_holding
from . import boundaries

#: the first bytes of every HDF5 (NetCDF-4) file
_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
#: quantities every animation can colour by; 'force' and 'cluster' come with the data that has them
BASE_QUANTITIES = ("speed", "diameter", "thickness")
#: at most this many frames (evenly spaced) are read to find the range of a per-frame quantity
RANGE_SAMPLE_FRAMES = 64
#: rows (samples) of the panel pressures read at a time for the running peak and the range; the running peak is
#: kept at every multiple of it, so that going back reads less than one chunk
PRESSURE_CHUNK = 256
#: the pressure ranges top out at this percentile of the loaded panels' pressures (over RANGE_SAMPLE_FRAMES evenly
#: spaced samples) or of their peaks over the run, so that one impact on a small panel does not wash out the rest
PRESSURE_RANGE_PERCENTILE = 99.0


@dataclass(frozen=True, eq=False)
class StructureMesh:
    """One rigid structure: its name, triangle mesh vertices (V, 3) [m] at frame 0 and triangles (T, 3)."""

    name: str
    vertices: np.ndarray
    triangles: np.ndarray


@dataclass(eq=False)
class Frame:
    """One 3D snapshot.

    time [s] (or step number, see Animation.time_unit); position (n, 3) [m]; quaternion (n, 4) (w, x, y, z),
    the disk normal is the body z axis; velocity (n, 3) [m/s]; force (n, 3) [N] the contact force on each
    floe, or None when the data has none; cluster (n,) int the bonded-ice cluster id, or None;
    structure_offset (S, 3) [m] the translation of each structure since frame 0; ids (n,) int the
    animation floe index of each row (0..n-1 in order for a results file; a 3DA frame may hold a subset).
    """

    time: float
    position: np.ndarray
    quaternion: np.ndarray
    velocity: np.ndarray
    force: np.ndarray | None
    cluster: np.ndarray | None
    structure_offset: np.ndarray
    ids: np.ndarray

    @property
    def speed(self) -> np.ndarray:
        """|velocity| (n,) [m/s]."""
        return np.linalg.norm(self.velocity, axis=1)


class FrameSource(Protocol):
    """Where an Animation's frames come from."""

    def read(self, k: int) -> Frame:
        """Frame k (0 <= k < n_frames)."""

    def reload(self) -> Animation | None:
        """The data as it is now (a growing file), or None when it cannot grow."""

    def close(self) -> None:
        """Release the file."""

    def pressure_rows(self, a: int, b: int) -> np.ndarray:
        """Ice pressure (b - a, P) [Pa] on every panel at samples a..b-1 (only sources of animations that have
        pressure_times): the panels of structure 0, then 1, ..., each in its triangles' order."""

    def structure_offset(self, k: int) -> np.ndarray:
        """The structures' translation (S, 3) [m] since frame 0 at frame k, without reading the floes."""


@dataclass
class _Memory:
    """Frames held in memory, as (F, N, ...) arrays."""

    times: np.ndarray
    position: np.ndarray
    quaternion: np.ndarray
    velocity: np.ndarray
    force: np.ndarray | None
    cluster: np.ndarray | None
    offsets: np.ndarray
    pressure: np.ndarray | None = None

    def read(self, k: int) -> Frame:
        return Frame(time=float(self.times[k]), position=self.position[k], quaternion=self.quaternion[k],
                     velocity=self.velocity[k], force=None if self.force is None else self.force[k],
                     cluster=None if self.cluster is None else self.cluster[k],
                     structure_offset=self.offsets[k], ids=np.arange(self.position.shape[1]))

    def reload(self) -> None:
        return None

    def close(self) -> None:
        pass

    def pressure_rows(self, a: int, b: int) -> np.ndarray:
        return self.pressure[a:b]

    def structure_offset(self, k: int) -> np.ndarray:
        return self.offsets[k]


@dataclass(eq=False)
class Animation:
    """A run to view: floe sizes, frames on demand, structures, static boundaries and loads.

    Build one with :meth:`open` (a file), or :meth:`from_arrays` (in memory). Floe arrays are (N,):
    ``radius`` the core disk radius R [m], ``thickness`` h = 2r [m], ``diameter`` D = 2(R + r) [m].
    ``domain`` = (xmin, xmax, ymin, ymax, zmin, zmax) [m]; ``walls`` = [(point (3,), unit normal (3,))];
    ``plates`` = polygons (k, 3) [m] to draw for the static boundaries (the walls clipped to the domain, or
    a 3DA file's rplates); ``lines`` = segments (2, 3) [m] (a 3DA file's static lines); ``loads`` maps a
    structure name to (time (S,) [s], force (S, 3) [N]); ``pressure_times`` (S,) [s] are the times of the panel
    pressure samples (None: the data has none), each the mean over the interval that ends then.
    """

    times: np.ndarray
    radius: np.ndarray
    thickness: np.ndarray
    diameter: np.ndarray
    source: FrameSource
    structures: list[StructureMesh] = field(default_factory=list)
    domain: tuple[float, float, float, float, float, float] | None = None
    walls: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)
    plates: list[np.ndarray] = field(default_factory=list)
    lines: list[np.ndarray] = field(default_factory=list)
    loads: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    has_force: bool = False
    has_cluster: bool = False
    pressure_times: np.ndarray | None = None
    path: Path | None = None
    time_unit: str = "s"
    _ranges: dict[str, tuple[float, float]] = field(default_factory=dict, repr=False)
    _peak: tuple[int, np.ndarray] | None = field(default=None, repr=False)
    _peak_marks: dict[int, np.ndarray] = field(default_factory=dict, repr=False)

    # -- building ------------------------------------------------------------------------------------
    @classmethod
    def open(cls, path) -> Animation:
        """A results file (recognised by its HDF5 signature) or a 3DA ANIMATION text file."""
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no such file")
        with path.open("rb") as fh:
            head = fh.read(8)
        if head == _HDF5_SIGNATURE:
            from .results_source import open_results

            return open_results(path)
        from .threeda_source import open_3da

        return open_3da(path)

    @classmethod
    def from_arrays(cls, times, position, quaternion, velocity, radius, thickness, force=None, cluster=None,
                    domain=None, structures=(), structure_offset=None, loads=None, pressure=None,
                    pressure_times=None) -> Animation:
        """An animation held in memory: position, velocity (F, N, 3) [m, m/s], quaternion (F, N, 4) (w, x, y, z),
        radius R and thickness h (N,) [m], optional force (F, N, 3) [N], cluster (F, N) int, structure_offset
        (F, S, 3) [m] for the StructureMesh list ``structures``, pressure (K, P) [Pa] on the structures' panels
        (in the order of Source.pressure_rows) at pressure_times (K,) [s] (default: the frame times). domain
        defaults to the floes' bounding box."""
        position = np.asarray(position, dtype=float)
        nf, n = position.shape[:2]
        radius = np.asarray(radius, dtype=float)
        thickness = np.asarray(thickness, dtype=float)
        structures = list(structures)
        offsets = (np.zeros((nf, len(structures), 3)) if structure_offset is None
                   else np.asarray(structure_offset, dtype=float))
        times = np.asarray(times, dtype=float)
        source = _Memory(times, position, np.asarray(quaternion, dtype=float), np.asarray(velocity, dtype=float),
                         None if force is None else np.asarray(force, dtype=float),
                         None if cluster is None else np.asarray(cluster), offsets,
                         None if pressure is None else np.asarray(pressure, dtype=float))
        if pressure is not None:
            pressure_times = times if pressure_times is None else np.asarray(pressure_times, dtype=float)

        if domain is None:
            reach = float(np.max(radius + thickness / 2)) if n else 0.0
            lo = position.reshape(-1, 3).min(axis=0) - reach if n else np.zeros(3)
            hi = position.reshape(-1, 3).max(axis=0) + reach if n else np.ones(3)
            domain = (lo[0], hi[0], lo[1], hi[1], lo[2], hi[2])
        return cls(times=times, radius=radius, thickness=thickness, diameter=2 * radius + thickness, source=source,
                   structures=structures, domain=tuple(float(v) for v in domain), loads=dict(loads or {}),
                   has_force=force is not None, has_cluster=cluster is not None,
                   pressure_times=None if pressure is None else pressure_times)

    # -- reading -------------------------------------------------------------------------------------
    @property
    def n_frames(self) -> int:
        """Complete frames available now."""
        return len(self.times)

    @property
    def n_floes(self) -> int:
        return len(self.radius)

    def frame(self, k: int) -> Frame:
        """Frame k (negative counts from the end)."""
        n = self.n_frames
        if not -n <= k < n:
            raise IndexError(f"frame {k} out of range: the animation has {n} frames")
        return self.source.read(k % n)

    def nearest_frame(self, t: float) -> int:
        """Index of the frame whose time is nearest t (the first of two equally near)."""
        if not self.n_frames:
            raise IndexError("the animation has no frames")
        return int(np.argmin(np.abs(self.times - float(t))))

    def refresh(self) -> bool:
        """Re-read a growing file; True when it now has more frames (or new load samples) than before."""
        new = self.source.reload()
        if new is None:
            return False
        grown = new.n_frames > self.n_frames or _samples(new) > _samples(self)
        if grown:
            old, peak, marks, times = self.source, self._peak, self._peak_marks, self.pressure_times
            for name in self.__dataclass_fields__:
                setattr(self, name, getattr(new, name))
            self._ranges = {}
            same = (times is not None and self.pressure_times is not None and len(self.pressure_times) >= len(times)
                    and np.array_equal(self.pressure_times[:len(times)], times))
            if same:  # the samples they were taken over are still there, unchanged (not a file written anew)
                self._peak, self._peak_marks = peak, marks
            old.close()
        else:
            new.close()
        return grown

    def close(self) -> None:
        """Release the file (frames can no longer be read)."""
        self.source.close()

    def __enter__(self) -> Animation:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def quantities(self) -> list[str]:
        """The quantities the floes can be coloured by with this data."""
        return list(BASE_QUANTITIES) + ["force"] * self.has_force + ["cluster"] * self.has_cluster

    def values(self, frame: Frame, quantity: str) -> np.ndarray:
        """Per-row values (n,) of a quantity in a frame: speed [m/s], diameter, thickness [m], force |F| [N],
        cluster id."""
        if quantity == "speed":
            return frame.speed
        if quantity == "diameter":
            return self.diameter[frame.ids]
        if quantity == "thickness":
            return self.thickness[frame.ids]
        if quantity == "force":
            if frame.force is None:
                raise ValueError("this data has no contact forces")
            return np.linalg.norm(frame.force, axis=1)
        if quantity == "cluster":
            if frame.cluster is None:
                raise ValueError("this data has no cluster ids")
            return frame.cluster.astype(float)
        raise ValueError(f"unknown quantity {quantity!r}; expected one of {', '.join(self.quantities())}")

    def moving_structures(self) -> list[int]:
        """The structures whose offset at the last frame differs from the first's (those that move)."""
        if self.n_frames < 2 or not self.structures:
            return []
        travel = np.abs(self.source.structure_offset(self.n_frames - 1) - self.source.structure_offset(0)).max(axis=1)
        return [int(b) for b in np.flatnonzero(travel > 1e-9)]

    @property
    def has_pressure(self) -> bool:
        """Whether the data has ice pressures on structure panels."""
        return self.pressure_times is not None and len(self.pressure_times) > 0 and bool(self.structures)

    def pressure(self, k: int, peak: bool = False) -> np.ndarray:
        """Ice pressure (P,) [Pa] on every panel at frame k (the order of FrameSource.pressure_rows): the mean over
        the load interval that holds the frame's time (ilss.results.sample_holding, as the VTK export), or with
        peak the largest of those means up to it."""
        if not self.has_pressure:
            raise ValueError("this data has no panel pressures")
        s = sample_holding(self.pressure_times, self.times[range(self.n_frames)[k]])
        return self._peak_to(s) if peak else self.source.pressure_rows(s, s + 1)[0]

    def _peak_to(self, s: int) -> np.ndarray:
        """The largest pressure (P,) [Pa] of each panel over samples 0..s (NaN ignored): carried on from the last
        call or from the running peak kept at each multiple of PRESSURE_CHUNK, whichever is later and not past s,
        so that playing forward reads each sample once and going back less than a chunk."""
        done, peak = max(((m, p) for m, p in self._peak_marks.items() if m <= s), default=(-1, None),
                         key=lambda mark: mark[0])
        if self._peak is not None and done <= self._peak[0] <= s:
            done, peak = self._peak
        a = done + 1
        while a <= s:
            b = min((a // PRESSURE_CHUNK + 1) * PRESSURE_CHUNK, s + 1)
            most = np.fmax.reduce(self.source.pressure_rows(a, b), axis=0)
            peak = most if peak is None else np.fmax(peak, most)
            if b % PRESSURE_CHUNK == 0:
                self._peak_marks[b - 1] = peak
            a = b
        self._peak = (s, peak)
        return peak

    def pressure_range(self, peak: bool = False) -> tuple[float, float]:
        """(0, the PRESSURE_RANGE_PERCENTILE-th percentile of the loaded panels' pressures) [Pa]: of their values in
        RANGE_SAMPLE_FRAMES evenly spaced samples, or with peak of their peaks over the run; (0, 1) with no load."""
        key = "peak pressure" if peak else "pressure"
        if key not in self._ranges:
            n = len(self.pressure_times)
            if peak:
                values = self._peak_to(n - 1)
            else:
                ks = np.unique(np.linspace(0, n - 1, min(n, RANGE_SAMPLE_FRAMES)).round().astype(int))
                values = np.concatenate([self.source.pressure_rows(int(k), int(k) + 1)[0] for k in ks])
            loaded = values[np.isfinite(values) & (values > 0)]
            top = float(np.percentile(loaded, PRESSURE_RANGE_PERCENTILE)) if len(loaded) else 1.0
            self._ranges[key] = (0.0, top)
        return self._ranges[key]

    def quantity_range(self, quantity: str) -> tuple[float, float]:
        """(min, max) of a quantity over the data: all floes for sizes, and for per-frame quantities over all
        frames (at most RANGE_SAMPLE_FRAMES evenly spaced ones for long runs). (0, 1) when there is no data."""
        if quantity in self._ranges:
            return self._ranges[quantity]
        if quantity in ("diameter", "thickness"):
            data = [getattr(self, quantity)]
        else:
            count = min(self.n_frames, RANGE_SAMPLE_FRAMES)
            ks = np.unique(np.linspace(0, self.n_frames - 1, count).round().astype(int)) if count else []
            data = [self.values(self.frame(int(k)), quantity) for k in ks]
        data = [d[np.isfinite(d)] for d in data if len(d)]
        data = [d for d in data if len(d)]
        rng = (float(min(d.min() for d in data)), float(max(d.max() for d in data))) if data else (0.0, 1.0)
        self._ranges[quantity] = rng
        return rng


def _samples(animation: Animation) -> int:
    """Number of load samples (the longest series)."""
    return max((len(t) for t, _ in animation.loads.values()), default=0)


def wall_plates(domain, walls) -> list[np.ndarray]:
    """Each wall plane clipped to the domain box, as a polygon (k, 3) [m] (walls that miss the box are left out)."""
    plates = [boundaries.plane_in_box(point, normal, domain) for point, normal in walls]
    return [p for p in plates if len(p) >= 3]
