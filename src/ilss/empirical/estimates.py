"""The design formulas applied to a scenario: inputs taken from it, the ``ilss formulas`` table, the report rows.

Inputs: h (the floes' mean thickness where it varies), sigma_f, sigma_c, E, nu and rho_i from
ilss.material.ice_properties (the scenario's [ice.material]); rho_w, g; mu = the structure's friction (default
contact.friction_ice_structure); mu_i = contact.friction_ice_ice. Speed: through the ice, |u - v_ice . e| for a
moving structure (u its speed along its heading e: measured over the steady window where a run gives it, else the
constant speed, a speed table's mean over the steady window, or a self-propelled ship's initial speed), |v_ice| for a
fixed one; v_ice is the ice's horizontal velocity over the ground, ice.drift_m_s, or where the ice starts at rest
water.current_m_s, which carries it (Scenario.ice_velocity_h). Methods by shape kind:

- icebreaker, file (ship hulls): Lindqvist and Riska. The icebreaker's L, B, T and angles are its
  shape parameters; a file hull's are measured on its mesh (ilss.empirical.hull), and so are L_bow and
  L_par for both (the icebreaker's mesh values are shown as a check).
- pile: ISO 19906 crushing (C_R of temperate regions, 1.8 MPa) and Korzhavin (I = 2.5, m = 0.9, k = 0.45).
- multi_leg: the same per leg, times the number of legs (every leg in undisturbed ice: an upper bound).
- cone: Croasdale (ISO 19906), Ralston, and the elastic plate's first crack and crack along the edge
  under a line load over D, times xi (ilss.empirical.cones.elastic_plate_cone_load). alpha = slope; D = the
  diameter at the water line of the cone as placed, at body height z_b = -position_m[2] (the shape's
  waterline_diameter_m is D_0 at z_b = 0): D = D_0 - 2 s z_b / tan(alpha), s = 1 upward-breaking, -1 downward.
  The ice rides up (down, for a downward-breaking cone, with the buoyancy rho_w - rho_i as its weight) to the end
  of the conical part, z_b = s H/2 (H = cone_height_m): rubble height h_r = H/2 - s z_b and top diameter D_T =
  D - 2 h_r / tan(alpha) = D_0 - H / tan(alpha); rubble porosity 0.3, rubble angle min(45 deg, alpha - 5 deg),
  rubble friction angle = rubble angle, no cohesion (ILSS-DEM choices: the scenario has no rubble inputs).
- plate, tank: no formula.

A cone whose sloping face (-H/2 < z_b < H/2), or a pile or legs whose length (bottom_z_m < z_b < top_z_m), the
water line misses get no formula, with the reason.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np

from ..hullforms import icebreaker_waterline_length
from ..mesh import TriMesh
from ..scenario import Scenario, Structure
from ..structures import heading_vector
from .common import Estimate
from .cones import croasdale_load, elastic_plate_cone_load, ralston_load
from .hull import HullParameters, hull_parameters
from .piles import ISO_REFERENCE_STRENGTH_PA, iso19906_crushing, korzhavin_load
from .ships import lindqvist_resistance, riska_resistance

ISO_REGION = "temperate"
RUBBLE_POROSITY = 0.3
RUBBLE_ANGLE_DEG = 45.0
_NO_FORMULA = {"plate": "no design formula for an inclined plate", "tank": "no design formula for tank walls"}
_SHIPS = ("icebreaker", "file")
#: what a kind's formulas give: a ship's mean ice resistance, a structure's peak of the load cycle
_GIVES = {"icebreaker": "mean resistance", "file": "mean resistance", "cone": "breaking load (peak)",
          "pile": "crushing load (peak)", "multi_leg": "crushing load (peak)"}
Calls = list[tuple[str, Callable[[], Estimate]]]  # (method, the formula with the structure's inputs)


@dataclass(frozen=True)
class StructureEstimates:
    """The design-formula loads of one structure, the inputs they used, and the methods that could not run."""

    name: str
    kind: str
    inputs: Mapping[str, str]  # symbol -> value with its unit, as shown
    estimates: tuple[Estimate, ...] = ()
    failed: tuple[tuple[str, str], ...] = ()  # (method, why it could not be evaluated)
    note: str = ""  # why there is no method at all

    def __post_init__(self):
        object.__setattr__(self, "inputs", MappingProxyType(dict(self.inputs)))


@dataclass(frozen=True)
class _Ice:
    """Ice, water and gravity inputs shared by every structure of a scenario [SI]."""

    h: float
    sigma_f: float
    sigma_c: float
    E: float
    nu: float
    rho_i: float
    rho_w: float
    g: float
    mu_i: float
    velocity: tuple[float, float]  # the ice's horizontal velocity over the ground (Scenario.ice_velocity_h) [m/s]


def scenario_estimates(scenario: Scenario, meshes: list[TriMesh | None],
                       speeds: list[float | None] | None = None) -> list[StructureEstimates]:
    """Design-formula loads of every structure; meshes[k] = structure k's mesh in the world at t = 0 (ship hulls);
    speeds[k] = its speed along its heading over the steady window of a run [m/s] (None: from its motion)."""
    from ..material import ice_properties

    p = ice_properties(scenario)
    ice = _Ice(p.thickness_m, p.flexural_strength_Pa, p.compressive_strength_Pa, p.youngs_modulus_Pa, p.poisson_ratio,
               p.density_kg_m3, scenario.water.density_kg_m3, scenario.gravity_m_s2,
               scenario.contact.friction_ice_ice, scenario.ice_velocity_h())
    window = (scenario.loads.steady_start_s or 0.0, scenario.time.duration_s)
    speeds = speeds or [None] * len(scenario.structures)
    out = []
    for st, mesh, measured in zip(scenario.structures, meshes, speeds, strict=True):
        mu = scenario.contact.friction_ice_structure if st.friction is None else st.friction
        out.append(_structure(st, mesh, ice, mu, _speed(st, ice, window, measured)))
    return out


def _structure(st: Structure, mesh: TriMesh | None, ice: _Ice, mu: float, v: float) -> StructureEstimates:
    kind = st.shape.kind
    inputs = {"h": f"{ice.h:g} m", "v": f"{v:.3g} m/s"}
    if kind in _NO_FORMULA:
        return StructureEstimates(st.name, kind, inputs, note=_NO_FORMULA[kind])
    miss = _waterline_miss(st)
    if miss:
        return StructureEstimates(st.name, kind, inputs, note=miss)
    if kind in _SHIPS:
        calls, more = _ship_calls(st, mesh, ice, mu, v)
    elif kind == "cone":
        calls, more = _cone_calls(st, ice, mu)
    else:
        calls, more = _pile_calls(st, ice)
    done, failed = [], []
    for method, call in calls:
        try:
            done.append(call())
        except ValueError as err:
            failed.append((method, str(err)))
    return StructureEstimates(st.name, kind, {**inputs, **more}, tuple(done), tuple(failed))


def _waterline_z(st: Structure) -> float:
    """Body height of the water line z = 0 [m]: z_b = -position_m[2] (a structure is turned about z only)."""
    return 0.0 - float(st.position_m[2])  # 0.0 - : no -0


def _waterline_miss(st: Structure) -> str:
    """Why the water line misses a cone's sloping face, or a pile's or legs' length ('' where it meets it)."""
    shape, z_b = st.shape, _waterline_z(st)
    if shape.kind == "cone":
        part, low, high = "cone's sloping face", -shape.cone_height_m / 2, shape.cone_height_m / 2
    elif shape.kind in ("pile", "multi_leg"):
        part, low, high = "pile" if shape.kind == "pile" else "legs", shape.bottom_z_m, shape.top_z_m
    else:
        return ""
    if low < z_b < high:
        return ""
    return (f"no design formula: the water line misses the {part} (body z = {low:g} to {high:g} m): it lies at "
            f"z = {z_b:g} m on the structure (position_m[2] = {-z_b:g} m)")


