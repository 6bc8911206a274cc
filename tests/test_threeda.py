"""The 3DA animation file: exact round trip, export of a real run, tolerant reading, clear errors."""

import math
import re

import numpy as np
import pytest
import xarray as xr
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ilss.io.threeda import (
    Animation,
    Frame,
    ThreeDAError,
    _wall_rplate,
    animation_from_results,
    export_3da,
    read_3da,
    write_3da,
)
from ilss.simulation import ResultsReporter, Simulation
from ilss.verification import make_scenario


def bits(a):
    """Float64 array as its bit patterns: equal bits = the same number (signed zeros, NaN included)."""
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64)).view(np.int64)


def random_floats(rng, shape, special=True):
    """Any finite float64 (random bit patterns, either sign), with some zeros, -0.0, NaN, inf and subnormals."""
    a = rng.integers(-(2**63), 2**63 - 1, size=shape, dtype=np.int64).view(np.float64)
    a = np.where(np.isfinite(a), a, 1.5)
    if not special:
        return a
    flat = a.reshape(-1)
    special = [0.0, -0.0, np.nan, np.inf, -np.inf, 5e-324, 0.1, 1.0 / 3.0]
    k = rng.integers(0, flat.size, size=min(len(special), flat.size))
    flat[k] = special[:len(k)]
    return a


def random_animation(seed=1):
    rng = np.random.default_rng(seed)
    static = [("line", random_floats(rng, 6)), ("rplate", random_floats(rng, 9)), ("line", random_floats(rng, 6))]
    frames = []
    for n, m in [(5, 3), (0, 0), (7, 1)]:
        frames.append(Frame(step=int(rng.integers(-10, 10**9)), time_s=None, wave=random_floats(rng, (m, 2)),
                            ids=rng.integers(-5, 10**6, size=n), tv=random_floats(rng, n),
                            x=random_floats(rng, (n, 3)), abc=random_floats(rng, (n, 3)), v=random_floats(rng, (n, 3)),
                            q=random_floats(rng, (n, 4))))
    frames[0].tv[:3] = [1.0, 2.0, -0.0]  # integral TV is written as an integer
    n = 40  # plain decimal numbers only (the reader's fast path)
    frames.append(Frame(step=3, time_s=None, wave=random_floats(rng, (4, 2), False), ids=np.arange(7, 7 + n),
                        tv=np.ones(n), x=random_floats(rng, (n, 3), False), abc=random_floats(rng, (n, 3), False),
                        v=random_floats(rng, (n, 3), False), q=random_floats(rng, (n, 4), False)))
    return Animation(domain=random_floats(rng, 6), tank=random_floats(rng, 6), static=static, frames=frames)


def test_round_trip_is_exact(tmp_path):
    anim = random_animation()
    path = tmp_path / "a.3da"
    write_3da(anim, path)
    back = read_3da(path)
    assert np.array_equal(bits(back.domain), bits(anim.domain))
    assert np.array_equal(bits(back.tank), bits(anim.tank))
    assert [k for k, _ in back.static] == ["line", "rplate", "line"]
    for (_, a), (_, b) in zip(back.static, anim.static):
        assert np.array_equal(bits(a), bits(b))
    assert len(back.frames) == 4
    for fa, fb in zip(back.frames, anim.frames):
        assert fa.step == fb.step and fa.time_s is None
        assert np.array_equal(fa.ids, fb.ids)
        for name in ("wave", "tv", "x", "abc", "v", "q"):
            assert getattr(fa, name).shape == np.shape(getattr(fb, name)), name
            assert np.array_equal(bits(getattr(fa, name)), bits(getattr(fb, name))), name
    # the layout: header, boxes, NB_static, a frame header 'itime N NB_dynamics' and 15-value particle lines
    lines = path.read_text().splitlines()
    assert lines[0] == "3DA:" and lines[3] == "3"
    assert lines[7] == f"{anim.frames[0].step} 5 3"
    assert len(lines[11].split()) == 15 and lines[11].split()[1] == "1"
    assert lines[13].split()[1] == "-0.0"


