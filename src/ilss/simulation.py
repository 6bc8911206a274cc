"""The Simulation: owns the state arrays, advances them, calls reporters.

    sim = Simulation(scenario)                 # ice field generated from the scenario
    sim.reporters.append(ResultsReporter(sim, "out/results.nc"))
    sim.run()                                  # or sim.step(100)

One step: half kick + drift (Verlet), neighbour list rebuilt when a floe moved more
than skin/2, forces (gravity, hydrodynamics, walls, floe pairs), second half kick.
Every part of a step is a Numba kernel over flat arrays; Python only sequences them.
"""

from __future__ import annotations

import math
import os
import shutil
import signal
import threading
import time as wallclock
import warnings
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np

from .bonds import BondSet, bond_law
from .floes import FloeSet, airy_wave, carried_volume, generate_ice_field, inertia, volume
from .flow import StructureFlow
from .kernels import contact, grid, hydro, integrate
from .kernels import flow as kflow
from .kernels import structure as kstructure
from .empirical import characteristic_length
from .material import ice_properties
from .scenario import Scenario, ScenarioError, ScenarioWarning
from .sheet_water import SheetWater
from .structures import Body, StructureSet, build_bodies, clear_of_structures, held_floes_reaching_structures


class SimulationStopped(RuntimeError):
    """Raised when a run cannot go on; the message says why and what to change."""


class SimulationUnstable(SimulationStopped):
    """Raised when a run goes unstable; the message is the diagnosis."""


@dataclass(frozen=True)
class TimeStep:
    """The chosen time step and the contact duration behind it [s]."""

    dt: float
    contact_duration: float
    limit: float  # largest accepted dt
    limited_by: str = "floe-floe contacts"  # what the contact duration is the duration of


def contact_duration(k, mstar, zeta):
    """Duration of a head-on linear spring-dashpot contact, force clipped at zero [s].

    t_c = (w0 t*)/w0 with w0 = sqrt(K/m*) and w0 t* from contact.clipped_contact(zeta)
    (pi/sqrt(1 - zeta^2) without clipping).
    """
    return contact.clipped_contact(zeta)[0] / math.sqrt(k / mstar)


