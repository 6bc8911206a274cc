"""Contact forces: floe-floe pairs and floe-wall contacts (linear spring-dashpot, Coulomb-capped spring).

Normal:      F_n = max(0, K_n delta - C_n v_n) [N],  C_n = 2 zeta sqrt(m* K_n) [kg/s]   (Ji et al. 2013),
             zeta chosen so that the clipped contact gives the set restitution e exactly.
Tangential:  xi <- rotate(xi) + v_t dt [m],  F_t = -K_t xi [N],  |F_t| <= mu F_n  (Cundall & Strack 1979;
             frame rotation after Luding 2008), K_t = ratio K_n [N/m].
delta [m] the overlap, v_n [m/s] the normal approach speed, m* [kg].
The spring xi lives in the pair history; floe springs k_i = E h_i [N/m] combine as the harmonic
mean K_n = 2 k_i k_j/(k_i + k_j) (= k_i for equal floes); a wall uses K = factor k_i.
The damping mass is m* = m_i' m_j'/(m_i' + m_j') with m' = m + m_a, the mass the integrator
moves, so the set restitution holds in water too (m* = m_i' at a wall).
Forces on pairs go into one buffer per chunk of the pair list (no races; the chunks depend on N
only, so results do not depend on the thread count); integrate.gather() adds them in a fixed order.
A chunk's buffer covers the floes near its own rows (crange); the few partners far outside it
(across a periodic boundary, say) go to a short spill list instead, so that zeroing and adding
the buffers costs about N per step, not N per chunk.
"""

import math

import numba as nb
import numpy as np

from . import FAST
from .geometry import disk_disk, disk_plane


#: the clipped linear dashpot cannot give less restitution than this (zeta -> 1)
MIN_RESTITUTION = 0.14


def clipped_contact(zeta: float) -> tuple[float, float]:
    """Closed-form head-on contact of the linear spring-dashpot with F_n clipped at zero.

    delta(t) = v0/w_d e^(-b t) sin(w_d t), b = zeta w0, w_d = w0 sqrt(1 - zeta^2); the force
    K delta + C delta' first vanishes at w_d t* = pi - atan2(2 b w_d, w0^2 - 2 b^2), after which
    the bodies separate freely (Schwager & Poeschel 2007, Granular Matter 9:465).
    Returns (w0 t*, e_eff) with e_eff = -delta'(t*)/v0: the duration in units of 1/w0
    and the restitution that the clipped contact really gives.
    """
    b = zeta
    wd = math.sqrt(1.0 - zeta * zeta)
    phase = math.pi - math.atan2(2.0 * b * wd, 1.0 - 2.0 * b * b)
    t = phase / wd
    e = -math.exp(-b * t) * (math.cos(phase) - b / wd * math.sin(phase))
    return t, e


def damping_ratio(restitution: float) -> float:
    """Damping ratio zeta [-] that gives the restitution e with the force clipped at zero.

    Without clipping zeta = -ln e / sqrt(pi^2 + ln^2 e); the clipped contact ends earlier
    and would bounce back harder, so zeta is found by bisection on clipped_contact(zeta) = e.
    """
    if restitution >= 1.0:
        return 0.0
    if restitution < MIN_RESTITUTION:
        raise ValueError(f"restitution {restitution:g} is below {MIN_RESTITUTION}, the least that a linear "
                         "dashpot with the force clipped at zero can give")
    lo, hi = 0.0, 0.999
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if clipped_contact(mid)[1] > restitution:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@nb.njit(cache=True, inline="always")
def _spring(hx, hy, hz, nx, ny, nz, vtx, vty, vtz, dt, kt, fmax):
    """Rotate the spring into the tangent plane, add v_t dt, cap |K_t xi| at fmax.

    Returns the new spring (hx, hy, hz) and the tangential force (-K_t xi, capped) [N].
    """
    old2 = hx * hx + hy * hy + hz * hz
    hn = hx * nx + hy * ny + hz * nz
    if hn != 0.0:
        hx -= hn * nx
        hy -= hn * ny
        hz -= hn * nz
        new2 = hx * hx + hy * hy + hz * hz
        if new2 > 0.0:
            s = math.sqrt(old2 / new2)
            hx *= s
            hy *= s
            hz *= s
    hx += vtx * dt
    hy += vty * dt
    hz += vtz * dt
    fx = -kt * hx
    fy = -kt * hy
    fz = -kt * hz
    ft2 = fx * fx + fy * fy + fz * fz
    if ft2 > fmax * fmax:
        s = fmax / math.sqrt(ft2)
        fx *= s
        fy *= s
        fz *= s
        ik = -1.0 / kt
        hx = fx * ik
        hy = fy * ik
        hz = fz * ik
    return hx, hy, hz, fx, fy, fz


