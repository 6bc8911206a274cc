"""An :class:`~ilss.viewer.data.Animation` from a 3DA ANIMATION text file (see :mod:`ilss.io.threeda`).

Particles are floes: A = core radius R, B = dilation radius r (thickness 2B), C = outer diameter D. Floes are
the particle numbers of the whole file (a frame may hold a subset); their sizes are those of their first
appearance. Frame times are the step numbers ``itime`` (the file has no time step): ``time_unit = "step"``.
Static boundaries: each ``rplate`` as a rectangle (and a wall through its first corner), each ``line`` as a
segment; the domain is the file's total domain.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io.threeda import read_3da
from .data import Animation, Frame


class ThreeDASource:
    """Frames of a 3DA file, held in memory; reload() re-reads the file when it has changed."""

    def __init__(self, path: Path, frames: list, index: dict[int, int], stamp: tuple[int, int]) -> None:
        self.path = path
        self.frames = frames
        self.index = index
        self.stamp = stamp

    def read(self, k: int) -> Frame:
        fr = self.frames[k]
        ids = np.array([self.index[int(i)] for i in fr.ids], dtype=np.int64)
        return Frame(time=float(fr.time_s if fr.time_s is not None else fr.step), position=fr.x, quaternion=fr.q,
                     velocity=fr.v, force=None, cluster=None, structure_offset=np.zeros((0, 3)), ids=ids)

    def structure_offset(self, k: int) -> np.ndarray:
        return np.zeros((0, 3))  # a 3DA file has no structures

    def reload(self) -> Animation | None:
        return open_3da(self.path) if _stamp(self.path) != self.stamp else None

    def close(self) -> None:
        pass


def _stamp(path: Path) -> tuple[int, int]:
    st = path.stat()
    return st.st_mtime_ns, st.st_size


def open_3da(path) -> Animation:
    """Read a 3DA file (raises ilss.io.threeda.ThreeDAError, naming the line, when it is malformed)."""
    path = Path(path)
    stamp = _stamp(path)
    anim = read_3da(path)
    all_ids = np.unique(np.concatenate([fr.ids for fr in anim.frames])) if anim.frames else np.zeros(0, np.int64)
    index = {int(i): j for j, i in enumerate(all_ids)}
    abc = np.zeros((len(all_ids), 3))
    seen = np.zeros(len(all_ids), dtype=bool)
    for fr in anim.frames:
        rows = np.array([index[int(i)] for i in fr.ids], dtype=np.int64)
        new = ~seen[rows]
        abc[rows[new]] = fr.abc[new]
        seen[rows] = True
        if seen.all():
            break
    plates, lines, walls = [], [], []
    for kind, c in anim.static:
        if kind == "rplate":
            p1, p2, p3 = c.reshape(3, 3)
            plates.append(np.array([p1, p2, p3, p1 + p3 - p2]))
            normal = np.cross(p2 - p1, p3 - p2)
            if np.linalg.norm(normal) > 0:
                walls.append((p1, normal / np.linalg.norm(normal)))
        else:
            lines.append(c.reshape(2, 3))
    times = np.array([fr.time_s if fr.time_s is not None else fr.step for fr in anim.frames], dtype=float)
    known = all(fr.time_s is not None for fr in anim.frames)
    return Animation(times=times, radius=abc[:, 0], thickness=2 * abc[:, 1], diameter=abc[:, 2],
                     source=ThreeDASource(path, anim.frames, index, stamp),
                     domain=tuple(float(v) for v in anim.domain), walls=walls, plates=plates, lines=lines,
                     path=path, time_unit="s" if known and anim.frames else "step")