class Simulation:
    """A DEM run of floes in water (or dry), built from a Scenario."""

    #: explicit time steps above contact_duration / MIN_STEPS_PER_CONTACT are refused
    MIN_STEPS_PER_CONTACT = 10.0
    #: default threads = floes // FLOES_PER_THREAD (at least 1): small runs cost less on one thread
    FLOES_PER_THREAD = 2000
    #: pair forces go into at most this many buffers (threads beyond it share the pair loop)
    MAX_CHUNKS = 4

    def __init__(self, scenario: Scenario, floes: FloeSet | None = None, threads: int | None = None,
                 skin: float | None = None, bodies: list[Body] | None = None, base_dir=None,
                 initial_forces: bool = True) -> None:
        """bodies default to the scenario's structures (mesh files relative to base_dir); generated ice
        fields lose the floes that overlap a structure or lie inside it (self.removed counts them).
        initial_forces = False leaves the forces, the pair lists and the coupled water's inverse unformed, for a
        caller that sets the whole state itself (load_checkpoint)."""
        self.scenario = sc = scenario
        if bodies is None:
            bodies = build_bodies(sc, base_dir)
        self.removed = 0
        if floes is None:
            floes, self.concentration = generate_ice_field(sc)
            if bodies and floes.n:
                floes, self.removed = clear_of_structures(floes, bodies)
                for note in held_floes_reaching_structures(floes, bodies, sc.time.duration_s):
                    warnings.warn(note, ScenarioWarning, stacklevel=2)
        else:
            self.concentration = float("nan")
        cores = numba.config.NUMBA_NUM_THREADS
        if threads is None:
            threads = min(cores, max(1, floes.n // self.FLOES_PER_THREAD))
        if not 1 <= threads <= cores:
            raise ScenarioError(f"threads = {threads}: allowed 1 to {cores} (the cores Numba may use)")
        self.threads = threads
        numba.set_num_threads(threads)
        if floes.n == 0 and self.removed:
            raise ScenarioError(f"the ice field is empty: the structures overlap or enclose all {self.removed} floes "
                                "(is a mesh's scale right?); move them or enlarge ice.region")
        if floes.n == 0:
            raise ScenarioError("the ice field is empty: raise ice.concentration or enlarge the region")
        self.floes = floes
        n = floes.n
        self.n = n
        self.R = floes.R.copy()
        self.r = floes.r.copy()
        if np.any(self.r <= 0):
            raise ScenarioError("every floe needs a positive thickness (dilation radius r > 0)")
        # elements that carry a cell of level ice weigh rho_i A_cell h and float as upright cylinders of that plan
        # area (hydro_R, no rounded rim); their moments of inertia scale with the mass
        if len(floes.cell_area) not in (0, n):
            raise ScenarioError(f"floes.cell_area has {len(floes.cell_area)} entries: allowed none or one per floe "
                                f"({n})")
        self.cell_area = (floes.cell_area.copy() if len(floes.cell_area) else np.zeros(n))
        cell = self.cell_area > 0
        self.vol = carried_volume(self.R, self.r, self.cell_area)
        self.m = floes.density * self.vol
        ia, id_ = inertia(self.R, self.r, floes.density)
        scale = self.vol / volume(self.R, self.r)
        self.ia, self.id = ia * scale, id_ * scale
        self.hydro_R = np.where(cell, np.sqrt(self.cell_area / np.pi), self.R)
        self.hydro_rim = ~cell
        self.inv_ia, self.inv_id = 1.0 / self.ia, 1.0 / self.id
        self.x = floes.x.copy()
        self.v = floes.v.copy()
        self.q = floes.q / np.linalg.norm(floes.q, axis=1)[:, None]
        self.nrm = np.empty((n, 3))
        integrate.update_normals(self.q, self.nrm)
        self.L = np.empty((n, 3))
        self._set_angular_momentum(floes.w)
        self.w = floes.w.copy()
        # held floes: mobile[i] = (translation, rotation) multipliers of the kicks (0 = held)
        self.mobile = np.ones((n, 2))
        self.sheet_water = None  # the coupled heave added mass (hydro.sheet_heave_model = "coupled"), set below
        self.hold(np.flatnonzero(floes.fixed_mask))
        c = sc.contact
        if c.normal_stiffness_N_m is not None:
            self.kf = np.full(n, c.normal_stiffness_N_m)
        else:
            self.kf = c.youngs_modulus_Pa * 2 * self.r
        self.props = np.ascontiguousarray(np.column_stack([self.R, self.r, self.m, self.kf]))
        self.zeta = contact.damping_ratio(c.restitution) if c.damping_ratio is None else c.damping_ratio
        self.zeta_wall = (contact.damping_ratio(c.structure_restitution or c.restitution)
                          if c.structure_damping_ratio is None else c.structure_damping_ratio)
        self.has_structures = bool(bodies)
        # boundaries
        d = sc.domain
        self.lo = np.array([d.x_min, d.y_min, d.z_min])
        self.box = np.array([d.x_max - d.x_min, d.y_max - d.y_min, d.z_max - d.z_min])
        self.periodic = np.array([d.periodic_x, d.periodic_y], dtype=np.bool_)
        # bonds (level ice, bonded floes)
        self.bond_pairs = floes.bonds.copy()
        self.bond_width = floes.bond_width.copy()
        self.bonds = None
        # orientation integrated for disks and for bonded elements: a loose sphere's does not enter its dynamics,
        # but a bond's attach points and relative rotation are fixed in its elements' frames
        self.disk = self.R > 0
        self.disk[self.bond_pairs.ravel()] = True
        if len(self.bond_pairs):
            b = sc.ice.bonds
            law = bond_law(ice_properties(sc), b.friction_angle_deg, b.damping_ratio, b.breakable)
            self.bonds = BondSet(self.bond_pairs, self.bond_width, law, self.x, self.q, self.nrm, self.R, self.r,
                                 self.m, self.ia, self.id, self.box, self.periodic)
        self.applied_force = None  # optional (N, 3) external force on each floe [N] (loads of tests, probes)
        self.timestep = self._choose_dt()
        self.dt = self.timestep.dt
        walls = d.walls
        self.n_walls = len(walls)
        self.wall_p = np.array([w.point for w in walls], dtype=float).reshape(-1, 3)
        wn = np.array([w.normal for w in walls], dtype=float).reshape(-1, 3)
        self.wall_n = wn / np.maximum(np.linalg.norm(wn, axis=1), 1e-300)[:, None]
        self.wall_mu = np.array([c.friction_ice_structure if w.friction is None else w.friction for w in walls],
                                dtype=float)
        self.wall_hist = np.zeros((n, self.n_walls, 3))
        self.wall_force = np.zeros((n, self.n_walls, 3))
        self.wall_stats = np.zeros((n, 2))
        self.wall_load_sum = np.zeros((self.n_walls, 3))  # sum of wall_loads() over the steps of the interval
        self.wall_steps_summed = 0
        # hydrodynamics
        h = sc.hydro
        self.tables = hydro.element_tables(h.rings, h.rim_rings, h.sectors)
        self.wave_amp, self.wave_k, self.wave_omega, cdir, sdir, _ = airy_wave(sc)
        self.wave_dir = (cdir, sdir)
        if self.wave_amp > 0:
            self._check_periodic_waves()
        self.current = np.array(sc.water.current_m_s, dtype=float)
        self.water_u = np.tile(self.current, (n, 1))  # water velocity at each floe [m/s]: current + flow
        self.water_a = np.zeros((n, 3))  # and its acceleration Du/Dt [m/s^2]
        self.madd = np.zeros(n)
        self.madd_z = np.zeros(n)  # vertical added mass of bonded ice [kg]
        self.heave_length = np.zeros(n)  # its added-mass length L_a [m] (0: none)
        self._heave_broken = -1  # bonds.broken_total when heave_length was last set
        self._heave_cap = None  # (plan area, l or 0) per element, set at the first heave_length
        self.vsub = np.zeros(n)
        self.az = np.zeros(n)  # vertical acceleration where coupled (the water under the sheet as one flow) [m/s^2]
        self.coupled = np.zeros(n, dtype=np.bool_)
        if sc.water.enabled and h.sheet_heave_added_mass and h.sheet_heave_model == "coupled" and len(self.bond_pairs):
            heaving = np.zeros(n, dtype=np.bool_)
            heaving[self.bond_pairs.ravel()] = True
            self.sheet_water = SheetWater(self, heaving)
        # neighbour list
        rb = self.R + self.r
        self.rb = rb
        self.skin = float(skin) if skin is not None else 0.1 * float(np.min(2 * rb))
        size = 2 * float(rb.max()) + self.skin
        ncell = np.maximum(1, np.floor(self.box / size))
        limit = max(64, 4 * n)  # at most a few cells per floe: a sparse field gets larger cells
        if ncell.prod() > limit:
            ncell = np.maximum(1, np.floor(ncell / (ncell.prod() / limit) ** (1 / 3)))
        self.ncell = ncell.astype(np.int64)
        for a in range(2):
            if self.periodic[a] and self.box[a] < 2 * size:
                raise ScenarioError(
                    f"domain: periodic in {'xy'[a]} needs a length of at least {2 * size:.3g} m "
                    f"(twice the largest floe diameter plus skin), got {self.box[a]:.3g} m")
        self.cell_size = self.box / self.ncell
        # pair-force chunks depend on N only, so results are the same for any thread count
        self.nchunks = min(self.MAX_CHUNKS, max(1, n // self.FLOES_PER_THREAD))
        self.crange = np.zeros((self.nchunks, 2), dtype=np.int64)
        self.spill_j = np.zeros((self.nchunks, 0), dtype=np.int64)
        self.spill_f = np.zeros((self.nchunks, 0, 6))
        self.nspill = np.zeros(self.nchunks, dtype=np.int64)
        self.fbuf = np.zeros((self.nchunks, n, 3))
        self.tbuf = np.zeros((self.nchunks, n, 3))
        self.pair_stats = np.zeros((self.nchunks, 3))
        self.force = np.zeros((n, 3))
        self.torque = np.zeros((n, 3))
        self.pi = np.zeros(0, dtype=np.int32)
        self.pj = np.zeros(0, dtype=np.int32)
        self.row_start = np.zeros(n + 1, dtype=np.int64)
        self.hist = np.zeros((0, 3))
        self.rebuilds = 0
        self.structure_rebuilds = 0
        self._s_moved = 0.0
        self.capacity = 16  # neighbour slots per floe for the list build; grows as needed
        self.time = 0.0
        self.step_count = 0
        self.reporters: list = []
        # structures
        self.structures = StructureSet(bodies, sc, self.skin, float(rb.max()))
        st = self.structures
        # the flows' grids take the waterline z = 0 of the world in the body's frame
        self.flows = ([StructureFlow.of_mesh(b.mesh.transformed(translation=(0.0, 0.0, b.position[2])))
                       for b in bodies] if sc.hydro.structure_flow and sc.water.enabled else [])
        self.slots = np.zeros((n, kstructure.SLOTS, kstructure.SLOT_WIDTH))
        self.slots[:, :, 6] = -1.0
        self.structure_force = np.zeros((n, 3))  # force of the structures on each floe [N]
        self.bbuf = np.zeros((self.nchunks, st.n, 7))
        self.pbuf = np.zeros((self.nchunks, st.ntri))
        self.structure_stats = np.zeros((self.nchunks, 4))
        self.bzeta = np.full(st.n, self.zeta_wall)
        integrate.wrap_periodic(self.x, self.lo, self.box, self.periodic)
        if initial_forces:
            self.refresh_forces()

    # -- set-up -----------------------------------------------------------------
    def _check_periodic_waves(self) -> None:
        """A periodic box must hold a whole number of wave periods along each periodic axis."""
        waves = self.scenario.water.waves
        for a, comp in ((0, self.wave_dir[0]), (1, self.wave_dir[1])):
            if not self.periodic[a] or abs(comp) < 1e-12:
                continue
            cycles = self.box[a] * abs(comp) / waves.length_m  # wave lengths across the box
            if abs(cycles - round(cycles)) > 1e-6 * max(cycles, 1.0):
                axis = "xy"[a]
                whole = max(1, round(cycles))
                raise ScenarioError(
                    f"water.waves.length_m = {waves.length_m:g}: the domain is periodic in {axis} and "
                    f"{self.box[a]:g} m long, which holds {cycles:.3f} wave lengths along {axis}; allowed: a whole "
                    f"number, e.g. length_m = {self.box[a] * abs(comp) / whole:.6g} ({whole} waves), or "
                    f"direction_deg = {0 if a == 1 else 90} with a length that divides the other side, or "
                    f"periodic_{axis} = false")

    def hold(self, floes, translation: bool = True, rotation: bool = True) -> None:
        """Hold floes: no force changes their velocity (translation) and/or spin (rotation) from now on, so
        they keep their current ones (at rest, or moving at the ice drift: a driven boundary)."""
        floes = np.asarray(floes, dtype=np.int64)
        for k, held in enumerate((translation, rotation)):
            if held:
                self.mobile[floes, k] = 0.0
        if self.sheet_water is not None and translation:
            self.sheet_water.invalidate()  # refresh_forces() then solves the accelerations without them

    def _set_angular_momentum(self, w):
        """L = I_w w with I_w = I_d 1 + (I_a - I_d) n n^T."""
        nw = np.sum(self.nrm * w, axis=1)
        self.L[:] = self.id[:, None] * w + ((self.ia - self.id) * nw)[:, None] * self.nrm

    def _choose_dt(self) -> TimeStep:
        sc = self.scenario
        mmin = float(self.m.min())
        kmax = float(self.kf.max())
        tc, by = contact_duration(kmax, 0.5 * mmin, self.zeta), "floe-floe contacts"
        if sc.domain.walls or self.has_structures:
            tc, by = min((tc, by), (contact_duration(sc.contact.structure_stiffness_factor * kmax, mmin,
                                                     self.zeta_wall), "contacts with structures and walls"))
        if self.bonds is not None and self.bonds.n:
            # a bond mode of angular frequency w "lasts" pi/w, like a contact
            tc, by = min((tc, by), (math.pi / self.bonds.stiffest_mode(self.m, self.ia, self.id),
                                    "the bonds' stiffest mode (ice.material.youngs_modulus_Pa)"))
        limit = tc / self.MIN_STEPS_PER_CONTACT
        suggested = tc / sc.time.steps_per_contact
        dt = sc.time.dt_s
        if dt == "auto":
            # a whole number of steps per series sample, so outputs fall on steps
            every = sc.output.series_interval_s
            return TimeStep(every / math.ceil(every / suggested), tc, limit, by)
        if dt > limit:
            raise ScenarioError(
                f"time.dt_s = {dt:g} s is unstable: the stiffest, lightest contact lasts t_c = {tc:.4g} s "
                f"and needs at least {self.MIN_STEPS_PER_CONTACT:g} steps; allowed: dt_s <= {limit:.4g} s; "
                f"suggested: {suggested:.4g} s (t_c/{sc.time.steps_per_contact:g}) or dt_s = \"auto\"")
        return TimeStep(float(dt), tc, limit, by)

    # -- the step -----------------------------------------------------------------
    def _rebuild(self) -> None:
        integrate.wrap_periodic(self.x, self.lo, self.box, self.periodic)
        pi, pj, row_start, self.capacity = grid.build_pairs(self.x, self.rb, self.skin, self.lo, self.cell_size,
                                                            self.ncell, self.periodic, self.box, self.capacity)
        hist = np.empty((len(pj), 3))
        grid.carry_history(self.row_start, self.pj, self.hist, row_start, pj, hist)
        self.pi, self.pj, self.row_start, self.hist = pi, pj, row_start, hist
        self.pair_skip = np.zeros(len(pj), dtype=np.uint8)
        if self.bonds is not None:
            self.bonds.mark_pairs(row_start, pj, self.pair_skip)
        spills = contact.chunk_layout(pi, pj, self.n, self.crange)
        if spills > self.spill_j.shape[1]:
            self.spill_j = np.zeros((self.nchunks, 2 * spills), dtype=np.int64)
            self.spill_f = np.zeros((self.nchunks, 2 * spills, 6))
        self.x_ref = self.x.copy()
        self.rebuilds += 1
        if self.structures.n:
            self._rebuild_structures(0.0)

    def _rebuild_structures(self, moved: float) -> None:
        """Floe-triangle candidates (within R + r + skin of a floe centre).

        ``moved`` is the floes' largest displacement since the pair list was built (0 when built with it).
        A floe's motion since this build is at most its motion since the pair build plus ``moved``, so
        step() rebuilds when that bound plus the bodies' motion since this build exceeds the skin.
        """
        st = self.structures
        self._check_inside_periodic()
        self.s_floes, self.s_start, self.s_tri = st.candidates(self.x, self.rb + self.skin)
        k = len(self.s_tri)
        self.s_gap = np.empty(k)
        self.s_feat = np.empty(k, dtype=np.int64)
        self.s_data = np.empty((k, 6))
        self.structure_force[:] = 0.0
        self._s_moved = moved
        self.structure_rebuilds += 1
        st.mark_rebuilt()

    def _check_inside_periodic(self) -> None:
        """A structure must stay inside the box along periodic axes (floes crossing there have no image)."""
        st = self.structures
        for k, body in enumerate(st.bodies):
            ids = slice(st.tri_offset[k], st.tri_offset[k + 1])
            lo = st.tri_lo[ids].min(axis=0) + st.disp[k]
            hi = st.tri_hi[ids].max(axis=0) + st.disp[k]
            for a in range(2):
                if self.periodic[a] and (lo[a] < self.lo[a] or hi[a] > self.lo[a] + self.box[a]):
                    axis = "xy"[a]
                    text = (f"structure '{body.name}' spans {axis} = {lo[a]:.4g} to {hi[a]:.4g} m, beyond the "
                            f"periodic domain [{self.lo[a]:g}, {self.lo[a] + self.box[a]:g}] m; a structure must "
                            f"stay inside a periodic box: enlarge the domain, shorten the run or set "
                            f"domain.periodic_{axis} = false")
                    if self.step_count == 0:
                        raise ScenarioError(text)
                    raise SimulationStopped(f"stopped at t = {self.time:.6g} s: {text}")

    def _gather(self) -> None:
        """force/torque += the pair chunks; then the coupled vertical accelerations from the total forces."""
        integrate.gather(self.force, self.torque, self.fbuf, self.tbuf, self.crange, self.spill_j, self.spill_f,
                         self.nspill)
        if self.sheet_water is not None:
            self.sheet_water.accelerate(self)

    def _forces(self, spring_dt: float | None = None) -> None:
        """Hydrodynamics, walls and floe pairs on top of gravity (already in force); pairs go to chunks.

        spring_dt is the time over which the tangential springs grow (dt; 0 for the initial pass).
        """
        dt = self.dt if spring_dt is None else spring_dt
        sc = self.scenario
        if sc.water.enabled:
            h, wat = sc.hydro, sc.water
            core, rim, cs, sn = self.tables
            if self.flows:
                self._structure_flow()
            if self.bonds is not None and h.sheet_heave_added_mass and h.sheet_heave_model == "local" and \
                    self.bonds.broken_total != self._heave_broken:
                self._set_heave_length()
            hydro.hydro_forces(
                self.x, self.q, self.v, self.w, self.hydro_R, self.hydro_rim, self.r, self.vol, wat.density_kg_m3,
                sc.gravity_m_s2, self.water_u, self.water_a, self.time, self.wave_amp, self.wave_k, self.wave_omega,
                self.wave_dir[0], self.wave_dir[1], wat.depth_m, h.form_drag, h.skin_drag, h.heave_drag, h.drag_moment,
                h.added_mass, self.heave_length, core, rim, cs, sn, self.force, self.torque, self.madd, self.madd_z,
                self.vsub, self.m, self.props)
        c = sc.contact
        if self.n_walls:
            contact.wall_forces(self.x, self.v, self.w, self.nrm, self.R, self.r, self.props[:, 2], self.kf,
                                self.wall_p, self.wall_n, self.wall_mu, c.structure_stiffness_factor,
                                c.tangential_ratio, self.zeta_wall, dt, self.wall_hist, self.force, self.torque,
                                self.wall_force, self.wall_stats)
            contact.add_wall_loads(self.wall_force, self.wall_stats, self.wall_load_sum)
            self.wall_steps_summed += 1
        if self.structures.n:
            self._structure_forces(dt)
        if self.bonds is not None:
            self.bonds.apply(self)
        if self.applied_force is not None:
            self.force += self.applied_force
        contact.pair_forces(self.pi, self.pj, self.pair_skip, self.hist, self.x, self.v, self.w, self.nrm,
                            self.props, self.box, self.periodic, c.tangential_ratio, self.zeta, c.friction_ice_ice, dt,
                            self.fbuf, self.tbuf, self.crange, self.spill_j, self.spill_f, self.nspill,
                            self.pair_stats)

    def _set_heave_length(self) -> None:
        """L_a = c min(sqrt(A_c/pi), l) per element of bonded ice (loose ones included), A_c the plan area of its
        floe (the cluster of intact bonds it belongs to) and l the sheet's characteristic length; c = 8/(3 pi) for a
        disk in a rigid lid (ice round it, 8/3 rho_w a^3), 4/(3 pi) with zero pressure round it (open water, 4/3
        rho_w a^3) (docs/physics.md §6.7)."""
        if self._heave_cap is None:
            # fixed for the run: the plan areas, and l for bonded elements (0 for floes never bonded)
            law = self.bonds.law
            sheet = characteristic_length(2 * self.r, law.E, law.poisson_ratio, self.scenario.water.density_kg_m3,
                                          self.scenario.gravity_m_s2)
            bonded = np.zeros(len(self.R), dtype=bool)
            bonded[self.bond_pairs.ravel()] = True
            self._heave_cap = (self.vol / (2 * self.r), np.where(bonded, sheet, 0.0))
        plan, cap = self._heave_cap
        _, labels = self.bonds.clusters(len(self.R))
        radius = np.sqrt(np.bincount(labels, weights=plan)[labels] / math.pi)
        lid = 8 if self.scenario.hydro.sheet_heave_surface == "ice" else 4
        self.heave_length[:] = lid / (3 * math.pi) * np.minimum(radius, cap)
        self._heave_broken = self.bonds.broken_total

    def _structure_flow(self) -> None:
        """water_u = current + each structure's flow at the floe centres, water_a = its acceleration."""
        self.water_u[:] = self.current
        self.water_a[:] = 0.0
        st = self.structures
        for k, (body, fl) in enumerate(zip(st.bodies, self.flows)):
            e = st.direction[k]
            origin = body.position + st.disp[k]
            origin[2] = 0.0
            kflow.add_structure_flow(self.x, fl.field, fl.lo, fl.step, origin, e[0], e[1], st.vel[k], self.current,
                                     self.water_u, self.water_a)

    def _structure_forces(self, dt: float) -> None:
        """Floe-structure contacts into force/torque; the loads of this step into the structures' sums."""
        st = self.structures
        c = self.scenario.contact
        kstructure.structure_forces(
            self.s_floes, self.s_start, self.s_tri, st.tri0, st.tri_n, st.tri_body, st.tri_nbr, st.tri_vid,
            st.disp, st.vel, st.ref, st.factor, st.friction, self.bzeta, c.crushing_pressure_Pa or 0.0,
            c.crushing_area_exponent, self.x, self.v, self.w, self.nrm,
            self.R, self.r, self.props[:, 2], self.kf, c.tangential_ratio, dt, self.slots, self.s_gap,
            self.s_feat, self.s_data, self.force, self.torque, self.structure_force, self.bbuf, self.pbuf,
            self.structure_stats)
        kstructure.reduce_loads(self.bbuf, self.pbuf, st.load, st.panel, st.load_sum, st.panel_sum, st.peak,
                                st.load_axis, st.peak_along, st.impulse, dt)
        st.steps_summed += 1

    def refresh_forces(self) -> None:
        """Recompute every force at the current state without advancing (after editing x, q or v by hand).

        Rebuilds the neighbour lists and evaluates the forces with no spring growth, as at start-up.
        """
        integrate.update_normals(self.q, self.nrm)
        self._rebuild()
        integrate.start_forces(self.force, self.torque, self.m, self.scenario.gravity_m_s2)
        self._forces(spring_dt=0.0)
        self._gather()

    def step(self, n: int = 1) -> None:
        """Advance n time steps (no reporters called, no guard: see run())."""
        numba.set_num_threads(self.threads)  # per calling thread in Numba: set it for this simulation
        g = self.scenario.gravity_m_s2
        st = self.structures
        for _ in range(n):
            moved = integrate.kick_drift(self.x, self.v, self.L, self.w, self.q, self.nrm, self.force,
                                         self.torque, self.m, self.madd, self.madd_z, self.az, self.coupled,
                                         self.inv_ia, self.inv_id, self.disk,
                                         self.mobile, self.dt, g, self.x_ref, self.box, self.periodic)
            body_moved = 0.0
            if st.n:
                st.half_kick(self.dt)
                body_moved = st.drift(self.time, self.dt)
            self.step_count += 1
            self.time = self.step_count * self.dt
            # floe pairs need relative motion below the skin; floe-structure pairs too
            if moved > 0.5 * self.skin:
                self._rebuild()
            elif moved + self._s_moved + body_moved > self.skin:
                self._rebuild_structures(moved)
            self._forces()
            if st.n:
                st.half_kick(self.dt)
            self._gather()
            integrate.kick(self.v, self.L, self.w, self.nrm, self.force, self.torque, self.m, self.madd, self.madd_z,
                           self.az, self.coupled, self.inv_ia, self.inv_id, self.mobile, self.dt)

    # -- diagnostics --------------------------------------------------------------
    @property
    def contacts(self) -> int:
        return int(self.pair_stats[:, 0].sum())

    @property
    def deep_contacts(self) -> int:
        """Floe-floe contacts in the last step whose centre disks intersect (no closest-point normal)."""
        return int(self.pair_stats[:, 2].sum())

    @property
    def structure_contacts(self) -> int:
        """Floe-structure contacts in the last step (one per touched surface feature)."""
        return int(self.structure_stats[:, 0].sum())

    @property
    def wall_contacts(self) -> int:
        return int(self.wall_stats[:, 0].sum()) if self.n_walls else 0

    def reset_overlap(self) -> None:
        """Start a new window for max_overlap_fraction (the ResultsReporter does this at each time-series
        sample; without one the window runs from the start)."""
        self.pair_stats[:, 1] = 0.0
        self.wall_stats[:, 1] = 0.0
        self.structure_stats[:, 1] = 0.0

    @property
    def max_overlap_fraction(self) -> float:
        """Largest overlap delta/(r_i + r_j) (walls and structures: delta/r; less what crushed, unless crushed
        through the rounding) since the last reset_overlap() [-]."""
        worst = float(self.pair_stats[:, 1].max())
        if self.n_walls:
            worst = max(worst, float(self.wall_stats[:, 1].max()))
        if self.structures.n:
            worst = max(worst, float(self.structure_stats[:, 1].max()))
        return worst

    def kinetic_energy(self) -> tuple[float, float]:
        """(translational, rotational) kinetic energy [J]."""
        return integrate.energies(self.v, self.w, self.L, self.m)

    def momentum(self) -> np.ndarray:
        """Total linear momentum sum m v [kg m/s]."""
        return self.m @ self.v

    def contact_forces(self) -> np.ndarray:
        """(N, 3) force on each floe from its contacts of the last step: floes, walls, structures, bonds [N]."""
        f = np.zeros((self.n, 3))
        for c, (lo, hi) in enumerate(self.crange):
            f[lo:hi + 1] += self.fbuf[c, lo:hi + 1]
            np.add.at(f, self.spill_j[c, :self.nspill[c]], self.spill_f[c, :self.nspill[c], :3])
        f += self.structure_force
        if self.n_walls:
            f -= self.wall_force.sum(axis=1)  # wall_force holds the floes' force on the walls
        if self.bonds is not None:
            np.add.at(f, self.bonds.bi, -self.bonds.out[:, :3])
            np.add.at(f, self.bonds.bj, self.bonds.out[:, :3])
        return f

    def wall_loads(self) -> np.ndarray:
        """Force of the ice on each wall in the last step, (walls, 3) [N]."""
        return self.wall_force.sum(axis=0)

    def take_wall_interval(self) -> np.ndarray:
        """Mean force of the ice on each wall over the steps since the last call, (walls, 3) [N]; starts anew."""
        out = self.wall_load_sum / max(self.wall_steps_summed, 1)
        self.wall_load_sum = np.zeros_like(self.wall_load_sum)
        self.wall_steps_summed = 0
        return out

    def check_stability(self) -> None:
        """Raise SimulationUnstable with a diagnosis if the state is no longer physical."""
        g = self.scenario.guard
        vmax = integrate.max_speed(self.v)
        worst = self.max_overlap_fraction
        problem = None
        if not math.isfinite(vmax) or not np.isfinite(self.x).all():
            problem = "positions or velocities became NaN/infinite"
        elif vmax > g.max_speed_m_s:
            problem = f"a floe moves at {vmax:.3g} m/s, above guard.max_speed_m_s = {g.max_speed_m_s:g}"
        elif worst > g.max_overlap_fraction:
            problem = (f"an overlap reached {worst:.2f} of the combined thickness, above "
                       f"guard.max_overlap_fraction = {g.max_overlap_fraction:g}")
            if self.structures.n and float(self.structure_stats[:, 1].max()) >= 1.0 and \
                    self.scenario.contact.crushing_pressure_Pa is not None:
                problem += ("; a floe was crushed through its rounded edge against a structure, beyond the crushing "
                            "law: raise contact.crushing_pressure_Pa or lower the speed")
        if problem:
            ts = self.timestep
            advice = (f"try time.dt_s = {ts.contact_duration / 50:.3g} (t_c/50), a lower contact stiffness or lower "
                      "speeds")
            held = self.mobile[:, 0] == 0.0
            if (self.structures.n and float(self.structure_stats[:, 1].max()) > g.max_overlap_fraction
                    and np.any(self.structure_force[held] != 0.0)):  # the worst overlap is at a structure
                advice = ("held floes (ice.level.fixed_edges) press on a structure: they keep their velocity whatever "
                          "the load, so no time step stops the overlap; hold edges that do not run into a structure")
            raise SimulationUnstable(
                f"run unstable at t = {self.time:.6g} s (step {self.step_count}): {problem}. "
                f"Time step dt = {self.dt:.4g} s, contact duration t_c = {ts.contact_duration:.4g} s "
                f"({ts.contact_duration / self.dt:.1f} steps per contact); {advice}.")

    # -- running ------------------------------------------------------------------
    def run(self, duration: float | None = None, progress=None) -> None:
        """Run to the scenario's end time (or for ``duration`` more seconds), calling reporters and the guard.

        Reporters have ``every`` (steps) and ``report(sim)``. SIGINT and SIGTERM (in the main thread)
        stop the run at the next step boundary: reporters with ``final(sim)`` (checkpoints) write one
        more, every reporter is closed with the status and KeyboardInterrupt is raised. If the run
        goes unstable or fails, the reporters are closed with that status (what was written stays)
        and the exception is re-raised; after a normal run call close() (or use ``with Simulation(...)``).
        """
        if duration is None:
            nsteps = max(0, int(round(self.scenario.time.duration_s / self.dt)) - self.step_count)
        else:
            nsteps = int(round(duration / self.dt))
        reporters = list(self.reporters)
        if self.step_count == 0:
            for rep in reporters:
                rep.report(self)
        t0 = wallclock.perf_counter()
        stop: list[int] = []
        previous = _catch_signals(stop)
        try:
            done = 0
            while done < nsteps:
                # run up to the next reporter step in one go
                nxt = min([rep.every - self.step_count % rep.every for rep in reporters] + [nsteps - done, 64])
                self.step(nxt)
                done += nxt
                self.check_stability()
                for rep in reporters:
                    if self.step_count % rep.every == 0:
                        rep.report(self)
                if progress is not None:
                    progress(self, done, nsteps, wallclock.perf_counter() - t0)
                if stop:
                    for rep in reporters:
                        if hasattr(rep, "final"):
                            rep.final(self)
                    raise KeyboardInterrupt(signal.Signals(stop[0]).name)
        except SimulationUnstable as err:
            self.close(f"unstable: {err}")
            raise
        except SimulationStopped as err:
            self.close(str(err))
            raise
        except KeyboardInterrupt as err:
            how = f" by {err.args[0]}, checkpoint written" if stop else ""
            self.close(f"interrupted at t = {self.time:.6g} s (step {self.step_count}){how}")
            raise
        except BaseException as err:
            self.close(f"failed at t = {self.time:.6g} s: {type(err).__name__}: {err}")
            raise
        finally:
            _restore_signals(previous)

    def close(self, status: str = "complete") -> None:
        """Close every reporter that can be closed, recording the run's status."""
        for rep in self.reporters:
            close = getattr(rep, "close", None)
            if close is not None:
                close(status)

    def __enter__(self) -> Simulation:
        return self

    def __exit__(self, kind, value, tb) -> None:
        # run() has already closed the reporters with the status of a failure
        if kind is None:
            self.close()
        else:
            self.close(f"failed: {kind.__name__}: {value}")


def results_copy(checkpoint) -> Path:
    """Where the copy of the results file that goes with a checkpoint lives."""
    checkpoint = Path(checkpoint)
    return checkpoint.with_name(checkpoint.stem + ".results.nc")


def _catch_signals(stop: list[int]) -> dict:
    """SIGINT/SIGTERM append their number to ``stop`` instead of interrupting (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        return {}
    previous = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        previous[sig] = signal.signal(sig, lambda number, frame: stop.append(number))
    return previous


def _restore_signals(previous: dict) -> None:
    for sig, handler in previous.items():
        signal.signal(sig, handler)


class ResultsReporter:
    """Writes frames and time-series samples into the results file at the scenario's intervals, and at the end of
    a complete run that does not end on one a last frame, and a last sample (the mean over the steps since the one
    before) where at least half an interval is left (a shorter one would weigh in the statistics as a whole one)."""

    def __init__(self, sim: Simulation, path, frame_interval_s=None, series_interval_s=None,
                 resume: dict | None = None) -> None:
        """resume = the outputs of a checkpoint: continue the files from there (what came after is dropped)."""
        from .results import ResultsFile

        out = sim.scenario.output
        frame = out.frame_interval_s if frame_interval_s is None else frame_interval_s
        series = out.series_interval_s if series_interval_s is None else series_interval_s
        self.frame_every = max(1, round(frame / sim.dt))
        self.series_every = max(1, round(series / sim.dt))
        self.every = math.gcd(self.frame_every, self.series_every)
        self.file = ResultsFile(path, sim, None if resume is None else (resume["samples"], resume["frames"]))
        offsets = [None] * sim.structures.n if resume is None else resume["csv"]
        self.csv = [LoadsCsv(Path(path).parent / f"loads_{b.name}.csv", at) for b, at in
                    zip(sim.structures.bodies, offsets)]
        self.sim = sim
        # the steps of the last sample and frame written (a resume starts from the checkpoint's step, a sample step
        # unless the checkpoint was written on an interrupt)
        step = sim.step_count
        self._sample_step = step if resume is not None and step % self.series_every == 0 else None
        self._frame_step = step if resume is not None and step % self.frame_every == 0 else None

    def outputs(self) -> dict:
        """What has been written so far (for a checkpoint)."""
        return {"samples": self.file.samples, "frames": self.file.frames, "csv": [c.tell() for c in self.csv]}

    def report(self, sim: Simulation) -> None:
        if sim.step_count % self.series_every == 0:
            self._write_sample(sim)
        if sim.step_count % self.frame_every == 0:
            self._write_frame(sim)

    def _write_sample(self, sim: Simulation) -> None:
        loads = sim.structures.take_interval() if sim.structures.n else None
        self.file.write_sample(sim, loads, sim.take_wall_interval() if sim.n_walls else None)
        for k, csv in enumerate(self.csv):
            csv.write(sim.time, loads[0][k])
        sim.reset_overlap()  # the next sample reports the largest overlap of its own interval
        self._sample_step = sim.step_count

    def _write_frame(self, sim: Simulation) -> None:
        self.file.write_frame(sim)
        self._frame_step = sim.step_count

    def close(self, status: str) -> None:
        """Close the files with the run's status; a complete run's end state is written first if it is not (once:
        a second close does nothing)."""
        sim = self.sim
        if status == "complete" and self.file.is_open:
            left = sim.step_count - (self._sample_step if self._sample_step is not None else -1)
            if self._sample_step != sim.step_count and 2 * left >= self.series_every:
                self._write_sample(sim)
            if self._frame_step != sim.step_count:
                self._write_frame(sim)
        self.file.close(status)
        for csv in self.csv:
            csv.close()


class CheckpointReporter:
    """Writes a checkpoint every ``every_steps`` steps and/or every ``wall_s`` seconds of wall time.

    Checkpoints fall on the results reporter's sample steps; ``final()`` writes one at any step
    (run() calls it when interrupted). With the state goes a copy of the results file as it is at
    that moment (``<checkpoint>.results.nc``): an HDF5 file cut off in the middle of a write (a
    SIGKILL, a power cut) may not open again, and the copy is what a resume starts from.
    """

    def __init__(self, sim: Simulation, path, results: ResultsReporter, every_steps: int = 0,
                 wall_s: float = 0.0) -> None:
        """every_steps, wall_s: 0 turns that trigger off."""
        self.path = Path(path)
        self.results = results
        self.every = results.series_every
        self.every_steps = every_steps
        self.wall_s = wall_s
        self.last_step = sim.step_count
        self.last_wall = wallclock.monotonic()
        self.written = 0

    def report(self, sim: Simulation) -> None:
        due_steps = self.every_steps > 0 and sim.step_count - self.last_step >= self.every_steps
        due_wall = self.wall_s > 0 and wallclock.monotonic() - self.last_wall >= self.wall_s
        if due_steps or due_wall:
            self.final(sim)

    def final(self, sim: Simulation) -> None:
        from .checkpoint import save_checkpoint

        self.results.file.sync()
        copy = results_copy(self.path)
        shutil.copyfile(self.results.file.path, copy.with_name(copy.name + ".tmp"))
        os.replace(copy.with_name(copy.name + ".tmp"), copy)
        save_checkpoint(sim, self.path, self.results.outputs())
        self.last_step = sim.step_count
        self.last_wall = wallclock.monotonic()
        self.written += 1


class LoadsCsv:
    """One structure's load time series as CSV: interval means at each series sample, flushed per line."""

    HEADER = "time_s,Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm,contacts"

    def __init__(self, path, resume_at: int | None = None) -> None:
        """A new file, or the existing one cut back to resume_at bytes and appended to."""
        self.path = Path(path)
        if resume_at is None:
            self._f = self.path.open("w", encoding="utf-8")
            self._f.write(self.HEADER + "\n")
            self._f.flush()
        else:
            self._f = self.path.open("r+", encoding="utf-8")
            self._f.truncate(resume_at)
            self._f.seek(resume_at)

    def tell(self) -> int:
        """Bytes written so far."""
        return self._f.tell()

    def write(self, time: float, load: np.ndarray) -> None:
        """load = (Fx, Fy, Fz, Mx, My, Mz, contacts) [N, N m, -]."""
        self._f.write(f"{time:.9g}," + ",".join(f"{v:.9g}" for v in load) + "\n")
        self._f.flush()

    def close(self) -> None:
        if not self._f.closed:
            self._f.close()
