"""Test flats: fashion flats (front view) drawn procedurally the way people draw them, in several hands.

    python benchmarks/flats.py --out DIR [--seeds 1] [--sheet docs/test_flats.png]

The sketches the model trains on are projections of GarmentCode patterns (`service/conditions/sketch.py`);
a user draws something else: a fashion flat, the garment laid flat and seen from the front, with its
silhouette, its seams and a few details (collar, buttons, pockets, gathers). These flats are that other
kind of drawing, made without any pattern, so that `benchmarks/sketch_recognition.py` can check that
sketch-only generation recognises the garment from drawings made elsewhere.

Each garment is a list of strokes in cm (x right, y down, origin at the top centre of the garment), drawn as
a person would (outline, seams, details). Each style renders them in one hand, with its own seeded
variation: canvas size and aspect, placement, stroke width, wobble, breaks, colour and paper.

`FLATS` lists (name, expected) with the four properties the recognition check scores (`EXPECTED_SCHEMA`);
`draw_flat(name, style, seed)` is the drawing, a PIL image; `contact_sheet()` is docs/test_flats.png.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFilter

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from service.conditions.sketch import preprocess_sketch  # noqa: E402

# ----------------------------------------------------------------------------------------------------------
# What each flat is: the four checked properties, in GarmentAttributes words
# ----------------------------------------------------------------------------------------------------------

# kind: GarmentAttributes.kind; sleeves: a sleeve_length other than "sleeveless"; hood: GarmentAttributes.hood;
# bottom: GarmentAttributes.bottom coarsened to "skirt" (any skirt), "pants", or None (no bottom).
EXPECTED_SCHEMA: dict[str, tuple] = {
    "kind": ("top", "skirt", "pants", "dress"),
    "sleeves": (True, False),
    "hood": (True, False),
    "bottom": ("skirt", "pants", None),
}


def _expected(kind: str, sleeves: bool = False, hood: bool = False, bottom: str | None = None) -> dict:
    return {"kind": kind, "sleeves": sleeves, "hood": hood, "bottom": bottom}


FLATS: list[tuple[str, dict]] = [
    ("t-shirt", _expected("top", sleeves=True)),
    ("tank top", _expected("top")),
    ("hoodie", _expected("top", sleeves=True, hood=True)),
    ("shirt dress", _expected("dress", sleeves=True, bottom="skirt")),  # a knee-length shirt, belted: a skirt below the belt
    ("a-line skirt", _expected("skirt", bottom="skirt")),
    ("pencil skirt", _expected("skirt", bottom="skirt")),
    ("tiered skirt", _expected("skirt", bottom="skirt")),
    ("long pants", _expected("pants", bottom="pants")),
    ("shorts", _expected("pants", bottom="pants")),
    ("strapless dress", _expected("dress", bottom="skirt")),  # a strapless bodice sewn to a full gathered skirt
]
FLAT_NAMES: tuple[str, ...] = tuple(name for name, _ in FLATS)

# ----------------------------------------------------------------------------------------------------------
# Garments as strokes (cm, y down)
# ----------------------------------------------------------------------------------------------------------

OUTLINE, SEAM, DETAIL = "outline", "seam", "detail"  # how prominent a stroke is; some hands draw details finer


@dataclass(frozen=True)
class Stroke:
    """One pen-down line of a flat: points (N, 2) in cm; closed strokes return to their start."""

    points: np.ndarray
    closed: bool = False
    role: str = OUTLINE


def _cubic(p0, p1, p2, p3, n: int = 12) -> np.ndarray:
    """A cubic Bezier curve (n, 2) from p0 to p3."""
    t = np.linspace(0.0, 1.0, n)[:, None]
    p0, p1, p2, p3 = (np.asarray(p, dtype=float) for p in (p0, p1, p2, p3))
    return (1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * p1 + 3 * (1 - t) * t**2 * p2 + t**3 * p3


def _path(*pieces) -> np.ndarray:
    """Points and curves joined into one polyline (M, 2), repeated joints dropped."""
    parts = [np.atleast_2d(np.asarray(p, dtype=float)) for p in pieces]
    points = np.concatenate(parts)
    keep = np.ones(len(points), dtype=bool)
    keep[1:] = np.any(np.abs(np.diff(points, axis=0)) > 1e-9, axis=1)
    return points[keep]


def _mirror(points: np.ndarray) -> np.ndarray:
    return np.asarray(points, dtype=float) * np.array([-1.0, 1.0])


def _symmetric(left_half: np.ndarray) -> np.ndarray:
    """A closed outline (M, 2) from its left half, drawn from the top centre (x = 0) round to the bottom centre."""
    return _path(left_half, _mirror(left_half)[::-1][1:-1])


def _both_sides(points, closed: bool = False, role: str = SEAM) -> list[Stroke]:
    """A stroke on the left and its mirror image on the right."""
    points = np.asarray(points, dtype=float)
    return [Stroke(points, closed, role), Stroke(_mirror(points), closed, role)]


def _circle(center, radius: float, n: int = 10) -> np.ndarray:
    angle = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return np.asarray(center, dtype=float) + radius * np.stack([np.cos(angle), np.sin(angle)], axis=1)


def _scallops(x0: float, x1: float, y: float, depth: float, count: int) -> np.ndarray:
    """A wavy hem from x0 to x1 at height y (cm): `count` shallow arcs hanging `depth` cm."""
    x = np.linspace(x0, x1, count * 6 + 1)
    return np.stack([x, y + depth * np.abs(np.sin(np.pi * count * (x - x0) / (x1 - x0)))], axis=1)


def t_shirt() -> list[Stroke]:
    """Short sleeves out to the sides, a ribbed crew neck, the back neck showing."""
    half = _path(_cubic((0, 9), (-4, 9), (-8, 6), (-9, 0)), (-21, 4), (-35, 19), (-28, 27), (-24, 22), (-25, 68), (0, 68))
    return [
        Stroke(_symmetric(half), closed=True),
        Stroke(_path(_cubic((-9, 0), (-4, 2), (4, 2), (9, 0))), role=SEAM),  # back neckline
        Stroke(_path(_cubic((-10.6, 0.4), (-9.4, 8), (-5, 11.2), (0, 11.2)), _cubic((0, 11.2), (5, 11.2), (9.4, 8), (10.6, 0.4))), role=SEAM),
        *_both_sides(_cubic((-21, 4), (-22, 10), (-23, 17), (-24, 22), 6)),  # sleeve seams
        *_both_sides([(-33.5, 21), (-27.2, 26.2)], role=DETAIL),  # sleeve hem stitching
        Stroke(np.array([(-25, 65.5), (25, 65.5)]), role=DETAIL),  # hem stitching
    ]


def tank_top() -> list[Stroke]:
    """Narrow straps, a deep scoop neck and armholes."""
    half = _path(_cubic((0, 17), (-5, 17), (-7, 8), (-7, 0)), (-12, 0), _cubic((-12, 0), (-12, 14), (-17, 22), (-21, 24)), (-22, 62), (0, 62))
    return [
        Stroke(_symmetric(half), closed=True),
        Stroke(_path(_cubic((-7, 0), (-6, 3), (6, 3), (7, 0))), role=SEAM),  # back neckline between the straps
        Stroke(_path(_cubic((-8.6, 0.3), (-8.6, 10), (-6, 18.6), (0, 18.8)), _cubic((0, 18.8), (6, 18.6), (8.6, 10), (8.6, 0.3))), role=DETAIL),
        *_both_sides(_cubic((-10.6, 0.3), (-10.6, 13), (-15.5, 20.5), (-20.8, 22.4)), role=DETAIL),  # armhole binding
        Stroke(np.array([(-22, 59.5), (22, 59.5)]), role=DETAIL),
    ]


def hoodie() -> list[Stroke]:
    """Long sleeves with cuffs, a hood round the face, drawstrings, a kangaroo pocket and a ribbed hem."""
    half = _path((0, 12), (-10, 2), (-22, 6), (-43, 55), (-44.5, 64), (-37, 65.5), (-36, 57), (-25, 25), (-25, 62), (-24, 71), (0, 71))
    hood = _path(_cubic((-10, 2), (-17, -6), (-17, -26), (0, -29)), _cubic((0, -29), (17, -26), (17, -6), (10, 2)))
    face = _path(_cubic((0, 12), (-8, 4), (-10, -12), (0, -21)), _cubic((0, -21), (10, -12), (8, 4), (0, 12)))
    return [
        Stroke(_symmetric(half), closed=True),
        Stroke(hood),
        Stroke(face, closed=True),
        *_both_sides([(-3, 7), (-3.6, 24)], role=DETAIL),  # drawstrings
        Stroke(np.array([(-12, 42), (12, 42), (18, 60), (-18, 60)]), closed=True, role=SEAM),  # kangaroo pocket
        Stroke(np.array([(-25, 62), (25, 62)]), role=SEAM),  # ribbed hem band
        *_both_sides(_cubic((-22, 6), (-23, 12), (-24, 19), (-25, 25), 6)),  # sleeve seams
        *_both_sides([(-43, 55.5), (-36.2, 57.2)]),  # cuffs
    ]


def shirt_dress() -> list[Stroke]:
    """A knee-length shirt: pointed collar, button placket, short sleeves, a belted waist, a flared hem."""
    half = _path((0, 7), (-7, 0), (-19, 3), (-31, 17), (-25, 24), (-19, 19), (-17, 40), (-26, 100),
                 _cubic((-26, 100), (-15, 102), (-6, 102), (0, 102)))
    buttons = [Stroke(_circle((0.8, y), 0.6, 8), closed=True, role=DETAIL) for y in (13, 22, 31, 50, 60, 70, 80, 90)]
    return [
        Stroke(_symmetric(half), closed=True),
        *_both_sides([(0, 7), (-7.5, -0.5), (-10, 1.5), (-5.5, 11.5)], closed=True, role=SEAM),  # collar points
        Stroke(np.array([(1.6, 8), (1.6, 101.8)]), role=SEAM),  # placket
        *buttons,
        Stroke(np.array([(-17, 38.5), (17, 38.5), (17, 42), (-17, 42)]), closed=True, role=SEAM),  # belt
        *_both_sides(_cubic((-19, 3), (-18, 8), (-18.4, 14), (-19, 19), 6)),  # sleeve seams
        *_both_sides([(-29.6, 18.8), (-24.3, 22.6)], role=DETAIL),  # sleeve hems
        Stroke(np.array([(-14, 14), (-7, 14), (-7, 21), (-14, 21)]), closed=True, role=DETAIL),  # chest pocket
    ]


def a_line_skirt() -> list[Stroke]:
    """A trapezoid under a waistband."""
    return [
        Stroke(np.array([(-17, 0), (17, 0), (17, 5), (-17, 5)]), closed=True),
        Stroke(_path((-17, 5), (-31, 61), _cubic((-31, 61), (-12, 63.5), (12, 63.5), (31, 61)), (17, 5)), closed=True),
        Stroke(np.array([(0, 5), (0, 20)]), role=DETAIL),  # zip
        Stroke(_cubic((-29.5, 58.6), (-11, 61), (11, 61), (29.5, 58.6)), role=DETAIL),  # hem stitching
    ]


def pencil_skirt() -> list[Stroke]:
    """A narrow tube to the knee: waistband, curved hips, darts, a vent."""
    side = _path(_cubic((-16, 4), (-19, 9), (-20, 15), (-19.6, 22)), (-17.5, 62))
    return [
        Stroke(np.array([(-16, 0), (16, 0), (16, 4), (-16, 4)]), closed=True),
        Stroke(_path(side, _mirror(side)[::-1]), closed=True),
        *_both_sides([(-8, 4), (-8.4, 15)], role=DETAIL),  # darts
        Stroke(np.array([(0, 52), (0, 62)]), role=DETAIL),  # vent
    ]


def tiered_skirt() -> list[Stroke]:
    """Three tiers, each wider than the one above, gathered at each seam, a wavy hem."""
    strokes = [
        Stroke(np.array([(-16, 0), (16, 0), (16, 4), (-16, 4)]), closed=True),
        Stroke(np.array([(-16, 4), (16, 4), (21, 22), (-21, 22)]), closed=True),
        Stroke(np.array([(-21, 22), (21, 22), (28, 42), (-28, 42)]), closed=True),
        Stroke(_path((-28, 42), (28, 42), (37, 63), _scallops(37, -37, 63, 1.4, 9)), closed=True),
    ]
    for top, bottom, top_half, bottom_half in ((4, 22, 16, 21), (22, 42, 21, 28), (42, 63, 28, 37)):
        for s in np.linspace(-0.8, 0.8, 7):  # gathers: short lines fanning out under each seam
            x_top = s * top_half
            strokes.append(Stroke(np.array([(x_top, top + 0.8), (x_top * (1 + 0.25 * (bottom_half / top_half - 1)), top + 0.35 * (bottom - top))]), role=DETAIL))
    return strokes


def _trousers(hem_y: float, crotch_y: float, hip: float, hem_outer: float, hem_inner: float) -> list[Stroke]:
    """Waistband and legs: hip is the half width (cm) 18 cm below the waist, hem_outer / hem_inner the hem's ends."""
    half = _path((0, crotch_y), (-hem_inner, hem_y), (-hem_outer, hem_y), (-hip, 18), (-19, 5))  # crotch -> left waist
    legs = _path(_mirror(half[::-1]), half[1:])  # right waist -> right hem -> crotch -> left hem -> left waist
    return [
        Stroke(np.array([(-19, 0), (19, 0), (19, 5), (-19, 5)]), closed=True),  # waistband
        Stroke(legs, closed=True),
        Stroke(_path((3.5, 5), (3.5, crotch_y - 8), _cubic((3.5, crotch_y - 8), (3.5, crotch_y - 5), (1.5, crotch_y - 4), (0, crotch_y - 4))), role=DETAIL),  # fly
        *_both_sides(_cubic((-11, 5), (-13, 9), (-16, 12), (-20, 13)), role=DETAIL),  # pockets
        *_both_sides([(-hem_outer + 0.4, hem_y - 3), (-hem_inner - 0.4, hem_y - 3)], role=DETAIL),  # hems
    ]


