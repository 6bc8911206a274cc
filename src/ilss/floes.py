"""Dilated-disk floes: geometry, mass properties and the initial ice field.

A floe is a flat centre disk of radius R swept by a sphere of radius r
(outer diameter D = 2(R + r), thickness h = 2r). R = 0 is a sphere.
Orientation is a unit quaternion (w, x, y, z); the disk normal is the body z axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


from .scenario import Ice, Scenario, ScenarioError


def volume(R, r):
    """V = 2 pi R^2 r + pi^2 R r^2 + 4/3 pi r^3 [m^3] (cylinder + half-torus rim by Pappus + sphere)."""
    R = np.asarray(R, dtype=float)
    r = np.asarray(r, dtype=float)
    return 2 * np.pi * R**2 * r + np.pi**2 * R * r**2 + 4.0 / 3.0 * np.pi * r**3


def carried_volume(R, r, cell_area):
    """Volume of ice a floe stands for [m^3]: V = A_cell 2r where it carries a cell of plan area A_cell > 0
    (level ice, ``ice.level.ice_per_cell``), else its own volume. ``cell_area`` may be empty (no cells)."""
    own = volume(R, r)
    if len(np.atleast_1d(cell_area)) == 0:
        return own
    return np.where(cell_area > 0, cell_area * 2 * np.asarray(r, dtype=float), own)


def inertia(R, r, density):
    """Principal moments (I_axis about the normal, I_diam about a diameter) [kg m^2].

    Cylinder of radius R and height 2r plus the rim (the half-disk of radius r
    revolved at distance R), integrated in closed form (Pappus-type moments):
    A0 = pi r^2/2, A1 = 2r^3/3, A2 = pi r^4/8, A3 = 4 r^5/15, B0 = pi r^4/8, B1 = 2 r^5/15,
    I_axis = rho [Vc R^2/2 + 2 pi (R^3 A0 + 3 R^2 A1 + 3 R A2 + A3)],
    I_diam = rho [Vc (R^2/4 + r^2/3) + pi (R^3 A0 + 3 R^2 A1 + 3 R A2 + A3) + 2 pi (R B0 + B1)],
    Vc = 2 pi R^2 r. R = 0 gives 2/5 m r^2.
    """
    R = np.asarray(R, dtype=float)
    r = np.asarray(r, dtype=float)
    a0, a1, a2, a3 = np.pi * r**2 / 2, 2 * r**3 / 3, np.pi * r**4 / 8, 4 * r**5 / 15
    b0, b1 = np.pi * r**4 / 8, 2 * r**5 / 15
    vc = 2 * np.pi * R**2 * r
    rim = R**3 * a0 + 3 * R**2 * a1 + 3 * R * a2 + a3
    i_axis = density * (0.5 * vc * R**2 + 2 * np.pi * rim)
    i_diam = density * (vc * (R**2 / 4 + r**2 / 3) + np.pi * rim + 2 * np.pi * (R * b0 + b1))
    return i_axis, i_diam


def submerged_volume_level(R, r, draft):
    """Submerged volume of a level floe whose bottom is ``draft`` below the water line [m^3] (scalars or arrays).

    Exact: core cylinder pi R^2 d plus the rim, the half-disk segment area below the
    water revolved about the axis (Pappus): A_seg(d) (R + x_c) 2 pi, plus the sphere cap
    contribution absorbed in the same revolved segment. Used to find the floating draft.
    """
    R = np.asarray(R, dtype=float)
    r = np.asarray(r, dtype=float)
    d = np.minimum(np.maximum(draft, 0.0), 2 * r)
    # water line at height s above the centre plane (s in [-r, r])
    s = d - r
    core = math.pi * R**2 * d
    # half-disk of radius r (x >= 0 outward from the rim circle), part below z = s:
    # area A(s) = int_{-r}^{s} sqrt(r^2 - z^2) dz, first moment in x: int (r^2 - z^2)/2 dz
    area = 0.5 * (s * np.sqrt(np.maximum(r * r - s * s, 0.0)) + r * r * np.arcsin(s / r)) + math.pi * r * r / 4
    moment_x = 0.5 * (r * r * (s + r) - (s**3 + r**3) / 3.0)
    return (core + 2 * math.pi * (R * area + moment_x))[()]


def floating_draft(R, r, density_ice, density_water):
    """Draft d of level floes in calm water: V_sub(d) = (rho_i/rho_w) V, by 80 bisection steps per floe; 2r where
    rho_i >= rho_w [m] (R, r scalars or arrays)."""
    R, r = np.broadcast_arrays(np.asarray(R, dtype=float), np.asarray(r, dtype=float))
    full = volume(R, r)
    target = density_ice / density_water * full
    lo, hi = np.zeros_like(r), 2 * r
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        below = submerged_volume_level(R, r, mid) < target
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return np.where(target >= full, 2 * r, 0.5 * (lo + hi))[()]


@dataclass
class FloeSet:
    """Initial state of N floes (flat arrays, float64, SI)."""

    R: np.ndarray  # (N,) core radius [m]
    r: np.ndarray  # (N,) dilation radius = half thickness [m]
    density: np.ndarray  # (N,) [kg/m^3]
    x: np.ndarray  # (N,3) centre [m]
    q: np.ndarray  # (N,4) orientation quaternion (w, x, y, z)
    v: np.ndarray  # (N,3) velocity [m/s]
    w: np.ndarray  # (N,3) angular velocity [rad/s]
    #: (B, 2) floe pairs i < j joined by a bond (level ice, bonded floes); empty: no bonds
    bonds: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int64))
    #: (B,) bond width relative to the hexagonal-lattice bond of the same length [-]
    bond_width: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: (N,) floes held fixed (no translation, no rotation); empty: none
    fixed: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.bool_))
    #: (N,) plan area of ice each element carries (level ice: its cell) [m^2]; empty: the floe's own shape
    cell_area: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @classmethod
    def from_arrays(cls, R, r, density, x, q=None, v=None, w=None) -> FloeSet:
        """Build a FloeSet, filling level orientation and zero velocities where not given."""
        x = np.ascontiguousarray(x, dtype=float).reshape(-1, 3)
        n = len(x)

        def col(a, fill):
            return np.ascontiguousarray(np.broadcast_to(np.asarray(fill if a is None else a, float), (n,)))

        def vec(a, width, fill):
            out = np.zeros((n, width)) if a is None else np.array(a, dtype=float).reshape(n, width)
            if a is None and fill is not None:
                out[:] = fill
            return np.ascontiguousarray(out)

        return cls(col(R, 0.0), col(r, 0.0), col(density, 920.0), x, vec(q, 4, [1, 0, 0, 0]),
                   vec(v, 3, None), vec(w, 3, None))

    @property
    def n(self) -> int:
        return len(self.R)

    def subset(self, keep: np.ndarray) -> FloeSet:
        """The floes where keep (a boolean mask or index array) selects them, with the bonds between them."""
        index = np.arange(self.n)[keep]
        new_id = np.full(self.n, -1, dtype=np.int64)
        new_id[index] = np.arange(len(index))
        ends = new_id[self.bonds]
        both = np.all(ends >= 0, axis=1)
        fixed = self.fixed[index] if len(self.fixed) else self.fixed
        cell_area = self.cell_area[index] if len(self.cell_area) else self.cell_area
        return FloeSet(*(np.ascontiguousarray(getattr(self, f)[index]) for f in ("R", "r", "density", "x", "q", "v",
                                                                                     "w")),
                       bonds=np.ascontiguousarray(ends[both]), bond_width=self.bond_width[both], fixed=fixed,
                       cell_area=cell_area)

    @property
    def fixed_mask(self) -> np.ndarray:
        """(N,) True where the floe is held fixed."""
        return self.fixed if len(self.fixed) else np.zeros(self.n, dtype=np.bool_)

    @property
    def mass(self) -> np.ndarray:
        return self.density * carried_volume(self.R, self.r, self.cell_area)

    @property
    def diameter(self) -> np.ndarray:
        return 2 * (self.R + self.r)


#: spawn key of the floe thicknesses' random stream (SeedSequence(seed, spawn_key=(1,))), apart from the field's
#: (default_rng(seed)), so a thickness distribution leaves the diameters and positions as they are
THICKNESS_STREAM = 1

#: the names in ilss.packing's messages and the scenario keys they stand for
_FIELD_KEYS = (("fill_min_diameter_m", "ice.diameter.fill_min_m"), ("fill_max_diameter_m", "ice.diameter.max_m"),
               ("dmin_m", "ice.diameter.min_m"), ("dmax_m", "ice.diameter.max_m"),
               ("largest diameter", "the largest floe drawn from ice.diameter,"))


def generate_ice_field(scenario: Scenario) -> tuple[FloeSet, float]:
    """The scenario's ice: floes placed without overlap at its concentration, a level sheet or bonded floes
    (ilss.icesheet); returns (floes, concentration achieved)."""
    from .packing import place_disks, sample_diameters

    ice, dom = scenario.ice, scenario.domain
    if ice.field != "floes":
        from .icesheet import bonded_floes, level_ice

        return (level_ice if ice.field == "level" else bonded_floes)(scenario)
    reg = ice.region
    x0 = dom.x_min if reg.x_min is None else reg.x_min
    x1 = dom.x_max if reg.x_max is None else reg.x_max
    y0 = dom.y_min if reg.y_min is None else reg.y_min
    y1 = dom.y_max if reg.y_max is None else reg.y_max
    rng = np.random.default_rng(scenario.seed)
    d = ice.diameter
    full = (x0, x1, y0, y1) == (dom.x_min, dom.x_max, dom.y_min, dom.y_max)
    fill = d.fill_min_m if d.fill_min_m is not None else max(ice.thickness_range[1], 0.5 * d.min_m)
    try:
        diam = sample_diameters(rng, d.distribution, d.mean_m, d.spread_m, d.min_m, d.max_m,
                                ice.concentration * (x1 - x0) * (y1 - y0))
        packed = place_disks(rng, diam, x0, x1, y0, y1, periodic_x=dom.periodic_x and full,
                             periodic_y=dom.periodic_y and full, fill_min_diameter_m=fill, fill_max_diameter_m=d.max_m)
    except ValueError as err:  # the sampling's and packing's own names, said in the scenario's keys
        text = str(err)
        for own, key in _FIELD_KEYS:
            text = text.replace(own, key)
        raise ScenarioError(f"ice field (ice.diameter, ice.concentration, ice.region): {text}") from err
    order = spatial_order(packed.centres, packed.diameters, x0, y0)
    centres, diameters = packed.centres[order], packed.diameters[order]
    n = len(diameters)
    r = floe_thickness(scenario, n) / 2
    R = np.maximum(diameters / 2 - r, 0.0)
    x = np.column_stack([centres, start_height(scenario, R, r)])
    v = np.tile(np.asarray(ice.drift_m_s, dtype=float), (n, 1))
    q = w = None
    if scenario.water.enabled and ice.z_m is None and scenario.water.waves.height_m > 0:
        q, w = _ride_waves(scenario, x, v)
    floes = FloeSet.from_arrays(R, r, ice.density_kg_m3, x, q=q, v=v, w=w)
    return floes, packed.concentration


def floe_thickness(scenario: Scenario, n: int) -> np.ndarray:
    """The thickness h [m] of each of n floes: ice.thickness_m, or where it varies n draws of
    ice.thickness_distribution within ice.thickness_range, from the random stream THICKNESS_STREAM of the seed."""
    from .packing import truncated_sampler

    ice = scenario.ice
    if not ice.thickness_varies:
        return np.full(n, ice.thickness_m)
    rng = np.random.default_rng(np.random.SeedSequence(scenario.seed, spawn_key=(THICKNESS_STREAM,)))
    draw, _, _ = truncated_sampler(rng, ice.thickness_distribution, ice.thickness_m, ice.thickness_spread_m,
                                   *ice.thickness_range, "floe thickness")
    return draw(n)


def thickness_statistics(ice: Ice) -> tuple[float, float]:
    """Mean and standard deviation [m] of the floes' thickness that floe_thickness draws (ilss.packing.
    truncated_moments): ice.thickness_m and 0 where it does not vary."""
    from .packing import truncated_moments

    return truncated_moments(ice.thickness_distribution, ice.thickness_m, ice.thickness_spread_m,
                             *ice.thickness_range)


def start_height(scenario: Scenario, R: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Initial centre heights z [m]: ice.z_m; else with water r - d, d each floe's calm-water draft
    (floating_draft); without water r (resting on z = 0)."""
    ice = scenario.ice
    if ice.z_m is not None:
        return np.full(len(R), ice.z_m)
    if scenario.water.enabled:
        return r - floating_draft(R, r, ice.density_kg_m3, scenario.water.density_kg_m3)
    return r.copy()