def _speed(st: Structure, ice: _Ice, window: tuple[float, float], measured: float | None) -> float:
    """The structure's speed through the ice [m/s]: |u - v_ice . e| for a moving one, u its speed along its heading
    e (measured, else from its motion over the window [s]: the constant speed, a speed table's mean, a self-propelled
    ship's initial speed); |v_ice| for a fixed one."""
    from ..motion import speed_at, table_distance

    m = st.motion
    if m.kind == "fixed":
        return math.hypot(*ice.velocity)
    if measured is not None:
        u = measured
    elif m.kind == "series":
        t0, t1 = window
        u = table_distance(m, t0, t1) / (t1 - t0) if t1 > t0 else speed_at(m, t0)
    else:
        u = m.speed_m_s
    return abs(u - float(heading_vector(st.heading_deg)[:2] @ ice.velocity))


def _ship_calls(st: Structure, mesh: TriMesh | None, ice: _Ice, mu: float, v: float) -> tuple[Calls, dict]:
    """Lindqvist and Riska for a hull: dimensions from the icebreaker's parameters or measured on the mesh."""
    hull: HullParameters | None = None
    why = "no mesh"
    if mesh is not None:
        try:
            hull = hull_parameters(mesh, st.heading_deg)
        except ValueError as err:
            why = str(err)
    shape = st.shape
    if shape.kind == "icebreaker":  # its own angles; L the waterline's (measured), not the overall length_m
        waterline = icebreaker_waterline_length(shape.length_m, shape.depth_m, shape.draught_m, shape.stem_angle_deg)
        dims = (hull.length_m if hull is not None else waterline, shape.beam_m, shape.draught_m,
                shape.stem_angle_deg, shape.entrance_angle_deg, shape.flare_deg)
    elif hull is not None:
        dims = (hull.length_m, hull.beam_m, hull.draught_m, hull.stem_angle_deg, hull.entrance_angle_deg,
                hull.flare_deg)
    else:
        return [("Lindqvist (1989)", _fail(why)), ("Riska et al. (1997)", _fail(why))], {}
    L, B, T, phi, alpha, flare = dims
    more = {"mu": f"{mu:g}", "sigma_f": f"{ice.sigma_f / 1e6:.3g} MPa", "E": f"{ice.E / 1e9:.3g} GPa",
            "nu": f"{ice.nu:g}", "L, B, T": f"{L:.4g}, {B:.4g}, {T:.4g} m",
            "phi, alpha, flare": f"{phi:.3g}, {alpha:.3g}, {flare:.3g} deg"}
    if hull is not None:
        more["L_bow, L_par (mesh)"] = f"{hull.bow_length_m:.4g}, {hull.parallel_length_m:.4g} m"
    if hull is not None and shape.kind == "icebreaker":
        more["mesh check"] = (f"L_wl {hull.length_m:.4g} m, B {hull.beam_m:.4g} m, T {hull.draught_m:.4g} m, "
                              f"phi {hull.stem_angle_deg:.3g}, alpha {hull.entrance_angle_deg:.3g}, "
                              f"flare {hull.flare_deg:.3g} deg")

    def lindqvist():
        return lindqvist_resistance(length_m=L, beam_m=B, draught_m=T, stem_angle_deg=phi, entrance_angle_deg=alpha,
                                    thickness_m=ice.h, speed_m_s=v, flexural_strength_Pa=ice.sigma_f,
                                    youngs_modulus_Pa=ice.E, friction=mu, poisson_ratio=ice.nu,
                                    ice_density_kg_m3=ice.rho_i, water_density_kg_m3=ice.rho_w, gravity_m_s2=ice.g)

    def riska():
        if hull is None:
            raise ValueError(f"L_bow and L_par are measured on the mesh: {why}")
        return riska_resistance(length_m=L, beam_m=B, draught_m=T, bow_length_m=hull.bow_length_m,
                                parallel_length_m=hull.parallel_length_m, stem_angle_deg=phi, thickness_m=ice.h,
                                speed_m_s=v)

    return [("Lindqvist (1989)", lindqvist), ("Riska et al. (1997)", riska)], more


