"""Floes in an Airy wave (kernels/hydro.py): the buoyancy against the wave's integrals over a floating disk, and a
small floe riding the wave."""

import math

import numpy as np
import pytest
from scipy.special import j1, jv

from ilss.kernels import hydro, integrate

RHO, G = 1025.0, 9.81
DIRECTION = (0.6, 0.8)  # cos, sin of the wave's direction


def buoyancy(x, q, R, half, amp, wavelength, t=0.0, plane_kr=hydro.PLANE_KR, rings=5, sectors=20, rim=False):
    """(vertical force [N], torque (3) [N m]) on upright cylinders of radius R, thickness 2 half (level ice carrying
    its cell: no rim), or with rim on disks of core radius R dilated by half (3 rim rings), centres x (n, 3),
    orientations q (n, 4), in an Airy wave on deep water; drag and inertia off."""
    n = len(x)
    k = 2 * math.pi / wavelength
    omega = math.sqrt(G * k)
    R, half = np.full(n, R), np.full(n, half)
    core, rims, cos_s, sin_s = hydro.element_tables(rings, 3, sectors)
    zero = np.zeros((n, 3))
    force, torque = np.zeros((n, 3)), np.zeros((n, 3))
    vol = 2 * half * math.pi * R ** 2  # the drag's plan area only: drag is off
    hydro.hydro_forces(x, q, zero, zero, R, np.full(n, rim), half, vol, RHO, G, zero, zero, t, amp, k,
                       omega, *DIRECTION, 1e4, 0.0, 0.0, 0.0, 0.0, 0.0, np.zeros(n), core, rims, cos_s, sin_s,
                       force, torque, np.zeros(n), np.zeros(n), np.zeros(n), 900 * vol, np.zeros((n, 3)),
                       plane_kr)
    return force[:, 2], torque


def exact_columns(x, q, R, half, amp, wavelength, rings=5, sectors=200):
    """(vertical force [N], torque x, y [N m]) of the columns of upright cylinders (as `buoyancy`), each column's
    water line found on the Airy surface itself: the root of z(s) - eta(x(s), y(s)) along the column's axis (Newton),
    at t = 0."""
    k = 2 * math.pi / wavelength
    qw, qx, qy, qz = np.asarray(q).T
    e1 = np.stack([1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy + qw * qz), 2 * (qx * qz - qw * qy)], 1)
    e2 = np.stack([2 * (qx * qy - qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz + qw * qx)], 1)
    n = np.stack([2 * (qx * qz + qw * qy), 2 * (qy * qz - qw * qx), 1 - 2 * (qx * qx + qy * qy)], 1)
    flip = n[:, 2] < 0
    n[flip] *= -1
    e2[flip] *= -1
    edges = np.linspace(0.0, R, rings + 1)
    area = np.pi * np.diff(edges ** 2)
    rc = 2 / 3 * np.diff(edges ** 3) / np.diff(edges ** 2)
    angle = (np.arange(sectors) + 0.5) * 2 * np.pi / sectors
    u = np.cos(angle)[:, None, None] * e1 + np.sin(angle)[:, None, None] * e2  # (sectors, floes, 3)
    offset = rc[:, None, None, None] * u  # (rings, sectors, floes, 3)
    mid = np.asarray(x) + offset

    def height(s, ds=0.0):
        p = mid + (s + ds)[..., None] * n
        return p[..., 2] - amp * np.cos(k * (p[..., 0] * DIRECTION[0] + p[..., 1] * DIRECTION[1]))

    s = np.zeros(mid.shape[:-1])
    for _ in range(30):
        s -= height(s) * 2e-7 / (height(s, 1e-7) - height(s, -1e-7))
    top = np.clip(s, -half, half)  # wet from the column's bottom to its water line
    dv = (top + half) * (area / sectors)[:, None, None]
    lever = offset + 0.5 * (top - half)[..., None] * n
    return (RHO * G * dv.sum((0, 1)),
            RHO * G * np.stack([(lever[..., 1] * dv).sum((0, 1)), -(lever[..., 0] * dv).sum((0, 1))], 1))


