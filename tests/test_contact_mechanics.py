"""Contact details no collision statistic sees: the tangential spring turning with the normal, the lever of the
contact forces, the slip of a spinning floe, the walls' damping, and the added mass in the damping (analytic)."""

import math

import numpy as np
import pytest

from ilss.floes import FloeSet, floating_draft
from ilss.kernels import contact
from ilss.simulation import Simulation, contact_duration
from ilss.verification import make_scenario

WALL_X0 = [{"point": [0.0, 0.0, 0.0], "normal": [1.0, 0.0, 0.0]}]


def test_the_tangential_spring_turns_rigidly_with_the_normal():
    """xi = (1 mm, 0, 0) on a normal turned 0.3 rad about y, no slip: xi' = xi (cos phi, 0, -sin phi), so its
    length is kept and it lies in the new tangent plane (to 1e-12); the force is -K_t xi'."""
    xi, phi, kt = 1e-3, 0.3, 1e8
    n = (math.sin(phi), 0.0, math.cos(phi))
    hx, hy, hz, fx, fy, fz = contact._spring(xi, 0.0, 0.0, *n, 0.0, 0.0, 0.0, 1e-3, kt, 1e12)
    assert [hx, hy, hz] == pytest.approx([xi * math.cos(phi), 0.0, -xi * math.sin(phi)], rel=1e-12, abs=1e-18)
    assert hx * n[0] + hz * n[2] == pytest.approx(0.0, abs=1e-15)
    assert [fx, fy, fz] == pytest.approx([-kt * hx, -kt * hy, -kt * hz], rel=1e-12)


def _spheres_in_contact(delta: float, r: float = 0.25):
    sc = make_scenario({"gravity_m_s2": 0.0, "contact": {"friction_ice_ice": 1.0}}, wet=False)
    return sc, Simulation(sc, FloeSet.from_arrays([0.0, 0.0], [r, r], 920.0, [[0, 0, 0], [2 * r - delta, 0, 0]]))


def test_the_pair_friction_acts_at_the_middle_of_the_overlap():
    """Spheres r = 0.25 m overlapping by delta = 5 cm with a spring xi = 1 um along y: each feels the torque
    K_t xi (r - delta/2) about z (K_t = 0.6 k), to 1e-9."""
    r, delta, xi = 0.25, 0.05, 1e-6
    sc, sim = _spheres_in_contact(delta, r)
    sim.hist[0] = [0.0, xi, 0.0]
    sim.refresh_forces()
    expected = sc.contact.tangential_ratio * sim.kf[0] * xi * (r - delta / 2)
    assert np.abs(sim.torque[:, 2]) == pytest.approx([expected, expected], rel=1e-9)


def test_the_wall_friction_acts_at_the_middle_of_the_overlap():
    """A sphere 5 cm into a wall with a spring xi = 1 um along y: torque K_t xi (r - delta/2), K_t = 0.6 x the
    structure stiffness factor x k, to 1e-9."""
    r, delta, xi = 0.25, 0.05, 1e-6
    sc = make_scenario({"gravity_m_s2": 0.0, "contact": {"friction_ice_structure": 1.0},
                        "domain": {"walls": WALL_X0}}, wet=False)
    sim = Simulation(sc, FloeSet.from_arrays([0.0], [r], 920.0, [[r - delta, 0, 0]]))
    sim.wall_hist[0, 0] = [0.0, xi, 0.0]
    sim.refresh_forces()
    c = sc.contact
    expected = c.tangential_ratio * c.structure_stiffness_factor * sim.kf[0] * xi * (r - delta / 2)
    assert abs(sim.torque[0, 2]) == pytest.approx(expected, rel=1e-9)


def _until_apart(sim, in_contact) -> int:
    """Steps the run until a contact has begun and ended; the steps spent in contact."""
    touched, steps = False, 0
    for _ in range(int(1.0 / sim.dt)):
        sim.step()
        if in_contact():
            touched, steps = True, steps + 1
        elif touched:
            return steps
    raise AssertionError("the contact did not end within 1 s")


