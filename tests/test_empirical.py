"""Design formulas (ilss.empirical): worked examples, trends, bad input, hull measurement, scenario glue, CLI, report.

Worked examples: "ref" = the worked examples of shared/reference/physics-formulas.md section 7 (computed
there independently of this code, quoted to 3-4 significant figures, hence rel = 0.5 %); "hand" = the
arithmetic in the comments, carried to 5-6 figures (rel = 1e-4).
"""

import math
import sys

import numpy as np
import pytest
import xarray as xr
from shared_cases import run_to_file
from test_loads import small_ship

from ilss.cli import EXIT_BAD_INPUT, main
from ilss.empirical import (
    afanasev_indentation,
    croasdale_load,
    elastic_plate_cone_load,
    fallback_window_notes,
    floating_plate_edge_load,
    hull_parameters,
    iso19906_crushing,
    korzhavin_load,
    lindqvist_resistance,
    ralston_load,
    report_estimates,
    riska_resistance,
    scenario_estimates,
)
from ilss.empirical.hull import half_width, hull_section
from ilss.hullforms import box, icebreaker_hull
from ilss.loads import ice_resistance
from ilss.mesh import write_ilss_hull
from ilss.scenario import builtin_scenario, parse_scenario, scenario_from_dict
from ilss.structures import build_bodies

REF = 5e-3
HAND = 1e-4

# the ship of physics-formulas 7.1/7.2: L = 147.2, B = 22.6, T = 9.0 m, phi = 25, alpha = 30 deg
SHIP = dict(length_m=147.2, beam_m=22.6, draught_m=9.0, stem_angle_deg=25.0, entrance_angle_deg=30.0)
ICE = dict(thickness_m=1.0, flexural_strength_Pa=0.5e6, youngs_modulus_Pa=2e9, poisson_ratio=0.3, friction=0.1,
           ice_density_kg_m3=900.0, water_density_kg_m3=1025.0, gravity_m_s2=9.81)


def lindqvist(**kw):
    return lindqvist_resistance(**{**SHIP, **ICE, "speed_m_s": 1.0, **kw})


# --- Lindqvist ------------------------------------------------------------------------------------------------
def test_lindqvist_worked_example():
    # tan(psi) = tan 25 / sin 30 = 0.466308 / 0.5 = 0.932615 -> psi = 43.0031 deg, cos psi = 0.731317
    # R_c = 0.5 * 0.5e6 * 1^2 * (0.466308 + 0.1 * 0.906308 / 0.731317) / (1 - 0.1 * 0.422618 / 0.731317)
    #     = 250000 * 0.590236 / 0.942211 = 156 609 N
    # sqrt(E / (12 (1 - 0.09) g rho_w)) = sqrt(2e9 / (12 * 0.91 * 9.81 * 1025)) = 134.961
    # R_b = 27/64 * 0.5e6 * 22.6 * 1 / 134.961 * (0.932615 + 0.1 * 0.906308 / (0.5 * 0.731317))
    #       * (1 + 1 / 0.731317) = 35 308.6 * 1.180472 * 2.367396 = 98 714.6 N
    # bottom = 0.7 * 147.2 - 9 / 0.466308 - 22.6 / (4 * 0.577350) + 9 * 0.906308 * 0.731317 * sqrt(1/0.422618^2 + 3)
    #        = 103.04 - 19.3006 - 9.7861 + 17.4922 = 91.4456 m
    # R_s = (1025 - 900) * 9.81 * 1 * 22.6 * (9 * 31.6 / 40.6 + 0.1 * 91.4456) = 27 713.25 * 16.14949 = 447 555 N
    # v = 1 m/s: R = (156 609 + 98 714.6) * (1 + 1.4/sqrt(9.81)) + 447 555 * (1 + 9.4/sqrt(9.81 * 147.2))
    #              = 255 323.8 * 1.446986 + 447 555 * 1.247366 = 927 714 N
    r = lindqvist()
    assert r.details["psi [deg]"] == pytest.approx(43.0031, rel=HAND)
    assert r.components["crushing"] == pytest.approx(156_609, rel=HAND)
    assert r.components["bending"] == pytest.approx(98_714.6, rel=HAND)
    assert r.components["submersion"] == pytest.approx(447_555, rel=HAND)
    assert r.value_N == pytest.approx(927_714, rel=HAND)
    assert r.vertical_N is None and not r.notes
    # ref: 157, 99, 448 kN and a total of 815, 928, 1153 kN at 0.5, 1, 2 m/s
    assert [r.components[k] / 1e3 for k in ("crushing", "bending", "submersion")] == pytest.approx([157, 99, 448],
                                                                                                 rel=REF)
    totals = [lindqvist(speed_m_s=v).value_N / 1e3 for v in (0.5, 1.0, 2.0)]
    assert totals == pytest.approx([815, 928, 1153], rel=REF)


def test_lindqvist_grows_with_thickness_speed_strength_and_friction():
    base = lindqvist().value_N
    assert lindqvist(thickness_m=0.5).value_N < base < lindqvist(thickness_m=1.5).value_N
    assert lindqvist(speed_m_s=0.0).value_N < base < lindqvist(speed_m_s=3.0).value_N
    assert base < lindqvist(flexural_strength_Pa=0.8e6).value_N
    assert base < lindqvist(friction=0.2).value_N
    # at v = 0 the total is the sum of the components
    r0 = lindqvist(speed_m_s=0.0)
    assert r0.value_N == pytest.approx(sum(r0.components.values()), rel=1e-12)


@pytest.mark.parametrize("key, value, text", [
    ("stem_angle_deg", 95.0, "stem_angle_deg < 90"),
    ("entrance_angle_deg", 0.0, "0 < entrance_angle_deg < 90"),
    ("thickness_m", 0.0, "0 < thickness_m"),
    ("speed_m_s", -1.0, "0 <= speed_m_s"),
    ("poisson_ratio", 0.5, "poisson_ratio < 0.5"),
    ("ice_density_kg_m3", 1100.0, "ice_density_kg_m3 < 1025"),
    ("length_m", float("nan"), "0 < length_m"),
    ("friction", 3.0, "friction <= 2"),
])
def test_lindqvist_refuses_bad_input(key, value, text):
    with pytest.raises(ValueError, match=key) as err:
        lindqvist(**{key: value})
    assert text in str(err.value)


def test_lindqvist_refuses_friction_that_locks_the_stem():
    # 1 - mu sin(phi)/cos(psi) <= 0: phi = 80, alpha = 30 -> psi = 84.96 deg, limit cos psi / sin phi = 0.0893
    with pytest.raises(ValueError, match="friction = 0.5 .* stem_angle_deg = 80 and entrance_angle_deg = 30"):
        lindqvist(stem_angle_deg=80.0, friction=0.5)
    with pytest.raises(ValueError, match="stem_angle_deg = 90: the method is for bows raked"):  # a barge's stem
        lindqvist(stem_angle_deg=90.0)


# --- Riska ------------------------------------------------------------------------------------------------------
def riska(**kw):
    args = dict(length_m=147.2, beam_m=22.6, draught_m=9.0, bow_length_m=40.0, parallel_length_m=60.0,
                stem_angle_deg=25.0, thickness_m=1.0, speed_m_s=1.0)
    return riska_resistance(**{**args, **kw})


