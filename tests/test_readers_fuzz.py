"""Property-based tests of the readers not covered in their own files: the ILSS hull file and scenario TOML.

Random and mutated inputs give either a valid object or our clear error, never another exception.
"""

import string

from hypothesis import given, settings
from hypothesis import strategies as st

from ilss.mesh import MeshError, TriMesh, read_ilss_hull
from ilss.scenario import Scenario, ScenarioError, parse_scenario

CUBE = """8 12
0 0 0
1 0 0
1 1 0
0 1 0
0 0 1
1 0 1
1 1 1
0 1 1
1 3 2
1 4 3
5 6 7
5 7 8
1 2 6
1 6 5
2 3 7
2 7 6
3 4 8
3 8 7
4 1 5
4 5 8
"""

SCENARIO = """name = "fuzz"
[domain]
x_max = 60.0
y_max = 40.0
[ice]
concentration = 0.5
thickness_m = 0.4
[ice.diameter]
mean_m = 4.0
[[structures]]
name = "pile"
shape = { kind = "pile", diameter_m = 2.0 }
motion = { kind = "constant", speed_m_s = 1.0 }
[time]
duration_s = 5.0
"""

ALPHABET = string.digits + " .,-+eE\n\t=#[]{}\"'abcxyz_"


def mutations(text: str):
    """Deletions, insertions and replacements of characters and whole lines of a valid text."""
    lines = text.splitlines(keepends=True)
    return st.one_of(
        st.tuples(st.integers(0, len(text)), st.integers(0, 8), st.text(ALPHABET, max_size=8)).map(
            lambda t: text[:t[0]] + t[2] + text[t[0] + t[1]:]),
        st.lists(st.integers(0, len(lines) - 1), min_size=1, max_size=4).map(
            lambda drop: "".join(l for k, l in enumerate(lines) if k not in drop)),
        st.tuples(st.integers(0, len(lines) - 1), st.integers(0, len(lines) - 1)).map(
            lambda t: "".join(lines[: t[0]] + [lines[t[1]]] + lines[t[0]:])),
        st.text(ALPHABET, max_size=200),
    )


@settings(max_examples=200, deadline=None)
@given(mutations(CUBE))
def test_hull_reader_gives_a_mesh_or_a_mesh_error(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("hull") / "hull.txt"
    path.write_text(text)
    try:
        mesh = read_ilss_hull(path)
    except MeshError as err:
        assert "hull.txt" in str(err) and "\n" not in str(err).strip()
    else:
        assert isinstance(mesh, TriMesh) and mesh.triangles.max() < len(mesh.vertices)


@settings(max_examples=200, deadline=None)
@given(mutations(SCENARIO))
def test_scenario_parser_gives_a_scenario_or_a_scenario_error(text):
    try:
        sc = parse_scenario(text, "fuzz.toml")
    except ScenarioError as err:
        assert str(err).startswith("fuzz.toml")
    else:
        assert isinstance(sc, Scenario)
