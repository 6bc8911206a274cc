"""The desktop viewer window and the live view, with real rendering under Xvfb (pytest-xvfb starts it).

The 3D view does not render with Qt's offscreen platform, so these tests need an X display: pytest-xvfb
provides one when Xvfb is installed; without a display the module is skipped. Pixels are read from the
render window (Scene.image, the plotter's screenshot), not from QWidget.grab.
"""

import os
import time

import numpy as np
import pytest

if os.environ.get("QT_QPA_PLATFORM", "").startswith("offscreen"):
    os.environ["QT_QPA_PLATFORM"] = "xcb"  # the 3D view needs a real (X) display
if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
    pytest.skip("no display: install Xvfb and pytest-xvfb (or run in a desktop session) for the viewer window tests",
                allow_module_level=True)
pytest.importorskip("pytestqt", reason="pytest-qt is needed for the viewer window tests")
pytest.importorskip("pyvistaqt", reason="pyvistaqt is needed for the viewer window tests")

from PySide6.QtCore import QPoint, Qt  # noqa: E402
from PySide6.QtGui import QColor  # noqa: E402

from ilss.simulation import ResultsReporter, Simulation  # noqa: E402
from shared_cases import pile_scenario, run_to_file  # noqa: E402
from ilss.viewer.data import Animation, StructureMesh  # noqa: E402
from ilss.viewer.live import LiveFollower, start_live_viewer  # noqa: E402
from ilss.viewer.window import ViewerWindow, format_dialog  # noqa: E402

#: matplotlib's Qt toolbar asks Qt for a deprecated attribute (its code, not ours)
pytestmark = pytest.mark.filterwarnings("ignore:Enum value .Qt..ApplicationAttribute.AA_UseHighDpiPixmaps"
                                        ":DeprecationWarning")
#: per channel, what two pixels of "the same colour" may differ by (a 16-bit display rounds to 5-6 bits)
TOL = 10
N_FLOES = 6
HULL_CENTRE = (20.0, 0.0, 1.0)  # top centre of the box hull [m]


def _box(lo, hi) -> StructureMesh:
    """An axis-aligned box (the 'hull') as a closed triangle mesh."""
    v = np.array([[(lo, hi)[c & 1][0], (lo, hi)[c >> 1 & 1][1], (lo, hi)[c >> 2 & 1][2]] for c in range(8)], float)
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return StructureMesh("hull", v, np.array([t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]))


@pytest.fixture(scope="module")
def field() -> Animation:
    """Six flat floes in a row along x, growing from 1 to 3 m across while their speed falls from 2 to 0.2 m/s,
    and a box hull beyond them; 3 frames, a load series for the hull."""
    n, frames = N_FLOES, 3
    diameter = np.linspace(1.0, 3.0, n)
    thickness = np.full(n, 0.4)
    speed = np.linspace(2.0, 0.2, n)
    pos = np.zeros((frames, n, 3))
    pos[:, :, 0] = np.linspace(-15.0, 10.0, n) + 0.3 * np.arange(frames)[:, None]
    q = np.zeros((frames, n, 4))
    q[..., 0] = 1.0
    vel = np.zeros((frames, n, 3))
    vel[..., 0] = speed
    t = np.linspace(0.0, 2.0, 41)
    loads = {"hull": (t, np.column_stack([1e4 * np.sin(t), np.zeros_like(t), np.zeros_like(t)]))}
    return Animation.from_arrays([0.0, 1.0, 2.0], pos, q, vel, (diameter - thickness) / 2, thickness,
                                 domain=(-20.0, 25.0, -8.0, 8.0, -2.0, 2.0), loads=loads,
                                 structures=[_box((18.0, -2.0, -1.0), (22.0, 2.0, 1.0))])


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """A results file of a short run: floes drifting onto a moving pile, 6 frames, load samples every 0.05 s."""
    return run_to_file(_pile_scenario(1.0), tmp_path_factory.mktemp("viewer") / "results.nc")


