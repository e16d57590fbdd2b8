"""The SewingLDM extended edge representation: a pattern as a padded (slots x max_edges, 29) tensor.

Each row describes one edge of the panel in its slot (`panel_slots.py`), in the edge order of the JSON:

    cols   what                                            kind
    0:2    edge vector end - start, panel frame (cm)        continuous
    2:4    quadratic control point, relative (t, s)         continuous, 0 unless quadratic
    4:8    cubic control points, relative (t1, s1, t2, s2)  continuous, 0 unless cubic
    8      circle radius (cm)                               continuous, 0 unless circle
    9:11   circle flags: large_arc, right                   binary
    11:14  stitch tag: mean of both stitched edges' 3D      continuous, 0 on free edges
           endpoints (cm), the same on both sides
    14:18  panel rotation, quaternion (w, x, y, z), w >= 0  continuous
    18:21  panel translation: world position of the        continuous
           panel's first vertex (cm)
    21:23  edge type: straight 00, quadratic 01,            binary
           cubic 10, circle 11
    23     edge mask: the edge exists                        binary
    24:27  attachment (edge label): lower_interface 001,    binary
           right_collar 010, left_collar 011,
           strapless_top 100, right_armhole 110, left_armhole 101
    27     stitch mask: the edge is stitched                binary
    28     stitch reverse: the stitch is "right_wrong"      binary

Binary flags are stored as -1 / +1 (padding rows too: their mask is -1, every other value 0).
The paper's table gives cubic the same type code as straight; cubic is 10 here so that all four types differ.

Panels are re-based so that their first vertex is the 2D origin, with the translation compensated so
that every vertex keeps its 3D point. The 2D position of each first vertex is kept beside the tensor in
`panel_origins` (not a model input, zero when unknown) so that a round trip reproduces the JSON's
own vertex coordinates as well.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import curves, panel_slots
from .placement import euler_to_matrix, matrix_to_euler, matrix_to_quaternion, panel_to_world, quaternion_to_matrix
from .spec import Specification, stitch_is_right_wrong

NUM_FEATURES = 29
MAX_EDGES = 37
NUM_SLOTS = panel_slots.NUM_SLOTS

EDGE_VECTOR = slice(0, 2)
QUADRATIC_CONTROL = slice(2, 4)
CUBIC_CONTROLS = slice(4, 8)
CIRCLE_RADIUS = 8
CIRCLE_FLAGS = slice(9, 11)
STITCH_TAG = slice(11, 14)
ROTATION = slice(14, 18)
TRANSLATION = slice(18, 21)
EDGE_TYPE = slice(21, 23)
EDGE_MASK = 23
ATTACHMENT = slice(24, 27)
STITCH_MASK = 27
STITCH_REVERSE = 28

BINARY_COLUMNS = np.array([9, 10, 21, 22, 23, 24, 25, 26, 27, 28])
CONTINUOUS_COLUMNS = np.array([c for c in range(NUM_FEATURES) if c not in set(BINARY_COLUMNS.tolist())])

EDGE_TYPE_CODES = {
    curves.STRAIGHT: (-1.0, -1.0),
    curves.QUADRATIC: (-1.0, 1.0),
    curves.CUBIC: (1.0, -1.0),
    curves.CIRCLE: (1.0, 1.0),
}
_TYPE_OF_CODE = {(a > 0, b > 0): name for name, (a, b) in EDGE_TYPE_CODES.items()}

ATTACHMENT_CODES = {
    "lower_interface": (0, 0, 1),
    "right_collar": (0, 1, 0),
    "left_collar": (0, 1, 1),
    "strapless_top": (1, 0, 0),
    "right_armhole": (1, 1, 0),
    "left_armhole": (1, 0, 1),
}
_LABEL_OF_CODE = {code: label for label, code in ATTACHMENT_CODES.items()}
_ATTACHMENT_PM = {label: tuple(2.0 * b - 1.0 for b in code) for label, code in ATTACHMENT_CODES.items()}


def edge_type_masks(edge_features: np.ndarray) -> dict[str, np.ndarray]:
    """(..., 29) features -> a bool (...) mask per curve type, read from the two edge-type flags by sign."""
    a, b = edge_features[..., 21] > 0, edge_features[..., 22] > 0
    return {curves.STRAIGHT: ~a & ~b, curves.QUADRATIC: ~a & b, curves.CUBIC: a & ~b, curves.CIRCLE: a & b}


class RepresentationError(ValueError):
    """A pattern that the representation cannot hold (unknown names or labels, too many edges, broken loops)."""


@dataclass(frozen=True)
class PatternTensor:
    """A pattern in the extended representation, plus the panel origins that make the round trip exact."""

    edge_features: np.ndarray  # (NUM_SLOTS * max_edges, 29) float64
    panel_origins: np.ndarray  # (NUM_SLOTS, 2) cm, 2D position of each panel's first vertex; layout only

    @property
    def max_edges(self) -> int:
        return self.edge_features.shape[0] // NUM_SLOTS

    def panel_edges(self) -> np.ndarray:
        """The features as (NUM_SLOTS, max_edges, 29)."""
        return self.edge_features.reshape(NUM_SLOTS, self.max_edges, NUM_FEATURES)


def empty_edge_features(max_edges: int = MAX_EDGES) -> np.ndarray:
    """(NUM_SLOTS, max_edges, 29) of padding rows: continuous 0, binary -1."""
    features = np.zeros((NUM_SLOTS, max_edges, NUM_FEATURES))
    features[..., BINARY_COLUMNS] = -1.0
    return features


def _curvature_row(edge) -> tuple[str, list[float]]:
    """(type, the 9 curvature columns 2:11) of an edge."""
    c = edge.curvature
    if c is None:
        return curves.STRAIGHT, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, -1.0]
    if c.type == "quadratic":
        (t, s), = c.params
        return curves.QUADRATIC, [t, s, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, -1.0]
    if c.type == "cubic":
        (t1, s1), (t2, s2) = c.params
        return curves.CUBIC, [0.0, 0.0, t1, s1, t2, s2, 0.0, -1.0, -1.0]
    radius, large_arc, right = c.params
    return curves.CIRCLE, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, radius, 2.0 * large_arc - 1.0, 2.0 * right - 1.0]


def encode_pattern(spec: Specification, max_edges: int | None = MAX_EDGES) -> PatternTensor:
    """GarmentCode specification -> `PatternTensor`. `max_edges=None` pads to the pattern's own longest panel (at least MAX_EDGES)."""
    panels = spec.pattern.panels
    try:
        panel_slots.pattern_bottom_family(panels)
        slots = {name: panel_slots.slot_of(name) for name in panels}
    except panel_slots.PanelNameError as error:
        raise RepresentationError(str(error)) from None
    if len(set(slots.values())) != len(slots):
        seen: dict[int, str] = {}
        for name, slot in slots.items():
            if slot in seen:
                raise RepresentationError(f"panels {seen[slot]!r} and {name!r} both belong in slot {slot}")
            seen[slot] = name
    longest = max((len(p.edges) for p in panels.values()), default=0)
    if max_edges is None:
        max_edges = max(MAX_EDGES, longest)
    elif longest > max_edges:
        raise RepresentationError(f"a panel has {longest} edges, more than the representation's {max_edges}")

    features = empty_edge_features(max_edges)
    origins = np.zeros((NUM_SLOTS, 2))
    world_ends: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for name, panel in panels.items():
        slot, num_edges = slots[name], len(panel.edges)
        vertices = np.asarray(panel.vertices, dtype=np.float64)  # (V, 2)
        endpoints = np.array([e.endpoints for e in panel.edges], dtype=np.int64).reshape(-1, 2)  # (N, 2)
        if num_edges == 0 or endpoints.min() < 0 or endpoints.max() >= len(vertices):
            raise RepresentationError(f"panel {name!r}: edge endpoints do not index its vertices")
        if not np.array_equal(endpoints[1:, 0], endpoints[:-1, 1]) or endpoints[0, 0] != endpoints[-1, 1]:
            raise RepresentationError(f"panel {name!r}: edges do not form one closed loop in order")
        starts, ends = vertices[endpoints[:, 0]], vertices[endpoints[:, 1]]  # (N, 2) each
        rotation = euler_to_matrix(panel.rotation)
        origin = starts[0]
        rows = features[slot, :num_edges]  # (N, 29) view
        rows[:, EDGE_VECTOR] = ends - starts
        curvature_rows, type_rows, attachment_rows = [], [], []
        for k, edge in enumerate(panel.edges):
            curve_type, curvature = _curvature_row(edge)
            curvature_rows.append(curvature)
            type_rows.append(EDGE_TYPE_CODES[curve_type])
            if edge.label is None:
                attachment_rows.append((-1.0, -1.0, -1.0))
            elif edge.label in _ATTACHMENT_PM:
                attachment_rows.append(_ATTACHMENT_PM[edge.label])
            else:
                raise RepresentationError(
                    f"panel {name!r} edge {k}: label {edge.label!r} is not one of {sorted(ATTACHMENT_CODES)}"
                )
        rows[:, 2:11] = curvature_rows
        rows[:, EDGE_TYPE] = type_rows
        rows[:, ATTACHMENT] = attachment_rows
        rows[:, ROTATION] = matrix_to_quaternion(rotation)
        rows[:, TRANSLATION] = np.asarray(panel.translation) + rotation[:, :2] @ origin
        rows[:, EDGE_MASK] = 1.0
        origins[slot] = origin
        world_ends[name] = (panel_to_world(starts, rotation, panel.translation), panel_to_world(ends, rotation, panel.translation))

    for number, stitch in enumerate(spec.pattern.stitches):
        sides = stitch[:2]
        points = []
        for side in sides:
            if side.panel not in world_ends or not 0 <= side.edge < len(panels[side.panel].edges):
                raise RepresentationError(f"stitch {number}: no edge {side.edge} in panel {side.panel!r}")
            starts_3d, ends_3d = world_ends[side.panel]
            points += [starts_3d[side.edge], ends_3d[side.edge]]
        tag = (points[0] + points[1] + points[2] + points[3]) / 4  # np.mean's sum and division, without its array
        reverse = 1.0 if stitch_is_right_wrong(stitch) else -1.0
        for side in sides:
            row = features[slots[side.panel], side.edge]
            if row[STITCH_MASK] > 0:
                raise RepresentationError(f"stitch {number}: edge {side.edge} of {side.panel!r} is stitched twice")
            row[STITCH_TAG] = tag
            row[STITCH_MASK] = 1.0
            row[STITCH_REVERSE] = reverse
    return PatternTensor(features.reshape(NUM_SLOTS * max_edges, NUM_FEATURES), origins)