def long_pants() -> list[Stroke]:
    """Two long legs from a waistband, the crotch between them."""
    return _trousers(hem_y=102, crotch_y=31, hip=22.5, hem_outer=20.5, hem_inner=4)


def shorts() -> list[Stroke]:
    """Two short, wide legs from a waistband."""
    return _trousers(hem_y=31, crotch_y=23, hip=22, hem_outer=25, hem_inner=3)


def strapless_dress() -> list[Stroke]:
    """A strapless sweetheart bodice over a full, gathered skirt."""
    top = _path(_cubic((-15, 1), (-14, -3), (-9, -4), (-6.5, -2.5)), _cubic((-6.5, -2.5), (-4, -1), (-1, 1), (0, 3.5)))
    bodice = _path(top, _mirror(top)[::-1][1:], (13.5, 25), (-13.5, 25))
    skirt = _path((-13.5, 25), (13.5, 25), (42, 76), _scallops(42, -42, 76, 1.6, 8))
    gathers = [Stroke(np.array([(x, 26), (x * 2.1, 42)]), role=DETAIL) for x in np.linspace(-11, 11, 9)]
    return [
        Stroke(bodice, closed=True),
        Stroke(skirt, closed=True),
        *_both_sides(_cubic((-7, -2), (-8.5, 8), (-7, 16), (-7.5, 25)), role=DETAIL),  # princess seams
        *gathers,
    ]


