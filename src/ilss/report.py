"""A self-contained HTML load report of one results file.

Every figure is a base64 PNG (matplotlib Agg) inside the page; the CSS is inline; the page has no
scripts and no external links. Sections: scenario, histories, statistics, spectrum, pressure,
field, formulas, run.
"""

from __future__ import annotations

import base64
import html
import io
import math
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__
from .loads import ice_resistance, load_direction, panel_pressure, pressure_window, steady_start
from .scenario import parse_scenario

_CSS = """
body { font-family: sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
h1 { border-bottom: 2px solid #246; }
h2 { color: #246; border-bottom: 1px solid #ccc; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: right; }
th { background: #eef; }
td.l, th.l { text-align: left; }
img { max-width: 100%; display: block; margin: 0.5em 0; }
pre { background: #f6f6f6; padding: 0.5em; font-size: 0.8em; overflow-x: auto; }
.note { color: #666; font-style: italic; }
"""
_FORCES = ("Fx", "Fy", "Fz")
_MOMENTS = ("Mx", "My", "Mz")
_NO_STRUCTURES = '<p class="note">no structures</p>'


def _open(results) -> tuple[xr.Dataset, bool]:
    """The Dataset and whether it was opened here (and so is to be closed here)."""
    if isinstance(results, xr.Dataset):
        return results, False
    return xr.open_dataset(results, engine="h5netcdf"), True


def _names(ds: xr.Dataset) -> list[str]:
    if "structure" not in ds.sizes or not ds.sizes["structure"]:
        return []
    return ds.attrs["structure_names"].split(",")


def _start(ds: xr.Dataset, k: int, start_s: float | None) -> float:
    """Start of the steady window of structure k [s], as ilss.analysis.statistics takes it."""
    return float(start_s) if start_s is not None else steady_start(ds, k)[0]


def summary_rows(results, start_s: float | None = None) -> list[dict]:
    """The statistics table rows (ilss.analysis.statistics.stats_table); [] without structures."""
    from ilss.analysis.statistics import stats_table, structure_statistics

    ds, opened = _open(results)
    try:
        if not _names(ds):
            return []
        return stats_table(structure_statistics(ds, start_s=start_s))
    finally:
        if opened:
            ds.close()


def _e(x) -> str:
    return html.escape(str(x))


def _num(x, scale: float = 1.0) -> str:
    if x is None:
        return "-"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    x = float(x)
    if not math.isfinite(x):
        return "-"
    return f"{x / scale:.4g}"


