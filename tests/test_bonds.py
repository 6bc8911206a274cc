"""Bonded disks (level ice): energy of a bonded pair, beams against Euler-Bernoulli theory and the
configured flexural strength, a floating sheet at rest, the calibration formulas, and bookkeeping."""

import math
import re
import warnings

import numpy as np
import pytest

from ilss.bonds import bond_law
from ilss.floes import FloeSet, floating_draft
from ilss.material import IceProperties
from ilss.scenario import scenario_from_dict
from ilss.sheet_water import SheetWater
from ilss.simulation import Simulation

E, NU, H, D = 5e8, 0.3, 0.5, 1.0
SIGMA_F = 0.5e6


def _row(d):
    """Row spacing of the hexagonal lattice of elements d wide [m]."""
    return math.sqrt(3) / 2 * d


def _dry(extra_ice=None, **top):
    """A scenario without gravity or water, in a non-periodic box."""
    ice = {"field": "level", "thickness_m": H, "level": {"element_diameter_m": D},
           "material": {"flexural_strength_Pa": SIGMA_F, "poisson_ratio": NU, "youngs_modulus_Pa": E}}
    ice.update(extra_ice or {})
    data = {"gravity_m_s2": 0.0, "water": {"enabled": False},
            "domain": {"x_min": -5, "x_max": 40, "y_min": -5, "y_max": 20, "periodic_x": False,
                       "periodic_y": False},
            "ice": ice, "time": {"duration_s": 100.0}}
    data.update(top)
    return scenario_from_dict(data)


def _strip(length, rows, d=D):
    """A strip of `rows` lattice rows along x, from x = 0 to length, of elements d wide."""
    width = (rows - 1) * _row(d) + d
    return Simulation(_dry({"region": {"x_min": 0, "x_max": length, "y_min": 0, "y_max": width},
                            "level": {"element_diameter_m": d}}))


def _load_steps(sim, floes, force, seconds, damping, batch=20):
    """Step with a downward load force(t) [N] shared by `floes` and a mass-proportional damping -c m v
    (dynamic relaxation). Returns the load when the first bond broke, or None."""
    for _ in range(int(seconds / (batch * sim.dt))):
        f = -damping * sim.m[:, None] * sim.v
        load = force(sim.time)
        f[floes, 2] -= load / len(floes)
        sim.applied_force = f
        sim.step(batch)
        if sim.bonds.broken_total:
            return load
    return None


def _to_failure(s):
    """The load to failure as a fraction of the expected one, s seconds after it starts: up to 0.7 over the first
    second (no step, so no dynamic overshoot), then 0.1 more per second [-]."""
    return 0.7 * min(1.0, s) + 0.1 * max(0.0, s - 1.0)


def _row_ends(sim, pick):
    """Per lattice row (same y), the index chosen by pick(indices, x) -> index."""
    y = np.round(sim.x[:, 1], 6)
    return np.array([pick(np.flatnonzero(y == v), sim.x[y == v, 0]) for v in np.unique(y)])


# -- calibration --------------------------------------------------------------------------------------------
def test_bond_law_reduces_to_the_axial_lattice_at_one_third():
    """At nu = 1/3 the lattice needs no shear or twist springs: k_n = (sqrt 3/2) E h, K_y = E h^3 sqrt(3)/24."""
    ice = IceProperties(SIGMA_F, 2e6, E, 1 / 3, 920.0, H, None)
    law = bond_law(ice)
    assert law.k_y == pytest.approx(0.0, abs=1e-9 * law.k_n)
    assert law.K_x == pytest.approx(0.0, abs=1e-9 * law.K_y)
    assert law.k_n == pytest.approx(math.sqrt(3) / 2 * E * H, rel=1e-12)
    assert law.K_y == pytest.approx(E * H ** 3 * math.sqrt(3) / 24, rel=1e-12)
    assert law.tensile_strength_Pa == pytest.approx(SIGMA_F, rel=1e-12)


def test_bond_law_gives_the_in_plane_modulus_and_poisson_ratio():
    """Triangular lattice of axial k_n and shear k_y springs: nu = (k_n - k_y)/(3 k_n + k_y) and
    E h = 2 sqrt(3) k_n (k_n + k_y)/(3 k_n + k_y) (Cauchy-Born)."""
    law = bond_law(IceProperties(SIGMA_F, 2e6, E, NU, 920.0, H, None), friction_angle_deg=30.0)
    kn, ks = law.k_n, law.k_y
    assert (kn - ks) / (3 * kn + ks) == pytest.approx(NU, rel=1e-12)
    assert 2 * math.sqrt(3) * kn * (kn + ks) / (3 * kn + ks) == pytest.approx(E * H, rel=1e-12)
    # Mohr-Coulomb: sigma_c = 2 c cos(phi)/(1 - sin(phi))
    phi = math.radians(30.0)
    assert 2 * law.cohesion_Pa * math.cos(phi) / (1 - math.sin(phi)) == pytest.approx(2e6, rel=1e-12)


