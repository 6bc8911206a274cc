"""Moving hull through a layer of spheres: ILSS-DEM and LIGGGHTS side by side, with and without the hull.

N spheres (d = 2 m) lie in the plane z = 0 at area fraction 0.6 with random in-plane velocities
(0.5 m/s per component), no gravity, no water, x and y periodic; the default icebreaker hull (1588
triangles, STL for LIGGGHTS) moves through them at 4 m/s. Both engines use the same linear
spring-dashpot (Kn, Kt = 2/7 Kn, restitution 0.3 between spheres, friction 0.1), the same hull
stiffness (our structure_stiffness_factor = 1) and time step and skin. Each case runs STEPS steps
after a short start; the report gives particle-steps per second with and without the hull, the
hull's extra cost, and the ratio ours/LIGGGHTS, as medians of --repeats runs.

    python bench/ship_peer.py --n 10000 --np 1 2 --repeats 3
"""

from __future__ import annotations

import argparse
import math
import shutil
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from ilss.floes import FloeSet
from ilss.hullforms import icebreaker_hull
from ilss.packing import place_disks
from ilss.scenario import Motion, scenario_from_dict
from ilss.simulation import Simulation
from ilss.structures import Body, clear_of_structures

D, RHO, KN, MU, E_REST, SPEED, DT, SKIN = 2.0, 920.0, 1.0e7, 0.1, 0.3, 4.0, 1.0e-3, 0.2
STEPS = 2000
MASS = RHO * math.pi * D**3 / 6


def damping_ratio() -> float:
    return -math.log(E_REST) / math.sqrt(math.pi**2 + math.log(E_REST) ** 2)


def field(n: int, seed: int = 1) -> tuple[np.ndarray, np.ndarray, tuple[float, float], Body]:
    """Sphere centres (z = 0) and velocities around the hull, the box (Lx, Ly) and the hull body."""
    area = n * math.pi * D**2 / 4 / 0.6
    ly = max(120.0, math.sqrt(area / 3))
    lx = area / ly
    rng = np.random.default_rng(seed)
    packed = place_disks(rng, np.full(n, D), -lx / 2, lx / 2, -ly / 2, ly / 2, periodic_x=True, periodic_y=True)
    x = np.column_stack([packed.centres, np.zeros(len(packed.centres))])
    hull = Body("hull", icebreaker_hull(), np.zeros(3))
    floes = FloeSet.from_arrays(np.zeros(len(x)), np.full(len(x), D / 2), RHO, x)
    floes, _ = clear_of_structures(floes, [hull], clearance=0.05)
    v = np.zeros_like(floes.x)
    v[:, :2] = rng.uniform(-0.5, 0.5, (floes.n, 2))
    return floes.x, v, (lx, ly), hull


def ours(x, v, box, hull, with_hull: bool, threads: int) -> float:
    zeta = damping_ratio()
    sc = scenario_from_dict({
        "gravity_m_s2": 0.0,
        "domain": {"x_min": -box[0] / 2, "x_max": box[0] / 2, "y_min": -box[1] / 2, "y_max": box[1] / 2,
                   "z_min": -15.0, "z_max": 10.0},
        "water": {"enabled": False},
        "contact": {"normal_stiffness_N_m": KN, "damping_ratio": zeta, "structure_damping_ratio": zeta,
                    "friction_ice_ice": MU, "friction_ice_structure": MU, "tangential_ratio": 2 / 7,
                    "structure_stiffness_factor": 1.0},
        "time": {"dt_s": DT},
    })
    floes = FloeSet.from_arrays(np.zeros(len(x)), np.full(len(x), D / 2), RHO, x, v=v)
    body = Body("hull", hull.mesh, hull.position, motion=Motion(kind="constant", speed_m_s=SPEED))
    sim = Simulation(sc, floes=floes, threads=threads, skin=SKIN, bodies=[body] if with_hull else [])
    sim.step(100)
    t0 = time.perf_counter()
    sim.step(STEPS)
    return sim.n * STEPS / (time.perf_counter() - t0)


