"""Rigid structures: triangle-mesh bodies (ships, cones, piles, plates, tank walls) and their motion.

A Body is a closed triangle mesh in its own frame (x forward, z up), placed at ``position``
with ``heading`` (rotation about z), moving by translation along its heading: fixed, at a
prescribed speed (constant or a time table) or self-propelled in surge. StructureSet gathers
every body into the flat arrays the contact kernel reads (kernels.structure).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .floes import FloeSet
from .kernels import integrate
from .kernels.triangle import winding_numbers
from .kernels import structure as kstructure
from .mesh import MeshError, TriMesh, check_mesh, read_mesh
from .motion import SurgeModel, speed_at, table_distance, travel_sign
from .scenario import Motion, Scenario, ScenarioError, ScenarioWarning, Structure


class MeshWarning(ScenarioWarning):
    """A mesh was repaired, or looks wrong (its size, its place or its axes); the message says what was changed or
    what to check."""


#: a mesh file larger than this along any axis is warned of (the largest ships are about 460 m long) [m]
MAX_PLAUSIBLE_SPAN_M = 2000.0


class MotionWarning(ScenarioWarning):
    """A structure's prescribed motion takes it out of the domain within the run (a periodic box: the run stops)."""


def heading_vector(heading_deg: float) -> np.ndarray:
    """The unit vector (cos a, sin a, 0) of a heading a from +x towards +y [-]; exact along the axes (90 deg gives
    (0, 1, 0), not a cosine of 6e-17 that would carry a body across a side it touches)."""
    a = math.radians(heading_deg)
    c, s = math.cos(a), math.sin(a)
    return np.array([0.0 if abs(c) < 1e-12 else c, 0.0 if abs(s) < 1e-12 else s, 0.0])


def load_axis(heading: np.ndarray, travel: int, ice_velocity_h: tuple[float, float]) -> tuple[np.ndarray, str]:
    """Unit vector along which a body's ice load is reported, and its name: for a body that moves ahead (travel = +1)
    minus its heading, "-heading" (the resistance R = -F . e_heading), astern (-1) its heading, "heading"; for one
    that does not move (0) the ice's horizontal velocity over the ground, "drift" (its drift, or the current that
    carries it from rest: Scenario.ice_velocity_h), or "-heading" where the ice has neither."""
    heading = np.asarray(heading, float)
    if travel:
        return -travel * heading, "-heading" if travel > 0 else "heading"
    drift = np.array([*ice_velocity_h, 0.0])
    if not drift.any():
        return -heading, "-heading"
    return drift / np.linalg.norm(drift), "drift"


@dataclass
class Body:
    """One rigid structure: its mesh (body frame), placement and motion."""

    name: str
    mesh: TriMesh
    position: np.ndarray  # (3,) body origin in the world at t = 0 [m]
    heading_deg: float = 0.0
    reference_point: np.ndarray = field(default_factory=lambda: np.zeros(3))  # body frame [m]
    motion: Motion = field(default_factory=Motion)
    friction: float | None = None

    @property
    def direction(self) -> np.ndarray:
        """Unit vector of the body x axis (the heading) in the world [-]."""
        return heading_vector(self.heading_deg)

    def travel(self, t: float) -> float | None:
        """Distance along the heading travelled by time t [m] for a prescribed motion (0 fixed, u t constant, the
        speed table's integral); None for a self-propelled ship, whose speed is not known beforehand."""
        m = self.motion
        if m.kind == "self_propelled":
            return None
        return m.speed_m_s * t if m.kind == "constant" else table_distance(m, 0.0, t) if m.kind == "series" else 0.0

    @property
    def start_speed(self) -> float:
        """Speed along the heading at t = 0 [m/s] (a self-propelled ship's initial speed)."""
        return self.motion.speed_m_s if self.motion.kind == "self_propelled" else speed_at(self.motion, 0.0)

    def load_axis(self, scenario: Scenario) -> tuple[np.ndarray, str]:
        """The unit vector along which this body's ice load is reported, and its name (load_axis)."""
        return load_axis(self.direction, travel_sign(self.motion), scenario.ice_velocity_h())

    def placed(self) -> TriMesh:
        """The mesh in the world at t = 0."""
        return self.mesh.transformed(heading_deg=self.heading_deg, translation=self.position)

    def reference_world(self) -> np.ndarray:
        """The moment reference point in the world at t = 0 [m]."""
        a = math.radians(self.heading_deg)
        c, s = math.cos(a), math.sin(a)
        p = self.reference_point
        return self.position + np.array([c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]])


