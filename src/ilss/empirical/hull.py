"""Main dimensions and bow angles of a ship hull, measured on its triangle mesh.

The mesh is taken in the world frame at t = 0 with the calm waterline at z = 0; it is turned by
-heading about z so that the ship's x axis (forward, the direction it sails) is +x. Every quantity
is read from horizontal sections of the mesh (the closed polygons where the plane z = const cuts it):

- L (length_m): length of the waterline section (z = 0) along x; B (beam_m): its extent in y;
  T (draught_m): depth of the lowest vertex below the waterline.
- Stem angle phi (to the waterline): the foremost point x_f(z) of the sections at five heights
  -dz .. +dz, dz = min(0.1 T, 0.5 freeboard); the least-squares slope dx_f/dz = 1/tan(phi).
- Entrance angle alpha (waterline half-angle at the stem): atan(y(s1)/s1), y(s) = half the width
  of the waterline section s aft of the stem, s1 = 0.05 B (the chord of the first few metres).
- Bow length L_bow: from the stem aft to the first point where the waterline half-width reaches
  FULL_BREADTH x B/2; parallel middle body L_par: the length over which it stays at least that.
- Flare (from the vertical, at the waterline): at mid-bow (L_bow/2 aft of the stem), but at least s1 aft of
  the foremost points of the sections at z = +-dz (a blunt bow's mid-bow lies on its stem),
  atan((y(+dz) - y(-dz)) / (2 dz)) with y the half-width of those sections.

A vertex lying exactly on a cutting plane counts as just above it, so a ring of vertices on the
waterline gives that ring as the section.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..mesh import TriMesh

#: share of the half beam at which the waterline counts as at full breadth (bow end, parallel body)
FULL_BREADTH = 0.995
_SAMPLES = 2000  # stations along the waterline for L_bow and L_par


@dataclass(frozen=True)
class HullParameters:
    """Waterline dimensions [m] and bow angles [deg] of a hull, as measured by hull_parameters."""

    length_m: float
    beam_m: float
    draught_m: float
    stem_angle_deg: float
    entrance_angle_deg: float
    flare_deg: float
    bow_length_m: float
    parallel_length_m: float


def hull_parameters(mesh: TriMesh, heading_deg: float = 0.0) -> HullParameters:
    """Waterline length, beam, draught, bow and parallel-body lengths and bow angles of a closed hull mesh.

    mesh in the world frame (waterline z = 0), heading = the direction of the ship's bow [deg]; see the
    module docstring for how each quantity is measured. Raises ValueError if the mesh does not cross
    the waterline.
    """
    a = math.radians(heading_deg)
    c, s = math.cos(a), math.sin(a)
    v = mesh.vertices @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])  # world -> ship axes
    tri = mesh.triangles
    wl = hull_section(v, tri, 0.0)
    if not len(wl):
        raise ValueError(f"{mesh.name}: the hull mesh does not cross the waterline z = 0")
    pts = wl.reshape(-1, 2)
    x_aft, x_fp = float(pts[:, 0].min()), float(pts[:, 0].max())
    beam = float(np.ptp(pts[:, 1]))
    draught = float(-v[:, 2].min())
    dz = min(0.1 * draught, 0.5 * float(v[:, 2].max()))
    if not dz > 0:
        raise ValueError(f"{mesh.name}: the hull mesh must reach both below and above the waterline")
    s1 = 0.05 * beam
    entrance = math.degrees(math.atan(half_width(wl, np.array([x_fp - s1]))[0] / s1))
    xs = np.linspace(x_aft, x_fp, _SAMPLES)
    full = half_width(wl, xs) >= FULL_BREADTH * beam / 2
    if not full.any():
        raise ValueError(f"{mesh.name}: no part of the waterline reaches the full beam")
    bow = x_fp - float(xs[full].max())
    # the samples at full breadth span (count - 1) spacings; at most the length aft of the bow
    parallel = min(float(full.sum() - 1) * (x_fp - x_aft) / (_SAMPLES - 1), x_fp - x_aft - bow)
    return HullParameters(x_fp - x_aft, beam, draught, _stem_angle(v, tri, dz), entrance,
                          _flare(v, tri, dz, x_fp - 0.5 * bow, s1), bow, parallel)


def hull_section(v: np.ndarray, tri: np.ndarray, z: float) -> np.ndarray:
    """(S, 2, 2): the segments (two (x, y) end points each) where the plane at height z cuts the mesh."""
    d = v[:, 2] - z
    d = np.where(d == 0.0, np.finfo(float).tiny, d)
    above = d[tri] > 0
    crossing = above.any(axis=1) & ~above.all(axis=1)
    t3 = tri[crossing]
    pts = np.full((len(t3), 3, 2), np.nan)
    for k, (i, j) in enumerate(((0, 1), (1, 2), (2, 0))):
        di, dj = d[t3[:, i]], d[t3[:, j]]
        cut = (di > 0) != (dj > 0)
        w = di[cut] / (di[cut] - dj[cut])
        pi, pj = v[t3[cut, i], :2], v[t3[cut, j], :2]
        pts[cut, k] = pi + w[:, None] * (pj - pi)
    order = np.argsort(np.isnan(pts[:, :, 0]), axis=1, kind="stable")[:, :2]
    return np.take_along_axis(pts, order[:, :, None], axis=1)


def half_width(segments: np.ndarray, xs: np.ndarray) -> np.ndarray:
    """Half the y extent of a section at each x in xs (0 where the section does not reach x)."""
    (x0, y0), (x1, y1) = segments[:, 0].T, segments[:, 1].T
    lo, hi = np.minimum(x0, x1), np.maximum(x0, x1)
    at = (xs[:, None] >= lo) & (xs[:, None] <= hi) & (hi > lo)
    y = y0 + (xs[:, None] - x0) / np.where(hi > lo, x1 - x0, 1.0) * (y1 - y0)
    top = np.where(at, y, -np.inf).max(axis=1, initial=-np.inf)
    bottom = np.where(at, y, np.inf).min(axis=1, initial=np.inf)
    return np.where(np.isfinite(top), 0.5 * (top - bottom), 0.0)


def _flare(v: np.ndarray, tri: np.ndarray, dz: float, x_mid: float, s1: float) -> float:
    """Flare from the vertical [deg]: atan((y(+dz) - y(-dz)) / (2 dz)), y the half-widths of the sections at z = +-dz
    at x_mid, or s1 aft of the foremost point of either section where that lies aft of x_mid [m]."""
    upper, lower = hull_section(v, tri, dz), hull_section(v, tri, -dz)
    x = np.array([min(x_mid, float(upper[:, :, 0].max()) - s1, float(lower[:, :, 0].max()) - s1)])
    return math.degrees(math.atan(float(half_width(upper, x)[0] - half_width(lower, x)[0]) / (2 * dz)))


def _stem_angle(v: np.ndarray, tri: np.ndarray, dz: float) -> float:
    """Stem angle to the waterline [deg] from the foremost points of five sections in -dz..dz."""
    zs = np.linspace(-dz, dz, 5)
    front = [float(hull_section(v, tri, z)[:, :, 0].max()) for z in zs]
    run = float(np.polyfit(zs, front, 1)[0])  # dx/dz = 1/tan(phi)
    return math.degrees(math.atan2(1.0, run))
