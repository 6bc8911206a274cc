"""docs/validation.md from the validation runs (validation/level_ice.py): DEM against the design formulas."""

from __future__ import annotations

import tomllib
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from ice_placement import FORE_M, depth_along_hull, ice_placement, placement_cells, placement_row
from level_ice import TRAVEL_M, WINDOW_M
from ilss.analysis.breaking import IceBreaking, breaking_summary, ice_breaking
from ilss.analysis.statistics import peak_heights, signal_stats
from ilss.empirical import Estimate, cone_breaking_ranges, results_estimates
from ilss.empirical.cones import BREAKING_LENGTH_H, PERIOD_K
from ilss.empirical.hull import hull_parameters
from ilss.loads import ice_resistance, load_direction
from ilss.results import median_interval
from ilss.scenario import parse_scenario
from ilss.structures import shape_mesh
from ride_up import formulas_at, ride_up_heights


def _scenario(ds):
    return parse_scenario(ds.attrs["scenario"], "results scenario")


def heave_kind(ds) -> str:
    """The heave added mass the run gave bonded ice: "" (none), "coupled" (the water under the whole sheet),
    "rigid lid" or "open water" (each element's local one; hydro.sheet_heave_added_mass, sheet_heave_model and
    sheet_heave_surface). Runs made before a key existed (their stored scenario lacks it) had none, the local model,
    or the open water's value."""
    hydro = tomllib.loads(ds.attrs["scenario"]).get("hydro", {})
    if not hydro.get("sheet_heave_added_mass", False):
        return ""
    if hydro.get("sheet_heave_model", "local") == "coupled":
        return "coupled"
    return "rigid lid" if hydro.get("sheet_heave_surface", "open_water") == "ice" else "open water"


def heave_flag(kind: str) -> str:
    """What a row says of a run's heave added mass where it is not the default's (the coupled water)."""
    return {"coupled": "", "rigid lid": "local heave added mass",
            "open water": "local heave added mass of open water"}.get(kind, "no heave added mass")


def _estimates(ds, sc) -> dict[str, Estimate]:
    return {e.method: e for s in results_estimates(ds, sc) for e in s.estimates}


def _pick(estimates: dict[str, Estimate], prefix: str) -> Estimate | None:
    return next((e for k, e in estimates.items() if k.startswith(prefix)), None)


def _value(estimate: Estimate | None) -> float:
    return estimate.value_N if estimate is not None else float("nan")


def lindqvist_submersion(e: Estimate) -> float:
    """Lindqvist's submersion term at speed, R_s (1 + 9.4 v/sqrt(g L)) [N]."""
    return e.components["submersion"] * (1 + 9.4 * e.details["v/sqrt(g L) [-]"])


def lindqvist_breaking(e: Estimate) -> float:
    """Lindqvist's crushing and bending terms at speed, (R_c + R_b)(1 + 1.4 v/sqrt(g h)) [N]: his total less the
    submersion term at speed."""
    return e.value_N - lindqvist_submersion(e)


def lindqvist_cells(mean_N: float, lq: Estimate) -> str:
    """Table cells: Lindqvist's resistance [kN], the DEM's mean resistance mean_N [N] over it and over his breaking
    terms."""
    return f"{lq.value_N / 1e3:.0f} | {mean_N / lq.value_N:.2f} | {mean_N / lindqvist_breaking(lq):.2f}"


def lindqvist_parts(lq: Estimate, frictionless: Estimate) -> tuple[float, float, float, float]:
    """Lindqvist's total in four parts [N], from his formula with the run's friction (lq) and without it: the breaking
    terms without friction, the submersion term without friction (the buoyancy's work in pushing the ice down), and
    the friction's share of each (the differences)."""
    breaking, submersion = lindqvist_breaking(frictionless), lindqvist_submersion(frictionless)
    return breaking, submersion, lindqvist_breaking(lq) - breaking, lindqvist_submersion(lq) - submersion


def bottom_load(ds, sc, start_s: float) -> tuple[float, float]:
    """Mean ice normal force on the flat bottom (panels whose outward normal is within 25 deg of straight down) [N],
    and its share of the buoyancy (rho_w - rho_i) g h A_bottom of one layer of ice pressed under all of it [-]."""
    bottom = ds["panel_normal"].values[:, 2] < -np.cos(np.radians(25.0))
    window = ds["time"].values >= start_s
    force = float(ds["panel_normal_force"].values[window][:, bottom].mean(axis=0).sum())
    layer = ((sc.water.density_kg_m3 - sc.ice.density_kg_m3) * sc.gravity_m_s2 * sc.ice.thickness_m
             * float(ds["panel_area"].values[bottom].sum()))
    return force, force / layer


#: the band of the hull at the waterline where the sheet breaks [m below it]; the ice below it has been pushed down
BAND_M = 2.25


def panel_normal_parts(ds, e: np.ndarray, window: np.ndarray) -> np.ndarray:
    """Each panel's part of the mean load along e over the samples of window that its normal force carries [N] (the
    validation's runs have one structure): the ice pushes panel p with -N_p n_p (n_p its outward normal, as stored
    at t = 0: the structures here do not turn), so it is -N_p (n_p . e). The rest of the load is the ice's friction
    on the panels."""
    return -ds["panel_normal_force"].values[window].mean(axis=0) * (ds["panel_normal"].values @ e)


def mean_normal_part(ds, e: np.ndarray, window: np.ndarray) -> float:
    """The part of the mean load along e over the samples of window that the panels' normal forces carry [N]."""
    return float(panel_normal_parts(ds, e, window).sum())


