"""Exact distance kernels for dilated-disk floes (numba, scalar arguments, no allocation).

A floe is a *dilated disk*: a flat solid centre disk D = {C + u : u . n = 0, |u| <= R}
(centre C [m], unit normal n, radius R >= 0 [m]) swept by a sphere of radius r [m].
Two floes touch when ``r1 + r2 - disk_disk(...)[0] > 0``, so the contact code needs the
exact shortest distance between two *solid* centre disks in 3-D; this module provides it,
together with the point-disk distance and the disk/half-space gap used for walls and hulls.

Method of ``disk_disk`` (all lengths in metres):

* R1 = 0 and/or R2 = 0: a point against a disk (``point_disk``), or point-point.
* Parallel planes (|n1 x n2| < 1e-9): closed form, either the plane separation (projections
  overlap, face-face) or a 2-D circle-circle distance combined with the separation.
* Otherwise at least one closest point lies on a rim: if p1 were interior to D1 then p2 - p1
  would be parallel to n1, and if p2 were interior to D2 it would be parallel to n2, which is
  impossible for non-parallel planes unless the distance is zero.  The candidates are then
  tested in this order, each one exact:

  1. arc(1)-face(2): the only local minimum of |n2.(X - C2)| over the rim X of D1 that is not a
     zero is X* = C1 - sign(h) R1 w/|w| with h = n2.(C1 - C2), w = n2 - (n1.n2) n1; its gap to
     plane 2 is |h| - R1 |w|.  If that gap is positive and the foot of X* on plane 2 lies in D2
     it is the global minimum (D2 is a subset of plane 2).
  2. face(1)-arc(2): the same with the roles exchanged.
  3. intersection: both disks cross the other plane; the two chords on the common line of the
     planes are compared as 1-D intervals.
  4. otherwise the closest points are rim-rim, i.e. the distance between the two rim circles.
     It is minimised over the angle theta of the rim of the larger disk a:
     g(theta) = |X(theta) - Cb|^2 - 2 Rb |q(theta)| + Rb^2 is the squared distance from the rim
     point X(theta) to the rim circle of disk b (q = in-plane part of X - Cb).  g is sampled at
     N_SAMPLES = 16 angles (theta = 0 towards the other centre, no trigonometric calls); the best
     two strict discrete minima are refined by two zoom levels (steps of 1/4 and 1/16 of the
     sample spacing), one parabolic step and safeguarded Newton steps on g with analytic first
     and second derivatives (bisection fallback inside the +-one-sample bracket).  The reported
     distance is recomputed from the final points with ``point_disk``, so it is always the
     distance of an actual pair of disk points.

Sources (facts used, no code copied):

* D. Eberly, "Distance to Circles in 3D", Geometric Tools (geometrictools.com): the closest
  point of a circle to a point P is K = C + R q/|q| with q the projection of P - C on the
  circle plane, so the squared point-circle distance is h^2 + (|q| - R)^2; the circle-circle
  distance is the minimum over the angle of one circle of that point-circle distance (Eberly
  solves it through a degree-8 polynomial; here it is minimised numerically).
* H. A. Almohamad and S. Z. Selim (2003), "An algorithm for computing the distance between two
  circular disks", Applied Mathematical Modelling 27: a KKT analysis of the disk-disk problem,
  closed-form solutions when the optimal points are not both on the boundary circles, and an
  iterative point-circle based algorithm for the rim-rim case.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["N_SAMPLES", "PARALLEL_TOL", "disk_disk", "disk_plane", "normal_cross", "point_disk"]

#: |n1 x n2| below which two disk planes are treated as parallel (sine of the angle).
PARALLEL_TOL = 1e-9
#: number of coarse angular samples of a rim in the rim-rim search.
N_SAMPLES = 16

_DTH = 2.0 * math.pi / N_SAMPLES
_SAMP_C = np.cos(_DTH * np.arange(N_SAMPLES))
_SAMP_S = np.sin(_DTH * np.arange(N_SAMPLES))
_SAMP_C.setflags(write=False)
_SAMP_S.setflags(write=False)
# zoom levels of the refinement: steps of DTH/4 and DTH/16 (cosine, sine)
_DTH_L2 = _DTH / 4.0
_DTH_L3 = _DTH / 16.0
_C_L2 = math.cos(_DTH_L2)
_S_L2 = math.sin(_DTH_L2)
_C_L3 = math.cos(_DTH_L3)
_S_L3 = math.sin(_DTH_L3)
# inverse factorials for the small-angle rotation
_I6 = 1.0 / 6.0
_I24 = 1.0 / 24.0
_I120 = 1.0 / 120.0
_I720 = 1.0 / 720.0
_I5040 = 1.0 / 5040.0
_I40320 = 1.0 / 40320.0
_I362880 = 1.0 / 362880.0
_I3628800 = 1.0 / 3628800.0

_jit = numba.njit(cache=True, inline="never")


@numba.njit(cache=True, inline="always")
def normal_cross(n1x, n1y, n1z, n2x, n2y, n2z):
    """u = n1 x n2 of two unit normals and |u|, computed as n1 x (n2 - sigma n1), sigma = sign(n1.n2).

    Accurate to relative rounding even when the normals are (anti)parallel up to a tiny angle.
    Returns ``(ux, uy, uz, |u|)``.
    """
    sig = 1.0 if n1x * n2x + n1y * n2y + n1z * n2z >= 0.0 else -1.0
    mx = n2x - sig * n1x
    my = n2y - sig * n1y
    mz = n2z - sig * n1z
    ux = n1y * mz - n1z * my
    uy = n1z * mx - n1x * mz
    uz = n1x * my - n1y * mx
    return ux, uy, uz, math.sqrt(ux * ux + uy * uy + uz * uz)


@_jit
def point_disk(px, py, pz, cx, cy, cz, nx, ny, nz, R):
    """Distance [m] from point P to the solid disk (C, n, R) and the closest point K on it.

    h = n.(P - C), q = (P - C) - h n.  If |q| <= R: K = C + q and dist = |h|;
    otherwise K = C + R q/|q| and dist = sqrt(h^2 + (|q| - R)^2).  R = 0 gives K = C.
    Returns ``(dist, kx, ky, kz)``.
    """
    dx = px - cx
    dy = py - cy
    dz = pz - cz
    h = nx * dx + ny * dy + nz * dz
    qx = dx - h * nx
    qy = dy - h * ny
    qz = dz - h * nz
    q2 = qx * qx + qy * qy + qz * qz
    if q2 <= R * R:
        return abs(h), cx + qx, cy + qy, cz + qz
    qn = math.sqrt(q2)
    f = R / qn
    e = qn - R
    return math.sqrt(h * h + e * e), cx + f * qx, cy + f * qy, cz + f * qz


@_jit
def disk_plane(cx, cy, cz, nx, ny, nz, R, px, py, pz, mx, my, mz):
    """Signed gap [m] between the solid disk (C, n, R) and the one-sided plane (P, m).

    m is the unit normal pointing into the allowed half-space.  h_c = m.(C - P),
    w = m - (m.n) n (computed as (n x m) x n), gap = h_c - R |w| (negative = penetration),
    K = C - R w/|w| is the disk point nearest to (deepest into) the plane (K = C if |w| ~ 0).
    Returns ``(gap, kx, ky, kz)``.
    """
    hc = mx * (cx - px) + my * (cy - py) + mz * (cz - pz)
    ax = ny * mz - nz * my
    ay = nz * mx - nx * mz
    az = nx * my - ny * mx
    wx = ay * nz - az * ny
    wy = az * nx - ax * nz
    wz = ax * ny - ay * nx
    wn = math.sqrt(wx * wx + wy * wy + wz * wz)
    gap = hc - R * wn
    if wn > 1e-14:
        f = R / wn
        return gap, cx - f * wx, cy - f * wy, cz - f * wz
    return gap, cx, cy, cz


@_jit
def _g_eval(c, s, k0, a1, a2, h0, b1, b2, rb):
    """Squared point-circle distance g(theta) and its first two theta-derivatives.

    With X(theta) = Ca + Ra (cos e1 + sin e2), A = Ca - Cb:
    |X - Cb|^2 = k0 + 2 (a1 c + a2 s), h = nb.(X - Cb) = h0 + b1 c + b2 s,
    Q = |X - Cb|^2 - h^2 (squared in-plane radius), g = |X - Cb|^2 - 2 rb sqrt(Q) + rb^2.
    """
    lin = a1 * c + a2 * s
    dlin = a2 * c - a1 * s
    d2 = k0 + 2.0 * lin
    h = h0 + b1 * c + b2 * s
    dh = b2 * c - b1 * s
    ddh = -(b1 * c + b2 * s)
    q = d2 - h * h
    q = max(q, 1e-300)
    sq = math.sqrt(q)
    isq = 1.0 / sq
    dq = 2.0 * dlin - 2.0 * h * dh
    ddq = -2.0 * lin - 2.0 * (dh * dh + h * ddh)
    g = d2 - 2.0 * rb * sq + rb * rb
    g1 = 2.0 * dlin - rb * dq * isq
    g2 = -2.0 * lin - rb * isq * (ddq - 0.5 * dq * dq / q)
    return g, g1, g2


@_jit
def _g_val(c, s, k0, a1, a2, h0, b1, b2, rb):
    """Squared point-circle distance g(theta) only (see ``_g_eval``)."""
    d2 = k0 + 2.0 * (a1 * c + a2 * s)
    h = h0 + b1 * c + b2 * s
    q = d2 - h * h
    return d2 - 2.0 * rb * math.sqrt(max(q, 0.0)) + rb * rb


@_jit
def _rotate(c, s, d):
    """Rotate the unit vector (c, s) by the angle d [rad] (Taylor for small d), renormalised."""
    if abs(d) < 0.3:
        # Taylor series to d^9 / d^10: truncation error < 1e-13 for |d| < 0.3
        d2 = d * d
        sd = d * (1.0 - d2 * (_I6 - d2 * (_I120 - d2 * (_I5040 - d2 * _I362880))))
        cd = 1.0 - d2 * (0.5 - d2 * (_I24 - d2 * (_I720 - d2 * (_I40320 - d2 * _I3628800))))
    else:
        sd = math.sin(d)
        cd = math.cos(d)
    cn = c * cd - s * sd
    sn = s * cd + c * sd
    f = 1.5 - 0.5 * (cn * cn + sn * sn)
    return cn * f, sn * f


@_jit
def _zoom(c, s, g, cd, sd, nstep, k0, a1, a2, h0, b1, b2, rb):
    """Evaluate g at offsets -nstep..nstep of the angle step (cd, sd) around (c, s); keep the best.

    Returns ``(c, s, g, k, gm, gp)``: the best sample, its offset k in steps and the values at its
    two neighbours (inf where not evaluated).
    """
    cc = c
    ss = s
    for _ in range(nstep):
        cc, ss = cc * cd + ss * sd, ss * cd - cc * sd
    bc = c
    bs = s
    bg = np.inf
    bk = 0
    bm = np.inf
    bp = np.inf
    prev = np.inf
    for k in range(-nstep, nstep + 1):
        if k != 0:
            gk = _g_val(cc, ss, k0, a1, a2, h0, b1, b2, rb)
        else:
            gk = g
        if gk < bg or (k == 0 and gk <= bg):
            bg = gk
            bk = k
            bc = cc
            bs = ss
            bm = prev
            bp = np.inf
        elif k == bk + 1:
            bp = gk
        prev = gk
        cc, ss = cc * cd - ss * sd, ss * cd + cc * sd
    if bk == 0:
        bc = c
        bs = s
    return bc, bs, bg, bk, bm, bp


@_jit
def _refine(c, s, g, k0, a1, a2, h0, b1, b2, rb):
    """Minimise g near the coarse sample (c, s): two zoom levels, a parabolic step, then Newton.

    The safeguard bracket is +-one coarse step around the coarse sample.  Newton steps (analytic
    g', g'') stop when the step is below 1e-7 rad, or when the convergence is visibly quadratic
    and the predicted remaining error |d_k|^3 / d_(k-1)^2 is below 1e-10 rad.  In the degenerate
    (tangent-circle) case convergence is linear but the distance error is then ~ R * step^2.
    """
    c, s, g, k, gm, gp = _zoom(c, s, g, _C_L2, _S_L2, 3, k0, a1, a2, h0, b1, b2, rb)
    off = k * _DTH_L2
    c, s, g, k, gm, gp = _zoom(c, s, g, _C_L3, _S_L3, 2, k0, a1, a2, h0, b1, b2, rb)
    off += k * _DTH_L3
    x = 0.0
    den = gm - 2.0 * g + gp
    if den > 0.0 and den < np.inf:
        x = 0.5 * (gm - gp) / den * _DTH_L3
        c, s = _rotate(c, s, x)
    lo = -_DTH - off
    hi = _DTH - off
    dprev = 0.0
    for _ in range(40):
        g, g1, g2 = _g_eval(c, s, k0, a1, a2, h0, b1, b2, rb)
        if g1 > 0.0:
            hi = x
        else:
            lo = x
        if g2 > 0.0:
            d = -g1 / g2
            if x + d <= lo or x + d >= hi:
                d = 0.5 * (lo + hi) - x
        else:
            d = 0.5 * (lo + hi) - x
        c, s = _rotate(c, s, d)
        x += d
        ad = abs(d)
        if ad <= 1e-7 or (ad < 0.25 * dprev and ad * ad * ad < 1e-10 * dprev * dprev):
            break
        dprev = ad
    return c, s


@_jit
def _rim_rim(cax, cay, caz, nax, nay, naz, ra, cbx, cby, cbz, nbx, nby, nbz, rb, scale):
    """Minimise the distance from the rim of disk a to disk b over the rim angle.

    Returns ``(dist, pax, pay, paz, pbx, pby, pbz, interior_b)`` with pa on the rim of a, pb the
    closest point of the solid disk b and interior_b True when pb is interior to disk b.
    """
    # frame of disk a: e1 towards the projection of Cb, e2 = na x e1
    dx = cbx - cax
    dy = cby - cay
    dz = cbz - caz
    hd = nax * dx + nay * dy + naz * dz
    e1x = dx - hd * nax
    e1y = dy - hd * nay
    e1z = dz - hd * naz
    en = math.sqrt(e1x * e1x + e1y * e1y + e1z * e1z)
    if en <= 1e-12 * scale:
        # coaxial: any in-plane direction; prefer the projection of nb
        hn = nax * nbx + nay * nby + naz * nbz
        e1x = nbx - hn * nax
        e1y = nby - hn * nay
        e1z = nbz - hn * naz
        en = math.sqrt(e1x * e1x + e1y * e1y + e1z * e1z)
        if en <= 1e-12:
            if abs(nax) < 0.9:
                e1x, e1y, e1z = 0.0, naz, -nay
            else:
                e1x, e1y, e1z = -naz, 0.0, nax
            en = math.sqrt(e1x * e1x + e1y * e1y + e1z * e1z)
    e1x /= en
    e1y /= en
    e1z /= en
    e2x = nay * e1z - naz * e1y
    e2y = naz * e1x - nax * e1z
    e2z = nax * e1y - nay * e1x

    ax = -dx
    ay = -dy
    az = -dz
    a1 = ra * (ax * e1x + ay * e1y + az * e1z)
    a2 = ra * (ax * e2x + ay * e2y + az * e2z)
    k0 = ax * ax + ay * ay + az * az + ra * ra
    h0 = nbx * ax + nby * ay + nbz * az
    b1 = ra * (nbx * e1x + nby * e1y + nbz * e1z)
    b2 = ra * (nbx * e2x + nby * e2y + nbz * e2z)
    # coarse samples with a rolling window; keep the best two strict discrete minima
    n = N_SAMPLES
    gm = _g_val(_SAMP_C[n - 1], _SAMP_S[n - 1], k0, a1, a2, h0, b1, b2, rb)
    gfirst = _g_val(1.0, 0.0, k0, a1, a2, h0, b1, b2, rb)
    g0 = gfirst
    best_g = gfirst
    best_j = 0
    m1_g = np.inf
    m1_j = -1
    m2_g = np.inf
    m2_j = -1
    for i in range(1, n + 1):
        if i < n:
            gp = _g_val(_SAMP_C[i], _SAMP_S[i], k0, a1, a2, h0, b1, b2, rb)
            if gp < best_g:
                best_g = gp
                best_j = i
        else:
            gp = gfirst
        if gm >= g0 and gp > g0:
            if g0 < m1_g:
                m2_g, m2_j = m1_g, m1_j
                m1_g, m1_j = g0, i - 1
            elif g0 < m2_g:
                m2_g, m2_j = g0, i - 1
        gm = g0
        g0 = gp
    if m1_j < 0:
        # plateau (e.g. coaxial): every angle is (nearly) optimal
        m1_j = best_j
        m1_g = best_g

    # refine the best discrete minimum (and the second one, if any)
    c, s = _refine(_SAMP_C[m1_j], _SAMP_S[m1_j], m1_g, k0, a1, a2, h0, b1, b2, rb)
    pax = cax + ra * (c * e1x + s * e2x)
    pay = cay + ra * (c * e1y + s * e2y)
    paz = caz + ra * (c * e1z + s * e2z)
    dist, pbx, pby, pbz = point_disk(pax, pay, paz, cbx, cby, cbz, nbx, nby, nbz, rb)

    if m2_j >= 0:
        c, s = _refine(_SAMP_C[m2_j], _SAMP_S[m2_j], m2_g, k0, a1, a2, h0, b1, b2, rb)
        qax = cax + ra * (c * e1x + s * e2x)
        qay = cay + ra * (c * e1y + s * e2y)
        qaz = caz + ra * (c * e1z + s * e2z)
        d_2, qbx, qby, qbz = point_disk(qax, qay, qaz, cbx, cby, cbz, nbx, nby, nbz, rb)
        if d_2 < dist:
            dist = d_2
            pax, pay, paz = qax, qay, qaz
            pbx, pby, pbz = qbx, qby, qbz

    # distance from the actual points (|pa - pb| == dist to rounding)
    ex = pbx - pax
    ey = pby - pay
    ez = pbz - paz
    dist = math.sqrt(ex * ex + ey * ey + ez * ez)
    fx = pbx - cbx
    fy = pby - cby
    fz = pbz - cbz
    interior = fx * fx + fy * fy + fz * fz < rb * rb * (1.0 - 1e-12)
    return dist, pax, pay, paz, pbx, pby, pbz, interior


@numba.njit(cache=True, inline="always")
def _arc_face(cax, cay, caz, wx, wy, wz, scale, hc, cbx, cby, cbz, nbx, nby, nbz, rb2):
    """Rim point of disk a nearest to the plane of disk b, X = C_a - sign(h_c) (R_a/|w|) w, and its foot F.

    Returns (foot inside disk b, |height of X above plane b|, X, F) [m]; exact and global when inside.
    """
    f = -math.copysign(scale, hc)
    xx = cax + f * wx
    xy = cay + f * wy
    xz = caz + f * wz
    h = nbx * (xx - cbx) + nby * (xy - cby) + nbz * (xz - cbz)
    fx = xx - h * nbx
    fy = xy - h * nby
    fz = xz - h * nbz
    gx = fx - cbx
    gy = fy - cby
    gz = fz - cbz
    return gx * gx + gy * gy + gz * gz <= rb2, abs(h), xx, xy, xz, fx, fy, fz


@_jit
def disk_disk(c1x, c1y, c1z, n1x, n1y, n1z, R1, c2x, c2y, c2z, n2x, n2y, n2z, R2):
    """Shortest distance [m] between two solid disks and the closest points.

    Disk i is (Ci, ni, Ri) with unit normal ni and radius Ri >= 0 [m].
    Returns ``(dist, p1x, p1y, p1z, p2x, p2y, p2z, kind)`` with p1 in disk 1, p2 in disk 2,
    |p1 - p2| = dist, and ``kind``:

    * 0 face-face (parallel planes, dist = plane separation, points interior),
    * 1 arc(1)-face(2), 2 face(1)-arc(2), 3 arc-arc,
    * 4 the solid disks intersect (dist = 0, p1 = p2 is a point of the intersection),
    * 5 point-like (R1 = 0 and/or R2 = 0: point-disk or point-point).

    Arc-face gap (non-parallel): |h| - R1 |w| with h = n2.(C1 - C2), w = n2 - (n1.n2) n1
    (valid when the foot of the extreme rim point lies in the other disk); arc-arc distance:
    min over the rim angle of the point-circle distance, see the module docstring.
    """
    dx = c2x - c1x
    dy = c2y - c1y
    dz = c2z - c1z
    scale = R1 + R2 + math.sqrt(dx * dx + dy * dy + dz * dz)

    # ---- point-like limits ------------------------------------------------------------
    if R1 <= 0.0:
        d, kx, ky, kz = point_disk(c1x, c1y, c1z, c2x, c2y, c2z, n2x, n2y, n2z, R2)
        return d, c1x, c1y, c1z, kx, ky, kz, 5
    if R2 <= 0.0:
        d, kx, ky, kz = point_disk(c2x, c2y, c2z, c1x, c1y, c1z, n1x, n1y, n1z, R1)
        return d, kx, ky, kz, c2x, c2y, c2z, 5

    ux, uy, uz, sn = normal_cross(n1x, n1y, n1z, n2x, n2y, n2z)

    # ---- parallel planes ------------------------------------------------------------
    if sn < PARALLEL_TOL:
        h = n1x * dx + n1y * dy + n1z * dz
        qx = dx - h * n1x
        qy = dy - h * n1y
        qz = dz - h * n1z
        dq = math.sqrt(qx * qx + qy * qy + qz * qz)
        if dq <= R1 + R2:
            if dq + R2 <= R1:
                # projection of disk 2 inside disk 1: p2 = C2, p1 its projection on plane 1
                p1x = c1x + qx
                p1y = c1y + qy
                p1z = c1z + qz
                p2x, p2y, p2z = c2x, c2y, c2z
            else:
                if dq + R1 <= R2:
                    t = 0.0
                else:
                    t = 0.5 * (dq - R2 + R1) / dq
                p1x = c1x + t * qx
                p1y = c1y + t * qy
                p1z = c1z + t * qz
                hp = n2x * (c2x - p1x) + n2y * (c2y - p1y) + n2z * (c2z - p1z)
                p2x = p1x + hp * n2x
                p2y = p1y + hp * n2y
                p2z = p1z + hp * n2z
            if abs(h) <= 1e-14 * scale:
                return 0.0, p1x, p1y, p1z, p1x, p1y, p1z, 4
            ex = p2x - p1x
            ey = p2y - p1y
            ez = p2z - p1z
            return math.sqrt(ex * ex + ey * ey + ez * ez), p1x, p1y, p1z, p2x, p2y, p2z, 0
        # disjoint projections: 2-D circle-circle along the centre line
        f = R1 / dq
        p1x = c1x + f * qx
        p1y = c1y + f * qy
        p1z = c1z + f * qz
        # direction -q/|q| made exactly tangent to plane 2
        hq = n2x * qx + n2y * qy + n2z * qz
        wx = qx - hq * n2x
        wy = qy - hq * n2y
        wz = qz - hq * n2z
        f = R2 / math.sqrt(wx * wx + wy * wy + wz * wz)
        p2x = c2x - f * wx
        p2y = c2y - f * wy
        p2z = c2z - f * wz
        ex = p2x - p1x
        ey = p2y - p1y
        ez = p2z - p1z
        return math.sqrt(ex * ex + ey * ey + ez * ez), p1x, p1y, p1z, p2x, p2y, p2z, 3

    # ---- non-parallel: arc-face shortcuts ---------------------------------------------
    # w1 = (n1 x n2) x n1 = n2 - (n1.n2) n1 (in plane 1), w2 = n2 x (n1 x n2) = n1 - (n1.n2) n2
    w1x = uy * n1z - uz * n1y
    w1y = uz * n1x - ux * n1z
    w1z = ux * n1y - uy * n1x
    w2x = n2y * uz - n2z * uy
    w2y = n2z * ux - n2x * uz
    w2z = n2x * uy - n2y * ux
    hc1 = -(n2x * dx + n2y * dy + n2z * dz)  # height of C1 above plane 2
    hc2 = n1x * dx + n1y * dy + n1z * dz  # height of C2 above plane 1
    gap1 = abs(hc1) - R1 * sn
    gap2 = abs(hc2) - R2 * sn
    r2sq = R2 * R2
    r1sq = R1 * R1

    if gap1 > 0.0:
        hit, h, xx, xy, xz, fx, fy, fz = _arc_face(c1x, c1y, c1z, w1x, w1y, w1z, R1 / sn, hc1,
                                                   c2x, c2y, c2z, n2x, n2y, n2z, r2sq)
        if hit:
            return h, xx, xy, xz, fx, fy, fz, 1
    if gap2 > 0.0:
        hit, h, xx, xy, xz, fx, fy, fz = _arc_face(c2x, c2y, c2z, w2x, w2y, w2z, R2 / sn, hc2,
                                                   c1x, c1y, c1z, n1x, n1y, n1z, r1sq)
        if hit:
            return h, fx, fy, fz, xx, xy, xz, 2

    # ---- intersection: chords of both disks on the common line -----------------------
    if gap1 <= 0.0 and gap2 <= 0.0:
        sn2 = sn * sn
        s1 = hc1 / sn
        s2 = hc2 / sn
        a1 = math.sqrt(max(r1sq - s1 * s1, 0.0))
        a2 = math.sqrt(max(r2sq - s2 * s2, 0.0))
        # F1 = C1 - hc1 w1/sn^2 is the foot of C1 on the line within plane 1 (same for F2)
        f1 = -hc1 / sn2
        f1x = c1x + f1 * w1x
        f1y = c1y + f1 * w1y
        f1z = c1z + f1 * w1z
        delta = (ux * dx + uy * dy + uz * dz) / sn
        lo = max(-a1, delta - a2)
        hi = min(a1, delta + a2)
        if lo <= hi:
            t = 0.5 * (lo + hi) / sn
            px = f1x + t * ux
            py = f1y + t * uy
            pz = f1z + t * uz
            # the common line is ill-conditioned for nearly parallel planes: project the point on
            # disk 2 and then on disk 1 (no-ops up to rounding in the well-conditioned case)
            _, px, py, pz = point_disk(px, py, pz, c2x, c2y, c2z, n2x, n2y, n2z, R2)
            _, px, py, pz = point_disk(px, py, pz, c1x, c1y, c1z, n1x, n1y, n1z, R1)
            return 0.0, px, py, pz, px, py, pz, 4

    # ---- rim-rim: parametrise the rim of the larger disk ------------------------------
    if R1 >= R2:
        d, pax, pay, paz, pbx, pby, pbz, inter = _rim_rim(
            c1x, c1y, c1z, n1x, n1y, n1z, R1, c2x, c2y, c2z, n2x, n2y, n2z, R2, scale
        )
        return d, pax, pay, paz, pbx, pby, pbz, (1 if inter else 3)
    d, pax, pay, paz, pbx, pby, pbz, inter = _rim_rim(
        c2x, c2y, c2z, n2x, n2y, n2z, R2, c1x, c1y, c1z, n1x, n1y, n1z, R1, scale
    )
    return d, pbx, pby, pbz, pax, pay, paz, (2 if inter else 3)
