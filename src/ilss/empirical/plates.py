"""A floating ice sheet loaded vertically along its edge: the elastic thin-plate solution.

The loads at which a cone or a ship's bow breaks level ice are usually estimated with beams (Croasdale's
2-D method, Lindqvist's bending term) widened by an empirical width. This module gives the plate answer
for the same loading, so that the DEM sheet and those formulas can be set beside the theory they build on.

Problem (solved for a point force by Kerr & Kwak 1993, Arch. Appl. Mech. 63:210): a Kirchhoff plate of
rigidity D = E h^3/(12 (1 - nu^2)) on a Winkler foundation of modulus k = rho_w g occupies x >= 0; its edge
x = 0 is free (M_x = 0) and carries an upward shear load V_x = q for |y| <= w/2 (q = P/w [N/m]). With
l = (D/k)^(1/4), every length below is in units of l and every moment in units of q l. A Fourier transform
along the edge, w(x, y) = (1/pi) int_0^inf W(x, k) cos(k y) dk, leaves for each wavenumber k

    (d^2/dx^2 - k^2)^2 W + W = 0,     W = A exp(-s1 x) + B exp(-s2 x),     s1,2 = sqrt(k^2 +- i)   (Re s > 0)
    W'' - nu k^2 W = 0,   W''' - (2 - nu) k^2 W' = q_hat(k) = 2 sin(k w/2)/k          at x = 0

(the free-edge conditions of Timoshenko & Woinowsky-Krieger 1959, Theory of Plates and Shells). The moments are
M_x = -(W'' - nu k^2 W), M_y = -(nu W'' - k^2 W) and M_xy = (1 - nu) k W' (transformed with sin(k y)).
For w >> 1 this is Hetenyi's (1946) semi-infinite beam on an elastic foundation loaded at its end, whose
largest moment, e^(-pi/4) q l = 0.456 q l at x = pi/(2 sqrt(2)) l, is the bending term of Croasdale's method.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .common import require

__all__ = ["PlateEdgeLoad", "characteristic_length", "edge_line_load_fields", "floating_plate_edge_load"]


def characteristic_length(thickness_m: float, youngs_modulus_Pa: float, poisson_ratio: float = 0.3,
                          water_density_kg_m3: float = 1025.0, gravity_m_s2: float = 9.81) -> float:
    """l = (E h^3 / (12 (1 - nu^2) rho_w g))^(1/4) [m]: the floating sheet's characteristic length (Hetenyi 1946)."""
    return (youngs_modulus_Pa * thickness_m**3
            / (12 * (1 - poisson_ratio**2) * water_density_kg_m3 * gravity_m_s2)) ** 0.25


def edge_line_load_fields(width: float, poisson_ratio: float, x: np.ndarray, y: np.ndarray,
                          wavenumbers: int = 20000) -> dict[str, np.ndarray]:
    """Deflection w and moments M_x, M_y, M_xy on the grid x (rows) by y (columns) under a unit edge line load.

    Lengths in units of l, the deflection in q l^3/D and the moments in q l, for a load q = 1 per unit length
    over |y| <= width/2 at the free edge x = 0 (module docstring). The k-integral runs to 40 + 80/width by the
    trapezoidal rule on `wavenumbers` points.
    """
    nu = poisson_ratio
    k = np.linspace(0.0, 40.0 + 80.0 / width, wavenumbers)
    load = np.empty_like(k)
    load[0] = width
    load[1:] = 2.0 * np.sin(k[1:] * width / 2) / k[1:]
    k2 = k * k
    s1, s2 = np.sqrt(k2 + 1j), np.sqrt(k2 - 1j)
    # free edge: (s1^2 - nu k^2) A + (s2^2 - nu k^2) B = 0 and -s1 (s1^2 - (2 - nu) k^2) A - s2 (...) B = load
    m1, m2 = s1 * s1 - nu * k2, s2 * s2 - nu * k2
    v1, v2 = -s1 * (s1 * s1 - (2 - nu) * k2), -s2 * (s2 * s2 - (2 - nu) * k2)
    det = m1 * v2 - m2 * v1
    a, b = -m2 * load / det, m1 * load / det
    weight = np.full_like(k, k[1] - k[0]) / math.pi
    weight[[0, -1]] *= 0.5
    e1, e2 = np.exp(-np.outer(x, s1)), np.exp(-np.outer(x, s2))  # (x, k)
    cos, sin = np.cos(np.outer(k, y)) * weight[:, None], np.sin(np.outer(k, y)) * weight[:, None]

    def along_y(c1, c2, kernel):
        return np.real((e1 * (a * c1)) @ kernel + (e2 * (b * c2)) @ kernel)

    return {
        "w": along_y(1.0, 1.0, cos),
        "M_x": -along_y(m1, m2, cos),
        "M_y": -along_y(nu * s1 * s1 - k2, nu * s2 * s2 - k2, cos),
        "M_xy": along_y(-(1 - nu) * k * s1, -(1 - nu) * k * s2, sin),
    }


