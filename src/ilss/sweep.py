"""Parameter sweeps: every combination of a few scenario values, run on a Dask cluster.

A sweep file (TOML) names a base scenario and lists of values; the cases are their full product::

    base = "ship.toml"              # file (relative to the sweep file), "builtin:NAME", or a [base] table
    [parameters]
    speed_m_s = [0.5, 1.0]          # structures.0.motion.speed_m_s
    concentration = [0.4, 0.7]      # ice.concentration
    seed = [1, 2, 3]                # repeats
    "contact.friction_ice_structure" = [0.1, 0.2]   # any dotted scenario key (list items by number)
    [run]
    duration_s = 10.0               # overrides time.duration_s

Each case runs in ``OUTDIR/<case name>/`` (``results.nc``, ``case.json``); a case whose results file
is complete and holds the same scenario is not run again. Each attempt at a case writes into a private folder
and moves its files in at the end, so a worker killed mid-write or a case run twice at once spoils nothing.
``run_sweep`` gathers the loads of every case into one Dataset with a dimension per parameter
(``OUTDIR/sweep.nc``).

``drift_m_s`` (ice.drift_m_s along x) is the floes' initial velocity, which the water's drag takes away unless
held edges keep it; ice kept drifting past a fixed structure is swept with ``current_m_s`` (water.current_m_s
along x, which carries ice that starts at rest).
"""

from __future__ import annotations

import copy
import errno
import hashlib
import itertools
import json
import math
import os
import re
import shutil
import threading
import time as wallclock
import traceback
import tomllib
import uuid
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr
from pydantic import ValidationError

from .scenario import Scenario, ScenarioError, builtin_scenario, load_scenario, scenario_from_dict

try:
    import fcntl
except ImportError:  # Windows: no flock, so the folders of killed attempts are left in place
    fcntl = None

#: short parameter names and the scenario key each one sets
ALIASES: dict[str, tuple] = {
    "speed_m_s": ("structures", 0, "motion", "speed_m_s"),
    "concentration": ("ice", "concentration"),
    "thickness_m": ("ice", "thickness_m"),
    "diameter_m": ("ice", "diameter", "mean_m"),
    "drift_m_s": ("ice", "drift_m_s", 0),
    "current_m_s": ("water", "current_m_s", 0),
    "seed": ("seed",),
}
#: axis labels of the plots
LABELS = {"speed_m_s": "speed [m/s]", "concentration": "concentration [-]", "thickness_m": "thickness [m]",
          "diameter_m": "floe diameter [m]", "drift_m_s": "initial ice drift [m/s]",
          "current_m_s": "current [m/s]"}
