"""Validation runs in level ice: the default icebreaker against Lindqvist (1989) and Riska et al. (1997),
and an upward-breaking cone against ISO 19906 (Croasdale) and Ralston (1977).

    python validation/level_ice.py run [--jobs 2] [--only ship|cone|crushing] [--all]   # about 50 min on 2 cores
    python validation/level_ice.py table                               # docs/validation.md from the results

Ship: a sheet from the ice edge at x = 80 m (the bow's waterline is at 78.7 m) for 75 m, reaching
B/2 + 2.5 l to each side of the hull (l = the sheet's characteristic length; its sides and far end held);
thickness h = 0.5, 0.8, 1.0 m with elements of 2h; speeds
1, 2, 3 m/s; each run covers 65 m of travel and the resistance is the mean over the last 20 m (a 190 m
run at h = 1 m, 2 m/s levels off after 50 m: the broken ice reaches the bow shoulders, and none stays
under the flat bottom). h = 0.5 m at 1 m/s (about 70 min on one core) runs only with --all.
Cone: 4 m at the waterline, 60 deg, in a sheet 0.3 m thick (elements 0.6 m), 17.4 m x 20 m, driven at 0.5 m/s by its
held rear and side edges for 30 s. --all adds the cone with 1.2 and 0.3 m elements; the modulus check: the h = 1 m,
2 m/s ship and the cone with their sheets' bonds at sea ice's 5 GPa instead of the contact modulus (0.5 GPa); the flow
check: the ships at h = 1 and 0.8 m, 2 m/s, and the cone, with the water flowing round the structure
(hydro.structure_flow); and the bow check: the h = 1 m, 2 m/s ship with no flare, with 45 deg of flare, with U-shaped
sections below the flare (keel_entrance_angle_deg = 65), with its stem raked at 20 and 35 deg, and with its waterline's
half-angle at the stem 45 and 60 deg (entrance_angle_deg), the latter also with 45 deg of flare; the blunt-bow check:
the h = 1 m ship with that 60 deg bow, with the heave added mass, at 2 and 3 m/s with elements of 2h and h; the travel
check: the h = 1 m, 3 m/s ship, default and blunt, over 145 m with elements of 2h and 115 m with h (named
..._x<travel>); the ship's resolution check: the h = 1 m, 2 m/s ship with elements of 4h and h (4 and 1 m; the latter
about 1 h on one core), the h = 1 m, 3 m/s ship with elements of h, and the h = 0.5 m, 2 m/s ship with elements of 4h
(2 m). The main runs have the sheet's heave added mass (hydro.sheet_heave_added_mass) with the water coupled under
the whole sheet (sheet_heave_model = "coupled"); --all repeats the two 2 m/s ships of the flow check and the cone with
each element's local heave added mass at the open water's value (named ..._openwater), and the local check (also alone
with --only local) the h = 1 m ships and the cone with the local model at the rigid lid's value (named ..._local); the
other checks, the cone's other element sizes among them, run without it, each against
its case without it (named ..._noheave). The parameter check (with --all): the h = 1 m, 2 m/s ship and the cone with
their bonds' damping ratio at 0.5 and 1 (..._bd<zeta>), the ice-ice friction at 0.5 (..._mui0.5) and the ice-structure
friction at 0.2 and 0 (..._mu0.2, ..._mu0), with the heave added mass, against the main runs. The crushing check (with
--all, or alone with --only crushing and the cases it is checked against, about 3 h on 2 cores): every ship of the main
set and the cone with crushing at the structure at the ice's compressive strength, constant (..._crush) and, for the
cone, falling as A^-0.5 (..._crush_pa)."""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import subprocess
import sys
from pathlib import Path

import numpy as np
import tomli_w

from ilss.empirical import characteristic_length

