"""Load statistics: moments, percentiles, peaks and Welch spectra of known signals and a results Dataset."""

import math

import numpy as np
import pytest
import xarray as xr

from ilss.analysis.statistics import (STATS_FIELDS, SignalStats, signal_stats, spectrum, stats_table,
                                      structure_statistics)
from ilss.loads import ice_resistance
from ilss.verification import make_scenario


def _sine(duration=200.0, rate=20.0, seed=1):
    t = np.arange(0.0, duration, 1.0 / rate)
    noise = 0.01 * np.random.default_rng(seed).standard_normal(len(t))
    return t, 5.0 + 2.0 * np.sin(2 * np.pi * 0.7 * t) + noise


def test_statistics_of_a_noisy_sine():
    """x = 5 + 2 sin(2 pi 0.7 t) + noise: mean 5, std 2/sqrt(2), max 7, the sine's percentiles, one peak per
    period at 0.7 Hz."""
    t, x = _sine()
    s = signal_stats(t, x)
    assert isinstance(s, SignalStats)
    assert s.mean == pytest.approx(5.0, abs=1e-2)
    assert s.std == pytest.approx(2.0 / math.sqrt(2.0), rel=1e-2)
    assert s.max == pytest.approx(7.0, abs=0.05)
    assert s.min == pytest.approx(3.0, abs=0.05)
    # a sine's values have the CDF 1/2 + arcsin(s)/pi, so its p-quantile is 5 + 2 sin(pi (p - 1/2))
    assert s.p95 == pytest.approx(5.0 + 2.0 * math.sin(0.45 * math.pi), abs=0.01)  # 6.9754
    assert s.p99 == pytest.approx(5.0 + 2.0 * math.sin(0.49 * math.pi), abs=0.01)  # 6.9990
    f, _ = spectrum(t, x)
    df = f[1] - f[0]
    assert s.peak_frequency_Hz == pytest.approx(0.7, abs=df)
    # the resolution is 1 / (Welch segment), the segment a quarter of the record (200 s): 1/50 s
    assert s.frequency_resolution_Hz == pytest.approx(df) and df == pytest.approx(4 / (t[-1] - t[0] + t[1]), rel=1e-3)
    assert s.peaks == pytest.approx(0.7 * 200.0, rel=0.02)
    assert (s.samples, s.start_s, s.end_s) == (len(t), 0.0, pytest.approx(t[-1]))


def test_window_selects_samples_and_short_windows_give_nan_frequency():
    t, x = _sine()
    s = signal_stats(t, x, start_s=50.0, end_s=100.0)
    sel = (t >= 50.0) & (t <= 100.0)
    assert s.samples == sel.sum()
    assert s.start_s == pytest.approx(50.0) and s.end_s == pytest.approx(100.0)
    assert s.mean == pytest.approx(x[sel].mean(), rel=1e-12)
    assert s.p99 == pytest.approx(np.percentile(x[sel], 99), rel=1e-12)
    short = signal_stats(t, x, start_s=10.0, end_s=10.32)  # 7 samples at 20 Hz
    assert short.samples == 7
    assert math.isnan(short.peak_frequency_Hz)
    assert short.mean == pytest.approx(x[(t >= 10.0) & (t <= 10.32)].mean())
    empty = signal_stats(t, x, start_s=500.0)
    assert empty.samples == 0 and math.isnan(empty.mean)
    for level in (0.0, 5.0, -3e6):  # a constant load (none, or a floe resting on a deck) has no frequency
        steady = signal_stats(t, np.full_like(t, level))
        assert math.isnan(steady.peak_frequency_Hz) and steady.std == 0.0 and steady.peaks == 0


def test_spectrum_satisfies_parseval():
    """integral PSD df = variance of the window (within 5 %)."""
    t, x = _sine()
    x = x + 0.5 * np.sin(2 * np.pi * 3.1 * t)
    for kwargs in ({}, {"start_s": 20.0, "end_s": 150.0}, {"segment_s": 10.0}):
        f, psd = spectrum(t, x, **kwargs)
        sel = (t >= kwargs.get("start_s", -np.inf)) & (t <= kwargs.get("end_s", np.inf))
        assert np.sum(psd) * (f[1] - f[0]) == pytest.approx(x[sel].var(), rel=0.05)
    f, _ = spectrum(t, x, segment_s=10.0)
    assert f[1] - f[0] == pytest.approx(0.1)


def _results(t, force, moment):
    sc = make_scenario({"structures": [{"name": "s", "shape": {"kind": "pile"},
                                        "motion": {"kind": "constant", "speed_m_s": 1.0}}]}, wet=False)
    zero = np.zeros_like(t)
    return xr.Dataset(
        {"time": ("sample", t),
         "structure_force": (("sample", "structure", "xyz"), force[:, None]),
         "structure_moment": (("sample", "structure", "xyz"), moment[:, None]),
         "structure_force_peak": (("sample", "structure", "xyz"), 1.2 * force[:, None]),
         "structure_contacts": (("sample", "structure"), np.ones((len(t), 1))),
         "structure_origin": (("sample", "structure", "xyz"), np.stack([t - 50, zero, zero], -1)[:, None]),
         "structure_heading": (("structure",), [0.0]),
         "structure_vertices": (("vertex", "xyz"), [[-60.0, 0, 0], [-40.0, 0, 0]]),
         "vertex_structure": (("vertex",), [0, 0]),
         "position": (("frame", "floe", "xyz"), [[[0.0, 0, 0], [30.0, 0, 0]]])},
        attrs={"scenario": sc.to_toml(), "structure_names": "s"})


