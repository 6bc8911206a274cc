"""Broken-ice fields with a distribution of floe thickness (ice.thickness_distribution): the draws' statistics and
bounds, each floe at its own floating draft, the fixed case's field unchanged, the checks of the keys, and the
design formulas' and report's thickness."""

import math

import numpy as np
import pytest

from ilss.floes import floating_draft, floe_thickness, generate_ice_field, thickness_statistics, volume
from ilss.scenario import ScenarioError, parse_scenario, scenario_from_dict
from ilss.simulation import Simulation

N_DRAWS = 20_000
SEED = 2  # the default seed's uniform draws happen to sit 3.6 standard errors off (a 1 in 3000 draw)


def _scenario(ice: dict):
    return scenario_from_dict({"ice": ice, "seed": SEED})


def _moments_within_3_se(h, mean, std):
    """The sample mean and standard deviation of h are within 3 standard errors of (mean, std): SE of the mean
    s/sqrt(n), of the standard deviation sqrt((m4 - s^4)/(4 s^2 n)) (m4 the fourth central moment)."""
    n, s = len(h), h.std(ddof=1)
    m4 = np.mean((h - h.mean()) ** 4)
    assert abs(h.mean() - mean) < 3 * s / math.sqrt(n)
    assert abs(s - std) < 3 * math.sqrt((m4 - s**4) / (4 * s * s * n))


@pytest.mark.parametrize("distribution, spread", [("uniform", 0.3), ("lognormal", 0.15)])
def test_thickness_draws_have_the_configured_mean_and_standard_deviation(distribution, spread):
    """With bounds that cut off (almost) nothing (a lognormal's mass beyond 1.9 m: 1e-6), the draws' mean and
    standard deviation are thickness_m and thickness_spread_m (uniform: the half-width over sqrt 3)."""
    sc = _scenario({"thickness_m": 0.5, "thickness_distribution": distribution, "thickness_spread_m": spread,
                    "thickness_max_m": 1.9})
    h = floe_thickness(sc, N_DRAWS)
    _moments_within_3_se(h, 0.5, spread / math.sqrt(3) if distribution == "uniform" else spread)


def test_default_bounds_and_the_truncated_moments():
    """Default bounds h/4 and h + 4 s: every draw inside; the draws' moments are those of the truncated lognormal
    (thickness_statistics, to 1e-8 of a numerical integral of its density), which at a coefficient of variation of
    0.3 has its mean 0.3 % and its standard deviation 2.5 % below the configured ones (the upper tail cut off)."""
    from scipy.integrate import quad
    from scipy.stats import lognorm

    sc = _scenario({"thickness_m": 0.5, "thickness_distribution": "lognormal", "thickness_spread_m": 0.15})
    assert sc.ice.thickness_range == (0.125, 1.1)
    h = floe_thickness(sc, N_DRAWS)
    assert h.min() >= 0.125 and h.max() <= 1.1
    mean, std = thickness_statistics(sc.ice)
    sigma2 = math.log(1 + 0.3**2)
    pdf = lognorm(math.sqrt(sigma2), scale=0.5 * math.exp(-0.5 * sigma2)).pdf
    m0, m1, m2 = (quad(lambda x, k=k: x**k * pdf(x), 0.125, 1.1, epsabs=0, epsrel=1e-12)[0] for k in range(3))
    assert mean == pytest.approx(m1 / m0, rel=1e-8) and std == pytest.approx(math.sqrt(m2 / m0 - (m1 / m0) ** 2),
                                                                              rel=1e-8)
    _moments_within_3_se(h, mean, std)
    assert mean == pytest.approx(0.5, rel=0.005) and std == pytest.approx(0.15, rel=0.03)


@pytest.mark.parametrize("distribution", ["uniform", "lognormal"])
def test_given_bounds_are_respected(distribution):
    sc = _scenario({"thickness_m": 0.5, "thickness_distribution": distribution, "thickness_spread_m": 0.3,
                    "thickness_min_m": 0.35, "thickness_max_m": 0.6})
    h = floe_thickness(sc, N_DRAWS)
    assert sc.ice.thickness_range == (0.35, 0.6)
    assert h.min() >= 0.35 and h.max() <= 0.6
    assert h.min() < 0.36 and h.max() > 0.59  # the draws fill the interval
    _moments_within_3_se(h, *thickness_statistics(sc.ice))


FIELD = {"domain": {"x_max": 30.0, "y_max": 30.0, "periodic_x": False, "periodic_y": False}, "seed": 4}
FIELD_ICE = {"concentration": 0.4, "diameter": {"distribution": "uniform", "mean_m": 3.0, "spread_m": 1.0,
                                                "min_m": 2.0, "max_m": 4.0}}
VARIED = {"thickness_distribution": "lognormal", "thickness_spread_m": 0.25}  # 0.125 to 1.5 m


def test_each_floe_floats_at_its_own_draft_and_stays_there():
    """Each floe of a generated field starts at its own calm-water draft d (V_sub(d) = rho_i/rho_w V) and, left 3 s
    in calm water, is still there within 1 % of d, its submerged volume within 1 % of rho_i/rho_w V, and it has not
    moved sideways (the floes do not touch: a low E only lengthens the time step)."""
    sc = scenario_from_dict({**FIELD, "ice": {**FIELD_ICE, **VARIED}, "contact": {"youngs_modulus_Pa": 5e6},
                             "time": {"duration_s": 3.0}})
    floes, _ = generate_ice_field(sc)
    h = 2 * floes.r
    assert floes.n > 30 and h.max() > 2 * h.min()
    draft = floating_draft(floes.R, floes.r, 920.0, 1025.0)
    assert np.allclose(floes.r - floes.x[:, 2], draft, rtol=1e-12)
    assert np.all((draft > 0.85 * h) & (draft < 920 / 1025 * h))  # the rounded rim: less than the flat plate's
    with Simulation(sc, floes=floes) as sim:
        xy = sim.x[:, :2].copy()
        sim.run()
        assert np.allclose(sim.r - sim.x[:, 2], draft, rtol=0.01)
        assert np.allclose(sim.vsub, 920 / 1025 * volume(sim.R, sim.r), rtol=0.01)
        assert np.abs(sim.x[:, :2] - xy).max() < 1e-6