def mean_lateral(ds, window: np.ndarray) -> float:
    """The mean load on the first structure along y (to port, across a ship's heading) over the samples of
    window [N]."""
    return float(ds["structure_force"].values[window, 0, 1].mean())


def ship_table(out: Path, thickness, speed, suffix: str = "", how: str = "run --all") -> list[str]:
    """The ship table, header and rows, of the runs ship_h<h>_v<v><suffix>."""
    return ["| h [m] | v [m/s] | DEM resistance [kN] (mean ± std) | Lindqvist [kN] | DEM/Lindqvist | "
            "DEM/Lindqvist's breaking terms | (DEM + Lindqvist's submersion term)/Lindqvist | Riska [kN] | "
            "DEM/Riska | mean lateral load [kN] | "
            "ice load on the flat bottom [kN] (share of a full layer) | bonds broken | pieces freed from the sheet in "
            "the window (single elements), larger ones median length x width [m] |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|", *ship_rows(out, thickness, speed, suffix, how)]


def ship_rows(out: Path, thickness, speed, suffix: str = "", how: str = "run --all") -> list[str]:
    """The ship table's rows: the runs ship_h<h>_v<v><suffix> (`how` runs a missing one)."""
    rows = []
    for h in thickness:
        for v in speed:
            path = out / f"ship_h{h:g}_v{v:g}{suffix}" / "results.nc"
            if not path.exists():
                rows.append(f"| {h:g} | {v:g} | (not run; `{how}`) | | | | | | | | | | |")
                continue
            with xr.open_dataset(path, engine="h5netcdf") as ds:
                res = ice_resistance(ds)[0]
                sc = _scenario(ds)
                est = _estimates(ds, sc)
                lateral = mean_lateral(ds, ds["time"].values >= res.start_s)
                bottom, cover = bottom_load(ds, sc, res.start_s)
                broken = int(ds["broken_bonds"].values[-1])
                freed = ice_breaking(ds, 0, start_s=res.start_s)
                status = ds.attrs.get("status", "")
                heave = heave_flag(heave_kind(ds))
            lq, rk = _pick(est, "Lindqvist"), _value(_pick(est, "Riska"))
            flag = ("" if status == "complete" else f" ({status[:40]})") + (
                f" ({heave})" if heave else "")
            rows.append(f"| {h:g} | {v:g} | {res.mean_N / 1e3:.0f} ± {res.std_N / 1e3:.0f}{flag} | "
                        f"{lindqvist_cells(res.mean_N, lq)} | "
                        f"{(res.mean_N + lq.value_N - lindqvist_breaking(lq)) / lq.value_N:.2f} | "
                        f"{rk / 1e3:.0f} | {res.mean_N / rk:.2f} | "
                        f"{lateral / 1e3:.0f} | {bottom / 1e3:.0f} ({100 * cover:.1f} %) | {broken} | "
                        f"{piece_cell(freed)} |")
    return rows


def ratio_row(label: str, value_N: float, croasdale_N: float, ralston_N: float) -> str:
    """A cone table row: the value and its ratios to Croasdale and Ralston [kN]."""
    return (f"| {label} | {value_N / 1e3:.1f} | {croasdale_N / 1e3:.1f} | {value_N / croasdale_N:.2f} | "
            f"{ralston_N / 1e3:.1f} | {value_N / ralston_N:.2f} |")


@dataclass(frozen=True)
class ConeLoads:
    """The DEM's horizontal load on the cone along the drift over the steady window [N], and what broke."""

    start_s: float
    end_s: float
    mean: float
    std: float
    max: float
    max_sample_s: float  # the series interval: the largest value is a mean over it
    max_slow: float  # the largest mean over SLOW_PEAK_S (an impact of one sample counts for a fraction of it)
    breaking: np.ndarray  # the load at each breaking: maxima above mean + 1 std, 0.5 s apart
    period_s: float  # the dominant period (Welch)
    advance_m: float  # drift x period
    elements: int
    element_m: float
    broken: IceBreaking  # the bonds broken and the pieces freed from the sheet in the window
    lateral: float  # the mean load along y (across a ship's heading)
    normal_part: float  # the part of the mean load the panels' normal forces carry (the rest: friction)


#: the averaging time of the slower peak [s]
SLOW_PEAK_S = 0.1


def cone_loads(ds, sc, end_s: float | None = None) -> ConeLoads:
    """The load statistics from the steady start to end_s [s] (None: to the end of the run)."""
    res = ice_resistance(ds)[0]
    e, _ = load_direction(ds, 0, sc)
    t = ds["time"].values
    end = res.end_s if end_s is None else min(end_s, res.end_s)
    load = ds["structure_force"].values[:, 0] @ e
    stats = signal_stats(t, load, start_s=res.start_s, end_s=end)
    dt = median_interval(t, np.nan)
    w = (t >= res.start_s) & (t <= end)
    cycle = peak_heights(t, load, start_s=res.start_s, end_s=end)
    period = 1.0 / stats.peak_frequency_Hz if stats.peak_frequency_Hz > 0 else float("nan")
    drift = float(np.hypot(*(np.array(sc.ice.drift_m_s[:2]))))
    run = max(1, round(SLOW_PEAK_S / dt))
    slow = float(np.convolve(load[w], np.full(run, 1.0 / run), "valid").max())
    return ConeLoads(res.start_s, end, stats.mean, stats.std, stats.max, dt, slow, cycle, period,
                     drift * period, int(ds.sizes["floe"]), float(ds["diameter"].values.mean()),
                     ice_breaking(ds, 0, start_s=res.start_s, end_s=end), mean_lateral(ds, w),
                     mean_normal_part(ds, e, w))