ROOT = Path(__file__).resolve().parent
OUT = ROOT / "out"
THICKNESS = (0.5, 0.8, 1.0)
SPEED = (1.0, 2.0, 3.0)
TRAVEL_M, WINDOW_M = 65.0, 20.0
#: left out unless --all: (h, v) of the costliest case
COSTLY = {(0.5, 1.0)}
#: the cone's element sizes [m]: 2h (the case), then 4h and h (a resolution check, only with --all)
CONE_ELEMENTS = (0.6, 1.2, 0.3)
#: a coarser buoyancy integration than the default (the elements are small and many)
HYDRO = {"rings": 2, "rim_rings": 1, "sectors": 10, "sheet_heave_added_mass": True}
#: the default hull's half beam [m] and the sheet's modulus (the default contact modulus) [Pa]
HALF_BEAM_M, MODULUS_PA = 11.3, 5e8
#: the ship's resolution check (only with --all): (h, v) -> the element sizes [m], the case's (2h) first: the
#: h = 1 m, 2 m/s ship with elements of 4h and h (about 1 min and 1 h on one core), the h = 1 m, 3 m/s ship with
#: elements of h, and the h = 0.5 m, 2 m/s ship with elements of 4h (whether its shoulder jam comes with its 1 m
#: elements). Elements of h are the finest a sheet of dilated disks can have: at d = h each is a sphere.
SHIP_ELEMENTS = {(1.0, 2.0): (2.0, 4.0, 1.0), (1.0, 3.0): (2.0, 1.0), (0.5, 2.0): (1.0, 2.0)}
#: the modulus check (only with --all): the ship at h = 1 m, 2 m/s and the cone, their sheets at sea ice's 5 GPa
STIFF_PA, STIFF_SHIP = 5e9, (1.0, 2.0)
#: the flow check (only with --all): these ships (h, v) and the cone with the water flowing round the structure
FLOW_SHIPS = ((1.0, 2.0), (0.8, 2.0))
#: the bow check (only with --all): the h = 1 m, 2 m/s ship with its hull's bow changed (name suffix: shape keys)
BOW_CHECK = {"flare0": {"flare_deg": 0.0}, "flare45": {"flare_deg": 45.0}, "keel65": {"keel_entrance_angle_deg": 65.0},
             "stem20": {"stem_angle_deg": 20.0}, "stem35": {"stem_angle_deg": 35.0},
             "ent45": {"entrance_angle_deg": 45.0}, "ent60": {"entrance_angle_deg": 60.0},
             "ent60f45": {"entrance_angle_deg": 60.0, "flare_deg": 45.0}}
#: the blunt-bow check (only with --all): the h = 1 m ship with the bow check's blunt bow (ent60), with the heave added
#: mass like the main runs, at these (speed [m/s], element size [m]), each beside the default hull at the same speed and
#: element size
BLUNT_BOW, BLUNT_RUNS = BOW_CHECK["ent60"], ((2.0, 2.0), (3.0, 2.0), (2.0, 1.0), (3.0, 1.0))
#: the travel check (only with --all): the h = 1 m, 3 m/s ship, with the default hull and the blunt bow, over a longer
#: travel than TRAVEL_M (element size [m], travel [m]); 17 min on one core with elements of 2h, about 1 h with h
TRAVEL_CHECK = ((2.0, 145.0), (1.0, 115.0))
#: the parameter check (only with --all): the h = 1 m, 2 m/s ship and the cone, with the heave added mass like the
#: main runs they are checked against, each with one parameter changed; name suffix -> (section, key, value):
#: the bonds' damping ratio (default 0.1: whether the sheet breaks into single elements because the energy a failing
#: bond releases is not dissipated), the ice-ice friction (default 0.2: whether the broken ice clears too easily) and
#: the ice-structure friction (default 0.1; the formulas take it too)
PARAMETER_CHECK = {"bd0.5": ("ice.bonds", "damping_ratio", 0.5), "bd1": ("ice.bonds", "damping_ratio", 1.0),
                   "mui0.5": ("contact", "friction_ice_ice", 0.5),
                   "mu0.2": ("contact", "friction_ice_structure", 0.2),
                   "mu0": ("contact", "friction_ice_structure", 0.0)}
#: the crushing check (with --all or --only crushing): the main set's ships and the cone with crushing at the
#: structure, the pressure at 1 m^2 the ice's compressive strength (2 MPa); CRUSHING: name suffix -> pressure-area
#: exponent (the ships take "crush" only)
CRUSHING = {"crush": 0.0, "crush_pa": -0.5}


def sheet_half_width(h: float, modulus_Pa: float = MODULUS_PA) -> float:
    """B/2 + 2.5 l, rounded up to 1 m [m]: beyond about 2.5 l = 2.5 (E h^3/(12 (1 - nu^2) rho_w g))^(1/4) the hull's
    load no longer bends the sheet, so the held side edges do not clamp the ice the hull breaks."""
    l = characteristic_length(h, modulus_Pa)
    return float(np.ceil(HALF_BEAM_M + 2.5 * l))