# -- a bonded pair ------------------------------------------------------------------------------------------
def test_undamped_bonded_pair_keeps_its_energy_and_momentum():
    """Damping 0: kinetic + bond energy stays within 1e-3 and does not drift (first vs last tenth: 2e-5);
    linear and angular momentum are conserved to round-off."""
    sc = _dry({"bonds": {"damping_ratio": 0.0}})
    r = H / 2
    x = np.array([[0, 0, 0], [D, 0, 0.0]])
    v = np.array([[0, 0, 0], [0.001, 0.002, 0.003]])
    w = np.array([[0.001, 0.002, 0.0005], [0, 0, -0.001]])
    floes = FloeSet.from_arrays([D / 2 - r] * 2, r, 920.0, x, v=v, w=w)
    floes.bonds, floes.bond_width = np.array([[0, 1]]), np.ones(1)
    sim = Simulation(sc, floes=floes)

    def energy():
        et, er = sim.kinetic_energy()
        return et + er + sim.bonds.energy(sim)

    def angular_momentum():
        return np.sum(np.cross(sim.x, sim.m[:, None] * sim.v) + sim.L, axis=0)

    e0, p0, l0 = energy(), sim.momentum(), angular_momentum()
    series = []
    for _ in range(1000):
        sim.step(10)
        series.append(energy())
    series = np.array(series) / e0 - 1
    assert np.abs(series).max() < 1e-3
    assert abs(series[-100:].mean() - series[:100].mean()) < 2e-5
    assert np.allclose(sim.momentum(), p0, atol=1e-12)
    assert np.allclose(angular_momentum(), l0, atol=1e-12)
    assert sim.bonds.intact_count == 1


# -- beams --------------------------------------------------------------------------------------------------
def _cantilever(d):
    """A 5-row strip of elements d wide clamped at x < 1.6 m; the tip elements (last of each row) carry the load."""
    rows, length = 5, 13.0
    sim = _strip(length, rows, d)
    x = sim.x[:, 0]
    sim.hold(np.flatnonzero(x < 1.6))
    tip = _row_ends(sim, lambda idx, xs: idx[np.argmax(xs)])
    # the clamp line: half-way between each row's last held and first free element
    last = _row_ends(sim, lambda idx, xs: idx[np.argmax(np.where(xs < 1.6, xs, -np.inf))])
    first = _row_ends(sim, lambda idx, xs: idx[np.argmin(np.where(xs >= 1.6, xs, np.inf))])
    clamp = 0.5 * (x[last].mean() + x[first].mean())
    arm = x[tip].mean() - clamp
    width = rows * _row(d)
    inertia = width * H ** 3 / 12
    mu = sim.m.sum() / length  # mass per length [kg/m]
    omega = 3.516 * math.sqrt(E * inertia / (mu * arm ** 4))  # first bending mode
    return sim, tip, arm, width, inertia, omega, clamp


@pytest.fixture(scope="module")
def cantilever():
    return _cantilever(D)


def _assert_euler_bernoulli(cantilever):
    """Tip load F: delta = F L^3/(3 E I), I = b h^3/12 with b = rows x row spacing; within 10 %."""
    sim, tip, arm, width, inertia, omega, _ = cantilever
    z0 = sim.x[tip, 2].mean()
    F = 200.0
    assert _load_steps(sim, tip, lambda t: F * min(1.0, t / 0.5), 3.0, 2 * omega) is None
    deflection = z0 - sim.x[tip, 2].mean()
    assert deflection == pytest.approx(F * arm ** 3 / (3 * E * inertia), rel=0.10)


def test_cantilever_deflects_as_euler_bernoulli(cantilever):
    _assert_euler_bernoulli(cantilever)


def test_cantilever_of_spheres_deflects_as_euler_bernoulli():
    """Elements of h are spheres: their bonds bend only because a bonded sphere's orientation is integrated."""
    _assert_euler_bernoulli(_cantilever(H))


def test_cantilever_breaks_at_the_root_at_the_flexural_strength(cantilever):
    """Loaded slowly to failure, it breaks next to the clamp at sigma_f = 6 F L/(b h^2) within 15 %."""
    sim, tip, arm, width, inertia, omega, clamp = cantilever
    expected = SIGMA_F * width * H ** 2 / (6 * arm)
    t0 = sim.time
    load = _load_steps(sim, tip, lambda t: expected * _to_failure(t - t0), 8.0, omega)
    assert load is not None, "the beam did not break at 1.4 times the expected load"
    assert 6 * load * arm / (width * H ** 2) == pytest.approx(SIGMA_F, rel=0.15)
    b = np.flatnonzero(sim.bonds.intact == 0)
    mid = 0.5 * (sim.x[sim.bonds.bi[b], 0] + sim.x[sim.bonds.bj[b], 0])
    assert np.all(np.abs(mid - clamp) < 1.0)


def _static(sim, floes, load, seconds, damping, batch=20):
    """Loads `load` (len(floes), 3) [N] on `floes`, ramped up over 0.5 s, under a mass-proportional damping -c m v
    (dynamic relaxation); the floes' displacement when it has settled (none of its bonds may break) [m]."""
    x0 = sim.x[floes].copy()
    for _ in range(int(seconds / (batch * sim.dt))):
        f = -damping * sim.m[:, None] * sim.v
        f[floes] += load * min(1.0, sim.time / 0.5)
        sim.applied_force = f
        sim.step(batch)
    assert sim.bonds.broken_total == 0
    return sim.x[floes] - x0


