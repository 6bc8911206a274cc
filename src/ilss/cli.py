"""The ``ilss`` command: run, demo, check, verify, export, convert, report, sweep, formulas, view, render,
scenario-doc.

argparse (standard library) keeps the command free of extra dependencies; rich draws
the progress bar and the tables.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

from . import __version__
from .scenario import Scenario, ScenarioError, builtin_scenario, builtin_scenarios, load_scenario
from .viewer import render_cli

EXIT_BAD_INPUT = 2
EXIT_UNSTABLE = 3


def _console():
    """The console on stderr: the terminal's width, or 160 columns where it is not a terminal (a log, a pipe)."""
    from rich.console import Console

    return Console(stderr=True, width=None if sys.stderr.isatty() else 160)


def _run(scenario: Scenario, outdir: Path, threads: int | None, quiet: bool, overwrite: bool,
         base_dir: Path | None = None, resume: bool = False, command: str = "", view: bool = False,
         demo: bool = False) -> int:
    from .progress import ProgressBar
    from .simulation import CheckpointReporter, ResultsReporter, Simulation, SimulationStopped

    con = _console()
    path = outdir / "results.nc"
    ckpt = outdir / "checkpoint.npz"
    if resume:
        sim, results = _resume(scenario, outdir, threads, con)
    else:
        replacing = path.exists()
        if replacing and not overwrite:
            raise ScenarioError(f"{path} exists: choose another output folder (-o), pass --overwrite, or --resume "
                                "to continue it from its last checkpoint")
        sim = Simulation(scenario, threads=threads, base_dir=base_dir)
        ckpt.unlink(missing_ok=True)  # only now: a scenario refused above leaves the old run resumable
        if replacing:  # the replaced run's load series (of its structures) and its report, at their default names
            for stale in (*outdir.glob("loads_*.csv"), outdir / "report.html", outdir / "report_statistics.csv"):
                stale.unlink(missing_ok=True)
        results = ResultsReporter(sim, path)
        if demo:
            results.file.set_attrs(origin=command)  # so that another demo may replace it
    if view:
        _start_viewer(path, con)
    out = scenario.output
    sim.reporters.append(results)
    sim.reporters.append(CheckpointReporter(sim, ckpt, results, out.checkpoint_every_steps, out.checkpoint_wall_s))
    if not quiet and not resume:
        conc = "" if sim.concentration != sim.concentration else f", concentration {sim.concentration:.3f}"
        con.print(f"[bold]{scenario.name}[/]: {sim.n} floes{conc}, dt = {sim.dt:.3g} s "
                  f"(contact duration {sim.timestep.contact_duration:.3g} s), {sim.threads} threads, "
                  f"{scenario.time.duration_s:g} s simulated -> {path}")
        for b in sim.structures.bodies:
            con.print(f"  structure [bold]{b.name}[/]: {len(b.mesh.triangles)} panels, motion {b.motion.kind}"
                      + (f" at {b.motion.speed_m_s:g} m/s" if b.motion.kind == "constant" else ""))
        if sim.removed:
            con.print(f"  {sim.removed} floes that overlapped a structure were left out")
    try:
        if quiet:
            sim.run()
        else:
            with ProgressBar(scenario.time.duration_s, con) as bar:
                sim.run(progress=bar.update)
    except SimulationStopped as err:
        con.print(f"[red]error:[/] {err}\nResults up to that moment are kept in {path}.")
        return EXIT_UNSTABLE
    except KeyboardInterrupt:
        con.print(f"interrupted at t = {sim.time:.6g} s; results so far are in {path}, checkpoint in {ckpt}.\n"
                  f"Continue with: {command or 'ilss run SCENARIO'} -o {outdir} --resume")
        return 130
    except BaseException:
        con.print(f"[red]the run failed[/]; results up to that moment are kept in {path}")
        raise
    sim.close()
    if not quiet:
        et, er = sim.kinetic_energy()
        con.print(f"done: t = {sim.time:.4g} s, {sim.step_count} steps, {sim.contacts} contacts, "
                  f"kinetic energy {et + er:.4g} J, {sim.rebuilds} neighbour-list builds")
        _print_resistance(con, path)
    return 0