def _fail(why: str) -> Callable[[], Estimate]:
    def call() -> Estimate:
        raise ValueError(why)

    return call


def _pile_calls(st: Structure, ice: _Ice) -> tuple[Calls, dict]:
    """ISO 19906 crushing and Korzhavin for a pile, or per leg (times the legs) for a multi-leg structure."""
    shape = st.shape
    D = shape.diameter_m
    legs = len(shape.leg_positions_m) if shape.kind == "multi_leg" else 1
    c_r = ISO_REFERENCE_STRENGTH_PA[ISO_REGION]
    more = {"sigma_c": f"{ice.sigma_c / 1e6:.3g} MPa", "D": f"{D:g} m", "C_R": f"{c_r / 1e6:g} MPa ({ISO_REGION})"}
    if legs > 1:
        more["legs"] = str(legs)
    calls = [("ISO 19906 crushing", lambda: iso19906_crushing(diameter_m=D, thickness_m=ice.h,
                                                                reference_strength_Pa=c_r)),
             ("Korzhavin (1962)", lambda: korzhavin_load(diameter_m=D, thickness_m=ice.h,
                                                         compressive_strength_Pa=ice.sigma_c))]
    if legs == 1:
        return calls, more
    return [(f"{method}, {legs} legs", lambda call=call: _times_legs(call(), legs)) for method, call in calls], more