def test_riska_worked_example():
    # C1 = 0.23 * 22.6 * 60 * 1 / (2 * 9 / 22.6 + 1) + (1 + 0.021 * 25)(4.58 * 22.6 + 1.47 * 40 + 0.29 * 22.6 * 40)
    #    = 311.88 / 1.796460 + 1.525 * (103.508 + 58.8 + 262.16) = 173.610 + 647.314 = 820.922 kN
    # C2 = (1 + 0.063 * 25)(18.9 + 0.67 * 22.6) + 1.55 (1 + 1.2 * 9 / 22.6)(22.6^2 / sqrt(147.2))
    #    = 2.575 * 34.042 + 1.55 * 1.477876 * 42.0981 = 87.6582 + 96.4346 = 184.093 kN s/m
    r = riska()
    assert r.components["C1"] == pytest.approx(820_922, rel=HAND)
    assert r.details["C2 [N s/m]"] == pytest.approx(184_093, rel=HAND)
    assert r.value_N == pytest.approx(820_922 + 184_093, rel=HAND)
    # ref: 913, 1005, 1189 kN at 0.5, 1, 2 m/s
    assert [riska(speed_m_s=v).value_N / 1e3 for v in (0.5, 1, 2)] == pytest.approx([913, 1005, 1189], rel=REF)
    assert not r.notes  # inside the rules' ranges (L_bow/L = 0.27, L_par/L = 0.41)


def test_riska_trends_and_validity_notes():
    assert riska(thickness_m=0.5).value_N < riska().value_N < riska(thickness_m=1.5).value_N
    assert riska(speed_m_s=0.5).value_N < riska().value_N
    assert riska(stem_angle_deg=25).value_N < riska(stem_angle_deg=90).value_N  # a bulbous bow breaks worse
    small = riska(length_m=20.0, beam_m=4.0, draught_m=1.5, bow_length_m=5.0, parallel_length_m=7.0)
    assert any(n.startswith("L = 20 m is outside 65-250 m") for n in small.notes)
    assert any(n.startswith("T = 1.5 m is outside 4-15 m") for n in small.notes)


def test_riska_refuses_bad_input():
    with pytest.raises(ValueError, match="parallel_length_m = 120.0 m .* parallel_length_m <= 107.2"):
        riska(parallel_length_m=120.0)
    with pytest.raises(ValueError, match="0 < stem_angle_deg <= 90"):
        riska(stem_angle_deg=100.0)
    with pytest.raises(ValueError, match="0 < beam_m"):
        riska(beam_m=-1.0)


# --- piles ------------------------------------------------------------------------------------------------------
def test_iso19906_worked_examples():
    # hand: D = 10, h = 1.0: n = -0.3, (h/1)^n = 1, (10/1)^-0.16 = 0.691831; p = 1.8 MPa * 0.691831 = 1.245296 MPa,
    # F = p h D = 12.45296 MN
    r = iso19906_crushing(diameter_m=10.0, thickness_m=1.0, reference_strength_Pa=1.8e6)
    assert r.details["p_G [Pa]"] == pytest.approx(1.245296e6, rel=HAND)
    assert r.value_N == pytest.approx(12.45296e6, rel=HAND)
    # ref table: (D, h) = (1, 0.3), (2, 0.5), (10, 1.0) -> 757, 1903, 12 453 kN at C_R = 1.8 MPa; 1177, 2960, 19 371
    # at 2.8 MPa
    for (D, h), low, high in (((1, 0.3), 757, 1177), ((2, 0.5), 1903, 2960), ((10, 1.0), 12_453, 19_371)):
        assert iso19906_crushing(diameter_m=D, thickness_m=h).value_N / 1e3 == pytest.approx(low, rel=REF)
        assert iso19906_crushing(diameter_m=D, thickness_m=h, reference_strength_Pa=2.8e6).value_N / 1e3 == \
            pytest.approx(high, rel=REF)


def test_iso19906_trends():
    load = [iso19906_crushing(diameter_m=2.0, thickness_m=h).value_N for h in (0.2, 0.5, 0.99, 1.0, 1.5)]
    assert np.all(np.diff(load) >= 0)
    assert load[3] == pytest.approx(load[2], rel=0.02)  # n is continuous at h = 1 m (-0.302 -> -0.3)
    p = [iso19906_crushing(diameter_m=D, thickness_m=0.5).details["p_G [Pa]"] for D in (1.0, 4.0, 16.0)]
    assert p[0] > p[1] > p[2]  # the size effect: wider structures see a lower mean pressure
    with pytest.raises(ValueError, match="0 < diameter_m"):
        iso19906_crushing(diameter_m=0.0, thickness_m=0.5)
    with pytest.raises(ValueError, match="0 < reference_strength_Pa"):
        iso19906_crushing(diameter_m=1.0, thickness_m=0.5, reference_strength_Pa=-1.0)


def test_korzhavin_worked_examples_and_input():
    # hand: 2.5 * 0.9 * 0.45 * 2.2e6 * 1 * 0.3 = 1.0125 * 660 000 = 668 250 N (ref: 668 kN); D = 2, h = 0.5:
    # 1.0125 * 2.2e6 * 1.0 = 2 227 500 N (ref: 2228 kN)
    assert korzhavin_load(diameter_m=1.0, thickness_m=0.3, compressive_strength_Pa=2.2e6).value_N == \
        pytest.approx(668_250, rel=HAND)
    assert korzhavin_load(diameter_m=2.0, thickness_m=0.5, compressive_strength_Pa=2.2e6).value_N / 1e3 == \
        pytest.approx(2228, rel=REF)
    # Afanas'ev: I = sqrt(1 + 5 * 0.3 / 1) = sqrt(2.5) = 1.581139
    i = afanasev_indentation(diameter_m=1.0, thickness_m=0.3)
    assert i == pytest.approx(1.581139, rel=HAND)
    assert korzhavin_load(diameter_m=1.0, thickness_m=0.3, compressive_strength_Pa=2.2e6, indentation=i).value_N == \
        pytest.approx(668_250 * i / 2.5, rel=HAND)
    # linear in sigma_c, h and D; a note outside 1 <= D/h <= 6
    assert korzhavin_load(diameter_m=1.0, thickness_m=0.3, compressive_strength_Pa=4.4e6).value_N == \
        pytest.approx(2 * 668_250, rel=HAND)
    assert korzhavin_load(diameter_m=10.0, thickness_m=0.3, compressive_strength_Pa=2e6).notes
    with pytest.raises(ValueError, match="shape_factor = 1.5 .* 0 < shape_factor <= 1"):
        korzhavin_load(diameter_m=1.0, thickness_m=0.3, compressive_strength_Pa=2e6, shape_factor=1.5)
    with pytest.raises(ValueError, match="0 < compressive_strength_Pa"):
        korzhavin_load(diameter_m=1.0, thickness_m=0.3, compressive_strength_Pa=0.0)


# --- cones ------------------------------------------------------------------------------------------------------
CONE_ICE = dict(flexural_strength_Pa=0.6e6, friction=0.1, water_density_kg_m3=1025.0, gravity_m_s2=9.81)