def test_writer_refuses_an_unknown_kind_and_wrong_shapes(tmp_path):
    anim = random_animation()
    anim.static.append(("circle", np.zeros(6)))
    with pytest.raises(ValueError, match="circle"):
        write_3da(anim, tmp_path / "a.3da")
    anim = random_animation()
    anim.frames[0].q = np.zeros((5, 3))
    with pytest.raises(ValueError, match=r"q has shape \(5, 3\)"):
        write_3da(anim, tmp_path / "a.3da")


# -- a real run ----------------------------------------------------------------------------------------
WALL_X = 15.0
WAVE = {"height_m": 0.4, "length_m": 20.0, "direction_deg": 30.0}


def _run(tmp, waves, duration=0.2):
    sc = make_scenario({
        "domain": {"x_min": -20.0, "x_max": 20.0, "y_min": -10.0, "y_max": 10.0, "z_min": -5.0, "z_max": 5.0,
                   "walls": [{"point": [WALL_X, 3.0, 0.0], "normal": [-1.0, 0.0, 0.0]}]},
        "ice": {"concentration": 0.3, "thickness_m": 0.5, "region": {"x_min": -18.0, "x_max": 12.0},
                "diameter": {"distribution": "uniform", "mean_m": 4.0, "spread_m": 1.0, "min_m": 2.0, "max_m": 6.0}},
        "water": {"waves": waves},
        "time": {"duration_s": duration},
        "output": {"frame_interval_s": 0.05, "series_interval_s": 0.05},
    })
    with Simulation(sc) as sim:
        sim.reporters.append(ResultsReporter(sim, tmp / "results.nc"))
        sim.run()
    return sc, tmp / "results.nc"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("run"), WAVE)


def test_export_of_a_run_holds_its_floes(run, tmp_path):
    sc, results = run
    out = tmp_path / "ANIMATION"
    nframes = export_3da(results, out, wave_points=16)
    ds = xr.open_dataset(results)
    assert nframes == ds.sizes["frame"] == 5
    anim = read_3da(out)
    assert len(anim.frames) == 5
    np.testing.assert_array_equal(anim.domain, [-20, 20, -10, 10, -5, 5])
    np.testing.assert_array_equal(anim.tank, [-18, 12, -10, 10, -5, 5])  # the ice region, the domain's z
    n = ds.sizes["floe"]
    assert n > 5
    R, r, D = ds.core_radius.values, ds.dilation_radius.values, ds.diameter.values
    assert np.ptp(D) > 0  # floes of different sizes: the columns are per floe
    for k, fr in enumerate(anim.frames):
        assert fr.step == round(float(ds.frame_time[k]) / ds.attrs["time_step_s"])
        assert len(fr.ids) == n and np.array_equal(fr.ids, np.arange(1, n + 1))
        np.testing.assert_array_equal(fr.tv, np.ones(n))
        np.testing.assert_array_equal(fr.x, ds.position.values[k])
        np.testing.assert_array_equal(fr.q, ds.quaternion.values[k])
        np.testing.assert_array_equal(fr.v, ds.velocity.values[k])
        np.testing.assert_array_equal(fr.abc, np.column_stack([R, r, D]))
    np.testing.assert_allclose(anim.frames[-1].abc[:, 1], 0.25)
    assert anim.frames[-1].step > anim.frames[1].step > 0
    assert not np.array_equal(anim.frames[-1].x, anim.frames[0].x)  # the floes moved


def test_wave_profile_is_the_airy_elevation_at_the_frame_times(run):
    sc, results = run
    anim = animation_from_results(results, wave_points=16)
    times = xr.open_dataset(results).frame_time.values
    a, lam, b = 0.5 * WAVE["height_m"], WAVE["length_m"], math.radians(WAVE["direction_deg"])
    k = 2 * math.pi / lam
    omega = math.sqrt(9.81 * k * math.tanh(k * 100.0))  # deep water, g = 9.81 (the default)
    assert sc.gravity_m_s2 == 9.81 and sc.water.depth_m == 100.0
    for fr, t in zip(anim.frames, times):
        assert fr.time_s == t
        assert fr.wave.shape == (16, 2)
        np.testing.assert_allclose(fr.wave[:, 0], np.linspace(-20, 20, 16), rtol=0, atol=1e-12)
        expect = [a * math.cos(k * (x * math.cos(b) + 0.0 * math.sin(b)) - omega * t) for x in fr.wave[:, 0]]
        np.testing.assert_allclose(fr.wave[:, 1], expect, rtol=0, atol=1e-12)
    assert np.max(np.abs(anim.frames[0].wave[:, 1])) > 0.9 * a
    assert not np.allclose(anim.frames[0].wave[:, 1], anim.frames[-1].wave[:, 1])  # the wave travels


