"""Ice breaking in a level-ice run: the bonds broken and the pieces that come off the sheet.

The sheet is followed from frame to frame: at the window's first frame it is the largest cluster of elements
joined by intact bonds; in each later frame it is the largest cluster among the elements that were in the sheet
the frame before (bonds never heal, so clusters only split). Every other cluster made wholly of the previous
frame's sheet elements is a piece freed in that frame interval; a piece that splits further, or one made of
elements already loose, is not counted again. Its shape is measured in the frame before, where it still lay in
the sheet's plane, along the ice's motion relative to the structure (unit vector e = the reported load's
direction, ilss.loads.load_direction; +x without structures) and across it:

    length = max(e . x_i) - min(e . x_i) + d,  width = the same across e,  size = sqrt(n pi d^2 / 4)  [m]

with x_i the positions of its n elements and d the mean outer diameter of all the run's elements. The breaking
length of ice sheets on structures (the distance from the ice edge to the crack that frees a piece) is the length
for a cone; along a ship's side it is the width. Pieces freed by every structure are counted; e and the advance
below are those of the structure chosen.

The relative advance of the ice over the window is (v_ice . e) T - (x_body(end) - x_body(start)) . e [m],
with v_ice the velocity the sheet's held edges keep (ice.drift_m_s, whatever the current) where it has held edges,
else the ice's velocity over the ground (Scenario.ice_velocity_h: the drift, or the current that carries ice at
rest), so that the bonds broken per metre of advance and the advance per piece can be compared between runs and with
field observations. For ice that the current or its drift does not keep moving it is an upper bound.

The mean load at breaking (load_at_breaking) is the mean of the load's peaks over the window, one per breaking.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from ilss.analysis.statistics import peak_heights
from ilss.loads import load_direction, open_results, steady_start
from ilss.results import median_interval
from ilss.scenario import parse_scenario


@dataclass(frozen=True)
class IceBreaking:
    """Bonds broken and pieces freed from the sheet between two frames [s, m]."""

    start_s: float  # the window's first frame time
    end_s: float  # its last frame time
    bonds_broken: int  # bonds that failed in the window
    advance_m: float  # the ice's advance towards the structure over the window (relative motion)
    elements: np.ndarray  # elements of each piece freed from the sheet in the window
    length_m: np.ndarray  # each piece's length along the relative motion
    width_m: np.ndarray  # and across it
    element_m: float  # the mean element diameter d
    cell_m2: float  # the mean plan area of ice an element carries (its cell: mass / (rho_i h))

    @property
    def pieces(self) -> int:
        return len(self.elements)

    @property
    def single_elements(self) -> int:
        """Pieces of one element: the sheet is being chipped element by element."""
        return int(np.count_nonzero(self.elements == 1))

    @property
    def size_m(self) -> np.ndarray:
        """sqrt(area) of each piece, area = n times the elements' mean cell (sqrt(3)/2 d^2 on the hexagonal lattice)
        [m]."""
        return np.sqrt(self.elements * self.cell_m2)

    @property
    def bond_rate_per_s(self) -> float:
        """Bonds broken per second of the window [1/s] (nan for a window of zero length)."""
        span = self.end_s - self.start_s
        return self.bonds_broken / span if span > 0 else float("nan")

    @property
    def bonds_per_m(self) -> float:
        """Bonds broken per metre of the ice's advance [1/m] (nan without advance)."""
        return self.bonds_broken / self.advance_m if self.advance_m > 0 else float("nan")

    @property
    def advance_per_piece_m(self) -> float:
        """Relative ice advance per piece freed [m] (nan without pieces or without advance)."""
        return self.advance_m / self.pieces if self.pieces and self.advance_m > 0 else float("nan")


def has_bonds(ds: xr.Dataset) -> bool:
    """Whether a results Dataset holds a bonded run (level ice or bonded floes): bonds and cluster ids."""
    return "bond" in ds.sizes and "cluster" in ds


def _half_sample(ds: xr.Dataset) -> float:
    """Half the median sample interval [s]: the tolerance on frame and sample times (their round-off)."""
    return 0.5 * median_interval(ds["time"].values, 2e-9)


def _frame_span(ds: xr.Dataset, start_s: float, end_s: float | None) -> tuple[int, int]:
    """The first frame at or after start_s and the last at or before end_s, to within half a sample interval
    (frame times carry the round-off of the time steps summed up to them)."""
    t = ds["frame_time"].values
    tol = _half_sample(ds)
    first = int(np.searchsorted(t, start_s - tol))
    before_end = np.flatnonzero(t <= end_s + tol) if end_s is not None else np.arange(len(t))
    last = int(before_end[-1]) if len(before_end) else -1
    if len(t) < 2 or first >= last:
        frames = f"frames at {t[0]:g}-{t[-1]:g} s" if len(t) else "no frames"
        end = f"{end_s:g} s" if end_s is not None else "the end"
        raise ValueError(f"the window {start_s:g} s to {end} holds fewer than two frames ({frames})")
    return first, last


def _largest(labels: np.ndarray, among: np.ndarray) -> int:
    """The label of the largest cluster among the elements `among` (a boolean mask)."""
    return int(np.argmax(np.bincount(labels[among])))


