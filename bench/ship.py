"""Ship benchmark: the default icebreaker crossing a broken-ice field of N floes, with and without the hull.

The field (lognormal floes, mean diameter 4 m, h = 0.5 m, concentration 0.6) surrounds the ship, which
moves at 4 m/s; the floes the hull overlaps at t = 0 are left out. A warm-up of --warmup seconds with the
hull brings the bow into contact; from that state the run is timed with the hull (continuing) and without
it (the same floes), so the ratio of the two rates is the cost of the hull. The share of the step spent in the
floe-triangle kernels (contacts and load reduction) is timed separately on the same state. Medians of
several runs, side by side.

    python bench/ship.py --n 10000 100000 --repeats 3 --steps 300 --warmup 2.0
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

from ilss.floes import FloeSet
from ilss.scenario import scenario_from_dict
from ilss.simulation import Simulation
from ilss.structures import Body


def scenario(n: int, seed: int = 1):
    mean_d = 4.0
    area = n * math.pi * (mean_d**2 + 1.5**2) / 4 / 0.6
    width = max(200.0, math.sqrt(area / 2.5))
    length = area / width
    return scenario_from_dict({
        "name": f"ship-{n}", "seed": seed,
        "domain": {"x_min": -length / 2, "x_max": length / 2, "y_min": -width / 2, "y_max": width / 2,
                   "z_min": -12, "z_max": 6},
        "ice": {"concentration": 0.6, "thickness_m": 0.5,
                "diameter": {"distribution": "lognormal", "mean_m": mean_d, "spread_m": 1.5, "min_m": 2.0,
                             "max_m": 10.0}},
        "structures": [{"name": "icebreaker", "motion": {"kind": "constant", "speed_m_s": 4.0}}],
    })


def structure_seconds(sim: Simulation, calls: int = 50) -> float:
    """Seconds per step of the floe-triangle kernels alone, on the current state (forces restored after)."""
    force, torque = sim.force.copy(), sim.torque.copy()
    t0 = time.perf_counter()
    for _ in range(calls):
        sim._structure_forces(sim.dt)
    wall = (time.perf_counter() - t0) / calls
    sim.force[:], sim.torque[:] = force, torque
    return wall


def warmed_up(sc, seconds: float) -> tuple[FloeSet, list[Body]]:
    """The floes and the ship after ``seconds`` of the ship pushing into the field."""
    sim = Simulation(sc)
    sim.step(int(round(seconds / sim.dt)))
    floes = FloeSet(sim.R.copy(), sim.r.copy(), np.full(sim.n, sc.ice.density_kg_m3), sim.x.copy(), sim.q.copy(),
                    sim.v.copy(), sim.w.copy())
    bodies = [Body(b.name, b.mesh, b.position + d, b.heading_deg, b.reference_point, b.motion, b.friction)
              for b, d in zip(sim.structures.bodies, sim.structures.disp)]
    return floes, bodies


def one_run(sc, floes, bodies, steps: int) -> dict:
    sim = Simulation(sc, floes=floes, bodies=bodies)
    sim.step(20)  # lists outside the timing
    t0 = time.perf_counter()
    sim.step(steps)
    wall = time.perf_counter() - t0
    out = {"rate": sim.n * steps / wall, "step_s": wall / steps, "n": sim.n, "threads": sim.threads,
           "hull_contacts": sim.structure_contacts}
    if bodies:
        out["kernel_s"] = structure_seconds(sim)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, nargs="+", default=[10000, 100000])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--warmup", type=float, default=2.0, help="simulated seconds before the timing")
    args = ap.parse_args()
    print("| floes | threads | with hull [floe-steps/s] | without [floe-steps/s] | hull cost | "
          "floe-triangle kernels / step | hull contacts |")
    print("|---|---|---|---|---|---|---|")
    for n in args.n:
        sc = scenario(n)
        floes, bodies = warmed_up(sc, args.warmup)
        with_hull, without = [], []
        for _ in range(args.repeats):  # alternate, so drifts of the machine hit both alike
            with_hull.append(one_run(sc, floes, bodies, args.steps))
            without.append(one_run(sc, floes, [], args.steps))
        rate_h = statistics.median(r["rate"] for r in with_hull)
        rate_0 = statistics.median(r["rate"] for r in without)
        share = statistics.median(r["kernel_s"] / r["step_s"] for r in with_hull)
        print(f"| {with_hull[0]['n']} | {with_hull[0]['threads']} | {rate_h:.3g} | {rate_0:.3g} | "
              f"{rate_0 / rate_h - 1:+.1%} | {share:.1%} | {with_hull[-1]['hull_contacts']} |", flush=True)


if __name__ == "__main__":
    main()