def test_wall_is_an_rplate_in_the_wall_plane(run, tmp_path):
    _, results = run
    export_3da(results, tmp_path / "a.3da")
    anim = read_3da(tmp_path / "a.3da")
    assert len(anim.static) == 1
    kind, c = anim.static[0]
    assert kind == "rplate"
    p = c.reshape(3, 3)
    np.testing.assert_array_equal(p[:, 0], WALL_X)  # in the plane x = 15, exactly
    # three consecutive corners of the wall's full face across the box: y in [-10, 10], z in [-5, 5]
    corners = {tuple(x) for x in p[:, 1:]}
    assert corners <= {(-10.0, -5.0), (10.0, -5.0), (10.0, 5.0), (-10.0, 5.0)} and len(corners) == 3
    fourth = p[0] + p[2] - p[1]
    assert {tuple(x) for x in np.vstack([p, fourth])[:, 1:]} == {(-10.0, -5.0), (10.0, -5.0), (10.0, 5.0),
                                                                   (-10.0, 5.0)}
    assert np.all(anim.frames[-1].wave[:, 1] != 0)
    assert len(anim.frames[0].wave) == 64


def test_calm_water_still_writes_the_wave_points(tmp_path):
    _, results = _run(tmp_path, {"height_m": 0.0}, duration=0.05)
    assert export_3da(results, tmp_path / "calm.3da", wave_points=5) == 2
    anim = read_3da(tmp_path / "calm.3da")
    for fr in anim.frames:
        np.testing.assert_array_equal(fr.wave, np.column_stack([np.linspace(-20, 20, 5), np.zeros(5)]))
    assert (tmp_path / "calm.3da").read_text().splitlines()[5] == f"0 {len(anim.frames[0].ids)} 5"


BOX = (-20.0, 20.0, -10.0, 10.0, -5.0, 5.0)


def test_vertical_oblique_wall_is_clipped_to_the_box_exactly():
    # the plane x + y = 15 (normal at 45 deg): meets the box from (5, 10) to (20, -5), full height
    n = np.array([-1.0, -1.0, 0.0])
    p = _wall_rplate([10.0, 5.0, 0.0], n, BOX).reshape(3, 3)
    np.testing.assert_allclose(p[:, 0] + p[:, 1], 15.0, rtol=0, atol=1e-12)
    four = np.vstack([p, p[0] + p[2] - p[1]])
    assert sorted(set(four[:, 2])) == [-5.0, 5.0]
    xy = sorted({(round(a, 9), round(b, 9)) for a, b in four[:, :2]})
    assert xy == [(5.0, 10.0), (20.0, -5.0)]
    assert np.dot(p[1] - p[0], p[2] - p[1]) == pytest.approx(0, abs=1e-9)  # a rectangle


def test_wall_on_a_face_or_outside_the_box():
    p = _wall_rplate([20.0, 0.0, 0.0], [-1.0, 0.0, 0.0], BOX).reshape(3, 3)  # on the face x = x_max
    np.testing.assert_array_equal(p[:, 0], 20.0)
    assert set(p[:, 1]) == {-10.0, 10.0} and set(p[:, 2]) == {-5.0, 5.0}
    p = _wall_rplate([30.0, 0.0, 0.0], [-1.0, 0.0, 0.0], BOX).reshape(3, 3)  # outside: the box's shadow
    np.testing.assert_array_equal(p[:, 0], 30.0)
    assert set(p[:, 1]) == {-10.0, 10.0} and set(p[:, 2]) == {-5.0, 5.0}
    p = _wall_rplate([0.0, 0.0, -5.0], [0.0, 0.0, 1.0], BOX).reshape(3, 3)  # a floor on z_min
    np.testing.assert_array_equal(p[:, 2], -5.0)
    assert set(p[:, 0]) == {-20.0, 20.0} and set(p[:, 1]) == {-10.0, 10.0}