def test_cantilever_stretches_bends_in_its_plane_and_twists_as_a_plate_strip():
    """A strip clamped like the cantilever, 3 rows wide, under a tip load along it and across it in its plane, and
    7 rows wide under a twisting couple: the extension F L/(E b h), the in-plane deflection F L^3/(3 E I_z) +
    F L/(kappa G b h) (Timoshenko, I_z = h b^3/12, kappa = 5/6, G = E/(2 (1 + nu))) and the twist T L/(G J)
    (J = b h^3/3 (1 - 0.63 h/b), a thin strip); within 10 %, 15 % and 10 % (measured 1.05, 1.09 and 1.00: the clamp
    gives a little at its root, as for the out-of-plane cantilever's 1.07; 3 rows twist 1.34 times too far, their
    free edges carrying little of the plate's edge shear). These load the bonds' normal, in-plane shear and bending
    springs, which the out-of-plane cantilever hardly does."""
    def strip(rows=3):
        sim = _strip(13.0, rows)
        sim.hold(np.flatnonzero(sim.x[:, 0] < 1.6))
        tip = _row_ends(sim, lambda idx, xs: idx[np.argmax(xs)])
        first = _row_ends(sim, lambda idx, xs: idx[np.argmin(np.where(xs >= 1.6, xs, np.inf))])
        last = _row_ends(sim, lambda idx, xs: idx[np.argmax(np.where(xs < 1.6, xs, -np.inf))])
        arm = sim.x[tip, 0].mean() - 0.5 * (sim.x[last, 0].mean() + sim.x[first, 0].mean())
        return sim, tip, arm

    sim, tip, arm = strip()
    b = 3 * _row(D)
    mu = sim.m.sum() / 13.0
    omega = 3.516 * math.sqrt(E * b * H ** 3 / 12 / (mu * arm ** 4))  # the slowest mode, out of plane
    F = 2e4
    stretch = _static(sim, tip, np.tile([F / len(tip), 0.0, 0.0], (len(tip), 1)), 3.0, 2 * omega)
    assert stretch[:, 0].mean() == pytest.approx(F * arm / (E * b * H), rel=0.10)
    sim, tip, arm = strip()
    G = E / (2 * (1 + NU))
    side = _static(sim, tip, np.tile([0.0, F / len(tip), 0.0], (len(tip), 1)), 3.0, 2 * omega)
    expected = F * arm ** 3 / (3 * E * H * b ** 3 / 12) + F * arm / (5 / 6 * G * b * H)
    assert side[:, 1].mean() == pytest.approx(expected, rel=0.15)
    sim, tip, arm = strip(7)
    b = 7 * _row(D)
    y = sim.x[tip, 1] - sim.x[tip, 1].mean()
    T = 200.0  # a couple of vertical forces, f_i = T y_i / sum y^2 [N m]
    twist = _static(sim, tip, np.column_stack([0 * y, 0 * y, T * y / np.sum(y ** 2)]), 4.0, 2 * omega)
    angle = np.polyfit(y, twist[:, 2], 1)[0]
    J = b * H ** 3 / 3 * (1 - 0.63 * H / b)
    assert angle == pytest.approx(T * arm / (G * J), rel=0.10)


def test_three_point_bending_breaks_at_the_flexural_strength():
    """Simply supported span S, central load F: sigma_f = 3 F S/(2 b h^2) within 15 %; the centre
    deflection before failure is F S^3/(48 E I) within 15 %."""
    rows, length = 5, 15.0
    sim = _strip(length, rows)
    x = sim.x[:, 0]
    left = _row_ends(sim, lambda idx, xs: idx[np.argmin(xs)])
    right = _row_ends(sim, lambda idx, xs: idx[np.argmax(xs)])
    # supports: the end elements of the rows that reach the strip's ends (pinned: rotation free)
    supports = np.concatenate([left[x[left] < 0.6 * D], right[x[right] > length - 0.6 * D]])
    sim.hold(supports, translation=True, rotation=False)
    span = x[right[x[right] > length - 0.6 * D]].mean() - x[left[x[left] < 0.6 * D]].mean()
    centre = np.flatnonzero(np.abs(x - length / 2) < 0.3 * D)
    width = rows * _row(D)
    inertia = width * H ** 3 / 12
    mu = sim.m.sum() / length
    omega = math.pi ** 2 * math.sqrt(E * inertia / (mu * span ** 4))
    z0 = sim.x[centre, 2].mean()
    F = 500.0
    assert _load_steps(sim, centre, lambda t: F * min(1.0, t / 0.5), 3.0, 2 * omega) is None
    assert z0 - sim.x[centre, 2].mean() == pytest.approx(F * span ** 3 / (48 * E * inertia), rel=0.15)
    expected = 2 * SIGMA_F * width * H ** 2 / (3 * span)
    t0 = sim.time
    load = _load_steps(sim, centre, lambda t: expected * _to_failure(t - t0), 8.0, omega)
    assert load is not None
    assert 3 * load * span / (2 * width * H ** 2) == pytest.approx(SIGMA_F, rel=0.15)


# -- a floating sheet ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("cells", [True, False])
def test_sheet_at_rest_floats_at_its_draft_and_keeps_its_bonds(cells):
    """A 12 m x 10 m sheet in calm water, 10 s: every element at the analytic draft (within 1 % of h), that of
    solid ice, rho_i/rho_w h, when the elements carry their cells, else that of a lone disk; no bond broken."""
    sc = scenario_from_dict({
        "domain": {"x_min": 0, "x_max": 30, "y_min": 0, "y_max": 30, "periodic_x": False, "periodic_y": False},
        "ice": {"field": "level", "thickness_m": H, "level": {"element_diameter_m": D, "ice_per_cell": cells},
                "region": {"x_min": 5, "x_max": 17, "y_min": 5, "y_max": 15}},
        "time": {"duration_s": 10.0}})
    sim = Simulation(sc)
    sim.run()
    r = H / 2
    draft = 920.0 / 1025.0 * H if cells else floating_draft(D / 2 - r, r, 920.0, 1025.0)
    bottom = sim.x[:, 2] - r
    assert np.all(np.abs(bottom + draft) < 0.01 * H)
    assert sim.bonds.broken_total == 0
    assert sim.bonds.intact_count == sim.bonds.n


