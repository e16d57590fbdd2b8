"""Interfaces (the edges of one or more panels that a seam joins, in order) and seams between two of them.

Two interfaces with different breakdowns (a waistband's two bottom edges against a skirt's top cut by darts)
are made to match before they are sewn: each side is split where the other has a vertex, measured as shares
of the interface's *projected* length -- an edge gathered by a ruffle factor r counts 1/r of its length. This
is GarmentCode's rule, and it is what gives a waistband's bottom as many edges as the skirt top below it.

Interfaces change in place (reversal, flipping, splits), as a seam changes the panels it sews.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from .edges import Edge

if TYPE_CHECKING:  # engine.panel imports this module
    from .panel import PanelDraft


class MatchError(ValueError):
    """Two interfaces that cannot be broken down to match."""


@dataclass
class InterfaceEdge:
    panel: "PanelDraft"
    key: int
    flipped: bool = False  # runs against the interface's direction
    ruffle: float = 1.0  # gathering: the edge's length is `ruffle` times what it is sewn to
    right_wrong: bool = False  # sewn with its right side to the other edge's wrong side (a lapel's turn-back)

    @property
    def edge(self) -> Edge:
        return self.panel.edge(self.key)


class Interface:
    def __init__(self, items: list[InterfaceEdge]) -> None:
        self.items = list(items)

    @classmethod
    def of(cls, panel, edges: list[Edge], ruffle: float | list[float] = 1.0) -> "Interface":
        ruffles = ruffle if isinstance(ruffle, list) else [ruffle] * len(edges)
        return cls([InterfaceEdge(panel, e.key, False, r) for e, r in zip(edges, ruffles)])

    @classmethod
    def joined(cls, *interfaces: "Interface") -> "Interface":
        """One interface running through the given ones in order (their items copied)."""
        return cls([replace(i) for inter in interfaces for i in inter.items])

    def __len__(self) -> int:
        return len(self.items)

    def edges(self) -> list[Edge]:
        return [item.edge for item in self.items]

    def projected_lengths(self) -> np.ndarray:
        return np.array([item.edge.length() / (item.ruffle if abs(item.ruffle - 1) >= 1e-3 else 1.0)
                         for item in self.items])

    def fractions(self) -> np.ndarray:
        lengths = self.projected_lengths()
        return lengths / lengths.sum()

    def reverse(self, with_edge_direction: bool = False) -> "Interface":
        self.items.reverse()
        if with_edge_direction:
            self.flip_edges()
        return self

    def set_right_wrong(self, right_wrong: bool = True) -> "Interface":
        for item in self.items:
            item.right_wrong = right_wrong
        return self

    def flip_edges(self) -> "Interface":
        for item in self.items:
            item.flipped = not item.flipped
        return self

    def label(self, label: str) -> None:
        """Label the interface's edges. An edge a later seam split is no longer in its panel and stays unlabelled,
        as GarmentCode's labels (set on the edge objects of the interface) do not reach the pieces either."""
        for item in self.items:
            if any(e.key == item.key for e in item.panel.edges):
                item.panel.relabel(item.key, label)

    def points_3d(self) -> np.ndarray:
        """Points of the linearized edges in world coordinates (m, 3)."""
        return np.concatenate([item.panel.to_world(item.edge.linearized()) for item in self.items])

    def bbox(self) -> tuple[np.ndarray, np.ndarray]:
        points = self.points_3d()
        return points.min(axis=0), points.max(axis=0)

    def split_at_fractions(self, targets: np.ndarray, tol: float) -> None:
        """Add vertices where the running sums of `targets` (shares of the projected length) fall inside edges."""
        fractions = self.fractions()
        k = t = 0
        covered, covered_target = 0.0, 0.0
        while k < len(self.items) and t < len(targets):
            next_covered = min(covered + fractions[k], 1.0)
            next_target = min(covered_target + targets[t], 1.0)
            if abs(next_covered - next_target) < tol:  # a vertex is already there
                k, t = k + 1, t + 1
                covered, covered_target = next_covered, next_target
            elif next_covered < next_target:
                k += 1
                covered = next_covered
            else:
                item = self.items[k]
                share = (fractions[k] - (next_covered - next_target)) / fractions[k]
                if item.flipped:
                    share = 1 - share
                pieces = item.panel.split_edge(item.key, [share, 1 - share])
                new_items = [replace(item, key=p.key) for p in pieces]
                if item.flipped:
                    new_items.reverse()
                self.items[k:k + 1] = new_items
                fractions = self.fractions()
                covered += fractions[k]
                covered_target = next_target
                k, t = k + 1, t + 1
        if t != len(targets):
            raise MatchError("the interfaces cannot be split to match")


class Seam:
    """A stitching rule: two interfaces sewn edge to edge, matched first where their breakdowns differ."""

    MATCH_TOLERANCE = 0.05

    def __init__(self, first: Interface, second: Interface) -> None:
        self.first, self.second = first, second
        f1, f2 = first.fractions(), second.fractions()
        if not (len(first) == len(second) and np.allclose(f1, f2, atol=self.MATCH_TOLERANCE)):
            tol = min(1e-2, min(f1.min(), f2.min()) / 2)
            first.split_at_fractions(f2, tol)
            second.split_at_fractions(f1, tol)

    def pairs(self) -> list[tuple[tuple[str, int], tuple[str, int], bool]]:
        """((panel, edge key), (panel, edge key), right_wrong) per stitch, in order; right_wrong when either side asks."""
        return [((a.panel.name, a.key), (b.panel.name, b.key), a.right_wrong or b.right_wrong)
                for a, b in zip(self.first.items, self.second.items)]
