"""Ice loads on structures from a results file: ice resistance over the steady window, panel pressures.

Ice resistance is the time average of the longitudinal ice force on the ship (Hu & Zhou 2015,
IJNAOE 7:626): R_ice = -<F . e_heading> over the steady window, here with its standard deviation
and its peak, the largest F . e of any time step. For a fixed structure the same statistics are taken of the load
along the ice's horizontal velocity (its drift, or the current that carries it from rest: Scenario.ice_velocity_h),
the push of the ice. The axis e is the one the run recorded (structures.load_axis).
Panel pressure p_k = F_n,k / A_k, averaged over a moving window of loads.pressure_window_s
(0.05-0.2 s is usual for local ice pressure).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from .results import median_interval, written_count
from .scenario import ScenarioError, parse_scenario
from .structures import heading_vector, load_axis


#: how steady_start chose a fallback window, the run's second half: a moving structure never wholly in the ice, a
#: fixed one the ice never touched
NEVER_IN_ICE = "2nd half (never fully in the ice)"
NO_CONTACT = "2nd half (no contact)"


@dataclass(frozen=True)
class Resistance:
    """Longitudinal ice load statistics of one structure over its steady window [N, s]."""

    structure: str
    start_s: float
    end_s: float
    mean_N: float
    std_N: float
    peak_N: float  # the largest load of any time step (a contact's impact force included: docs/physics.md §11.4)
    largest_mean_N: float  # the largest interval mean (output.series_interval_s)
    samples: int
    window: str  # how the window was chosen
    along: str  # the direction of the statistics (structures.load_axis): "-heading" or "heading" (resistance), "drift"


def open_results(results) -> xr.Dataset:
    """A results file path (checked, then opened with h5netcdf) or an already open Dataset."""
    from .results import check_results_file

    if isinstance(results, xr.Dataset):
        return results
    return xr.open_dataset(check_results_file(results, frames=False), engine="h5netcdf")


def steady_start(ds: xr.Dataset, k: int) -> tuple[float, str]:
    """Start of the steady window of structure k [s] and how it was chosen.

    Scenario loads.steady_start_s if set. A moving structure: the first sample at which all of its
    mesh has passed the leading edge of the initial ice field along its motion (a ship fully in the ice), if that
    comes before 80 % of the run; otherwise the second half of the run. A fixed structure: from its
    first contact on.
    """
    time = ds["time"].values
    sc = parse_scenario(ds.attrs["scenario"], "results scenario")
    if sc.loads.steady_start_s is not None:
        return float(sc.loads.steady_start_s), "loads.steady_start_s"
    e = heading_vector(float(ds["structure_heading"].values[k]))
    origin = ds["structure_origin"].values[:, k] @ e
    moving = np.ptp(origin) > 0
    if moving:
        if origin[-1] < origin[0]:  # astern: its stern leads, so judge along its motion
            e, origin = -e, -origin
        verts = ds["structure_vertices"].values[ds["vertex_structure"].values == k]
        rear0 = float(np.min(verts @ e))  # the end of the hull that trails along its motion
        # the ice's leading edge: the floes' outer edges in the first frame
        half = ds["diameter"].values / 2 if "diameter" in ds else 0.0
        floes0 = ds["position"].isel(frame=0).values @ e - half if ds.sizes.get("frame", 0) else np.array([np.inf])
        edge = float(np.min(floes0))
        inside = np.nonzero(rear0 + origin - origin[0] >= edge)[0]
        if len(inside) and time[inside[0]] <= 0.8 * time[-1]:
            return float(time[inside[0]]), "fully in the ice"
        return float(0.5 * time[-1]), NEVER_IN_ICE
    touched = np.nonzero(ds["structure_contacts"].values[:, k] > 0)[0]
    if len(touched):
        return float(time[touched[0]]), "from first contact"
    return float(0.5 * time[-1]), NO_CONTACT


def ice_resistance(results, start_s: float | None = None) -> list[Resistance]:
    """Ice resistance statistics of every structure in a results file (or an open Dataset), over the steady window
    (from start_s for every structure where it is given)."""
    ds = open_results(results)
    if "structure" not in ds.sizes:
        return []
    names = ds.attrs["structure_names"].split(",")
    time = ds["time"].values
    sc = parse_scenario(ds.attrs["scenario"], "results scenario")
    out = []
    for k, name in enumerate(names):
        start, how = steady_start(ds, k) if start_s is None else (float(start_s), "given")
        sel = time >= start
        e, along = load_direction(ds, k, sc)
        resist = ds["structure_force"].values[sel, k] @ e
        # the component peaks, each kept on its own, projected on e: an estimate (exact along an axis where the load
        # keeps its sign), for files or samples of builds before the peak along the load axis
        peaks = ds["structure_force_peak"].values[sel, k] @ e
        if "structure_force_peak_along" in ds:
            along_peaks = ds["structure_force_peak_along"].values[sel, k]
            peaks = np.where(np.isnan(along_peaks), peaks, along_peaks)
        if not sel.any():
            out.append(Resistance(name, start, float(time[-1]), np.nan, np.nan, np.nan, np.nan, 0, how, along))
            continue
        out.append(Resistance(name, start, float(time[-1]), float(resist.mean()), float(resist.std()),
                              float(max(peaks.max(), resist.max())), float(resist.max()), int(sel.sum()), how,
                              along))
    return out


def load_direction(ds: xr.Dataset, k: int, sc) -> tuple[np.ndarray, str]:
    """Unit vector of the reported load and its name (structures.load_axis): as the run recorded it
    (structure_load_axis), or for older files with the body counted as moving where its origin moved."""
    if "structure_load_axis" in ds:
        return ds["structure_load_axis"].values[k].astype(float), ds.attrs["structure_load_along"].split(",")[k]
    heading = heading_vector(float(ds["structure_heading"].values[k]))
    travel = ds["structure_origin"].values[:, k] @ heading
    return load_axis(heading, int(np.sign(travel[-1] - travel[0])) if np.ptp(travel) > 0 else 0, sc.ice_velocity_h())


def pressure_window(ds, window_s: float | None = None) -> tuple[int, float, str]:
    """(samples, seconds, why) of the panel pressure's moving window in a results Dataset: window_s (default the
    scenario's loads.pressure_window_s) in whole series samples, at least one (the panel forces are stored as
    interval means) and at most the samples written; why says how it differs from what was asked ('' if not).
    A window_s given here that is shorter than one interval is refused (ValueError)."""
    sc = parse_scenario(ds.attrs["scenario"], "results scenario")
    time = ds["time"].values[:written_count(ds["time"].values)]
    interval = median_interval(time, sc.output.series_interval_s)
    asked = sc.loads.pressure_window_s if window_s is None else float(window_s)
    if window_s is not None and asked < interval * (1 - 1e-9):
        raise ValueError(f"window_s = {asked:g} s is shorter than the samples' interval, {interval:g} s "
                         "(output.series_interval_s): the panel forces are stored as means over it")
    wanted = max(1, int(round(asked / interval)))
    width = min(wanted, max(len(time), 1))
    seconds = width * interval
    why = ("" if abs(seconds - asked) <= 1e-9 * asked else
           f"{asked:g} s in whole samples of {interval:g} s" if width == wanted else
           f"{asked:g} s cut to the {len(time)} samples written")
    return width, seconds, why


def panel_pressure_series(results, window_s: float | None = None) -> tuple[np.ndarray, np.ndarray, float]:
    """(time [s], pressure (time, panel) [Pa], window [s]): p = F_n / A of each panel, a moving mean over the window
    of ``pressure_window`` (window_s, default loads.pressure_window_s, in whole samples, at least one). The times are
    those at which each window ends; only the samples written count."""
    ds = open_results(results)
    if "panel_normal_force" not in ds:
        raise ScenarioError(f"{results if not isinstance(results, xr.Dataset) else 'the results'}: the run has no "
                            "structure, so no panel pressures")
    width, seconds, _ = pressure_window(ds, window_s)
    n = written_count(ds["time"].values)
    time = ds["time"].values[:n]
    p = ds["panel_normal_force"].values[:n] / ds["panel_area"].values[None, :]
    if not n:
        return time, p, seconds
    kernel = np.ones(width) / width
    smooth = np.apply_along_axis(lambda s: np.convolve(s, kernel, mode="valid"), 0, p)
    return time[width - 1:], smooth, seconds


def panel_pressure(results, start_s: float = 0.0, window_s: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(mean, peak) panel pressure over time >= start_s [Pa], each sample averaged over a window first
    (panel_pressure_series)."""
    t, p, _ = panel_pressure_series(results, window_s)
    sel = t >= start_s
    if not sel.any():
        return np.zeros(p.shape[1]), np.zeros(p.shape[1])
    return p[sel].mean(axis=0), p[sel].max(axis=0)
