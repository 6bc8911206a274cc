"""Hydrodynamic forces on floes: buoyancy by micro-elements, drag, drag moment, added mass, Airy waves.

Buoyancy follows the ILSS micro-element method (Ji et al. 2013, Acta Oceanol. Sin. 32(11)):
the floe is cut into columns along its normal; each column's submerged length below
the local water level eta(x, y, t) gives dV, and F_b = rho_w g sum dV (up), with the
torque of each dV about the centre, so tilted floes feel the restoring moment.
Waves are linear (Airy) waves (Dean & Dalrymple, Water Wave Mechanics, ch. 4):
eta = a cos(k.x - w t), w^2 = g k tanh(k d).
"""

import math

import numba as nb
import numpy as np

from . import FAST

#: floes with k (R + r) up to this take the wave's surface as its Taylor expansion about their centre (closed forms
#: per ring, one cosine per floe); larger ones take the wave's own elevation at every column (one cosine each)
PLANE_KR = 0.35


def element_tables(rings: int, rim_rings: int, sectors: int):
    """Unit element layout: radii fractions and sector cos/sin.

    Returns (core_edges, rim_edges, cos_s, sin_s): ring edges as fractions of R
    (core) and of r (rim, measured outward from R), and the sector angle cosines.
    """
    core = np.linspace(0.0, 1.0, rings + 1)
    rim = np.linspace(0.0, 1.0, rim_rings + 1)
    ang = (np.arange(sectors) + 0.5) * 2 * np.pi / sectors
    return core, rim, np.cos(ang), np.sin(ang)


@nb.njit(cache=True, inline="always")
def _rim_volume(R, r, u):
    """Volume of the rim solid between the rim circle (u = 0) and radius R + u [m^3].

    V(u) = int_0^u 4 pi (R + t) sqrt(r^2 - t^2) dt
         = 4 pi [R (u s + r^2 asin(u/r))/2 + (r^3 - s^3)/3],  s = sqrt(r^2 - u^2).
    """
    s = math.sqrt(max(r * r - u * u, 0.0))
    a = 0.5 * (u * s + r * r * math.asin(min(u / r, 1.0)))
    return 4.0 * math.pi * (R * a + (r * r * r - s * s * s) / 3.0)


#: 3-point Gauss-Legendre nodes and weights on [-1, 1]
_GAUSS_X = (-math.sqrt(0.6), 0.0, math.sqrt(0.6))
_GAUSS_W = (5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0)


@nb.njit(cache=True, inline="always")
def _ring_integrals(hc, rt, pn, half):
    """Integrals over psi in [0, pi] of c = clamp((-hc - rt cos(psi))/pn, -half, half) (rt > 0, pn >= 0): (int c,
    int c cos(psi), int c^2) [m, m, m^2], the clamped water line of a ring's columns (c = -half: dry, half: wet).

    c = -half for psi < psi_a = acos((-hc + half pn)/rt), half for psi > psi_b = acos((-hc - half pn)/rt) (clipped
    to [0, pi]), and mu - nu cos(psi) between (mu = -hc/pn, nu = rt/pn), whose integrals are elementary
    (int cos^2 = (psi_b - psi_a)/2 + (sin 2 psi_b - sin 2 psi_a)/4). Where psi_b - psi_a < 0.01 (a column nearly
    across the water line: nu large, whose elementary terms would cancel) the band between is summed by 3-point
    Gauss; pn = 0 (columns level) leaves no band.
    """
    ca = min(max((-hc + half * pn) / rt, -1.0), 1.0)  # cos(psi_a)
    cb = min(max((-hc - half * pn) / rt, -1.0), 1.0)  # cos(psi_b)
    pa, pb = math.acos(ca), math.acos(cb)
    sa, sb = math.sqrt(1.0 - ca * ca), math.sqrt(1.0 - cb * cb)  # sin(psi) >= 0 on [0, pi]
    d = pb - pa
    i0 = half * (math.pi - pb) - half * pa  # the wet (c = half) and dry (c = -half) parts
    i1 = -half * sb - half * sa
    i2 = half * half * (pa + math.pi - pb)
    if d >= 0.01:
        mu = -hc / pn
        nu = rt / pn
        cc = 0.5 * d + 0.5 * (sb * cb - sa * ca)  # with sin(2 psi) = 2 sin(psi) cos(psi)
        i0 += mu * d - nu * (sb - sa)
        i1 += mu * (sb - sa) - nu * cc
        i2 += mu * mu * d - 2.0 * mu * nu * (sb - sa) + nu * nu * cc
    elif d > 0.0:
        for g in range(3):
            psi = pa + 0.5 * d * (1.0 + _GAUSS_X[g])
            cos_psi = math.cos(psi)
            c = min(max((-hc - rt * cos_psi) / pn, -half), half)
            w = 0.5 * d * _GAUSS_W[g]
            i0 += w * c
            i1 += w * c * cos_psi
            i2 += w * c * c
    return i0, i1, i2