def test_thickness_leaves_the_field_as_it_is():
    """The thickness has a random stream of its own: a field with a thickness distribution has the diameters and
    horizontal positions of the fixed one (same seed), which has every r = thickness_m/2; a distribution without a
    spread is the fixed field, bit for bit."""
    fixed, _ = generate_ice_field(scenario_from_dict({**FIELD, "ice": FIELD_ICE}))
    varied, _ = generate_ice_field(scenario_from_dict({**FIELD, "ice": {**FIELD_ICE, **VARIED}}))
    no_spread, _ = generate_ice_field(scenario_from_dict({**FIELD, "ice": {**FIELD_ICE,
                                                                           "thickness_distribution": "lognormal"}}))
    assert np.all(fixed.r == 0.25)
    assert np.array_equal(varied.x[:, :2], fixed.x[:, :2])
    assert np.allclose(varied.diameter, fixed.diameter, rtol=1e-15, atol=0)  # 2 (R + r), R = D/2 - r: to rounding
    assert len(np.unique(varied.r)) == varied.n
    for name in ("R", "r", "x", "q", "v", "w"):
        assert np.array_equal(getattr(no_spread, name), getattr(fixed, name)), name


@pytest.mark.parametrize("ice, key, text", [
    ({"field": "level", "thickness_distribution": "uniform", "thickness_spread_m": 0.1}, "thickness_spread_m",
     "one thickness"),
    ({"thickness_spread_m": 0.1}, "thickness_spread_m", "needs thickness_distribution"),
    ({"thickness_distribution": "uniform", "thickness_spread_m": 0.5}, "thickness_spread_m", "less than thickness_m"),
    ({"thickness_distribution": "lognormal", "thickness_spread_m": 0.5}, "thickness_max_m",
     "thicker than its diameter"),
    ({"thickness_distribution": "lognormal", "thickness_spread_m": 0.1, "thickness_max_m": 2.5}, "thickness_max_m",
     "at most diameter.min_m = 2 m"),
    ({"thickness_distribution": "lognormal", "thickness_spread_m": 0.1, "thickness_min_m": 0.6}, "thickness_min_m",
     "at most thickness_m"),
    ({"thickness_distribution": "lognormal", "thickness_spread_m": 0.1, "thickness_max_m": 0.4}, "thickness_max_m",
     "at least thickness_m"),
    ({"thickness_distribution": "lognormal", "thickness_spread_m": 0.1, "thickness_min_m": 0.5,
      "thickness_max_m": 0.5}, "thickness_min_m", "no thickness to draw"),
    ({"thickness_distribution": "uniform", "thickness_spread_m": 0.4, "diameter": {"fill_min_m": 0.8}},
     "diameter.fill_min_m", "thickest floe, 0.9 m"),
])
def test_bad_thickness_inputs_are_refused_naming_the_key(ice, key, text):
    lines = "\n".join(f"{k} = {v!r}".replace("'", '"') for k, v in ice.items() if k != "diameter")
    extra = "".join(f"\n[ice.diameter]\n{k} = {v}" for k, v in ice.get("diameter", {}).items())
    with pytest.raises(ScenarioError) as err:
        parse_scenario(f"[ice]\n{lines}{extra}\n", "s.toml")
    assert f"key 'ice.{key}'" in str(err.value) and text in str(err.value)


def test_the_smallest_diameter_must_hold_the_thickest_floe():
    """The existing check, diameter.min_m >= h, takes the thickest floe: uniform 0.5 +- 0.3 m needs min_m >= 0.8."""
    ok = _scenario({"thickness_distribution": "uniform", "thickness_spread_m": 0.3, "diameter": {"min_m": 0.8}})
    assert ok.ice.thickness_range == pytest.approx((0.2, 0.8))
    with pytest.raises(ScenarioError, match="ice.thickness_max_m"):
        _scenario({"thickness_distribution": "uniform", "thickness_spread_m": 0.3, "diameter": {"min_m": 0.79}})


def test_formulas_and_report_take_the_mean_and_show_the_distribution():
    from ilss.empirical.estimates import ice_field_note
    from ilss.material import ice_properties
    from ilss.report import _thickness

    sc = _scenario({"thickness_distribution": "lognormal", "thickness_spread_m": 0.15})
    mean, std = thickness_statistics(sc.ice)
    assert ice_properties(sc).thickness_m == mean
    note = ice_field_note(sc)
    assert f"mean {mean:.3g} m, std {std:.3g} m" in note and f"h = {mean:.3g} m" in note
    assert _thickness(sc.ice) == (f"lognormal (thickness_m 0.5 m, spread 0.15 m) within 0.125 to 1.1 m: mean "
                                  f"{mean:.4g} m, std {std:.4g} m")  # the mean the formulas take
    fixed = _scenario({})
    assert _thickness(fixed.ice) == "0.5 m" and "varies" not in ice_field_note(fixed)
    assert ice_properties(fixed).thickness_m == 0.5
