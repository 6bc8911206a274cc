"""Ice-breaking bookkeeping (ilss.analysis.breaking) on hand-made results files with known pieces."""

import numpy as np
import pytest
import xarray as xr

from ilss.analysis.breaking import breaking_summary, ice_breaking, load_at_breaking
from ilss.analysis.statistics import peak_heights, signal_stats

D = 0.6  # element diameter [m]
SHEET = 7  # the sheet's cluster label in CLUSTERS: not 0, so that no label is special
SCENARIO = 'name = "row"\n[ice]\ndrift_m_s = [0.5, 0.0, 0.0]\n[water]\ncurrent_m_s = [0.3, 0.0, 0.0]\n'
#: each element carries its hexagonal cell, sqrt(3)/2 D^2, of ice 0.5 m thick at 920 kg/m^3 (the defaults)
CELL_MASS = 920.0 * 0.5 * np.sqrt(3) / 2 * D ** 2


def _row_results(clusters, broken, frame_time=None, sheet=SHEET) -> xr.Dataset:
    """A straight row of 10 elements along x (0.6 m apart), one frame per second with the given cluster ids,
    and the broken-bond count of each frame, sampled every 0.1 s from it to the next. Elements out of the
    cluster `sheet` are lifted and pushed aside, so a piece's shape must come from the frame before it broke off."""
    clusters = np.array(clusters, np.int32)
    frames, n = clusters.shape
    pos = np.zeros((frames, n, 3))
    pos[:, :, 0] = np.arange(n) * D
    loose = clusters != sheet
    pos[:, :, 1] = np.where(loose, np.arange(n) * 0.3, 0.0)
    pos[:, :, 2] = np.where(loose, 5.0, 0.0)
    t = np.arange(frames, dtype=float)
    samples = np.round(np.arange(0.0, frames - 1 + 1e-9, 0.1), 9)
    return xr.Dataset(
        {"frame_time": ("frame", t if frame_time is None else np.asarray(frame_time, float)),
         "time": ("sample", samples), "broken_bonds": ("sample", np.array(broken)[np.floor(samples).astype(int)]),
         "cluster": (("frame", "floe"), clusters),
         "position": (("frame", "floe", "xyz"), pos), "diameter": ("floe", np.full(n, D)),
         "mass": ("floe", np.full(n, CELL_MASS)),
         "bond_floes": (("bond", "end"), np.zeros((9, 2), np.int32))},
        attrs={"scenario": SCENARIO})


CLUSTERS = [
    [7] * 10,
    [1, 1, 7, 7, 7, 7, 7, 7, 7, 2],  # elements 0-1 come off together, element 9 alone
    [1, 3, 7, 7, 7, 4, 4, 4, 7, 2],  # 0-1 split (not a new piece); 5-7 come off the sheet
    [1, 3, 7, 7, 7, 4, 4, 5, 7, 2],  # 5-7 split: nothing new
]


def test_pieces_freed_from_the_sheet_are_counted_once_with_the_shape_they_had_in_it():
    b = ice_breaking(_row_results(CLUSTERS, [0, 2, 5, 6]), start_s=0.0)
    assert (b.start_s, b.end_s) == (0.0, 3.0)
    order = np.argsort(b.elements)
    assert b.elements[order].tolist() == [1, 2, 3]
    # length along the drift (+x) = spread of the centres + d, measured before the piece moved
    assert b.length_m[order] == pytest.approx([D, 2 * D, 3 * D], rel=1e-12)
    assert b.width_m == pytest.approx([D] * 3, rel=1e-12)
    # sqrt(area) with each element's cell (not its disk, pi/4 D^2: 5 % smaller)
    assert b.size_m[order] == pytest.approx(np.sqrt(np.array([1, 2, 3]) * np.sqrt(3) / 2) * D, rel=1e-12)
    assert b.single_elements == 1 and b.pieces == 3
    assert b.bonds_broken == 6 and b.bond_rate_per_s == pytest.approx(2.0)
    assert b.advance_m == pytest.approx(1.5)  # 0.5 m/s drift for 3 s (not the current), no structure
    assert b.advance_per_piece_m == pytest.approx(0.5)
    assert "3 pieces freed" in breaking_summary(b) and "4.0 per metre" in breaking_summary(b)


def test_the_window_picks_its_frames_despite_round_off_in_their_times():
    b = ice_breaking(_row_results(CLUSTERS, [0, 2, 5, 6]), start_s=1.0, end_s=2.0)
    assert b.elements.tolist() == [3] and b.bonds_broken == 3 and b.advance_m == pytest.approx(0.5)
    # frame times summed from time steps fall just short of the nominal ones: the frame still belongs in
    late = _row_results(CLUSTERS, [0, 2, 5, 6], frame_time=[0.0, 0.9998, 1.9998, 2.9998])
    assert ice_breaking(late, start_s=1.0, end_s=2.0).elements.tolist() == [3]
    # a window whose ends fall between frames takes the frames inside it
    assert ice_breaking(_row_results(CLUSTERS, [0, 2, 5, 6]), start_s=0.5, end_s=2.5).elements.tolist() == [3]


def test_a_sheet_that_splits_is_followed_so_the_part_left_is_no_piece():
    split = [[7] * 10,
             [4, 4, 4, 4, 7, 7, 7, 7, 7, 7],  # the sheet splits 4 / 6: the 4 are a piece
             [4, 4, 4, 4, 7, 7, 7, 8, 8, 9],  # the sheet (now 3) is smaller than the piece of 4: still the sheet
             [4, 4, 4, 4, 7, 7, 7, 8, 8, 9]]
    b = ice_breaking(_row_results(split, [0, 1, 3, 3]), start_s=0.0)
    assert sorted(b.elements.tolist()) == [1, 2, 4]  # 7 elements left the sheet, 3 remain in it


