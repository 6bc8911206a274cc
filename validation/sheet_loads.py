"""Vertical loads on a floating DEM sheet against plate theory: a point at the free edge, a 2 m-radius patch at
the edge, 4.2 and 10.2 m of the straight edge row, and a point inside the sheet. Each load rises at 4 kN/s until
the first bond breaks and then until the loaded elements come loose; prints those loads over sigma_f h^2.

    python validation/sheet_loads.py        # about 25 min on one core

Sheet: h = 0.3 m, elements 0.6 m, E = 0.5 GPa, nu = 0.3, sigma_f = 0.5 MPa (l = 3.33 m), 16 m x 24 m, its
far sides held. The references are Westergaard's (1926) edge and interior formulas with the equivalent
radius b = sqrt(1.6 a^2 + h^2) - 0.675 h for a < 1.724 h (a = the loaded radius), and for the edge row the
elastic plate under an edge line load (`ilss.empirical.plates`): its first crack (radial, at the edge) and
the load at which the moment across lines parallel to the edge reaches the strength (circumferential).
"""

from __future__ import annotations

import math

import numpy as np

from ilss.empirical import characteristic_length, floating_plate_edge_load
from ilss.scenario import scenario_from_dict
from ilss.simulation import Simulation

H, D, E, NU, SIGMA_F = 0.3, 0.6, 5e8, 0.3, 0.5e6
RATE = 4e3  # [N/s]


def sheet(free: str | None, x_max: float = 16.0, y_half: float = 12.0) -> Simulation:
    """The sheet 0 <= x <= x_max, |y| <= y_half [m] with its `free` edge (None: all edges held)."""
    held = [e for e in ("x_min", "x_max", "y_min", "y_max") if e != free]
    return Simulation(scenario_from_dict({
        "domain": {"x_min": -5, "x_max": x_max + 9, "y_min": -y_half - 4, "y_max": y_half + 4, "z_min": -5,
                   "z_max": 5, "periodic_x": False, "periodic_y": False},
        "ice": {"field": "level", "thickness_m": H,
                "region": {"x_min": 0, "x_max": x_max, "y_min": -y_half, "y_max": y_half},
                "level": {"element_diameter_m": D, "fixed_edges": held},
                "material": {"flexural_strength_Pa": SIGMA_F, "youngs_modulus_Pa": E, "poisson_ratio": NU}},
        "hydro": {"rings": 2, "rim_rings": 1, "sectors": 10},
        "time": {"duration_s": 100.0}}))


def lift(sim: Simulation, loaded: np.ndarray, batch: int = 20) -> tuple[float, float, np.ndarray]:
    """(first bond broken, loaded elements loose) loads [N] under an upward load rising at RATE, and the elements
    of the piece that came loose with the middle loaded element (none if nothing came loose)."""
    sim.step(int(2.0 / sim.dt))  # settle at the floating draft
    t0, first = sim.time, math.nan
    while sim.time - t0 < 40.0:
        load = RATE * (sim.time - t0)
        f = -1.7 * sim.m[:, None] * sim.v  # mass-proportional damping: quasi-static loading
        f[loaded, 2] += load / len(loaded)
        sim.applied_force = f
        sim.step(batch)
        if sim.bonds.broken_total and math.isnan(first):
            first = load
        if sim.bonds.broken_total:
            _, labels = sim.bonds.clusters(sim.n)
            if np.any(labels[loaded] != np.bincount(labels).argmax()):
                return first, load, np.flatnonzero(labels == labels[loaded[len(loaded) // 2]])
    return first, math.nan, np.array([], int)


def westergaard(a: float, edge: bool) -> float:
    """Load [N] at which Westergaard's maximum bending stress reaches sigma_f (loaded radius a [m])."""
    l = characteristic_length(H, E, NU)
    b = a if a >= 1.724 * H else math.sqrt(1.6 * a * a + H * H) - 0.675 * H
    if edge:
        per_load = 0.572 / H ** 2 * (4 * math.log10(l / b) + 0.359)
    else:
        per_load = 3 * (1 + NU) / (2 * math.pi * H ** 2) * (math.log(2 * l / b) + 0.5 - 0.5772)
    return SIGMA_F / per_load


UNIT = SIGMA_F * H * H  # [N]


def westergaard_cases() -> None:
    """A point and a 2 m patch at the zigzag edge x_min, and a point inside, against Westergaard."""
    for name, free, radius in (("point at the edge", "x_min", 0.0), ("2 m patch at the edge", "x_min", 2.0),
                               ("point inside", None, 0.0)):
        sim = sheet(free)
        centre = np.array([8.0 if free is None else sim.x[:, 0].min(), 0.0])
        dist = np.hypot(sim.x[:, 0] - centre[0], sim.x[:, 1] - centre[1])
        loaded = np.flatnonzero(dist <= radius + 1e-6) if radius > 0 else np.array([np.argmin(dist)])
        first, loose, _ = lift(sim, loaded)
        ref = westergaard(max(radius, D / 2), edge=free is not None)
        print(f"{name:<28}{first / UNIT:>12.3f}{loose / UNIT:>12.3f}{ref / UNIT:>12.3f}   Westergaard")


def edge_row_case(half_width: float, length: float) -> None:
    """The straight edge row y_min lifted over |x - middle| <= half_width [m] on a sheet `length` [m] along that
    edge (about 5 l beyond the load each way, so that its held ends do not crack first), against the elastic
    plate under an edge line load."""
    sim = sheet("y_min", x_max=length, y_half=10.0)
    row = np.flatnonzero(np.isclose(sim.x[:, 1], sim.x[:, 1].min()))
    middle = sim.x[row, 0][np.argmin(np.abs(sim.x[row, 0] - length / 2))]
    loaded = row[np.abs(sim.x[row, 0] - middle) <= half_width + 1e-6]
    first, loose, piece = lift(sim, loaded)
    edge = sim.x[row, 1].min()
    plate = floating_plate_edge_load(width_m=len(loaded) * D, thickness_m=H, flexural_strength_Pa=SIGMA_F,
                                     youngs_modulus_Pa=E, poisson_ratio=NU)
    name = f"{len(loaded) * D:g} m of the edge row"
    print(f"{name:<28}{first / UNIT:>12.3f}{loose / UNIT:>12.3f}{plate.first_crack_N / UNIT:>12.3f}   plate, first "
          f"({plate.first_crack_direction}) crack; {plate.circumferential_N / UNIT:.3f} circumferential, "
          f"{plate.circumferential_x_m:.1f} m from the edge; the piece that came loose: {len(piece)} elements, "
          f"reaching {sim.x[piece, 1].max() - edge + D / 2 if len(piece) else math.nan:.2f} m from the edge")


def main() -> None:
    print(f"{'load':<28}{'first break':>12}{'comes loose':>12}{'theory':>12}   [sigma_f h^2]")
    westergaard_cases()
    edge_row_case(2.0, 34.0)
    edge_row_case(5.0, 44.0)


if __name__ == "__main__":
    main()
