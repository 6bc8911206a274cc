"""The desktop viewer (``ilss view FILE``): a Qt main window with the 3D view, the tool panel and the load plot.

Layout: the :class:`~ilss.viewer.panel.ToolPanel` on the left; on the right the 3D view (a pyvistaqt
``QtInteractor`` drawn by a :class:`~ilss.viewer.scene.Scene`) above the
:class:`~ilss.viewer.plot_pane.LoadPlot`. A :class:`~ilss.viewer.playback.Playback` holds the current frame;
everything that shows the frame (the scene, the frame slider, the time label, the plot cursor) follows its
``frame_changed`` signal. A left click without drag on the 3D view picks the floe under the mouse.
"""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
from PySide6.QtCore import QEvent, QObject, QPoint, Qt
from PySide6.QtGui import QAction, QFont, QKeySequence
from PySide6.QtWidgets import (QApplication, QDialog, QDialogButtonBox, QFileDialog, QMainWindow, QMessageBox,
                               QPlainTextEdit, QProgressDialog, QScrollArea, QSplitter, QStyle, QVBoxLayout)
from pyvistaqt import QtInteractor

from .. import __version__
from .data import Animation
from .export_dialogs import ImageDialog, VideoDialog
from .panel import ToolPanel
from .playback import Playback
from .plot_pane import LoadPlot
from .scene import Scene, ViewSettings

#: a press and release closer than this [logical px] is a click (pick), farther a drag (camera)
CLICK_SLOP_PX = 4
#: quantities that change from frame to frame (a growing file extends their colour range frame by frame)
PER_FRAME = ("speed", "force")
OPEN_FILTER = "Results or 3DA animation (*.nc ANIMATION* *.3da *.txt *.dat);;Results (*.nc);;All files (*)"


class _ClickPicker(QObject):
    """Event filter on the 3D view: a left click without drag calls ``pick(x, y)`` (logical px, top-left)."""

    def __init__(self, pick, parent: QObject) -> None:
        super().__init__(parent)
        self._pick = pick
        self._down: QPoint | None = None

    def eventFilter(self, obj, ev) -> bool:  # Qt's name
        if ev.type() == QEvent.Type.MouseButtonPress and ev.button() == Qt.MouseButton.LeftButton:
            self._down = ev.position().toPoint()
        elif ev.type() == QEvent.Type.MouseButtonRelease and ev.button() == Qt.MouseButton.LeftButton:
            up = ev.position().toPoint()
            if self._down is not None and (up - self._down).manhattanLength() <= CLICK_SLOP_PX:
                self._pick(up.x(), up.y())
            self._down = None
        return False  # the interactor still sees every event (rotate, zoom, pan)