GARMENTS: dict[str, Callable[[], list[Stroke]]] = {
    "t-shirt": t_shirt, "tank top": tank_top, "hoodie": hoodie, "shirt dress": shirt_dress,
    "a-line skirt": a_line_skirt, "pencil skirt": pencil_skirt, "tiered skirt": tiered_skirt,
    "long pants": long_pants, "shorts": shorts, "strapless dress": strapless_dress,
}

# ----------------------------------------------------------------------------------------------------------
# Stroke geometry shared by the hands
# ----------------------------------------------------------------------------------------------------------


def _densify(points: np.ndarray, closed: bool, step: float) -> np.ndarray:
    """The polyline with each segment cut into pieces of at most `step`; vertices (corners) kept. Closed: end = start."""
    if closed:
        points = np.vstack([points, points[:1]])
    out = [points[:1]]
    for a, b in zip(points[:-1], points[1:]):
        n = max(1, int(np.ceil(np.hypot(*(b - a)) / step)))
        out.append(a + (b - a) * (np.arange(1, n + 1)[:, None] / n))
    return np.concatenate(out)


def _wobble(points: np.ndarray, amplitude: float, correlation: int, rng: np.random.Generator) -> np.ndarray:
    """A smooth random displacement (same units as points) along a densified polyline (M, 2)."""
    if amplitude <= 0.0 or len(points) < 2:
        return points
    noise = rng.normal(0.0, 1.0, (len(points) + 2 * correlation, 2))
    kernel = np.hanning(2 * correlation + 3)[1:-1]
    kernel /= np.sqrt(np.sum(kernel**2))
    smooth = np.stack([np.convolve(noise[:, k], kernel, "same") for k in range(2)], axis=1)[correlation:-correlation]
    return points + amplitude * smooth[: len(points)]


