"""Pictures of a pattern: the panels laid flat, or placed in 3D and seen from the front or the back.

Front and back views are orthographic projections onto the body's frontal plane (world x, y), framed
on the body rather than on the garment, so that size and length show and every garment shares one
frame: `BODY_FRAME_CM` spans the mean body's height with room for wide skirts. The back view is seen
from behind (x mirrored), drawing far panels first.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from xml.sax.saxutils import escape

import numpy as np
from PIL import Image, ImageDraw

from .geometry import edge_polylines, outline_of_polylines
from .placement import euler_to_matrix, panel_to_world
from .spec import Specification

VIEWS = ("flat", "front", "back")
BODY_FRAME_CM = (-90.0, -20.0, 90.0, 190.0)  # x_min, y_min, x_max, y_max of the front/back frame
STITCH_COLORS = ("#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf")


@dataclass
class Drawing:
    """Polylines in a 2D picture frame (cm, y up) with what to draw them as."""

    outlines: list[tuple[str, np.ndarray]]  # (panel name, closed outline (M, 2))
    stitch_marks: list[tuple[int, np.ndarray]]  # (stitch number, polyline (k, 2)) for the flat view
    labels: list[tuple[str, np.ndarray]]  # (text, position (2,))
    frame: tuple[float, float, float, float]


def flat_layout(spec: Specification, gap_cm: float = 6.0) -> dict[str, np.ndarray]:
    """2D offsets (cm) that lay the panels out in rows without overlap, in panel order."""
    panels = spec.pattern.panels
    order = [n for n in spec.pattern.panel_order if n in panels] + [n for n in panels if n not in spec.pattern.panel_order]
    boxes = {n: (np.min(panels[n].vertices, axis=0), np.max(panels[n].vertices, axis=0)) for n in order}
    total = sum(float(np.prod(hi - lo + gap_cm)) for lo, hi in boxes.values())
    row_width = max(max(float(hi[0] - lo[0]) for lo, hi in boxes.values()), 1.6 * float(np.sqrt(total)))
    offsets, x, y, row_height = {}, 0.0, 0.0, 0.0
    for name in order:
        lo, hi = boxes[name]
        width, height = float(hi[0] - lo[0]), float(hi[1] - lo[1])
        if x > 0 and x + width > row_width:
            x, y, row_height = 0.0, y - row_height - gap_cm, 0.0
        offsets[name] = np.array([x - lo[0], y - hi[1]])
        x += width + gap_cm
        row_height = max(row_height, height)
    return offsets


def pattern_drawing(spec: Specification, view: str = "flat") -> Drawing:
    """The polylines of a view of the pattern."""
    if view not in VIEWS:
        raise ValueError(f"view must be one of {VIEWS}, not {view!r}")
    panels = spec.pattern.panels
    outlines, labels, marks = [], [], []
    if view == "flat":
        offsets = flat_layout(spec)
        edge_points = {}
        for name, panel in panels.items():
            pieces = [p + offsets[name] for p in edge_polylines(panel, 16)]
            edge_points[name] = pieces
            outline = outline_of_polylines(pieces)
            outlines.append((name, outline))
            labels.append((name, outline.mean(axis=0)))
        for number, stitch in enumerate(spec.pattern.stitches):
            for side in stitch[:2]:
                if side.panel in edge_points and 0 <= side.edge < len(edge_points[side.panel]):
                    marks.append((number, edge_points[side.panel][side.edge]))
        all_points = np.concatenate([o for _, o in outlines]) if outlines else np.zeros((1, 2))
        lo, hi = all_points.min(axis=0) - 4.0, all_points.max(axis=0) + 4.0
        return Drawing(outlines, marks, labels, (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])))

    placed = []
    for name, panel in panels.items():
        rotation = euler_to_matrix(panel.rotation)
        outline_2d = outline_of_polylines(edge_polylines(panel, 16))
        world = panel_to_world(outline_2d, rotation, panel.translation)  # (M, 3)
        placed.append((float(world[:, 2].mean()), name, world))
    # Painter's order: the panels nearest to the viewer are drawn last.
    placed.sort(key=lambda item: item[0] if view == "front" else -item[0])
    for _, name, world in placed:
        xy = world[:, :2].copy()
        if view == "back":
            xy[:, 0] = -xy[:, 0]
        outlines.append((name, xy))
    return Drawing(outlines, [], [], BODY_FRAME_CM)


def render_svg(spec: Specification, view: str = "flat", width_px: int = 800) -> str:
    """An SVG document of the view: filled panels, their names and stitch marks (flat view)."""
    drawing = pattern_drawing(spec, view)
    x0, y0, x1, y1 = drawing.frame
    scale = width_px / (x1 - x0)
    height_px = int(round((y1 - y0) * scale))

    def path(points: np.ndarray, closed: bool) -> str:
        px = (points[:, 0] - x0) * scale
        py = (y1 - points[:, 1]) * scale
        body = " L".join(f"{a:.2f},{b:.2f}" for a, b in zip(px, py))
        return f"M{body}{' Z' if closed else ''}"

    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width_px}" height="{height_px}" '
        f'viewBox="0 0 {width_px} {height_px}">',
        f'<rect width="{width_px}" height="{height_px}" fill="white"/>',
    ]
    for name, outline in drawing.outlines:
        parts.append(f'<path d="{path(outline, True)}" fill="#f3ede2" fill-opacity="0.85" stroke="#222" '
                     f'stroke-width="1.2"><title>{escape(name)}</title></path>')
    for number, polyline in drawing.stitch_marks:
        color = STITCH_COLORS[number % len(STITCH_COLORS)]
        parts.append(f'<path d="{path(polyline, False)}" fill="none" stroke="{color}" stroke-width="3" stroke-opacity="0.8"/>')
    for text, position in drawing.labels:
        px, py = (position[0] - x0) * scale, (y1 - position[1]) * scale
        parts.append(f'<text x="{px:.1f}" y="{py:.1f}" font-family="sans-serif" font-size="10" '
                     f'text-anchor="middle" fill="#444">{escape(text)}</text>')
    parts.append("</svg>")
    return "\n".join(parts)


def render_image(spec: Specification, view: str = "flat", width_px: int = 800) -> Image.Image:
    """A Pillow RGB image of the same picture as `render_svg`."""
    drawing = pattern_drawing(spec, view)
    x0, y0, x1, y1 = drawing.frame
    scale = width_px / (x1 - x0)
    height_px = max(1, int(round((y1 - y0) * scale)))
    image = Image.new("RGB", (width_px, height_px), "white")
    draw = ImageDraw.Draw(image)

    def pixels(points: np.ndarray) -> list[tuple[float, float]]:
        return list(zip(((points[:, 0] - x0) * scale).tolist(), ((y1 - points[:, 1]) * scale).tolist()))

    for _, outline in drawing.outlines:
        draw.polygon(pixels(outline), fill=(243, 237, 226), outline=(34, 34, 34), width=2)
    for number, polyline in drawing.stitch_marks:
        color = STITCH_COLORS[number % len(STITCH_COLORS)]
        draw.line(pixels(polyline), fill=color, width=3)
    for text, position in drawing.labels:
        (px, py), = pixels(position[None, :])
        draw.text((px, py), text, fill=(68, 68, 68), anchor="mm")
    return image


def render_png(spec: Specification, view: str = "flat", width_px: int = 800) -> bytes:
    """PNG bytes of `render_image`."""
    buffer = io.BytesIO()
    render_image(spec, view, width_px).save(buffer, format="PNG")
    return buffer.getvalue()
