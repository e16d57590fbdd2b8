"""Reconstruction metrics of the paper's Table 2 (after SewFormer), on decoded JSON against the ground truth.

Panels are matched by name (canonical slots make names comparable):
- Panel Acc: patterns whose panel count is right.
- Edge Acc: ground-truth panels that come back with the right number of edges.
- Panel L2 (cm): mean distance of a panel's vertices to the ground truth's, both with the first vertex
  at the origin (the panel's shape), over panels with the right edge count; its median over those panels beside it.
- Rot L2: distance between the panels' rotation quaternions (w >= 0).
- Transl L2 (cm): distance between the world positions of the panels' first vertices.
- Stitch Acc: ground-truth stitches (pairs of panel edges) found in the decoded pattern.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np

from .placement import euler_to_matrix, matrix_to_quaternion
from .spec import Specification


def _stitch_pairs(spec: Specification) -> set[frozenset]:
    return {frozenset(((s[0].panel, s[0].edge), (s[1].panel, s[1].edge))) for s in spec.pattern.stitches}


def _placement(panel) -> tuple[np.ndarray, np.ndarray]:
    rotation = euler_to_matrix(panel.rotation)
    first = np.asarray(panel.vertices[panel.edges[0].endpoints[0]] if panel.edges else (0.0, 0.0), dtype=np.float64)
    return matrix_to_quaternion(rotation), np.asarray(panel.translation) + rotation[:, :2] @ first


def _shape(panel) -> np.ndarray:
    vertices = np.asarray(panel.vertices, dtype=np.float64)
    order = [e.endpoints[0] for e in panel.edges]
    return vertices[order] - vertices[order[0]]


@dataclass
class ReconstructionScores:
    """Running sums of the Table-2 metrics over many patterns."""

    patterns: int = 0
    panel_count_right: int = 0
    panels: int = 0
    # Each scored panel's L2 (cm), not only their sum: a mean over panels moves by centimetres with one badly drawn
    # panel (session 30: one generator seed's Panel L2 7.7 -> 11.0 cm), so the median is reported beside it.
    panel_l2s: list[float] = field(default_factory=list)
    rotation_l2_sum: float = 0.0
    translation_l2_sum: float = 0.0
    placed_panels: int = 0
    stitches: int = 0
    stitches_right: int = 0
    failures: int = 0
    failure_ids: list[str] = field(default_factory=list)

    def add(self, reference: Specification, decoded: Specification | None, valid: bool, sample_id: str = "") -> None:
        """Score one decoded pattern; `valid` is whether it passed validation after repair."""
        self.patterns += 1
        ref_panels = reference.pattern.panels
        self.panels += len(ref_panels)
        self.stitches += len(reference.pattern.stitches)
        if not valid or decoded is None:
            self.failures += 1
            self.failure_ids.append(sample_id)
        if decoded is None:
            return
        got = decoded.pattern.panels
        self.panel_count_right += int(len(got) == len(ref_panels))
        for name, ref in ref_panels.items():
            if name not in got:
                continue
            candidate = got[name]
            q_ref, t_ref = _placement(ref)
            q_got, t_got = _placement(candidate)
            self.rotation_l2_sum += float(np.linalg.norm(q_ref - q_got))
            self.translation_l2_sum += float(np.linalg.norm(t_ref - t_got))
            self.placed_panels += 1
            if len(candidate.edges) == len(ref.edges):
                self.panel_l2s.append(float(np.linalg.norm(_shape(ref) - _shape(candidate), axis=1).mean()))
        self.stitches_right += len(_stitch_pairs(reference) & _stitch_pairs(decoded))

    @property
    def edge_count_right(self) -> int:
        """Ground-truth panels that came back with the right edge count: those Panel L2 scored."""
        return len(self.panel_l2s)

    def rank(self) -> tuple:
        """How close one scored pattern came, as a key that sorts closer higher: valid, panel count right, panels
        with the right edge count, stitches found, then the lower Panel L2 (on a fresh instance, after one `add`)."""
        return (self.failures == 0, self.panel_count_right, self.edge_count_right, self.stitches_right,
                -sum(self.panel_l2s) / max(self.edge_count_right, 1))

    def merge(self, other: "ReconstructionScores") -> None:
        """Add another set of running sums to this one (scores over several subsets -> scores over all)."""
        for f in fields(self):
            setattr(self, f.name, getattr(self, f.name) + getattr(other, f.name))

    def summary(self) -> dict[str, float]:
        return {
            "panel_acc": self.panel_count_right / max(self.patterns, 1),
            "edge_acc": self.edge_count_right / max(self.panels, 1),
            "panel_l2_cm": sum(self.panel_l2s) / max(self.edge_count_right, 1),
            "panel_l2_median_cm": float(np.median(self.panel_l2s)) if self.panel_l2s else 0.0,
            "rotation_l2": self.rotation_l2_sum / max(self.placed_panels, 1),
            "translation_l2_cm": self.translation_l2_sum / max(self.placed_panels, 1),
            "stitch_acc": self.stitches_right / max(self.stitches, 1),
            "failure_rate": self.failures / max(self.patterns, 1),
            "patterns": float(self.patterns),
        }


def codebook_usage(codes: np.ndarray, levels: int) -> tuple[int, float]:
    """Distinct latent vectors among codes (N, T, d) and their share of the (2n + 1)^d possible ones."""
    flat = np.round(codes.reshape(-1, codes.shape[-1]) * levels).astype(np.int8)
    used = len(np.unique(flat, axis=0))
    return used, used / float((2 * levels + 1) ** codes.shape[-1])


def format_table2(m: dict) -> str:
    """The Table-2 figures of `ReconstructionScores.summary()` as one line, which the auto-encoder's and the
    generator's evaluation lines both start with."""
    return (
        f"patterns {int(m['patterns'])}: Panel Acc {100 * m['panel_acc']:.2f}%, Edge Acc {100 * m['edge_acc']:.2f}%, "
        f"Panel L2 {m['panel_l2_cm']:.3f} cm (median {m.get('panel_l2_median_cm', 0.0):.3f}), "
        f"Rot L2 {m['rotation_l2']:.4f}, Transl L2 {m['translation_l2_cm']:.3f} cm, "
        f"Stitch Acc {100 * m['stitch_acc']:.2f}%, Failure rate {100 * m['failure_rate']:.2f}%"
    )