def _png(fig) -> str:
    """The figure as an <img> with a data: URI (PNG without the Software text chunk)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, metadata={"Software": None})
    data = base64.b64encode(buf.getvalue()).decode("ascii")
    return f'<img alt="figure" src="data:image/png;base64,{data}">'


def _figure(**kw):
    from matplotlib.figure import Figure

    return Figure(layout="constrained", **kw)


def _table(header: list[str], rows: list[list[str]], left: int = 1) -> str:
    """HTML table; the first `left` columns left-aligned (cells already escaped)."""
    def cells(tag, values):
        return "".join(f'<{tag}{" class=l" if i < left else ""}>{v}</{tag}>' for i, v in enumerate(values))
    body = "".join(f"<tr>{cells('td', r)}</tr>" for r in rows)
    return f"<table><tr>{cells('th', header)}</tr>{body}</table>"


def _section(sid: str, title: str, body: str) -> str:
    return f'<section id="{sid}"><h2>{_e(title)}</h2>\n{body}\n</section>\n'


# --- sections -----------------------------------------------------------------------------------------------

def _scenario_section(sc) -> str:
    d, ice, w = sc.domain, sc.ice, sc.water
    rows = [
        ["name", _e(sc.name)],
        ["domain", f"x {_num(d.x_min)} to {_num(d.x_max)} m, y {_num(d.y_min)} to {_num(d.y_max)} m, "
                   f"z {_num(d.z_min)} to {_num(d.z_max)} m; periodic x: {d.periodic_x}, y: {d.periodic_y}; "
                   f"{len(d.walls)} wall(s)"],
        ["ice field", _e(ice.field)],
        ["ice thickness", _thickness(ice)],
        *(_floe_rows(sc) if ice.field == "floes" else _bonded_rows(sc)),
        ["ice drift", f"{_e([float(v) for v in ice.drift_m_s])} m/s"],
        ["water", (f"density {_num(w.density_kg_m3)} kg/m3, depth {_num(w.depth_m)} m, current "
                   f"{_e([float(v) for v in w.current_m_s])} m/s, wave height {_num(w.waves.height_m)} m"
                   if w.enabled else "none (dry run)")],
        ["duration", f"{_num(sc.time.duration_s)} s"],
    ]
    body = _table(["", "value"], rows, left=2)
    if sc.structures:
        srows = []
        for s in sc.structures:
            m = s.motion
            motion = _e(m.kind) + ("" if m.kind == "fixed" else f", speed {_num(m.speed_m_s)} m/s")
            srows.append([_e(s.name), _e(s.shape.kind), _e([float(v) for v in s.position_m]),
                          _num(s.heading_deg), motion])
        body += "<h3>Structures</h3>" + _table(["name", "shape", "position [m]", "heading [deg]", "motion"],
                                               srows, left=5)
    else:
        body += _NO_STRUCTURES
    body += f"<details><summary>scenario (TOML)</summary><pre>{_e(sc.to_toml())}</pre></details>"
    return _section("scenario", "Scenario", body)


def _thickness(ice) -> str:
    """The report's ice thickness: 'h m', or the floes' distribution like the diameter's (mean, spread, range)."""
    from .floes import thickness_statistics

    if not ice.thickness_varies:
        return f"{_num(ice.thickness_m)} m"
    lo, hi = ice.thickness_range
    mean, std = thickness_statistics(ice)
    return (f"{_e(ice.thickness_distribution)} (thickness_m {_num(ice.thickness_m)} m, spread "
            f"{_num(ice.thickness_spread_m)} m) within {_num(lo)} to {_num(hi)} m: mean {_num(mean)} m, std "
            f"{_num(std)} m")


def _region(sc) -> str:
    """ice.region, its open sides the domain's [m]."""
    d, r = sc.domain, sc.ice.region

    def lim(a, side):
        v = getattr(r, f"{a}_{side}")
        return _num(getattr(d, f"{a}_{side}") if v is None else v)
    return f"x {lim('x', 'min')} to {lim('x', 'max')}, y {lim('y', 'min')} to {lim('y', 'max')} m"


def _floe_rows(sc) -> list[list[str]]:
    """Broken ice (ice.field = "floes"): the concentration, the floes' diameter distribution and the ice region."""
    ice, dia = sc.ice, sc.ice.diameter
    return [["ice concentration", _num(ice.concentration)],
            ["floe diameter", f"{_e(dia.distribution)}: mean {_num(dia.mean_m)} m, spread {_num(dia.spread_m)} m, "
                              f"{_num(dia.min_m)} to {_num(dia.max_m)} m"],
            ["ice region", _region(sc)]]


def _bonded_rows(sc) -> list[list[str]]:
    """Bonded ice: a level sheet's elements, held edges, cracks, channels and region, or bonded floes' concentration,
    floe size, elements and region; then the material of the bonds."""
    ice, lev = sc.ice, sc.ice.level
    elements = [["element diameter", f"{_num(lev.element_diameter_m)} m"], ["lattice", _e(lev.lattice)]]
    if ice.field == "bonded_floes":
        return [["ice concentration", _num(ice.concentration)],
                ["floe size", f"Voronoi cells of seeds about {_num(ice.diameter.mean_m)} m apart"], *elements,
                ["ice region", _region(sc)], *_material_rows(sc)]
    cracks = [f"({_num(c.start_m[0])}, {_num(c.start_m[1])}) to ({_num(c.end_m[0])}, {_num(c.end_m[1])}) m"
              for c in lev.cracks]
    channels = [f"x {_num(c.x_min)} to {_num(c.x_max)}, y {_num(c.y_min)} to {_num(c.y_max)} m" for c in lev.channels]
    return [*elements, ["held edges", _e(", ".join(lev.fixed_edges) or "none")],
            ["cracks", "; ".join(cracks) or "none"], ["channels", "; ".join(channels) or "none"],
            ["sheet region", _region(sc)], *_material_rows(sc)]


