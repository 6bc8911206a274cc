"""The potential flow round structures (ilss.flow) against the sphere's analytic flow, and a floe carried by it."""

import numpy as np
import pytest
import trimesh
from scipy.integrate import solve_ivp

from ilss.flow import StructureFlow
from ilss.kernels.flow import add_structure_flow
from ilss.mesh import TriMesh
from ilss.floes import FloeSet
from ilss.simulation import Simulation
from ilss.structures import Body
from ilss.verification import make_scenario

A = 3.0  # sphere radius [m]


def _sphere() -> TriMesh:
    ico = trimesh.creation.icosphere(subdivisions=3, radius=A)
    return TriMesh(np.asarray(ico.vertices, float), np.asarray(ico.faces, np.int64), "sphere")


def _moving_sphere_flow(p: np.ndarray) -> np.ndarray:
    """A sphere moving at unit speed along x: u = a^3/(2 r^3) (3 (x.r) r/r^2 - x) (Lamb, Hydrodynamics, §92)."""
    r = np.linalg.norm(p, axis=1)
    rh = p / r[:, None]
    return (A**3 / (2 * r**3))[:, None] * (3 * rh[:, :1] * rh - np.array([1.0, 0.0, 0.0]))


@pytest.fixture(scope="module")
def sphere_flow() -> StructureFlow:
    # a sphere centred in the waterline: with its image in the rigid lid, the double body is the whole sphere
    return StructureFlow.of_mesh(_sphere())


@pytest.mark.parametrize("radii, exact_tol, table_tol", [(1.05, 0.025, 0.09), (1.2, 0.015, 0.02), (1.5, 0.008, 0.01)])
def test_double_body_flow_of_a_sphere_matches_the_dipole(sphere_flow, radii, exact_tol, table_tol):
    """|u - u_exact| / U over 300 random points at r = radii a below the water: within 2.5 % of the speed at 1.05 a
    from the sources (656 panels), and within 9 % from the table (a 0.3 m grid; the cells at 1.05 a reach into the
    body)."""
    d = np.random.default_rng(3).normal(size=(300, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    d[:, 2] = -np.abs(d[:, 2])
    p = radii * A * d
    exact = _moving_sphere_flow(p)
    assert np.linalg.norm(sphere_flow.velocity(p, (1.0, 0.0)) - exact, axis=1).max() < exact_tol
    wu, wa = np.zeros_like(p), np.zeros_like(p)
    add_structure_flow(p, sphere_flow.field, sphere_flow.lo, sphere_flow.step, np.zeros(3), 1.0, 0.0,
                       np.array([1.0, 0.0, 0.0]), np.zeros(3), wu, wa)
    assert np.linalg.norm(wu - exact, axis=1).max() < table_tol


def test_the_table_of_a_turned_and_moved_body_matches_its_sources():
    """An ellipsoid (semi-axes 4, 2, 1.5 m) with its origin at (5, -3, 0) and heading 30 deg, moving at 1.2 m/s along
    its heading through a 0.3 m/s current across it: at 200 points 0.5-3 m off its surface the tabulated water
    velocity equals the current plus the sources' exact field turned into the world, to 0.02 m/s (measured 0.004;
    the table read with the heading's sine negated misses by 0.8 m/s)."""
    ico = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    body = TriMesh(np.asarray(ico.vertices, float) * [4.0, 2.0, 1.5], np.asarray(ico.faces, np.int64), "ellipsoid")
    fl = StructureFlow.of_mesh(body)
    rng = np.random.default_rng(5)
    d = rng.normal(size=(200, 3))
    d[:, 2] = -np.abs(d[:, 2])
    d /= np.linalg.norm(d * [0.25, 0.5, 1 / 1.5], axis=1)[:, None]  # onto the surface
    local = d * (1 + rng.uniform(0.5, 3.0, (200, 1)) / np.linalg.norm(d, axis=1)[:, None])
    a = np.radians(30.0)
    rot = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    origin, current = np.array([5.0, -3.0, 0.0]), np.array([0.0, 0.3, 0.0])
    vel = 1.2 * rot[:, 0]
    world = local @ rot.T + origin
    wu, wa = np.tile(current, (200, 1)), np.zeros((200, 3))
    add_structure_flow(world, fl.field, fl.lo, fl.step, origin, np.cos(a), np.sin(a), vel, current, wu, wa)
    speed = rot.T @ (vel - current)
    exact = current + fl.velocity(local, speed[:2]) @ rot.T
    assert np.abs(wu - exact).max() < 0.02


def test_a_floe_follows_the_current_into_the_stagnation_point_of_a_fixed_sphere():
    """A current U past a fixed sphere: on the axis upstream u = U (1 - a^3/|x|^3). A small floe released at -2.2 a
    with the water's velocity keeps to it (drag, Froude-Krylov and added mass: m = rho_w V_sub, so the inertia
    force gives it the water's acceleration). Its position after 8 s is within 2 % of the distance the water
    travelled (to -1.22 a); a floe that kept its speed would have gone 23 % further."""
    U, x0, T = 0.5, -2.2 * A, 8.0
    sc = make_scenario({"water": {"current_m_s": [U, 0.0, 0.0]}, "hydro": {"structure_flow": True},
                        "contact": {"youngs_modulus_Pa": 1e5}, "time": {"dt_s": 2e-3}})  # soft: it never touches
    R, r = 0.3, 0.1
    z = r - 920.0 / 1025.0 * 2 * r  # about its floating level
    u0 = U * (1 - (A / abs(x0)) ** 3)
    floe = FloeSet.from_arrays([R], [r], 920.0, [[x0, 0.0, z]], None, [[u0, 0.0, 0.0]], None)
    sim = Simulation(sc, floes=floe, bodies=[Body("sphere", _sphere(), np.zeros(3))])
    sim.step(int(round(T / sim.dt)))
    ode = solve_ivp(lambda t, x: U * (1 - A**3 / np.abs(x) ** 3), (0, T), [x0], rtol=1e-9, atol=1e-12)
    x_expected = ode.y[0, -1]
    travelled = x_expected - x0
    assert abs(sim.x[0, 0] - x_expected) < 0.02 * travelled
    assert abs(sim.x[0, 1]) < 1e-6
