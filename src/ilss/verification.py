"""Physics checks against analytic solutions: ``ilss verify`` prints them, the tests assert them.

Each check builds a tiny simulation, runs it, and compares one number with its
analytic value: floating draft, heave period, righting, restitution, contact
duration, energy and momentum balance, friction-capped oblique impact, drag decay,
friction threshold on a slope.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .floes import FloeSet, floating_draft, submerged_volume_level, volume
from .kernels import contact
from .scenario import Scenario, scenario_from_dict
from .simulation import Simulation, contact_duration


@dataclass(frozen=True)
class Check:
    """One verified quantity: computed vs expected within a relative (or absolute) tolerance."""

    case: str
    quantity: str
    expected: float
    computed: float
    tolerance: float
    relative: bool = True
    unit: str = ""

    @property
    def error(self) -> float:
        diff = abs(self.computed - self.expected)
        return diff / abs(self.expected) if self.relative and self.expected != 0 else diff

    @property
    def passed(self) -> bool:
        return bool(self.error <= self.tolerance)


def _merge(base: dict, extra: dict) -> dict:
    out = dict(base)
    for k, v in extra.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def make_scenario(overrides: dict | None = None, wet: bool = True) -> Scenario:
    """A small non-periodic scenario for single-floe checks, updated by nested ``overrides``."""
    base = {
        "domain": {"x_min": -100.0, "x_max": 100.0, "y_min": -100.0, "y_max": 100.0, "z_min": -20.0,
                   "z_max": 20.0, "periodic_x": False, "periodic_y": False},
        "water": {"enabled": wet},
        "time": {"duration_s": 1.0},
    }
    if not wet:
        base["gravity_m_s2"] = 0.0
    return scenario_from_dict(_merge(base, overrides or {}))


def _one_floe(R, r, x, q=None, v=None, w=None, density=920.0) -> FloeSet:
    return FloeSet.from_arrays([R], [r], density, [x], None if q is None else [q],
                               None if v is None else [v], None if w is None else [w])


def _calm(**hydro) -> dict:
    return {"hydro": {"form_drag": 0.0, "skin_drag": 0.0, "heave_drag": 0.0, "drag_moment": 0.0,
                      "added_mass": 0.0, **hydro}, "time": {"dt_s": 1e-3}}


# -- floating ------------------------------------------------------------------
def check_draft() -> list[Check]:
    """Released level at the surface, heave-damped: mean draft over 30-40 s.

    Compared with the exact draft of the rounded floe, V_sub(d) = (rho_i/rho_w) V, and for a
    wide floe with the flat-plate value (rho_i/rho_w) h.
    """
    out = []
    for R, r, expect_kind in [(4.75, 0.25, "exact"), (1.0, 0.25, "exact"), (20.0, 0.25, "thin")]:
        sc = make_scenario(_merge(_calm(heave_drag=3.0, drag_moment=1.0), {"time": {"dt_s": 2e-3}}))
        if R < 2:
            sc.time.dt_s = 4e-4
        sim = Simulation(sc, _one_floe(R, r, [0.0, 0.0, r]))
        sim.step(int(30.0 / sim.dt))
        zs = []
        for _ in range(int(10.0 / sim.dt)):  # mean over the last 10 s (several heave periods)
            sim.step()
            zs.append(sim.x[0, 2])
        draft = r - float(np.mean(zs))
        if expect_kind == "exact":
            exp = floating_draft(R, r, 920.0, 1025.0)
            label = f"D = {2 * (R + r):g} m, h = {2 * r:g} m: draft vs exact V_sub(d) = (rho_i/rho_w) V"
        else:
            exp = 920.0 / 1025.0 * 2 * r
            label = f"D = {2 * (R + r):g} m, h = {2 * r:g} m: draft vs (rho_i/rho_w) h"
        out.append(Check("floating draft", label, exp, draft, 0.005, unit="m"))
    return out


def _mean_period(ts: np.ndarray, ys: np.ndarray) -> float:
    """Mean time between the upward zero crossings of ys(ts), each interpolated linearly [s]."""
    up = np.nonzero((ys[:-1] < 0) & (ys[1:] >= 0))[0]
    tc = ts[up] - ys[up] * (ts[up + 1] - ts[up]) / (ys[up + 1] - ys[up])
    return float(np.mean(np.diff(tc)))


def check_heave_period() -> list[Check]:
    """Small heave oscillation, no drag: T = 2 pi sqrt((m + m_a)/(rho_w g A_wp))."""
    R, r, cm = 4.75, 0.25, 0.2
    sc = make_scenario(_calm(added_mass=cm))
    d = floating_draft(R, r, 920.0, 1025.0)
    z_eq = r - d
    sim = Simulation(sc, _one_floe(R, r, [0.0, 0.0, z_eq + 0.01]))
    zs, ts = [], []
    for _ in range(int(12.0 / sim.dt)):
        sim.step()
        zs.append(sim.x[0, 2] - z_eq)
        ts.append(sim.time)
    period = _mean_period(np.array(ts), np.array(zs))
    s = d - r  # water line above the centre plane
    rwl = R + math.sqrt(r * r - s * s)
    m = 920.0 * float(volume(R, r))
    ma = cm * 1025.0 * submerged_volume_level(R, r, d)
    exp = 2 * math.pi * math.sqrt((m + ma) / (1025.0 * 9.81 * math.pi * rwl**2))
    # 1 % (measured 0.26 %): the added mass C_m rho_w V_sub is 18 % of the mass, so half of it would be 4.5 % off
    return [Check("heave period", "T = 2 pi sqrt((m + m_a)/(rho_w g A_wp))", exp, period, 0.01, unit="s")]


def check_righting() -> list[Check]:
    """A floe tilted by 10 degrees returns to level under buoyancy (drag moment damps the roll)."""
    R, r = 2.75, 0.25
    sc = make_scenario(_calm(drag_moment=2.0, heave_drag=1.0))
    z_eq = r - floating_draft(R, r, 920.0, 1025.0)
    a = math.radians(10.0)
    sim = Simulation(sc, _one_floe(R, r, [0.0, 0.0, z_eq], q=[math.cos(a / 2), math.sin(a / 2), 0, 0]))
    sim.step(int(30.0 / sim.dt))
    tilt = math.degrees(math.acos(min(1.0, abs(sim.nrm[0, 2]))))
    return [Check("righting", "tilt after 30 s from 10 deg [deg]", 0.0, tilt, 0.5, relative=False, unit="deg")]


def check_roll_period() -> list[Check]:
    """Small roll, no drag moment: T = 2 pi sqrt(I_d / C), C = rho_w g (I_wp + V_sub z_B) [N m/rad].

    The hydrostatics of the dilated disk's exact section, radius R + sqrt(r^2 - z^2) at height z from its centre
    (which is its centre of mass): V_sub and the centre of buoyancy z_B by quadrature up to the water line
    s = d - r, the waterplane's I_wp = pi R_wl^4/4. A tilt of 0.3 deg keeps the deck's edge out of the water
    (freeboard 2 r - d = 5.5 cm over the 2.9 m radius; at 2 deg the edge is awash and the roll 5 % slower).
    """
    from scipy.integrate import quad

    R, r = 2.75, 0.25
    sc = make_scenario(_calm(heave_drag=1.0))
    d = floating_draft(R, r, 920.0, 1025.0)
    s = d - r

    def area(z):  # the horizontal section at height z [m^2]
        return math.pi * (R + math.sqrt(max(r * r - z * z, 0.0))) ** 2

    v_sub = quad(area, -r, s)[0]
    z_b = quad(lambda z: z * area(z), -r, s)[0] / v_sub
    i_wp = area(s) ** 2 / (4 * math.pi)
    a = math.radians(0.3)
    sim = Simulation(sc, _one_floe(R, r, [0.0, 0.0, r - d], q=[math.cos(a / 2), math.sin(a / 2), 0, 0]))
    exp = 2 * math.pi * math.sqrt(float(sim.id[0]) / (1025.0 * 9.81 * (i_wp + v_sub * z_b)))
    ts, tilt = [], []
    for _ in range(int(3 * exp / sim.dt)):
        sim.step()
        ts.append(sim.time)
        tilt.append(sim.nrm[0, 1])
    # 1.5 % (measured 0.5 %, 0.2 % with 8/6/40 rings): a third of the righting moment would be 73 % off
    return [Check("roll period", "T = 2 pi sqrt(I_d/(rho_w g (I_wp + V_sub z_B)))", exp,
                  _mean_period(np.array(ts), np.array(tilt)), 0.015, unit="s")]


# -- collisions ------------------------------------------------------------------
def _collide(R, r, e, offset, velocity, normal_q=None, **contact_kw) -> Simulation:
    sc = make_scenario({"contact": {"restitution": e, **contact_kw}, "time": {"steps_per_contact": 100}},
                       wet=False)
    q = [1, 0, 0, 0] if normal_q is None else normal_q
    x = np.array([[0.0, 0.0, 0.0], offset])
    v = np.array([[0.0, 0.0, 0.0], velocity])
    floes = FloeSet.from_arrays([R, R], [r, r], 920.0, x, [q, q], v)
    return Simulation(sc, floes)


def _run_collision(sim: Simulation, max_time: float):
    """Step until the contact is over; returns (contact time, steps)."""
    steps_in_contact = 0
    touched = False
    for _ in range(int(max_time / sim.dt)):
        sim.step()
        if sim.contacts:
            steps_in_contact += 1
            touched = True
        elif touched:
            break
    return steps_in_contact * sim.dt


def check_collisions() -> list[Check]:
    """Head-on edge-on and face-on collisions: restitution, contact duration, momentum, energy."""
    out = []
    R, r, v0 = 1.75, 0.25, 1.0
    e = 0.5
    for label, radius, offset, vel in [
        ("edge-on (arc-arc)", R, [2 * (R + r) + 0.01, 0, 0], [-v0, 0, 0]),
        ("face-on (face-face)", R, [0.0, 0.0, 2 * r + 0.01], [0, 0, -v0]),
        ("spheres (R = 0)", 0.0, [2 * r + 0.01, 0.0, 0.0], [-v0, 0, 0]),
    ]:
        sim = _collide(radius, r, e, offset, vel)
        p0 = sim.momentum().copy()
        duration = _run_collision(sim, 1.0)
        rel = sim.v[1] - sim.v[0]
        axis = np.array(vel) / v0
        e_meas = float(-(rel @ axis) / v0)
        m = sim.m[0]
        zeta = contact.damping_ratio(e)
        tc = contact_duration(sim.kf[0], m / 2, zeta)
        # after the force vanishes at t_c the floes part at e v0 from the overlap left at t_c
        w0 = math.sqrt(sim.kf[0] / (m / 2))
        wd = w0 * math.sqrt(1 - zeta**2)
        left = v0 / wd * math.exp(-zeta * w0 * tc) * math.sin(wd * tc)
        overlap_time = tc + left / (e * v0)
        out.append(Check(f"collision {label}", "restitution", e, e_meas, 0.02))
        out.append(Check(f"collision {label}", "duration of overlap (clipped dashpot)", overlap_time, duration,
                         0.05, unit="s"))
        dp = float(np.abs(sim.momentum() - p0).max() / (m * v0))
        out.append(Check(f"collision {label}", "momentum change / (m v0)", 0.0, dp, 1e-12, relative=False))
    for label, offset, vel in [("head-on", [2 * (R + r) + 0.01, 0, 0], [-v0, 0, 0]),
                               ("off-centre, tilted", [2 * (R + r) + 0.01, 0.8, 0.1], [-v0, 0, -0.1])]:
        sim = _collide(R, r, 1.0, offset, vel, friction_ice_ice=0.0)
        e0 = sum(sim.kinetic_energy())
        _run_collision(sim, 1.0)
        out.append(Check(f"collision e = 1 ({label})", "kinetic energy after/before", 1.0,
                         sum(sim.kinetic_energy()) / e0, 0.005))
    return out


def check_oblique_wall() -> list[Check]:
    """Disk sliding flat into a vertical wall at 76 deg incidence: tangential impulse = mu x normal impulse."""
    R, r, mu = 1.75, 0.25, 0.3
    sc = make_scenario({"contact": {"restitution": 0.5, "friction_ice_structure": mu},
                        "domain": {"walls": [{"point": [0.0, 0.0, 0.0], "normal": [1.0, 0.0, 0.0]}]},
                        "time": {"steps_per_contact": 100}}, wet=False)
    vn, vt = 1.0, 4.0
    floes = _one_floe(R, r, [R + r + 0.01, 0.0, 0.0], v=[-vn, vt, 0.0])
    sim = Simulation(sc, floes)
    m = sim.m[0]
    touched = False
    for _ in range(int(1.0 / sim.dt)):
        sim.step()
        if sim.wall_contacts:
            touched = True
        elif touched:
            break
    jn = m * (sim.v[0, 0] + vn)
    jt = m * (vt - sim.v[0, 1])
    spin = sim.w[0, 2] * sim.ia[0] / (R + r)  # angular impulse / lever
    return [
        Check("oblique wall impact", "tangential / normal impulse (sliding: mu)", mu, jt / jn, 0.01),
        Check("oblique wall impact", "spin impulse / tangential impulse", 1.0, spin / jt, 0.02),
    ]


def check_oblique_pair() -> list[Check]:
    """Two flat disks colliding edge-on at 76 deg incidence with friction: tangential impulse = mu x normal."""
    R, r, mu, e = 1.75, 0.25, 0.3, 0.5
    # offset along the slip so that the centre line is along x in the middle of the contact
    m = 920.0 * float(volume(R, r))
    tc = contact_duration(Scenario().contact.youngs_modulus_Pa * 2 * r, m / 2, contact.damping_ratio(e))
    sim = _collide(R, r, e, [2 * (R + r) + 0.01, -4.0 * (0.01 + 0.5 * tc), 0.0], [-1.0, 4.0, 0.0],
                   friction_ice_ice=mu)
    _run_collision(sim, 1.0)
    m = sim.m[1]
    jn = m * (sim.v[1, 0] + 1.0)
    jt = m * (4.0 - sim.v[1, 1])
    p = sim.momentum()
    return [Check("oblique floe-floe impact", "tangential / normal impulse (sliding: mu)", mu, jt / jn, 0.01),
            Check("oblique floe-floe impact", "momentum change / (m v0)", 0.0,
                  float(np.abs(p - [-m, 4 * m, 0]).max() / m), 1e-12, relative=False)]


def check_waves() -> list[Check]:
    """A small floe in a long Airy wave heaves as a linear oscillator forced by the water level.

    (m + m_a) z'' = K (eta - z) + m_a eta'' with K = rho_w g A_wp gives the steady heave amplitude
    Z = a (K - m_a w^2) / (K - (m + m_a) w^2); started on that solution there is no transient.
    """
    R, r, H, lam, cm = 1.0, 0.25, 0.4, 100.0, 0.2
    sc = make_scenario(_merge(_calm(added_mass=cm), {"water": {"depth_m": 50.0,
                                                               "waves": {"height_m": H, "length_m": lam}}}))
    sc.time.dt_s = 4e-4
    d = floating_draft(R, r, 920.0, 1025.0)
    s = d - r
    rwl = R + math.sqrt(r * r - s * s)
    m = 920.0 * float(volume(R, r))
    ma = cm * 1025.0 * 920.0 / 1025.0 * float(volume(R, r))
    stiff = 1025.0 * 9.81 * math.pi * rwl**2
    amp = H / 2
    k = 2 * math.pi / lam
    omega = math.sqrt(9.81 * k * math.tanh(k * 50.0))
    z_amp = amp * (stiff - ma * omega**2) / (stiff - (m + ma) * omega**2)
    u0 = amp * omega * math.cosh(k * 50.0) / math.sinh(k * 50.0)  # orbital speed at the surface
    sim = Simulation(sc, _one_floe(R, r, [0.0, 0.0, r - d + z_amp], v=[u0, 0.0, 0.0]))
    period = 2 * math.pi / omega
    sim.step(int(period / sim.dt))
    zs = []
    for _ in range(int(2 * period / sim.dt)):
        sim.step()
        zs.append(sim.x[0, 2])
    heave = 0.5 * (max(zs) - min(zs))
    # 0.5 % (measured 6e-5): without the water's acceleration in the added mass it is 0.6 % off, riding the
    # surface 3 %
    return [Check("floe in waves", f"heave amplitude, H = {H:g} m, lambda = {lam:g} m", z_amp, heave, 0.005,
                  unit="m")]


# -- drag and friction -------------------------------------------------------------
def check_drag() -> list[Check]:
    """Floe at rest in a current U: v(t) = U - 1/(1/U + k t), k = rho_w (Cd A_f + Cs A_w)/(2 (m + m_a))."""
    R, r, U = 2.75, 0.25, 0.5
    cd, cs, cm = 0.8, 5e-3, 0.2
    sc = make_scenario(_merge(_calm(form_drag=cd, skin_drag=cs, added_mass=cm),
                              {"water": {"current_m_s": [U, 0.0, 0.0]}}))
    d = floating_draft(R, r, 920.0, 1025.0)
    sim = Simulation(sc, _one_floe(R, r, [0.0, 0.0, r - d]))
    vsub = float(sim.vsub[0])
    a_plan = sim.vol[0] / (2 * r)
    a_form = 2 * (R + r) * vsub / a_plan
    k = 0.5 * 1025.0 * (cd * a_form + cs * a_plan * min(1.0, 2 * vsub / sim.vol[0])) / (sim.m[0] + cm * 1025 * vsub)
    out = []
    for t_check in (5.0, 20.0, 60.0):
        sim.step(int(round(t_check / sim.dt)) - sim.step_count)
        exp = U - 1.0 / (1.0 / U + k * sim.time)
        out.append(Check("drag decay", f"u(t = {t_check:g} s)", exp, float(sim.v[0, 0]), 0.02, unit="m/s"))
    return out


def check_friction_slope() -> list[Check]:
    """Floe lying on a plane tilted by theta: slides with a = g (sin theta - mu cos theta) if tan theta > mu."""
    R, r, mu = 0.75, 0.25, 0.3
    out = []
    for deg in (25.0, 12.0):
        th = math.radians(deg)
        normal = [-math.sin(th), 0.0, math.cos(th)]
        sc = make_scenario({"contact": {"friction_ice_structure": mu, "restitution": 0.3},
                            "domain": {"walls": [{"point": [0, 0, 0], "normal": normal}]},
                            "gravity_m_s2": 9.81, "time": {"steps_per_contact": 50}}, wet=False)
        half = math.sin(th / 2), math.cos(th / 2)
        q = [half[1], 0.0, -half[0], 0.0]  # rotate the disk normal onto the plane normal
        pos = np.array(normal) * (r - 9.81 * 920 * float(volume(R, r)) / (2.0 * 5e8 * 2 * r) * math.cos(th))
        sim = Simulation(sc, _one_floe(R, r, pos, q=q))
        downhill = np.array([-math.cos(th), 0.0, -math.sin(th)])
        sim.step(int(0.2 / sim.dt))
        s0, t0 = float(sim.x[0] @ downhill), sim.time
        v0 = float(sim.v[0] @ downhill)
        sim.step(int(1.0 / sim.dt))
        dt = sim.time - t0
        disp = float(sim.x[0] @ downhill) - s0
        exp = 9.81 * (math.sin(th) - mu * math.cos(th))
        if exp > 0:
            acc = 2 * (disp - v0 * dt) / dt**2
            out.append(Check("friction on a slope", f"{deg:g} deg > atan(mu): acceleration", exp, acc, 0.005,
                             unit="m/s2"))
        else:
            out.append(Check("friction on a slope", f"{deg:g} deg < atan(mu): creep in 1 s", 0.0, disp, 1e-4,
                             relative=False, unit="m"))
    return out


CHECKS: dict[str, Callable[[], list[Check]]] = {
    "draft": check_draft,
    "heave": check_heave_period,
    "righting": check_righting,
    "roll": check_roll_period,
    "collisions": check_collisions,
    "oblique": check_oblique_wall,
    "oblique-pair": check_oblique_pair,
    "waves": check_waves,
    "drag": check_drag,
    "friction": check_friction_slope,
}


def run_all() -> list[Check]:
    """Every check, in order."""
    return [c for fn in CHECKS.values() for c in fn()]