def _times_legs(per_leg: Estimate, legs: int) -> Estimate:
    return Estimate(f"{per_leg.method}, {legs} legs", legs * per_leg.value_N, {"per leg": per_leg.value_N},
                    details=per_leg.details, notes=per_leg.notes)


def _cone_calls(st: Structure, ice: _Ice, mu: float) -> tuple[Calls, dict]:
    """Croasdale, Ralston and the elastic plate's bracket for a cone at its placed water line; ride-up to the end of
    the conical part (module docstring)."""
    shape = st.shape
    alpha, z_b = shape.slope_deg, _waterline_z(st)
    D, D_T, h_r = _placed_cone(shape, z_b)
    weight = ice.rho_i if shape.upward else ice.rho_w - ice.rho_i
    theta = min(RUBBLE_ANGLE_DEG, alpha - 5.0)
    more = {"mu": f"{mu:g}", "sigma_f": f"{ice.sigma_f / 1e6:.3g} MPa", "E": f"{ice.E / 1e9:.3g} GPa",
            "nu": f"{ice.nu:g}", "mu_i": f"{ice.mu_i:g}", "D, D_T": f"{D:.4g}, {D_T:.4g} m", "alpha": f"{alpha:g} deg",
            "breaking": "upward" if shape.upward else "downward", "h_r": f"{h_r:.4g} m",
            "rubble": f"porosity {RUBBLE_POROSITY:g}, angle {theta:g} deg"}
    if z_b:
        more["water line"] = (f"at z = {z_b:g} m on the cone (position_m[2] = {-z_b:g} m), not its design "
                              f"waterline: D there, not waterline_diameter_m = {shape.waterline_diameter_m:g} m")

    def croasdale():
        return croasdale_load(diameter_m=D, slope_deg=alpha, thickness_m=ice.h, flexural_strength_Pa=ice.sigma_f,
                              youngs_modulus_Pa=ice.E, friction=mu, poisson_ratio=ice.nu, rubble_height_m=h_r,
                              rubble_angle_deg=theta, rubble_porosity=RUBBLE_POROSITY, ice_ice_friction=ice.mu_i,
                              ice_density_kg_m3=weight, water_density_kg_m3=ice.rho_w, gravity_m_s2=ice.g)

    def ralston():
        return ralston_load(diameter_m=D, slope_deg=alpha, thickness_m=ice.h, flexural_strength_Pa=ice.sigma_f,
                            friction=mu, top_diameter_m=D_T, ice_density_kg_m3=weight, water_density_kg_m3=ice.rho_w,
                            gravity_m_s2=ice.g)

    def plate():
        return elastic_plate_cone_load(diameter_m=D, slope_deg=alpha, thickness_m=ice.h,
                                       flexural_strength_Pa=ice.sigma_f, youngs_modulus_Pa=ice.E, friction=mu,
                                       poisson_ratio=ice.nu, water_density_kg_m3=ice.rho_w, gravity_m_s2=ice.g)

    return [("Croasdale (ISO 19906)", croasdale), ("Ralston (1977)", ralston),
            ("Elastic plate, edge line load over D (Kerr & Kwak 1993)", plate)], more


