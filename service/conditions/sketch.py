"""Garment sketches: line drawings of a pattern as worn, their looks and augmentations, and the one
preprocessing step.

`draw_sketch` drapes the panels on the body (`drape.drape_pattern`; `flat=True`: as GarmentCode lays them
out), projects them orthographically onto the frontal plane (front or back view), paints them far-to-near
so that nearer panels hide what is behind them, and strokes every outline and fold line: the result shows
the silhouette, the visible seams and the folds. It draws in the body frame (`BODY_FRAME_CM`), the same for
every garment, in one of four looks: clean line art, pencil strokes of varying pressure, the edge map of a
synthetic photo, or a fashion flat (the silhouette with a few of the seams, mirrored to be symmetric, as
people draw garments).

`preprocess_sketch` turns *any* image into the model's input: ink = 1 on a 0 background, cropped to the
drawing and centred in a square. Training runs every drawing through it exactly as the service runs an
upload, so a user's drawing, which never knows our body frame, looks like the training data: the model reads
proportions (a mini skirt is wide and short, a maxi skirt tall) and takes absolute size from the body.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from PIL import Image, ImageDraw, ImageFilter

from ..pattern.geometry import outline
from .drape import BodyProxy, drape_pattern
from ..pattern.panel_slots import panel_label
from ..pattern.placement import euler_to_matrix, panel_to_world
from ..pattern.render import BODY_FRAME_CM
from ..pattern.spec import Specification

SKETCH_SIZE = 128  # model input: (128, 128) float32, ink 1, paper 0
CANVAS_PX = 256  # training drawings are made at twice the input size, then preprocessed
SKETCH_VIEWS = ("front", "back")
INK_FLOOR = 0.12  # ink below this (paper texture, JPEG noise) is paper
MARGIN = 0.06  # of the square's side, around the cropped drawing
LOOKS = ("line", "pencil", "edges", "flat")
LOOK_WEIGHTS = (0.35, 0.25, 0.15, 0.25)  # of random styles


class SketchError(ValueError):
    """An image that holds no usable drawing."""


# ----------------------------------------------------------------------------------------------------------
# Projection of the placed panels: flat as GarmentCode lays them out, or draped on the body
# ----------------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ProjectedPanel:
    """One panel on the frontal plane (cm): its closed outline (M, 2) and open lines drawn on it (folds)."""

    outline: np.ndarray
    lines: tuple[np.ndarray, ...] = ()


def _views(placed: list[tuple[np.ndarray, list[np.ndarray]]], on_top: list[bool] | None = None) -> dict[str, list[ProjectedPanel]]:
    """World outlines (M, 3) with their lines -> both views, far panels first; the back view is seen from
    behind: x mirrored and the painter's order reversed. Panels marked `on_top` (sleeves as worn) are drawn after
    all others in both views: an arm at the side hides the torso behind it from the front and from the back, though
    its panels' mean depth lies between the bodice's front and back."""
    on_top = on_top or [False] * len(placed)
    order = sorted(zip(placed, on_top), key=lambda item: float(item[0][0][:, 2].mean()))  # far from a front viewer first
    mirror = np.array([-1.0, 1.0])

    def view(items, scale) -> list[ProjectedPanel]:
        items = [item for item, top in items if not top] + [item for item, top in items if top]
        return [ProjectedPanel(world[:, :2] * scale, tuple(line[:, :2] * scale for line in lines)) for world, lines in items]

    return {"front": view(order, np.array([1.0, 1.0])), "back": view(order[::-1], mirror)}


def projected_views(spec: Specification, samples_per_edge: int = 12) -> dict[str, list[ProjectedPanel]]:
    """For each view, every panel laid out flat where GarmentCode places it, far panels first."""
    placed = []
    for panel in spec.pattern.panels.values():
        outline_2d = outline(panel, samples_per_edge)  # (M, 2)
        placed.append((panel_to_world(outline_2d, euler_to_matrix(panel.rotation), panel.translation), []))
    return _views(placed)


def draped_views(spec: Specification, body: Mapping[str, float] | None = None, proxy: BodyProxy | None = None,
                 folds: bool = True) -> dict[str, list[ProjectedPanel]]:
    """For each view, every panel as worn on the body (`drape.drape_pattern`), far panels first."""
    placed, on_top = [], []
    for p in drape_pattern(spec, body, proxy, folds=folds):
        parts = [(p.outline, p.folds)] if not p.surface else [(part, []) for part in p.surface]
        placed += parts
        on_top += [panel_label(p.name) == "arm"] * len(parts)  # sleeves and their cuffs
    return _views(placed, on_top)


def sketch_views(spec: Specification, view: str, body: Mapping[str, float] | None = None, flat: bool = False) -> list[ProjectedPanel]:
    """The panels of one view: draped on the body (the default), or laid out flat."""
    if view not in SKETCH_VIEWS:
        raise ValueError(f"view must be one of {SKETCH_VIEWS}, not {view!r}")
    return (projected_views(spec) if flat else draped_views(spec, body))[view]


# ----------------------------------------------------------------------------------------------------------
# Drawing, clean or augmented
# ----------------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class StrokeStyle:
    """How a drawing is made: a clean one is the default; `random_style` draws hand-made looking ones."""

    look: str = "line"  # one of LOOKS: clean line art, pencil strokes of varying pressure, an edge map of a photo, a flat
    width_px: float = 2.0
    jitter_cm: float = 0.0  # smooth wobble of the stroke
    rotation_deg: float = 0.0
    scale: tuple[float, float] = (1.0, 1.0)
    shear: float = 0.0
    shift_px: tuple[float, float] = (0.0, 0.0)
    break_fraction: float = 0.0  # of the stroke length left out, in short gaps
    double_offset_px: float = 0.0  # a second, offset stroke (sketchy redrawing); 0 = none
    ink_level: float = 1.0  # darkness of the strokes
    paper_level: float = 0.0  # brightness of the paper in "ink" units (0 = white paper)
    blur_px: float = 0.0
    noise: float = 0.0
    closing_px: int = 0  # morphological closing of the ink (fills tiny gaps, thickens corners)
    seam_share: float = 1.0  # "flat": the share of panel outlines drawn inside the silhouette
    symmetric: bool = False  # "flat": the drawing is mirrored about the body's centre line and joined
    details: bool = False  # "flat": what people add to a flat: hem and neckline bands, pockets, buttons
    light_on_dark: bool = False
    tint: tuple[float, float, float] = (0.0, 0.0, 0.0)  # colour of the ink, 0 = black


def random_style(rng: np.random.Generator) -> StrokeStyle:
    """A random drawing style: clean line art, hand drawings and edge maps of photos all fall in it."""
    look = str(rng.choice(LOOKS, p=LOOK_WEIGHTS))
    return StrokeStyle(
        look=look,
        width_px=float(rng.uniform(1.0, 5.0)) if look != "edges" else float(rng.uniform(1.0, 2.0)),
        jitter_cm=float(rng.choice([0.0, rng.uniform(0.1, 1.2)], p=[0.3, 0.7])),
        rotation_deg=float(rng.normal(0.0, 2.5)),
        scale=(float(rng.uniform(0.9, 1.1)), float(rng.uniform(0.9, 1.1))),
        shear=float(rng.normal(0.0, 0.04)),
        shift_px=(float(rng.normal(0.0, 4.0)), float(rng.normal(0.0, 4.0))),
        break_fraction=float(rng.choice([0.0, rng.uniform(0.05, 0.3)], p=[0.6, 0.4])),
        double_offset_px=float(rng.choice([0.0, rng.uniform(1.0, 3.5)], p=[0.7, 0.3])),
        ink_level=float(rng.uniform(0.55, 1.0)),
        paper_level=float(rng.choice([0.0, rng.uniform(0.0, 0.2)], p=[0.5, 0.5])),
        blur_px=float(rng.choice([0.0, rng.uniform(0.3, 1.2)], p=[0.5, 0.5])),
        noise=float(rng.choice([0.0, rng.uniform(0.01, 0.08)], p=[0.5, 0.5])),
        closing_px=int(rng.choice([0, 3], p=[0.9, 0.1])),
        light_on_dark=bool(rng.random() < (0.5 if look == "edges" else 0.15)),  # edge detectors draw white on black
        tint=tuple(float(v) for v in (rng.uniform(0.0, 0.5, 3) if rng.random() < 0.3 else np.zeros(3))),
        seam_share=float(rng.uniform(0.1, 0.8)) if look == "flat" else 1.0,
        symmetric=bool(look == "flat" and rng.random() < 0.75),
        details=bool(look == "flat" and rng.random() < 0.6),
    )


def _to_pixels(points_cm: np.ndarray, style: StrokeStyle, canvas_px: int) -> np.ndarray:
    """Body-frame cm (M, 2), y up -> canvas pixels (M, 2), y down, with the style's small affine change."""
    x0, y0, x1, y1 = BODY_FRAME_CM
    side = max(x1 - x0, y1 - y0)
    centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
    p = (points_cm - centre) / side  # (M, 2) in [-0.5, 0.5]
    angle = np.deg2rad(style.rotation_deg)
    linear = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]) @ np.array(
        [[style.scale[0], style.shear], [0.0, style.scale[1]]]
    )
    p = p @ linear.T
    pixels = np.empty_like(p)
    pixels[:, 0] = (p[:, 0] + 0.5) * canvas_px + style.shift_px[0]
    pixels[:, 1] = (0.5 - p[:, 1]) * canvas_px + style.shift_px[1]
    return pixels


