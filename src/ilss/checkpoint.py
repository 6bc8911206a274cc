"""Checkpoints: everything a Simulation needs to continue bit for bit, in one .npz written atomically.

A checkpoint holds every array and number of the Simulation and of its StructureSet (positions,
velocities, angular momenta, quaternions, forces of the current step, the pair list with its
tangential springs, the floe-structure spring slots, load sums, body motion), the body meshes,
the scenario as TOML, and how much of the results file and the load CSVs belonged to that moment.
It is written to a temporary file in the same folder and renamed over the old one, so a crash
leaves either the previous checkpoint or the new one, never half of one.

    save_checkpoint(sim, path, outputs)     # outputs: {"samples": k, "frames": m, "csv": [bytes, ...]}
    sim, outputs = load_checkpoint(path)    # a Simulation at the saved step
"""

from __future__ import annotations

import json
import os
import tomllib
import zipfile
from pathlib import Path

import numpy as np
import tomli_w

from .floes import FloeSet
from .mesh import TriMesh
from .scenario import ScenarioError, parse_scenario
from .structures import Body

#: attributes rebuilt from the scenario, not saved (objects and tables that construction recreates; "disk", which
#: elements turn, follows from R and the bonds, so a checkpoint of an older build resumes with this build's rule;
#: the buoyancy's cylinders, "hydro_R" and "hydro_rim", follow from R and the saved cell areas; the coupled water,
#: "sheet_water", is saved apart)
_DERIVED = {"scenario", "floes", "structures", "reporters", "timestep", "tables", "wave_dir", "threads", "bonds",
            "applied_force", "disk", "hydro_R", "hydro_rim", "sheet_water"}
#: the coupled water's attributes rebuilt on resume: its single-precision inverse follows from the double one, and
#: the water's acceleration is set at each step
_WATER_DERIVED = {"inverse", "heaving", "plan", "size", "rho_w", "water_az"}
_SCALARS = (bool, int, float, np.integer, np.floating, np.bool_)


def _state(obj, skip=()) -> tuple[dict[str, np.ndarray], dict[str, object]]:
    arrays, scalars = {}, {}
    for name, value in vars(obj).items():
        if name in skip:
            continue
        if isinstance(value, np.ndarray):
            arrays[name] = value
        elif isinstance(value, _SCALARS):
            scalars[name] = value.item() if isinstance(value, np.generic) else value
        elif isinstance(value, list) and all(isinstance(v, float) for v in value):
            scalars[name] = list(value)
    return arrays, scalars


