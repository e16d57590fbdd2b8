"""Validation of GarmentCode patterns with structured problems: where (a JSON path) and what is wrong.

A valid pattern can be sewn: every panel is one closed, simple loop of at least three edges with finite
numbers and a real area, every curve is well defined, and every stitch joins two existing edges, each
edge at most once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import chain
from typing import Any

import numpy as np

from .geometry import outline_of_polylines, panels_edge_polylines, polygon_area
from .spec import Panel, Specification, SpecificationError, parse_specification

MIN_EDGE_LENGTH_CM = 1e-4
MIN_AREA_CM2 = 0.5
# GarmentCode itself emits a few outlines whose darts poke a few mm past a curve (0.13 cm^2 at most in the
# shared data); a fold that small sews and simulates, so a crossing is a problem only past this much overlap.
MAX_FOLD_AREA_CM2 = 0.5
FOLDED_OUTLINE = "the outline intersects itself"  # the start of the problem a folded outline is reported as


@dataclass(frozen=True)
class Problem:
    """One reason a pattern is invalid."""

    where: str
    what: str

    def __str__(self) -> str:
        return f"{self.where}: {self.what}"


def _finite(values) -> bool:
    """Whether every number of a flat sequence is finite (plain floats: numpy costs more than it saves here)."""
    return all(map(math.isfinite, values))


def self_intersections(points: np.ndarray) -> list[tuple[int, int]]:
    """Pairs of non-adjacent segments of the closed polygon (M, 2) that cross; segment i runs from point i to i + 1."""
    return self_intersections_of([points])[0]


def self_intersections_of(outlines: list[np.ndarray]) -> list[list[tuple[int, int]]]:
    """`self_intersections` of several closed polygons (M_k, 2) at once: one vectorized pass over all of them.

    The candidate pairs come from a sweep along x (segments sorted by their left end, each paired with the
    later ones that start before it ends), so most of the M^2 / 2 pairs of a long outline are never formed;
    then the exact bounding-box and orientation tests. Pairs are listed in order, (i, j) with i < j."""
    if not outlines:
        return []
    sizes = np.array([len(points) for points in outlines])
    offsets = np.concatenate([[0], np.cumsum(sizes)])  # (K + 1,) first point of each outline
    a = np.concatenate(outlines)  # (S, 2) segment starts, S = sum M
    b = np.concatenate([q for points in outlines for q in (points[1:], points[:1])])  # (S, 2) segment ends
    lo, hi = np.minimum(a, b), np.maximum(a, b)  # (S, 2)
    owner = np.repeat(np.arange(len(outlines)), sizes)  # (S,) the outline of each segment
    # Sort by (outline, left end): shifting each outline right by its number of widths keeps them apart.
    width = float(hi[:, 0].max() - lo[:, 0].min()) + 1.0
    key = lo[:, 0] + owner * width  # (S,)
    order = np.argsort(key, kind="stable")
    ends = np.searchsorted(key[order], (hi[:, 0] + owner * width)[order], side="right")  # (S,) past the last overlapping start
    counts = np.maximum(ends - np.arange(len(order)) - 1, 0)  # (S,) later segments that start before this one ends
    first = np.repeat(np.arange(len(order)), counts)  # (P,) positions in `order`
    later = first + 1 + np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    i, j = np.minimum(order[first], order[later]), np.maximum(order[first], order[later])  # (P,) segment indices
    m, start = sizes[owner[i]], offsets[owner[i]]
    adjacent = (j == i + 1) | ((i == start) & (j == start + m - 1))  # neighbours share a point
    keep = ~adjacent & np.all((lo[i] <= hi[j]) & (lo[j] <= hi[i]), axis=1)
    i, j = i[keep], j[keep]

    def orient(p, q, r):
        return (q[:, 0] - p[:, 0]) * (r[:, 1] - p[:, 1]) - (q[:, 1] - p[:, 1]) * (r[:, 0] - p[:, 0])

    d1, d2 = orient(a[i], b[i], a[j]), orient(a[i], b[i], b[j])
    d3, d4 = orient(a[j], b[j], a[i]), orient(a[j], b[j], b[i])
    cross = (d1 * d2 < 0) & (d3 * d4 < 0)
    i, j = i[cross], j[cross]
    in_order = np.lexsort((j, i))
    i, j = i[in_order], j[in_order]
    found: list[list[tuple[int, int]]] = [[] for _ in outlines]
    for k, si, sj in zip(owner[i].tolist(), i.tolist(), j.tolist()):
        found[k].append((si - int(offsets[k]), sj - int(offsets[k])))
    return found


def fold_area(points: np.ndarray, max_cells: int = 250_000) -> float:
    """Area (cm^2) that a self-intersecting outline (M, 2) covers the wrong way: winding neither 0 nor the loop's own sign.

    Scanlines: on each horizontal line (spaced as a grid of `max_cells` cells over the bounding box would be)
    the outline's crossings are sorted by x, and the winding number between two neighbours is minus the
    running sum of the crossing directions (+1 upward, -1 downward). Exact along x; a grid of winding-number
    queries gave the same areas at ~100x the cost. Only the (scanline, segment) pairs that cross are formed:
    a scanline meets a few of the M segments, so a dense (lines, M) table would be almost all empty.
    """
    lo, hi = points.min(axis=0), points.max(axis=0)
    cell = max(0.05, float(np.sqrt(np.prod(hi - lo) / max_cells)))
    ys = np.arange(lo[1] + cell / 2, hi[1], cell)  # (R,) scanline heights
    a, b = points, np.roll(points, -1, axis=0)  # (M, 2) segment starts and ends
    # Segment k crosses the scanlines with min(y) <= y < max(y) of its ends: rows first[k] .. past[k] - 1.
    first = np.searchsorted(ys, np.minimum(a[:, 1], b[:, 1]), side="left")  # (M,)
    past = np.searchsorted(ys, np.maximum(a[:, 1], b[:, 1]), side="left")  # (M,)
    counts = past - first  # (M,) 0 for a horizontal segment
    segment = np.repeat(np.arange(len(points)), counts)  # (C,) one entry per crossing
    row = first[segment] + np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)  # (C,)
    direction = np.where(b[segment, 1] > a[segment, 1], 1, -1)  # (C,) +1 upward, -1 downward
    dy = b[segment, 1] - a[segment, 1]  # (C,) never 0: a crossing segment is not horizontal
    x = a[segment, 0] + (ys[row] - a[segment, 1]) * (b[segment, 0] - a[segment, 0]) / dy  # (C,) crossing abscissae
    order = np.lexsort((x, row))  # by scanline, then along it
    row, x, direction = row[order], x[order], direction[order]
    running = np.cumsum(direction)  # (C,)
    row_start = np.searchsorted(row, row, side="left")  # (C,) the first crossing of each one's scanline
    winding = -(running - np.where(row_start > 0, running[row_start - 1], 0))  # (C,) just after each crossing
    span = x[1:] - x[:-1]  # (C-1,) to the next crossing
    orientation = 1 if polygon_area(points) > 0 else -1
    wrong = (row[1:] == row[:-1]) & (winding[:-1] != 0) & (winding[:-1] != orientation)
    return float(span[wrong].sum() * cell)


def _panel_structure_problems(name: str, panel: Panel) -> list[Problem]:
    """Problems of one panel short of its outline's shape: numbers, the loop, the edges and their curves."""
    where = f"pattern.panels.{name}"
    problems: list[Problem] = []
    if not (_finite(panel.translation) and _finite(panel.rotation)):
        problems.append(Problem(where, "translation and rotation must be finite numbers"))
    if panel.vertices and not _finite(chain.from_iterable(panel.vertices)):
        problems.append(Problem(f"{where}.vertices", "vertex coordinates must be finite numbers"))
    if len(panel.edges) < 3:
        problems.append(Problem(f"{where}.edges", f"a panel needs at least 3 edges, it has {len(panel.edges)}"))
    num_vertices = len(panel.vertices)
    endpoints = [edge.endpoints for edge in panel.edges]
    for k, (start, end) in enumerate(endpoints):
        if not (0 <= start < num_vertices and 0 <= end < num_vertices):
            problems.append(Problem(f"{where}.edges.{k}.endpoints", f"{[start, end]} is outside the {num_vertices} vertices"))
    if problems:
        return problems

    edges, vertices, count = panel.edges, panel.vertices, len(endpoints)
    open_loop: list[Problem] = []  # reported first, then whether each vertex is visited once, then each edge's own
    for k, (edge, (start, end)) in enumerate(zip(edges, endpoints)):
        following = endpoints[(k + 1) % count][0]
        if end != following:
            open_loop.append(Problem(
                f"{where}.edges.{k}", f"the loop is open: edge {k} ends at vertex {end}, edge {(k + 1) % count} starts at vertex {following}"))
        (x0, y0), (x1, y1) = vertices[start], vertices[end]
        chord = math.hypot(x1 - x0, y1 - y0)
        if chord < MIN_EDGE_LENGTH_CM:
            problems.append(Problem(f"{where}.edges.{k}", f"zero-length edge ({chord:.2g} cm)"))
        c = edge.curvature
        if c is None:
            continue
        if not _finite([c.params[0]] if c.type == "circle" else chain.from_iterable(c.params)):
            problems.append(Problem(f"{where}.edges.{k}.curvature", "curvature parameters must be finite numbers"))
        elif c.type == "circle":
            radius = c.params[0]
            if radius <= 0:
                problems.append(Problem(f"{where}.edges.{k}.curvature", f"circle radius must be positive, it is {radius}"))
            elif radius < chord / 2 * (1 - 1e-6) - 1e-6:
                problems.append(Problem(f"{where}.edges.{k}.curvature", f"circle radius {radius:.4g} cm is shorter than half the chord ({chord / 2:.4g} cm)"))
    if len({v for pair in endpoints for v in pair}) != count:
        open_loop.append(Problem(f"{where}.edges", "the edges must visit each vertex of the loop exactly once"))
    return open_loop + problems


