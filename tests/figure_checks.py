"""What a journal's reader would see wrong in a figure, found on its Agg rendering.

:func:`figure_defects` draws a figure once, as :func:`piperobot.plotting.style.save_figure`
does, and lists in words every text outside the canvas, every two texts that
overlap, every legend or inset that covers data, every axis offset text
("1e-3"), every tick that sits a hair inside an axis corner and every axis
with fewer than two tick labels.
"""

from __future__ import annotations

import matplotlib as mpl
import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.text import Text
from matplotlib.transforms import Bbox

from piperobot.plotting.style import STYLE

#: Tolerance of every comparison of extents, in pixels (at the figure's dpi).
TOLERANCE = 1.0
#: A tick closer than this to an axis end, but not on it, looks like a stray mark (points).
CORNER_GAP = 2.0


def _all_axes(fig: Figure) -> list[Axes]:
    found, todo = [], list(fig.axes)
    while todo:
        ax = todo.pop(0)
        found.append(ax)
        todo.extend(ax.child_axes)
    return found


def _tick_labels(axis) -> list[Text]:
    """The tick labels drawn: those of ticks inside the view interval."""
    lo, hi = sorted(axis.get_view_interval())
    labels = []
    for ticks, locs in (
        (axis.get_major_ticks(), axis.get_majorticklocs()),
        (axis.get_minor_ticks(), axis.get_minorticklocs()),
    ):
        span = (hi - lo) * 1e-9
        for tick, loc in zip(ticks, locs, strict=False):
            if lo - span <= loc <= hi + span:
                labels += [t for t in (tick.label1, tick.label2) if t.get_visible()]
    return labels


def _texts(fig: Figure) -> list[tuple[str, Text]]:
    """Every text drawn, named by where it is."""
    found = [(f"figure text {t.get_text()!r}", t) for t in fig.texts]
    for k, legend in enumerate(fig.legends):
        found += [(f"figure legend {k}", t) for t in legend.get_texts()]
    for k, ax in enumerate(_all_axes(fig)):
        if not ax.get_visible():
            continue
        name = f"axes {k}"
        found += [(f"{name} text {t.get_text()!r}", t) for t in ax.texts]
        found += [(f"{name} title", ax.title), (f"{name} x label", ax.xaxis.label)]
        found += [(f"{name} y label", ax.yaxis.label)]
        for letter, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            found += [(f"{name} {letter} tick {t.get_text()!r}", t) for t in _tick_labels(axis)]
            found.append((f"{name} {letter} offset text", axis.get_offset_text()))
        if (legend := ax.get_legend()) is not None:
            found += [(f"{name} legend", t) for t in legend.get_texts()]
    return [(n, t) for n, t in found if t.get_text().strip() and t.get_visible()]


def _line_points(line, box: Bbox) -> np.ndarray:
    """Display points of a line: its markers, and its path sampled every pixel."""
    xy = line.get_transform().transform(line.get_xydata())
    xy = xy[np.isfinite(xy).all(axis=1)]
    if line.get_linestyle() in ("None", "none", " ", "") or len(xy) < 2:
        return xy
    steps = np.hypot(*np.diff(xy, axis=0).T)
    along = np.concatenate([[0.0], np.cumsum(steps)])
    at = np.arange(0.0, along[-1] + 1.0, 1.0)
    return np.column_stack([np.interp(at, along, xy[:, 0]), np.interp(at, along, xy[:, 1])])


def _data_points(ax: Axes) -> np.ndarray:
    """Display points of the data of an axes (lines and scatter), inside its clip box."""
    box = ax.bbox
    parts = [np.empty((0, 2))]
    for line in ax.lines:
        if line.get_visible():
            parts.append(_line_points(line, box))
    for collection in ax.collections:
        if collection.get_visible() and len(collection.get_offsets()):
            parts.append(collection.get_offset_transform().transform(collection.get_offsets()))
    points = np.concatenate(parts)
    inside = (
        (points[:, 0] >= box.x0)
        & (points[:, 0] <= box.x1)
        & (points[:, 1] >= box.y0)
        & (points[:, 1] <= box.y1)
    )
    return points[inside]