def edge_curve_types(rows: np.ndarray) -> list[str]:
    """The curve type of each feature row (N, 29), read from its type flags by sign."""
    return [_TYPE_OF_CODE[code] for code in zip((rows[:, 21] > 0).tolist(), (rows[:, 22] > 0).tolist())]


def _edge_dict(row: list[float], curve_type: str, start_index: int, end_index: int, label: str | None = None) -> dict:
    """The JSON edge of one feature row (a plain list: this runs once per edge)."""
    edge: dict = {"endpoints": [start_index, end_index]}
    if curve_type == curves.QUADRATIC:
        edge["curvature"] = {"type": "quadratic", "params": [[row[2], row[3]]]}
    elif curve_type == curves.CUBIC:
        edge["curvature"] = {"type": "cubic", "params": [[row[4], row[5]], [row[6], row[7]]]}
    elif curve_type == curves.CIRCLE:
        edge["curvature"] = {"type": "circle", "params": [row[8], int(row[9] > 0), int(row[10] > 0)]}
    if label is not None:
        edge["label"] = label
    return edge


def stitch_pair_costs(tags: np.ndarray, midpoints: np.ndarray | None = None, geometry_weight: float = 0.0) -> np.ndarray:
    """The cost (m, m) of sewing each two of m stitched edges together, from their tags (m, 3) and, with a
    `geometry_weight`, their 3D midpoints (m, 3); the diagonal is infinite.

    The cost of a pair is the distance of its two tags. A tag is the mean of both stitched edges' 3D endpoints, so
    with the edges' own 3D midpoints a pair's tags should also lie at the mean of its two midpoints:
    `geometry_weight` adds that disagreement (cm, both tags summed). Exact tags (a specification's) cost 0 either way.
    """
    # The norm column by column: the same sums in the same order as np.linalg.norm(..., axis=-1), without
    # its reduction over a length-3 axis (four times the time at m ~ 60).
    distance = np.sqrt(sum((t[:, None] - t[None, :]) ** 2 for t in tags.T))  # (m, m)
    if midpoints is not None and geometry_weight:
        # |t_i - (c_i + c_j) / 2| = |(2 t_i - c_i) - c_j| / 2: the distance of edge j's midpoint to where edge i's
        # tag puts its partner's, halved; the pair's disagreement is that from both sides.
        partner = 2 * tags - midpoints  # (m, 3) where each edge's tag puts its partner's midpoint
        miss = np.sqrt(sum((u[:, None] - c[None, :]) ** 2 for u, c in zip(partner.T, midpoints.T)))  # (m, m)
        distance = distance + geometry_weight * (miss + miss.T) / 2
    np.fill_diagonal(distance, np.inf)
    return distance