def _freed(cluster_after: np.ndarray, in_sheet: np.ndarray) -> tuple[list[np.ndarray], np.ndarray]:
    """The pieces freed from the sheet (elements `in_sheet` before) in the later frame, as element indices, and
    the sheet's elements in it (the largest cluster among the earlier sheet's elements)."""
    sheet = cluster_after == _largest(cluster_after, in_sheet)
    labels = np.where(sheet, -1, cluster_after)
    order = np.argsort(labels, kind="stable")
    groups = np.split(order, np.flatnonzero(np.diff(labels[order])) + 1)
    return [g for g in groups if labels[g[0]] >= 0 and in_sheet[g].all()], sheet


def ice_breaking(results, k: int = 0, start_s: float | None = None, end_s: float | None = None) -> IceBreaking:
    """Bonds broken and pieces freed between the frames at or after start_s and at or before end_s.

    start_s defaults to structure k's steady start (ilss.loads.steady_start); k also picks the body whose
    motion and load direction define e. Raises ValueError for a run without bonds or with fewer than two
    frames in the window.
    """
    ds = open_results(results)
    try:
        return _ice_breaking(ds, k, start_s, end_s)
    finally:
        if ds is not results:
            ds.close()


def _ice_breaking(ds: xr.Dataset, k: int, start_s: float | None, end_s: float | None) -> IceBreaking:
    if not has_bonds(ds):
        raise ValueError("the results file has no bonds: ice_breaking needs a level-ice or bonded-floe run")
    sc = parse_scenario(ds.attrs["scenario"], "results scenario")
    if start_s is None:
        start_s = steady_start(ds, k)[0] if "structure" in ds.sizes else 0.0
    first, last = _frame_span(ds, start_s, end_s)
    ft = ds["frame_time"].values
    t0, t1 = float(ft[first]), float(ft[last])
    if "structure" in ds.sizes:
        e = load_direction(ds, k, sc)[0]
        body = (ds["structure_position"].values[last, k] - ds["structure_position"].values[first, k]) @ e
    else:
        e, body = np.array([1.0, 0.0, 0.0]), 0.0
    advance = float(np.asarray(_ice_velocity(sc)) @ e[:2] * (t1 - t0) - body)
    across = np.array([-e[1], e[0]])

    # the broken-bond count of the last sample at or before each end of the window
    tol = _half_sample(ds)
    at = np.clip(np.searchsorted(ds["time"].values, [t0 + tol, t1 + tol]) - 1, 0, None)
    broken = ds["broken_bonds"].values
    bonds = int(broken[at[1]] - broken[at[0]]) if len(broken) else 0

    cluster = ds["cluster"].values
    position = ds["position"].values
    d = float(ds["diameter"].values.mean())
    cell = float(ds["mass"].values.mean()) / (sc.ice.density_kg_m3 * sc.ice.thickness_m)
    elements, length, width = [], [], []
    in_sheet = cluster[first] == _largest(cluster[first], np.ones(cluster.shape[1], bool))
    for j in range(first + 1, last + 1):
        xy = position[j - 1][:, :2]
        pieces, in_sheet_next = _freed(cluster[j], in_sheet)
        for g in pieces:
            along, side = xy[g] @ e[:2], xy[g] @ across
            elements.append(len(g))
            length.append(np.ptp(along) + d)
            width.append(np.ptp(side) + d)
        in_sheet = in_sheet_next
    return IceBreaking(t0, t1, bonds, advance, np.array(elements, int), np.array(length, float),
                       np.array(width, float), d, cell)


def load_at_breaking(results, k: int = 0, start_s: float | None = None) -> float:
    """The mean load at breaking of structure k [N]: the mean of its load peaks along the reported load axis
    (ilss.loads.load_direction) from start_s (default its steady start) to the end, the local maxima above mean + 1 std
    at least 0.5 s apart (ilss.analysis.statistics.peak_heights), one per breaking of the sheet; nan without peaks.
    docs/validation.md compares cones by it."""
    ds = open_results(results)
    try:
        e = load_direction(ds, k, parse_scenario(ds.attrs["scenario"], "results scenario"))[0]
        start = steady_start(ds, k)[0] if start_s is None else start_s
        peaks = peak_heights(ds["time"].values, ds["structure_force"].values[:, k] @ e, start_s=start)
    finally:
        if ds is not results:
            ds.close()
    return float(peaks.mean()) if len(peaks) else float("nan")


def breaking_summary(b: IceBreaking) -> str:
    """One line: pieces, single elements, median size and length of the larger ones, bonds per metre."""
    larger = b.elements > 1
    shape = (f"the {np.count_nonzero(larger)} larger ones median {np.median(b.size_m[larger]):.2f} m in size, "
             f"{np.median(b.length_m[larger]):.2f} m long and {np.median(b.width_m[larger]):.2f} m wide"
             if larger.any() else "no larger ones")
    per_m = f"{b.bonds_per_m:.1f}" if b.advance_m > 0 else "-"
    return (f"{b.pieces} pieces freed from the sheet in {b.start_s:g}-{b.end_s:g} s ({b.advance_m:.2f} m of ice "
            f"advance): {b.single_elements} single elements, {shape}; {b.bonds_broken} bonds broken "
            f"({per_m} per metre of advance)")


def _ice_velocity(sc) -> tuple[float, float]:
    """The ice's horizontal velocity for the advance [m/s]: a sheet with held edges moves as they do
    (ice.drift_m_s); other ice as Scenario.ice_velocity_h."""
    if sc.ice.field == "level" and sc.ice.level.fixed_edges:  # bonded_floes hold no edges
        return float(sc.ice.drift_m_s[0]), float(sc.ice.drift_m_s[1])
    return sc.ice_velocity_h()