def _covers(box: Bbox, points: np.ndarray) -> int:
    x0, y0, x1, y1 = box.x0 + TOLERANCE, box.y0 + TOLERANCE, box.x1 - TOLERANCE, box.y1 - TOLERANCE
    hit = (points[:, 0] > x0) & (points[:, 0] < x1) & (points[:, 1] > y0) & (points[:, 1] < y1)
    return int(hit.sum())


def _within(box: Bbox, outer: Bbox) -> bool:
    return outer.x0 <= box.x0 and box.x1 <= outer.x1 and outer.y0 <= box.y0 and box.y1 <= outer.y1


def _overlap(a: Bbox, b: Bbox) -> bool:
    width = min(a.x1, b.x1) - max(a.x0, b.x0)
    height = min(a.y1, b.y1) - max(a.y0, b.y0)
    return width > TOLERANCE and height > TOLERANCE


def _corner_ticks(ax: Axes, name: str, dpi: float) -> list[str]:
    found = []
    gap = CORNER_GAP * dpi / 72.0
    for letter, axis, index in (("x", ax.xaxis, 0), ("y", ax.yaxis, 1)):
        lo, hi = axis.get_view_interval()
        ends = ax.transData.transform([[lo, lo], [hi, hi]])[:, index]
        for loc in axis.get_majorticklocs():
            if not min(lo, hi) <= loc <= max(lo, hi):
                continue
            at = ax.transData.transform([[loc, loc]])[0, index]
            near = float(np.min(np.abs(ends - at)))
            if 0.5 < near < gap:
                found.append(f"{name}: {letter} tick at {loc:g} {near:.1f} px from an axis end")
    return found


def _few_labels(ax: Axes, name: str) -> list[str]:
    """Axes whose tick labels are on but that show fewer than two: no scale to read off."""
    found = []
    for letter, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
        params = axis.get_tick_params()
        if any(params.get(f"label{side}") for side in ("bottom", "top", "left", "right")):
            labels = [t for t in _tick_labels(axis) if t.get_text().strip()]
            if len(labels) < 2:
                found.append(f"{name}: {len(labels)} {letter} tick labels")
    return found


def figure_defects(fig: Figure) -> list[str]:
    """Draw ``fig`` with the Agg renderer and list what is wrong with it, in words.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure of :mod:`piperobot.plotting`.

    Returns
    -------
    list of str
        Empty for a clean figure.
    """
    with mpl.rc_context(STYLE):
        FigureCanvasAgg(fig)
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        defects = []
        texts = [(name, text, text.get_window_extent(renderer)) for name, text in _texts(fig)]
        canvas = fig.bbox.padded(TOLERANCE)
        for name, text, box in texts:
            if "offset text" in name:
                defects.append(f"{name}: {text.get_text()!r}")
            elif not _within(box, canvas):
                defects.append(f"{name} {text.get_text()!r} outside the canvas: {box.bounds}")
        for i, (name, text, box) in enumerate(texts):
            for other, other_text, other_box in texts[i + 1 :]:
                if _overlap(box, other_box):
                    defects.append(
                        f"{name} {text.get_text()!r} overlaps {other} {other_text.get_text()!r}"
                    )
        boxes = [(f"figure legend {k}", legend) for k, legend in enumerate(fig.legends)]
        axes = [ax for ax in _all_axes(fig) if ax.get_visible()]
        for k, ax in enumerate(axes):
            if (legend := ax.get_legend()) is not None:
                boxes.append((f"legend of axes {k}", legend))
            boxes += [(f"inset {j} of axes {k}", child) for j, child in enumerate(ax.child_axes)]
        for name, artist in boxes:
            box = artist.get_window_extent(renderer)
            for k, ax in enumerate(axes):
                if ax is artist:
                    continue
                hits = _covers(box, _data_points(ax))
                if hits:
                    defects.append(f"{name} covers {hits} data points of axes {k}")
        for k, ax in enumerate(axes):
            if ax.axison:
                defects += _corner_ticks(ax, f"axes {k}", fig.dpi)
                defects += _few_labels(ax, f"axes {k}")
    return defects