class ViewerWindow(QMainWindow):
    """The viewer window; ``load(path)`` or ``set_animation(animation)`` shows a run (once the window is shown:
    the camera frames the scene for the 3D view's size)."""

    def __init__(self, live: bool = False, settings: ViewSettings | None = None) -> None:
        """live: the file shown will still grow (see :mod:`ilss.viewer.live`); settings: the starting look."""
        super().__init__()
        self.animation: Animation | None = None
        self.scene: Scene | None = None
        self.live = live
        self._live_range: tuple[str, float, float] | None = None  # quantity, lo, hi over the frames seen live
        self._default_size()
        self.plotter = QtInteractor(self, off_screen=False, auto_update=False)
        self.panel = ToolPanel(settings or ViewSettings())
        self.plot = LoadPlot()
        self.playback = Playback(live=live, parent=self)
        self._layout()
        self._menus()
        self._connect()
        self._picker = _ClickPicker(self.pick_at, self)
        self.plotter.installEventFilter(self._picker)
        self.update_title()

    # -- building --------------------------------------------------------------------------------
    def _default_size(self) -> None:
        """1400 x 900, or 90 % of a smaller screen."""
        screen = QApplication.primaryScreen()
        avail = screen.availableGeometry() if screen is not None else None
        w, h = 1400, 900
        if avail is not None:
            w, h = min(w, int(0.9 * avail.width())), min(h, int(0.9 * avail.height()))
        self.resize(w, h)

    def _layout(self) -> None:
        scroll = QScrollArea()
        scroll.setWidget(self.panel)
        scroll.setWidgetResizable(True)
        scroll.setMinimumWidth(self.panel.minimumSizeHint().width() + 24)
        right = QSplitter(Qt.Orientation.Vertical)
        right.addWidget(self.plotter)
        right.addWidget(self.plot)
        right.setStretchFactor(0, 3)
        right.setStretchFactor(1, 1)
        right.setSizes([640, 220])
        main = QSplitter(Qt.Orientation.Horizontal)
        main.addWidget(scroll)
        main.addWidget(right)
        main.setStretchFactor(1, 1)
        main.setSizes([340, 1060])
        self.setCentralWidget(main)
        self.statusBar().showMessage("open a results file or 3DA animation (File > Open)")

    def _action(self, menu, text: str, slot, shortcut=None) -> QAction:
        """An action in menu (None: a window-wide shortcut only) that calls slot."""
        act = QAction(text, self)
        if shortcut is not None:
            act.setShortcut(QKeySequence(shortcut))
        act.triggered.connect(slot)
        if menu is not None:
            menu.addAction(act)
        else:
            self.addAction(act)  # a window-wide shortcut without a menu entry
        return act

    def _menus(self) -> None:
        bar = self.menuBar()
        f = bar.addMenu("&File")
        self._action(f, "&Open...", self._open_dialog, QKeySequence.StandardKey.Open)
        self._action(f, "Export &image...", self._export_image_dialog, "Ctrl+E")
        self._action(f, "Export &video...", self._export_video_dialog, "Ctrl+Shift+E")
        f.addSeparator()
        self._action(f, "&Quit", self.close, QKeySequence.StandardKey.Quit)
        h = bar.addMenu("&Help")
        self._action(h, "&About ILSS-DEM viewer", self._about)
        self._action(h, "&3DA format", self._threeda_help)
        self._action(None, "play / pause", self.playback.toggle, Qt.Key.Key_Space)
        self._action(None, "step back", lambda: self.playback.step(-1), Qt.Key.Key_Left)
        self._action(None, "step forward", lambda: self.playback.step(1), Qt.Key.Key_Right)
        self._action(None, "first frame", lambda: self.playback.go_to(0), Qt.Key.Key_Home)
        self._action(None, "last frame", lambda: self.playback.go_to(self.playback.n_frames - 1), Qt.Key.Key_End)

    def _connect(self) -> None:
        p = self.panel
        p.settings_changed.connect(self._apply_settings)
        p.play.clicked.connect(self.playback.toggle)
        p.back.clicked.connect(lambda: self.playback.step(-1))
        p.forward.clicked.connect(lambda: self.playback.step(1))
        p.frame_slider.valueChanged.connect(self.playback.go_to)
        p.speed.valueChanged.connect(self.playback.set_fps)
        p.loop.toggled.connect(self.playback.set_loop)
        for name, button in p.views.items():
            button.clicked.connect(lambda _=False, name=name: self.set_view(name))
        p.parallel.toggled.connect(self._parallel_toggled)
        self.playback.frame_changed.connect(self.show_frame)
        self.playback.playing_changed.connect(self._playing_changed)

    # -- the run shown ----------------------------------------------------------------------------
    def load(self, path) -> None:
        """Open a results file or 3DA ANIMATION file and show it (errors go to the caller)."""
        self.set_animation(Animation.open(path))

    def set_animation(self, animation: Animation) -> None:
        """Show this animation from its first frame (the newest when live)."""
        self.playback.pause()
        self.plotter.clear()
        self.animation = animation
        self._live_range = None
        self.panel.set_quantities(animation.quantities())
        self.panel.set_pressure_available(animation.has_pressure)
        self.panel.set_follow_available(bool(animation.structures))
        self.scene = Scene(self.plotter, animation, self.view_settings())
        self.scene.set_parallel_projection(self.panel.parallel.isChecked())
        self.panel.set_data_range(*self.scene.colour_range())
        self.playback.set_frame_count(0)
        self.frames_changed()
        self.show_frame(self.playback.frame)
        self.update_title()
        a = animation
        what = f"{a.n_floes} floes, {a.n_frames} frames" + "".join(
            f", structure {s.name}" for s in a.structures)
        self.statusBar().showMessage(f"{a.path.name if a.path else 'animation'}: {what}")

    def frames_changed(self) -> None:
        """The animation has a new number of frames (or new load samples): update the slider, the plot and,
        when following the newest frame, the view."""
        a = self.animation
        slider = self.panel.frame_slider
        slider.blockSignals(True)
        slider.setRange(0, max(a.n_frames - 1, 0))
        slider.blockSignals(False)
        before = self.playback.frame
        self.playback.set_frame_count(a.n_frames)
        if self.scene is not None and self.scene.current_frame is not None:
            self._grow_live_range()
            self.panel.set_pressure_available(a.has_pressure)
            self.scene.apply(self.view_settings())  # the data's range may have grown
            self.panel.set_data_range(*self.scene.colour_range())
        if self.playback.frame == before:
            self._show_time(before)
        self.plot.set_loads(a.loads)
        self.plot.setVisible(self.plot.has_loads)

    def show_frame(self, k: int) -> None:
        """Draw frame k and move the frame slider, the time label and the plot cursor to it."""
        if self.scene is None or not self.animation.n_frames:
            return
        self.scene.show_frame(k)
        slider = self.panel.frame_slider
        slider.blockSignals(True)
        slider.setValue(k)
        slider.blockSignals(False)
        self._show_time(k)

    def _show_time(self, k: int) -> None:
        a = self.animation
        if not a.n_frames:
            self.panel.time_label.setText("no frames yet")
            return
        t = float(a.times[k])
        when = f"t = {t:.3f} s" if a.time_unit == "s" else f"{a.time_unit} {t:.0f}"
        self.panel.time_label.setText(f"{when}, frame {k + 1} / {a.n_frames}")
        self.plot.set_cursor(t)

    def view_settings(self) -> ViewSettings:
        """The panel's settings; live, with the colour range of a per-frame quantity grown frame by frame (so
        that a new frame costs one frame's read, not a pass over the run)."""
        s = self.panel.settings()
        if not self.live or s.colour_range is not None or s.colour_by not in PER_FRAME or not self.animation.n_frames:
            return s
        if self._live_range is None or self._live_range[0] != s.colour_by:
            self._live_range = (s.colour_by, *self.animation.quantity_range(s.colour_by))
        return replace(s, colour_range=self._live_range[1:])

    def _grow_live_range(self) -> None:
        """Take the newest frame's values into the live colour range."""
        if self._live_range is None or not self.live:
            return
        q, lo, hi = self._live_range
        v = self.animation.values(self.animation.frame(-1), q)
        v = v[np.isfinite(v)]
        if len(v):
            self._live_range = (q, min(lo, float(v.min())), max(hi, float(v.max())))

    def _apply_settings(self) -> None:
        if self.scene is None:
            return
        try:
            self.scene.apply(self.view_settings())
        except ValueError as err:
            self.statusBar().showMessage(str(err))
            return
        self.panel.set_data_range(*self.scene.colour_range())

    def set_view(self, preset: str) -> None:
        """Camera preset: 'reset', 'top', 'side' or 'bow' (see Scene.set_view)."""
        if self.scene is not None:
            self.scene.set_view(preset)

    def _parallel_toggled(self, on: bool) -> None:
        if self.scene is not None:
            self.scene.set_parallel_projection(on)

    def _playing_changed(self, playing: bool) -> None:
        icon = QStyle.StandardPixmap.SP_MediaPause if playing else QStyle.StandardPixmap.SP_MediaPlay
        self.panel.play.setIcon(self.style().standardIcon(icon))

    def set_live(self, live: bool) -> None:
        """Whether the file shown still grows (playing then waits for new frames at its end)."""
        self.live = self.playback.live = live
        self.playback.follow_newest = live
        self.update_title()

    def update_title(self) -> None:
        """The window title: the file's name, '(live)' while it grows."""
        name = self.animation.path.name if self.animation is not None and self.animation.path else None
        live = " (live)" if self.live else ""
        self.setWindowTitle(f"{name}{live} - ILSS-DEM viewer" if name else "ILSS-DEM viewer")

    # -- picking ------------------------------------------------------------------------------------
    def pick_at(self, x: float, y: float) -> int | None:
        """Pick the floe at widget point (x, y) [logical px, top-left origin]; show it in the info label."""
        if self.scene is None or self.scene.current_frame is None:
            return None
        dpr = self.plotter.devicePixelRatioF()
        i = self.scene.pick_floe(x * dpr, y * dpr)
        self.panel.info.setText("no floe there" if i is None else floe_text(self.scene.floe_info(i)))
        return i

    # -- dialogs ------------------------------------------------------------------------------------
    def _error(self, title: str, err: Exception) -> None:
        QMessageBox.critical(self, title, str(err))

    def _open_dialog(self) -> None:
        start = str(self.animation.path.parent) if self.animation is not None and self.animation.path else ""
        path, _ = QFileDialog.getOpenFileName(self, "Open results or 3DA animation", start, OPEN_FILTER)
        if path:
            try:
                self.load(path)
                self.set_live(False)
            except Exception as err:  # any unreadable file: tell the user, keep the window
                self._error("Cannot open the file", err)

    def _view_size(self) -> tuple[int, int]:
        w, h = self.plotter.ren_win.GetSize()
        return int(w), int(h)

    def _export_image_dialog(self) -> None:
        if self.scene is None:
            return
        dlg = ImageDialog(self._view_size(), self)
        if dlg.exec() != QDialog.DialogCode.Accepted:
            return
        try:
            choice = dlg.choice()
            if choice.times is None:
                name = f"frame_{self.playback.frame:05d}.{choice.fmt}"
                path, _ = QFileDialog.getSaveFileName(self, "Save image", name,
                                                      f"{choice.fmt.upper()} image (*.{choice.fmt})")
                if path:
                    self.export_image(Path(path).with_suffix(f".{choice.fmt}"), choice.size)
            else:
                folder = QFileDialog.getExistingDirectory(self, "Folder for the images")
                if folder:
                    self.export_images(folder, choice.times, choice.size, choice.fmt)
        except (ValueError, OSError) as err:
            self._error("Export image", err)

    def _export_video_dialog(self) -> None:
        if self.scene is None:
            return
        dlg = VideoDialog(self._view_size(), self.animation.n_frames, round(self.playback.fps), self)
        if dlg.exec() != QDialog.DialogCode.Accepted:
            return
        c = dlg.choice()
        path, _ = QFileDialog.getSaveFileName(self, "Save video", f"animation{c.suffix}", f"video (*{c.suffix})")
        if not path:
            return
        try:
            self.export_video(Path(path).with_suffix(c.suffix), c.size, c.fps, c.first, c.last, c.codec)
        except (ValueError, OSError) as err:
            self._error("Export video", err)

    def export_image(self, path, size: tuple[int, int] | None = None) -> Path:
        """The current view (camera and frame as shown) as an image file (PNG or BMP by the suffix)."""
        import imageio.v3 as iio

        iio.imwrite(path, self.scene.image(size))
        self.statusBar().showMessage(f"wrote {path}")
        return Path(path)

    def export_images(self, folder, times, size, fmt: str) -> list[Path]:
        """Images of the frames nearest ``times`` [s], seen as the view is now, into folder."""
        from .export import export_images

        with _Progress(self, "Writing images", len(times)) as progress:
            paths = export_images(self.animation, folder, times=times, size=size, fmt=fmt,
                                  settings=self.scene.settings, camera=self.plotter.camera,
                                  followed=self.scene.followed, progress=progress)
        self.statusBar().showMessage(f"wrote {len(paths)} images to {folder}")
        return paths

    def export_video(self, path, size, fps, first, last, codec) -> Path:
        """A video of frames first..last, seen as the view is now."""
        from .export import export_video

        with _Progress(self, "Writing video", last - first + 1) as progress:
            out = export_video(self.animation, path, size=size, fps=fps, first=first, last=last, codec=codec,
                               settings=self.scene.settings, camera=self.plotter.camera,
                               followed=self.scene.followed, progress=progress)
        self.statusBar().showMessage(f"wrote {out}")
        return out

    def _about(self) -> None:
        QMessageBox.about(self, "About the ILSS-DEM viewer",
                          f"<b>ILSS-DEM viewer</b> {__version__}<br>Ice loads on ships and offshore structures "
                          "with dilated-disk DEM floes.<br>Open-source software under the MIT licence.<br><br>"
                          "Mouse: drag to rotate, right drag or wheel to zoom, shift or middle drag to pan, "
                          "click a floe to see it.<br>Keys: Space play/pause, Left/Right step, Home/End first/last "
                          "frame.")

    def _threeda_help(self) -> None:
        format_dialog(self).exec()

    def closeEvent(self, ev) -> None:  # Qt's name
        self.playback.pause()
        self.plotter.close()
        super().closeEvent(ev)