@pytest.mark.parametrize("amp", [0.0, 0.6])
def test_a_floe_tipping_through_edge_on_feels_no_jump(amp):
    """A floe (R = 0.3 m core, r = 0.2 m) tipped from 67 to 113 deg in 4000 steps, in calm water and at the node of
    a 20 m wave of slope a k = 0.19 (where the surface is steeper than the floe, n_z - G.n < 0, for part of the
    sweep): the force and torque change smoothly, no step between neighbouring tilts larger than 1e-4 of rho_w g V
    (and of it times R + r); a switch to the 20-sector column sum on edge would step by about 2e-3."""
    wavelength, R, half = 20.0, 0.3, 0.2
    k = 2 * math.pi / wavelength
    node = 0.5 * math.pi / k
    tilt = np.linspace(0.5 * math.pi - 0.4, 0.5 * math.pi + 0.4, 4001)
    axis = np.array([-DIRECTION[1], DIRECTION[0], 0.0])  # across the wave: the floe tips along the slope
    x = np.tile([node * DIRECTION[0], node * DIRECTION[1], -0.05], (len(tilt), 1))
    q = np.column_stack([np.cos(tilt / 2), np.outer(np.sin(tilt / 2), axis)])
    fz, torque = buoyancy(x, q, R, half, amp, wavelength, rim=True)
    scale = RHO * G * 2 * half * math.pi * (R + half) ** 2
    assert np.max(np.abs(np.diff(fz))) < 1e-4 * scale
    assert np.max(np.abs(np.diff(torque, axis=0))) < 1e-4 * scale * (R + half)


@pytest.mark.parametrize("kR, tolerance", [(0.1, 5e-4), (0.3, 2.5e-3), (0.6, 3e-3)])
def test_a_floe_awash_in_a_wave_displaces_what_its_columns_do_on_the_surface(kR, tolerance):
    """Upright cylinders (h = 0.6 m) tilted up to 6 deg, their centres within 0.3 m of the mean level in a wave of
    a = 0.4 m, 40 m long: most rings have the water line over or under some of their columns. Against the same
    columns with each one's water line found on the Airy surface (200 sectors), the force and torque are within
    `tolerance` of rho_w g a pi R^2 (and of it times R): the wave's Taylor expansion (k (R + r) <= PLANE_KR; the
    ring's mean of the curvature term leaves its variation round the ring, which counts where the ring is cut in
    only some columns: measured 1.8e-4 and 1.6e-3 at k R = 0.1 and 0.3), and beyond it the wave at each column's
    mid-point, level across the column (k R = 0.6; measured 2.6e-3)."""
    wavelength, amp, half = 40.0, 0.4, 0.3
    k = 2 * math.pi / wavelength
    R = kR / k
    rng = np.random.default_rng(3)
    n = 120
    x = np.column_stack([rng.uniform(0, wavelength, (n, 2)), rng.uniform(-0.3, 0.3, n)])
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=1)[:, None]
    tilt = rng.uniform(0.0, 0.1, n)
    q = np.column_stack([np.cos(tilt / 2), axis * np.sin(tilt / 2)[:, None]])
    assert (k * (R + half) <= hydro.PLANE_KR) == (kR < 0.5)  # the kernel's criterion: the Taylor surface or not
    fz, torque = buoyancy(x, q, R, half, amp, wavelength)
    exact_f, exact_t = exact_columns(x, q, R, half, amp, wavelength)
    scale = RHO * G * amp * math.pi * R ** 2
    assert np.max(np.abs(fz - exact_f)) < tolerance * scale
    assert np.max(np.abs(torque[:, :2] - exact_t)) < tolerance * scale * R