def _material_rows(sc) -> list[list[str]]:
    """The ice material the bonds use (ilss.material.ice_properties) and the bonds' strengths (ilss.bonds.bond_law);
    with salinity and temperature, the brine volume v_b they give and which values come from it."""
    from .bonds import bond_law
    from .material import ice_properties

    mat, bonds = sc.ice.material, sc.ice.bonds
    p = ice_properties(sc)
    law = bond_law(p, bonds.friction_angle_deg, bonds.damping_ratio, bonds.breakable)
    brine = p.brine_volume_ppt is not None

    def origin(given, default: str) -> str:
        return "given" if given is not None else "from S, T" if brine else default

    material = (f"sigma_f {_num(p.flexural_strength_Pa, 1e6)} MPa ({origin(mat.flexural_strength_Pa, 'default')}), "
                f"sigma_c {_num(p.compressive_strength_Pa, 1e6)} MPa, E {_num(p.youngs_modulus_Pa, 1e9)} GPa "
                f"({origin(mat.youngs_modulus_Pa, 'contact.youngs_modulus_Pa')}), nu {_num(p.poisson_ratio)}")
    strengths = (f"tensile strength {_num(law.tensile_strength_Pa, 1e6)} MPa, cohesion {_num(law.cohesion_Pa, 1e6)} "
                 f"MPa, friction angle {_num(bonds.friction_angle_deg)} deg"
                 f"{'' if bonds.breakable else ', unbreakable'}")
    brine_rows = [["salinity, temperature", f"S {_num(mat.salinity_ppt)} ppt, T {_num(mat.temperature_C)} deg C: "
                                             f"brine volume v_b {_num(p.brine_volume_ppt)} ppt"]] if brine else []
    return [*brine_rows, ["ice material", material], ["bonds", strengths]]


def _histories_section(ds, names, starts) -> str:
    if not names:
        return _section("histories", "Load histories", _NO_STRUCTURES)
    t = ds["time"].values
    force = ds["structure_force"].values
    moment = ds["structure_moment"].values
    body = ""
    for k, name in enumerate(names):
        fig = _figure(figsize=(10, 6))
        ax_f, ax_m = fig.subplots(2, 1, sharex=True)
        for i, q in enumerate(_FORCES):
            ax_f.plot(t, force[:, k, i] / 1e3, lw=0.8, label=q)
        for i, q in enumerate(_MOMENTS):
            ax_m.plot(t, moment[:, k, i] / 1e3, lw=0.8, label=q)
        for ax in (ax_f, ax_m):
            if starts[k] <= t[-1]:
                ax.axvspan(starts[k], t[-1], color="0.85", zorder=0, label="steady window")
            ax.legend(loc="upper left", fontsize=8, ncol=4)
            ax.grid(alpha=0.3)
        ax_f.set_ylabel("ice force [kN]")
        ax_m.set_ylabel("ice moment [kN m]")
        ax_m.set_xlabel("time [s]")
        ax_f.set_title(name)
        body += f"<h3>{_e(name)}</h3>" + _png(fig)
    body += ('<p class="note">grey: the steady window of the statistics (from '
             + ", ".join(f"{_e(n)}: {_num(s)} s" for n, s in zip(names, starts)) + ")</p>")
    return _section("histories", "Load histories", body)


