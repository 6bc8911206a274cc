"""The window's left tool panel: background, floe colours, shapes (the hull's colour or its ice pressure),
playback, camera and the picked floe.

:class:`ToolPanel` holds the widgets and turns their state into a :class:`~ilss.viewer.scene.ViewSettings`
(:meth:`ToolPanel.settings`); it emits :attr:`ToolPanel.settings_changed` whenever one of them changes.
The playback and camera widgets are attributes the window connects to its :class:`Playback` and scene.
"""

from __future__ import annotations

import dataclasses

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QColor, QIcon, QPixmap
from PySide6.QtWidgets import (QCheckBox, QColorDialog, QComboBox, QDoubleSpinBox, QFormLayout, QGridLayout,
                               QGroupBox, QHBoxLayout, QLabel, QPushButton, QSlider, QStyle, QToolButton,
                               QVBoxLayout, QWidget)

from .glyphs import DETAILS
from .playback import DEFAULT_FPS, MAX_FPS, MIN_FPS

#: colour-by choices: label -> ViewSettings.colour_by ('force' and 'cluster' only when the data has them)
COLOUR_BY = {"Speed": "speed", "Diameter": "diameter", "Thickness": "thickness", "Contact force": "force",
             "Cluster id": "cluster", "Constant": "constant"}
#: hull colour choices: label -> ViewSettings.structure_colour_by (the pressures only when the data has them)
HULL_COLOUR_BY = {"One colour": "constant", "Ice pressure": "pressure", "Peak ice pressure": "peak_pressure"}
#: colours offered in the colour dialog's custom slots: sea, ice, hull, steel, night sky, white
CUSTOM_COLOURS = ("#1f4e79", "#e8f1f8", "#b22222", "#7f8c8d", "#101820", "#ffffff")


def _qcolour(rgb) -> QColor:
    """A ViewSettings colour, (r, g, b) floats in 0..1, as a QColor."""
    return QColor.fromRgbF(*(float(c) for c in rgb[:3]))


def _rgb(colour: QColor) -> tuple[float, float, float]:
    """A QColor as a ViewSettings colour, (r, g, b) floats in 0..1."""
    return colour.redF(), colour.greenF(), colour.blueF()


class ColourButton(QPushButton):
    """A button showing a colour swatch; a click opens Qt's colour dialog (with custom colours)."""

    colour_changed = Signal(QColor)

    def __init__(self, colour, title: str, parent: QWidget | None = None) -> None:
        """colour: the starting colour, (r, g, b) in 0..1; title: the colour dialog's title."""
        super().__init__(parent)
        self._title = title
        self._colour = _qcolour(colour)
        self.setToolTip(f"choose the {title.lower()}")
        self.clicked.connect(self._choose)
        self._paint()

    @property
    def rgb(self) -> tuple[float, float, float]:
        """The colour as (r, g, b) floats in 0..1."""
        return _rgb(self._colour)

    def set_colour(self, colour) -> None:
        """Take a QColor, anything QColor reads ('#rrggbb', a name) or (r, g, b) floats in 0..1; emits
        colour_changed when the colour differs."""
        colour = _qcolour(colour) if isinstance(colour, tuple | list) else QColor(colour)
        if colour.isValid() and colour != self._colour:
            self._colour = colour
            self._paint()
            self.colour_changed.emit(QColor(colour))

    def _paint(self) -> None:
        swatch = QPixmap(28, 14)
        swatch.fill(self._colour)
        self.setIcon(QIcon(swatch))
        self.setText(self._colour.name())

    def _choose(self) -> None:
        chosen = QColorDialog.getColor(self._colour, self, self._title,
                                       QColorDialog.ColorDialogOption.DontUseNativeDialog)
        if chosen.isValid():
            self.set_colour(chosen)


