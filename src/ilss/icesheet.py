"""Level ice and bonded floes: disks on a lattice, bonded to their touching neighbours.

- Level ice (``ice.field = "level"``): ice.region filled with disks of outer diameter d on a
  hexagonal lattice (rows sqrt(3)/2 d apart, odd rows shifted by d/2), or an irregular
  arrangement (a random packing of disks 0.8 d to 1.2 d wide covering 80 % of the area).
  Neighbours are bonded: lattice neighbours, or on the irregular arrangement the Delaunay
  neighbours whose gap is below d/5 (about 5 bonds per disk). Channels remove
  elements, cracks remove the bonds that cross them, fixed edges hold the outermost elements.
- Bonded floes (``ice.field = "bonded_floes"``): irregular floes as Voronoi cells of seeds
  about ice.diameter.mean_m apart, shrunk about their seeds to the concentration; elements
  are bonded only within their own floe.
Bond width factors rho = sqrt(3) w_V / L (w_V the Voronoi facet between the two elements) make
irregular bonds match the lattice's (ilss.bonds). Each element carries its cell, its share of the plane
(``ice.level.ice_per_cell``): the sheet weighs and floats as solid ice of thickness h, and the concentration of
bonded floes counts the cells.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from scipy.spatial import Delaunay, Voronoi, cKDTree
from scipy.stats import qmc

from .floes import FloeSet, floating_draft, spatial_order
from .scenario import Scenario, ScenarioError, ScenarioWarning

#: irregular arrangement: Delaunay neighbours are bonded when their gap is below this times d
GAP_FRACTION = 0.2
#: irregular arrangement: area covered by the disks [-]
IRREGULAR_COVERAGE = 0.80


def hexagonal_centres(x0: float, x1: float, y0: float, y1: float, d: float) -> np.ndarray:
    """(N, 2) centres of disks of diameter d on a hexagonal lattice inside [x0, x1] x [y0, y1] [m]: rows sqrt(3)/2 d
    apart along x, centred across y (a region symmetric about a line along x gives a sheet symmetric about it), each
    starting at x0 + d/2 (+ d/2 on odd rows: x0 is the ice edge)."""
    dy = math.sqrt(3.0) / 2.0 * d
    rows = np.arange(y0 + d / 2, y1 - d / 2 + 1e-9 * d, dy)
    if len(rows):
        rows += 0.5 * (y1 - d / 2 - rows[-1])
    out = []
    for k, y in enumerate(rows):
        xs = np.arange(x0 + d / 2 + (d / 2 if k % 2 else 0.0), x1 - d / 2 + 1e-9 * d, d)
        out.append(np.column_stack([xs, np.full(len(xs), y)]))
    return np.concatenate(out) if out else np.zeros((0, 2))


def irregular_centres(rng, x0: float, x1: float, y0: float, y1: float, d: float) -> tuple[np.ndarray, np.ndarray]:
    """A random non-overlapping packing of disks 0.8 d to 1.2 d wide (uniform) inside the region, at area
    coverage 0.80, or the highest of 0.77, 0.74, ... that the region allows (a narrow strip packs less densely
    against its sides): (centres (N, 2), diameters (N,)) [m]."""
    from .packing import place_disks

    area = (x1 - x0) * (y1 - y0)
    sizes = rng.uniform(0.8 * d, 1.2 * d, int(2 * area / d ** 2) + 8)
    for coverage in np.arange(IRREGULAR_COVERAGE, 0.5, -0.03):
        diameters = sizes[np.cumsum(np.pi * sizes ** 2 / 4) <= coverage * area]
        try:
            packed = place_disks(rng, diameters, x0, x1, y0, y1, fill_min_diameter_m=0.8 * d,
                                 fill_max_diameter_m=1.2 * d)
        except ValueError:
            continue
        return packed.centres, packed.diameters
    raise ScenarioError(f"ice.region {x1 - x0:g} m x {y1 - y0:g} m is too small for an irregular sheet of "
                     f"{d:g} m elements: make it at least a few elements wide or use lattice = \"hexagonal\"")


def poisson_points(rng, x0: float, x1: float, y0: float, y1: float, spacing: float) -> np.ndarray:
    """(N, 2) random points at least ``spacing`` apart filling the rectangle (Poisson-disk sampling) [m]."""
    scale = max(x1 - x0, y1 - y0)
    engine = qmc.PoissonDisk(d=2, radius=spacing / scale, seed=rng, l_bounds=[0, 0],
                             u_bounds=[(x1 - x0) / scale, (y1 - y0) / scale])
    return engine.fill_space() * scale + np.array([x0, y0])


def _voronoi_widths(centres: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """Length of the Voronoi facet between each pair of centres (NaN where unbounded) [m]."""
    vor = Voronoi(centres)
    lengths = {}
    for (a, b), ridge in zip(vor.ridge_points, vor.ridge_vertices):
        if -1 in ridge:
            continue
        p, q = vor.vertices[ridge[0]], vor.vertices[ridge[1]]
        lengths[(min(a, b), max(a, b))] = float(np.hypot(*(p - q)))
    return np.array([lengths.get((int(i), int(j)), np.nan) for i, j in pairs])


def neighbour_bonds(centres: np.ndarray, diameters: np.ndarray, lattice: str) -> tuple[np.ndarray, np.ndarray]:
    """(pairs (B, 2) with i < j, width factors rho (B,)) of the elements to bond."""
    n = len(centres)
    if n < 2:
        return np.zeros((0, 2), dtype=np.int64), np.zeros(0)
    if lattice == "hexagonal":
        d = float(np.max(diameters))
        pairs = np.array(sorted(cKDTree(centres).query_pairs(1.01 * d)), dtype=np.int64).reshape(-1, 2)
        return pairs, np.ones(len(pairs))
    if n < 3:
        pairs = np.array([[0, 1]], dtype=np.int64)
    else:
        simplices = Delaunay(centres).simplices
        edges = np.concatenate([simplices[:, [0, 1]], simplices[:, [1, 2]], simplices[:, [0, 2]]])
        pairs = np.unique(np.sort(edges, axis=1), axis=0)
    length = np.linalg.norm(centres[pairs[:, 1]] - centres[pairs[:, 0]], axis=1)
    gap = length - 0.5 * (diameters[pairs[:, 0]] + diameters[pairs[:, 1]])
    keep = gap < GAP_FRACTION * float(np.mean(diameters))
    pairs, length = pairs[keep], length[keep]
    rho = math.sqrt(3.0) * _voronoi_widths(centres, pairs) / length if n >= 3 else np.ones(len(pairs))
    rho = np.where(np.isfinite(rho), rho, 1.0)
    return pairs, np.clip(rho, 0.05, 3.0)


def _segments_cross(p, q, a, b) -> np.ndarray:
    """For segments p_k q_k (K, 2) and one segment a b: True where they cross."""
    def side(u, v, w):
        return (v[..., 0] - u[..., 0]) * (w[..., 1] - u[..., 1]) - (v[..., 1] - u[..., 1]) * (w[..., 0] - u[..., 0])
    a = np.broadcast_to(a, p.shape)
    b = np.broadcast_to(b, p.shape)
    # an end on the crack's line counts as on its left, so a crack through centres still cuts
    return (side(p, q, a) * side(p, q, b) < 0) & ((side(a, b, p) >= 0) != (side(a, b, q) >= 0))


def _region(scenario: Scenario) -> tuple[float, float, float, float]:
    reg, dom = scenario.ice.region, scenario.domain
    return (dom.x_min if reg.x_min is None else reg.x_min, dom.x_max if reg.x_max is None else reg.x_max,
            dom.y_min if reg.y_min is None else reg.y_min, dom.y_max if reg.y_max is None else reg.y_max)


def _elements(scenario: Scenario, rng, x0, x1, y0, y1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(centres (N, 2), diameters (N,), cell areas (N,)) of the arrangement filling the region [m, m, m^2].

    The cell of element i is its share of the plane, A_i = (pi d_i^2/4) / c with c the arrangement's area
    coverage by the disks: sqrt(3)/2 d^2 on the hexagonal lattice (c = pi/(2 sqrt 3))."""
    lev = scenario.ice.level
    d = lev.element_diameter_m
    if lev.lattice == "hexagonal":
        centres = hexagonal_centres(x0, x1, y0, y1, d)
        if len(centres) < 2:
            raise ScenarioError(f"ice.region {x1 - x0:g} m x {y1 - y0:g} m holds {len(centres)} element(s) of "
                                f"ice.level.element_diameter_m = {d:g} m: make the region wider than two elements")
        diameters = np.full(len(centres), d)
        coverage = math.pi / (2 * math.sqrt(3.0))
    else:
        centres, diameters = irregular_centres(rng, x0, x1, y0, y1, d)
        coverage = float(np.sum(np.pi * diameters ** 2 / 4) / ((x1 - x0) * (y1 - y0)))
    return centres, diameters, np.pi * diameters ** 2 / 4 / coverage


