"""Benchmark: Numba's threading layers when another process shares the cores for a while.

    python bench/threading_layers.py [--layers tbb omp workqueue] [--threads 2] [--alone 15] [--shared 20] [--after 30]

For each layer (in its own process, NUMBA_THREADING_LAYER=layer) the built-in default scenario runs with
`--threads` Numba threads: `--alone` s on its own, `--shared` s beside a busy process, then `--after` s on its
own again. Prints the median milliseconds per step of the batches (256 steps) in each phase, and after/alone:
a layer that recovers when the cores are free again gives about 1. This is why ilss.kernels puts OpenMP before
TBB in Numba's threading-layer priority.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

BATCH = 256


def measure(threads: int, alone: float, shared: float, after: float) -> None:
    """In this process: median ms/step in each phase, printed as 'layer alone shared after'."""
    import numba

    from ilss.scenario import builtin_scenario
    from ilss.simulation import Simulation

    sim = Simulation(builtin_scenario("default"), threads=threads)
    sim.step(BATCH)  # compile and warm up
    phases: dict[str, list[float]] = {"alone": [], "shared": [], "after": []}
    busy = None
    t0 = time.perf_counter()
    while (elapsed := time.perf_counter() - t0) < alone + shared + after:
        phase = "alone" if elapsed < alone else "shared" if elapsed < alone + shared else "after"
        if phase == "shared" and busy is None:
            busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
        if phase == "after" and busy is not None:
            busy.kill()
            busy.wait()
            busy = None
        start = time.perf_counter()
        sim.step(BATCH)
        phases[phase].append(1e3 * (time.perf_counter() - start) / BATCH)
    print(numba.threading_layer(), *(f"{statistics.median(v):.3f}" for v in phases.values()), flush=True)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--layers", nargs="+", default=["tbb", "omp", "workqueue"])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--alone", type=float, default=15.0)
    ap.add_argument("--shared", type=float, default=20.0)
    ap.add_argument("--after", type=float, default=30.0)
    ap.add_argument("--measure", action="store_true", help=argparse.SUPPRESS)  # the child process
    args = ap.parse_args(argv)
    if args.measure:
        measure(args.threads, args.alone, args.shared, args.after)
        return
    print(f"{'layer':<10}{'alone':>10}{'shared':>10}{'after':>10}{'after/alone':>13}   [ms per step]")
    for layer in args.layers:
        res = subprocess.run([sys.executable, __file__, "--measure", "--threads", str(args.threads), "--alone",
                              str(args.alone), "--shared", str(args.shared), "--after", str(args.after)],
                             env={**os.environ, "NUMBA_THREADING_LAYER": layer}, capture_output=True, text=True)
        if res.returncode:
            print(f"{layer:<10}not available: {res.stderr.strip().splitlines()[-1]}")
            continue
        name, *ms = res.stdout.split()
        a, s, f = map(float, ms)
        print(f"{name:<10}{a:>10.2f}{s:>10.2f}{f:>10.2f}{f / a:>13.2f}")


if __name__ == "__main__":
    main()