def croasdale(**kw):
    return croasdale_load(**{"diameter_m": 4.0, "slope_deg": 60.0, "thickness_m": 0.3, "youngs_modulus_Pa": 1e9,
                             "poisson_ratio": 0.3, **CONE_ICE, **kw})


def test_croasdale_breaking_term_worked_examples():
    # ref table (sigma_f = 0.6 MPa, E = 1 GPa, mu = 0.1): H_B = 156, 392, 264 kN; L_c = 3.96, 5.81, 5.81 m
    for (D, h, a), hb, lc in (((4, 0.3, 60), 156, 3.96), ((4, 0.5, 60), 392, 5.81), ((8, 0.5, 45), 264, 5.81)):
        r = croasdale(diameter_m=D, thickness_m=h, slope_deg=a)
        assert r.components["breaking"] / 1e3 == pytest.approx(hb, rel=REF)
        assert r.details["L_c [m]"] == pytest.approx(lc, rel=REF)
        assert r.components["ride-up"] == r.components["pile-up"] == r.components["lifting"] == 0.0


def test_croasdale_with_rubble_worked_example():
    # D = 4, h = 0.3, alpha = 60, sigma_f = 0.6 MPa, E = 1 GPa, nu = 0.3, mu = 0.1, mu_i = 0.2, h_r = 1.5,
    # theta = phi = 45, e = 0.3, c = 0, rho_i = 920, rho_w = 1025, g = 9.81
    # xi = (0.866025 + 0.05) / (0.5 - 0.0866025) = 2.215847
    # L_c = (1e9 * 0.027 / (12 * 1025 * 9.81 * 0.91))^0.25 = 3.959926,  L' = 4 + pi^2 * 3.959926 / 4 = 13.770726
    # H_B = 0.68 * 2.215847 * 0.6e6 * (1025 * 9.81 * 0.3^5 / 1e9)^0.25 * 13.770726
    #     = 904 065.6 * 0.0125026 * 13.770726 = 155 652.6 N
    # ratio = 1 - tan 45 / tan 60 = 0.422650, cot 45 - cot 60 = 0.422650, (1 - e) rho_i g = 6317.64
    # H_P = 4 * 2.25 * 0.2 * 6317.64 * 0.422650^2 / 2 = 1015.68 N
    # P = 0.5*0.2*0.3*6317.64*2.25*0.866025*0.42265*0.42265 + 0.5*0.3*6317.64*2.25*0.5*0.57735*0.42265
    #     + 1.5*0.3*9025.2*(0.866025 + 0.05)/0.866025 = 65.9706 + 260.1469 + 4295.822 = 4621.939 N/m
    # H_R = 4 * 4621.939 / 0.413397 = 44 721.5 N
    # H_L = 2.215847 * 4 * 1.5 * 0.42265 * (0.5 * 1.5 * 6317.64 * (0.42265 + 1 * 0.42265)) = 22 506.0 N
    # H_T = 1.5 * 4 * 0.09 * 9025.2 * 0.5 / (0.866025 - 0.05) = 2986.19 N
    # H = (155 652.6 + 1015.68 + 44 721.5 + 22 506.0 + 2986.19) / (1 - 155 652.6 / (0.6e6 * 13.770726 * 0.3))
    #   = 226 882.0 * 1.067003 = 242 083.7 N;  V = H / xi = 109 251 N
    r = croasdale(rubble_height_m=1.5, rubble_angle_deg=45.0, rubble_porosity=0.3, ice_ice_friction=0.2,
                  ice_density_kg_m3=920.0)
    expected = {"breaking": 155_652.6, "pile-up": 1015.68, "ride-up": 44_721.5, "lifting": 22_506.0,
                "rotation": 2986.19}
    for key, value in expected.items():
        assert r.components[key] == pytest.approx(value, rel=HAND), key
    assert r.details["xi [-]"] == pytest.approx(2.215847, rel=HAND)
    assert r.details["amplification [-]"] == pytest.approx(1.067003, rel=HAND)
    assert r.value_N == pytest.approx(242_083.7, rel=HAND)
    assert r.vertical_N == pytest.approx(109_251, rel=HAND)


def test_croasdale_trends():
    assert croasdale(thickness_m=0.2).value_N < croasdale().value_N < croasdale(thickness_m=0.5).value_N
    assert croasdale(slope_deg=45).value_N < croasdale().value_N < croasdale(slope_deg=70).value_N
    assert croasdale().value_N < croasdale(rubble_height_m=1.0).value_N < croasdale(rubble_height_m=2.0).value_N
    assert croasdale().value_N < croasdale(friction=0.3).value_N
    assert croasdale(diameter_m=4).value_N < croasdale(diameter_m=8).value_N


def test_croasdale_refuses_bad_input():
    with pytest.raises(ValueError, match="rubble_angle_deg = 70.0 deg .* rubble_angle_deg < 60"):
        croasdale(rubble_height_m=1.0, rubble_angle_deg=70.0)
    with pytest.raises(ValueError, match="friction = 0.8 .* friction < 1/tan\\(slope\\) = 0.577"):
        croasdale(friction=0.8)
    with pytest.raises(ValueError, match="friction < tan\\(slope\\) = 0.268"):
        croasdale(slope_deg=15.0, friction=0.3)
    with pytest.raises(ValueError, match="0 <= rubble_porosity < 1"):
        croasdale(rubble_height_m=1.0, rubble_porosity=1.0)
    with pytest.raises(ValueError, match="0 < slope_deg < 90"):
        croasdale(slope_deg=90.0)
    with pytest.raises(ValueError, match="would not fail in bending"):
        croasdale(youngs_modulus_Pa=1e4)  # 0.68 * 2.2158 * (1025 * 9.81 * 0.3 / 1e4)^0.25 = 1.117


def ralston(**kw):
    return ralston_load(**{"diameter_m": 4.0, "slope_deg": 60.0, "thickness_m": 0.3, "ride_up_thickness_m": 0.0,
                           **CONE_ICE, **kw})


def test_ralston_breaking_worked_examples():
    # hand, D = 4, h = 0.3, alpha = 60: G = 1025 * 9.81 * 16 / (4 * 0.6e6 * 0.3) = 0.22345,
    # x = 1 + 1 / sqrt(3 * 0.22345 + 1.3555) = 1.702581
    # g_r = (0.866025 + 1.047198 / 0.5) / (2 * 0.1 * 1.047198 * 0.5 + pi/2 * 0.75) = 2.960421 / 1.282817 = 2.307750
    # P = 0.6e6 * 0.09 / 3 * (0.22345 * 0.702581 * 3.702581 + (1 + 2.711 * 1.702581 * ln 1.702581) / 0.702581)
    #   = 18 000 * (0.581275 + 4.919321) = 99 010.7 N
    # H_B = 99 010.7 * 1.732051 / (1 - 0.230775) = 222 940.8 N
    r = ralston()
    assert r.details["g_r [-]"] == pytest.approx(2.307750, rel=HAND)
    assert r.details["x [-]"] == pytest.approx(1.702581, rel=HAND)
    assert r.components["breaking"] == pytest.approx(222_940.8, rel=HAND)
    assert r.vertical_N == pytest.approx(99_010.7, rel=HAND)  # no ride-up: V = P
    # ref: H_B = 223, 591, 390 kN for (D, h, alpha) = (4, 0.3, 60), (4, 0.5, 60), (8, 0.5, 45)
    for (D, h, a), hb in (((4, 0.3, 60), 223), ((4, 0.5, 60), 591), ((8, 0.5, 45), 390)):
        assert ralston(diameter_m=D, thickness_m=h, slope_deg=a).components["breaking"] / 1e3 == \
            pytest.approx(hb, rel=REF)