#: environment of LocalCluster workers: one thread each (no oversubscription of the cores)
WORKER_ENV = {"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
#: prefix of the private folder of one attempt at a case, inside the case's folder
ATTEMPT_PREFIX = ".attempt-"
_TOP_KEYS = ("base", "parameters", "run")
_RUN_KEYS = ("duration_s",)


@dataclass
class Sweep:
    """A validated sweep: the base scenario (a dict), the parameter values and the run options."""

    path: Path
    base: dict
    parameters: dict[str, list]
    base_dir: Path | None = None  # mesh files of the base are relative to this folder
    run: dict = field(default_factory=dict)


def key_path(name: str) -> tuple:
    """The scenario key a parameter name sets: an alias or a dotted key (numbers index lists)."""
    if name in ALIASES:
        return ALIASES[name]
    return tuple(int(p) if p.isdigit() else p for p in name.split("."))


def _set(data: dict, path: tuple, value) -> None:
    """Set ``data[path] = value``; ValueError when the path runs through something that is not a table."""
    node = data
    for k, part in enumerate(path):
        last = k == len(path) - 1
        where = ".".join(map(str, path[:k])) or "the scenario"
        if isinstance(part, int):
            if not isinstance(node, list) or part >= len(node):
                n = len(node) if isinstance(node, list) else 0
                raise ValueError(f"{where} has {n} entries in the base scenario, no entry {part}")
        elif not isinstance(node, dict):
            raise ValueError(f"{where} is a value, not a table (no key '{part}' in it)")
        if last:
            node[part] = value
        else:
            if isinstance(part, str) and part not in node:
                node[part] = {}
            node = node[part]


def _is_subsequence(path: tuple, loc: tuple) -> bool:
    it = iter(loc)
    return all(any(p == q for q in it) for p in path)


def _line(text: str, name: str) -> int | None:
    """1-based line of ``name = ...`` in the [parameters] table of the sweep text, if found."""
    inside = False
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if line.startswith("["):
            inside = line.strip("[] ") == "parameters"
            continue
        m = re.match(r"""("[^"]*"|'[^']*'|[A-Za-z0-9_.-]+)\s*=""", line)
        if inside and m and m.group(1).strip("\"'") == name:
            return number
    return None


def _check_value(base: dict, name: str, path: tuple, value, where: str) -> None:
    """Refuse a value that is wrong on its own (unknown key, type, range); interactions fail at run time."""
    if "." not in name and name not in ALIASES and name not in Scenario.model_fields:
        raise ScenarioError(f"{where}: unknown parameter '{name}'; allowed: the short names {', '.join(ALIASES)}, or "
                            "a dotted scenario key (e.g. 'contact.friction_ice_structure', 'structures.0.heading_deg')")
    if name == "speed_m_s":
        structures = base.get("structures") or []
        if not structures:
            raise ScenarioError(f"{where}: the base scenario has no structure to move")
        kind = structures[0].get("motion", {}).get("kind", "fixed")
        if kind not in ("constant", "self_propelled"):
            raise ScenarioError(f"{where}: structures.0.motion.kind is '{kind}', which has no speed_m_s; "
                                "allowed: 'constant' or 'self_propelled' in the base scenario")
    data = copy.deepcopy(base)
    try:
        _set(data, path, value)
    except ValueError as err:
        raise ScenarioError(f"{where}: {err}") from None
    try:
        Scenario.model_validate(data)
    except ValidationError as err:
        own = [e for e in err.errors() if e["type"] == "extra_forbidden" or _is_subsequence(path, tuple(e["loc"]))]
        if own:
            try:
                scenario_from_dict(data, where)
            except ScenarioError as detail:
                raise ScenarioError(str(detail)) from None


def load_sweep(path) -> Sweep:
    """Read and check a sweep file; ScenarioError names the file, the line and the key."""
    path = Path(path).resolve()
    try:
        text = path.read_text(encoding="utf-8")
        raw = tomllib.loads(text)
    except OSError as err:
        raise ScenarioError(f"{path}: cannot read: {err.strerror}") from None
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError(f"{path}: not valid TOML: {err}") from None
    unknown = sorted(set(raw) - set(_TOP_KEYS))
    if unknown:
        raise ScenarioError(f"{path}: unknown key '{unknown[0]}'; allowed keys: {', '.join(_TOP_KEYS)}")
    # the base scenario
    spec = raw.get("base")
    base_dir = path.parent
    if spec is None:
        raise ScenarioError(f"{path}: key 'base' is missing: a scenario file, builtin:NAME or a [base] table")
    try:
        if isinstance(spec, dict):
            sc = scenario_from_dict(spec, f"{path} [base]")
        elif isinstance(spec, str) and spec.split(":", 1)[0] in ("builtin", "built-in") and ":" in spec:
            sc = builtin_scenario(spec.split(":", 1)[1])
        elif isinstance(spec, str):
            file = (path.parent / spec).resolve()
            sc, base_dir = load_scenario(file), file.parent
        else:
            raise ScenarioError(f"got {type(spec).__name__}; allowed: a file name, builtin:NAME or a table")
    except ScenarioError as err:
        raise ScenarioError(f"{path}: key 'base' = {spec!r}: {err}" if not isinstance(spec, dict) else str(err)) \
            from None
    base = sc.model_dump(exclude_none=True)
    # run options
    run = raw.get("run", {})
    if not isinstance(run, dict):
        raise ScenarioError(f"{path}: key 'run' must be a table")
    for key in run:
        if key not in _RUN_KEYS:
            raise ScenarioError(f"{path}: key 'run.{key}': unknown key; allowed keys here: {', '.join(_RUN_KEYS)}")
    if "duration_s" in run:
        _check_value(base, "run.duration_s", ("time", "duration_s"), run["duration_s"],
                     f"{path}: key 'run.duration_s' = {run['duration_s']!r}")
        base["time"]["duration_s"] = run["duration_s"]
        scenario_from_dict(base, f"{path}: the base with run.duration_s = {run['duration_s']!r}")  # e.g. its window
    # parameters
    params = raw.get("parameters", {})
    if not isinstance(params, dict):
        raise ScenarioError(f"{path}: key 'parameters' must be a table of lists")
    parameters: dict[str, list] = {}
    for name, values in params.items():
        line = _line(text, name)
        at = f"{path}, line {line}" if line else str(path)
        if isinstance(values, dict):  # a dotted key written bare (a.b = [...]) arrives as a nested table
            raise ScenarioError(f"{at}: key 'parameters.{name}': write dotted scenario keys in quotes, "
                                f'e.g. "{name}.{next(iter(values), "key")}" = [...]')
        if not isinstance(values, list) or not values:
            raise ScenarioError(f"{at}: key 'parameters.{name}' = {values!r}: must be a non-empty list of values")
        shown = [json.dumps(v) for v in values]
        if len(set(shown)) != len(shown):
            raise ScenarioError(f"{at}: key 'parameters.{name}' = {values!r}: a value is repeated")
        try:
            path_of = key_path(name)
        except ValueError:
            raise ScenarioError(f"{at}: key 'parameters.{name}': not a scenario key") from None
        for value in values:
            _check_value(base, name, path_of, value, f"{at}: key 'parameters.{name}' = {value!r}")
        parameters[name] = values
    sweep = Sweep(path, base, parameters, base_dir, run)
    _check_cases(sweep)
    return sweep


#: at most this many invalid cases are named when a sweep is refused
SHOWN_INVALID = 5


def _check_cases(sweep: Sweep) -> None:
    """Refuse a sweep with a case that is not a valid scenario (a value that clashes with the base or with another
    parameter's, e.g. a thickness above the element size), naming the cases and why, before any case runs."""
    bad, every = [], cases(sweep)
    for case in every:
        try:
            scenario_from_dict(case["scenario"], f"case {case['name']}")
        except ScenarioError as err:
            bad.append(str(err))
    if bad:
        more = f"; and {len(bad) - SHOWN_INVALID} more" if len(bad) > SHOWN_INVALID else ""
        raise ScenarioError(f"{sweep.path}: {len(bad)} of {len(every)} cases are not valid scenarios, so "
                            f"none was run: {'; '.join(bad[:SHOWN_INVALID])}{more}")


def _fmt(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        return value
    return json.dumps(value, separators=(",", ":"))


def case_dir(name: str) -> str:
    """The folder name of a case: its name with unsafe characters replaced (plus a hash if changed)."""
    safe = re.sub(r"[^A-Za-z0-9._=,+-]", "_", name) or "base"
    if safe != name or len(safe) > 150:
        safe = f"{safe[:120]}-{hashlib.sha1(name.encode()).hexdigest()[:10]}"
    return safe


def cases(sweep: Sweep) -> list[dict]:
    """Every case of the sweep: name, values, index (in the parameter lists), scenario dict and base_dir."""
    names = list(sweep.parameters)
    out = []
    for index in itertools.product(*(range(len(sweep.parameters[n])) for n in names)):
        values = {n: sweep.parameters[n][i] for n, i in zip(names, index)}
        name = ",".join(f"{n}={_fmt(v)}" for n, v in values.items()) or "base"
        data = copy.deepcopy(sweep.base)
        for n, v in values.items():
            _set(data, key_path(n), v)
        data["name"] = f"{sweep.base.get('name', 'scenario')} {name}"
        out.append({"name": name, "values": values, "index": index, "scenario": data,
                    "base_dir": None if sweep.base_dir is None else str(sweep.base_dir)})
    return out


def _finished(path: Path, case: dict) -> bool:
    """True if ``path`` is a complete results file of this case's scenario."""
    if not path.is_file():
        return False
    try:
        import h5netcdf

        with h5netcdf.File(path, "r", locking=False) as f:
            status, stored = f.attrs.get("status"), f.attrs.get("scenario")
        return status == "complete" and stored == scenario_from_dict(case["scenario"]).to_toml()
    except Exception:  # unreadable (a run killed while writing) or an invalid scenario: not finished
        return False


class _NoFlock(Exception):
    """The OS or the filesystem has no flock (Windows; NFS without lockd, Lustre mounted with noflock, ...)."""


#: what flock raises where the filesystem does not support it
_NO_FLOCK_ERRNO = {errno.ENOLCK, errno.ENOSYS, errno.EOPNOTSUPP, errno.EINVAL}


def _lock(path: Path, wait: bool = False):
    """``path`` opened and locked exclusively with flock, whose lock goes with the process that holds it (killed or
    not): the open file, or None where another process holds it (``wait=False``). Raises _NoFlock where there is no
    flock, OSError where the file cannot be opened."""
    if fcntl is None:
        raise _NoFlock("no fcntl")
    f = open(path, "a")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
        return f
    except BlockingIOError:
        f.close()
        return None
    except OSError as err:
        f.close()
        if err.errno in _NO_FLOCK_ERRNO:
            raise _NoFlock(str(err)) from err
        raise


#: this process's attempts: their folders (which no scan here removes, where flock is emulated per process, as on
#: NFS, and a thread's lock does not keep another thread of the same process out) and a lock between its threads
_LIVE: set[Path] = set()
_THREADS = threading.Lock()


@contextmanager
def _case_lock(folder: Path):
    """The case folder's own lock (``folder/.lock``; and between this process's threads), held briefly while
    attempts start and finish; only the threads' where there is no flock."""
    with _THREADS:
        try:
            held = _lock(folder / ".lock", wait=True)
        except _NoFlock:
            held = None
        try:
            yield
        finally:
            if held is not None:
                held.close()


def _start_attempt(folder: Path):
    """A new private folder ``folder/.attempt-<id>`` for one attempt at a case, and its flock (None where there is
    no flock). The folders of earlier attempts that no process holds any more (their workers were killed) are
    removed; without flock none is (it cannot tell a dead attempt from a live one)."""
    with _case_lock(folder):
        for old in folder.glob(ATTEMPT_PREFIX + "*"):
            if old in _LIVE or not old.is_dir():
                continue
            try:
                stale = _lock(old / ".lock")
            except (_NoFlock, OSError):  # no flock, or another user's folder: leave it
                stale = None
            if stale is not None:
                stale.close()
                shutil.rmtree(old, ignore_errors=True)
        work = folder / f"{ATTEMPT_PREFIX}{uuid.uuid4().hex}"
        work.mkdir()
        try:
            held = _lock(work / ".lock")
        except _NoFlock:
            held = None
        _LIVE.add(work)
    return work, held


def _finish_attempt(folder: Path, work: Path, held, case: dict, result: dict, where: str | None = None) -> dict:
    """Move the attempt's files (its record case.json among them) into the case's folder, results.nc last, in place
    of what an earlier attempt left there, so that a complete results.nc appears whole or not at all; then remove
    the attempt's folder. A failed attempt moves nothing where the folder already holds a complete result (another
    attempt at the same case finished first: the case is "skipped"). Returns the result, "failed" if the files
    could not be moved. where: the end of a failed run's traceback, kept in case.json only."""
    try:
        record = json.dumps({**result, "values": case["values"], **({"traceback": where} if where else {})},
                            indent=1) + "\n"
        with _case_lock(folder):
            if result["status"] != "complete" and _finished(folder / "results.nc", case):
                result = {**result, "status": "skipped", "error": None}
            else:
                (work / "case.json").write_text(record)
                made = {f.name for f in work.iterdir()} - {".lock"}
                for old in (folder / "results.nc", *folder.glob("loads_*.csv"), folder / "case.json"):
                    if old.name not in made:
                        old.unlink(missing_ok=True)
                for name in sorted(made, key=lambda n: n == "results.nc"):
                    os.replace(work / name, folder / name)
    except Exception as err:
        result = {**result, "status": "failed",
                  "error": f"its files could not be moved into {folder}: {type(err).__name__}: {err}"}
    finally:
        if held is not None:
            held.close()
        with _THREADS:
            _LIVE.discard(work)
        shutil.rmtree(work, ignore_errors=True)
    return result


def run_case(case: dict, outdir) -> dict:
    """Run one case in ``outdir/<case name>/`` (one Numba thread); never raises for a failed run.

    Returns {"name", "status": "complete" | "failed" | "skipped", "error", "seconds"}; "skipped" when the
    folder already holds a complete results file of the same scenario. Also written to case.json. The run writes
    into a private folder of its own (``_start_attempt``, ``_finish_attempt``), so an attempt killed, interrupted or
    run twice at once spoils no other's files.
    """
    t0 = wallclock.perf_counter()
    folder = Path(outdir) / case_dir(case["name"])
    if _finished(folder / "results.nc", case):
        return {"name": case["name"], "status": "skipped", "error": None, "seconds": 0.0}
    from .simulation import ResultsReporter, Simulation

    try:
        folder.mkdir(parents=True, exist_ok=True)
        work, held = _start_attempt(folder)
    except OSError as err:
        return {"name": case["name"], "status": "failed", "error": f"{folder}: {err}",
                "seconds": wallclock.perf_counter() - t0}
    status, error, where = "failed", "interrupted", None
    try:
        sc = scenario_from_dict(case["scenario"], f"case {case['name']}")
        with Simulation(sc, threads=1, base_dir=case.get("base_dir")) as sim:
            sim.reporters.append(ResultsReporter(sim, work / "results.nc"))
            sim.run()
        status, error = "complete", None
    except Exception as err:
        status, error, where = "failed", f"{type(err).__name__}: {err}", traceback.format_exc(limit=-4)
    finally:  # also on KeyboardInterrupt: what was written is kept
        result = _finish_attempt(folder, work, held, case, {
            "name": case["name"], "status": status, "error": error, "seconds": wallclock.perf_counter() - t0},
            where)
    return result


#: statistics of each load component (interval means over the steady window) that a sweep collects
COMPONENT_STATS = ("mean", "std", "min", "max")
#: the variables of ``summarize``, in sweep.nc whether or not a case completed
SUMMARY_KEYS = ("steady_start_s",) + tuple(
    f"resistance_{k}" for k in ("mean", "std", "max", "peak", "p95", "p99", "peak_frequency_Hz")) + tuple(
    f"{q}_{k}" for q in ("Fx", "Fy", "Fz", "Mx", "My", "Mz") for k in COMPONENT_STATS)


def summarize(path) -> dict[str, dict[str, float]]:
    """The loads of every structure in a results file, by the sweep's variable names [s, N, N m, Hz]: the steady
    window's start steady_start_s, resistance_{mean, std, max, peak} from loads.ice_resistance (max: the largest
    interval mean; peak: the largest of any time step), resistance_{p95, p99, peak_frequency_Hz} and
    {Fx, Fy, Fz, Mx, My, Mz}_{mean, std, min, max} (of the interval means) from analysis.statistics, all over the
    same steady window."""
    from .analysis.statistics import structure_statistics
    from .loads import ice_resistance

    with xr.open_dataset(path, engine="h5netcdf") as ds:
        stats = structure_statistics(ds)
        out = {}
        for r in ice_resistance(ds):
            per = stats[r.structure]
            s = per["resistance"]
            row = {"steady_start_s": r.start_s, "resistance_mean": r.mean_N, "resistance_std": r.std_N,
                   "resistance_max": r.largest_mean_N, "resistance_peak": r.peak_N, "resistance_p95": s.p95,
                   "resistance_p99": s.p99, "resistance_peak_frequency_Hz": s.peak_frequency_Hz}
            for q in ("Fx", "Fy", "Fz", "Mx", "My", "Mz"):
                row.update({f"{q}_{key}": getattr(per[q], key) for key in COMPONENT_STATS})
            out[r.structure] = row
    return out


def _attributes(name: str) -> dict[str, str]:
    """Units and description of a sweep variable named by ``summarize``."""
    if name == "steady_start_s":
        return {"units": "s", "long_name": "start of the case's steady window (loads.steady_start: the statistics "
                                           "run from it to the end)"}
    quantity, key = name.split("_", 1)
    if quantity == "resistance":
        what = "ice resistance (the load along the load axis)"
        if key == "peak":
            key = "largest of any time step (the contact model's impact force included)"
        elif key == "max":
            key = "largest interval mean"
    else:
        what = f"{quantity} (world axes; moments about the structure's reference point), of the interval means"
    units = "Hz" if key.endswith("Hz") else ("N m" if quantity.startswith("M") else "N")
    return {"units": units, "long_name": f"{what}, {key} over the steady window"}


def _client(scheduler, workers):
    """(client, things to close): a Client of ``scheduler`` (address, Client or cluster) or of a new LocalCluster."""
    from distributed import Client, LocalCluster

    if isinstance(scheduler, Client):
        return scheduler, []
    if scheduler is not None:
        client = Client(scheduler)
        return client, [client]
    cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                           env=dict(WORKER_ENV), dashboard_address=":0")
    client = Client(cluster)
    return client, [client, cluster]


def run_sweep(sweep: Sweep, outdir, scheduler=None, workers: int | None = None, progress: bool = True) -> xr.Dataset:
    """Run every unfinished case on Dask and gather the results into ``outdir/sweep.nc``.

    scheduler: a scheduler address (or a Client / cluster); default a LocalCluster of ``workers``
    one-thread processes (default: the CPU count). A case whose worker dies is run again by the
    scheduler; a failed case is printed and the others go on.
    """
    from distributed import as_completed
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    outdir = Path(outdir).resolve()
    outdir.mkdir(parents=True, exist_ok=True)
    todo = cases(sweep)
    console = Console(stderr=True)
    results: dict[str, dict] = {}
    pending = []
    for c in todo:
        if _finished(outdir / case_dir(c["name"]) / "results.nc", c):
            results[c["name"]] = {"name": c["name"], "status": "skipped", "error": None, "seconds": 0.0}
        else:
            pending.append(c)
    bar = Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                   console=console, disable=not progress)
    with bar:
        task = bar.add_task("cases", total=len(todo), completed=len(todo) - len(pending))
        if pending:
            client, closing = _client(scheduler, workers)
            try:
                futures = {client.submit(run_case, c, str(outdir), pure=False, retries=2): c for c in pending}
                for future in as_completed(futures):
                    name = futures[future]["name"]
                    try:
                        res = future.result()
                    except Exception as err:  # e.g. KilledWorker: the case took down its worker repeatedly
                        res = {"name": name, "status": "failed", "error": f"{type(err).__name__}: {err}",
                               "seconds": math.nan}
                    results[name] = res
                    if res["status"] == "failed":
                        console.print(f"[red]failed[/] {name}: {res['error']}")
                    bar.advance(task)
            finally:
                for thing in closing:
                    thing.close()
    ds = collect(sweep, outdir, results)
    ds.to_netcdf(outdir / "sweep.nc", engine="h5netcdf")
    return ds