def _placed_cone(shape, z_b: float) -> tuple[float, float, float]:
    """(D, D_T, h_r) [m] of a cone whose water line lies at body height z_b [m]: D = D_0 - 2 s z_b / tan(alpha),
    h_r = H/2 - s z_b (s = 1 upward-breaking, -1 downward), D_T = D - 2 h_r / tan(alpha)."""
    cot = 1 / math.tan(math.radians(shape.slope_deg))
    s = 1.0 if shape.upward else -1.0
    D = shape.waterline_diameter_m - 2 * s * z_b * cot
    h_r = shape.cone_height_m / 2 - s * z_b
    return D, D - 2 * h_r * cot, h_r


# --- the ilss formulas table ---------------------------------------------------------------------------------
def ice_field_note(scenario: Scenario) -> str:
    """Why the formulas may not apply to the scenario's ice: a field of broken ice (and which thickness they take
    where the floes' varies), bonded floes, or a level sheet with cracks or channels ('' for an intact sheet)."""
    from ..floes import thickness_statistics

    ice = scenario.ice
    if ice.field == "level":
        cut = [f"{len(v)} {k}" for k, v in (("crack(s)", ice.level.cracks), ("channel(s)", ice.level.channels)) if v]
        return (f"the formulas are for intact level ice; this sheet has {' and '.join(cut)} (ice.level), which the DEM "
                "breaks along, so its loads may be lower where the structure meets them") if cut else ""
    if ice.field == "bonded_floes":
        return ("the formulas are for level ice; this scenario's ice is irregular bonded floes at concentration "
                f"{ice.concentration:g}, so its DEM loads are expected to be lower")
    note = (f"the formulas are for level ice; this scenario's ice is broken (floes at concentration "
            f"{ice.concentration:g}), so its DEM loads are expected to be lower")
    if not ice.thickness_varies:
        return note
    mean, std = thickness_statistics(ice)
    lo, hi = ice.thickness_range
    return (f"{note}. The floes' thickness varies ({ice.thickness_distribution}, mean {mean:.3g} m, std {std:.3g} m, "
            f"{lo:.3g} to {hi:.3g} m): the formulas take the mean, h = {mean:.3g} m")


def print_formulas(scenario: Scenario, console, base_dir: Path | None = None) -> None:
    """ilss formulas: a table per structure of the design-formula loads, their parts and the inputs used."""
    from ..structures import build_bodies

    meshes = [b.placed() for b in build_bodies(scenario, base_dir)]
    results = scenario_estimates(scenario, meshes)
    if not results:
        console.print("the scenario has no structures: no design formula applies")
        return
    note = ice_field_note(scenario)
    if note:
        console.print(f"note: {note}")
    for s in results:
        console.print(_table(s))


def _table(s: StructureEstimates):
    from rich.markup import escape
    from rich.table import Table

    caption = "inputs: " + "; ".join(f"{k} = {v}" for k, v in s.inputs.items())
    table = Table(title=f"{s.name} ({s.kind})", caption=escape(caption), caption_justify="left")
    for col in ("method", "value [kN]", "vertical [kN]", "components [kN]", "details", "notes"):
        table.add_column(escape(col), justify="right" if col in ("value [kN]", "vertical [kN]") else "left")
    for e in s.estimates:
        parts = ", ".join(f"{k} {v / 1e3:.4g}" for k, v in e.components.items())
        details = ", ".join(_detail(k, v) for k, v in e.details.items())
        vertical = "-" if e.vertical_N is None else f"{e.vertical_N / 1e3:.4g}"
        table.add_row(escape(e.method), f"{e.value_N / 1e3:.4g}", vertical, escape(parts), escape(details),
                      escape("; ".join(e.notes)))
    for method, why in s.failed:
        table.add_row(escape(method), "-", "-", "", "", "[red]not evaluated:[/] " + escape(why))
    if s.note:
        table.add_row(escape(s.note), "-", "-", "", "", "")
    return table


_UNITS = {"Pa": (1e-6, "MPa"), "N s/m": (1e-3, "kN s/m"), "-": (1.0, "")}