def test_ralston_ride_up_worked_example():
    # D = 4, D_T = 2, h_R = 0.3, rho_i = 900, alpha = 60, mu = 0.1; K, E of modulus sin 60 (m = 0.75):
    # K = 2.156516, E = 1.211056 (Abramowitz & Stegun table 17.1)
    # W = 900 * 9.81 * 0.3 * (16 - 4) / (4 * 0.5) = 15 892.2 N
    # f = 0.1 * 2.156516 * 0.5 + 0.866025 = 0.973851
    # H_R = 15 892.2 * (1.732051 + 0.1 * (1.211056 - 0.973851 * 2.307750 * 0.5)) / 0.769225
    #     = 15 892.2 * 1.740786 / 0.769225 = 35 964.7 N
    # V = P + pi/2 W = 99 010.7 + 24 963.4 = 123 974 N
    r = ralston(top_diameter_m=2.0, ride_up_thickness_m=0.3, ice_density_kg_m3=900.0)
    assert r.components["ride-up"] == pytest.approx(35_964.7, rel=HAND)
    assert r.value_N == pytest.approx(222_940.8 + 35_964.7, rel=HAND)
    assert r.vertical_N == pytest.approx(123_974, rel=HAND)


def test_ralston_trends_and_bad_input():
    assert ralston(thickness_m=0.2).value_N < ralston().value_N < ralston(thickness_m=0.5).value_N
    assert ralston(slope_deg=45).value_N < ralston().value_N < ralston(slope_deg=70).value_N
    assert ralston().value_N < ralston(ride_up_thickness_m=0.3).value_N  # ride-up adds (top diameter 0)
    assert ralston().value_N < ralston(flexural_strength_Pa=0.9e6).value_N
    with pytest.raises(ValueError, match="top_diameter_m = 5.0 m .* 0 <= top_diameter_m < 4"):
        ralston(top_diameter_m=5.0)
    with pytest.raises(ValueError, match="friction = 0.7 .* friction < 1/tan\\(slope\\) = 0.577"):
        ralston(friction=0.7)
    with pytest.raises(ValueError, match="0 < flexural_strength_Pa"):
        ralston(flexural_strength_Pa=-1.0)


def test_elastic_plate_bracket_of_a_cone_is_xi_times_the_plates_loads():
    kw = dict(thickness_m=0.3, flexural_strength_Pa=0.5e6, youngs_modulus_Pa=5e8, poisson_ratio=0.3)
    cone = dict(kw, diameter_m=4.0, slope_deg=60.0)
    r = elastic_plate_cone_load(**cone, friction=0.1)
    plate = floating_plate_edge_load(**kw, width_m=4.0)
    xi = 2.21585  # hand: (sin 60 + 0.1 cos 60) / (cos 60 - 0.1 sin 60) = 0.916025 / 0.413397
    assert r.details["xi [-]"] == pytest.approx(xi, rel=HAND)
    assert r.value_N == pytest.approx(r.details["xi [-]"] * plate.first_crack_N, rel=1e-12)
    assert r.vertical_N == pytest.approx(plate.first_crack_N, rel=1e-12)
    assert r.components["first crack (radial)"] == r.value_N
    assert r.components["crack along the edge"] == pytest.approx(r.details["xi [-]"] * plate.circumferential_N,
                                                                 rel=1e-12)
    # Croasdale's beam width D + pi^2 L_c/4 reproduces the crack along the edge (docs/formulas.md 3.3: 0.97)
    hb = croasdale_load(**cone, friction=0.1).components["breaking"]
    assert hb / r.components["crack along the edge"] == pytest.approx(0.97, abs=0.01)
    assert r.value_N / hb == pytest.approx(0.41, abs=0.01)
    with pytest.raises(ValueError, match="friction = 0.7 .* friction < 1/tan\\(slope\\) = 0.577"):
        elastic_plate_cone_load(**cone, friction=0.7)


# --- hull measurement -------------------------------------------------------------------------------------------
def test_hull_parameters_of_the_generated_icebreaker():
    # defaults: L = 167, B = 22.6, T = 9, depth 13.5 (F = 4.5), phi = 25, alpha = 30, flare = 25
    # L_wl = 167 - 4.5 / tan 25 = 167 - 9.6503 = 157.3497; L_b = max(L_wl/3, 1.5 * 11.3 / tan 30) = 52.4499 m,
    # k = tan 30 * 52.4499 / 11.3 = 2.679874. The waterline y = 11.3 (1 - (1 - s/L_b)^k) reaches 0.995 * B/2 at
    # s = L_b (1 - 0.005^(1/k)) = 52.4499 * (1 - 0.138470) = 45.187 m = L_bow.
    # Stern: y = 11.3 (1 - 0.4 v^2) >= 0.995 * 11.3 for v <= sqrt(0.0125) = 0.111803, v = (x_ss - x)/L_s, L_s = 39.3374
    # (x_ss = -39.3374): the full breadth spans x = -39.3374 - 4.3981 = -43.7355 to 78.6748 - 45.187 = 33.4878,
    # L_par = 77.223 m
    hull = icebreaker_hull()
    for heading in (0.0, 37.0):
        p = hull_parameters(hull.transformed(heading_deg=heading, translation=(5.0, -3.0, 0.0)), heading)
        assert p.length_m == pytest.approx(157.3497, rel=HAND)
        assert p.beam_m == pytest.approx(22.6, rel=HAND)
        assert p.draught_m == pytest.approx(9.0, rel=HAND)
        assert p.stem_angle_deg == pytest.approx(25.0, abs=0.01)
        assert p.entrance_angle_deg == pytest.approx(30.0, abs=1.0)  # chord over 0.05 B: slightly finer
        assert p.flare_deg == pytest.approx(25.0, abs=1.0)
        assert p.bow_length_m == pytest.approx(45.187, rel=0.02)
        assert p.parallel_length_m == pytest.approx(77.223, rel=0.02)
    p = hull_parameters(icebreaker_hull(stem_angle_deg=40.0, entrance_angle_deg=20.0, flare_deg=10.0))
    assert (p.stem_angle_deg, p.entrance_angle_deg, p.flare_deg) == pytest.approx((40.0, 20.0, 10.0), abs=1.0)