def _demo_run(path: Path) -> bool:
    """Whether path is a results file a demo wrote (its origin attribute; before it, a built-in scenario's): a demo
    replaces another demo's results, not a run of the user's."""
    from .results import open_h5

    def text(value) -> str:
        return value.decode() if isinstance(value, bytes) else str(value)

    try:
        with open_h5(path) as f:
            origin, stored = text(f.attrs.get("origin", "")), text(f.attrs.get("scenario", ""))
    except OSError:
        return False
    return origin.startswith("ilss demo") or any(stored == builtin_scenario(name).to_toml()
                                                  for name in builtin_scenarios())


def _refuse_overwriting_input(output, *inputs) -> None:
    """An output that is one of the command's inputs would destroy it: refused."""
    out = Path(output).resolve()
    for given in inputs:
        if given is not None and Path(given).resolve() == out:
            raise ScenarioError(f"{output}: the output would overwrite the input {given}; choose another file")


def _resume(scenario: Scenario, outdir: Path, threads: int | None, con):
    """The Simulation and results reporter continued from outdir's checkpoint."""
    import os
    import shutil

    from .checkpoint import load_checkpoint
    from .simulation import ResultsReporter, results_copy

    ckpt = outdir / "checkpoint.npz"
    if not ckpt.exists():
        raise ScenarioError(f"{ckpt}: no checkpoint to resume from (run without --resume to start afresh)")
    sim, outputs = load_checkpoint(ckpt, threads)
    if sim.scenario.to_toml() != scenario.to_toml():
        raise ScenarioError(f"{ckpt} was written for a different scenario than the one given; resume with the "
                            "same scenario file, or start afresh in another folder")
    # the results file as it was at the checkpoint (the live one may have been cut off mid-write)
    tmp = outdir / "results.nc.tmp"
    shutil.copyfile(results_copy(ckpt), tmp)
    os.replace(tmp, outdir / "results.nc")
    con.print(f"resuming {scenario.name} at t = {sim.time:.6g} s (step {sim.step_count}) from {ckpt}")
    return sim, ResultsReporter(sim, outdir / "results.nc", resume=outputs)


def _print_resistance(con, path: Path) -> None:
    """The ice resistance of each structure over its steady window, as a table."""
    from rich.markup import escape
    from rich.table import Table

    from .loads import ice_resistance

    rows = ice_resistance(path)
    if not rows:
        return
    table = Table(title="Ice load over the steady window (ships: resistance, against the heading; "
                        "fixed structures: along the ice drift)")
    for col in ("structure", "load", "window [s]", "mean [kN]", "std [kN]", "largest interval mean [kN]",
                "largest in a step [kN]", "window chosen"):
        table.add_column(escape(col))  # "[kN]" is not Rich markup
    for r in rows:
        table.add_row(r.structure, "drift push" if r.along == "drift" else "resistance",
                      f"{r.start_s:.1f}-{r.end_s:.1f}", f"{r.mean_N / 1e3:.2f}", f"{r.std_N / 1e3:.2f}",
                      f"{r.largest_mean_N / 1e3:.2f}", f"{r.peak_N / 1e3:.2f}", r.window)
    con.print(table)
    con.print("(the largest in a step includes the contact model's impact force, which the contact stiffness sets: "
              "docs/physics.md §11.4)")
    con.print(f"load time series: {', '.join(str(path.parent / f'loads_{r.structure}.csv') for r in rows)}")