def _pile_scenario(duration: float):
    return pile_scenario(duration, series_interval_s=0.05)


def _window(qtbot, animation=None, path=None, live=False) -> ViewerWindow:
    win = ViewerWindow(live=live)
    qtbot.addWidget(win)
    win.resize(1100, 700)
    win.show()
    qtbot.waitExposed(win)
    if animation is not None:
        win.set_animation(animation)
    if path is not None:
        win.load(path)
    return win


def _top_view(win: ViewerWindow) -> None:
    win.panel.parallel.setChecked(True)
    win.panel.views["top"].click()


def _pixel(win: ViewerWindow, xy) -> np.ndarray:
    img = win.scene.image()
    return img[int(xy[1]), int(xy[0])].astype(int)


def _floe_pixel(win: ViewerWindow, i: int) -> np.ndarray:
    return _pixel(win, win.scene.floe_display_position(i))


def _hull_pixel(win: ViewerWindow) -> np.ndarray:
    return _pixel(win, win.scene.world_to_display([HULL_CENTRE])[0])


def _close(a, b, tol=TOL) -> bool:
    return bool(np.all(np.abs(np.asarray(a, int) - np.asarray(b, int)) <= tol))


def test_background_colour_changes_a_background_pixel(qtbot, field):
    win = _window(qtbot, field)
    _top_view(win)
    win.panel.background.set_colour(QColor(200, 30, 40))
    assert _close(_pixel(win, (5, 5)), (200, 30, 40))
    win.panel.background.set_colour(QColor(20, 160, 90))
    assert _close(_pixel(win, (5, 5)), (20, 160, 90))
    assert win.scene.settings.background == pytest.approx((20 / 255, 160 / 255, 90 / 255))


def test_constant_colour_makes_floe_pixels_that_colour(qtbot, field):
    win = _window(qtbot, field)
    _top_view(win)
    win.panel.set_colour_by("constant")
    assert win.panel.floe_colour.isEnabled()
    for colour in ((0, 200, 0), (230, 0, 230)):
        win.panel.floe_colour.set_colour(QColor(*colour))
        for i in range(N_FLOES):
            px = _floe_pixel(win, i)
            lit = px.max() / max(colour)  # the same colour, shaded by the lights
            assert 0.3 < lit and _close(px, np.array(colour) * lit, tol=2 * TOL), (i, px, colour)


def test_speed_and_diameter_colourings_differ(qtbot, field):
    """The small floes are the fast ones: red by speed and blue by diameter, the large ones the other way."""
    win = _window(qtbot, field)
    _top_view(win)
    win.panel.set_colour_by("speed")
    by_speed = win.scene.image()
    small_fast, large_slow = _floe_pixel(win, 0), _floe_pixel(win, N_FLOES - 1)
    win.panel.set_colour_by("diameter")
    by_diameter = win.scene.image()
    assert small_fast[0] > small_fast[2] + 50 and large_slow[2] > large_slow[0] + 50
    small, large = _floe_pixel(win, 0), _floe_pixel(win, N_FLOES - 1)
    assert small[2] > small[0] + 50 and large[0] > large[2] + 50
    assert np.abs(by_speed.astype(int) - by_diameter.astype(int)).max(axis=2).astype(bool).sum() > 500


def test_fixed_colour_range(qtbot, field):
    """With a fixed range far above every speed, all floes get the map's low end (blue)."""
    win = _window(qtbot, field)
    _top_view(win)
    assert win.scene.colour_range() == pytest.approx((0.2, 2.0))
    assert (win.panel.range_min.value(), win.panel.range_max.value()) == pytest.approx((0.2, 2.0))
    win.panel.fixed_range.setChecked(True)
    win.panel.range_max.setValue(100.0)
    win.panel.range_min.setValue(50.0)
    assert win.scene.colour_range() == (50.0, 100.0)
    for i in range(N_FLOES):
        px = _floe_pixel(win, i)
        assert px[2] > px[0] + 50, (i, px)
    win.panel.fixed_range.setChecked(False)
    assert win.scene.colour_range() == pytest.approx((0.2, 2.0))