def _ice_area(scenario: Scenario, diameters, cells) -> np.ndarray:
    """Plan area of ice each element carries [m^2]: its cell, or with ``ice.level.ice_per_cell`` off its disk."""
    return cells if scenario.ice.level.ice_per_cell else np.pi * diameters ** 2 / 4


def _floe_set(scenario: Scenario, centres, diameters, cells, pairs, rho, fixed) -> FloeSet:
    """Elements floating at their draft, in spatial order (bonds and fixed flags renumbered).

    Draft: rho_i/rho_w h for elements that carry their cell (buoyancy of an upright cylinder), else the dilated
    disk's (ilss.floes.floating_draft)."""
    ice = scenario.ice
    order = spatial_order(centres, diameters, float(centres[:, 0].min()), float(centres[:, 1].min()))
    rank = np.empty(len(order), dtype=np.int64)
    rank[order] = np.arange(len(order))
    centres, diameters, cells, fixed = centres[order], diameters[order], cells[order], fixed[order]
    pairs = np.sort(rank[pairs], axis=1) if len(pairs) else pairs
    r = ice.thickness_m / 2
    R = np.maximum(diameters / 2 - r, 0.0)
    z = ice.z_m
    if z is None:
        rho_i, rho_w = ice.density_kg_m3, scenario.water.density_kg_m3
        draft = (min(rho_i / rho_w, 1.0) * 2 * r if ice.level.ice_per_cell
                 else floating_draft(float(np.median(R)), r, rho_i, rho_w))
        z = r - draft if scenario.water.enabled else r
    x = np.column_stack([centres, np.full(len(R), z)])
    v = np.tile(np.asarray(ice.drift_m_s, dtype=float), (len(R), 1))
    floes = FloeSet.from_arrays(R, r, ice.density_kg_m3, x, v=v)
    floes.bonds = np.ascontiguousarray(pairs, dtype=np.int64)
    floes.bond_width = np.ascontiguousarray(rho, dtype=float)
    floes.fixed = fixed
    if ice.level.ice_per_cell:
        floes.cell_area = np.ascontiguousarray(cells, dtype=float)
    return floes


