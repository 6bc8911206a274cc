"""Triangle meshes of rigid structures (ship hulls, offshore structures): storage, reading, writing, checking.

Conventions: SI units (m), z up, calm water surface z = 0. Triangles are counter-clockwise seen from
outside, so the normal n = (v1 - v0) x (v2 - v0) / |...| points out of the body.

Formats: the original ILSS-DEM hull file (first line "node_count triangle_count", then X Y Z of every
node, then the three node numbers of every triangle), and through trimesh STL, OBJ, PLY, OFF, glTF/GLB, ...
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

__all__ = [
    "ILSS_EXTENSIONS",
    "MeshError",
    "TriMesh",
    "check_mesh",
    "read_ilss_hull",
    "read_mesh",
    "write_ilss_hull",
]

ILSS_EXTENSIONS = (".txt", ".dat", ".hull", ".ilss")
# trimesh formats that hold surface meshes (its point-cloud, 2D and archive formats are left out)
_TRIMESH_MESH_FORMATS = ("stl", "obj", "ply", "off", "glb", "gltf", "3mf", "dae")


class MeshError(ValueError):
    """A mesh that cannot be used; the message names the file (and line) and what is allowed."""


@dataclass(frozen=True, eq=False)
class TriMesh:
    """A triangle surface mesh: vertices (V, 3) [m] and triangles (T, 3) vertex ids, outward normals."""

    vertices: np.ndarray
    triangles: np.ndarray
    name: str = "mesh"

    def __post_init__(self):
        v = np.ascontiguousarray(np.asarray(self.vertices, dtype=np.float64).reshape(-1, 3))
        t = np.asarray(self.triangles)
        if t.size and not np.issubdtype(t.dtype, np.integer):
            if not np.all(np.isfinite(t)) or not np.all(t == np.round(t)):
                raise MeshError(f"{self.name}: triangle vertex ids must be whole numbers")
        t = np.ascontiguousarray(t.astype(np.int64).reshape(-1, 3))
        if t.size and (t.min() < 0 or t.max() >= len(v)):
            raise MeshError(f"{self.name}: triangle vertex ids must lie in 0..{len(v) - 1}")
        v.flags.writeable = False
        t.flags.writeable = False
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "triangles", t)

    def __repr__(self):
        return f"TriMesh(name={self.name!r}, vertices={len(self.vertices)}, triangles={len(self.triangles)})"

    # --- geometry -------------------------------------------------------------------------------------------
    @cached_property
    def _cross(self) -> np.ndarray:
        p = self.vertices[self.triangles]
        return np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])

    @cached_property
    def areas(self) -> np.ndarray:
        """Triangle areas A = |(v1 - v0) x (v2 - v0)| / 2 [m^2], shape (T,)."""
        return 0.5 * np.linalg.norm(self._cross, axis=1)

    @cached_property
    def normals(self) -> np.ndarray:
        """Unit outward normals (T, 3); a zero-area triangle gets (0, 0, 0)."""
        n = np.linalg.norm(self._cross, axis=1)
        out = np.zeros_like(self._cross)
        ok = n > 0
        out[ok] = self._cross[ok] / n[ok, None]
        return out

    @cached_property
    def centroids(self) -> np.ndarray:
        """Triangle centroids (v0 + v1 + v2) / 3 [m], shape (T, 3)."""
        return self.vertices[self.triangles].mean(axis=1)

    @cached_property
    def volume(self) -> float:
        """Signed enclosed volume V = sum v0 . (v1 x v2) / 6 [m^3] (divergence theorem; > 0 for outward normals)."""
        p = self.vertices[self.triangles]
        return float(np.einsum("ij,ij->", p[:, 0], np.cross(p[:, 1], p[:, 2])) / 6.0)

    @cached_property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower corner, upper corner) of the axis-aligned bounding box [m]."""
        if len(self.vertices) == 0:
            return np.zeros(3), np.zeros(3)
        return self.vertices.min(axis=0), self.vertices.max(axis=0)

    @property
    def diagonal(self) -> float:
        """Length of the bounding-box diagonal [m]."""
        lo, hi = self.bounds
        return float(np.linalg.norm(hi - lo))

    # --- topology -------------------------------------------------------------------------------------------
    @cached_property
    def _edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Undirected edge id of each directed edge (3T,), uses of each undirected edge, and its end vertices."""
        return _edge_table(self.triangles)

    def edge_neighbours(self) -> np.ndarray:
        """(T, 3) int64: the triangle across edge k = (v_k, v_{k+1 mod 3}); -1 on a boundary or non-manifold edge."""
        return _edge_neighbours(self.triangles, *self._edges[:2])

    def boundary_edges(self) -> np.ndarray:
        """(E, 2) vertex ids of the edges used by one triangle only, in that triangle's direction."""
        inv, counts, _ = self._edges
        directed = _directed_edges(self.triangles)
        return np.ascontiguousarray(directed[counts[inv] == 1])

    @property
    def is_closed(self) -> bool:
        """True when every edge is shared by exactly two triangles (watertight, manifold)."""
        return bool(len(self.triangles)) and bool(np.all(self._edges[1] == 2))

    # --- construction ---------------------------------------------------------------------------------------
    def transformed(self, scale=1.0, heading_deg=0.0, translation=(0.0, 0.0, 0.0)) -> TriMesh:
        """x' = R_z(heading) (scale x) + translation; the heading turns x towards y [deg]; scale > 0."""
        scale = float(scale)
        if not scale > 0.0:
            raise ValueError(f"scale must be > 0, got {scale}")
        a = math.radians(float(heading_deg))
        c, s = math.cos(a), math.sin(a)
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        v = (scale * self.vertices) @ rot.T + np.asarray(translation, dtype=np.float64).reshape(3)
        return TriMesh(v, self.triangles.copy(), self.name)

    @staticmethod
    def merge(meshes: Iterable[TriMesh], name: str = "merged") -> TriMesh:
        """One mesh from several: vertices stacked, triangle ids offset by the vertices before them."""
        meshes = list(meshes)
        if not meshes:
            return TriMesh(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), name)
        offsets = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
        v = np.concatenate([m.vertices for m in meshes])
        t = np.concatenate([m.triangles + o for m, o in zip(meshes, offsets)])
        return TriMesh(v, t, name)