def _corner_pieces(points: np.ndarray, closed: bool, corner_deg: float = 40.0) -> list[np.ndarray]:
    """A stroke cut at its sharp corners: a hand lifts the pen there (closed strokes come back to the start)."""
    if closed:
        points = np.vstack([points, points[:1]])
    d = np.diff(points, axis=0)
    heading = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
    turn = np.abs((np.diff(heading) + 180.0) % 360.0 - 180.0)  # at interior vertices 1..M-2
    cuts = [0, *(np.nonzero(turn > corner_deg)[0] + 1), len(points) - 1]
    return [points[a : b + 1] for a, b in zip(cuts[:-1], cuts[1:]) if b > a]


def _extend(points: np.ndarray, before: float, after: float) -> np.ndarray:
    """An open polyline run on past its ends along its end directions (overshoot at corners)."""
    start_dir = points[0] - points[1]
    end_dir = points[-1] - points[-2]
    start = points[0] + before * start_dir / max(np.hypot(*start_dir), 1e-9)
    end = points[-1] + after * end_dir / max(np.hypot(*end_dir), 1e-9)
    return np.vstack([start, points, end])


def _broken_runs(points: np.ndarray, run: tuple[float, float], gap: tuple[float, float], rng: np.random.Generator) -> list[np.ndarray]:
    """A densified polyline split into drawn runs and left-out gaps of random lengths (polyline units)."""
    steps = np.hypot(*np.diff(points, axis=0).T)
    at = np.concatenate([[0.0], np.cumsum(steps)])
    runs, position, drawing = [], 0.0, True
    while position < at[-1]:
        length = rng.uniform(*run) if drawing else rng.uniform(*gap)
        if drawing:
            inside = (at >= position) & (at <= position + length)
            if inside.sum() >= 2:
                runs.append(points[inside])
        position += length
        drawing = not drawing
    return runs