def shape_mesh(st: Structure, base: Path | None = None) -> TriMesh:
    """The body-frame mesh of a scenario structure (generated, or read from its file)."""
    from . import hullforms

    shape = st.shape
    params = shape.model_dump(exclude={"kind"})
    if shape.kind == "icebreaker":
        return hullforms.icebreaker_hull(name=st.name, **params)
    if shape.kind == "cone":
        return hullforms.cone(name=st.name, **params)
    if shape.kind == "pile":
        return hullforms.pile(name=st.name, **params)
    if shape.kind == "multi_leg":
        legs = tuple(tuple(p) for p in params.pop("leg_positions_m"))
        return hullforms.multi_leg(leg_positions_xy=legs, name=st.name, **params)
    if shape.kind == "plate":
        return hullforms.inclined_plate(name=st.name, **params)
    if shape.kind == "tank":
        return hullforms.tank_walls(name=st.name, **params)
    path = Path(shape.path)
    tris = Path(shape.triangles_path) if shape.triangles_path else None
    if base is not None and not path.is_absolute():
        path = base / path
        tris = base / tris if tris is not None and not tris.is_absolute() else tris
    return read_mesh(path, scale=shape.scale, triangles_path=tris)


def build_bodies(scenario: Scenario, base: Path | None = None) -> list[Body]:
    """Bodies of the scenario's structures, meshes checked (repaired with a MeshWarning, or refused)."""
    bodies = []
    for k, st in enumerate(scenario.structures):
        where = f"structures[{k}] ('{st.name}'" + (f", {st.shape.path}" if st.shape.kind == "file" else "") + ")"
        try:
            mesh = shape_mesh(st, base)
            # a ship hull must be closed below the waterline; other shapes are closed by construction
            waterline = -st.position_m[2] if st.shape.kind in ("icebreaker", "file") else None
            fixed, notes = check_mesh(mesh, where, waterline_z=waterline)
            notes = [note.removeprefix(f"{where}: ") for note in notes]  # named once, below
        except MeshError as err:
            text = str(err)
            raise ScenarioError(text if where in text else f"{where}: {text}") from None
        if notes and not st.repair:
            raise ScenarioError(f"{where}: the mesh has defects ({'; '.join(notes)}); set repair = true to repair "
                                "them or fix the mesh")
        for note in notes:
            warnings.warn(f"{where}: {note}", MeshWarning, stacklevel=2)
        for hint in file_mesh_hints(st, fixed) if st.shape.kind == "file" else ():
            warnings.warn(f"{where}: {hint}", MeshWarning, stacklevel=2)
        bodies.append(Body(st.name, fixed, np.array(st.position_m, float), st.heading_deg,
                           np.array(st.reference_point_m, float), st.motion, st.friction))
        leaving = leaves_domain(bodies[-1], scenario)
        if leaving:
            warnings.warn(f"{where}: {leaving}", MotionWarning, stacklevel=2)
    window, interval = scenario.loads.pressure_window_s, scenario.output.series_interval_s
    if bodies and window < interval:
        warnings.warn(f"loads.pressure_window_s = {window:g} s is shorter than output.series_interval_s = "
                      f"{interval:g} s: the panel pressures will be means over {interval:g} s; set "
                      f"output.series_interval_s <= {window:g} s for the window asked", ScenarioWarning, stacklevel=2)
    return bodies


def file_mesh_hints(st: Structure, mesh: TriMesh) -> list[str]:
    """What looks wrong with a structure's mesh file: larger than MAX_PLAUSIBLE_SPAN_M (millimetres read as metres),
    wholly above the waterline (its keel at z = 0), or for a moving one not in the body frame (orientation_hints)."""
    out = []
    span = float(np.ptp(mesh.vertices, axis=0).max())
    if span > MAX_PLAUSIBLE_SPAN_M:
        out.append(f"the mesh spans {span:g} m; if its coordinates are millimetres set shape.scale = 0.001 "
                   "(centimetres: 0.01)")
    lowest = float(mesh.vertices[:, 2].min()) + st.position_m[2]
    if lowest >= 0.0:
        out.append(f"the mesh lies wholly above the waterline (its lowest point at z = {lowest:g} m), so no ice below "
                   "the surface reaches it; a hull file's z = 0 is its waterline: move it down with position_m[2] = "
                   "-draught")
    if st.motion.kind != "fixed":
        out += orientation_hints(mesh, -st.position_m[2])
    return out


