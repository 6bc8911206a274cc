"""Level ice failing in bending against a sloping structure or a cone: Croasdale (ISO 19906), Ralston (1977) and
the elastic plate's bracket of the breaking load.

Angles: alpha = slope of the structure's face to the horizontal. mu = ice-structure friction. The
formulas are written for upward-breaking faces (the ice rides up). For a downward-breaking cone the
ride-down ice is held against the cone by its buoyancy, so pass the buoyancy density rho_w - rho_i as
ice_density_kg_m3 (it only enters the weight of the ride-up ice and rubble).
"""

from __future__ import annotations

import math

from scipy.special import ellipe, ellipk

from .common import Estimate, require
from .plates import characteristic_length, floating_plate_edge_load

#: Ralston's plastic-limit constant for the Tresca yield criterion [-]
RALSTON_Y = 2.711
#: a cone's breaking length in ice thicknesses (ISO 19906, as the IceFlex code takes its range) and the load period
#: T = K h / v (IEC 61400-3): field and model ranges (docs/formulas.md §3.4)
BREAKING_LENGTH_H = (3.0, 10.0)
PERIOD_K = (4.0, 7.0)


def cone_breaking_ranges(thickness_m: float, speed_m_s: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """The published ranges of a cone's breaking length, 3-10 h [m], and of its load period, K h / v with K = 4-7
    [s] (nan where the ice does not move), for ice h thick moving at v."""
    h = require("thickness_m", thickness_m, 0, unit="m")
    v = require("speed_m_s", speed_m_s, 0, low_closed=True, unit="m/s")
    period = tuple(k * h / v if v > 0 else math.nan for k in PERIOD_K)
    return (BREAKING_LENGTH_H[0] * h, BREAKING_LENGTH_H[1] * h), period


def _slope_and_friction(slope_deg: float, friction: float) -> tuple[float, float]:
    """(alpha [rad], mu) checked: 0 < alpha < 90 deg and mu < cot(alpha) so that the face can push the ice up."""
    alpha = math.radians(require("slope_deg", slope_deg, 0, 90, unit="deg"))
    mu = require("friction", friction, 0, 2, low_closed=True, high_closed=True)
    if mu * math.sin(alpha) >= math.cos(alpha):
        raise ValueError(f"friction = {mu:g} is not allowed with slope_deg = {slope_deg:g}: the face needs "
                         f"friction < 1/tan(slope) = {1 / math.tan(alpha):.3g}")
    return alpha, mu


def _xi(alpha: float, mu: float) -> float:
    """Horizontal over vertical load of a sloping face [-]: (sin alpha + mu cos alpha) / (cos alpha - mu sin alpha)."""
    return (math.sin(alpha) + mu * math.cos(alpha)) / (math.cos(alpha) - mu * math.sin(alpha))


def croasdale_load(*, diameter_m: float, slope_deg: float, thickness_m: float, flexural_strength_Pa: float,
                   youngs_modulus_Pa: float, friction: float, poisson_ratio: float = 0.3,
                   rubble_height_m: float = 0.0, rubble_angle_deg: float = 45.0,
                   rubble_friction_angle_deg: float | None = None, rubble_porosity: float = 0.3,
                   rubble_cohesion_Pa: float = 0.0, ice_ice_friction: float = 0.2,
                   ice_density_kg_m3: float = 900.0, water_density_kg_m3: float = 1025.0,
                   gravity_m_s2: float = 9.81) -> Estimate:
    """Level-ice load on a sloping structure or cone by Croasdale's 2-D method, ISO 19906:2010 A.8.2.4.4 [N].

    K. R. Croasdale, A. B. Cammaert, "An improved method for the calculation of ice loads on sloping
    structures in first-year ice", Hydrotechnical Construction 28(3), 1994; ISO 19906:2010 A.8.2.4.4.

    Symbols: D = waterline width (cone diameter) [m]; alpha = slope; h = ice thickness [m]; sigma_f =
    flexural strength [Pa]; E, nu = ice modulus [Pa], Poisson's ratio; mu = ice-structure and mu_i =
    ice-ice friction; h_r = rubble (and ride-up) height [m]; theta = rubble angle; phi = friction angle
    of the rubble; e = rubble porosity; c = rubble cohesion [Pa]; rho_i, rho_w [kg/m^3]; g [m/s^2].

        xi   = (sin alpha + mu cos alpha) / (cos alpha - mu sin alpha)
        L_c  = [E h^3 / (12 rho_w g (1 - nu^2))]^(1/4),      L' = D + pi^2 L_c / 4
        H_B  = 0.68 xi sigma_f (rho_w g h^5 / E)^(1/4) L'                                     breaking
        H_P  = D h_r^2 mu_i rho_i g (1 - e)(1 - tan theta/tan alpha)^2 / (2 tan theta)          pile-up
        H_R  = D P / (cos alpha - mu sin alpha)                                                ride-up
        P    = 1/2 mu_i (mu_i + mu) rho_i g (1 - e) h_r^2 sin alpha (cot theta - cot alpha)(1 - tan theta/tan alpha)
             + 1/2 (mu_i + mu) rho_i g (1 - e) h_r^2 cos alpha cot alpha (1 - tan theta/tan alpha)
             + h_r h rho_i g (sin alpha + mu cos alpha) / sin alpha
        H_L  = xi D h_r (1 - tan theta/tan alpha)
               [1/2 h_r rho_i g (1 - e)(cot theta - cot alpha + tan phi (1 - tan theta/tan alpha)) + c]  lifting
        H_T  = 1.5 D h^2 rho_i g cos alpha / (sin alpha - mu cos alpha)                   block rotation
        H    = (H_B + H_P + H_R + H_L + H_T) / (1 - H_B / (sigma_f L' h))

    Vertical load (derived here, not quoted from the standard): the ice touches the structure only on
    its sloping face, where the contact force is a normal pressure plus the friction mu times it,
    directed up the slope; so the resultant has V = H / xi.

    rubble_height_m = 0 leaves only breaking and block rotation. rubble_friction_angle_deg defaults to
    the rubble angle. Validity: first-year level ice failing in bending (no crushing: the formula
    refuses H_B >= sigma_f L' h), 0 <= theta < alpha, mu < cot alpha and mu < tan alpha (block rotation).
    Components: the five terms before the amplification 1 / (1 - H_B/(sigma_f L' h)).
    """
    D = require("diameter_m", diameter_m, 0, unit="m")
    alpha, mu = _slope_and_friction(slope_deg, friction)
    if mu * math.cos(alpha) >= math.sin(alpha):
        raise ValueError(f"friction = {mu:g} is not allowed with slope_deg = {slope_deg:g}: the block rotation "
                         f"term needs friction < tan(slope) = {math.tan(alpha):.3g}")
    h = require("thickness_m", thickness_m, 0, unit="m")
    sigma = require("flexural_strength_Pa", flexural_strength_Pa, 0, unit="Pa")
    E = require("youngs_modulus_Pa", youngs_modulus_Pa, 0, unit="Pa")
    nu = require("poisson_ratio", poisson_ratio, 0, 0.5, low_closed=True)
    h_r = require("rubble_height_m", rubble_height_m, 0, low_closed=True, unit="m")
    rho_w = require("water_density_kg_m3", water_density_kg_m3, 0, unit="kg/m^3")
    rho_i = require("ice_density_kg_m3", ice_density_kg_m3, 0, rho_w, unit="kg/m^3")
    g = require("gravity_m_s2", gravity_m_s2, 0, unit="m/s^2")

    xi = _xi(alpha, mu)
    L_c = characteristic_length(h, E, nu, rho_w, g)
    width = D + math.pi**2 * L_c / 4
    breaking = 0.68 * xi * sigma * (rho_w * g * h**5 / E) ** 0.25 * width
    rotation = 1.5 * D * h**2 * rho_i * g * math.cos(alpha) / (math.sin(alpha) - mu * math.cos(alpha))
    pile_up = ride_up = lifting = 0.0
    if h_r > 0:
        pile_up, ride_up, lifting = _croasdale_rubble(
            D, alpha, mu, h, h_r, rubble_angle_deg, rubble_friction_angle_deg, rubble_porosity, rubble_cohesion_Pa,
            ice_ice_friction, rho_i * g, xi)
    capacity = sigma * width * h
    if breaking >= capacity:
        raise ValueError(f"the breaking load {breaking / 1e3:.4g} kN reaches sigma_f L' h = {capacity / 1e3:.4g} kN: "
                         "the ice would not fail in bending (H_B / (sigma_f L' h) = 0.68 xi (rho_w g h / E)^(1/4) "
                         ">= 1); check youngs_modulus_Pa")
    amplification = 1 / (1 - breaking / capacity)
    total = (breaking + pile_up + ride_up + lifting + rotation) * amplification
    return Estimate("Croasdale (ISO 19906)", total,
                    {"breaking": breaking, "pile-up": pile_up, "ride-up": ride_up, "lifting": lifting,
                     "rotation": rotation},
                    vertical_N=total / xi,
                    details={"xi [-]": xi, "L_c [m]": L_c, "amplification [-]": amplification})


def elastic_plate_cone_load(*, diameter_m: float, slope_deg: float, thickness_m: float, flexural_strength_Pa: float,
                            youngs_modulus_Pa: float, friction: float, poisson_ratio: float = 0.3,
                            water_density_kg_m3: float = 1025.0, gravity_m_s2: float = 9.81) -> Estimate:
    """The breaking load of a cone D wide bracketed by the elastic floating plate under an edge line load [N].

    The cone's vertical load V is taken as a line load over D at the sheet's free edge (ilss.empirical.plates,
    after Kerr & Kwak 1993); the horizontal load is H = xi V with xi = (sin alpha + mu cos alpha)/(cos alpha -
    mu sin alpha), as in Croasdale's method. value_N = xi P_1, where P_1 is the load of the plate's first crack
    (radial, at the edge under the load, for D up to about 3 l): the load at which an elastic-brittle sheet
    starts to break. The component "crack along the edge" = xi P_c, where P_c is the load at which the moment
    across lines parallel to the edge reaches sigma_f h^2/6: what an intact plate would carry, and what the
    beam width D + pi^2 L_c/4 of Croasdale's breaking term reproduces (docs/formulas.md section 3.3).
    Breaking only: no ride-up, rubble or block rotation.
    """
    alpha, mu = _slope_and_friction(slope_deg, friction)
    plate = floating_plate_edge_load(width_m=diameter_m, thickness_m=thickness_m,
                                     flexural_strength_Pa=flexural_strength_Pa, youngs_modulus_Pa=youngs_modulus_Pa,
                                     poisson_ratio=poisson_ratio, water_density_kg_m3=water_density_kg_m3,
                                     gravity_m_s2=gravity_m_s2)
    xi = _xi(alpha, mu)
    return Estimate("Elastic plate, edge line load over D (Kerr & Kwak 1993)", xi * plate.first_crack_N,
                    {f"first crack ({plate.first_crack_direction})": xi * plate.first_crack_N,
                     "crack along the edge": xi * plate.circumferential_N},
                    vertical_N=plate.first_crack_N,
                    details={"xi [-]": xi, "l [m]": plate.characteristic_length_m,
                             "distance of the crack along the edge [m]": plate.circumferential_x_m})


def _croasdale_rubble(D, alpha, mu, h, h_r, rubble_angle_deg, rubble_friction_angle_deg, porosity, cohesion,
                      mu_i, weight, xi) -> tuple[float, float, float]:
    """Croasdale's (pile-up H_P, ride-up H_R, lifting H_L) for rubble height h_r > 0 [N]; weight = rho_i g."""
    theta = math.radians(require("rubble_angle_deg", rubble_angle_deg, 0, math.degrees(alpha), unit="deg"))
    phi = math.radians(require("rubble_friction_angle_deg", rubble_angle_deg if rubble_friction_angle_deg is None
                               else rubble_friction_angle_deg, 0, 90, unit="deg"))
    e = require("rubble_porosity", porosity, 0, 1, low_closed=True)
    c = require("rubble_cohesion_Pa", cohesion, 0, low_closed=True, unit="Pa")
    mu_i = require("ice_ice_friction", mu_i, 0, 2, low_closed=True, high_closed=True)
    ratio = 1 - math.tan(theta) / math.tan(alpha)
    cot_diff = 1 / math.tan(theta) - 1 / math.tan(alpha)
    solid = weight * (1 - e)
    pile_up = D * h_r**2 * mu_i * solid * ratio**2 / (2 * math.tan(theta))
    push = (0.5 * mu_i * (mu_i + mu) * solid * h_r**2 * math.sin(alpha) * cot_diff * ratio
            + 0.5 * (mu_i + mu) * solid * h_r**2 * math.cos(alpha) / math.tan(alpha) * ratio
            + h_r * h * weight * (math.sin(alpha) + mu * math.cos(alpha)) / math.sin(alpha))
    ride_up = D * push / (math.cos(alpha) - mu * math.sin(alpha))
    lifting = xi * D * h_r * ratio * (0.5 * h_r * solid * (cot_diff + math.tan(phi) * ratio) + c)
    return pile_up, ride_up, lifting


def ralston_load(*, diameter_m: float, slope_deg: float, thickness_m: float, flexural_strength_Pa: float,
                 friction: float, top_diameter_m: float = 0.0, ride_up_thickness_m: float | None = None,
                 ice_density_kg_m3: float = 900.0, water_density_kg_m3: float = 1025.0,
                 gravity_m_s2: float = 9.81) -> Estimate:
    """Level-ice load on a cone by Ralston's plastic-limit method (IEC 61400-3 form) [N].

    T. D. Ralston, "Ice force design considerations for conical offshore structures", POAC'77,
    St. John's, vol. 2, pp. 741-752; the closed form of IEC 61400-3:2009 Annex E.

    Symbols: D = waterline diameter, D_T = diameter at the top of the cone (where the ride-up stops)
    [m]; alpha = cone slope; h = ice thickness, h_R = ride-up thickness [m] (default h); sigma_f =
    flexural strength [Pa]; mu = ice-cone friction; rho_w (sheet foundation), rho_i (ride-up weight).

        Y   = 2.711 (Tresca),  G = rho_w g D^2 / (4 sigma_f h),  x = 1 + 1/sqrt(3 G + Y/2)
        g_r = (sin alpha + alpha / cos alpha) / (2 mu alpha cos alpha + (pi/2) sin^2 alpha)
        P   = (sigma_f h^2 / 3) [G (x - 1)(x + 2) + (1 + Y x ln x) / (x - 1)]
        H_B = P tan alpha / (1 - g_r mu)                                                      breaking
        W   = rho_i g h_R (D^2 - D_T^2) / (4 cos alpha)
        f   = mu K cos alpha + sin alpha
        H_R = W [tan alpha + mu (E - f g_r cos alpha)] / (1 - g_r mu)                         ride-up
        H   = H_B + H_R

    K, E = complete elliptic integrals of the first and second kind of modulus sin alpha.

    Vertical load (derived here; IEC/ISO give it through chart coefficients B1, B2): P is the vertical
    load that fails the sheet, so V_B = P = H_B (1 - g_r mu) / tan alpha; the ride-up ice covers the
    front half of the cone and, pushed horizontally by the sheet, rests its whole weight on it:
    V_R = (pi/2) W. V = V_B + V_R.

    Validity: level ice failing in bending around a cone; mu < cot alpha (refused otherwise), which
    keeps 1 - g_r mu > 0.
    """
    D = require("diameter_m", diameter_m, 0, unit="m")
    alpha, mu = _slope_and_friction(slope_deg, friction)
    h = require("thickness_m", thickness_m, 0, unit="m")
    sigma = require("flexural_strength_Pa", flexural_strength_Pa, 0, unit="Pa")
    D_T = require("top_diameter_m", top_diameter_m, 0, D, low_closed=True, unit="m")
    h_R = require("ride_up_thickness_m", h if ride_up_thickness_m is None else ride_up_thickness_m, 0,
                  low_closed=True, unit="m")
    rho_w = require("water_density_kg_m3", water_density_kg_m3, 0, unit="kg/m^3")
    rho_i = require("ice_density_kg_m3", ice_density_kg_m3, 0, rho_w, unit="kg/m^3")
    g = require("gravity_m_s2", gravity_m_s2, 0, unit="m/s^2")

    s, c = math.sin(alpha), math.cos(alpha)
    g_r = (s + alpha / c) / (2 * mu * alpha * c + 0.5 * math.pi * s**2)
    lever = 1 - g_r * mu  # > 0 whenever mu < cot(alpha) (checked above)
    G = rho_w * g * D**2 / (4 * sigma * h)
    x = 1 + 1 / math.sqrt(3 * G + RALSTON_Y / 2)
    P = sigma * h**2 / 3 * (G * (x - 1) * (x + 2) + (1 + RALSTON_Y * x * math.log(x)) / (x - 1))
    breaking = P * math.tan(alpha) / lever
    W = rho_i * g * h_R * (D**2 - D_T**2) / (4 * c)
    m = s**2  # scipy's elliptic integrals take the parameter m = k^2
    f = mu * ellipk(m) * c + s
    ride_up = W * (math.tan(alpha) + mu * (ellipe(m) - f * g_r * c)) / lever
    return Estimate("Ralston (1977)", breaking + ride_up, {"breaking": breaking, "ride-up": ride_up},
                    vertical_N=P + 0.5 * math.pi * W,
                    details={"g_r [-]": g_r, "G [-]": G, "x [-]": x})