def pair_stitched_edges(tags: np.ndarray, midpoints: np.ndarray | None = None, geometry_weight: float = 0.0,
                        max_cost: float = np.inf) -> list[tuple[int, int]]:
    """Pair stitched edges (m, 3) by their tags (`stitch_pair_costs`): mutual nearest neighbours first, then the
    closest remaining pairs; pairs that cost more than `max_cost` are not formed."""
    return pair_by_cost(stitch_pair_costs(tags, midpoints, geometry_weight), max_cost)


def pair_by_cost(distance: np.ndarray, max_cost: float = np.inf) -> list[tuple[int, int]]:
    """Pairs (i < j) of m items from their (m, m) costs with an infinite diagonal: mutual nearest neighbours first,
    then the closest remaining pairs; pairs that cost more than `max_cost` are not formed."""
    m = len(distance)
    if m < 2:
        return []
    nearest = distance.argmin(axis=1)  # (m,)
    mutual = nearest[nearest] == np.arange(m)
    pairs = [(int(i), int(nearest[i])) for i in np.nonzero(mutual)[0] if i < nearest[i]]
    rest = np.nonzero(~mutual)[0]
    if len(rest) >= 2:  # only approximate tags (a model's output) get here
        sub = distance[np.ix_(rest, rest)]
        rows, cols = np.triu_indices(len(rest), k=1)
        order = np.argsort(sub[rows, cols], kind="stable")
        paired = np.zeros(len(rest), dtype=bool)
        for a, b in zip(rows[order], cols[order]):
            if not paired[a] and not paired[b]:
                paired[a] = paired[b] = True
                pairs.append((int(rest[a]), int(rest[b])))
    return sorted((i, j) for i, j in pairs if distance[i, j] <= max_cost)


