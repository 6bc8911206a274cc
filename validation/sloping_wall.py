"""A strip of level ice driven against a wide sloping wall: the DEM's first break against the 2-D beam theory that
Croasdale's method rests on, with elements of 4h, 2h and h, slowly and at speed.

    python validation/sloping_wall.py        # about 10 min on one core; results in validation/out/sloping_wall/

Strip: h = 0.5 m, 8 m wide, 40 m long (8.4 l), E = 0.5 GPa, sigma_f = 0.5 MPa, its sides free and its rear edge
held and driven at the drift speed (the water moves with it). (A strip 20 m long, as before the sixteenth pass,
broke first at its held rear edge at speed with the coupled water: the water under it couples the edge at the wall
with the clamp.) Wall: a plate at 45 deg, wider than the strip, whose
upper face crosses the waterline just ahead of the ice edge; ice-structure friction 0.1. The edge rides up the face
and the strip bends as a semi-infinite beam on an elastic foundation loaded at its end (Hetenyi 1946), whose
largest moment e^(-pi/4) V l_b lies pi/(2 sqrt 2) l_b from the load:

    V_f = sigma_f h^2 / (6 e^(-pi/4) l_b),   l_b = (E h^3 / (12 rho_w g))^(1/4)     [N/m, m]

(a beam, because the strip's sides are free; the same as the breaking term of Croasdale's 2-D method,
0.68 sigma_f (rho_w g h^5/E)^(1/4) per unit width, before the slope's xi = H/V). The load is applied along the
rim of the leading elements, (d - h)/2 ahead of their centres (the contact's normal force passes through the rim's
centre line; the zigzag edge's other rows lag by d/2), and the width is that of the lattice rows, n sqrt(3)/2 d.
Printed per check: the largest vertical load per
metre of width before the first bond failure (0.01 s means) over V_f, and the median distance of the bonds broken
by the next frame from the load line over Hetenyi's.

- Slowly: 0.05 m/s without the sheet's heave added mass (statics alone).
- At speed: 0.2 m/s with elements of 2h, without the heave added mass, with its local model and with the water
  coupled under the whole sheet (hydro.sheet_heave_model); slowly with the coupled water too.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import xarray as xr

sys.path.insert(0, str(Path(__file__).parent))
from level_ice import HYDRO  # noqa: E402

from ilss.empirical import characteristic_length  # noqa: E402
from ilss.scenario import scenario_from_dict  # noqa: E402
from ilss.simulation import ResultsReporter, Simulation  # noqa: E402

H, E, SIGMA_F, SLOPE_DEG = 0.5, 5e8, 0.5e6, 45.0
WIDTH_M, LENGTH_M = 8.0, 40.0
OUT = Path(__file__).parent / "out" / "sloping_wall"
#: (element size [m], drift [m/s], the sheet's heave added mass (hydro.sheet_heave_model, None: without it),
#: duration [s])
CHECKS = ((2.0, 0.05, None, 12.0), (1.0, 0.05, None, 12.0), (0.5, 0.05, None, 12.0),
          (1.0, 0.2, None, 4.0), (1.0, 0.2, "local", 4.0), (1.0, 0.2, "coupled", 4.0),
          (1.0, 0.05, "coupled", 12.0))


def wall_case(element_m: float, drift_m_s: float, heave: str | None, duration_s: float) -> dict:
    """The strip x in [-LENGTH_M - 0.5, -0.5] m, |y| <= WIDTH_M/2, against the wall at x = 0."""
    suffix = {None: "_noheave", "local": "", "coupled": "_coupled"}[heave]
    return {
        "name": f"wall_d{element_m:g}_v{drift_m_s:g}{suffix}", "seed": 1,
        "domain": {"x_min": -LENGTH_M - 10, "x_max": 15.0, "y_min": -WIDTH_M / 2 - 4, "y_max": WIDTH_M / 2 + 4,
                   "z_min": -8.0, "z_max": 8.0, "periodic_x": False, "periodic_y": False},
        "ice": {"field": "level", "thickness_m": H, "drift_m_s": [drift_m_s, 0.0, 0.0],
                "region": {"x_min": -LENGTH_M - 0.5, "x_max": -0.5, "y_min": -WIDTH_M / 2, "y_max": WIDTH_M / 2},
                "level": {"element_diameter_m": element_m, "fixed_edges": ["x_min"]},
                "material": {"flexural_strength_Pa": SIGMA_F, "compressive_strength_Pa": 2.0e6,
                             "youngs_modulus_Pa": E}},
        "water": {"current_m_s": [drift_m_s, 0.0, 0.0]},
        "hydro": {**HYDRO, "sheet_heave_added_mass": heave is not None, "sheet_heave_model": heave or "local"},
        "structures": [{"name": "wall", "shape": {"kind": "plate", "width_m": WIDTH_M + 4, "length_m": 8.0,
                                                  "thickness_m": 0.5, "angle_deg": SLOPE_DEG}}],
        "time": {"duration_s": duration_s},
        "output": {"frame_interval_s": 0.25, "series_interval_s": 0.01},
    }


def beam_theory() -> tuple[float, float]:
    """(V_f [N/m], distance of the largest moment from the load [m]) of Hetenyi's beam (module docstring)."""
    l_b = characteristic_length(H, E, poisson_ratio=0.0)
    return SIGMA_F * H * H / (6 * math.exp(-math.pi / 4) * l_b), math.pi / (2 * math.sqrt(2)) * l_b