def piece_cell(b: IceBreaking) -> str:
    """'N (S single), median L x W m' of the pieces freed from the sheet."""
    larger = b.elements > 1
    shape = (f", larger ones {np.median(b.length_m[larger]):.1f} x {np.median(b.width_m[larger]):.1f} m"
             if larger.any() else "")
    return f"{b.pieces} ({b.single_elements} single){shape}"


def breaking_range_line(c: ConeLoads, sc) -> str:
    """The DEM's breaking length (median length along the drift of the larger pieces freed) and load period
    against the published ranges."""
    h = sc.ice.thickness_m
    larger = c.broken.elements > 1
    length = float(np.median(c.broken.length_m[larger])) if larger.any() else float("nan")
    (lo, hi), (t_lo, t_hi) = cone_breaking_ranges(h, float(np.hypot(*sc.ice.drift_m_s[:2])))
    return (f"- breaking length (median length along the drift of the larger pieces freed): {length:.2f} m = "
            f"{length / h:.1f} h, against {BREAKING_LENGTH_H[0]:g}-{BREAKING_LENGTH_H[1]:g} h = {lo:.1f}-{hi:.1f} m; "
            f"load period {c.period_s:.2f} s against K h/v = {t_lo:.1f}-{t_hi:.1f} s (K = "
            f"{PERIOD_K[0]:g}-{PERIOD_K[1]:g})")


def cone_rows(out: Path, name: str) -> list[str]:
    path = out / name / "results.nc"
    if not path.exists():
        return ["(cone run missing)"]
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        sc = _scenario(ds)
        c = cone_loads(ds, sc)
        est = _estimates(ds, sc)
        ride_up = float(np.nanmedian(ride_up_heights(ds, sc, c.start_s, c.end_s)))
    at_ride_up = formulas_at(sc, ride_up)
    cro_r, ral_r = _value(_pick(at_ride_up, "Croasdale")), _value(_pick(at_ride_up, "Ralston"))
    croasdale, plate = _pick(est, "Croasdale"), _pick(est, "Elastic plate")
    xi = croasdale.details["xi [-]"]
    first_crack_label = next(k for k in plate.components if k.startswith("first crack"))
    along_edge = plate.components["crack along the edge"]
    along_edge_m = plate.details["distance of the crack along the edge [m]"]
    cro, ral = _value(croasdale), _value(_pick(est, "Ralston"))
    breaking = croasdale.components["breaking"]
    return [
        "| quantity | DEM | Croasdale (ISO 19906) | DEM/Croasdale | Ralston | DEM/Ralston |",
        "|---|---|---|---|---|---|",
        ratio_row("mean horizontal load [kN]", c.mean, cro, ral),
        ratio_row(f"peak horizontal load [kN] (largest {1e3 * c.max_sample_s:.0f} ms mean)", c.max, cro, ral),
        ratio_row(f"the same, largest {1e3 * SLOW_PEAK_S:.0f} ms mean [kN]", c.max_slow, cro, ral),
        ratio_row(f"mean load at breaking [kN] (the {len(c.breaking)} peaks above mean + 1 std)", c.breaking.mean(),
                  cro, ral),
        ratio_row(f"elastic plate, a line load over D at the edge, times xi = {xi:.2f} [kN]: {first_crack_label}",
                  plate.value_N, cro, ral),
        ratio_row(f"the same, crack along the edge ({along_edge_m:.1f} m from it)", along_edge, cro, ral),
        "",
        f"- window {c.start_s:g}-{c.end_s:g} s; std {c.std / 1e3:.1f} kN; dominant period of the load "
        f"{c.period_s:.2f} s (Welch)",
        f"- Croasdale's terms: breaking {breaking / 1e3:.1f} kN, ride-up {croasdale.components['ride-up'] / 1e3:.1f}, "
        f"lifting {croasdale.components['lifting'] / 1e3:.1f}, pile-up {croasdale.components['pile-up'] / 1e3:.1f}, "
        f"rotation {croasdale.components['rotation'] / 1e3:.1f} kN, times "
        f"{croasdale.details['amplification [-]']:.2f}; the DEM's load at breaking is "
        f"{c.breaking.mean() / breaking:.2f} and its largest load {c.max / breaking:.2f} of the breaking term, whose "
        f"beam width D + pi^2 L_c/4 makes it {breaking / along_edge:.2f} of the elastic plate's crack along the edge",
        f"- ride-up: the ice rides up the face to {ride_up:.2f} m above the waterline (the median over the frames of "
        f"the highest ice on it, validation/ride_up.py); the formulas above take the cone's top, "
        f"{sc.structures[0].shape.cone_height_m / 2:g} m. With the DEM's height Croasdale gives {cro_r / 1e3:.1f} kN "
        f"and Ralston {ral_r / 1e3:.1f} kN, and the DEM's load at breaking is {c.breaking.mean() / cro_r:.2f} and "
        f"{c.breaking.mean() / ral_r:.2f} of them",
        f"- ice advance per load period (drift x period): {c.advance_m:.2f} m",
        breaking_range_line(c, sc),
        f"- breaking: {breaking_summary(c.broken)}",
    ]


