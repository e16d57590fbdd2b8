"""Making a model's decoded tensor into a pattern that can be sewn, or saying why it cannot be.

A decoder predicts every edge row independently, so its output is only approximately a pattern:
loops do not quite close, a panel's edges disagree slightly on its placement, an arc's radius can be
shorter than half its chord, a stitched edge can lack a partner, and a few cm of error can fold an
outline over itself (a dart leg across the waistline). `repair_edge_features` fixes these in the
tensor (raw units), sewing panels that the stitch pairing left apart back to the garment where the decoded tags
allow, and `decode_and_validate` decodes the result, validates it, and drops the panels still apart (`main_piece`);
whatever stays invalid is reported, never returned as if fine.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from . import curves, geometry
from . import representation as rep
from .placement import quaternion_to_matrix
from .spec import Specification
from .panel_slots import PanelNameError, slot_of
from .validation import FOLDED_OUTLINE, MAX_FOLD_AREA_CM2, Problem, fold_area, self_intersections_of, validate_specification

# How decoded stitches are paired (`rep.pair_stitched_edges`). A decoder's two tags of one stitch are not equal: on
# the validation split auto-encoder 1.1.1's are a median 8.4 cm apart where both edges are flagged, and a 6 cm
# limit freed 386 of its 399 missed stitches. The cost adds, at a quarter weight, how far the tags lie from the mean
# of the two edges' decoded 3D midpoints (where a true pair's tag is), and pairs costing up to 30 cm are kept:
# chosen on 300 engine designs the model never saw, then on the validation split Stitch Acc 95.2 -> 98.2% with
# 112 wrong pairs among 8,252 stitches against 63 (docs/results.md, session 9).
STITCH_GEOMETRY_WEIGHT = 0.25
MAX_STITCH_COST_CM = 30.0
# When panels are left apart from the garment, the pairs that sew them back may cost up to this (`_joining_pieces`):
# on the validation split, auto-encoder 1.2.0's reconstructions of 4 of 268 garments came apart (a godet's sides
# paired with each other, a tier's seam flagged on one side only); at 30 cm one of them stays apart, at 60 cm none,
# and Stitch Acc rises 98.05 -> 98.10%.
JOIN_MAX_COST_CM = 60.0
# An edge left without a partner is sewn to an unflagged edge of another piece whose midpoint lies within this of
# where the edge's tag puts its partner's.
SEW_UNFLAGGED_MAX_CM = 10.0
REJOINED = "sewed panels apart from the garment back to it"  # the repair's note


@dataclass
class DecodedPattern:
    """A decoded pattern with what the repair changed and the problems validation still finds."""

    specification: Specification | None
    problems: list[Problem] = field(default_factory=list)
    repairs: list[str] = field(default_factory=list)
    apart: list[str] = field(default_factory=list)  # the panels dropped for being sewn apart from the garment

    @property
    def rejoined(self) -> bool:
        """Whether panels the decoder left apart from the garment were sewn back to it (`_joining_pieces`)."""
        return any(r.startswith(REJOINED) for r in self.repairs)

    @property
    def valid(self) -> bool:
        return self.specification is not None and not self.problems


def binarize(edge_features: np.ndarray) -> np.ndarray:
    """Binary columns to exactly -1 / +1 by sign (a model's logits or approximate flags)."""
    out = np.array(edge_features, dtype=np.float64, copy=True)
    out[..., rep.BINARY_COLUMNS] = np.where(out[..., rep.BINARY_COLUMNS] > 0, 1.0, -1.0)
    return out


def repair_edge_features(edge_features: np.ndarray, repairs: list[str] | None = None, untangle: bool = True) -> np.ndarray:
    """(R, 29) raw features with -1/+1 flags -> the same pattern with closed loops, one placement per panel,
    feasible arcs, outlines that do not fold over themselves (unless `untangle` is False) and mutually paired
    stitches. All panels are repaired together (one array operation each), the rare reorderings per slot;
    padding rows only get their stitch columns cleared."""
    return _repair_in_place(np.array(edge_features, dtype=np.float64, copy=True), repairs, untangle)


def _repair_in_place(f: np.ndarray, repairs: list[str] | None, untangle: bool) -> np.ndarray:
    """`repair_edge_features` on an array of its own (R, 29) float64, which it changes and returns."""
    repairs = repairs if repairs is not None else []
    max_edges = f.shape[0] // rep.NUM_SLOTS
    f = f.reshape(rep.NUM_SLOTS, max_edges, rep.NUM_FEATURES)
    # A pattern fills a few of the 39 slots: the operations below run on those alone.
    occupied = np.nonzero((f[..., rep.EDGE_MASK] > 0).any(axis=1))[0]  # (S',) slot numbers
    f[occupied] = _repaired_panels(f[occupied], occupied, repairs, untangle)
    f = f.reshape(-1, rep.NUM_FEATURES)
    _pair_stitches(f, repairs)
    return f


def _repaired_panels(f: np.ndarray, slots: np.ndarray, repairs: list[str], untangle: bool) -> np.ndarray:
    """The geometric repairs of `repair_edge_features` on (S', E, 29) panels, `slots` their slot numbers."""
    max_edges = f.shape[1]
    real = f[..., rep.EDGE_MASK] > 0  # (S', E)
    counts = real.sum(axis=1)  # (S',)
    for i in np.nonzero((counts > 0) & (counts < 3))[0]:
        f[i] = rep.empty_edge_features(max_edges)[0]
        repairs.append(f"slot {slots[i]}: dropped a panel of {counts[i]} edges")
    leading = np.arange(max_edges)[None, :] < counts[:, None]  # (S', E) where a panel's edges belong: first
    for i in np.nonzero((counts >= 3) & (real != leading).any(axis=1))[0]:  # edges after a gap: keep them, in order, as one loop
        order = np.concatenate([np.nonzero(real[i])[0], np.nonzero(~real[i])[0]])
        f[i] = f[i, order]
        repairs.append(f"slot {slots[i]}: closed gaps in the edge sequence")
    real = f[..., rep.EDGE_MASK] > 0  # (S', E), each panel's edges now first
    counts = real.sum(axis=1)  # (S',)
    for columns in (rep.ROTATION, rep.TRANSLATION):  # one placement per panel: the mean over its edges
        mean = np.where(real[..., None], f[..., columns], 0.0).sum(axis=1) / np.maximum(counts, 1)[:, None]  # (S', c)
        f[..., columns] = np.where(real[..., None], mean[:, None, :], f[..., columns])
    vectors = np.where(real[..., None], f[..., rep.EDGE_VECTOR], 0.0)  # (S', E, 2) cm
    gap = vectors.sum(axis=1)  # (S', 2) cm; 0 for a closed loop
    lengths = np.linalg.norm(vectors, axis=-1)  # (S', E)
    total = lengths.sum(axis=1)  # (S',)
    closing = (np.abs(gap).sum(axis=1) > 0) & (total > 0)  # (S',)
    # Spread the closing error over the edges in proportion to their length.
    spread = gap[:, None, :] * (lengths / np.where(total > 0, total, 1.0)[:, None])[..., None]  # (S', E, 2)
    f[..., rep.EDGE_VECTOR] = np.where((real & closing[:, None])[..., None], vectors - spread, f[..., rep.EDGE_VECTOR])
    half_chord = np.linalg.norm(f[..., rep.EDGE_VECTOR], axis=-1) / 2  # (S', E)
    too_short = real & rep.edge_type_masks(f)[curves.CIRCLE] & (f[..., rep.CIRCLE_RADIUS] < half_chord)  # a semicircle's exact radius is fine
    f[..., rep.CIRCLE_RADIUS] = np.where(too_short, half_chord * (1 + 1e-6), f[..., rep.CIRCLE_RADIUS])
    for i in np.nonzero(too_short.any(axis=1))[0]:
        repairs.append(f"slot {slots[i]}: lengthened {int(too_short[i].sum())} arc radii to half their chord")
    if untangle:
        for i in np.nonzero(counts)[0]:
            f[i, :counts[i]] = untangle_outline(f[i, :counts[i]], repairs, f"slot {slots[i]}")
    return f


# --- Untangling a self-intersecting outline ---------------------------------------------------------------
#
# A decoder's few-cm error can fold an outline over itself: a dart leg crosses the waistline, an arc
# bulges past its neighbour, the two arcs of a skirt band cross. Only an outline that validation rejects
# is touched, and the outline checked is the validator's own (the panel that `decode_pattern` writes,
# sampled by `geometry`). For each pair of crossing edges there are a few one-parameter moves: pull a
# curve toward its chord, push an end of one edge across the other edge's line, pull a straight edge's
# end back before the crossing, shrink the corner (a dart) at an end toward its neighbours' midpoint, or
# straighten the shorter stretch of loop between the two edges. Each step takes the move that leaves fewer
# crossing outline segments at the least displacement (bisected, plus a margin), until none cross. A loop
# that no such move untangles is drawn toward a convex one, the last resort. No move adds or removes an
# edge, so stitches and labels keep their edges.

UNTANGLE_MARGIN_CM = 0.5  # a move goes this much further than the least that removes its crossing
MIN_REPAIRED_EDGE_CM = 0.1  # no move shortens an edge below this
MOVE_BISECTIONS = 6  # halvings of a move's size when searching for the least that removes a crossing (1/64 of its reach)
CONVEX_FACTORS = (0.25, 0.5, 0.75, 1.0)  # shares of the way to a convex loop, the last resort
MAX_UNTANGLE_MOVES = 64
MIN_MOVE_CM = 1e-6  # a candidate move smaller than this is none


@dataclass(frozen=True)
class _Outline:
    """One slot's rows with the outline that validation samples from them (first vertex at the origin)."""

    rows: np.ndarray  # (N, 29)
    vertices: np.ndarray  # (N, 2) cm
    polylines: list[np.ndarray]  # per edge, (2, 2) straight or (CURVE_SAMPLES + 1, 2) curved, cm
    points: np.ndarray  # (M, 2) the closed outline, cm
    owner: np.ndarray  # (M,) the edge of each outline segment
    crossings: list[tuple[int, int]]  # pairs of crossing outline segments

    @classmethod
    def of(cls, rows: np.ndarray) -> "_Outline":
        return cls.of_many([rows])[0]

    @classmethod
    def of_many(cls, candidates: list[np.ndarray | None]) -> list["_Outline | None"]:
        """`of` for several panels' rows at once (None stays None): one sampling pass over all their edges and
        one vectorized crossing test over all their outlines, which is what makes trying many moves cheap."""
        present = [rows for rows in candidates if rows is not None]
        starts, ends, kinds, params, vertex_sets = [], [], [], [], []
        for rows in present:
            n = len(rows)
            vertices = np.concatenate([np.zeros((1, 2)), np.cumsum(rows[:-1, rep.EDGE_VECTOR], axis=0)])  # as decode_pattern
            types = rep.edge_curve_types(rows)
            edges = [rep._edge_dict(row, kind, k, (k + 1) % n) for k, (row, kind) in enumerate(zip(rows.tolist(), types))]  # as decode_pattern
            kinds += types
            params += [e["curvature"]["params"] if "curvature" in e else None for e in edges]
            starts.append(vertices)
            ends.append(np.concatenate([vertices[1:], vertices[:1]]))  # np.roll, at a fifth of its overhead
            vertex_sets.append(vertices)
        if not present:
            return [None] * len(candidates)
        lines = curves.sample_edges(np.concatenate(starts), np.concatenate(ends), kinds, params, geometry.CURVE_SAMPLES)
        bounds = np.concatenate([[0], np.cumsum([len(rows) for rows in present])])
        polylines = [lines[a:b] for a, b in zip(bounds[:-1], bounds[1:])]
        points = [geometry.outline_of_polylines(p) for p in polylines]
        built = iter([
            cls(rows, vertices, lines_k, points_k, np.repeat(np.arange(len(rows)), [len(q) - 1 for q in lines_k]), crossings)
            for rows, vertices, lines_k, points_k, crossings in zip(present, vertex_sets, polylines, points,
                                                                    self_intersections_of(points))
        ])
        return [None if rows is None else next(built) for rows in candidates]

    def folds(self) -> bool:
        """Whether validation rejects this outline as self-intersecting."""
        return bool(self.crossings) and fold_area(self.points) > MAX_FOLD_AREA_CM2


@dataclass(frozen=True)
class _Move:
    """A one-parameter change of a panel's rows: `rows(t)` for t in (0, 1] moves the outline by up to t * reach cm."""

    reach: float
    what: str
    rows: Callable[[float], np.ndarray | None]  # None where the move would shorten an edge too much


def _segment_crossing(p: np.ndarray, p2: np.ndarray, q: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """The point (2,) where segments p-p2 and q-q2 cross (they are known to cross)."""
    r, s = p2 - p, q2 - q
    return p + r * (float(s @ curves.left_normal(q - p)) / float(s @ curves.left_normal(r)))  # 2D cross products


def _bulge(polyline: np.ndarray) -> float:
    """Largest distance (cm) of an edge's points from its chord."""
    chord = polyline[-1] - polyline[0]
    return float(np.abs((polyline - polyline[0]) @ curves.left_normal(chord)).max() / np.hypot(*chord))


def _with_vertices(rows: np.ndarray, vertices: np.ndarray) -> np.ndarray | None:
    """Rows whose loop runs through `vertices` (N, 2): arcs keep their shape (radius scaled with the chord),
    and a moved first vertex moves the translation so that the other vertices stay where they were in 3D.
    None when an edge would get shorter than MIN_REPAIRED_EDGE_CM."""
    vectors = np.concatenate([vertices[1:], vertices[:1]]) - vertices  # (N, 2)
    old, new = np.linalg.norm(rows[:, rep.EDGE_VECTOR], axis=1), np.linalg.norm(vectors, axis=1)  # (N,)
    if np.any((new < MIN_REPAIRED_EDGE_CM) & (new < old)):
        return None
    out = rows.copy()
    circle = rep.edge_type_masks(rows)[curves.CIRCLE] & (old > 0)
    out[circle, rep.CIRCLE_RADIUS] *= new[circle] / old[circle]
    out[:, rep.EDGE_VECTOR] = vectors
    if vertices[0].any():  # the first vertex moved off the origin
        out[:, rep.TRANSLATION] += quaternion_to_matrix(rows[0, rep.ROTATION])[:, :2] @ vertices[0]
    return out


def _straightened(rows: np.ndarray, edges) -> np.ndarray:
    """Rows with the given edges made straight lines."""
    out = rows.copy()
    out[edges, rep.QUADRATIC_CONTROL], out[edges, rep.CUBIC_CONTROLS], out[edges, rep.CIRCLE_RADIUS] = 0.0, 0.0, 0.0
    out[edges, rep.CIRCLE_FLAGS] = -1.0
    out[edges, rep.EDGE_TYPE] = rep.EDGE_TYPE_CODES[curves.STRAIGHT]
    return out


def _flattened(outline: _Outline, edge: int, kept: float) -> np.ndarray:
    """Rows with one curve pulled toward its chord, keeping the share `kept` of its bulge (0: a straight edge)."""
    if kept <= 0.0:
        return _straightened(outline.rows, [edge])
    out = outline.rows.copy()
    row = out[edge]
    if rep.edge_type_masks(row)[curves.CIRCLE]:
        start, end = outline.vertices[edge], outline.vertices[(edge + 1) % len(out)]
        large_arc, right = row[rep.CIRCLE_FLAGS] > 0
        middle = curves.sample_edge(start, end, curves.CIRCLE, [row[rep.CIRCLE_RADIUS], large_arc, right], n=2)[1]
        chord_middle = (start + end) / 2
        radius, large_arc, right = curves.circle_from_points(start, end, chord_middle + kept * (middle - chord_middle))
        row[rep.CIRCLE_RADIUS], row[rep.CIRCLE_FLAGS] = radius, [2.0 * large_arc - 1.0, 2.0 * right - 1.0]
    else:  # a Bezier: each control's offset along the left normal, (t, s) -> (t, kept * s)
        row[[3, 5, 7]] *= kept  # s of the quadratic control (column 3) and of the two cubic ones (5, 7)
    return out


def _vertex_move(outline: _Outline, indices: list[int], targets: np.ndarray, what: str) -> _Move:
    """Moving the vertices `indices` toward `targets` (k, 2), all the way at t = 1."""
    offsets = np.zeros_like(outline.vertices)  # (N, 2) cm
    offsets[indices] = targets - outline.vertices[indices]
    return _Move(float(np.linalg.norm(offsets, axis=1).max()), what,
                 lambda t: _with_vertices(outline.rows, outline.vertices + t * offsets))


def _crossing_edges(outline: _Outline) -> dict[tuple[int, int], np.ndarray]:
    """Each pair of edges (a <= b) whose outline segments cross, with the point (2,) of their first crossing."""
    points, m = outline.points, len(outline.points)
    pairs: dict[tuple[int, int], np.ndarray] = {}
    for i, j in outline.crossings:
        pairs.setdefault((int(outline.owner[i]), int(outline.owner[j])),
                         _segment_crossing(points[i], points[(i + 1) % m], points[j], points[(j + 1) % m]))
    return pairs


def _untangling_moves(outline: _Outline) -> list[_Move]:
    """The candidate moves for each pair of crossing edges."""
    n, vertices = len(outline.rows), outline.vertices
    straight = rep.edge_type_masks(outline.rows)[curves.STRAIGHT]
    moves = []
    for (a, b), crossing in _crossing_edges(outline).items():
        crossed = f"edge {a} crossed itself" if a == b else f"edges {a} and {b} crossed"
        for edge in dict.fromkeys((a, b)):
            if not straight[edge]:
                moves.append(_Move(_bulge(outline.polylines[edge]), f"{crossed}: pulled edge {edge} toward its chord",
                                   lambda t, edge=edge: _flattened(outline, edge, 1.0 - t)))
        if a == b:
            continue
        for edge, other in ((a, b), (b, a)):
            start, end = vertices[other], vertices[(other + 1) % n]
            normal = curves.left_normal(end - start) / np.hypot(*(end - start))
            for vertex, far in ((edge, (edge + 1) % n), ((edge + 1) % n, edge)):
                v = vertices[vertex]
                side = float((v - start) @ normal)  # signed distance (cm) to the other edge's chord line
                moves.append(_vertex_move(outline, [vertex], v - 2 * side * normal,
                                          f"{crossed}: pushed vertex {vertex} across edge {other}"))
                if straight[edge]:
                    moves.append(_vertex_move(outline, [vertex], (crossing + vertices[far]) / 2,
                                              f"{crossed}: pulled vertex {vertex} back along edge {edge}"))
                middle = (vertices[vertex - 1] + vertices[(vertex + 1) % n]) / 2
                moves.append(_vertex_move(outline, [vertex], middle, f"{crossed}: shrank the corner (dart) at vertex {vertex}"))
        # The shorter stretch of loop between the two edges, toward the line between its ends.
        inner = [(a + k) % n for k in range(1, (b - a) % n + 1)]
        outer = [(b + k) % n for k in range(1, (a - b) % n + 1)]
        stretch = min(inner, outer, key=len)
        starts = [stretch[0] - 1, *stretch]  # of the edges from the vertex before the stretch to the one after it
        lengths = np.linalg.norm(vertices[[(k + 1) % n for k in starts]] - vertices[starts], axis=1)
        along = np.cumsum(lengths)[:-1] / lengths.sum()  # (len(stretch),) share of the way along the stretch
        first, last = vertices[stretch[0] - 1], vertices[(stretch[-1] + 1) % n]
        moves.append(_vertex_move(outline, stretch, first + along[:, None] * (last - first),
                                  f"{crossed}: straightened vertices {stretch[0]}-{stretch[-1]}"))
    return [move for move in moves if move.reach > MIN_MOVE_CM]


def _least_untangling_move(outline: _Outline) -> tuple[float, str, _Outline] | None:
    """(displacement cm, description, the new outline) of the smallest move that leaves fewer crossings, if any.

    Every candidate is tried at once: first all the way (t = 1), then those that remove a crossing are
    bisected together toward their least size, then given the margin; each round is one `_Outline.of_many`.

    A move is dropped as soon as it cannot be the one chosen, which leaves the choice exactly as if every
    move were bisected to the end: its final displacement is at least `low * reach`, and another move's is at
    most its current `high * reach` plus the margin."""
    count = len(outline.crossings)

    def fewer(trials: list[tuple[_Move, float]]) -> list[_Outline | None]:
        after = _Outline.of_many([move.rows(t) for move, t in trials])
        return [a if a is not None and len(a.crossings) < count else None for a in after]

    def contenders(live: list) -> list:
        """The moves whose least possible displacement does not exceed the best upper bound plus the margin."""
        bound = min((high * move.reach for move, _, high, _ in live), default=0.0) + UNTANGLE_MARGIN_CM
        return [item for item in live if item[1] * item[0].reach <= bound]

    moves = sorted(_untangling_moves(outline), key=lambda m: m.reach)  # stable: deterministic ties
    # (move, low, high, the outline at high) of each move that removes a crossing all the way
    live = [(move, 0.0, 1.0, after) for move, after in zip(moves, fewer([(m, 1.0) for m in moves])) if after is not None]
    for _ in range(MOVE_BISECTIONS):
        live = contenders(live)
        trials = fewer([(move, (low + high) / 2) for move, low, high, _ in live])
        live = [(move, low, (low + high) / 2, trial) if trial is not None else (move, (low + high) / 2, high, after)
                for (move, low, high, after), trial in zip(live, trials)]
    # After the bisections `high * reach` is a move's displacement unless its margin works, which adds up to the margin.
    live = contenders([(move, high, high, after) for move, _, high, after in live])
    margins = [min(1.0, high + UNTANGLE_MARGIN_CM / move.reach) for move, _, high, _ in live]
    trials = fewer([(move, margin) for (move, *_), margin in zip(live, margins)])
    live = [(move, low, margin, trial) if trial is not None else (move, low, high, after)
            for (move, low, high, after), margin, trial in zip(live, margins, trials)]
    if not live:
        return None
    move, _, high, after = min(live, key=lambda item: item[2] * item[0].reach)  # the first of equals: the smaller reach
    return high * move.reach, move.what, after


def _convex_loop(vertices: np.ndarray) -> np.ndarray:
    """The vertices (N, 2) moved, in order and spaced as along the loop, onto the ellipse of their bounding box."""
    lengths = np.linalg.norm(np.roll(vertices, -1, axis=0) - vertices, axis=1)
    along = np.concatenate([[0.0], np.cumsum(lengths[:-1])]) / lengths.sum()
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    center, half = (lo + hi) / 2, np.maximum((hi - lo) / 2, 1.0)
    first = (vertices[0] - center) / half
    direction = 1.0 if geometry.polygon_area(vertices) >= 0 else -1.0
    angles = np.arctan2(first[1], first[0]) + direction * 2 * np.pi * along
    return center + half * np.stack([np.cos(angles), np.sin(angles)], axis=-1)


def untangle_outline(rows: np.ndarray, repairs: list[str], where: str = "panel") -> np.ndarray:
    """One panel's (N, 29) rows -> rows whose outline does not fold over, by the smallest moves that remove
    crossings; the same array when validation accepts the outline as it is (a tolerated fold included)."""
    outline = _Outline.of(rows)
    if not outline.folds():
        return rows
    for _ in range(MAX_UNTANGLE_MOVES):
        move = _least_untangling_move(outline)
        if move is None:
            break
        displacement, what, outline = move
        repairs.append(f"{where}: {what} ({displacement:.2g} cm)")
        if not outline.crossings:
            return outline.rows
    if not outline.folds():
        return outline.rows
    # The last resort: toward a convex loop, which with straight edges cannot cross itself.
    vertices, target = outline.vertices, _convex_loop(outline.vertices)
    for factor in CONVEX_FACTORS:
        candidate = _with_vertices(outline.rows, vertices + factor * (target - vertices))
        if candidate is None:
            continue
        for straight in (False, True):
            if straight:
                candidate = _straightened(candidate, np.arange(len(candidate)))
            if not _Outline.of(candidate).folds():
                repairs.append(f"{where}: no small move untangled its outline; drew it {factor:.0%} of the way "
                               f"to a convex loop{' with straight edges' if straight else ''}")
                return candidate
    return outline.rows


def _edge_midpoints(f: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """World midpoints (k, 3) cm of the edges in `rows` of repaired features (R, 29). After the geometric repairs
    a panel has one placement and its outline starts at the placement's origin, so an edge's midpoint is the sum
    of the edge vectors before it and half its own, rotated and translated."""
    g = f.reshape(rep.NUM_SLOTS, -1, rep.NUM_FEATURES)
    vectors = g[..., rep.EDGE_VECTOR] * (g[..., rep.EDGE_MASK] > 0)[..., None]  # (S, E, 2), padding rows 0
    local = (np.cumsum(vectors, axis=1) - vectors / 2).reshape(-1, 2)[rows]  # (k, 2) in the panel's plane
    rotation = quaternion_to_matrix(f[rows, rep.ROTATION])  # (k, 3, 3)
    return np.einsum("kij,kj->ki", rotation[:, :, :2], local) + f[rows, rep.TRANSLATION]  # (k, 3)


def _pair_stitches(f: np.ndarray, repairs: list[str]) -> None:
    """Pair stitched edges mutually by their tags and positions, sewing panels left apart back to the garment where
    the tags allow (`_joining_pieces`); give each pair one tag and one reverse flag; free the rest."""
    stitched = np.nonzero((f[:, rep.EDGE_MASK] > 0) & (f[:, rep.STITCH_MASK] > 0))[0]
    f[f[:, rep.EDGE_MASK] < 0, rep.STITCH_MASK] = -1.0
    paired = np.zeros(len(f), dtype=bool)
    cost = rep.stitch_pair_costs(f[stitched, rep.STITCH_TAG], _edge_midpoints(f, stitched), STITCH_GEOMETRY_WEIGHT)
    pairs = [(int(stitched[i]), int(stitched[j])) for i, j in rep.pair_by_cost(cost, MAX_STITCH_COST_CM)]
    pairs = np.array(_joining_pieces(f, stitched, cost, pairs, repairs), dtype=np.int64).reshape(-1, 2)  # (P, 2)
    a, b = pairs[:, 0], pairs[:, 1]  # (P,) rows of each pair's two edges
    tag = (f[a, rep.STITCH_TAG] + f[b, rep.STITCH_TAG]) / 2  # (P, 3)
    reverse = np.where(f[a, rep.STITCH_REVERSE] + f[b, rep.STITCH_REVERSE] > 0, 1.0, -1.0)  # (P,)
    for rows in (a, b):
        f[rows, rep.STITCH_TAG] = tag
        f[rows, rep.STITCH_REVERSE] = reverse
        paired[rows] = True
    unpaired = [int(k) for k in stitched if not paired[k]]
    if unpaired:
        f[unpaired, rep.STITCH_MASK] = -1.0
        repairs.append(f"freed {len(unpaired)} stitched edges without a partner")
    free = f[:, rep.STITCH_MASK] < 0
    f[free, rep.STITCH_TAG] = 0.0
    f[free, rep.STITCH_REVERSE] = -1.0


def _pieces_of(slots: np.ndarray, pairs: list[tuple[int, int]], max_edges: int) -> dict[int, int]:
    """The piece (a root slot) of each of the given panel slots when the edges (rows) of the given pairs are sewn."""
    return geometry.connected_roots([int(s) for s in slots], ((i // max_edges, j // max_edges) for i, j in pairs))


def _joining_pieces(f: np.ndarray, stitched: np.ndarray, cost: np.ndarray, pairs: list[tuple[int, int]],
                    repairs: list[str]) -> list[tuple[int, int]]:
    """The pairs of stitched edges (rows of (R, 29) features; `cost` over the flagged rows `stitched`), changed so
    that panels the pairing left sewn apart from the garment are sewn to it, where the decoder's output allows.

    No GarmentCode garment has a panel sewn to nothing, but a decoder's tags can pair a godet's two sides with each
    other and the slit's two sides with each other (all four tags lie close together), leave the two edges of a
    seam further apart than a pair may be (`MAX_STITCH_COST_CM`), or miss the flag of one edge of a seam. While the
    panels are in several pieces, the move that joins pieces at the least cost is made: pairing two edges left
    without a partner in different pieces, exchanging the partners of two pairs in different pieces (the added
    cost counts; each new pair, like the first, within `JOIN_MAX_COST_CM`), or sewing an edge left
    without a partner to the unflagged edge of another piece whose midpoint lies where its tag puts its partner's
    (within `SEW_UNFLAGGED_MAX_CM`; that edge takes its tag and reverse flag). `f` changes only in those edges."""
    max_edges = f.shape[0] // rep.NUM_SLOTS
    edges = np.nonzero(f[:, rep.EDGE_MASK] > 0)[0]
    slots = np.unique(edges // max_edges)  # the panels
    piece = _pieces_of(slots, pairs, max_edges)
    if len(set(piece.values())) <= 1:
        return pairs  # the common case: one garment, nothing to search
    index = {int(r): k for k, r in enumerate(stitched)}  # row -> its row and column in `cost`
    midpoints = _edge_midpoints(f, edges)  # (n, 3)
    unflagged = np.array([r not in index for r in edges])  # (n,)
    joins = 0
    while len(set(piece.values())) > 1:
        moves: list[tuple[float, list[tuple[int, int]], list[tuple[int, int]]]] = []  # (cost, pairs out, pairs in)
        taken = {r for pair in pairs for r in pair}
        free = [int(r) for r in stitched if r not in taken]
        for x, u in enumerate(free):
            for v in free[x + 1:]:
                c = float(cost[index[u], index[v]])
                if piece[u // max_edges] != piece[v // max_edges] and c <= JOIN_MAX_COST_CM:
                    moves.append((c, [], [(u, v)]))
        tagged = [pair for pair in pairs if pair[0] in index and pair[1] in index]  # not those sewn to an unflagged edge
        for x, (a, b) in enumerate(tagged):
            for c, d in tagged[x + 1:]:
                if piece[a // max_edges] == piece[c // max_edges]:
                    continue  # both pairs in one piece: exchanging their partners joins nothing
                for p, q in (((a, c), (b, d)), ((a, d), (b, c))):
                    new = [float(cost[index[i], index[j]]) for i, j in (p, q)]
                    if max(new) <= JOIN_MAX_COST_CM:
                        old = cost[index[a], index[b]] + cost[index[c], index[d]]
                        moves.append((sum(new) - float(old), [(a, b), (c, d)], [p, q]))
        open_edges = unflagged & np.array([r not in taken for r in edges])  # (n,)
        for u in free:
            partner = 2 * f[u, rep.STITCH_TAG] - midpoints[np.searchsorted(edges, u)]  # (3,) where its partner's is
            miss = np.linalg.norm(midpoints - partner, axis=1)  # (n,)
            for k in np.nonzero(open_edges & (miss <= SEW_UNFLAGGED_MAX_CM))[0]:
                if piece[edges[k] // max_edges] != piece[u // max_edges]:
                    moves.append((float(miss[k]), [], [(u, int(edges[k]))]))
        count = len(set(piece.values()))
        for _, out, into in sorted(moves, key=lambda move: move[0]):
            after = [pair for pair in pairs if pair not in out] + into
            joined = _pieces_of(slots, after, max_edges)
            if len(set(joined.values())) < count:  # exchanging partners can split a piece as it joins two
                for u, w in into:
                    if w not in index:  # an unflagged edge sewn to a flagged one: the flagged edge's stitch
                        f[w, rep.STITCH_MASK] = 1.0
                        f[w, rep.STITCH_TAG] = f[u, rep.STITCH_TAG]
                        f[w, rep.STITCH_REVERSE] = f[u, rep.STITCH_REVERSE]
                pairs, piece, joins = after, joined, joins + 1
                break
        else:
            break
    if joins:
        repairs.append(f"{REJOINED} ({joins} pairings changed)")
    return pairs


def _drop_slot(f: np.ndarray, slot: int, repairs: list[str], reason: str) -> None:
    """Empty one slot of (R, 29) repaired features in place and pair the stitches again without its edges."""
    max_edges = f.shape[0] // rep.NUM_SLOTS
    f[slot * max_edges:(slot + 1) * max_edges] = rep.empty_edge_features(max_edges)[0]
    repairs.append(f"slot {slot}: dropped its panel ({reason})")
    _pair_stitches(f, repairs)


def decode_and_validate(edge_features: np.ndarray) -> DecodedPattern:
    """Raw (R, 29) features of a model (flags as logits or signs) -> repaired, decoded and validated pattern.

    Outlines are traced once in the common case: the pattern is validated first, and only the panels that
    validation finds folded over are untangled (the same outlines `untangle_outline` would check), then the
    pattern is decoded and validated again."""
    repairs: list[str] = []
    repaired = _repair_in_place(binarize(edge_features), repairs, untangle=False)  # binarize's copy is repaired
    if not (repaired[:, rep.EDGE_MASK] > 0).any():
        return DecodedPattern(None, [Problem("pattern", "the decoder produced no panel")], repairs)
    spec = None
    while spec is None:
        try:
            spec = rep.decode_pattern(repaired)
        except PanelNameError as error:
            if error.slot is None:
                return DecodedPattern(None, [Problem("pattern.panels", str(error))], repairs)
            # A panel in a bottom slot that the pattern's bottom has none in (a 13th panel of pants, a 7th godet):
            # no GarmentCode garment has it, so it is dropped, its stitches freed, and the rest decoded again.
            _drop_slot(repaired, error.slot, repairs, str(error))
            if not (repaired[:, rep.EDGE_MASK] > 0).any():
                return DecodedPattern(None, [Problem("pattern", "the decoder produced no panel")], repairs)
    problems = validate_specification(spec)
    folded = sorted({slot_of(p.where.removeprefix("pattern.panels.")) for p in problems if p.what.startswith(FOLDED_OUTLINE)})
    if folded:
        f = repaired.reshape(rep.NUM_SLOTS, -1, rep.NUM_FEATURES)
        for slot in folded:
            count = int((f[slot, :, rep.EDGE_MASK] > 0).sum())
            f[slot, :count] = untangle_outline(f[slot, :count], repairs, f"slot {slot}")
        spec = rep.decode_pattern(f.reshape(-1, rep.NUM_FEATURES))
        problems = validate_specification(spec)
    return in_one_piece(DecodedPattern(spec, problems, repairs))


def in_one_piece(decoded: DecodedPattern) -> DecodedPattern:
    """A valid decoded pattern without the panels sewn apart from its largest piece. A decoder can draw a cuff
    without its sleeve or a gore outside the ring; no GarmentCode garment has panels sewn to nothing (all 2,761
    shared ones are one piece), and in simulation they would fall off the body. An invalid pattern is left as it is:
    it is not returned, and its problems are reported on the panels the decoder drew."""
    if not decoded.valid:
        return decoded
    spec = decoded.specification
    pieces = geometry.garment_pieces(spec)
    if len(pieces) <= 1:
        return decoded
    whole = main_piece(spec, decoded.repairs, pieces)
    apart = sorted(n for piece in pieces[1:] for n in piece)
    return DecodedPattern(whole, validate_specification(whole), decoded.repairs, apart)


def main_piece(spec: Specification, repairs: list[str] | None = None, pieces: list[list[str]] | None = None) -> Specification:
    """The pattern without the pieces that are sewn apart from its largest one (`geometry.garment_pieces`, or
    `pieces` where the caller has them): the panels of the smaller pieces go, with their stitches and their places
    in the panel order."""
    pieces = geometry.garment_pieces(spec) if pieces is None else pieces
    if len(pieces) <= 1:
        return spec
    kept = set(pieces[0])
    if repairs is not None:
        repairs.append(f"dropped {sum(len(p) for p in pieces[1:])} panels sewn apart from the garment: "
                       + ", ".join(sorted(n for p in pieces[1:] for n in p)))
    document = spec.model_dump(mode="json", exclude_none=True, exclude={"pattern": {"panels"}})
    pattern = document["pattern"]
    pattern["panels"] = {name: panel.model_dump(mode="json", exclude_none=True) for name, panel in spec.pattern.panels.items() if name in kept}
    pattern["stitches"] = [s for s in pattern.get("stitches", []) if s[0]["panel"] in kept]
    pattern["panel_order"] = [n for n in pattern.get("panel_order", []) if n in kept]
    return Specification.model_validate(document)