def test_waterline_half_breadth_of_the_generated_icebreaker():
    # the bow's waterline (comment above): y = 11.3 (1 - (1 - s/L_b)^k), L_b = 52.4499 m, k = 2.679874, s behind
    # the FP at x = 78.6748; s = 5, 10, 30 m: 2.6607, 4.8896, 10.1373 m; none ahead of the stem
    hull = icebreaker_hull()
    waterline = hull_section(hull.vertices, hull.triangles, 0.0)
    assert np.nanmax(waterline[:, :, 0]) == pytest.approx(78.6748, abs=1e-3)
    b = half_width(waterline, 78.6748 - np.array([-1.0, 5.0, 10.0, 30.0]))
    assert b == pytest.approx([0.0, 2.6607, 4.8896, 10.1373], rel=2e-3)  # chords of a 1.1 m mesh


def test_hull_parameters_of_a_box_and_of_a_mesh_off_the_waterline():
    p = hull_parameters(box((-10.0, -2.0, -1.5), (10.0, 2.0, 1.0)))
    assert (p.length_m, p.beam_m, p.draught_m) == pytest.approx((20.0, 4.0, 1.5))
    assert p.stem_angle_deg == pytest.approx(90.0)  # a vertical stem
    assert p.entrance_angle_deg == pytest.approx(math.degrees(math.atan(1 / 0.05 / 2)))  # blunt: atan(0.5B/0.05B)
    assert p.bow_length_m == pytest.approx(0.0, abs=0.02) and p.parallel_length_m == pytest.approx(20.0, rel=1e-3)
    with pytest.raises(ValueError, match="does not cross the waterline"):
        hull_parameters(box((-10.0, -2.0, 1.0), (10.0, 2.0, 3.0)))


def test_a_barge_with_a_wedge_bow_has_its_bow_and_parallel_body_within_its_length():
    """A barge 50 m at full breadth (12 m) ahead of its transom, then a wedge bow 10 m long: L_bow = 10 m (2 %),
    L_par = 50 m (2 %), and L_bow + L_par <= L, so Riska's formula takes them (it refused 3 cm too much)."""
    import trimesh

    corners = [(x, y, z) for x in (0.0, 50.0) for y in (-6.0, 6.0) for z in (-4.0, 2.0)]
    corners += [(60.0, 0.0, -4.0), (60.0, 0.0, 2.0)]
    hull = trimesh.convex.convex_hull(np.array(corners))
    from ilss.mesh import TriMesh
    p = hull_parameters(TriMesh(np.asarray(hull.vertices), np.asarray(hull.faces), "barge"))
    assert p.bow_length_m == pytest.approx(10.0, rel=0.02) and p.parallel_length_m == pytest.approx(50.0, rel=0.02)
    assert p.bow_length_m + p.parallel_length_m <= p.length_m
    riska(length_m=p.length_m, beam_m=p.beam_m, draught_m=p.draught_m, bow_length_m=p.bow_length_m,
          parallel_length_m=p.parallel_length_m)


def test_a_blunt_raked_bow_has_the_flare_of_its_vertical_sides():
    """A barge with vertical sides, 6 m wide, its bottom at -1.5 m from x = -10 to 7 m and its deck at 1 m to x = 11 m:
    a raked stem with L_bow = 0, whose mid-bow lies on the stem. Waterline 19.4 m (stem at 7 + 4 * 1.5/2.5 = 9.4 m),
    phi = atan(2.5/4) = 32.005 deg; the sides are vertical: flare 0 (it was 84.3 deg, measured on the stem).
    A box's vertical stem and a short wedge bow (0.4 m long, 1 m wide at the stem) give 0 too."""
    import trimesh

    from ilss.mesh import TriMesh

    def hull(corners):
        h = trimesh.convex.convex_hull(np.array(corners, float))
        return TriMesh(np.asarray(h.vertices), np.asarray(h.faces), "barge")

    raked = [(x, y, z) for y in (-3.0, 3.0) for x, z in ((-10.0, -1.5), (7.0, -1.5), (-10.0, 1.0), (11.0, 1.0))]
    p = hull_parameters(hull(raked))
    assert (p.length_m, p.beam_m, p.draught_m) == pytest.approx((19.4, 6.0, 1.5), rel=1e-9)
    assert p.stem_angle_deg == pytest.approx(math.degrees(math.atan(2.5 / 4.0)), abs=1e-6)
    assert p.bow_length_m == pytest.approx(0.0, abs=0.02)
    assert p.flare_deg == pytest.approx(0.0, abs=1e-6)
    turned = hull(raked).transformed(heading_deg=120.0, translation=(3.0, 2.0, 0.0))
    assert hull_parameters(turned, 120.0).flare_deg == pytest.approx(0.0, abs=1e-6)
    assert hull_parameters(box((-10.0, -2.0, -1.5), (10.0, 2.0, 1.0))).flare_deg == pytest.approx(0.0, abs=1e-6)
    wedge = [(x, y, z) for z in (-1.5, 1.0) for x, y in ((-10.0, -2.0), (-10.0, 2.0), (9.6, -2.0), (9.6, 2.0),
                                                          (10.0, -0.5), (10.0, 0.5))]
    p = hull_parameters(hull(wedge))
    assert p.bow_length_m == pytest.approx(0.4, abs=0.02) and p.flare_deg == pytest.approx(0.0, abs=1e-6)


# --- scenario glue ----------------------------------------------------------------------------------------------
def _scenario(structures, **ice):
    data = small_ship()
    data["structures"] = structures
    data["ice"].update(ice)
    return scenario_from_dict(data)


def _by_method(s):
    return {e.method: e for e in s.estimates}


@pytest.mark.filterwarnings("ignore::ilss.structures.MotionWarning")  # astern at 2 m/s: out of the domain, rightly
def test_ship_estimates_take_the_scenario_inputs():
    sc = _scenario([{"name": "ship", "shape": {"kind": "icebreaker", "length_m": 20.0, "beam_m": 4.0,
                                               "draught_m": 1.5, "depth_m": 3.0},
                     "motion": {"kind": "constant", "speed_m_s": -2.0}, "friction": 0.15}],
                   material={"flexural_strength_Pa": 0.6e6, "youngs_modulus_Pa": 2e9, "poisson_ratio": 0.33})
    [s] = scenario_estimates(sc, [b.placed() for b in build_bodies(sc)])
    est = _by_method(s)
    hull = hull_parameters(build_bodies(sc)[0].placed())
    assert 0.8 * 20.0 < hull.length_m < 19.0  # L: the waterline's length, short of the overall 20 m (stem and stern)
    expected = lindqvist_resistance(length_m=hull.length_m, beam_m=4.0, draught_m=1.5, stem_angle_deg=25.0,
                                    entrance_angle_deg=30.0, thickness_m=0.3, speed_m_s=2.0,
                                    flexural_strength_Pa=0.6e6, youngs_modulus_Pa=2e9, poisson_ratio=0.33,
                                    friction=0.15, ice_density_kg_m3=920.0, water_density_kg_m3=1025.0)
    assert est["Lindqvist (1989)"].value_N == pytest.approx(expected.value_N, rel=1e-12)
    riska_expected = riska_resistance(length_m=hull.length_m, beam_m=4.0, draught_m=1.5, bow_length_m=hull.bow_length_m,
                                      parallel_length_m=hull.parallel_length_m, stem_angle_deg=25.0,
                                      thickness_m=0.3, speed_m_s=2.0)
    assert est["Riska et al. (1997)"].value_N == pytest.approx(riska_expected.value_N, rel=1e-12)
    assert s.inputs["v"] == "2 m/s" and s.inputs["mu"] == "0.15" and s.inputs["E"] == "2 GPa"
    assert "mesh check" in s.inputs and not s.failed


