"""Single hydrodynamic terms against their formulas (docs/physics.md §6): the drag moment's spin-down, the heave
drag, and Airy waves in finite depth (dispersion and orbital kinematics)."""

import math

import pytest

from ilss.floes import FloeSet, airy_wave, floating_draft
from ilss.kernels import hydro
from ilss.simulation import Simulation
from ilss.verification import make_scenario

RHO_W = 1025.0


def _afloat(R: float, r: float, spin: float = 0.0, **terms) -> Simulation:
    """One floe at its floating draft spinning at ``spin`` about z [rad/s], with only the given hydro terms on."""
    off = {"form_drag": 0.0, "skin_drag": 0.0, "heave_drag": 0.0, "drag_moment": 0.0, "added_mass": 0.0}
    sc = make_scenario({"hydro": {**off, **terms}, "time": {"dt_s": 1e-3}})
    return Simulation(sc, FloeSet.from_arrays([R], [r], 920.0, [[0, 0, r - floating_draft(R, r, 920.0, RHO_W)]],
                                              w=[[0, 0, spin]]))


def _wet_area(sim: Simulation) -> float:
    """A_wet = A_plan min(1, 2 V_sub/V), A_plan = V/(2r) [m²]."""
    return sim.vol[0] / (2 * sim.r[0]) * min(1.0, 2 * sim.vsub[0] / sim.vol[0])


def test_the_drag_moment_spins_a_floe_down_as_the_quadratic_law():
    """I_a dw/dt = -1/2 C_dm rho_w A_wet (R+r)^3 w^2 gives w(t) = w0 / (1 + kappa w0 t); at 5 s within 1 %."""
    R, r, w0 = 2.75, 0.25, 1.0
    sim = _afloat(R, r, spin=w0, drag_moment=1.0)
    kappa = 0.5 * 1.0 * RHO_W * _wet_area(sim) * (R + r) ** 3 / sim.ia[0]
    sim.step(int(round(5.0 / sim.dt)))
    assert sim.w[0, 2] == pytest.approx(w0 / (1 + kappa * w0 * sim.time), rel=0.01)


def test_the_heave_drag_is_half_rho_cz_a_wet_w_squared():
    """A floe afloat sinking at 0.3 m/s feels F_z = 1/2 rho_w C_z A_wet w^2 more than at rest (to 1e-9)."""
    sim = _afloat(2.75, 0.25, heave_drag=1.0)
    at_rest = sim.force[0, 2]
    sim.v[0, 2] = -0.3
    sim.refresh_forces()
    assert sim.force[0, 2] - at_rest == pytest.approx(0.5 * RHO_W * 1.0 * _wet_area(sim) * 0.3 ** 2, rel=1e-9)


def test_airy_waves_in_finite_depth_follow_the_dispersion_and_the_cosh_profile():
    """Depth d = 3 m, wavelength 20 m (k d = 0.94): omega^2 = g k tanh(k d), and at the phase 0.3 rad
    u = a omega cosh(k(z+d))/sinh(k d) cos, w = a omega sinh(k(z+d))/sinh(k d) sin, du/dt = omega u tan, with
    w = 0 at the bottom (to 1e-12)."""
    g, depth, amp = 9.81, 3.0, 0.1
    sc = make_scenario({"water": {"depth_m": depth, "waves": {"height_m": 2 * amp, "length_m": 20.0}}})
    _, k, omega, *_ = airy_wave(sc)
    assert omega == pytest.approx(math.sqrt(g * k * math.tanh(k * depth)), rel=1e-12)
    phase = 0.3
    for z in (0.0, -1.5, -3.0):
        _, u, _, w, du, _, _ = hydro.wave_state(phase / k, 0.0, z, 0.0, amp, k, omega, 1.0, 0.0, depth)
        ch, sh = (f(k * (z + depth)) / math.sinh(k * depth) for f in (math.cosh, math.sinh))
        assert u == pytest.approx(amp * omega * ch * math.cos(phase), rel=1e-12)
        assert du == pytest.approx(amp * omega ** 2 * ch * math.sin(phase), rel=1e-12)
        assert w == pytest.approx(amp * omega * sh * math.sin(phase), rel=1e-12, abs=1e-15)
