"""Benchmark: a bonded sheet of about 200k disks broken by the default hull.

    python bench/level_ice.py [--threads 2] [--steps 100] [--repeats 5] [--disks 200000]

Reports disk-steps per second of the whole step (medians of the repeats) and the time of the bond kernels
(forces, bending tensors, failure, gather) against the floe-floe contact kernel, on the same state. No peer
runs this problem (LIGGGHTS and Yade have no dilated disks or sheet bonds of this kind), so the numbers stand
alone.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numba

from ilss.kernels import contact
from ilss.scenario import scenario_from_dict
from ilss.simulation import Simulation


def scenario(disks: int) -> dict:
    d, h, width = 0.5, 0.4, 120.0
    length = disks * (math.sqrt(3) / 2 * d * d) / width
    return {
        "name": "bench-level-ice",
        "domain": {"x_min": -100.0, "x_max": 80.0 + length, "y_min": -width / 2 - 5, "y_max": width / 2 + 5,
                   "z_min": -12.0, "z_max": 6.0, "periodic_x": False, "periodic_y": False},
        # the bow (waterline tip at x = 78.7 m) starts 8.7 m into the sheet
        "ice": {"field": "level", "thickness_m": h,
                "region": {"x_min": 70.0, "x_max": 70.0 + length, "y_min": -width / 2, "y_max": width / 2},
                "level": {"element_diameter_m": d, "fixed_edges": ["x_max", "y_min", "y_max"]}},
        # the coupled water's matrix takes at most 10 000 elements: this sheet has each element's own added mass
        "hydro": {"sheet_heave_model": "local"},
        "structures": [{"name": "icebreaker", "shape": {"kind": "icebreaker"},
                        "motion": {"kind": "constant", "speed_m_s": 2.0}}],
        "time": {"duration_s": 10.0},
    }


def median_time(fn, repeats: int) -> float:
    """The median wall time of repeats calls of fn [s] (also used by bench/sheet_water.py)."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--threads", type=int, default=min(2, numba.config.NUMBA_NUM_THREADS))
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--disks", type=int, default=200_000)
    args = ap.parse_args()
    t0 = time.perf_counter()
    sim = Simulation(scenario_from_dict(scenario(args.disks)), threads=args.threads)
    setup = time.perf_counter() - t0
    sim.step(200)  # compile and let the bow touch the ice
    step = median_time(lambda: sim.step(args.steps), args.repeats) / args.steps
    bonds = median_time(lambda: [sim.bonds.apply(sim) for _ in range(args.steps)], args.repeats) / args.steps
    c = sim.scenario.contact

    def pairs():
        for _ in range(args.steps):
            contact.pair_forces(sim.pi, sim.pj, sim.pair_skip, sim.hist, sim.x, sim.v, sim.w, sim.nrm, sim.props,
                                sim.box, sim.periodic, c.tangential_ratio, sim.zeta, c.friction_ice_ice, sim.dt,
                                sim.fbuf, sim.tbuf, sim.crange, sim.spill_j, sim.spill_f, sim.nspill, sim.pair_stats)

    pair = median_time(pairs, args.repeats) / args.steps
    print(f"{sim.n} disks, {sim.bonds.n} bonds ({sim.bonds.intact_count} intact), {len(sim.pj)} listed pairs, "
          f"{sim.threads} threads, dt = {sim.dt:.3g} s, set-up {setup:.1f} s, broken so far {sim.bonds.broken_total}")
    print(f"step: {step * 1e3:.2f} ms  ->  {sim.n / step:.3g} disk-steps/s")
    print(f"bonds (forces, bending tensors, failure, gather): {bonds * 1e3:.2f} ms = {bonds / step:.0%} of a step, "
          f"{bonds / sim.bonds.n * 1e9:.0f} ns per bond")
    print(f"floe-floe contacts (pair list, bonded pairs skipped): {pair * 1e3:.2f} ms = {pair / step:.0%} of a step, "
          f"{pair / max(len(sim.pj), 1) * 1e9:.0f} ns per listed pair")
    print(f"bonds / contacts: {bonds / pair:.2f}")


if __name__ == "__main__":
    main()