def _stiff(case: dict, modulus_Pa: float) -> dict:
    """The case with its sheet (bonds) at modulus_Pa instead of the contact modulus, named ..._E<GPa>."""
    if modulus_Pa != MODULUS_PA:
        case["name"] += f"_E{modulus_Pa / 1e9:g}"
        case["ice"]["material"]["youngs_modulus_Pa"] = modulus_Pa
    return case


def _flowing(case: dict, flow: bool) -> dict:
    """The case with the water flowing round the structure (hydro.structure_flow), named ..._flow."""
    if flow:
        case["name"] += "_flow"
        case["hydro"] = {**case["hydro"], "structure_flow": True}
    return case


def _heaving(case: dict, heave: bool, plain: bool, surface: str = "ice", model: str = "coupled") -> dict:
    """The case with or without the sheet's heave added mass (hydro.sheet_heave_model: the water coupled under the
    whole sheet, the default, or each element's local added mass, which the open water's value takes); a plain case
    without it is named ..._noheave, one with the local model ..._local, and with the open water's (half) value of
    it ..._openwater."""
    model = "local" if surface == "open_water" else model
    case["hydro"] = {**case["hydro"], "sheet_heave_added_mass": heave, "sheet_heave_surface": surface,
                     "sheet_heave_model": model}
    if plain and not heave:
        case["name"] += "_noheave"
    elif heave and surface == "open_water":
        case["name"] += "_openwater"
    elif heave and model == "local":
        case["name"] += "_local"
    return case


def crushing_case(case: dict, law: str) -> dict:
    """The case with crushing at the structure (contact.crushing_pressure_Pa = the ice's compressive strength,
    pressure-area exponent CRUSHING[law]), named ..._<law>."""
    case["name"] += f"_{law}"
    case["contact"] = {"crushing_pressure_Pa": case["ice"]["material"]["compressive_strength_Pa"],
                       "crushing_area_exponent": CRUSHING[law]}
    return case


def varied_case(case: dict, suffix: str) -> dict:
    """The case with the parameter of PARAMETER_CHECK[suffix] changed, named ..._<suffix>."""
    section, key, value = PARAMETER_CHECK[suffix]
    case["name"] += f"_{suffix}"
    table = case
    for part in section.split("."):
        table = table.setdefault(part, {})
    table[key] = value
    return case


def bow_case(suffix: str) -> dict:
    """The h = 1 m, 2 m/s ship (without the heave added mass, like the other checks) with the bow of
    BOW_CHECK[suffix], named ship_h1_v2_<suffix>."""
    case = ship_case(1.0, 2.0, heave=False)
    case["name"] = f"ship_h1_v2_{suffix}"
    case["structures"][0]["shape"].update(BOW_CHECK[suffix])
    return case


def blunt_case(v: float, element_m: float, travel_m: float = TRAVEL_M) -> dict:
    """The h = 1 m ship at v with elements element_m wide and the hull's bow BLUNT_BOW, named ..._blunt."""
    case = ship_case(1.0, v, element_m=element_m, travel_m=travel_m)
    case["name"] += "_blunt"
    case["structures"][0]["shape"].update(BLUNT_BOW)
    return case


def ship_case(h: float, v: float, modulus_Pa: float = MODULUS_PA, flow: bool = False, heave: bool = True,
              surface: str = "ice", element_m: float | None = None, travel_m: float = TRAVEL_M,
              model: str = "coupled") -> dict:
    """The icebreaker at v in a sheet h thick with elements element_m wide (default 2 h; another size is named
    ..._d<element_m>), over travel_m of travel (the sheet 10 m longer; another travel is named ..._x<travel_m>)."""
    half = sheet_half_width(h, modulus_Pa)
    element_m = element_m or 2 * h
    return _heaving(_flowing(_stiff({
        "name": f"ship_h{h:g}_v{v:g}" + ("" if element_m == 2 * h else f"_d{element_m:g}")
                + ("" if travel_m == TRAVEL_M else f"_x{travel_m:g}"), "seed": 1,
        "domain": {"x_min": -100.0, "x_max": 100.0 + travel_m, "y_min": -half - 5, "y_max": half + 5, "z_min": -12.0,
                   "z_max": 6.0, "periodic_x": False, "periodic_y": False},
        "ice": {"field": "level", "thickness_m": h,
                "region": {"x_min": 80.0, "x_max": 80.0 + travel_m + 10.0, "y_min": -half, "y_max": half},
                "level": {"element_diameter_m": element_m, "fixed_edges": ["x_max", "y_min", "y_max"]},
                "material": {"flexural_strength_Pa": 0.5e6, "compressive_strength_Pa": 2.0e6}},
        "hydro": HYDRO,
        "structures": [{"name": "icebreaker", "shape": {"kind": "icebreaker"},
                        "motion": {"kind": "constant", "speed_m_s": v}}],
        "loads": {"steady_start_s": (travel_m - WINDOW_M) / v},
        "time": {"duration_s": travel_m / v},
        "output": {"frame_interval_s": 5.0 / v, "series_interval_s": 0.05},
    }, modulus_Pa), flow), heave, modulus_Pa == MODULUS_PA and not flow, surface, model)