@pytest.mark.parametrize("rim", [False, True])
def test_a_tilted_floe_cut_by_the_water_line_displaces_what_its_columns_do(rim):
    """Floes 4 m across (h = 0.6 m) tilted up to 70 deg, lifted or sunk by up to 0.6 m, so that the water line
    crosses the top or bottom of some of a ring's columns: in calm water the ring's integrals over the angle
    (kernels.hydro._ring_integrals) give the volume and torque of its columns summed over 4000 sectors within 1e-5
    of rho_w g V (and of it times the radius); 20 sectors would be 2 % off (a sum over few sectors of a clamped
    water line). The columns are taken at the wave's level with an amplitude of 1e-15 m and plane_kr = 0, the
    column loop's path."""
    rng = np.random.default_rng(2)
    n = 400
    x = np.column_stack([rng.uniform(0, 50, (n, 2)), rng.uniform(-0.6, 0.6, n)])
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=1)[:, None]
    tilt = rng.uniform(0.0, 1.2, n)
    q = np.column_stack([np.cos(tilt / 2), axis * np.sin(tilt / 2)[:, None]])
    R, half = 2.0, 0.3
    fz, torque = buoyancy(x, q, R, half, 0.0, 40.0, rim=rim)
    fine_f, fine_t = buoyancy(x, q, R, half, 1e-15, 40.0, plane_kr=0.0, sectors=4000, rim=rim)
    coarse_f, _ = buoyancy(x, q, R, half, 1e-15, 40.0, plane_kr=0.0, sectors=20, rim=rim)
    reach = R + half if rim else R
    scale = RHO * G * 2 * half * math.pi * reach ** 2
    assert np.max(np.abs(fz - fine_f)) < 1e-5 * scale
    assert np.max(np.abs(torque - fine_t)) < 1e-5 * scale * reach
    assert np.max(np.abs(coarse_f - fine_f)) > 1e-3 * scale  # the case has rings cut in only some columns


@pytest.mark.parametrize("kR", [0.1, 0.28, 1.0])
def test_an_upright_disk_feels_the_wave_averaged_over_it(kR):
    """An upright disk of radius R, its every column cut by the surface eta = a cos(th + k x_par), displaces
    pi R^2 (r - z) + int eta dA and feels the torque rho g int (d x e_z) eta dA, with (Airy wave over a disk)
        int eta dA = a cos(th) 2 pi R^2 J1(kR)/(kR),   int d eta dA = -a sin(th) (2 pi R^2 J2(kR)/k) k_hat.
    Within 0.1 % of rho g a pi R^2 (and of it times R) with 5 rings of 20 sectors (the curvature term that the Taylor
    expansion keeps is 1 % of it at k R = 0.28; what it leaves of the torque, J2 = (kR)^2/8 (1 - (kR)^2/12 ...),
    is 5e-4): k R = 0.1 and 0.28 take the wave's Taylor expansion about the centre (k (R + r) <= PLANE_KR = 0.35),
    k R = 1 the wave at each column."""
    wavelength, amp, half = 40.0, 0.2, 0.4
    k = 2 * math.pi / wavelength
    R = kR / k
    phases = np.linspace(0.0, 2 * math.pi, 9)[:-1]  # th at the centre
    z = np.linspace(-0.15, 0.15, len(phases))  # the centre's height: every column stays cut (|z| + a < r)
    x = np.column_stack([np.outer(phases / k, DIRECTION), z])
    q = np.tile([1.0, 0.0, 0.0, 0.0], (len(phases), 1))
    fz, torque = buoyancy(x, q, R, half, amp, wavelength)
    area = math.pi * R ** 2
    expected_f = RHO * G * (area * (half - z) + amp * np.cos(phases) * 2 * area * j1(kR) / kR)
    along = -amp * np.sin(phases) * 2 * area * jv(2, kR) / k  # int (d . k_hat) eta dA
    expected_t = RHO * G * np.column_stack([along * DIRECTION[1], -along * DIRECTION[0], 0 * along])
    scale = RHO * G * amp * area
    assert np.max(np.abs(fz - expected_f)) < 1e-3 * scale
    assert np.max(np.abs(torque - expected_t)) < 1e-3 * scale * R


