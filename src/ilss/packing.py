"""Initial placement of circular floes: size sampling and non-overlapping packing in a rectangle.

All lengths are in metres, areas in square metres; the packing lives in the horizontal (x, y) plane.

Three placement methods are used by :func:`place_disks`:

* **Soft-disk relaxation (random packings).**  Centres start at random (one uniform point in each
  of N randomly chosen cells of a grid with >= N cells, sizes assigned at random), then the
  harmonic overlap energy ``E = sum (overlap)^2`` (disk-disk and disk-wall) is minimised with the
  FIRE algorithm (Bitzek, Koskinen, Gähler, Moseler & Gumbsch 2006, Phys. Rev. Lett. 97, 170201;
  integrator variant of Guénolé et al. 2020, Comput. Mater. Sci. 175, 109584) until no overlap is
  left.  This is the zero-temperature jamming protocol of O'Hern, Silbert, Liu & Nagel 2003
  (Phys. Rev. E 68, 011306): below the jamming concentration the minimum has zero energy.  Contact
  search uses Verlet pair lists with a skin, built on a hierarchy of cell grids (one level per factor
  two in diameter, after Ogarko & Luding 2012, Comput. Phys. Commun. 183, 931) so wide size
  distributions stay linear in cost.  When the target is close to jamming, one over-compression
  (+0.04) and relaxation back is tried.  Disordered disk packings jam at about 0.84 for equal sizes
  and for low-skew size distributions, somewhat higher only for wide, strongly skewed ones (Meer,
  Galoustian, de Falco Manuel & Weeks 2024, arXiv:2404.02316); walls lower this a little.  Measured
  here (10^4 disks): lognormal with spread/mean 0.5 up to ~0.84 with walls and ~0.85 periodic,
  uniform 2-10 m up to ~0.83 / ~0.84.  A disordered polydisperse packing at 0.9 is out of reach
  of the relaxation alone.
* **Perturbed hexagonal lattice.**  For equal sizes above 0.83, and as a fallback for any sizes,
  disks go on the hexagonal lattice with the largest spacing (>= the largest diameter) that offers
  enough sites in the rectangle; surplus sites stay empty, chosen at random, and each disk is
  shifted at random within its slack, so that no pair can overlap.
  The lattice limit is pi / (2 sqrt 3) = 0.9069, less the boundary loss of a finite rectangle.

* **Void filling** (only with ``fill_min_diameter_m``; for targets beyond random jamming, as broken
  ice does with small floes and brash between the big ones).  The largest given disks, up to a
  concentration of 0.82 (lower if that jams), are relaxed as above; then the voids are filled
  greedily, largest empty circle first (as in Apollonian packings).  Candidate points are the local
  maxima of the clearance (distance to the nearest disk or wall) on a sample grid fine enough to hit
  every void that can hold the smallest usable disk, each moved to the circle touching its three
  nearest constraints (the Apollonius problem, with walls as lines), and, after each insertion, the
  circles touching the new disk and two of its nearest neighbours.  They wait in a max-heap keyed by
  clearance; since clearances only shrink as disks are added, the top is re-checked lazily (an
  unchanged one is filled, a changed one moved uphill again and pushed back).  A void gets the
  largest remaining given disk that fits, else a new disk as large as fits (between
  ``fill_min_diameter_m`` and ``fill_max_diameter_m``); given disks that fit nowhere are left out,
  and the last disk is trimmed so that the target is met to within one disk of the fill minimum.
  Clearance queries use a cell grid in which each disk is entered in all cells its bounding box
  touches, searched in rings.  Reached here with a fill minimum of 1 m (~8000 floes, walls /
  periodic): lognormal 1-20 m (mean 6 m, std 3 m) up to ~0.929 / ~0.930, uniform 2-10 m up to ~0.926
  / ~0.927 (a little less in small walled regions); lognormal 2-15 m (mean 6 m, std 2 m) ~0.87 with
  a fill minimum of 2 m, ~0.92 with 1 m, ~0.95 with 0.5 m.  Cost on one core: under 1 s for 10^4
  floes and 7-10 s for 10^5 at 0.90-0.92.  Unequal sizes with a target above 0.84 go straight to
  this method.

If none reaches the target a :class:`ValueError` states the target, the best concentration
reached and the limits that apply.  Everything is driven by the given ``numpy.random.Generator``:
the same seed gives bit-identical output.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from math import erf, sqrt

import numpy as np
from numba import njit

from .kernels.grid import neighbour_cell

__all__ = [
    "HEX_PACKING_LIMIT",
    "RANDOM_JAMMING_EQUAL",
    "PackingResult",
    "place_disks",
    "sample_diameters",
    "truncated_moments",
    "truncated_sampler",
    "truncated_support",
]

HEX_PACKING_LIMIT = float(np.pi / (2.0 * np.sqrt(3.0)))
"""Densest packing of equal disks in the plane (hexagonal lattice), 0.9069."""

RANDOM_JAMMING_EQUAL = 0.84
"""Approximate random (jammed) packing concentration of equal disks."""

_LATTICE_FIRST_EQUAL = 0.83  # equal sizes above this go straight to the lattice
_FILL_RELAX_MAX = 0.84  # with void filling, unequal sizes above this skip the plain relaxation
_FILL_BASE = (0.82, 0.78, 0.72, 0.60)  # base concentrations tried for void filling (first that relaxes)
_CLEARANCE = 1e-6  # relative clearance kept between disks and to walls
_DISTRIBUTIONS = ("fixed", "uniform", "lognormal")


@dataclass(frozen=True)
class PackingResult:
    """Placed disks.

    centres: (N, 2) float64 disk centres [m]; diameters: (N,) float64 [m], same order as centres (the
    order of the input diameters; with void filling the placed input disks in input order, then the
    added ones); concentration: achieved area fraction (disk area / region area); target: the area
    fraction requested (sum of the input disk areas / region area); method: ``"relaxation"``,
    ``"lattice"``, ``"fill"`` (relaxed base plus void filling) or ``"empty"``; sweeps: relaxation
    iterations used; filled: disks added to fill voids; dropped: input disks left out (void filling
    only); source: (N,) int64 index of each disk in the input diameters, -1 for an added disk.
    """

    centres: np.ndarray
    diameters: np.ndarray
    concentration: float
    target: float
    method: str
    sweeps: int = 0
    filled: int = 0
    dropped: int = 0
    source: np.ndarray | None = None

    def __post_init__(self):
        if self.source is None:
            object.__setattr__(self, "source", np.arange(self.diameters.shape[0], dtype=np.int64))


# ----------------------------------------------------------------------------------------------
# size sampling
# ----------------------------------------------------------------------------------------------


def sample_diameters(
    rng: np.random.Generator,
    distribution: str,
    mean_m: float,
    spread_m: float,
    dmin_m: float,
    dmax_m: float,
    total_area_m2: float,
) -> np.ndarray:
    """Draw floe diameters [m] until their disk areas ``pi d^2 / 4`` sum to ``total_area_m2`` [m^2].

    ``distribution``: ``"fixed"`` (all equal to ``mean_m``), ``"uniform"`` (U(mean - spread,
    mean + spread)) or ``"lognormal"`` (arithmetic mean ``mean_m``, standard deviation
    ``spread_m``).  Draws outside [``dmin_m``, ``dmax_m``] are redrawn (truncated distribution).
    The last diameter is trimmed so that the total area is met exactly when the trimmed value stays
    in the support; otherwise it is kept or dropped, whichever is closer (always so for "fixed").
    Returns a float64 array sorted largest first.
    """
    if distribution not in _DISTRIBUTIONS:
        raise ValueError(f"distribution must be one of {_DISTRIBUTIONS}, got {distribution!r}")
    mean_m, spread_m, dmin_m, dmax_m, total = (
        float(v) for v in (mean_m, spread_m, dmin_m, dmax_m, total_area_m2)
    )
    if not all(np.isfinite(v) for v in (mean_m, spread_m, dmin_m, dmax_m, total)):
        raise ValueError("sample_diameters: all parameters must be finite")
    if mean_m <= 0.0 or spread_m < 0.0 or total < 0.0:
        raise ValueError("sample_diameters: need mean_m > 0, spread_m >= 0, total_area_m2 >= 0")
    if not 0.0 <= dmin_m <= dmax_m or dmax_m <= 0.0:
        raise ValueError(f"sample_diameters: need 0 <= dmin_m <= dmax_m, dmax_m > 0; got {dmin_m}, {dmax_m}")
    if total == 0.0:
        return np.empty(0, dtype=np.float64)

    if distribution == "fixed" or spread_m == 0.0:
        if not dmin_m <= mean_m <= dmax_m:
            raise ValueError(f"fixed diameter {mean_m} m outside [{dmin_m}, {dmax_m}] m")
        a = 0.25 * np.pi * mean_m**2
        k = int(np.floor(total / a))
        if (k + 1) * a - total < total - k * a:
            k += 1
        _check_count(k)
        return np.full(k, mean_m, dtype=np.float64)

    draw, lo, hi = truncated_sampler(rng, distribution, mean_m, spread_m, dmin_m, dmax_m, "diameters")
    if distribution == "uniform":
        area_per = 0.25 * np.pi * (hi**3 - lo**3) / (3.0 * (hi - lo))
    else:
        mu, sigma2 = _lognormal_parameters(mean_m, spread_m)
        area_per = 0.25 * np.pi * np.exp(2 * mu + 2 * sigma2)
        area_per = min(max(area_per, 0.25 * np.pi * lo**2), 0.25 * np.pi * hi**2)

    parts: list[np.ndarray] = []
    have = 0.0
    while have < total:
        m = int(np.ceil(1.05 * (total - have) / area_per)) + 16
        _check_count(sum(p.size for p in parts) + m)
        v = draw(m)
        parts.append(v)
        have += float(np.sum(0.25 * np.pi * v * v))
    d = np.concatenate(parts)
    cum = np.cumsum(0.25 * np.pi * d * d)
    k = int(np.searchsorted(cum, total))  # first index with cum >= total
    before = float(cum[k - 1]) if k > 0 else 0.0
    trimmed = np.sqrt(4.0 * (total - before) / np.pi)
    d = d[: k + 1].copy()
    if trimmed >= lo:
        d[k] = trimmed
    elif total - before <= float(cum[k]) - total:
        d = d[:k]
    return np.sort(d)[::-1].copy()


def _lognormal_parameters(mean_m: float, spread_m: float) -> tuple[float, float]:
    """(mu, sigma^2) of ln X for a lognormal X of arithmetic mean m and standard deviation s [m]:
    sigma^2 = ln(1 + (s/m)^2), mu = ln m - sigma^2/2."""
    sigma2 = np.log1p((spread_m / mean_m) ** 2)
    return np.log(mean_m) - 0.5 * sigma2, sigma2


def _lognormal_partial_moment(mu: float, sigma: float, lo: float, hi: float, k: int) -> float:
    """E[X^k; lo <= X <= hi] for ln X ~ N(mu, sigma^2): exp(k mu + k^2 sigma^2/2) (Phi(b - k sigma) - Phi(a - k sigma)),
    a, b = (ln lo - mu)/sigma, (ln hi - mu)/sigma [m^k]; k = 0 is the probability of [lo, hi]."""
    z_lo = (np.log(lo) - mu) / sigma - k * sigma
    z_hi = (np.log(hi) - mu) / sigma - k * sigma
    return float(np.exp(k * mu + 0.5 * (k * sigma) ** 2)) * 0.5 * (erf(z_hi / sqrt(2.0)) - erf(z_lo / sqrt(2.0)))


def truncated_support(distribution: str, mean_m: float, spread_m: float, lo_m: float, hi_m: float,
                      what: str) -> tuple[float, float]:
    """The interval (lo, hi) [m] that the ``"uniform"`` (U(mean - spread, mean + spread)) or ``"lognormal"``
    (arithmetic mean ``mean_m``, standard deviation ``spread_m``) distribution truncated to [``lo_m``, ``hi_m``] draws
    from; a ValueError, naming the values ``what``, where that holds (almost) nothing of it."""
    if distribution == "uniform":
        lo, hi = max(mean_m - spread_m, lo_m), min(mean_m + spread_m, hi_m)
        if lo <= 0.0 or hi <= lo:
            raise ValueError(
                f"uniform {what}: support [{mean_m - spread_m}, {mean_m + spread_m}] m intersected "
                f"with [{lo_m}, {hi_m}] m must be a positive interval"
            )
        return lo, hi
    mu, sigma2 = _lognormal_parameters(mean_m, spread_m)
    lo, hi = max(lo_m, np.finfo(float).tiny), hi_m
    if _lognormal_partial_moment(mu, np.sqrt(sigma2), lo, hi, 0) < 1e-6:
        raise ValueError(
            f"lognormal {what}: [{lo_m}, {hi_m}] m holds almost none of the distribution "
            f"(mean {mean_m} m, std {spread_m} m)"
        )
    return lo, hi


def truncated_sampler(rng: np.random.Generator, distribution: str, mean_m: float, spread_m: float, lo_m: float,
                      hi_m: float, what: str) -> tuple[Callable[[int], np.ndarray], float, float]:
    """(draw, lo, hi): draw(m) gives m values [m] of the distribution truncated to [``lo_m``, ``hi_m``]
    (truncated_support, whose interval is (lo, hi)); draws outside are redrawn."""
    lo, hi = truncated_support(distribution, mean_m, spread_m, lo_m, hi_m, what)
    if distribution == "uniform":
        return (lambda m: rng.uniform(lo, hi, m)), lo, hi
    mu, sigma2 = _lognormal_parameters(mean_m, spread_m)
    sigma = np.sqrt(sigma2)
    acc = _lognormal_partial_moment(mu, sigma, lo, hi, 0)  # the share of the draws kept

    def draw(m: int) -> np.ndarray:
        out = np.empty(0)
        while out.size < m:
            need = m - out.size
            v = rng.lognormal(mu, sigma, int(need / acc * 1.05) + 16)
            v = v[(v >= lo) & (v <= hi)]
            out = np.concatenate([out, v])
        return out[:m]

    return draw, lo, hi


def truncated_moments(distribution: str, mean_m: float, spread_m: float, lo_m: float,
                      hi_m: float) -> tuple[float, float]:
    """Mean and standard deviation [m] of what truncated_sampler draws: ``"fixed"`` (or no spread) mean_m and 0;
    uniform on its interval (lo, hi): (lo + hi)/2 and (hi - lo)/sqrt(12); lognormal: M1/M0 and sqrt(M2/M0 - (M1/M0)^2)
    with M_k = E[X^k; lo <= X <= hi] (_lognormal_partial_moment)."""
    if distribution == "fixed" or spread_m == 0.0:
        return mean_m, 0.0
    lo, hi = truncated_support(distribution, mean_m, spread_m, lo_m, hi_m, "values")
    if distribution == "uniform":
        return 0.5 * (lo + hi), (hi - lo) / sqrt(12.0)
    mu, sigma2 = _lognormal_parameters(mean_m, spread_m)
    m0, m1, m2 = (_lognormal_partial_moment(mu, np.sqrt(sigma2), lo, hi, k) for k in range(3))
    mean = m1 / m0
    return mean, sqrt(max(m2 / m0 - mean * mean, 0.0))


def _check_count(n: int) -> None:
    if n > 200_000_000:
        raise ValueError(f"too many floes requested ({n}); check the units of total_area_m2")


# ----------------------------------------------------------------------------------------------
# numba kernels: cell grids, pair lists, FIRE relaxation
# ----------------------------------------------------------------------------------------------


@njit(cache=True, inline="always")
def _wall_push(v, vmin, vmax, r):
    """Overlap correction of a disk of radius r at coordinate v with the walls at vmin and vmax [m]."""
    ov = vmin + r - v
    if ov <= 0.0:
        ov = min(0.0, vmax - r - v)
    return ov


@njit(cache=True)
def _min_image(d, L, h, periodic):
    if periodic:
        if d > h:
            d -= L
        elif d < -h:
            d += L
    return d


@njit(cache=True)
def _wrap(v, lo, L):
    v = (v - lo) % L
    if v >= L:  # rounding of tiny negative values
        v = 0.0
    return lo + v


@njit(cache=True)
def _cell_of(v, vmin, L, n):
    c = int((v - vmin) / L * n)
    if c < 0:
        return 0
    if c >= n:
        return n - 1
    return c


@njit(cache=True)
def _build_pairs(x, y, rad, lev, lev_nx, lev_ny, lev_off, xmin, ymin, lx, ly, px, py, s, skin, pi, pj):
    """Verlet pairs (i, j) with centre distance < s (r_i + r_j) + skin, each pair once.

    Disk j looks in the 3x3 cells around it on its own level (partners i with lev == lev_j taken only
    when i < j) and on every coarser level (all partners).  Returns the pair count; when it exceeds
    the capacity of pi/pj only the count is meaningful and the caller retries with more room.
    """
    n = x.shape[0]
    ncell = lev_off[lev_off.shape[0] - 1]
    cell = np.empty(n, np.int64)
    for i in range(n):
        m = lev[i]
        cell[i] = (
            lev_off[m] + _cell_of(y[i], ymin, ly, lev_ny[m]) * lev_nx[m] + _cell_of(x[i], xmin, lx, lev_nx[m])
        )
    start = np.zeros(ncell + 1, np.int64)
    for i in range(n):
        start[cell[i] + 1] += 1
    for c in range(ncell):
        start[c + 1] += start[c]
    fill = start[:ncell].copy()
    items = np.empty(n, np.int64)
    for i in range(n):
        c = cell[i]
        items[fill[c]] = i
        fill[c] += 1
    cap = pi.shape[0]
    hx = 0.5 * lx
    hy = 0.5 * ly
    npairs = 0
    for j in range(n):
        lj = lev[j]
        xj = x[j]
        yj = y[j]
        rj = rad[j]
        for m in range(lj, -1, -1):
            nx = lev_nx[m]
            ny = lev_ny[m]
            cx = _cell_of(xj, xmin, lx, nx)
            cy = _cell_of(yj, ymin, ly, ny)
            for oy in range(-1, 2):
                iy = neighbour_cell(cy, oy, ny, py)
                if iy < 0:
                    continue
                for ox in range(-1, 2):
                    ix = neighbour_cell(cx, ox, nx, px)
                    if ix < 0:
                        continue
                    c = lev_off[m] + iy * nx + ix
                    for k in range(start[c], start[c + 1]):
                        i = items[k]
                        if m == lj and i >= j:
                            continue
                        dx = _min_image(xj - x[i], lx, hx, px)
                        dy = _min_image(yj - y[i], ly, hy, py)
                        cut = s * (rj + rad[i]) + skin
                        if dx * dx + dy * dy < cut * cut:
                            if npairs < cap:
                                pi[npairs] = i
                                pj[npairs] = j
                            npairs += 1
    return npairs


@njit(cache=True)
def _pair_forces(x, y, pi, pj, prr, npairs, lx, ly, px, py, fx, fy):
    """Add harmonic overlap forces of the listed pairs (contact distance prr) to fx, fy.

    Returns (largest relative overlap, sum of squared relative overlaps).
    """
    hx = 0.5 * lx
    hy = 0.5 * ly
    maxov = 0.0
    e = 0.0
    for k in range(npairs):
        i = pi[k]
        j = pj[k]
        dx = _min_image(x[j] - x[i], lx, hx, px)
        dy = _min_image(y[j] - y[i], ly, hy, py)
        rr = prr[k]
        d2 = dx * dx + dy * dy
        if d2 == 0.0:  # coincident centres: push apart along a deterministic direction
            a = 2.399963229728653 * (i + j)
            dx = 1e-9 * rr * np.cos(a)
            dy = 1e-9 * rr * np.sin(a)
            d2 = dx * dx + dy * dy
        # branch-free: pairs out of contact contribute zero
        d = np.sqrt(d2)
        ov = max(rr - d, 0.0)
        q = ov / rr
        maxov = max(maxov, q)
        e += q * q
        c = ov / d
        fx[i] -= c * dx
        fy[i] -= c * dy
        fx[j] += c * dx
        fy[j] += c * dy
    return maxov, e


@njit(cache=True)
def _spatial_order(x, y, xmin, ymin, lx, ly, cs):
    """Permutation that sorts disks by cell (row-major) for memory locality."""
    n = x.shape[0]
    nx = max(1, min(int(lx / cs), 4096))
    ny = max(1, min(int(ly / cs), max(1, (4 * n) // nx + 1)))
    key = np.empty(n, np.int64)
    start = np.zeros(nx * ny + 1, np.int64)
    for i in range(n):
        k = _cell_of(y[i], ymin, ly, ny) * nx + _cell_of(x[i], xmin, lx, nx)
        key[i] = k
        start[k + 1] += 1
    for c in range(nx * ny):
        start[c + 1] += start[c]
    perm = np.empty(n, np.int64)
    for i in range(n):  # stable counting sort
        perm[start[key[i]]] = i
        start[key[i]] += 1
    return perm


@njit(cache=True)
def _relax(
    x,
    y,
    rad,
    lev,
    ids,
    lev_nx,
    lev_ny,
    lev_off,
    xmin,
    xmax,
    ymin,
    ymax,
    px,
    py,
    s,
    skin,
    tol,
    max_steps,
    order_cs,
    rref,
):
    """FIRE minimisation of the overlap energy at diameter scale s (in place; arrays get reordered).

    Harmonic contacts of unit stiffness, walls as contacts; unit masses up to radius rref, mass
    proportional to radius above (big disks have proportionally more contacts).  Stops when the largest
    relative overlap is below tol (success), after max_steps, or when the energy stagnates
    (jammed).  Returns (largest relative overlap, steps taken).
    """
    n = x.shape[0]
    lx = xmax - xmin
    ly = ymax - ymin
    vx = np.zeros(n)
    vy = np.zeros(n)
    fx = np.zeros(n)
    fy = np.zeros(n)
    x0 = np.empty(n)
    y0 = np.empty(n)
    cap = 4 * n + 16
    pi = np.empty(cap, np.int32)
    pj = np.empty(cap, np.int32)
    prr = np.empty(cap)
    npairs = 0
    rebuild = True
    dt = 0.1
    dtmax = 0.5
    dtmin = 2e-3
    alpha = 0.1
    npos = 0
    maxov = np.inf
    e_ref = np.inf
    e_win = np.inf
    lim2 = 0.25 * skin * skin
    step = 0
    while True:
        if rebuild:
            perm = _spatial_order(x, y, xmin, ymin, lx, ly, order_cs)
            x[:] = x[perm]
            y[:] = y[perm]
            vx[:] = vx[perm]
            vy[:] = vy[perm]
            rad[:] = rad[perm]
            lev[:] = lev[perm]
            ids[:] = ids[perm]
            while True:
                npairs = _build_pairs(
                    x, y, rad, lev, lev_nx, lev_ny, lev_off, xmin, ymin, lx, ly, px, py, s, skin, pi, pj
                )
                if npairs <= cap:
                    break
                cap = int(1.25 * npairs) + 16
                pi = np.empty(cap, np.int32)
                pj = np.empty(cap, np.int32)
                prr = np.empty(cap)
            for k in range(npairs):
                prr[k] = s * (rad[pi[k]] + rad[pj[k]])
            x0[:] = x
            y0[:] = y
            rebuild = False
        maxov, e = _pair_forces(x, y, pi, pj, prr, npairs, lx, ly, px, py, fx, fy)
        # walls, and the FIRE power / norms
        p = 0.0
        vv = 0.0
        ff = 0.0
        for i in range(n):
            r = s * rad[i]
            if not px:
                ov = _wall_push(x[i], xmin, xmax, r)
                if ov != 0.0:
                    fx[i] += ov
                    q = abs(ov) / r
                    e += q * q
                    maxov = max(maxov, q)
            if not py:
                ov = _wall_push(y[i], ymin, ymax, r)
                if ov != 0.0:
                    fy[i] += ov
                    q = abs(ov) / r
                    e += q * q
                    maxov = max(maxov, q)
            if rad[i] > rref:  # mass ~ diameter above the reference size (steadier steps)
                wi = rref / rad[i]
                fx[i] *= wi
                fy[i] *= wi
            p += vx[i] * fx[i] + vy[i] * fy[i]
            vv += vx[i] * vx[i] + vy[i] * vy[i]
            ff += fx[i] * fx[i] + fy[i] * fy[i]
        if maxov < tol or step >= max_steps:
            break
        e_win = min(e_win, e)
        if step % 500 == 0:
            if step >= 1500 and e_win > 0.9 * e_ref:
                break  # jammed: the energy no longer decreases
            e_ref = e_win
            e_win = np.inf
        c_v = 1.0
        c_f = 0.0
        back = 0.0
        if p > 0.0:
            c_v = 1.0 - alpha
            c_f = alpha * np.sqrt(vv / ff) if ff > 0.0 else 0.0
            npos += 1
            if npos > 5:
                dt = min(1.1 * dt, dtmax)
                alpha *= 0.99
        else:
            npos = 0
            dt = max(0.5 * dt, dtmin)
            alpha = 0.1
            back = 0.5 * dt
            c_v = 0.0
        for i in range(n):
            if back > 0.0:
                x[i] -= back * vx[i]
                y[i] -= back * vy[i]
            vxi = c_v * vx[i] + c_f * fx[i] + dt * fx[i]
            vyi = c_v * vy[i] + c_f * fy[i] + dt * fy[i]
            vx[i] = vxi
            vy[i] = vyi
            xi = x[i] + dt * vxi
            yi = y[i] + dt * vyi
            if px:
                xi = _wrap(xi, xmin, lx)
            if py:
                yi = _wrap(yi, ymin, ly)
            x[i] = xi
            y[i] = yi
            fx[i] = 0.0
            fy[i] = 0.0
            ddx = _min_image(xi - x0[i], lx, 0.5 * lx, px)
            ddy = _min_image(yi - y0[i], ly, 0.5 * ly, py)
            if ddx * ddx + ddy * ddy > lim2:
                rebuild = True
        step += 1
    return maxov, step


@njit(cache=True)
def _feasible_scale(x, y, rad, lev, lev_nx, lev_ny, lev_off, xmin, xmax, ymin, ymax, px, py, smax):
    """Largest diameter scale (<= smax) at which the configuration has no overlap."""
    n = x.shape[0]
    lx = xmax - xmin
    ly = ymax - ymin
    s = smax
    for i in range(n):
        if not px:
            s = min(s, (x[i] - xmin) / rad[i], (xmax - x[i]) / rad[i])
        if not py:
            s = min(s, (y[i] - ymin) / rad[i], (ymax - y[i]) / rad[i])
    cap = 4 * n + 16
    while True:
        pi = np.empty(cap, np.int64)
        pj = np.empty(cap, np.int64)
        npairs = _build_pairs(
            x, y, rad, lev, lev_nx, lev_ny, lev_off, xmin, ymin, lx, ly, px, py, smax, 0.0, pi, pj
        )
        if npairs <= cap:
            break
        cap = npairs + 16
    for k in range(npairs):
        i = pi[k]
        j = pj[k]
        dx = _min_image(x[j] - x[i], lx, 0.5 * lx, px)
        dy = _min_image(y[j] - y[i], ly, 0.5 * ly, py)
        s = min(s, np.sqrt(dx * dx + dy * dy) / (rad[i] + rad[j]))
    return max(s, 0.0)


# ----------------------------------------------------------------------------------------------
# grid hierarchy (numpy set-up, once per call)
# ----------------------------------------------------------------------------------------------


def _levels(d_sorted: np.ndarray, cut_scale: float, skin: float, lx: float, ly: float):
    """Level of each disk (diameters sorted largest first) and the cell grid of each level."""
    n = d_sorted.size
    starts = [0]
    while len(starts) < 10:
        thr = 0.5 * d_sorted[starts[-1]]
        end = int(np.searchsorted(-d_sorted, -thr, side="left"))  # count of d > thr
        if end >= n or end <= starts[-1]:
            break
        starts.append(end)
    starts.append(n)
    bounds = np.asarray(starts, dtype=np.int64)
    nlev = bounds.size - 1
    lev = np.repeat(np.arange(nlev, dtype=np.int64), np.diff(bounds))
    nxs = np.empty(nlev, np.int64)
    nys = np.empty(nlev, np.int64)
    for m in range(nlev):
        cs = cut_scale * d_sorted[bounds[m]] + skin  # >= any contact distance on this level
        nx = max(1, int(lx // cs))
        ny = max(1, int(ly // cs))
        cap = max(64, 4 * int(bounds[m + 1] - bounds[m]))
        if nx * ny > cap:  # few disks on a fine level: coarser cells are still valid
            f = np.sqrt(nx * ny / cap)
            nx = max(1, int(nx / f))
            ny = max(1, int(ny / f))
        nxs[m] = nx
        nys[m] = ny
    off = np.concatenate([[0], np.cumsum(nxs * nys)]).astype(np.int64)
    return lev, nxs, nys, off


# ----------------------------------------------------------------------------------------------
# hexagonal lattice
# ----------------------------------------------------------------------------------------------


def _hex_layout(n: int, w: float, h: float, dl: float, per_a: bool, per_b: bool):
    """Best hexagonal-like layout with rows along the first axis (length w, periodic per_a).

    Returns (nearest-neighbour distance, rows, sites per even row, odd rows have one fewer, spacing
    along rows, row spacing) maximising the neighbour distance among layouts with >= n sites, or None.
    """
    best = None
    if (not per_a and w < dl) or (not per_b and h < dl):
        return None
    span_a = w if per_a else w - dl
    span_b = h if per_b else h - dl
    nr_max = int(span_b / (0.5 * dl)) + 2
    for nr in range(1, nr_max + 1):
        if per_b:
            if nr > 1 and nr % 2:
                continue
            ay = h / nr
        else:
            ay = span_b / (nr - 1) if nr > 1 else np.inf
        for fewer in (False, True):
            if per_a and fewer:
                continue
            n_odd_rows = nr // 2
            # sites: (nr - n_odd_rows) * nc + n_odd_rows * (nc - fewer) >= n
            nc = int(np.ceil((n + (n_odd_rows if fewer else 0)) / nr))
            if fewer and nr > 1:
                nc = max(nc, 2)
            nc = max(nc, 1)
            if per_a:
                ax = w / nc
            elif nr == 1 or fewer:
                ax = span_a / (nc - 1) if nc > 1 else np.inf
            else:
                ax = span_a / (nc - 0.5)
            if nr == 1:
                dist = ax
                if per_b:
                    dist = min(dist, h)
            else:
                dist = min(ax, np.hypot(0.5 * ax, ay), 2.0 * ay)
                if per_b and nr == 2:
                    dist = min(dist, np.hypot(0.5 * ax, h - ay))
            if per_a:
                dist = min(dist, w)
            if best is None or dist > best[0]:
                best = (dist, nr, nc, fewer, ax, ay)
    return best


def _lattice_sites(n, lx, ly, dl, px, py):
    """Lattice sites (>= n, centred in a box [0, lx] x [0, ly]) and neighbour distance, best orientation."""
    cand = []
    a = _hex_layout(n, lx, ly, dl, px, py)
    if a is not None:
        cand.append((a[0], False, a))
    b = _hex_layout(n, ly, lx, dl, py, px)
    if b is not None:
        cand.append((b[0], True, b))
    if not cand:
        return None, 0.0
    dist, swapped, (_, nr, nc, fewer, ax, ay) = max(cand, key=lambda t: t[0])
    w, h = (ly, lx) if swapped else (lx, ly)
    per_a, per_b = (py, px) if swapped else (px, py)
    rows = np.arange(nr)
    counts = np.where((rows % 2 == 1) & fewer, nc - 1, nc)
    row_of = np.repeat(rows, counts)
    col = np.arange(row_of.size) - np.repeat(np.cumsum(counts) - counts, counts)
    a0 = 0.0 if per_a else 0.5 * dl
    if not per_a and nc == 1 and not fewer:
        a0 = 0.5 * dl if nr > 1 else 0.5 * w
    ua = a0 + (col + 0.5 * (row_of % 2)) * (ax if np.isfinite(ax) else 0.0)
    if per_b:
        ub = (row_of + 0.5) * ay if nr > 1 else np.full(row_of.size, 0.5 * h)
    else:
        ub = 0.5 * dl + row_of * ay if nr > 1 else np.full(row_of.size, 0.5 * h)
    if swapped:
        return np.column_stack([ub, ua]), dist
    return np.column_stack([ua, ub]), dist


# ----------------------------------------------------------------------------------------------
# void filling: largest empty circles, lazy greedy insertion (numba)
# ----------------------------------------------------------------------------------------------
#
# Geometry is passed as geo = [xmin, xmax, ymin, ymax, lx, ly, hx, hy] (hx, hy: grid cell sizes) and
# igeo = [nx, ny, periodic_x, periodic_y].  The grid is a set of linked lists (head per cell, nxt per
# entry); every disk is entered in all cells that its bounding box touches, each entry carrying the
# disk's index (eid) and centre and radius (ed), so that a query reads only the entry arrays.
# A constraint is a disk surface (kind 0) or a wall of a non-periodic direction (kind 1, id 0..3 for
# x = xmin, x = xmax, y = ymin, y = ymax).  Query results: oi[t] = (kind, id), of[t] = (surface
# distance, cx, cy, radius) with (cx, cy) the centre of the nearest image relative to the query point
# for a disk and the inward normal for a wall, sorted by distance.

_KNEAR = 4  # nearest constraints kept for the children of an inserted disk
# integer constants as int64 values: literal ints would make numba compile one specialisation each
_I0, _I1, _I2, _I3 = (np.int64(v) for v in range(4))


@njit(cache=True)
def _top_insert(cnt, kmax, kind, idx, d, cx, cy, rr, oi, of):
    """Insert one constraint into the sorted top-kmax list (disks deduplicated); returns the length."""
    if cnt == kmax and d >= of[cnt - 1, 0]:
        return cnt
    if kind == 0:
        for t in range(cnt):
            if oi[t, 0] == 0 and oi[t, 1] == idx:
                return cnt
    t = cnt if cnt < kmax else kmax - 1
    while t > 0 and of[t - 1, 0] > d:
        oi[t, 0] = oi[t - 1, 0]
        oi[t, 1] = oi[t - 1, 1]
        for u in range(4):
            of[t, u] = of[t - 1, u]
        t -= 1
    oi[t, 0] = kind
    oi[t, 1] = idx
    of[t, 0] = d
    of[t, 1] = cx
    of[t, 2] = cy
    of[t, 3] = rr
    return cnt + 1 if cnt < kmax else cnt


@njit(cache=True)
def _scan_cell(c, qx, qy, bound, kmax, cnt, head, nxt, eid, ed, lx, ly, px, py, oi, of):
    e = head[c]
    hlx = 0.5 * lx
    hly = 0.5 * ly
    while e >= 0:
        dx = _min_image(ed[e, 0] - qx, lx, hlx, px)
        dy = _min_image(ed[e, 1] - qy, ly, hly, py)
        rr = ed[e, 2]
        lim = bound if cnt < kmax else min(bound, of[kmax - 1, 0])
        dc = lim + rr
        d2 = dx * dx + dy * dy
        if d2 < dc * dc:
            d = np.sqrt(d2) - rr
            if d < lim:
                cnt = _top_insert(cnt, kmax, _I0, eid[e], d, dx, dy, rr, oi, of)
        e = nxt[e]
    return cnt


@njit(cache=True)
def _near(qx, qy, bound, kmax, head, nxt, eid, ed, geo, igeo, oi, of):
    """The (up to) kmax nearest constraints of point q closer than ``bound``; returns their number.

    Cells are visited in square rings around the cell of q, stopping once a ring lies farther than
    the kmax-th distance found (or bound).  In a small periodic region rings may wrap onto cells seen
    before; that costs time only, as disks are deduplicated.
    """
    xmin = geo[0]
    xmax = geo[1]
    ymin = geo[2]
    ymax = geo[3]
    lx = geo[4]
    ly = geo[5]
    hx = geo[6]
    hy = geo[7]
    nx = igeo[0]
    ny = igeo[1]
    px = igeo[2] != 0
    py = igeo[3] != 0
    cnt = np.int64(0)
    if not px:
        d = qx - xmin
        if d < bound:
            cnt = _top_insert(cnt, kmax, _I1, _I0, d, 1.0, 0.0, 0.0, oi, of)
        d = xmax - qx
        if d < bound:
            cnt = _top_insert(cnt, kmax, _I1, _I1, d, -1.0, 0.0, 0.0, oi, of)
    if not py:
        d = qy - ymin
        if d < bound:
            cnt = _top_insert(cnt, kmax, _I1, _I2, d, 0.0, 1.0, 0.0, oi, of)
        d = ymax - qy
        if d < bound:
            cnt = _top_insert(cnt, kmax, _I1, _I3, d, 0.0, -1.0, 0.0, oi, of)
    hmin = min(hx, hy)
    kr = int(bound / hmin) + 1
    cx0 = min(max(int(np.floor((qx - xmin) / hx)), 0), nx - 1)
    cy0 = min(max(int(np.floor((qy - ymin) / hy)), 0), ny - 1)
    for k in range(kr + 1):
        lim = bound if cnt < kmax else min(bound, of[kmax - 1, 0])
        if k >= 1 and (k - 1) * hmin >= lim:
            break
        for iy in range(cy0 - k, cy0 + k + 1):
            if not py and (iy < 0 or iy >= ny):
                continue
            cyw = iy % ny if py else iy
            step = 1 if (k == 0 or iy == cy0 - k or iy == cy0 + k) else 2 * k
            for ix in range(cx0 - k, cx0 + k + 1, step):
                if px or 0 <= ix < nx:
                    c = cyw * nx + (ix % nx if px else ix)
                    cnt = _scan_cell(c, qx, qy, bound, kmax, cnt, head, nxt, eid, ed, lx, ly, px, py, oi, of)
    return cnt


@njit(cache=True)
def _stamp(i, xi, yi, ri, head, nxt, eid, ed, ne, geo, igeo):
    """Enter disk i in every grid cell its bounding box touches; returns the new entry count."""
    xmin = geo[0]
    ymin = geo[2]
    hx = geo[6]
    hy = geo[7]
    nx = igeo[0]
    ny = igeo[1]
    px = igeo[2] != 0
    py = igeo[3] != 0
    ix0 = int(np.floor((xi - ri - xmin) / hx))
    ix1 = int(np.floor((xi + ri - xmin) / hx))
    iy0 = int(np.floor((yi - ri - ymin) / hy))
    iy1 = int(np.floor((yi + ri - ymin) / hy))
    if px:
        if ix1 - ix0 + 1 >= nx:
            ix0 = 0
            ix1 = nx - 1
    else:
        ix0 = max(ix0, 0)
        ix1 = min(ix1, nx - 1)
    if py:
        if iy1 - iy0 + 1 >= ny:
            iy0 = 0
            iy1 = ny - 1
    else:
        iy0 = max(iy0, 0)
        iy1 = min(iy1, ny - 1)
    for iy in range(iy0, iy1 + 1):
        cyw = iy % ny if py else iy
        for ix in range(ix0, ix1 + 1):
            c = cyw * nx + (ix % nx if px else ix)
            eid[ne] = i
            ed[ne, 0] = xi
            ed[ne, 1] = yi
            ed[ne, 2] = ri
            nxt[ne] = head[c]
            head[c] = ne
            ne += 1
    return ne


@njit(cache=True)
def _stamp_count(rr, geo):
    """Upper bound of the grid entries of a disk of radius rr."""
    return (int(2.0 * rr / geo[6]) + 2) * (int(2.0 * rr / geo[7]) + 2)


@njit(cache=True)
def _apollonius(k0, x0, y0, r0, k1, x1, y1, r1, k2, x2, y2, r2, sol):
    """Circles of radius rho > 0 touching three constraints from outside (at least one a disk).

    Disk (kind 0): centre (x, y), radius r: |p - c| = r + rho.  Wall (kind 1): inward normal (x, y),
    distance r of the origin from it: n . p + r = rho.  The differences of the disk equations and the
    wall equations are linear in (px, py, rho); the first disk closes the system with a quadratic in
    rho.  Writes up to two solutions (px, py, rho) into sol; returns their number.
    """
    kinds = (k0, k1, k2)
    ax = (x0, x1, x2)
    ay = (y0, y1, y2)
    ar = (r0, r1, r2)
    ref = -1
    for t in range(3):
        if kinds[t] == 0:
            ref = t
            break
    if ref < 0:
        return 0
    xr = ax[ref]
    yr = ay[ref]
    rr = ar[ref]
    la = np.zeros(2)
    lb = np.zeros(2)
    lc = np.zeros(2)
    le = np.zeros(2)
    m = 0
    for t in range(3):
        if t == ref:
            continue
        if kinds[t] == 0:
            la[m] = 2.0 * (xr - ax[t])
            lb[m] = 2.0 * (yr - ay[t])
            lc[m] = 2.0 * (rr - ar[t])
            le[m] = (ar[t] * ar[t] - rr * rr) - (ax[t] * ax[t] + ay[t] * ay[t]) + (xr * xr + yr * yr)
        else:
            la[m] = ax[t]
            lb[m] = ay[t]
            lc[m] = -1.0
            le[m] = -ar[t]
        m += 1
    det = la[0] * lb[1] - la[1] * lb[0]
    scale = (abs(la[0]) + abs(lb[0])) * (abs(la[1]) + abs(lb[1]))
    if not abs(det) > 1e-10 * scale:
        return 0
    px0 = (le[0] * lb[1] - le[1] * lb[0]) / det
    px1 = (-lc[0] * lb[1] + lc[1] * lb[0]) / det
    py0 = (la[0] * le[1] - la[1] * le[0]) / det
    py1 = (-la[0] * lc[1] + la[1] * lc[0]) / det
    u0 = px0 - xr
    v0 = py0 - yr
    qa = px1 * px1 + py1 * py1 - 1.0
    qb = 2.0 * (u0 * px1 + v0 * py1 - rr)
    qc = u0 * u0 + v0 * v0 - rr * rr
    ns = 0
    if abs(qa) < 1e-12:
        if qb != 0.0:
            rho = -qc / qb
            if rho > 0.0 and np.isfinite(rho):
                sol[0, 0] = px0 + px1 * rho
                sol[0, 1] = py0 + py1 * rho
                sol[0, 2] = rho
                ns = 1
        return ns
    disc = qb * qb - 4.0 * qa * qc
    if disc < 0.0:
        return 0
    sq = np.sqrt(disc)
    q = -0.5 * (qb + sq) if qb >= 0.0 else -0.5 * (qb - sq)
    for rho in (q / qa, qc / q if q != 0.0 else -1.0):
        if rho > 0.0 and np.isfinite(rho):
            sol[ns, 0] = px0 + px1 * rho
            sol[ns, 1] = py0 + py1 * rho
            sol[ns, 2] = rho
            ns += 1
    return ns


@njit(cache=True)
def _clearance(qx, qy, bound, head, nxt, eid, ed, geo, igeo, wi, wf):
    """Distance from q to the nearest disk surface or wall (negative inside a disk), capped at bound."""
    c = _near(qx, qy, bound, _I1, head, nxt, eid, ed, geo, igeo, wi, wf)
    return wf[0, 0] if c > 0 else bound


@njit(cache=True)
def _place_point(qx, qy, dx, dy, geo, igeo, out):
    """q + (dx, dy), wrapped in periodic directions, into out[0:2]; False if outside the region."""
    sx = qx + dx
    sy = qy + dy
    if igeo[2]:
        sx = _wrap(sx, geo[0], geo[4])
    elif not geo[0] < sx < geo[1]:
        return False
    if igeo[3]:
        sy = _wrap(sy, geo[2], geo[5])
    elif not geo[2] < sy < geo[3]:
        return False
    out[0] = sx
    out[1] = sy
    return True


@njit(cache=True)
def _climb(qx, qy, c, rcap, head, nxt, eid, ed, geo, igeo, oi, of, wi, wf, sol, out):
    """Move q uphill in clearance: to the circle touching its three nearest constraints, repeatedly.

    Writes the best point found and its clearance (capped at rcap) into out[0:3].
    """
    bx = qx
    by = qy
    bc = min(c, rcap)
    bound = 4.0 * rcap + 2.0 * max(geo[6], geo[7])
    pt = np.empty(2)
    for _ in range(6):
        cnt = _near(bx, by, bound, _I3, head, nxt, eid, ed, geo, igeo, oi, of)
        if cnt < 3:
            break
        ns = _apollonius(
            oi[0, 0], of[0, 1], of[0, 2], of[0, 0] if oi[0, 0] else of[0, 3],
            oi[1, 0], of[1, 1], of[1, 2], of[1, 0] if oi[1, 0] else of[1, 3],
            oi[2, 0], of[2, 1], of[2, 2], of[2, 0] if oi[2, 0] else of[2, 3],
            sol,
        )
        ox = bx
        oy = by
        improved = False
        for s in range(ns):
            if not _place_point(ox, oy, sol[s, 0], sol[s, 1], geo, igeo, pt):
                continue
            rho = min(sol[s, 2], rcap)
            cs = _clearance(pt[0], pt[1], rho * (1.0 + 1e-9), head, nxt, eid, ed, geo, igeo, wi, wf)
            if cs > bc * (1.0 + 1e-9) + 1e-12:
                bx = pt[0]
                by = pt[1]
                bc = cs
                improved = True
        if not improved:
            break
    out[0] = bx
    out[1] = by
    out[2] = min(bc, rcap)


@njit(cache=True)
def _heap_push(hk, hc, hn, key, cand):
    """Max-heap on key (ties: smaller candidate index first); returns the new size."""
    i = hn
    hk[i] = key
    hc[i] = cand
    while i > 0:
        p = (i - 1) >> 1
        if hk[p] > hk[i] or (hk[p] == hk[i] and hc[p] < hc[i]):
            break
        hk[p], hk[i] = hk[i], hk[p]
        hc[p], hc[i] = hc[i], hc[p]
        i = p
    return hn + 1


@njit(cache=True)
def _heap_pop(hk, hc, hn):
    """Remove the top (hk[0], hc[0]); returns the new size."""
    hn -= 1
    hk[0] = hk[hn]
    hc[0] = hc[hn]
    i = 0
    while True:
        a = 2 * i + 1
        if a >= hn:
            break
        b = a + 1
        if b < hn and (hk[b] > hk[a] or (hk[b] == hk[a] and hc[b] < hc[a])):
            a = b
        if hk[i] > hk[a] or (hk[i] == hk[a] and hc[i] < hc[a]):
            break
        hk[a], hk[i] = hk[i], hk[a]
        hc[a], hc[i] = hc[i], hc[a]
        i = a
    return hn


@njit(cache=True)
def _grow(a, n):
    """1-d a copied into a longer array (at least n, at least twice as long)."""
    b = np.empty(max(2 * a.shape[0], n), a.dtype)
    for i in range(a.shape[0]):
        b[i] = a[i]
    return b


@njit(cache=True)
def _grow3(a, n):
    """(m, 3) a copied into a longer array (at least n rows, at least twice as many)."""
    b = np.empty((max(2 * a.shape[0], n), 3))
    for i in range(a.shape[0]):
        b[i, 0] = a[i, 0]
        b[i, 1] = a[i, 1]
        b[i, 2] = a[i, 2]
    return b


@njit(cache=True)
def _fill_voids(x0, y0, r0, src0, pool_d, pool_src, geo, igeo, g, fill_min, fill_cap, area_goal, area0, gap):
    """Greedy void filling, largest empty circle first; see :func:`_place_fill`.

    Candidate points sit in a max-heap keyed by their clearance (distance to the nearest disk or wall):
    local maxima of the clearance on a sample grid of spacing g, each moved uphill by :func:`_climb`,
    and, after each insertion, the circles touching the new disk and two of the four constraints
    nearest to it.  Clearances only shrink as disks are added, so the top is re-evaluated lazily:
    unchanged -> a disk goes there; changed -> the point is moved uphill again (at most 4 times) and
    pushed back.  The disk is the largest unused one of pool_d (sorted largest first) that fits, else
    a new one as large as fits, at most fill_cap, if at least fill_min; the last one is trimmed so that
    the area reaches area_goal exactly, if it stays >= fill_min.  Disk surfaces keep a gap >= gap.
    When the heap runs dry below area_goal, the sample grid is scanned again (at most 3 passes).
    Input disks are entered in a spatial order for memory locality; their order in the output is kept.

    Returns (x, y, r, src, n, filled, area): the first n entries are valid; src is pool_src of a pool
    disk, src0 of an input disk and -1 for a new one; filled counts the new ones.
    """
    n = x0.shape[0]
    cap = max(2 * n, 1024)
    x = np.empty(cap)
    y = np.empty(cap)
    r = np.empty(cap)
    src = np.empty(cap, np.int64)
    for i in range(n):
        x[i] = x0[i]
        y[i] = y0[i]
        r[i] = r0[i]
        src[i] = src0[i]
    nx = igeo[0]
    ny = igeo[1]
    head = np.full(nx * ny, -1, np.int64)
    ne_cap = 1024
    for i in range(n):
        ne_cap += _stamp_count(r[i], geo)
    ne_cap = 2 * ne_cap
    nxt = np.empty(ne_cap, np.int64)
    eid = np.empty(ne_cap, np.int64)
    ed = np.empty((ne_cap, 3))
    ne = np.int64(0)
    kn = np.int64(_KNEAR)
    perm = _spatial_order(x0, y0, geo[0], geo[2], geo[4], geo[5], max(geo[6], geo[7]))
    for i in perm:
        ne = _stamp(i, x[i], y[i], r[i], head, nxt, eid, ed, ne, geo, igeo)
    oi = np.zeros((_KNEAR, 2), np.int64)
    of = np.zeros((_KNEAR, 4))
    wi = np.zeros((_KNEAR, 2), np.int64)
    wf = np.zeros((_KNEAR, 4))
    sol = np.zeros((2, 3))
    sol2 = np.zeros((2, 3))
    out = np.zeros(3)
    pt = np.zeros(2)
    # pool: the largest unused disk <= a size, through a "next unused" forest with path halving
    npool = pool_d.shape[0]
    neg_pool = -pool_d
    par = np.arange(npool + 1)
    last = npool - 1  # the smallest unused pool disk
    rcap = 0.5 * fill_cap
    if npool > 0:
        rcap = max(rcap, 0.5 * pool_d[0])
    dmin_use = fill_min if last < 0 else min(fill_min, pool_d[last])
    rmin = 0.5 * dmin_use + gap
    ccap = 1024
    cxs = np.empty(ccap)
    cys = np.empty(ccap)
    ctry = np.empty(ccap, np.int64)
    hk = np.empty(ccap)
    hc = np.empty(ccap, np.int64)
    nc = np.int64(0)
    hn = np.int64(0)
    xmin = geo[0]
    ymin = geo[2]
    sx_n = max(1, int(geo[4] / g))
    sy_n = max(1, int(geo[5] / g))
    gx = geo[4] / sx_n
    gy = geo[5] / sy_n
    rows = np.empty((3, sx_n + 2))
    area = area0
    filled = 0
    pi = np.pi
    big = 4.0 * rcap + 2.0 * max(geo[6], geo[7])
    for _pass in range(3):
        # seeds: local maxima of the clearance on the sample grid (three rows in flight)
        n_pass = n
        for j in range(3):
            for i in range(sx_n + 2):
                rows[j, i] = -np.inf
        for j in range(sy_n + 1):
            rw = rows[j % 3]
            if j < sy_n:
                qy = ymin + (j + 0.5) * gy
                for i in range(sx_n):
                    qx = xmin + (i + 0.5) * gx
                    rw[i + 1] = _clearance(qx, qy, rcap, head, nxt, eid, ed, geo, igeo, wi, wf)
            else:
                for i in range(sx_n + 2):
                    rw[i] = -np.inf
            jj = j - 1
            if jj < 0:
                continue
            lo = rows[(jj - 1) % 3]  # still all -inf when jj == 0
            mid = rows[jj % 3]
            hi = rows[j % 3]
            # the clearance is 1-Lipschitz, so a void with room for a disk holds a sample above vmin
            vmin = rmin - 0.7072 * max(gx, gy)
            for i in range(1, sx_n + 1):
                v = mid[i]
                if v < vmin:
                    continue
                # strict against earlier neighbours, non-strict against later ones
                if not (v > lo[i - 1] and v > lo[i] and v > lo[i + 1] and v > mid[i - 1]):
                    continue
                if not (v >= mid[i + 1] and v >= hi[i - 1] and v >= hi[i] and v >= hi[i + 1]):
                    continue
                qx = xmin + (i - 0.5) * gx
                qy = ymin + (jj + 0.5) * gy
                _climb(qx, qy, v, rcap, head, nxt, eid, ed, geo, igeo, oi, of, wi, wf, sol, out)
                if out[2] < rmin:
                    continue
                if nc == cxs.shape[0]:
                    cxs = _grow(cxs, nc + 1)
                    cys = _grow(cys, nc + 1)
                    ctry = _grow(ctry, nc + 1)
                if hn == hk.shape[0]:
                    hk = _grow(hk, hn + 1)
                    hc = _grow(hc, hn + 1)
                cxs[nc] = out[0]
                cys[nc] = out[1]
                ctry[nc] = 0
                hn = _heap_push(hk, hc, hn, out[2], nc)
                nc += 1
        # greedy insertion
        while hn > 0 and area < area_goal:
            key = hk[0]
            ci = hc[0]
            if key < rmin:
                hn = np.int64(0)
                break
            hn = _heap_pop(hk, hc, hn)
            qx = cxs[ci]
            qy = cys[ci]
            c = _clearance(qx, qy, key * (1.0 + 1e-9), head, nxt, eid, ed, geo, igeo, wi, wf)
            if c < key * (1.0 - 1e-9):
                # the neighbourhood changed: move the point uphill again and push it back
                if ctry[ci] >= 4:
                    continue
                _climb(qx, qy, c, rcap, head, nxt, eid, ed, geo, igeo, oi, of, wi, wf, sol, out)
                if out[2] >= rmin:
                    cxs[ci] = out[0]
                    cys[ci] = out[1]
                    ctry[ci] += 1
                    hn = _heap_push(hk, hc, hn, out[2], ci)
                continue
            rfit = c - gap
            k = npool
            if npool > 0:
                k = np.searchsorted(neg_pool, -2.0 * rfit)  # the first pool disk <= 2 rfit
                while par[k] != k:
                    par[k] = par[par[k]]
                    k = par[k]
            if k < npool:
                rr = 0.5 * pool_d[k]
                new = False
            elif 2.0 * rfit >= fill_min:
                rr = min(rfit, 0.5 * fill_cap)
                new = True
            else:
                continue
            if area + pi * rr * rr > area_goal:
                rrem = np.sqrt(max(area_goal - area, 0.0) / pi)
                if 2.0 * rrem >= fill_min:
                    rr = min(rrem, 0.5 * fill_cap)
                    new = True
                else:
                    area_goal = area  # within one smallest disk of the goal: done
                    break
            # the constraints nearest to q, for the children, before the disk goes in
            cnt = _near(qx, qy, big, kn, head, nxt, eid, ed, geo, igeo, oi, of)
            if n == x.shape[0]:
                x = _grow(x, n + 1)
                y = _grow(y, n + 1)
                r = _grow(r, n + 1)
                src = _grow(src, n + 1)
            x[n] = qx
            y[n] = qy
            r[n] = rr
            if new:
                src[n] = -1
                filled += 1
            else:
                src[n] = pool_src[k]
                par[k] = k + 1
                while last >= 0 and par[last] != last:
                    last -= 1
                dmin_use = fill_min if last < 0 else min(fill_min, pool_d[last])
                rmin = 0.5 * dmin_use + gap
            need = ne + _stamp_count(rr, geo)
            if need > nxt.shape[0]:
                nxt = _grow(nxt, need)
                eid = _grow(eid, need)
                ed = _grow3(ed, need)
            ne = _stamp(n, qx, qy, rr, head, nxt, eid, ed, ne, geo, igeo)
            n += 1
            area += pi * rr * rr
            # children: the circles touching the new disk and two of the nearest constraints of q
            for a in range(cnt):
                for b in range(a + 1, cnt):
                    ns = _apollonius(
                        _I0, 0.0, 0.0, rr,
                        oi[a, 0], of[a, 1], of[a, 2], of[a, 0] if oi[a, 0] else of[a, 3],
                        oi[b, 0], of[b, 1], of[b, 2], of[b, 0] if oi[b, 0] else of[b, 3],
                        sol,
                    )
                    for s in range(ns):
                        if sol[s, 2] < rmin or not _place_point(qx, qy, sol[s, 0], sol[s, 1], geo, igeo, pt):
                            continue
                        sx = pt[0]
                        sy = pt[1]
                        rho = min(sol[s, 2], rcap)
                        cs = _clearance(sx, sy, rho * (1.0 + 1e-9), head, nxt, eid, ed, geo, igeo, wi, wf)
                        if cs < rho * (1.0 - 1e-9):  # another disk intrudes: go uphill from there
                            _climb(sx, sy, cs, rcap, head, nxt, eid, ed, geo, igeo, wi, wf, wi, wf, sol2, out)
                            sx = out[0]
                            sy = out[1]
                            cs = out[2]
                        if cs < rmin:
                            continue
                        if nc == cxs.shape[0]:
                            cxs = _grow(cxs, nc + 1)
                            cys = _grow(cys, nc + 1)
                            ctry = _grow(ctry, nc + 1)
                        if hn == hk.shape[0]:
                            hk = _grow(hk, hn + 1)
                            hc = _grow(hc, hn + 1)
                        cxs[nc] = sx
                        cys[nc] = sy
                        ctry[nc] = 0
                        hn = _heap_push(hk, hc, hn, cs, nc)
                        nc += 1
        if area >= area_goal or n == n_pass:
            break
        hn = np.int64(0)
        nc = np.int64(0)
    return x, y, r, src, n, filled, area


# ----------------------------------------------------------------------------------------------
# public placement
# ----------------------------------------------------------------------------------------------


def place_disks(
    rng: np.random.Generator,
    diameters_m,
    xmin: float,
    xmax: float,
    ymin: float,
    ymax: float,
    periodic_x: bool = False,
    periodic_y: bool = False,
    max_sweeps: int = 20000,
    *,
    fill_min_diameter_m: float | None = None,
    fill_max_diameter_m: float | None = None,
) -> PackingResult:
    """Place non-overlapping disks of the given diameters [m] in the rectangle [xmin, xmax] x [ymin, ymax] [m].

    In non-periodic directions disks lie fully inside; in periodic ones centres are wrapped into
    [min, max) and distances use the minimum image.  The target concentration is the summed disk
    area over the rectangle area.  ``max_sweeps`` bounds the FIRE relaxation iterations.

    ``fill_min_diameter_m`` (optional) allows void filling: when the given disks cannot all be packed
    (random packings jam near 0.84), the largest ones are relaxed to a base of concentration 0.82 and
    the voids are filled, largest void first, with the remaining given disks (the largest that fits)
    and, where none fits, with additional disks of at least ``fill_min_diameter_m`` and at most
    ``fill_max_diameter_m`` (default: the largest given diameter), until the target concentration is
    reached (to within one disk of ``fill_min_diameter_m``, from below).  Given disks that fit nowhere
    are left out.  This reaches about 0.92-0.93 with a fill minimum of 1 m for floes of 2-20 m
    (mean 6 m); the smaller the fill minimum, the higher.  The result then reports ``method="fill"``,
    the number of added disks (``filled``) and of left-out given disks (``dropped``); ``source`` maps
    each disk to its index in ``diameters_m`` (-1 for an added one).  Without ``fill_min_diameter_m``
    all given disks are placed or a ``ValueError`` is raised.

    Raises ``ValueError`` when the target cannot be reached.  See the module docstring for the methods.
    """
    d_in = np.ascontiguousarray(np.asarray(diameters_m, dtype=np.float64).ravel())
    xmin, xmax, ymin, ymax = float(xmin), float(xmax), float(ymin), float(ymax)
    px, py = bool(periodic_x), bool(periodic_y)
    lx, ly = xmax - xmin, ymax - ymin
    if not (np.isfinite([xmin, xmax, ymin, ymax]).all() and lx > 0.0 and ly > 0.0):
        raise ValueError(f"invalid region x [{xmin}, {xmax}], y [{ymin}, {ymax}]")
    n = d_in.size
    area = lx * ly
    if n == 0:
        return PackingResult(np.empty((0, 2)), d_in.copy(), 0.0, 0.0, "empty", 0)
    if not (np.isfinite(d_in).all() and (d_in > 0.0).all()):
        raise ValueError("diameters must be finite and positive")
    target = float(np.sum(0.25 * np.pi * d_in**2) / area)
    dmax, dmin = float(d_in.max()), float(d_in.min())
    fill = fill_min_diameter_m is not None
    fmin = fmax = 0.0
    if fill:
        fmin = float(fill_min_diameter_m)
        fmax = dmax if fill_max_diameter_m is None else float(fill_max_diameter_m)
        if not (np.isfinite(fmin) and np.isfinite(fmax) and 0.0 < fmin <= fmax):
            raise ValueError(
                f"need 0 < fill_min_diameter_m <= fill_max_diameter_m, got {fmin} and {fmax} m"
            )
    elif fill_max_diameter_m is not None:
        raise ValueError("fill_max_diameter_m needs fill_min_diameter_m")
    for L, per, name in ((lx, px, "x"), (ly, py, "y")):
        lim = 0.5 * L if per else L
        for dd, what in ((dmax, "largest diameter"), (fmax, "fill_max_diameter_m")):
            if dd * (1.0 + 2 * _CLEARANCE) > lim:
                raise ValueError(
                    f"{what} {dd:.6g} m does not fit the {L:.6g} m {name} extent "
                    f"({'at most half of it when periodic' if per else 'it must fit inside'})"
                )
    equal = (dmax - dmin) <= 1e-9 * dmax
    tag = f"target concentration {target:.4f} ({n} disks in {lx:.6g} m x {ly:.6g} m)"
    if target >= 1.0:
        raise ValueError(
            f"cannot reach {tag}: disks cannot cover more than the region "
            f"(allowed: below {HEX_PACKING_LIMIT:.4f} for equal disks)"
        )

    best_c = 0.0
    sweeps = 0
    skip_relax = (equal and target > _LATTICE_FIRST_EQUAL) or (
        fill and not equal and target > _FILL_RELAX_MAX
    )
    if not skip_relax:
        res = _place_relaxation(rng, d_in, xmin, xmax, ymin, ymax, px, py, target, int(max_sweeps), not fill)
        if isinstance(res, PackingResult):
            return res
        best_c, sweeps = res
    lat_max = 0.0
    if equal or not fill:
        lat = _place_lattice(rng, d_in, xmin, xmax, ymin, ymax, px, py, target, sweeps)
        if isinstance(lat, PackingResult):
            return lat
        lat_max = lat
        best_c = max(best_c, min(lat_max, target))
    if fill:
        res = _place_fill(
            rng, d_in, xmin, xmax, ymin, ymax, px, py, target, fmin, fmax, int(max_sweeps), sweeps
        )
        if isinstance(res, PackingResult):
            return res
        best_txt = f"{np.floor(max(best_c, res) * 1e4) / 1e4:.4f}"
        raise ValueError(
            f"cannot reach {tag}: best non-overlapping packing found reaches {best_txt} (relaxed base of "
            f"the largest disks, voids filled with disks of {fmin:.6g} m to {fmax:.6g} m); allowed: what "
            f"void filling reaches grows as fill_min_diameter_m shrinks (about 0.92 at 1 m for floes "
            f"of 2-20 m)"
        )
    if equal:
        allowed = (
            f"equal disks allow at most {np.floor(lat_max * 1e4) / 1e4:.4f} here (hexagonal lattice; "
            f"{HEX_PACKING_LIMIT:.4f} in an infinite plane)"
        )
    else:
        allowed = (
            f"disordered disk packings jam near {RANDOM_JAMMING_EQUAL:.2f} for equal and for low-skew "
            f"size distributions (somewhat higher only for wide, strongly skewed ones), and a "
            f"hexagonal lattice spaced by the largest diameter allows {lat_max:.4f} for these sizes; "
            f"fill_min_diameter_m lets smaller disks fill the voids"
        )
    best_txt = f"{np.floor(best_c * 1e4) / 1e4:.4f}"  # rounded down: never shows the target when short
    raise ValueError(
        f"cannot reach {tag}: best non-overlapping packing found reaches {best_txt}; allowed: {allowed}"
    )


def _place_relaxation(rng, d_in, xmin, xmax, ymin, ymax, px, py, target, max_sweeps, bisect=True):
    """Random start + FIRE relaxation; a PackingResult, or (best concentration, sweeps) on failure.

    ``bisect``: on failure, spend a few more relaxations on the best concentration reachable (for the
    error message); without it the feasible concentration of the jammed state is returned.
    """
    n = d_in.size
    lx, ly = xmax - xmin, ymax - ymin
    order = np.argsort(-d_in, kind="stable")
    d = d_in[order]
    rad = 0.5 * d
    # working diameters are (1 + m) times the true ones; low concentrations keep wider gaps
    m = float(np.clip(np.sqrt(0.70 / target) - 1.0, 2e-3, 0.05))
    s = 1.0 + m
    tol = 0.8 * m / s  # relative overlap at scale s below which true disks keep a gap >= 0.2 m (r_i + r_j)
    x, y = _stratified_start(rng, rad, xmin, xmax, ymin, ymax, px, py)
    dmed = float(np.median(d))
    skin = 0.5 * dmed
    if px:
        skin = min(skin, max(0.0, 0.5 * lx - s * d[0]) * 0.99)
    if py:
        skin = min(skin, max(0.0, 0.5 * ly - s * d[0]) * 0.99)
    lev, nxs, nys, off = _levels(d, s, skin, lx, ly)
    ids = order.astype(np.int64)
    grid = (lev, nxs, nys, off)
    box = (xmin, xmax, ymin, ymax, px, py)

    def relax(scale: float, steps: int) -> int:
        return _relax(
            x, y, rad, lev, ids, nxs, nys, off, *box, scale, skin, tol, steps, 2.0 * dmed, 0.5 * dmed
        )[1]

    def feasible_concentration() -> float:
        s_ok = _feasible_scale(x, y, rad, *grid, *box, s)
        return target * s_ok**2 / (1.0 + _CLEARANCE) ** 2

    steps = relax(s, max_sweeps)
    c_ok = feasible_concentration()
    if target - 0.03 < c_ok < target and steps < max_sweeps:
        # jammed close to the target: over-compress, then relax back at the target (this often ends
        # in a slightly denser jammed state)
        steps += relax(s * np.sqrt(min(target + 0.04, 0.99) / target), min(max_sweeps, 1500))
        steps += relax(s, max_sweeps)
        c_ok = feasible_concentration()
    if c_ok >= target:
        centres = np.empty((n, 2))
        centres[ids, 0] = _wrap_into(x, xmin, xmax) if px else x
        centres[ids, 1] = _wrap_into(y, ymin, ymax) if py else y
        conc = _concentration(d_in, area=lx * ly)
        return PackingResult(centres, d_in.copy(), conc, target, "relaxation", int(steps))
    # jammed: bisect a few times on the concentration to report what can be reached
    lo, hi = c_ok, target
    for _ in range(3 if bisect else 0):
        c_try = 0.5 * (lo + hi)
        relax(s * np.sqrt(c_try / target), min(max_sweeps, 600))
        c_ok = min(feasible_concentration(), target)
        if c_ok >= c_try:
            lo = c_ok
        else:
            hi = c_try
            lo = max(lo, c_ok)
    return float(lo), int(steps)


def _stratified_start(rng, rad, xmin, xmax, ymin, ymax, px, py):
    """Random start: one uniformly random point in each of n randomly chosen cells of a grid of >= n cells.

    Much more even than independent uniform points, so the relaxation starts from small overlaps.
    """
    n = rad.size
    lx, ly = xmax - xmin, ymax - ymin
    nx = max(1, int(np.ceil(np.sqrt(n * lx / ly))))
    ny = max(1, int(np.ceil(n / nx)))
    cells = rng.permutation(nx * ny)[:n]
    u = rng.random((n, 2))
    x = xmin + (cells % nx + u[:, 0]) * (lx / nx)
    y = ymin + (cells // nx + u[:, 1]) * (ly / ny)
    x = np.mod(x - xmin, lx) + xmin if px else np.clip(x, xmin + rad, xmax - rad)
    y = np.mod(y - ymin, ly) + ymin if py else np.clip(y, ymin + rad, ymax - rad)
    return np.ascontiguousarray(x), np.ascontiguousarray(y)


def _place_lattice(rng, d_in, xmin, xmax, ymin, ymax, px, py, target, sweeps):
    """Perturbed hexagonal lattice; a PackingResult, or the largest reachable concentration on failure."""
    n = d_in.size
    lx, ly = xmax - xmin, ymax - ymin
    dmax = float(d_in.max())
    dl = dmax * (1.0 + 2.0 * _CLEARANCE)
    sites, dist = _lattice_sites(n, lx, ly, dl, px, py)
    if sites is None or dist < dl:
        return float(target * (dist / dl) ** 2) if sites is not None else 0.0
    keep = np.sort(rng.choice(sites.shape[0], size=n, replace=False)) if sites.shape[0] > n else np.arange(n)
    sites = sites[keep]
    assign = rng.permutation(n)
    r = 0.5 * d_in * (1.0 + _CLEARANCE)
    slack = np.clip(0.5 * min(dist, max(lx, ly)) - r[assign] * (1.0 + _CLEARANCE), 0.0, None)
    rho = slack * np.sqrt(rng.random(n))
    phi = 2.0 * np.pi * rng.random(n)
    cx = sites[:, 0] + rho * np.cos(phi)
    cy = sites[:, 1] + rho * np.sin(phi)
    ra = r[assign]
    cx = np.mod(cx, lx) if px else np.clip(cx, ra, lx - ra)
    cy = np.mod(cy, ly) if py else np.clip(cy, ra, ly - ra)
    centres = np.empty((n, 2))
    centres[assign, 0] = _wrap_into(xmin + cx, xmin, xmax) if px else xmin + cx
    centres[assign, 1] = _wrap_into(ymin + cy, ymin, ymax) if py else ymin + cy
    return PackingResult(
        centres, d_in.copy(), _concentration(d_in, area=lx * ly), target, "lattice", int(sweeps)
    )


def _wrap_into(v: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Periodic coordinates [m] wrapped into [lo, hi) (also against rounding onto hi)."""
    v = lo + np.mod(v - lo, hi - lo)
    return np.where(v >= hi, lo, v)