def cone_case(element_m: float = 0.6, modulus_Pa: float = MODULUS_PA, flow: bool = False,
              heave: bool = True, surface: str = "ice", model: str = "coupled") -> dict:
    """The cone in 0.3 m ice with elements element_m wide: 30 s with 0.6 m elements (2 h) at the contact modulus in
    still water, 20 s otherwise (the time step falls with the element size and the modulus: about 30 min on one
    core with 0.3 m elements, 20 min at 5 GPa)."""
    base = (element_m, modulus_Pa, flow) == (0.6, MODULUS_PA, False)
    return _heaving(_flowing(_stiff({
        "name": "cone_h0.3" if element_m == 0.6 else f"cone_h0.3_d{element_m:g}", "seed": 1,
        "domain": {"x_min": -30.0, "x_max": 30.0, "y_min": -14.0, "y_max": 14.0, "z_min": -8.0, "z_max": 8.0,
                   "periodic_x": False, "periodic_y": False},
        "ice": {"field": "level", "thickness_m": 0.3, "drift_m_s": [0.5, 0.0, 0.0],
                "region": {"x_min": -20.0, "x_max": -2.6, "y_min": -10.0, "y_max": 10.0},
                "level": {"element_diameter_m": element_m, "fixed_edges": ["x_min", "y_min", "y_max"]},
                "material": {"flexural_strength_Pa": 0.5e6, "compressive_strength_Pa": 2.0e6}},
        "water": {"current_m_s": [0.5, 0.0, 0.0]},
        "hydro": HYDRO,
        "structures": [{"name": "cone", "shape": {"kind": "cone", "waterline_diameter_m": 4.0, "slope_deg": 60.0,
                                                  "upward": True}}],
        "loads": {"steady_start_s": 8.0},
        "time": {"duration_s": 30.0 if base else 20.0},
        "output": {"frame_interval_s": 1.0, "series_interval_s": 0.02},
    }, modulus_Pa), flow), heave, base, surface, model)


def main_ships(everything: bool = True) -> list[tuple[float, float]]:
    """(h, v) of the main set's ships, the costliest only if everything."""
    return [(h, v) for h in THICKNESS for v in SPEED if everything or (h, v) not in COSTLY]


#: the local check (with --all, or alone with --only local): these ships (h, v) and the cone with the sheet's local
#: heave added mass (hydro.sheet_heave_model = "local", the model of the passes before the sixteenth) instead of the
#: water coupled under the whole sheet
LOCAL_SHIPS = ((1.0, 1.0), (1.0, 2.0), (1.0, 3.0))


def local_cases() -> list[dict]:
    """The local check's runs (LOCAL_SHIPS and the cone), named ..._local."""
    return [ship_case(h, v, model="local") for h, v in LOCAL_SHIPS] + [cone_case(model="local")]


