"""Time integration: velocity Verlet for translation, angular momentum + quaternion for rotation.

Translation (Swope et al. 1982): v += a dt/2; x += v dt; forces; v += a dt/2,
with a = F/(m + m_a) [m/s^2] (F [N], m and the added mass m_a [kg], dt [s]).
Rotation: the world-frame angular momentum L gets the same half kicks; the angular
velocity is w = I_w^-1 L [rad/s] (L [kg m^2/s], I [kg m^2]) with I_w^-1 L = L/I_d + (1/I_a - 1/I_d)(n.L) n for an
axisymmetric body (I_a about the normal n, I_d about a diameter), so torque-free
precession is exact in L; the quaternion turns by exp(w dt/2): q <- [cos(|w|dt/2),
sin(|w|dt/2) w/|w|] (x) q, then is renormalised (Omelyan-style splitting).
"""

import math

import numba as nb
import numpy as np


#: magnitudes below this are set to zero in v, L and q: a motion damped towards rest decays geometrically into
#: subnormal numbers (seen: spins of 1e-323 rad/s, quaternion parts of 1e-260), whose arithmetic is many times
#: slower on x86; their products stay normal numbers
TINY = 1e-150


@nb.njit(cache=True, inline="always")
def _flush(a):
    """a, or 0 where |a| < TINY."""
    return a if abs(a) >= TINY else 0.0


@nb.njit(cache=True, inline="always")
def _normal(q, i, nrm):
    qw, qx, qy, qz = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
    nrm[i, 0] = 2 * (qx * qz + qw * qy)
    nrm[i, 1] = 2 * (qy * qz - qw * qx)
    nrm[i, 2] = 1 - 2 * (qx * qx + qy * qy)


@nb.njit(cache=True, inline="always")
def _omega(L, nrm, i, inv_a, inv_d, w):
    """w = L/I_d + (1/I_a - 1/I_d)(n.L) n [rad/s], from the inverse principal moments [1/(kg m^2)]."""
    nl = L[i, 0] * nrm[i, 0] + L[i, 1] * nrm[i, 1] + L[i, 2] * nrm[i, 2]
    c = (inv_a - inv_d) * nl
    for b in range(3):
        w[i, b] = L[i, b] * inv_d + c * nrm[i, b]


@nb.njit(cache=True, inline="always")
def _gravity_only(force, torque, m, g, i):
    force[i, 0] = 0.0
    force[i, 1] = 0.0
    force[i, 2] = -m[i] * g
    torque[i, 0] = 0.0
    torque[i, 1] = 0.0
    torque[i, 2] = 0.0


@nb.njit(cache=True, parallel=True)
def update_normals(q, nrm):
    """n = R(q) e_z for every floe [-]."""
    for i in nb.prange(q.shape[0]):
        _normal(q, i, nrm)


@nb.njit(cache=True, parallel=True)
def kick_drift(x, v, L, w, q, nrm, force, torque, m, madd, madd_z, az, coupled, inv_a, inv_d, disk, mobile, dt, g,
               x_ref, box, periodic):
    """First half kick and the drift: v, L += dt/2 (F/(m+m_a), T) [m/s, kg m^2/s]; x += v dt [m]; q turned by w dt
    (dt [s], F [N], T [N m], m [kg]).

    Vertically the mass is m + m_a + m_az (madd_z: the local heave added mass of bonded ice, kernels.hydro), or,
    where coupled[i], the vertical acceleration is az[i] (the water under the sheet as one flow,
    kernels.sheet_water).

    mobile[i] = (translation, rotation) multiplies the kicks: 0 holds a floe (its v or L stays 0).

    The orientation is integrated only where disk[i] (R > 0, or bonded): a loose sphere's orientation does not
    enter its dynamics, so it keeps its initial quaternion (its spin w is integrated).
    Then force and torque are reset to gravity alone (F = -m g e_z, T = 0) for the next force pass.
    Returns the largest displacement since x_ref (minimum image) [m], for the neighbour list.
    """
    h = 0.5 * dt
    worst = 0.0
    ilx = 1.0 / box[0]
    ily = 1.0 / box[1]
    for i in nb.prange(x.shape[0]):
        _half_kick(v, L, force, torque, m, madd, madd_z, az, coupled, mobile, h, i)
        for b in range(3):
            x[i, b] += dt * v[i, b]
        _omega(L, nrm, i, inv_a[i], inv_d[i], w)
        wx, wy, wz = w[i, 0], w[i, 1], w[i, 2]
        wm = math.sqrt(wx * wx + wy * wy + wz * wz)
        if wm > 0.0 and disk[i]:
            ang = 0.5 * wm * dt
            if ang < 1e-3:
                # Taylor series, exact to round-off for small turns and much cheaper than sin/cos
                a2_ = ang * ang
                s = 0.5 * dt * (1.0 - a2_ * (1.0 / 6.0) * (1.0 - a2_ * (1.0 / 20.0)))
                c = 1.0 - 0.5 * a2_ * (1.0 - a2_ * (1.0 / 12.0) * (1.0 - a2_ * (1.0 / 30.0)))
            else:
                s = math.sin(ang) / wm
                c = math.cos(ang)
            a0, a1, a2, a3 = c, s * wx, s * wy, s * wz
            b0, b1, b2, b3 = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
            c0 = a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3
            c1 = a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2
            c2 = a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1
            c3 = a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0
            # |c| = 1 to round-off: one Newton step of 1/sqrt about 1 renormalises it
            norm = 1.5 - 0.5 * (c0 * c0 + c1 * c1 + c2 * c2 + c3 * c3)
            q[i, 0] = _flush(c0 * norm)
            q[i, 1] = _flush(c1 * norm)
            q[i, 2] = _flush(c2 * norm)
            q[i, 3] = _flush(c3 * norm)
            _normal(q, i, nrm)
            _omega(L, nrm, i, inv_a[i], inv_d[i], w)
        _gravity_only(force, torque, m, g, i)
        dx = x[i, 0] - x_ref[i, 0]
        dy = x[i, 1] - x_ref[i, 1]
        dz = x[i, 2] - x_ref[i, 2]
        if periodic[0]:
            dx -= box[0] * np.rint(dx * ilx)
        if periodic[1]:
            dy -= box[1] * np.rint(dy * ily)
        worst = max(worst, dx * dx + dy * dy + dz * dz)
    return math.sqrt(worst)