def spatial_order(centres, diameters, x0, y0):
    """The order of floes by cell (rows of cells two median diameters wide): neighbours sit close in memory."""
    if not len(diameters):
        return np.zeros(0, dtype=np.int64)
    size = 2.0 * float(np.median(diameters))
    cx = np.floor((centres[:, 0] - x0) / size).astype(np.int64)
    cy = np.floor((centres[:, 1] - y0) / size).astype(np.int64)
    return np.lexsort((centres[:, 0], cx, cy))


def airy_wave(scenario: Scenario) -> tuple[float, float, float, float, float, float]:
    """(amplitude a [m], wave number k [1/m], frequency w [1/s], cos, sin of the direction, depth [m]).

    Linear dispersion w^2 = g k tanh(k d) (Dean & Dalrymple 1991, ch. 3).
    """
    wv, wat = scenario.water.waves, scenario.water
    k = 2 * math.pi / wv.length_m
    omega = math.sqrt(scenario.gravity_m_s2 * k * math.tanh(k * wat.depth_m))
    b = math.radians(wv.direction_deg)
    return 0.5 * wv.height_m, k, omega, math.cos(b), math.sin(b), wat.depth_m


def _ride_waves(scenario: Scenario, x: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start floes on the wave: centre raised by eta(x, y, 0), velocity plus the orbital velocity. Returns the
    orientations q (n, 4) that lay each floe on the surface, its normal along (-S k_hat, 1) (S = -a k sin(th) the
    slope along the wave's direction k_hat = (cos b, sin b), th = k.x at t = 0), a turn by atan(S) about
    (sin b, -cos b, 0), and the angular velocities w = dS/dt/(1 + S^2) (sin b, -cos b, 0) with which that slope
    turns, dS/dt = a k w cos(th) [rad/s]."""
    from .kernels.hydro import wave_state

    amp, k, omega, c, s, depth = airy_wave(scenario)
    for i in range(len(x)):  # once at set-up, not in the time step
        eta, u, vv, w, *_ = wave_state(x[i, 0], x[i, 1], x[i, 2], 0.0, amp, k, omega, c, s, depth)
        x[i, 2] += eta
        v[i] += (u, vv, w)
    theta = k * (x[:, 0] * c + x[:, 1] * s)  # at t = 0
    slope = -amp * k * np.sin(theta)  # d eta along the wave's direction
    half_angle = 0.5 * np.arctan(slope)  # the normal (-slope k_hat, 1) turned from e_z about (s, -c, 0)
    q = np.column_stack([np.cos(half_angle), np.sin(half_angle)[:, None] * np.array([s, -c, 0.0])])
    w = (amp * k * omega * np.cos(theta) / (1 + slope ** 2))[:, None] * np.array([s, -c, 0.0])
    return q, w