def held_edges(centres: np.ndarray, diameters: np.ndarray, lev, box) -> np.ndarray:
    """Which elements ice.level.fixed_edges holds: those within D/2 + 3/4 d of a held side of box = (x0, x1, y0, y1)
    [m]; on the hexagonal lattice also each row's outermost element towards a held x side within D/2 + 5/4 d, as a
    row's stagger (d/2) can leave its last element farther from the side than the next row's."""
    d = lev.element_diameter_m
    fixed = np.zeros(len(centres), dtype=bool)
    rows = np.round(centres[:, 1] / d, 6)
    for side in lev.fixed_edges:
        axis = 0 if side[0] == "x" else 1
        bound = dict(zip(("x_min", "x_max", "y_min", "y_max"), box))[side]
        gap = np.abs(centres[:, axis] - bound) - 0.5 * diameters
        fixed |= gap < 0.75 * d
        if axis == 0 and lev.lattice == "hexagonal":
            order = np.lexsort((centres[:, 0] * (1 if side == "x_min" else -1), rows))
            outermost = order[np.unique(rows[order], return_index=True)[1]]
            fixed[outermost[gap[outermost] < 1.25 * d]] = True
    return fixed


def level_ice(scenario: Scenario) -> tuple[FloeSet, float]:
    """The level-ice sheet of the scenario and its area coverage by ice (the cells, or the disks) [-]."""
    lev = scenario.ice.level
    ice, defaults = scenario.ice, type(scenario.ice)()
    # not what was set (a sweep's cases and a results file's scenario carry every key), but what differs
    unused = [f"ice.{key}" for key in ("concentration", "diameter") if getattr(ice, key) != getattr(defaults, key)]
    if unused:
        warnings.warn(f"{' and '.join(unused)}: not used by a level sheet (ice.field = 'level'), which fills "
                      "ice.region with elements of ice.level.element_diameter_m", ScenarioWarning, stacklevel=3)
    x0, x1, y0, y1 = _region(scenario)
    rng = np.random.default_rng(scenario.seed)
    centres, diameters, cells = _elements(scenario, rng, x0, x1, y0, y1)
    keep = np.ones(len(centres), dtype=bool)
    for k, ch in enumerate(lev.channels):
        inside = ((centres[:, 0] > ch.x_min) & (centres[:, 0] < ch.x_max) & (centres[:, 1] > ch.y_min)
                  & (centres[:, 1] < ch.y_max))
        if not inside.any():
            warnings.warn(f"ice.level.channels[{k}] (x {ch.x_min:g} to {ch.x_max:g}, y {ch.y_min:g} to {ch.y_max:g} m) "
                          "holds no element of the sheet: it misses ice.region or is narrower than an element",
                          ScenarioWarning, stacklevel=3)
        keep &= ~inside
    centres, diameters, cells = centres[keep], diameters[keep], cells[keep]
    if len(centres) < 2:
        raise ScenarioError(f"ice.level.channels leave {len(centres)} element(s) of the sheet in ice.region: "
                            "a sheet needs at least two")
    pairs, rho = neighbour_bonds(centres, diameters, lev.lattice)
    for k, crack in enumerate(lev.cracks):
        cut = _segments_cross(centres[pairs[:, 0]], centres[pairs[:, 1]], np.array(crack.start_m, float),
                              np.array(crack.end_m, float))
        if not cut.any():
            warnings.warn(f"ice.level.cracks[{k}] from ({crack.start_m[0]:g}, {crack.start_m[1]:g}) to "
                          f"({crack.end_m[0]:g}, {crack.end_m[1]:g}) m cuts no bond: it misses the sheet (ice.region) "
                          "or an earlier crack or channel already cut there", ScenarioWarning, stacklevel=3)
        pairs, rho = pairs[~cut], rho[~cut]
    fixed = held_edges(centres, diameters, lev, (x0, x1, y0, y1))
    coverage = float(np.sum(_ice_area(scenario, diameters, cells)) / ((x1 - x0) * (y1 - y0)))
    return _floe_set(scenario, centres, diameters, cells, pairs, rho, fixed), coverage