class _Progress:
    """A modal progress dialog as a context manager; calling it with (done, total) moves it on."""

    def __init__(self, parent, title: str, total: int) -> None:
        self._dlg = QProgressDialog(title, None, 0, max(total, 1), parent)
        self._dlg.setWindowModality(Qt.WindowModality.WindowModal)
        self._dlg.setMinimumDuration(500)

    def __enter__(self):
        QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
        return self

    def __call__(self, done: int, total: int) -> None:
        self._dlg.setValue(done)
        QApplication.processEvents()

    def __exit__(self, *exc) -> None:
        self._dlg.close()
        QApplication.restoreOverrideCursor()


def format_dialog(parent) -> QDialog:
    """Help > 3DA format: the description of the 3DA animation text format (ilss.io.threeda)."""
    from ..io import threeda

    dlg = QDialog(parent)
    dlg.setWindowTitle("The 3DA animation format")
    dlg.text = QPlainTextEdit(threeda.__doc__.strip())
    dlg.text.setReadOnly(True)
    dlg.text.setFont(QFont("monospace"))
    dlg.text.setLineWrapMode(QPlainTextEdit.LineWrapMode.NoWrap)
    buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
    buttons.rejected.connect(dlg.reject)
    lay = QVBoxLayout(dlg)
    lay.addWidget(dlg.text)
    lay.addWidget(buttons)
    dlg.resize(820, 600)
    return dlg