# -- generator and bookkeeping ------------------------------------------------------------------------------
def test_hexagonal_sheet_has_six_bonds_inside_and_cracks_and_channels_cut_it():
    sc = _dry({"region": {"x_min": 0, "x_max": 20, "y_min": 0, "y_max": 10},
               "level": {"element_diameter_m": D, "cracks": [{"start_m": [10, -1], "end_m": [10, 11]}],
                         "channels": [{"x_min": 14, "x_max": 16, "y_min": -1, "y_max": 11}]}})
    sim = Simulation(sc)
    count = np.bincount(np.concatenate([sim.bonds.bi, sim.bonds.bj]), minlength=sim.n)
    x, y = sim.x[:, 0], sim.x[:, 1]
    inner = (x > 1.5) & (x < 8.5) & (y > 1.5) & (y < 8.5)
    assert np.all(count[inner] == 6)
    assert not np.any((x > 14) & (x < 16))
    n, labels = sim.bonds.clusters(sim.n)
    assert n == 3  # left of the crack, between crack and channel, right of the channel
    assert len(set(labels[x < 9.9])) == 1 and not set(labels[x < 9.9]) & set(labels[x > 10.1])
    # the rows are centred across the region (10 m holds 11 rows 0.866 m apart, 0.34 m left over); columns start at
    # the ice edge x_min
    rows = np.unique(np.round(y, 9))
    assert len(rows) == 11 and rows[0] - 0.5 * D == pytest.approx(10 - 0.5 * D - rows[-1], abs=1e-9)
    assert rows[0] - 0.5 * D == pytest.approx(0.5 * (10 - D - 10 * math.sqrt(3) / 2 * D), abs=1e-9)
    assert x.min() == pytest.approx(0.5 * D, abs=1e-9)


@pytest.mark.parametrize("x_max", [10.0, 10.4, 10.85])
def test_a_held_side_holds_an_element_of_every_row(x_max):
    """The rows' stagger (d/2) left every other row without a held element at x_max = 10.4 and 10.85 m."""
    from ilss.icesheet import held_edges, hexagonal_centres
    from ilss.scenario import LevelIce

    centres = hexagonal_centres(0.0, x_max, 0.0, 6.0, D)
    for side in ("x_min", "x_max"):
        held = held_edges(centres, np.full(len(centres), D), LevelIce(element_diameter_m=D, fixed_edges=[side]),
                          (0.0, x_max, 0.0, 6.0))
        rows = np.unique(np.round(centres[:, 1], 9))
        assert all(held[np.isclose(centres[:, 1], y)].sum() >= 1 for y in rows), side
        x = centres[held, 0]
        assert np.all(x < 1.75 * D) if side == "x_min" else np.all(x > x_max - 1.75 * D)  # only at that side


def test_a_crack_or_channel_that_misses_the_sheet_is_warned_of():
    from ilss.scenario import ScenarioWarning

    region = {"x_min": 0, "x_max": 10, "y_min": 0, "y_max": 6}
    with pytest.warns(ScenarioWarning, match=r"ice.level.cracks\[1\] from \(50, -8\) to \(50, 8\) m cuts no bond"):
        Simulation(_dry({"region": region, "level": {"element_diameter_m": D, "cracks": [
            {"start_m": [5, -1], "end_m": [5, 7]}, {"start_m": [50, -8], "end_m": [50, 8]}]}}))
    with pytest.warns(ScenarioWarning, match=r"ice.concentration: not used by a level sheet"):
        Simulation(_dry({"region": region, "concentration": 0.5}))
    with warnings.catch_warnings():  # a scenario written out with every key (a sweep's case, a results file's)
        warnings.simplefilter("error", ScenarioWarning)
        Simulation(scenario_from_dict(_dry({"region": region}).model_dump(exclude_none=True)))
    with pytest.warns(ScenarioWarning, match=r"ice.level.channels\[0\] .* holds no element"):
        Simulation(_dry({"region": region, "level": {"element_diameter_m": D, "channels": [
            {"x_min": 20, "x_max": 30, "y_min": 0, "y_max": 6}]}}))


def test_irregular_sheet_does_not_overlap_and_is_well_connected():
    sim = Simulation(_dry({"region": {"x_min": 0, "x_max": 20, "y_min": 0, "y_max": 12},
                           "level": {"element_diameter_m": D, "lattice": "irregular"}}))
    assert sim.max_overlap_fraction == 0.0
    assert 2 * sim.bonds.n / sim.n > 4.5
    assert sim.bonds.clusters(sim.n)[0] < 0.02 * sim.n


@pytest.mark.parametrize("lattice", ["hexagonal", "irregular"])
def test_elements_carry_their_cells_so_the_sheet_weighs_as_solid_ice(lattice):
    """Each element carries its share of the plane, (pi d^2/4)/c with c the disks' area coverage: on the lattice
    (sqrt 3/2) d^2, and on the packing the cells add up to the region; mass rho_i h A_cell, moments of inertia in
    proportion. Without ice_per_cell, the dilated disk's own volume (0.73 h per cell at d = 2h)."""
    region = {"x_min": 0, "x_max": 20, "y_min": 0, "y_max": 12}
    cells = Simulation(_dry({"region": region, "level": {"element_diameter_m": D, "lattice": lattice}}))
    own = Simulation(_dry({"region": region, "level": {"element_diameter_m": D, "lattice": lattice,
                                                       "ice_per_cell": False}}))
    if lattice == "hexagonal":
        assert cells.m == pytest.approx(np.full(cells.n, 920.0 * H * _row(D) * D), rel=1e-12)
        assert own.m.sum() / cells.m.sum() == pytest.approx(0.734, abs=0.001)
    else:
        assert cells.m.sum() == pytest.approx(920.0 * H * 20 * 12, rel=1e-12)
    assert cells.ia / own.ia == pytest.approx(cells.m / own.m, rel=1e-12)
    assert cells.id / own.id == pytest.approx(cells.m / own.m, rel=1e-12)


