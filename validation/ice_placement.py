"""Where the broken ice lies along a ship's bow in level ice: the channel's width and the pieces' places.

Over the frames from the steady window's start, for the pieces (elements not in the largest cluster, the sheet)
within FORE_M of the stem's waterline: under the bow (inside the waterline's half breadth b(x), so below the
hull's underwater surface), afloat beside it (outside b, centre above -1.5 h), or submerged outside it (outside
b, below -1.5 h: under the intact sheet at the channel's edge); and the share deeper than half the draft. The
channel's width is the gap between the sheet's inner edges (element centres less one element) FORE_M - 10 m to
FORE_M behind the stem.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ilss.empirical.hull import half_width, hull_section  # the hull formulas' own section tools

#: the fore body looked at [m behind the stem's waterline]; the channel is broken this far in every window
FORE_M = 45.0


@dataclass(frozen=True)
class IcePlacement:
    """The channel's mean width and the hull's beam [m]; the pieces per frame; the shares of the pieces under the
    bow, afloat beside it, submerged outside it and deeper than half the draft [-]; the deepest piece [m]."""

    channel_width_m: float
    beam_m: float
    pieces_per_frame: float
    under_bow: float
    afloat_beside: float
    submerged_outside: float
    below_half_draft: float
    deepest_m: float


def ice_placement(ds, start_s: float) -> IcePlacement:
    """The broken ice along the bow of the run's ship (structure 0) over its frames from start_s."""
    h = float(ds["thickness"].values[0])
    tri = ds["structure_triangles"].values.astype(int)
    v0 = ds["structure_vertices"].values
    section = hull_section(v0, tri, -0.5 * h)  # segments (S, 2, 2) of the waterline
    stem0 = float(np.nanmax(section[:, :, 0]))
    draft = -float(v0[:, 2].min())
    frames = np.flatnonzero(ds["frame_time"].values >= start_s)
    positions, clusters = ds["position"].values, ds["cluster"].values
    ship, element = ds["structure_position"].values[:, 0], float(ds["diameter"].values[0])
    counts = np.zeros(4)
    n, deepest, widths = 0, 0.0, []
    for f in frames:
        shift = ship[f] - ship[0]
        x, cluster = positions[f], clusters[f]
        sheet = cluster == np.argmax(np.bincount(cluster))  # the largest cluster, as ilss.analysis.breaking takes it
        xi = x[:, 0] - (stem0 + shift[0])
        fore = (xi > -FORE_M) & (xi <= 0.0)
        b = half_width(section, x[:, 0] - shift[0])
        ay, z = np.abs(x[:, 1] - shift[1]), x[:, 2]
        pieces = fore & ~sheet
        inside = ay < b
        counts += [(pieces & inside).sum(), (pieces & ~inside & (z > -1.5 * h)).sum(),
                   (pieces & ~inside & (z <= -1.5 * h)).sum(), (pieces & (z < -0.5 * draft)).sum()]
        n += int(pieces.sum())
        deepest = max(deepest, float(-z[pieces].min()) if pieces.any() else 0.0)
        edge = (xi > -FORE_M) & (xi <= -FORE_M + 10.0) & sheet
        left, right = edge & (x[:, 1] > shift[1]), edge & (x[:, 1] < shift[1])
        if left.any() and right.any():
            widths.append(x[left, 1].min() - x[right, 1].max() - element)
    share = counts / max(n, 1)
    beam = 2.0 * float(np.nanmax(np.abs(section[:, :, 1])))
    return IcePlacement(float(np.mean(widths)) if widths else float("nan"), beam, n / max(len(frames), 1), *share,
                        deepest)


def placement_row(name: str, p: IcePlacement, h: float) -> str:
    """A table row: the channel against B + 2h, the pieces' places in per cent."""
    return (f"| {name} | {p.channel_width_m:.1f} ({p.beam_m + 2 * h:.1f}) | {p.pieces_per_frame:.0f} | "
            f"{100 * p.under_bow:.0f} | {100 * p.afloat_beside:.0f} | {100 * p.submerged_outside:.0f} | "
            f"{100 * p.below_half_draft:.1f} | {p.deepest_m:.1f} |")
