"""The 3D scene of an animation on any pyvista plotter: floes, structures, static boundaries, colour bars.

Shared by the desktop window (a ``pyvistaqt.QtInteractor``) and the offscreen renderer (a
``pyvista.Plotter(off_screen=True)``). Floes are GPU glyphs (``vtkGlyph3DMapper``): one template surface
(see :mod:`ilss.viewer.glyphs`) per floe, scaled by (D, D, h) and turned by the floe's quaternion, so a frame
change only uploads the floe centres, quaternions, sizes and colours. Structures are triangle meshes moved
by their offset since frame 0, in one colour or coloured panel by panel by the ice pressure on them (a second
colour bar, on the left); the static boundaries are the domain box's edges, the walls (clipped to the
box) and a 3DA file's static plates and lines.

Display coordinates (pick_floe, floe_display_position): pixels of the render window, origin at the
top-left corner, x to the right and y downwards, so that ``image()[int(y), int(x)]`` is the pixel at (x, y).
A Qt widget's event positions are in logical pixels: multiply them by ``devicePixelRatio()`` first.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pyvista as pv
from vtkmodules.vtkRenderingAnnotation import vtkScalarBarActor
from vtkmodules.vtkRenderingCore import vtkActor, vtkGlyph3DMapper, vtkPolyDataMapper, vtkTextActor

from . import glyphs, picking
from .boundaries import BOX_EDGES, box_corners
from .data import Animation, Frame

Colour = tuple[float, float, float]
COLOUR_BY = ("speed", "diameter", "constant", "thickness", "force", "cluster")
#: colour bar titles (quantity and unit)
TITLES = {"speed": "speed [m/s]", "diameter": "diameter [m]", "thickness": "thickness [m]",
          "force": "contact force [N]", "cluster": "cluster"}
#: cluster ids are coloured by id modulo this many distinct colours (the categorical map CLUSTER_MAP)
CLUSTER_COLOURS = 20
CLUSTER_MAP = "tab20"
#: how structures can be coloured: one colour, the ice pressure on each panel, or its largest value so far
STRUCTURE_COLOUR_BY = ("constant", "pressure", "peak_pressure")
PRESSURE_SCALES = ("linear", "log")
#: a log scale's default range spans this many decades below its top
PRESSURE_LOG_DECADES = 2.0
#: colour map and colour bar titles of the panel pressure, and the colour of panels without ice then (light grey,
#: apart from every colour of the map)
PRESSURE_MAP = "rainbow"
UNLOADED_COLOUR = (0.8, 0.8, 0.8)
PRESSURE_TITLES = {"pressure": "pressure\n[kPa]", "peak_pressure": "peak pressure\n[kPa]"}
#: opacity of the wall plates (their outline stays opaque)
PLATE_OPACITY = 0.25
#: structures at least this opaque hide the floes behind them from picking
OCCLUDING_OPACITY = 0.5
#: following the structures, the view frames their bounding box widened by this fraction of its largest side on
#: each side (at least FOLLOW_MARGIN_M) [m]
FOLLOW_MARGIN, FOLLOW_MARGIN_M = 0.15, 2.0
#: the preset views fit the bounds within these fractions of the window's half-width (with and without the
#: colour bar, which starts at 0.84 of the width) and half-height (below the time label)
FIT_X, FIT_X_BAR, FIT_Y = 0.92, 0.64, 0.85
#: camera direction (from the focal point towards the camera) and view-up of each preset view
VIEWS = {
    "reset": ((-1.0, -1.3, 1.0), (0.0, 0.0, 1.0)),  # from behind, starboard and above the ship (moving +x)
    "top": ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0)),  # plan view, x to the right, y up
    "side": ((0.0, -1.0, 0.0), (0.0, 0.0, 1.0)),  # from -y, x to the right
    "bow": ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),  # from ahead of the ship, looking aft (-x)
}


@dataclass
class ViewSettings:
    """How the scene looks. Colours are (r, g, b) floats in 0..1.

    colour_by: 'speed', 'diameter', 'thickness', 'force' (|contact force|), 'cluster' (bonded-ice cluster id,
    in the categorical colours 'tab20' whatever colour_map says) or 'constant' (floe_colour).
    colour_range: (lo, hi) in the quantity's unit, None for the data's min..max.
    colour_map: a matplotlib colour map name (default 'coolwarm', blue to red).
    detail: 'auto' (full below glyphs.LIGHT_FROM floes, light below glyphs.POINTS_FROM, else points), 'full'
    (rounded dilated disks), 'light' (flat 8-sided disks) or 'points'.
    structure_colour_by: 'constant' (structure_colour), 'pressure' (the ice pressure on each panel: its normal
    ice force over its area, the mean over the load interval that holds the frame's time) or 'peak_pressure'
    (the largest of those means up to the frame), in PRESSURE_MAP; panels without ice are UNLOADED_COLOUR.
    pressure_range_kPa: (lo, hi) [kPa], None for 0 (hi/PRESSURE_LOG_DECADES decades below on a log scale) .. the
    PRESSURE_RANGE_PERCENTILE-th percentile of the loaded panels' pressures, or of their peaks for 'peak_pressure'
    (Animation.pressure_range). pressure_scale: 'linear' or 'log' (pressures span decades).
    structure_opacity: 0 (invisible) .. 1 (opaque). show_floes: off to see the structures' pressures unhidden.
    follow_structures: the views frame the structures that move (all of them where none does), not the domain,
    and the camera moves with them.
    show_time: the frame's time (or step) in the top-left corner.
    """

    background: Colour = (0.11, 0.13, 0.17)
    colour_by: str = "speed"
    floe_colour: Colour = (0.86, 0.93, 1.0)
    colour_range: tuple[float, float] | None = None
    colour_map: str = "coolwarm"
    show_colour_bar: bool = True
    show_time: bool = True
    show_floes: bool = True
    show_structures: bool = True
    show_boundaries: bool = True
    structure_colour: Colour = (0.72, 0.22, 0.16)
    structure_colour_by: str = "constant"
    pressure_range_kPa: tuple[float, float] | None = None
    pressure_scale: str = "linear"
    boundary_colour: Colour = (0.62, 0.68, 0.75)
    structure_opacity: float = 1.0
    follow_structures: bool = False
    detail: str = "auto"

    def check(self) -> ViewSettings:
        """Self, after checking the choices (ValueError naming the field and what is allowed)."""
        if self.colour_by not in COLOUR_BY:
            raise ValueError(f"colour_by = {self.colour_by!r}; expected one of {', '.join(COLOUR_BY)}")
        if self.structure_colour_by not in STRUCTURE_COLOUR_BY:
            raise ValueError(f"structure_colour_by = {self.structure_colour_by!r}; expected one of "
                             f"{', '.join(STRUCTURE_COLOUR_BY)}")
        if self.pressure_range_kPa is not None and not self.pressure_range_kPa[0] <= self.pressure_range_kPa[1]:
            raise ValueError(f"pressure_range_kPa = {self.pressure_range_kPa!r}; expected (lo, hi) with lo <= hi")
        if self.pressure_scale not in PRESSURE_SCALES:
            raise ValueError(f"pressure_scale = {self.pressure_scale!r}; expected one of {', '.join(PRESSURE_SCALES)}")
        if self.pressure_scale == "log" and self.pressure_range_kPa is not None and self.pressure_range_kPa[0] <= 0:
            raise ValueError(f"pressure_range_kPa = {self.pressure_range_kPa!r}: a log scale needs lo > 0")
        if self.detail not in glyphs.DETAILS:
            raise ValueError(f"detail = {self.detail!r}; expected one of {', '.join(glyphs.DETAILS)}")
        if not 0.0 <= self.structure_opacity <= 1.0:
            raise ValueError(f"structure_opacity = {self.structure_opacity!r}; expected 0..1")
        if self.colour_range is not None and not self.colour_range[0] <= self.colour_range[1]:
            raise ValueError(f"colour_range = {self.colour_range!r}; expected (lo, hi) with lo <= hi")
        return self


class Scene:
    """An Animation drawn on a pyvista plotter, one frame at a time."""

    def __init__(self, plotter: pv.BasePlotter, animation: Animation, settings: ViewSettings | None = None) -> None:
        self.plotter = plotter
        self.animation = animation
        self.settings = replace(settings or ViewSettings()).check()
        self.current_frame: int | None = None
        self._frame: Frame | None = None
        self._followed: np.ndarray | None = None  # the structures' mean offset [m] the camera was placed at
        self._moving: tuple[int, list[int]] | None = None  # (frames, the structures followed) (_followed_ids)
        self._cloud = pv.PolyData()
        self._lut = pv.LookupTable()
        self._lut_key: tuple | None = None
        r_over_d = animation.thickness / 2 / np.where(animation.diameter > 0, animation.diameter, 1.0)
        self._rim = float(np.median(r_over_d)) if animation.n_floes else 0.125
        self._representation: str | None = None
        self._floes = vtkActor()
        self._floes.GetProperty().SetSpecular(0.0)
        self._floes.GetProperty().SetAmbient(0.25)
        self._floes.GetProperty().SetDiffuse(0.8)
        plotter.add_actor(self._floes, reset_camera=False, name="floes")
        self._pressure_lut = pv.LookupTable(PRESSURE_MAP)
        self._pressure_lut.nan_color = UNLOADED_COLOUR
        self._meshes, self._structures = self._add_structures()
        self._outline, self._plates = self._add_boundaries()
        self._bar = self._add_colour_bar(self._lut, 0.84, 0.8, "colour bar")
        self._pressure_bar = self._add_colour_bar(self._pressure_lut, 0.05, 0.72, "pressure colour bar")
        self._pressure_bar.GetTitleTextProperty().SetJustificationToLeft()
        self._clock = vtkTextActor()
        self._clock.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
        self._clock.GetPositionCoordinate().SetValue(0.02, 0.94)
        self._clock.GetTextProperty().SetFontSize(16)
        self._clock.GetTextProperty().SetVerticalJustificationToTop()
        plotter.add_actor(self._clock, reset_camera=False, name="time")
        self.apply(self.settings)
        self.set_view("reset")
        if animation.n_frames:
            self.show_frame(0)

    # -- building ------------------------------------------------------------------------------------
    def _add_colour_bar(self, lut: pv.LookupTable, x: float, height: float, name: str) -> vtkScalarBarActor:
        """A vertical colour bar of lut whose lower left corner is at (x, 0.06), height high (fractions of the
        window's width and height)."""
        bar = vtkScalarBarActor()
        bar.SetLookupTable(lut)
        bar.SetPosition(x, 0.06)
        bar.SetWidth(0.13)
        bar.SetHeight(height)
        bar.SetBarRatio(0.22)
        bar.SetNumberOfLabels(5)
        bar.SetVerticalTitleSeparation(8)
        bar.UnconstrainedFontSizeOn()
        self.plotter.add_actor(bar, reset_camera=False, name=name)
        return bar

    def _add_structures(self) -> tuple[list[pv.PolyData], list[vtkActor]]:
        """Each structure's mesh (with a cell array 'pressure_kPa' for its panels' colours) and actor."""
        meshes, actors = [], []
        for s in self.animation.structures:
            tri = np.asarray(s.triangles, dtype=np.int64)
            faces = np.column_stack([np.full(len(tri), 3), tri]).ravel()
            mesh = pv.PolyData(np.asarray(s.vertices, dtype=float), faces)
            actor = self.plotter.add_mesh(mesh, name=f"structure {s.name}", reset_camera=False, specular=0.2,
                                          smooth_shading=False)
            mesh.cell_data["pressure_kPa"] = np.full(len(tri), np.nan)
            mapper = actor.GetMapper()
            mapper.SetLookupTable(self._pressure_lut)
            mapper.SetUseLookupTableScalarRange(True)
            mapper.SetScalarModeToUseCellFieldData()
            mapper.SelectColorArray("pressure_kPa")
            meshes.append(mesh)
            actors.append(actor)
        return meshes, actors

    def _add_boundaries(self) -> tuple[vtkActor | None, vtkActor | None]:
        a = self.animation
        segments = list(a.lines)
        if a.domain is not None:
            corners = box_corners(a.domain)
            segments += [corners[e] for e in BOX_EDGES]
        outline = plates = None
        if segments:
            pts = np.concatenate(segments)
            lines = np.column_stack([np.full(len(segments), 2), 2 * np.arange(len(segments)),
                                     2 * np.arange(len(segments)) + 1]).ravel()
            outline = self.plotter.add_mesh(pv.PolyData(pts, lines=lines), name="boundary lines", line_width=1.5,
                                            reset_camera=False, lighting=False)
        if a.plates:
            pts = np.concatenate(a.plates)
            start = np.cumsum([0] + [len(p) for p in a.plates[:-1]])
            faces = np.concatenate([np.r_[len(p), s + np.arange(len(p))] for p, s in zip(a.plates, start)])
            plates = self.plotter.add_mesh(pv.PolyData(pts, faces), name="boundary plates", opacity=PLATE_OPACITY,
                                           reset_camera=False, lighting=False)
        return outline, plates

    def _set_representation(self, representation: str) -> None:
        """Give the floe actor the mapper of a representation ('full', 'light' or 'points')."""
        if representation == self._representation:
            return
        source = glyphs.template(representation, self._rim)
        if source is None:
            mapper = vtkPolyDataMapper()
            self._floes.GetProperty().SetPointSize(3.0)
        else:
            mapper = vtkGlyph3DMapper()
            mapper.SetSourceData(source)
            mapper.SetOrientationArray("quaternion")
            mapper.SetOrientationModeToQuaternion()
            mapper.SetScaleArray("scale")
            mapper.SetScaleModeToScaleByVectorComponents()
            mapper.SetScaling(True)
            mapper.SetScaleFactor(1.0)
        mapper.SetInputData(self._cloud)
        mapper.SetLookupTable(self._lut)
        mapper.SetUseLookupTableScalarRange(True)
        mapper.SetScalarModeToUsePointFieldData()
        mapper.SelectColorArray("value")
        self._floes.SetMapper(mapper)
        self._representation = representation

    # -- frames --------------------------------------------------------------------------------------
    def show_frame(self, k: int) -> None:
        """Draw frame k (negative counts from the end) and render."""
        a = self.animation
        k = range(a.n_frames)[k]
        fr = a.frame(k)
        self._frame = fr
        self.current_frame = k
        cloud = pv.PolyData(np.asarray(fr.position, dtype=float))
        cloud.point_data["quaternion"] = np.asarray(fr.quaternion, dtype=float)
        d = a.diameter[fr.ids]
        cloud.point_data["scale"] = np.column_stack([d, d, a.thickness[fr.ids]])
        cloud.point_data["value"] = self._values(fr)
        self._cloud.shallow_copy(cloud)
        self._lut.scalar_range = self.colour_range()  # the data's range grows with a growing file
        for actor, offset in zip(self._structures, fr.structure_offset):
            actor.SetPosition(*offset)
        self._follow()
        self._colour_structures()
        self._clock.SetInput(f"step {fr.time:.0f}" if a.time_unit == "step" else f"t = {fr.time:.2f} s")
        self.plotter.render()

    @property
    def followed(self) -> np.ndarray | None:
        """The structures' mean offset [m] the camera is placed for while it follows them (else None); set it
        after giving the plotter another scene's camera."""
        return None if self._followed is None else self._followed.copy()

    @followed.setter
    def followed(self, offset) -> None:
        self._followed = None if offset is None else np.asarray(offset, dtype=float).copy()

    def _follow(self) -> None:
        """Following the structures, move the camera (and its focal point) by their mean offset since it was
        placed, so that they stay where they are in the picture."""
        if not (self.settings.follow_structures and self.animation.structures and self._frame is not None):
            self._followed = None
            return
        now = np.asarray(self._frame.structure_offset, dtype=float)[self._followed_ids()].mean(axis=0)
        if self._followed is not None:
            cam = self.plotter.camera
            step = now - self._followed
            cam.position = tuple(np.asarray(cam.position) + step)
            cam.focal_point = tuple(np.asarray(cam.focal_point) + step)
        self._followed = now

    def _followed_ids(self) -> list[int]:
        """The structures a following view frames and moves with: those that move, else all (found again when the
        number of frames changes)."""
        a = self.animation
        if self._moving is None or self._moving[0] != a.n_frames:
            self._moving = (a.n_frames, a.moving_structures() or list(range(len(a.structures))))
        return self._moving[1]

    def _colour_structures(self) -> None:
        """Put the current frame's panel pressures [kPa] (NaN where no ice presses) on the structures' meshes."""
        by = self.settings.structure_colour_by
        if by == "constant" or self.current_frame is None:
            return
        p = self.animation.pressure(self.current_frame, peak=by == "peak_pressure") / 1e3
        p = np.where(p > 0, p, np.nan)
        start = 0
        for mesh in self._meshes:
            mesh.cell_data["pressure_kPa"] = p[start:start + mesh.n_cells]
            start += mesh.n_cells
        lo, hi = self.pressure_range()
        self._pressure_lut.log_scale = self.settings.pressure_scale == "log"
        self._pressure_lut.scalar_range = (lo, hi)
        self._pressure_bar.SetLabelFormat("%.0f" if hi >= 100 else "%.1f" if hi >= 1 else "%.3g")

    def pressure_range(self) -> tuple[float, float]:
        """The range [kPa] the structures' colour map spans: the settings' or the data's (see ViewSettings)."""
        s = self.settings
        if s.pressure_range_kPa is not None:
            lo, hi = s.pressure_range_kPa
        else:
            hi = self.animation.pressure_range(peak=s.structure_colour_by == "peak_pressure")[1] / 1e3
            lo = hi * 10 ** -PRESSURE_LOG_DECADES if s.pressure_scale == "log" else 0.0
        if hi <= lo:
            hi = lo + max(abs(lo) * 1e-6, 1e-9)
        return float(lo), float(hi)

    def _values(self, fr: Frame) -> np.ndarray:
        q = self.settings.colour_by
        if q == "constant":
            return np.zeros(len(fr.ids))
        v = self.animation.values(fr, q)
        return np.mod(v, CLUSTER_COLOURS) if q == "cluster" else v

    # -- looks ---------------------------------------------------------------------------------------
    def apply(self, settings: ViewSettings) -> None:
        """Take new settings: colours, visibility and opacity change in place; the floe geometry is rebuilt
        only when the representation changes; then render."""
        s = replace(settings).check()
        if s.colour_by not in ("constant", *self.animation.quantities()):
            raise ValueError(f"colour_by = {s.colour_by!r}: this data has "
                             f"{', '.join(self.animation.quantities())} (and 'constant')")
        if s.structure_colour_by != "constant" and not self.animation.has_pressure:
            raise ValueError(f"structure_colour_by = {s.structure_colour_by!r}: this data has no panel pressures "
                             "(a results file of a run with structures has them; a 3DA file has none)")
        old = self.settings
        self.settings = s
        self.plotter.set_background(tuple(float(c) for c in s.background))
        self._set_representation(glyphs.resolve_detail(s.detail, self.animation.n_floes))
        if self._frame is not None and (old.colour_by != s.colour_by):
            self._cloud.point_data["value"] = self._values(self._frame)
        self._colour_floes()
        self._floes.SetVisibility(s.show_floes)
        pressure = s.structure_colour_by != "constant"
        for actor in self._structures:
            actor.SetVisibility(s.show_structures and s.structure_opacity > 0)
            actor.GetMapper().SetScalarVisibility(pressure)
            prop = actor.GetProperty()
            prop.SetColor(*map(float, s.structure_colour))
            if pressure:  # highlights in white, not in the hull's colour (SetColor sets the specular colour too)
                prop.SetSpecularColor(1.0, 1.0, 1.0)
            prop.SetOpacity(s.structure_opacity)
        if pressure:
            self._colour_structures()
        self._pressure_bar.SetTitle(PRESSURE_TITLES.get(s.structure_colour_by, ""))
        self._pressure_bar.SetVisibility(pressure and s.show_colour_bar and s.show_structures
                                         and s.structure_opacity > 0)
        if s.follow_structures != old.follow_structures:
            self._aim(np.asarray(self.plotter.camera.position) - np.asarray(self.plotter.camera.focal_point),
                      self.plotter.camera.up)  # the structures, or the domain again, seen from where the camera is
        for actor in (self._outline, self._plates):
            if actor is not None:
                actor.SetVisibility(s.show_boundaries)
                actor.GetProperty().SetColor(*map(float, s.boundary_colour))
        self.plotter.render()

    def colour_range(self) -> tuple[float, float]:
        """The range the colour map spans now, in the quantity's unit (the settings' or the data's min..max)."""
        s = self.settings
        if s.colour_by == "cluster":
            return (-0.5, CLUSTER_COLOURS - 0.5)
        if s.colour_range is not None:
            lo, hi = s.colour_range
        elif s.colour_by == "constant":
            lo, hi = 0.0, 1.0
        else:
            lo, hi = self.animation.quantity_range(s.colour_by)
        if hi <= lo:  # one value everywhere: a small range around it
            pad = max(abs(lo) * 1e-6, 1e-12)
            lo, hi = lo - pad, hi + pad
        return float(lo), float(hi)

    def _colour_floes(self) -> None:
        s = self.settings
        mapper = self._floes.GetMapper()
        constant = s.colour_by == "constant"
        mapper.SetScalarVisibility(not constant)
        self._floes.GetProperty().SetColor(*map(float, s.floe_colour))
        key = (CLUSTER_MAP, CLUSTER_COLOURS) if s.colour_by == "cluster" else (s.colour_map, 256)
        if key != self._lut_key:
            self._lut.apply_cmap(key[0], n_values=key[1])
            self._lut_key = key
        self._lut.scalar_range = self.colour_range()
        self._bar.SetTitle(TITLES.get(s.colour_by, ""))
        self._bar.SetVisibility(s.show_colour_bar and s.show_floes and not constant and s.colour_by != "cluster")
        ink = (0.0, 0.0, 0.0) if np.dot(s.background, (0.299, 0.587, 0.114)) > 0.5 else (1.0, 1.0, 1.0)
        self._clock.SetVisibility(s.show_time)
        self._clock.GetTextProperty().SetColor(ink)
        texts = [(t, points) for bar in (self._bar, self._pressure_bar)
                 for t, points in ((bar.GetTitleTextProperty(), 14), (bar.GetLabelTextProperty(), 12))]
        for text, points in texts:
            text.SetColor(ink)
            text.SetFontSize(points)
            text.ShadowOff()
            text.BoldOff()
            text.ItalicOff()
        mapper.Modified()

    # -- camera --------------------------------------------------------------------------------------
    def bounds(self) -> tuple[float, float, float, float, float, float]:
        """(xmin, xmax, ymin, ymax, zmin, zmax) [m] that the preset views frame: following the structures, their
        bounding box in the frame shown, widened (FOLLOW_MARGIN); else the domain, else the floes."""
        a = self.animation
        if self.settings.follow_structures and a.structures:
            offsets = self._frame.structure_offset if self._frame is not None else np.zeros((len(a.structures), 3))
            points = np.concatenate([np.asarray(a.structures[b].vertices, float) + offsets[b]
                                     for b in self._followed_ids()])
            lo, hi = points.min(axis=0), points.max(axis=0)
            pad = max(FOLLOW_MARGIN * float(np.max(hi - lo)), FOLLOW_MARGIN_M)
            return tuple(float(v) for pair in zip(lo - pad, hi + pad) for v in pair)
        if self.animation.domain is not None:
            return tuple(self.animation.domain)
        return tuple(self.plotter.renderer.ComputeVisiblePropBounds())

    def set_view(self, preset: str) -> None:
        """Camera preset: 'reset' (oblique from behind and above), 'top', 'side' (from -y) or 'bow' (from +x)."""
        if preset not in VIEWS:
            raise ValueError(f"view {preset!r}; expected one of {', '.join(VIEWS)}")
        direction, up = VIEWS[preset]
        self._aim(direction, up)

    def _aim(self, direction, up) -> None:
        """Look at the bounds' centre from along direction (towards the camera), with view-up up, and fit them."""
        b = np.asarray(self.bounds(), dtype=float)
        centre = 0.5 * (b[0::2] + b[1::2])
        size = float(np.linalg.norm(b[1::2] - b[0::2])) or 1.0
        cam = self.plotter.camera
        cam.focal_point = tuple(centre)
        cam.position = tuple(centre + size * np.asarray(direction) / np.linalg.norm(direction))
        cam.up = tuple(float(c) for c in up)
        self._frame_bounds()
        self.plotter.renderer.camera.is_set = True
        self._followed = None
        self._follow()
        self.plotter.render()

    def set_parallel_projection(self, on: bool) -> None:
        """Parallel (orthographic) projection when on, perspective when off."""
        self.plotter.camera.SetParallelProjection(bool(on))
        self._frame_bounds()
        self.plotter.render()

    def _frame_bounds(self) -> None:
        """Zoom so that the bounds' corners fill the window within FIT_X (FIT_X_BAR with the colour bar) of
        its half-width and FIT_Y of its half-height."""
        b = self.bounds()
        self.plotter.renderer.ResetCamera(*b)
        corners = self.world_to_display(box_corners(b))
        w, h = self.plotter.ren_win.GetSize()
        reach_x = np.max(np.abs(corners[:, 0] - w / 2)) / (w / 2)
        reach_y = np.max(np.abs(corners[:, 1] - h / 2)) / (h / 2)
        bars = self._bar.GetVisibility() or self._pressure_bar.GetVisibility()
        reach = max(reach_x / (FIT_X_BAR if bars else FIT_X), reach_y / FIT_Y)
        if np.isfinite(reach) and reach > 0:
            self.plotter.camera.Zoom(1.0 / reach)

    # -- display coordinates -------------------------------------------------------------------------
    def _window(self) -> tuple[int, int, np.ndarray, np.ndarray]:
        """Window width, height [px], viewport (xmin, ymin, xmax, ymax) and the world -> clip matrix."""
        ren = self.plotter.renderer
        w, h = self.plotter.ren_win.GetSize()
        cam = ren.GetActiveCamera()
        m = cam.GetCompositeProjectionTransformMatrix(ren.GetTiledAspectRatio(), -1, 1)
        mat = np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])
        return w, h, np.asarray(ren.GetViewport()), mat

    def world_to_display(self, points) -> np.ndarray:
        """Display coordinates (n, 2) [px] (top-left origin, y down) of world points (n, 3) [m]."""
        w, h, vp, mat = self._window()
        p = np.column_stack([np.asarray(points, float).reshape(-1, 3), np.ones(len(np.atleast_2d(points)))])
        clip = p @ mat.T
        ndc = clip[:, :3] / clip[:, 3:4]
        x = (vp[0] + (ndc[:, 0] + 1) / 2 * (vp[2] - vp[0])) * w
        y = (vp[1] + (ndc[:, 1] + 1) / 2 * (vp[3] - vp[1])) * h
        return np.column_stack([x, h - y])

    def _ray(self, x: float, y: float) -> tuple[np.ndarray, np.ndarray]:
        """World origin (on the near plane) and unit direction of the ray through display point (x, y)."""
        w, h, vp, mat = self._window()
        nx = ((x / w) - vp[0]) / (vp[2] - vp[0]) * 2 - 1
        ny = (((h - y) / h) - vp[1]) / (vp[3] - vp[1]) * 2 - 1
        inv = np.linalg.inv(mat)
        ends = np.array([[nx, ny, -1.0, 1.0], [nx, ny, 1.0, 1.0]]) @ inv.T
        ends = ends[:, :3] / ends[:, 3:4]
        d = ends[1] - ends[0]
        return ends[0], d / np.linalg.norm(d)

    def floe_display_position(self, i: int) -> tuple[float, float]:
        """Display coordinates (x, y) [px] of floe i's centre in the current frame (see the module docstring)."""
        row = self._row(i)
        x, y = self.world_to_display(self._frame.position[row])[0]
        return float(x), float(y)

    def pick_floe(self, x: float, y: float) -> int | None:
        """The floe drawn at display point (x, y) [px] (top-left origin), or None: the first floe the ray meets,
        unless a shown structure at least OCCLUDING_OPACITY opaque is in front of it."""
        fr = self._frame
        if fr is None or not len(fr.ids) or not self.settings.show_floes:
            return None
        origin, direction = self._ray(x, y)
        a = self.animation
        t = picking.ray_cylinders(origin, direction, fr.position, fr.quaternion, a.diameter[fr.ids] / 2,
                                  a.thickness[fr.ids])
        j = int(np.argmin(t))
        if not np.isfinite(t[j]):
            return None
        s = self.settings
        if s.show_structures and s.structure_opacity >= OCCLUDING_OPACITY:
            for mesh, offset in zip(a.structures, fr.structure_offset):
                v = np.asarray(mesh.vertices, float) + offset
                tri = np.asarray(mesh.triangles)
                hits = picking.ray_triangles(origin, direction, v[tri[:, 0]], v[tri[:, 1]], v[tri[:, 2]])
                if len(tri) and hits.min() < t[j]:
                    return None
        return int(fr.ids[j])

    def _row(self, i: int) -> int:
        if self._frame is None:
            raise ValueError("no frame is shown")
        rows = np.flatnonzero(self._frame.ids == i)
        if not len(rows):
            raise ValueError(f"floe {i} is not in frame {self.current_frame}")
        return int(rows[0])

    def floe_info(self, i: int) -> dict:
        """Floe i in the current frame: id, diameter_m, thickness_m, position_m, velocity_m_s (3 components),
        speed_m_s, force_N (contact force, 3 components, None without force data), force_magnitude_N, cluster
        (None without cluster data)."""
        row = self._row(i)
        fr = self._frame
        a = self.animation
        v = np.asarray(fr.velocity[row], dtype=float)
        force = None if fr.force is None else tuple(float(c) for c in fr.force[row])
        return {
            "id": int(i),
            "diameter_m": float(a.diameter[i]),
            "thickness_m": float(a.thickness[i]),
            "position_m": tuple(float(c) for c in fr.position[row]),
            "velocity_m_s": tuple(float(c) for c in v),
            "speed_m_s": float(np.linalg.norm(v)),
            "force_N": force,
            "force_magnitude_N": None if force is None else float(np.linalg.norm(force)),
            "cluster": None if fr.cluster is None else int(fr.cluster[row]),
        }

    # -- pictures ------------------------------------------------------------------------------------
    def image(self, size: tuple[int, int] | None = None) -> np.ndarray:
        """The current view as an (H, W, 3) uint8 RGB array; size = (width, height) [px] renders at that size
        (default: the window's)."""
        img = self.plotter.screenshot(return_img=True, window_size=None if size is None else list(size))
        return np.ascontiguousarray(np.asarray(img)[..., :3], dtype=np.uint8)