def test_a_ship_meets_the_ice_at_its_speed_through_it():
    """Lindqvist's and Riska's v is the ship's speed relative to the ice along its heading: 2 m/s against ice
    drifting at 1 m/s towards it is 3 m/s, across the heading it is 2 m/s; a speed table gives its mean over the
    steady window (0 -> 2 m/s over 10 s, then 2 m/s: 2 m/s in a window from 22.5 s; 1.5 m/s over 0-20 s)."""
    ship = {"name": "ship", "shape": {"kind": "icebreaker", "length_m": 20.0, "beam_m": 4.0, "draught_m": 1.5,
                                      "depth_m": 3.0}}

    def v(motion, drift=(0.0, 0.0, 0.0), steady=None, duration=14.0):
        sc = _scenario([{**ship, "motion": motion}], drift_m_s=list(drift))
        sc.time.duration_s, sc.loads.steady_start_s = duration, steady
        return float(scenario_estimates(sc, [None])[0].inputs["v"].split()[0])

    assert v({"kind": "constant", "speed_m_s": 2.0}, drift=(-1.0, 0.0, 0.0)) == 3.0
    assert v({"kind": "constant", "speed_m_s": 2.0}, drift=(0.0, 0.7, 0.0)) == 2.0
    table = {"kind": "series", "times_s": [0.0, 10.0], "speeds_m_s": [0.0, 2.0]}
    assert v(table, steady=22.5, duration=32.5) == 2.0
    assert v(table, duration=20.0) == 1.5


def test_file_hull_is_measured_on_its_mesh(tmp_path):
    write_ilss_hull(icebreaker_hull(length_m=20.0, beam_m=4.0, draught_m=1.5, depth_m=3.0), tmp_path / "hull.txt")
    sc = _scenario([{"name": "ship", "shape": {"kind": "file", "path": "hull.txt"},
                     "motion": {"kind": "constant", "speed_m_s": 1.0}}])
    [s] = scenario_estimates(sc, [b.placed() for b in build_bodies(sc, tmp_path)])
    # L_wl = 20 - 1.5 / tan 25 = 16.7832 m, B = 4, T = 1.5, phi = 25
    assert s.inputs["L, B, T"] == "16.78, 4, 1.5 m"
    direct = lindqvist_resistance(length_m=16.7832, beam_m=4.0, draught_m=1.5, stem_angle_deg=25.0,
                                  entrance_angle_deg=30.0, thickness_m=0.3, speed_m_s=1.0,
                                  flexural_strength_Pa=0.5e6, youngs_modulus_Pa=1e8, friction=0.1,
                                  ice_density_kg_m3=920.0)
    assert _by_method(s)["Lindqvist (1989)"].value_N == pytest.approx(direct.value_N, rel=0.02)


def test_fixed_structures_use_the_ice_speed_and_their_shapes():
    sc = _scenario([
        {"name": "pile", "shape": {"kind": "pile", "diameter_m": 1.0}, "position_m": [30.0, 0.0, 0.0]},
        {"name": "jacket", "shape": {"kind": "multi_leg", "diameter_m": 1.0,
                                     "leg_positions_m": [[0.0, 0.0], [4.0, 0.0], [8.0, 0.0]]},
         "position_m": [40.0, 0.0, 0.0]},
        {"name": "up", "shape": {"kind": "cone", "waterline_diameter_m": 4.0, "slope_deg": 60.0,
                                 "cone_height_m": 2.0}, "position_m": [25.0, 4.0, 0.0]},
        {"name": "down", "shape": {"kind": "cone", "waterline_diameter_m": 4.0, "slope_deg": 60.0,
                                   "cone_height_m": 2.0, "upward": False}, "position_m": [25.0, -4.0, 0.0]},
        {"name": "plate", "shape": {"kind": "plate"}, "position_m": [50.0, 0.0, 0.0]}],
        drift_m_s=[0.3, 0.4, 0.0], material={"youngs_modulus_Pa": 2e9})
    pile, jacket, up, down, plate = scenario_estimates(sc, [None] * 5)
    assert pile.inputs["v"] == "0.5 m/s"  # |(0.3, 0.4)|
    # the ice's speed is its drift, not drift + current (the cone of the built-in 'level': both 0.5 m/s along x);
    # ice at rest is carried by the current
    assert scenario_estimates(builtin_scenario("level"), [None])[0].inputs["v"] == "0.5 m/s"
    data = small_ship()
    data["structures"] = [{"name": "pile", "shape": {"kind": "pile", "diameter_m": 1.0}}]
    data["ice"]["drift_m_s"], data["water"] = [0.0, 0.0, 0.0], {"current_m_s": [0.0, -0.7, 0.0]}
    assert scenario_estimates(scenario_from_dict(data), [None])[0].inputs["v"] == "0.7 m/s"
    iso = iso19906_crushing(diameter_m=1.0, thickness_m=0.3, reference_strength_Pa=1.8e6).value_N
    assert _by_method(pile)["ISO 19906 crushing"].value_N == pytest.approx(iso, rel=1e-12)
    assert _by_method(pile)["Korzhavin (1962)"].value_N == pytest.approx(
        korzhavin_load(diameter_m=1.0, thickness_m=0.3, compressive_strength_Pa=2e6).value_N, rel=1e-12)
    legs = _by_method(jacket)["ISO 19906 crushing, 3 legs"]
    assert legs.value_N == pytest.approx(3 * iso, rel=1e-12) and legs.components["per leg"] == pytest.approx(iso)
    # the cone rides up to the end of its conical part: h_r = 1 m, D_T = 4 - 2 / tan 60 = 2.8453 m
    kw = dict(diameter_m=4.0, slope_deg=60.0, thickness_m=0.3, flexural_strength_Pa=0.5e6, friction=0.1,
              top_diameter_m=4 - 2 / math.tan(math.radians(60.0)))
    assert _by_method(up)["Ralston (1977)"].value_N == pytest.approx(
        ralston_load(**kw, ice_density_kg_m3=920.0).value_N, rel=1e-12)
    assert _by_method(down)["Ralston (1977)"].value_N == pytest.approx(
        ralston_load(**kw, ice_density_kg_m3=1025.0 - 920.0).value_N, rel=1e-12)  # held down by its buoyancy
    assert _by_method(up)["Croasdale (ISO 19906)"].value_N == pytest.approx(croasdale_load(
        diameter_m=4.0, slope_deg=60.0, thickness_m=0.3, flexural_strength_Pa=0.5e6, youngs_modulus_Pa=2e9,
        friction=0.1, rubble_height_m=1.0, rubble_angle_deg=45.0, ice_ice_friction=0.2,
        ice_density_kg_m3=920.0).value_N, rel=1e-12)
    assert _by_method(down)["Elastic plate, edge line load over D (Kerr & Kwak 1993)"].value_N == pytest.approx(
        elastic_plate_cone_load(diameter_m=4.0, slope_deg=60.0, thickness_m=0.3, flexural_strength_Pa=0.5e6,
                                youngs_modulus_Pa=2e9, friction=0.1).value_N, rel=1e-12)
    assert not plate.estimates and "no design formula" in plate.note