def test_bonded_floes_are_separate_irregular_clusters():
    sc = _dry({"field": "bonded_floes", "concentration": 0.6, "region": {"x_min": 0, "x_max": 30, "y_min": 0,
                                                                           "y_max": 20},
               "diameter": {"distribution": "fixed", "mean_m": 8.0, "min_m": 8.0, "max_m": 8.0}})
    sim = Simulation(sc)
    n, labels = sim.bonds.clusters(sim.n)
    sizes = np.bincount(labels)
    area = sim.m.sum() / (920.0 * H) / 600  # the ice the elements carry (their cells) over the region
    assert area == pytest.approx(0.6, abs=0.04)
    assert sim.concentration == pytest.approx(area, rel=1e-12)
    assert n >= 6 and np.median(sizes) > 10  # floes of many elements each
    # the floes do not touch: elements of different floes are apart
    from scipy.spatial import cKDTree

    outer = sim.R + sim.r
    pairs = np.array(sorted(cKDTree(sim.x[:, :2]).query_pairs(4 * outer.max())))
    other = labels[pairs[:, 0]] != labels[pairs[:, 1]]
    gap = np.linalg.norm(sim.x[pairs[other, 0]] - sim.x[pairs[other, 1]], axis=1) - 2 * outer.max()
    assert other.sum() > 0 and gap.min() > 0.0


# -- a sheet broken by a structure: results and checkpoint -------------------------------------------------
LEVEL_PILE = {
    "name": "pile-in-level-ice",
    "domain": {"x_min": -6, "x_max": 18, "y_min": 0, "y_max": 12, "periodic_x": False, "periodic_y": False},
    "ice": {"field": "level", "thickness_m": 0.3, "level": {"element_diameter_m": 0.6, "fixed_edges": ["x_max"]},
            "region": {"x_min": 0, "x_max": 16, "y_min": 1, "y_max": 11},
            "material": {"flexural_strength_Pa": 0.3e6}},
    "structures": [{"name": "pile", "shape": {"kind": "pile", "diameter_m": 2.0}, "position_m": [-1.5, 6.0, 0.0],
                    "motion": {"kind": "constant", "speed_m_s": 2.0}}],
    "time": {"duration_s": 1.5},
    "output": {"frame_interval_s": 0.5, "series_interval_s": 0.05},
}


def test_pile_breaks_the_sheet_and_the_results_record_broken_bonds_and_floes(tmp_path, capsys):
    import xarray as xr

    from ilss.analysis.breaking import ice_breaking
    from ilss.cli import main
    from ilss.report import build_report
    from ilss.simulation import ResultsReporter

    sim = Simulation(scenario_from_dict(LEVEL_PILE))
    sim.reporters.append(ResultsReporter(sim, tmp_path / "r.nc"))
    sim.run()
    sim.close()
    assert sim.bonds.broken_total > 10
    with xr.open_dataset(tmp_path / "r.nc", engine="h5netcdf") as ds:
        broken = ds["broken_bonds"].values
        assert broken[0] == 0 and broken[-1] == sim.bonds.broken_total and np.all(np.diff(broken) >= 0)
        last = ds["cluster"].values[-1]
        assert len(np.unique(last)) == ds["clusters"].values[-1] > 1
        assert np.array_equal(ds["bond_intact"].values[-1], sim.bonds.intact)
        # how each broke: a time within the run where broken, NaN where intact, and stresses that met the criterion
        when, stress = ds["bond_failure_time"].values, ds["bond_failure_stress"].values
        broke = sim.bonds.intact == 0
        assert np.isnan(when[~broke]).all() and np.isnan(stress[~broke]).all()
        assert np.all((when[broke] > 0) & (when[broke] <= ds["frame_time"].values[-1]))
        sig_t, coh, tphi = sim.bonds.strength[:3]
        normal, plate, in_plane, tau = stress[broke].T
        met = (normal + np.abs(plate) + in_plane >= sig_t) | (tau >= coh + tphi * np.maximum(0.0, -normal))
        assert met.all()
        assert np.abs(ds["contact_force"].values[-1]).max() > 0
        # the pile's load is carried by the ice: a positive push against the motion
        assert ds["structure_force"].values[-10:, 0, 0].mean() < 0
        # the breaking bookkeeping over the whole run: every broken bond, and pieces freed from the sheet
        freed = ice_breaking(ds, 0, start_s=0.0)
        assert freed.bonds_broken == broken[-1]
        # each element leaves the sheet once: the freed ones and the last sheet are all the elements
        sheet_end = np.bincount(last).max()
        assert freed.pieces >= 1 and freed.elements.sum() + sheet_end == ds.sizes["floe"]
        travel = LEVEL_PILE["structures"][0]["motion"]["speed_m_s"] * 1.5
        assert freed.advance_m == pytest.approx(travel)
    page = build_report(tmp_path / "r.nc", tmp_path / "r.html", start_s=0.0).read_text()
    assert f"{freed.pieces} pieces freed from the sheet in 0-1.5 s" in page  # the section, not its error note
    assert main(["report", str(tmp_path / "r.nc"), "--start", "0"]) == 0
    assert f"ice breaking: {freed.pieces} pieces freed from the sheet in 0-1.5 s" in capsys.readouterr().out