def resolution_rows(out: Path, names) -> list[str]:
    """The cone runs `names` (elements of different sizes) over the window of the shortest: the loads against
    Croasdale's breaking term, and the breaking length."""
    paths = {name: out / name / "results.nc" for name in names}
    missing = [f"| ({name} not run; `run --all`) | | | | | | | | | |" for name, path in paths.items()
               if not path.exists()]
    with ExitStack() as stack:
        runs = [stack.enter_context(xr.open_dataset(path, engine="h5netcdf")) for path in paths.values()
                if path.exists()]
        end = min((float(ds["time"].values[-1]) for ds in runs), default=None)
        done = []
        for ds in runs:
            sc = _scenario(ds)
            done.append((cone_loads(ds, sc, end), _pick(_estimates(ds, sc), "Croasdale").components["breaking"]))
    rows = [f"All over the steady window up to {end:g} s, the end of the shortest run." if end is not None else "", "",
            "| elements [m] | elements | mean [kN] | largest [kN] | load at breaking [kN] | load at breaking / "
            "Croasdale's breaking term | period [s] | ice advance per period [m] | bonds broken per metre of advance | "
            "pieces freed from the sheet (single elements), larger ones median length x width [m] |",
            "|---|---|---|---|---|---|---|---|---|---|", *missing]
    for c, breaking in sorted(done, key=lambda run: -run[0].element_m):
        rows.append(f"| {c.element_m:g} | {c.elements} | {c.mean / 1e3:.1f} | {c.max / 1e3:.1f} | "
                    f"{c.breaking.mean() / 1e3:.1f} | {c.breaking.mean() / breaking:.2f} | {c.period_s:.2f} | "
                    f"{c.advance_m:.2f} | {c.broken.bonds_per_m:.1f} | {piece_cell(c.broken)} |")
    return rows


def _check_row(ds, end_s: float | None) -> str:
    """One run of the modulus or flow check: the DEM's load against the formula and its breaking terms."""
    sc = _scenario(ds)
    est = _estimates(ds, sc)
    modulus = sc.ice.material.youngs_modulus_Pa or sc.contact.youngs_modulus_Pa
    water = ("flowing round the structure" if sc.hydro.structure_flow else "still") + (
        f", under the sheet: heave added mass ({heave_kind(ds)})" if heave_kind(ds) else "")
    lq = _pick(est, "Lindqvist")
    if lq is not None:
        res = ice_resistance(ds)[0]
        dem, formula, terms, plate = res.mean_N, lq.value_N, lindqvist_breaking(lq), float("nan")
        freed, what = ice_breaking(ds, 0, start_s=res.start_s), f"ship h = {sc.ice.thickness_m:g} m, " \
            f"{sc.structures[0].motion.speed_m_s:g} m/s: mean resistance against Lindqvist"
        bottom = f"{bottom_load(ds, sc, res.start_s)[0] / 1e3:.0f}"
    else:
        c = cone_loads(ds, sc, end_s)
        croasdale = _pick(est, "Croasdale")
        dem, formula, terms = c.breaking.mean(), croasdale.value_N, croasdale.components["breaking"]
        plate, freed, what = _pick(est, "Elastic plate").value_N, c.broken, "cone: load at breaking against Croasdale"
        bottom = "-"
    plate_cell = f"{plate / 1e3:.1f} ({dem / plate:.2f})" if np.isfinite(plate) else "-"
    return (f"| {what} | {modulus / 1e9:g} | {water} | {dem / 1e3:.1f} | {formula / 1e3:.1f} | {dem / formula:.2f} | "
            f"{terms / 1e3:.1f} | {dem / terms:.2f} | {plate_cell} | {bottom} | {piece_cell(freed)} |")