@nb.njit(cache=True, inline="always")
def apply_contact(force, torque, i, fn, nx, ny, nz, ftx, fty, ftz, ax, ay, az):
    """Add F = F_n n + F_t to floe i and its moment a x F about the centre (a = contact point - centre).

    Returns F (fx, fy, fz) [N].
    """
    fx = fn * nx + ftx
    fy = fn * ny + fty
    fz = fn * nz + ftz
    force[i, 0] += fx
    force[i, 1] += fy
    force[i, 2] += fz
    torque[i, 0] += ay * fz - az * fy
    torque[i, 1] += az * fx - ax * fz
    torque[i, 2] += ax * fy - ay * fx
    return fx, fy, fz


@nb.njit(cache=True)
def chunk_layout(pi, pj, n, crange):
    """Cut the pair list (sorted by i, j > i) into crange.shape[0] equal chunks and set their floe windows.

    crange[c] = (first i, largest "near" j) of chunk c: near is at most a quarter of the chunk's i-span
    (plus 64) beyond its last i. Returns the largest number of pairs of one chunk with a far j (the
    spill capacity needed).
    """
    npair = pi.shape[0]
    nch = crange.shape[0]
    worst = 0
    for c in range(nch):
        p0 = c * npair // nch
        p1 = (c + 1) * npair // nch
        if p1 <= p0:
            crange[c, 0] = n
            crange[c, 1] = -1
            continue
        lo = pi[p0]
        last = pi[p1 - 1]
        near = min(n - 1, last + (last - lo) // 4 + 64)
        top = last
        far = 0
        for p in range(p0, p1):
            j = pj[p]
            if j > near:
                far += 1
            elif j > top:
                top = j
        crange[c, 0] = lo
        crange[c, 1] = top
        worst = max(worst, far)
    return worst


@nb.njit(cache=True, parallel=True, fastmath=FAST)
def pair_forces(pi, pj, skip, hist, x, v, w, nrm, props, box, periodic, kt_ratio, zeta, mu, dt, fbuf, tbuf,
                crange, spill_j, spill_f, nspill, stats):
    """Forces of all candidate pairs (i, j) into per-chunk buffers; pairs with skip[p] = 1 (bonded) are left out.

    props (N, 4) holds per floe (R, r, m + m_a, k_i) side by side, one cache line per floe;
    hist (P, 3) is the tangential spring of each pair (zeroed when the pair is apart).
    stats[c] = (contacts, largest delta/(r_i + r_j) since stats[c, 1] was last reset, deep contacts);
    crange[c] = the floe window of chunk c (chunk_layout): fbuf[c]/tbuf[c] are valid there; a force on a
    floe j beyond it goes to the spill list: spill_j[c, k] = j, spill_f[c, k] = (force, torque), k < nspill[c].
    """
    npair = pi.shape[0]
    nch = fbuf.shape[0]
    lx, ly = box[0], box[1]
    ilx, ily = 1.0 / lx, 1.0 / ly
    px_, py_ = periodic[0], periodic[1]
    for c in nb.prange(nch):
        p0 = c * npair // nch
        p1 = (c + 1) * npair // nch
        lo = crange[c, 0]
        hi = crange[c, 1]
        nspill[c] = 0
        for a in range(lo, hi + 1):
            for b in range(3):
                fbuf[c, a, b] = 0.0
                tbuf[c, a, b] = 0.0
        ncont = 0.0
        worst = stats[c, 1]
        deep = 0.0
        for p in range(p0, p1):
            if skip[p]:
                continue
            i = pi[p]
            j = pj[p]
            dx = x[j, 0] - x[i, 0]
            dy = x[j, 1] - x[i, 1]
            dz = x[j, 2] - x[i, 2]
            if px_:
                dx -= lx * np.rint(dx * ilx)
            if py_:
                dy -= ly * np.rint(dy * ily)
            Ri, ri, mi, ki = props[i, 0], props[i, 1], props[i, 2], props[i, 3]
            Rj, rj, mj, kj = props[j, 0], props[j, 1], props[j, 2], props[j, 3]
            reach = Ri + ri + Rj + rj
            d2 = dx * dx + dy * dy + dz * dz
            if d2 >= reach * reach:
                hist[p, 0] = 0.0
                hist[p, 1] = 0.0
                hist[p, 2] = 0.0
                continue
            xi0, xi1, xi2 = x[i, 0], x[i, 1], x[i, 2]
            if Ri == 0.0 and Rj == 0.0:
                dist = math.sqrt(d2)
                p1x, p1y, p1z = xi0, xi1, xi2
                kind = -1  # sphere-sphere: normal along the centre line
            else:
                dist, p1x, p1y, p1z, p2x, p2y, p2z, kind = disk_disk(
                    xi0, xi1, xi2, nrm[i, 0], nrm[i, 1], nrm[i, 2], Ri,
                    xi0 + dx, xi1 + dy, xi2 + dz, nrm[j, 0], nrm[j, 1], nrm[j, 2], Rj)
            delta = ri + rj - dist
            if delta <= 0.0:
                hist[p, 0] = 0.0
                hist[p, 1] = 0.0
                hist[p, 2] = 0.0
                continue
            if d2 == 0.0:
                # coincident centres: no direction to push along, use the vertical
                nx, ny, nz = 0.0, 0.0, 1.0
                deep += 1.0
            elif kind == -1:
                inv = 1.0 / dist
                nx, ny, nz = dx * inv, dy * inv, dz * inv
            elif dist > 1e-12 * reach:
                inv = 1.0 / dist
                nx = (p2x - p1x) * inv
                ny = (p2y - p1y) * inv
                nz = (p2z - p1z) * inv
            else:
                # cores intersect: no closest-point normal; push apart along the centre line
                dd = math.sqrt(d2)
                nx, ny, nz = dx / dd, dy / dd, dz / dd
                deep += 1.0
            ncont += 1.0
            if delta > worst * (ri + rj):
                worst = delta / (ri + rj)
            # contact point in the middle of the overlap
            s = ri - 0.5 * delta
            cx = p1x + s * nx
            cy = p1y + s * ny
            cz = p1z + s * nz
            aix, aiy, aiz = cx - xi0, cy - xi1, cz - xi2
            ajx, ajy, ajz = aix - dx, aiy - dy, aiz - dz
            # velocity of j relative to i at the contact point
            vrx = (v[j, 0] + w[j, 1] * ajz - w[j, 2] * ajy) - (v[i, 0] + w[i, 1] * aiz - w[i, 2] * aiy)
            vry = (v[j, 1] + w[j, 2] * ajx - w[j, 0] * ajz) - (v[i, 1] + w[i, 2] * aix - w[i, 0] * aiz)
            vrz = (v[j, 2] + w[j, 0] * ajy - w[j, 1] * ajx) - (v[i, 2] + w[i, 0] * aiy - w[i, 1] * aix)
            vn = vrx * nx + vry * ny + vrz * nz
            kn = ki if ki == kj else 2.0 * ki * kj / (ki + kj)
            mstar = 0.5 * mi if mi == mj else mi * mj / (mi + mj)
            fn = kn * delta - 2.0 * zeta * math.sqrt(mstar * kn) * vn
            if fn < 0.0:
                fn = 0.0
            hx, hy, hz, ftx, fty, ftz = _spring(
                hist[p, 0], hist[p, 1], hist[p, 2], nx, ny, nz,
                vrx - vn * nx, vry - vn * ny, vrz - vn * nz, dt, kt_ratio * kn, mu * fn)
            hist[p, 0] = hx
            hist[p, 1] = hy
            hist[p, 2] = hz
            # force on j (on i: the opposite)
            fx = fn * nx + ftx
            fy = fn * ny + fty
            fz = fn * nz + ftz
            fbuf[c, i, 0] -= fx
            fbuf[c, i, 1] -= fy
            fbuf[c, i, 2] -= fz
            tbuf[c, i, 0] -= aiy * fz - aiz * fy
            tbuf[c, i, 1] -= aiz * fx - aix * fz
            tbuf[c, i, 2] -= aix * fy - aiy * fx
            if j <= hi:
                fbuf[c, j, 0] += fx
                fbuf[c, j, 1] += fy
                fbuf[c, j, 2] += fz
                tbuf[c, j, 0] += ajy * fz - ajz * fy
                tbuf[c, j, 1] += ajz * fx - ajx * fz
                tbuf[c, j, 2] += ajx * fy - ajy * fx
            else:
                k = nspill[c]
                spill_j[c, k] = j
                spill_f[c, k, 0] = fx
                spill_f[c, k, 1] = fy
                spill_f[c, k, 2] = fz
                spill_f[c, k, 3] = ajy * fz - ajz * fy
                spill_f[c, k, 4] = ajz * fx - ajx * fz
                spill_f[c, k, 5] = ajx * fy - ajy * fx
                nspill[c] = k + 1
        stats[c, 0] = ncont
        stats[c, 1] = worst
        stats[c, 2] = deep


@nb.njit(cache=True, parallel=True, fastmath=FAST)
def wall_forces(x, v, w, nrm, R, r, m, kf, wall_p, wall_n, wall_mu, factor, kt_ratio, zeta, dt,
                hist, force, torque, wall_force, stats):
    """Floe-plane contacts. K = factor k_i [N/m], m* = m_i (with added mass) [kg]; hist (N, W, 3) per floe and wall,
    the tangential springs [m]; force, torque [N, N m].

    wall_force[i, k] receives the force of floe i on wall k (for the wall loads);
    stats[i] = (contacts of floe i, its largest delta/r since stats[i, 1] was last reset).
    """
    n = x.shape[0]
    nw = wall_p.shape[0]
    for i in nb.prange(n):
        ncont = 0.0
        worst = stats[i, 1]
        for k in range(nw):
            mx, my, mz = wall_n[k, 0], wall_n[k, 1], wall_n[k, 2]
            far = (mx * (x[i, 0] - wall_p[k, 0]) + my * (x[i, 1] - wall_p[k, 1]) + mz * (x[i, 2] - wall_p[k, 2])
                   > R[i] + r[i])
            if far:  # (a floe leaves contact through gap >= r first, which zeroes its spring)
                wall_force[i, k, 0] = 0.0
                wall_force[i, k, 1] = 0.0
                wall_force[i, k, 2] = 0.0
                continue
            gap, kx, ky, kz = disk_plane(x[i, 0], x[i, 1], x[i, 2], nrm[i, 0], nrm[i, 1], nrm[i, 2], R[i],
                                         wall_p[k, 0], wall_p[k, 1], wall_p[k, 2], mx, my, mz)
            delta = r[i] - gap
            wall_force[i, k, 0] = 0.0
            wall_force[i, k, 1] = 0.0
            wall_force[i, k, 2] = 0.0
            if delta <= 0.0:
                hist[i, k, 0] = 0.0
                hist[i, k, 1] = 0.0
                hist[i, k, 2] = 0.0
                continue
            ncont += 1.0
            ratio = delta / r[i]
            if ratio > worst:
                worst = ratio
            s = r[i] - 0.5 * delta
            ax = kx - s * mx - x[i, 0]
            ay = ky - s * my - x[i, 1]
            az = kz - s * mz - x[i, 2]
            # velocity of the floe at the contact point (the wall is at rest)
            ux = v[i, 0] + w[i, 1] * az - w[i, 2] * ay
            uy = v[i, 1] + w[i, 2] * ax - w[i, 0] * az
            uz = v[i, 2] + w[i, 0] * ay - w[i, 1] * ax
            un = ux * mx + uy * my + uz * mz
            kn = factor * kf[i]
            fn = kn * delta - 2.0 * zeta * math.sqrt(m[i] * kn) * un
            if fn < 0.0:
                fn = 0.0
            # the spring follows the floe's motion relative to the wall: F_t = -K_t xi
            hx, hy, hz, ftx, fty, ftz = _spring(
                hist[i, k, 0], hist[i, k, 1], hist[i, k, 2], mx, my, mz,
                ux - un * mx, uy - un * my, uz - un * mz, dt, kt_ratio * kn, wall_mu[k] * fn)
            hist[i, k, 0] = hx
            hist[i, k, 1] = hy
            hist[i, k, 2] = hz
            fx, fy, fz = apply_contact(force, torque, i, fn, mx, my, mz, ftx, fty, ftz, ax, ay, az)
            wall_force[i, k, 0] = -fx
            wall_force[i, k, 1] = -fy
            wall_force[i, k, 2] = -fz
        stats[i, 0] = ncont
        stats[i, 1] = worst


@nb.njit(cache=True)
def add_wall_loads(wall_force, stats, total):
    """total[k] += the force of the floes on wall k this step, sum of wall_force[i, k] over the floes i in contact
    with a wall (stats[i, 0] > 0, as wall_forces leaves it) [N]."""
    for i in range(wall_force.shape[0]):
        if stats[i, 0] > 0.0:
            for k in range(wall_force.shape[1]):
                for c in range(3):
                    total[k, c] += wall_force[i, k, c]
