"""The water under bonded ice as one potential flow: the heave added-mass matrix and its products.

Deep water under a surface held flat (a rigid lid) except where the elements move: an element i of wetted plan
area A_i accelerating vertically by a_i is a source sheet on the lid, and the pressure it makes under element j is
rho_w a_i A_i / (2 pi r_ij) (the half-space Green's function of Laplace's equation, 1/(2 pi r); in Fourier
rho_w/|k| per unit area, the added mass of the flexural-gravity relation, Squire et al. 1996). So the vertical
added mass is the matrix

    M_a = rho_w K,   K_ii = (8/3) a_i^3,   K_ij = s_i s_j A_i A_j <1/r>_ij / (2 pi)      [m^3]

with a_i = sqrt(A_i/pi): the diagonal is the piston in a baffle (Lamb 1932, §108), also a disk deep in unbounded
fluid; <1/r>_ij is the mean inverse horizontal distance between the two disks (the minimum image on periodic
axes), by a 7-point rule on each within two diameters, where the disks of neighbouring cells overlap (point
sources there would miss 0.15 d of the hexagonal lattice's 0.595 d of added mass per unit area, a tenth of the
sheet's added mass at wavelengths of 8 d), and by the disks' expansion 1/r (1 + (a_i^2 + a_j^2)/(8 r^2)) beyond.
s_i in [0, 1] takes an element off the lid as its top sinks below the surface: a piece pushed under the hull is a
dipole, not a source, and keeps only its own added mass.
"""

import math

import numba as nb
import numpy as np

from .hydro import wave_state

#: what `changed` says of an element: its row is up to date, it must be renewed, or only its reference position
#: must follow it
KEEP, RENEW, MOVED = 0, 1, 2


#: a disk's area as 7 points (a rule exact to the disk's second moments): the centre, weight 1/4, and 6 points at
#: sqrt(2/3) of the radius, 1/8 each
_RING = math.sqrt(2.0 / 3.0)
_COS = np.cos(np.arange(6) * math.pi / 3.0)
_SIN = np.sin(np.arange(6) * math.pi / 3.0)


@nb.njit(cache=True, inline="always")
def _wrap(d, b, box, periodic):
    """The minimum image of a difference d along axis b (unchanged on a non-periodic or vertical axis) [m]."""
    if b < 2 and periodic[b]:
        return d - box[b] * np.rint(d / box[b])
    return d


@nb.njit(cache=True, inline="always")
def _piston(wet, i):
    """K_ii = (8/3) a^3, a = sqrt(A_wet/pi): the piston in a baffle [m^3]."""
    a = math.sqrt(wet[i] / math.pi)
    return 8.0 / 3.0 * a * a * a


@nb.njit(cache=True)
def _near(dx, dy, ai, aj):
    """The mean of 1/r between two disks of radii ai, aj whose centres are (dx, dy) apart, by the 7-point rule on
    each (the points' distances at least 0.1 (ai + aj), for disks piled up) [1/m]."""
    floor = 0.1 * (ai + aj)
    total = 0.0
    for p in range(7):
        wp = 0.25 if p == 0 else 0.125
        px = 0.0 if p == 0 else _RING * ai * _COS[p - 1]
        py = 0.0 if p == 0 else _RING * ai * _SIN[p - 1]
        for q in range(7):
            wq = 0.25 if q == 0 else 0.125
            qx = 0.0 if q == 0 else _RING * aj * _COS[q - 1]
            qy = 0.0 if q == 0 else _RING * aj * _SIN[q - 1]
            ex = dx + px - qx
            ey = dy + py - qy
            total += wp * wq / max(math.sqrt(ex * ex + ey * ey), floor)
    return total


@nb.njit(cache=True, inline="always")
def _coupling(x, wet, s, i, j, box, periodic):
    """K_ij [m^3] for i != j: within two diameters by the 7-point rule, further out the two disks' expansion
    1/r (1 + (a_i^2 + a_j^2)/(8 r^2))."""
    if s[i] * s[j] * wet[i] * wet[j] == 0.0:
        return 0.0
    dx = _wrap(x[i, 0] - x[j, 0], 0, box, periodic)
    dy = _wrap(x[i, 1] - x[j, 1], 1, box, periodic)
    ai = math.sqrt(wet[i] / math.pi)
    aj = math.sqrt(wet[j] / math.pi)
    r = math.sqrt(dx * dx + dy * dy)
    if r < 2.0 * (ai + aj):
        mean = _near(dx, dy, ai, aj)
    else:
        mean = (1.0 + (ai * ai + aj * aj) / (8.0 * r * r)) / r
    return s[i] * s[j] * wet[i] * wet[j] * mean / (2.0 * math.pi)


@nb.njit(cache=True, parallel=True)
def mass_rows(rows, idx, x, wet, s, mass, rho_w, box, periodic, out):
    """out[k] = row rows[k] of diag(mass) + rho_w K over the elements idx (out (len(rows), n), mass (n,) [kg])
    [kg]."""
    n = idx.shape[0]
    for k in nb.prange(rows.shape[0]):
        p = rows[k]
        i = idx[p]
        for q in range(n):
            if q == p:
                out[k, q] = mass[p] + rho_w * _piston(wet, i)
            else:
                out[k, q] = rho_w * _coupling(x, wet, s, i, idx[q], box, periodic)