def test_structure_statistics_match_ice_resistance(tmp_path):
    """A ship along +x (steady from t = 60 s): resistance = -Fx, its mean equals loads.ice_resistance's."""
    t = np.arange(0, 100.0, 0.1)
    fx = -(5e5 + 1e5 * np.sin(2 * np.pi * 0.5 * t))
    fy = 2e4 * np.cos(2 * np.pi * 0.2 * t)
    force = np.stack([fx, fy, 3e3 + 0 * t], -1)
    moment = np.stack([0 * t, 1e3 * t, -fy * 10.0], -1)
    ds = _results(t, force, moment)
    path = tmp_path / "results.nc"
    ds.to_netcdf(path, engine="h5netcdf")
    for src in (ds, path):
        stats = structure_statistics(src)
        assert list(stats) == ["s"]
        per = stats["s"]
        assert list(per) == ["Fx", "Fy", "Fz", "Mx", "My", "Mz", "resistance"]
        res = ice_resistance(src)[0]
        assert per["resistance"].mean == pytest.approx(res.mean_N, rel=1e-12)
        assert per["resistance"].std == pytest.approx(res.std_N, rel=1e-12)
        assert per["resistance"].samples == res.samples
        assert per["resistance"].start_s == pytest.approx(60.0)
        sel = t >= 60.0
        assert per["Fx"].mean == pytest.approx(fx[sel].mean(), rel=1e-12)
        assert per["My"].max == pytest.approx(1e3 * t[sel].max(), rel=1e-12)
        assert per["Fz"].std == pytest.approx(0.0, abs=1e-6)
        assert per["resistance"].peak_frequency_Hz == pytest.approx(0.5, abs=0.1)
    explicit = structure_statistics(ds, start_s=20.0)["s"]["Fx"]
    assert explicit.start_s == pytest.approx(20.0)
    assert explicit.mean == pytest.approx(fx[t >= 20.0].mean(), rel=1e-12)


def test_stats_table_has_one_row_per_structure_and_quantity():
    t = np.arange(0, 100.0, 0.1)
    force = np.stack([-(5e5 + 1e5 * np.sin(t)), 0 * t, 0 * t], -1)
    stats = structure_statistics(_results(t, force, 0 * force))
    rows = stats_table(stats)
    assert len(rows) == 7
    assert [r["quantity"] for r in rows] == ["Fx", "Fy", "Fz", "Mx", "My", "Mz", "resistance"]
    assert set(rows[0]) == {"structure", "quantity", *STATS_FIELDS}
    assert rows[-1]["structure"] == "s" and rows[-1]["mean"] == stats["s"]["resistance"].mean


def test_peaks_closer_than_min_separation_count_once():
    """Noisy crests have several local maxima; min_separation_s = 0.5 s leaves one per 1/0.7 s period."""
    t = np.arange(0.0, 200.0, 0.05)
    x = 2.0 * np.sin(2 * np.pi * 0.7 * t) + 0.3 * np.random.default_rng(2).standard_normal(len(t))
    assert signal_stats(t, x, min_separation_s=0.0).peaks > 1.5 * 140
    assert signal_stats(t, x).peaks == pytest.approx(140, rel=0.05)


def test_percentiles_of_a_sawtooth_are_its_values():
    """x = frac(0.37 t) sampled at 20 Hz is uniform on [0, 1): its p-quantile is p (within a sample's 0.0185 step
    and the window's few partial periods; p95 and p99 differ by 0.04)."""
    t = np.arange(0.0, 400.0, 0.05)
    s = signal_stats(t, np.mod(0.37 * t, 1.0))
    assert s.p95 == pytest.approx(0.95, abs=4e-3) and s.p99 == pytest.approx(0.99, abs=4e-3)


def test_a_ship_headed_off_the_x_axis_gets_its_loads_in_its_own_axes_too():
    """Heading 30 deg, a constant load of surge -500 kN and sway +20 kN, roll 1 MN m and pitch -3 MN m in the body's
    axes: the world components are their turned sums, and surge, sway, roll, pitch come back (to 1e-9); the
    resistance is -surge. At heading 0 there are no body rows (they would repeat Fx, Fy, Mx, My)."""
    import math

    t = np.arange(0, 100.0, 0.1)
    a = math.radians(30.0)
    x_b, y_b = np.array([math.cos(a), math.sin(a), 0.0]), np.array([-math.sin(a), math.cos(a), 0.0])
    force = np.tile(-5e5 * x_b + 2e4 * y_b + [0.0, 0.0, 3e3], (len(t), 1))
    moment = np.tile(1e6 * x_b - 3e6 * y_b, (len(t), 1))
    ds = _results(t, force, moment).assign(structure_heading=("structure", [30.0]))
    per = structure_statistics(ds)["s"]
    assert list(per)[-4:] == ["surge", "sway", "roll", "pitch"]
    for q, value in (("surge", -5e5), ("sway", 2e4), ("roll", 1e6), ("pitch", -3e6), ("resistance", 5e5)):
        assert per[q].mean == pytest.approx(value, rel=1e-9)
    assert per["Fx"].mean == pytest.approx(-5e5 * x_b[0] + 2e4 * y_b[0], rel=1e-9)
    assert "surge" not in structure_statistics(_results(t, force, moment))["s"]
    from ilss.report import _statistics_section  # the report's table gives them with their units
    html = _statistics_section(stats_table({"s": per}), {})
    assert "surge [kN]" in html and "roll [kN m]" in html and "pitch [kN m]" in html