def _detail(key: str, value: float) -> str:
    """'p_G [Pa]', 1.26e6 -> 'p_G = 1.26 MPa'."""
    name, _, unit = key.partition(" [")
    unit = unit.rstrip("]")
    scale, shown = _UNITS.get(unit, (1.0, unit))
    return f"{name} = {value * scale:.4g} {shown}".rstrip()


# --- the report hook -----------------------------------------------------------------------------------------
def report_estimates(ds, scenario: Scenario, start_s: float | None = None) -> list[dict]:
    """Rows of the report's design-formula table, each formula beside the DEM statistics that compare with it [N].

    structure, method, value_N (the estimate), gives (what the formula gives), window (how the steady window was
    chosen: ilss.loads.steady_start, or "given" from start_s [s]); over that window, of ilss.loads.ice_resistance (a
    ship's ice resistance, a fixed structure's load along the ice drift): mean_N, the window mean; for a structure's
    peak (breaking, crushing) load also largest_mean_N, the largest interval mean, and in bonded ice breaking_N, the
    mean load at breaking (ilss.analysis.breaking.load_at_breaking); None where they do not compare. The hulls are
    measured on the meshes stored in the results file.
    """
    from ..analysis.breaking import has_bonds, load_at_breaking
    from ..loads import ice_resistance

    bonded = has_bonds(ds)
    rows = []
    pairs = zip(results_estimates(ds, scenario, start_s), ice_resistance(ds, start_s), strict=True)
    for k, (s, r) in enumerate(pairs):
        peak = s.kind not in _SHIPS
        dem = {"gives": _GIVES.get(s.kind, ""), "window": r.window, "mean_N": r.mean_N,
               "largest_mean_N": r.largest_mean_N if peak else None,
               "breaking_N": load_at_breaking(ds, k, r.start_s) if peak and bonded else None}
        rows += [{"structure": s.name, "method": m, "value_N": v, **dem} for m, v in _methods(s)]
    return rows


def _methods(s: StructureEstimates) -> list[tuple[str, float | None]]:
    """(method, value [N]) of each formula, those not evaluated (with why) and the note, for the report's table."""
    failed = [(f"{m} (not evaluated: {why})", None) for m, why in s.failed]
    return [(e.method, e.value_N) for e in s.estimates] + failed + ([(s.note, None)] if s.note else [])


def fallback_window_notes(rows: list[dict]) -> list[str]:
    """A note for each structure of report_estimates' rows whose steady window is a fallback (ilss.loads.steady_start):
    what it means for the formulas."""
    from ..loads import NEVER_IN_ICE, NO_CONTACT

    meaning = {NEVER_IN_ICE: "it was never wholly in the ice, so a formula for the whole structure in the ice (a "
                             "ship's Lindqvist and Riska) does not apply to that window",
               NO_CONTACT: "the ice never touched it, so no formula compares with its DEM loads"}
    windows = dict.fromkeys((r["structure"], r["window"]) for r in rows)
    return [f"{name}: the steady window is a fallback, the run's {how}: {meaning[how]}"
            for name, how in windows if how in meaning]


def results_estimates(ds, scenario: Scenario, start_s: float | None = None) -> list[StructureEstimates]:
    """The design formulas for each structure of a results file, its hulls measured on the stored meshes and its
    speed the run's mean over the steady window (from start_s [s], default ilss.loads.steady_start)."""
    from ..loads import steady_start

    count = ds.sizes.get("structure", 0)
    speeds = []
    for k in range(count):
        sel = ds["time"].values >= (steady_start(ds, k)[0] if start_s is None else start_s)
        speeds.append(float(ds["structure_speed"].values[sel, k].mean()) if sel.any() else None)
    return scenario_estimates(scenario, [_results_mesh(ds, k) for k in range(count)], speeds)


def _results_mesh(ds, k: int) -> TriMesh:
    """Structure k's mesh in the world at t = 0, as stored in a results file."""
    ids = np.nonzero(ds["vertex_structure"].values.astype(int) == k)[0]
    panels = ds["panel_structure"].values.astype(int) == k
    tri = ds["structure_triangles"].values.astype(np.int64)[panels] - ids[0]
    return TriMesh(ds["structure_vertices"].values[ids], tri, f"structure {k}")