def liggghts_input(n_atoms: int, box, with_hull: bool) -> str:
    zeta = damping_ratio()
    meff = MASS / 2
    gamman = 2 * zeta * math.sqrt(KN / meff)  # LIGGGHTS: damping force = gamman m_eff v_n
    lines = [
        "atom_style granular", "atom_modify map array", "boundary p p f", "newton off",
        "communicate single vel yes", "processors * * 1", "units si", "read_data data.ship",
        f"neighbor {SKIN} bin", "neigh_modify delay 0",
        f"fix m1 all property/global kn peratomtypepair 1 {KN}",
        f"fix m2 all property/global kt peratomtypepair 1 {KN * 2 / 7}",
        f"fix m3 all property/global gamman peratomtypepair 1 {gamman}",
        "fix m4 all property/global gammat peratomtypepair 1 0.0",
        f"fix m5 all property/global coefficientFriction peratomtypepair 1 {MU}",
        "pair_style gran model hooke/stiffness tangential history tangential_damping off", "pair_coeff * *",
        f"timestep {DT}",
    ]
    if with_hull:
        lines += [
            "fix hull all mesh/surface file hull.stl type 1",
            "fix wall all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes hull "
            "tangential_damping off",
            f"fix move all move/mesh mesh hull linear {SPEED} 0.0 0.0",
        ]
    lines += [
        "fix integr all nve/sphere", "compute cn all contact/atom", "compute cnavg all reduce ave c_cn",
        "thermo_style custom step atoms ke c_cnavg cpu", "thermo 500", "thermo_modify lost warn norm no",
        "run 100", f"run {STEPS}",
    ]
    return "\n".join(lines) + "\n"


def liggghts(x, v, box, hull, with_hull: bool, nprocs: int, work: Path) -> float:
    exe = shutil.which("liggghts")
    if exe is None:
        raise SystemExit("liggghts not found (apt-get install -y liggghts)")
    work.mkdir(parents=True, exist_ok=True)
    _stl(hull, work / "hull.stl")
    rows = "\n".join(f"{k + 1} 1 {D} {RHO} {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}" for k, p in enumerate(x))
    vel = "\n".join(f"{k + 1} {u[0]:.9g} {u[1]:.9g} {u[2]:.9g} 0 0 0" for k, u in enumerate(v))
    (work / "data.ship").write_text(
        f"LIGGGHTS data\n\n{len(x)} atoms\n1 atom types\n\n{-box[0] / 2} {box[0] / 2} xlo xhi\n"
        f"{-box[1] / 2} {box[1] / 2} ylo yhi\n-15 10 zlo zhi\n\nAtoms\n\n{rows}\n\nVelocities\n\n{vel}\n")
    (work / "in.ship").write_text(liggghts_input(len(x), box, with_hull))
    cmd = [exe] if nprocs == 1 else ["mpirun", "--allow-run-as-root", "-np", str(nprocs), exe]
    res = subprocess.run(cmd + ["-in", "in.ship", "-log", "log.ship"], cwd=work, capture_output=True, text=True,
                         env={"OMP_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"})
    log = (work / "log.ship").read_text(errors="replace") if (work / "log.ship").exists() else res.stdout
    loops = [line.split() for line in log.splitlines() if line.startswith("Loop time of")]
    if res.returncode != 0 or len(loops) < 2:
        raise SystemExit(f"LIGGGHTS failed in {work}:\n" + "\n".join(log.splitlines()[-20:]) + res.stderr[-2000:])
    return len(x) * STEPS / float(loops[-1][3])


def _stl(hull: Body, path: Path) -> None:
    """ASCII STL of the placed hull."""
    m = hull.placed()
    tri = m.vertices[m.triangles]
    out = ["solid hull"]
    for t, nrm in zip(tri, m.normals):
        out.append(f"facet normal {nrm[0]:.9g} {nrm[1]:.9g} {nrm[2]:.9g}\n outer loop")
        out.extend(f"  vertex {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}" for p in t)
        out.append(" endloop\nendfacet")
    out.append("endsolid hull")
    path.write_text("\n".join(out) + "\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, nargs="+", default=[10000])
    ap.add_argument("--np", type=int, nargs="+", default=[1, 2], help="cores: our threads / LIGGGHTS ranks")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    print("| N | cores | engine | with hull [p-steps/s] | without | hull cost |")
    print("|---|---|---|---|---|---|")
    for n in args.n:
        x, v, box, hull = field(n)
        for cores in args.np:
            res: dict = {}
            with tempfile.TemporaryDirectory() as tmp:
                for rep in range(args.repeats):
                    for with_hull in (True, False):
                        res.setdefault(("ours", with_hull), []).append(ours(x, v, box, hull, with_hull, cores))
                        res.setdefault(("liggghts", with_hull), []).append(
                            liggghts(x, v, box, hull, with_hull, cores, Path(tmp) / f"r{rep}{with_hull}"))
            med = {k: statistics.median(r) for k, r in res.items()}
            for eng in ("ours", "liggghts"):
                name = "ILSS-DEM" if eng == "ours" else "LIGGGHTS 3.8"
                print(f"| {len(x)} | {cores} | {name} | {med[eng, True]:.3g} | {med[eng, False]:.3g} | "
                      f"{med[eng, False] / med[eng, True] - 1:+.0%} |")
            print(f"| {len(x)} | {cores} | ratio ours/LIGGGHTS | **{med['ours', True] / med['liggghts', True]:.2f}**"
                  f" | {med['ours', False] / med['liggghts', False]:.2f} | |", flush=True)


if __name__ == "__main__":
    main()