# --- edge helpers ---------------------------------------------------------------------------------------------
def _directed_edges(triangles: np.ndarray) -> np.ndarray:
    """(3T, 2) directed edges: row 3t + k is (v_k, v_{k+1 mod 3}) of triangle t."""
    t = np.asarray(triangles, dtype=np.int64)
    return np.stack([t, np.roll(t, -1, axis=1)], axis=2).reshape(-1, 2)


def _edge_table(triangles: np.ndarray):
    directed = _directed_edges(triangles)
    if len(directed) == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 2), np.int64)
    und = np.sort(directed, axis=1)
    uniq, inv, counts = np.unique(und, axis=0, return_inverse=True, return_counts=True)
    return inv.reshape(-1), counts, uniq


def _edge_pairs(inv: np.ndarray, counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Directed-edge ids (e1, e2) of the undirected edges used exactly twice."""
    order = np.argsort(inv, kind="stable")
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    two = np.nonzero(counts == 2)[0]
    return order[starts[two]], order[starts[two] + 1]


def _edge_neighbours(triangles, inv, counts) -> np.ndarray:
    nb = np.full(len(triangles) * 3, -1, dtype=np.int64)
    e1, e2 = _edge_pairs(inv, counts)
    nb[e1] = e2 // 3
    nb[e2] = e1 // 3
    return nb.reshape(-1, 3)


# --- ILSS hull files ------------------------------------------------------------------------------------------
def _data_lines(path: Path) -> tuple[list[tuple[int, list[str]]], int]:
    """(line number, tokens) of each non-blank line; '#' and '!' start comments; commas and tabs separate."""
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise MeshError(f"{path}: cannot read the hull file ({exc.strerror or exc})") from exc
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    lines = text.splitlines()
    out = []
    for number, line in enumerate(lines, 1):
        for mark in "#!":
            cut = line.find(mark)
            if cut >= 0:
                line = line[:cut]
        tokens = line.replace(",", " ").replace(";", " ").split()
        if tokens:
            out.append((number, tokens))
    return out, len(lines)


def _number(token: str, path: Path, line: int, what: str) -> float:
    try:
        value = float(token.replace("D", "E").replace("d", "e"))  # Fortran 1.0D+02 too
    except ValueError:
        raise MeshError(f"{path}, line {line}: {token!r} is not a number; expected {what}") from None
    if not math.isfinite(value):
        raise MeshError(f"{path}, line {line}: {token!r} is not a finite number; expected {what}")
    return value


def _whole(token: str, path: Path, line: int, what: str) -> int:
    try:
        whole = int(token)
    except ValueError:
        value = _number(token, path, line, what)
        if value != round(value):
            raise MeshError(f"{path}, line {line}: {token!r} is not a whole number; expected {what}") from None
        whole = int(round(value))
    if abs(whole) >= 2**62:
        raise MeshError(f"{path}, line {line}: {token!r} is far too large; expected {what}")
    return whole


def _read_block(lines, start, count, path, n_lines, kind, counts_note):
    """Parse `count` lines of 3 values (or 4 with a leading number, ignored) from lines[start:]."""
    what = "X Y Z (or: node_number X Y Z)" if kind == "node" else "three node numbers (or: triangle_number n1 n2 n3)"
    parse = _number if kind == "node" else _whole
    values, numbers = [], []
    for k in range(count):
        if start + k >= len(lines):
            raise MeshError(
                f"{path}, line {n_lines}: the file ends after {k} of {count} {kind}s ({counts_note}); "
                f"each {kind} line holds {what}"
            )
        line, tokens = lines[start + k]
        if len(tokens) not in (3, 4):
            raise MeshError(
                f"{path}, line {line}: {kind} {k + 1} of {count} has {len(tokens)} values; expected {what}"
            )
        values.append([parse(tok, path, line, what) for tok in tokens[-3:]])
        numbers.append(line)
    return values, numbers


def read_ilss_hull(path, triangles_path=None) -> TriMesh:
    """Read an ILSS-DEM hull file: "node_count triangle_count", X Y Z per node [m], then n1 n2 n3 per triangle.

    Spaces, tabs or commas separate; blank lines and '#'/'!' comments are skipped; a node (triangle) line of 4
    numbers starts with its own number, which is ignored. Node numbers are 0-based if any is 0, else 1-based.
    With ``triangles_path`` the triangles come from that file (which may start with its own count line:
    "triangle_count" or "node_count triangle_count").
    """
    path = Path(path)
    lines, n_lines = _data_lines(path)
    if not lines:
        raise MeshError(f"{path}, line 1: the file is empty; expected the counts line 'node_count triangle_count'")
    cl, tokens = lines[0]
    expected = "the counts line 'node_count triangle_count' (two whole numbers)"
    if len(tokens) != 2:
        raise MeshError(f"{path}, line {cl}: expected {expected}, found {len(tokens)} values")
    n_nodes, n_tris = (_whole(tok, path, cl, expected) for tok in tokens)
    if n_nodes < 3 or n_tris < 1:
        raise MeshError(f"{path}, line {cl}: the counts line needs at least 3 nodes and 1 triangle, "
                        f"found {n_nodes} nodes and {n_tris} triangles")
    note = f"line {cl} announces {n_nodes} nodes and {n_tris} triangles"
    nodes, _ = _read_block(lines, 1, n_nodes, path, n_lines, "node", note)
    rest = 1 + n_nodes
    if triangles_path is None:
        tri_file, tri_lines, tri_n_lines, tstart = path, lines, n_lines, rest
    else:
        if rest < len(lines):
            raise MeshError(f"{path}, line {lines[rest][0]}: unexpected data after the last node ({note}; "
                            f"the triangles are read from {triangles_path})")
        tri_file = Path(triangles_path)
        tri_lines, tri_n_lines = _data_lines(tri_file)
        tstart = 0
        if tri_lines and len(tri_lines[0][1]) in (1, 2):
            tl, ttok = tri_lines[0]
            own = [_whole(tok, tri_file, tl, "a count line") for tok in ttok]
            if own[-1] != n_tris or (len(own) == 2 and own[0] != n_nodes):
                raise MeshError(f"{tri_file}, line {tl}: its count line ({' '.join(ttok)}) disagrees with "
                                f"{path} ({note})")
            tstart = 1
    tris, tri_line_numbers = _read_block(tri_lines, tstart, n_tris, tri_file, tri_n_lines, "triangle", note)
    end = tstart + n_tris
    if end < len(tri_lines):
        raise MeshError(f"{tri_file}, line {tri_lines[end][0]}: unexpected data after the last triangle ({note})")
    t = np.asarray(tris, dtype=np.int64)
    base = 0 if np.any(t == 0) else 1
    bad = np.nonzero(np.any((t < base) | (t >= n_nodes + base), axis=1))[0]
    if len(bad):
        row = int(bad[0])
        numbering = f"{base}-based numbering ({'a node number 0 occurs' if base == 0 else 'no node number 0'})"
        raise MeshError(
            f"{tri_file}, line {tri_line_numbers[row]}: node number out of range in triangle {row + 1}: "
            f"{' '.join(str(i) for i in t[row])}; with {numbering} and {n_nodes} nodes the node numbers must lie "
            f"in {base}..{n_nodes - 1 + base}"
        )
    return TriMesh(np.asarray(nodes, dtype=np.float64), t - base, path.stem)


def write_ilss_hull(mesh: TriMesh, path, one_based=True) -> None:
    """Write ``mesh`` as an ILSS-DEM hull file (coordinates with round-trip precision)."""
    base = 1 if one_based else 0
    out = [f"{len(mesh.vertices)} {len(mesh.triangles)}"]
    out += [" ".join(repr(float(c)) for c in xyz) for xyz in mesh.vertices]
    out += [" ".join(str(int(i) + base) for i in tri) for tri in mesh.triangles]
    Path(path).write_text("\n".join(out) + "\n")


# --- any format -----------------------------------------------------------------------------------------------
def _allowed_formats() -> str:
    return (f"ILSS hull files ({' '.join(ILSS_EXTENSIONS)}) or, through trimesh, "
            + " ".join("." + f for f in _TRIMESH_MESH_FORMATS))


def _merge_vertices(vertices: np.ndarray, triangles: np.ndarray, tol: float = 0.0):
    """Merge vertices closer than ~tol (exactly equal for tol = 0); returns (vertices, triangles, n_merged)."""
    if len(vertices) == 0:
        return vertices, triangles, 0
    keys = vertices if tol <= 0 else np.round((vertices - vertices.min(axis=0)) / tol)
    _, first, inv = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    inv = inv.reshape(-1)
    n_merged = len(vertices) - len(first)
    if n_merged == 0:
        return vertices, triangles, 0
    # keep the first occurrence's coordinates, in first-occurrence order
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return vertices[first[order]], rank[inv][triangles], n_merged


def read_mesh(path, scale=1.0, triangles_path=None) -> TriMesh:
    """Read a hull/structure mesh by extension, coordinates multiplied by ``scale`` (> 0).

    .txt .dat .hull .ilss: ILSS hull file (see read_ilss_hull); .stl .obj .ply .off .glb .gltf ...: trimesh,
    with exactly coincident vertices merged (STL stores every triangle's corners separately).
    """
    path = Path(path)
    scale = float(scale)
    if not scale > 0.0:
        raise MeshError(f"{path}: the scale must be > 0, got {scale}")
    ext = path.suffix.lower()
    if ext in ILSS_EXTENSIONS:
        mesh = read_ilss_hull(path, triangles_path)
    elif ext.lstrip(".") in _TRIMESH_MESH_FORMATS:
        if triangles_path is not None:
            raise MeshError(f"{path}: a separate triangles file is only allowed with ILSS hull files "
                            f"({' '.join(ILSS_EXTENSIONS)})")
        if not path.is_file():
            raise MeshError(f"{path}: no such mesh file")
        try:
            import trimesh
        except ImportError as exc:  # pragma: no cover - trimesh is installed with the package
            raise MeshError(f"{path}: reading {ext} needs the 'trimesh' package (pip install trimesh)") from exc
        try:
            tm = trimesh.load(str(path), force="mesh", process=False)
        except Exception as exc:  # trimesh raises many kinds
            raise MeshError(f"{path}: trimesh could not read it as a {ext} mesh: {exc}") from exc
        faces = np.asarray(getattr(tm, "faces", np.zeros((0, 3))))
        verts = np.asarray(getattr(tm, "vertices", np.zeros((0, 3))), dtype=np.float64)
        if faces.size == 0:
            raise MeshError(f"{path}: the file holds no triangles")
        verts, faces, _ = _merge_vertices(verts, faces.astype(np.int64), 0.0)
        mesh = TriMesh(verts, faces, path.stem)
    else:
        raise MeshError(f"{path}: unknown mesh format {ext or '(no extension)'!r}; allowed: {_allowed_formats()}")
    if scale != 1.0:
        mesh = TriMesh(mesh.vertices * scale, mesh.triangles, mesh.name)
    return mesh


# --- checks and repairs ---------------------------------------------------------------------------------------
def _orient(triangles: np.ndarray):
    """Consistent winding by breadth-first search over manifold edges.

    Returns (flip mask, component id per triangle, number of edges left inconsistent). In each connected
    component the smaller set of triangles is flipped.
    """
    n = len(triangles)
    inv, counts, _ = _edge_table(triangles)
    e1, e2 = _edge_pairs(inv, counts)
    directed = _directed_edges(triangles)
    same = directed[e1, 0] == directed[e2, 0]  # both traverse the edge the same way -> opposite orientation
    t1, t2 = e1 // 3, e2 // 3
    # adjacency in CSR form
    src = np.concatenate([t1, t2])
    dst = np.concatenate([t2, t1])
    rel = np.concatenate([same, same])
    order = np.argsort(src, kind="stable")
    src, dst, rel = src[order], dst[order], rel[order]
    ptr = np.searchsorted(src, np.arange(n + 1))
    dst_l, rel_l, ptr_l = dst.tolist(), rel.tolist(), ptr.tolist()
    flip = [False] * n
    comp = [-1] * n
    n_comp = 0
    for seed in range(n):
        if comp[seed] >= 0:
            continue
        comp[seed] = n_comp
        queue = deque([seed])
        while queue:
            a = queue.popleft()
            for j in range(ptr_l[a], ptr_l[a + 1]):
                b = dst_l[j]
                if comp[b] < 0:
                    comp[b] = n_comp
                    flip[b] = flip[a] ^ rel_l[j]
                    queue.append(b)
        n_comp += 1
    flip = np.array(flip, dtype=bool)
    comp = np.array(comp, dtype=np.int64)
    if n:
        flipped = np.bincount(comp, weights=flip, minlength=n_comp)
        size = np.bincount(comp, minlength=n_comp)
        flip ^= (flipped > size / 2)[comp]
    bad = int(np.count_nonzero((flip[t1] ^ flip[t2]) != same))
    return flip, comp, bad


def check_mesh(mesh: TriMesh, source, waterline_z=None) -> tuple[TriMesh, list[str]]:
    """Check and repair a mesh; returns (repaired mesh, one warning string per repair).

    Repairs: coincident vertices merged (closer than 1e-9 x bounding diagonal d); degenerate triangles
    (area < 1e-12 d^2 or a repeated vertex) and duplicate triangles dropped; unused vertices removed;
    winding made consistent; each closed part with negative signed volume flipped (an open part is judged
    with a horizontal lid at the top of its opening). Errors (MeshError naming ``source``): no triangles
    left, non-finite coordinates, and - if ``waterline_z`` is given - an opening (boundary edge) below it.
    """
    warnings: list[str] = []
    v = np.asarray(mesh.vertices, dtype=np.float64)
    t = np.asarray(mesh.triangles, dtype=np.int64)
    if len(t) == 0:
        raise MeshError(f"{source}: the mesh has no triangles")
    if not np.all(np.isfinite(v)):
        raise MeshError(f"{source}: {int(np.count_nonzero(~np.all(np.isfinite(v), axis=1)))} vertices have "
                        f"non-finite coordinates")
    used = np.unique(t)
    diag = float(np.linalg.norm(np.ptp(v[used], axis=0)))
    if diag <= 0.0:
        raise MeshError(f"{source}: all vertices coincide; no usable triangles")

    v, t, n_merged = _merge_vertices(v, t, 1e-9 * diag)
    if n_merged:
        warnings.append(f"{source}: merged {n_merged} coincident vertices")

    p = v[t]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    repeated = (t[:, 0] == t[:, 1]) | (t[:, 1] == t[:, 2]) | (t[:, 2] == t[:, 0])
    degenerate = repeated | (area < 1e-12 * diag * diag)
    if np.any(degenerate):
        warnings.append(f"{source}: dropped {int(np.count_nonzero(degenerate))} degenerate triangles "
                        f"(zero area or a repeated vertex)")
        t = t[~degenerate]
    if len(t) == 0:
        raise MeshError(f"{source}: no triangles left after dropping degenerate ones")

    _, first = np.unique(np.sort(t, axis=1), axis=0, return_index=True)
    if len(first) < len(t):
        warnings.append(f"{source}: dropped {len(t) - len(first)} duplicate triangles")
        t = t[np.sort(first)]

    used = np.unique(t)
    if len(used) < len(v):
        warnings.append(f"{source}: removed {len(v) - len(used)} vertices used by no triangle")
        remap = np.full(len(v), -1, dtype=np.int64)
        remap[used] = np.arange(len(used))
        v, t = v[used], remap[t]

    flip, comp, bad = _orient(t)
    if np.any(flip):
        warnings.append(f"{source}: inconsistent winding; flipped {int(np.count_nonzero(flip))} of {len(t)} "
                        f"triangles to match their neighbours")
        t = t.copy()
        t[flip] = t[flip][:, ::-1]
    if bad:
        warnings.append(f"{source}: the winding could not be made consistent across {bad} edges "
                        f"(non-orientable or non-manifold surface)")

    inv, counts, uniq = _edge_table(t)
    if np.any(counts > 2):
        warnings.append(f"{source}: {int(np.count_nonzero(counts > 2))} edges are shared by more than two "
                        f"triangles (non-manifold)")
    # outward normals, part by part
    directed = _directed_edges(t)
    edge_comp = comp[np.arange(len(directed)) // 3]
    boundary = counts[inv] == 1
    p = v[t]
    det = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])) / 6.0
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    flip_parts = []
    for c in range(int(comp.max()) + 1):
        in_c = comp == c
        b_c = boundary & (edge_comp == c)
        if not np.any(b_c):
            vol = det[in_c].sum()
        else:  # open part: close it with a lid at z_ref, V = sum (z_c - z_ref) n_z A
            z_ref = v[directed[b_c]][..., 2].max()
            vol = np.sum((p[in_c, :, 2].mean(axis=1) - z_ref) * 0.5 * cross[in_c, 2])
        if vol < 0:
            flip_parts.append(c)
    if flip_parts:
        fl = np.isin(comp, flip_parts)
        t = t.copy()
        t[fl] = t[fl][:, ::-1]
        what = "all" if np.all(fl) else f"{int(np.count_nonzero(fl))} of"
        warnings.append(f"{source}: the normals pointed inward (negative signed volume); flipped {what} "
                        f"{len(t)} triangles so they point outward")

    if waterline_z is not None:
        be = directed[boundary]
        if len(be):
            z = v[be][..., 2].min(axis=1)
            below = z < float(waterline_z) - 1e-9 * diag
            if np.any(below):
                raise MeshError(
                    f"{source}: open below the waterline: {int(np.count_nonzero(below))} boundary edges, lowest at "
                    f"z = {z.min():.3f} m; close the hull or raise it (openings are allowed only above "
                    f"z = {float(waterline_z) + 0.0:g} m)"
                )
    return TriMesh(v, t, mesh.name), warnings