@pytest.mark.parametrize("depth", [-0.2, 0.0, 0.15])
def test_a_disk_lying_on_the_waves_slope_displaces_its_depth_below_it(depth):
    """A small disk (k R = 0.09) at a node of a steep wave (slope a k = 0.19), lying on the surface's slope with
    its centre `depth` below the surface along its normal m, displaces pi R^2 (r + depth) and feels the torque
    rho g V_sub (depth - r)/2 (m x e_z) (the centre of its wet part lies (depth - r)/2 along m), within 1e-5 of
    rho g pi R^2 r: at the node the surface is flat to O(a (k R)^3). (Taking the surface's height at each
    column's mid-point and the water line along the normal as if the surface were level would give
    r + depth (1 + (a k)^2): 1.5 % more at depth = 0.15.)"""
    wavelength, amp, R, half = 20.0, 0.6, 0.3, 0.2
    k = 2 * math.pi / wavelength
    x, q, normals = [], [], []
    for phase in (math.pi / 2, 3 * math.pi / 2):  # the surface falls, then rises along the wave's direction
        slope = -amp * k * math.sin(phase)
        grad = slope * np.array(DIRECTION)
        m = np.array([-grad[0], -grad[1], 1.0]) / math.sqrt(1 + slope ** 2)
        axis = np.cross([0.0, 0.0, 1.0], m)  # the rotation that takes e_z to m
        angle = math.asin(np.linalg.norm(axis))
        axis /= np.linalg.norm(axis)
        q.append([math.cos(angle / 2), *(math.sin(angle / 2) * axis)])
        centre = phase / k * np.array(DIRECTION)
        x.append([*centre, -depth * math.sqrt(1 + slope ** 2)])  # eta = 0 at the node
        normals.append(m)
    fz, torque = buoyancy(np.array(x), np.array(q), R, half, amp, wavelength)
    area = math.pi * R ** 2
    scale = RHO * G * area * half
    assert np.max(np.abs(fz - RHO * G * area * (half + depth))) < 1e-5 * scale
    lever = 0.5 * (depth - half)
    for m, t in zip(normals, torque):
        expected = RHO * G * area * (half + depth) * lever * np.array([m[1], -m[0], 0.0])
        assert np.max(np.abs(t - expected)) < 1e-5 * scale * R


def test_a_small_floe_rides_a_wave_as_its_oscillator_says():
    """A floe 2 m across, h = 0.3 m, in a 20 m Airy wave (a = 0.1 m, deep water; k (R + r) = 0.31), started on its
    steady motion: horizontally it follows the water, rho_w V_sub (1 + Cm) du/dt on m + Cm rho_w V_sub with
    m = rho_w V_sub, so its speed swings by a w e^(k z) (z its centre); vertically it heaves as the oscillator
    (m + m_a) z'' = C (f a cos th - z) - m_a w^2 e^(k z) a cos th, C = rho_w g A_wp, m_a = Cm rho_w V_sub,
    f = 2 J1(k a_wp)/(k a_wp) the wave averaged over its waterplane (docs/physics.md §6.1, §6.4):
    Z/a = (C f - m_a w^2 e^(k z))/(C - (m + m_a) w^2) = 1.085, within 0.2 % of a (1.099 with f = 1, 1.00 for a
    floe that followed the surface); its speed within 0.5 %."""
    from ilss.floes import FloeSet
    from ilss.scenario import scenario_from_dict
    from ilss.simulation import Simulation

    R, r, amp, wavelength, cm = 0.85, 0.15, 0.1, 20.0, 0.2
    k = 2 * math.pi / wavelength
    omega = math.sqrt(G * k)

    def sim_with(height_m, z, vx=0.0, vz=0.0):
        sc = scenario_from_dict({
            "domain": {"x_min": -20, "x_max": 20, "y_min": -20, "y_max": 20, "periodic_x": False,
                       "periodic_y": False},
            "water": {"depth_m": 1000.0, "waves": {"height_m": height_m, "length_m": wavelength,
                                                    "direction_deg": 0.0}},
            "hydro": {"form_drag": 0.0, "skin_drag": 0.0, "heave_drag": 0.0, "drag_moment": 0.0, "added_mass": cm},
            "time": {"duration_s": 10.0}})
        return Simulation(sc, floes=FloeSet.from_arrays([R], [r], 910.0, [[0.0, 0.0, z]], v=[[vx, 0.0, vz]]))

    calm = sim_with(0.0, 0.0)
    lo, hi = -r, r  # the centre's height where buoyancy carries the weight, by bisection on the column model
    for _ in range(60):
        calm.x[0, 2] = 0.5 * (lo + hi)
        calm.refresh_forces()
        lo, hi = (calm.x[0, 2], hi) if calm.force[0, 2] > 0 else (lo, calm.x[0, 2])
    z0 = calm.x[0, 2]
    m, vsub = calm.m[0], calm.vsub[0]
    assert m == pytest.approx(RHO * vsub, rel=1e-9)
    a_wp = R + math.sqrt(r * r - z0 * z0)  # the waterline's radius on the rim
    stiffness = RHO * G * math.pi * a_wp ** 2
    added = cm * RHO * vsub
    decay = math.exp(k * z0)
    heave = amp * (stiffness * 2 * j1(k * a_wp) / (k * a_wp) - added * omega ** 2 * decay) / (
        stiffness - (m + added) * omega ** 2)
    sim = sim_with(2 * amp, z0 + heave, vx=amp * omega * decay)  # th = 0 at t = 0: crest, horizontal speed largest
    period = 2 * math.pi / omega
    z, vx = [], []
    for _ in range(int(2 * period / sim.dt)):
        sim.step()
        z.append(sim.x[0, 2])
        vx.append(sim.v[0, 0])
    # the heave at the wave's frequency, by least squares beside the free heave (at the natural frequency w_n,
    # undamped here) that the start sets off
    t = sim.dt * (1 + np.arange(len(z)))
    natural = math.sqrt(stiffness / (m + added))
    fit = np.linalg.lstsq(np.column_stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t),
                                           np.cos(natural * t), np.sin(natural * t)]), np.array(z), rcond=None)[0]
    assert math.hypot(fit[1], fit[2]) == pytest.approx(heave, abs=2e-3 * amp)
    assert heave / amp == pytest.approx(1.085, abs=0.002)
    assert 0.5 * (max(vx) - min(vx)) == pytest.approx(amp * omega * decay, rel=5e-3)