@dataclass(frozen=True)
class _Frame:
    """cm -> canvas pixels: the flat scaled to fill part of the canvas, placed off-centre, slightly turned."""

    scale: float  # px per cm
    rotation: np.ndarray  # (2, 2), with the aspect squeeze
    centre_cm: np.ndarray
    centre_px: np.ndarray

    @staticmethod
    def fit(strokes: list[Stroke], size: tuple[int, int], fill: float, rng: np.random.Generator,
            rotation_deg: float = 2.0, squeeze: float = 0.05) -> _Frame:
        points = np.concatenate([s.points for s in strokes])
        low, high = points.min(axis=0), points.max(axis=0)
        extent = high - low
        scale = fill * min(size[0] / extent[0], size[1] / extent[1])
        angle = np.radians(rng.normal(0.0, rotation_deg))
        aspect = 1.0 + rng.uniform(-squeeze, squeeze)
        rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]) @ np.diag([aspect, 1.0 / aspect])
        slack = np.array(size) - scale * extent  # px left round the drawing
        centre_px = np.array(size) / 2.0 + rng.uniform(-0.3, 0.3, 2) * slack
        return _Frame(scale, rotation, (low + high) / 2.0, centre_px)

    def __call__(self, points_cm: np.ndarray) -> np.ndarray:
        return (points_cm - self.centre_cm) @ self.rotation.T * self.scale + self.centre_px  # (M, 2) px


def _line(draw: ImageDraw.ImageDraw, points: np.ndarray, width: int, fill: int = 255, round_ends: bool = False) -> None:
    if len(points) < 2:
        return
    draw.line([tuple(p) for p in points], fill=fill, width=width, joint="curve")
    if round_ends and width > 2:
        r = width / 2.0
        for x, y in (points[0], points[-1]):
            draw.ellipse([x - r, y - r, x + r, y + r], fill=fill)