@nb.njit(cache=True, parallel=True, fastmath=True)
def accelerations(inverse, left, right, idx, force, mass, water_az, az):
    """az[idx] = a_w + (inverse - left right^T) (F_z - m a_w): the vertical accelerations of the coupled elements
    [m/s^2].

    With the water accelerating vertically by a_w (water_az, per coupled element), (M + rho_w K) a = F + rho_w K a_w
    (the water carries its added mass with it, as in the Morison form), and since B = (M + rho_w K)^-1,
    B rho_w K = I - B M: so a = a_w + B (F - M a_w) needs no product with K itself. B = inverse - left right^T:
    the inverse (single precision) and the updates not yet merged into it (left, right (n, m)).
    mass[i]: M of element i, the diagonal the inverse was formed with (M and K at the state of its last renewal, not
    the current one) [kg]."""
    n, m = left.shape
    fz = np.empty(n, dtype=np.float32)
    for q in range(n):
        fz[q] = force[idx[q], 2] - mass[idx[q]] * water_az[q]
    rf = np.zeros(m)  # right^T fz
    for q in range(n):
        for j in range(m):
            rf[j] += right[q, j] * fz[q]
    for p in nb.prange(n):
        acc = 0.0  # summed in double: the rows of the inverse cancel over a smooth load
        row = inverse[p]
        for q in range(n):
            acc += row[q] * fz[q]
        pending = 0.0
        for j in range(m):
            pending += left[p, j] * rf[j]
        az[idx[p]] = water_az[p] + acc - pending


@nb.njit(cache=True)
def drift_since(idx, x, x_ref, box, periodic):
    """The mean displacement of the elements idx since x_ref (their rows) [m]."""
    n = idx.shape[0]
    mean = np.zeros(3)
    for p in range(n):
        for b in range(3):
            mean[b] += _wrap(x[idx[p], b] - x_ref[idx[p], b], b, box, periodic) / n
    return mean


@nb.njit(cache=True, parallel=True)
def lid_state(idx, x, r, vsub, vol, plan, size, t, amp, k, omega, cdir, sdir, depth, wet, s):
    """For the elements idx: wet[i] = A min(1, 2 V_sub/V), the wetted plan area as for the drag [m^2], and
    s[i] = clip(1 + min(top, 0)/(size/2), 0, 1), the share of the lid, falling from 1 to 0 as the top x_z + r sinks
    from the water's surface (the wave's elevation at the element's centre, 0 in calm water) to the element's
    radius below it [-]."""
    for p in nb.prange(idx.shape[0]):
        i = idx[p]
        wet[i] = plan[i] * min(1.0, 2.0 * vsub[i] / vol[i])
        eta = wave_state(x[i, 0], x[i, 1], x[i, 2], t, amp, k, omega, cdir, sdir, depth)[0]
        s[i] = min(max(1.0 + min(x[i, 2] + r[i] - eta, 0.0) / (0.5 * size[i]), 0.0), 1.0)


@nb.njit(cache=True, parallel=True)
def changed(idx, x, x_ref, drift, size, plan, wet, s, m, madd, wet_ref, s_ref, mass_ref, refresh, box, periodic,
            out):
    """out[p] = RENEW if element idx[p]'s wetted area (per plan area), share of the lid and mass m + m_a have changed
    by more than refresh together, or it has moved by more than refresh of its size since x_ref (less the common
    drift: K does not change when they all drift together) while on the lid (s A_wet > 0 now or then); MOVED if it
    has moved so off the lid (s A_wet = 0 now and then, sunk or lying on other ice: its row, m + m_a + rho_w K_ii,
    does not depend on where it is, so only its reference position follows it); KEEP otherwise."""
    for p in nb.prange(idx.shape[0]):
        i = idx[p]
        d = 0.0
        for b in range(3):
            d += (_wrap(x[i, b] - x_ref[i, b], b, box, periodic) - drift[b]) ** 2
        change = (abs(wet[i] - wet_ref[i]) / plan[i] + abs(s[i] - s_ref[i])
                  + abs((m[i] + madd[i]) / mass_ref[i] - 1.0))
        if change > refresh:
            out[p] = RENEW
        elif math.sqrt(d) > refresh * size[i]:
            out[p] = RENEW if s[i] * wet[i] > 0.0 or s_ref[i] * wet_ref[i] > 0.0 else MOVED
        else:
            out[p] = KEEP


@nb.njit(cache=True, parallel=True)
def water_acceleration(idx, x, water_a, t, amp, k, omega, cdir, sdir, depth, out):
    """out[p] = the water's vertical acceleration at coupled element idx[p]: the waves' at its centre plus
    water_a[i, 2], the flow's [m/s^2]."""
    for p in nb.prange(idx.shape[0]):
        i = idx[p]
        out[p] = wave_state(x[i, 0], x[i, 1], x[i, 2], t, amp, k, omega, cdir, sdir, depth)[6] + water_a[i, 2]