def test_floes_start_lying_on_the_wave_turning_and_moving_with_it():
    """A generated field in a wave starts with each floe's normal along the surface's (-grad eta, 1) and its angular
    velocity the rate at which that normal turns, a k w cos(th)/(1 + S^2) about (sin b, -cos b, 0) (S the slope),
    to rounding; so a floe on the wave's steady motion does not start by pitching at its own period."""
    from ilss.floes import generate_ice_field
    from ilss.scenario import scenario_from_dict

    amp, wavelength, beta = 0.5, 30.0, 30.0
    sc = scenario_from_dict({
        "domain": {"x_min": 0, "x_max": 60, "y_min": 0, "y_max": 60, "periodic_x": False, "periodic_y": False},
        "ice": {"concentration": 0.5, "thickness_m": 0.4, "drift_m_s": [0.2, 0.0, 0.0],
                "diameter": {"distribution": "uniform", "mean_m": 3.0, "spread_m": 1.0, "min_m": 2.0, "max_m": 4.0}},
        "water": {"depth_m": 200.0, "waves": {"height_m": 2 * amp, "length_m": wavelength, "direction_deg": beta}}})
    floes, _ = generate_ice_field(sc)
    k = 2 * math.pi / wavelength
    omega = math.sqrt(G * k * math.tanh(k * 200.0))
    c, s = math.cos(math.radians(beta)), math.sin(math.radians(beta))
    theta = k * (floes.x[:, 0] * c + floes.x[:, 1] * s)
    slope = -amp * k * np.sin(theta)
    surface_normal = np.column_stack([-slope * c, -slope * s, np.ones_like(slope)]) / np.sqrt(1 + slope ** 2)[:, None]
    normal = np.empty((floes.n, 3))
    integrate.update_normals(np.ascontiguousarray(floes.q), normal)
    assert floes.n > 50 and np.abs(slope).max() > 0.9 * amp * k
    assert np.allclose(normal, surface_normal, atol=1e-12)
    turning = (amp * k * omega * np.cos(theta) / (1 + slope ** 2))[:, None] * np.array([s, -c, 0.0])
    assert np.allclose(floes.w, turning, atol=1e-12)
    # and moving with the drift plus the deep-water orbital velocity at its centre before it was raised by eta (a
    # centre above the surface takes the surface's)
    eta = amp * np.cos(theta)
    orbit = amp * omega * np.exp(k * np.minimum(floes.x[:, 2] - eta, eta))
    expected = np.column_stack([0.2 + orbit * np.cos(theta) * c, orbit * np.cos(theta) * s, orbit * np.sin(theta)])
    assert np.allclose(floes.v, expected, rtol=1e-9, atol=1e-12)
