"""Ice resistance against speed and concentration: a small sweep on Dask, its statistics and a report.

Run: python examples/sweep_and_report.py [OUTDIR]

The same with the command line:
    ilss sweep examples/sweep.toml -o OUTDIR          # all cases, OUTDIR/sweep.nc and plots
    ilss report OUTDIR/<case>/results.nc              # HTML report of one case
"""

import sys
from pathlib import Path

from ilss.analysis.statistics import structure_statistics
from ilss.report import build_report
from ilss.sweep import cases, load_sweep, plot_sweep, run_sweep



def main(out: Path) -> None:
    here = Path(__file__).resolve().parent

    # %% 1. The sweep: the barge example at two speeds and two concentrations (4 short cases)
    sweep = load_sweep(here / "sweep.toml")
    print(f"{len(cases(sweep))} cases:", ", ".join(c["name"] for c in cases(sweep)))

    # %% 2. Run every case on a local Dask cluster (two workers); a second call runs nothing new
    ds = run_sweep(sweep, out, workers=2, progress=False)
    print(ds[["resistance_mean", "resistance_std"]].to_dataframe())

    # %% 3. Plots: resistance against speed, one curve per concentration
    for png in plot_sweep(ds, out):
        print("plot:", png)

    # %% 4. One case in detail: statistics over the steady window and the HTML report
    case = out / sorted(p.name for p in out.iterdir() if (p / "results.nc").exists())[0] / "results.nc"
    stats = structure_statistics(case)
    for name, quantities in stats.items():
        r = quantities["resistance"]
        print(f"{name}: resistance {r.mean / 1e3:.2f} kN, std {r.std / 1e3:.2f} kN, p99 {r.p99 / 1e3:.2f} kN, "
              f"{r.peaks} peaks, peak frequency {r.peak_frequency_Hz:.2f} Hz")
    print("report:", build_report(case, out / "report.html"))


if __name__ == "__main__":  # Dask starts worker processes that import this file: run only here
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "sweep-example-out"))