def save_checkpoint(sim, path, outputs: dict) -> Path:
    """Write the state of ``sim`` to ``path`` (.npz) atomically; ``outputs`` says what was written so far."""
    path = Path(path)
    arrays, scalars = _state(sim, _DERIVED)
    st_arrays, st_scalars = _state(sim.structures, {"bodies", "surge", "moving"})
    data = {f"sim.{k}": v for k, v in arrays.items()}
    data.update({f"structures.{k}": v for k, v in st_arrays.items()})
    if sim.bonds is not None:
        bond_arrays, bond_scalars = _state(sim.bonds, {"law"})
        data.update({f"bonds.{k}": v for k, v in bond_arrays.items()})
        scalars["bonds.broken_total"] = bond_scalars["broken_total"]
    if sim.sheet_water is not None:
        water_arrays, water_scalars = _state(sim.sheet_water, _WATER_DERIVED)
        data.update({f"water.{k}": v for k, v in water_arrays.items()})
        scalars.update({f"water.{k}": v for k, v in water_scalars.items()})
    for k, body in enumerate(sim.structures.bodies):
        data[f"body{k}.vertices"] = body.mesh.vertices
        data[f"body{k}.triangles"] = body.mesh.triangles
    meta = {"scalars": scalars, "structure_scalars": st_scalars, "outputs": outputs,
            "scenario": sim.scenario.to_toml(), "density": float(np.median(sim.m / sim.vol))}
    data["meta"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as fh:
        np.savez(fh, **data)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    return path


def load_checkpoint(path, threads: int | None = None):
    """(Simulation at the saved step, outputs dict) from a checkpoint written by save_checkpoint."""
    from .simulation import Simulation

    try:
        with np.load(Path(path)) as npz:
            data = {k: npz[k] for k in npz.files}
        meta = json.loads(data.pop("meta").tobytes().decode())
        text = meta["scenario"]
    except (OSError, EOFError, ValueError, KeyError, zipfile.BadZipFile) as err:
        raise ScenarioError(f"{path}: unreadable checkpoint ({type(err).__name__}: {err}); start the run afresh "
                            "(without --resume, with --overwrite)") from err
    if "sheet_heave_model" not in text:  # from before the coupled water: each element's own heave added mass
        data_toml = tomllib.loads(text)
        data_toml.setdefault("hydro", {})["sheet_heave_model"] = "local"
        text = tomli_w.dumps(data_toml)
    scenario = parse_scenario(text, f"{path} (scenario)")
    sim_arrays = {k[4:]: v for k, v in data.items() if k.startswith("sim.")}
    st_arrays = {k[11:]: v for k, v in data.items() if k.startswith("structures.")}
    floes = FloeSet.from_arrays(sim_arrays["R"], sim_arrays["r"], meta["density"], sim_arrays["x"],
                                sim_arrays["q"], sim_arrays["v"], sim_arrays["w"])
    floes.bonds, floes.bond_width = sim_arrays["bond_pairs"], sim_arrays["bond_width"]
    floes.fixed = sim_arrays["mobile"][:, 0] == 0  # so the coupled water is formed without them, as when saved
    if "cell_area" in sim_arrays:
        floes.cell_area = sim_arrays["cell_area"]
    elif scenario.ice.field != "floes":  # from before the cells: its elements carry their own volume, and it says so
        scenario.ice.level.ice_per_cell = False
    bond_arrays = {k[6:]: v for k, v in data.items() if k.startswith("bonds.")}
    bodies = []
    for k, st in enumerate(scenario.structures):
        mesh = TriMesh(data[f"body{k}.vertices"], data[f"body{k}.triangles"], st.name)
        bodies.append(Body(st.name, mesh, np.array(st.position_m, float), st.heading_deg,
                           np.array(st.reference_point_m, float), st.motion, st.friction))
    # every force, pair list and the coupled water's inverse come from the checkpoint: none is formed here
    sim = Simulation(scenario, floes=floes, threads=threads, bodies=bodies, initial_forces=False)
    # a checkpoint from before the crushed overlap (7 numbers per spring slot) resumes with none crushed
    old = sim_arrays["slots"]
    sim_arrays["slots"] = np.concatenate([old, np.zeros(old.shape[:2] + (sim.slots.shape[2] - old.shape[2],))], 2)
    for name, value in sim_arrays.items():
        setattr(sim, name, value.copy())
    for name, value in meta["scalars"].items():
        if name.startswith("bonds."):
            setattr(sim.bonds, name[6:], value)
        elif name.startswith("water."):
            setattr(sim.sheet_water, name[6:], value)
        else:
            setattr(sim, name, value)
    for name, value in bond_arrays.items():
        setattr(sim.bonds, name, value.copy())
    for name, value in data.items():
        if name.startswith("water."):
            setattr(sim.sheet_water, name[6:], value.copy())
    if sim.sheet_water is not None and "water.exact" in data:
        sim.sheet_water._fresh = True  # its single-precision inverse from the saved one
        sim.sheet_water.water_az = np.zeros(len(sim.sheet_water.idx))
        if "water.left" not in data:  # from before the pending updates: all of them in the inverse
            sim.sheet_water.left = sim.sheet_water.right = np.zeros((len(sim.sheet_water.idx), 0))
    for name, value in st_arrays.items():
        setattr(sim.structures, name, value.copy())
    for name, value in meta["structure_scalars"].items():
        setattr(sim.structures, name, value)
    return sim, meta["outputs"]
