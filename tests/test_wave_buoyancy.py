"""Buoyancy in an Airy wave (kernels/hydro.py) against the wave's integrals over a floating disk."""

import math

import numpy as np
import pytest
from scipy.special import j1, jv

from ilss.kernels import hydro

RHO, G = 1025.0, 9.81
DIRECTION = (0.6, 0.8)  # cos, sin of the wave's direction


def buoyancy(x, q, R, half, amp, wavelength, t=0.0, plane_kr=hydro.PLANE_KR, rings=5, sectors=20):
    """(vertical force [N], torque (3) [N m]) on upright cylinders of radius R, thickness 2 half (level ice carrying
    its cell: no rim), centres x (n, 3), orientations q (n, 4), in an Airy wave on deep water; drag and inertia
    off."""
    n = len(x)
    k = 2 * math.pi / wavelength
    omega = math.sqrt(G * k)
    R, half = np.full(n, R), np.full(n, half)
    core, rim, cos_s, sin_s = hydro.element_tables(rings, 1, sectors)
    zero = np.zeros((n, 3))
    force, torque = np.zeros((n, 3)), np.zeros((n, 3))
    vol = 2 * half * math.pi * R ** 2
    hydro.hydro_forces(x, q, zero, zero, R, np.zeros(n, np.bool_), half, vol, RHO, G, zero, zero, t, amp, k,
                       omega, *DIRECTION, 1e4, 0.0, 0.0, 0.0, 0.0, 0.0, np.zeros(n), core, rim, cos_s, sin_s,
                       force, torque, np.zeros(n), np.zeros(n), np.zeros(n), 900 * vol, np.zeros((n, 3)),
                       plane_kr)
    return force[:, 2], torque


@pytest.mark.parametrize("kR", [0.1, 0.4, 1.0])
def test_an_upright_disk_feels_the_wave_averaged_over_it(kR):
    """An upright disk of radius R, its every column cut by the surface eta = a cos(th + k x_par), displaces
    pi R^2 (r - z) + int eta dA and feels the torque rho g int (d x e_z) eta dA, with (Airy wave over a disk)
        int eta dA = a cos(th) 2 pi R^2 J1(kR)/(kR),   int d eta dA = -a sin(th) (2 pi R^2 J2(kR)/k) k_hat.
    Within 0.1 % of rho g a pi R^2 (and of it times R) with 5 rings of 20 sectors (the curvature term that the Taylor
    expansion keeps is 2 % of it at k R = 0.4): k R = 0.1 and 0.4 take the wave's Taylor expansion about the centre
    (k (R + r) <= PLANE_KR = 0.5), k R = 1 the wave at each column."""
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
    r + depth (1 + (a k)^2): 0.7 % more at depth = 0.15.)"""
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