def test_tilted_wall_rectangle_lies_in_the_plane_and_covers_the_cut():
    point, n = np.array([0.0, 0.0, 0.0]), np.array([1.0, 2.0, 3.0]) / math.sqrt(14)
    p = _wall_rplate(point, n, BOX).reshape(3, 3)
    np.testing.assert_allclose((p - point) @ n, 0, atol=1e-9)
    e1, e2 = p[0] - p[1], p[2] - p[1]
    assert np.dot(e1, e2) == pytest.approx(0, abs=1e-9)
    # every point of the plane inside the box lies in the rectangle
    rng = np.random.default_rng(0)
    q = rng.uniform([-20, -10, -5], [20, 10, 5], size=(20000, 3))
    q = q - np.outer((q - point) @ n, n)
    q = q[np.all((q >= [-20, -10, -5]) & (q <= [20, 10, 5]), axis=1)]
    assert len(q) > 1000
    a = (q - p[1]) @ e1 / (e1 @ e1)
    b = (q - p[1]) @ e2 / (e2 @ e2)
    assert a.min() > -1e-9 and a.max() < 1 + 1e-9 and b.min() > -1e-9 and b.max() < 1 + 1e-9
    assert a.max() > 0.95 and b.max() > 0.95 and a.min() < 0.05 and b.min() < 0.05  # and not much larger


# -- reading what others wrote ---------------------------------------------------------------------------
SAMPLE = """\
! animation written by hand
3DA
  -10, 10,  -5   5\t-2 2      # total domain

-8 8 -4 4 -2 2
2
1   LINE  0 0 0   1,1,1
7\trplate  -8 -4 0, 8 -4 0, 8 -4 2   ! a side wall

12  2 , 2
1  -10.0  0.25
2   10.0  -2.5D-1
11 1  0.5 -1 0.1  1.75 0.25 4.0   0 0 0   1 0 0 0
12,2, 1e1,2,3, 1,1,4, 0.1,-0.2,3.0E-2, 0.7071067811865476,0,0,0.7071067811865476
24 1 0
  5 1 1 1 1 1 1 1 1 1 1 1 0 0 0 # trailing comment
"""


def test_hand_written_sample_reads(tmp_path):
    path = tmp_path / "sample.3da"
    path.write_text(SAMPLE)
    a = read_3da(path)
    np.testing.assert_array_equal(a.domain, [-10, 10, -5, 5, -2, 2])
    np.testing.assert_array_equal(a.tank, [-8, 8, -4, 4, -2, 2])
    assert [k for k, _ in a.static] == ["line", "rplate"]
    np.testing.assert_array_equal(a.static[0][1], [0, 0, 0, 1, 1, 1])
    np.testing.assert_array_equal(a.static[1][1], [-8, -4, 0, 8, -4, 0, 8, -4, 2])
    assert len(a.frames) == 2
    f0, f1 = a.frames
    assert (f0.step, f1.step) == (12, 24) and f0.time_s is None
    np.testing.assert_array_equal(f0.wave, [[-10, 0.25], [10, -0.25]])
    np.testing.assert_array_equal(f0.ids, [11, 12])
    np.testing.assert_array_equal(f0.tv, [1, 2])
    np.testing.assert_array_equal(f0.x, [[0.5, -1, 0.1], [10, 2, 3]])
    np.testing.assert_array_equal(f0.abc, [[1.75, 0.25, 4.0], [1, 1, 4]])
    np.testing.assert_array_equal(f0.v, [[0, 0, 0], [0.1, -0.2, 0.03]])
    np.testing.assert_array_equal(f0.q[1], [0.7071067811865476, 0, 0, 0.7071067811865476])
    assert f1.wave.shape == (0, 2) and f1.x.shape == (1, 3)
    np.testing.assert_array_equal(f1.ids, [5])
    np.testing.assert_array_equal(f1.q, [[1, 0, 0, 0]])


def test_header_with_colon_and_crlf_lines(tmp_path):
    path = tmp_path / "w.3da"
    path.write_bytes(b"3DA:\r\n0 1 0 1 0 1\r\n0 1 0 1 0 1\r\n0\r\n")
    a = read_3da(path)
    assert a.static == [] and a.frames == []


def _lines(text):
    return text.splitlines()