def orientation_hints(mesh: TriMesh, waterline_z: float) -> list[str]:
    """Signs that a ship's mesh file is not in the body frame (x forward, z up): taller than wide (exported with y
    up), or its waterline fuller 5 % of the length from the +x end than from the -x end (the bow at -x)."""
    from .empirical.hull import half_width, hull_section

    out = []
    ext = np.ptp(mesh.vertices, axis=0)
    wl = hull_section(mesh.vertices, mesh.triangles, waterline_z)
    if not len(wl):
        return out
    x, y = wl[:, :, 0], wl[:, :, 1]
    lo, hi = float(x.min()), float(x.max())
    ship_like = hi - lo > 2.0 * float(np.ptp(y))  # a waterline much longer than wide
    if ship_like and ext[2] > 1.5 * ext[1]:
        out.append(f"the mesh is taller (z: {ext[2]:.4g} m) than wide (y: {ext[1]:.4g} m); if it is a ship exported "
                   "with y up, turn it so that z is up")
    aft, ahead = half_width(wl, np.array([lo + 0.05 * (hi - lo), hi - 0.05 * (hi - lo)]))
    if ship_like and aft < 0.25 * ahead:
        out.append(f"its waterline is much fuller near +x (half breadth {ahead:.3g} m) than near -x ({aft:.3g} m): a "
                   "ship's bow points to +x in the body frame (its heading); if its bow is at -x, turn the mesh 180 "
                   "deg about z in the file (x -> -x, y -> -y)")
    return out


def leaves_domain(body: Body, scenario: Scenario, samples: int = 200) -> str | None:
    """When a body of prescribed motion (constant, or a speed table) first reaches past a side of the domain within
    the run, as a sentence naming the side and the keys to change; None if it stays inside. A side it is past at
    the start already is left alone, unless the axis is periodic: a structure must stay inside a periodic box, and
    the run stops when it does not (Simulation._check_inside_periodic). A fixed or self-propelled body (whose speed
    is not known beforehand) is not checked."""
    m, d = body.motion, scenario.domain
    if m.kind not in ("constant", "series"):
        return None
    lo, hi = body.placed().bounds
    duration = scenario.time.duration_s

    def past(t: float, a: int) -> tuple[bool, bool]:
        shift = body.travel(t) * body.direction[a]
        axis = "xy"[a]
        return lo[a] + shift < getattr(d, f"{axis}_min"), hi[a] + shift > getattr(d, f"{axis}_max")

    start = [past(0.0, a) for a in range(2)]
    for a, axis in enumerate("xy"):
        for side, before in zip(("min", "max"), start[a]):
            if before and getattr(d, f"periodic_{axis}"):
                return (f"it reaches past domain.{axis}_{side} = {getattr(d, f'{axis}_{side}'):g} m at the start, and "
                        f"a structure must stay inside a periodic box: move it (position_m), enlarge the domain or "
                        f"set domain.periodic_{axis} = false")
    for t in np.linspace(0.0, duration, samples + 1)[1:]:
        for a, axis in enumerate("xy"):
            periodic = getattr(d, f"periodic_{axis}")
            for side, now, before in zip(("min", "max"), past(t, a), start[a]):
                if now and (periodic or not before):
                    where = f"domain.{axis}_{side} = {getattr(d, f'{axis}_{side}'):g} m"
                    if periodic:
                        return (f"its motion takes it past {where} at t = {t:.3g} s of the {duration:g} s run, and "
                                f"a structure must stay inside a periodic box: the run will stop there; enlarge the "
                                f"domain, shorten time.duration_s or set domain.periodic_{axis} = false")
                    return (f"its motion takes it past {where} at t = {t:.3g} s of the {duration:g} s run: shorten "
                            "time.duration_s or enlarge the domain")
    return None