@nb.njit(cache=True, parallel=True)
def gather(force, torque, fbuf, tbuf, crange, spill_j, spill_f, nspill):
    """force/torque += the pair forces: the spill lists first, then the chunks in order over their windows."""
    nch = fbuf.shape[0]
    add_spills(force, torque, spill_j, spill_f, nspill)
    for i in nb.prange(force.shape[0]):
        for b in range(3):
            f = force[i, b]
            t = torque[i, b]
            for c in range(nch):
                if crange[c, 0] <= i <= crange[c, 1]:
                    f += fbuf[c, i, b]
                    t += tbuf[c, i, b]
            force[i, b] = f
            torque[i, b] = t


@nb.njit(cache=True, inline="always")
def _half_kick(v, L, force, torque, m, madd, madd_z, az, coupled, mobile, h, i):
    """Half a kick of floe i: v += h F/(m + m_a) [m/s], vertically h F/(m + m_a + m_az) or h az[i] where coupled[i];
    L += h T [kg m^2/s] (h the half step [s]; mobile[i] = (translation, rotation) multipliers)."""
    inv = mobile[i, 0] / (m[i] + madd[i])
    inv_z = mobile[i, 0] / (m[i] + madd[i] + madd_z[i])
    spin = h * mobile[i, 1]
    for b in range(3):
        if b < 2:
            dv = h * force[i, b] * inv
        elif coupled[i]:
            dv = h * az[i] * mobile[i, 0]
        else:
            dv = h * force[i, b] * inv_z
        v[i, b] = _flush(v[i, b] + dv)
        L[i, b] = _flush(L[i, b] + spin * torque[i, b])


@nb.njit(cache=True, parallel=True)
def kick(v, L, w, nrm, force, torque, m, madd, madd_z, az, coupled, inv_a, inv_d, mobile, dt):
    """The second half kick, from the forces gathered (gather) and the coupled vertical accelerations az."""
    h = 0.5 * dt
    for i in nb.prange(v.shape[0]):
        _half_kick(v, L, force, torque, m, madd, madd_z, az, coupled, mobile, h, i)
        _omega(L, nrm, i, inv_a[i], inv_d[i], w)


@nb.njit(cache=True)
def add_spills(force, torque, spill_j, spill_f, nspill):
    """force/torque += the pair forces on floes outside their chunk's window (serial, in a fixed order)."""
    for c in range(nspill.shape[0]):
        for k in range(nspill[c]):
            j = spill_j[c, k]
            for b in range(3):
                force[j, b] += spill_f[c, k, b]
                torque[j, b] += spill_f[c, k, 3 + b]


@nb.njit(cache=True, parallel=True)
def start_forces(force, torque, m, g):
    """Reset force and torque to gravity alone: F = -m g e_z, T = 0."""
    for i in nb.prange(force.shape[0]):
        _gravity_only(force, torque, m, g, i)


@nb.njit(cache=True)
def wrap_periodic(x, lo, box, periodic):
    """Put centres back into [lo, lo + box) in periodic directions."""
    for i in range(x.shape[0]):
        for b in range(2):
            if periodic[b]:
                x[i, b] = lo[b] + (x[i, b] - lo[b]) % box[b]


@nb.njit(cache=True)
def energies(v, w, L, m):
    """(translational, rotational) kinetic energy: sum 1/2 m v^2, sum 1/2 w.L [J]; serial, in a fixed order."""
    et = 0.0
    er = 0.0
    for i in range(v.shape[0]):
        et += 0.5 * m[i] * (v[i, 0] ** 2 + v[i, 1] ** 2 + v[i, 2] ** 2)
        er += 0.5 * (w[i, 0] * L[i, 0] + w[i, 1] * L[i, 1] + w[i, 2] * L[i, 2])
    return et, er


@nb.njit(cache=True)
def max_speed(v):
    """Largest floe speed [m/s], NaN if any velocity is NaN."""
    worst = 0.0
    for i in range(v.shape[0]):
        s = v[i, 0] ** 2 + v[i, 1] ** 2 + v[i, 2] ** 2
        if not s <= 1e300:
            return math.nan
        if s > worst:
            worst = s
    return math.sqrt(worst)
