"""Images (PNG, BMP) and video (MP4 with H.264, AVI with MPEG-4/XVID or MJPEG) of an animation, rendered
offscreen: no display is needed (see :mod:`ilss.viewer.offscreen`).

Video goes through imageio-ffmpeg (its own ffmpeg binary): ``.mp4`` is H.264 (libx264, yuv420p), ``.avi``
is MPEG-4 part 2 tagged XVID (``codec='mpeg4'``, the default) or Motion JPEG (``codec='mjpeg'``). The 4:2:0
chroma of these codecs needs an even width and height.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from .data import Animation
from .offscreen import offscreen_plotter
from .scene import Scene, ViewSettings

IMAGE_FORMATS = ("png", "bmp")
#: per container: default codec, allowed codecs
VIDEO_CODECS = {".mp4": ("libx264", ("libx264",)), ".avi": ("mpeg4", ("mpeg4", "mjpeg"))}
#: ffmpeg output pixel format and extra options of each codec
_CODEC_OPTIONS = {
    "libx264": ("yuv420p", ["-preset", "veryfast", "-crf", "20"]),
    "mpeg4": ("yuv420p", ["-vtag", "XVID", "-q:v", "3"]),
    "mjpeg": ("yuvj420p", ["-q:v", "3"]),
}
Progress = Callable[[int, int], None]


def _size(size) -> tuple[int, int]:
    w, h = (int(v) for v in size)
    if w < 16 or h < 16:
        raise ValueError(f"size {w}x{h}: width and height must be at least 16 px")
    return w, h


def _scene(animation: Animation, size: tuple[int, int], settings: ViewSettings | None, view: str, camera,
           followed) -> Scene:
    scene = Scene(offscreen_plotter(size), animation, settings)
    if camera is not None:
        scene.plotter.renderer.camera = camera.copy()
        if followed is not None:
            scene.followed = followed
    else:
        scene.set_view(view)
    return scene


def _frame_at(animation: Animation, t: float) -> int:
    """The frame nearest time t; ValueError for a t more than half the first (last) frame interval before the first
    (after the last) frame."""
    times = animation.times
    if not len(times):
        raise ValueError("the animation has no frames")
    slack = 1e-9 * max(1.0, abs(float(t)))
    before = 0.5 * float(times[1] - times[0]) if len(times) > 1 else 0.0
    after = 0.5 * float(times[-1] - times[-2]) if len(times) > 1 else 0.0
    if not times[0] - before - slack <= t <= times[-1] + after + slack:
        raise ValueError(f"time {t:g} is outside the frames' times, {times[0]:g} to {times[-1]:g} "
                         f"({len(times)} frames)")
    return animation.nearest_frame(t)


def export_images(animation: Animation, out_dir, times: Sequence[float] | None = None,
                  frames: Sequence[int] | None = None, size=(1280, 720), fmt: str = "png",
                  settings: ViewSettings | None = None, view: str = "reset", camera=None, followed=None,
                  progress: Progress | None = None) -> list[Path]:
    """Write one image per frame into out_dir as ``frame_KKKKK.<fmt>`` (K = frame index); returns the paths.

    times [s]: the frames nearest these times; frames: frame indices (negative count from the end); neither:
    every frame. size = (width, height) [px]; fmt 'png' or 'bmp'; view: a Scene.set_view preset ('reset', 'top',
    'side', 'bow'); camera: a pyvista Camera to copy instead (e.g. a window's ``plotter.camera``), with followed
    the structures' mean offset [m] it was placed for when the settings follow them (that scene's
    ``Scene.followed``; default: frame 0's); progress(done, total) is called after each image.
    """
    import imageio.v3 as iio

    fmt = fmt.lower().lstrip(".")
    if fmt not in IMAGE_FORMATS:
        raise ValueError(f"image format {fmt!r}; expected one of {', '.join(IMAGE_FORMATS)}")
    size = _size(size)
    if times is not None and frames is not None:
        raise ValueError("give times or frames, not both")
    if times is not None:
        ks = [_frame_at(animation, t) for t in times]
    elif frames is not None:
        ks = [range(animation.n_frames)[int(k)] for k in frames]
    else:
        ks = list(range(animation.n_frames))
    ks = list(dict.fromkeys(ks))  # each frame once, in the order asked
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    scene = _scene(animation, size, settings, view, camera, followed)
    paths = []
    try:
        for done, k in enumerate(ks, 1):
            scene.show_frame(k)
            path = out / f"frame_{k:05d}.{fmt}"
            iio.imwrite(path, scene.image(), extension=f".{fmt}")
            paths.append(path)
            if progress is not None:
                progress(done, len(ks))
    finally:
        scene.plotter.close()
    return paths


def export_video(animation: Animation, path, size=(1280, 720), fps: float = 10, first: int = 0,
                 last: int | None = None, codec: str | None = None, settings: ViewSettings | None = None,
                 view: str = "reset", camera=None, followed=None, progress: Progress | None = None) -> Path:
    """Write frames first..last (inclusive; negative count from the end; last=None: the last frame) as a video.

    path: ``.mp4`` (H.264) or ``.avi`` (codec 'mpeg4', tagged XVID, or 'mjpeg'); size = (width, height) [px],
    both even; fps: frames per second of the video; view, camera, followed and progress as for
    :func:`export_images`.
    Returns the path.
    """
    import imageio_ffmpeg

    path = Path(path)
    ext = path.suffix.lower()
    if ext not in VIDEO_CODECS:
        raise ValueError(f"{path}: video container {ext or '(none)'!r}; expected .mp4 or .avi")
    default, allowed = VIDEO_CODECS[ext]
    codec = codec or default
    if codec not in allowed:
        raise ValueError(f"codec {codec!r} for {ext}; expected one of {', '.join(allowed)}")
    w, h = _size(size)
    if w % 2 or h % 2:
        raise ValueError(f"size {w}x{h}: video width and height must be even")
    if not fps > 0:
        raise ValueError(f"fps = {fps!r}; expected > 0")
    n = animation.n_frames
    if not n:
        raise ValueError("the animation has no frames")
    try:
        lo = range(n)[first]
        hi = range(n)[n - 1 if last is None else last]
    except IndexError:
        raise ValueError(f"frame range {first}..{'the last' if last is None else last}: the animation has {n} "
                         f"frames (0..{n - 1}, or -{n}..-1 from the end)") from None
    if hi < lo:
        raise ValueError(f"frame range {first}..{last}: the last frame comes before the first")
    pix_fmt, options = _CODEC_OPTIONS[codec]
    path.parent.mkdir(parents=True, exist_ok=True)
    scene = _scene(animation, (w, h), settings, view, camera, followed)
    writer = imageio_ffmpeg.write_frames(str(path), (w, h), fps=fps, codec=codec, pix_fmt_in="rgb24",
                                         pix_fmt_out=pix_fmt, macro_block_size=1, quality=None,
                                         output_params=options, ffmpeg_log_level="error")
    writer.send(None)  # start ffmpeg
    try:
        total = hi - lo + 1
        for done, k in enumerate(range(lo, hi + 1), 1):
            scene.show_frame(k)
            writer.send(np.ascontiguousarray(scene.image()))
            if progress is not None:
                progress(done, total)
    finally:
        writer.close()
        scene.plotter.close()
    return path