@dataclass(frozen=True)
class PlateEdgeLoad:
    """Loads [N] at which a floating sheet loaded along its edge reaches its flexural strength.

    first_crack_N: the total load P = q w at which the largest principal bending stress 6 |M|/h^2 reaches
    sigma_f anywhere, at (first_crack_x_m, first_crack_y_m) from the middle of the loaded edge, across
    first_crack_direction ("radial" when the principal direction is nearer the edge's, so the crack runs in
    from the edge; "circumferential" when it runs along the edge). circumferential_N: the load at which
    6 |M_x|/h^2 reaches sigma_f (a crack parallel to the edge, at circumferential_x_m from it), the failure
    the beam methods assume. characteristic_length_m: l.
    """

    first_crack_N: float
    first_crack_x_m: float
    first_crack_y_m: float
    first_crack_direction: str
    circumferential_N: float
    circumferential_x_m: float
    characteristic_length_m: float


def floating_plate_edge_load(*, width_m: float, thickness_m: float, flexural_strength_Pa: float,
                             youngs_modulus_Pa: float, poisson_ratio: float = 0.3,
                             water_density_kg_m3: float = 1025.0, gravity_m_s2: float = 9.81) -> PlateEdgeLoad:
    """Vertical edge load [N] over a width w [m] that breaks a floating elastic sheet (module docstring).

    The stresses are searched on a grid of 0 <= x <= 4 l and 0 <= y <= w/2 + 3 l (121 x 161 points, finer
    near the loaded edge), which resolves the largest moment to about 1 %.
    """
    w = require("width_m", width_m, 0, unit="m")
    h = require("thickness_m", thickness_m, 0, unit="m")
    sigma = require("flexural_strength_Pa", flexural_strength_Pa, 0, unit="Pa")
    E = require("youngs_modulus_Pa", youngs_modulus_Pa, 0, unit="Pa")
    nu = require("poisson_ratio", poisson_ratio, 0, 0.5, low_closed=True)
    rho_w = require("water_density_kg_m3", water_density_kg_m3, 0, unit="kg/m^3")
    g = require("gravity_m_s2", gravity_m_s2, 0, unit="m/s^2")
    l = characteristic_length(h, E, nu, rho_w, g)
    width = w / l
    x = 4.0 * np.linspace(0.0, 1.0, 121) ** 1.5
    y = np.unique(np.concatenate([np.linspace(0.0, width / 2, 81), width / 2 + 3.0 * np.linspace(0, 1, 81) ** 1.5]))
    f = edge_line_load_fields(width, nu, x, y)
    mx, my, mxy = f["M_x"], f["M_y"], f["M_xy"]
    mean, radius = (mx + my) / 2, np.hypot((mx - my) / 2, mxy)
    largest = np.maximum(np.abs(mean + radius), np.abs(mean - radius))
    i, j = np.unravel_index(np.argmax(largest), largest.shape)
    # the direction of the principal moment mean + radius to the x axis: tan(2 theta) = 2 M_xy/(M_x - M_y); the
    # other one is at theta + pi/2. A stress along x opens a crack parallel to the edge (circumferential), one
    # along y a crack into the sheet (radial).
    theta = 0.5 * math.atan2(2 * mxy[i, j], mx[i, j] - my[i, j])
    if abs(mean[i, j] - radius[i, j]) > abs(mean[i, j] + radius[i, j]):
        theta += math.pi / 2
    direction = "circumferential" if abs(math.cos(theta)) >= abs(math.sin(theta)) else "radial"
    ic = np.unravel_index(np.argmax(np.abs(mx)), mx.shape)
    capacity = sigma * h**2 / 6  # [N m/m]: the moment per unit width at which 6 M/h^2 = sigma_f
    return PlateEdgeLoad(
        first_crack_N=capacity / (largest[i, j] * l) * w,
        first_crack_x_m=float(x[i] * l), first_crack_y_m=float(y[j] * l), first_crack_direction=direction,
        circumferential_N=capacity / (abs(mx[ic]) * l) * w, circumferential_x_m=float(x[ic[0]] * l),
        characteristic_length_m=l)