def _check(path: str) -> int:
    scenario = load_scenario(path)
    from .material import ice_properties
    from .simulation import Simulation

    sim = Simulation(scenario, threads=1, base_dir=Path(path).parent)
    ice, ts = scenario.ice, sim.timestep
    what = (f"{sim.n} floes at concentration {sim.concentration:.3f}" if ice.field == "floes" else
            f"{sim.n} elements {ice.level.element_diameter_m:g} m wide covering {sim.concentration:.3f} of "
            f"ice.region" if ice.field == "level" else f"{sim.n} elements in floes at concentration "
            f"{sim.concentration:.3f}")
    print(f"{path}: valid; {what}, dt = {sim.dt:.4g} s (t_c/{ts.contact_duration / sim.dt:.3g} of "
          f"{ts.limited_by}, t_c = {ts.contact_duration:.3g} s), {int(round(scenario.time.duration_s / sim.dt))} steps")
    if sim.bonds is not None:
        p = ice_properties(scenario)
        given = "" if p.brine_volume_ppt is None else f", brine volume {p.brine_volume_ppt:.3g} ppt"
        print(f"  ice: sigma_f {p.flexural_strength_Pa / 1e6:.3g} MPa, sigma_c {p.compressive_strength_Pa / 1e6:.3g} "
              f"MPa, E {p.youngs_modulus_Pa / 1e9:.3g} GPa, nu {p.poisson_ratio:g}{given}; {sim.bonds.n} bonds")
    for b in sim.structures.bodies:
        lo, hi = b.placed().bounds
        print(f"  structure {b.name}: {len(b.mesh.triangles)} panels, {b.motion.kind} motion, extent "
              f"x {lo[0]:.4g}..{hi[0]:.4g} y {lo[1]:.4g}..{hi[1]:.4g} z {lo[2]:.4g}..{hi[2]:.4g} m")
    if sim.removed:
        print(f"  {sim.removed} floes that overlapped a structure are left out")
    return 0


def _verify(only: list[str] | None) -> int:
    from rich.console import Console
    from rich.table import Table

    from .verification import CHECKS

    unknown = sorted(set(only or ()) - set(CHECKS))
    if unknown:
        raise ScenarioError(f"ilss verify: no check named {', '.join(unknown)}; allowed: {', '.join(CHECKS)}")
    table = Table(title="ILSS-DEM physics verification")
    for col in ("case", "quantity", "expected", "computed", "error", "tolerance", "pass"):
        table.add_column(col, justify="right" if col in ("expected", "computed", "error", "tolerance") else "left")
    ok = True
    for name, fn in CHECKS.items():
        if only and name not in only:
            continue
        for c in fn():
            ok &= c.passed
            tol = f"{c.tolerance:.1%}" if c.relative else f"{c.tolerance:g} {c.unit}".strip()
            err = f"{c.error:.2%}" if c.relative else f"{c.error:.3g}"
            table.add_row(c.case, c.quantity, f"{c.expected:.6g}", f"{c.computed:.6g}", err, tol,
                          "[green]yes[/]" if c.passed else "[red]NO[/]")
    Console(width=None if sys.stdout.isatty() else 160).print(table)
    return 0 if ok else 1


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ilss", description="ILSS-DEM: ice loads with dilated-disk DEM.")
    p.add_argument("--version", action="version", version=f"ilss-dem {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a scenario file")
    r.add_argument("scenario", help="scenario TOML file")
    r.add_argument("-o", "--output", default="out", help="output folder (default: out)")
    r.add_argument("--threads", type=int, default=None,
                   help="Numba threads (default: one per 2000 floes, at most the cores)")
    r.add_argument("--overwrite", action="store_true", help="replace an existing results file")
    r.add_argument("--resume", action="store_true",
                   help="continue the run in the output folder from its last checkpoint")
    r.add_argument("-q", "--quiet", action="store_true",
                   help="no progress bar and no summary (the results and load series are written as always)")
    r.add_argument("--view", action="store_true", help="show the run in the viewer window while it computes")
    d = sub.add_parser("demo", help="run a built-in scenario (default: 'default')")
    d.add_argument("name", nargs="?", default="default", help="built-in scenario name")
    d.add_argument("-o", "--output", default="demo-out", help="output folder (default: demo-out)")
    d.add_argument("--threads", type=int, default=None)
    d.add_argument("--overwrite", action="store_true",
                   help="replace the results of a run that is not a demo (a demo's are replaced anyway)")
    d.add_argument("--list", action="store_true", help="list the built-in scenarios")
    d.add_argument("--resume", action="store_true", help="continue the demo in the output folder from its checkpoint")
    d.add_argument("-q", "--quiet", action="store_true", help="no progress bar and no summary")
    d.add_argument("--view", action="store_true", help="show the run in the viewer window while it computes")
    vw = sub.add_parser("view", help="open a results file or 3DA ANIMATION file in the viewer window")
    vw.add_argument("file", help="results file (results.nc) or 3DA ANIMATION file")
    c = sub.add_parser("check", help="validate a scenario without running it")
    c.add_argument("scenario")
    v = sub.add_parser("verify", help="run the physics checks against analytic solutions")
    v.add_argument("only", nargs="*", help="names of checks to run (default: all)")
    e = sub.add_parser("export", help="write a results file as a 3DA ANIMATION file and/or ParaView files")
    e.add_argument("results", help="results file (results.nc)")
    e.add_argument("--3da", dest="threeda", metavar="FILE", help="the original program's ANIMATION text format")
    e.add_argument("--vtk", metavar="DIR", help="ParaView: .vtp per frame and an ilss.pvd collection")
    k = sub.add_parser("convert", help="turn an ILSS parameter file (and hull file) into a scenario TOML")
    k.add_argument("params", help="the original program's parameter file")
    k.add_argument("hull", nargs="?", default=None, help="hull file (ILSS format, STL, OBJ, PLY)")
    k.add_argument("-o", "--output", default=None, help="scenario file to write (default: print it)")
    k.add_argument("--overwrite", action="store_true", help="replace an existing scenario file")
    rp = sub.add_parser("report", help="HTML load report of a results file, and a statistics table")
    rp.add_argument("results", help="results file (results.nc)")
    rp.add_argument("-o", "--output", default=None, help="HTML file (default: report.html beside the results)")
    rp.add_argument("--start", type=float, default=None, help="start of the steady window [s] (default: automatic)")
    sw = sub.add_parser("sweep", help="run a parameter sweep (every case on Dask) and collect the load statistics")
    sw.add_argument("sweep", help="sweep TOML file: a base scenario and lists of parameter values")
    sw.add_argument("-o", "--output", default="sweep-out", help="output folder (default: sweep-out)")
    sw.add_argument("--scheduler", default=None, help="address of a running Dask scheduler (default: a local cluster)")
    sw.add_argument("--workers", type=int, default=None, help="local cluster workers (default: one per core)")
    s = sub.add_parser("scenario-doc", help="print the scenario reference (Markdown)")
    s.add_argument("-o", "--output", default=None, help="write to this file")
    fm = sub.add_parser("formulas", help="design-formula ice loads (Lindqvist, Riska, ISO 19906, Korzhavin, "
                        "Croasdale, Ralston) for a scenario's structures")
    fm.add_argument("scenario", help="scenario TOML file")
    render_cli.add_parser(sub)
    return p