def _outline_problems(name: str, points: np.ndarray, crossings: list[tuple[int, int]]) -> list[Problem]:
    """Problems of a panel's closed outline (M, 2) with its crossing segment pairs: too small, or folded over."""
    where = f"pattern.panels.{name}"
    problems: list[Problem] = []
    area = polygon_area(points)
    if abs(area) < MIN_AREA_CM2:
        problems.append(Problem(where, f"degenerate panel: area {abs(area):.3g} cm^2"))
    if crossings:
        folded = fold_area(points)
        if folded > MAX_FOLD_AREA_CM2:
            problems.append(Problem(where, f"{FOLDED_OUTLINE} ({len(crossings)} crossing segment pairs, {folded:.3g} cm^2 folded over)"))
    return problems


def validate_specification(spec: Specification) -> list[Problem]:
    """All problems of a parsed specification; an empty list means valid."""
    problems: list[Problem] = []
    panels = spec.pattern.panels
    if not panels:
        problems.append(Problem("pattern.panels", "a pattern needs at least one panel"))
    by_panel = {name: _panel_structure_problems(name, panel) for name, panel in panels.items()}
    # The outlines of the well-formed panels are sampled and tested for crossings together: one pass each.
    shaped = [name for name, found in by_panel.items() if not found]
    outlines = [outline_of_polylines(lines) for lines in panels_edge_polylines([panels[name] for name in shaped])]
    for name, points, crossings in zip(shaped, outlines, self_intersections_of(outlines)):
        by_panel[name] = _outline_problems(name, points, crossings)
    for found in by_panel.values():
        problems += found
    stitched: dict[tuple[str, int], int] = {}
    for number, stitch in enumerate(spec.pattern.stitches):
        sides = stitch[:2]
        for side_number, side in enumerate(sides):
            at = f"pattern.stitches.{number}.{side_number}"
            if side.panel not in panels:
                problems.append(Problem(at, f"no panel named {side.panel!r}"))
            elif not 0 <= side.edge < len(panels[side.panel].edges):
                problems.append(Problem(at, f"panel {side.panel!r} has no edge {side.edge}"))
            else:
                key = (side.panel, side.edge)
                if key in stitched:
                    problems.append(Problem(at, f"edge {side.edge} of {side.panel!r} is already stitched by stitch {stitched[key]}"))
                stitched.setdefault(key, number)
        if (sides[0].panel, sides[0].edge) == (sides[1].panel, sides[1].edge):
            problems.append(Problem(f"pattern.stitches.{number}", "a stitch must join two different edges"))
    unknown = [n for n in spec.pattern.panel_order if n not in panels]
    if unknown:
        problems.append(Problem("pattern.panel_order", f"names no panel: {unknown}"))
    return problems


def validate_document(document: Any) -> tuple[Specification | None, list[Problem]]:
    """Parse and validate a decoded JSON value: (the specification or None, its problems)."""
    try:
        spec = parse_specification(document)
    except SpecificationError as error:
        return None, [Problem(where, what) for where, what in error.problems]
    return spec, validate_specification(spec)