def _box_center(vertices: np.ndarray, rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    world = panel_to_world(vertices, rotation, translation)  # (N, 3)
    return (world.min(axis=0) + world.max(axis=0)) / 2.0


def decode_pattern(tensor: PatternTensor | np.ndarray) -> Specification:
    """`PatternTensor` (or bare edge features) -> GarmentCode specification with canonical names, labels and stitches.

    Panel placement is averaged over a panel's edges and flags are read by sign, so that a model's
    approximate output decodes too; the result is not post-processed here (see validation). The panels
    are decoded together: one array operation each over the N edges of all P panels.
    """
    if isinstance(tensor, np.ndarray):
        tensor = PatternTensor(np.asarray(tensor, dtype=np.float64), np.zeros((NUM_SLOTS, 2)))
    features = tensor.panel_edges()  # (S, E, 29)
    mask = features[..., EDGE_MASK] > 0  # (S, E)
    slots = np.nonzero(mask.any(axis=1))[0]  # (P,) the occupied slots
    if not len(slots):
        return Specification.model_validate({"pattern": {"panels": {}}})
    occupied = slots.tolist()
    panel_features, real = features[slots], mask[slots]  # (P, E, 29), (P, E)
    counts = real.sum(axis=1)  # (P,)
    rows = panel_features[real]  # (N, 29) each panel's edges in order, panel after panel
    panel_of = np.repeat(np.arange(len(slots)), counts)  # (N,)
    first = np.cumsum(counts) - counts  # (P,) each panel's first row

    def panel_mean(columns: slice) -> np.ndarray:  # (P, c)
        return np.add.reduceat(rows[:, columns], first, axis=0) / counts[:, None]

    rotations = quaternion_to_matrix(panel_mean(ROTATION))  # (P, 3, 3)
    origins = tensor.panel_origins[slots]  # (P, 2)
    # Vertex k of a panel: its origin plus its first k edge vectors (the padding between adds exact zeros).
    vectors = np.where(real[..., None], panel_features[..., EDGE_VECTOR], 0.0)  # (P, E, 2)
    walked = np.concatenate([np.zeros((len(slots), 1, 2)), np.cumsum(vectors[:, :-1], axis=1)], axis=1)  # (P, E, 2)
    vertices = (origins[:, None, :] + walked)[real]  # (N, 2)
    translations = panel_mean(TRANSLATION) - np.einsum("pij,pj->pi", rotations[:, :, :2], origins)  # (P, 3)

    bottom = {
        slot - panel_slots.FIRST_BOTTOM_SLOT: panel_slots.SlotPlacement(
            rotations[p], _box_center(vertices[first[p]:first[p] + counts[p]], rotations[p], translations[p]), int(counts[p]))
        for p, slot in enumerate(occupied)
        if slot >= panel_slots.FIRST_BOTTOM_SLOT
    }
    names = panel_slots.slot_names(occupied, panel_slots.bottom_family(bottom))

    curve_types = edge_curve_types(rows)
    labels = [_LABEL_OF_CODE.get(code) for code in zip(*(rows[:, ATTACHMENT] > 0).astype(int).T.tolist())]
    row_lists, vertex_lists = rows.tolist(), vertices.tolist()
    euler = matrix_to_euler(rotations).tolist()  # (P, 3)
    translation_lists = translations.tolist()
    panels = {}
    for p, slot in enumerate(occupied):
        a, n = int(first[p]), int(counts[p])
        panels[names[slot]] = {
            "translation": translation_lists[p],
            "rotation": euler[p],
            "vertices": vertex_lists[a:a + n],
            "edges": [_edge_dict(row_lists[a + k], curve_types[a + k], k, (k + 1) % n, labels[a + k]) for k in range(n)],
            "label": panel_slots.panel_label(names[slot]),
        }

    stitched = np.nonzero(rows[:, STITCH_MASK] > 0)[0]  # (M,) rows of stitched edges
    edge_of = np.arange(len(rows)) - first[panel_of]  # (N,) each row's edge number in its panel
    stitches = []
    for i, j in pair_stitched_edges(rows[stitched, STITCH_TAG]):
        a, b = int(stitched[i]), int(stitched[j])
        stitch: list = [{"panel": names[occupied[panel_of[a]]], "edge": int(edge_of[a])},
                        {"panel": names[occupied[panel_of[b]]], "edge": int(edge_of[b])}]
        if rows[a, STITCH_REVERSE] + rows[b, STITCH_REVERSE] > 0:
            stitch.append("right_wrong")
        stitches.append(stitch)

    return Specification.model_validate(
        {"pattern": {"panels": panels, "stitches": stitches, "panel_order": [names[s] for s in occupied]}}
    )