def test_cone_formulas_take_the_cone_at_its_placed_water_line():
    """A 6 m, 45 deg cone 3 m high placed 1 m lower (position_m[2] = -1): the water line meets it at z = 1 m on the
    cone, where D = 6 - 2 * 1 / tan 45 = 4 m (the placed mesh's section at z = 0 spans 4 m); the ice rides up to its
    top, h_r = 1.5 - 1 = 0.5 m, D_T = 6 - 3 / tan 45 = 3 m. A downward-breaking one 0.5 m higher: z = -0.5 m on it,
    D = 6 - 2 * 0.5 = 5 m, ridden down to its bottom h_r = 1.5 - 0.5 = 1 m, D_T = 3 m."""
    cone = {"kind": "cone", "waterline_diameter_m": 6.0, "slope_deg": 45.0, "cone_height_m": 3.0}
    sc = _scenario([{"name": "up", "shape": cone, "position_m": [25.0, 4.0, -1.0]},
                    {"name": "down", "shape": {**cone, "upward": False}, "position_m": [25.0, -4.0, 0.5]}],
                   drift_m_s=[0.3, 0.0, 0.0], material={"youngs_modulus_Pa": 2e9})
    bodies = build_bodies(sc)
    for body, diameter in zip(bodies, (4.0, 5.0)):
        section = hull_section(body.placed().vertices, body.placed().triangles, 0.0)
        assert np.ptp(section[:, :, 0]) == pytest.approx(diameter, rel=1e-9)
    up, down = scenario_estimates(sc, [None, None])
    for s, D, h_r, weight in ((up, 4.0, 0.5, 920.0), (down, 5.0, 1.0, 1025.0 - 920.0)):
        assert s.inputs["D, D_T"] == f"{D:g}, 3 m" and s.inputs["h_r"] == f"{h_r:g} m"
        kw = dict(diameter_m=D, slope_deg=45.0, thickness_m=0.3, flexural_strength_Pa=0.5e6, friction=0.1)
        assert _by_method(s)["Ralston (1977)"].value_N == pytest.approx(
            ralston_load(**kw, top_diameter_m=3.0, ice_density_kg_m3=weight).value_N, rel=1e-12)
        assert _by_method(s)["Croasdale (ISO 19906)"].value_N == pytest.approx(croasdale_load(
            **kw, youngs_modulus_Pa=2e9, rubble_height_m=h_r, rubble_angle_deg=40.0, ice_ice_friction=0.2,
            ice_density_kg_m3=weight).value_N, rel=1e-12)
        assert _by_method(s)["Elastic plate, edge line load over D (Kerr & Kwak 1993)"].value_N == pytest.approx(
            elastic_plate_cone_load(**kw, youngs_modulus_Pa=2e9).value_N, rel=1e-12)
    assert up.inputs["water line"] == ("at z = 1 m on the cone (position_m[2] = -1 m), not its design waterline: "
                                       "D there, not waterline_diameter_m = 6 m")
    assert "water line" not in scenario_estimates(_scenario([{"name": "c", "shape": cone}]), [None])[0].inputs


def test_a_water_line_that_misses_the_cone_face_or_the_pile_gets_no_formula():
    cone = {"kind": "cone", "waterline_diameter_m": 6.0, "slope_deg": 45.0, "cone_height_m": 3.0}
    pile = {"kind": "pile", "diameter_m": 1.0, "bottom_z_m": -10.0, "top_z_m": 5.0}
    legs = {"kind": "multi_leg", "diameter_m": 1.0, "leg_positions_m": [[0.0, 0.0], [4.0, 0.0]], "bottom_z_m": -3.0,
            "top_z_m": 5.0}
    sc = _scenario([{"name": "high", "shape": cone, "position_m": [25.0, 0.0, -1.5]},
                    {"name": "sunk", "shape": pile, "position_m": [30.0, 0.0, -6.0]},
                    {"name": "lifted", "shape": legs, "position_m": [40.0, 0.0, 3.0]}])
    high, sunk, lifted = scenario_estimates(sc, [None] * 3)
    assert not (high.estimates or high.failed or sunk.estimates or lifted.estimates)
    assert high.note == ("no design formula: the water line misses the cone's sloping face (body z = -1.5 to 1.5 m): "
                         "it lies at z = 1.5 m on the structure (position_m[2] = -1.5 m)")
    assert sunk.note == ("no design formula: the water line misses the pile (body z = -10 to 5 m): it lies at "
                         "z = 6 m on the structure (position_m[2] = -6 m)")
    assert lifted.note.startswith("no design formula: the water line misses the legs (body z = -3 to 5 m): it lies "
                                  "at z = -3 m")


def test_the_formulas_say_when_the_sheet_has_cracks_or_channels_or_the_ice_is_bonded_floes():
    from ilss.empirical.estimates import ice_field_note

    level = {"field": "level", "level": {"element_diameter_m": 1.0}}
    assert ice_field_note(scenario_from_dict({"ice": level})) == ""
    cut = {**level, "level": {"element_diameter_m": 1.0, "cracks": [{"start_m": [0, -5], "end_m": [0, 5]}],
                              "channels": [{"x_min": 1, "x_max": 2, "y_min": -5, "y_max": 5}]}}
    assert ice_field_note(scenario_from_dict({"ice": cut})).startswith(
        "the formulas are for intact level ice; this sheet has 1 crack(s) and 1 channel(s) (ice.level)")
    assert "irregular bonded floes at concentration 0.6" in ice_field_note(
        scenario_from_dict({"ice": {**level, "field": "bonded_floes"}}))
    assert "broken (floes at concentration 0.6)" in ice_field_note(scenario_from_dict({}))


def test_a_formula_that_cannot_run_is_reported_not_raised():
    sc = _scenario([{"name": "steep", "shape": {"kind": "cone", "slope_deg": 80.0}, "friction": 0.5}])
    [s] = scenario_estimates(sc, [None])
    assert not s.estimates and {m for m, _ in s.failed} == {"Croasdale (ISO 19906)", "Ralston (1977)",
                                                            "Elastic plate, edge line load over D (Kerr & Kwak 1993)"}
    assert all("friction" in why for _, why in s.failed)


# --- CLI and report -----------------------------------------------------------------------------------------------
def test_cli_formulas_prints_a_table_per_structure(tmp_path, capsys, monkeypatch):
    import tomli_w

    monkeypatch.setattr(sys.stdout, "isatty", lambda: False)
    data = small_ship()
    data["structures"].append({"name": "tank", "shape": {"kind": "tank", "x_min": -15.0, "x_max": 60.0,
                                                          "y_min": -7.4, "y_max": 7.4}})
    (tmp_path / "s.toml").write_text(tomli_w.dumps(data))
    assert main(["formulas", str(tmp_path / "s.toml")]) == 0
    out = capsys.readouterr().out
    for text in ("ship (icebreaker)", "Lindqvist (1989)", "Riska et al. (1997)", "value [kN]", "sigma_f = 0.5 MPa",
                 "C2 = ", " kN s/m", "tank (tank)", "no design formula for tank walls"):
        assert text in out, text
    assert main(["formulas", str(tmp_path / "missing.toml")]) == EXIT_BAD_INPUT


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """1.5 s: the small icebreaker meets the ice near t = 1 s; a fixed pile stands in the ice drifting at 0.2 m/s."""
    data = small_ship(duration=1.5)
    data["loads"] = {"steady_start_s": 0.5}
    data["ice"]["drift_m_s"] = [0.2, 0.0, 0.0]
    data["structures"].append({"name": "pile", "shape": {"kind": "pile", "diameter_m": 1.0, "bottom_z_m": -3.0,
                                                         "top_z_m": 2.0}, "position_m": [12.0, 0.0, 0.0]})
    return run_to_file(scenario_from_dict(data), tmp_path_factory.mktemp("empirical") / "results.nc")


