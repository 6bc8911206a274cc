"""Scenario validation: clear errors that name the file, line, key, value and what is allowed."""

from pathlib import Path

import pytest

from ilss.scenario import (
    Scenario, ScenarioError, builtin_scenario, builtin_scenarios, load_scenario, parse_scenario,
)
from ilss.scenario_doc import scenario_reference
from ilss.simulation import Simulation
from ilss.verification import make_scenario

ROOT = Path(__file__).resolve().parents[1]


def test_defaults_and_builtin_valid():
    assert Scenario().ice.concentration == 0.6
    assert "default" in builtin_scenarios()
    sc = builtin_scenario("default")
    assert parse_scenario(sc.to_toml()) == sc


def test_unknown_key_names_line_and_allowed(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text("[ice]\nthickness_m = 0.5\nconcentraton = 0.5\n")
    with pytest.raises(ScenarioError) as err:
        load_scenario(f)
    msg = str(err.value)
    assert f"{f}, line 3" in msg and "ice.concentraton" in msg and "concentration" in msg


@pytest.mark.parametrize("toml, hint", [
    ("[ice]\nthicknes_m = 0.4\n", "unknown key (did you mean 'thickness_m'?)"),  # a typo
    ("[ice]\nthickness = 0.4\n", "unknown key (did you mean 'thickness_m'?)"),  # the unit left off
    ('[ice]\nfield = "level"\nelement_diameter_m = 1.0\n', "unknown key (a key of that name is in [ice.level])"),
    ("[ice]\nsalinity_ppt = 5.0\n", "unknown key (a key of that name is in [ice.material])"),
])
def test_an_unknown_key_gets_the_key_it_probably_is(hint, toml):
    with pytest.raises(ScenarioError) as err:
        parse_scenario(toml, "s.toml")
    assert hint + "; allowed keys here: " in str(err.value)


def test_out_of_range_value_names_key_value_and_limit():
    with pytest.raises(ScenarioError) as err:
        parse_scenario("[ice]\nconcentration = 1.2\n", "x.toml")
    msg = str(err.value)
    assert "x.toml, line 2" in msg and "'ice.concentration' = 1.2" in msg and "0.92" in msg


def test_wrong_type():
    with pytest.raises(ScenarioError) as err:
        parse_scenario('[time]\nduration_s = "long"\n')
    assert "time.duration_s" in str(err.value) and "'long'" in str(err.value)


def test_bad_toml_syntax():
    with pytest.raises(ScenarioError, match="not valid TOML.*line 1"):
        parse_scenario("[ice\n", "broken.toml")


def test_a_file_not_in_utf8_or_a_results_file_is_refused_with_its_line(tmp_path):
    latin1 = tmp_path / "latin1.toml"
    latin1.write_bytes("[ice]\nthickness_m = 0.4\n# slope 45\xb0\n".encode("latin-1"))
    with pytest.raises(ScenarioError, match=r"latin1.toml: line 3: byte 0xb0 is not UTF-8"):
        load_scenario(latin1)
    results = tmp_path / "results.nc"
    results.write_bytes(b"\x89HDF\r\n\x1a\n" + bytes(100))
    with pytest.raises(ScenarioError, match=r"results.nc: a results file \(HDF5\), not a scenario"):
        load_scenario(results)


def test_cross_field_rule_names_the_key_and_its_line():
    with pytest.raises(ScenarioError, match="s.toml, line 4: key 'ice.diameter.min_m': .*thickness_m"):
        parse_scenario("[ice]\nthickness_m = 3.0\n[ice.diameter]\nmin_m = 2.0\n", "s.toml")
    with pytest.raises(ScenarioError, match="line 5: key 'ice.level.element_diameter_m': .*at least thickness_m"):
        parse_scenario('[ice]\nfield = "level"\nthickness_m = 1.0\n[ice.level]\nelement_diameter_m = 0.5\n')
    with pytest.raises(ScenarioError, match="line 4: key 'loads.steady_start_s': .*steady_start_s = 30 s leaves no "
                                            "steady window.*duration_s = 20"):
        parse_scenario("[time]\nduration_s = 20.0\n[loads]\nsteady_start_s = 30.0\n")
    # a message that does not begin with a key stays at its table
    with pytest.raises(ScenarioError, match="line 1: key 'ice.material': give salinity_ppt and temperature_C "
                                            "together"):
        parse_scenario("[ice.material]\nsalinity_ppt = 5.0\n")


def test_unknown_builtin():
    with pytest.raises(ScenarioError, match="available: .*default"):
        builtin_scenario("nope")


def test_unstable_explicit_dt_refused_with_suggestion():
    sc = make_scenario({"time": {"dt_s": 0.5}}, wet=False)
    from ilss.floes import FloeSet
    floes = FloeSet.from_arrays([1.0, 1.0], [0.25, 0.25], 920.0, [[0, 0, 0], [3, 0, 0]])
    with pytest.raises(ScenarioError, match=r"time.dt_s = 0.5 s is unstable.*allowed: dt_s <= .*suggested"):
        Simulation(sc, floes)


def test_scenario_reference_is_current():
    doc = (ROOT / "docs" / "scenario.md").read_text(encoding="utf-8")
    assert doc == scenario_reference(), "docs/scenario.md is stale: run `ilss scenario-doc -o docs/scenario.md`"
    for key in ("concentration", "youngs_modulus_Pa", "current_m_s", "dt_s", "max_speed_m_s"):
        assert f"`{key}`" in doc


def test_region_outside_domain():
    with pytest.raises(ScenarioError, match="ice.region must lie inside the domain in x"):
        parse_scenario("[domain]\nx_max = 50.0\n[ice.region]\nx_max = 80.0\n")


def test_union_key_gives_one_message_with_line():
    with pytest.raises(ScenarioError) as err:
        parse_scenario('[time]\ndt_s = "fast"\n', "t.toml")
    lines = str(err.value).splitlines()
    assert len(lines) == 1
    assert "t.toml, line 2: key 'time.dt_s' = 'fast'" in lines[0] and "'auto'" in lines[0]


@pytest.mark.parametrize("text, key, value", [("[time]\ndt_s = true\n", "time.dt_s", "True"),
                                              ("[time]\nduration_s = false\n", "time.duration_s", "False"),
                                              ("[domain]\nperiodic_x = 1\n", "domain.periodic_x", "1"),
                                              ("[time]\nduration_s = \"2\"\n", "time.duration_s", "'2'"),
                                              ("seed = 3.5\n", "seed", "3.5")])
def test_a_boolean_is_not_a_number_nor_a_number_a_boolean(text, key, value):
    """Strict types: ``dt_s = true`` would otherwise be read as a 1 s step, ``periodic_x = 1`` as true."""
    with pytest.raises(ScenarioError) as err:
        parse_scenario(text, "b.toml")
    msg = str(err.value)
    assert f"key '{key}' = {value}" in msg and f"b.toml, line {text.count(chr(10))}" in msg


def test_whole_numbers_tuples_and_numpy_values_are_taken():
    """An integer is a valid float, a whole float (TOML's 1e4) a valid integer; from Python, tuples, arrays and numpy
    scalars count as the lists and numbers they hold."""
    import numpy as np

    sc = parse_scenario("seed = 3.0\n[time]\nduration_s = 2\n[output]\ncheckpoint_every_steps = 1e4\n")
    assert (sc.seed, sc.time.duration_s, sc.output.checkpoint_every_steps) == (3, 2.0, 10000)
    assert isinstance(sc.seed, int) and isinstance(sc.time.duration_s, float)
    from ilss.scenario import scenario_from_dict

    sc = scenario_from_dict({"seed": np.int64(4), "domain": {"periodic_x": np.bool_(False)},
                             "ice": {"drift_m_s": (0.5, np.float32(0.25), 0)},
                             "structures": [{"name": "p", "shape": {"kind": "pile"}, "position_m": np.zeros(3),
                                             "motion": {"kind": "series", "times_s": (0.0, 1.0),
                                                        "speeds_m_s": np.array([0.0, 1.0])}}]})
    assert sc.seed == 4 and sc.domain.periodic_x is False and sc.ice.drift_m_s == [0.5, 0.25, 0.0]
    assert sc.structures[0].motion.speeds_m_s == [0.0, 1.0] and sc.structures[0].position_m == [0.0, 0.0, 0.0]


def test_the_built_in_icebreaker_in_level_ice_is_the_validation_case(monkeypatch):
    """`ilss demo icebreaker_level` runs the case whose resistance docs/validation.md reports (ship_h1_v2)."""
    monkeypatch.syspath_prepend(str(ROOT / "validation"))
    from level_ice import ship_case

    case = ship_case(1.0, 2.0)
    case["name"] = "icebreaker_level"
    assert builtin_scenario("icebreaker_level") == Scenario.model_validate(case)
    for name in builtin_scenarios():  # every built-in scenario is valid (else a ScenarioError)
        builtin_scenario(name)