def _coord(values: list) -> list:
    scalar = all(isinstance(v, (int, float, str)) for v in values)
    return values if scalar else [_fmt(v) for v in values]


def collect(sweep: Sweep, outdir, results: dict[str, dict] | None = None) -> xr.Dataset:
    """The sweep's Dataset from its case folders: the loads of ``summarize`` (steady_start_s [s],
    resistance_mean/std/max/peak/p95/p99 [N],
    Fx_mean ... Mz_max [N, N m]; NaN where a case failed), status ("complete", "skipped" = complete from an earlier
    run, "failed", "missing"), error, seconds.

    One dimension per parameter (seed included); a ``structure`` dimension only with several structures.
    """
    outdir = Path(outdir)
    names = list(sweep.parameters)
    shape = tuple(len(sweep.parameters[n]) for n in names)
    structures = [s["name"] for s in sweep.base.get("structures", [])]
    nstruct = max(1, len(structures))
    status = np.full(shape, "missing", dtype=object)
    error = np.full(shape, "", dtype=object)
    seconds = np.full(shape, np.nan)
    stats: dict[str, np.ndarray] = {}
    for case in cases(sweep):
        idx = case["index"]
        folder = outdir / case_dir(case["name"])
        res = (results or {}).get(case["name"])
        if res is None:
            res = {"status": "skipped" if _finished(folder / "results.nc", case) else "missing", "error": None,
                   "seconds": math.nan}
            if res["status"] == "missing" and (folder / "case.json").is_file():
                try:
                    record = json.loads((folder / "case.json").read_text())
                except (OSError, ValueError):
                    record = res
                # only a failure is taken from the record: one that says complete, whose results file is not a
                # complete one of this scenario, is of results gone or of another scenario ("missing")
                if record.get("status") == "failed":
                    res = record
        status[idx], error[idx] = res["status"], res.get("error") or ""
        seconds[idx] = math.nan if res.get("seconds") is None else res["seconds"]
        if res["status"] not in ("complete", "skipped"):
            continue
        try:
            summary = summarize(folder / "results.nc")
        except Exception as err:
            status[idx], error[idx] = "failed", f"results unreadable: {type(err).__name__}: {err}"
            continue
        for k, sname in enumerate(structures):
            for key, value in summary.get(sname, {}).items():
                arr = stats.setdefault(key, np.full(shape + (nstruct,), np.nan))
                arr[idx + (k,)] = value
    for key in SUMMARY_KEYS:
        stats.setdefault(key, np.full(shape + (nstruct,), np.nan))
    dims = tuple(names)
    data = {}
    for key, arr in stats.items():
        values, d = (arr[..., 0], dims) if len(structures) <= 1 else (arr, dims + ("structure",))
        data[key] = (d, values, _attributes(key))
    data["status"] = (dims, status.astype(str), {"long_name": "complete, skipped (complete before), failed"})
    data["error"] = (dims, error.astype(str), {"long_name": "why the case failed"})
    data["seconds"] = (dims, seconds, {"units": "s", "long_name": "wall-clock time of the case in this run"})
    coords = {n: _coord(sweep.parameters[n]) for n in names}
    if len(structures) > 1:
        coords["structure"] = structures
    attrs = {"sweep": str(sweep.path), "structure": ",".join(structures),
             "keys": json.dumps({n: ".".join(map(str, key_path(n))) for n in names}),
             "cases": int(np.prod(shape)), "failed": int((status == "failed").sum())}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def plot_sweep(ds: xr.Dataset, outdir) -> list[Path]:
    """PNG plots of the mean resistance against each numeric parameter but the seed (speed, thickness, concentration,
    drift, ...; the first parameter where none is numeric).

    One curve per combination of the other parameters (e.g. per concentration); over seeds the mean of
    the means, with error bars of their standard deviation.
    """
    from matplotlib.figure import Figure

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    mean = ds["resistance_mean"]
    if "structure" in mean.dims:
        mean = mean.isel(structure=0)
    dims = [d for d in mean.dims if d != "seed"]
    xs = [d for d in dims if np.issubdtype(ds[d].dtype, np.number)] or dims[:1]
    files = []
    for x in xs:
        m = mean.mean("seed", skipna=True) if "seed" in mean.dims else mean
        s = mean.std("seed", ddof=1, skipna=True) if "seed" in mean.dims and mean.sizes["seed"] > 1 else None
        others = [d for d in dims if d != x]
        fig = Figure(figsize=(6.4, 4.4), layout="constrained")
        ax = fig.subplots()
        for combo in itertools.product(*(range(ds.sizes[d]) for d in others)):
            sel = dict(zip(others, combo))
            label = ", ".join(f"{d}={_fmt(ds[d].values[i].item())}" for d, i in sel.items()) or None
            y = m.isel(sel) / 1e3
            err = None if s is None else s.isel(sel).values / 1e3
            ax.errorbar(ds[x].values, y.values, yerr=err, marker="o", capsize=3, label=label)
        ax.set_xlabel(LABELS.get(x, x))
        ax.set_ylabel("ice resistance [kN]")
        ax.grid(alpha=0.3)
        if others:
            ax.legend(fontsize="small")
        file = outdir / f"resistance_vs_{re.sub(r'[^A-Za-z0-9_.-]', '_', x)}.png"
        fig.savefig(file, dpi=120)
        files.append(file)
    return files