@nb.njit(cache=True, inline="always")
def wave_ratios(k, z, depth):
    """(cosh(k(z+d)), sinh(k(z+d)))/sinh(k d), evaluated without overflow (also for d = inf) [-]."""
    up = math.exp(k * z)
    down = math.exp(-k * (z + 2.0 * depth))
    den = 1.0 - math.exp(-2.0 * k * depth)
    return (up + down) / den, (up - down) / den


@nb.njit(cache=True, inline="always")
def wave_phase(x, y, t, k, omega, cdir, sdir):
    """(cos th, sin th) of the Airy wave's phase th = k (x cos b + y sin b) - w t at (x, y) [-]."""
    th = k * (x * cdir + y * sdir) - omega * t
    return math.cos(th), math.sin(th)


@nb.njit(cache=True, inline="always")
def wave_surface(c, s, amp, k, cdir, sdir):
    """The Airy wave's surface about a point of phase th (c = cos th, s = sin th):
    eta(x + d) = eta + G.d - 2 q (d.k_hat)^2 + O(a (k d)^3).

    Returns (eta [m], G = grad eta (2 components) [-], q = a k^2 cos(th)/4 [1/m]); the quadratic term's mean over a
    circle of radius rho with axes e1, e2 is -q rho^2 ((e1.k_hat)^2 + (e2.k_hat)^2).
    eta = a cos(th), G = -a k sin(th) (cos b, sin b), k_hat = (cos b, sin b).
    """
    slope = -amp * k * s
    return amp * c, slope * cdir, slope * sdir, 0.25 * amp * k * k * c


@nb.njit(cache=True, inline="always")
def wave_state_at(c, s, z, amp, k, omega, cdir, sdir, depth):
    """Airy wave at depth z of a point of phase th (c = cos th, s = sin th): see wave_state."""
    eta = amp * c
    ch, sh = wave_ratios(k, min(z, eta), depth)
    uh = amp * omega * ch * c
    ah = amp * omega * omega * ch * s
    w = amp * omega * sh * s
    aw = -amp * omega * omega * sh * c
    return eta, uh * cdir, uh * sdir, w, ah * cdir, ah * sdir, aw


@nb.njit(cache=True)
def wave_state(x, y, z, t, amp, k, omega, cdir, sdir, depth):
    """Airy wave at (x, y, z) and time t.

    Returns (eta, u, v, w, dudt, dvdt, dwdt): elevation [m], orbital velocity [m/s],
    local acceleration [m/s^2]. u_h = a w cosh(k(z+d))/sinh(kd) cos(th),
    w = a w sinh(k(z+d))/sinh(kd) sin(th), th = k (x cos b + y sin b) - w t; above the surface, the surface's.
    """
    if amp == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    c, s = wave_phase(x, y, t, k, omega, cdir, sdir)
    return wave_state_at(c, s, z, amp, k, omega, cdir, sdir, depth)