def test_a_results_file_from_before_the_failure_record_resumes_with_it(tmp_path, monkeypatch):
    """A results file written without bond_failure_time and bond_failure_stress (an older build) gets them when a
    run resumes into it: NaN until the next frame, which writes them from the bonds."""
    import xarray as xr

    from ilss import results

    sim = Simulation(scenario_from_dict(LEVEL_PILE), threads=1)
    with monkeypatch.context() as m:
        m.setattr(results, "_BOND_FAILURE", {})
        results.ResultsFile(tmp_path / "r.nc", sim).close("running")
    with xr.open_dataset(tmp_path / "r.nc") as ds:
        assert "bond_failure_time" not in ds
    while sim.bonds.broken_total == 0 and sim.time < 1.0:
        sim.step(500)
    assert sim.bonds.broken_total > 0
    resumed = results.ResultsFile(tmp_path / "r.nc", sim, resume=(0, 0))
    resumed.write_frame(sim)
    resumed.close()
    with xr.open_dataset(tmp_path / "r.nc") as ds:
        broken = ~sim.bonds.intact.astype(bool)
        assert np.array_equal(np.isnan(ds.bond_failure_time.values), ~broken)
        assert ds.bond_failure_stress.shape == (sim.bonds.n, 4)


@pytest.mark.parametrize("older", [False, True])
def test_checkpoint_of_a_breaking_sheet_resumes_bit_for_bit(tmp_path, older):
    """A checkpoint resumes bit for bit, the coupled water's inverse and its pending updates included; one from a
    build before the pending updates (all of them in the inverse, no water.left) resumes with none pending; one
    from a build before the cells and the coupled water (no cell_area, no sheet_heave_model: its elements carry
    their own volume and their own heave added mass) resumes as such and says so in its scenario."""
    import json

    from ilss.checkpoint import load_checkpoint, save_checkpoint

    data = {**LEVEL_PILE, "ice": {**LEVEL_PILE["ice"], "level": {**LEVEL_PILE["ice"]["level"],
                                                                  "ice_per_cell": not older}},
            "hydro": {"sheet_heave_model": "local" if older else "coupled"}}
    sim = Simulation(scenario_from_dict(data), threads=1)
    while sim.bonds.broken_total == 0 and sim.time < 1.0:
        sim.step(500)
    assert sim.bonds.broken_total > 0
    while not older and sim.sheet_water.left.shape[1] == 0 and sim.time < 2.0:
        sim.step(10)
    assert older or sim.sheet_water.left.shape[1] > 0
    updates = 0 if older else sim.sheet_water.updates
    save_checkpoint(sim, tmp_path / "c.npz", {"samples": 0, "frames": 0, "csv": []})
    if not older:  # as from before the pending updates: merged, without water.left and water.right
        merged, _ = load_checkpoint(tmp_path / "c.npz", threads=1)
        merged.sheet_water._merge()
        save_checkpoint(merged, tmp_path / "m.npz", {"samples": 0, "frames": 0, "csv": []})
        with np.load(tmp_path / "m.npz") as npz:
            np.savez(tmp_path / "m.npz", **{k: npz[k] for k in npz.files if k not in ("water.left", "water.right")})
        unmerged, _ = load_checkpoint(tmp_path / "m.npz", threads=1)
        assert unmerged.sheet_water.left.shape == (len(unmerged.sheet_water.idx), 0)
        merged.step(500)
        unmerged.step(500)
        assert np.array_equal(unmerged.x, merged.x) and np.array_equal(unmerged.v, merged.v)
    if older:
        with np.load(tmp_path / "c.npz") as npz:
            kept = {k: npz[k] for k in npz.files if k != "sim.cell_area"}
        meta = json.loads(kept["meta"].tobytes().decode())
        meta["scenario"] = meta["scenario"].replace('sheet_heave_model = "local"\n', "")
        kept["meta"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
        np.savez(tmp_path / "c.npz", **kept)
    sim.step(3000)
    formed = []
    with pytest.MonkeyPatch.context() as m:  # the inverse comes from the checkpoint: resuming forms none
        m.setattr(SheetWater, "_build", lambda self, s: formed.append(1))
        again, _ = load_checkpoint(tmp_path / "c.npz", threads=1)
    assert not formed
    assert again.scenario.ice.level.ice_per_cell is not older
    assert again.scenario.hydro.sheet_heave_model == ("local" if older else "coupled")
    again.step(3000)
    assert np.array_equal(again.x, sim.x) and np.array_equal(again.v, sim.v)
    assert np.array_equal(again.bonds.intact, sim.bonds.intact)
    assert again.bonds.broken_total == sim.bonds.broken_total
    assert older or again.sheet_water.updates > updates  # the coupled water's inverse updated after the resume


def test_point_load_on_a_floating_sheet_breaks_it_at_the_plate_stress_next_to_the_load():
    """A floating sheet (a plate on the Winkler foundation k = rho_w g) pushed down at one element breaks next to
    it when the largest principal bending stress of Hertz's solution (Wyman 1950), w = -(P l^2/(2 pi D)) kei(r/l)
    with l = (D/(rho_w g))^(1/4), reaches sigma_f between the element's bonds (r = d/2) and its neighbours' bonds
    (r = (sqrt 3/2) d): the load lies between those two values, within 10 %. (Judged bond by bond as a strain, the
    sheet held 1.33 times the upper one.)"""
    from scipy.special import kei

    h, d, span = 0.5, 1.0, 24.0
    sc = scenario_from_dict({
        "domain": {"x_min": -5, "x_max": span + 5, "y_min": -5, "y_max": span + 5, "z_min": -5, "z_max": 5,
                   "periodic_x": False, "periodic_y": False},
        "ice": {"field": "level", "thickness_m": h,
                "region": {"x_min": 0, "x_max": span, "y_min": 0, "y_max": span},
                "level": {"element_diameter_m": d, "fixed_edges": ["x_min", "x_max", "y_min", "y_max"]},
                "material": {"flexural_strength_Pa": SIGMA_F, "poisson_ratio": NU, "youngs_modulus_Pa": E}},
        "hydro": {"rings": 2, "rim_rings": 1, "sectors": 10}, "time": {"duration_s": 100.0}})
    sim = Simulation(sc)
    centre = np.argmin(np.hypot(sim.x[:, 0] - span / 2, sim.x[:, 1] - span / 2))
    sim.step(int(1.0 / sim.dt))  # settle at the floating draft
    D_plate = E * h ** 3 / (12 * (1 - NU ** 2))
    l = (D_plate / (1025.0 * sc.gravity_m_s2)) ** 0.25

    def breaking_load(r, e=1e-4):
        """P at which the principal moment D max(|w'' + nu w'/r|, |w'/r + nu w''|) at r gives sigma_f [N]."""
        def w(s):  # deflection per unit load [m/N]
            return -l ** 2 / (2 * np.pi * D_plate) * kei(s / l)
        w1, w2 = (w(r + e) - w(r - e)) / (2 * e), (w(r + e) - 2 * w(r) + w(r - e)) / e ** 2
        return SIGMA_F * h ** 2 / (6 * D_plate * max(abs(w2 + NU * w1 / r), abs(w1 / r + NU * w2)))

    low, high = breaking_load(d / 2), breaking_load(math.sqrt(3) / 2 * d)
    t0 = sim.time
    load = _load_steps(sim, [centre], lambda t: 0.25 * high * (t - t0), 6.0, 1.0)  # from 0: no shock
    assert load is not None, "the sheet did not break at 1.5 times the upper expected load"
    assert 0.9 * low < load < 1.1 * high
    bi, bj = sim.bonds.bi, sim.bonds.bj
    near = np.concatenate([[centre], bj[bi == centre], bi[bj == centre]])
    first = np.flatnonzero(sim.bonds.intact == 0)
    assert np.all(np.isin(bi[first], near) & np.isin(bj[first], near))


def test_line_load_along_a_free_edge_cracks_the_sheet_radially_at_the_plate_solutions_load():
    """A floating sheet lifted along 4 m of its straight free edge first breaks in the edge row at the middle of the
    load, at the load at which the elastic plate's largest principal stress, 6 M_y/h^2 at the edge (a radial
    crack), reaches sigma_f (ilss.empirical.floating_plate_edge_load, checked against Hetenyi and Westergaard in
    test_plates.py), within 15 %."""
    from ilss.empirical import floating_plate_edge_load

    h, d = 0.5, 1.0
    sc = scenario_from_dict({
        "domain": {"x_min": -22, "x_max": 22, "y_min": -5, "y_max": 25, "z_min": -5, "z_max": 5,
                   "periodic_x": False, "periodic_y": False},
        "ice": {"field": "level", "thickness_m": h, "region": {"x_min": -17, "x_max": 17, "y_min": 0, "y_max": 20},
                "level": {"element_diameter_m": d, "fixed_edges": ["x_min", "x_max", "y_max"]},
                "material": {"flexural_strength_Pa": SIGMA_F, "poisson_ratio": NU, "youngs_modulus_Pa": E}},
        "hydro": {"rings": 2, "rim_rings": 1, "sectors": 10}, "time": {"duration_s": 100.0}})
    sim = Simulation(sc)
    edge_y = sim.x[:, 1].min()
    row = np.flatnonzero(np.isclose(sim.x[:, 1], edge_y))
    middle = sim.x[row, 0][np.argmin(np.abs(sim.x[row, 0]))]
    loaded = row[np.abs(sim.x[row, 0] - middle) <= 2.0 + 1e-6]
    plate = floating_plate_edge_load(width_m=len(loaded) * d, thickness_m=h, flexural_strength_Pa=SIGMA_F,
                                     youngs_modulus_Pa=E, poisson_ratio=NU)
    assert plate.first_crack_direction == "radial" and plate.first_crack_x_m == 0.0
    sim.step(int(1.0 / sim.dt))  # settle at the floating draft
    t0, expected = sim.time, plate.first_crack_N
    load = _load_steps(sim, loaded, lambda t: -0.3 * expected * (t - t0), 5.0, 1.0)  # upward, from 0
    assert load is not None, "the sheet did not break at 1.5 times the expected load"
    assert -load == pytest.approx(expected, rel=0.15)
    first = np.flatnonzero(sim.bonds.intact == 0)
    ends = sim.x[np.concatenate([sim.bonds.bi[first], sim.bonds.bj[first]])]
    assert np.all(np.abs(ends[:, 1] - edge_y) < d) and np.all(np.abs(ends[:, 0] - middle) < 1.5 * d)


def _heaving_sheet(heave: bool, cracks=(), surface="ice", model="local"):
    """A 6 m x 6 m sheet in calm water without drag or added-mass coefficient, released 5 cm below its level."""
    sc = scenario_from_dict({
        "domain": {"x_min": 0, "x_max": 20, "y_min": 0, "y_max": 20, "periodic_x": False, "periodic_y": False},
        "ice": {"field": "level", "thickness_m": H, "level": {"element_diameter_m": D, "cracks": list(cracks)},
                "region": {"x_min": 7, "x_max": 13, "y_min": 7, "y_max": 13},
                "material": {"youngs_modulus_Pa": E, "poisson_ratio": NU}},
        "hydro": {"form_drag": 0.0, "skin_drag": 0.0, "heave_drag": 0.0, "drag_moment": 0.0, "added_mass": 0.0,
                  "sheet_heave_added_mass": heave, "sheet_heave_surface": surface, "sheet_heave_model": model},
        "time": {"duration_s": 30.0}})
    sim = Simulation(sc)
    sim.x[:, 2] -= 0.05
    sim.refresh_forces()
    return sim


def _heave_period(sim, seconds):
    """Mean period of the sheet's mean height between its upward zero crossings about the mean [s]."""
    z = []
    for _ in range(int(seconds / sim.dt)):
        sim.step()
        z.append(sim.x[:, 2].mean())
    z = np.array(z) - np.mean(z)
    up = np.flatnonzero((z[:-1] < 0) & (z[1:] >= 0))
    return float(np.diff(up).mean() * sim.dt)


def test_heave_of_a_sheet_carries_the_water_under_it():
    """A rigid heave of a bonded sheet moves the water under it: each element carries m_az = rho_w A L_a, with
    L_a = 8/(3 pi) a for a floe of radius a = sqrt(A_floe/pi) smaller than l (a rigid disk in a rigid lid,
    8/3 rho_w a^3). The buoyancy is the same, so the period grows by sqrt(1 + rho_w L_a/(rho_i h)) (2.5893 for
    these 33 elements with their cells' area, L_a = 2.56 m; measured 2.5893) to within 2 %; and L_a follows each
    floe's area when a crack splits the sheet, with half the length (4/(3 pi) a) in open water."""
    assert scenario_from_dict({}).hydro.sheet_heave_surface == "ice"  # the rigid lid is the default
    without, heaving = _heaving_sheet(False), _heaving_sheet(True)
    bare = _heave_period(without, 8.0)
    # without the water's inertia, solid ice's: T = 2 pi sqrt(rho_i h/(rho_w g)) (the elements carry their cells)
    assert bare == pytest.approx(2 * math.pi * math.sqrt(920 * H / (1025 * 9.81)), rel=0.01)
    plan = heaving.vol / (2 * heaving.r)
    radius = math.sqrt(plan.sum() / math.pi)
    assert radius < 0.65 * (E * H**3 / (12 * (1 - NU**2) * 1025 * 9.81)) ** 0.25  # a floe smaller than l
    length = 8 / (3 * math.pi) * radius
    assert heaving.heave_length == pytest.approx(np.full(len(plan), length), rel=1e-12)
    ratio = _heave_period(heaving, 14.0) / bare
    assert ratio == pytest.approx(math.sqrt(1 + 1025 * length / (920 * H)), rel=0.02)
    split = _heaving_sheet(True, [{"start_m": [9.0, 0.0], "end_m": [9.0, 20.0]}], surface="open_water")
    _, labels = split.bonds.clusters(len(split.R))
    area = np.bincount(labels, weights=split.vol / (2 * split.r))
    assert len(area) == 2
    expect = 4 / (3 * math.pi) * np.sqrt(area[labels] / math.pi)
    assert split.heave_length == pytest.approx(expect, rel=1e-12)
    assert len(np.unique(np.round(split.heave_length, 9))) == 2


def test_salinity_and_temperature_give_the_brine_volume_strength_and_modulus():
    """S = 5 ppt at -10 deg C: v_b = 5 (49.185/10 + 0.532) = 27.2525 ppt (Frankenstein & Garner 1967), sigma_f =
    1.76 exp(-5.88 sqrt(0.0272525)) = 0.66673 MPa (Timco & O'Brien 1994), E = 10 (1 - 3.51 x 0.0272525) - 1 =
    8.0434 GPa; an explicit value wins; a temperature outside the relation's -22.9 to -0.5 deg C is refused."""
    from ilss.material import ice_properties
    from ilss.scenario import ScenarioError

    brine = {"material": {"salinity_ppt": 5.0, "temperature_C": -10.0}}
    p = ice_properties(_dry(brine))
    assert p.brine_volume_ppt == pytest.approx(27.2525, rel=1e-12)
    assert p.flexural_strength_Pa == pytest.approx(0.66673e6, rel=1e-4)
    assert p.youngs_modulus_Pa == pytest.approx(8.0434e9, rel=1e-4)
    given = ice_properties(_dry({"material": {**brine["material"], "flexural_strength_Pa": 0.4e6}}))
    assert given.flexural_strength_Pa == 0.4e6 and given.youngs_modulus_Pa == p.youngs_modulus_Pa
    for t in (-0.2, -30.0):
        with pytest.raises(ScenarioError, match=r"ice.material.temperature_C.*(-22.9|-0.5)"):
            _dry({"material": {"salinity_ppt": 5.0, "temperature_C": t}})


@pytest.mark.parametrize("key, value, why", [("flexural_strength_Pa", 0.5, "far below"),
                                              ("compressive_strength_Pa", 2.0, "far below"),
                                              ("youngs_modulus_Pa", 1.0, "far below"),
                                              ("youngs_modulus_Pa", 5e12, "far above")])
def test_a_strength_or_modulus_in_the_wrong_unit_is_warned_of(key, value, why):
    """0.5 Pa for 0.5 MPa, 1 Pa for 1 GPa: outside what ice has, named with its key."""
    import warnings

    from ilss.material import ice_properties
    from ilss.scenario import ScenarioWarning

    with pytest.warns(ScenarioWarning, match=re.escape(f"ice.material.{key} = {value:g} Pa is {why} what ice has")):
        ice_properties(_dry({"material": {"flexural_strength_Pa": SIGMA_F, key: value}}))
    with warnings.catch_warnings():
        warnings.simplefilter("error", ScenarioWarning)
        ice_properties(_dry())  # 0.5 MPa, 2 MPa, the module's E