def _wobble(outline: np.ndarray, jitter_cm: float, rng: np.random.Generator) -> np.ndarray:
    """A smooth random displacement along a closed outline (M, 2): noise averaged over neighbours."""
    noise = rng.normal(0.0, jitter_cm, outline.shape)  # (M, 2)
    kernel = np.ones(5) / 5.0
    smooth = np.stack([np.convolve(np.pad(noise[:, k], 2, mode="wrap"), kernel, "valid") for k in range(2)], axis=1)
    return outline + smooth * np.sqrt(5.0)


def _pressure(n: int, rng: np.random.Generator) -> np.ndarray:
    """A pencil's pressure along n segments: smooth noise in [0.3, 1]."""
    knots = rng.uniform(0.3, 1.0, max(2, n // 6 + 2))
    return np.interp(np.linspace(0, len(knots) - 1, n), np.arange(len(knots)), knots)


def _stroke(draw: ImageDraw.ImageDraw, pixels: np.ndarray, style: StrokeStyle, rng: np.random.Generator, closed: bool = True) -> None:
    """Stroke a polyline (closed unless told), leaving out short pieces when the style breaks strokes; a pencil
    varies its pressure (darkness and width) along the stroke."""
    path = np.vstack([pixels, pixels[:1]]) if closed else pixels
    width = max(1, int(round(style.width_px)))
    segments = len(path) - 1
    if segments < 1:
        return
    if style.look == "pencil":
        keep = rng.random(segments) >= style.break_fraction
        for k, pressure in zip(range(segments), _pressure(segments, rng)):
            if keep[k]:
                draw.line([tuple(path[k]), tuple(path[k + 1])], fill=int(255 * pressure),
                          width=max(1, int(round(style.width_px * (0.5 + 0.7 * pressure)))))
        return
    if style.break_fraction <= 0.0:
        draw.line(path.ravel().tolist(), fill=255, width=width, joint="curve")
        return
    keep = rng.random(segments) >= style.break_fraction
    run: list[tuple[float, float]] = []
    for k in range(segments):
        if keep[k]:
            run = run or [tuple(path[k])]
            run.append(tuple(path[k + 1]))
        elif run:
            draw.line(run, fill=255, width=width, joint="curve")
            run = []
    if run:
        draw.line(run, fill=255, width=width, joint="curve")


def draw_sketch(
    spec: Specification,
    view: str = "front",
    style: StrokeStyle | None = None,
    rng: np.random.Generator | None = None,
    canvas_px: int = CANVAS_PX,
    body: Mapping[str, float] | None = None,
    flat: bool = False,
) -> Image.Image:
    """A line drawing of the pattern as worn on the body (or laid out flat) in the body frame, dark ink on light
    paper unless styled."""
    return draw_outlines(sketch_views(spec, view, body, flat), style, rng, canvas_px)


def _photo_edges(panels: list[ProjectedPanel], style: StrokeStyle, rng: np.random.Generator, canvas_px: int) -> Image.Image:
    """The ink of an edge detector run on a photo of the garment: panels filled in shades of one fabric on a
    light ground, fold lines as shadows, texture noise and blur; ink where the brightness changes sharply."""
    photo = Image.new("L", (canvas_px, canvas_px), int(rng.uniform(200, 250)))
    draw = ImageDraw.Draw(photo)
    base = rng.uniform(60, 170)
    for panel in panels:
        pixels = _to_pixels(panel.outline, style, canvas_px)
        draw.polygon(pixels.ravel().tolist(), fill=int(np.clip(base + rng.normal(0, 18), 20, 235)))
        for line in panel.lines:
            draw.line(_to_pixels(line, style, canvas_px).ravel().tolist(), fill=int(max(base - 40, 5)), width=2)
    texture = rng.normal(0.0, rng.uniform(2.0, 6.0), (canvas_px, canvas_px)).astype(np.float32)  # weave, grain
    noisy = Image.fromarray(np.clip(np.asarray(photo, dtype=np.float32) + texture, 0, 255).astype(np.uint8), "L")
    image = np.asarray(noisy.filter(ImageFilter.GaussianBlur(1.2)), dtype=np.float32)
    gradient = np.zeros_like(image)
    gradient[:, 1:] += np.abs(np.diff(image, axis=1))
    gradient[1:, :] += np.abs(np.diff(image, axis=0))
    edges = (gradient > rng.uniform(9.0, 14.0)).astype(np.uint8) * 255
    if style.width_px >= 1.5:
        edges = max_filter(edges, 2)
    return Image.fromarray(edges, "L")


def _mirrored(panels: list[ProjectedPanel]) -> list[ProjectedPanel]:
    """The panels mirrored about the body's centre line (x = 0), in the same painter's order."""
    mirror = np.array([-1.0, 1.0])
    return [ProjectedPanel(p.outline * mirror, tuple(line * mirror for line in p.lines)) for p in panels]


def _flat_ink(panels: list[ProjectedPanel], style: StrokeStyle, rng: np.random.Generator, canvas_px: int) -> Image.Image:
    """A fashion flat: the garment's silhouette always, each panel's outline only with `seam_share`, fold lines
    rarely; with `symmetric`, the drawing and its mirror image joined, as flats are drawn. People draw a
    garment's outline and its main seams, not every dart and construction seam of the pattern."""
    width = max(1, int(round(style.width_px)))
    mask = Image.new("L", (canvas_px, canvas_px), 0)
    ink = np.zeros((canvas_px, canvas_px), dtype=np.uint8)
    draw_folds = rng.random() < 0.2
    thin = dataclasses.replace(style, width_px=max(1.0, style.width_px * 0.6))  # folds: thinner strokes
    for side in ([panels, _mirrored(panels)] if style.symmetric else [panels]):
        side_ink = Image.new("L", (canvas_px, canvas_px), 0)
        draw, draw_mask = ImageDraw.Draw(side_ink), ImageDraw.Draw(mask)
        for panel in side:
            outline = _wobble(panel.outline, style.jitter_cm, rng) if style.jitter_cm > 0.0 else panel.outline
            pixels = _to_pixels(outline, style, canvas_px)
            draw_mask.polygon(pixels.ravel().tolist(), fill=255)
            draw.polygon(pixels.ravel().tolist(), fill=0)  # a nearer panel hides the seams behind it
            if rng.random() < style.seam_share:
                _stroke(draw, pixels, style, rng)
            for line in panel.lines if draw_folds else ():
                _stroke(draw, _to_pixels(line, style, canvas_px), thin, rng, closed=False)
        ink = np.maximum(ink, np.asarray(side_ink))
    filled = np.asarray(mask)
    eroded = 255 - max_filter(255 - filled, 2 * width + 1)  # (H, W): the silhouette shrunk by the stroke width
    silhouette = np.where(filled > eroded, 255, 0).astype(np.uint8)
    ink = np.maximum(ink, silhouette)
    if style.details and filled.any():
        ink = np.maximum(ink, _flat_details(filled > 0, width, style.symmetric, rng))
    return Image.fromarray(ink, "L")


def _shifted(mask: np.ndarray, dy: int) -> np.ndarray:
    """mask (H, W) bool moved by dy rows (positive: down), with False shifted in."""
    out = np.zeros_like(mask)
    if dy > 0:
        out[dy:] = mask[:-dy]
    elif dy < 0:
        out[:dy] = mask[-dy:]
    else:
        out[:] = mask
    return out


def _flat_details(filled: np.ndarray, width: int, symmetric: bool, rng: np.random.Generator) -> np.ndarray:
    """The small things people draw on a flat, inside the garment's silhouette `filled` (H, W) bool: a band along
    the hems (topstitching, ribbing), a band at the neckline, patch or kangaroo pockets, a button placket.
    Returns ink (H, W) uint8. They say nothing about the garment's type, so a reader learns to look past them."""
    rows, cols = np.nonzero(filled.any(axis=1))[0], np.nonzero(filled.any(axis=0))[0]
    top, bottom, left, right = rows[0], rows[-1], cols[0], cols[-1]
    height, span = max(bottom - top, 1), max(right - left, 1)
    centre = (left + right) / 2.0
    ink = Image.new("L", filled.shape[::-1], 0)
    draw = ImageDraw.Draw(ink)
    lines = np.zeros_like(filled)
    if rng.random() < 0.6:  # a band along every lower edge: each point d above the hem
        d = int(rng.uniform(0.02, 0.06) * height) + width
        lines |= filled & ~_shifted(filled, -d) & _shifted(filled, -(d - width))
    if rng.random() < 0.4:  # a neckline band, across the middle of the top edge
        d = int(rng.uniform(0.015, 0.04) * height) + width
        band = filled & ~_shifted(filled, d) & _shifted(filled, d - width)
        x = np.arange(filled.shape[1])
        lines |= band & (np.abs(x - centre) < 0.18 * span)[None, :]
    inside = filled & _shifted(filled, height // 8) & _shifted(filled, -height // 8)
    for _ in range(int(rng.choice([0, 1, 2], p=[0.4, 0.35, 0.25]))):  # pockets (a mirrored pair on a symmetric flat)
        w, h = rng.uniform(0.12, 0.3) * span, rng.uniform(0.06, 0.16) * height
        y0, y1 = top + 0.25 * height, bottom - 0.15 * height - h
        x0, x1 = left + 0.05 * span, right - 0.05 * span - w
        if y1 <= y0 or x1 <= x0:
            continue
        x, y = rng.uniform(x0, x1), rng.uniform(y0, y1)
        boxes = [(x, y)] + ([(2 * centre - x - w, y)] if symmetric and abs(x + w / 2 - centre) > w else [])
        for bx, by in boxes:
            corners = np.array([[bx, by], [bx + w, by + h]]).round().astype(int)
            (cx0, cy0), (cx1, cy1) = np.clip(corners, 0, np.array(filled.shape[::-1]) - 1)
            if inside[cy0, cx0] and inside[cy1, cx1] and inside[cy0, cx1] and inside[cy1, cx0]:
                draw.rectangle([cx0, cy0, cx1, cy1], outline=255, width=max(1, width - 1))
    if rng.random() < 0.3:  # a button placket down the centre line
        x = int(round(centre))
        column = np.nonzero(inside[:, x])[0]
        if len(column) > 2:
            draw.line([(x, int(column[0])), (x, int(column[-1]))], fill=255, width=max(1, width - 1))
            for y in np.arange(column[0] + 4, column[-1], max(4.0, 0.08 * height)):
                r = max(1, width)
                draw.ellipse([x + 2 * r - r, y - r, x + 2 * r + r, y + r], outline=255)
    return np.maximum(np.asarray(ink), np.where(lines, 255, 0).astype(np.uint8))


def draw_outlines(
    panels: list[ProjectedPanel],
    style: StrokeStyle | None = None,
    rng: np.random.Generator | None = None,
    canvas_px: int = CANVAS_PX,
) -> Image.Image:
    """Projected panels (far first, cm) -> an "L" or "RGB" image; one projection serves many styles."""
    style = style or StrokeStyle()
    rng = rng or np.random.default_rng(0)
    if style.look not in LOOKS:
        raise ValueError(f"look must be one of {LOOKS}, not {style.look!r}")
    if style.look == "edges":
        ink = _photo_edges(panels, style, rng, canvas_px)
    elif style.look == "flat":
        ink = _flat_ink(panels, style, rng, canvas_px)
    else:
        ink = Image.new("L", (canvas_px, canvas_px), 0)
        draw = ImageDraw.Draw(ink)
        thin = dataclasses.replace(style, width_px=max(1.0, style.width_px * 0.6))  # folds: thinner strokes
        for panel in panels:
            outline, lines = panel.outline, list(panel.lines)
            if style.jitter_cm > 0.0:
                outline = _wobble(outline, style.jitter_cm, rng)
            pixels = _to_pixels(outline, style, canvas_px)
            # Paper first: a nearer panel hides the strokes of the panels behind it.
            draw.polygon(pixels.ravel().tolist(), fill=0)
            _stroke(draw, pixels, style, rng)
            if style.double_offset_px > 0.0:
                offset = rng.normal(0.0, style.double_offset_px, 2)
                _stroke(draw, pixels + offset, style, rng)
            for line in lines:
                _stroke(draw, _to_pixels(line, style, canvas_px), thin, rng, closed=False)
    if style.closing_px:
        closed = -max_filter(-max_filter(np.asarray(ink, dtype=np.int16), style.closing_px), style.closing_px)
        ink = Image.fromarray(closed.astype(np.uint8), "L")
    if style.blur_px > 0.0:
        ink = ink.filter(ImageFilter.GaussianBlur(style.blur_px))
    if style.ink_level < 1.0 or style.paper_level > 0.0:
        # Ink darkness and grey paper as one lookup table over the 8-bit ink.
        table = np.maximum(np.arange(256) * style.ink_level, style.paper_level * 255.0)
        ink = ink.point([int(round(v)) for v in table])
    amount = np.asarray(ink, dtype=np.float32)  # (H, W) in 0..255
    if style.noise > 0.0:
        amount = np.clip(amount + rng.standard_normal(amount.shape, dtype=np.float32) * (style.noise * 255.0), 0.0, 255.0)
    if not any(style.tint):
        paper = 255.0 - amount if not style.light_on_dark else amount
        return Image.fromarray(paper.astype(np.uint8), "L")
    amount = amount[..., None] / 255.0  # (H, W, 1)
    rgb = (1.0 - amount) + amount * np.asarray(style.tint, dtype=np.float32)  # (H, W, 3) dark on light
    if style.light_on_dark:
        rgb = 1.0 - rgb
    return Image.fromarray(np.round(rgb * 255.0).astype(np.uint8), "RGB")


# ----------------------------------------------------------------------------------------------------------
# The one preprocessing step, for training drawings and uploads alike
# ----------------------------------------------------------------------------------------------------------

def max_filter(image: np.ndarray, size: int) -> np.ndarray:
    """Grey dilation of a 2D array by a size x size square (edges padded by repetition), separably in numpy:
    an order of magnitude faster than Pillow's rank filter for the small kernels drawings need."""
    before, after = (size - 1) // 2, size // 2
    out = image
    for axis in (0, 1):
        padded = np.pad(out, [(before, after) if a == axis else (0, 0) for a in (0, 1)], mode="edge")
        n = out.shape[axis]
        result = np.take(padded, np.arange(n), axis=axis)
        for k in range(1, size):
            result = np.maximum(result, np.take(padded, np.arange(k, k + n), axis=axis))
        out = result
    return out


def _percentile_u8(values: np.ndarray, q: float) -> float:
    """The q-th percentile (0..100) of uint8 values, from their histogram (much cheaper than a sort)."""
    counts = np.cumsum(np.bincount(values.ravel(), minlength=256))
    return float(np.searchsorted(counts, counts[-1] * q / 100.0))


def ink_map(image: Image.Image) -> np.ndarray:
    """Any image -> ink amount (H, W) float32 in [0, 1]: the paper is read from the border, either polarity."""
    if image.mode in ("RGBA", "LA", "PA") or (image.mode == "P" and "transparency" in image.info):
        # A transparent background is paper; composite onto white so dark strokes stay ink.
        rgba = image.convert("RGBA")
        white = Image.new("RGBA", rgba.size, (255, 255, 255, 255))
        image = Image.alpha_composite(white, rgba)
    luminance = np.asarray(image.convert("L"))  # (H, W) uint8
    border = np.concatenate([luminance[0], luminance[-1], luminance[:, 0], luminance[:, -1]])
    paper = float(np.median(border))
    if paper < 128.0:  # light strokes on a dark ground
        luminance, paper = 255 - luminance, 255.0 - paper
    # The darkest 1 in 2,000 pixels stands for full ink: a light pencil sketch on a big scan can cover well
    # under 1% of it, and a higher percentile would land on the paper grain and blow it up into ink.
    darkest = _percentile_u8(luminance, 0.05)
    contrast = max(paper - darkest, 40.0)
    table = np.clip((paper - np.arange(256, dtype=np.float32)) / contrast, 0.0, 1.0)  # luminance -> ink
    table[table < INK_FLOOR] = 0.0
    return table[luminance]


def _ink_extent(ink: np.ndarray) -> tuple[int, int, int, int]:
    """(top, bottom, left, right) of the drawing. Noise specks must not stretch the crop, so the extent is
    read from the ink eroded by a 2x2 block (strokes of 2 px and more survive it, isolated specks do not),
    or from the raw ink when the strokes are all thinner than that."""
    raw = ink > 0.3
    eroded = raw[:-1, :-1] & raw[1:, :-1] & raw[:-1, 1:] & raw[1:, 1:]  # (H-1, W-1)
    strong = eroded if eroded.sum() >= 8 else raw
    if strong.sum() < 8:
        raise SketchError("the sketch has no visible lines: draw dark strokes on a light background or the reverse")
    rows = np.nonzero(strong.any(axis=1))[0]
    cols = np.nonzero(strong.any(axis=0))[0]
    extra = 1 if strong is eroded else 0  # an eroded pixel stands for its 2x2 block
    return int(rows.min()), int(rows.max()) + 1 + extra, int(cols.min()), int(cols.max()) + 1 + extra


def preprocess_sketch(image: Image.Image, size: int = SKETCH_SIZE) -> np.ndarray:
    """Any image (size, aspect, colour, polarity) -> the model's sketch input (size, size) float32, ink 1.

    The drawing is cropped to its ink, centred in a square with a margin, and resized; strokes are
    thickened before a large downscale so that thin lines of a big image survive at the input size.
    """
    ink = ink_map(image)  # (H, W)
    top, bottom, left, right = _ink_extent(ink)
    ink = ink[top:bottom, left:right]
    h, w = ink.shape
    side = int(np.ceil(max(h, w) / (1.0 - 2.0 * MARGIN)))
    square = np.zeros((side, side), dtype=np.uint8)
    y, x = (side - h) // 2, (side - w) // 2
    square[y : y + h, x : x + w] = np.round(ink * 255.0).astype(np.uint8)
    picture = Image.fromarray(square, "L")
    factor = side / size
    if factor > 2.0:
        # Keep about a 1.5 px stroke after the reduction: dilate by the reduction factor first.
        kernel = int(factor * 0.75) * 2 + 1
        picture = Image.fromarray(max_filter(np.asarray(picture), min(kernel, 15)), "L")
    picture = picture.resize((size, size), Image.Resampling.BOX if factor > 1.0 else Image.Resampling.BILINEAR)
    out = np.asarray(picture)  # (size, size) uint8
    inked = out[out > 0]
    peak = _percentile_u8(inked, 99.0) if inked.size else 255.0
    return np.clip(out.astype(np.float32) / max(peak, 64.0), 0.0, 1.0)


def sketch_input(spec: Specification, view: str, style: StrokeStyle | None = None, rng: np.random.Generator | None = None,
                 body: Mapping[str, float] | None = None) -> np.ndarray:
    """The model input (SKETCH_SIZE, SKETCH_SIZE) of one drawing of the pattern as worn: draw, then preprocess."""
    return preprocess_sketch(draw_sketch(spec, view, style, rng, body=body))


def clean_drawings(spec: Specification, body: Mapping[str, float] | None = None) -> dict[str, np.ndarray]:
    """The model inputs (SKETCH_SIZE, SKETCH_SIZE) of the clean line drawings of both views, from one drape: the
    drawings the evaluation asks for a sample with."""
    views = draped_views(spec, body)
    return {view: preprocess_sketch(draw_outlines(views[view], StrokeStyle())) for view in SKETCH_VIEWS}