class ToolPanel(QWidget):
    """The tool panel; ``settings(base)`` is the view the widgets ask for."""

    settings_changed = Signal()

    def __init__(self, settings, parent: QWidget | None = None) -> None:
        """settings: the ViewSettings the widgets start from."""
        super().__init__(parent)
        self._base = settings
        for k, c in enumerate(CUSTOM_COLOURS):
            QColorDialog.setCustomColor(k, QColor(c))
        lay = QVBoxLayout(self)
        lay.setContentsMargins(6, 6, 6, 6)
        for box in (self._display_box(settings), self._floe_box(settings), self._shape_box(settings),
                    self._time_box(), self._camera_box(settings), self._info_box()):
            lay.addWidget(box)
        lay.addStretch(1)

    # -- the sections -------------------------------------------------------------------
    def _display_box(self, s) -> QGroupBox:
        box = QGroupBox("Display")
        form = QFormLayout(box)
        self.background = ColourButton(s.background, "Background colour")
        self.background.colour_changed.connect(self.settings_changed)
        form.addRow("Background", self.background)
        return box

    def _floe_box(self, s) -> QGroupBox:
        box = QGroupBox("Floe colour")
        form = QFormLayout(box)
        self.colour_by = QComboBox()
        self.colour_by.setToolTip("the quantity the floes are coloured by (blue = low, red = high)")
        self.colour_by.currentIndexChanged.connect(self._colour_by_changed)
        form.addRow("Colour by", self.colour_by)
        self.floe_colour = ColourButton(s.floe_colour, "Constant floe colour")
        self.floe_colour.colour_changed.connect(self.settings_changed)
        form.addRow("Constant", self.floe_colour)
        self.colour_bar = QCheckBox("colour bar")
        self.colour_bar.setChecked(s.show_colour_bar)
        self.colour_bar.toggled.connect(self.settings_changed)
        form.addRow(self.colour_bar)
        self.fixed_range = QCheckBox("fixed range")
        self.fixed_range.setToolTip("off: the colour range is the data's min..max")
        self.fixed_range.toggled.connect(self._fixed_toggled)
        self.range_min, self.range_max = QDoubleSpinBox(), QDoubleSpinBox()
        row = QHBoxLayout()
        for spin in (self.range_min, self.range_max):
            spin.setRange(-1e12, 1e12)
            spin.setDecimals(3)
            spin.setMaximumWidth(120)  # the size hint would make room for 1e12
            spin.setEnabled(False)
            spin.valueChanged.connect(self._range_edited)
            row.addWidget(spin)
        form.addRow(self.fixed_range)
        form.addRow("Range", row)
        self.set_quantities(["speed", "diameter", "thickness"], s.colour_by)
        return box

    def _shape_box(self, s) -> QGroupBox:
        box = QGroupBox("Shape")
        grid = QGridLayout(box)
        self.show_structures = QCheckBox("hull / structures")
        self.show_structures.setChecked(s.show_structures)
        self.structure_colour = ColourButton(s.structure_colour, "Hull colour")
        self.hull_colour_by = QComboBox()
        for label, key in HULL_COLOUR_BY.items():
            self.hull_colour_by.addItem(label, key)
        self.hull_colour_by.setCurrentIndex(max(self.hull_colour_by.findData(s.structure_colour_by), 0))
        self.hull_colour_by.setToolTip("the hull in one colour, or each panel by the ice pressure on it (the mean "
                                       "over the load interval at the frame) or by its largest value so far; "
                                       "panels without ice are light grey")
        self.hull_colour_by.currentIndexChanged.connect(self.settings_changed)
        self.pressure_log = QCheckBox("log scale")
        self.pressure_log.setChecked(s.pressure_scale == "log")
        self.pressure_fixed = QCheckBox("fixed [kPa]")
        self.pressure_fixed.setToolTip("off: 0 (log: two decades below) to the 99th percentile of the loaded panels'"
                                       " pressures, or of their peaks")
        self.pressure_min, self.pressure_max = QDoubleSpinBox(), QDoubleSpinBox()
        for spin, value in ((self.pressure_min, 1.0), (self.pressure_max, 1000.0)):
            spin.setRange(0.0, 1e7)
            spin.setDecimals(1)
            spin.setValue(value)
            spin.setMaximumWidth(90)
            spin.setEnabled(False)
            spin.valueChanged.connect(self._pressure_edited)
        self.pressure_fixed.toggled.connect(self._pressure_fixed_toggled)
        self.pressure_log.toggled.connect(self.settings_changed)
        self.show_floes = QCheckBox("floes")
        self.show_floes.setChecked(s.show_floes)
        self.show_floes.setToolTip("off: the hull's pressures unhidden by the ice")
        self.show_boundaries = QCheckBox("static boundaries")
        self.show_boundaries.setChecked(s.show_boundaries)
        self.boundary_colour = ColourButton(s.boundary_colour, "Boundary colour")
        self.transparency = QSlider(Qt.Orientation.Horizontal)
        self.transparency.setRange(0, 100)
        self.transparency.setValue(round(100 * (1 - s.structure_opacity)))
        self.transparency.setToolTip("transparency of the hull and structures [%]")
        self._transparency_label = QLabel()
        self.detail = QComboBox()
        self.detail.addItems(list(DETAILS))
        self.detail.setCurrentText(s.detail)
        self.detail.setToolTip("floes as rounded disks (full), flat 8-sided disks (light) or points; auto: "
                               "lighter for big fields")
        self.detail.currentIndexChanged.connect(self.settings_changed)
        for w in (self.show_structures, self.show_boundaries, self.show_floes):
            w.toggled.connect(self.settings_changed)
        for w in (self.structure_colour, self.boundary_colour):
            w.colour_changed.connect(self.settings_changed)
        self.transparency.valueChanged.connect(self._transparency_moved)
        grid.addWidget(self.show_structures, 0, 0)
        grid.addWidget(self.structure_colour, 0, 1)
        grid.addWidget(QLabel("Hull colour"), 1, 0)
        grid.addWidget(self.hull_colour_by, 1, 1)
        grid.addWidget(self.pressure_log, 2, 0)
        grid.addWidget(self.pressure_fixed, 2, 1)
        pressure_range = QHBoxLayout()
        pressure_range.addWidget(self.pressure_min)
        pressure_range.addWidget(self.pressure_max)
        grid.addLayout(pressure_range, 3, 0, 1, 2)
        grid.addWidget(self.show_boundaries, 4, 0)
        grid.addWidget(self.boundary_colour, 4, 1)
        grid.addWidget(self.show_floes, 5, 0)
        grid.addWidget(QLabel("Transparency"), 6, 0)
        grid.addWidget(self._transparency_label, 6, 1)
        grid.addWidget(self.transparency, 7, 0, 1, 2)
        grid.addWidget(QLabel("Floe detail"), 8, 0)
        grid.addWidget(self.detail, 8, 1)
        self._transparency_moved(self.transparency.value(), emit=False)
        return box

    def _time_box(self) -> QGroupBox:
        box = QGroupBox("Timestep")
        grid = QGridLayout(box)
        style = self.style()
        self.back = self._tool(style.standardIcon(QStyle.StandardPixmap.SP_MediaSeekBackward), "step back (Left)")
        self.play = self._tool(style.standardIcon(QStyle.StandardPixmap.SP_MediaPlay), "play / pause (Space)")
        self.forward = self._tool(style.standardIcon(QStyle.StandardPixmap.SP_MediaSeekForward),
                                  "step forward (Right)")
        self.loop = QCheckBox("loop")
        self.loop.setToolTip("play again from the first frame after the last")
        buttons = QHBoxLayout()
        for b in (self.back, self.play, self.forward):
            buttons.addWidget(b)
        buttons.addStretch(1)
        buttons.addWidget(self.loop)
        self.frame_slider = QSlider(Qt.Orientation.Horizontal)
        self.frame_slider.setRange(0, 0)
        self.frame_slider.setToolTip("frame")
        self.time_label = QLabel("no frames")
        self.speed = QSlider(Qt.Orientation.Horizontal)
        self.speed.setRange(MIN_FPS, MAX_FPS)
        self.speed.setValue(DEFAULT_FPS)
        self.speed.setToolTip("playback speed [frames per second]")
        self.speed_label = QLabel()
        self.speed.valueChanged.connect(lambda v: self.speed_label.setText(f"{v} frames/s"))
        self.speed_label.setText(f"{DEFAULT_FPS} frames/s")
        grid.addLayout(buttons, 0, 0, 1, 2)
        grid.addWidget(self.frame_slider, 1, 0, 1, 2)
        grid.addWidget(self.time_label, 2, 0, 1, 2)
        grid.addWidget(QLabel("Speed"), 3, 0)
        grid.addWidget(self.speed_label, 3, 1)
        grid.addWidget(self.speed, 4, 0, 1, 2)
        return box

    def _camera_box(self, s) -> QGroupBox:
        box = QGroupBox("Camera")
        grid = QGridLayout(box)
        self.views = {}
        for k, (name, tip) in enumerate([("reset", "fit everything, oblique"), ("top", "from above"),
                                         ("side", "from the side (-y)"), ("bow", "from ahead of the bow (+x)")]):
            b = QPushButton(name.capitalize())
            b.setToolTip(f"view {tip}")
            self.views[name] = b
            grid.addWidget(b, k // 2, k % 2)
        self.parallel = QCheckBox("parallel projection")
        self.parallel.setToolTip("off: perspective")
        grid.addWidget(self.parallel, 2, 0, 1, 2)
        self.follow = QCheckBox("follow the hull")
        self.follow.setChecked(s.follow_structures)
        self.follow.setToolTip("frame the hull and structures, not the domain, and move with them")
        self.follow.toggled.connect(self.settings_changed)
        grid.addWidget(self.follow, 3, 0, 1, 2)
        grid.addWidget(QLabel("drag: rotate, right drag / wheel: zoom,\nshift or middle drag: pan"), 4, 0, 1, 2)
        return box

    def _info_box(self) -> QGroupBox:
        box = QGroupBox("Selected floe")
        lay = QVBoxLayout(box)
        self.info = QLabel("click a floe to see it")
        self.info.setWordWrap(True)
        self.info.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        lay.addWidget(self.info)
        return box

    @staticmethod
    def _tool(icon, tip: str) -> QToolButton:
        b = QToolButton()
        b.setIcon(icon)
        b.setToolTip(tip)
        b.setAutoRaise(True)
        return b

    # -- reacting -----------------------------------------------------------------------
    def set_quantities(self, quantities, current: str | None = None) -> None:
        """Offer the quantities the data has (plus Constant); keep or set the current choice."""
        current = current or self.colour_by.currentData() or "speed"
        self.colour_by.blockSignals(True)
        self.colour_by.clear()
        for label, key in COLOUR_BY.items():
            if key in quantities or key == "constant":
                self.colour_by.addItem(label, key)
        k = self.colour_by.findData(current)
        self.colour_by.setCurrentIndex(max(k, 0))
        self.colour_by.blockSignals(False)
        self.floe_colour.setEnabled(self.colour_by.currentData() == "constant")

    def set_pressure_available(self, available: bool) -> None:
        """Offer the hull's pressure colours only when the data has panel pressures (else one colour)."""
        self.hull_colour_by.blockSignals(True)
        if not available:
            self.hull_colour_by.setCurrentIndex(self.hull_colour_by.findData("constant"))
        for w in (self.hull_colour_by, self.pressure_log, self.pressure_fixed):
            w.setEnabled(available)
        self.hull_colour_by.blockSignals(False)

    def set_follow_available(self, available: bool) -> None:
        """Offer to follow the structures only when the data has some."""
        self.follow.blockSignals(True)
        if not available:
            self.follow.setChecked(False)
        self.follow.setEnabled(available)
        self.follow.blockSignals(False)

    def _pressure_edited(self) -> None:
        if self.pressure_fixed.isChecked():
            self.settings_changed.emit()

    def _pressure_fixed_toggled(self, fixed: bool) -> None:
        self.pressure_min.setEnabled(fixed)
        self.pressure_max.setEnabled(fixed)
        self.settings_changed.emit()

    def set_colour_by(self, key: str) -> None:
        """Colour floes by this quantity ('speed', 'diameter', ..., 'constant')."""
        k = self.colour_by.findData(key)
        if k < 0:
            raise ValueError(f"cannot colour by {key!r} with this data")
        self.colour_by.setCurrentIndex(k)

    def set_data_range(self, lo: float, hi: float) -> None:
        """Show the data's range in the range boxes while the range is not fixed."""
        if not self.fixed_range.isChecked():
            for spin, v in ((self.range_min, lo), (self.range_max, hi)):
                spin.blockSignals(True)
                spin.setValue(v)
                spin.blockSignals(False)

    def _colour_by_changed(self) -> None:
        self.floe_colour.setEnabled(self.colour_by.currentData() == "constant")
        self.settings_changed.emit()

    def _fixed_toggled(self, fixed: bool) -> None:
        self.range_min.setEnabled(fixed)
        self.range_max.setEnabled(fixed)
        self.settings_changed.emit()

    def _range_edited(self) -> None:
        if self.fixed_range.isChecked():
            self.settings_changed.emit()

    def _transparency_moved(self, value: int, emit: bool = True) -> None:
        self._transparency_label.setText(f"{value} %")
        if emit:
            self.settings_changed.emit()

    def settings(self):
        """The ViewSettings these widgets ask for (the starting settings with the widgets' values)."""
        fixed = self.fixed_range.isChecked()
        return dataclasses.replace(
            self._base, background=self.background.rgb, colour_by=self.colour_by.currentData(),
            floe_colour=self.floe_colour.rgb, show_colour_bar=self.colour_bar.isChecked(),
            colour_range=(self.range_min.value(), max(self.range_min.value(), self.range_max.value()))
            if fixed else None,
            show_structures=self.show_structures.isChecked(), show_boundaries=self.show_boundaries.isChecked(),
            structure_colour=self.structure_colour.rgb, boundary_colour=self.boundary_colour.rgb,
            structure_colour_by=self.hull_colour_by.currentData(), show_floes=self.show_floes.isChecked(),
            follow_structures=self.follow.isChecked(),
            pressure_scale="log" if self.pressure_log.isChecked() else "linear",
            pressure_range_kPa=(self.pressure_min.value(), max(self.pressure_min.value(), self.pressure_max.value()))
            if self.pressure_fixed.isChecked() else None,
            structure_opacity=1.0 - self.transparency.value() / 100.0, detail=self.detail.currentText())