def test_a_moving_structure_sets_the_direction_and_the_advance():
    """A body heading +x at 1 m/s into ice drifting +x at 0.5 m/s: e = -x, the ice closes in at 0.5 m/s."""
    ds = _row_results(CLUSTERS, [0, 2, 5, 6])
    t = ds["time"].values
    origin = np.zeros((len(t), 1, 3))
    origin[:, 0, 0] = 1.0 * t
    position = np.zeros((4, 1, 3))
    position[:, 0, 0] = 1.0 * ds["frame_time"].values
    ds = ds.assign(structure_heading=("structure", [0.0]), structure_origin=(("sample", "structure", "xyz"), origin),
                   structure_position=(("frame", "structure", "xyz"), position))
    b = ice_breaking(ds, 0, start_s=0.0)
    assert b.advance_m == pytest.approx(1.5)  # (0.5 - 1.0) m/s along +x for 3 s = 1.5 m along -x
    assert sorted(b.length_m.tolist()) == pytest.approx([D, 2 * D, 3 * D], rel=1e-12)  # along -x: same extents


@pytest.mark.parametrize("ice, advance", [
    ('field = "level"\n[ice.level]\nfixed_edges = ["x_max"]\n', 0.0),  # held at rest: the current moves it not
    ('field = "level"\ndrift_m_s = [0.2, 0.0, 0.0]\n[ice.level]\nfixed_edges = ["x_max"]\n', 0.6),  # held, drifting
    ('field = "bonded_floes"\n', 0.9),  # no held edges: the current carries it, 0.3 m/s for 3 s
    ('field = "bonded_floes"\n[ice.level]\nfixed_edges = ["x_max"]\n', 0.9)])  # irregular floes hold no edges
def test_the_ice_advances_as_its_held_edges_move_else_as_the_current_carries_it(ice, advance):
    ds = _row_results(CLUSTERS, [0, 2, 5, 6])
    ds.attrs["scenario"] = f'name = "row"\n[water]\ncurrent_m_s = [0.3, 0.0, 0.0]\n[ice]\n{ice}'
    assert ice_breaking(ds, start_s=0.0).advance_m == pytest.approx(advance, abs=1e-12)


def test_bonds_are_counted_from_the_last_sample_at_or_before_each_frame():
    ds = _row_results(CLUSTERS, [0, 2, 5, 6])
    t = np.array([0.0, 0.7, 1.4, 2.1, 2.8])  # samples that do not fall on the frames (0, 1, 2, 3 s)
    ds = ds.drop_vars(["time", "broken_bonds"]).assign(time=("sample", t),
                                                       broken_bonds=("sample", np.array([0, 1, 4, 9, 16])))
    b = ice_breaking(ds, start_s=1.0, end_s=3.0)
    assert b.bonds_broken == 16 - 1  # the samples at 2.8 s and 0.7 s


def test_a_run_without_bonds_or_without_two_frames_is_refused():
    ds = _row_results(CLUSTERS, [0, 2, 5, 6])
    with pytest.raises(ValueError, match="fewer than two frames"):
        ice_breaking(ds, start_s=2.5)
    with pytest.raises(ValueError, match="fewer than two frames"):
        ice_breaking(ds, start_s=0.0, end_s=-1.0)
    with pytest.raises(ValueError, match="no frames"):
        ice_breaking(ds.isel(frame=slice(0, 0)), start_s=0.0)
    with pytest.raises(ValueError, match="no bonds"):
        ice_breaking(ds.drop_vars(["bond_floes", "cluster"]), start_s=0.0)


def test_the_load_at_breaking_is_the_mean_of_the_load_peaks_in_the_window():
    """A load along the drift (+x) of 1 kN with spikes of 30, 40 and 50 kN at 1, 2 and 3 s, one of 45 kN 0.2 s after
    the 50 (the same breaking: less than 0.5 s apart, the higher kept) and one of 100 kN at 0.3 s, before the window
    from 0.5 s; 5 kN across the drift: the mean load at breaking is (30 + 40 + 50)/3 = 40 kN."""
    t = np.round(np.arange(0.0, 4.0 + 1e-9, 0.05), 9)
    x = np.full(len(t), 1e3)
    for at, value in ((0.3, 100e3), (1.0, 30e3), (2.0, 40e3), (3.0, 50e3), (3.2, 45e3)):
        x[np.argmin(abs(t - at))] = value
    force = np.stack([x, np.full(len(t), 5e3), np.zeros(len(t))], axis=1)[:, None, :]
    ds = xr.Dataset({"time": ("sample", t), "structure_force": (("sample", "structure", "xyz"), force),
                     "structure_load_axis": (("structure", "xyz"), [[1.0, 0.0, 0.0]])},
                    attrs={"scenario": SCENARIO, "structure_load_along": "drift"})
    assert load_at_breaking(ds, 0, start_s=0.5) == pytest.approx(40e3, rel=1e-12)
    assert sorted(peak_heights(t, x, start_s=0.5)) == pytest.approx([30e3, 40e3, 50e3], rel=1e-12)
    assert signal_stats(t, x, start_s=0.5).peaks == 3  # the peaks the statistics count
    assert np.isnan(load_at_breaking(ds.isel(sample=slice(0, 2)), 0, start_s=0.0))  # too short for a peak
