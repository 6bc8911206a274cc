"""Level-ice resistance of ships: Lindqvist (1989) and Riska et al. (1997).

Both are for a ship breaking level ice continuously (no ramming, no ridges, no snow cover) at a
constant speed, and give the mean ice resistance, the time average of the longitudinal ice force.
"""

from __future__ import annotations

import math

from .common import Estimate, outside, require

# Riska et al. (1997) constants: f in kN/m^3; g1 in kN s/m^2.5, g2 in kN s/m^3, g3 in kN s/m^3.5
RISKA_F = (0.23, 4.58, 1.47, 0.29)
RISKA_G = (18.9, 0.67, 1.55)


def lindqvist_resistance(*, length_m: float, beam_m: float, draught_m: float, stem_angle_deg: float,
                         entrance_angle_deg: float, thickness_m: float, speed_m_s: float,
                         flexural_strength_Pa: float, youngs_modulus_Pa: float, friction: float,
                         poisson_ratio: float = 0.3, ice_density_kg_m3: float = 900.0,
                         water_density_kg_m3: float = 1025.0, gravity_m_s2: float = 9.81) -> Estimate:
    """Level-ice resistance of a ship by Lindqvist (1989) [N].

    G. Lindqvist, "A straightforward method for calculation of ice resistance of ships", POAC'89,
    Luleå, pp. 722-735 (as reproduced by Hu & Zhou 2015, Int. J. Nav. Archit. Ocean Eng. 7:626).

    Symbols: L, B, T = length, beam, draught [m]; phi = stem angle to the waterline; alpha = waterline
    entrance (half) angle; psi = atan(tan phi / sin alpha), the angle of the hull normal at the stem to
    the vertical (the hull surface's slope to the horizontal; 90 deg for a vertical stem); h = ice
    thickness [m]; sigma_b = flexural (bending) strength [Pa]; E, nu = ice Young's modulus [Pa] and
    Poisson's ratio; mu = ice-hull friction; rho_w, rho_i [kg/m^3]; g [m/s^2];
    v = the ship's speed through the ice [m/s].

        R_c = 1/2 sigma_b h^2 (tan phi + mu cos phi / cos psi) / (1 - mu sin phi / cos psi)      crushing
        R_b = 27/64 sigma_b B h^1.5 / sqrt(E / (12 (1 - nu^2) g rho_w))
              (tan psi + mu cos phi / (sin alpha cos psi)) (1 + 1 / cos psi)                   bending
        R_s = (rho_w - rho_i) g h B [T (B + T)/(B + 2T) + mu (0.7 L - T / tan phi - B / (4 tan alpha)
              + T cos phi cos psi sqrt(1 / sin^2 phi + 1 / tan^2 alpha))]                       submersion
        R   = (R_c + R_b)(1 + 1.4 v / sqrt(g h)) + R_s (1 + 9.4 v / sqrt(g L))

    Validity: continuous icebreaking in level ice by a conventional bow (the speed factors were fitted
    to full-scale trials of Baltic ships), 0 < phi, alpha < 90 deg. The components returned are the
    values at v = 0; value_N is R at the given speed.
    """
    L = require("length_m", length_m, 0, unit="m")
    B = require("beam_m", beam_m, 0, unit="m")
    T = require("draught_m", draught_m, 0, unit="m")
    if stem_angle_deg >= 90:
        raise ValueError(f"stem_angle_deg = {stem_angle_deg:g}: the method is for bows raked to break the ice by "
                         "bending (stem_angle_deg < 90); a vertical stem crushes it")
    phi = math.radians(require("stem_angle_deg", stem_angle_deg, 0, 90, unit="deg"))
    alpha = math.radians(require("entrance_angle_deg", entrance_angle_deg, 0, 90, unit="deg"))
    h = require("thickness_m", thickness_m, 0, unit="m")
    v = require("speed_m_s", speed_m_s, 0, low_closed=True, unit="m/s")
    sigma = require("flexural_strength_Pa", flexural_strength_Pa, 0, unit="Pa")
    E = require("youngs_modulus_Pa", youngs_modulus_Pa, 0, unit="Pa")
    mu = require("friction", friction, 0, 2, low_closed=True, high_closed=True)
    nu = require("poisson_ratio", poisson_ratio, 0, 0.5, low_closed=True)
    rho_w = require("water_density_kg_m3", water_density_kg_m3, 0, unit="kg/m^3")
    rho_i = require("ice_density_kg_m3", ice_density_kg_m3, 0, rho_w, unit="kg/m^3")
    g = require("gravity_m_s2", gravity_m_s2, 0, unit="m/s^2")

    psi = math.atan(math.tan(phi) / math.sin(alpha))
    lift = 1 - mu * math.sin(phi) / math.cos(psi)
    if lift <= 0:
        raise ValueError(f"friction = {mu:g} is not allowed with stem_angle_deg = {stem_angle_deg:g} and "
                         f"entrance_angle_deg = {entrance_angle_deg:g}: the crushing term needs friction < "
                         f"cos(psi)/sin(phi) = {math.cos(psi) / math.sin(phi):.3g} (psi = atan(tan(phi)/sin(alpha))); "
                         "the method is for bows raked to break the ice by bending")
    crushing = 0.5 * sigma * h**2 * (math.tan(phi) + mu * math.cos(phi) / math.cos(psi)) / lift
    bending = (27 / 64 * sigma * B * h**1.5 / math.sqrt(E / (12 * (1 - nu**2) * g * rho_w))
               * (math.tan(psi) + mu * math.cos(phi) / (math.sin(alpha) * math.cos(psi))) * (1 + 1 / math.cos(psi)))
    bottom = (0.7 * L - T / math.tan(phi) - B / (4 * math.tan(alpha))
              + T * math.cos(phi) * math.cos(psi) * math.sqrt(1 / math.sin(phi)**2 + 1 / math.tan(alpha)**2))
    submersion = (rho_w - rho_i) * g * h * B * (T * (B + T) / (B + 2 * T) + mu * bottom)
    fn_h, fn_l = v / math.sqrt(g * h), v / math.sqrt(g * L)
    total = (crushing + bending) * (1 + 1.4 * fn_h) + submersion * (1 + 9.4 * fn_l)
    notes = [] if bottom > 0 else ["the submersion term's sliding length 0.7 L - ... is negative: the hull is "
                                   "too short or too blunt for Lindqvist's geometry"]
    return Estimate("Lindqvist (1989)", total,
                    {"crushing": crushing, "bending": bending, "submersion": submersion},
                    details={"psi [deg]": math.degrees(psi), "v/sqrt(g h) [-]": fn_h, "v/sqrt(g L) [-]": fn_l},
                    notes=notes)