def _statistics_section(rows, step_peaks: dict[str, float]) -> str:
    if not rows:
        return _section("statistics", "Load statistics", _NO_STRUCTURES)
    out = []
    for r in rows:
        moment = r["quantity"] in (*_MOMENTS, "roll", "pitch")
        unit = "kN m" if moment else "kN"
        step = step_peaks.get(r["structure"], math.nan) if r["quantity"] == "resistance" else math.nan
        out.append([_e(r["structure"]), f"{_e(r['quantity'])} [{unit}]",
                    *(_num(r[c], 1e3) for c in ("mean", "std", "min", "max", "p95", "p99")), _num(step, 1e3),
                    _num(r["peaks"]), f"{_num(r['peak_frequency_Hz'])} ({_num(r['frequency_resolution_Hz'])})",
                    f"{_num(r['start_s'])} to {_num(r['end_s'])}", _num(r["samples"])])
    header = ["structure", "quantity", "mean", "std", "min", "max", "p95", "p99", "largest in a time step", "peaks",
              "peak frequency (resolution) [Hz]", "window [s]", "samples"]
    note = ('<p class="note">over the steady window, of the time series samples, each the mean load over its '
            "interval (output.series_interval_s), so a negative component's extreme is its min; Fx ... Mz in the "
            "world's axes, surge, sway, roll, pitch (for a heading off x) in the body's, moments about the "
            "structure's reference point; the largest resistance within a "
            "single time step is higher (its column; as in ilss run's table) and includes the contact model's "
            "impact force (docs/physics.md §11.4); peaks: local maxima of the signed signal (of a negative "
            "component, its least negative moments) above mean + 1 std, about 0.5 s apart; "
            "peak frequency: of the largest Welch spectral density, in bins of the resolution given (1 / the Welch "
            "segment, a quarter of the window: a period longer than that segment cannot be resolved); resistance = "
            "the ice load along minus the "
            "heading (moving structure) or along the ice drift (fixed structure)</p>")
    return _section("statistics", "Load statistics", _table(header, out, left=2) + note)


def _resistance_series(ds, k, sc) -> tuple[np.ndarray, str]:
    e, along = load_direction(ds, k, sc)
    return ds["structure_force"].values[:, k] @ e, along


def _spectrum_section(ds, names, starts, sc) -> str:
    from ilss.analysis.statistics import spectrum

    if not names:
        return _section("spectrum", "Load spectrum", _NO_STRUCTURES)
    t = ds["time"].values
    body = ""
    for k, name in enumerate(names):
        x, along = _resistance_series(ds, k, sc)
        f, psd = (np.asarray(a) for a in spectrum(t, x, start_s=starts[k]))
        ok = (f > 0) & (psd > 0)
        if not ok.any():
            n = int(np.count_nonzero(t >= starts[k]))
            body += (f'<p class="note">{_e(name)}: no spectrum (steady window from {_num(starts[k])} s: '
                     f"{n} samples, at least 8 and a varying load needed)</p>")
            continue
        fig = _figure(figsize=(8, 4))
        ax = fig.subplots()
        ax.loglog(f[ok], psd[ok] / 1e6, lw=1)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("PSD [kN$^2$/Hz]")
        ax.set_title(f"{name}: load along {along}, from {_num(starts[k])} s")
        ax.grid(alpha=0.3, which="both")
        body += f"<h3>{_e(name)}</h3>" + _png(fig)
    body += '<p class="note">Welch power spectral density over the steady window</p>'
    return _section("spectrum", "Load spectrum", body)


def _projection(ax, tri, value, norm, cmap):
    """Triangles (n, 3, 2) coloured by value, the largest values drawn last (on top)."""
    from matplotlib.collections import PolyCollection

    order = np.argsort(value, kind="stable")
    pc = PolyCollection(tri[order], array=value[order], cmap=cmap, norm=norm, edgecolors="face", linewidths=0.2)
    ax.add_collection(pc)
    ax.autoscale_view()
    ax.set_aspect("equal")
    return pc


