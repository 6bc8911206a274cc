"""Where the broken ice lies along a ship's bow in level ice: the channel's width and the pieces' places.

Over the frames from the steady window's start, for the pieces (elements not in the largest cluster, the sheet)
within FORE_M of the stem's waterline: under the bow (inside the waterline's half breadth b(x), so below the
hull's underwater surface), afloat beside it (outside b, centre above -1.5 h), or submerged outside it (outside
b, below -1.5 h: under the intact sheet at the channel's edge); and the share deeper than half the draft. The
channel's width is the gap between the sheet's inner edges (element centres less one element) FORE_M - 10 m to
FORE_M behind the stem. depth_along_hull counts the pieces in stretches of the hull behind the stem by depth.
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


@dataclass(frozen=True)
class ShipGeometry:
    """The ice thickness h and the hull's draft [m], its section at -h/2 (mid-thickness; segments (S, 2, 2) [m]),
    and the sheet's element diameter [m]."""

    h_m: float
    draft_m: float
    section: np.ndarray
    element_m: float


@dataclass(frozen=True)
class Frame:
    """One frame in the ship's axes: each element's distance ahead of the stem at mid-thickness xi [m] (negative:
    behind it), its y from the centre line and |y| [m], its height z [m], the hull's half breadth at mid-thickness
    at its x [m], and whether it belongs to the sheet (the largest cluster, as ilss.analysis.breaking takes it)."""

    xi: np.ndarray
    y: np.ndarray
    abs_y: np.ndarray
    z: np.ndarray
    half_breadth: np.ndarray
    sheet: np.ndarray


def ship_frames(ds, start_s: float) -> tuple[ShipGeometry, list[Frame]]:
    """The run's ship (structure 0) and sheet, and its frames from start_s in the ship's axes."""
    h = float(ds["thickness"].values[0])
    tri = ds["structure_triangles"].values.astype(int)
    v0 = ds["structure_vertices"].values
    section = hull_section(v0, tri, -0.5 * h)
    stem0 = float(np.nanmax(section[:, :, 0]))
    frames = np.flatnonzero(ds["frame_time"].values >= start_s)
    positions, clusters = ds["position"].values, ds["cluster"].values
    ship = ds["structure_position"].values[:, 0]

    def frame(f: int) -> Frame:
        shift = ship[f] - ship[0]
        x, cluster = positions[f], clusters[f]
        y = x[:, 1] - shift[1]
        return Frame(x[:, 0] - (stem0 + shift[0]), y, np.abs(y), x[:, 2], half_width(section, x[:, 0] - shift[0]),
                     cluster == np.argmax(np.bincount(cluster)))

    geometry = ShipGeometry(h, -float(v0[:, 2].min()), section, float(ds["diameter"].values[0]))
    return geometry, [frame(f) for f in frames]


def ice_placement(ds, start_s: float) -> IcePlacement:
    """The broken ice along the bow of the run's ship (structure 0) over its frames from start_s."""
    g, frames = ship_frames(ds, start_s)
    h = g.h_m
    counts = np.zeros(4)
    n, deepest, widths = 0, 0.0, []
    for fr in frames:
        pieces = (fr.xi > -FORE_M) & (fr.xi <= 0.0) & ~fr.sheet
        inside = fr.abs_y < fr.half_breadth
        z = fr.z
        counts += [(pieces & inside).sum(), (pieces & ~inside & (z > -1.5 * h)).sum(),
                   (pieces & ~inside & (z <= -1.5 * h)).sum(), (pieces & (z < -0.5 * g.draft_m)).sum()]
        n += int(pieces.sum())
        deepest = max(deepest, float(-z[pieces].min()) if pieces.any() else 0.0)
        edge = (fr.xi > -FORE_M) & (fr.xi <= -FORE_M + 10.0) & fr.sheet
        left, right = edge & (fr.y > 0), edge & (fr.y < 0)
        if left.any() and right.any():
            widths.append(fr.y[left].min() - fr.y[right].max() - g.element_m)
    share = counts / max(n, 1)
    beam = 2.0 * float(np.nanmax(np.abs(g.section[:, :, 1])))
    return IcePlacement(float(np.mean(widths)) if widths else float("nan"), beam, n / max(len(frames), 1), *share,
                        deepest)


def depth_along_hull(ds, start_s: float, stretch_m: float, stretches: int) -> np.ndarray:
    """The plan area of the broken ice (pi d^2/4 per element not in the sheet, at any distance from the centre line)
    per frame in each of `stretches` stretches of the hull, stretch k from k stretch_m to (k + 1) stretch_m behind
    the stem (xi in (-(k + 1) stretch_m, -k stretch_m]), by depth: near the surface (centre above -1.5 h), submerged
    to half the draft, deeper than that: array (stretches, 3) [m^2]."""
    g, frames = ship_frames(ds, start_s)
    area = np.pi / 4 * ds["diameter"].values ** 2
    out = np.zeros((stretches, 3))
    for fr in frames:
        depth_class = np.where(fr.z > -1.5 * g.h_m, 0, np.where(fr.z > -0.5 * g.draft_m, 1, 2))
        stretch = np.floor(-fr.xi / stretch_m).astype(int)
        keep = ~fr.sheet & (fr.xi <= 0.0) & (stretch < stretches)
        np.add.at(out, (stretch[keep], depth_class[keep]), area[keep])
    return out / max(len(frames), 1)


def placement_cells(p: IcePlacement, between: str = " / ") -> str:
    """Table cells: the shares of the pieces under the bow, afloat beside it and under the sheet [%] (joined by
    `between`: one cell or three), deeper than half the draft [%], and the deepest piece [m]."""
    return (f"{100 * p.under_bow:.0f}{between}{100 * p.afloat_beside:.0f}{between}{100 * p.submerged_outside:.0f} | "
            f"{100 * p.below_half_draft:.1f} | {p.deepest_m:.1f}")


def placement_row(name: str, p: IcePlacement, h: float) -> str:
    """A table row: the channel against B + 2h, the pieces' places in per cent."""
    return (f"| {name} | {p.channel_width_m:.1f} ({p.beam_m + 2 * h:.1f}) | {p.pieces_per_frame:.0f} | "
            f"{placement_cells(p, ' | ')} |")