def cases(only: str | None = None, everything: bool = False) -> dict[str, dict]:
    if only == "local":
        return {c["name"]: c for c in local_cases()}
    if only == "crushing":  # the crushing check and the cases it is checked against
        plain = ([ship_case(h, v) for h, v in main_ships(everything)] + [cone_case()]
                 + (resolution_ships() if everything else []))
        return {c["name"]: c for c in plain + crushing_cases(everything)}
    out = {}
    if only in (None, "ship"):
        out.update({c["name"]: c for c in (ship_case(h, v) for h, v in main_ships(everything))})
        if everything:
            out.update({c["name"]: c for c in [ship_case(h, v, heave=False) for h, v in FLOW_SHIPS]
                        + [ship_case(h, v, surface="open_water") for h, v in FLOW_SHIPS]
                        + [ship_case(*STIFF_SHIP, STIFF_PA, heave=False)]
                        + [ship_case(h, v, flow=True, heave=False) for h, v in FLOW_SHIPS]
                        + [bow_case(k) for k in BOW_CHECK] + resolution_ships()
                        + [blunt_case(v, d) for v, d in BLUNT_RUNS]
                        + [longer for _, longer in travel_pairs()]
                        + [varied_case(ship_case(1.0, 2.0), k) for k in PARAMETER_CHECK]})
    if only in (None, "cone"):
        out["cone_h0.3"] = cone_case()
        if everything:
            out.update({c["name"]: c for c in [cone_case(d, heave=False) for d in CONE_ELEMENTS]
                        + [cone_case(0.6, STIFF_PA, heave=False), cone_case(flow=True, heave=False),
                           cone_case(surface="open_water")]
                        + [varied_case(cone_case(), k) for k in PARAMETER_CHECK]})
    if everything:
        out.update({c["name"]: c for c in crushing_cases() + local_cases() if c["name"].startswith(only or "")})
    return out


def resolution_ships() -> list[dict]:
    """The ship's resolution check: the ships of SHIP_ELEMENTS with their element sizes other than the case's."""
    return [ship_case(h, v, element_m=d) for (h, v), sizes in SHIP_ELEMENTS.items() for d in sizes[1:]]


def crushing_cases(everything: bool = True) -> list[dict]:
    """The crushing check: the main set's ships (and, if everything, the resolution check's) with the pressure
    constant, the cone with each law."""
    ships = [ship_case(h, v) for h, v in main_ships(everything)] + (resolution_ships() if everything else [])
    return [crushing_case(c, "crush") for c in ships] + [crushing_case(cone_case(), law) for law in CRUSHING]


def check_pairs() -> list[tuple[str, str]]:
    """(a case, the same with one thing changed): the heave added mass, its open-water value against the rigid
    lid's, then (all without it) the sheet at sea ice's modulus and the water flowing round the structure."""
    ship, cone = ship_case(*STIFF_SHIP, heave=False)["name"], cone_case(heave=False)["name"]
    return ([(ship_case(h, v, heave=False)["name"], ship_case(h, v)["name"]) for h, v in FLOW_SHIPS]
            + [(cone, cone_case()["name"])]
            + [(ship_case(h, v, surface="open_water")["name"], ship_case(h, v)["name"]) for h, v in FLOW_SHIPS]
            + [(cone_case(surface="open_water")["name"], cone_case()["name"]),
               (ship, ship_case(*STIFF_SHIP, STIFF_PA, heave=False)["name"]),
               (cone, cone_case(0.6, STIFF_PA, heave=False)["name"])]
            + [(ship_case(h, v, heave=False)["name"], ship_case(h, v, flow=True, heave=False)["name"])
               for h, v in FLOW_SHIPS]
            + [(cone, cone_case(flow=True, heave=False)["name"])])


def parameter_runs() -> list[str]:
    """The h = 1 m, 2 m/s ship, the same with each PARAMETER_CHECK, and the same for the cone (runs as long as their
    case)."""
    return [name for case in (lambda: ship_case(1.0, 2.0), cone_case)
            for name in [case()["name"]] + [varied_case(case(), k)["name"] for k in PARAMETER_CHECK]]


def bow_runs() -> list[str]:
    """The bow check's runs after the default hull's (all without the heave added mass)."""
    return [ship_case(1.0, 2.0, heave=False)["name"]] + [bow_case(k)["name"] for k in BOW_CHECK]


def blunt_runs() -> list[str]:
    """The default hull's run, then the same with the blunt bow, for each of BLUNT_RUNS."""
    return [name for v, d in BLUNT_RUNS for name in (ship_case(1.0, v, element_m=d)["name"], blunt_case(v, d)["name"])]


def travel_pairs() -> list[tuple[dict, dict]]:
    """For each of TRAVEL_CHECK and each hull (the default, then the blunt bow): (the case over TRAVEL_M, the same
    over the longer travel)."""
    return [pair for d, x in TRAVEL_CHECK
            for pair in ((ship_case(1.0, 3.0, element_m=d), ship_case(1.0, 3.0, element_m=d, travel_m=x)),
                         (blunt_case(3.0, d), blunt_case(3.0, d, x)))]


def travel_runs() -> list[str]:
    """The names of travel_pairs(), in order."""
    return [case["name"] for pair in travel_pairs() for case in pair]