def _pressure_section(ds, names, starts) -> str:
    from matplotlib.colors import Normalize

    if not names:
        return _section("pressure", "Panel pressure", _NO_STRUCTURES)
    verts = ds["structure_vertices"].values
    tri_v = verts[ds["structure_triangles"].values.astype(int)]  # (panel, 3, xyz)
    owner = ds["panel_structure"].values.astype(int)
    body = ""
    cache: dict[float, tuple[np.ndarray, np.ndarray]] = {}
    for k, name in enumerate(names):
        start = starts[k]
        if start not in cache:
            cache[start] = panel_pressure(ds, start)
        mean, peak = cache[start]
        sel = owner == k
        tv = tri_v[sel]
        fig = _figure(figsize=(11, 6))
        axes = fig.subplots(2, 2)
        for row, (label, p) in enumerate((("mean", mean[sel]), ("peak", peak[sel]))):
            kpa = p / 1e3
            norm = Normalize(0.0, float(kpa.max()) if kpa.size and kpa.max() > 0 else 1.0)
            pc = _projection(axes[row, 0], tv[:, :, [0, 2]], kpa, norm, "viridis")
            _projection(axes[row, 1], tv[:, :, [0, 1]], kpa, norm, "viridis")
            axes[row, 0].set_title(f"{label} pressure, side view (x-z)", fontsize=9)
            axes[row, 1].set_title(f"{label} pressure, plan view (x-y)", fontsize=9)
            fig.colorbar(pc, ax=axes[row, :], label=f"{label} pressure [kPa]", shrink=0.9)
        for ax in axes.flat:
            ax.tick_params(labelsize=8)
        axes[1, 0].set_xlabel("x [m]")
        axes[1, 1].set_xlabel("x [m]")
        axes[0, 0].set_ylabel("z [m]")
        axes[1, 0].set_ylabel("z [m]")
        fig.suptitle(f"{name}: panel pressure from {_num(start)} s (mesh at t = 0)")
        body += f"<h3>{_e(name)}</h3>" + _png(fig)
    _, window, why = pressure_window(ds)
    why = f" (loads.pressure_window_s = {why})" if why else ""
    body += (f'<p class="note">pressure p = F_n / A of each panel, averaged over {_num(window)} s{why}; '
             "mean and peak over the steady window; projections of all panels (both sides overlaid), the "
             "highest pressures drawn on top</p>")
    return _section("pressure", "Panel pressure", body)