def _compose(ink: np.ndarray, paper_rgb, ink_rgb, paper_noise: float, rng: np.random.Generator) -> Image.Image:
    """Ink amount (H, W) in [0, 1] laid on paper: an RGB image, paper and ink colours in 0..255."""
    h, w = ink.shape
    paper = np.broadcast_to(np.asarray(paper_rgb, dtype=np.float32), (h, w, 3)).copy()
    if paper_noise > 0.0:  # paper grain: faint and smooth, as in a scan or a phone photo
        grain = np.asarray(Image.fromarray(rng.integers(0, 256, (h // 4 + 1, w // 4 + 1), dtype=np.uint8)).resize((w, h), Image.Resampling.BILINEAR))
        paper += (grain[..., None].astype(np.float32) - 127.5) / 127.5 * paper_noise
    amount = ink[..., None]  # (H, W, 1)
    rgb = paper * (1.0 - amount) + np.asarray(ink_rgb, dtype=np.float32) * amount
    return Image.fromarray(np.clip(np.round(rgb), 0, 255).astype(np.uint8), "RGB")


def _canvas(size: tuple[int, int]) -> tuple[Image.Image, ImageDraw.ImageDraw]:
    ink = Image.new("L", size, 0)
    return ink, ImageDraw.Draw(ink)


def _amount(ink: Image.Image) -> np.ndarray:
    return np.asarray(ink, dtype=np.float32) / 255.0  # (H, W)


# ----------------------------------------------------------------------------------------------------------
# The hands
# ----------------------------------------------------------------------------------------------------------


def _vector(strokes: list[Stroke], rng: np.random.Generator) -> Image.Image:
    """Clean vector line art, as exported from a drawing program: even outlines, finer details; sometimes a
    transparent PNG."""
    side = int(rng.integers(512, 1025))
    size = (side, int(side * rng.choice([1.0, 0.75, 4 / 3])))
    frame = _Frame.fit(strokes, size, rng.uniform(0.7, 0.9), rng, rotation_deg=0.0, squeeze=0.02)
    width = max(2, int(round(side * rng.uniform(0.004, 0.007))))
    ink, draw = _canvas(size)
    for s in strokes:
        _line(draw, frame(_densify(s.points, s.closed, 0.5)), width if s.role == OUTLINE else max(1, int(width * 0.6)))
    amount = _amount(ink)
    if rng.random() < 0.4:  # transparent background, black lines
        alpha = Image.fromarray(np.round(amount * 255).astype(np.uint8), "L")
        image = Image.new("RGBA", size, (0, 0, 0, 0))
        image.putalpha(alpha)
        return image
    return _compose(amount, (255, 255, 255), (0, 0, 0), 0.0, rng)


def _pen(strokes: list[Stroke], rng: np.random.Generator) -> Image.Image:
    """A ballpoint hand on tinted paper: wobbly lines, the pen lifted at corners and run past them."""
    w = int(rng.integers(600, 900))
    size = (w, int(w * rng.uniform(1.25, 1.45)))  # a phone photo of a page, portrait
    frame = _Frame.fit(strokes, size, rng.uniform(0.6, 0.82), rng, rotation_deg=3.0, squeeze=0.06)
    px_per_cm = frame.scale
    ink, draw = _canvas(size)
    for s in strokes:
        for piece in _corner_pieces(s.points, s.closed):
            piece = _densify(piece, False, 0.6)
            overshoot = rng.uniform(0.2, 1.6, 2) if s.role != DETAIL else rng.uniform(0.0, 0.5, 2)
            piece = _extend(piece, *overshoot)
            piece = _wobble(piece, rng.uniform(0.15, 0.45), 6, rng)
            _line(draw, frame(piece), max(2, int(round(px_per_cm * rng.uniform(0.12, 0.22)))))
    amount = _amount(ink.filter(ImageFilter.GaussianBlur(0.6))) * rng.uniform(0.75, 0.95)
    paper = np.array([250, 243, 222]) + rng.integers(-12, 5, 3)  # cream to manila
    pen_ink = rng.choice([(20, 40, 140), (15, 15, 25), (90, 20, 30)])  # blue, black or red-brown ballpoint
    return _compose(amount, paper, pen_ink, 6.0, rng)


def _pencil(strokes: list[Stroke], rng: np.random.Generator) -> Image.Image:
    """A light pencil sketch on a big scan: thin grey lines, broken, each drawn over two or three times."""
    w = int(rng.integers(900, 1300))
    size = (w, int(w * 1.414))  # an A-size page
    frame = _Frame.fit(strokes, size, rng.uniform(0.55, 0.8), rng, rotation_deg=2.5, squeeze=0.05)
    ink, draw = _canvas(size)
    for s in strokes:
        passes = int(rng.integers(2, 4)) if s.role != DETAIL else 1
        base = _densify(s.points, s.closed, 0.5)
        for _ in range(passes):
            moved = _wobble(base + rng.normal(0.0, 0.25, 2), rng.uniform(0.1, 0.35), 8, rng)
            darkness = int(255 * rng.uniform(0.35, 0.65))  # graphite: a pass over a pass does not add up to black
            for run in _broken_runs(moved, (3.0, 14.0), (0.3, 1.8), rng):
                _line(draw, frame(run), int(rng.integers(1, 3)), fill=darkness)
    amount = _amount(ink.filter(ImageFilter.GaussianBlur(0.5)))
    return _compose(amount, (246, 246, 242), (40, 40, 45), 5.0, rng)


def _marker(strokes: list[Stroke], rng: np.random.Generator) -> Image.Image:
    """A thick felt-tip marker on a small canvas: heavy round-ended lines, little wobble."""
    side = int(rng.integers(300, 520))
    size = (side, int(side * rng.uniform(0.9, 1.2)))
    frame = _Frame.fit(strokes, size, rng.uniform(0.72, 0.88), rng, rotation_deg=2.0, squeeze=0.04)
    width = max(4, int(round(min(size) * rng.uniform(0.018, 0.028))))
    ink, draw = _canvas(size)
    for s in strokes:
        points = _wobble(_densify(s.points, s.closed, 0.8), rng.uniform(0.0, 0.25), 5, rng)
        _line(draw, frame(points), width if s.role != DETAIL else max(3, int(width * 0.7)), round_ends=True)
    colour = rng.choice([(0, 0, 0), (25, 25, 30), (10, 60, 40), (120, 20, 90)])
    return _compose(_amount(ink), (255, 255, 255), colour, 0.0, rng)


def _edges(strokes: list[Stroke], rng: np.random.Generator) -> Image.Image:
    """An edge map of a photo of the garment: light edges on black, both sides of each seam, grainy, with noise."""
    size = tuple(int(v) for v in rng.choice([(640, 480), (800, 600), (720, 540)])) if rng.random() < 0.7 else (600, 800)
    frame = _Frame.fit(strokes, size, rng.uniform(0.6, 0.85), rng, rotation_deg=3.0, squeeze=0.05)
    photo = Image.new("L", size, int(rng.integers(185, 220)))  # a light backdrop
    draw = ImageDraw.Draw(photo)
    fabric = int(rng.integers(70, 120))
    pieces = [s for s in strokes if s.role == OUTLINE]
    for k, s in enumerate(pieces):  # the pieces, each shaded apart from the last (a waistband, a tier, a hood)
        tone = fabric + 25 * (k % 3 - 1) + int(rng.integers(-5, 6))
        draw.polygon([tuple(p) for p in frame(_densify(s.points, s.closed, 1.0))], fill=tone)
    for s in strokes:  # seams, piece edges and details: shadowed lines on the cloth
        _line(draw, frame(_densify(s.points, s.closed, 1.0)), 2, fill=int(fabric * 0.45))
    values = np.asarray(photo, dtype=np.float32) + rng.normal(0.0, 3.0, (size[1], size[0]))
    photo = Image.fromarray(np.clip(values, 0, 255).astype(np.uint8)).filter(ImageFilter.GaussianBlur(1.2))
    edges = np.asarray(photo.filter(ImageFilter.FIND_EDGES), dtype=np.float32) * rng.uniform(5.0, 8.0)
    edges[edges < 90.0] = 0.0  # the detector's threshold: grain below it is dropped
    speckle = rng.random(edges.shape) < rng.uniform(0.0002, 0.001)  # isolated noisy pixels
    edges = np.clip(np.maximum(edges, speckle * rng.uniform(120, 255, edges.shape)), 0, 255)
    border = np.zeros_like(edges, dtype=bool)
    border[:2], border[-2:], border[:, :2], border[:, -2:] = True, True, True, True
    edges[border] = 0.0  # FIND_EDGES leaves the image's own border bright
    return Image.fromarray(edges.astype(np.uint8), "L")


STYLES: dict[str, Callable[[list[Stroke], np.random.Generator], Image.Image]] = {
    "vector": _vector, "pen": _pen, "pencil": _pencil, "marker": _marker, "edges": _edges,
}
STYLE_NAMES: tuple[str, ...] = tuple(STYLES)


def draw_flat(name: str, style: str, seed: int = 0) -> Image.Image:
    """The flat of garment `name` drawn in `style`; the same (name, style, seed) always gives the same image."""
    if name not in GARMENTS:
        raise ValueError(f"no flat named {name!r}; flats: {', '.join(FLAT_NAMES)}")
    if style not in STYLES:
        raise ValueError(f"no style named {style!r}; styles: {', '.join(STYLE_NAMES)}")
    rng = np.random.default_rng([FLAT_NAMES.index(name), STYLE_NAMES.index(style), seed])
    return STYLES[style](GARMENTS[name](), rng)


# ----------------------------------------------------------------------------------------------------------
# Contact sheet and CLI
# ----------------------------------------------------------------------------------------------------------


def _thumbnail(image: Image.Image, cell: int) -> Image.Image:
    """An image fitted into a (cell, cell) tile on grey, transparency shown as white."""
    if image.mode in ("RGBA", "LA"):
        white = Image.new("RGBA", image.size, (255, 255, 255, 255))
        image = Image.alpha_composite(white, image.convert("RGBA"))
    image = image.convert("RGB")
    image.thumbnail((cell - 4, cell - 4), Image.Resampling.LANCZOS)
    tile = Image.new("RGB", (cell, cell), (200, 200, 200))
    tile.paste(image, ((cell - image.width) // 2, (cell - image.height) // 2))
    return tile


def contact_sheet(seed: int = 0, cell: int = 104, label_px: int = 96) -> Image.Image:
    """Every flat (rows) in every style (columns): the drawing, and beside it what the model sees."""
    columns = [(style, processed) for style in STYLE_NAMES for processed in (False, True)]
    sheet = Image.new("RGB", (label_px + cell * len(columns), 30 + cell * len(FLAT_NAMES)), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for c, (style, processed) in enumerate(columns):
        draw.text((label_px + c * cell + 4, 8), f"{style} {'input' if processed else 'drawn'}", fill=(0, 0, 0))
    for r, name in enumerate(FLAT_NAMES):
        y = 30 + r * cell
        draw.text((4, y + cell // 2 - 6), name, fill=(0, 0, 0))
        for c, style in enumerate(STYLE_NAMES):
            image = draw_flat(name, style, seed)
            model_input = Image.fromarray(np.round(255.0 * (1.0 - preprocess_sketch(image))).astype(np.uint8), "L")  # ink black
            sheet.paste(_thumbnail(image, cell), (label_px + 2 * c * cell, y))
            sheet.paste(_thumbnail(model_input, cell), (label_px + (2 * c + 1) * cell, y))
    return sheet


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="folder for the PNGs (flat_style_seed.png)")
    parser.add_argument("--seeds", type=int, default=1, help="drawings per flat and style")
    parser.add_argument("--sheet", type=Path, default=None, help="also write the contact sheet here (docs/test_flats.png)")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for name in FLAT_NAMES:
        for style in STYLE_NAMES:
            for seed in range(args.seeds):
                draw_flat(name, style, seed).save(args.out / f"{name.replace(' ', '_')}_{style}_{seed}.png")
    print(f"{len(FLAT_NAMES) * len(STYLE_NAMES) * args.seeds} flats ({len(FLAT_NAMES)} garments x {len(STYLE_NAMES)} styles "
          f"x {args.seeds} seeds) in {args.out}")
    if args.sheet is not None:
        contact_sheet().save(args.sheet, optimize=True)
        print(f"contact sheet: {args.sheet}")


if __name__ == "__main__":
    main()