# (what, edit of SAMPLE lines, line number in the message, words in the message)
def _truncated(ls):
    return ls[:-1]  # the second frame lacks its particle line


def _wrong_count(ls):
    ls[9] = "12 3 2"  # three particles announced, two given: the next frame header reads as a particle
    return ls


def _extra_particle(ls):
    ls[9] = "12 1 2"  # one announced, two given: the second particle line is read as a frame header
    return ls


def _non_number(ls):
    ls[12] = ls[12].replace("1.75", "1.7x5")
    return ls


def _bad_kind(ls):
    ls[7] = ls[7].replace("rplate", "disk")
    return ls


def _no_header(ls):
    return ls[:1] + ls[2:]


def _bad_static_count(ls):
    ls[5] = "3"  # three static boundaries announced, two given
    return ls


ERRORS = [
    (_truncated, 16, "end of file after 0 of N = 1 particle lines"),
    (_wrong_count, 15, "3 values for particle 3 of N = 3"),
    (_extra_particle, 14, "15 values where a frame header was due (a particle line: more particle lines than"),
    (_non_number, 13, "A = '1.7x5' is not a number"),
    (_bad_kind, 8, "boundary kind 'disk'"),
    (_no_header, 2, "not a 3DA header"),
    (_bad_static_count, 10, "static boundary 3 of NB_static = 3"),
]


@pytest.mark.parametrize("edit,line,words", ERRORS, ids=[e[0].__name__ for e in ERRORS])
def test_errors_name_the_line(tmp_path, edit, line, words):
    path = tmp_path / "bad.3da"
    path.write_text("\n".join(edit(_lines(SAMPLE))) + "\n")
    with pytest.raises(ThreeDAError) as err:
        read_3da(path)
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith(f"{path}, line {line}: "), msg
    assert words in msg and "; expected " in msg, msg


def test_empty_and_non_utf8_files(tmp_path):
    path = tmp_path / "e.3da"
    path.write_text("")
    with pytest.raises(ThreeDAError, match=r"line 1: end of file \(empty file\); expected the header"):
        read_3da(path)
    path.write_bytes(b"3DA:\n0 1 0 1 0 1\n0 1 \xff 1 0 1\n")
    with pytest.raises(ThreeDAError, match=r"line 3: byte 0xff is not UTF-8"):
        read_3da(path)


# -- anything else: an Animation or a ThreeDAError ---------------------------------------------------------
def _read_or_error(path):
    try:
        return read_3da(path)
    except ThreeDAError as err:
        msg = str(err)
        assert "\n" not in msg and re.match(rf"{re.escape(str(path))}, line \d+: .+; expected .+", msg), msg
        return None


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz") / "f.3da"


NOISE = st.one_of(st.characters(), st.sampled_from(list(" ,\t\n#!0123456789.-+eEdD:3DAlinerplatnf")))


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=st.one_of(st.text(NOISE, max_size=300), st.binary(max_size=200)))
def test_random_input_reads_or_raises(scratch, text):
    if isinstance(text, str):
        scratch.write_text(text, encoding="utf-8", errors="surrogatepass")
    else:
        scratch.write_bytes(text)
    _read_or_error(scratch)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_mutated_file_reads_or_raises(scratch, data):
    lines = _lines(SAMPLE)
    text = SAMPLE
    for _ in range(data.draw(st.integers(1, 4))):
        op = data.draw(st.sampled_from(["del_line", "dup_line", "new_line", "del_char", "ins_char", "set_char"]))
        if op.endswith("line"):
            lines = text.split("\n")
            i = data.draw(st.integers(0, len(lines) - 1))
            if op == "del_line":
                del lines[i]
            elif op == "dup_line":
                lines.insert(i, lines[i])
            else:
                lines[i] = data.draw(st.text(NOISE, max_size=40))
            text = "\n".join(lines)
        elif text:
            i = data.draw(st.integers(0, len(text) - 1))
            c = data.draw(NOISE)
            text = {"del_char": text[:i] + text[i + 1:], "ins_char": text[:i] + c + text[i:],
                    "set_char": text[:i] + c + text[i + 1:]}[op]
    scratch.write_text(text, encoding="utf-8", errors="surrogatepass")
    a = _read_or_error(scratch)
    if a is not None:
        assert isinstance(a, Animation) and a.domain.shape == (6,)
