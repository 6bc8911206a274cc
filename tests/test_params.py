"""The original ILSS-DEM parameter file: reading, mapping to the scenario, errors with line numbers."""

import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ilss.io.params import PARAMETERS, ParamsError, _field, convert, params_to_scenario, read_params
from ilss.scenario import Scenario, parse_scenario

# the nine parameters of the manual (3.2.1), in mixed styles
SAMPLE = """\
# ILSS-DEM input parameters
Experiment duration      60.0        ! total simulated time [s]
Form drag coefficient = 0.6

wave_height: 0.4 m
wave length  40.0 [m]
r1disk = 1.0D0
r2disk  2.5d-1   // half the thickness
viscous damping coefficient = 0.1
Added-Mass-Coefficient 2.0E-1
reflection coefficient: 0.5
"""


def _write(tmp_path, text, name="ilss.par"):
    f = tmp_path / name
    f.write_text(text, encoding="utf-8")
    return f


def _error(tmp_path, text, **kw):
    with pytest.raises(ParamsError) as err:
        params_to_scenario(_write(tmp_path, text), **kw)
    return str(err.value)


def test_manual_parameters_in_mixed_styles(tmp_path):
    sc = params_to_scenario(_write(tmp_path, SAMPLE))
    assert sc.time.duration_s == 60.0
    assert sc.hydro.form_drag == 0.6
    assert sc.water.waves.height_m == 0.4 and sc.water.waves.length_m == 40.0
    d = sc.ice.diameter
    assert d.distribution == "fixed" and d.mean_m == d.min_m == d.max_m == pytest.approx(2 * (1.0 + 0.25))
    assert sc.ice.thickness_m == pytest.approx(2 * 0.25)
    assert sc.contact.damping_ratio == 0.1 and sc.contact.structure_damping_ratio == 0.1
    assert sc.hydro.added_mass == pytest.approx(0.2)
    assert sc.contact.restitution == 0.5
    assert sc.name == "ilss" and sc.structures == []
    # untouched keys keep the defaults
    assert sc.contact.youngs_modulus_Pa == Scenario().contact.youngs_modulus_Pa


def test_read_params_gives_canonical_names_in_si(tmp_path):
    values = read_params(_write(tmp_path, SAMPLE))
    assert set(values) == {"experiment duration", "form drag coefficient", "wave height", "wave length", "r1disk",
                           "r2disk", "viscous damping coefficient", "added mass coefficient", "reflection coefficient"}
    assert values["r2disk"] == 0.25 and values["added mass coefficient"] == pytest.approx(0.2)


def test_extra_names_value_first_and_namelist(tmp_path):
    text = """&params
    0.02  time step
    Ice density [kg/m^3] = 900
    water_density = 1030 kg/m3,
    Young's modulus (Pa) 1.0E9
    friction coefficient (ice-ice) = 0.3
    friction coefficient (ice-structure) = 0.05
    concentration = 0.7
    current velocity (x) = -0.5 m/s
    ice speed 0.25
    /
    """
    sc = params_to_scenario(_write(tmp_path, text))
    assert sc.time.dt_s == 0.02 and sc.ice.density_kg_m3 == 900 and sc.water.density_kg_m3 == 1030
    assert sc.contact.youngs_modulus_Pa == 1e9 and sc.contact.friction_ice_ice == 0.3
    assert sc.contact.friction_ice_structure == 0.05 and sc.ice.concentration == 0.7
    assert sc.water.current_m_s == [-0.5, 0, 0] and sc.ice.drift_m_s == [0.25, 0, 0]


def test_name_spellings_units_in_names_and_chinese_comments(tmp_path):
    f = tmp_path / "gbk.par"
    text = "FormDragCoefficient 0.9   ! 水的拖曳系数\nwave height (m) = 0.3\nwave-length:30.\n"
    f.write_bytes(text.encode("gb18030"))
    sc = params_to_scenario(f)
    assert sc.hydro.form_drag == 0.9 and sc.water.waves.height_m == 0.3 and sc.water.waves.length_m == 30


def test_duration_as_step_count(tmp_path):
    sc = params_to_scenario(_write(tmp_path, "experiment duration 200000\ntime step 1.0D-4\n"))
    assert sc.time.duration_s == pytest.approx(20.0) and sc.time.dt_s == 1e-4
    sc = params_to_scenario(_write(tmp_path, "experiment duration 300 steps\ntime step 0.01\n"))
    assert sc.time.duration_s == pytest.approx(3.0)
    # no time step, or an explicit unit of seconds: seconds
    assert params_to_scenario(_write(tmp_path, "experiment duration 20000\n")).time.duration_s == 20000
    sc = params_to_scenario(_write(tmp_path, "experiment duration 20000 s\ntime step 0.01\n"))
    assert sc.time.duration_s == 20000
    msg = _error(tmp_path, "wave height 0\nexperiment duration 300 steps\n")
    assert "line 2" in msg and "time step" in msg


def test_convert_parses_back_to_the_same_scenario(tmp_path):
    f = _write(tmp_path, SAMPLE + "ship speed 2.0\n")
    text = convert(f, hull_path="xuelong.txt")
    assert parse_scenario(text).model_dump() == params_to_scenario(f, "xuelong.txt").model_dump()
    assert parse_scenario(convert(_write(tmp_path, SAMPLE))).model_dump() == \
        params_to_scenario(tmp_path / "ilss.par").model_dump()