def test_hiding_the_hull_removes_its_pixels(qtbot, field):
    win = _window(qtbot, field)
    _top_view(win)
    win.panel.structure_colour.set_colour(QColor(250, 200, 0))
    shown = _hull_pixel(win)
    assert shown[0] > 150 and shown[1] > 100 and shown[2] < 60, shown
    win.panel.show_structures.setChecked(False)
    assert _close(_hull_pixel(win), _pixel(win, (5, 5)))
    win.panel.show_structures.setChecked(True)
    assert _close(_hull_pixel(win), shown)


def test_transparency_slider_changes_hull_pixels(qtbot, field):
    win = _window(qtbot, field)
    _top_view(win)
    win.panel.background.set_colour(QColor(0, 0, 0))
    opaque = _hull_pixel(win)
    win.panel.transparency.setValue(70)
    assert win.scene.settings.structure_opacity == pytest.approx(0.3)
    faded = _hull_pixel(win)
    assert opaque.sum() > 100 and faded.sum() < 0.6 * opaque.sum(), (opaque, faded)  # towards the black behind
    win.panel.transparency.setValue(0)
    assert _close(_hull_pixel(win), opaque)


def test_speed_slider_changes_the_frame_interval(qtbot, field):
    win = _window(qtbot, field)
    win.panel.speed.setValue(5)
    assert win.playback.interval_ms == 200 == win.playback.timer.interval()
    win.panel.speed.setValue(50)
    assert win.playback.interval_ms == 20
    win.panel.play.click()
    assert win.playback.playing
    qtbot.waitUntil(lambda: win.playback.frame == field.n_frames - 1, timeout=5000)
    qtbot.waitUntil(lambda: not win.playback.playing, timeout=2000)  # stops at the last frame
    win.panel.loop.setChecked(True)
    win.panel.play.click()  # from the first frame again, and round
    seen = set()
    qtbot.waitUntil(lambda: seen.add(win.playback.frame) or (len(seen) == 3 and win.playback.frame == 0), timeout=5000)
    assert win.playback.playing
    win.panel.play.click()
    assert not win.playback.playing


def test_keys_step_and_play(qtbot, field):
    from PySide6.QtWidgets import QApplication

    win = _window(qtbot, field)

    def active():  # with no window manager (Xvfb) activation takes a moment
        win.activateWindow()
        return QApplication.activeWindow() is win

    qtbot.waitUntil(active, timeout=5000)
    qtbot.keyClick(win.plotter, Qt.Key.Key_Right)
    assert win.playback.frame == 1 and win.panel.frame_slider.value() == 1
    qtbot.keyClick(win.plotter, Qt.Key.Key_Left)
    assert win.playback.frame == 0
    qtbot.keyClick(win.plotter, Qt.Key.Key_End)
    assert win.playback.frame == field.n_frames - 1
    qtbot.keyClick(win.plotter, Qt.Key.Key_Space)
    assert win.playback.playing
    qtbot.keyClick(win.plotter, Qt.Key.Key_Space)
    assert not win.playback.playing