def _field_section(ds, names, sc) -> str:
    from matplotlib.collections import EllipseCollection, LineCollection, PolyCollection

    from .empirical.hull import hull_section

    nf = ds.sizes.get("frame", 0)
    if nf == 0:
        return _section("field", "Ice field", '<p class="note">no frames</p>')
    frames = sorted({0, nf // 2, nf - 1})
    d = sc.domain
    wide = (d.x_max - d.x_min) > 2 * (d.y_max - d.y_min)
    fig = _figure(figsize=(10, 3.2 * len(frames)) if wide else (12, 4.5))
    axes = np.atleast_1d(fig.subplots(len(frames), 1) if wide else fig.subplots(1, len(frames)))
    diameter = ds["diameter"].values
    ftime = ds["frame_time"].values
    if names:
        verts = ds["structure_vertices"].values
        vs = ds["vertex_structure"].values.astype(int)
        tri = ds["structure_triangles"].values.astype(int)
        spos = ds["structure_position"].values
    for ax, j in zip(axes, frames):
        xy = ds["position"].values[j][:, :2]
        ax.add_collection(EllipseCollection(diameter, diameter, np.zeros_like(diameter), units="xy", offsets=xy,
                                            offset_transform=ax.transData, facecolors="#bcd8ee",
                                            edgecolors="#357", linewidths=0.4))
        if names:  # the plan, translucent over the ice beneath it, and the section at the water line
            v = verts + (spos[j] - spos[0])[vs]
            ax.add_collection(PolyCollection(v[tri][:, :, :2], facecolors="0.35", edgecolors="none", alpha=0.15))
            ax.add_collection(LineCollection(hull_section(v, tri, 0.0), colors="0.15", linewidths=1.2))
        ax.set_xlim(d.x_min, d.x_max)
        ax.set_ylim(d.y_min, d.y_max)
        ax.set_aspect("equal")
        ax.set_title(f"t = {_num(ftime[j])} s", fontsize=9)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    body = _png(fig) + (f'<p class="note">top view of frames {", ".join(str(j + 1) for j in frames)} of {nf}: '
                        "floes as circles of their outer diameter; structures in translucent grey (their plan, over "
                        "the ice beneath them), their section at the water line z = 0 as a dark line</p>")
    return _section("field", "Ice field", body)


def _breaking_section(ds, starts, rows, sc) -> str:
    """Level ice: bonds broken over time, and the pieces freed from the sheet in the steady window."""
    from ilss.analysis.breaking import breaking_summary, has_bonds, ice_breaking

    if not has_bonds(ds):
        return ""
    t, broken = ds["time"].values, ds["broken_bonds"].values
    start = starts[0] if starts else 0.0
    try:
        b = ice_breaking(ds, 0, start_s=start)
    except ValueError as err:
        b, note = None, f"pieces: {_e(err)}"
    fig = _figure(figsize=(10, 3.6))
    ax_b, ax_p = fig.subplots(1, 2, width_ratios=(3, 2))
    ax_b.plot(t, broken, lw=1)
    ax_b.set_xlabel("time [s]")
    ax_b.set_ylabel("bonds broken")
    ax_b.grid(alpha=0.3)
    if b is not None:
        ax_b.axvspan(b.start_s, b.end_s, color="0.85", zorder=0, label="window")
        ax_b.legend(loc="upper left", fontsize=8)
        if b.pieces:
            ax_p.hist(b.size_m, bins=min(30, max(5, b.pieces // 3)), color="#357")
        note = _e(breaking_summary(b))
    ax_p.set_xlabel("size of the pieces freed, sqrt(area) [m]")
    ax_p.set_ylabel("pieces")
    body = _png(fig) + (f'<p class="note">{note}. The sheet is followed from frame to frame as the largest cluster of '
                        "bonded elements; a piece is counted in the frame interval in which it left the sheet, with "
                        "the shape it had in it (length along the ice's relative motion, width across it)</p>")
    if b is not None:
        body += _cone_ranges(b, next((r for r in rows if r["quantity"] == "resistance"), None), sc)
    return _section("breaking", "Ice breaking", body)


def _cone_ranges(b, resistance: dict | None, sc) -> str:
    """For a fixed cone: the DEM's breaking length (median length of the larger pieces, from b) and load period (the
    spectrum's peak of its statistics row, resistance) beside the published ranges (ilss.empirical.
    cone_breaking_ranges); '' for other structures."""
    from .empirical import cone_breaking_ranges
    from .empirical.cones import BREAKING_LENGTH_H, PERIOD_K

    if (resistance is None or not sc.structures or sc.structures[0].shape.kind != "cone"
            or sc.structures[0].motion.kind != "fixed"):
        return ""
    h = sc.ice.thickness_m
    (lo, hi), (t_lo, t_hi) = cone_breaking_ranges(h, float(np.hypot(*sc.ice_velocity_h())))
    larger = b.elements > 1
    length = float(np.median(b.length_m[larger])) if larger.any() else math.nan
    f = resistance["peak_frequency_Hz"]
    period = 1.0 / f if f > 0 else math.nan
    return (f'<p class="note">the cone: breaking length (median length of the larger pieces) {_num(length)} m = '
            f"{_num(length / h)} h, against {_num(BREAKING_LENGTH_H[0])}-{_num(BREAKING_LENGTH_H[1])} h = "
            f"{_num(lo)}-{_num(hi)} m (ISO 19906); load period (the spectrum's peak, resolution "
            f"{_num(resistance['frequency_resolution_Hz'])} Hz) {_num(period)} s, against K h/v = {_num(t_lo)}-"
            f"{_num(t_hi)} s with K = {_num(PERIOD_K[0])}-{_num(PERIOD_K[1])} (IEC 61400-3; docs/formulas.md §3.4)"
            "</p>")


#: the design-formula table's DEM columns: (header, report_estimates' key)
_DEM_COLUMNS = (("DEM window mean [kN]", "mean_N"), ("DEM largest interval mean [kN]", "largest_mean_N"),
                ("DEM mean load at breaking [kN]", "breaking_N"))
_FORMULAS_NOTE = ("each formula beside the DEM statistics over the steady window (as in the statistics above) that "
                  "compare with it: a ship's formulas give its mean ice resistance, to compare with the window mean; a "
                  "structure's breaking or crushing formulas give the peak of the load cycle, which lies between the "
                  "window mean and the largest interval mean (output.series_interval_s) and, in bonded ice, compares "
                  "with the mean load at breaking: the mean of the load's peaks above mean + 1 std, at least 0.5 s "
                  "apart, one per breaking (ilss.analysis.breaking.load_at_breaking; docs/validation.md compares "
                  "cones by it)")


def _formulas_section(ds, sc, start_s: float | None) -> str:
    from .empirical.estimates import ice_field_note, fallback_window_notes, report_estimates

    rows = report_estimates(ds, sc, start_s)
    columns = [(h, key) for h, key in _DEM_COLUMNS if any(r[key] is not None for r in rows)]
    table = [[_e(r["structure"]), _e(r["method"]), _e(r["gives"]), _num(r["value_N"], 1e3),
              *(_num(r[key], 1e3) for _, key in columns)] for r in rows]
    notes = [_FORMULAS_NOTE, *fallback_window_notes(rows), ice_field_note(sc)]
    return _section("formulas", "Design formulas",
                    _table(["structure", "method", "the formula gives", "estimate [kN]", *(h for h, _ in columns)],
                           table, left=3)
                    + "".join(f'<p class="note">{_e(n)}</p>' for n in notes if n))


def _run_section(ds) -> str:
    t = ds["time"].values
    rows = [
        ["status", _e(ds.attrs.get("status", "unknown"))],
        ["time step", f"{_num(ds.attrs.get('time_step_s'))} s"],
        ["floes", str(ds.sizes.get("floe", 0))],
        ["floes removed at structures", _num(ds.attrs.get("floes_removed_at_structures"))],
        ["simulated time", f"{_num(t[-1]) if len(t) else '-'} s"],
        ["samples / frames", f"{ds.sizes.get('sample', 0)} / {ds.sizes.get('frame', 0)}"],
        ["written by", _e(ds.attrs.get("source", "unknown"))],
        ["report by", f"ilss-dem {_e(__version__)}"],
    ]
    return _section("run", "Run", _table(["", "value"], rows, left=2))


def build_report(results, out_html, start_s: float | None = None) -> Path:
    """Write the HTML report of a results file (or an open Dataset); start_s overrides the steady window start."""
    from ilss.analysis.statistics import stats_table, structure_statistics

    ds, opened = _open(results)
    try:
        sc = parse_scenario(ds.attrs["scenario"], "results scenario")
        names = _names(ds)
        rows = stats_table(structure_statistics(ds, start_s=start_s)) if names else []
        starts = [_start(ds, k, start_s) for k in range(len(names))]
        step_peaks = {r.structure: r.peak_N for r in ice_resistance(ds, start_s)} if names else {}
        parts = [_scenario_section(sc), _histories_section(ds, names, starts), _statistics_section(rows, step_peaks),
                 _spectrum_section(ds, names, starts, sc), _pressure_section(ds, names, starts),
                 _field_section(ds, names, sc), _breaking_section(ds, starts, rows, sc),
                 _formulas_section(ds, sc, start_s), _run_section(ds)]
    finally:
        if opened:
            ds.close()
    title = f"ILSS-DEM load report: {sc.name}"
    page = (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{_e(title)}</title>'
            f"<style>{_CSS}</style></head><body>\n<h1>{_e(title)}</h1>\n" + "".join(parts) + "</body></html>\n")
    out = Path(out_html)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(page, encoding="utf-8")
    return out
