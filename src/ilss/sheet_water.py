"""The water under bonded ice coupled over the whole sheet (hydro.sheet_heave_model = "coupled").

Vertically the elements of a bonded field move as (M + rho_w K) a_z = F_z, K the added-mass matrix of the rigid
lid (kernels/sheet_water.py, docs/physics.md §6.7): an element pushed on its own carries the water of its own
disk, a bowl l wide the water of the bowl, and the pieces the sheet breaks into keep pushing on each other
through the water. The inverse of M + rho_w K is formed once and kept: an element on the lid that has moved by
more than REFRESH of its diameter (less the mean drift of them all) or whose wetted area, share of the lid or mass has
changed by more than REFRESH has its row and column replaced, and the inverse follows by the Woodbury identity
(Hager 1989, "Updating the inverse of a matrix", SIAM Review 31), in n^2 k for k such elements instead of the n^3
of a new inverse; every step then costs one product of the inverse with the vertical forces.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import blas

from .kernels import sheet_water as kwater
from .scenario import ScenarioError

#: an element's row is renewed when it has moved by this fraction of its diameter, or its wetted area, share of the
#: lid or mass has changed by this fraction [-]
REFRESH = 0.1
#: the pending low-rank updates are merged into the inverse when they exceed this many columns: each step's product
#: then reads 2 n MERGE more numbers at most, and a merge costs 2 n^2 MERGE operations in one pass over the matrix
MERGE = 64
#: a new inverse once the rows renewed since the last one exceed this many times the elements (the Woodbury
#: updates' rounding; docs/physics.md §6.7), or when one step renews more than a quarter of them
REBUILD = 4
#: the most elements the matrix takes (its inverse is kept in double and single precision: 1.2 GB for 10 000, and
#: about three times that while it is formed)
MAX_ELEMENTS = 10_000


def _wave(sim) -> tuple:
    """The Airy wave's arguments of kernels.hydro.wave_state after the position: (t, amp, k, omega, cos, sin of
    its direction, depth)."""
    return (sim.time, sim.wave_amp, sim.wave_k, sim.wave_omega, sim.wave_dir[0], sim.wave_dir[1],
            sim.scenario.water.depth_m)


class SheetWater:
    """The coupled heave added mass of the elements of bonded fields that are free to move vertically."""

    def __init__(self, sim, heaving: np.ndarray):
        """heaving: which elements carry the water under the sheet (those of bonded fields)."""
        self.heaving = heaving
        self.rho_w = sim.scenario.water.density_kg_m3
        self.plan = sim.vol / (2 * sim.r)  # plan area of each element [m^2]
        self.size = 2 * np.sqrt(self.plan / math.pi)
        self.idx = np.zeros(0, dtype=np.int64)
        self.inverse = np.zeros((0, 0), dtype=np.float32)
        self.left = self.right = np.zeros((0, 0))  # the updates not yet merged: B = exact - left right^T
        self.builds = 0  # inverses formed
        self.updates = 0  # low-rank updates of it
        self._stale = True
        self._check_size(sim)

    def _check_size(self, sim) -> None:
        n = int(np.count_nonzero(self.heaving & (sim.mobile[:, 0] > 0)))
        if n > MAX_ELEMENTS:
            raise ScenarioError(
                f"hydro.sheet_heave_model = 'coupled': {n} elements of bonded ice are free to move, above the "
                f"{MAX_ELEMENTS} its matrix can take; allowed: fewer (coarser ice.level.element_diameter_m or a "
                f"smaller ice.region) or sheet_heave_model = 'local'")

    def invalidate(self) -> None:
        """Form a new inverse before the next product (the held elements changed)."""
        self._stale = True

    def _lid(self, sim):
        """(wetted plan area [m^2], share of the lid [-]) of the coupled elements, 0 elsewhere
        (kernels/sheet_water.lid_state)."""
        wet, s = np.zeros(sim.n), np.zeros(sim.n)
        kwater.lid_state(self.idx, sim.x, sim.r, sim.vsub, sim.vol, self.plan, self.size, *_wave(sim), wet, s)
        return wet, s

    def _rows(self, rows: np.ndarray, sim) -> np.ndarray:
        """Rows `rows` (positions in idx) of M + rho_w K at the state the inverse holds [kg]."""
        out = np.empty((len(rows), len(self.idx)))
        kwater.mass_rows(rows, self.idx, self.x_ref, self.wet, self.s, self.mass[self.idx], self.rho_w, sim.box,
                         sim.periodic, out)
        return out

    def _build(self, sim) -> None:
        self._check_size(sim)
        self.idx = np.flatnonzero(self.heaving & (sim.mobile[:, 0] > 0)).astype(np.int64)
        sim.coupled[:] = False
        sim.coupled[self.idx] = True
        self.wet, self.s = self._lid(sim)
        self.mass = sim.m + sim.madd
        self.x_ref = sim.x.copy()
        n = len(self.idx)
        matrix = self._rows(np.arange(n), sim)
        self.exact = np.linalg.inv(matrix) if n else matrix
        self.left = self.right = np.zeros((n, 0))
        self.water_az = np.zeros(n)  # the water's vertical acceleration at each coupled element [m/s^2]
        self._renewed = 0
        self.builds += 1
        self._stale = False
        self._fresh = True

    def _renew(self, sim) -> None:
        """Replace the rows and columns of the elements that changed, and the inverse by the Woodbury identity:
        with D their new rows less the old (D's block on themselves halved), M' = M + U W U^T, U = [P, D^T],
        W = [[0, I], [I, 0]], so M'^-1 = B - B U (W + U^T B U)^-1 U^T B (B = M^-1, P picks their columns).
        The inverse is held as B = exact - L R^T: each update appends R += [B U], L += [B U (W + U^T B U)^-1]
        (the one product exact D^T, n^2 k, and n k m more for the m columns pending) instead of rewriting the n x n
        matrix; they are merged into exact when they exceed MERGE columns."""
        idx = self.idx
        drift = kwater.drift_since(idx, sim.x, self.x_ref, sim.box, sim.periodic)
        wet, s = self._lid(sim)
        flags = np.empty(len(idx), dtype=np.int8)
        kwater.changed(idx, sim.x, self.x_ref, drift, self.size, self.plan, wet, s, sim.m, sim.madd, self.wet,
                       self.s, self.mass, REFRESH, sim.box, sim.periodic, flags)
        moved = idx[flags == kwater.MOVED]
        self.x_ref[moved] = sim.x[moved] - drift  # off the lid: the mean drift follows them, their rows stay
        rows = np.flatnonzero(flags == kwater.RENEW)
        if not len(rows):
            return
        n, k = len(idx), len(rows)
        if k > n // 4 or self._renewed + k > REBUILD * n:
            self._build(sim)
            return
        old = self._rows(rows, sim)
        i = idx[rows]
        self.x_ref[i] = sim.x[i] - drift
        self.wet[i], self.s[i], self.mass[i] = wet[i], s[i], (sim.m + sim.madd)[i]
        d = self._rows(rows, sim) - old
        d[:, rows] *= 0.5
        # B U with B = B0 - L R^T: B0 U (B0 = exact) less L (R^T U)
        bu = np.hstack([self.exact[:, rows], self.exact @ d.T])
        if self.left.shape[1]:
            bu -= self.left @ np.hstack([self.right[rows].T, self.right.T @ d.T])
        w = np.zeros((2 * k, 2 * k))
        w[:k, k:] = w[k:, :k] = np.eye(k)
        c = w + np.vstack([bu[rows], d @ bu])  # W + U^T B U, symmetric
        self.right = np.hstack([self.right, bu])
        self.left = np.hstack([self.left, np.linalg.solve(c, bu.T).T])
        self._renewed += k
        self.updates += 1
        if self.left.shape[1] > MERGE:
            self._merge()

    def _merge(self) -> None:
        """exact -= L R^T in place (one pass over the matrix for all the pending updates), and L, R emptied."""
        # exact^T -= R L^T: the transpose of a C-ordered matrix is Fortran-ordered, so BLAS writes it in place
        self.exact = blas.dgemm(-1.0, self.right, self.left, beta=1.0, c=self.exact.T, trans_b=True,
                                overwrite_c=True).T
        self.left = self.right = np.zeros((len(self.idx), 0))
        self._fresh = True

    def accelerate(self, sim) -> None:
        """sim.az = the vertical accelerations of the coupled elements from the total forces in sim.force and the
        water's own vertical acceleration (which carries the added mass with it)."""
        if self._stale:
            self._build(sim)
        else:
            self._renew(sim)
        if self._fresh:
            # single precision halves the memory that each step's product reads (its sums are kept in double)
            self.inverse = self.exact.astype(np.float32)
            self._fresh = False
        if sim.wave_amp > 0 or sim.flows:  # else it stays 0
            kwater.water_acceleration(self.idx, sim.x, sim.water_a, *_wave(sim), self.water_az)
        kwater.accelerations(self.inverse, self.left, self.right, self.idx, sim.force, self.mass, self.water_az, sim.az)