def test_clicking_a_floe_reports_its_id(qtbot, field):
    win = _window(qtbot, field)
    _top_view(win)
    win.playback.go_to(1)
    dpr = win.plotter.devicePixelRatioF()
    for i in (0, 3, N_FLOES - 1):
        x, y = win.scene.floe_display_position(i)
        qtbot.mouseClick(win.plotter, Qt.MouseButton.LeftButton, pos=QPoint(round(x / dpr), round(y / dpr)))
        text = win.panel.info.text()
        assert f"floe {i}<" in text, text
        assert f"diameter {field.diameter[i]:.3f} m" in text and f"speed {np.linspace(2.0, 0.2, 6)[i]:.3f}" in text
    qtbot.mouseClick(win.plotter, Qt.MouseButton.LeftButton, pos=QPoint(5, 5))
    assert win.panel.info.text() == "no floe there"
    win.panel.detail.setCurrentText("points")  # the light representations pick the same floes
    assert win.scene.settings.detail == "points"
    x, y = win.scene.floe_display_position(2)
    qtbot.mouseClick(win.plotter, Qt.MouseButton.LeftButton, pos=QPoint(round(x / dpr), round(y / dpr)))
    assert "floe 2<" in win.panel.info.text()
    x, y = win.scene.floe_display_position(0)
    start = QPoint(round(x / dpr), round(y / dpr))
    qtbot.mousePress(win.plotter, Qt.MouseButton.LeftButton, pos=start)
    qtbot.mouseMove(win.plotter, start + QPoint(30, 0))
    qtbot.mouseRelease(win.plotter, Qt.MouseButton.LeftButton, pos=start + QPoint(60, 0))
    assert "floe 2<" in win.panel.info.text()  # a drag turns the camera and picks nothing


def test_results_file_frame_slider_moves_the_plot_cursor(qtbot, results):
    win = _window(qtbot, path=results)
    a = win.animation
    assert "results.nc" in win.windowTitle()
    assert a.n_frames >= 5 and list(a.loads) == ["pile"]
    labels = [win.panel.colour_by.itemText(k) for k in range(win.panel.colour_by.count())]
    assert {"Speed", "Diameter", "Thickness", "Constant"} <= set(labels)
    lines = win.plot.axes.get_lines()
    assert len(lines) == 2  # the pile's load and the cursor
    for k in (3, 1, a.n_frames - 1):
        win.panel.frame_slider.setValue(k)
        assert win.playback.frame == k and win.scene.current_frame == k
        assert win.plot.cursor_time == a.times[k] == win.plot.cursor.get_xdata()[0]
        assert f"t = {a.times[k]:.3f} s" in win.panel.time_label.text()
    win.plot.component.setCurrentText("|F|")
    assert np.all(win.plot.axes.get_lines()[0].get_ydata() >= 0)


def test_hull_colour_offers_the_pressure_only_with_panel_pressures(qtbot, field, results):
    win = _window(qtbot, field)
    assert not win.panel.hull_colour_by.isEnabled()  # no panel pressures in this data
    win.load(results)
    _top_view(win)
    panel = win.panel
    assert panel.hull_colour_by.isEnabled()
    panel.structure_colour.set_colour(QColor(250, 200, 0))
    pile = win.animation.structures[0]
    cap = pile.vertices.mean(axis=0) + win.animation.frame(win.scene.current_frame).structure_offset[0]
    xy = win.scene.world_to_display([cap])[0]  # the top of the pile, where no ice presses
    assert _close(_pixel(win, xy)[2:], [0], tol=60) and _pixel(win, xy)[0] > 150  # yellow
    panel.hull_colour_by.setCurrentIndex(panel.hull_colour_by.findData("peak_pressure"))
    assert win.scene.settings.structure_colour_by == "peak_pressure"
    grey = _pixel(win, xy)
    assert np.ptp(grey) <= 20 and grey.min() > 100, grey  # an unloaded panel: light grey
    panel.show_floes.setChecked(False)
    assert not win.scene.settings.show_floes
    panel.pressure_log.setChecked(True)
    panel.pressure_max.setValue(400.0)
    panel.pressure_fixed.setChecked(True)
    assert win.scene.settings.pressure_scale == "log" and win.scene.pressure_range() == (1.0, 400.0)
    assert panel.follow.isEnabled()
    win.set_animation(field)  # data without pressures: back to one colour
    assert panel.hull_colour_by.currentData() == "constant" and not panel.hull_colour_by.isEnabled()