@nb.njit(cache=True, parallel=True, fastmath=FAST)
def hydro_forces(x, q, v, w, R, rim, r, vol, rho_w, g, water_u, water_a, t, amp, k, omega, cdir, sdir, depth,
                 cd_form, cd_skin, cd_heave, cd_moment, cm, heave_length, core_edges, rim_edges, cos_s, sin_s,
                 force, torque, added_mass, added_mass_z, vsub_out, mass, props, plane_kr=PLANE_KR):
    """Add buoyancy, drag and wave inertia to force/torque; write added mass and V_sub.

    Per floe i (centre x, normal n, core radius R, half thickness r, outer radius R + r, or R where it has no rim):
    - columns over the core rings (half length r) and, where rim[i], the rim rings (half length chosen so
      the column volume equals the exact rim-ring volume); without the rim the floe is an upright cylinder of
      radius R (level ice carrying its cell); submerged length from the local eta, which is the wave's own at
      each column where k (R + r) > plane_kr, and else its Taylor expansion about the centre (the tangent plane
      and, per ring, the mean of the curvature term: wave_surface);
      F_b = rho_w g V_sub e_z [N], tau_b = sum (x_k - x) x dF_k [N m] (V_sub [m^3], rho_w [kg/m^3], g [m/s^2]).
    - relative water velocity u_rel = u_water + u_wave(x) - v, u_water the current plus the flow round the
      structures at the floe's centre (water_u, (N, 3)), whose acceleration water_a (N, 3) acts as the waves' does;
      horizontal: F = 1/2 rho_w (Cd A_form + Cs A_wet) |u_h| u_h [N], A_form = D d_sub [m^2] (D the outer diameter),
      d_sub = V_sub/A_plan;
      vertical: F = 1/2 rho_w Cz A_wet |u_z| u_z; A_plan = V/(2r), A_wet = A_plan min(1, 2 V_sub/V).
    - drag moment M = -1/2 Cdm rho_w A_wet (D/2)^3 |w| w [N m] (the ILSS form made dimensionally a moment).
    - wave inertia (Froude-Krylov + added mass): rho_w V_sub (1 + Cm) du_wave/dt horizontally,
      Cm rho_w V_sub dw_wave/dt vertically (the vertical Froude-Krylov force is the buoyancy at eta);
      the flow's: rho_w V_sub (1 + Cm) water_a in all three directions; vertically the heave added mass m_az
      below adds m_az (dw_wave/dt + water_a_z).
    - added mass m_a = Cm rho_w V_sub [kg] (used by the integrator); props[i, 2] = m + m_a, the mass
      that the contact damping sees; and vertically m_az = rho_w A_wet L_a [kg] with L_a = heave_length[i] [m]
      (bonded ice: the water under the sheet, docs/physics.md §6.7; 0 for other floes).
    """
    n = x.shape[0]
    nsec = cos_s.shape[0]
    for i in nb.prange(n):
        qw, qx, qy, qz = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
        # body axes e1, e2, normal n from the quaternion
        e1x = 1 - 2 * (qy * qy + qz * qz)
        e1y = 2 * (qx * qy + qw * qz)
        e1z = 2 * (qx * qz - qw * qy)
        e2x = 2 * (qx * qy - qw * qz)
        e2y = 1 - 2 * (qx * qx + qz * qz)
        e2z = 2 * (qy * qz + qw * qx)
        nx = 2 * (qx * qz + qw * qy)
        ny = 2 * (qy * qz - qw * qx)
        nz = 1 - 2 * (qx * qx + qy * qy)
        if nz < 0.0:
            # the disk is symmetric about its plane: use the normal pointing up
            nx, ny, nz = -nx, -ny, -nz
            e2x, e2y, e2z = -e2x, -e2y, -e2z
        cx, cy, cz = x[i, 0], x[i, 1], x[i, 2]
        Ri = R[i]
        ri = r[i]
        outer = Ri + ri if rim[i] else Ri
        vs = 0.0
        tx = 0.0
        ty = 0.0
        nring = core_edges.shape[0] - 1 + (rim_edges.shape[0] - 1 if rim[i] else 0)
        # quick exit: the whole floe above every possible water level
        reach = Ri + ri
        if cz - reach > abs(amp) + 1e-12:
            nring = 0
        # on the Taylor surface the height above the water of a point c + o + s n of a ring of radius rho is
        # h0 + o.(e_z - G) + s (n_z - G.n) + curv rho^2 (h0 = z_c - eta_c, G the slope, curv the curvature term's
        # mean; in calm water h0 = z_c and G = curv = 0): the calm water's forms with the axes' heights taken
        # relative to the surface
        plane = amp == 0.0 or k * reach <= plane_kr
        h0, gx, gy, curv = cz, 0.0, 0.0, 0.0
        cph, sph = 1.0, 0.0  # the wave's phase at the centre (cos, sin), taken once for the buoyancy and the drag
        if amp != 0.0:
            cph, sph = wave_phase(cx, cy, t, k, omega, cdir, sdir)
        if amp != 0.0 and plane:
            h0, gx, gy, curv = wave_surface(cph, sph, amp, k, cdir, sdir)
            curv *= (e1x * cdir + e1y * sdir) ** 2 + (e2x * cdir + e2y * sdir) ** 2
            h0 = cz - h0
        pe1 = e1z - gx * e1x - gy * e1y
        pe2 = e2z - gx * e2x - gy * e2y
        pn = nz - gx * nx - gy * ny
        tilt2 = pe1 * pe1 + pe2 * pe2  # max over in-plane unit u of (u.(e_z - G))^2
        tz = math.sqrt(tilt2)
        for ring in range(nring):
            if ring < core_edges.shape[0] - 1:
                ra = core_edges[ring] * Ri
                rb = core_edges[ring + 1] * Ri
                half = ri
                area = math.pi * (rb * rb - ra * ra)
                if area <= 0.0:
                    continue
            else:
                j = ring - (core_edges.shape[0] - 1)
                ua = rim_edges[j] * ri
                ub = rim_edges[j + 1] * ri
                ra = Ri + ua
                rb = Ri + ub
                area = math.pi * (rb * rb - ra * ra)
                half = (_rim_volume(Ri, ri, ub) - _rim_volume(Ri, ri, ua)) / (2.0 * area)
            rc = 2.0 / 3.0 * (rb * rb * rb - ra * ra * ra) / (rb * rb - ra * ra)
            hc = h0 + curv * rc * rc  # the ring's centre height above its surface (the mean over the ring)
            if plane:
                # the water line along the column at angle psi from the ring's highest point is
                # s*(psi) = -(hc + rt cos(psi))/pn, rt = rc |e_z - G|_plane, pn = n_z - G.n (taken >= 0: the other
                # way along the column where the surface is steeper than the floe): the ring's volume and torque
                # are integrals over psi (_ring_integrals)
                up = 1.0 if pn >= 0.0 else -1.0
                slope = abs(pn)
                rt = rc * tz
                if -hc + rt + half * slope <= 0.0:  # every column dry
                    continue
                if -hc - rt - half * slope >= 0.0:  # every column wet
                    vs += 2.0 * half * area
                    continue
                if -half * slope < -hc - rt and -hc + rt < half * slope:  # every column cut (slope > 0):
                    mu = -hc / slope  # i0 = pi mu, i1 = -pi nu/2, i2 = pi (mu^2 + nu^2/2), nu = rt/slope
                    vs += area * (mu + half)
                    a1 = -0.5 * area * rc * rc / slope
                    a2 = 0.5 * area * (mu * mu - half * half + 0.5 * (rt / slope) ** 2)
                else:
                    i0, i1, i2 = _ring_integrals(hc, rt, slope, half)
                    vs += area * (i0 / math.pi + half)
                    # sum dV (lever): along the in-plane direction in which the ring rises, area rc i1/pi, and
                    # along n, area (i2 - pi half^2)/(2 pi) (the wet part's centroid at (c - half)/2 along n)
                    a1 = area * rc * i1 / (math.pi * tz)
                    a2 = area * (i2 - math.pi * half * half) / (2.0 * math.pi)
                lvx = a1 * (e1x * pe1 + e2x * pe2) + up * a2 * nx
                lvy = a1 * (e1y * pe1 + e2y * pe2) + up * a2 * ny
                tx += lvy
                ty -= lvx
                continue
            da = area / nsec
            for s in range(nsec):
                ox = rc * (cos_s[s] * e1x + sin_s[s] * e2x)
                oy = rc * (cos_s[s] * e1y + sin_s[s] * e2y)
                # the wave's own elevation at the column's mid-point, level across the column
                height = cz + rc * (cos_s[s] * e1z + sin_s[s] * e2z) - amp * math.cos(
                    k * ((cx + ox) * cdir + (cy + oy) * sdir) - omega * t)
                if abs(nz) > 1e-9:
                    sw = -height / nz
                    if nz > 0:
                        top = min(max(sw, -half), half)
                        length = top + half
                        sc = 0.5 * (top - half)
                    else:
                        bot = min(max(sw, -half), half)
                        length = half - bot
                        sc = 0.5 * (bot + half)
                else:
                    length = 2 * half if height < 0.0 else 0.0
                    sc = 0.0
                if length <= 0.0:
                    continue
                dv = length * da
                vs += dv
                # lever arm (column centroid minus floe centre), force dF = rho g dv e_z
                lx = ox + sc * nx
                ly = oy + sc * ny
                tx += ly * dv
                ty -= lx * dv
        fb = rho_w * g
        vsub_out[i] = vs
        force[i, 2] += fb * vs
        torque[i, 0] += fb * tx
        torque[i, 1] += fb * ty
        if vs <= 0.0:
            added_mass[i] = 0.0
            added_mass_z[i] = 0.0
            props[i, 2] = mass[i]
            continue
        # drag with the water velocity at the centre (current + orbital)
        uw = vw = ww = ax = ay = az = 0.0
        if amp != 0.0:
            _, uw, vw, ww, ax, ay, az = wave_state_at(cph, sph, cz, amp, k, omega, cdir, sdir, depth)
        ux = water_u[i, 0] + uw - v[i, 0]
        uy = water_u[i, 1] + vw - v[i, 1]
        uz = water_u[i, 2] + ww - v[i, 2]
        a_plan = vol[i] / (2.0 * ri)
        wet = a_plan * min(1.0, 2.0 * vs / vol[i])
        d_sub = vs / a_plan
        a_form = 2.0 * outer * d_sub
        uh = math.sqrt(ux * ux + uy * uy)
        ch = 0.5 * rho_w * (cd_form * a_form + cd_skin * wet) * uh
        cz_ = 0.5 * rho_w * cd_heave * wet * abs(uz)
        inertia = rho_w * vs * (1.0 + cm)
        heave = rho_w * wet * heave_length[i]
        force[i, 0] += ch * ux + inertia * (ax + water_a[i, 0])
        force[i, 1] += ch * uy + inertia * (ay + water_a[i, 1])
        # vertically the waves' Froude-Krylov part is already in the buoyancy at the local eta; the heave added
        # mass takes the water's vertical acceleration too
        force[i, 2] += cz_ * uz + (cm * rho_w * vs + heave) * az + (inertia + heave) * water_a[i, 2]
        wmag = math.sqrt(w[i, 0] ** 2 + w[i, 1] ** 2 + w[i, 2] ** 2)
        cmom = 0.5 * cd_moment * rho_w * wet * outer ** 3 * wmag
        torque[i, 0] -= cmom * w[i, 0]
        torque[i, 1] -= cmom * w[i, 1]
        torque[i, 2] -= cmom * w[i, 2]
        added_mass[i] = cm * rho_w * vs
        added_mass_z[i] = heave
        props[i, 2] = mass[i] + added_mass[i]