def submerged(mesh: TriMesh, waterline_z: float = 0.0) -> tuple[float, float]:
    """(volume below the waterline [m^3], wetted area [m^2]) of a closed mesh.

    Gauss: V = sum over the surface below z0 of (z - z0) n_z dA, oriented outward; the waterplane
    cap contributes nothing because z - z0 = 0 on it, so each triangle is clipped at z0 and the
    integral of (z - z0) over the clipped polygon (area times centroid height) is summed.
    """
    vol = 0.0
    area = 0.0
    for tri in mesh.vertices[mesh.triangles]:
        poly = clip_below(tri, waterline_z)
        for k in range(1, len(poly) - 1):
            a, b, c = poly[0], poly[k], poly[k + 1]
            cross = np.cross(b - a, c - a)
            vol += (0.5 * cross[2]) * ((a[2] + b[2] + c[2]) / 3 - waterline_z)
            area += 0.5 * float(np.linalg.norm(cross))
    return vol, area


def clip_below(tri: np.ndarray, z0: float) -> list[np.ndarray]:
    """The part of a triangle with z <= z0, as a polygon (Sutherland-Hodgman against one plane)."""
    out = []
    for k in range(3):
        p, q = tri[k], tri[(k + 1) % 3]
        if p[2] <= z0:
            out.append(p)
        if (p[2] - z0) * (q[2] - z0) < 0:
            out.append(p + (z0 - p[2]) / (q[2] - p[2]) * (q - p))
    return out


def winding_number(points: np.ndarray, mesh: TriMesh) -> np.ndarray:
    """Generalised winding number of each point w.r.t. a closed mesh (1 inside, 0 outside) [-]
    (the solid-angle sum of kernels.triangle.winding_numbers)."""
    return winding_numbers(np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3),
                           np.ascontiguousarray(mesh.vertices[mesh.triangles], dtype=np.float64))


class MeshSet:
    """The triangles of all bodies as flat arrays (t = 0 placement), with one cell grid per body."""

    def __init__(self, bodies: list[Body], skin: float, max_reach: float) -> None:
        self.bodies = bodies
        self.n = len(bodies)
        placed = [b.placed() for b in bodies]
        nv = np.cumsum([0] + [len(p.vertices) for p in placed])
        nt = np.cumsum([0] + [len(p.triangles) for p in placed])
        self.tri_offset = nt
        self.vertices0 = np.concatenate([p.vertices for p in placed]) if bodies else np.zeros((0, 3))
        vid = [p.triangles + nv[k] for k, p in enumerate(placed)]
        self.tri_vid = np.ascontiguousarray(np.concatenate(vid) if bodies else np.zeros((0, 3), np.int64))
        self.ntri = len(self.tri_vid)
        self.tri0 = np.ascontiguousarray(self.vertices0[self.tri_vid].reshape(-1, 9))
        self.tri_n = np.ascontiguousarray(np.concatenate([p.normals for p in placed]) if bodies else
                                          np.zeros((0, 3)))
        self.area = np.concatenate([p.areas for p in placed]) if bodies else np.zeros(0)
        nbr = [np.where(e >= 0, e + nt[k], -1) for k, e in enumerate(p.edge_neighbours() for p in placed)]
        self.tri_nbr = np.ascontiguousarray(np.concatenate(nbr) if bodies else np.zeros((0, 3), np.int64))
        self.tri_body = np.repeat(np.arange(self.n), np.diff(nt)).astype(np.int64)
        corners = self.tri0.reshape(-1, 3, 3)
        self.tri_lo = np.ascontiguousarray(corners.min(axis=1))
        self.tri_hi = np.ascontiguousarray(corners.max(axis=1))
        self.disp = np.zeros((self.n, 3))
        self._grids(skin, max_reach)

    def _grids(self, skin: float, max_reach: float) -> None:
        """One cell grid per body over its bounding box grown by the largest floe reach."""
        glo, gsize, gn, goff, starts, tris = [], [], [], [0], [], []
        for k in range(self.n):
            ids = np.arange(self.tri_offset[k], self.tri_offset[k + 1])
            lo = self.tri_lo[ids].min(axis=0) - max_reach - skin
            hi = self.tri_hi[ids].max(axis=0) + max_reach + skin
            ext = self.tri_hi[ids] - self.tri_lo[ids]
            # cells about the size of a typical triangle, but no finer than a floe and at most 64^3
            size = np.maximum(np.maximum(np.median(ext, axis=0), max_reach), (hi - lo) / 64)
            n = np.maximum(1, np.ceil((hi - lo) / size)).astype(np.int64)
            size = (hi - lo) / n
            cs, ct = kstructure.bin_triangles(ids, self.tri_lo, self.tri_hi, lo, size, n)
            starts.append(cs[:-1] + sum(len(t) for t in tris))
            tris.append(ct)
            glo.append(lo)
            gsize.append(size)
            gn.append(n)
            goff.append(goff[-1] + int(n.prod()))
        self.glo = np.array(glo, float).reshape(-1, 3)
        self.gsize = np.array(gsize, float).reshape(-1, 3)
        self.gn = np.array(gn, np.int64).reshape(-1, 3)
        self.goff = np.array(goff, np.int64)
        total = sum(len(t) for t in tris)
        self.cell_start = np.concatenate(starts + [np.array([total])]).astype(np.int64)
        self.cell_tri = np.concatenate(tris).astype(np.int64) if tris else np.zeros(0, np.int64)

    def candidates(self, x: np.ndarray, reach: np.ndarray):
        """(floes with candidates, CSR start, triangle ids) for floe centres x and reaches R + r + skin [m]."""
        return kstructure.build_candidates(x, reach, self.disp, self.glo, self.gsize, self.gn, self.goff,
                                           self.cell_start, self.cell_tri, self.tri0, self.tri_lo, self.tri_hi)