def _concentration(d: np.ndarray, area: float) -> float:
    return float(np.sum(0.25 * np.pi * d**2) / area)




def _place_fill(rng, d_in, xmin, xmax, ymin, ymax, px, py, target, fill_min, fill_max, max_sweeps, sweeps):
    """Relaxed base of the largest disks, then void filling up to the target.

    A PackingResult (method "fill"), or the concentration reached on failure.
    """
    n = d_in.size
    lx, ly = xmax - xmin, ymax - ymin
    area = lx * ly
    order = np.argsort(-d_in, kind="stable")
    ds = d_in[order]
    cum = np.cumsum(0.25 * np.pi * ds * ds)
    base = None
    for base_c in _FILL_BASE:
        c_b = min(base_c, 0.95 * target)
        nb = max(1, int(np.searchsorted(cum, c_b * area, side="right")))
        base = _place_relaxation(
            rng, ds[:nb], xmin, xmax, ymin, ymax, px, py, float(cum[nb - 1] / area), max_sweeps, False
        )
        if isinstance(base, PackingResult):
            break
        sweeps += base[1]
    if not isinstance(base, PackingResult):
        return 0.0
    sweeps += base.sweeps
    pool_d = np.ascontiguousarray(ds[nb:])
    pool_src = np.ascontiguousarray(order[nb:].astype(np.int64))
    # grid cells of about half the median diameter (each disk is entered in the cells it touches)
    h = max(0.5 * float(np.median(d_in)), 0.5 * fill_min, np.sqrt(area / 4e7))
    nxc = max(1, int(lx // h))
    nyc = max(1, int(ly // h))
    geo = np.array([xmin, xmax, ymin, ymax, lx, ly, lx / nxc, ly / nyc])
    igeo = np.array([nxc, nyc, int(px), int(py)], dtype=np.int64)
    # seed spacing: every void that can take the smallest usable disk holds a sample point
    dsmall = fill_min if pool_d.size == 0 else min(fill_min, float(pool_d[-1]))
    g = max(0.7 * dsmall, np.sqrt(area / (128.0 * n)))
    gap = 2.0 * _CLEARANCE * max(float(ds[0]), fill_max)  # relative gap >= 2 _CLEARANCE for any pair
    x, y, r, src, m, filled, _ = _fill_voids(
        np.ascontiguousarray(base.centres[:, 0]), np.ascontiguousarray(base.centres[:, 1]),
        0.5 * base.diameters, order[:nb].astype(np.int64), pool_d, pool_src, geo, igeo,
        float(g), float(fill_min), float(fill_max), float(target * area), float(cum[nb - 1]), float(gap),
    )
    x, y, r, src = x[:m], y[:m], r[:m], src[:m]
    given = np.flatnonzero(src >= 0)
    sel = np.concatenate([given[np.argsort(src[given], kind="stable")], np.flatnonzero(src < 0)])
    diam = 2.0 * r[sel]
    conc = _concentration(diam, area)
    if conc < target - (0.25 * np.pi * fill_min**2 / area + 1e-12):
        return conc
    centres = np.column_stack([x[sel], y[sel]])
    if px:
        centres[:, 0] = _wrap_into(centres[:, 0], xmin, xmax)
    if py:
        centres[:, 1] = _wrap_into(centres[:, 1], ymin, ymax)
    return PackingResult(
        centres, diam, conc, target, "fill", int(sweeps),
        filled=int(filled), dropped=int(n - given.size), source=src[sel].copy(),
    )
