"""Panel geometry over the typed specification: edge polylines, outlines and areas (cm)."""

from __future__ import annotations

import numpy as np

from . import curves
from .spec import Panel

CURVE_SAMPLES = 12  # points per curved edge for outlines


def edge_polylines(panel: Panel, samples: int = CURVE_SAMPLES) -> list[np.ndarray]:
    """Each edge of the panel as points from its start to its end inclusive: (2, 2) straight, (samples + 1, 2) curved."""
    return panels_edge_polylines([panel], samples)[0]


def panels_edge_polylines(panels: list[Panel], samples: int = CURVE_SAMPLES) -> list[list[np.ndarray]]:
    """`edge_polylines` of several panels, sampled in one pass (one Bernstein product per degree for all of them)."""
    starts, ends, kinds, params, counts = [], [], [], [], []
    for panel in panels:
        vertices = np.asarray(panel.vertices, dtype=np.float64).reshape(-1, 2)
        endpoints = np.asarray([edge.endpoints for edge in panel.edges], dtype=np.int64).reshape(-1, 2)  # (E, 2)
        starts.append(vertices[endpoints[:, 0]])
        ends.append(vertices[endpoints[:, 1]])
        kinds += [edge.curvature.type if edge.curvature else curves.STRAIGHT for edge in panel.edges]
        params += [edge.curvature.params if edge.curvature else None for edge in panel.edges]
        counts.append(len(panel.edges))
    if not kinds:
        return [[] for _ in panels]
    lines = curves.sample_edges(np.concatenate(starts), np.concatenate(ends), kinds, params, samples)
    bounds = np.concatenate([[0], np.cumsum(counts)])
    return [lines[a:b] for a, b in zip(bounds[:-1], bounds[1:])]


def outline(panel: Panel, samples: int = CURVE_SAMPLES) -> np.ndarray:
    """The panel's closed outline (M, 2), curves sampled, without repeating the first point."""
    return outline_of_polylines(edge_polylines(panel, samples))


def outline_of_polylines(polylines: list[np.ndarray]) -> np.ndarray:
    """Edge polylines (each from its start to its end) -> the closed outline (M, 2) without repeated points."""
    return np.concatenate([points[:-1] for points in polylines]) if polylines else np.zeros((0, 2))


def polygon_area(points: np.ndarray) -> float:
    """Signed area (cm^2) of a closed polygon (M, 2); positive when counterclockwise."""
    x, y = points[:, 0], points[:, 1]
    if len(points) < 3:
        return 0.0
    # The shoelace sum over the segments i -> i + 1, the closing one (last -> first) added on its own.
    return 0.5 * float(x[:-1] @ y[1:] - y[:-1] @ x[1:] + x[-1] * y[0] - y[-1] * x[0])


def edge_length_of(panel: Panel, index: int) -> float:
    """The length (cm) of edge `index` of the panel, curves included."""
    edge = panel.edges[index]
    v = np.asarray(panel.vertices, dtype=np.float64)
    c = edge.curvature
    return curves.edge_length(v[edge.endpoints[0]], v[edge.endpoints[1]], c.type if c else curves.STRAIGHT,
                              c.params if c else None)


def labelled_length(spec, label: str) -> float:
    """The summed length (cm) of a pattern's edges that carry `label` (e.g. "lower_interface": its waist girth)."""
    return sum(edge_length_of(panel, k) for panel in spec.pattern.panels.values()
               for k, edge in enumerate(panel.edges) if edge.label == label)


def seam_length_differences(spec) -> np.ndarray:
    """(stitches,) |length of one side - length of the other| (cm) of each stitch; gathered seams differ by design."""
    panels = spec.pattern.panels
    return np.array([abs(edge_length_of(panels[s[0].panel], s[0].edge) - edge_length_of(panels[s[1].panel], s[1].edge))
                     for s in spec.pattern.stitches])


def connected_roots(nodes, links) -> dict:
    """The component of each node (one node of it, its root) when the given pairs of nodes are linked:
    union-find with path halving. Links naming a node outside `nodes` are ignored."""
    parent = {node: node for node in nodes}

    def root(node):
        while parent[node] != node:
            parent[node] = parent[parent[node]]  # path halving
            node = parent[node]
        return node

    for a, b in links:
        if a in parent and b in parent:
            parent[root(a)] = root(b)
    return {node: root(node) for node in parent}


def garment_pieces(spec) -> list[list[str]]:
    """The panels grouped into the pieces that their stitches sew together, the largest piece (by panel area)
    first. A garment is one piece: every one of the 2,761 GarmentCodeData patterns is, and a panel sewn to
    nothing, or a group sewn only among itself (a cuff without its sleeve), falls off the body in simulation."""
    panels = spec.pattern.panels
    roots = connected_roots(panels, ((stitch[0].panel, stitch[1].panel) for stitch in spec.pattern.stitches))
    pieces: dict[str, list[str]] = {}
    for name in panels:
        pieces.setdefault(roots[name], []).append(name)
    if len(pieces) <= 1:  # the common case, on every draw: no outline needs sampling to rank one piece
        return list(pieces.values())
    area = lambda piece: sum(abs(polygon_area(outline(panels[name]))) for name in piece)  # noqa: E731
    return sorted(pieces.values(), key=area, reverse=True)