class StructureSet(MeshSet):
    """MeshSet plus what the solver needs each step: contact coefficients, motion state and loads."""

    def __init__(self, bodies: list[Body], scenario: Scenario, skin: float, max_reach: float) -> None:
        super().__init__(bodies, skin, max_reach)
        c = scenario.contact
        self.friction = np.array([c.friction_ice_structure if b.friction is None else b.friction for b in bodies])
        self.factor = np.full(self.n, c.structure_stiffness_factor)
        # motion state
        self.position = np.array([b.position for b in bodies], float).reshape(-1, 3)
        self.ref0 = np.array([b.reference_world() for b in bodies], float).reshape(-1, 3)
        self.direction = np.array([b.direction for b in bodies], float).reshape(-1, 3)
        self.ref = self.ref0.copy()
        self.surge = [SurgeModel.for_body(b, scenario) if b.motion.kind == "self_propelled" else None
                      for b in bodies]
        self.speed = np.array([b.start_speed for b in bodies], float)
        self.vel = self.speed[:, None] * self.direction
        self.moving = [k for k, b in enumerate(bodies) if b.motion.kind != "fixed"]
        self.travelled = [0.0] * self.n  # distance along the heading since the last candidate build [m]
        # loads
        self.load = np.zeros((self.n, 7))
        self.panel = np.zeros(self.ntri)
        self.load_sum = np.zeros((self.n, 7))
        self.panel_sum = np.zeros(self.ntri)
        self.peak = np.zeros((self.n, 3))
        axes = [b.load_axis(scenario) for b in bodies]
        self.load_axis = np.array([a for a, _ in axes], float).reshape(-1, 3)
        self.load_along = [name for _, name in axes]
        self.peak_along = np.full(self.n, -np.inf)
        self.impulse = np.zeros((self.n, 3))
        self.steps_summed = 0

    # -- motion -----------------------------------------------------------------------------
    def half_kick(self, dt: float) -> None:
        """Self-propelled bodies: u += (dt/2) a(u, R_ice) with the ice load of the last step."""
        for k, model in enumerate(self.surge):
            if model is not None:
                ice = float(self.load[k, :3] @ self.direction[k])
                self.speed[k] += 0.5 * dt * model.acceleration(self.speed[k], ice)
                self.vel[k] = self.speed[k] * self.direction[k]

    def drift(self, time: float, dt: float) -> float:
        """Move every body over [time, time + dt]; returns the largest distance travelled since the last
        candidate build [m]. Prescribed speed tables are integrated exactly (trapezoids)."""
        for k in self.moving:
            motion = self.bodies[k].motion
            if motion.kind == "series":
                step = table_distance(motion, time, time + dt)
                self.speed[k] = speed_at(motion, time + dt)
                self.vel[k] = self.speed[k] * self.direction[k]
            else:
                step = self.speed[k] * dt
            self.disp[k] += step * self.direction[k]
            self.travelled[k] += abs(step)
        if self.moving:
            np.add(self.ref0, self.disp, out=self.ref)
        return max(self.travelled, default=0.0)

    def mark_rebuilt(self) -> None:
        """A candidate list was built now: the bodies' travel counts from here."""
        self.travelled = [0.0] * self.n

    # -- loads --------------------------------------------------------------------------------
    def take_interval(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(mean load (B, 7), mean panel normal force (T,), peak force (B, 3), peak load along the load axis (B,))
        since the last call; resets. An interval without steps has zero loads."""
        k = max(self.steps_summed, 1)
        along = np.where(np.isfinite(self.peak_along), self.peak_along, 0.0)
        out = self.load_sum / k, self.panel_sum / k, self.peak.copy(), along
        self.load_sum[:] = 0.0
        self.panel_sum[:] = 0.0
        self.peak[:] = 0.0
        self.peak_along[:] = -np.inf
        self.steps_summed = 0
        return out


def held_floes_reaching_structures(floes: FloeSet, bodies: list[Body], duration_s: float) -> list[str]:
    """A note for each structure of prescribed motion (fixed, constant, a speed table) that held floes
    (ice.level.fixed_edges: driven at their start velocity whatever the load) reach within duration_s: their
    positions x + v t - s_b(t) e_b, s_b the body's travel along its heading e_b (Body.travel), at steps of at most a
    quarter of the smallest floe diameter of relative travel, touch its mesh. A self-propelled ship, whose speed is
    not known beforehand (it slows against them), is not checked."""
    held = np.flatnonzero(floes.fixed_mask)
    if not len(held) or not bodies:
        return []
    sub = floes.subset(held)
    step = 0.5 * float((sub.R + sub.r).min())
    drift = float(np.linalg.norm(sub.v, axis=1).max())
    nrm = floe_normals(sub)
    notes = []
    for body in (b for b in bodies if b.travel(0.0) is not None):
        meshes = MeshSet([body], 0.0, float((sub.R + sub.r).max()))
        fastest = max((abs(v) for v in body.motion.speeds_m_s), default=abs(body.motion.speed_m_s))
        count = max(2, int(math.ceil((drift + fastest) * duration_s / step)) + 1)
        for t in np.linspace(0.0, duration_s, count):
            touching = touching_structures(meshes, sub.x + sub.v * t - body.travel(t) * body.direction, sub, nrm)
            if len(touching):
                v = sub.v[touching[0]]
                notes.append(f"held floes (ice.level.fixed_edges), driven at ({v[0]:g}, {v[1]:g}, {v[2]:g}) m/s "
                             f"whatever the load, reach structure '{body.name}' at t = {t:.3g} s: no time step "
                             "keeps them out of it, so the run will stop as unstable; hold the edges that do not "
                             "run into a structure (for ice drifting onto a fixed structure, the edge upstream and "
                             "the sides)")
                break
    return notes


def floe_normals(floes: FloeSet) -> np.ndarray:
    """The unit disk normals (n, 3) of floes' orientations [-]."""
    nrm = np.zeros((floes.n, 3))
    integrate.update_normals(floes.q / np.linalg.norm(floes.q, axis=1)[:, None], nrm)
    return nrm


def touching_structures(meshes: MeshSet, x: np.ndarray, floes: FloeSet, nrm: np.ndarray,
                        clearance: float = 0.0) -> np.ndarray:
    """The floes (of floes, centres x [m], disk normals nrm) that touch a mesh of meshes: gap <= r + clearance (the
    meshes' grids must reach R + r + clearance)."""
    ids, start, tri = meshes.candidates(x, floes.R + floes.r + clearance)
    gaps = kstructure.min_gaps(ids, start, tri, meshes.tri0, x, nrm, floes.R)
    return ids[gaps <= floes.r[ids] + clearance]


def clear_of_structures(floes: FloeSet, bodies: list[Body], clearance: float = 0.0) -> tuple[FloeSet, int]:
    """The floes that neither touch a structure (gap > r + clearance) nor lie inside one; and how many went."""
    meshes = MeshSet(bodies, 0.0, float((floes.R + floes.r + clearance).max()))
    keep = np.ones(floes.n, dtype=bool)
    keep[touching_structures(meshes, floes.x, floes, floe_normals(floes), clearance)] = False
    for body in bodies:
        placed = body.placed()
        lo, hi = placed.bounds
        box = np.all((floes.x >= lo) & (floes.x <= hi), axis=1) & keep
        idx = np.nonzero(box)[0]
        if len(idx):
            keep[idx[winding_number(floes.x[idx], placed) > 0.5]] = False
    return floes.subset(keep), int(floes.n - keep.sum())