def test_a_spinning_floe_drags_the_floe_that_hits_it_along_its_spin():
    """Floe i spins at 5 rad/s about z; floe j hits its rim head-on along -x at 1 m/s (mu = 0.3, e = 0.5). The rim
    slides throughout, so j leaves with v_y = +mu J_n/m (J_n = m (v_jx + v0) its normal impulse), within 1 %."""
    R, r, mu, v0 = 1.75, 0.25, 0.3, 1.0
    sc = make_scenario({"contact": {"restitution": 0.5, "friction_ice_ice": mu}, "time": {"steps_per_contact": 100}},
                       wet=False)
    floes = FloeSet.from_arrays([R, R], [r, r], 920.0, [[0, 0, 0], [2 * (R + r) + 0.01, 0, 0]],
                                v=[[0, 0, 0], [-v0, 0, 0]], w=[[0, 0, 5.0], [0, 0, 0]])
    sim = Simulation(sc, floes)
    _until_apart(sim, lambda: sim.contacts)
    jn = sim.m[1] * (sim.v[1, 0] + v0)
    assert sim.v[1, 1] / (mu * jn / sim.m[1]) == pytest.approx(1.0, rel=0.01)


def test_a_floe_rebounds_off_a_wall_with_the_restitution_in_the_contact_duration():
    """A flat floe head-on into a wall at 1 m/s, e = 0.5, no friction: it leaves at e v0 (2 %), after the
    spring-dashpot's contact time t_c plus the overlap left at t_c closed at e v0 (5 %; as check_collisions)."""
    R, r, e, v0 = 1.75, 0.25, 0.5, 1.0
    sc = make_scenario({"contact": {"restitution": e, "friction_ice_structure": 0.0}, "domain": {"walls": WALL_X0},
                        "time": {"steps_per_contact": 100}}, wet=False)
    sim = Simulation(sc, FloeSet.from_arrays([R], [r], 920.0, [[R + r + 0.01, 0, 0]], v=[[-v0, 0, 0]]))
    steps = _until_apart(sim, lambda: sim.wall_contacts)
    assert sim.v[0, 0] / v0 == pytest.approx(e, rel=0.02)
    m, k = sim.m[0], sc.contact.structure_stiffness_factor * sim.kf[0]
    zeta = contact.damping_ratio(e)
    tc = contact_duration(k, m, zeta)
    w0 = math.sqrt(k / m)
    wd = w0 * math.sqrt(1 - zeta ** 2)
    left = v0 / wd * math.exp(-zeta * w0 * tc) * math.sin(wd * tc)
    assert steps * sim.dt == pytest.approx(tc + left / (e * v0), rel=0.05)


def test_the_contact_damping_of_floating_floes_counts_their_added_mass():
    """Two floes afloat at their draft, added mass C_m = 0.2 and no drag, head-on at 1 m/s with e = 0.5: they
    separate at e v0 (2 %): the damping's mass includes the added mass."""
    R, r, e = 1.75, 0.25, 0.5
    sc = make_scenario({"hydro": {"form_drag": 0.0, "skin_drag": 0.0, "heave_drag": 0.0, "drag_moment": 0.0,
                                  "added_mass": 0.2}, "contact": {"restitution": e},
                        "time": {"steps_per_contact": 100}})
    z = r - floating_draft(R, r, 920.0, 1025.0)
    floes = FloeSet.from_arrays([R, R], [r, r], 920.0, [[0, 0, z], [2 * (R + r) + 0.01, 0, z]],
                                v=[[0, 0, 0], [-1.0, 0, 0]])
    sim = Simulation(sc, floes)
    _until_apart(sim, lambda: sim.contacts)
    assert sim.v[1, 0] - sim.v[0, 0] == pytest.approx(e, rel=0.02)