def test_hull_path_adds_one_file_structure(tmp_path):
    sc = params_to_scenario(_write(tmp_path, SAMPLE + "ship speed = 1.5 m/s\n"), hull_path="hulls/xuelong.txt")
    assert len(sc.structures) == 1
    st_ = sc.structures[0]
    assert st_.name == "hull" and st_.shape.kind == "file" and st_.shape.path == "hulls/xuelong.txt"
    assert st_.motion.kind == "constant" and st_.motion.speed_m_s == 1.5
    sc = params_to_scenario(_write(tmp_path, SAMPLE), hull_path="h.txt")
    assert sc.structures[0].motion.kind == "fixed"


def test_ship_speed_without_structure_names_the_line(tmp_path):
    msg = _error(tmp_path, "wave height 0\nship speed 1\n")
    assert "line 2" in msg and "ship speed" in msg and "hull" in msg


def test_base_dict_is_kept_and_overridden(tmp_path):
    base = {"name": "base", "ice": {"concentration": 0.5, "thickness_m": 0.6}, "hydro": {"form_drag": 2.0}}
    sc = params_to_scenario(_write(tmp_path, "form drag coefficient 0.3\nr1disk 1.0\n"), base=base)
    assert sc.name == "base" and sc.ice.concentration == 0.5 and sc.hydro.form_drag == 0.3
    assert sc.ice.diameter.mean_m == pytest.approx(2 * (1.0 + 0.3))  # r from the base thickness
    assert base["hydro"]["form_drag"] == 2.0  # not modified


def test_unknown_name_suggests_the_close_one(tmp_path):
    msg = _error(tmp_path, "wave height 0.5\n\nform drg coefficient = 0.8\n")
    assert "ilss.par, line 3" in msg and "form drg coefficient" in msg
    assert "did you mean 'form drag coefficient'" in msg and "allowed:" in msg and "r1disk" in msg


def test_duplicate_names_both_lines(tmp_path):
    msg = _error(tmp_path, "r2disk 0.25\nwave height 0.5\n# again\nR2DISK = 0.3\n")
    assert "line 4" in msg and "line 1" in msg and "r2disk" in msg


def test_non_number(tmp_path):
    msg = _error(tmp_path, "wave height 0.5\nwave length = forty\n")
    assert "line 2" in msg and "'forty'" in msg and "not a number" in msg
    assert "line 1" in _error(tmp_path, "wave length = 1e999\n")
    assert "no value" in _error(tmp_path, "wave length\n")


def test_out_of_range_restitution_wraps_the_scenario_error(tmp_path):
    msg = _error(tmp_path, "wave height 0.5\nr1disk 1\nreflection coefficient = 0.1\n")
    assert msg.count("\n") == 0
    assert "ilss.par, line 3" in msg and "reflection coefficient" in msg and "contact.restitution" in msg
    assert "0.15" in msg and "allowed:" in msg


def test_table_level_error_names_the_parameters(tmp_path):
    msg = _error(tmp_path, "# waves\nwave height 10\nwave length 20\n")
    assert msg.split("ilss.par, ")[1].startswith("line 2: 'wave height'") and "wave length' = 20 on line 3" in msg
    assert "steepness" in msg
    msg = _error(tmp_path, "r2disk 0.25\nr1disk = -0.5\n")
    assert "line 2" in msg and "r1disk" in msg and ">= 0" in msg


def test_wrong_unit(tmp_path):
    msg = _error(tmp_path, "wave height 0.5\nwave length = 40 cm\n")
    assert "line 2" in msg and "'cm'" in msg and "allowed: m" in msg
    msg = _error(tmp_path, "Young's modulus [GPa] 1\n")
    assert "line 1" in msg and "GPa" in msg and "Pa" in msg


def test_every_parameter_maps_to_a_scenario_key():
    norm = set()
    for name, p in PARAMETERS.items():
        key = p.key if p.key != ("contact",) else ("contact", "damping_ratio")
        assert _field(key) is not None, name
        assert p.unit and p.description
        norm.add(name)
    assert len(norm) == len(PARAMETERS)


# --- robustness: any text gives a Scenario or a ParamsError ---------------------------------------------------

_DIR = Path(tempfile.mkdtemp(prefix="ilss-params-"))
_LINES = SAMPLE.splitlines()


def _outcome(data: bytes):
    f = _DIR / "fuzz.par"
    f.write_bytes(data)
    try:
        assert isinstance(params_to_scenario(f, hull_path="h.txt"), Scenario)
    except ParamsError as err:
        assert str(err)


@st.composite
def _mutated(draw):
    lines = list(_LINES)
    for _ in range(draw(st.integers(1, 4))):
        k = draw(st.integers(0, len(lines) - 1)) if lines else 0
        op = draw(st.sampled_from(["delete", "duplicate", "char", "insert", "value", "swap"]))
        if not lines or op == "insert":
            lines.insert(k, draw(st.text(max_size=30)))
        elif op == "delete":
            del lines[k]
        elif op == "duplicate":
            lines.insert(k, lines[k])
        elif op == "char":
            s = lines[k]
            i = draw(st.integers(0, len(s)))
            lines[k] = s[:i] + draw(st.characters()) + s[i + 1:]
        elif op == "value":
            name = lines[k].split("=")[0].split(":")[0]
            v = draw(st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**25)))
            lines[k] = f"{name} = {v}"
        else:
            j = draw(st.integers(0, len(lines) - 1))
            lines[k], lines[j] = lines[j], lines[k]
    return "\n".join(lines)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.one_of(_mutated(), st.text(max_size=200)))
def test_random_text_gives_scenario_or_params_error(text):
    _outcome(text.encode("utf-8", "surrogatepass"))


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=200))
def test_random_bytes_give_scenario_or_params_error(data):
    _outcome(data)
