"""``ilss render``: images or a video of a results file or 3DA file, offscreen (no display needed).

    ilss render FILE --time 10,30,60 -o frames/ [--size 1280x720] [--format png|bmp] [--colour-by speed]
                [--range 0,2] [--colour-map viridis] [--background #ffffff]
                [--hull-colour-by pressure|peak_pressure] [--pressure-range 0,500] [--pressure-log] [--no-floes]
                [--view reset|top|side|bow] [--follow]
    ilss render FILE --video out.mp4 [--fps 10] [--first K] [--last K] [--size 1280x720] [--codec mjpeg]

This module imports no VTK until the command runs, so ``ilss --help`` works without the ``view`` extra.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

COLOUR_CHOICES = ("speed", "diameter", "constant", "thickness", "force", "cluster")
HULL_COLOUR_CHOICES = ("constant", "pressure", "peak_pressure")
VIEW_CHOICES = ("reset", "top", "side", "bow")
#: exit status for bad input (as the other ilss commands)
EXIT_BAD_INPUT = 2


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size {text!r}: expected WIDTHxHEIGHT in pixels, e.g. 1280x720") from None
    return w, h


def _times(text: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"times {text!r}: expected numbers [s] separated by commas") from None


def _range(text: str, unit: str = "in the colour quantity's unit", example: str = "0,2") -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"range {text!r}: expected LO,HI {unit}, e.g. {example}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise argparse.ArgumentTypeError(f"range {text!r}: LO must be below HI, both finite")
    return lo, hi


def _pressure_range(text: str) -> tuple[float, float]:
    return _range(text, "in kPa", "0,500")


def _colour(text: str) -> tuple[float, float, float]:
    value = text.strip().lstrip("#")
    if len(value) != 6 or any(c not in "0123456789abcdefABCDEF" for c in value):
        raise argparse.ArgumentTypeError(f"colour {text!r}: expected #RRGGBB, e.g. #ffffff")
    return tuple(int(value[k:k + 2], 16) / 255.0 for k in (0, 2, 4))


def _colour_map(text: str) -> str:
    from matplotlib import colormaps

    if text not in colormaps:
        raise argparse.ArgumentTypeError(f"colour map {text!r}: expected a matplotlib colour map, e.g. coolwarm, "
                                         "viridis, turbo")
    return text


def add_parser(sub) -> argparse.ArgumentParser:
    """The ``render`` subcommand on an argparse subparsers object."""
    p = sub.add_parser("render", help="images (PNG/BMP) or a video (MP4/AVI) of a results or 3DA file, offscreen")
    p.add_argument("file", help="results file (results.nc) or 3DA ANIMATION file")
    what = p.add_mutually_exclusive_group()
    what.add_argument("--time", type=_times, default=None, metavar="T1,T2,...",
                      help="images of the frames nearest these times [s] (step numbers for a 3DA file; "
                      "default: every frame)")
    what.add_argument("--video", default=None, metavar="FILE", help="write a video: .mp4 (H.264) or .avi (XVID)")
    p.add_argument("-o", "--output", default="frames", help="folder for the images (default: frames)")
    p.add_argument("--format", choices=("png", "bmp"), default="png", help="image format (default: png)")
    p.add_argument("--size", type=_size, default=(1280, 720), metavar="WxH", help="pixels (default: 1280x720)")
    p.add_argument("--colour-by", "--color-by", dest="colour_by", choices=COLOUR_CHOICES, default="speed",
                   help="floe colour (default: speed)")
    p.add_argument("--range", type=_range, default=None, metavar="LO,HI", dest="colour_range",
                   help="the colour map's range in the quantity's unit (default: the data's min..max over all frames)")
    p.add_argument("--colour-map", "--color-map", dest="colour_map", type=_colour_map, default="coolwarm",
                   help="a matplotlib colour map (default: coolwarm, blue to red)")
    p.add_argument("--background", type=_colour, default=None, metavar="#RRGGBB",
                   help="background colour (default: #1c212b, dark blue-grey)")
    p.add_argument("--hull-colour-by", "--hull-color-by", dest="hull_colour_by", choices=HULL_COLOUR_CHOICES,
                   default="constant", help="structure colour: constant, or each panel's ice pressure (the mean over "
                   "the load interval at the frame) or its peak so far; panels without ice are light grey "
                   "(default: constant)")
    p.add_argument("--pressure-range", type=_pressure_range, default=None, metavar="LO,HI",
                   help="the pressure colour map's range [kPa] (default: 0 to the 99th percentile of the loaded "
                   "panels' pressures, or of their peaks with peak_pressure)")
    p.add_argument("--pressure-log", action="store_true",
                   help="the pressure on a log scale (default range: two decades below its top)")
    p.add_argument("--no-floes", dest="show_floes", action="store_false",
                   help="leave the floes out (to see the structures' pressures)")
    p.add_argument("--view", choices=VIEW_CHOICES, default="reset", help="camera preset (default: reset)")
    p.add_argument("--follow", action="store_true",
                   help="frame the structures (not the domain) and move the camera with them")
    p.add_argument("--fps", type=float, default=10, help="video frames per second (default: 10)")
    p.add_argument("--first", type=int, default=0, help="first frame of the video (default: 0)")
    p.add_argument("--last", type=int, default=None, help="last frame of the video, inclusive (default: the last)")
    p.add_argument("--codec", choices=("libx264", "mpeg4", "mjpeg"), default=None,
                   help="video codec (default: libx264 for .mp4, mpeg4/XVID for .avi)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    return p


def run(args) -> int:
    """Run ``ilss render`` with parsed arguments: 0 on success, 2 (a message on stderr) on bad input."""
    try:
        return _render(args)
    except ImportError as err:
        print(f"error: ilss render needs the viewer packages ({err.name} is missing): pip install 'ilss-dem[view]'",
              file=sys.stderr)
    except (ValueError, OSError) as err:  # bad file, frame range, size, codec; ThreeDAError is a ValueError
        print(f"error: {err}", file=sys.stderr)
    return EXIT_BAD_INPUT


def _render(args) -> int:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    from .data import Animation
    from .export import export_images, export_video
    from .scene import ViewSettings

    path = Path(args.file)
    with Animation.open(path) as anim:
        if not anim.n_frames:
            raise ValueError(f"{path}: no complete frames to render")
        if args.follow and not anim.structures:
            raise ValueError(f"--follow: {path} has no structures to follow")
        if args.hull_colour_by != "constant" and not anim.has_pressure:
            raise ValueError(f"--hull-colour-by {args.hull_colour_by}: {path} has no panel pressures (a results file "
                             "of a run with structures has them; a 3DA file has none)")
        chosen = {"background": args.background} if args.background is not None else {}
        settings = ViewSettings(colour_by=args.colour_by, colour_range=args.colour_range, colour_map=args.colour_map,
                                structure_colour_by=args.hull_colour_by, pressure_range_kPa=args.pressure_range,
                                pressure_scale="log" if args.pressure_log else "linear",
                                show_floes=args.show_floes, follow_structures=args.follow,
                                **chosen).check()
        columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TextColumn("frames"),
                   TimeRemainingColumn())
        with Progress(*columns, disable=args.quiet) as bar:
            task = bar.add_task("render", total=None)

            def progress(done: int, total: int) -> None:
                bar.update(task, completed=done, total=total)

            common = {"size": args.size, "settings": settings, "view": args.view, "progress": progress}
            if args.video:
                bar.update(task, description=f"video {args.video}")
                out = export_video(anim, args.video, fps=args.fps, first=args.first, last=args.last,
                                   codec=args.codec, **common)
                message = f"wrote {out}"
            else:
                bar.update(task, description="images")
                paths = export_images(anim, args.output, times=args.time, fmt=args.format, **common)
                message = f"wrote {len(paths)} images to {args.output}"
    print(message)
    return 0
