"""Load statistics of results-file signals: moments, percentiles, peak counts and Welch spectra.

For a signal x(t) over a window [start_s, end_s] (inclusive): mean, standard deviation (population,
ddof = 0), min, max, 95th/99th percentiles (numpy.percentile, linear), the number of peaks (local maxima
above mean + 1 std, at least min_separation_s apart, scipy.signal.find_peaks) and the frequency of the
largest Welch PSD value above 0 Hz. The Welch PSD is one-sided, in unit^2/Hz, so that
integral PSD df = variance (Parseval).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields

import numpy as np
from scipy.signal import find_peaks, welch

from ilss.loads import load_direction, open_results, steady_start
from ilss.results import median_interval
from ilss.scenario import parse_scenario
from ilss.structures import heading_vector

MIN_SPECTRUM_SAMPLES = 8


@dataclass(frozen=True)
class SignalStats:
    """Statistics of one signal over a window [signal unit; s; Hz]."""

    mean: float
    std: float
    min: float
    max: float
    p95: float
    p99: float
    peaks: int  # number of peaks: local maxima above mean + 1 std, at least min_separation_s apart
    peak_frequency_Hz: float  # frequency of the largest Welch PSD value above 0 Hz (nan if too short or constant)
    frequency_resolution_Hz: float  # the spectrum's bin width, 1 / (Welch segment length) (nan without a spectrum)
    samples: int
    start_s: float  # time of the first sample in the window (nan if empty)
    end_s: float  # time of the last sample in the window (nan if empty)


STATS_FIELDS = tuple(f.name for f in fields(SignalStats))


def _window(t, x, start_s, end_s) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(t, float)
    x = np.asarray(x, float)
    sel = np.ones(len(t), bool)
    if start_s is not None:
        sel &= t >= start_s
    if end_s is not None:
        sel &= t <= end_s
    return t[sel], x[sel]


def _spectrum(t: np.ndarray, x: np.ndarray, segment_s) -> tuple[np.ndarray, np.ndarray]:
    n = len(x)
    if n < MIN_SPECTRUM_SAMPLES:
        return np.zeros(0), np.zeros(0)
    dt = median_interval(t, np.nan)
    nperseg = max(MIN_SPECTRUM_SAMPLES, n // 4) if segment_s is None else int(round(segment_s / dt))
    nperseg = min(max(nperseg, MIN_SPECTRUM_SAMPLES), n)
    return welch(x - x.mean(), fs=1.0 / dt, nperseg=nperseg, detrend="constant", scaling="density")


def spectrum(t, x, start_s=None, end_s=None, segment_s=None) -> tuple[np.ndarray, np.ndarray]:
    """(f [Hz], PSD [unit^2/Hz]) of x over the window, by scipy.signal.welch (Hann, 50 % overlap).

    Uniform sampling with dt = median(diff(t)), fs = 1/dt; the mean is removed. Segment length
    segment_s [s], default a quarter of the window; at least 8 samples, at most the window.
    Frequency resolution df = fs/nperseg. Windows of fewer than 8 samples give empty arrays.
    """
    tw, xw = _window(t, x, start_s, end_s)
    return _spectrum(tw, xw, segment_s)


def signal_stats(t, x, start_s=None, end_s=None, min_separation_s=0.5) -> SignalStats:
    """Statistics of x(t) over start_s <= t <= end_s [s] (None: the whole record); see SignalStats.

    An empty window gives nan statistics with samples = 0; fewer than 8 samples, or a constant signal, give a nan
    frequency.
    """
    tw, xw = _window(t, x, start_s, end_s)
    n = len(xw)
    if n == 0:
        nan = float("nan")
        return SignalStats(nan, nan, nan, nan, nan, nan, 0, nan, nan, 0, nan, nan)
    mean, std = float(xw.mean()), float(xw.std())
    peaks = len(_peaks(tw, xw, min_separation_s))
    f, psd = _spectrum(tw, xw, None)
    pos = f > 0
    steady = std <= 1e-12 * max(abs(mean), np.finfo(float).tiny)  # a constant signal has no peak frequency
    peak_f = float(f[pos][np.argmax(psd[pos])]) if pos.any() and not steady else float("nan")
    resolution = float(f[1] - f[0]) if len(f) > 1 else float("nan")
    p95, p99 = np.percentile(xw, [95.0, 99.0])
    return SignalStats(mean, std, float(xw.min()), float(xw.max()), float(p95), float(p99), int(peaks),
                       peak_f, resolution, n, float(tw[0]), float(tw[-1]))


def peak_heights(t, x, start_s=None, end_s=None, min_separation_s=0.5) -> np.ndarray:
    """The values of x at its peaks over start_s <= t <= end_s [s], those SignalStats.peaks counts: local maxima
    above mean + 1 std, at least min_separation_s apart (scipy.signal.find_peaks); none in fewer than 3 samples."""
    return _peaks(*_window(t, x, start_s, end_s), min_separation_s)


def _peaks(tw: np.ndarray, xw: np.ndarray, min_separation_s: float) -> np.ndarray:
    if len(xw) <= 2:
        return np.zeros(0)
    distance = max(1, int(round(min_separation_s / median_interval(tw, np.nan))))
    return xw[find_peaks(xw, height=xw.mean() + xw.std(), distance=distance)[0]]


QUANTITIES = ("Fx", "Fy", "Fz", "Mx", "My", "Mz", "resistance")
#: the loads in the body's axes (x_b along the heading, y_b to port), added for a heading off the world's x axis
BODY_QUANTITIES = ("surge", "sway", "roll", "pitch")


def structure_statistics(results, start_s=None) -> dict[str, dict[str, SignalStats]]:
    """Per structure name: statistics of Fx, Fy, Fz [N], Mx, My, Mz [N m] (world axes) and resistance [N]; for a
    body headed off the world's x axis also surge = F . x_b, sway = F . y_b [N], roll = M . x_b, pitch = M . y_b
    [N m] (x_b = (cos a, sin a, 0) its heading, y_b = (-sin a, cos a, 0) to port; z and yaw are the world's).

    resistance = F . e with e from loads.load_direction, as in loads.ice_resistance: -heading for a
    moving body (R = -F . e_heading), the ice drift for a fixed one. Window: t >= start_s if given,
    else loads.steady_start of each structure, to the end of the run.
    """
    ds = open_results(results)
    if "structure" not in ds.sizes:
        return {}
    names = ds.attrs["structure_names"].split(",")
    sc = parse_scenario(ds.attrs["scenario"], "results scenario")
    t = ds["time"].values
    force = ds["structure_force"].values
    moment = ds["structure_moment"].values
    out = {}
    for k, name in enumerate(names):
        start = float(start_s) if start_s is not None else steady_start(ds, k)[0]
        e, _ = load_direction(ds, k, sc)
        signals = [force[:, k, i] for i in range(3)] + [moment[:, k, i] for i in range(3)] + [force[:, k] @ e]
        out[name] = {q: signal_stats(t, s, start_s=start) for q, s in zip(QUANTITIES, signals)}
        x_b = heading_vector(float(ds["structure_heading"].values[k]))
        if x_b[1] != 0.0:
            y_b = np.array([-x_b[1], x_b[0], 0.0])
            body = [force[:, k] @ x_b, force[:, k] @ y_b, moment[:, k] @ x_b, moment[:, k] @ y_b]
            out[name].update({q: signal_stats(t, s, start_s=start) for q, s in zip(BODY_QUANTITIES, body)})
    return out


def stats_table(stats: dict[str, dict[str, SignalStats]]) -> list[dict]:
    """Rows {"structure", "quantity", and every SignalStats field} for printing or HTML, in input order."""
    return [{"structure": name, "quantity": q, **asdict(s)} for name, per in stats.items() for q, s in per.items()]