def floe_text(info: dict) -> str:
    """The picked floe as the info label's text (from Scene.floe_info)."""
    v = info["velocity_m_s"]
    lines = [f"<b>floe {info['id']}</b>",
             f"diameter {info['diameter_m']:.3f} m, thickness {info['thickness_m']:.3f} m",
             f"velocity ({v[0]:.3f}, {v[1]:.3f}, {v[2]:.3f}) m/s, speed {info['speed_m_s']:.3f} m/s"]
    if info["force_N"] is None:
        lines.append("contact force: not in this file")
    else:
        f = info["force_N"]
        lines.append(f"contact force ({f[0]:.4g}, {f[1]:.4g}, {f[2]:.4g}) N, |F| {info['force_magnitude_N']:.4g} N")
    if info["cluster"] is not None:
        lines.append(f"cluster {info['cluster']}")
    return "<br>".join(lines)


def main(path=None) -> int:
    """Open the viewer window on path (results file or 3DA ANIMATION) and run until it is closed; a file that
    cannot be read raises before any window opens."""
    animation = None if path is None else Animation.open(path)
    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setApplicationName("ILSS-DEM viewer")
    win = ViewerWindow()
    win.show()
    app.processEvents()  # lay the window out, so that the camera frames the scene for the view's size
    if animation is not None:
        win.set_animation(animation)
    return app.exec()