def riska_resistance(*, length_m: float, beam_m: float, draught_m: float, bow_length_m: float,
                     parallel_length_m: float, stem_angle_deg: float, thickness_m: float,
                     speed_m_s: float) -> Estimate:
    """Level-ice resistance of a ship by Riska et al. (1997) [N].

    K. Riska, M. Wilhelmson, K. Englund, T. Leiviskä, "Performance of merchant vessels in ice in the
    Baltic", Helsinki University of Technology, Ship Laboratory, Report 52, 1997 (the formula behind
    the Finnish-Swedish ice class rules' power requirement).

    Symbols: L = length between perpendiculars, B = beam, T = draught, L_bow = length of the bow and
    L_par = length of the parallel middle body at the waterline [m]; H = level-ice thickness [m];
    phi1 = stem angle at the centreline [deg] (90 for a bulbous bow); v = speed [m/s].

        R_i = C1 + C2 v                                                                   [kN]
        C1  = f1 B L_par H / (2T/B + 1) + (1 + 0.021 phi1)(f2 B H^2 + f3 L_bow H^2 + f4 B L_bow H)
        C2  = (1 + 0.063 phi1)(g1 H^1.5 + g2 B H) + g3 (1 + 1.2 T/B)(B^2 / sqrt(L)) H
        f1..f4 = 0.23, 4.58, 1.47, 0.29 kN/m^3;  g1 = 18.9 kN s/m^2.5, g2 = 0.67 kN s/m^3,
        g3 = 1.55 kN s/m^3.5

    The ice strength does not appear: it is that of the Baltic ice in the data. Validity (the ranges of
    the Finnish-Swedish rules for the formula): L 65-250 m, B 11-40 m, T 4-15 m, L_bow/L 0.15-0.40,
    L_par/L 0.25-0.75, phi1 25-90 deg; outside them the estimate comes with a note. Components:
    "C1" = C1 and "C2 v" = C2 v, in N.
    """
    L = require("length_m", length_m, 0, unit="m")
    B = require("beam_m", beam_m, 0, unit="m")
    T = require("draught_m", draught_m, 0, unit="m")
    L_bow = require("bow_length_m", bow_length_m, 0, L, low_closed=True, high_closed=True, unit="m")
    L_par = require("parallel_length_m", parallel_length_m, 0, L - L_bow, low_closed=True, high_closed=True,
                    unit="m")
    phi1 = require("stem_angle_deg", stem_angle_deg, 0, 90, high_closed=True, unit="deg")
    H = require("thickness_m", thickness_m, 0, unit="m")
    v = require("speed_m_s", speed_m_s, 0, low_closed=True, unit="m/s")
    f1, f2, f3, f4 = RISKA_F
    g1, g2, g3 = RISKA_G
    c1 = f1 * B * L_par * H / (2 * T / B + 1) + (1 + 0.021 * phi1) * (f2 * B * H**2 + f3 * L_bow * H**2
                                                                       + f4 * B * L_bow * H)
    c2 = (1 + 0.063 * phi1) * (g1 * H**1.5 + g2 * B * H) + g3 * (1 + 1.2 * T / B) * (B**2 / math.sqrt(L)) * H
    rules = "range of the Finnish-Swedish ice class rules"
    notes = (outside("L", L, 65, 250, "m", rules) + outside("B", B, 11, 40, "m", rules)
             + outside("T", T, 4, 15, "m", rules) + outside("L_bow/L", L_bow / L, 0.15, 0.40, "", rules)
             + outside("L_par/L", L_par / L, 0.25, 0.75, "", rules) + outside("phi1", phi1, 25, 90, "deg", rules))
    return Estimate("Riska et al. (1997)", 1e3 * (c1 + c2 * v), {"C1": 1e3 * c1, "C2 v": 1e3 * c2 * v},
                    details={"C2 [N s/m]": 1e3 * c2}, notes=notes)