def parts_runs() -> list[str]:
    """The h = 1 m ships whose resistance the table splits into parts: the resolution check's elastic runs, the
    parameter check's frictions (ice-ice and ice-structure), the bow check, the blunt bow's runs and the travel
    check's longer runs."""
    sizes = [ship_case(h, v, element_m=d)["name"] for (h, v), ds in SHIP_ELEMENTS.items() if h == 1.0 for d in ds]
    return (sizes + [varied_case(ship_case(1.0, 2.0), k)["name"] for k in PARAMETER_CHECK if k.startswith("mu")]
            + bow_runs() + [blunt_case(v, d)["name"] for v, d in BLUNT_RUNS]
            + [longer["name"] for _, longer in travel_pairs()])


def crushing_groups() -> list[list[str]]:
    """[a case, the same with each crushing law it has in crushing_cases()]."""
    groups: dict[str, list[str]] = {}
    for case in crushing_cases():
        base = case["name"].rsplit("_crush", 1)[0]
        groups.setdefault(base, [base]).append(case["name"])
    return list(groups.values())


def _run_one(name: str, scenario: dict) -> tuple[str, int, str]:
    folder = OUT / name
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "scenario.toml").write_text(tomli_w.dumps(scenario))
    res = subprocess.run([sys.executable, "-m", "ilss.cli", "run", str(folder / "scenario.toml"), "-o", str(folder),
                          "-q", "--threads", "1", "--overwrite"], capture_output=True, text=True)
    return name, res.returncode, res.stderr[-2000:]


def run(jobs: int, only: str | None, everything: bool) -> None:
    todo = cases(only, everything)
    # the costliest first (thin ice, slow ship), so the pool stays busy
    order = sorted(todo, key=lambda n: -todo[n]["time"]["duration_s"] / todo[n]["ice"]["thickness_m"] ** 3)
    with cf.ProcessPoolExecutor(jobs) as pool:
        for name, rc, err in pool.map(_run_one, order, [todo[n] for n in order]):
            print(f"{name}: {'done' if rc == 0 else 'FAILED ' + err}", flush=True)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run")
    r.add_argument("--jobs", type=int, default=2)
    r.add_argument("--only", choices=["ship", "cone", "crushing", "local"],
                   help="the ships, the cone, the crushing check with the cases it is checked against, or the local "
                        "check (three ships and the cone with each element's local heave added mass)")
    r.add_argument("--all", action="store_true",
                   help="also the costliest ship case (h = 0.5 m at 1 m/s), the cone with 0.3 and 1.2 m elements, the "
                        "modulus check (the h = 1 m, 2 m/s ship and the cone with their sheets at 5 GPa), the flow "
                        "check (two ships and the cone with the water flowing round them), the bow check (the h = 1 m, "
                        "2 m/s ship with other bows), the blunt-bow check (the h = 1 m ship with the 60 deg bow at 2 "
                        "and 3 m/s, elements of 2h and h), the travel check (the h = 1 m, 3 m/s ship, default and "
                        "blunt, over 145 m with elements of 2h and 115 m with h) and the ship's resolution check (that "
                        "ship with elements of 4h and h, at 3 m/s with h, the h = 0.5 m one with 4h); and the heave "
                        "check (the two 2 m/s ships and the cone without the sheet's heave added mass and with the open"
                        " water's value of it); the parameter check (the h = 1 m, 2 m/s ship and the cone with other "
                        "bond damping ratios and frictions); and the crushing check (every ship and the cone, crushing "
                        "at the structure)")
    sub.add_parser("table")
    args = ap.parse_args(argv)
    if args.command == "run":
        run(args.jobs, args.only, args.all)
    else:
        from validation_table import write_table

        write_table(OUT, ROOT.parent / "docs" / "validation.md", THICKNESS, SPEED, cone_case()["name"],
                    [cone_case(d, heave=False)["name"] for d in CONE_ELEMENTS],
                    [(local["name"], local["name"].removesuffix("_local")) for local in local_cases()], check_pairs(),
                    bow_runs(), blunt_runs(), travel_runs(),
                    [[ship_case(h, v, element_m=d)["name"] + suffix for d in sizes]
                     for (h, v), sizes in SHIP_ELEMENTS.items() for suffix in ("", "_crush")], crushing_groups(),
                    parameter_runs(), parts_runs())


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