def bonded_floes(scenario: Scenario) -> tuple[FloeSet, float]:
    """Irregular floes (shrunk Voronoi cells) made of bonded elements, and their area coverage by ice [-]."""
    ice = scenario.ice
    x0, x1, y0, y1 = _region(scenario)
    rng = np.random.default_rng(scenario.seed)
    size = ice.diameter.mean_m
    seeds = poisson_points(rng, x0 - size, x1 + size, y0 - size, y1 + size, size)
    centres, diameters, cells = _elements(scenario, rng, x0, x1, y0, y1)
    area = (x1 - x0) * (y1 - y0)
    tree = cKDTree(seeds)
    _, owner = tree.query(centres)
    # shrinking the cells about their seeds by s keeps s^2 of the ice the arrangement carries
    carried = float(np.sum(_ice_area(scenario, diameters, cells))) / area
    shrink = min(1.0, math.sqrt(ice.concentration / carried))
    inner = seeds[owner] + (centres - seeds[owner]) / shrink
    _, owner_inner = tree.query(inner)
    keep = owner_inner == owner
    centres, diameters, cells, owner = centres[keep], diameters[keep], cells[keep], owner[keep]
    pairs, rho = neighbour_bonds(centres, diameters, ice.level.lattice)
    same = owner[pairs[:, 0]] == owner[pairs[:, 1]]
    fixed = np.zeros(len(centres), dtype=bool)
    coverage = float(np.sum(_ice_area(scenario, diameters, cells)) / area)
    return _floe_set(scenario, centres, diameters, cells, pairs[same], rho[same], fixed), coverage