def test_exports_from_the_window(qtbot, field, tmp_path):
    import imageio.v3 as iio
    import imageio_ffmpeg

    win = _window(qtbot, field)
    shown = win.scene.image().shape
    png = win.export_image(tmp_path / "now.png", (320, 240))
    assert iio.imread(png).shape[:2] == (240, 320)
    assert win.scene.image().shape == shown  # the window's own view is back to its size
    video = win.export_video(tmp_path / "clip.avi", (64, 48), 5, 0, 2, "mjpeg")
    reader = imageio_ffmpeg.read_frames(str(video))
    meta = next(reader)
    assert meta["size"] == (64, 48) and len(list(reader)) == 3


def test_help_shows_the_3da_format(qtbot):
    win = _window(qtbot)
    dlg = format_dialog(win)
    qtbot.addWidget(dlg)
    text = dlg.text.toPlainText()
    assert "3DA:" in text and "i TV x y z A B C u v w Q0 Q1 Q2 Q3" in text
    assert win.windowTitle() == "ILSS-DEM viewer" and [a.text() for a in win.menuBar().actions()] == ["&File", "&Help"]


def test_live_viewer_picks_up_new_frames_of_a_growing_file(qtbot, tmp_path):
    path = tmp_path / "results.nc"
    sim = Simulation(_pile_scenario(1.0))
    rep = ResultsReporter(sim, path)
    sim.reporters.append(rep)
    win = _window(qtbot, live=True)
    follower = LiveFollower(win, path, interval_ms=50)
    follower.start()
    qtbot.waitUntil(lambda: win.animation is not None, timeout=5000)  # open, before the first frame
    assert win.animation.n_frames == 0 and win.panel.time_label.text() == "no frames yet"
    sim.run(0.4)
    rep.file.sync()  # what the writer does every few seconds
    qtbot.waitUntil(lambda: win.animation.n_frames >= 3, timeout=5000)
    assert win.playback.frame == win.animation.n_frames - 1  # following the newest frame
    assert "(live)" in win.windowTitle()
    win.panel.frame_slider.setValue(0)  # the user goes back: no more following
    sim.run(0.2)
    rep.file.sync()
    qtbot.waitUntil(lambda: win.animation.n_frames >= 4, timeout=5000)
    assert win.playback.frame == 0 and win.panel.frame_slider.maximum() == win.animation.n_frames - 1
    lo, hi = win.scene.colour_range()  # grown with each new frame
    newest = win.animation.frame(-1).speed
    assert lo <= newest.min() and newest.max() <= hi
    win.panel.frame_slider.setValue(win.animation.n_frames - 1)  # back on the newest: following again
    sim.run()
    sim.close()
    qtbot.waitUntil(lambda: follower.finished, timeout=5000)
    assert win.animation.n_frames == 6 and win.playback.frame == 5
    assert not follower.timer.isActive() and "(live)" not in win.windowTitle()


def test_live_viewer_process_opens_the_file(results, tmp_path):
    """python -m ilss.viewer.live in its own process, at the lowest priority, logs that it opened the file."""
    log = tmp_path / "viewer.log"
    proc = start_live_viewer(results, log)
    try:
        deadline = time.monotonic() + 90  # at nice 19 it waits for any other work on the machine
        while "the run has finished (complete): 6 frames" not in _text(log) and time.monotonic() < deadline:
            assert proc.poll() is None, _text(log)
            time.sleep(0.2)
        assert "opened" in _text(log) and "the run has finished (complete): 6 frames" in _text(log), _text(log)
        assert os.getpriority(os.PRIO_PROCESS, proc.pid) == 19
    finally:
        proc.terminate()
        proc.wait(10)


def _text(path) -> str:
    return path.read_text() if path.exists() else ""


def test_run_with_view_and_no_display_warns_and_goes_on(monkeypatch, tmp_path, capsys):
    from ilss.cli import main

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    toml = tmp_path / "scenario.toml"
    toml.write_text(_pile_scenario(0.1).to_toml())
    assert main(["run", str(toml), "-o", str(tmp_path / "out"), "-q", "--view"]) == 0
    assert "no live view: no display" in capsys.readouterr().err
    assert (tmp_path / "out" / "results.nc").exists()