def test_report_estimates_pair_each_formula_with_the_dem_statistic_it_compares_with(results):
    """A ship's formulas (mean resistance) beside the DEM's window mean only; a pile's crushing loads (a peak) beside
    the window mean and the largest interval mean; no load at breaking without bonds."""
    with xr.open_dataset(results, engine="h5netcdf") as ds:
        sc = parse_scenario(ds.attrs["scenario"])
        rows = report_estimates(ds, sc)
        dem = {r.structure: r for r in ice_resistance(ds)}
    assert [(r["structure"], r["method"], r["gives"]) for r in rows] == [
        ("ship", "Lindqvist (1989)", "mean resistance"), ("ship", "Riska et al. (1997)", "mean resistance"),
        ("pile", "ISO 19906 crushing", "crushing load (peak)"), ("pile", "Korzhavin (1962)", "crushing load (peak)")]
    assert all(set(r) == {"structure", "method", "value_N", "gives", "window", "mean_N", "largest_mean_N",
                          "breaking_N"} for r in rows)
    assert [(r["mean_N"], r["largest_mean_N"], r["breaking_N"]) for r in rows] == [
        (dem["ship"].mean_N, None, None), (dem["ship"].mean_N, None, None),
        (dem["pile"].mean_N, dem["pile"].largest_mean_N, None), (dem["pile"].mean_N, dem["pile"].largest_mean_N, None)]
    assert {r["window"] for r in rows} == {"loads.steady_start_s"} and fallback_window_notes(rows) == []
    assert dem["ship"].mean_N > 0  # the bow met the ice in the window
    # the ship's hull is measured on the mesh stored in the results file, as on the scenario's own mesh
    expected = {e.method: e.value_N for s in scenario_estimates(sc, [b.placed() for b in build_bodies(sc)])
                for e in s.estimates}
    assert {r["method"]: r["value_N"] for r in rows} == pytest.approx(expected, rel=1e-9)


def test_a_fallback_steady_window_is_noted_beside_the_formulas(results):
    """Without loads.steady_start_s the 1.5 s run's ship is never wholly in the ice: its window is the 2nd half."""
    with xr.open_dataset(results, engine="h5netcdf") as ds:
        sc = parse_scenario(ds.attrs["scenario"])
        sc.loads.steady_start_s = None
        ds.attrs["scenario"] = sc.to_toml()
        rows = report_estimates(ds, sc)
        given = report_estimates(ds, sc, start_s=0.5)
    assert {r["window"] for r in rows if r["structure"] == "ship"} == {"2nd half (never fully in the ice)"}
    assert fallback_window_notes(rows)[0] == (
        "ship: the steady window is a fallback, the run's 2nd half (never fully in the ice): it was never wholly in "
        "the ice, so a formula for the whole structure in the ice (a ship's Lindqvist and Riska) does not apply to "
        "that window")
    assert {r["window"] for r in given} == {"given"} and fallback_window_notes(given) == []


@pytest.fixture(scope="module")
def level_results(tmp_path_factory):
    """2 s of a 1.5 m, 60 deg cone in a level sheet 0.3 m thick of 0.6 m elements drifting onto it at 0.5 m/s."""
    data = {"seed": 1,
            "domain": {"x_min": -4.0, "x_max": 8.0, "y_min": -4.0, "y_max": 4.0, "periodic_x": False,
                       "periodic_y": False},
            "ice": {"field": "level", "thickness_m": 0.3, "drift_m_s": [-0.5, 0.0, 0.0],
                    "region": {"x_min": 0.8, "x_max": 6.0, "y_min": -3.0, "y_max": 3.0},
                    "level": {"element_diameter_m": 0.6, "fixed_edges": ["x_max"]},
                    "material": {"youngs_modulus_Pa": 1e9}},
            "structures": [{"name": "cone", "shape": {"kind": "cone", "waterline_diameter_m": 1.5, "slope_deg": 60.0,
                                                      "cone_height_m": 1.0, "segments": 24}}],
            "time": {"duration_s": 2.0},
            "output": {"frame_interval_s": 0.5, "series_interval_s": 0.05}}
    return run_to_file(scenario_from_dict(data), tmp_path_factory.mktemp("level") / "results.nc")


def test_a_cones_breaking_length_and_period_beside_their_published_ranges(level_results):
    """0.3 m ice at 0.5 m/s: 3-10 h = 0.9-3.0 m, K h/v = 2.4-4.2 s (docs/formulas.md §3.4's worked numbers)."""
    from ilss.analysis.breaking import ice_breaking
    from ilss.empirical import cone_breaking_ranges
    from ilss.report import _cone_ranges

    assert cone_breaking_ranges(0.3, 0.5) == (pytest.approx((0.9, 3.0)), pytest.approx((2.4, 4.2)))
    assert all(math.isnan(t) for t in cone_breaking_ranges(0.3, 0.0)[1])
    from ilss.analysis.statistics import stats_table, structure_statistics

    with xr.open_dataset(level_results, engine="h5netcdf") as ds:
        rows = stats_table(structure_statistics(ds, start_s=0.5))
        resistance = next(r for r in rows if r["quantity"] == "resistance")
        text = _cone_ranges(ice_breaking(ds, 0, start_s=0.5), resistance, parse_scenario(ds.attrs["scenario"]))
    assert "against 3-10 h = 0.9-3 m (ISO 19906)" in text and "against K h/v = 2.4-4.2 s with K = 4-7" in text


def test_a_cone_in_level_ice_is_set_beside_the_mean_load_at_breaking(level_results):
    from ilss.analysis.breaking import load_at_breaking

    with xr.open_dataset(level_results, engine="h5netcdf") as ds:
        rows = report_estimates(ds, parse_scenario(ds.attrs["scenario"]))
        [r] = ice_resistance(ds)
        breaking = load_at_breaking(ds, 0, r.start_s)
    assert [row["method"] for row in rows] == ["Croasdale (ISO 19906)", "Ralston (1977)",
                                               "Elastic plate, edge line load over D (Kerr & Kwak 1993)"]
    assert all((row["gives"], row["mean_N"], row["largest_mean_N"], row["breaking_N"])
               == ("breaking load (peak)", r.mean_N, r.largest_mean_N, breaking) for row in rows)
    assert r.mean_N < breaking <= r.largest_mean_N  # the peaks are interval means above mean + 1 std
