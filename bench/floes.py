"""Disk-mode benchmark: N dilated-disk floes at concentration 0.8 in water, floe-steps per second.

A periodic field of lognormal floes (mean diameter 6 m, h = 0.5 m) in a current, with
random initial drift so that floes collide; buoyancy (micro-elements), drag, added mass; calm water, or with
--wave-height an Airy wave about 60 m long (a whole number of them across the box) along x. Reports the median
of several runs for each N and thread count, the contacts per floe and the memory held per floe by the
simulation's arrays.

    python bench/floes.py --n 10000 100000 --threads 1 2 --repeats 5 --steps 200
    python bench/floes.py --n 10000 --threads 1 --wave-height 1
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

from ilss.scenario import scenario_from_dict
from ilss.simulation import Simulation


def scenario(n: int, seed: int = 1, wave_height_m: float = 0.0):
    mean_d = 6.0
    side = math.sqrt(n * math.pi * (mean_d**2 + 2.0**2) / 4 / 0.8)
    waves = {"height_m": wave_height_m, "length_m": side / max(1, round(side / 60.0))}
    return scenario_from_dict({
        "name": f"floes-{n}", "seed": seed,
        "domain": {"x_min": 0, "x_max": side, "y_min": 0, "y_max": side, "z_min": -3, "z_max": 3},
        "ice": {"concentration": 0.8, "thickness_m": 0.5,
                "diameter": {"distribution": "lognormal", "mean_m": mean_d, "spread_m": 2.0, "min_m": 2.0,
                             "max_m": 15.0}},
        "water": {"current_m_s": [0.3, 0.1, 0.0], "waves": waves},
    })


def memory_per_floe(sim: Simulation) -> float:
    """Bytes held by the simulation's numpy arrays per floe."""
    total = sum(a.nbytes for a in vars(sim).values() if isinstance(a, np.ndarray))
    return total / sim.n


def one_run(n: int, threads: int, steps: int, wave_height_m: float = 0.0) -> dict:
    sim = Simulation(scenario(n, wave_height_m=wave_height_m), threads=threads)
    rng = np.random.default_rng(0)
    sim.v[:, :2] += rng.normal(0.0, 0.5, (sim.n, 2))
    sim.step(20)  # first contacts and neighbour lists outside the timing
    t0 = time.perf_counter()
    sim.step(steps)
    wall = time.perf_counter() - t0
    return {"rate": sim.n * steps / wall, "contacts": 2 * sim.contacts / sim.n, "n": sim.n,
            "bytes": memory_per_floe(sim), "dt": sim.dt}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, nargs="+", default=[10000, 100000])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--wave-height", type=float, default=0.0, help="Airy wave height H [m] (0: calm water)")
    args = ap.parse_args()
    one_run(2000, 1, 5, args.wave_height)  # compile
    print(f"{'N':>8} {'threads':>7} {'floe-steps/s (median)':>22} {'min':>9} {'max':>9} "
          f"{'contacts/floe':>13} {'bytes/floe':>10}")
    for n in args.n:
        for th in args.threads:
            runs = [one_run(n, th, args.steps, args.wave_height) for _ in range(args.repeats)]
            rates = [r["rate"] for r in runs]
            print(f"{runs[0]['n']:>8} {th:>7} {statistics.median(rates):>22.3g} {min(rates):>9.3g} "
                  f"{max(rates):>9.3g} {runs[0]['contacts']:>13.2f} {runs[0]['bytes']:>10.0f}", flush=True)


if __name__ == "__main__":
    main()