@contextlib.contextmanager
def _show_warnings():
    """Within it, a scenario warning (a mesh repaired, a motion leaving the domain, ...) prints as one 'warning: ...'
    line on stderr; other warnings as Python shows them."""
    import warnings

    from .scenario import ScenarioWarning

    shown = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, ScenarioWarning):
            print(f"warning: {message}", file=sys.stderr)
        else:
            shown(message, category, filename, lineno, file, line)

    warnings.showwarning = show
    try:
        yield
    finally:
        warnings.showwarning = shown


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    with _show_warnings():
        return _command(args)


def _command(args) -> int:
    try:
        if args.command == "run":
            with _naming(args.scenario):
                return _run(load_scenario(args.scenario), Path(args.output), args.threads, args.quiet,
                            args.overwrite, Path(args.scenario).parent, args.resume, f"ilss run {args.scenario}",
                            args.view)
        if args.command == "demo":
            if args.list:
                for name, text in builtin_scenarios().items():
                    print(f"{name:12s} {text}")
                return 0
            return _run(builtin_scenario(args.name), Path(args.output), args.threads, args.quiet,
                        args.overwrite or _demo_run(Path(args.output) / "results.nc"),
                        resume=args.resume, command=f"ilss demo {args.name}", view=args.view, demo=True)
        if args.command == "check":
            with _naming(args.scenario):
                return _check(args.scenario)
        if args.command == "formulas":
            from rich.console import Console

            from .empirical import print_formulas

            print_formulas(load_scenario(args.scenario), Console(width=None if sys.stdout.isatty() else 160),
                           Path(args.scenario).parent)
            return 0
        if args.command == "verify":
            return _verify(args.only)
        if args.command == "report":
            return _report(Path(args.results), args.output, args.start)
        if args.command == "sweep":
            from .sweep import load_sweep, plot_sweep, run_sweep

            out = Path(args.output)
            ds = run_sweep(load_sweep(args.sweep), out, scheduler=args.scheduler, workers=args.workers)
            plots = plot_sweep(ds, out)
            _print_sweep(ds)
            print(f"wrote {out / 'sweep.nc'} and {', '.join(str(p) for p in plots)}")
            return _report_failed_cases(ds, out / "sweep.nc")
        if args.command == "view":
            return _view(Path(args.file))
        if args.command == "export":
            return _export(Path(args.results), args.threeda, args.vtk)
        if args.command == "convert":
            import os

            from .io.params import convert

            hull, bounds = args.hull, None
            if hull:  # a hull the run would refuse is refused now (z = 0 its waterline); its bounds place it
                from .mesh import check_mesh, read_mesh

                mesh, _ = check_mesh(read_mesh(hull), hull, waterline_z=0.0)
                bounds = mesh.bounds
            if args.output:
                _refuse_overwriting_input(args.output, args.params, args.hull)
                if Path(args.output).exists() and not args.overwrite:
                    raise ScenarioError(f"{args.output} exists: choose another file (-o) or pass --overwrite")
            if hull and args.output:  # the scenario finds its mesh relative to its own folder
                hull = os.path.relpath(os.path.abspath(hull), os.path.dirname(os.path.abspath(args.output)))
            text = convert(args.params, hull, bounds)
            if args.output:
                Path(args.output).write_text(text, encoding="utf-8")
                print(f"wrote {args.output}")
            else:
                print(text)
            return 0
        if args.command == "render":
            return render_cli.run(args)
        if args.command == "scenario-doc":
            from .scenario_doc import scenario_reference

            text = scenario_reference()
            if args.output:
                Path(args.output).write_text(text, encoding="utf-8")
            else:
                print(text)
            return 0
    except _bad_input() as err:
        print(f"error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


@contextlib.contextmanager
def _naming(scenario_path: str):
    """A scenario or mesh error found after the file was read (building the run: a mesh, the time step, the waves)
    names the scenario file too."""
    from .mesh import MeshError

    try:
        yield
    except (ScenarioError, MeshError) as err:
        if str(scenario_path) in str(err):
            raise
        raise type(err)(f"{scenario_path}: {err}") from err


def _bad_input() -> tuple[type[Exception], ...]:
    """The errors that mean bad input (a message for the user, no traceback)."""
    from .io.params import ParamsError
    from .io.threeda import ThreeDAError
    from .mesh import MeshError

    return ScenarioError, ParamsError, ThreeDAError, MeshError, OSError


def _report(results: Path, output: str | None, start: float | None) -> int:
    """ilss report: the HTML report, the statistics table on the terminal and beside the report as CSV."""
    from rich.console import Console
    from rich.table import Table

    from .report import build_report, summary_rows
    from .results import check_results_file

    check_results_file(results)
    if start is not None:
        from .results import open_h5, written_count

        with open_h5(results) as f:
            t = f["time"][:]
        n = written_count(t)
        end = float(t[n - 1]) if n else 0.0
        if not 0.0 <= start < end:
            raise ScenarioError(f"--start {start:g}: allowed 0 <= start < {end:g} s, the end of the run in {results}")
    html_path = Path(output) if output else results.with_name("report.html")
    _refuse_overwriting_input(html_path, results)
    csv_path = html_path.with_name(f"{html_path.stem}_statistics.csv")
    _refuse_overwriting_input(csv_path, results)
    html = build_report(results, html_path, start)
    rows = summary_rows(results, start)
    if rows:
        _write_rows(csv_path, rows)
        table = Table(title="Loads over the steady window (forces in N, moments in N m about the reference point; "
                            "Fx ... Mz in world axes, surge, sway, roll, pitch in the body's; interval means)")
        cols = [c for c in rows[0] if c not in ("start_s", "end_s", "samples")]
        for col in cols:
            table.add_column(col)
        for row in rows:
            table.add_row(*(f"{row[c]:.4g}" if isinstance(row[c], float) else str(row[c]) for c in cols))
        Console(width=None if sys.stdout.isatty() else 160).print(table)
    line = _breaking_line(results, start)
    if line:
        print(line)
    print(f"wrote {html}" + (f" and {csv_path}" if rows else ""))
    return 0


def _write_rows(path: Path, rows: list[dict]) -> None:
    """The statistics table as CSV: one row per structure and quantity, its columns as the table's (N, N m, s, Hz)."""
    import csv

    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def _print_sweep(ds) -> None:
    """Each case's resistance (mean, std, largest interval mean, largest step load [kN]) and the start of its steady
    window, as a table."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    names = ["steady_start_s", "resistance_mean", "resistance_std", "resistance_max", "resistance_peak"]
    cases = ds[names].assign(status=ds["status"].broadcast_like(ds["resistance_mean"]))
    if not cases["resistance_mean"].ndim:  # a sweep without parameters: the base alone
        cases = cases.expand_dims(case=["base"])
    frame = cases.to_dataframe()
    table = Table(title="Ice resistance of each case over its steady window")
    for col in [*frame.index.names, "status", "window from [s]", "mean [kN]", "std [kN]",
                "largest interval mean [kN]", "largest in a step [kN]"]:
        table.add_column(escape(str(col)))
    for index, row in frame.iterrows():
        keys = index if isinstance(index, tuple) else (index,)
        table.add_row(*(escape(str(k)) for k in keys), str(row["status"]), f"{row['steady_start_s']:.1f}",
                      *(f"{row[n] / 1e3:.4g}" for n in names[1:]))
    Console(width=None if sys.stdout.isatty() else 160).print(table)


def _report_failed_cases(ds, saved: Path) -> int:
    """Each failed case of a sweep and the first line of its error on stderr; 1 if any failed, else 0."""
    import numpy as np

    failed = ds["status"].values == "failed"
    for index in zip(*np.nonzero(failed)):
        case = ",".join(f"{d}={ds[d].values[i]}" for d, i in zip(ds["status"].dims, index)) or "base"
        print(f"  failed: {case}: {str(ds['error'].values[index]).splitlines()[0]}", file=sys.stderr)
    if failed.any():
        print(f"error: {int(failed.sum())} of {failed.size} cases failed (their errors: above and the 'error' variable "
              f"of {saved}); running the sweep again retries them", file=sys.stderr)
    return int(failed.any())


def _breaking_line(results: Path, start: float | None) -> str:
    """'ice breaking: ...' (ilss.analysis.breaking) for a run with bonds over the report's window; '' without."""
    import xarray as xr

    from .analysis.breaking import breaking_summary, has_bonds, ice_breaking

    with xr.open_dataset(results, engine="h5netcdf") as ds:
        if not has_bonds(ds):
            return ""
        try:
            return "ice breaking: " + breaking_summary(ice_breaking(ds, 0, start_s=start))
        except ValueError as err:
            return f"ice breaking: not counted: {err}"


def _view(path: Path) -> int:
    """ilss view: the viewer window on a results or 3DA file, until it is closed."""
    from .viewer.desktop import window_problem

    if not path.exists():
        raise FileNotFoundError(f"{path}: no such file")
    problem = window_problem()
    if problem is not None:
        print(f"error: the viewer window cannot open: {problem}. Without a display, 'ilss render' writes "
              "images and video.", file=sys.stderr)
        return 1
    from .viewer.window import main as view_main

    return view_main(path)


def _start_viewer(results: Path, con) -> None:
    """ilss run --view: the live viewer on the results file in its own process (a warning when it cannot)."""
    from .viewer.live import start_live_viewer

    log = results.with_name("viewer.log")
    proc = start_live_viewer(results, log, warn=lambda text: con.print(text, style="yellow", markup=False))
    if proc is not None:
        con.print(f"live view started (process {proc.pid}, messages in {log})", markup=False)


def _export(results: Path, threeda: str | None, vtk_dir: str | None) -> int:
    """ilss export: the results file as 3DA and/or ParaView files."""
    from .results import check_results_file

    check_results_file(results)
    if threeda is None and vtk_dir is None:
        raise ScenarioError("ilss export: say what to write: --3da FILE and/or --vtk DIR")
    if threeda is not None:
        from .io.threeda import export_3da

        _refuse_overwriting_input(threeda, results)
        frames = export_3da(results, threeda)
        print(f"wrote {threeda}: {frames} frames (3DA ANIMATION)")
    if vtk_dir is not None:
        from .io.vtk import export_vtk

        pvd = export_vtk(results, vtk_dir)
        print(f"wrote {pvd} (open it in ParaView)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
