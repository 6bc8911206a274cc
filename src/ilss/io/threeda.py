"""The original program's animation file, the text format "3DA" (ILSS-DEM manual, figure 2.2, Help.dat).

Layout (one record a line; lengths in m, velocities in m/s)::

    3DA:
    Xmin Xmax Ymin Ymax Zmin Zmax            total domain
    X'min X'max Y'min Y'max Z'min Z'max      tank domain
    NB_static
    iB line   x1 y1 z1 x2 y2 z2              NB_static lines: a segment ...
    iB rplate x1 y1 z1 x2 y2 z2 x3 y3 z3     ... or a rectangular plate
    itime N NB_dynamics                      one frame: step, particles, wave points
    iB x Z                                   NB_dynamics lines: the wave profile along x
    i TV x y z A B C u v w Q0 Q1 Q2 Q3       N lines: the particles
    ... next frame ...

Particle columns as written by :func:`animation_from_results`:

=========  ===========================================================
column     meaning
=========  ===========================================================
i          particle number (1..N, the floe index + 1)
TV         particle type: 1 = dilated-disk floe
x y z      floe centre position [m]
A          core (centre disk) radius R [m]
B          dilation radius r = thickness/2 [m]
C          outer diameter D = 2(R + r) [m]
u v w      floe centre velocity [m/s]
Q0..Q3     unit quaternion (w, x, y, z); the disk normal is the body z
=========  ===========================================================

``itime`` is the step number round(t / dt). An ``rplate`` is three consecutive corners p1, p2, p3 of a
rectangle (the fourth is p1 + p3 - p2). Numbers are written with ``repr`` (shortest text that reads back
to the same float64), so a written file reads back exactly. The reader takes spaces, tabs or commas as
separators, skips blank lines and comments after ``#`` or ``!``, accepts Fortran ``D`` exponents and a
header ``3DA:`` or ``3DA``; every malformed file raises :class:`ThreeDAError` naming the line.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["Animation", "Frame", "ThreeDAError", "animation_from_results", "export_3da", "read_3da",
           "write_3da"]

#: values of each static boundary kind
STATIC_KINDS = {"line": 6, "rplate": 9}
#: TV of a dilated-disk floe
TV_FLOE = 1.0
_PARTICLE_COLS = 15


@dataclass
class Frame:
    """One animation frame: step number, time [s] (None when unknown), wave profile, particles."""

    step: int
    time_s: float | None
    wave: np.ndarray  # (M, 2): x [m], Z [m]
    ids: np.ndarray  # (N,) int
    tv: np.ndarray  # (N,) particle type
    x: np.ndarray  # (N, 3) position [m]
    abc: np.ndarray  # (N, 3) A, B, C [m]
    v: np.ndarray  # (N, 3) velocity [m/s]
    q: np.ndarray  # (N, 4) quaternion w, x, y, z


@dataclass
class Animation:
    """A 3DA file: domain and tank boxes (xmin xmax ymin ymax zmin zmax [m]), static boundaries, frames."""

    domain: np.ndarray
    tank: np.ndarray
    static: list[tuple[str, np.ndarray]] = field(default_factory=list)
    frames: list[Frame] = field(default_factory=list)


class ThreeDAError(ValueError):
    """A malformed 3DA file; the message is '<file>, line <n>: <what was wrong>; expected <what>'."""


# -- reading -------------------------------------------------------------------------------------------
_COMMENT = re.compile(r"[#!]")
_INT = re.compile(r"[+-]?[0-9]+", re.ASCII)
_NUM_TEXT = r"[+-]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eEdD][+-]?[0-9]+)?|nan|inf|infinity)"
_NUM = re.compile(_NUM_TEXT, re.ASCII | re.IGNORECASE)
#: text of plain decimal numbers only: there Python's float() takes exactly what _NUM takes
_PLAIN = re.compile(r"[0-9.+\-eE ]*")
_BOX = ("Xmin", "Xmax", "Ymin", "Ymax", "Zmin", "Zmax")
_COLS = ("i", "TV", "x", "y", "z", "A", "B", "C", "u", "v", "w", "Q0", "Q1", "Q2", "Q3")


def _show(tok: str) -> str:
    return repr(tok if len(tok) <= 30 else tok[:27] + "...")


class _Lines:
    """Non-blank lines of a file as (1-based line number, tokens), comments removed."""

    def __init__(self, text: str, name: str) -> None:
        self.name = name
        self.rows = []
        lines = text.split("\n")
        for n, line in enumerate(lines, 1):
            m = _COMMENT.search(line) if ("#" in line or "!" in line) else None
            if m:
                line = line[:m.start()]
            toks = line.replace(",", " ").split()  # whitespace (any, CR included) and commas separate
            if toks:
                self.rows.append((n, toks))
        self.end = len(lines) if lines[-1] else len(lines) - 1  # number of the last line
        self.k = 0

    def error(self, n: int, what: str, expected: str) -> ThreeDAError:
        return ThreeDAError(f"{self.name}, line {n}: {what}; expected {expected}")

    def next(self, expected: str, after: str = "") -> tuple[int, list[str]]:
        if self.k >= len(self.rows):
            raise self.error(self.end + 1, f"end of file{after}", expected)
        row = self.rows[self.k]
        self.k += 1
        return row

    def more(self) -> bool:
        return self.k < len(self.rows)

    def integer(self, n: int, tok: str, what: str, expected: str) -> int:
        if not _INT.fullmatch(tok):
            raise self.error(n, f"{what} {_show(tok)} is not an integer", expected)
        return int(tok)

    def numbers(self, n: int, toks: list[str], names, expected: str) -> list[float]:
        for tok, name in zip(toks, names):
            if not _NUM.fullmatch(tok):
                raise self.error(n, f"{name} = {_show(tok)} is not a number", expected)
        return [_float(t) for t in toks]


def _float(tok: str) -> float:
    return float(tok.replace("d", "e").replace("D", "e")) if ("d" in tok or "D" in tok) else float(tok)


def _count(lines: _Lines, n: int, tok: str, what: str, expected: str) -> int:
    c = lines.integer(n, tok, what, expected)
    if c < 0:
        raise lines.error(n, f"{what} {c} is negative", expected)
    return c


def read_3da(path) -> Animation:
    """Read a 3DA animation file (lengths [m], velocities [m/s]); frames get time_s = None."""
    path = Path(path)
    name = str(path)
    data = path.read_bytes()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        n = data.count(b"\n", 0, err.start) + 1
        raise ThreeDAError(f"{name}, line {n}: byte 0x{data[err.start]:02x} is not UTF-8 text; "
                           "expected a text file") from None
    if text.startswith("\ufeff"):
        text = text[1:]
    lines = _Lines(text, name)
    n, toks = lines.next("the header '3DA:'", " (empty file)")
    if not (len(toks) in (1, 2) and toks[0].upper() in ("3DA", "3DA:") and toks[1:] in ([], [":"])):
        raise lines.error(n, f"header {_show(' '.join(toks))} is not a 3DA header", "'3DA:' or '3DA' alone")
    boxes = []
    for label in ("total domain", "tank domain"):
        expected = f"the {label}: 6 numbers Xmin Xmax Ymin Ymax Zmin Zmax"
        n, toks = lines.next(expected)
        if len(toks) != 6:
            raise lines.error(n, f"{len(toks)} values for the {label}", expected)
        boxes.append(np.array(lines.numbers(n, toks, [f"{label} {b}" for b in _BOX], expected)))
    expected = "NB_static, the number of static boundaries (one integer)"
    n, toks = lines.next(expected)
    if len(toks) != 1:
        raise lines.error(n, f"{len(toks)} values where NB_static was due", expected)
    nstatic = _count(lines, n, toks[0], "NB_static", expected)
    nline = n
    static = []
    for ib in range(nstatic):
        expected = "a static boundary 'iB line x1 y1 z1 x2 y2 z2' or 'iB rplate x1 y1 z1 x2 y2 z2 x3 y3 z3'"
        n, toks = lines.next(expected, f" after {ib} of NB_static = {nstatic} static boundaries (line {nline})")
        lines.integer(n, toks[0], "boundary number iB", expected)
        kind = toks[1].lower() if len(toks) > 1 else ""
        if kind not in STATIC_KINDS:
            got = f"boundary kind {_show(toks[1])}" if len(toks) > 1 else "no boundary kind"
            raise lines.error(n, f"{got} (static boundary {ib + 1} of NB_static = {nstatic} at line {nline})",
                              "kind 'line' or 'rplate'")
        need = STATIC_KINDS[kind]
        if len(toks) != need + 2:
            raise lines.error(n, f"{len(toks) - 2} coordinates for a {kind}", f"{need} coordinates")
        names = [f"{kind} {a}{j}" for j in range(1, 4) for a in "xyz"]
        static.append((kind, np.array(lines.numbers(n, toks[2:], names, f"{need} coordinates"))))
    frames = []
    while lines.more():
        frames.append(_read_frame(lines))
    return Animation(domain=boxes[0], tank=boxes[1], static=static, frames=frames)


def _read_frame(lines: _Lines) -> Frame:
    expected = "a frame header 'itime N NB_dynamics' (three integers)"
    n0, toks = lines.next(expected)
    if len(toks) != 3:
        hint = " (a particle line: more particle lines than the frame's N?)" if len(toks) == _PARTICLE_COLS else ""
        raise lines.error(n0, f"{len(toks)} values where a frame header was due{hint}", expected)
    step = lines.integer(n0, toks[0], "itime", expected)
    npart = _count(lines, n0, toks[1], "N", expected)
    nwave = _count(lines, n0, toks[2], "NB_dynamics", expected)
    wave = []
    for j in range(nwave):
        expected = "a wave boundary point 'iB x Z' (an integer and two numbers)"
        n, toks = lines.next(expected, f" after {j} of NB_dynamics = {nwave} wave points (frame at line {n0})")
        if len(toks) != 3:
            raise lines.error(n, f"{len(toks)} values for wave point {j + 1} of NB_dynamics = {nwave} "
                              f"(frame at line {n0})", expected)
        lines.integer(n, toks[0], "wave point number iB", expected)
        wave.append(lines.numbers(n, toks[1:], ("wave point x", "wave point Z"), expected))
    ids = []
    rows = []
    expected = "a particle line 'i TV x y z A B C u v w Q0 Q1 Q2 Q3' (15 values)"
    for j in range(npart):
        n, toks = lines.next(expected, f" after {j} of N = {npart} particle lines (frame at line {n0})")
        if len(toks) != _PARTICLE_COLS:
            raise lines.error(n, f"{len(toks)} values for particle {j + 1} of N = {npart} (frame at line {n0})",
                              expected)
        ids.append(lines.integer(n, toks[0], "particle number i", expected))
        rows.append((n, toks))
    # fast path: a block of plain decimal numbers converted in one go; else checked line by line
    flat = [t for _, toks in rows for t in toks[1:]]
    p = None
    if _PLAIN.fullmatch(" ".join(flat)):
        try:
            p = np.array(flat, dtype=float)
        except ValueError:
            p = None
    if p is None:
        p = np.array([v for n, toks in rows for v in lines.numbers(n, toks[1:], _COLS[1:], expected)], dtype=float)
    p = p.reshape(npart, _PARTICLE_COLS - 1)
    return Frame(step=step, time_s=None, wave=np.array(wave, dtype=float).reshape(nwave, 2),
                 ids=np.array(ids, dtype=np.int64), tv=p[:, 0].copy(), x=p[:, 1:4].copy(), abc=p[:, 4:7].copy(),
                 v=p[:, 7:10].copy(), q=p[:, 10:14].copy())


# -- writing -------------------------------------------------------------------------------------------
def _f(x) -> str:
    return repr(float(x))


def _tv(x) -> str:
    """TV as an integer when it is one (readable as INTEGER by the original viewer), else a float."""
    x = float(x)
    if math.isfinite(x) and x == int(x) and abs(x) < 2**53 and not (x == 0 and math.copysign(1, x) < 0):
        return str(int(x))
    return repr(x)


def _shape(name: str, a, shape: tuple) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    if a.shape != shape:
        raise ValueError(f"{name} has shape {a.shape}, expected {shape}")
    return a


def write_3da(animation: Animation, path) -> None:
    """Write an Animation as a 3DA text file (exact float64 round trip through :func:`read_3da`)."""
    out = ["3DA:"]
    for name in ("domain", "tank"):
        out.append(" ".join(map(_f, _shape(name, getattr(animation, name), (6,)))))
    out.append(str(len(animation.static)))
    for ib, (kind, coords) in enumerate(animation.static, 1):
        if kind not in STATIC_KINDS:
            raise ValueError(f"static boundary {ib}: kind {kind!r}, expected 'line' or 'rplate'")
        c = _shape(f"static boundary {ib} ({kind})", coords, (STATIC_KINDS[kind],))
        out.append(f"{ib} {kind} " + " ".join(map(_f, c)))
    for k, fr in enumerate(animation.frames):
        ids = np.asarray(fr.ids)
        n = len(ids)
        wave = np.asarray(fr.wave, dtype=float).reshape(-1, 2)
        tv = _shape(f"frame {k} tv", fr.tv, (n,))
        cols = [_shape(f"frame {k} {a}", getattr(fr, a), (n, w)) for a, w in (("x", 3), ("abc", 3), ("v", 3),
                                                                                 ("q", 4))]
        out.append(f"{int(fr.step)} {n} {len(wave)}")
        out.extend(f"{j} {_f(x)} {_f(z)}" for j, (x, z) in enumerate(wave, 1))
        p = np.hstack(cols)
        for i in range(n):
            out.append(f"{int(ids[i])} {_tv(tv[i])} " + " ".join(map(_f, p[i].tolist())))
    Path(path).write_text("\n".join(out) + "\n", encoding="utf-8")


# -- from a results file -------------------------------------------------------------------------------
def _wall_rplate(point, normal, box) -> np.ndarray:
    """Three consecutive corners (9 numbers [m]) of a rectangle of the wall plane clipped to the box.

    box = (xmin, xmax, ymin, ymax, zmin, zmax). The rectangle has sides along u = n x z (horizontal; x
    when n is vertical) and w = n x u, and is the smallest such one that holds the polygon where the plane
    meets the box. That is exact whenever n has a zero component (vertical walls, axis-aligned walls); for
    other planes it covers the polygon and reaches a little beyond the box. A plane that misses the box
    gets the rectangle holding the box corners projected onto it.
    """
    p0 = np.asarray(point, dtype=float)
    nrm = np.asarray(normal, dtype=float)
    nrm = nrm / np.linalg.norm(nrm)
    lo = np.array(box[0::2], dtype=float)
    hi = np.array(box[1::2], dtype=float)
    u = np.cross(nrm, [0.0, 0.0, 1.0])
    if np.linalg.norm(u) < 1e-12:
        u = np.array([1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    w = np.cross(nrm, u)
    w /= np.linalg.norm(w)
    corners = np.array([[(lo, hi)[i >> a & 1][a] for a in range(3)] for i in range(8)])
    s = (corners - p0) @ nrm
    tol = 1e-12 * float(np.max(hi - lo))
    pts = [corners[i] for i in range(8) if abs(s[i]) <= tol]
    for i in range(8):
        for a in range(3):
            j = i | (1 << a)
            if j != i and s[i] * s[j] < 0 and abs(s[i]) > tol and abs(s[j]) > tol:
                pts.append(corners[i] + (corners[j] - corners[i]) * (s[i] / (s[i] - s[j])))
    pts = np.array(pts).reshape(-1, 3)
    if len(pts) < 3:
        pts = corners - np.outer(s, nrm)
    uc, wc = (pts - p0) @ u, (pts - p0) @ w
    if np.ptp(uc) <= tol or np.ptp(wc) <= tol:  # the plane only touches an edge or corner
        pts = corners - np.outer(s, nrm)
        uc, wc = (pts - p0) @ u, (pts - p0) @ w
    rect = [(uc.min(), wc.min()), (uc.max(), wc.min()), (uc.max(), wc.max())]
    out = np.array([p0 + a * u + b * w for a, b in rect])
    # snap onto the box faces (rounding in p0 + a u + b w), and keep the wall's own coordinate exact
    for a in range(3):
        if np.count_nonzero(nrm) == 1 and nrm[a] != 0:
            out[:, a] = p0[a]
            continue
        for bound in (lo[a], hi[a]):
            near = np.abs(out[:, a] - bound) <= tol
            out[near, a] = bound
    return out.reshape(9)


def animation_from_results(results_path, wave_points: int = 64) -> Animation:
    """The run in a results file (``ilss`` NetCDF-4) as an Animation; frames carry their time [s].

    Total domain: the scenario's domain box; tank: the ice region (default the domain) with the domain's
    z range; static boundaries: each domain wall as an rplate clipped to the domain; wave boundary:
    ``wave_points`` points from x_min to x_max at the middle y, Z = a cos(k (x cos b + y sin b) - omega t)
    (0 in calm water or without water). Particles: TV = 1, A = R, B = r, C = D (see the module table).
    """
    import h5netcdf

    from ..floes import airy_wave
    from ..results import written_count
    from ..scenario import parse_scenario

    if int(wave_points) != wave_points or wave_points < 0:
        raise ValueError(f"wave_points = {wave_points!r}, expected a whole number >= 0")
    wave_points = int(wave_points)
    with h5netcdf.File(results_path, "r") as f:
        sc = parse_scenario(str(f.attrs["scenario"]), source=f"{results_path} (attribute scenario)")
        dt = float(f.attrs["time_step_s"])
        t = np.asarray(f["frame_time"][:], dtype=float)
        # a frame is complete once its time is written (last); drop an unfinished one at the end
        nf = written_count(t)
        t = t[:nf]
        pos = np.asarray(f["position"][:nf], dtype=float)
        quat = np.asarray(f["quaternion"][:nf], dtype=float)
        vel = np.asarray(f["velocity"][:nf], dtype=float)
        abc = np.column_stack([np.asarray(f[a][:], dtype=float) for a in ("core_radius", "dilation_radius",
                                                                          "diameter")]).reshape(-1, 3)
    d = sc.domain
    domain = np.array([d.x_min, d.x_max, d.y_min, d.y_max, d.z_min, d.z_max], dtype=float)
    reg = sc.ice.region
    tank = np.array([d.x_min if reg.x_min is None else reg.x_min, d.x_max if reg.x_max is None else reg.x_max,
                     d.y_min if reg.y_min is None else reg.y_min, d.y_max if reg.y_max is None else reg.y_max,
                     d.z_min, d.z_max], dtype=float)
    static = [("rplate", _wall_rplate(w.point, w.normal, domain)) for w in d.walls]
    amp, k, omega, cdir, sdir, _ = airy_wave(sc)
    if not sc.water.enabled:
        amp = 0.0
    xw = np.linspace(d.x_min, d.x_max, wave_points)
    yw = 0.5 * (d.y_min + d.y_max)
    n = abc.shape[0]
    ids = np.arange(1, n + 1, dtype=np.int64)
    tv = np.full(n, TV_FLOE)
    frames = []
    for j in range(nf):
        z = amp * np.cos(k * (xw * cdir + yw * sdir) - omega * t[j]) if amp > 0 else np.zeros(wave_points)
        frames.append(Frame(step=int(round(t[j] / dt)), time_s=float(t[j]), wave=np.column_stack([xw, z]),
                            ids=ids.copy(), tv=tv.copy(), x=pos[j], abc=abc.copy(), v=vel[j], q=quat[j]))
    return Animation(domain=domain, tank=tank, static=static, frames=frames)


def export_3da(results_path, out_path, wave_points: int = 64) -> int:
    """Write the results file's run as a 3DA animation file; returns the number of frames written."""
    anim = animation_from_results(results_path, wave_points)
    write_3da(anim, out_path)
    return len(anim.frames)