def first_break(ds: xr.Dataset) -> tuple[float, float]:
    """(largest vertical load per metre of width before the first bond failure [N/m], median distance of the bonds
    broken by the next frame from the load line [m]); NaN if nothing broke."""
    broken = ds["broken_bonds"].values
    if not broken.any():
        return math.nan, math.nan
    x0 = ds["position"].values[0]
    d = float(ds["diameter"].values.mean())
    width = len(np.unique(np.round(x0[:, 1], 6))) * math.sqrt(3) / 2 * d  # the lattice rows' width, as bonded
    i = int(np.argmax(broken > 0))
    vertical = -ds["structure_force"].values[: i + 1, 0, 2].min() / width
    intact = ds["bond_intact"].values
    k = int(np.argmax((intact == 0).any(axis=1)))
    before = ds["position"].values[max(k - 1, 0)]
    pairs = ds["bond_floes"].values[intact[k] == 0]
    mid_x = 0.5 * (before[pairs[:, 0], 0] + before[pairs[:, 1], 0])
    load_line = before[:, 0].max() + (d - H) / 2
    return vertical, float(np.median(load_line - mid_x))


def run(check: tuple, folder: Path) -> xr.Dataset:
    """Run one check into folder/<name>/results.nc (replacing it, with the wall's loads_wall.csv) and open it."""
    element_m, drift, heave, duration = check
    sim = Simulation(scenario_from_dict(wall_case(element_m, drift, heave, duration)))
    path = folder / sim.scenario.name / "results.nc"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.unlink(missing_ok=True)
    reporter = ResultsReporter(sim, path)
    with sim:
        sim.reporters.append(reporter)
        sim.run()
    return xr.open_dataset(path)


def main() -> None:
    v_f, x_f = beam_theory()
    print(f"Hetenyi's beam: V_f = {v_f / 1e3:.2f} kN/m, largest moment {x_f:.2f} m from the load")
    print(f"{'elements [m]':>12}{'drift [m/s]':>12}{'heave':>9}{'V at 1st break / V_f':>22}"
          f"{'crack distance / theory':>25}")
    for check in CHECKS:
        with run(check, OUT) as ds:
            vertical, distance = first_break(ds)
        element_m, drift, heave, _ = check
        print(f"{element_m:>12g}{drift:>12g}{heave or 'none':>9}{vertical / v_f:>22.2f}"
              f"{distance / x_f:>25.2f}", flush=True)


if __name__ == "__main__":
    main()