def check_rows(out: Path, pairs) -> list[str]:
    """pairs: (a run, the same with one thing changed: the sheet at sea ice's modulus, or the water flowing round the
    structure); each pair over a common window."""
    rows = ["| case | sheet modulus [GPa] | water | DEM [kN] | formula [kN] | DEM/formula | formula's breaking terms "
            "[kN] | DEM/breaking terms | elastic plate's first crack [kN] (DEM/it) | ice load on the flat bottom [kN] "
            "| pieces freed from the sheet (single elements), larger ones median length x width [m] |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    return rows + group_rows(out, pairs, lambda name, ds, end: _check_row(ds, end), "run --all", 11)


def group_rows(out: Path, groups, row, how: str, columns: int) -> list[str]:
    """row(name, ds, end_s) for every run of each group of runs, over the group's common window (the end of its
    shortest run); a group with a run missing is one row naming it and `how` to run it."""
    rows = []
    for names in groups:
        paths = [out / name / "results.nc" for name in names]
        if not all(path.exists() for path in paths):
            rows.append(f"| ({' and '.join(names)}: not run; `{how}`) |" + " |" * (columns - 1))
            continue
        with ExitStack() as stack:
            runs = [stack.enter_context(xr.open_dataset(path, engine="h5netcdf")) for path in paths]
            end = min(float(ds["time"].values[-1]) for ds in runs)
            rows += [row(name, ds, end) for name, ds in zip(names, runs)]
    return rows


def bow_rows(out: Path, names) -> list[str]:
    """The ship runs `names` (other bows, speeds, element sizes or travels), each over its own window: the DEM against
    Lindqvist, whose psi follows from the stem and entrance angles alone, and where on the hull the ice pushes."""
    rows = ["| hull | stem angle / waterline entrance angle / flare at mid-bow, measured [deg] | share of the bow's "
            "ice-facing area (projected on the heading) within h of the waterline whose normal points more down "
            "than sideways [%] | DEM resistance [kN] (mean ± std) | Lindqvist [kN] | DEM/Lindqvist | "
            "DEM/Lindqvist's breaking terms | "
            f"ice normal force on the bow within {BAND_M:g} m of the waterline / below [kN] | ice load on the flat "
            "bottom [kN] | pieces freed from the sheet (single elements), larger ones median length x width [m] | "
            "under the bow / afloat beside it / under the sheet [%] | deeper than half the draft [%] | deepest [m] |",
            "|---" * 13 + "|"]
    return rows + group_rows(out, [[name] for name in names], lambda name, ds, end: _bow_row(ds), "run --all", 13)


def panel_centroids(ds) -> np.ndarray:
    """The centroids of the first structure's panels in its frame at t = 0, (P, 3) [m]."""
    return ds["structure_vertices"].values[ds["structure_triangles"].values.astype(int)].mean(axis=1)


def downward_share(ds, depth_m: float) -> float:
    """Share of the ice-facing area of the panels whose centroid lies within depth_m below the waterline that have
    an outward normal n pointing more down than sideways, -n_z > |n_y| [-]: the ice those panels meet is pushed
    down rather than aside. The ice-facing area of a panel is its area a projected on the heading, a n_x (panels with
    n_x > 0). For a straight stem raked at phi and a waterline of half-angle alpha at it, the bow's normal there
    points more down than sideways when tan(alpha) > tan(phi)."""
    n = ds["panel_normal"].values
    z = panel_centroids(ds)[:, 2]
    facing = ds["panel_area"].values * n[:, 0] * ((n[:, 0] > 0) & (z > -depth_m) & (z < 0))
    return float(facing[-n[:, 2] > np.abs(n[:, 1])].sum() / facing.sum())


def _bow_row(ds) -> str:
    sc = _scenario(ds)
    res = ice_resistance(ds)[0]
    lq = _pick(_estimates(ds, sc), "Lindqvist")
    shape = sc.structures[0].shape
    hull = hull_parameters(shape_mesh(sc.structures[0]))
    window = ds["time"].values >= res.start_s
    normal = ds["panel_normal_force"].values[window].mean(axis=0)
    centroids = panel_centroids(ds)
    z = centroids[:, 2]
    bow = centroids[:, 0] > 0
    band = float(normal[bow & (z > -BAND_M)].sum())
    deep = float(normal[bow & (z <= -BAND_M)].sum())
    bottom = bottom_load(ds, sc, res.start_s)[0]
    freed = ice_breaking(ds, 0, start_s=res.start_s)
    heave = heave_flag(heave_kind(ds))
    changed = [f"{key} = {getattr(shape, key):g}" for key in ("flare_deg", "keel_entrance_angle_deg",
                                                               "stem_angle_deg", "entrance_angle_deg")
               if getattr(shape, key) != type(shape).model_fields[key].default]
    h, d, v = sc.ice.thickness_m, sc.ice.level.element_diameter_m, sc.structures[0].motion.speed_m_s
    elements = "elements of " + ("h" if d == h else f"{d / h:g}h")
    travel = sc.time.duration_s * v
    label = ", ".join((changed or ["the default hull"])
                      + ([f"{v:g} m/s"] if v != 2.0 else []) + ([elements] if d != 2 * h else [])
                      + ([f"{travel:.0f} m of travel"] if abs(travel - TRAVEL_M) > 0.5 else [])
                      + ([heave] if heave else []))
    return (f"| {label} | {hull.stem_angle_deg:.1f} / {hull.entrance_angle_deg:.1f} / {hull.flare_deg:.1f} | "
            f"{100 * downward_share(ds, sc.ice.thickness_m):.0f} | {res.mean_N / 1e3:.0f} ± {res.std_N / 1e3:.0f} | "
            f"{lindqvist_cells(res.mean_N, lq)} | {band / 1e3:.0f} / {deep / 1e3:.0f} | "
            f"{bottom / 1e3:.0f} | {piece_cell(freed)} | {placement_cells(ice_placement(ds, res.start_s))} |")


def parts_rows(out: Path, names) -> list[str]:
    """The ship runs `names`, each over its own steady window: the resistance split into the part the hull's normal
    forces carry within BAND_M of the waterline and below it, and the rest, the friction; against Lindqvist's
    breaking and submersion terms without friction and the friction's share of each."""
    rows = [f"| run | DEM resistance [kN] | DEM normal forces' part within {BAND_M:g} m of the waterline / below "
            "[kN] | Lindqvist's breaking / submersion terms without friction [kN] | DEM/Lindqvist: at the waterline / "
            "below | DEM friction part [kN] | Lindqvist's friction in the breaking / submersion terms [kN] | DEM "
            "friction / his friction in the breaking terms / in all |", "|---" * 8 + "|"]
    return rows + group_rows(out, [[name] for name in names], _parts_row, "run --all", 8)


def _parts_row(name: str, ds, end_s: float) -> str:
    sc = _scenario(ds)
    res = ice_resistance(ds)[0]
    e, _ = load_direction(ds, 0, sc)
    part = panel_normal_parts(ds, e, ds["time"].values >= res.start_s)
    below = panel_centroids(ds)[:, 2] <= -BAND_M
    band, deep = float(part[~below].sum()), float(part[below].sum())
    lq = _pick(_estimates(ds, sc), "Lindqvist")
    breaking, submersion, rub_breaking, rub_submersion = lindqvist_parts(lq, _pick(_estimates(ds, frictionless(sc)),
                                                                                   "Lindqvist"))
    rub = res.mean_N - band - deep
    return (f"| {name} | {res.mean_N / 1e3:.0f} | {band / 1e3:.0f} / {deep / 1e3:.0f} | {breaking / 1e3:.0f} / "
            f"{submersion / 1e3:.0f} | {band / breaking:.2f} / {deep / submersion:.2f} | {rub / 1e3:.0f} | "
            f"{rub_breaking / 1e3:.0f} / {rub_submersion / 1e3:.0f} | {_ratio(rub, rub_breaking)} / "
            f"{_ratio(rub, rub_breaking + rub_submersion)} |")


def _ratio(a: float, b: float) -> str:
    """a/b to two decimals, "-" where b is 0 (a formula without friction has no friction part)."""
    return f"{a / b:.2f}" if b else "-"


def placement_rows(out: Path, names) -> list[str]:
    """Where the broken ice lies along the bow (validation/ice_placement.py), one row per ship run."""
    rows = [f"| run | channel width [m] (B + 2h) | pieces within {FORE_M:g} m of the stem, per frame | under the bow "
            "[%] | afloat beside it [%] | submerged outside it (under the sheet) [%] | deeper than half the draft "
            "[%] | deepest [m] |", "|---|---|---|---|---|---|---|---|"]
    return rows + group_rows(out, [[name] for name in names], lambda name, ds, end: placement_row(
        f"{name} ({contact_kind(_scenario(ds))})", ice_placement(ds, ice_resistance(ds)[0].start_s),
        float(ds["thickness"].values[0])), "run --only crushing --all", 8)


#: the stretches of the hull behind the stem's waterline in the depth table [m]
DEPTH_STRETCH_M, DEPTH_STRETCHES = 10.0, 6


def depth_rows(out: Path, names) -> list[str]:
    """How deep the broken ice lies along the hull (validation/ice_placement.py), one row per ship run."""
    edges = DEPTH_STRETCH_M * np.arange(DEPTH_STRETCHES + 1)
    rows = ["| run | " + " | ".join(f"{a:g}-{b:g} m" for a, b in zip(edges[:-1], edges[1:])) + " |",
            "|---|" + "---|" * DEPTH_STRETCHES]
    return rows + group_rows(out, [[name] for name in names], _depth_row, "run --all", DEPTH_STRETCHES + 1)


def _depth_row(name: str, ds, end_s: float) -> str:
    sc = _scenario(ds)
    counts = depth_along_hull(ds, ice_resistance(ds)[0].start_s, DEPTH_STRETCH_M, DEPTH_STRETCHES)
    return (f"| {name} ({sc.ice.level.element_diameter_m:g} m elements, {contact_kind(sc)}) | "
            + " | ".join(" / ".join(f"{c:.0f}" for c in row) for row in counts) + " |")


def ship_resolution_rows(out: Path, groups) -> list[str]:
    """groups: the same ship with the sheet in elements of other sizes (the case first), elastic and with crushing;
    each group over its common window: the resistance and its friction part against Lindqvist, what broke and
    where the broken ice went."""
    rows = ["| h [m] | v [m/s] | elements [m] (ice-structure contact) | elements | DEM resistance [kN] (mean ± std) | "
            "of it friction [kN] | Lindqvist [kN] | DEM/Lindqvist | DEM/Lindqvist's breaking terms | mean lateral "
            "load [kN] | ice load on the flat bottom [kN] | bonds broken per metre of travel | pieces freed from the "
            "sheet (single elements), larger ones median length x width [m] | under the bow / afloat beside it / under "
            "the sheet [%] | deeper than half the draft [%] | deepest [m] |", "|---" * 16 + "|"]
    return rows + group_rows(out, groups, lambda name, ds, end: _resolution_row(ds, end), "run --all", 16)


def _resolution_row(ds, end_s: float) -> str:
    sc = _scenario(ds)
    c = cone_loads(ds, sc, end_s)  # the load along the heading
    lq = _pick(_estimates(ds, sc), "Lindqvist")
    p = ice_placement(ds, c.start_s)
    return (f"| {sc.ice.thickness_m:g} | {sc.structures[0].motion.speed_m_s:g} | {c.element_m:g} "
            f"({contact_kind(sc)}) | {c.elements} | "
            f"{c.mean / 1e3:.0f} ± {c.std / 1e3:.0f} | {(c.mean - c.normal_part) / 1e3:.0f} | "
            f"{lindqvist_cells(c.mean, lq)} | {c.lateral / 1e3:.0f} | "
            f"{bottom_load(ds, sc, c.start_s)[0] / 1e3:.0f} | {c.broken.bonds_per_m:.1f} | {piece_cell(c.broken)} | "
            f"{placement_cells(p)} |")


def contact_kind(sc) -> str:
    """The ice-structure contact of a run: "elastic" or its crushing law (contact.crushing_pressure_Pa)."""
    c = sc.contact
    if c.crushing_pressure_Pa is None:
        return "elastic"
    return f"crushing at {c.crushing_pressure_Pa / 1e6:g} MPa (A/1 m²)^{c.crushing_area_exponent:g}"


def crushing_rows(out: Path, groups) -> list[str]:
    """groups: (a run, the same with crushing at the structure ...), each group over its common window: the load
    along the heading (ship) or the drift (cone), its largest short means and its peaks, against Lindqvist or
    Croasdale."""
    rows = ["| case | ice-structure contact | mean load [kN] | largest series-interval mean [kN] | largest 0.1 s "
            "mean [kN] | mean of the peaks above mean + 1 std, 0.5 s apart [kN] | formula [kN] | mean/formula | "
            "peaks/formula | mean lateral load [kN] | dominant period (Welch) [s] | pieces freed from the sheet "
            "(single elements), larger ones median length x width [m] |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    return rows + group_rows(out, groups, _crushing_row, "run --only crushing --all", 12)


def _formula(ds, sc) -> Estimate:
    """The formula a run is checked against: Lindqvist for a ship, Croasdale for a cone."""
    est = _estimates(ds, sc)
    return _pick(est, "Lindqvist") or _pick(est, "Croasdale")


def frictionless(sc):
    """The scenario with no ice-structure friction (contact.friction_ice_structure and every structure's own)."""
    return sc.model_copy(update={
        "contact": sc.contact.model_copy(update={"friction_ice_structure": 0.0}),
        "structures": [st.model_copy(update={"friction": 0.0}) for st in sc.structures]})


def peak_cells(c: ConeLoads, formula: Estimate) -> str:
    """Table cells: the mean of the load peaks [kN] (their count), the formula [kN], and the DEM's mean and peaks over
    it."""
    return (f"{c.breaking.mean() / 1e3:.1f} ({len(c.breaking)}) | {formula.method}: {formula.value_N / 1e3:.1f} | "
            f"{c.mean / formula.value_N:.2f} | {c.breaking.mean() / formula.value_N:.2f}")


def _crushing_row(name: str, ds, end_s: float) -> str:
    sc = _scenario(ds)
    c = cone_loads(ds, sc, end_s)
    return (f"| {name} ({c.start_s:g}-{c.end_s:g} s) | {contact_kind(sc)} | {c.mean / 1e3:.1f} | "
            f"{c.max / 1e3:.1f} ({1e3 * c.max_sample_s:.0f} ms) | {c.max_slow / 1e3:.1f} | "
            f"{peak_cells(c, _formula(ds, sc))} | {c.lateral / 1e3:.0f} | {c.period_s:.2f} | {piece_cell(c.broken)} |")


def parameter_rows(out: Path, names) -> list[str]:
    """The runs `names` (a case, the same with one parameter changed, ...), each over its own steady window: the load
    along the heading (ship) or the drift (cone) and its friction part, its mean and peaks against the formula at
    the run's friction, the formula without friction, what broke, and how high the ice rode up a cone."""
    rows = ["| case | bonds' damping ratio | ice-ice friction | ice-structure friction | mean load [kN] | of it "
            "friction [kN] | mean of the peaks above mean + 1 std, 0.5 s apart [kN] | formula [kN] | mean/formula | "
            "peaks/formula | the formula without ice-structure friction [kN] | bonds broken per metre of travel or "
            "advance | ride-up height on the cone [m] (median, range) | pieces freed from the sheet (single "
            "elements), larger ones median length x width [m] |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    return rows + group_rows(out, [[name] for name in names], _parameter_row, "run --all", 14)


def _parameter_row(name: str, ds, end_s: float) -> str:
    sc = _scenario(ds)
    c = cone_loads(ds, sc, end_s)
    ride = ride_up_cell(ds, sc, c) if sc.structures[0].shape.kind == "cone" else "-"
    return (f"| {name} ({c.start_s:g}-{c.end_s:g} s) | {sc.ice.bonds.damping_ratio:g} | "
            f"{sc.contact.friction_ice_ice:g} | {sc.contact.friction_ice_structure:g} | {c.mean / 1e3:.1f} | "
            f"{(c.mean - c.normal_part) / 1e3:.1f} | {peak_cells(c, _formula(ds, sc))} | "
            f"{_formula(ds, frictionless(sc)).value_N / 1e3:.1f} | {c.broken.bonds_per_m:.1f} | {ride} | "
            f"{piece_cell(c.broken)} |")


def ride_up_cell(ds, sc, c: ConeLoads) -> str:
    """'median (min-max)' of the frames' ride-up heights over the window of c [m]."""
    heights = ride_up_heights(ds, sc, c.start_s, c.end_s)
    return f"{np.nanmedian(heights):.2f} ({np.nanmin(heights):.2f}-{np.nanmax(heights):.2f})"


def heave_note(out: Path, names) -> str:
    """A line saying which heave added mass these runs gave the sheet."""
    paths = [out / name / "results.nc" for name in names if (out / name / "results.nc").exists()]
    kinds = set()
    for path in paths:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            kinds.add(heave_kind(ds))
    if not kinds:
        return ""
    if len(kinds) > 1:
        what = "with different heave added masses: " + ", ".join(sorted(k or "none" for k in kinds))
    else:
        kind = kinds.pop()
        what = f"with the sheet's heave added mass, {kind}" if kind else "without the sheet's heave added mass"
    return f"- all runs above {what} (docs/physics.md §6.7)"


def write_table(out: Path, target: Path, thickness, speed, cone_run, cone_runs, local_pairs, check_pairs, bow_runs,
                blunt_runs, travel_runs, ship_runs, crushing_groups, parameter_runs, parts_runs) -> None:
    """cone_run: the cone case; cone_runs: the cone with its element sizes, all without the heave added mass;
    local_pairs: (run with each element's local heave added mass, the case); check_pairs: (run, the same with one
    thing changed); bow_runs: the h = 1 m, 2 m/s ship, then other bows;
    blunt_runs: the h = 1 m ship with the default hull and then with the blunt bow, at other speeds and elements;
    travel_runs: a ship, then the same over a longer travel, for each hull and element size;
    ship_runs: (a ship, then with other element sizes), elastic and with crushing, for each ship checked;
    crushing_groups: (run, the same with crushing at the structure, ...); parameter_runs: (run, the same with one
    parameter changed, ...); parts_runs: the ships whose resistance is split into parts."""
    head = target.read_text().split("<!-- results -->")[0] if target.exists() else "# Validation\n\n"
    body = ["<!-- results -->", "", "### Icebreaker in level ice", "", *ship_table(out, thickness, speed), "",
            heave_note(out, [f"ship_h{h:g}_v{v:g}" for h in thickness for v in speed]), "",
            "### Upward-breaking cone in drifting level ice (h = 0.3 m)", "", *cone_rows(out, cone_run),
            heave_note(out, [cone_run]), "",
            "### The cone with other element sizes", "", *resolution_rows(out, cone_runs), "",
            heave_note(out, cone_runs), "",
            "### The water under the sheet coupled, against each element's own added mass", "",
            "The ships at h = 1 m and the cone with each element's local heave added mass (`hydro.sheet_heave_model = "
            "\"local\"`, the model of the passes before the sixteenth), then with the water coupled under the whole "
            "sheet (the default, docs/physics.md §6.7); each pair over the window of the shorter run.", "",
            *check_rows(out, local_pairs), "",
            "### The water under the sheet, the sheet at sea ice's modulus, and the water flowing round the structure",
            "", "Each pair over the window of the shorter run: the heave added mass first (each case without it and "
            "with it, then with the open water's value and the rigid lid's), then the other checks, all without it. "
            "Runs before the sixteenth pass had each element's local heave added mass (docs/physics.md §6.7).",
            "", *check_rows(out, check_pairs), "",
            "### The hull's bow", "", "The ship at h = 1 m, 2 m/s; the same sheet, speed and window.", "",
            *bow_rows(out, bow_runs), "",
            "### The blunt bow", "",
            "The ship at h = 1 m with the default hull and with the bow check's blunt bow (the waterline's half-angle "
            "at the stem 60 deg instead of 30), both with the heave added mass like the main runs, at 2 and 3 m/s "
            "with elements of 2h and h; each run over its own window.", "",
            *bow_rows(out, blunt_runs), "",
            "### The resistance over a longer run", "",
            f"The ship at h = 1 m, 3 m/s with the default hull and with the blunt bow, each over {TRAVEL_M:g} m of "
            "travel (as in the tables above) and over a longer one, the sheet lengthened with it; the resistance over "
            f"the last {WINDOW_M:g} m of each.", "",
            *bow_rows(out, travel_runs), "",
            "### The icebreaker with other element sizes", "",
            "The ship at h = 1 m, 2 m/s with the sheet in elements of 2h (the case), 4h and h, at h = 1 m, 3 m/s "
            "with 2h and h, and at h = 0.5 m, 2 m/s with 2h and 4h; elastic and with crushing at the structure "
            "(2 MPa, constant); each group over its common window.",
            "", *ship_resolution_rows(out, ship_runs), "",
            "### The resistance in parts", "",
            "The ships at h = 1 m: the DEM's resistance in the part that the hull's normal forces carry within "
            f"{BAND_M:g} m of the waterline, where the sheet breaks, and below it, where the broken ice has been "
            "pushed down, and the rest, which is friction; against Lindqvist's formula in the same parts, his "
            "breaking and submersion terms without friction (the formula at zero ice-hull friction) and what the "
            "friction adds to each. Each run over its own steady window. The split is approximate: some of the "
            "work of pushing the ice down is done within the band (about BAND/T, a quarter, of his submersion term "
            "without friction), and friction raises the normal forces too (compare the friction runs).", "",
            *parts_rows(out, parts_runs), "",
            "### How deep the broken ice lies along the hull", "",
            "The ships at h = 1 m of the table above, and the bow check's default hull and 45 deg flare: the plan "
            "area of the broken ice [m²] "
            f"(pi d²/4 per element), a mean over the frames of the steady window, in each {DEPTH_STRETCH_M:g} m of the "
            "hull behind the stem (validation/ice_placement.py), at any distance from the centre line: near the "
            "surface (centre above -1.5 h) / submerged to half the draft / deeper (the keel is at 9 m). The hull is "
            "22.6 m wide; the waterline's "
            "breadth is 10, 16, 20 and 22 m at 10, 20, 30 and 40 m behind the stem.", "",
            *depth_rows(out, [name for names in ship_runs for name in names if name.startswith("ship_h1_")]
                        + [name for name in bow_runs if name.endswith(("_noheave", "_flare45"))]), "",
            "### The icebreaker with crushing at the structure", "",
            "The ships of the first table with crushing at the ice-structure contact at the ice's compressive "
            "strength, 2 MPa, constant (`..._crush`; docs/physics.md §11.4).", "",
            *ship_table(out, thickness, speed, "_crush", "run --only crushing --all"), "",
            "### Where the broken ice lies along the bow", "",
            "Over the frames of the steady window (validation/ice_placement.py): the channel's width between the "
            "sheet's inner edges, and the pieces within "
            f"{FORE_M:g} m of the stem by place: inside the waterline's half breadth (under the bow's underwater "
            "surface), outside it afloat, outside it submerged (under the intact sheet at the channel's edge).", "",
            *placement_rows(out, [f"ship_h{h:g}_v{v:g}{s}" for s in ("", "_crush") for h in thickness
                                  for v in speed]), "",
            "### Crushing at the ice-structure contact", "",
            "Each case of the tables above with the elastic contact, as run with its crushing runs (`run --only "
            "crushing` writes it into the main run's folder), then with crushing at the structure (docs/physics.md "
            "§11.4), over the window of the shorter run.", "",
            *crushing_rows(out, crushing_groups), "",
            "### The bonds' damping and the friction", "",
            "The ship at h = 1 m, 2 m/s and the cone with their bonds' damping ratio (`ice.bonds.damping_ratio`, "
            "every mode) at the default 0.1 and higher, with the ice-ice friction (`contact.friction_ice_ice`) at 0.5 "
            "instead of 0.2, and with the ice-structure friction (`contact.friction_ice_structure`) at 0.2 and 0 "
            "instead of 0.1, each run over its own steady window (they are as long as their case). The friction part "
            "of the load is the load less what the panels' normal forces carry; the formula is taken at the run's "
            "ice-structure friction and without it. The ride-up height is the highest point of the ice on the cone's "
            "face in each frame (validation/ride_up.py).", "",
            *parameter_rows(out, parameter_runs), ""]
    target.write_text(head + "\n".join(body))
    print(f"wrote {target}")
